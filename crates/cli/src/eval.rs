//! `sinew eval`: `M`, `F`, `ẋ` and the outputs at given points.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;
use sinew::{BuildOptions, CompiledModel};

use crate::fail::{Fail, bad};
use crate::input::{json_file, load, write_text};

/// `sinew eval`.
#[derive(Args, Debug)]
#[command(after_help = "Example:
  echo '[{\"t\": 0}, {\"t\": 0.5, \"r\": [0.8, 0]}]' > points.json
  sinew eval @tutorial --points points.json")]
pub struct EvalArgs {
    /// The model file, or `@tutorial` for the tutorial model derived natively.
    pub model: PathBuf,
    /// JSON list of points {"t", "x", "r", "p"}, each optional: t 0, x the model's initial
    /// state, r zeros, p the model's parameter values.
    #[arg(long)]
    pub points: PathBuf,
    /// Output file (default stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `sinew eval`.
pub fn run(a: &EvalArgs) -> Result<(), Fail> {
    let (model, points, out) = (&a.model, &a.points, a.out.as_deref());
    let (model, _) = load(model)?;
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: false })?;
    let pts = match json_file(points)? {
        serde_json::Value::Array(a) => a,
        _ => {
            return Err(bad(format!(
                "{}: expected a JSON list of points",
                points.display()
            )));
        }
    };
    let (n, m, k) = (
        compiled.n_states(),
        compiled.n_inputs(),
        compiled.n_parameters(),
    );
    let mut mf = compiled.mass_forcing.evaluator();
    let mut ys = compiled.outputs.evaluator();
    let mut solver = compiled.mass_solver.clone();
    let mut results = Vec::with_capacity(pts.len());
    for (i, pt) in pts.iter().enumerate() {
        let vec_of = |key: &str, len: usize, default: Option<&[f64]>| -> Result<Vec<f64>, Fail> {
            let v: Vec<f64> = match pt.get(key) {
                Some(serde_json::Value::Array(a)) => a
                    .iter()
                    .map(|x| {
                        x.as_f64()
                            .ok_or_else(|| bad(format!("points[{i}].{key}: not a number")))
                    })
                    .collect::<Result<_, _>>()?,
                Some(_) => return Err(bad(format!("points[{i}].{key}: not an array"))),
                None => match default {
                    Some(d) => d.to_vec(),
                    None => return Err(bad(format!("points[{i}]: missing `{key}`"))),
                },
            };
            if v.len() != len || v.iter().any(|x| !x.is_finite()) {
                return Err(bad(format!(
                    "points[{i}].{key}: expected {len} finite numbers, got {}",
                    v.len()
                )));
            }
            Ok(v)
        };
        let t = pt.get("t").and_then(|v| v.as_f64()).unwrap_or(0.0);
        let x = vec_of("x", n, Some(&compiled.initial_state))?;
        let r = vec_of("r", m, Some(&vec![0.0; m]))?;
        let p = vec_of("p", k, Some(&compiled.parameter_values))?;
        for ev in [&mut mf, &mut ys] {
            ev.input_mut(0)[0] = t;
            ev.input_mut(1).copy_from_slice(&x);
            ev.input_mut(2).copy_from_slice(&r);
            ev.input_mut(3).copy_from_slice(&p);
            ev.run();
        }
        let (mm, f) = (mf.output(0), mf.output(1));
        let mut xdot = vec![0.0; n];
        solver
            .solve(mm, f, &mut xdot)
            .map_err(|s| bad(format!("points[{i}]: singular mass matrix (row {})", s.row)))?;
        let rows: Vec<&[f64]> = mm.chunks(n).collect();
        let outputs: serde_json::Map<String, serde_json::Value> = compiled
            .output_names
            .iter()
            .zip(ys.output(0))
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect();
        results.push(json!({"mass_matrix": rows, "forcing": f, "xdot": xdot, "outputs": outputs}));
    }
    let text = serde_json::Value::Array(results).to_string();
    match out {
        Some(p) => write_text(&p.display().to_string(), &text),
        None => write_text("-", &text),
    }
}
