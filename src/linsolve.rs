//! The solve `M · ẋ = F` for the explicit right-hand side, planned once from the symbolic sparsity of
//! `M`.
//!
//! Multibody models in `sympy-ode/1` form are block-structured: the kinematic rows (`q̇ = u`) and the
//! activation rows are rows of the identity, and only the dynamical block is dense (the tutorial:
//! 10 × 10 with one dense 4 × 4 block). The plan solves every row that has a single unknown among the
//! columns not yet solved directly (forward substitution in structural order), and the rest with the
//! dense LU with partial pivoting of the ode crate ([`sinew_ode::Lu`]: its own elimination below 64
//! unknowns, faer's blocked LU from there). Everything is allocated when the plan is made; a solve
//! allocates nothing. A pivot below `b·ε·max|M_block|` (`b` the block's size) is reported as
//! singular, naming the row of `M` elimination took that pivot from.

use sinew_ode::Lu;

/// One row solved directly: `ẋ[col] = (F[row] − Σ M[row][k]·ẋ[k]) / M[row][col]` over the already
/// known columns `k`.
#[derive(Debug, Clone)]
pub(crate) struct DirectRow {
    pub(crate) row: usize,
    pub(crate) col: usize,
    pub(crate) known: Vec<usize>,
}

/// A reusable plan and workspace for `M ẋ = F` with a fixed sparsity pattern.
#[derive(Debug)]
pub struct MassSolver {
    n: usize,
    pub(crate) direct: Vec<DirectRow>,
    /// Rows and columns of the dense remainder, and the solved columns each block row couples to.
    pub(crate) block_rows: Vec<usize>,
    pub(crate) block_cols: Vec<usize>,
    pub(crate) block_known: Vec<usize>,
    /// The dense block's factors (a workspace: its contents do not outlive a solve).
    lu: Lu,
    rhs: Vec<f64>,
}

impl Clone for MassSolver {
    fn clone(&self) -> Self {
        MassSolver {
            n: self.n,
            direct: self.direct.clone(),
            block_rows: self.block_rows.clone(),
            block_cols: self.block_cols.clone(),
            block_known: self.block_known.clone(),
            lu: Lu::new(self.block_rows.len()),
            rhs: self.rhs.clone(),
        }
    }
}

/// The dense part of `M` is singular at the current arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularMass {
    /// Row of `M` (equation) where elimination found no usable pivot: a direct row's own, or the
    /// row the dense block's failing elimination step took its pivot from.
    pub row: usize,
}

impl MassSolver {
    /// Plans the solve for an `n × n` matrix whose structurally nonzero entries are
    /// `nonzero[i*n + j]` (row-major). Fails with the offending row if the pattern is structurally
    /// singular (a row with no entry at all).
    pub fn new(n: usize, nonzero: &[bool]) -> Result<MassSolver, SingularMass> {
        assert_eq!(nonzero.len(), n * n, "pattern must be n*n");
        let mut row_done = vec![false; n];
        let mut col_done = vec![false; n];
        let mut direct = Vec::new();
        loop {
            let mut progressed = false;
            for i in 0..n {
                if row_done[i] {
                    continue;
                }
                let open: Vec<usize> = (0..n)
                    .filter(|&j| nonzero[i * n + j] && !col_done[j])
                    .collect();
                if open.is_empty() {
                    if (0..n).all(|j| !nonzero[i * n + j]) {
                        return Err(SingularMass { row: i });
                    }
                    continue;
                }
                if open.len() == 1 {
                    let col = open[0];
                    let known = (0..n).filter(|&j| j != col && nonzero[i * n + j]).collect();
                    direct.push(DirectRow { row: i, col, known });
                    row_done[i] = true;
                    col_done[col] = true;
                    progressed = true;
                }
            }
            if !progressed {
                break;
            }
        }
        let block_rows: Vec<usize> = (0..n).filter(|&i| !row_done[i]).collect();
        let block_cols: Vec<usize> = (0..n).filter(|&j| !col_done[j]).collect();
        if block_rows.len() != block_cols.len() {
            return Err(SingularMass {
                row: block_rows.first().copied().unwrap_or(0),
            });
        }
        let block_known = (0..n)
            .filter(|&j| col_done[j] && block_rows.iter().any(|&i| nonzero[i * n + j]))
            .collect();
        let m = block_rows.len();
        Ok(MassSolver {
            n,
            direct,
            block_rows,
            block_cols,
            block_known,
            lu: Lu::new(m),
            rhs: vec![0.0; m],
        })
    }

