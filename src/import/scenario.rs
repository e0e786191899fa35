//! Simulation scenarios (`scenarios[*]` of a checks file, or a standalone `--scenario` file) and
//! their piecewise-constant input schedules.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::ImportError;
use super::json;
use super::ordered::OrderedMap;
use crate::model::OdeModel;

/// A simulation: interval, sample times, initial state, parameters and inputs, plus, in a checks
/// file, the reference trajectory.
///
/// Every field is optional (a missing field means "the model's default" to a simulator); unknown
/// fields are ignored. This is exactly the object the CLI takes as `--scenario SCEN.json`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(default)]
pub struct Scenario {
    /// Scenario name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `[t0, t1]`, with `t0 < t1`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_span: Option<[f64; 2]>,
    /// Sample times, nondecreasing, inside `t_span`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_eval: Option<Vec<f64>>,
    /// Initial state (length n).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_state: Option<Vec<f64>>,
    /// Parameter values (length k).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameter_values: Option<Vec<f64>>,
    /// The inputs `r(t)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub input_schedule: Option<InputSchedule>,
    /// How the reference trajectory was computed (method, tolerances, ...), as written.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub integrator: Option<serde_json::Value>,
    /// Reference trajectory: sample times.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<Vec<f64>>,
    /// Reference trajectory: `x[s][i]` is state `i` at `t[s]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<Vec<Vec<f64>>>,
    /// Reference trajectory: each output at every `t[s]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outputs: Option<OrderedMap<Vec<f64>>>,
}

/// Inputs held constant between breaks: `r(t) = values[0]` for `t < breaks[0]`, `values[i]` for
/// `breaks[i-1] <= t < breaks[i]`, and the last vector for `t >= breaks[K-1]`.
#[derive(Debug, PartialEq, Deserialize, Serialize)]
pub struct InputSchedule {
    /// Always [`InputSchedule::PIECEWISE_CONSTANT`].
    #[serde(rename = "type")]
    pub kind: String,
    /// Break times `b0 < b1 < ... < b(K-1)`.
    #[serde(default)]
    pub breaks: Vec<f64>,
    /// `K + 1` input vectors, each of length m.
    pub values: Vec<Vec<f64>>,
}

impl InputSchedule {
    /// The only schedule type of the format.
    pub const PIECEWISE_CONSTANT: &'static str = "piecewise_constant";

    /// Inputs constant in time.
    pub fn constant(r: Vec<f64>) -> InputSchedule {
        InputSchedule {
            kind: Self::PIECEWISE_CONSTANT.to_owned(),
            breaks: Vec::new(),
            values: vec![r],
        }
    }

    /// Inputs `values[i]` between the break times `breaks` (see the type's docs); checked by
    /// [`InputSchedule::validate`].
    pub fn piecewise_constant(breaks: Vec<f64>, values: Vec<Vec<f64>>) -> InputSchedule {
        InputSchedule {
            kind: Self::PIECEWISE_CONSTANT.to_owned(),
            breaks,
            values,
        }
    }

    /// The break times.
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }

    /// The input vectors, one per segment.
    pub fn values(&self) -> &[Vec<f64>] {
        &self.values
    }

    /// Index of the constant segment that holds at `t` (number of breaks `<= t`).
    pub fn segment(&self, t: f64) -> usize {
        self.breaks.partition_point(|&b| b <= t)
    }

    /// The inputs at `t` (a validated schedule always has a vector there).
    pub fn value_at(&self, t: f64) -> &[f64] {
        let i = self.segment(t).min(self.values.len().saturating_sub(1));
        self.values.get(i).map_or(&[], Vec::as_slice)
    }

    /// Checks the type, the break order and that every vector has `m` finite entries; `field` names
    /// the schedule in errors.
    pub fn validate(&self, m: usize, field: &str) -> Result<(), ImportError> {
        if self.kind != Self::PIECEWISE_CONSTANT {
            return Err(ImportError::invalid(
                format!("{field}.type"),
                format!(
                    "unknown schedule type `{}`: expected `{}`",
                    self.kind,
                    Self::PIECEWISE_CONSTANT
                ),
            ));
        }
        // Field names are formatted only on error: a sweep validates every run's schedule.
        if let Some(i) = self.breaks.iter().position(|x| !x.is_finite()) {
            return Err(ImportError::invalid(
                format!("{field}.breaks[{i}]"),
                "value is not finite",
            ));
        }
        if let Some(i) = self.breaks.windows(2).position(|w| w[0] >= w[1]) {
            return Err(ImportError::invalid(
                format!("{field}.breaks[{}]", i + 1),
                "breaks must be strictly increasing",
            ));
        }
        if self.values.len() != self.breaks.len() + 1 {
            len(
                &format!("{field}.values"),
                self.breaks.len() + 1,
                self.values.len(),
            )?;
        }
        for (i, v) in self.values.iter().enumerate() {
            if v.len() != m || v.iter().any(|x| !x.is_finite()) {
                let f = format!("{field}.values[{i}]");
                len(&f, m, v.len())?;
                finite_all(v, &f)?;
            }
        }
        Ok(())
    }
}

