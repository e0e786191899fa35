//! The plan: a spec checked against a compiled model, every name resolved (swept quantities,
//! metrics, named initial state and parameter values), the run list built and the integrator
//! options set. No run starts before a plan exists.

use sinew::{CompiledModel, InputSchedule, Scenario, SimOptions};

use crate::design::design_points;
use crate::error::{SweepError, invalid, known};
use crate::metric::{self, Metric};
use crate::spec::{CONSTRAINT_TOLERANCE, ScheduleSpec, Spec, TrajectorySubset, Values};

/// Where a swept value goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Target {
    Parameter(usize),
    Level { input: usize, segment: usize },
    Break(usize),
}

/// A validated spec against a compiled model: every name resolved, ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Swept names, in column order.
    pub parameter_names: Vec<String>,
    /// Metric names, in column order.
    pub metric_names: Vec<String>,
    /// The design's points (all runs, before sharding): `points[i][j]` is swept quantity `j` of
    /// run `i`.
    pub points: Vec<Vec<f64>>,
    pub(crate) targets: Vec<Target>,
    pub(crate) metrics: Vec<Metric>,
    t_span: [f64; 2],
    t_eval: Option<Vec<f64>>,
    breaks: Vec<f64>,
    levels: Vec<Vec<f64>>,
    parameter_values: Vec<f64>,
    initial_state: Vec<f64>,
    pub(crate) make_consistent: bool,
    pub(crate) constraint_tolerance: f64,
    pub(crate) options: SimOptions,
    keep: Option<TrajectorySubset>,
    pub(crate) lanes: usize,
}

