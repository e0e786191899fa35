//! The `sympy-ode-checks/1` reader: reference values for a model.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::ImportError;
use super::json;
use super::ordered::OrderedMap;
use super::scenario::ReferenceRun;
use crate::model::OdeModel;

/// The `format` field of a checks file.
pub const CHECKS_FORMAT: &str = "sympy-ode-checks/1";

/// A checks file: evaluation points and trajectories. Fields this reader does not model
/// (`versions`, `points_crosscheck`, ...) are ignored.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct Checks {
    /// Always [`CHECKS_FORMAT`].
    pub format: String,
    /// The model file, relative to the checks file.
    #[serde(default)]
    pub model_file: Option<String>,
    /// The model's name.
    #[serde(default)]
    pub name: Option<String>,
    /// Copy of the model's parameter values (used at every point).
    #[serde(default)]
    pub parameter_values: Option<Vec<f64>>,
    /// Copy of the model's initial state.
    #[serde(default)]
    pub initial_state: Option<Vec<f64>>,
    /// Evaluation points.
    #[serde(default)]
    pub points: Vec<Point>,
    /// Trajectories: each scenario with its reference solution.
    #[serde(default)]
    pub scenarios: Vec<ReferenceRun>,
}

/// One evaluation point: arguments, float64 values and high-precision reference values.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct Point {
    /// Time.
    pub t: f64,
    /// States (length n).
    pub x: Vec<f64>,
    /// Inputs (length m).
    pub r: Vec<f64>,
    /// The values computed in float64 by the generator (`lambdify`).
    #[serde(flatten)]
    pub float64: PointValues,
    /// The values computed at high precision, rounded to float64.
    pub reference: PointValues,
}

/// The model's quantities at one point.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct PointValues {
    /// `M`, row-major.
    pub mass_matrix: Vec<Vec<f64>>,
    /// `F`.
    pub forcing: Vec<f64>,
    /// `solve(M, F)`.
    pub xdot: Vec<f64>,
    /// Outputs by name.
    #[serde(default)]
    pub outputs: OrderedMap<f64>,
}

impl PointValues {
    fn validate(&self, model: &OdeModel, field: &str) -> Result<(), ImportError> {
        let n = model.states.len();
        shape(&format!("{field}.mass_matrix"), n, self.mass_matrix.len())?;
        for (i, row) in self.mass_matrix.iter().enumerate() {
            shape(&format!("{field}.mass_matrix[{i}]"), n, row.len())?;
        }
        shape(&format!("{field}.forcing"), n, self.forcing.len())?;
        shape(&format!("{field}.xdot"), n, self.xdot.len())?;
        for (name, _) in &model.outputs {
            if self.outputs.get(name).is_none() {
                return Err(ImportError::invalid(
                    format!("{field}.outputs"),
                    format!("missing output `{name}`"),
                ));
            }
        }
        shape(
            &format!("{field}.outputs"),
            model.outputs.len(),
            self.outputs.len(),
        )
    }
}

fn shape(field: &str, expected: usize, found: usize) -> Result<(), ImportError> {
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

impl Checks {
    /// Checks every shape against `model`: parameter and state vectors, each point's arguments
    /// and values (with exactly the model's outputs), and each scenario ([`Scenario::validate`]).
    pub fn validate(&self, model: &OdeModel) -> Result<(), ImportError> {
        let (n, m, k) = (
            model.states.len(),
            model.inputs.len(),
            model.parameters.len(),
        );
        if let Some(p) = &self.parameter_values {
            shape("parameter_values", k, p.len())?;
        }
        if let Some(x) = &self.initial_state {
            shape("initial_state", n, x.len())?;
        }
        for (i, p) in self.points.iter().enumerate() {
            shape(&format!("points[{i}].x"), n, p.x.len())?;
            shape(&format!("points[{i}].r"), m, p.r.len())?;
            p.float64.validate(model, &format!("points[{i}]"))?;
            p.reference
                .validate(model, &format!("points[{i}].reference"))?;
        }
        for (i, s) in self.scenarios.iter().enumerate() {
            s.validate(model, &format!("scenarios[{i}]"))?;
        }
        Ok(())
    }
}

impl ReferenceRun {
    /// Checks the scenario against `model` ([`crate::Scenario::validate`]) and the reference
    /// trajectory's shape (one state row and one value per output for every sample). `field`
    /// names the run in errors (`scenarios[1]`).
    pub fn validate(&self, model: &OdeModel, field: &str) -> Result<(), ImportError> {
        self.scenario
            .validate(&model.signature())
            .map_err(|source| ImportError::Scenario {
                field: field.to_owned(),
                source,
            })?;
        let n = model.states.len();
        let samples = self.t.as_ref().map(Vec::len);
        if let (Some(x), Some(ns)) = (&self.x, samples) {
            shape(&format!("{field}.x"), ns, x.len())?;
            for (s, row) in x.iter().enumerate() {
                shape(&format!("{field}.x[{s}]"), n, row.len())?;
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
                shape(&format!("{field}.outputs.{name}"), ns, v.len())?;
            }
        }
        Ok(())
    }
}

/// Reads a `sympy-ode-checks/1` file.
pub fn load_checks(path: impl AsRef<Path>) -> Result<Checks, ImportError> {
    parse_checks(&json::read(path.as_ref())?)
}

/// Parses a `sympy-ode-checks/1` document (shapes are checked against a model by
/// [`Checks::validate`]).
pub fn parse_checks(text: &str) -> Result<Checks, ImportError> {
    let checks: Checks = json::parse_doc(text, CHECKS_FORMAT)?;
    json::check_format(&checks.format, CHECKS_FORMAT)?;
    Ok(checks)
}
