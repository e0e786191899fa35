//! Event detection and root location on the dense output of a step.

use crate::options::{Direction, Event};
use crate::stepper::Stepper;

/// Whether a change of `g` from `g_old` to `g_new` is a counted crossing.
pub(crate) fn crosses(direction: Direction, g_old: f64, g_new: f64) -> bool {
    let rising = g_old < 0.0 && g_new >= 0.0;
    let falling = g_old > 0.0 && g_new <= 0.0;
    match direction {
        Direction::Rising => rising,
        Direction::Falling => falling,
        Direction::Both => rising || falling,
    }
}

/// Locate the root of `event` in `[ta, tb]` on the stepper's dense output,
/// given `g(ta) = ga` and `g(tb) = gb` of opposite signs (or `gb == 0`).
///
/// Illinois (modified regula falsi) keeping a bracket `[lo, hi]` where `lo`
/// has the sign before the crossing; returns `hi`, the earliest time found
/// at which the crossing has happened, within a few ulps of the root.
pub(crate) fn locate<M: Stepper>(
    stepper: &M,
    event: &Event,
    ta: f64,
    ga: f64,
    tb: f64,
    gb: f64,
    buf: &mut [f64],
) -> f64 {
    if gb == 0.0 {
        // The crossing may have happened earlier if g touched zero inside;
        // the step end is a valid crossing time.
        return tb;
    }
    let (mut lo, mut glo, mut hi, mut ghi) = (ta, ga, tb, gb);
    let mut last_side = 0i8;
    for _ in 0..200 {
        let tol = 2.0 * f64::EPSILON * lo.abs().max(hi.abs());
        if hi - lo <= tol {
            break;
        }
        let mut c = hi - ghi * (hi - lo) / (ghi - glo);
        if !(c > lo && c < hi) {
            c = 0.5 * (lo + hi);
            if !(c > lo && c < hi) {
                break;
            }
        }
        stepper.interpolate(c, buf);
        let gc = event.function.value(c, buf);
        if gc == 0.0 {
            return c;
        }
        if (gc < 0.0) == (glo < 0.0) {
            lo = c;
            glo = gc;
            if last_side == -1 {
                ghi *= 0.5;
            }
            last_side = -1;
        } else {
            hi = c;
            ghi = gc;
            if last_side == 1 {
                glo *= 0.5;
            }
            last_side = 1;
        }
    }
    hi
}
