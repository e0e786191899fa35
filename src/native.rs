//! Models built natively (with `sinew-mech` and `sinew-bio`) turned into an [`OdeModel`].
//!
//! The pieces are expression ids of one arena; [`OdeModel::from_parts`] takes the arena back from
//! the mechanics `World` and checks the shapes and that every expression depends only on the
//! declared time, states, inputs and parameters (the same checks the SymPy importer makes).

use sinew_sym::{Arena, Expr, FxHashSet, Node};

use crate::error::Error;
use crate::model::{OdeModel, Partition};

/// Everything that defines a model, as expressions of one arena.
#[derive(Debug, Clone, Default)]
pub struct ModelParts {
    /// Model name.
    pub name: String,
    /// State atoms (dynamic symbols), in order.
    pub states: Vec<Expr>,
    /// Input atoms (dynamic symbols).
    pub inputs: Vec<Expr>,
    /// Parameter atoms (symbols).
    pub parameters: Vec<Expr>,
    /// Values of the parameters.
    pub parameter_values: Vec<f64>,
    /// Initial state.
    pub initial_state: Vec<f64>,
    /// `M`, row-major.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// `F`.
    pub forcing: Vec<Expr>,
    /// Holonomic constraints.
    pub holonomic: Vec<Expr>,
    /// Velocity constraints.
    pub velocity_constraints: Vec<Expr>,
    /// Independent/dependent coordinates (indices into `states`).
    pub coordinates: Option<Partition>,
    /// Independent/dependent speeds.
    pub speeds: Option<Partition>,
    /// Named outputs.
    pub outputs: Vec<(String, Expr)>,
}

fn bad(what: String) -> Error {
    Error::Model(what)
}

/// The name of an atom: `q1` for `q1(t)`, `mA` for the symbol `mA`.
fn atom_name(a: &Arena, e: Expr, what: &str, dynamic: bool) -> Result<String, Error> {
    match (a.node(e), dynamic) {
        (Node::Dynamic(n, 0), true) | (Node::Symbol(n), false) => Ok(a.name_str(n)),
        _ => Err(bad(format!(
            "{what} `{}` must be a {}",
            a.display(e),
            if dynamic {
                "dynamic symbol"
            } else {
                "constant symbol"
            }
        ))),
    }
}

impl OdeModel {
    /// Assembles and checks a model from its parts.
    pub fn from_parts(arena: Arena, parts: ModelParts) -> Result<OdeModel, Error> {
        let a = &arena;
        let n = parts.states.len();
        let shape = |what: &str, expected: usize, got: usize| {
            if expected == got {
                Ok(())
            } else {
                Err(Error::Shape {
                    what: what.into(),
                    expected,
                    got,
                })
            }
        };
        shape("mass_matrix rows", n, parts.mass_matrix.len())?;
        for (i, row) in parts.mass_matrix.iter().enumerate() {
            shape(&format!("mass_matrix[{i}]"), n, row.len())?;
        }
        shape("forcing", n, parts.forcing.len())?;
        shape("initial_state", n, parts.initial_state.len())?;
        shape(
            "parameter_values",
            parts.parameters.len(),
            parts.parameter_values.len(),
        )?;
        let names = |v: &[Expr], what: &str, dynamic: bool| -> Result<Vec<String>, Error> {
            v.iter().map(|&e| atom_name(a, e, what, dynamic)).collect()
        };
        let state_names = names(&parts.states, "state", true)?;
        let input_names = names(&parts.inputs, "input", true)?;
        let parameter_names = names(&parts.parameters, "parameter", false)?;
        let declared: FxHashSet<Expr> = parts
            .states
            .iter()
            .chain(&parts.inputs)
            .chain(&parts.parameters)
            .copied()
            .chain([a.time()])
            .collect();
        let mut seen = FxHashSet::default();
        for e in parts
            .states
            .iter()
            .chain(&parts.inputs)
            .chain(&parts.parameters)
        {
            if !seen.insert(*e) {
                return Err(bad(format!("`{}` is declared twice", a.display(*e))));
            }
        }
        let fields = parts
            .mass_matrix
            .iter()
            .flatten()
            .chain(&parts.forcing)
            .chain(&parts.holonomic)
            .chain(&parts.velocity_constraints)
            .chain(parts.outputs.iter().map(|(_, e)| e));
        for &e in fields {
            if let Some(u) = a.atoms(&[e]).into_iter().find(|x| !declared.contains(x)) {
                return Err(bad(format!(
                    "`{}` appears in the equations but is not a declared state, input or parameter",
                    a.display(u)
                )));
            }
        }
        for (i, v) in parts.parameter_values.iter().enumerate() {
            if !v.is_finite() {
                return Err(bad(format!(
                    "parameter `{}` has the non-finite value {v}",
                    parameter_names[i]
                )));
            }
        }
        let time = a.time();
        Ok(OdeModel {
            name: parts.name,
            time,
            states: parts.states,
            state_names,
            inputs: parts.inputs,
            input_names,
            parameters: parts.parameters,
            parameter_names,
            mass_matrix: parts.mass_matrix,
            forcing: parts.forcing,
            holonomic: parts.holonomic,
            velocity_constraints: parts.velocity_constraints,
            coordinates: parts.coordinates,
            speeds: parts.speeds,
            parameter_values: parts.parameter_values,
            initial_state: parts.initial_state,
            outputs: parts.outputs,
            arena,
        })
    }
}
