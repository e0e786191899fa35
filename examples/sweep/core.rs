//! The sweep engine shared by `examples/sweep.rs` and `tests/sweep.rs`: the spec format, the run
//! list (grid, uniform, Latin hypercube), validation of every name against the compiled model,
//! parallel execution with rayon, metrics, and the CSV writer, reader and shard merger.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::Deserialize;
use sinew::ode::Method;
use sinew::{
    CompiledModel, Error, InitOptions, OdeModel, OutputSelection, PairSimulator, SimOptions,
    Simulator, Trajectory,
};
use sinew::{InputSchedule, Scenario};

/// Everything that can be wrong with a spec, a command line or a shard file.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The spec is not valid JSON or has an unknown or missing field.
    #[error("spec: {0}")]
    Parse(String),
    /// A field of the spec has an unusable value.
    #[error("spec: {field}: {message}")]
    Invalid {
        /// The offending field (`parameters[1].high`, `design.n`, …).
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// A name in the spec that the model does not have.
    #[error("spec: {field}: unknown {kind} `{name}` (the model has: {known})")]
    UnknownName {
        /// The field holding the name.
        field: String,
        /// `parameter`, `state`, `output`, `input` or `metric kind`.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The names available, comma-separated.
        known: String,
    },
    /// A bad command line.
    #[error("command line: {0}")]
    Usage(String),
    /// Ctrl-C stopped the sweep; the finished rows were written.
    #[error(
        "interrupted: {done} of {total} runs done and written; rerun the missing ones by comparing run indices (merge --expect tells which)"
    )]
    Interrupted {
        /// Runs finished and written.
        done: usize,
        /// Runs asked for.
        total: usize,
    },
    /// A shard CSV that cannot be merged.
    #[error("merge: {file}: {message}")]
    Merge {
        /// The shard file (or `shards` for problems across files).
        file: String,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Building or compiling the model failed.
    #[error("model: {0}")]
    Model(#[from] Error),
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// One swept quantity and its range.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// A model parameter, `level:<input>:<segment>` (the input's value in a schedule segment) or
    /// `break:<k>` (the k-th break time of the schedule).
    pub name: String,
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
    /// Grid points for this parameter (overrides `design.points`).
    #[serde(default)]
    pub points: Option<usize>,
}

/// How the parameter space is sampled.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Design {
    /// The full tensor grid, first parameter slowest; both ends included (1 point: `low`).
    Grid {
        /// Points per parameter where the range does not give its own.
        #[serde(default)]
        points: Option<usize>,
    },
    /// `n` independent uniform samples.
    Uniform {
        /// Number of runs.
        n: usize,
        /// PRNG seed.
        seed: u64,
    },
    /// `n` samples with one in each of the `n` strata of every parameter.
    LatinHypercube {
        /// Number of runs.
        n: usize,
        /// PRNG seed.
        seed: u64,
    },
}

/// The sweep spec (JSON).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The swept quantities.
    pub parameters: Vec<Range>,
    /// The design.
    pub design: Design,
    /// Start and end time.
    pub t_span: [f64; 2],
    /// Sample times (else `n_samples` evenly spaced, else every accepted step).
    #[serde(default)]
    pub t_eval: Option<Vec<f64>>,
    /// Number of evenly spaced samples over `t_span`, both ends included.
    #[serde(default)]
    pub n_samples: Option<usize>,
    /// Input schedule (default: all inputs zero).
    #[serde(default)]
    pub input_schedule: Option<InputSchedule>,
    /// `dopri5` (default), `dop853`, `radau5`, `rodas5p` or `bdf`.
    #[serde(default)]
    pub method: Option<String>,
    /// Relative tolerance (default 1e-6).
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default 1e-8).
    #[serde(default)]
    pub atol: Option<f64>,
    /// Step limit per run (default 1e6).
    #[serde(default)]
    pub max_steps: Option<usize>,
    /// `final:<state>`, `min:<state|output>`, `max:<state|output>`, `integral:<state|output>`.
    pub metrics: Vec<String>,
    /// Which runs also keep their full trajectory (written as CSV by `--trajectories DIR`).
    #[serde(default)]
    pub trajectories: Option<TrajectorySubset>,
    /// `1` (default): one run per integration; `2`: runs integrated in pairs on the two-lane
    /// (`f64x2`) kernel, partners neighbours in parameter space ([`pairing_order`]; explicit
    /// methods only; see `sinew::PairSimulator`).
    #[serde(default)]
    pub lanes: Option<usize>,
}