impl Clone for InputSchedule {
    fn clone(&self) -> Self {
        InputSchedule {
            kind: self.kind.clone(),
            breaks: self.breaks.clone(),
            values: self.values.clone(),
        }
    }

    /// Field by field, reusing this schedule's buffers (no allocation when the shapes match: a
    /// simulator taking each run's schedule).
    fn clone_from(&mut self, source: &Self) {
        self.kind.clone_from(&source.kind);
        self.breaks.clone_from(&source.breaks);
        self.values.clone_from(&source.values);
    }
}

fn len(field: &str, expected: usize, found: usize) -> Result<(), ImportError> {
    if expected == found {
        Ok(())
    } else {
        Err(ImportError::Shape {
            field: field.to_owned(),
            expected,
            found,
        })
    }
}

fn finite_all(v: &[f64], field: &str) -> Result<(), ImportError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(ImportError::invalid(
            format!("{field}[{i}]"),
            "value is not finite",
        )),
        None => Ok(()),
    }
}

impl Scenario {
    /// Checks the scenario against a model: vector lengths (n states, m inputs, k parameters),
    /// finite values, `t0 < t1`, `t_eval` nondecreasing inside `t_span`, and a reference
    /// trajectory of consistent shape. `field` names the scenario in errors (`scenario`,
    /// `scenarios[1]`).
    pub fn validate(&self, model: &OdeModel, field: &str) -> Result<(), ImportError> {
        let (n, m, k) = (
            model.states.len(),
            model.inputs.len(),
            model.parameters.len(),
        );
        if let Some(span) = &self.t_span {
            finite_all(span, &format!("{field}.t_span"))?;
            if span[0] >= span[1] {
                return Err(ImportError::invalid(
                    format!("{field}.t_span"),
                    "t0 must be below t1",
                ));
            }
        }
        if let Some(te) = &self.t_eval {
            let f = format!("{field}.t_eval");
            finite_all(te, &f)?;
            if let Some(i) = te.windows(2).position(|w| w[0] > w[1]) {
                return Err(ImportError::invalid(
                    format!("{f}[{}]", i + 1),
                    "must be nondecreasing",
                ));
            }
            if let Some([t0, t1]) = self.t_span
                && let Some(i) = te.iter().position(|&t| t < t0 || t > t1)
            {
                return Err(ImportError::invalid(format!("{f}[{i}]"), "outside t_span"));
            }
        }
        for (v, what, want) in [
            (&self.initial_state, "initial_state", n),
            (&self.parameter_values, "parameter_values", k),
        ] {
            if let Some(v) = v {
                let f = format!("{field}.{what}");
                len(&f, want, v.len())?;
                finite_all(v, &f)?;
            }
        }
        if let Some(s) = &self.input_schedule {
            s.validate(m, &format!("{field}.input_schedule"))?;
        }
        let samples = self.t.as_ref().map(Vec::len);
        if let (Some(x), Some(ns)) = (&self.x, samples) {
            len(&format!("{field}.x"), ns, x.len())?;
            for (s, row) in x.iter().enumerate() {
                len(&format!("{field}.x[{s}]"), n, row.len())?;
            }
        }
        if let (Some(outs), Some(ns)) = (&self.outputs, samples) {
            for (name, v) in &outs.entries {
                if model.outputs.iter().all(|(o, _)| o != name) {
                    return Err(ImportError::invalid(
                        format!("{field}.outputs.{name}"),
                        "the model has no such output",
                    ));
                }
                len(&format!("{field}.outputs.{name}"), ns, v.len())?;
            }
        }
        Ok(())
    }
}

/// Reads a scenario file (a JSON object with the fields of [`Scenario`], all optional).
pub fn load_scenario(path: impl AsRef<Path>) -> Result<Scenario, ImportError> {
    parse_scenario(&json::read(path.as_ref())?)
}

/// Parses a scenario from JSON text.
pub fn parse_scenario(text: &str) -> Result<Scenario, ImportError> {
    super::json::parse_json(text)
}