    /// Size of the dense block solved by LU.
    pub fn block_size(&self) -> usize {
        self.block_rows.len()
    }

    /// Solves `M ẋ = F` (`m` row-major `n × n`) into `xdot`.
    pub fn solve(&mut self, m: &[f64], f: &[f64], xdot: &mut [f64]) -> Result<(), SingularMass> {
        self.factor(m)?;
        self.solve_factored(m, f, xdot);
        Ok(())
    }

    /// Checks the direct rows' pivots of `m` (row-major `n × n`) and factors its dense block, for
    /// any number of [`MassSolver::solve_factored`] calls with the same `m`.
    pub fn factor(&mut self, m: &[f64]) -> Result<(), SingularMass> {
        let n = self.n;
        for d in &self.direct {
            let p = m[d.row * n + d.col];
            if p == 0.0 || !p.is_finite() {
                return Err(SingularMass { row: d.row });
            }
        }
        let b = self.block_rows.len();
        if b == 0 {
            return Ok(());
        }
        let mut scale = 0.0f64;
        let block = self.lu.matrix_mut();
        for (r, &i) in self.block_rows.iter().enumerate() {
            for (c, &j) in self.block_cols.iter().enumerate() {
                let v = m[i * n + j];
                block[r * b + c] = v;
                scale = scale.max(v.abs());
            }
        }
        let tiny = scale * f64::EPSILON * b as f64;
        self.lu
            .factor_with_threshold(tiny)
            .map_err(|k| SingularMass {
                row: self.block_rows[self.lu.pivot_row(k)],
            })
    }

