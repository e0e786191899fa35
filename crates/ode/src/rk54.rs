//! The stepper shared by the seven-stage, first-same-as-last explicit
//! Runge–Kutta pairs of order 5(4) (DOPRI5, Tsit5): stages, error estimate,
//! step control and dense output, generic over the pair's tableau.

use crate::control::{Decision, PiController};
use crate::error::Error;
use crate::stepper::{Ctx, Stepper, clamp_step, error_norm, hinit, step_too_small};
use crate::system::System;

/// A seven-stage FSAL 5(4) pair: stage 7 is evaluated at the new solution
/// and becomes the next step's stage 1.
pub(crate) trait Pair54 {
    /// Nodes `c_2 … c_5` (`c_6 = c_7 = 1`).
    const C: [f64; 4];
    /// Row `i` holds `a_{i+2, 1..=i+1}` (zero-padded); the last row is the
    /// 5th-order weights `b` the solution advances with.
    const A: [[f64; 6]; 6];
    /// Error weights `e = b - b̂` over the seven stages (the 4th-order
    /// companion `b̂` gives the local error estimate `h Σ e_i k_i`).
    const E: [f64; 7];

    /// Fill the five dense-output vectors `d` of an accepted step of size
    /// `h` from `x` to `x_new` with stages `k`.
    fn dense(h: f64, x: &[f64], x_new: &[f64], k: &[Vec<f64>; 7], d: &mut [Vec<f64>; 5]);

    /// The dense output at `s = (t - t_old) / h` from the vectors of
    /// [`Pair54::dense`].
    fn interpolate(s: f64, d: &[Vec<f64>; 5], out: &mut [f64]);
}

/// State and workspace of a [`Pair54`] integration.
#[derive(Debug)]
pub(crate) struct Rk54<T> {
    t: f64,
    t_old: f64,
    h: f64,
    h_used: f64,
    x: Vec<f64>,
    x_new: Vec<f64>,
    xs: Vec<f64>,
    k: [Vec<f64>; 7],
    err: Vec<f64>,
    d: [Vec<f64>; 5],
    ctrl: PiController,
    last_rejected: bool,
    nonfinite: Option<Error>,
    pair: std::marker::PhantomData<T>,
}

impl<T: Pair54> Rk54<T> {
    pub(crate) fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Self {
            t: 0.0,
            t_old: 0.0,
            h: 0.0,
            h_used: 0.0,
            x: v(),
            x_new: v(),
            xs: v(),
            k: std::array::from_fn(|_| v()),
            err: v(),
            d: std::array::from_fn(|_| v()),
            ctrl: PiController::dopri5(),
            last_rejected: false,
            nonfinite: None,
            pair: std::marker::PhantomData,
        }
    }

    /// Stages 2..7 from `k[0] = f(t, x)`; fills `x_new`, `k`, `err`.
    fn stages<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        h: f64,
        t_new: f64,
    ) -> Result<(), Error> {
        let (a, c, e) = (&T::A, &T::C, &T::E);
        let t = self.t;
        let n = self.x.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let (x, xs) = (&self.x[..n], &mut self.xs[..n]);
        // Every vector resliced to length n, so the loops below compile without bounds checks.
        let (k1, k2, k3, k4, k5, k6, k7) = (
            &mut k1[..n],
            &mut k2[..n],
            &mut k3[..n],
            &mut k4[..n],
            &mut k5[..n],
            &mut k6[..n],
            &mut k7[..n],
        );
        for i in 0..n {
            xs[i] = x[i] + h * a[0][0] * k1[i];
        }
        ctx.rhs(sys, t + c[0] * h, xs, k2)?;
        for i in 0..n {
            xs[i] = x[i] + h * (a[1][0] * k1[i] + a[1][1] * k2[i]);
        }
        ctx.rhs(sys, t + c[1] * h, xs, k3)?;
        for i in 0..n {
            xs[i] = x[i] + h * (a[2][0] * k1[i] + a[2][1] * k2[i] + a[2][2] * k3[i]);
        }
        ctx.rhs(sys, t + c[2] * h, xs, k4)?;
        for i in 0..n {
            xs[i] =
                x[i] + h * (a[3][0] * k1[i] + a[3][1] * k2[i] + a[3][2] * k3[i] + a[3][3] * k4[i]);
        }
        ctx.rhs(sys, t + c[3] * h, xs, k5)?;
        for i in 0..n {
            xs[i] = x[i]
                + h * (a[4][0] * k1[i]
                    + a[4][1] * k2[i]
                    + a[4][2] * k3[i]
                    + a[4][3] * k4[i]
                    + a[4][4] * k5[i]);
        }
        ctx.rhs(sys, t_new, xs, k6)?;
        let xn = &mut self.x_new[..n];
        for i in 0..n {
            xn[i] = x[i]
                + h * (a[5][0] * k1[i]
                    + a[5][1] * k2[i]
                    + a[5][2] * k3[i]
                    + a[5][3] * k4[i]
                    + a[5][4] * k5[i]
                    + a[5][5] * k6[i]);
        }
        ctx.rhs(sys, t_new, xn, k7)?;
        let err = &mut self.err[..n];
        for i in 0..n {
            err[i] = h
                * (e[0] * k1[i]
                    + e[1] * k2[i]
                    + e[2] * k3[i]
                    + e[3] * k4[i]
                    + e[4] * k5[i]
                    + e[5] * k6[i]
                    + e[6] * k7[i]);
        }
        Ok(())
    }
}

