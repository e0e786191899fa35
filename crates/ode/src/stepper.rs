//! The contract between the driver and the integration methods, and the
//! per-solve context (tolerances, limits, counters) the methods share.

use crate::error::Error;
use crate::solution::Stats;
use crate::system::System;

/// Per-solve settings and counters handed to a method.
pub(crate) struct Ctx<'a> {
    /// Relative tolerance per component.
    pub(crate) rtol: &'a [f64],
    /// Absolute tolerance per component.
    pub(crate) atol: &'a [f64],
    /// RADAU5 applies Hairer's tolerance transformation
    /// ([`crate::ToleranceMode::Hairer`]).
    pub(crate) hairer_radau: bool,
    /// User initial step (used at every segment start).
    pub(crate) h0: Option<f64>,
    /// Largest step.
    pub(crate) h_max: f64,
    /// Step-attempt limit and count.
    pub(crate) max_steps: usize,
    pub(crate) nsteps: usize,
    /// Work counters.
    pub(crate) stats: Stats,
    /// Whether dense output may be needed (t_eval or events).
    pub(crate) need_dense: bool,
    /// Events are located by interpolating inside any step.
    pub(crate) has_events: bool,
    /// The next output time the driver has not produced yet (`+∞` when none is left): a step
    /// ending before it is never interpolated.
    pub(crate) next_output: f64,
    /// Interleaved independent systems in the state ([`crate::Options::norm_groups`]).
    pub(crate) norm_groups: usize,
    /// Consecutive error-test failures of the step being attempted.
    pub(crate) error_fails: usize,
    /// Consecutive Newton failures of the step being attempted.
    pub(crate) newton_fails: usize,
}

/// Consecutive error-test failures of one step that end the integration
/// ([`Error::ErrorTestFailures`]). Each failure shrinks the step by up to 8–10
/// (RADAU5, DOPRI5) or 5 (BDF, Rodas5P), so 20 span at least 14 decades of
/// step size; CVODE stops after 7 (its `maxnef`), with smaller reductions.
pub(crate) const MAX_ERROR_FAILS: usize = 20;
/// Consecutive Newton failures of one step that end the integration
/// ([`Error::ConvergenceFailure`]): each halves the step at least (20: six
/// decades), and the Jacobian is refreshed after the first; CVODE stops
/// after 10 (its `maxncf`).
pub(crate) const MAX_NEWTON_FAILS: usize = 20;

impl Ctx<'_> {
    /// Whether the driver will interpolate inside the accepted step ending at `t_new`: with
    /// events always, with output times when the next one is not past `t_new`. The explicit
    /// methods build their dense output (DOP853: three more stages) only then.
    pub(crate) fn dense_needed(&self, t_new: f64) -> bool {
        self.need_dense && (self.has_events || self.next_output <= t_new)
    }

    /// Evaluate `dx = f(t, x)`, counting it and checking finiteness.
    pub(crate) fn rhs<S: System + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
    ) -> Result<(), Error> {
        self.stats.nfev += 1;
        sys.rhs(t, x, dx);
        match first_nonfinite(dx) {
            Some(component) => Err(Error::NonFiniteDerivative { component, t }),
            None => Ok(()),
        }
    }

    /// Record an error-test failure of a step of size `h` from `t`:
    /// [`Error::ErrorTestFailures`] when it is the [`MAX_ERROR_FAILS`]th in a row.
    pub(crate) fn error_test_failed(&mut self, t: f64, h: f64) -> Result<(), Error> {
        self.stats.nreject += 1;
        self.error_fails += 1;
        if self.error_fails >= MAX_ERROR_FAILS {
            return Err(Error::ErrorTestFailures {
                t,
                h,
                failures: self.error_fails,
            });
        }
        Ok(())
    }

    /// Record a Newton failure of a step of size `h` from `t`:
    /// [`Error::ConvergenceFailure`] when it is the [`MAX_NEWTON_FAILS`]th in a row.
    pub(crate) fn newton_failed(&mut self, t: f64, h: f64) -> Result<(), Error> {
        self.stats.nreject += 1;
        self.newton_fails += 1;
        if self.newton_fails >= MAX_NEWTON_FAILS {
            return Err(self.convergence_failure(t, h));
        }
        Ok(())
    }

    /// [`Error::ConvergenceFailure`] at `t` with the failures counted so far.
    pub(crate) fn convergence_failure(&self, t: f64, h: f64) -> Error {
        Error::ConvergenceFailure {
            t,
            h,
            failures: self.newton_fails,
        }
    }

    /// Reset the failure counts after an accepted step.
    pub(crate) fn accepted(&mut self) {
        self.error_fails = 0;
        self.newton_fails = 0;
    }

    /// Count one step attempt at last accepted time `t`.
    pub(crate) fn count_step(&mut self, t: f64) -> Result<(), Error> {
        self.nsteps += 1;
        if self.nsteps > self.max_steps {
            return Err(Error::TooManySteps {
                t,
                max_steps: self.max_steps,
            });
        }
        Ok(())
    }
}

