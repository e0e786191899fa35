//! The `sympy-ode/1` model reader: JSON → validated [`OdeModel`].

use serde::Deserialize;
use sinew_sym::{Arena, Expr, Node};

use super::error::ImportError;
use super::json::{self, Lenient};
use super::ordered::OrderedMap;
use super::srepr::{Declared, Scope, parse_expr_in};
use crate::model::{OdeModel, Partition};

/// The `format` field of a model file.
pub const MODEL_FORMAT: &str = "sympy-ode/1";

/// Every key of a model file; any other is [`ImportError::UnknownKey`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModel {
    format: String,
    name: String,
    /// Written by the exporter for the record; not read.
    #[serde(default)]
    #[allow(dead_code)]
    sympy_version: Option<String>,
    time: String,
    states: Vec<String>,
    #[serde(default)]
    inputs: Vec<String>,
    #[serde(default)]
    parameters: Vec<String>,
    mass_matrix: Vec<Vec<String>>,
    forcing: Vec<String>,
    #[serde(default)]
    holonomic: Vec<String>,
    #[serde(default)]
    coordinates: Option<RawPartition>,
    #[serde(default)]
    speeds: Option<RawPartition>,
    #[serde(default)]
    velocity_constraints: Vec<String>,
    parameter_values: Vec<Lenient>,
    initial_state: Vec<Lenient>,
    #[serde(default)]
    outputs: OrderedMap<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPartition {
    #[serde(default)]
    independent: Vec<usize>,
    #[serde(default)]
    dependent: Vec<usize>,
}

/// Parses and validates a `sympy-ode/1` document.
pub fn parse_model(text: &str) -> Result<OdeModel, ImportError> {
    let raw: RawModel = match serde_json::from_str(text) {
        Ok(raw) => raw,
        Err(e) => match retry_nonfinite(text) {
            Some(raw) => raw,
            None => return Err(json::explain(text, &e, MODEL_FORMAT)),
        },
    };
    build(raw)
}

/// A document that only failed because of Python's `NaN`/`Infinity` literals in the numeric
/// vectors (see [`json`]): read it anyway so that validation names the value.
fn retry_nonfinite(text: &str) -> Option<RawModel> {
    let quoted = json::quote_nonfinite(text)?;
    let raw: RawModel = serde_json::from_str(&quoted).ok()?;
    let mut values = raw.parameter_values.iter().chain(&raw.initial_state);
    values.any(|v| !v.0.is_finite()).then_some(raw)
}

/// Name of the time symbol from the `time` field.
fn time_name(text: &str) -> Result<String, ImportError> {
    let tmp = Arena::new();
    // An empty time name: `Symbol('')` would read as the time, which is what the field says anyway.
    let scope = Scope::new(&tmp, "", None);
    let e = parse_expr_in(text, &scope).map_err(|f| f.into_error("time", text))?;
    match tmp.node(e) {
        Node::Symbol(n) => Ok(tmp.name_str(n)),
        Node::Time => Ok(String::new()),
        _ => Err(ImportError::Declaration {
            field: "time".into(),
            expected: "a symbol `Symbol('t')`",
            found: tmp.display(e).to_string(),
        }),
    }
}

/// Records declared names, rejecting duplicates.
#[derive(Default)]
struct Names {
    seen: sinew_sym::FxHashMap<String, String>,
}

impl Names {
    fn add(&mut self, name: &str, field: String) -> Result<(), ImportError> {
        match self.seen.get(name) {
            Some(first) => Err(ImportError::DuplicateName {
                name: name.to_owned(),
                first: first.clone(),
                second: field,
            }),
            None => {
                self.seen.insert(name.to_owned(), field);
                Ok(())
            }
        }
    }
}

fn shape(field: impl Into<String>, expected: usize, found: usize) -> Result<(), ImportError> {
    if expected == found {
        Ok(())
    } else {
        Err(ImportError::Shape {
            field: field.into(),
            expected,
            found,
        })
    }
}

/// Reads declarations of functions of time (`states`, `inputs`).
fn functions(
    scope: &Scope<'_>,
    texts: &[String],
    what: &str,
    names: &mut Names,
) -> Result<(Vec<Expr>, Vec<String>), ImportError> {
    let a = scope.arena;
    let mut atoms = Vec::with_capacity(texts.len());
    let mut out = Vec::with_capacity(texts.len());
    for (i, text) in texts.iter().enumerate() {
        let field = format!("{what}[{i}]");
        let e = parse_expr_in(text, scope).map_err(|f| f.into_error(&field, text))?;
        let Node::Dynamic(n, 0) = a.node(e) else {
            return Err(ImportError::Declaration {
                field,
                expected: "a function of time `Function('x')(Symbol('t'))`",
                found: a.display(e).to_string(),
            });
        };
        let name = a.name_str(n);
        names.add(&name, field)?;
        atoms.push(e);
        out.push(name);
    }
    Ok((atoms, out))
}

