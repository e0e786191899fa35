//! Dense LU factorisation with partial pivoting, real and complex.
//!
//! Callers fill a row-major `n*n` matrix and factor it in place. Below
//! [`FAER_MIN_N`] unknowns a small hand-written LU is used (as fast as
//! faer's there, measured, and without scratch management); from
//! [`FAER_MIN_N`] on, faer 0.24's blocked partial-pivoting LU
//! (`lu_in_place`, 2.2x faster at n = 120 and 3.4x at n = 240 on the
//! project machine), with its matrix, permutations and scratch allocated
//! once. faer does not report zero pivots, so the diagonal of `U` is
//! checked here: a zero or non-finite pivot is reported by column.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
use faer::linalg::lu::partial_pivoting::solve::{solve_in_place, solve_in_place_scratch};
use faer::perm::PermRef;
use faer::{Mat, Par, c64};

/// Dimension from which faer's LU is used.
pub(crate) const FAER_MIN_N: usize = 64;

/// faer factors, permutations and scratch, allocated once.
struct FaerLu<T: faer::traits::ComplexField> {
    m: Mat<T>,
    rhs: Mat<T>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    buf: MemBuffer,
}

impl<T: faer::traits::ComplexField> std::fmt::Debug for FaerLu<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FaerLu")
            .field("n", &self.m.nrows())
            .finish_non_exhaustive()
    }
}

impl<T: faer::traits::ComplexField> FaerLu<T> {
    fn new(n: usize) -> Self {
        let req = lu_in_place_scratch::<usize, T>(n, n, Par::Seq, Default::default())
            .or(solve_in_place_scratch::<usize, T>(n, 1, Par::Seq));
        Self {
            m: Mat::zeros(n, n),
            rhs: Mat::zeros(n, 1),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            buf: MemBuffer::new(req),
        }
    }

    /// Factor `self.m`; `Err(column)` at the first zero or non-finite pivot.
    fn factor(&mut self, pivot_abs: impl Fn(&T) -> f64) -> Result<(), usize> {
        let n = self.m.nrows();
        let _ = lu_in_place(
            self.m.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.buf),
            Default::default(),
        );
        for k in 0..n {
            let p = pivot_abs(&self.m[(k, k)]);
            if p == 0.0 || !p.is_finite() {
                return Err(k);
            }
        }
        Ok(())
    }

    /// Solve with the factors for the right-hand side in `self.rhs`.
    fn solve_rhs(&mut self) {
        let n = self.m.nrows();
        let perm = PermRef::new_checked(&self.perm, &self.perm_inv, n);
        solve_in_place(
            self.m.as_ref(),
            self.m.as_ref(),
            perm,
            self.rhs.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.buf),
        );
    }
}

/// Real LU factors `P A = L U` of a row-major `n × n` matrix with partial pivoting, stored in
/// place, with every buffer allocated once (factoring and solving allocate nothing). Fill
/// [`Lu::matrix_mut`], [`Lu::factor`], then [`Lu::solve`] any number of right-hand sides.
#[derive(Debug)]
pub struct Lu {
    n: usize,
    /// Matrix to factor (row-major); holds the factors after
    /// [`Lu::factor`] on the small-n path.
    pub(crate) a: Vec<f64>,
    piv: Vec<usize>,
    /// Small-n path: the factors transposed (column `k` of `L` and `U`
    /// contiguous at `ct[k*n..]`), so that the triangular solves run by
    /// columns (independent updates instead of one dependent dot product
    /// per row: 2-3x faster below n = 16, measured on HIRES with Rodas5P).
    ct: Vec<f64>,
    /// Small-n path: `1 / U[k][k]`.
    dinv: Vec<f64>,
    /// Small-n path: the row interchanges as one permutation,
    /// `(P b)[k] = b[perm[k]]`.
    perm: Vec<usize>,
    faer: Option<FaerLu<f64>>,
    /// Equilibration `d` of the last [`Lu::factor_equilibrated`] (empty: none).
    eq: Vec<f64>,
}