/// The first component of `v` that is NaN or infinite. The common all-finite case is one
/// branch-free pass of integer operations that vectorizes: a double is NaN or infinite exactly
/// when its exponent field is all ones, i.e. when adding one unit of the exponent to the field
/// (`bits & EXP`) carries into the sign bit; OR-ing those sums over `v` (an associative
/// reduction, unlike a float sum) leaves the sign bit clear exactly when all are finite. Only
/// otherwise is the offending component searched for.
#[inline]
pub(crate) fn first_nonfinite(v: &[f64]) -> Option<usize> {
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    const UNIT: u64 = 1 << 52;
    let any = v
        .iter()
        .fold(0u64, |acc, x| acc | ((x.to_bits() & EXP) + UNIT));
    if any >> 63 == 0 {
        None
    } else {
        v.iter().position(|x| !x.is_finite())
    }
}

/// Error of a step-size underflow at `t` trying `h` (Hairer's test
/// `0.1|h| <= |t| eps`), or `None` if `h` is fine.
pub(crate) fn step_too_small(t: f64, h: f64) -> Option<Error> {
    if 0.1 * h.abs() <= t.abs() * f64::EPSILON || h.abs() < 1e-300 || !h.is_finite() {
        Some(Error::StepSizeTooSmall { t, h })
    } else {
        None
    }
}

/// Clamp a proposed step `h` from `t` so that the step never passes
/// `t_end`; returns `(h, last)` where `last` means the step lands on `t_end`
/// (the new time must then be set to `t_end` exactly).
pub(crate) fn clamp_step(t: f64, h: f64, h_max: f64, t_end: f64) -> (f64, bool) {
    let h = h.min(h_max);
    if t + 1.01 * h >= t_end {
        (t_end - t, true)
    } else {
        (h, false)
    }
}

/// Hairer's RMS error norm `sqrt(1/n sum (e_i / sk_i)^2)` with
/// `sk_i = atol_i + rtol_i max(|x0_i|, |x1_i|)`; with `groups = g > 1` the largest of the `g`
/// interleaved systems' own norms (system `j` holds the components `j, j + g, …`, summed in that
/// order, so each is bit-identical to the norm of that system alone). NaN propagates.
pub(crate) fn error_norm(
    e: &[f64],
    x0: &[f64],
    x1: &[f64],
    rtol: &[f64],
    atol: &[f64],
    groups: usize,
) -> f64 {
    let n = e.len();
    let (x0, x1, rtol, atol) = (&x0[..n], &x1[..n], &rtol[..n], &atol[..n]);
    let ratio = |i: usize| e[i] / (atol[i] + rtol[i] * x0[i].abs().max(x1[i].abs()));
    if groups <= 1 {
        // The ratios two at a time (packed), summed in component order.
        let mut s = 0.0;
        let pairs = n / 2;
        for k in 0..pairs {
            let (r0, r1) = (ratio(2 * k), ratio(2 * k + 1));
            s += r0 * r0;
            s += r1 * r1;
        }
        if n % 2 == 1 {
            let r = ratio(n - 1);
            s += r * r;
        }
        return (s / n.max(1) as f64).sqrt();
    }
    let m = (n / groups).max(1) as f64;
    if groups == 2 {
        // Two interleaved systems (a pair of runs): both sums in one pass over the pairs, each in
        // its own components' order (so exactly the strided loop's sums), which vectorizes.
        let mut s = [0.0_f64; 2];
        let pairs = e
            .chunks_exact(2)
            .zip(x0.chunks_exact(2))
            .zip(x1.chunks_exact(2))
            .zip(rtol.chunks_exact(2).zip(atol.chunks_exact(2)));
        for (((e, x0), x1), (rtol, atol)) in pairs {
            for lane in 0..2 {
                let sk = atol[lane] + rtol[lane] * x0[lane].abs().max(x1[lane].abs());
                let r = e[lane] / sk;
                s[lane] += r * r;
            }
        }
        return nan_max(nan_max(0.0, (s[0] / m).sqrt()), (s[1] / m).sqrt());
    }
    let mut worst = 0.0;
    for j in 0..groups {
        let mut s = 0.0;
        let mut i = j;
        while i < n {
            let sk = atol[i] + rtol[i] * x0[i].abs().max(x1[i].abs());
            let r = e[i] / sk;
            s += r * r;
            i += groups;
        }
        worst = nan_max(worst, (s / m).sqrt());
    }
    worst
}

/// The larger of `a` and `b`, NaN if either is (unlike `f64::max`, which drops a NaN).
pub(crate) fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b > a || b.is_nan() {
        b
    } else {
        a
    }
}

