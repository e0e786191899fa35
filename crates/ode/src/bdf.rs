//! Variable-order, variable-step BDF of orders 1–5 in quasi-constant step
//! form with the NDF modification (Shampine & Reichelt), following SciPy's
//! `BDF` closely: backward differences rescaled on every step change,
//! order selection among `k-1, k, k+1` after `k+1` equal steps, simplified
//! Newton (4 iterations) with a Jacobian refreshed only when Newton fails,
//! and dense output by the interpolating polynomial. Mass matrices (also
//! singular: index-1 DAEs) enter the iteration matrix as `M - c J`. A
//! state-dependent `M(t, x)` is evaluated at every Newton iterate in the
//! residual `M(t, y) (psi + d) - c f(t, y)`, so the converged step solves
//! the BDF equations exactly; the iteration matrix freezes `M` where the
//! Jacobian was last formed, together with the derivative of the residual
//! in `y` there, `M - c (J - d(M v)/dx)` with `v = psi / c` (about `x'`),
//! from [`System::mass_jacobian`] or finite differences of `M` (simplified
//! Newton: only the rate of convergence depends on the matrix, and a
//! failure refreshes it).

use crate::error::Error;
use crate::jacobian::jacobian;
use crate::linalg::Lu;
use crate::mass::{Mass, floor_algebraic_scale, mass_jacobian};
use crate::stepper::{Ctx, Stepper, hinit, step_too_small};
use crate::system::{MassKind, System};

const MAX_ORDER: usize = 5;
const NEWTON_MAXITER: usize = 4;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// NDF coefficients (SciPy / MATLAB ode15s).
const KAPPA: [f64; 6] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// `R` of SciPy's `compute_R`: rescaling of backward differences by `factor`.
fn compute_r(order: usize, factor: f64) -> [[f64; 6]; 6] {
    let mut m = [[0.0; 6]; 6];
    for j in 0..=order {
        m[0][j] = 1.0;
    }
    for i in 1..=order {
        for j in 1..=order {
            m[i][j] = (i as f64 - 1.0 - factor * j as f64) / i as f64;
        }
    }
    for i in 1..=order {
        for j in 0..=order {
            m[i][j] *= m[i - 1][j];
        }
    }
    m
}

/// BDF state and workspace.
#[derive(Debug)]
pub(crate) struct Bdf {
    n: usize,
    t: f64,
    t_old: f64,
    h_abs: f64,
    order: usize,
    n_equal_steps: usize,
    /// Backward differences `D[0..MAX_ORDER+3]`.
    d: Vec<Vec<f64>>,
    dtmp: Vec<Vec<f64>>,
    y_predict: Vec<f64>,
    psi: Vec<f64>,
    y_new: Vec<f64>,
    corr: Vec<f64>,
    f: Vec<f64>,
    rhs: Vec<f64>,
    mtmp: Vec<f64>,
    scale: Vec<f64>,
    jac: Vec<f64>,
    mass: Mass,
    /// `M(t, y)` at the current Newton iterate (state-dependent mass only).
    m_iter: Vec<f64>,
    /// `d(M v)/dx` (state-dependent mass only).
    dm: Vec<f64>,
    /// Algebraic components of a constant mass (zero column of `M`): their
    /// error scale is floored at the round-off of the state.
    algebraic: Vec<bool>,
    any_algebraic: bool,
    lu: Lu,
    lu_c: f64,
    gamma: [f64; 6],
    alpha: [f64; 6],
    error_const: [f64; 6],
    newton_tol: f64,
    nsing: usize,
    last_fail: Option<Error>,
}

fn rms(v: &[f64], scale: &[f64]) -> f64 {
    let s: f64 = v.iter().zip(scale).map(|(a, b)| (a / b).powi(2)).sum();
    (s / v.len().max(1) as f64).sqrt()
}