/// Scale `a` (row-major `n x n`) to `D^-1 a D` with `D = diag(d)`, keeping `d` in `eq`.
///
/// Solving `(D^-1 A D) u = D^-1 b`, `x = D u`, measures every unknown in its own
/// error-weight unit: the rounding of the elimination then lands on each
/// component in proportion to its own tolerance, not to the largest
/// component's. Without it, on a problem whose components span many decades
/// (E5: 1e-3 next to 1e-22), the round-off of the large components' updates
/// (`eps |dx_large|`) is added to the tiny ones through the pivots and
/// swamps them.
fn equilibrate(a: &mut [f64], n: usize, d: &[f64], eq: &mut Vec<f64>) {
    eq.clear();
    eq.extend_from_slice(&d[..n]);
    for i in 0..n {
        let di = 1.0 / d[i];
        for j in 0..n {
            a[i * n + j] *= d[j] * di;
        }
    }
}

impl Lu {
    /// Factors for `n` unknowns: the own elimination below 64, faer's blocked LU from there.
    pub fn new(n: usize) -> Self {
        Self::with_backend(n, n >= FAER_MIN_N)
    }

    /// Choose the backend explicitly: faer's blocked LU, or the own unblocked elimination (the
    /// textbook order of operations, so its pivots are exactly partial pivoting's at any size).
    pub fn with_backend(n: usize, use_faer: bool) -> Self {
        Self {
            n,
            a: vec![0.0; n * n],
            piv: vec![0; n],
            ct: if use_faer {
                Vec::new()
            } else {
                vec![0.0; n * n]
            },
            dinv: if use_faer { Vec::new() } else { vec![0.0; n] },
            perm: if use_faer { Vec::new() } else { vec![0; n] },
            faer: use_faer.then(|| FaerLu::new(n)),
            eq: Vec::new(),
        }
    }

    /// The matrix to factor, row-major (`n × n`).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Factor `D^-1 A D` for `A = self.a`, `D = diag(d)` (positive, finite): later
    /// solves still solve `A x = b` (see `equilibrate`).
    pub(crate) fn factor_equilibrated(&mut self, d: &[f64]) -> Result<(), usize> {
        equilibrate(&mut self.a, self.n, d, &mut self.eq);
        self.factor_raw(0.0)
    }

    /// Factor the matrix in place. `Err(column)` on a zero or non-finite pivot.
    pub fn factor(&mut self) -> Result<(), usize> {
        self.factor_with_threshold(0.0)
    }

    /// [`Lu::factor`], failing also on a pivot of magnitude `≤ tiny`: `Err(k)` at the first
    /// elimination step `k` whose pivot is at most `tiny` or not finite (faer's path checks the
    /// diagonal of `U` after factoring). [`Lu::pivot_row`] names the row that pivot came from.
    pub fn factor_with_threshold(&mut self, tiny: f64) -> Result<(), usize> {
        self.eq.clear();
        self.factor_raw(tiny)
    }

