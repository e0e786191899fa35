//! The Jacobian `df/dx`: exact from the system, or by forward differences.

use crate::error::Error;
use crate::stepper::Ctx;
use crate::system::System;

/// Fill `jac` (row-major `n*n`) with `df/dx` at `(t, x)`.
///
/// Uses `System::jacobian` when provided, otherwise forward differences
/// with Hairer's increment `sqrt(eps * max(1e-5, |x_j|))`, reusing
/// `f0 = f(t, x)`. `xp` and `fp` are scratch of length `n`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn jacobian<S: System + ?Sized>(
    ctx: &mut Ctx<'_>,
    sys: &mut S,
    t: f64,
    x: &[f64],
    f0: &[f64],
    jac: &mut [f64],
    xp: &mut [f64],
    fp: &mut [f64],
) -> Result<(), Error> {
    let n = x.len();
    ctx.stats.njev += 1;
    if !sys.jacobian(t, x, jac) {
        xp.copy_from_slice(x);
        for j in 0..n {
            let delt = (f64::EPSILON * 1e-5f64.max(x[j].abs())).sqrt();
            xp[j] = x[j] + delt;
            ctx.rhs(sys, t, xp, fp)?;
            xp[j] = x[j];
            for i in 0..n {
                jac[i * n + j] = (fp[i] - f0[i]) / delt;
            }
        }
    }
    if let Some(k) = jac.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFiniteDerivative {
            component: k / n,
            t,
        });
    }
    Ok(())
}
