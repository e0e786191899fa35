//! The symbolic model every front end produces and every back end consumes.
//!
//! `M(t, x, r, p) · dx/dt = F(t, x, r, p)` with states `x`, inputs `r`, parameters `p`, optional
//! holonomic and velocity constraints and named outputs: the content of a `sympy-ode/1` file, and what
//! the native mechanics front end will build.

use sinew_sym::{Arena, Expr};

use crate::compile::index_of;
use crate::error::Error;
use crate::scenario::Signature;

/// Which generalized coordinates (or speeds) are independent and which dependent, as indices into
/// [`OdeModel::states`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Partition {
    /// Indices of the independent ones.
    pub independent: Vec<usize>,
    /// Indices of the dependent ones (determined by the constraints).
    pub dependent: Vec<usize>,
}

/// A first-order model in linear-implicit form, with its expressions in `arena`.
pub struct OdeModel {
    /// The expressions' arena.
    pub arena: Arena,
    /// Model name.
    pub name: String,
    /// The time symbol.
    pub time: Expr,
    /// State atoms `x` (dynamic symbols), in order.
    pub states: Vec<Expr>,
    /// Names of the states (`q1`, `u1`, `a_biceps`, …).
    pub state_names: Vec<String>,
    /// Input atoms `r`.
    pub inputs: Vec<Expr>,
    /// Names of the inputs.
    pub input_names: Vec<String>,
    /// Parameter atoms `p` (constant symbols).
    pub parameters: Vec<Expr>,
    /// Names of the parameters.
    pub parameter_names: Vec<String>,
    /// `M`, row-major: `mass_matrix[i][j]`.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// `F`.
    pub forcing: Vec<Expr>,
    /// Configuration constraints `g(x, p) = 0`.
    pub holonomic: Vec<Expr>,
    /// Velocity constraints `h(x, p) = 0`.
    pub velocity_constraints: Vec<Expr>,
    /// Independent/dependent generalized coordinates, if the model has constraints.
    pub coordinates: Option<Partition>,
    /// Independent/dependent generalized speeds, if the model has constraints.
    pub speeds: Option<Partition>,
    /// Default parameter values, same order as `parameters`.
    pub parameter_values: Vec<f64>,
    /// Default initial state, same order as `states`.
    pub initial_state: Vec<f64>,
    /// Named outputs, in file order.
    pub outputs: Vec<(String, Expr)>,
}

impl OdeModel {
    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.states.len()
    }

    /// The model's names and defaults, for resolving scenarios.
    pub fn signature(&self) -> Signature<'_> {
        Signature {
            state_names: &self.state_names,
            input_names: &self.input_names,
            parameter_names: &self.parameter_names,
            initial_state: &self.initial_state,
            parameter_values: &self.parameter_values,
        }
    }

    /// The default value of parameter `name`.
    pub fn parameter(&self, name: &str) -> Result<f64, Error> {
        Ok(self.parameter_values[index_of("parameter", name, &self.parameter_names)?])
    }

    /// Sets the default value of parameter `name`.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let i = index_of("parameter", name, &self.parameter_names)?;
        self.parameter_values[i] = value;
        Ok(())
    }

    /// Sets the default initial value of state `name`.
    pub fn set_initial_state(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let i = index_of("state", name, &self.state_names)?;
        self.initial_state[i] = value;
        Ok(())
    }
}