impl Plan {
    /// Resolves every name of `spec` against `model` and builds the run list.
    pub fn new(spec: &Spec, model: &CompiledModel) -> Result<Plan, SweepError> {
        let points = design_points(spec)?;
        let [t0, t1] = spec.t_span;
        if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
            return Err(invalid(
                "t_span",
                format!("[{t0}, {t1}] must be finite and increasing"),
            ));
        }
        let t_eval = sample_times(spec)?;
        let (breaks, levels) = schedule(spec.input_schedule.as_ref(), model.n_inputs())?;
        let mut targets = Vec::new();
        for (j, r) in spec.parameters.iter().enumerate() {
            let field = format!("parameters[{j}].name");
            targets.push(resolve_target(&r.name, &field, model, &breaks, &levels)?);
            if let Some(k) = spec.parameters[..j].iter().position(|q| q.name == r.name) {
                return Err(invalid(
                    field,
                    format!("`{}` is already swept in parameters[{k}]", r.name),
                ));
            }
        }
        let mut metrics = Vec::new();
        for (i, m) in spec.metrics.iter().enumerate() {
            metrics.push(metric::resolve(m, &format!("metrics[{i}]"), model)?);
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
                "2 lanes need an explicit method (dopri5, tsit5 or dop853)",
            ));
        }
        let constraint_tolerance = spec.constraint_tolerance.unwrap_or(CONSTRAINT_TOLERANCE);
        if !(constraint_tolerance.is_finite() && constraint_tolerance > 0.0) {
            return Err(invalid(
                "constraint_tolerance",
                format!("must be positive and finite, got {constraint_tolerance}"),
            ));
        }
        let initial_state = values(
            spec.initial_state.as_ref(),
            "initial_state",
            "state",
            &model.state_names,
            &model.initial_state,
        )?;
        let parameter_values = values(
            spec.parameter_values.as_ref(),
            "parameter_values",
            "parameter",
            &model.parameter_names,
            &model.parameter_values,
        )?;
        Ok(Plan {
            keep: spec.trajectories.clone(),
            lanes,
            parameter_names: spec.parameters.iter().map(|r| r.name.clone()).collect(),
            metric_names: spec.metrics.clone(),
            points,
            targets,
            metrics,
            t_span: spec.t_span,
            t_eval,
            breaks,
            levels,
            parameter_values,
            initial_state,
            make_consistent: spec.make_consistent,
            constraint_tolerance,
            options,
        })
    }

    /// Number of runs in the design.
    pub fn n_runs(&self) -> usize {
        self.points.len()
    }

    /// The integrator options of every run.
    pub fn options(&self) -> &SimOptions {
        &self.options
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

    /// The initial state every run starts from (before it is made consistent, when the spec asks
    /// for that).
    pub fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    /// Value of parameter `k` in run `i`.
    pub fn parameter(&self, i: usize, k: usize) -> f64 {
        self.targets
            .iter()
            .position(|t| *t == Target::Parameter(k))
            .map_or(self.parameter_values[k], |j| self.points[i][j])
    }

    /// All parameter values of run `i`.
    pub fn parameters(&self, i: usize) -> Vec<f64> {
        let mut p = self.parameter_values.clone();
        for (t, &v) in self.targets.iter().zip(&self.points[i]) {
            if let Target::Parameter(k) = *t {
                p[k] = v;
            }
        }
        p
    }

    /// The input schedule's break times and levels in run `i`.
    fn schedule_of(&self, i: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
        let (mut breaks, mut levels) = (self.breaks.clone(), self.levels.clone());
        for (t, &v) in self.targets.iter().zip(&self.points[i]) {
            match *t {
                Target::Level { input, segment } => levels[segment][input] = v,
                Target::Break(k) => breaks[k] = v,
                Target::Parameter(_) => {}
            }
        }
        (breaks, levels)
    }

    /// Why run `i`'s swept break times make an unusable schedule (out of order), if they do.
    pub(crate) fn schedule_problem(&self, i: usize) -> Option<String> {
        if !self.targets.iter().any(|t| matches!(t, Target::Break(_))) {
            return None;
        }
        let (breaks, _) = self.schedule_of(i);
        breaks.windows(2).position(|w| w[0] >= w[1]).map(|k| {
            format!(
                "input_schedule.breaks[{}] = {:?} is not after breaks[{k}] = {:?}",
                k + 1,
                breaks[k + 1],
                breaks[k]
            )
        })
    }

    /// The scenario of run `i`: its parameter values and input schedule, the plan's initial state
    /// (before it is made consistent, when the spec asks for that).
    // `.into()`: the scenario's value fields take vectors or values by name.
    #[allow(clippy::useless_conversion)]
    pub fn scenario(&self, i: usize) -> Scenario {
        let (breaks, levels) = self.schedule_of(i);
        Scenario {
            t_span: Some(self.t_span),
            t_eval: self.t_eval.clone(),
            initial_state: Some(self.initial_state.clone().into()),
            parameter_values: Some(self.parameters(i).into()),
            input_schedule: Some(InputSchedule::piecewise_constant(breaks, levels)),
            ..Default::default()
        }
    }

    /// The run indices of shard `k` of `n` (index `i` belongs to shard `i % n`).
    pub fn shard(&self, k: usize, n: usize) -> Vec<usize> {
        (0..self.points.len()).filter(|i| i % n == k).collect()
    }
}

/// The sample times of `spec`: `t_eval`, or `n_samples` evenly spaced, or none (every step).
fn sample_times(spec: &Spec) -> Result<Option<Vec<f64>>, SweepError> {
    let [t0, t1] = spec.t_span;
    match (&spec.t_eval, spec.n_samples) {
        (Some(_), Some(_)) => Err(invalid("n_samples", "give t_eval or n_samples, not both")),
        (Some(te), None) => {
            if te.iter().any(|&t| !(t >= t0 && t <= t1)) || te.windows(2).any(|w| w[1] < w[0]) {
                return Err(invalid("t_eval", "must be nondecreasing and inside t_span"));
            }
            Ok(Some(te.clone()))
        }
        (None, Some(n)) => {
            if n < 2 {
                return Err(invalid("n_samples", format!("must be at least 2, got {n}")));
            }
            Ok(Some(
                (0..n)
                    .map(|i| {
                        if i == n - 1 {
                            t1
                        } else {
                            t0 + (t1 - t0) * i as f64 / (n - 1) as f64
                        }
                    })
                    .collect(),
            ))
        }
        (None, None) => Ok(None),
    }
}

