//! The explicit right-hand side `ẋ = M⁻¹F` as expressions, so that one kernel computes `ẋ`.
//!
//! The solve follows the [`MassSolver`] plan: rows with a single unknown are solved by forward
//! substitution, the dense remainder by Gaussian elimination with partial pivoting unrolled into
//! the expression graph, the row swaps written as selects on `|a_rk| > |a_kk|` (a tournament that
//! picks the first largest entry, as the numeric solver does). Structural zeros and ones of `M` fold
//! away when the expressions are built, so the tutorial's 10 × 10 system becomes six substitutions
//! and a 4 × 4 elimination of about 60 selects and 40 multiply-adds, all inside the kernel: no `M`
//! written to memory, no solve in Rust.
//!
//! The kernel also returns the magnitudes of every pivot that is not a constant, and the largest
//! magnitude in the dense block, so the caller can apply the numeric solver's singularity test
//! (`|pivot| ≤ b·ε·max|M_block|`) and fall back to it for the error report.

use sinew_sym::{Arena, Cmp, Expr, Func, Node};

use crate::linsolve::MassSolver;

/// `ẋ` and the quantities to check it by.
pub(crate) struct ExplicitRhs {
    /// `ẋ`, one expression per state.
    pub xdot: Vec<Expr>,
    /// `|pivot|` of each direct row whose diagonal entry is not a constant: must be nonzero.
    pub direct_pivots: Vec<Expr>,
    /// `|pivot|` of each elimination step of the dense block, in order.
    pub block_pivots: Vec<Expr>,
    /// `max |M_block|`, the scale of the singularity test (absent without a dense block).
    pub block_scale: Option<Expr>,
}

fn is_constant(a: &Arena, e: Expr) -> bool {
    matches!(a.node(e), Node::Num(_))
}

/// Builds `ẋ = M⁻¹F` for the row-major `mass` (n × n) and `forcing` along `plan`.
pub(crate) fn explicit_rhs(
    a: &Arena,
    mass: &[Expr],
    forcing: &[Expr],
    plan: &MassSolver,
) -> ExplicitRhs {
    let n = forcing.len();
    let zero = a.int(0);
    let mut xdot = vec![zero; n];
    let mut direct_pivots = Vec::new();
    for d in &plan.direct {
        let known = d.known.iter().map(|&k| a.mul(mass[d.row * n + k], xdot[k]));
        let s = a.sub(forcing[d.row], a.sum(known));
        let pivot = mass[d.row * n + d.col];
        if !is_constant(a, pivot) {
            direct_pivots.push(a.func(Func::Abs, pivot));
        }
        xdot[d.col] = a.div(s, pivot);
    }
    let b = plan.block_rows.len();
    if b == 0 {
        return ExplicitRhs {
            xdot,
            direct_pivots,
            block_pivots: Vec::new(),
            block_scale: None,
        };
    }
    // The augmented block [A | rhs], row by row.
    let mut rows: Vec<Vec<Expr>> = plan
        .block_rows
        .iter()
        .map(|&i| {
            let known = plan
                .block_known
                .iter()
                .map(|&k| a.mul(mass[i * n + k], xdot[k]));
            let rhs = a.sub(forcing[i], a.sum(known));
            let mut row: Vec<Expr> = plan.block_cols.iter().map(|&j| mass[i * n + j]).collect();
            row.push(rhs);
            row
        })
        .collect();
    let scale = rows
        .iter()
        .flat_map(|r| r[..b].iter())
        .map(|&e| a.func(Func::Abs, e))
        .reduce(|m, e| a.max(m, e))
        .expect("a nonempty block");
    let mut block_pivots = Vec::with_capacity(b);
    let mut inverses = Vec::with_capacity(b);
    for k in 0..b {
        for r in k + 1..b {
            let (head, tail) = rows.split_at_mut(r);
            let (top, other) = (&mut head[k], &mut tail[0]);
            let (cand, cur) = (a.func(Func::Abs, other[k]), a.func(Func::Abs, top[k]));
            for (t, o) in top[k..].iter_mut().zip(&mut other[k..]) {
                let (tv, ov) = (*t, *o);
                *t = a.select(Cmp::Gt, cand, cur, ov, tv);
                *o = a.select(Cmp::Gt, cand, cur, tv, ov);
            }
        }
        let pivot = rows[k][k];
        block_pivots.push(a.func(Func::Abs, pivot));
        let inv = a.recip(pivot);
        inverses.push(inv);
        let (head, tail) = rows.split_at_mut(k + 1);
        let top = &head[k];
        for row in tail {
            let l = a.mul(row[k], inv);
            if matches!(a.node(l), Node::Num(c) if c.is_zero()) {
                continue;
            }
            for (e, &t) in row[k + 1..].iter_mut().zip(&top[k + 1..]) {
                *e = a.sub(*e, a.mul(l, t));
            }
        }
    }
    let mut sol = vec![zero; b];
    for k in (0..b).rev() {
        let tail = (k + 1..b).map(|c| a.mul(rows[k][c], sol[c]));
        sol[k] = a.mul(a.sub(rows[k][b], a.sum(tail)), inverses[k]);
    }
    for (c, &j) in plan.block_cols.iter().enumerate() {
        xdot[j] = sol[c];
    }
    ExplicitRhs {
        xdot,
        direct_pivots,
        block_pivots,
        block_scale: Some(scale),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 × 3 system with one direct row and a 2 × 2 block whose first column starts small, so the
    /// pivoting select must swap: compare with the numeric solver at points where either row wins.
    #[test]
    fn symbolic_solve_matches_the_numeric_solver() {
        let a = Arena::new();
        let (x, y) = (a.symbol("x"), a.symbol("y"));
        let one = a.int(1);
        let zero = a.int(0);
        // M = [[1, 0, 0], [x, x, 1], [0, 1, y]], F = [y, 2, x*y]
        let mass = vec![one, zero, zero, x, x, one, zero, one, y];
        let forcing = vec![y, a.int(2), a.mul(x, y)];
        let pattern: Vec<bool> = mass
            .iter()
            .map(|&e| !matches!(a.node(e), Node::Num(c) if c.is_zero()))
            .collect();
        let mut plan = MassSolver::new(3, &pattern).unwrap();
        let e = explicit_rhs(&a, &mass, &forcing, &plan);
        assert_eq!(e.block_pivots.len(), 2);
        for &(xv, yv) in &[(1e-3, 2.0), (3.0, 0.5), (-2.0, -4.0)] {
            let vals = a
                .eval_many(&e.xdot, |s| {
                    if s == x {
                        Some(xv)
                    } else if s == y {
                        Some(yv)
                    } else {
                        None
                    }
                })
                .unwrap();
            let m = [1.0, 0.0, 0.0, xv, xv, 1.0, 0.0, 1.0, yv];
            let f = [yv, 2.0, xv * yv];
            let mut want = [0.0; 3];
            plan.solve(&m, &f, &mut want).unwrap();
            for (g, w) in vals.iter().zip(want) {
                // the same pivots and operations up to reassociation: a few ulps of O(1) values
                assert!(
                    (g - w).abs() <= 1e-13 * w.abs().max(1.0),
                    "{vals:?} vs {want:?}"
                );
            }
        }
    }
}