/// A subset of runs whose full trajectories are kept: the listed run indices and every `every`-th
/// run (run 0, `every`, `2·every`, …).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySubset {
    /// Run indices to keep.
    #[serde(default)]
    pub runs: Vec<usize>,
    /// Keep every `every`-th run.
    #[serde(default)]
    pub every: Option<usize>,
}

impl Spec {
    /// Parses a spec document.
    pub fn parse(text: &str) -> Result<Spec, SweepError> {
        serde_json::from_str(text).map_err(|e| SweepError::Parse(e.to_string()))
    }

    /// The integration method the spec asks for.
    pub fn method(&self) -> Result<Method, SweepError> {
        parse_method(self.method.as_deref().unwrap_or("dopri5"))
    }
}

/// A method by its CLI name (case-insensitive).
pub fn parse_method(name: &str) -> Result<Method, SweepError> {
    Method::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        invalid(
            "method",
            format!("unknown method `{name}` ({})", known.join(", ")),
        )
    })
}

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, seedable, portable PRNG.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in `0..n` (`n > 0`), by rejection (no modulo bias).
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let v = self.next_u64();
            if v < zone {
                return v % n;
            }
        }
    }
}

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

/// Where a swept value goes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    Parameter(usize),
    Level { input: usize, segment: usize },
    Break(usize),
}

/// A state or an output column.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    State(usize),
    Output(usize),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Metric {
    Final(Source),
    Min(Source),
    Max(Source),
    Integral(Source),
}

impl Metric {
    /// The state or output it reads.
    fn source(self) -> Source {
        let (Metric::Final(s) | Metric::Min(s) | Metric::Max(s) | Metric::Integral(s)) = self;
        s
    }

    /// The same statistic of another source.
    fn with_source(self, s: Source) -> Metric {
        match self {
            Metric::Final(_) => Metric::Final(s),
            Metric::Min(_) => Metric::Min(s),
            Metric::Max(_) => Metric::Max(s),
            Metric::Integral(_) => Metric::Integral(s),
        }
    }
}

/// A validated spec against a compiled model: every name resolved, ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Swept names, in column order.
    pub parameter_names: Vec<String>,
    /// Metric names, in column order.
    pub metric_names: Vec<String>,
    /// The design's points (all runs, before sharding).
    pub points: Vec<Vec<f64>>,
    targets: Vec<Target>,
    metrics: Vec<Metric>,
    base: Scenario,
    options: SimOptions,
    keep: Option<TrajectorySubset>,
    lanes: usize,
}

