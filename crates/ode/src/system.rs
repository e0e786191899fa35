//! The problem description: `M(t, x) x' = f(t, x)`.

/// Structure of the mass matrix `M` in `M(t, x) x' = f(t, x)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MassKind {
    /// `M = I`: an explicit ODE.
    #[default]
    Identity,
    /// `M` does not depend on `t` or `x` (it is fetched once per solve).
    /// May be singular: zero rows are algebraic equations (index-1 DAE).
    Constant,
    /// `M = M(t, x)`, re-evaluated at every step. May be singular.
    StateDependent,
}

/// A (possibly implicit) first-order system `M(t, x) x' = f(t, x)`.
pub trait System {
    /// Number of state components `n`.
    fn dim(&self) -> usize;
    /// `dx = f(t, x)`. Must fill all of `dx`.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
    /// Exact Jacobian `df/dx`, row-major `n*n` (`jac[i*n+j] = d f_i / d x_j`).
    /// Return `false` if not provided: the solver then uses finite differences.
    fn jacobian(&mut self, _t: f64, _x: &[f64], _jac: &mut [f64]) -> bool {
        false
    }
    /// Structure of the mass matrix.
    fn mass_kind(&self) -> MassKind {
        MassKind::Identity
    }
    /// `M(t, x)` row-major `n*n`; called only when `mass_kind() != Identity`
    /// (once per solve for [`MassKind::Constant`]).
    fn mass(&mut self, _t: f64, _x: &[f64], _m: &mut [f64]) {}
    /// Exact `d(M(t, x) v)/dx` for a [`MassKind::StateDependent`] mass, for
    /// the given vector `v`: row-major `n*n`,
    /// `out[i*n+j] = sum_k dM_ik/dx_j (t, x) v_k`.
    /// Return `false` if not provided: the solver then uses forward
    /// differences of [`System::mass`] (`n` extra mass evaluations).
    /// Rodas5P and BDF use it (Rodas5P's Jacobian of `M^-1 f`, BDF's
    /// Newton matrix); it is never called for an identity or constant mass.
    fn mass_jacobian(&mut self, _t: f64, _x: &[f64], _v: &[f64], _out: &mut [f64]) -> bool {
        false
    }
    /// Called when the solver starts integrating segment `index` of the
    /// partition of the time span by `Options::tstops` (index 0 first),
    /// before any `rhs` call in that segment. Piecewise-constant inputs switch
    /// here, so every `rhs` evaluation of a segment — including the stage
    /// evaluated exactly at the segment's end — sees that segment's inputs.
    fn enter_segment(&mut self, _index: usize, _t: f64) {}
}

impl<S: System + ?Sized> System for &mut S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        (**self).rhs(t, x, dx)
    }
    fn jacobian(&mut self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        (**self).jacobian(t, x, jac)
    }
    fn mass_kind(&self) -> MassKind {
        (**self).mass_kind()
    }
    fn mass(&mut self, t: f64, x: &[f64], m: &mut [f64]) {
        (**self).mass(t, x, m)
    }
    fn mass_jacobian(&mut self, t: f64, x: &[f64], v: &[f64], out: &mut [f64]) -> bool {
        (**self).mass_jacobian(t, x, v, out)
    }
    fn enter_segment(&mut self, index: usize, t: f64) {
        (**self).enter_segment(index, t)
    }
}

/// Closure adapter: an explicit ODE `x' = f(t, x)` given by a closure
/// `|t, x, dx| ...`, optionally with a constant (possibly singular) mass
/// matrix.
///
/// ```
/// use sinew_ode::{solve, FnSystem, Options, Method};
/// let mut sys = FnSystem::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
/// let sol = solve(&mut sys, 0.0, 1.0, &[1.0], &Options::new(Method::Dopri5)).unwrap();
/// assert!((sol.last_state().unwrap()[0] - (-1.0f64).exp()).abs() < 1e-5);
/// ```
pub struct FnSystem<F> {
    n: usize,
    f: F,
    mass: Option<Vec<f64>>,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// An `n`-dimensional system with right-hand side `f`.
    pub fn new(n: usize, f: F) -> Self {
        Self { n, f, mass: None }
    }

    /// Attach a constant mass matrix (row-major `n*n`, may be singular).
    ///
    /// # Panics
    /// If `m.len() != n*n`.
    pub fn with_constant_mass(mut self, m: Vec<f64>) -> Self {
        assert_eq!(m.len(), self.n * self.n, "mass matrix must be n*n");
        self.mass = Some(m);
        self
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> System for FnSystem<F> {
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        (self.f)(t, x, dx)
    }
    fn mass_kind(&self) -> MassKind {
        if self.mass.is_some() {
            MassKind::Constant
        } else {
            MassKind::Identity
        }
    }
    fn mass(&mut self, _t: f64, _x: &[f64], m: &mut [f64]) {
        if let Some(mm) = &self.mass {
            m.copy_from_slice(mm);
        }
    }
}