/// Hairer's initial step selection (`HINIT` of DOPRI5/DOP853) for a method
/// of order `order`. `f0 = f(t, x)`; `x1`, `f1` are scratch.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hinit<S: System + ?Sized>(
    ctx: &mut Ctx<'_>,
    sys: &mut S,
    t: f64,
    x: &[f64],
    f0: &[f64],
    order: i32,
    span: f64,
    x1: &mut [f64],
    f1: &mut [f64],
) -> Result<f64, Error> {
    // With interleaved systems (`ctx.norm_groups`), every quantity is per system, each summed
    // in its own component order, and the smallest step wins: one system's choice is
    // bit-identical to its choice alone. A system without information (a zero derivative, so
    // that Hairer's rule falls back to its 1e-6 guesses) does not vote unless none has any: a
    // system at rest would otherwise impose the fallback on its partners, and the error control
    // checks every system's first step anyway.
    let n = x.len();
    let g = ctx.norm_groups.max(1);
    let hmax = ctx.h_max.min(span);
    let (rtol, atol) = (ctx.rtol, ctx.atol);
    let sums = |j: usize, term: &dyn Fn(usize, f64) -> f64| {
        let mut s = 0.0;
        let mut i = j;
        while i < n {
            let sk = atol[i] + rtol[i] * x[i].abs();
            s += term(i, sk);
            i += g;
        }
        s
    };
    let dnf = |j: usize| sums(j, &|i, sk| (f0[i] / sk).powi(2));
    // The smallest of the informed choices, else of all (a single system always votes).
    let vote = |(informed, all): (f64, f64), h: f64, has_info: bool| {
        (
            if has_info { informed.min(h) } else { informed },
            all.min(h),
        )
    };
    let pick = |(informed, all): (f64, f64)| {
        if informed < f64::INFINITY {
            informed
        } else {
            all
        }
    };
    let mut h = (f64::INFINITY, f64::INFINITY);
    for j in 0..g {
        let (dnf, dny) = (dnf(j), sums(j, &|i, sk| (x[i] / sk).powi(2)));
        let h_j = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = vote(h, h_j, g == 1 || dnf > 1e-10);
    }
    let h = pick(h).min(hmax);
    for i in 0..n {
        x1[i] = x[i] + h * f0[i];
    }
    ctx.rhs(sys, t + h, x1, f1)?;
    let mut result = (f64::INFINITY, f64::INFINITY);
    for j in 0..g {
        let der2 = sums(j, &|i, sk| ((f1[i] - f0[i]) / sk).powi(2)).sqrt() / h;
        let der12 = der2.abs().max(dnf(j).sqrt());
        let h1 = if der12 <= 1e-15 {
            (h.abs() * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / f64::from(order))
        };
        result = vote(
            result,
            (100.0 * h.abs()).min(h1).min(hmax),
            g == 1 || der12 > 1e-15,
        );
    }
    Ok(pick(result))
}

/// An integration method driven step by step.
pub(crate) trait Stepper {
    /// Start (or restart) at `(t, x)`, integrating towards `t_end`: fresh
    /// first stage, initial step, Jacobian. `segment` is the segment index
    /// (0 at the start of a solve).
    fn begin<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t: f64,
        x: &[f64],
        t_end: f64,
        segment: usize,
    ) -> Result<(), Error>;

    /// Take one accepted step (retrying internally after rejections),
    /// never passing `t_end` and landing exactly on it for the last step.
    fn step<S: System + ?Sized>(
        &mut self,
        ctx: &mut Ctx<'_>,
        sys: &mut S,
        t_end: f64,
    ) -> Result<(), Error>;

    /// Current (last accepted) time.
    fn t(&self) -> f64;
    /// Current state.
    fn x(&self) -> &[f64];
    /// Start of the last accepted step.
    fn t_old(&self) -> f64;
    /// Dense output of the last accepted step at `t` in `[t_old, t]`.
    fn interpolate(&self, t: f64, out: &mut [f64]);
}

#[cfg(test)]
mod tests {
    use super::first_nonfinite;

    /// The first NaN or infinity at every position of odd and even lengths, next to the finite
    /// extremes (largest, subnormal, signed zeros) that must not be flagged.
    #[test]
    fn first_nonfinite_finds_the_first_bad_component() {
        let finite = [f64::MAX, -f64::MAX, 5e-324, -0.0, 0.0, 1.5, -2.0];
        for n in 0..=7 {
            let v: Vec<f64> = finite[..n].to_vec();
            assert_eq!(first_nonfinite(&v), None, "{v:?}");
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for i in 0..n {
                    let mut w = v.clone();
                    w[i] = bad;
                    if i + 1 < n {
                        w[n - 1] = f64::NAN;
                    }
                    assert_eq!(first_nonfinite(&w), Some(i), "{w:?}");
                }
            }
        }
    }
}