fn known(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

impl Plan {
    /// Resolves every name of `spec` against `model` and builds the run list. No run starts before
    /// this succeeds.
    pub fn new(spec: &Spec, model: &CompiledModel) -> Result<Plan, SweepError> {
        let points = design_points(spec)?;
        let [t0, t1] = spec.t_span;
        if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
            return Err(invalid(
                "t_span",
                format!("[{t0}, {t1}] must be finite and increasing"),
            ));
        }
        let t_eval = match (&spec.t_eval, spec.n_samples) {
            (Some(_), Some(_)) => {
                return Err(invalid("n_samples", "give t_eval or n_samples, not both"));
            }
            (Some(te), None) => {
                if te.iter().any(|&t| !(t >= t0 && t <= t1)) || te.windows(2).any(|w| w[1] < w[0]) {
                    return Err(invalid("t_eval", "must be nondecreasing and inside t_span"));
                }
                Some(te.clone())
            }
            (None, Some(n)) => {
                if n < 2 {
                    return Err(invalid("n_samples", format!("must be at least 2, got {n}")));
                }
                Some(
                    (0..n)
                        .map(|i| {
                            if i == n - 1 {
                                t1
                            } else {
                                t0 + (t1 - t0) * i as f64 / (n - 1) as f64
                            }
                        })
                        .collect(),
                )
            }
            (None, None) => None,
        };
        let schedule = spec
            .input_schedule
            .clone()
            .unwrap_or_else(|| InputSchedule::constant(vec![0.0; model.n_inputs()]));
        schedule
            .validate(&model.input_names)
            .map_err(|e| SweepError::Parse(e.to_string()))?;
        let mut targets = Vec::new();
        for (j, r) in spec.parameters.iter().enumerate() {
            let field = format!("parameters[{j}].name");
            targets.push(resolve_target(&r.name, &field, model, &schedule)?);
            if let Some(k) = spec.parameters[..j].iter().position(|q| q.name == r.name) {
                return Err(invalid(
                    field,
                    format!("`{}` is already swept in parameters[{k}]", r.name),
                ));
            }
        }
        let mut metrics = Vec::new();
        for (i, m) in spec.metrics.iter().enumerate() {
            metrics.push(resolve_metric(m, &format!("metrics[{i}]"), model)?);
        }
        let method = spec.method()?;
        let defaults = SimOptions::default();
        let options = SimOptions {
            method,
            rtol: spec.rtol.unwrap_or(defaults.rtol),
            atol: spec.atol.unwrap_or(defaults.atol),
            max_steps: spec.max_steps.unwrap_or(defaults.max_steps),
            ..defaults
        };
        for (name, v) in [("rtol", options.rtol), ("atol", options.atol)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(
                    name,
                    format!("must be positive and finite, got {v}"),
                ));
            }
        }
        if let Some(keep) = &spec.trajectories {
            if keep.every == Some(0) {
                return Err(invalid("trajectories.every", "must be at least 1"));
            }
            if let Some(&i) = keep.runs.iter().find(|&&i| i >= points.len()) {
                return Err(invalid(
                    "trajectories.runs",
                    format!("run {i} does not exist ({} runs)", points.len()),
                ));
            }
        }
        let lanes = spec.lanes.unwrap_or(1);
        if lanes != 1 && lanes != 2 {
            return Err(invalid("lanes", format!("must be 1 or 2, got {lanes}")));
        }
        if lanes == 2 && method.is_implicit() {
            return Err(invalid(
                "lanes",
                "2 lanes need an explicit method (dopri5 or dop853)",
            ));
        }
        Ok(Plan {
            keep: spec.trajectories.clone(),
            lanes,
            parameter_names: spec.parameters.iter().map(|r| r.name.clone()).collect(),
            metric_names: spec.metrics.clone(),
            points,
            targets,
            metrics,
            base: Scenario {
                t_span: Some(spec.t_span),
                t_eval,
                input_schedule: Some(schedule),
                ..Default::default()
            },
            options,
        })
    }

    /// Whether run `i` keeps its full trajectory.
    pub fn keeps_trajectory(&self, i: usize) -> bool {
        self.keep
            .as_ref()
            .is_some_and(|k| k.runs.contains(&i) || k.every.is_some_and(|e| i.is_multiple_of(e)))
    }

    /// Whether any run keeps its trajectory.
    pub fn keeps_trajectories(&self) -> bool {
        self.keep.is_some()
    }

    /// The scenario of run `i` (parameter values and schedule set, initial state the model's).
    pub fn scenario(&self, model: &CompiledModel, i: usize) -> Scenario {
        let mut sc = self.base.clone();
        let mut p = model.parameter_values.clone();
        let sched = sc
            .input_schedule
            .as_mut()
            .expect("the base scenario has a schedule");
        for (t, &v) in self.targets.iter().zip(&self.points[i]) {
            match *t {
                Target::Parameter(k) => p[k] = v,
                Target::Level { input, segment } => sched.values_mut()[segment][input] = v,
                Target::Break(k) => sched.breaks_mut()[k] = v,
            }
        }
        sc.parameter_values = Some(p.into());
        sc
    }

    /// The run indices of shard `k` of `n` (index `i` belongs to shard `i % n`).
    pub fn shard(&self, k: usize, n: usize) -> Vec<usize> {
        (0..self.points.len()).filter(|i| i % n == k).collect()
    }
}