/// Reads the `parameters` declarations.
fn parameters(
    scope: &Scope<'_>,
    texts: &[String],
    names: &mut Names,
) -> Result<(Vec<Expr>, Vec<String>), ImportError> {
    let a = scope.arena;
    let mut atoms = Vec::with_capacity(texts.len());
    let mut out = Vec::with_capacity(texts.len());
    for (i, text) in texts.iter().enumerate() {
        let field = format!("parameters[{i}]");
        let e = parse_expr_in(text, scope).map_err(|f| f.into_error(&field, text))?;
        let name = match a.node(e) {
            Node::Symbol(n) => a.name_str(n),
            Node::Dynamic(n, 0) => {
                return Err(ImportError::StateAsParameter {
                    field,
                    name: a.name_str(n),
                });
            }
            Node::Time => scope.time_name.to_owned(),
            _ => {
                return Err(ImportError::Declaration {
                    field,
                    expected: "a symbol `Symbol('p')`",
                    found: a.display(e).to_string(),
                });
            }
        };
        names.add(&name, field)?;
        atoms.push(e);
        out.push(name);
    }
    Ok((atoms, out))
}

fn finite(values: &[Lenient], what: &str, names: &[String]) -> Result<Vec<f64>, ImportError> {
    values
        .iter()
        .zip(names)
        .enumerate()
        .map(|(i, (v, name))| {
            if v.0.is_finite() {
                Ok(v.0)
            } else {
                Err(ImportError::NonFinite {
                    field: format!("{what}[{i}]"),
                    name: name.clone(),
                    value: v.0,
                })
            }
        })
        .collect()
}

fn partition(
    raw: Option<RawPartition>,
    what: &str,
    n: usize,
) -> Result<Option<Partition>, ImportError> {
    let Some(raw) = raw else { return Ok(None) };
    let mut seen = vec![false; n];
    for (part, list) in [
        ("independent", &raw.independent),
        ("dependent", &raw.dependent),
    ] {
        for (i, &index) in list.iter().enumerate() {
            let problem = match seen.get_mut(index) {
                None => "out of range",
                Some(true) => "listed twice",
                Some(s) => {
                    *s = true;
                    continue;
                }
            };
            return Err(ImportError::BadIndex {
                field: format!("{what}.{part}[{i}]"),
                index,
                problem,
                len: n,
            });
        }
    }
    Ok(Some(Partition {
        independent: raw.independent,
        dependent: raw.dependent,
    }))
}

fn build(raw: RawModel) -> Result<OdeModel, ImportError> {
    json::check_format(&raw.format, MODEL_FORMAT)?;
    let time_name = time_name(&raw.time)?;
    let arena = Arena::new();
    let time = arena.time();
    let free = Scope::new(&arena, &time_name, None);
    let mut names = Names::default();
    names.add(&time_name, "time".into())?;
    let (states, state_names) = functions(&free, &raw.states, "states", &mut names)?;
    let (inputs, input_names) = functions(&free, &raw.inputs, "inputs", &mut names)?;
    let (parameters, parameter_names) = parameters(&free, &raw.parameters, &mut names)?;

    let n = states.len();
    shape("mass_matrix", n, raw.mass_matrix.len())?;
    for (i, row) in raw.mass_matrix.iter().enumerate() {
        shape(format!("mass_matrix[{i}]"), n, row.len())?;
    }
    shape("forcing", n, raw.forcing.len())?;
    shape(
        "parameter_values",
        parameters.len(),
        raw.parameter_values.len(),
    )?;
    shape("initial_state", n, raw.initial_state.len())?;
    let parameter_values = finite(&raw.parameter_values, "parameter_values", &parameter_names)?;
    let initial_state = finite(&raw.initial_state, "initial_state", &state_names)?;
    let coordinates = partition(raw.coordinates, "coordinates", n)?;
    let speeds = partition(raw.speeds, "speeds", n)?;

    let declared = Declared {
        parameters: parameter_names.iter().cloned().collect(),
        functions: state_names.iter().chain(&input_names).cloned().collect(),
    };
    let scope = Scope::new(&arena, &time_name, Some(&declared));
    let expr = |text: &str, field: &dyn Fn() -> String| {
        parse_expr_in(text, &scope).map_err(|f| f.into_error(&field(), text))
    };
    let vector = |texts: &[String], what: &str| -> Result<Vec<Expr>, ImportError> {
        let mut out = Vec::with_capacity(texts.len());
        for (i, t) in texts.iter().enumerate() {
            out.push(expr(t, &|| format!("{what}[{i}]"))?);
        }
        Ok(out)
    };
    let mut mass_matrix = Vec::with_capacity(n);
    for (i, row) in raw.mass_matrix.iter().enumerate() {
        mass_matrix.push(vector(row, &format!("mass_matrix[{i}]"))?);
    }
    let forcing = vector(&raw.forcing, "forcing")?;
    let holonomic = vector(&raw.holonomic, "holonomic")?;
    let velocity_constraints = vector(&raw.velocity_constraints, "velocity_constraints")?;
    let mut outputs = Vec::with_capacity(raw.outputs.len());
    for (name, text) in raw.outputs.entries {
        let e = expr(&text, &|| format!("outputs.{name}"))?;
        outputs.push((name, e));
    }
    Ok(OdeModel {
        arena,
        name: raw.name,
        time,
        states,
        state_names,
        inputs,
        input_names,
        parameters,
        parameter_names,
        mass_matrix,
        forcing,
        holonomic,
        velocity_constraints,
        coordinates,
        speeds,
        parameter_values,
        initial_state,
        outputs,
    })
}
