//! The explicit right-hand side `ẋ = M⁻¹F` as expressions, so that one kernel computes `ẋ`.
//!
//! The solve follows the [`MassSolver`] plan: rows with a single unknown are solved by forward
//! substitution, the dense remainder by Gaussian elimination unrolled into the expression graph.
//! Structural zeros and ones of `M` fold away when the expressions are built, so the tutorial's
//! 10 × 10 system becomes six substitutions and a 4 × 4 elimination of about 40 multiply-adds,
//! all inside the kernel: no `M` written to memory, no solve in Rust.
//!
//! **Pivoting.** With a [`pivot_order`] (partial pivoting done once, numerically, at the model's
//! initial state and parameters) the block rows are permuted up front and eliminated without
//! branches: *static pivoting*, as sparse direct solvers refactorise with a fixed order. The kernel
//! then returns, per step, `|pivot|` and the largest candidate below it, and the caller accepts
//! the result only under the threshold test `|pivot| ≥ τ·max|candidates|` with
//! [`PIVOT_THRESHOLD`] `τ = 0.1` (element growth at most `1 + 1/τ = 11` per step, the threshold
//! pivoting of MA48 and UMFPACK). Where it fails the caller falls back to the numeric solver with
//! partial pivoting, so accuracy never depends on the order chosen at `x₀`. Without an order (the
//! block is singular or not finite at `x₀`) the row swaps are written as selects on
//! `|a_rk| > |a_kk|`, a tournament that picks the first largest entry as the numeric solver does.
//!
//! Either way the kernel also returns the magnitudes of every pivot that is not a constant, and
//! the sum of the magnitudes in the dense block `s = Σ|M_block|`, so the caller can apply the
//! singularity test `|pivot| ≤ b·ε·s` and fall back to the numeric solver (whose test, with
//! `max|M_block| ≤ s`, is never stricter) for the error report.

use sinew_ode::Lu;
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
    /// With static pivoting: `max |candidate|` below the pivot of each step but the last, for the
    /// threshold test (empty with in-kernel pivoting).
    pub block_candidates: Vec<Expr>,
    /// `Σ |M_block|`, the scale of the singularity test (absent without a dense block): at least
    /// the numeric solver's `max |M_block|`, at most `b²` times it.
    pub block_scale: Option<Expr>,
}

/// The threshold `τ` of the static-pivoting test `|pivot| ≥ τ·max|candidates|`.
pub(crate) const PIVOT_THRESHOLD: f64 = 0.1;

/// The order in which partial pivoting picks the dense block's rows (indices into
/// `plan.block_rows`), computed numerically with the entries of `M` evaluated by `value`; `None`
/// when an entry cannot be evaluated or is not finite, or the block is singular there.
pub(crate) fn pivot_order(
    a: &Arena,
    mass: &[Expr],
    plan: &MassSolver,
    value: impl Fn(Expr) -> Option<f64>,
) -> Option<Vec<usize>> {
    let n = (mass.len() as f64).sqrt() as usize;
    let b = plan.block_rows.len();
    let entries: Vec<Expr> = plan
        .block_rows
        .iter()
        .flat_map(|&i| plan.block_cols.iter().map(move |&j| mass[i * n + j]))
        .collect();
    let m = a.eval_many(&entries, value).ok()?;
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    partial_pivoting_order(&m, b)
}

/// The rows of the row-major `b × b` matrix `m` that partial pivoting takes as pivots, in order
/// (the first largest candidate of each column, as the kernel's tournament picks it); `None` at a
/// zero or non-finite pivot. The ode crate's unblocked elimination at every size, so the choice is
/// exactly the textbook one (faer's blocked LU, which the numeric solver uses from 64 unknowns,
/// rounds differently and could break a near tie the other way).
fn partial_pivoting_order(m: &[f64], b: usize) -> Option<Vec<usize>> {
    let mut lu = Lu::with_backend(b, false);
    lu.matrix_mut().copy_from_slice(m);
    lu.factor().ok()?;
    Some((0..b).map(|k| lu.pivot_row(k)).collect())
}

fn is_constant(a: &Arena, e: Expr) -> bool {
    matches!(a.node(e), Node::Num(_))
}

