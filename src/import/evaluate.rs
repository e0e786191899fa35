//! Evaluating an imported model with the `sinew-sym` interpreter (the reference the compiled
//! kernels are checked against).

use sinew_sym::{Binding, Expr};

use super::error::ImportError;
use crate::model::OdeModel;

/// `M`, `F` and the outputs of a model at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `M`, row-major.
    pub mass_matrix: Vec<Vec<f64>>,
    /// `F`.
    pub forcing: Vec<f64>,
    /// Outputs, in [`OdeModel::outputs`] order.
    pub outputs: Vec<f64>,
}

fn check_len(field: &str, expected: usize, found: usize) -> Result<(), ImportError> {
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

impl OdeModel {
    /// Every expression of the model: `M` row by row, `F`, holonomic and velocity constraints, and
    /// the outputs.
    pub fn expressions(&self) -> Vec<Expr> {
        let mut out: Vec<Expr> = self.mass_matrix.iter().flatten().copied().collect();
        out.extend(&self.forcing);
        out.extend(&self.holonomic);
        out.extend(&self.velocity_constraints);
        out.extend(self.outputs.iter().map(|(_, e)| *e));
        out
    }

    /// The values of the atoms at time `t`, states `x`, inputs `r` and parameters `p`: the binding
    /// for [`Arena::eval_many`](sinew_sym::Arena::eval_many).
    pub fn atom_values(
        &self,
        t: f64,
        x: &[f64],
        r: &[f64],
        p: &[f64],
    ) -> Result<Binding, ImportError> {
        check_len("x", self.states.len(), x.len())?;
        check_len("r", self.inputs.len(), r.len())?;
        check_len("p", self.parameters.len(), p.len())?;
        let mut b = Binding::default();
        b.insert(self.time, t);
        for (atoms, values) in [(&self.states, x), (&self.inputs, r), (&self.parameters, p)] {
            b.extend(atoms.iter().copied().zip(values.iter().copied()));
        }
        Ok(b)
    }

    /// Evaluates `M`, `F` and the outputs at one point with the interpreter.
    pub fn evaluate(
        &self,
        t: f64,
        x: &[f64],
        r: &[f64],
        p: &[f64],
    ) -> Result<Evaluation, ImportError> {
        let b = self.atom_values(t, x, r, p)?;
        let n = self.states.len();
        let mut roots: Vec<Expr> = self.mass_matrix.iter().flatten().copied().collect();
        roots.extend(&self.forcing);
        roots.extend(self.outputs.iter().map(|(_, e)| *e));
        let v = self.arena.eval_many(&roots, |a| b.get(&a).copied())?;
        let (m, rest) = v.split_at(n * n);
        let (f, o) = rest.split_at(n);
        Ok(Evaluation {
            mass_matrix: m.chunks(n.max(1)).map(<[f64]>::to_vec).collect(),
            forcing: f.to_vec(),
            outputs: o.to_vec(),
        })
    }
}
