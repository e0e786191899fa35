//! Scenarios: what to simulate — the time span, the samples, the initial state, the parameter
//! values and the input schedule — with values given by name or as full vectors, checked once
//! against a model's names, with one error type.
//!
//! ```
//! use sinew::{InputSchedule, Scenario, Values};
//! let scenario = Scenario {
//!     t_span: Some([0.0, 3.0]),
//!     parameter_values: Some(Values::named([("k", 5.0)])),  // the rest keep the model's defaults
//!     initial_state: Some(Values::named([("q1", 0.087)])),
//!     input_schedule: Some(InputSchedule::piecewise_constant(
//!         vec![0.5, 1.5],
//!         vec![vec![0.0, 0.0], vec![0.8, 0.0], vec![0.0, 0.0]],
//!     )),
//!     make_consistent: true,  // solve the dependent coordinates and speeds, as `sinew init` does
//!     ..Scenario::default()
//! };
//! assert_eq!(scenario.input_schedule.as_ref().unwrap().value_at(1.0), &[0.8, 0.0]);
//! ```
//!
//! A missing field means the model's default (the inputs: zero). The file reader
//! ([`crate::import::load_scenario`]) maps JSON onto this type and nothing else; a simulator
//! resolves it against the model ([`Scenario::validate`] names every problem it finds first).

use std::borrow::Cow;

use crate::names::{did_you_mean, nearest};

/// Values for the states or the parameters: a full vector in the model's order, or some of them by
/// name (the others keep the model's defaults).
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// One value per state (or parameter), in the model's order. The fast path: a simulator reads
    /// it in place.
    Vector(Vec<f64>),
    /// `(name, value)` pairs, in any order; each name at most once.
    Named(Vec<(String, f64)>),
}

impl Values {
    /// Values by name.
    pub fn named<S: Into<String>>(pairs: impl IntoIterator<Item = (S, f64)>) -> Values {
        Values::Named(pairs.into_iter().map(|(k, v)| (k.into(), v)).collect())
    }

    /// The full vector, if given as one.
    pub fn as_vector(&self) -> Option<&[f64]> {
        match self {
            Values::Vector(v) => Some(v),
            Values::Named(_) => None,
        }
    }

    /// The values in the model's order: `defaults` with the named entries replaced (a vector is
    /// borrowed as it is). Errors name the field, the entry and the nearest valid name.
    pub fn resolve<'s>(
        &'s self,
        field: Field,
        names: &[String],
        defaults: &'s [f64],
    ) -> Result<Cow<'s, [f64]>, ScenarioError> {
        let v = match self {
            Values::Vector(v) => Cow::Borrowed(v.as_slice()),
            Values::Named(pairs) => {
                let mut out = defaults.to_vec();
                for (k, (name, value)) in pairs.iter().enumerate() {
                    let Some(i) = names.iter().position(|n| n == name) else {
                        return Err(ScenarioError::UnknownName {
                            field,
                            name: name.clone(),
                            suggestion: nearest(name, names.iter().map(String::as_str))
                                .map(str::to_owned),
                        });
                    };
                    if pairs[..k].iter().any(|(n, _)| n == name) {
                        return Err(ScenarioError::DuplicateName {
                            field,
                            name: name.clone(),
                        });
                    }
                    out[i] = *value;
                }
                Cow::Owned(out)
            }
        };
        check_vector(field, &v, names)?;
        Ok(v)
    }
}

impl From<Vec<f64>> for Values {
    fn from(v: Vec<f64>) -> Values {
        Values::Vector(v)
    }
}

impl From<&[f64]> for Values {
    fn from(v: &[f64]) -> Values {
        Values::Vector(v.to_vec())
    }
}

/// Which of a scenario's vectors an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `initial_state` (one value per state).
    InitialState,
    /// `parameter_values` (one value per parameter).
    ParameterValues,
}

impl Field {
    /// The field's name in a scenario file.
    pub fn key(self) -> &'static str {
        match self {
            Field::InitialState => "initial_state",
            Field::ParameterValues => "parameter_values",
        }
    }

    /// What one entry is: "states" or "parameters".
    fn entries(self) -> &'static str {
        match self {
            Field::InitialState => "states",
            Field::ParameterValues => "parameters",
        }
    }
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// The inputs `r(t)` of a run.
#[derive(Debug, PartialEq)]
pub enum InputSchedule {
    /// Inputs held constant between breaks: `r(t) = values[0]` for `t < breaks[0]`, `values[i]`
    /// for `breaks[i-1] <= t < breaks[i]`, and the last vector for `t >= breaks[K-1]`. The breaks
    /// are the integrator's stop times, so no step straddles a jump.
    PiecewiseConstant {
        /// Break times `b0 < b1 < ... < b(K-1)`.
        breaks: Vec<f64>,
        /// `K + 1` input vectors, each with one value per input.
        values: Vec<Vec<f64>>,
    },
}

