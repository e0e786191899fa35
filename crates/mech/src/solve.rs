//! Symbolic solution of small square linear systems `A X = B`, with the pivots chosen numerically.
//!
//! Gaussian elimination on expressions is cheap on a hash-consed DAG (O(n²(n+k)) new nodes), but the
//! pivots must be nonzero: SymPy's symbolic LU picks the first entry not *syntactically* zero, which
//! may vanish identically or at the states of interest and give NaN or wrong numbers (sympy#24780).
//! Here the matrix is evaluated at a pseudo-random sample point (each atom a value in [0.3, 1.2]) and
//! elimination with complete pivoting on those numbers fixes the pivot order; the same steps are then
//! replayed symbolically. A pivot that is (relatively) zero at the sample point means the system is
//! singular for almost every state: the columns left without a pivot are reported.

use sinew_sym::{Arena, Expr};

/// Relative size below which a sample pivot counts as zero: the sample values are O(1) and the
/// matrix entries are short expressions in them, so a genuinely nonzero pivot is far above rounding
/// (≈1e-16 relative), while a singular matrix leaves pivots at rounding level.
const PIVOT_TOL: f64 = 1e-10;

/// The system is singular: these columns (unknowns) are not determined.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Singular {
    pub(crate) columns: Vec<usize>,
}

fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A deterministic pseudo-random value in [0.3, 1.2] for an atom.
pub(crate) fn sample_value(atom: Expr, seed: u64) -> f64 {
    let h = splitmix((atom.index() as u64) ^ splitmix(seed.wrapping_add(0xA5A5)));
    0.3 + 0.9 * ((h >> 11) as f64 / (1u64 << 53) as f64)
}

fn is_zero(a: &Arena, e: Expr) -> bool {
    a.as_number(e).is_some_and(|n| n.is_zero())
}

/// Solves `A X = B` for `X`. `a` is `n×n` and `b` is `n×k`, both row-major; the result is `n×k`
/// row-major.
pub(crate) fn solve(
    arena: &Arena,
    n: usize,
    a: &[Expr],
    k: usize,
    b: &[Expr],
) -> Result<Vec<Expr>, Singular> {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n * k);
    if n == 0 {
        return Ok(Vec::new());
    }
    let zero_cols: Vec<usize> = (0..n)
        .filter(|&j| (0..n).all(|i| is_zero(arena, a[i * n + j])))
        .collect();
    if !zero_cols.is_empty() {
        return Err(Singular { columns: zero_cols });
    }
    let mut num = sample(arena, a);
    let mut sym = a.to_vec();
    let mut rhs = b.to_vec();
    let scale = num
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    let mut rows: Vec<usize> = (0..n).collect();
    let mut cols: Vec<usize> = (0..n).collect();
    let mut pivots: Vec<(usize, usize)> = Vec::with_capacity(n);
    while !rows.is_empty() {
        let mut best: Option<(usize, usize, f64)> = None;
        for &i in &rows {
            for &j in &cols {
                let v = num[i * n + j].abs();
                if is_zero(arena, sym[i * n + j]) || !v.is_finite() {
                    continue;
                }
                if best.is_none_or(|(_, _, m)| v > m) {
                    best = Some((i, j, v));
                }
            }
        }
        let (pi, pj) = match best {
            Some((i, j, v)) if v > PIVOT_TOL * scale => (i, j),
            _ => {
                let mut left = cols.clone();
                left.sort_unstable();
                return Err(Singular { columns: left });
            }
        };
        rows.retain(|&r| r != pi);
        cols.retain(|&c| c != pj);
        let piv = sym[pi * n + pj];
        let inv = arena.recip(piv);
        for &r in &rows {
            let f = num[r * n + pj] / num[pi * n + pj];
            for &c in &cols {
                num[r * n + c] -= f * num[pi * n + c];
            }
            num[r * n + pj] = 0.0;
            let e = sym[r * n + pj];
            if is_zero(arena, e) {
                continue;
            }
            let l = arena.mul(e, inv);
            for &c in &cols {
                let s = sym[pi * n + c];
                if !is_zero(arena, s) {
                    sym[r * n + c] = arena.sub(sym[r * n + c], arena.mul(l, s));
                }
            }
            sym[r * n + pj] = arena.int(0);
            for c in 0..k {
                let s = rhs[pi * k + c];
                if !is_zero(arena, s) {
                    rhs[r * k + c] = arena.sub(rhs[r * k + c], arena.mul(l, s));
                }
            }
        }
        pivots.push((pi, pj));
    }
    // Back substitution, last pivot first: row pᵢ involves only its own and later pivot columns.
    let mut x = vec![arena.int(0); n * k];
    for s in (0..n).rev() {
        let (pi, pj) = pivots[s];
        let inv = arena.recip(sym[pi * n + pj]);
        for c in 0..k {
            let mut terms = vec![rhs[pi * k + c]];
            for &(_, qj) in &pivots[s + 1..] {
                let coef = sym[pi * n + qj];
                if !is_zero(arena, coef) {
                    terms.push(arena.neg(arena.mul(coef, x[qj * k + c])));
                }
            }
            x[pj * k + c] = arena.mul(arena.sum(terms), inv);
        }
    }
    Ok(x)
}

/// The entries of `a` at a sample point with every value finite, trying a few seeds (an entry like
/// `√(x − 1)` may be undefined at the first); non-finite values left at the end count as zero.
fn sample(arena: &Arena, a: &[Expr]) -> Vec<f64> {
    let mut last = Vec::new();
    for seed in 0..4 {
        let v = arena
            .eval_many(a, |atom| Some(sample_value(atom, seed)))
            .expect("every atom is bound");
        if v.iter().all(|x| x.is_finite()) {
            return v;
        }
        last = v;
    }
    last.into_iter()
        .map(|x| if x.is_finite() { x } else { 0.0 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_dense_symbolic_system() {
        let ar = Arena::new();
        let [x, y] = [ar.symbol("x"), ar.symbol("y")];
        // [[x, 1], [y, 2]] X = [1, 0]
        let a = [x, ar.int(1), y, ar.int(2)];
        let b = [ar.int(1), ar.int(0)];
        let sol = solve(&ar, 2, &a, 1, &b).unwrap();
        let v = ar
            .eval_many(&sol, |e| Some(if e == x { 3.0 } else { 5.0 }))
            .unwrap();
        // det = 2x - y = 1; X = [2, -y] / det = [2, -5]
        assert!(
            (v[0] - 2.0).abs() < 1e-14 && (v[1] + 5.0).abs() < 1e-14,
            "{v:?}"
        );
    }

    #[test]
    fn detects_structural_and_numeric_singularity() {
        let ar = Arena::new();
        let x = ar.symbol("x");
        let z = ar.int(0);
        let err = solve(&ar, 2, &[x, z, x, z], 1, &[z, z]).unwrap_err();
        assert_eq!(err.columns, vec![1]);
        // Rank one: second row is twice the first.
        let two_x = ar.mul(ar.int(2), x);
        let a = [x, ar.int(1), two_x, ar.int(2)];
        let err = solve(&ar, 2, &a, 1, &[z, z]).unwrap_err();
        assert_eq!(err.columns.len(), 1);
    }
}