fn resolve_target(
    name: &str,
    field: &str,
    model: &CompiledModel,
    schedule: &InputSchedule,
) -> Result<Target, SweepError> {
    if let Some(rest) = name.strip_prefix("level:") {
        let (input, seg) = rest
            .rsplit_once(':')
            .ok_or_else(|| invalid(field, format!("`{name}`: expected level:<input>:<segment>")))?;
        let i = model
            .input_names
            .iter()
            .position(|n| n == input)
            .ok_or_else(|| SweepError::UnknownName {
                field: field.into(),
                kind: "input",
                name: input.into(),
                known: known(&model.input_names),
            })?;
        let s: usize = seg
            .parse()
            .ok()
            .filter(|&s| s < schedule.values().len())
            .ok_or_else(|| {
                invalid(
                    field,
                    format!(
                        "`{name}`: segment `{seg}` is not in 0..{} of the input schedule",
                        schedule.values().len()
                    ),
                )
            })?;
        return Ok(Target::Level {
            input: i,
            segment: s,
        });
    }
    if let Some(k) = name.strip_prefix("break:") {
        let b: usize = k
            .parse()
            .ok()
            .filter(|&b| b < schedule.breaks().len())
            .ok_or_else(|| {
                invalid(
                    field,
                    format!(
                        "`{name}`: break `{k}` is not in 0..{} of the input schedule",
                        schedule.breaks().len()
                    ),
                )
            })?;
        return Ok(Target::Break(b));
    }
    model
        .parameter_names
        .iter()
        .position(|n| n == name)
        .map(Target::Parameter)
        .ok_or_else(|| SweepError::UnknownName {
            field: field.into(),
            kind: "parameter",
            name: name.into(),
            known: known(&model.parameter_names),
        })
}

fn resolve_metric(text: &str, field: &str, model: &CompiledModel) -> Result<Metric, SweepError> {
    let (kind, name) = text.split_once(':').ok_or_else(|| {
        invalid(
            field,
            format!("`{text}`: expected final:<state>, min:<name>, max:<name> or integral:<name>"),
        )
    })?;
    let source = || -> Result<Source, SweepError> {
        if let Some(i) = model.state_names.iter().position(|n| n == name) {
            return Ok(Source::State(i));
        }
        if let Some(i) = model.output_names.iter().position(|n| n == name) {
            return Ok(Source::Output(i));
        }
        let mut all = model.state_names.clone();
        all.extend(model.output_names.iter().cloned());
        Err(SweepError::UnknownName {
            field: field.into(),
            kind: "state or output",
            name: name.into(),
            known: known(&all),
        })
    };
    match kind {
        "final" => match source()? {
            Source::State(i) => Ok(Metric::Final(Source::State(i))),
            Source::Output(i) => Ok(Metric::Final(Source::Output(i))),
        },
        "min" => Ok(Metric::Min(source()?)),
        "max" => Ok(Metric::Max(source()?)),
        "integral" => Ok(Metric::Integral(source()?)),
        _ => Err(SweepError::UnknownName {
            field: field.into(),
            kind: "metric kind",
            name: kind.into(),
            known: "final, min, max, integral".into(),
        }),
    }
}

/// Sample `k` of a state or output.
fn sample(traj: &Trajectory, s: Source, k: usize) -> f64 {
    match s {
        Source::State(i) => traj.x[k][i],
        Source::Output(i) => traj.outputs[i].1[k],
    }
}

/// Samples of a state or output, in time order (no copy: the metrics run once per run).
fn column(traj: &Trajectory, s: Source) -> impl ExactSizeIterator<Item = f64> + '_ {
    let n = match s {
        Source::State(_) => traj.x.len(),
        Source::Output(i) => traj.outputs[i].1.len(),
    };
    (0..n).map(move |k| sample(traj, s, k))
}

fn metric(traj: &Trajectory, m: Metric) -> f64 {
    match m {
        Metric::Final(s) => column(traj, s).last().unwrap_or(f64::NAN),
        Metric::Min(s) => column(traj, s).fold(f64::INFINITY, f64::min),
        Metric::Max(s) => column(traj, s).fold(f64::NEG_INFINITY, f64::max),
        Metric::Integral(s) => {
            let n = column(traj, s).len().min(traj.t.len());
            (1..n)
                .map(|k| {
                    let (t0, t1) = (traj.t[k - 1], traj.t[k]);
                    0.5 * (t1 - t0) * (sample(traj, s, k - 1) + sample(traj, s, k))
                })
                .sum()
        }
    }
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Run index in the full run list.
    pub run: usize,
    /// `None` on success, the one-line failure message otherwise.
    pub failure: Option<String>,
    /// The swept values.
    pub params: Vec<f64>,
    /// The metrics (empty on failure).
    pub metrics: Vec<f64>,
    /// Right-hand side evaluations, accepted and rejected steps.
    pub stats: [usize; 3],
    /// The full trajectory, for runs the spec's `trajectories` selects (timing zeroed, so rows
    /// compare equal across machines and thread counts); partial for a failed run.
    pub trajectory: Option<Box<Trajectory>>,
}