impl InputSchedule {
    /// Inputs constant in time.
    pub fn constant(r: Vec<f64>) -> InputSchedule {
        Self::piecewise_constant(Vec::new(), vec![r])
    }

    /// Inputs `values[i]` between the break times `breaks` (see
    /// [`InputSchedule::PiecewiseConstant`]); checked by [`InputSchedule::validate`].
    pub fn piecewise_constant(breaks: Vec<f64>, values: Vec<Vec<f64>>) -> InputSchedule {
        InputSchedule::PiecewiseConstant { breaks, values }
    }

    /// The break times.
    pub fn breaks(&self) -> &[f64] {
        match self {
            InputSchedule::PiecewiseConstant { breaks, .. } => breaks,
        }
    }

    /// The input vectors, one per segment.
    pub fn values(&self) -> &[Vec<f64>] {
        match self {
            InputSchedule::PiecewiseConstant { values, .. } => values,
        }
    }

    /// The break times, to change in place (a sweep over a break time).
    pub fn breaks_mut(&mut self) -> &mut Vec<f64> {
        match self {
            InputSchedule::PiecewiseConstant { breaks, .. } => breaks,
        }
    }

    /// The input vectors, to change in place (a sweep over an input level).
    pub fn values_mut(&mut self) -> &mut Vec<Vec<f64>> {
        match self {
            InputSchedule::PiecewiseConstant { values, .. } => values,
        }
    }

    /// Index of the constant segment that holds at `t` (number of breaks `<= t`).
    pub fn segment(&self, t: f64) -> usize {
        self.breaks().partition_point(|&b| b <= t)
    }

    /// The inputs at `t` (a validated schedule always has a vector there).
    pub fn value_at(&self, t: f64) -> &[f64] {
        let values = self.values();
        let i = self.segment(t).min(values.len().saturating_sub(1));
        values.get(i).map_or(&[], Vec::as_slice)
    }

    /// Checks the break order and that every vector has one finite value per input (`inputs`
    /// names them).
    pub fn validate(&self, inputs: &[String]) -> Result<(), ScenarioError> {
        let (breaks, values) = (self.breaks(), self.values());
        if let Some(i) = breaks.iter().position(|x| !x.is_finite()) {
            return Err(ScenarioError::Schedule {
                at: format!("breaks[{i}]"),
                problem: format!("{:e} is not finite", breaks[i]),
            });
        }
        if let Some(i) = breaks.windows(2).position(|w| w[0] >= w[1]) {
            return Err(ScenarioError::Schedule {
                at: format!("breaks[{}]", i + 1),
                problem: format!(
                    "breaks must be strictly increasing ({} follows {})",
                    breaks[i + 1],
                    breaks[i]
                ),
            });
        }
        if values.len() != breaks.len() + 1 {
            return Err(ScenarioError::Schedule {
                at: "values".into(),
                problem: format!(
                    "{} breaks need {} input vectors, found {}",
                    breaks.len(),
                    breaks.len() + 1,
                    values.len()
                ),
            });
        }
        for (i, v) in values.iter().enumerate() {
            if v.len() != inputs.len() {
                return Err(ScenarioError::Schedule {
                    at: format!("values[{i}]"),
                    problem: format!(
                        "{} entries, the model has {} inputs ({})",
                        v.len(),
                        inputs.len(),
                        list(inputs)
                    ),
                });
            }
            if let Some(j) = v.iter().position(|x| !x.is_finite()) {
                return Err(ScenarioError::Schedule {
                    at: format!("values[{i}][{j}]"),
                    problem: format!("input `{}` = {:e} is not finite", inputs[j], v[j]),
                });
            }
        }
        Ok(())
    }
}

impl Clone for InputSchedule {
    fn clone(&self) -> Self {
        Self::piecewise_constant(self.breaks().to_vec(), self.values().to_vec())
    }

    /// Field by field, reusing this schedule's buffers (no allocation when the shapes match: a
    /// simulator taking each run's schedule).
    fn clone_from(&mut self, source: &Self) {
        let breaks = self.breaks_mut();
        breaks.clear();
        breaks.extend_from_slice(source.breaks());
        let values = self.values_mut();
        values.truncate(source.values().len());
        for (d, s) in values.iter_mut().zip(source.values()) {
            d.clone_from(s);
        }
        let have = values.len();
        values.extend(source.values()[have..].iter().cloned());
    }
}