impl Bdf {
    pub(crate) fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        let mut gamma = [0.0; 6];
        for k in 1..6 {
            gamma[k] = gamma[k - 1] + 1.0 / k as f64;
        }
        let mut alpha = [0.0; 6];
        let mut error_const = [0.0; 6];
        for k in 0..6 {
            alpha[k] = (1.0 - KAPPA[k]) * gamma[k];
            error_const[k] = KAPPA[k] * gamma[k] + 1.0 / (k + 1) as f64;
        }
        Self {
            n,
            t: 0.0,
            t_old: 0.0,
            h_abs: 0.0,
            order: 1,
            n_equal_steps: 0,
            d: (0..MAX_ORDER + 3).map(|_| v()).collect(),
            dtmp: (0..MAX_ORDER + 1).map(|_| v()).collect(),
            y_predict: v(),
            psi: v(),
            y_new: v(),
            corr: v(),
            f: v(),
            rhs: v(),
            mtmp: v(),
            scale: v(),
            jac: vec![0.0; n * n],
            mass: Mass::new(n),
            m_iter: Vec::new(),
            dm: Vec::new(),
            algebraic: vec![false; n],
            any_algebraic: false,
            lu: Lu::new(n),
            lu_c: f64::NAN,
            gamma,
            alpha,
            error_const,
            newton_tol: 0.0,
            nsing: 0,
            last_fail: None,
        }
    }

    /// Re-express the differences for the step size `factor * h`.
    fn change_d(&mut self, factor: f64) {
        let order = self.order;
        let r = compute_r(order, factor);
        let u = compute_r(order, 1.0);
        let mut ru = [[0.0; 6]; 6];
        for i in 0..=order {
            for j in 0..=order {
                ru[i][j] = (0..=order).map(|k| r[i][k] * u[k][j]).sum();
            }
        }
        // D[j] <- sum_i RU[i][j] D[i]
        for j in 0..=order {
            let tj = &mut self.dtmp[j];
            tj.fill(0.0);
            for i in 0..=order {
                let c = ru[i][j];
                if c != 0.0 {
                    for (t, dv) in tj.iter_mut().zip(&self.d[i]) {
                        *t += c * dv;
                    }
                }
            }
        }
        for j in 0..=order {
            std::mem::swap(&mut self.d[j], &mut self.dtmp[j]);
        }
        self.n_equal_steps = 0;
        self.lu_c = f64::NAN;
    }

    fn factor(&mut self, ctx: &mut Ctx<'_>, c: f64) -> Result<(), usize> {
        let n = self.n;
        for i in 0..n {
            for j in 0..n {
                self.lu.a[i * n + j] = self.mass.at(i, j) - c * self.jac[i * n + j];
            }
        }
        ctx.stats.nlu += 1;
        self.lu_c = c;
        // Equilibrated by the error weights of the prediction (see `linalg::equilibrate`).
        let r = self.lu.factor_equilibrated(&self.scale);
        if r.is_err() {
            self.lu_c = f64::NAN;
        }
        r
    }

    /// Floors the algebraic components' error scale at their round-off
    /// (`mass::floor_algebraic_scale`).
    fn floor_algebraic_scale(&mut self) {
        if self.any_algebraic {
            floor_algebraic_scale(&mut self.scale, &self.algebraic, &self.y_predict);
        }
    }

    /// SciPy's `solve_bdf_system`: returns `(converged, iterations)`;
    /// `y_new` and `corr` hold the result.
    fn newton<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t_new: f64,
        c: f64,
    ) -> (bool, usize) {
        self.y_new.copy_from_slice(&self.y_predict);
        self.corr.fill(0.0);
        let mut dy_norm_old: Option<f64> = None;
        for k in 0..NEWTON_MAXITER {
            if let Err(e) = ctx.rhs(sys, t_new, &self.y_new, &mut self.f) {
                self.last_fail = Some(e);
                return (false, k + 1);
            }
            for i in 0..self.n {
                self.mtmp[i] = self.psi[i] + self.corr[i];
            }
            if self.mass.kind() == MassKind::StateDependent {
                let n = self.n;
                sys.mass(t_new, &self.y_new, &mut self.m_iter);
                for i in 0..n {
                    let row = &self.m_iter[i * n..(i + 1) * n];
                    self.rhs[i] = row.iter().zip(&self.mtmp).map(|(a, b)| a * b).sum();
                }
            } else {
                self.mass.apply(&self.mtmp, &mut self.rhs);
            }
            for i in 0..self.n {
                self.rhs[i] = c * self.f[i] - self.rhs[i];
            }
            self.lu.solve(&mut self.rhs);
            let dy_norm = rms(&self.rhs, &self.scale);
            let rate = dy_norm_old.map(|old| dy_norm / old);
            if let Some(rate) = rate
                && (rate >= 1.0
                    || rate.powi((NEWTON_MAXITER - k) as i32) / (1.0 - rate) * dy_norm
                        > self.newton_tol)
            {
                return (false, k + 1);
            }
            for i in 0..self.n {
                self.y_new[i] += self.rhs[i];
                self.corr[i] += self.rhs[i];
            }
            if dy_norm == 0.0 || rate.is_some_and(|r| r / (1.0 - r) * dy_norm < self.newton_tol) {
                return (true, k + 1);
            }
            dy_norm_old = Some(dy_norm);
        }
        (false, NEWTON_MAXITER)
    }
}

