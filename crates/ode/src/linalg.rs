//! Dense LU factorisation with partial pivoting, real and complex.
//!
//! A small hand-written LU is used rather than faer: the iteration matrices
//! here are small (tens of unknowns), are refactored very often, must be
//! factored in place in buffers allocated once per solve, and a zero pivot
//! must be reported (faer's partial-pivoting LU does not report one).
//! Matrices are row-major `n*n`.

/// Real LU factors `P A = L U` stored in place.
#[derive(Debug, Clone)]
pub(crate) struct Lu {
    n: usize,
    /// Matrix to factor; holds the factors after [`Lu::factor`].
    pub(crate) a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            a: vec![0.0; n * n],
            piv: vec![0; n],
        }
    }

    /// Factor `self.a` in place. `Err(column)` on a zero or non-finite pivot.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.n;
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
            if best == 0.0 || !best.is_finite() {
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
        Ok(())
    }

    /// Solve `A x = b` in place using the factors.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for i in 0..n {
            let row = &a[i * n..i * n + i];
            let s: f64 = row.iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &a[i * n + i + 1..i * n + n];
            let s: f64 = row.iter().zip(&b[i + 1..n]).map(|(u, x)| u * x).sum();
            b[i] = (b[i] - s) / a[i * n + i];
        }
    }
}

/// Complex LU factors, real and imaginary parts stored separately.
#[derive(Debug, Clone)]
pub(crate) struct ComplexLu {
    n: usize,
    /// Real part of the matrix / factors.
    pub(crate) re: Vec<f64>,
    /// Imaginary part of the matrix / factors.
    pub(crate) im: Vec<f64>,
    piv: Vec<usize>,
}

impl ComplexLu {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            re: vec![0.0; n * n],
            im: vec![0.0; n * n],
            piv: vec![0; n],
        }
    }

    /// Factor in place. `Err(column)` on a zero or non-finite pivot.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.n;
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
    pub(crate) fn solve(&self, br: &mut [f64], bi: &mut [f64]) {
        let n = self.n;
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
