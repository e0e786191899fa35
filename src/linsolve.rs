//! The solve `M · ẋ = F` for the explicit right-hand side, planned once from the symbolic sparsity of
//! `M`.
//!
//! Multibody models in `sympy-ode/1` form are block-structured: the kinematic rows (`q̇ = u`) and the
//! activation rows are rows of the identity, and only the dynamical block is dense (the tutorial:
//! 10 × 10 with one dense 4 × 4 block). The plan solves every row that has a single unknown among the
//! columns not yet solved directly (forward substitution in structural order), and the rest with a
//! dense LU with partial pivoting. Everything is allocated when the plan is made; a solve allocates
//! nothing. A pivot below `n·ε·max|M_block|` is reported as singular, naming the row.

/// One row solved directly: `ẋ[col] = (F[row] − Σ M[row][k]·ẋ[k]) / M[row][col]` over the already
/// known columns `k`.
#[derive(Debug, Clone)]
pub(crate) struct DirectRow {
    pub(crate) row: usize,
    pub(crate) col: usize,
    pub(crate) known: Vec<usize>,
}

/// A reusable plan and workspace for `M ẋ = F` with a fixed sparsity pattern.
#[derive(Debug, Clone)]
pub struct MassSolver {
    n: usize,
    pub(crate) direct: Vec<DirectRow>,
    /// Rows and columns of the dense remainder, and the solved columns each block row couples to.
    pub(crate) block_rows: Vec<usize>,
    pub(crate) block_cols: Vec<usize>,
    pub(crate) block_known: Vec<usize>,
    lu: Vec<f64>,
    rhs: Vec<f64>,
    perm: Vec<usize>,
}

/// The dense part of `M` is singular at the current arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularMass {
    /// Row of `M` (equation) where elimination found no usable pivot.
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
            lu: vec![0.0; m * m],
            rhs: vec![0.0; m],
            perm: vec![0; m],
        })
    }

    /// Size of the dense block solved by LU.
    pub fn block_size(&self) -> usize {
        self.block_rows.len()
    }

    /// Solves `M ẋ = F` (`m` row-major `n × n`) into `xdot`.
    pub fn solve(&mut self, m: &[f64], f: &[f64], xdot: &mut [f64]) -> Result<(), SingularMass> {
        let n = self.n;
        for d in &self.direct {
            let mut s = f[d.row];
            for &k in &d.known {
                s -= m[d.row * n + k] * xdot[k];
            }
            let p = m[d.row * n + d.col];
            if p == 0.0 || !p.is_finite() {
                return Err(SingularMass { row: d.row });
            }
            xdot[d.col] = s / p;
        }
        let b = self.block_rows.len();
        if b == 0 {
            return Ok(());
        }
        let mut scale = 0.0f64;
        for (r, &i) in self.block_rows.iter().enumerate() {
            let mut s = f[i];
            for &k in &self.block_known {
                s -= m[i * n + k] * xdot[k];
            }
            self.rhs[r] = s;
            for (c, &j) in self.block_cols.iter().enumerate() {
                let v = m[i * n + j];
                self.lu[r * b + c] = v;
                scale = scale.max(v.abs());
            }
        }
        let tiny = scale * f64::EPSILON * b as f64;
        let (lu, rhs, perm) = (&mut self.lu, &mut self.rhs, &mut self.perm);
        for (r, p) in perm.iter_mut().enumerate() {
            *p = r;
        }
        // LU with partial pivoting, applied to the right-hand side as we go.
        for k in 0..b {
            let (mut piv, mut best) = (k, lu[k * b + k].abs());
            for r in k + 1..b {
                let v = lu[r * b + k].abs();
                if v > best {
                    best = v;
                    piv = r;
                }
            }
            if best <= tiny || !best.is_finite() {
                return Err(SingularMass {
                    row: self.block_rows[perm[k]],
                });
            }
            if piv != k {
                for c in 0..b {
                    lu.swap(k * b + c, piv * b + c);
                }
                rhs.swap(k, piv);
                perm.swap(k, piv);
            }
            let inv = 1.0 / lu[k * b + k];
            for r in k + 1..b {
                let l = lu[r * b + k] * inv;
                if l != 0.0 {
                    for c in k + 1..b {
                        lu[r * b + c] -= l * lu[k * b + c];
                    }
                    rhs[r] -= l * rhs[k];
                }
            }
        }
        for k in (0..b).rev() {
            let mut s = rhs[k];
            for c in k + 1..b {
                s -= lu[k * b + c] * rhs[c];
            }
            rhs[k] = s / lu[k * b + k];
        }
        for (c, &j) in self.block_cols.iter().enumerate() {
            xdot[j] = rhs[c];
        }
        Ok(())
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
}
