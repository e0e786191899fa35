//! Dormand–Prince 5(4) (Hairer's DOPRI5) with its 4th-order dense output.

use crate::control::{Decision, PiController};
use crate::error::Error;
use crate::stepper::{Ctx, Stepper, clamp_step, error_norm, hinit, step_too_small};
use crate::system::System;

const C2: f64 = 0.2;
const C3: f64 = 0.3;
const C4: f64 = 0.8;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 0.2;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// DOPRI5 state and workspace.
#[derive(Debug)]
pub(crate) struct Dopri5 {
    t: f64,
    t_old: f64,
    h: f64,
    h_used: f64,
    x: Vec<f64>,
    x_new: Vec<f64>,
    xs: Vec<f64>,
    k: [Vec<f64>; 7],
    err: Vec<f64>,
    rc: [Vec<f64>; 5],
    ctrl: PiController,
    last_rejected: bool,
    nonfinite: Option<Error>,
}

impl Dopri5 {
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
            rc: std::array::from_fn(|_| v()),
            ctrl: PiController::dopri5(),
            last_rejected: false,
            nonfinite: None,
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
            xs[i] = x[i] + h * A21 * k1[i];
        }
        ctx.rhs(sys, t + C2 * h, xs, k2)?;
        for i in 0..n {
            xs[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        ctx.rhs(sys, t + C3 * h, xs, k3)?;
        for i in 0..n {
            xs[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        ctx.rhs(sys, t + C4 * h, xs, k4)?;
        for i in 0..n {
            xs[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        ctx.rhs(sys, t + C5 * h, xs, k5)?;
        for i in 0..n {
            xs[i] =
                x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        ctx.rhs(sys, t_new, xs, k6)?;
        let xn = &mut self.x_new[..n];
        for i in 0..n {
            xn[i] =
                x[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        ctx.rhs(sys, t_new, xn, k7)?;
        let err = &mut self.err[..n];
        for i in 0..n {
            err[i] =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        Ok(())
    }
}

impl Stepper for Dopri5 {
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
                    let n = self.x.len();
                    let [k1, _, k3, k4, k5, k6, k7] = &self.k;
                    let [r0, r1, r2, r3, r4] = &mut self.rc;
                    let (k1, k3, k4, k5, k6, k7) =
                        (&k1[..n], &k3[..n], &k4[..n], &k5[..n], &k6[..n], &k7[..n]);
                    let (r0, r1, r2, r3, r4) = (
                        &mut r0[..n],
                        &mut r1[..n],
                        &mut r2[..n],
                        &mut r3[..n],
                        &mut r4[..n],
                    );
                    let (x, x_new) = (&self.x[..n], &self.x_new[..n]);
                    for i in 0..n {
                        let dx = x_new[i] - x[i];
                        let bspl = h * k1[i] - dx;
                        r0[i] = x[i];
                        r1[i] = dx;
                        r2[i] = bspl;
                        r3[i] = dx - h * k7[i] - bspl;
                        r4[i] = h
                            * (D1 * k1[i]
                                + D3 * k3[i]
                                + D4 * k4[i]
                                + D5 * k5[i]
                                + D6 * k6[i]
                                + D7 * k7[i]);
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
        let s = (t - self.t_old) / self.h_used;
        let s1 = 1.0 - s;
        let [r0, r1, r2, r3, r4] = &self.rc;
        for i in 0..out.len() {
            out[i] = r0[i] + s * (r1[i] + s1 * (r2[i] + s * (r3[i] + s1 * r4[i])));
        }
    }
}
