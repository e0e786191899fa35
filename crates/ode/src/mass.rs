//! The mass matrix `M(t, x)`: storage, refresh and products.

use crate::error::Error;
use crate::system::{MassKind, System};

/// Fill `out` (row-major `n*n`) with `d(M(t, x) v)/dx`: exact from
/// [`System::mass_jacobian`] when provided, otherwise by forward
/// differences of [`System::mass`] with the increment of the Jacobian,
/// `sqrt(eps max(1e-5, |x_j|))`. `xp` (length `n`), `mp` (`n*n`) and `mv`
/// (`n`) are scratch. Non-finite entries are reported as
/// [`Error::NonFiniteDerivative`] (component = row).
#[allow(clippy::too_many_arguments)]
pub(crate) fn mass_jacobian<S: System + ?Sized>(
    sys: &mut S,
    t: f64,
    x: &[f64],
    v: &[f64],
    out: &mut [f64],
    xp: &mut [f64],
    mp: &mut [f64],
    mv: &mut [f64],
) -> Result<(), Error> {
    let n = x.len();
    if !sys.mass_jacobian(t, x, v, out) {
        let prod = |m: &[f64], i: usize| -> f64 {
            m[i * n..(i + 1) * n]
                .iter()
                .zip(v)
                .map(|(a, b)| a * b)
                .sum()
        };
        mp.fill(0.0);
        sys.mass(t, x, mp);
        for i in 0..n {
            mv[i] = prod(mp, i);
        }
        xp.copy_from_slice(x);
        for j in 0..n {
            let delt = (f64::EPSILON * 1e-5f64.max(x[j].abs())).sqrt();
            xp[j] = x[j] + delt;
            mp.fill(0.0);
            sys.mass(t, xp, mp);
            xp[j] = x[j];
            for i in 0..n {
                out[i * n + j] = (prod(mp, i) - mv[i]) / delt;
            }
        }
    }
    if let Some(k) = out.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFiniteDerivative {
            component: k / n,
            t,
        });
    }
    Ok(())
}

/// Mass matrix storage (empty for the identity).
#[derive(Debug, Clone)]
pub(crate) struct Mass {
    n: usize,
    kind: MassKind,
    m: Vec<f64>,
}

impl Mass {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            kind: MassKind::Identity,
            m: Vec::new(),
        }
    }

    /// At the start of a solve: record the kind, fetch a constant matrix.
    pub(crate) fn start<S: System + ?Sized>(&mut self, sys: &mut S, t: f64, x: &[f64]) {
        self.kind = sys.mass_kind();
        if self.kind != MassKind::Identity {
            self.m.resize(self.n * self.n, 0.0);
            self.m.fill(0.0);
            sys.mass(t, x, &mut self.m);
        }
    }

    /// Re-evaluate a state-dependent matrix at `(t, x)`.
    pub(crate) fn refresh<S: System + ?Sized>(&mut self, sys: &mut S, t: f64, x: &[f64]) {
        if self.kind == MassKind::StateDependent {
            sys.mass(t, x, &mut self.m);
        }
    }

    pub(crate) fn kind(&self) -> MassKind {
        self.kind
    }

    /// `out = M v`.
    pub(crate) fn apply(&self, v: &[f64], out: &mut [f64]) {
        if self.kind == MassKind::Identity {
            out.copy_from_slice(v);
            return;
        }
        let n = self.n;
        for i in 0..n {
            let row = &self.m[i * n..(i + 1) * n];
            out[i] = row.iter().zip(v).map(|(a, b)| a * b).sum();
        }
    }

    /// Entry `(i, j)` of `M`.
    pub(crate) fn at(&self, i: usize, j: usize) -> f64 {
        if self.kind == MassKind::Identity {
            if i == j { 1.0 } else { 0.0 }
        } else {
            self.m[i * self.n + j]
        }
    }

    /// Marks the algebraic components of a constant `M` (its zero columns)
    /// in `out`; returns whether there is any.
    pub(crate) fn algebraic_components(&self, out: &mut [bool]) -> bool {
        let constant = self.kind == MassKind::Constant;
        let mut any = false;
        for (j, a) in out.iter_mut().enumerate() {
            *a = constant && (0..self.n).all(|i| self.at(i, j) == 0.0);
            any |= *a;
        }
        any
    }
}

/// Round-off floor of an algebraic component's error scale, in units of
/// `eps * max |y|` (see [`floor_algebraic_scale`]).
const ALG_ROUNDOFF: f64 = 100.0;

/// An algebraic component is fixed by its constraint, in which it may be
/// cancelled from much larger terms (ROBER's `y3 = 1 - y1 - y2`): its
/// Newton corrections then carry the round-off of the state, and asking
/// for less (an `atol` of 1e-18 on `y3`) only collapses the step. Its error
/// scale is floored at `ALG_ROUNDOFF * eps * max |y|`.
pub(crate) fn floor_algebraic_scale(scale: &mut [f64], algebraic: &[bool], y: &[f64]) {
    let ymax = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let floor = ALG_ROUNDOFF * f64::EPSILON * ymax;
    for (s, &alg) in scale.iter_mut().zip(algebraic) {
        if alg {
            *s = s.max(floor);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `M(x) = [[1 + x0^2, x1 x2], [sin x0, 2], [0, e^x2]]`-like 3x3 with
    /// a known `d(M v)/dx`, for the finite-difference path.
    struct Sys {
        exact: bool,
    }
    fn m_of(x: &[f64]) -> [f64; 9] {
        [
            1.0 + x[0] * x[0],
            x[1] * x[2],
            0.0,
            x[0].sin(),
            2.0,
            x[2],
            0.0,
            0.0,
            x[2].exp(),
        ]
    }
    impl System for Sys {
        fn dim(&self) -> usize {
            3
        }
        fn rhs(&mut self, _t: f64, _x: &[f64], dx: &mut [f64]) {
            dx.fill(0.0);
        }
        fn mass_kind(&self) -> MassKind {
            MassKind::StateDependent
        }
        fn mass(&mut self, _t: f64, x: &[f64], m: &mut [f64]) {
            m.copy_from_slice(&m_of(x));
        }
        fn mass_jacobian(&mut self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) -> bool {
            if !self.exact {
                return false;
            }
            out.copy_from_slice(&[
                2.0 * x[0] * v[0],
                x[2] * v[1],
                x[1] * v[1],
                x[0].cos() * v[0],
                0.0,
                v[2],
                0.0,
                0.0,
                x[2].exp() * v[2],
            ]);
            true
        }
    }

    #[test]
    fn finite_difference_mass_jacobian_matches_exact() {
        let x = [0.7, -1.3, 0.4];
        let v = [2.0, -0.5, 1.5];
        let mut out = [[0.0; 9]; 2];
        for (k, exact) in [true, false].into_iter().enumerate() {
            let (mut xp, mut mp, mut mv) = ([0.0; 3], [0.0; 9], [0.0; 3]);
            mass_jacobian(
                &mut Sys { exact },
                0.0,
                &x,
                &v,
                &mut out[k],
                &mut xp,
                &mut mp,
                &mut mv,
            )
            .unwrap();
        }
        for (e, d) in out[0].iter().zip(&out[1]) {
            // Forward differences with increment ~1e-8: truncation
            // |M''| |v| h / 2 ~ 1e-8 plus round-off eps |M v| / h ~ 1e-8.
            assert!((e - d).abs() < 1e-6 * (1.0 + e.abs()), "{e} vs {d}");
        }
    }
}
