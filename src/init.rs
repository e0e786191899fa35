//! Consistent initial conditions: Newton on the holonomic constraints for the dependent coordinates,
//! then the velocity constraints for the dependent speeds — what the tutorial does with `fsolve`.
//!
//! Two ways to run the same Newton iteration: [`consistent_state`] on the symbolic interpreter (no
//! compiled kernel needed; the arena is single-threaded), and
//! [`CompiledModel::consistent_state`](crate::CompiledModel::consistent_state) on JIT kernels of
//! the residuals and their Jacobians (about 100× faster, callable from every thread of a sweep).

use sinew_sym::{Expr, FxHashMap};

use crate::linsolve::MassSolver;
use crate::model::OdeModel;

/// Why the initial state could not be made consistent.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InitError {
    /// The model has constraints but does not say which coordinates or speeds are dependent.
    #[error(
        "the model has {what} constraints but no `{field}` partition saying which are dependent"
    )]
    NoPartition {
        /// "holonomic" or "velocity".
        what: &'static str,
        /// The missing field, `coordinates` or `speeds`.
        field: &'static str,
    },
    /// The number of dependent variables differs from the number of constraints.
    #[error("{constraints} {what} constraints but {dependent} dependent variables")]
    Count {
        /// "holonomic" or "velocity".
        what: &'static str,
        /// Number of constraints.
        constraints: usize,
        /// Number of dependent variables.
        dependent: usize,
    },
    /// Newton's iteration did not reach the tolerance.
    #[error(
        "{what} constraints did not converge after {iterations} iterations: largest residual {residual:e} in constraint {index}"
    )]
    NoConvergence {
        /// "holonomic" or "velocity".
        what: &'static str,
        /// Iterations made.
        iterations: usize,
        /// Largest absolute residual left.
        residual: f64,
        /// Index of that constraint.
        index: usize,
    },
    /// The constraint Jacobian with respect to the dependent variables is singular.
    #[error(
        "the {what} constraint Jacobian is singular with respect to the dependent variables (row {row})"
    )]
    Singular {
        /// "holonomic" or "velocity".
        what: &'static str,
        /// Constraint row without a pivot.
        row: usize,
    },
    /// A constraint or its Jacobian evaluated to NaN or infinity.
    #[error("{what} constraint {index} is not finite at the initial state")]
    NonFinite {
        /// "holonomic" or "velocity".
        what: &'static str,
        /// The constraint index.
        index: usize,
    },
    /// The state or parameter vector has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    Shape {
        /// `initial_state` or `parameter_values`.
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// The expressions could not be evaluated (an unbound atom).
    #[error(transparent)]
    Sym(#[from] sinew_sym::SymError),
}

/// Newton settings.
#[derive(Debug, Clone, Copy)]
pub struct InitOptions {
    /// Converged when every residual is below this (absolute; constraints are lengths/velocities).
    pub tol: f64,
    /// Iteration limit per constraint level.
    pub max_iter: usize,
}

impl Default for InitOptions {
    fn default() -> Self {
        InitOptions {
            tol: 1e-13,
            max_iter: 50,
        }
    }
}

/// The state `x0` with its dependent coordinates and speeds changed so that the holonomic and velocity
/// constraints hold at parameters `p`. A model without constraints returns `x0` unchanged. This runs
/// on the symbolic interpreter; [`CompiledModel::consistent_state`](crate::CompiledModel::consistent_state)
/// does the same on compiled kernels, from any thread.
pub fn consistent_state(
    model: &OdeModel,
    x0: &[f64],
    p: &[f64],
    opts: InitOptions,
) -> Result<Vec<f64>, InitError> {
    let mut x = x0.to_vec();
    for level in levels(model)? {
        newton(
            model,
            level.constraints,
            level.dependent,
            &mut x,
            p,
            opts,
            level.what,
        )?;
    }
    Ok(x)
}

/// One level of constraints: holonomic (solved for the dependent coordinates) or velocity (for
/// the dependent speeds), in the order they must be solved.
pub(crate) struct Level<'m> {
    /// "holonomic" or "velocity".
    pub what: &'static str,
    /// The residual expressions.
    pub constraints: &'m [Expr],
    /// Indices of the states they determine.
    pub dependent: &'m [usize],
}

