//! The [`Actuator`] trait: anything that applies loads to a [`System`](crate::System) and may bring
//! states of its own (SymPy's `ActuatorBase`, and the `x`, `r`, `p`, `M`, `F` of
//! `sympy.physics.biomechanics`' musculotendons).

use sinew_sym::Expr;

use crate::error::Result;
use crate::loads::Load;

/// An actuator of a [`System`](crate::System): its loads, and for actuators with dynamics of their
/// own (a musculotendon's activation and fibre states) the states, inputs, constants and rows
/// `M ẋ = F` of those dynamics, and named outputs.
///
/// Only [`Actuator::to_loads`] is required; a plain force or torque element
/// has no states. Expressions may hold the coordinates' derivatives `q̇` (a pathway's extension
/// velocity usually does): [`System::form_eoms`](crate::System::form_eoms) replaces them by the
/// kinematic differential equations' solution everywhere, outputs included.
///
/// ```
/// use sinew_mech::{Actuator, Load, Frame, Result, World};
/// use sinew_sym::Expr;
/// /// A torque `T·N.z` on a frame.
/// struct Motor<'w> { frame: Frame<'w>, torque: Expr }
/// impl<'w> Actuator<'w> for Motor<'w> {
///     fn name(&self) -> String { "motor".into() }
///     fn to_loads(&self) -> Result<Vec<Load<'w>>> {
///         Ok(vec![Load::torque(self.frame, self.torque * self.frame.z())])
///     }
/// }
/// let w = World::new();
/// let [n] = w.frames("N");
/// let [t] = w.dynamicsymbols("T");
/// let m = Motor { frame: n, torque: t };
/// assert_eq!(m.to_loads()?.len(), 1);
/// assert!(m.state_vars().is_empty());
/// # Ok::<(), sinew_mech::MechError>(())
/// ```
pub trait Actuator<'w> {
    /// The actuator's name, for messages (default `actuator`).
    fn name(&self) -> String {
        "actuator".into()
    }

    /// The loads it applies (SymPy's `to_loads()`).
    fn to_loads(&self) -> Result<Vec<Load<'w>>>;

    /// Its own state variables (SymPy's `x`), e.g. `[a_biceps]`; none by default.
    fn state_vars(&self) -> Vec<Expr> {
        Vec::new()
    }

    /// Its inputs (SymPy's `r`), e.g. the excitation `[e_biceps]`; none by default.
    fn input_vars(&self) -> Vec<Expr> {
        Vec::new()
    }

    /// Its constant symbols (SymPy's `p`); none by default. Informative: the model's parameters are
    /// the free symbols of the formed equations.
    fn constants(&self) -> Vec<Expr> {
        Vec::new()
    }

    /// `M` of its dynamics `M ẋ = F`, one row per state variable (SymPy's `M`); the identity by
    /// default.
    fn mass_matrix(&self) -> Vec<Vec<Expr>> {
        Vec::new()
    }

    /// `F` of its dynamics (SymPy's `F`, or `rhs()` when `M` is the identity); one entry per state
    /// variable.
    fn forcing(&self) -> Vec<Expr> {
        Vec::new()
    }

    /// Named outputs, e.g. `("F_T_biceps", tendon force)`; none by default.
    fn outputs(&self) -> Vec<(String, Expr)> {
        Vec::new()
    }
}

impl<'w, A: Actuator<'w> + ?Sized> Actuator<'w> for &A {
    fn name(&self) -> String {
        (**self).name()
    }
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        (**self).to_loads()
    }
    fn state_vars(&self) -> Vec<Expr> {
        (**self).state_vars()
    }
    fn input_vars(&self) -> Vec<Expr> {
        (**self).input_vars()
    }
    fn constants(&self) -> Vec<Expr> {
        (**self).constants()
    }
    fn mass_matrix(&self) -> Vec<Vec<Expr>> {
        (**self).mass_matrix()
    }
    fn forcing(&self) -> Vec<Expr> {
        (**self).forcing()
    }
    fn outputs(&self) -> Vec<(String, Expr)> {
        (**self).outputs()
    }
}

impl<'w, A: Actuator<'w> + ?Sized> Actuator<'w> for Box<A> {
    fn name(&self) -> String {
        (**self).name()
    }
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        (**self).to_loads()
    }
    fn state_vars(&self) -> Vec<Expr> {
        (**self).state_vars()
    }
    fn input_vars(&self) -> Vec<Expr> {
        (**self).input_vars()
    }
    fn constants(&self) -> Vec<Expr> {
        (**self).constants()
    }
    fn mass_matrix(&self) -> Vec<Vec<Expr>> {
        (**self).mass_matrix()
    }
    fn forcing(&self) -> Vec<Expr> {
        (**self).forcing()
    }
    fn outputs(&self) -> Vec<(String, Expr)> {
        (**self).outputs()
    }
}
