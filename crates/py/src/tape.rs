//! The expression tape of `sinew.from_sympy` into the Rust arena, and the model around it.
//!
//! The tape is a list of nodes in post order (children before parents), each a tuple whose first
//! item is a tag and whose references are indices of earlier nodes: `("f", x)` a float, `("i",
//! n)` an integer, `("q", p, q)` a rational, `("t",)` the time, `("s", name)` a parameter
//! symbol, `("d", name)` a dynamic symbol `name(t)`, `("+", [a, ...])`, `("*", [a, ...])`, `("^",
//! base, exponent)`, `("u", fname, x)` a unary function (`sin`, ..., `abs`, `sign`), `("atan2", y,
//! x)`, `("min", [a, ...])`, `("max", [a, ...])`, `("H", x, h0)` Heaviside, and `("?", cmp, lhs,
//! rhs, then, otherwise)` a select with `cmp` one of `<`, `<=`, `>`, `>=`. Shared subexpressions
//! appear once. The spec (a dict) names the model's pieces by node index.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use sinew::model::{OdeModel, Partition};
use sinew::native::ModelParts;
use sinew::sym::{Arena, Cmp, Expr, Func};

fn bad(msg: String) -> PyErr {
    PyValueError::new_err(msg)
}

/// The unary function SymPy calls `name` (lower case; `abs` for `Abs`).
fn unary(name: &str) -> Option<Func> {
    Func::ALL.into_iter().find(|f| f.name() == name)
}

/// Builds node `i` from its tuple, the earlier nodes being `done`.
fn node(a: &Arena, i: usize, t: &Bound<'_, PyTuple>, done: &[Expr]) -> PyResult<Expr> {
    let tag: String = t.get_item(0)?.extract()?;
    let arg = |k: usize| -> PyResult<Expr> {
        let j: usize = t.get_item(k)?.extract()?;
        done.get(j).copied().ok_or_else(|| {
            bad(format!(
                "tape node {i} refers to node {j}, not an earlier one"
            ))
        })
    };
    let args = |k: usize| -> PyResult<Vec<Expr>> {
        let js: Vec<usize> = t.get_item(k)?.extract()?;
        js.into_iter()
            .map(|j| {
                done.get(j).copied().ok_or_else(|| {
                    bad(format!(
                        "tape node {i} refers to node {j}, not an earlier one"
                    ))
                })
            })
            .collect()
    };
    let name = |k: usize| -> PyResult<String> { t.get_item(k)?.extract() };
    Ok(match tag.as_str() {
        "f" => a.float(t.get_item(1)?.extract()?),
        "i" => a.int(t.get_item(1)?.extract()?),
        "q" => a
            .rational(t.get_item(1)?.extract()?, t.get_item(2)?.extract()?)
            .map_err(|e| bad(format!("tape node {i}: {e}")))?,
        "t" => a.time(),
        "s" => a.symbol(&name(1)?),
        "d" => a.dynamic(&name(1)?),
        "+" => a.sum(args(1)?),
        "*" => a.product(args(1)?),
        "^" => a.pow(arg(1)?, arg(2)?),
        "u" => {
            let f = name(1)?;
            let f =
                unary(&f).ok_or_else(|| bad(format!("tape node {i}: unknown function `{f}`")))?;
            a.func(f, arg(2)?)
        }
        "atan2" => a.atan2(arg(1)?, arg(2)?),
        "min" | "max" => {
            let xs = args(1)?;
            let Some((&first, rest)) = xs.split_first() else {
                return Err(bad(format!("tape node {i}: `{tag}` of nothing")));
            };
            rest.iter().fold(first, |acc, &x| {
                if tag == "min" {
                    a.min(acc, x)
                } else {
                    a.max(acc, x)
                }
            })
        }
        "H" => a.heaviside(arg(1)?, arg(2)?),
        "?" => {
            let cmp = match name(1)?.as_str() {
                "<" => Cmp::Lt,
                "<=" => Cmp::Le,
                ">" => Cmp::Gt,
                ">=" => Cmp::Ge,
                c => return Err(bad(format!("tape node {i}: unknown comparison `{c}`"))),
            };
            a.select(cmp, arg(2)?, arg(3)?, arg(4)?, arg(5)?)
        }
        _ => return Err(bad(format!("tape node {i}: unknown tag `{tag}`"))),
    })
}

/// The expressions of the spec's field `key` (a list of node indices).
fn exprs(spec: &Bound<'_, PyAny>, key: &str, done: &[Expr]) -> PyResult<Vec<Expr>> {
    let ids: Vec<usize> = match spec.get_item(key) {
        Ok(v) if !v.is_none() => v.extract()?,
        _ => return Ok(Vec::new()),
    };
    ids.into_iter()
        .map(|j| {
            done.get(j)
                .copied()
                .ok_or_else(|| bad(format!("{key}: node {j} is not on the tape")))
        })
        .collect()
}

fn partition(spec: &Bound<'_, PyAny>, key: &str) -> PyResult<Option<Partition>> {
    match spec.get_item(key) {
        Ok(v) if !v.is_none() => {
            let (independent, dependent): (Vec<usize>, Vec<usize>) = v.extract()?;
            Ok(Some(Partition {
                independent,
                dependent,
            }))
        }
        _ => Ok(None),
    }
}

/// The model the tape and spec describe (checked by [`OdeModel::from_parts`]).
pub(crate) fn build(nodes: &Bound<'_, PyList>, spec: &Bound<'_, PyAny>) -> PyResult<OdeModel> {
    let arena = Arena::new();
    let mut done = Vec::with_capacity(nodes.len());
    for (i, item) in nodes.iter().enumerate() {
        let t = item
            .cast::<PyTuple>()
            .map_err(|_| bad(format!("tape node {i} is not a tuple")))?;
        let e = node(&arena, i, t, &done)?;
        done.push(e);
    }
    let n = spec.get_item("n_states")?.extract::<usize>()?;
    let flat = exprs(spec, "mass_matrix", &done)?;
    if flat.len() != n * n {
        return Err(bad(format!(
            "mass_matrix has {} entries, expected {n}x{n}",
            flat.len()
        )));
    }
    let outputs: Vec<(String, usize)> = spec.get_item("outputs")?.extract()?;
    let outputs = outputs
        .into_iter()
        .map(|(k, j)| {
            done.get(j)
                .map(|&e| (k.clone(), e))
                .ok_or_else(|| bad(format!("outputs.{k}: node {j} is not on the tape")))
        })
        .collect::<PyResult<_>>()?;
    let parts = ModelParts {
        name: spec.get_item("name")?.extract()?,
        states: exprs(spec, "states", &done)?,
        inputs: exprs(spec, "inputs", &done)?,
        parameters: exprs(spec, "parameters", &done)?,
        parameter_values: spec.get_item("parameter_values")?.extract()?,
        initial_state: spec.get_item("initial_state")?.extract()?,
        mass_matrix: flat.chunks(n.max(1)).map(<[Expr]>::to_vec).collect(),
        forcing: exprs(spec, "forcing", &done)?,
        holonomic: exprs(spec, "holonomic", &done)?,
        velocity_constraints: exprs(spec, "velocity_constraints", &done)?,
        coordinates: partition(spec, "coordinates")?,
        speeds: partition(spec, "speeds")?,
        outputs,
    };
    OdeModel::from_parts(arena, parts).map_err(|e| bad(e.to_string()))
}