/// The model's constraint levels, checking that each has a partition.
pub(crate) fn levels(model: &OdeModel) -> Result<Vec<Level<'_>>, InitError> {
    let mut out = Vec::new();
    if !model.holonomic.is_empty() {
        let part = model.coordinates.as_ref().ok_or(InitError::NoPartition {
            what: "holonomic",
            field: "coordinates",
        })?;
        out.push(Level {
            what: "holonomic",
            constraints: &model.holonomic,
            dependent: &part.dependent,
        });
    }
    if !model.velocity_constraints.is_empty() {
        let part = model.speeds.as_ref().ok_or(InitError::NoPartition {
            what: "velocity",
            field: "speeds",
        })?;
        out.push(Level {
            what: "velocity",
            constraints: &model.velocity_constraints,
            dependent: &part.dependent,
        });
    }
    Ok(out)
}

fn newton(
    model: &OdeModel,
    g: &[Expr],
    dependent: &[usize],
    x: &mut [f64],
    p: &[f64],
    opts: InitOptions,
    what: &'static str,
) -> Result<(), InitError> {
    let exprs = residual_and_jacobian(model, g, dependent, what)?;
    let a = &model.arena;
    let time = model.time;
    let eval = |x: &[f64]| -> Result<Vec<f64>, InitError> {
        let mut values: FxHashMap<Expr, f64> = FxHashMap::default();
        values.insert(time, 0.0);
        values.extend(model.states.iter().copied().zip(x.iter().copied()));
        values.extend(model.parameters.iter().copied().zip(p.iter().copied()));
        // Inputs do not enter constraints; bind them to zero so a stray use is not an error.
        values.extend(model.inputs.iter().map(|&r| (r, 0.0)));
        Ok(a.eval_many(&exprs, |atom| values.get(&atom).copied())?)
    };
    newton_with(g.len(), dependent, x, opts, what, eval)
}

/// The residuals `g` then their Jacobian with respect to the `dependent` states (row-major
/// m × m), as one list so that evaluations share subexpressions.
pub(crate) fn residual_and_jacobian(
    model: &OdeModel,
    g: &[Expr],
    dependent: &[usize],
    what: &'static str,
) -> Result<Vec<Expr>, InitError> {
    let a = &model.arena;
    let m = g.len();
    if dependent.len() != m {
        return Err(InitError::Count {
            what,
            constraints: m,
            dependent: dependent.len(),
        });
    }
    let mut exprs: Vec<Expr> = g.to_vec();
    for &gi in g {
        for &j in dependent {
            exprs.push(a.diff(gi, model.states[j])?);
        }
    }
    Ok(exprs)
}

/// Damped Newton on `m` constraints for the `dependent` entries of `x`; `eval(x)` returns the
/// residuals then the row-major Jacobian.
pub(crate) fn newton_with(
    m: usize,
    dependent: &[usize],
    x: &mut [f64],
    opts: InitOptions,
    what: &'static str,
    mut eval: impl FnMut(&[f64]) -> Result<Vec<f64>, InitError>,
) -> Result<(), InitError> {
    let mut solver =
        MassSolver::new(m, &vec![true; m * m]).expect("a full pattern has no empty row");
    let worst = |v: &[f64]| {
        v[..m]
            .iter()
            .enumerate()
            .fold((0usize, 0.0f64), |acc, (i, r)| {
                if r.abs() > acc.1 || r.is_nan() {
                    (i, r.abs())
                } else {
                    acc
                }
            })
    };
    let mut v = eval(x)?;
    let mut delta = vec![0.0; m];
    for iter in 0..=opts.max_iter {
        if let Some(i) = v.iter().position(|r| !r.is_finite()) {
            return Err(InitError::NonFinite { what, index: i % m });
        }
        let (index, residual) = worst(&v);
        if residual <= opts.tol {
            return Ok(());
        }
        if iter == opts.max_iter {
            return Err(InitError::NoConvergence {
                what,
                iterations: iter,
                residual,
                index,
            });
        }
        let neg: Vec<f64> = v[..m].iter().map(|r| -r).collect();
        solver
            .solve(&v[m..], &neg, &mut delta)
            .map_err(|s| InitError::Singular { what, row: s.row })?;
        // Damped step: halve until the largest residual decreases (at most 20 halvings).
        let x_old: Vec<f64> = x.to_vec();
        let mut lambda = 1.0;
        loop {
            for (k, &j) in dependent.iter().enumerate() {
                x[j] = x_old[j] + lambda * delta[k];
            }
            let trial = eval(x)?;
            let (_, r) = worst(&trial);
            if r < residual || lambda < 1e-6 {
                v = trial;
                break;
            }
            lambda *= 0.5;
        }
    }
    unreachable!("the loop returns at max_iter")
}