/// Runs `runs` (indices into `plan.points`) on `threads` threads, sharing `compiled`; `model`
/// (when given and constrained) makes each run's initial state consistent first. Rows come back in
/// the order of `runs`, identical for any thread count. `tick` is called after every run.
#[allow(dead_code)] // the binary calls `run_sweep_until`; tests and benches include this file
pub fn run_sweep(
    compiled: &CompiledModel,
    model: Option<&OdeModel>,
    plan: &Plan,
    runs: &[usize],
    threads: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Row>, SweepError> {
    let never = AtomicBool::new(false);
    let outputs = SweepOutputs::new(plan, compiled)?;
    run_sweep_until(compiled, model, plan, &outputs, runs, threads, tick, &never)
}

/// What a sweep evaluates of the model's outputs: those its metrics read, by a kernel of their
/// own (all of them when trajectories are kept, since those list every output; none when no
/// metric reads one), and the metrics re-indexed to that selection. Made once per sweep, before
/// the runs (it compiles).
pub struct SweepOutputs {
    selection: Option<OutputSelection>,
    metrics: Vec<Metric>,
    needed: bool,
}

impl SweepOutputs {
    /// The outputs `plan`'s metrics read, compiled for `compiled` (and their two-lane kernel too
    /// for a `lanes: 2` plan).
    pub fn new(plan: &Plan, compiled: &CompiledModel) -> Result<SweepOutputs, SweepError> {
        // The outputs the metrics read get a kernel of their own (unless trajectories are kept: those
        // list every output), and the metrics index that selection; no output read, none evaluated.
        let mut read: Vec<usize> = plan
            .metrics
            .iter()
            .filter_map(|m| match m.source() {
                Source::Output(k) => Some(k),
                Source::State(_) => None,
            })
            .collect();
        read.sort_unstable();
        read.dedup();
        let selection = if plan.keeps_trajectories() || read.is_empty() {
            None
        } else {
            let names: Vec<&str> = read
                .iter()
                .map(|&k| compiled.output_names[k].as_str())
                .collect();
            Some(
                compiled
                    .select_outputs(&names)
                    .map_err(|e| invalid("metrics", e.to_string()))?,
            )
        };
        let needs_outputs = !read.is_empty() || plan.keeps_trajectories();
        let metrics: Vec<Metric> = match &selection {
            None => plan.metrics.clone(),
            Some(_) => plan
                .metrics
                .iter()
                .map(|m| match m.source() {
                    Source::Output(k) => m.with_source(Source::Output(
                        read.binary_search(&k).expect("listed above"),
                    )),
                    Source::State(_) => *m,
                })
                .collect(),
        };
        if plan.lanes == 2
            && let Some(s) = &selection
        {
            s.kernel_x2().map_err(|e| invalid("lanes", e.to_string()))?;
        }
        Ok(SweepOutputs {
            selection,
            metrics,
            needed: needs_outputs,
        })
    }
}

/// [`run_sweep`] that stops starting runs once `stop` is set (Ctrl-C): the runs already finished
/// come back, in run order (a subset of `runs`, each row identical to an uninterrupted sweep's).
#[allow(clippy::too_many_arguments)]
pub fn run_sweep_until(
    compiled: &CompiledModel,
    model: Option<&OdeModel>,
    plan: &Plan,
    outputs: &SweepOutputs,
    runs: &[usize],
    threads: usize,
    tick: &(dyn Fn() + Sync),
    stop: &AtomicBool,
) -> Result<Vec<Row>, SweepError> {
    // Constrained models: each run's initial state is made consistent on the compiled constraint
    // kernels, inside the parallel loop.
    let constrained =
        model.is_some_and(|m| !m.holonomic.is_empty() || !m.velocity_constraints.is_empty());
    let scenarios: Vec<Scenario> = runs.iter().map(|&i| plan.scenario(compiled, i)).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| invalid("threads", e.to_string()))?;
    let opts = plan.options;
    let (selection, metrics) = (outputs.selection.as_ref(), &outputs.metrics[..]);
    let needs_outputs = outputs.needed;
    let simulator = || {
        let sim = Simulator::new(compiled);
        match selection {
            Some(s) => sim.with_output_selection(s),
            None => sim.with_outputs(needs_outputs),
        }
    };
    let pair_simulator = || {
        let sim = PairSimulator::new(compiled).expect("the two-lane kernel was compiled above");
        match selection {
            Some(s) => sim.with_output_selection(s),
            None => sim.with_outputs(needs_outputs),
        }
    };
    let constraint_parameters = compiled.constraint_parameters();
    let ready = Ready {
        compiled,
        constrained,
        constraint_parameters: &constraint_parameters,
    };
    let rows: Vec<Option<Row>> = if plan.lanes == 2 {
        // Make the two-lane kernel before the workers need it, so a compile error is reported once.
        compiled
            .rhs_x2()
            .map_err(|e| invalid("lanes", e.to_string()))?;
        // Partners are neighbours in parameter space (Z-order of the points), not in the run
        // list: similar runs take similar steps, so the shared step sequence wastes less.
        let order = pairing_order(&plan.points, runs);
        let runs: Vec<usize> = order.iter().map(|&k| runs[k]).collect();
        let scenarios: Vec<&Scenario> = order.iter().map(|&k| &scenarios[k]).collect();
        let paired: Vec<[Option<Row>; 2]> = pool.install(|| {
            runs.par_chunks(2)
                .zip(scenarios.par_chunks(2))
                .map_init(
                    || {
                        (
                            pair_simulator(),
                            [Trajectory::default(), Trajectory::default()],
                            InitCache::default(),
                        )
                    },
                    |(sim, [ta, tb], cache), (is, scs)| {
                        if stop.load(Ordering::Relaxed) {
                            return [None, None];
                        }
                        let mut alone = |i: usize, sc: &Scenario, cache: &mut InitCache| {
                            let r = ready
                                .prepare(sc, cache)
                                .map(|sc| sim.simulate_one_into(&sc, &opts, ta));
                            tick();
                            Some(finish(plan, metrics, i, r.map(|r| r.map(|()| &*ta))))
                        };
                        let ready_a = ready.prepare(scs[0], cache);
                        let ready_b = scs.get(1).map(|b| ready.prepare(b, cache));
                        match (is, ready_a, ready_b) {
                            (&[i, j], ready_a, Some(ready_b)) => match (ready_a, ready_b) {
                                (Ok(a), Ok(b)) => {
                                    let [ra, rb] = sim.simulate_into([&a, &b], &opts, [ta, tb]);
                                    tick();
                                    tick();
                                    [
                                        Some(finish(plan, metrics, i, Ok(ra.map(|()| &*ta)))),
                                        Some(finish(plan, metrics, j, Ok(rb.map(|()| &*tb)))),
                                    ]
                                }
                                _ => [alone(i, scs[0], cache), alone(j, scs[1], cache)],
                            },
                            _ => [alone(is[0], scs[0], cache), None],
                        }
                    },
                )
                .collect()
        });
        // back to run order (an odd list's last chunk has one run and a padding `None`)
        let mut rows = vec![None; runs.len()];
        for (&k, row) in order.iter().zip(paired.into_iter().flatten()) {
            rows[k] = row;
        }
        rows
    } else {
        pool.install(|| {
            runs.par_iter()
                .zip(scenarios.par_iter())
                .map_init(
                    || (simulator(), Trajectory::default(), InitCache::default()),
                    |(sim, out, cache), (&i, sc)| {
                        if stop.load(Ordering::Relaxed) {
                            return None;
                        }
                        let result = ready
                            .prepare(sc, cache)
                            .map(|sc| sim.simulate_into(&sc, &opts, out));
                        tick();
                        Some(finish(plan, metrics, i, result.map(|r| r.map(|()| &*out))))
                    },
                )
                .collect()
        })
    };
    Ok(rows.into_iter().flatten().collect())
}