/// A simulation: interval, sample times, initial state, parameters and inputs. Every field is
/// optional (see the module docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scenario {
    /// Scenario name (plot titles, file names).
    pub name: Option<String>,
    /// `[t0, t1]`, with `t0 < t1`.
    pub t_span: Option<[f64; 2]>,
    /// Sample times, nondecreasing, inside `t_span`; without them, every accepted step is a sample.
    pub t_eval: Option<Vec<f64>>,
    /// The initial state (all of it, or some states by name).
    pub initial_state: Option<Values>,
    /// Parameter values (all of them, or some by name).
    pub parameter_values: Option<Values>,
    /// The inputs `r(t)`.
    pub input_schedule: Option<InputSchedule>,
    /// Make the initial state consistent with the model's constraints before integrating
    /// (Newton on the dependent coordinates, then the dependent speeds, as `sinew init`). Without
    /// it, a state that violates a constraint by more than [`SimOptions::constraint_tol`] is an
    /// error that names the constraint.
    ///
    /// [`SimOptions::constraint_tol`]: crate::SimOptions::constraint_tol
    pub make_consistent: bool,
}

/// The initial state and the parameter values of a scenario, in the model's order.
pub type StateAndParameters<'s> = (Cow<'s, [f64]>, Cow<'s, [f64]>);

/// What a scenario is resolved against: a model's names and defaults.
#[derive(Debug, Clone, Copy)]
pub struct Signature<'m> {
    /// State names, in order.
    pub state_names: &'m [String],
    /// Input names.
    pub input_names: &'m [String],
    /// Parameter names.
    pub parameter_names: &'m [String],
    /// The default initial state.
    pub initial_state: &'m [f64],
    /// The default parameter values.
    pub parameter_values: &'m [f64],
}

/// The values a scenario resolves to: every field filled in from the model's defaults, checked.
/// Borrowed where the scenario gives full vectors (resolving such a scenario allocates nothing).
#[derive(Debug, Clone)]
pub struct Resolved<'s> {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// The initial state, one value per state.
    pub x0: Cow<'s, [f64]>,
    /// The parameter values.
    pub p: Cow<'s, [f64]>,
    /// The inputs (the zero schedule if the scenario gives none).
    pub schedule: &'s InputSchedule,
    /// The sample times, if given.
    pub t_eval: Option<&'s [f64]>,
}

impl Scenario {
    /// The scenario over `[t0, t1]` with the model's defaults.
    pub fn span(t0: f64, t1: f64) -> Scenario {
        Scenario {
            t_span: Some([t0, t1]),
            ..Scenario::default()
        }
    }

    /// Checks everything against the model `sig` describes: the time span and the samples if
    /// given (a scenario without a span is valid: `sinew init` needs none), the values (lengths,
    /// names, finiteness) and the schedule.
    pub fn validate(&self, sig: &Signature<'_>) -> Result<(), ScenarioError> {
        if let Some([t0, t1]) = self.t_span {
            check_span(t0, t1)?;
        }
        self.samples(self.t_span)?;
        self.values(sig)?;
        if let Some(s) = &self.input_schedule {
            s.validate(sig.input_names)?;
        }
        Ok(())
    }

    /// The initial state and the parameter values in the model's order: the model's defaults
    /// where the scenario gives none, by-name entries filled in, all checked.
    pub fn values<'s>(
        &'s self,
        sig: &Signature<'s>,
    ) -> Result<StateAndParameters<'s>, ScenarioError> {
        let values = |v: &'s Option<Values>, field, names, defaults: &'s [f64]| match v {
            Some(v) => v.resolve(field, names, defaults),
            None => {
                check_vector(field, defaults, names)?;
                Ok(Cow::Borrowed(defaults))
            }
        };
        let x0 = values(
            &self.initial_state,
            Field::InitialState,
            sig.state_names,
            sig.initial_state,
        )?;
        let p = values(
            &self.parameter_values,
            Field::ParameterValues,
            sig.parameter_names,
            sig.parameter_values,
        )?;
        Ok((x0, p))
    }

    /// Resolves the scenario against the model `sig` describes for a run (which needs a time
    /// span); `zero_inputs` is the schedule of a scenario without one.
    pub fn resolve<'s>(
        &'s self,
        sig: &Signature<'s>,
        zero_inputs: &'s InputSchedule,
    ) -> Result<Resolved<'s>, ScenarioError> {
        let [t0, t1] = self.t_span.ok_or(ScenarioError::NoTimeSpan)?;
        check_span(t0, t1)?;
        let (x0, p) = self.values(sig)?;
        let schedule = self.input_schedule.as_ref().unwrap_or(zero_inputs);
        schedule.validate(sig.input_names)?;
        self.samples(Some([t0, t1]))?;
        Ok(Resolved {
            t0,
            t1,
            x0,
            p,
            schedule,
            t_eval: self.t_eval.as_deref(),
        })
    }

    /// The sample times: finite, nondecreasing, inside `span` when there is one.
    fn samples(&self, span: Option<[f64; 2]>) -> Result<(), ScenarioError> {
        let Some(te) = &self.t_eval else {
            return Ok(());
        };
        for (i, &t) in te.iter().enumerate() {
            let problem = if !t.is_finite() {
                "is not finite"
            } else if span.is_some_and(|[t0, t1]| t < t0 || t > t1) {
                "is outside t_span"
            } else if i > 0 && t < te[i - 1] {
                "is below the sample before it (t_eval must be nondecreasing)"
            } else {
                continue;
            };
            return Err(ScenarioError::Sample {
                index: i,
                t,
                problem,
            });
        }
        Ok(())
    }
}