    fn factor_raw(&mut self, tiny: f64) -> Result<(), usize> {
        let n = self.n;
        if let Some(f) = &mut self.faer {
            for i in 0..n {
                for j in 0..n {
                    f.m[(i, j)] = self.a[i * n + j];
                }
            }
            let zero_at = f.factor(|v| v.abs()).err();
            let tiny_at = (0..n).find(|&k| f.m[(k, k)].abs() <= tiny);
            return match (zero_at, tiny_at) {
                (Some(a), Some(b)) => Err(a.min(b)),
                (Some(k), None) | (None, Some(k)) => Err(k),
                (None, None) => Ok(()),
            };
        }
        macro_rules! fixed {
            ($($m:literal)*) => {
                match n {
                    $($m => return factor_fixed::<$m>(self, tiny),)*
                    _ => {}
                }
            };
        }
        fixed!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
        let a = &mut self.a;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.piv[k] = p;
            if best <= tiny || !best.is_finite() {
                return Err(k);
            }
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inv = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let l = a[i * n + k] * inv;
                a[i * n + k] = l;
                if l != 0.0 {
                    let (top, bottom) = a.split_at_mut(i * n);
                    let rk = &top[k * n + k + 1..k * n + n];
                    let ri = &mut bottom[k + 1..n];
                    for (x, y) in ri.iter_mut().zip(rk) {
                        *x -= l * y;
                    }
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                self.ct[j * n + i] = a[i * n + j];
            }
            self.dinv[i] = 1.0 / a[i * n + i];
            self.perm[i] = i;
        }
        for k in 0..n {
            self.perm.swap(k, self.piv[k]);
        }
        Ok(())
    }

    /// The row of the factored matrix that elimination step `k` took its pivot from (row `k` of
    /// `P A`), for the steps up to the one [`Lu::factor`] stopped at.
    pub fn pivot_row(&self, k: usize) -> usize {
        if let Some(f) = &self.faer {
            return f.perm[k];
        }
        // Step j swapped rows j and piv[j]: follow position piv[k] back through steps k-1, ..., 0.
        let mut r = self.piv[k];
        for j in (0..k).rev() {
            if r == j {
                r = self.piv[j];
            } else if r == self.piv[j] {
                r = j;
            }
        }
        r
    }

    /// Solve `A x = b` in place using the factors.
    pub fn solve(&mut self, b: &mut [f64]) {
        if self.eq.is_empty() {
            return self.solve_raw(b);
        }
        for (b, d) in b.iter_mut().zip(&self.eq) {
            *b /= d;
        }
        self.solve_raw(b);
        for (b, d) in b.iter_mut().zip(&self.eq) {
            *b *= d;
        }
    }

    fn solve_raw(&mut self, b: &mut [f64]) {
        let n = self.n;
        if let Some(f) = &mut self.faer {
            for i in 0..n {
                f.rhs[(i, 0)] = b[i];
            }
            f.solve_rhs();
            for i in 0..n {
                b[i] = f.rhs[(i, 0)];
            }
            return;
        }
        macro_rules! fixed {
            ($($m:literal)*) => {
                match n {
                    $($m => return solve_fixed::<$m>(&self.ct, &self.dinv, &self.perm, b),)*
                    _ => {}
                }
            };
        }
        fixed!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
        let b = &mut b[..n];
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                b.swap(k, p);
            }
        }
        // By columns: L is unit lower, column k below the diagonal at
        // ct[k*n + k+1 .. k*n + n]; U's column k above it at ct[k*n .. k*n + k].
        for k in 0..n {
            let bk = b[k];
            if bk != 0.0 {
                let col = &self.ct[k * n + k + 1..k * n + n];
                for (x, l) in b[k + 1..].iter_mut().zip(col) {
                    *x -= l * bk;
                }
            }
        }
        for k in (0..n).rev() {
            let bk = b[k] * self.dinv[k];
            b[k] = bk;
            if bk != 0.0 {
                let col = &self.ct[k * n..k * n + k];
                for (x, u) in b[..k].iter_mut().zip(col) {
                    *x -= u * bk;
                }
            }
        }
    }
}

