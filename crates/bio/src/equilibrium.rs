//! Consistent numeric initial states for the elastic-tendon formulations.
//!
//! Both solves are bracketed bisections on the symbolic residual evaluated in f64, so they converge
//! to the last bit whenever a sign change is found and never step outside the residual's domain.

use sinew_sym::{Arena, Expr, FxHashMap};

use crate::error::{BioError, Result};
use crate::musculotendon::{Formulation, MusculotendonDeGroote2016, MusculotendonEquations};

/// Bisection of `f` on `[lo, hi]`, which must bracket a sign change.
fn bisect(f: impl Fn(f64) -> Result<f64>, mut lo: f64, mut hi: f64, what: &str) -> Result<f64> {
    let (mut f_lo, f_hi) = (f(lo)?, f(hi)?);
    if f_lo == 0.0 {
        return Ok(lo);
    }
    if f_hi == 0.0 {
        return Ok(hi);
    }
    if f_lo.signum() == f_hi.signum() || !f_lo.is_finite() && !f_hi.is_finite() {
        return Err(BioError::NotConverged {
            what: format!("{what} (no sign change on [{lo}, {hi}])"),
            residual: f_lo.abs().min(f_hi.abs()),
        });
    }
    for _ in 0..400 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let f_mid = f(mid)?;
        if f_mid == 0.0 {
            return Ok(mid);
        }
        if f_mid.is_nan() {
            return Err(BioError::NotConverged {
                what: format!("{what} (residual NaN at {mid})"),
                residual: f64::NAN,
            });
        }
        if f_mid.signum() == f_lo.signum() {
            lo = mid;
            f_lo = f_mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// `expr` evaluated with `var` set to `x` and every other atom from `value`.
fn eval_at(
    a: &Arena,
    expr: Expr,
    var: Expr,
    x: f64,
    value: &impl Fn(Expr) -> Option<f64>,
) -> Result<f64> {
    Ok(a.eval_many(&[expr], |e| if e == var { Some(x) } else { value(e) })?[0])
}

impl MusculotendonEquations {
    /// The definition these equations came from, in another formulation.
    fn reformulated(&self, a: &Arena, f: Formulation) -> Result<MusculotendonEquations> {
        MusculotendonDeGroote2016::new(
            self.name(),
            f,
            *self.constants(),
            *self.curves(),
            self.activation_dynamics().clone(),
        )?
        .equations(a, self.length(), self.extension_velocity())
    }

    /// The value of the musculotendon state (`l̃_M` or `F̃_T`) at which the fibre is isometric
    /// (`ṽ_M = 0`) and in equilibrium with the tendon, `fl_T(l̃_T) = (a·fl_act·fv(0) + fl_pas)·cos α`,
    /// for the path length, activation and constants given by `value`. `None` for the rigid tendon,
    /// which has no such state.
    pub fn static_equilibrium(
        &self,
        a: &Arena,
        value: impl Fn(Expr) -> Option<f64>,
    ) -> Result<Option<f64>> {
        if self.formulation() == Formulation::RigidTendon {
            return Ok(None);
        }
        let fli = self.reformulated(a, Formulation::FiberLengthImplicit)?;
        let (l_m_tilde, v_m_tilde) = (fli.state()[0], fli.algebraic()[0]);
        let zero: FxHashMap<Expr, Expr> = [(v_m_tilde, a.int(0))].into_iter().collect();
        let residual = a.subs(fli.forcing()[1], &zero);
        let k = self.constants();
        let [l_mt, w, l_mopt] = [self.length(), self.width(a), k.optimal_fiber_length];
        let v = a.eval_many(&[l_mt, w, l_mopt], &value)?;
        let (l_mt, w, l_mopt) = (v[0], v[1], v[2]);
        // The fibre spans from zero length along the tendon (l_M = w) to the whole path.
        let lo = w / l_mopt;
        let hi = (l_mt * l_mt + w * w).sqrt() / l_mopt;
        let lo = if lo > 0.0 {
            lo * (1.0 + 1e-15)
        } else {
            f64::MIN_POSITIVE
        };
        let f = |x: f64| eval_at(a, residual, l_m_tilde, x, &value);
        let x = bisect(f, lo, hi, "static equilibrium of the fibre length")?;
        if self.formulation().has_fiber_length_state() {
            Ok(Some(x))
        } else {
            let f_t = fli.outputs().normalized_tendon_force;
            Ok(Some(eval_at(a, f_t, l_m_tilde, x, &value)?))
        }
    }

    /// For the implicit formulations, the value of the algebraic variable (`ṽ_M` or `dF̃_T/dt`) that
    /// zeroes the residual at the state given by `value`: a consistent DAE initial condition.
    /// `None` for the explicit formulations.
    pub fn solve_algebraic(
        &self,
        a: &Arena,
        value: impl Fn(Expr) -> Option<f64>,
    ) -> Result<Option<f64>> {
        let Some(&var) = self.algebraic().first() else {
            return Ok(None);
        };
        let residual = self.forcing()[1];
        let f = |x: f64| eval_at(a, residual, var, x, &value);
        let f0 = f(0.0)?;
        if f0 == 0.0 {
            return Ok(Some(0.0));
        }
        let mut step = 1.0f64;
        for _ in 0..64 {
            for x in [step, -step] {
                let fx = f(x)?;
                if fx.is_finite() && fx.signum() != f0.signum() {
                    let (lo, hi) = if x > 0.0 { (0.0, x) } else { (x, 0.0) };
                    return bisect(f, lo, hi, "algebraic variable").map(Some);
                }
            }
            step *= 2.0;
        }
        Err(BioError::NotConverged {
            what: "algebraic variable (no sign change found)".to_owned(),
            residual: f0,
        })
    }
}