fn check_span(t0: f64, t1: f64) -> Result<(), ScenarioError> {
    if t0.is_finite() && t1.is_finite() && t0 < t1 {
        Ok(())
    } else {
        Err(ScenarioError::TimeSpan { t0, t1 })
    }
}

/// Length and finiteness of a full vector.
fn check_vector(field: Field, v: &[f64], names: &[String]) -> Result<(), ScenarioError> {
    if v.len() != names.len() {
        return Err(ScenarioError::Length {
            field,
            found: v.len(),
            expected: names.len(),
            names: list(names),
        });
    }
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(ScenarioError::NotFinite {
            field,
            index: i,
            name: names[i].clone(),
            value: v[i],
        }),
        None => Ok(()),
    }
}

/// `q1, q2, …, a_triceps`: the names, shortened past six.
fn list(names: &[String]) -> String {
    match names.len() {
        0 => "none".into(),
        1..=6 => names.join(", "),
        n => format!("{}, {}, …, {}", names[0], names[1], names[n - 1]),
    }
}

/// Why a scenario does not fit its model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// No time span: the run has no end.
    #[error("no t_span: the scenario must say when the run starts and ends")]
    NoTimeSpan,
    /// The time span is reversed, empty or not finite.
    #[error("t_span [{t0:e}, {t1:e}] must be finite and increasing")]
    TimeSpan {
        /// Start.
        t0: f64,
        /// End.
        t1: f64,
    },
    /// A vector of the wrong length.
    #[error("{field} has {found} entries, the model has {expected} {} ({names})", field.entries())]
    Length {
        /// The vector.
        field: Field,
        /// Entries given.
        found: usize,
        /// Entries the model needs.
        expected: usize,
        /// The model's names for them (shortened).
        names: String,
    },
    /// A NaN or infinite value.
    #[error("{field}[{index}] (`{name}`) = {value:e} is not finite")]
    NotFinite {
        /// The vector.
        field: Field,
        /// The entry.
        index: usize,
        /// Its name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A name the model does not have.
    #[error("{field}: the model has no {} named `{name}`{}", &field.entries()[..field.entries().len() - 1], did_you_mean(suggestion.as_deref()))]
    UnknownName {
        /// The vector.
        field: Field,
        /// The name given.
        name: String,
        /// The nearest valid name, if one is close.
        suggestion: Option<String>,
    },
    /// A name given twice.
    #[error("{field}: `{name}` is given twice")]
    DuplicateName {
        /// The vector.
        field: Field,
        /// The name.
        name: String,
    },
    /// A sample time that is not finite, outside the span or out of order.
    #[error("t_eval[{index}] = {t:e} {problem}")]
    Sample {
        /// Index of the sample.
        index: usize,
        /// Its time.
        t: f64,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The input schedule is malformed.
    #[error("input_schedule.{at}: {problem}")]
    Schedule {
        /// Where in the schedule (`breaks[2]`, `values[1][0]`).
        at: String,
        /// What is wrong.
        problem: String,
    },
    /// The initial state violates a constraint of the model.
    #[error(
        "the initial state violates {what} constraint {index}: residual {residual:e} exceeds the tolerance {tolerance:e} (make the state consistent first, or ask the simulator to: `make_consistent`)"
    )]
    Inconsistent {
        /// "holonomic" or "velocity".
        what: &'static str,
        /// The constraint's index among those of its kind.
        index: usize,
        /// Its residual at the initial state.
        residual: f64,
        /// The tolerance it exceeds.
        tolerance: f64,
    },
    /// Making the initial state consistent failed.
    #[error("making the initial state consistent failed: {0}")]
    Init(#[from] crate::init::InitError),
}
