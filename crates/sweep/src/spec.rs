//! The sweep spec: what to sweep, how to sample it, how to integrate and what to measure. Read
//! from JSON ([`Spec::parse`]) or built in code; checked against a model by
//! [`Plan::new`](crate::Plan::new).

use std::collections::BTreeMap;

use serde::Deserialize;
use sinew::ode::Method;

use crate::error::{SweepError, invalid};
use crate::keys;

/// One swept quantity and its range.
#[derive(Debug, Clone, PartialEq, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Deserialize)]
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

/// Values of a model's states or parameters: a full vector, or some of them by name (the others
/// keep the model's defaults).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Values {
    /// One value per state (parameter), in the model's order.
    Vector(Vec<f64>),
    /// Values by name.
    ByName(BTreeMap<String, f64>),
}

impl From<Vec<f64>> for Values {
    fn from(v: Vec<f64>) -> Values {
        Values::Vector(v)
    }
}

/// A piecewise-constant input schedule as the spec writes it (`sinew::InputSchedule`'s JSON).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleSpec {
    /// Always `piecewise_constant`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Break times, strictly increasing.
    #[serde(default)]
    pub breaks: Vec<f64>,
    /// One input vector per segment (`breaks.len() + 1`).
    pub values: Vec<Vec<f64>>,
}

/// The sweep spec (JSON).
#[derive(Debug, Clone, PartialEq, Deserialize)]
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
    pub input_schedule: Option<ScheduleSpec>,
    /// Initial state of every run (default: the model's), as a vector or by name.
    #[serde(default)]
    pub initial_state: Option<Values>,
    /// Values of the parameters that are not swept (default: the model's), as a vector or by name.
    #[serde(default)]
    pub parameter_values: Option<Values>,
    /// Make each run's initial state consistent with the model's constraints at its parameters
    /// (Newton on the dependent coordinates and speeds). Without it, a state that violates a
    /// constraint by more than `constraint_tolerance` stops the sweep before its first run.
    #[serde(default)]
    pub make_consistent: bool,
    /// Largest constraint residual an initial state may have without `make_consistent`
    /// (absolute; default [`CONSTRAINT_TOLERANCE`]).
    #[serde(default)]
    pub constraint_tolerance: Option<f64>,
    /// `dopri5` (default), `tsit5`, `dop853`, `radau5`, `rodas5p` or `bdf`.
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
    /// `final:<state|output>`, `min:<…>`, `max:<…>`, `integral:<…>`.
    pub metrics: Vec<String>,
    /// Which runs also keep their full trajectory.
    #[serde(default)]
    pub trajectories: Option<TrajectorySubset>,
    /// `1` (default): one run per integration; `2`: runs integrated in pairs on the two-lane
    /// (`f64x2`) kernel, partners neighbours in parameter space
    /// ([`pairing_order`](crate::pairing_order); explicit methods only; see
    /// `sinew::PairSimulator`).
    #[serde(default)]
    pub lanes: Option<usize>,
}

/// The default of [`Spec::constraint_tolerance`]: 1e-8 (absolute: metres for holonomic constraints
/// of lengths, metres per second for velocity constraints). A state exported from a solver that
/// converged (SymPy's `fsolve`, `sinew init`) is consistent to ~1e-12, far below it; a guess is off
/// by millimetres or more, far above it.
pub const CONSTRAINT_TOLERANCE: f64 = 1e-8;

/// A subset of runs whose full trajectories are kept: the listed run indices and every `every`-th
/// run (run 0, `every`, `2·every`, …).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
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
    /// Parses a spec document. Unknown keys are an error naming the nearest valid key; other
    /// errors name the line and column.
    pub fn parse(text: &str) -> Result<Spec, SweepError> {
        let parse = |e: serde_json::Error| SweepError::Parse {
            message: e.to_string(),
        };
        let doc: serde_json::Value = serde_json::from_str(text).map_err(parse)?;
        keys::check(&doc)?;
        serde_json::from_str(text).map_err(parse)
    }

    /// A spec from an already parsed JSON value (a Python dict, say), checked as [`Spec::parse`]
    /// checks text.
    pub fn from_value(doc: serde_json::Value) -> Result<Spec, SweepError> {
        keys::check(&doc)?;
        serde_json::from_value(doc).map_err(|e| SweepError::Parse {
            message: e.to_string(),
        })
    }

    /// The integration method the spec asks for.
    pub fn method(&self) -> Result<Method, SweepError> {
        parse_method(self.method.as_deref().unwrap_or("dopri5"))
    }
}

/// A method by its name (case-insensitive).
pub fn parse_method(name: &str) -> Result<Method, SweepError> {
    Method::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        invalid(
            "method",
            format!("unknown method `{name}` ({})", known.join(", ")),
        )
    })
}