/// The positions of `runs` in pairing order: sorted by the Z-order (Morton) key of their design
/// points, each coordinate scaled to the range it spans over these runs, so that consecutive
/// positions are close in parameter space. Ties keep run order; deterministic for a run list.
pub fn pairing_order(points: &[Vec<f64>], runs: &[usize]) -> Vec<usize> {
    let d = points.first().map_or(0, Vec::len);
    let bits = (63 / d.max(1)).clamp(1, 16) as u32;
    let dims = d.min(63);
    let span: Vec<(f64, f64)> = (0..dims)
        .map(|j| {
            runs.iter()
                .map(|&i| points[i][j])
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
        })
        .collect();
    let key = |i: usize| -> u64 {
        let q: Vec<u64> = span
            .iter()
            .enumerate()
            .map(|(j, &(lo, hi))| {
                let u = if hi > lo {
                    (points[i][j] - lo) / (hi - lo)
                } else {
                    0.0
                };
                (u * f64::from((1u32 << bits) - 1)).round() as u64
            })
            .collect();
        let mut k = 0u64;
        for b in (0..bits).rev() {
            for qj in &q {
                k = (k << 1) | ((qj >> b) & 1);
            }
        }
        k
    };
    let mut order: Vec<(u64, usize)> = runs.iter().enumerate().map(|(k, &i)| (key(i), k)).collect();
    order.sort_unstable();
    order.into_iter().map(|(_, k)| k).collect()
}

