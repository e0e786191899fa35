//! The stages, error estimate and dense output shared by the seven-stage,
//! first-same-as-last explicit Runge–Kutta pairs of order 5(4) (DOPRI5,
//! Tsit5), generic over the pair's tableau; the step loop is [`Erk`]'s.

use crate::control::PiController;
use crate::erk::{Erk, ErkMethod};
use crate::error::Error;
use crate::stepper::{Ctx, error_norm, hinit};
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
    /// `h` from `x` to `x_new` with stages `k` (a pair that interpolates from
    /// the stages directly leaves this empty).
    fn dense(h: f64, x: &[f64], x_new: &[f64], k: &[Vec<f64>; 7], d: &mut [Vec<f64>; 5]);

    /// The dense output at `s = (t - t_old) / h` from the vectors of
    /// [`Pair54::dense`] or from the last accepted step itself.
    fn interpolate(s: f64, step: &LastStep<'_>, d: &[Vec<f64>; 5], out: &mut [f64]);
}

/// The last accepted step, as its dense output may read it: size, start and
/// stages `k_1 … k_7` in stage order.
pub(crate) struct LastStep<'a> {
    /// Step size.
    pub(crate) h: f64,
    /// The state the step started from.
    pub(crate) x_old: &'a [f64],
    /// The seven stages.
    pub(crate) k: [&'a [f64]; 7],
}

/// A [`Pair54`] integration under [`Erk`]'s step control.
pub(crate) type Rk54Stepper<T> = Erk<Rk54<T>>;

/// State and workspace of a [`Pair54`] integration.
#[derive(Debug)]
pub(crate) struct Rk54<T> {
    x: Vec<f64>,
    x_new: Vec<f64>,
    xs: Vec<f64>,
    k: [Vec<f64>; 7],
    err: Vec<f64>,
    d: [Vec<f64>; 5],
    /// Size of the last accepted step (read by the dense output).
    h_last: f64,
    pair: std::marker::PhantomData<T>,
}

impl<T: Pair54> Rk54<T> {
    pub(crate) fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Self {
            x: v(),
            x_new: v(),
            xs: v(),
            k: std::array::from_fn(|_| v()),
            err: v(),
            d: std::array::from_fn(|_| v()),
            h_last: 0.0,
            pair: std::marker::PhantomData,
        }
    }

    /// Stages 2..7 from `k[0] = f(t, x)`; fills `x_new`, `k`, `err`.
    fn stages<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
    ) -> Result<(), Error> {
        let (a, c, e) = (&T::A, &T::C, &T::E);
        let n = self.x.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let (x, xs) = (&self.x[..n], &mut self.xs[..n]);
        combine(xs, x, h, [a[0][0]], [&k1[..]]);
        ctx.rhs(sys, t + c[0] * h, xs, k2)?;
        combine(xs, x, h, [a[1][0], a[1][1]], [&k1[..], k2]);
        ctx.rhs(sys, t + c[1] * h, xs, k3)?;
        combine(xs, x, h, [a[2][0], a[2][1], a[2][2]], [&k1[..], k2, k3]);
        ctx.rhs(sys, t + c[2] * h, xs, k4)?;
        let r = &a[3];
        combine(xs, x, h, [r[0], r[1], r[2], r[3]], [&k1[..], k2, k3, k4]);
        ctx.rhs(sys, t + c[3] * h, xs, k5)?;
        let r = &a[4];
        combine(
            xs,
            x,
            h,
            [r[0], r[1], r[2], r[3], r[4]],
            [&k1[..], k2, k3, k4, k5],
        );
        ctx.rhs(sys, t_new, xs, k6)?;
        let xn = &mut self.x_new[..n];
        let r = &a[5];
        combine(
            xn,
            x,
            h,
            [r[0], r[1], r[2], r[3], r[4], r[5]],
            [&k1[..], k2, k3, k4, k5, k6],
        );
        ctx.rhs(sys, t_new, xn, k7)?;
        error_estimate(&mut self.err[..n], h, e, [&k1[..], k2, k3, k4, k5, k6, k7]);
        Ok(())
    }
}

/// `out = x + h·Σ_j w_j k_j` componentwise, summed left to right (the first stage as
/// `x + (h·w)·k`, as it has always been rounded). A function of its own so that `out`, a `&mut`
/// argument, is known not to alias `x` or the stages: inlined into [`Rk54::stages`], where every
/// vector is a field of one struct, the loops otherwise carry run-time overlap checks and a
/// scalar fallback.
#[inline(always)]
fn combine<const S: usize>(out: &mut [f64], x: &[f64], h: f64, w: [f64; S], k: [&[f64]; S]) {
    let n = out.len();
    let x = &x[..n];
    let k: [&[f64]; S] = std::array::from_fn(|j| &k[j][..n]);
    if S == 1 {
        let hw = h * w[0];
        for i in 0..n {
            out[i] = x[i] + hw * k[0][i];
        }
        return;
    }
    for i in 0..n {
        let mut acc = w[0] * k[0][i];
        for j in 1..S {
            acc += w[j] * k[j][i];
        }
        out[i] = x[i] + h * acc;
    }
}

/// `err = h·Σ_j e_j k_j` componentwise, summed left to right (see [`combine`] for why a
/// function).
#[inline(always)]
fn error_estimate(err: &mut [f64], h: f64, e: &[f64; 7], k: [&[f64]; 7]) {
    let n = err.len();
    let k: [&[f64]; 7] = std::array::from_fn(|j| &k[j][..n]);
    for i in 0..n {
        let mut acc = e[0] * k[0][i];
        for j in 1..7 {
            acc += e[j] * k[j][i];
        }
        err[i] = h * acc;
    }
}

impl<T: Pair54> ErkMethod for Rk54<T> {
    fn controller() -> PiController {
        PiController::dopri5()
    }

    fn start<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        x: &[f64],
        t_end: f64,
    ) -> Result<f64, Error> {
        self.x.copy_from_slice(x);
        ctx.rhs(sys, t, x, &mut self.k[0])?;
        Ok(match ctx.h0 {
            Some(h) => h,
            None => {
                let [k1, k2, ..] = &mut self.k;
                hinit(ctx, sys, t, x, k1, 5, t_end - t, &mut self.xs, k2)?
            }
        })
    }

    fn attempt<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
    ) -> Result<f64, Error> {
        self.stages(ctx, sys, t, h, t_new)?;
        Ok(error_norm(
            &self.err,
            &self.x,
            &self.x_new,
            ctx.rtol,
            ctx.atol,
            ctx.norm_groups,
        ))
    }

    fn accept<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        _sys: &mut S,
        _t: f64,
        h: f64,
        t_new: f64,
    ) -> Result<(), Error> {
        if ctx.dense_needed(t_new) {
            T::dense(h, &self.x, &self.x_new, &self.k, &mut self.d);
        }
        self.h_last = h;
        self.k.swap(0, 6);
        std::mem::swap(&mut self.x, &mut self.x_new);
        Ok(())
    }

    fn x(&self) -> &[f64] {
        &self.x
    }

    fn interpolate(&self, s: f64, out: &mut [f64]) {
        // After `accept`: `x_new` holds the step's start, `k[6]` its first stage and `k[0]`
        // its last (the next step's first); stages 2..6 stay until the next attempt.
        let k = &self.k;
        let step = LastStep {
            h: self.h_last,
            x_old: &self.x_new,
            k: [&k[6], &k[1], &k[2], &k[3], &k[4], &k[5], &k[0]],
        };
        T::interpolate(s, &step, &self.d, out);
    }
}