/// The schedule's breaks and levels (all inputs zero when the spec gives none), checked: type,
/// finite and strictly increasing breaks, one vector of `m` finite values per segment.
fn schedule(s: Option<&ScheduleSpec>, m: usize) -> Result<(Vec<f64>, Vec<Vec<f64>>), SweepError> {
    let Some(s) = s else {
        return Ok((Vec::new(), vec![vec![0.0; m]]));
    };
    if s.kind != "piecewise_constant" {
        return Err(invalid(
            "input_schedule.type",
            format!(
                "unknown schedule type `{}`: expected `piecewise_constant`",
                s.kind
            ),
        ));
    }
    if let Some(k) = s.breaks.iter().position(|b| !b.is_finite()) {
        return Err(invalid(format!("input_schedule.breaks[{k}]"), "not finite"));
    }
    if let Some(k) = s.breaks.windows(2).position(|w| w[0] >= w[1]) {
        return Err(invalid(
            format!("input_schedule.breaks[{}]", k + 1),
            "breaks must be strictly increasing",
        ));
    }
    if s.values.len() != s.breaks.len() + 1 {
        return Err(invalid(
            "input_schedule.values",
            format!(
                "expected {} input vectors (one more than breaks), found {}",
                s.breaks.len() + 1,
                s.values.len()
            ),
        ));
    }
    for (k, v) in s.values.iter().enumerate() {
        if v.len() != m {
            return Err(invalid(
                format!("input_schedule.values[{k}]"),
                format!(
                    "expected {m} entries (the model's inputs), found {}",
                    v.len()
                ),
            ));
        }
        if let Some(j) = v.iter().position(|x| !x.is_finite()) {
            return Err(invalid(
                format!("input_schedule.values[{k}][{j}]"),
                "not finite",
            ));
        }
    }
    Ok((s.breaks.clone(), s.values.clone()))
}

/// The model's `defaults` with the spec's `given` values (a full vector, or some by name) over
/// them; `field` names the spec's key, `kind` what the names are.
fn values(
    given: Option<&Values>,
    field: &str,
    kind: &'static str,
    names: &[String],
    defaults: &[f64],
) -> Result<Vec<f64>, SweepError> {
    let mut out = defaults.to_vec();
    match given {
        None => {}
        Some(Values::Vector(v)) => {
            if v.len() != names.len() {
                return Err(invalid(
                    field,
                    format!(
                        "expected {} values (one per {kind}: {}), found {}",
                        names.len(),
                        known(names),
                        v.len()
                    ),
                ));
            }
            out.clone_from(v);
        }
        Some(Values::ByName(map)) => {
            for (name, &v) in map {
                let k = names.iter().position(|n| n == name).ok_or_else(|| {
                    SweepError::UnknownName {
                        field: field.into(),
                        kind,
                        name: name.clone(),
                        known: known(names),
                    }
                })?;
                out[k] = v;
            }
        }
    }
    if let Some(k) = out.iter().position(|v| !v.is_finite()) {
        return Err(invalid(
            format!("{field}.{}", names[k]),
            format!("{} is not finite", out[k]),
        ));
    }
    Ok(out)
}

/// The target of the swept name `name` (in the spec's `field`).
fn resolve_target(
    name: &str,
    field: &str,
    model: &CompiledModel,
    breaks: &[f64],
    levels: &[Vec<f64>],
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
            .filter(|&s| s < levels.len())
            .ok_or_else(|| {
                invalid(
                    field,
                    format!(
                        "`{name}`: segment `{seg}` is not in 0..{} of the input schedule",
                        levels.len()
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
            .filter(|&b| b < breaks.len())
            .ok_or_else(|| {
                invalid(
                    field,
                    format!(
                        "`{name}`: break `{k}` is not in 0..{} of the input schedule",
                        breaks.len()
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