impl<T: Pair54> Stepper for Rk54<T> {
    fn begin<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        x: &[f64],
        t_end: f64,
        _segment: usize,
    ) -> Result<(), Error> {
        self.t = t;
        self.t_old = t;
        self.x.copy_from_slice(x);
        self.h_used = 0.0;
        self.ctrl.reset();
        self.last_rejected = false;
        self.nonfinite = None;
        ctx.rhs(sys, t, x, &mut self.k[0])?;
        self.h = match ctx.h0 {
            Some(h) => h,
            None => {
                let [k1, k2, ..] = &mut self.k;
                hinit(ctx, sys, t, x, k1, 5, t_end - t, &mut self.xs, k2)?
            }
        };
        Ok(())
    }

    fn step<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t_end: f64,
    ) -> Result<(), Error> {
        loop {
            ctx.count_step(self.t)?;
            let (h, last) = clamp_step(self.t, self.h, ctx.h_max, t_end);
            if let Some(e) = step_too_small(self.t, h) {
                return Err(self.nonfinite.take().unwrap_or(e));
            }
            let t_new = if last { t_end } else { self.t + h };
            match self.stages(ctx, sys, h, t_new) {
                Ok(()) => self.nonfinite = None,
                Err(e @ Error::NonFiniteDerivative { .. }) => {
                    self.nonfinite = Some(e);
                    ctx.stats.nreject += 1;
                    self.last_rejected = true;
                    self.h = 0.25 * h;
                    continue;
                }
                Err(e) => return Err(e),
            }
            let err = error_norm(&self.err, &self.x, &self.x_new, ctx.rtol, ctx.atol);
            match self.ctrl.decide(h, err) {
                Decision::Accept(mut hnew) => {
                    if ctx.need_dense {
                        T::dense(h, &self.x, &self.x_new, &self.k, &mut self.d);
                    }
                    self.k.swap(0, 6);
                    std::mem::swap(&mut self.x, &mut self.x_new);
                    self.t_old = self.t;
                    self.t = t_new;
                    self.h_used = h;
                    hnew = hnew.min(ctx.h_max);
                    if self.last_rejected {
                        hnew = hnew.min(h);
                    }
                    self.last_rejected = false;
                    self.h = hnew;
                    return Ok(());
                }
                Decision::Reject(hnew) => {
                    ctx.stats.nreject += 1;
                    self.last_rejected = true;
                    self.h = hnew;
                }
            }
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn x(&self) -> &[f64] {
        &self.x
    }

    fn t_old(&self) -> f64 {
        self.t_old
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if self.h_used == 0.0 {
            out.copy_from_slice(&self.x);
            return;
        }
        T::interpolate((t - self.t_old) / self.h_used, &self.d, out);
    }
}
