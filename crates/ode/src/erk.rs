//! The explicit Runge–Kutta methods' common part (DOPRI5, Tsit5, DOP853): Hairer's step loop
//! (step count, clamping to the segment end, underflow check, rejection on a non-finite stage,
//! the PI controller's accept/reject) and the [`Stepper`] plumbing, around a method's stages
//! and dense output ([`ErkMethod`]).

use crate::control::{Decision, PiController};
use crate::error::Error;
use crate::stepper::{Ctx, Stepper, clamp_step, step_too_small};
use crate::system::System;

/// What an explicit pair supplies to [`Erk`]: its state, stages, error estimate and dense
/// output.
pub(crate) trait ErkMethod {
    /// The method's step-size controller.
    fn controller() -> PiController;

    /// Starts at `(t, x)`: stores `x`, evaluates the first stage and returns the initial step
    /// (`ctx.h0`, or Hairer's `hinit` for the method's order).
    fn start<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        x: &[f64],
        t_end: f64,
    ) -> Result<f64, Error>;

    /// The stages of a step of size `h` from `t` to `t_new`: the new state, pending until
    /// [`ErkMethod::accept`], and the step's error norm.
    fn attempt<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
    ) -> Result<f64, Error>;

    /// Makes the pending step of size `h` from `t` to `t_new` current, with its dense output
    /// when the driver will interpolate in it ([`Ctx::dense_needed`]).
    fn accept<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
    ) -> Result<(), Error>;

    /// The current state.
    fn x(&self) -> &[f64];

    /// The dense output of the last accepted step at `s = (t - t_old) / h` in `[0, 1]`.
    fn interpolate(&self, s: f64, out: &mut [f64]);
}

/// An explicit method `M` under Hairer's step control.
#[derive(Debug)]
pub(crate) struct Erk<M> {
    t: f64,
    t_old: f64,
    h: f64,
    h_used: f64,
    ctrl: PiController,
    last_rejected: bool,
    nonfinite: Option<Error>,
    method: M,
}

impl<M: ErkMethod> Erk<M> {
    pub(crate) fn new(method: M) -> Self {
        Self {
            t: 0.0,
            t_old: 0.0,
            h: 0.0,
            h_used: 0.0,
            ctrl: M::controller(),
            last_rejected: false,
            nonfinite: None,
            method,
        }
    }
}

impl<M: ErkMethod> Stepper for Erk<M> {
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
        self.h_used = 0.0;
        self.ctrl.reset();
        self.last_rejected = false;
        self.nonfinite = None;
        self.h = self.method.start(ctx, sys, t, x, t_end)?;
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
            let err = match self.method.attempt(ctx, sys, self.t, h, t_new) {
                Ok(err) => {
                    self.nonfinite = None;
                    err
                }
                Err(e @ Error::NonFiniteDerivative { .. }) => {
                    self.nonfinite = Some(e);
                    ctx.stats.nreject += 1;
                    self.last_rejected = true;
                    self.h = 0.25 * h;
                    continue;
                }
                Err(e) => return Err(e),
            };
            match self.ctrl.decide(h, err) {
                Decision::Accept(mut hnew) => {
                    self.method.accept(ctx, sys, self.t, h, t_new)?;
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
                    ctx.error_test_failed(self.t, h)?;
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
        self.method.x()
    }

    fn t_old(&self) -> f64 {
        self.t_old
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if self.h_used == 0.0 {
            out.copy_from_slice(self.method.x());
            return;
        }
        self.method.interpolate((t - self.t_old) / self.h_used, out);
    }
}