/// Builds `ẋ = M⁻¹F` for the row-major `mass` (n × n) and `forcing` along `plan`, with the block
/// rows taken in `order` (static pivoting, see the module docs) or pivoted by selects.
pub(crate) fn explicit_rhs(
    a: &Arena,
    mass: &[Expr],
    forcing: &[Expr],
    plan: &MassSolver,
    order: Option<&[usize]>,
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
            block_candidates: Vec::new(),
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
    // Σ|M_block| rather than max|M_block|: a sum of magnitudes is one add per entry where the
    // IEEE maximum is a compare-and-branch sequence (the tutorial's rhs kernel: 1530 → 1496
    // instructions per scalar evaluation, 2564 → 2502 per two-lane one, callgrind), it carries a
    // NaN or ∞ of any entry (Rust's `f64::max` in the numeric solver drops NaN), and it bounds
    // the maximum from above, so the kernel's singularity threshold is never looser than the
    // numeric solver's.
    let scale = a.sum(
        rows.iter()
            .flat_map(|r| r[..b].iter())
            .map(|&e| a.func(Func::Abs, e)),
    );
    if let Some(order) = order {
        let mut taken: Vec<Option<Vec<Expr>>> = rows.into_iter().map(Some).collect();
        rows = order
            .iter()
            .map(|&i| taken[i].take().expect("order is a permutation"))
            .collect();
    }
    let mut block_pivots = Vec::with_capacity(b);
    let mut block_candidates = Vec::new();
    let mut inverses = Vec::with_capacity(b);
    for k in 0..b {
        if order.is_some() {
            let cand = rows[k + 1..]
                .iter()
                .map(|r| a.func(Func::Abs, r[k]))
                .reduce(|m, e| a.max(m, e));
            block_candidates.extend(cand);
        }
        for r in (k + 1..b).filter(|_| order.is_none()) {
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
        block_candidates,
        block_scale: Some(scale),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 × 3 system with one direct row and a 2 × 2 block whose first column starts small, so the
    /// pivoting select must swap: compare with the numeric solver at points where either row wins.
    /// `M = [[1, 0, 0], [x, x, 1], [0, 1, y]]`, `F = [y, 2, x·y]`: one direct row and a 2 × 2 block.
    fn three_by_three(a: &Arena) -> (Expr, Expr, Vec<Expr>, Vec<Expr>, MassSolver) {
        let (x, y) = (a.symbol("x"), a.symbol("y"));
        let (one, zero) = (a.int(1), a.int(0));
        let mass = vec![one, zero, zero, x, x, one, zero, one, y];
        let forcing = vec![y, a.int(2), a.mul(x, y)];
        let pattern: Vec<bool> = mass
            .iter()
            .map(|&e| !matches!(a.node(e), Node::Num(c) if c.is_zero()))
            .collect();
        let plan = MassSolver::new(3, &pattern).unwrap();
        (x, y, mass, forcing, plan)
    }

    #[test]
    fn symbolic_solve_matches_the_numeric_solver() {
        let a = Arena::new();
        let (x, y, mass, forcing, mut plan) = three_by_three(&a);
        let e = explicit_rhs(&a, &mass, &forcing, &plan, None);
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

    /// Static pivoting: the order chosen at `x = 10⁻³` takes the second block row first; the
    /// branch-free solve in that order matches the numeric solver where the order is still good,
    /// and the threshold test rejects it where the first row has become the far larger candidate.
    #[test]
    fn static_order_solves_and_its_threshold_test_rejects_a_bad_order() {
        let a = Arena::new();
        let (x, _, mass, forcing, mut plan) = three_by_three(&a);
        let at = |xv: f64, yv: f64| move |s: Expr| Some(if s == x { xv } else { yv });
        let order = pivot_order(&a, &mass, &plan, at(1e-3, 2.0)).unwrap();
        assert_eq!(order, vec![1, 0]);
        let e = explicit_rhs(&a, &mass, &forcing, &plan, Some(&order));
        assert_eq!(e.block_candidates.len(), 1);
        for &(xv, yv, good) in &[(1e-3, 2.0, true), (3.0, 0.5, true), (20.0, 0.5, false)] {
            let vals = a.eval_many(&e.xdot, at(xv, yv)).unwrap();
            let pivot = a.eval_many(&e.block_pivots[..1], at(xv, yv)).unwrap()[0];
            let cand = a.eval_many(&e.block_candidates, at(xv, yv)).unwrap()[0];
            assert_eq!(pivot >= PIVOT_THRESHOLD * cand, good, "x = {xv}");
            let m = [1.0, 0.0, 0.0, xv, xv, 1.0, 0.0, 1.0, yv];
            let f = [yv, 2.0, xv * yv];
            let mut want = [0.0; 3];
            plan.solve(&m, &f, &mut want).unwrap();
            for (g, w) in vals.iter().zip(want) {
                // other pivots than the numeric solver's at x = 3 and 20: a few ulps of the
                // growth factor (≤ 21 here) times O(1) values
                assert!(
                    (g - w).abs() <= 1e-12 * w.abs().max(1.0),
                    "{vals:?} vs {want:?}"
                );
            }
        }
        // no order where the block is singular at the point
        assert_eq!(pivot_order(&a, &mass, &plan, at(1.0, 1.0)), None);
    }

    /// The textbook partial pivoting the order used to be computed by (first largest candidate,
    /// rows swapped, every entry below updated): the ode crate's elimination picks the same rows,
    /// on random blocks of every size the fixed-size paths cover and beyond, ties included.
    #[test]
    fn pivot_order_is_textbook_partial_pivoting() {
        fn textbook(mut m: Vec<f64>, b: usize) -> Option<Vec<usize>> {
            let mut order: Vec<usize> = (0..b).collect();
            for k in 0..b {
                let mut best = k;
                for r in k + 1..b {
                    if m[r * b + k].abs() > m[best * b + k].abs() {
                        best = r;
                    }
                }
                if m[best * b + k] == 0.0 {
                    return None;
                }
                if best != k {
                    for c in 0..b {
                        m.swap(k * b + c, best * b + c);
                    }
                    order.swap(k, best);
                }
                let inv = 1.0 / m[k * b + k];
                for r in k + 1..b {
                    let l = m[r * b + k] * inv;
                    for c in k + 1..b {
                        m[r * b + c] -= l * m[k * b + c];
                    }
                }
            }
            Some(order)
        }
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut swapped = 0;
        for b in (1..=20).chain([31, 64, 70]) {
            for trial in 0..20 {
                // Entries on a coarse grid (ties of magnitude are common) or continuous.
                let m: Vec<f64> = (0..b * b)
                    .map(|_| {
                        let u = (next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                        if trial % 2 == 0 { (u * 8.0).round() } else { u }
                    })
                    .collect();
                let want = textbook(m.clone(), b);
                assert_eq!(
                    partial_pivoting_order(&m, b),
                    want,
                    "b = {b}, trial {trial}"
                );
                if let Some(o) = want {
                    swapped += o.iter().enumerate().filter(|&(k, &r)| k != r).count();
                }
            }
        }
        assert!(
            swapped > 1000,
            "the blocks pivot off the diagonal: {swapped}"
        );
    }
}
