//! The designs: the run list of a spec (`points[i][j]` is swept quantity `j` of run `i`) for a
//! full grid, uniform random samples or a Latin hypercube, within a memory budget.

use crate::error::{SweepError, invalid};
use crate::rng::SplitMix64;
use crate::spec::{Design, Range, Spec};

/// Largest run list a spec may ask for (the design is held in memory: `MAX_RUNS` runs of one
/// parameter take ~0.3 GB; larger studies are split into several specs or shards of a seed range).
pub const MAX_RUNS: usize = 10_000_000;

/// Largest number of swept values (runs × parameters) a design may hold: 5·10⁷ values, ~0.4 GB
/// of `f64`, so that a hostile or mistyped spec gets an error instead of exhausting memory.
pub const MAX_VALUES: usize = 50_000_000;

/// Checks the memory budget of `runs` runs of `d` parameters.
fn check_values(runs: usize, d: usize) -> Result<(), SweepError> {
    match runs.checked_mul(d.max(1)) {
        Some(v) if v <= MAX_VALUES => Ok(()),
        _ => Err(invalid(
            "design",
            format!(
                "{runs} runs of {d} parameters exceed the {MAX_VALUES}-value budget; split the sweep"
            ),
        )),
    }
}

/// The design's points, run by run (`points[i][j]` is parameter `j` of run `i`).
pub fn design_points(spec: &Spec) -> Result<Vec<Vec<f64>>, SweepError> {
    let d = spec.parameters.len();
    for (j, r) in spec.parameters.iter().enumerate() {
        if !r.low.is_finite() || !r.high.is_finite() {
            return Err(invalid(
                format!("parameters[{j}] ({})", r.name),
                "low and high must be finite",
            ));
        }
        if r.low > r.high {
            return Err(invalid(
                format!("parameters[{j}] ({})", r.name),
                format!("low {} is above high {}", r.low, r.high),
            ));
        }
    }
    let lerp = |r: &Range, u: f64| r.low + (r.high - r.low) * u;
    match &spec.design {
        Design::Grid { points } => {
            let mut counts = Vec::with_capacity(d);
            let mut total: usize = 1;
            for (j, r) in spec.parameters.iter().enumerate() {
                let k = r.points.or(*points).ok_or_else(|| {
                    invalid(
                        format!("parameters[{j}] ({}).points", r.name),
                        "a grid needs points (per parameter or design.points)",
                    )
                })?;
                if k == 0 {
                    return Err(invalid(
                        format!("parameters[{j}] ({}).points", r.name),
                        "must be at least 1",
                    ));
                }
                total = total
                    .checked_mul(k)
                    .filter(|&t| t <= MAX_RUNS)
                    .ok_or_else(|| invalid("design", format!("more than {MAX_RUNS} runs")))?;
                counts.push(k);
            }
            check_values(total, d)?;
            let mut out = Vec::with_capacity(total);
            for i in 0..total {
                let mut rem = i;
                let mut row = vec![0.0; d];
                for j in (0..d).rev() {
                    let (k, idx) = (counts[j], rem % counts[j]);
                    rem /= counts[j];
                    row[j] = if k == 1 {
                        spec.parameters[j].low
                    } else if idx == k - 1 {
                        spec.parameters[j].high
                    } else {
                        lerp(&spec.parameters[j], idx as f64 / (k - 1) as f64)
                    };
                }
                out.push(row);
            }
            Ok(out)
        }
        Design::Uniform { n, seed } => {
            check_n(*n)?;
            check_values(*n, d)?;
            let mut rng = SplitMix64::new(*seed);
            Ok((0..*n)
                .map(|_| {
                    spec.parameters
                        .iter()
                        .map(|r| lerp(r, rng.next_f64()))
                        .collect()
                })
                .collect())
        }
        Design::LatinHypercube { n, seed } => {
            check_n(*n)?;
            check_values(*n, d)?;
            let mut rng = SplitMix64::new(*seed);
            let mut out = vec![vec![0.0; d]; *n];
            for (j, r) in spec.parameters.iter().enumerate() {
                let mut perm: Vec<usize> = (0..*n).collect();
                for i in (1..*n).rev() {
                    perm.swap(i, rng.below(i as u64 + 1) as usize);
                }
                for (i, row) in out.iter_mut().enumerate() {
                    row[j] = lerp(r, (perm[i] as f64 + rng.next_f64()) / *n as f64);
                }
            }
            Ok(out)
        }
    }
}

fn check_n(n: usize) -> Result<(), SweepError> {
    if n == 0 || n > MAX_RUNS {
        return Err(invalid(
            "design.n",
            format!("must be between 1 and {MAX_RUNS}, got {n}"),
        ));
    }
    Ok(())
}
