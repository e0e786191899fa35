//! Linear extraction: writing expressions known to be linear in some atoms as `A·v + b`.
//!
//! This is how mass matrices are formed: Kane's equations are linear in the `u'`, so `A` is the mass
//! matrix and `−b` the forcing. `A_ij = ∂e_i/∂v_j` and `b = e|_{v=0}`, each one memoised DAG walk.

use crate::arena::Arena;
use crate::error::{Result, SymError};
use crate::hash::{FxHashMap, FxHashSet};
use crate::node::Expr;

/// The result of [`Arena::linear_coefficients`]: `exprs[i] = Σ_j matrix[i][j]·vars[j] + remainder[i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Linear {
    /// Row-major coefficients, `exprs.len()` rows of `vars.len()` entries.
    pub matrix: Vec<Vec<Expr>>,
    /// The part free of the atoms.
    pub remainder: Vec<Expr>,
}

impl Arena {
    /// Splits `exprs` into coefficients of the atoms `vars` and a remainder.
    ///
    /// Errors if a `var` is not an atom, or if a coefficient still depends on one of the `vars`
    /// (the expression is not linear in them).
    pub fn linear_coefficients(&self, exprs: &[Expr], vars: &[Expr]) -> Result<Linear> {
        let mut matrix = vec![Vec::with_capacity(vars.len()); exprs.len()];
        for &v in vars {
            let col = self.diff_many(exprs, v)?;
            for (row, c) in matrix.iter_mut().zip(col) {
                row.push(c);
            }
        }
        let zero = self.int(0);
        let map: FxHashMap<Expr, Expr> = vars.iter().map(|&v| (v, zero)).collect();
        let remainder = self.subs_many(exprs, &map);
        let var_set: FxHashSet<Expr> = vars.iter().copied().collect();
        for (i, row) in matrix.iter().enumerate() {
            if let Some(&v) = self.atoms(row).iter().find(|a| var_set.contains(a)) {
                return Err(SymError::NotLinear {
                    row: i,
                    var: self.display(v).to_string(),
                });
            }
        }
        Ok(Linear { matrix, remainder })
    }
}