    /// Solves `M ẋ = F` into `xdot` with the `m` the last successful [`MassSolver::factor`] had.
    pub fn solve_factored(&mut self, m: &[f64], f: &[f64], xdot: &mut [f64]) {
        let n = self.n;
        for d in &self.direct {
            let mut s = f[d.row];
            for &k in &d.known {
                s -= m[d.row * n + k] * xdot[k];
            }
            xdot[d.col] = s / m[d.row * n + d.col];
        }
        if self.block_rows.is_empty() {
            return;
        }
        for (r, &i) in self.block_rows.iter().enumerate() {
            let mut s = f[i];
            for &k in &self.block_known {
                s -= m[i * n + k] * xdot[k];
            }
            self.rhs[r] = s;
        }
        self.lu.solve(&mut self.rhs);
        for (c, &j) in self.block_cols.iter().enumerate() {
            xdot[j] = self.rhs[c];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tutorial's structure: identity rows around a dense block; compare with a dense solve
    /// by Gaussian elimination done independently (Cramer's rule on the 2 × 2 block).
    #[test]
    fn block_structure_is_found_and_solved() {
        // x0' = F0; [a b; c d] [x1' x2'] = [F1 - e x0', F2]; x3' = F3 / 2
        let n = 4;
        let (a, b, c, d, e) = (2.0, 1.0, -1.0, 3.0, 0.5);
        #[rustfmt::skip]
        let m = vec![
            1.0, 0.0, 0.0, 0.0,
            e,   a,   b,   0.0,
            0.0, c,   d,   0.0,
            0.0, 0.0, 0.0, 2.0,
        ];
        let pattern: Vec<bool> = m.iter().map(|&v| v != 0.0).collect();
        let mut s = MassSolver::new(n, &pattern).unwrap();
        assert_eq!(s.block_size(), 2);
        let f = [1.0, 2.0, 3.0, 4.0];
        let mut x = [0.0; 4];
        s.solve(&m, &f, &mut x).unwrap();
        let r1 = f[1] - e * f[0];
        let det = a * d - b * c;
        let want = [
            f[0],
            (r1 * d - b * f[2]) / det,
            (a * f[2] - c * r1) / det,
            2.0,
        ];
        for (g, w) in x.iter().zip(want) {
            // a handful of flops on O(1) numbers: a few ulps
            assert!((g - w).abs() < 1e-15, "{x:?} vs {want:?}");
        }
    }

    #[test]
    fn singular_block_names_a_row() {
        let m = vec![1.0, 2.0, 2.0, 4.0];
        let mut s = MassSolver::new(2, &[true; 4]).unwrap();
        let mut x = [0.0; 2];
        assert!(s.solve(&m, &[1.0, 1.0], &mut x).is_err());
        assert_eq!(
            MassSolver::new(2, &[true, true, false, false]).unwrap_err(),
            SingularMass { row: 1 }
        );
    }

    /// The row named is the one elimination took the failing pivot from: here step 0 takes row 1
    /// (the larger first entry), after which the second column of both remaining rows is zero,
    /// so step 1 fails with row 0 in the pivot position.
    #[test]
    fn singular_block_names_the_pivot_row() {
        #[rustfmt::skip]
        let m = vec![
            1.0, 1.0, 1.0,
            2.0, 2.0, 3.0,
            1.0, 1.0, 5.0,
        ];
        let mut s = MassSolver::new(3, &[true; 9]).unwrap();
        let mut x = [0.0; 3];
        assert_eq!(
            s.solve(&m, &[1.0, 1.0, 1.0], &mut x),
            Err(SingularMass { row: 0 })
        );
    }

    /// A block of 70 unknowns goes to faer's LU: its solution satisfies the equations, a block
    /// made singular reports the row, and faer's pivot rows are the unblocked elimination's (the
    /// rows named and the static pivot order do not depend on the backend where no two candidates
    /// tie).
    #[test]
    fn large_block_uses_faer_and_names_rows_alike() {
        let b = 70;
        // Diagonally weighted pseudo-random entries: well conditioned, pivots off the diagonal.
        let entry = |i: usize, j: usize| {
            let h = ((i * 7919 + j * 104_729 + 13) % 1000) as f64 / 1000.0 - 0.5;
            if (i + 3) % b == j { 4.0 + h } else { h }
        };
        let m: Vec<f64> = (0..b * b).map(|k| entry(k / b, k % b)).collect();
        let f: Vec<f64> = (0..b).map(|i| (i as f64).sin()).collect();
        let mut s = MassSolver::new(b, &vec![true; b * b]).unwrap();
        let mut x = vec![0.0; b];
        s.solve(&m, &f, &mut x).unwrap();
        for i in 0..b {
            let r: f64 = (0..b).map(|j| m[i * b + j] * x[j]).sum::<f64>() - f[i];
            // O(1) entries and solution, condition number O(10): residual a few hundred ulps
            assert!(r.abs() < 1e-12, "row {i}: residual {r}");
        }
        let (mut own, mut fa) = (Lu::with_backend(b, false), Lu::with_backend(b, true));
        own.matrix_mut().copy_from_slice(&m);
        fa.matrix_mut().copy_from_slice(&m);
        own.factor().unwrap();
        fa.factor().unwrap();
        for k in 0..b {
            assert_eq!(own.pivot_row(k), fa.pivot_row(k), "step {k}");
        }
        // Row 5 a copy of row 2: singular; the failing step's pivot row is one of the two.
        let mut sing = m.clone();
        for j in 0..b {
            sing[5 * b + j] = sing[2 * b + j];
        }
        let e = s.solve(&sing, &f, &mut x).unwrap_err();
        assert!(e.row == 2 || e.row == 5, "{e:?}");
    }
}