impl Stepper for Bdf {
    fn begin<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        x: &[f64],
        t_end: f64,
        segment: usize,
    ) -> Result<(), Error> {
        self.t = t;
        self.t_old = t;
        self.d[0].copy_from_slice(x);
        if segment == 0 {
            self.mass.start(sys, t, x);
            self.any_algebraic = self.mass.algebraic_components(&mut self.algebraic);
            if self.mass.kind() == MassKind::StateDependent {
                self.m_iter.resize(self.n * self.n, 0.0);
                self.dm.resize(self.n * self.n, 0.0);
            }
        } else {
            self.mass.refresh(sys, t, x);
        }
        let rmin = ctx
            .rtol
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            .max(1e-15);
        self.newton_tol = (10.0 * f64::EPSILON / rmin).max(0.03f64.min(rmin.sqrt()));
        self.order = 1;
        self.n_equal_steps = 0;
        self.lu_c = f64::NAN;
        self.nsing = 0;
        self.last_fail = None;
        ctx.rhs(sys, t, x, &mut self.f)?;
        self.h_abs = match ctx.h0 {
            Some(h) => h,
            None if self.mass.kind() == MassKind::Identity => {
                let (a, b) = self.d.split_at_mut(2);
                hinit(ctx, sys, t, x, &self.f, 2, t_end - t, &mut a[1], &mut b[0])?
            }
            None => 1e-6f64.min(t_end - t),
        };
        let (a, b) = self.d.split_at_mut(1);
        jacobian(
            ctx,
            sys,
            t,
            &a[0],
            &self.f,
            &mut self.jac,
            &mut b[0],
            &mut self.rhs,
        )?;
        for i in 0..self.n {
            self.d[1][i] = self.f[i] * self.h_abs;
        }
        Ok(())
    }

    fn step<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t_end: f64,
    ) -> Result<(), Error> {
        let n = self.n;
        let t = self.t;
        if self.h_abs > ctx.h_max {
            self.change_d(ctx.h_max / self.h_abs);
            self.h_abs = ctx.h_max;
        }
        let mut current_jac = false;
        loop {
            if let Some(e) = step_too_small(t, self.h_abs) {
                return Err(self.last_fail.take().unwrap_or(e));
            }
            ctx.count_step(t)?;
            let order = self.order;
            let mut t_new = t + self.h_abs;
            if t + 1.01 * self.h_abs >= t_end {
                t_new = t_end;
                self.change_d((t_end - t) / self.h_abs);
                self.h_abs = t_end - t;
            }
            // The differences assume steps of exactly `h_abs`, so the
            // corrector uses that step, not the rounded `t_new - t` (SciPy's
            // choice): at t = 0.8, h = 1e-10 the two differ by 1e-6
            // relative, an error of 1e-6 in every step's increment that no
            // step reduction removes, which collapsed VDPOL's steps at its
            // jumps from rtol 1e-11 on. The time labels keep their
            // rounding (eps |t|), as in CVODE.
            let h = self.h_abs;
            for i in 0..n {
                let mut yp = 0.0;
                let mut ps = 0.0;
                for k in 0..=order {
                    yp += self.d[k][i];
                    if k >= 1 {
                        ps += self.d[k][i] * self.gamma[k];
                    }
                }
                self.y_predict[i] = yp;
                self.psi[i] = ps / self.alpha[order];
                self.scale[i] = ctx.atol[i] + ctx.rtol[i] * yp.abs();
            }
            self.floor_algebraic_scale();
            let c = h / self.alpha[order];
            let mut converged = false;
            let mut n_iter = 0;
            loop {
                if self.lu_c != c {
                    if let Err(column) = self.factor(ctx, c) {
                        self.nsing += 1;
                        if self.nsing >= 5 {
                            return Err(Error::SingularMatrix { t, column });
                        }
                        break;
                    }
                    self.nsing = 0;
                }
                let (conv, it) = self.newton(ctx, sys, t_new, c);
                n_iter = it;
                if conv {
                    converged = true;
                    break;
                }
                if current_jac {
                    break;
                }
                if ctx.rhs(sys, t_new, &self.y_predict, &mut self.f).is_err() {
                    break;
                }
                jacobian(
                    ctx,
                    sys,
                    t_new,
                    &self.y_predict,
                    &self.f,
                    &mut self.jac,
                    &mut self.y_new,
                    &mut self.rhs,
                )?;
                // A state-dependent M is frozen with the Jacobian, and the
                // Newton matrix gets the derivative of M(y) (psi + d) in y
                // at d = 0: M - c (J - d(M v)/dy) with v = psi / c (about x').
                self.mass.refresh(sys, t_new, &self.y_predict);
                if self.mass.kind() == MassKind::StateDependent {
                    for i in 0..n {
                        self.mtmp[i] = self.psi[i] / c;
                    }
                    mass_jacobian(
                        sys,
                        t_new,
                        &self.y_predict,
                        &self.mtmp,
                        &mut self.dm,
                        &mut self.y_new,
                        &mut self.m_iter,
                        &mut self.rhs,
                    )?;
                    for (j, d) in self.jac.iter_mut().zip(&self.dm) {
                        *j -= d;
                    }
                }
                self.lu_c = f64::NAN;
                current_jac = true;
            }
            if !converged {
                if matches!(
                    self.last_fail,
                    None | Some(Error::ConvergenceFailure { .. })
                ) {
                    ctx.newton_failed(t, h)?;
                    self.last_fail = Some(ctx.convergence_failure(t, h));
                } else {
                    ctx.stats.nreject += 1;
                }
                self.change_d(0.5);
                self.h_abs *= 0.5;
                continue;
            }
            let safety =
                0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + n_iter) as f64;
            for i in 0..n {
                self.scale[i] = ctx.atol[i] + ctx.rtol[i] * self.y_new[i].abs();
                self.rhs[i] = self.error_const[order] * self.corr[i];
            }
            self.floor_algebraic_scale();
            let error_norm = rms(&self.rhs, &self.scale);
            if error_norm > 1.0 {
                self.last_fail = None;
                ctx.error_test_failed(t, h)?;
                let factor = MIN_FACTOR.max(safety * error_norm.powf(-1.0 / (order + 1) as f64));
                self.change_d(factor);
                self.h_abs *= factor;
                continue;
            }
            // Accepted: update the differences (SciPy's update of D).
            self.last_fail = None;
            self.n_equal_steps += 1;
            self.t_old = t;
            self.t = t_new;
            for i in 0..n {
                let dv = self.corr[i];
                self.d[order + 2][i] = dv - self.d[order + 1][i];
                self.d[order + 1][i] = dv;
            }
            for k in (0..=order).rev() {
                let (a, b) = self.d.split_at_mut(k + 1);
                for (x, y) in a[k].iter_mut().zip(&b[0]) {
                    *x += y;
                }
            }
            if self.n_equal_steps < order + 1 {
                return Ok(());
            }
            let error_m_norm = if order > 1 {
                for i in 0..n {
                    self.rhs[i] = self.error_const[order - 1] * self.d[order][i];
                }
                rms(&self.rhs, &self.scale)
            } else {
                f64::INFINITY
            };
            let error_p_norm = if order < MAX_ORDER {
                for i in 0..n {
                    self.rhs[i] = self.error_const[order + 1] * self.d[order + 2][i];
                }
                rms(&self.rhs, &self.scale)
            } else {
                f64::INFINITY
            };
            let norms = [error_m_norm, error_norm, error_p_norm];
            let mut best = 0;
            let mut best_f = f64::NEG_INFINITY;
            for (k, e) in norms.iter().enumerate() {
                let f = e.powf(-1.0 / (order + k) as f64);
                if f > best_f {
                    best_f = f;
                    best = k;
                }
            }
            self.order = order + best - 1;
            let factor = MAX_FACTOR.min(safety * best_f);
            self.change_d(factor);
            self.h_abs *= factor;
            return Ok(());
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn x(&self) -> &[f64] {
        &self.d[0]
    }

    fn t_old(&self) -> f64 {
        self.t_old
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.d[0]);
        let h = self.h_abs;
        let mut p = 1.0;
        for k in 0..self.order {
            p *= (t - (self.t - h * k as f64)) / (h * (k + 1) as f64);
            for (o, dv) in out.iter_mut().zip(&self.d[k + 1]) {
                *o += dv * p;
            }
        }
    }
}