/// What makes a run ready to start.
#[derive(Clone, Copy)]
struct Ready<'m> {
    compiled: &'m CompiledModel,
    /// Each run's initial state is made consistent with the constraints first.
    constrained: bool,
    /// The parameters the constraints read (`CompiledModel::constraint_parameters`).
    constraint_parameters: &'m [usize],
}

/// A worker's last consistent initial state and the constraint parameters it was solved at:
/// the next run with the same values reuses it (the solve depends on nothing else), so a sweep
/// over parameters the constraints do not read solves them once per thread.
#[derive(Default)]
struct InitCache {
    key: Vec<f64>,
    x0: Option<Vec<f64>>,
}

impl Ready<'_> {
    /// A run made ready: its scenario with a consistent initial state (constrained models) and
    /// a checked schedule, or why it cannot start.
    fn prepare<'s>(
        &self,
        sc: &'s Scenario,
        cache: &mut InitCache,
    ) -> Result<Cow<'s, Scenario>, String> {
        let compiled = self.compiled;
        let mut sc = Cow::Borrowed(sc);
        if self.constrained {
            let p = sc
                .parameter_values
                .as_ref()
                .and_then(sinew::Values::as_vector)
                .unwrap_or(&compiled.parameter_values);
            let key = self.constraint_parameters.iter().map(|&k| p[k]);
            let x0 = match &cache.x0 {
                Some(x0) if cache.key.iter().copied().eq(key.clone()) => x0.clone(),
                _ => {
                    let x0 = compiled
                        .consistent_state(&compiled.initial_state, p, InitOptions::default())
                        .map_err(|e| format!("initial state: {e}"))?;
                    cache.key.clear();
                    cache.key.extend(key);
                    cache.x0 = Some(x0.clone());
                    x0
                }
            };
            sc.to_mut().initial_state = Some(x0.into());
        }
        if let Some(s) = &sc.input_schedule {
            s.validate(&compiled.input_names)
                .map_err(|e| Error::from(e).to_string())?;
        }
        Ok(sc)
    }
}

/// The row of run `i` from its outcome: not started (`Err(message)`), or simulated (the
/// trajectory is copied only for a run whose trajectory is kept).
fn finish(
    plan: &Plan,
    metrics: &[Metric],
    i: usize,
    outcome: Result<Result<&Trajectory, Error>, String>,
) -> Row {
    let mut row = Row {
        run: i,
        failure: None,
        params: plan.points[i].clone(),
        metrics: Vec::new(),
        stats: [0; 3],
        trajectory: None,
    };
    let keep = |t: Trajectory| {
        Some(Box::new(Trajectory {
            timing: Default::default(),
            ..t
        }))
    };
    match outcome {
        Err(message) => row.failure = Some(message),
        Ok(Ok(traj)) => {
            row.metrics = metrics.iter().map(|&m| metric(traj, m)).collect();
            row.stats = stats(traj);
            if plan.keeps_trajectory(i) {
                row.trajectory = keep(traj.clone());
            }
        }
        Ok(Err(e)) => {
            row.failure = Some(e.to_string());
            if let Error::Integration { partial, .. } = e {
                row.stats = stats(&partial);
                if plan.keeps_trajectory(i) {
                    row.trajectory = keep(*partial);
                }
            }
        }
    }
    if let Some(m) = &mut row.failure {
        *m = m.replace(['\n', '\r'], " ");
    }
    row
}