/// [`Lu::factor`]'s small path for a dimension known at compile time: the
/// same elimination (same pivots, same operations) on a stack copy
/// with the loops unrolled; fills the transposed factors, inverse pivots
/// and permutation for [`solve_fixed`].
fn factor_fixed<const N: usize>(lu: &mut Lu, tiny: f64) -> Result<(), usize> {
    let mut m = [[0.0; N]; N];
    for (i, row) in m.iter_mut().enumerate() {
        row.copy_from_slice(&lu.a[i * N..(i + 1) * N]);
    }
    let mut perm = [0usize; N];
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for k in 0..N {
        let mut p = k;
        let mut best = m[k][k].abs();
        for i in k + 1..N {
            let v = m[i][k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        lu.piv[k] = p;
        if best <= tiny || !best.is_finite() {
            return Err(k);
        }
        if p != k {
            m.swap(k, p);
            perm.swap(k, p);
        }
        let inv = 1.0 / m[k][k];
        let rk = m[k];
        for row in m.iter_mut().skip(k + 1) {
            let l = row[k] * inv;
            row[k] = l;
            if l != 0.0 {
                for j in k + 1..N {
                    row[j] -= l * rk[j];
                }
            }
        }
    }
    for i in 0..N {
        lu.a[i * N..(i + 1) * N].copy_from_slice(&m[i]);
        for j in 0..N {
            lu.ct[j * N + i] = m[i][j];
        }
        lu.dinv[i] = 1.0 / m[i][i];
    }
    lu.perm[..N].copy_from_slice(&perm);
    Ok(())
}

/// [`Lu::solve`]'s small path for a dimension known at compile time: the
/// right-hand side lives in registers (fully unrolled), which halves the
/// solve time against the generic loops at n = 8 (the triangular solves
/// are a chain of dependent updates; through memory every link also pays
/// a store-to-load round trip).
fn solve_fixed<const N: usize>(ct: &[f64], dinv: &[f64], perm: &[usize], b: &mut [f64]) {
    let ct = &ct[..N * N];
    let dinv = &dinv[..N];
    let b = &mut b[..N];
    let mut x = [0.0; N];
    for k in 0..N {
        x[k] = b[perm[k]];
    }
    for k in 0..N {
        let xk = x[k];
        for i in k + 1..N {
            x[i] -= ct[k * N + i] * xk;
        }
    }
    for k in (0..N).rev() {
        let xk = x[k] * dinv[k];
        x[k] = xk;
        for i in 0..k {
            x[i] -= ct[k * N + i] * xk;
        }
    }
    b.copy_from_slice(&x);
}

/// Complex LU factors, real and imaginary parts stored separately.
#[derive(Debug)]
pub(crate) struct ComplexLu {
    n: usize,
    /// Real part of the matrix / factors.
    pub(crate) re: Vec<f64>,
    /// Imaginary part of the matrix / factors.
    pub(crate) im: Vec<f64>,
    piv: Vec<usize>,
    faer: Option<FaerLu<c64>>,
    /// Equilibration `d` of the last [`ComplexLu::factor_equilibrated`] (empty: none).
    eq: Vec<f64>,
}

impl ComplexLu {
    pub(crate) fn new(n: usize) -> Self {
        Self::with_backend(n, n >= FAER_MIN_N)
    }

    /// Choose the backend explicitly (tests compare the two).
    pub(crate) fn with_backend(n: usize, use_faer: bool) -> Self {
        Self {
            n,
            re: vec![0.0; n * n],
            im: vec![0.0; n * n],
            piv: vec![0; n],
            faer: use_faer.then(|| FaerLu::new(n)),
            eq: Vec::new(),
        }
    }

    /// Factor `D^-1 A D` for `A = self.re + i self.im`, `D = diag(d)` (a real
    /// scaling, see `equilibrate`); later solves still solve `A x = b`.
    pub(crate) fn factor_equilibrated(&mut self, d: &[f64]) -> Result<(), usize> {
        equilibrate(&mut self.re, self.n, d, &mut self.eq);
        let n = self.n;
        for i in 0..n {
            let di = 1.0 / d[i];
            for j in 0..n {
                self.im[i * n + j] *= d[j] * di;
            }
        }
        self.factor_raw()
    }

    /// Factor the matrix in place. `Err(column)` on a zero or non-finite pivot.
    #[cfg(test)]
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        self.eq.clear();
        self.factor_raw()
    }

    fn factor_raw(&mut self) -> Result<(), usize> {
        let n = self.n;
        if let Some(f) = &mut self.faer {
            for i in 0..n {
                for j in 0..n {
                    f.m[(i, j)] = c64::new(self.re[i * n + j], self.im[i * n + j]);
                }
            }
            return f.factor(|v| v.re.abs() + v.im.abs());
        }
        let (ar, ai) = (&mut self.re, &mut self.im);
        for k in 0..n {
            let mut p = k;
            let mut best = ar[k * n + k].abs() + ai[k * n + k].abs();
            for i in k + 1..n {
                let v = ar[i * n + k].abs() + ai[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.piv[k] = p;
            if best == 0.0 || !best.is_finite() {
                return Err(k);
            }
            if p != k {
                for j in 0..n {
                    ar.swap(k * n + j, p * n + j);
                    ai.swap(k * n + j, p * n + j);
                }
            }
            let (pr, pi) = (ar[k * n + k], ai[k * n + k]);
            let d = pr * pr + pi * pi;
            let (ir, ii) = (pr / d, -pi / d);
            for i in k + 1..n {
                let (xr, xi) = (ar[i * n + k], ai[i * n + k]);
                let lr = xr * ir - xi * ii;
                let li = xr * ii + xi * ir;
                ar[i * n + k] = lr;
                ai[i * n + k] = li;
                if lr != 0.0 || li != 0.0 {
                    for j in k + 1..n {
                        let (ur, ui) = (ar[k * n + j], ai[k * n + j]);
                        ar[i * n + j] -= lr * ur - li * ui;
                        ai[i * n + j] -= lr * ui + li * ur;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solve `A x = b` in place, `b = br + i bi`.
    pub(crate) fn solve(&mut self, br: &mut [f64], bi: &mut [f64]) {
        if self.eq.is_empty() {
            return self.solve_raw(br, bi);
        }
        for ((r, i), d) in br.iter_mut().zip(bi.iter_mut()).zip(&self.eq) {
            *r /= d;
            *i /= d;
        }
        self.solve_raw(br, bi);
        for ((r, i), d) in br.iter_mut().zip(bi.iter_mut()).zip(&self.eq) {
            *r *= d;
            *i *= d;
        }
    }

    fn solve_raw(&mut self, br: &mut [f64], bi: &mut [f64]) {
        let n = self.n;
        if let Some(f) = &mut self.faer {
            for i in 0..n {
                f.rhs[(i, 0)] = c64::new(br[i], bi[i]);
            }
            f.solve_rhs();
            for i in 0..n {
                br[i] = f.rhs[(i, 0)].re;
                bi[i] = f.rhs[(i, 0)].im;
            }
            return;
        }
        let (ar, ai) = (&self.re, &self.im);
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                br.swap(k, p);
                bi.swap(k, p);
            }
        }
        for i in 0..n {
            let (mut sr, mut si) = (0.0, 0.0);
            for j in 0..i {
                let (lr, li) = (ar[i * n + j], ai[i * n + j]);
                sr += lr * br[j] - li * bi[j];
                si += lr * bi[j] + li * br[j];
            }
            br[i] -= sr;
            bi[i] -= si;
        }
        for i in (0..n).rev() {
            let (mut sr, mut si) = (br[i], bi[i]);
            for j in i + 1..n {
                let (ur, ui) = (ar[i * n + j], ai[i * n + j]);
                sr -= ur * br[j] - ui * bi[j];
                si -= ur * bi[j] + ui * br[j];
            }
            let (pr, pi) = (ar[i * n + i], ai[i * n + i]);
            let d = pr * pr + pi * pi;
            br[i] = (sr * pr + si * pi) / d;
            bi[i] = (si * pr - sr * pi) / d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test_matrix(i: usize, j: usize) -> f64 {
        ((i * 7 + j * 13) % 17) as f64 / 17.0 - 0.4 + if i == j { 2.0 } else { 0.0 }
    }

    #[test]
    fn faer_and_own_backends_agree() {
        let n = 70;
        let mut own = Lu::with_backend(n, false);
        let mut fa = Lu::with_backend(n, true);
        let mut cown = ComplexLu::with_backend(n, false);
        let mut cfa = ComplexLu::with_backend(n, true);
        for i in 0..n {
            for j in 0..n {
                let v = test_matrix(i, j);
                own.a[i * n + j] = v;
                fa.a[i * n + j] = v;
                cown.re[i * n + j] = v;
                cfa.re[i * n + j] = v;
                cown.im[i * n + j] = 0.3 * test_matrix(j, i);
                cfa.im[i * n + j] = 0.3 * test_matrix(j, i);
            }
        }
        own.factor().unwrap();
        fa.factor().unwrap();
        cown.factor().unwrap();
        cfa.factor().unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let (mut x1, mut x2) = (b.clone(), b.clone());
        own.solve(&mut x1);
        fa.solve(&mut x2);
        let (mut r1, mut i1, mut r2, mut i2) = (b.clone(), b.clone(), b.clone(), b.clone());
        cown.solve(&mut r1, &mut i1);
        cfa.solve(&mut r2, &mut i2);
        for k in 0..n {
            // Diagonally dominant: condition ~10, so 1e-12 is round-off.
            assert!((x1[k] - x2[k]).abs() < 1e-12);
            assert!((r1[k] - r2[k]).abs() < 1e-12 && (i1[k] - i2[k]).abs() < 1e-12);
        }
    }

    #[test]
    fn faer_backend_reports_zero_pivot() {
        let n = 64;
        let mut fa = Lu::with_backend(n, true);
        for i in 0..n {
            for j in 0..n {
                // Column 5 is zero: singular.
                fa.a[i * n + j] = if j == 5 { 0.0 } else { test_matrix(i, j) };
            }
        }
        assert_eq!(fa.factor(), Err(5));
    }

    #[test]
    fn real_lu_solves() {
        let mut lu = Lu::new(3);
        lu.a.copy_from_slice(&[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0]);
        let a = lu.a.clone();
        lu.factor().unwrap();
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        lu.solve(&mut b);
        for i in 0..3 {
            // Well-conditioned 3x3: round-off only.
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
    }

    /// `A = D A' D^-1` with a well-conditioned `A'` and `D = diag(1, 1e-20, 1e5)`:
    /// equilibrated by `D`, the solve works on `A'` itself, and every component of
    /// the solution, the 1e-20 one too, comes out to round-off relative to itself.
    #[test]
    fn equilibrated_lu_keeps_tiny_components() {
        let a1 = [4.0, 1.0, -1.0, 2.0, 5.0, 1.0, -1.0, 1.0, 3.0];
        let d = [1.0, 1e-20, 1e5];
        let x = [0.7, -3e-20, 2e5];
        for complex in [false, true] {
            let mut a = [0.0; 9];
            for i in 0..3 {
                for j in 0..3 {
                    a[i * 3 + j] = d[i] * a1[i * 3 + j] / d[j];
                }
            }
            let mut b: Vec<f64> = (0..3)
                .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
                .collect();
            if complex {
                let mut lu = ComplexLu::new(3);
                lu.re.copy_from_slice(&a);
                lu.im.fill(0.0);
                lu.factor_equilibrated(&d).unwrap();
                let mut bi = [0.0; 3];
                lu.solve(&mut b, &mut bi);
            } else {
                let mut lu = Lu::new(3);
                lu.a.copy_from_slice(&a);
                lu.factor_equilibrated(&d).unwrap();
                lu.solve(&mut b);
            }
            for i in 0..3 {
                // cond(A') ~ 3: a few ulps relative to each component.
                assert!(
                    ((b[i] - x[i]) / x[i]).abs() < 1e-14,
                    "{complex} {i}: {}",
                    b[i]
                );
            }
        }
    }

    #[test]
    fn real_lu_reports_zero_pivot() {
        let mut lu = Lu::new(2);
        lu.a.copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert_eq!(lu.factor(), Err(1));
    }

    #[test]
    fn complex_lu_solves() {
        let mut lu = ComplexLu::new(2);
        lu.re.copy_from_slice(&[1.0, 2.0, 0.0, 1.0]);
        lu.im.copy_from_slice(&[1.0, 0.0, 3.0, -1.0]);
        let (ar, ai) = (lu.re.clone(), lu.im.clone());
        lu.factor().unwrap();
        let (xr, xi) = ([1.0, 2.0], [-1.0, 0.5]);
        let mut br = [0.0; 2];
        let mut bi = [0.0; 2];
        for i in 0..2 {
            for j in 0..2 {
                br[i] += ar[i * 2 + j] * xr[j] - ai[i * 2 + j] * xi[j];
                bi[i] += ar[i * 2 + j] * xi[j] + ai[i * 2 + j] * xr[j];
            }
        }
        lu.solve(&mut br, &mut bi);
        for i in 0..2 {
            // Well-conditioned 2x2: round-off only.
            assert!((br[i] - xr[i]).abs() < 1e-14 && (bi[i] - xi[i]).abs() < 1e-14);
        }
    }
}