fn stats(t: &Trajectory) -> [usize; 3] {
    [t.stats.nfev, t.stats.naccept, t.stats.nreject]
}

/// The CSV header: `run,status,message,<params>,<metrics>,nfev,naccept,nreject`.
pub fn header(plan: &Plan) -> String {
    let mut cols = vec!["run".to_string(), "status".into(), "message".into()];
    cols.extend(plan.parameter_names.iter().map(|n| quote(n)));
    cols.extend(plan.metric_names.iter().map(|n| quote(n)));
    cols.extend(["nfev".into(), "naccept".into(), "nreject".into()]);
    cols.join(",")
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One CSV line (no newline) for `row`; floats in shortest round-trip form.
pub fn format_row(row: &Row, n_metrics: usize) -> String {
    let mut s = String::new();
    let (status, msg) = match &row.failure {
        None => ("ok", String::new()),
        Some(m) => ("failed", quote(m)),
    };
    let _ = write!(s, "{},{status},{msg}", row.run);
    for v in &row.params {
        let _ = write!(s, ",{v:?}");
    }
    for k in 0..n_metrics {
        match row.metrics.get(k) {
            Some(v) => {
                let _ = write!(s, ",{v:?}");
            }
            None => s.push(','),
        }
    }
    for v in row.stats {
        let _ = write!(s, ",{v}");
    }
    s
}

/// The whole CSV document for `rows`.
pub fn to_csv(plan: &Plan, rows: &[Row]) -> String {
    let mut out = header(plan);
    out.push('\n');
    for r in rows {
        out.push_str(&format_row(r, plan.metric_names.len()));
        out.push('\n');
    }
    out
}

/// Splits one CSV line into fields (RFC 4180 quoting, no embedded newlines).
pub fn split_csv(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        let cur = fields.last_mut().expect("never empty");
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            _ => cur.push(c),
        }
    }
    fields
}

/// Merges shard CSVs (`(file name, contents)`): same header everywhere, every run index exactly
/// once, indices `0..N` with none missing (`expect`: the total N when known, else the largest
/// index plus one). Returns the merged document in run order.
pub fn merge(shards: &[(String, String)], expect: Option<usize>) -> Result<String, SweepError> {
    let merr = |file: &str, message: String| SweepError::Merge {
        file: file.into(),
        message,
    };
    let mut header: Option<(String, &str)> = None;
    let mut rows: BTreeMap<usize, (String, &str)> = BTreeMap::new();
    for (file, text) in shards {
        let mut lines = text.lines();
        let h = lines
            .next()
            .ok_or_else(|| merr(file, "empty file (no header)".into()))?;
        if !h.starts_with("run,status,message") {
            return Err(merr(
                file,
                "not a sweep CSV (header does not start with run,status,message)".into(),
            ));
        }
        match &header {
            None => header = Some((h.to_string(), file)),
            Some((h0, f0)) if h0 != h => {
                return Err(merr(file, format!("header differs from {f0}'s")));
            }
            _ => {}
        }
        for (ln, line) in lines.enumerate() {
            if line.is_empty() {
                continue;
            }
            let first = split_csv(line).into_iter().next().unwrap_or_default();
            let run: usize = first.parse().map_err(|_| {
                merr(
                    file,
                    format!("line {}: run index `{first}` is not a number", ln + 2),
                )
            })?;
            if let Some((_, prev)) = rows.insert(run, (line.to_string(), file)) {
                return Err(merr(
                    file,
                    format!("run {run} is duplicated (also in {prev})"),
                ));
            }
        }
    }
    let (h, _) = header.ok_or_else(|| merr("shards", "no shard files given".into()))?;
    let total = expect.unwrap_or_else(|| rows.keys().next_back().map_or(0, |&m| m + 1));
    if let Some(missing) = (0..total).find(|i| !rows.contains_key(i)) {
        return Err(merr(
            "shards",
            format!("run {missing} is missing (expected runs 0..{total})"),
        ));
    }
    if let Some(&extra) = rows.keys().find(|&&i| i >= total) {
        return Err(merr(
            "shards",
            format!("run {extra} is beyond the expected {total} runs"),
        ));
    }
    let mut out = h;
    out.push('\n');
    for (line, _) in rows.values() {
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}
