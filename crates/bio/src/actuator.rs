//! Force and torque actuators (SymPy's `mechanics.actuator`), and musculotendons on pathways.
//!
//! Every actuator turns into loads for Kane's method through [`Actuator::to_loads`]; the
//! path-based ones compute a scalar force (positive = expansile) and hand it to their pathway.
//! Implement [`Actuator`] for your own.

use sinew_mech::{Frame, Load, Vector, World};
use sinew_sym::Expr;

use crate::error::Result;
use crate::musculotendon::{MusculotendonDeGroote2016, MusculotendonEquations};
use crate::pathway::Pathway;

/// Anything that applies loads to a multibody system.
pub trait Actuator<'w> {
    /// The loads, ready for [`sinew_mech::KanesMethod::kanes_equations`].
    fn to_loads(&self) -> Result<Vec<Load<'w>>>;
}

impl<'w, A: Actuator<'w> + ?Sized> Actuator<'w> for &A {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        (**self).to_loads()
    }
}

impl<'w, A: Actuator<'w> + ?Sized> Actuator<'w> for Box<A> {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        (**self).to_loads()
    }
}

/// The loads of several actuators, concatenated.
pub fn loads_of<'w>(actuators: &[&dyn Actuator<'w>]) -> Result<Vec<Load<'w>>> {
    let mut out = Vec::new();
    for act in actuators {
        out.extend(act.to_loads()?);
    }
    Ok(out)
}

/// A given force along a pathway (SymPy's `ForceActuator`): positive pushes the attachments apart.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceActuator<P> {
    /// The force (positive = expansile).
    pub force: Expr,
    /// The pathway.
    pub pathway: P,
}

impl<'w, P: Pathway<'w>> Actuator<'w> for ForceActuator<P> {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        self.pathway.to_loads(self.force)
    }
}

/// A linear spring along a pathway: `F = −k·(L − L₀)`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearSpring<P> {
    /// The stiffness `k`.
    pub stiffness: Expr,
    /// The pathway.
    pub pathway: P,
    /// The unstretched length `L₀` (SymPy's default is 0).
    pub equilibrium_length: Expr,
}

impl<'w, P: Pathway<'w>> LinearSpring<P> {
    /// A spring of stiffness `k` and unstretched length `l0` along `pathway`.
    pub fn new(stiffness: Expr, pathway: P, equilibrium_length: Expr) -> Self {
        Self {
            stiffness,
            pathway,
            equilibrium_length,
        }
    }

    /// The force `−k·(L − L₀)`.
    pub fn force(&self) -> Result<Expr> {
        let a = self.pathway.attachments()[0].world().arena();
        let stretch = a.sub(self.pathway.length()?, self.equilibrium_length);
        Ok(a.neg(a.mul(self.stiffness, stretch)))
    }
}

impl<'w, P: Pathway<'w>> Actuator<'w> for LinearSpring<P> {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        self.pathway.to_loads(self.force()?)
    }
}

/// A linear damper along a pathway: `F = −c·L̇`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearDamper<P> {
    /// The damping coefficient `c`.
    pub damping: Expr,
    /// The pathway.
    pub pathway: P,
}

impl<'w, P: Pathway<'w>> LinearDamper<P> {
    /// A damper of coefficient `c` along `pathway`.
    pub fn new(damping: Expr, pathway: P) -> Self {
        Self { damping, pathway }
    }

    /// The force `−c·L̇`.
    pub fn force(&self) -> Result<Expr> {
        let a = self.pathway.attachments()[0].world().arena();
        Ok(a.neg(a.mul(self.damping, self.pathway.extension_velocity()?)))
    }
}

impl<'w, P: Pathway<'w>> Actuator<'w> for LinearDamper<P> {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        self.pathway.to_loads(self.force()?)
    }
}

/// A Duffing (cubic) spring along a pathway: `x = L − L₀`, `F = −β·x − α·x³`.
#[derive(Clone, Debug, PartialEq)]
pub struct DuffingSpring<P> {
    /// The linear stiffness `β`.
    pub linear_stiffness: Expr,
    /// The cubic stiffness `α`.
    pub nonlinear_stiffness: Expr,
    /// The pathway.
    pub pathway: P,
    /// The unstretched length `L₀`.
    pub equilibrium_length: Expr,
}

impl<'w, P: Pathway<'w>> DuffingSpring<P> {
    /// A Duffing spring along `pathway`.
    pub fn new(
        linear_stiffness: Expr,
        nonlinear_stiffness: Expr,
        pathway: P,
        equilibrium_length: Expr,
    ) -> Self {
        Self {
            linear_stiffness,
            nonlinear_stiffness,
            pathway,
            equilibrium_length,
        }
    }

    /// The force `−β·x − α·x³`.
    pub fn force(&self) -> Result<Expr> {
        let a = self.pathway.attachments()[0].world().arena();
        let x = a.ex(a.sub(self.pathway.length()?, self.equilibrium_length));
        let f = -(x * self.linear_stiffness) - x.powi(3) * self.nonlinear_stiffness;
        Ok(f.id())
    }
}

impl<'w, P: Pathway<'w>> Actuator<'w> for DuffingSpring<P> {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        self.pathway.to_loads(self.force()?)
    }
}

/// Coulomb kinetic friction along a pathway, with optional Stribeck and viscous terms:
/// `v = L̇`, `F = −(μ_k f_n + (μ_s − μ_k) f_n exp(−(v/v_s)²))·sign(v) − σ·v`.
#[derive(Clone, Debug, PartialEq)]
pub struct CoulombKineticFriction<P> {
    /// The kinetic friction coefficient `μ_k`.
    pub mu_k: Expr,
    /// The normal force `f_n`.
    pub f_n: Expr,
    /// The pathway.
    pub pathway: P,
    /// The Stribeck velocity `v_s` (SymPy's default 0.01).
    pub v_s: Expr,
    /// The viscous coefficient `σ` (default 0).
    pub sigma: Expr,
    /// The static friction coefficient `μ_s` (default `μ_k`: no Stribeck peak).
    pub mu_s: Expr,
}

impl<'w, P: Pathway<'w>> CoulombKineticFriction<P> {
    /// Friction with SymPy's defaults: `v_s = 0.01`, `σ = 0`, `μ_s = μ_k`.
    pub fn new(w: &'w World, mu_k: Expr, f_n: Expr, pathway: P) -> Self {
        let a = w.arena();
        Self {
            mu_k,
            f_n,
            pathway,
            v_s: a.float(0.01),
            sigma: a.int(0),
            mu_s: mu_k,
        }
    }

    /// The force.
    pub fn force(&self) -> Result<Expr> {
        let a = self.pathway.attachments()[0].world().arena();
        let v = a.ex(self.pathway.extension_velocity()?);
        let (mu_k, mu_s, f_n) = (a.ex(self.mu_k), a.ex(self.mu_s), a.ex(self.f_n));
        let stribeck = ((v / self.v_s).powi(2) * -1i64).exp();
        let magnitude = mu_k * f_n + (mu_s - mu_k) * f_n * stribeck;
        Ok((-(magnitude * v.sign()) - v * self.sigma).id())
    }
}

impl<'w, P: Pathway<'w>> Actuator<'w> for CoulombKineticFriction<P> {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        self.pathway.to_loads(self.force()?)
    }
}

/// A torque `T·axis` on a target frame and its reaction `−T·axis` on another (SymPy's
/// `TorqueActuator`; the axis is used as given, not normalised).
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueActuator<'w> {
    /// The torque magnitude `T`.
    pub torque: Expr,
    /// The axis.
    pub axis: Vector<'w>,
    /// The frame the torque acts on.
    pub target: Frame<'w>,
    /// The frame the reaction acts on (none: the reaction goes to ground).
    pub reaction: Option<Frame<'w>>,
}

impl<'w> TorqueActuator<'w> {
    /// A torque `torque·axis` on `target`, `−torque·axis` on `reaction`.
    pub fn new(
        torque: Expr,
        axis: Vector<'w>,
        target: Frame<'w>,
        reaction: Option<Frame<'w>>,
    ) -> Self {
        Self {
            torque,
            axis,
            target,
            reaction,
        }
    }
}

impl<'w> Actuator<'w> for TorqueActuator<'w> {
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        let t = self.axis.scale(self.torque);
        let mut loads = vec![Load::torque(self.target, t.clone())];
        if let Some(r) = self.reaction {
            loads.push(Load::torque(r, -t));
        }
        Ok(loads)
    }
}

/// A DeGroote 2016 musculotendon on a pathway: its equations (built from the pathway's length and
/// extension velocity) and the pathway that turns its force into loads.
#[derive(Clone, Debug, PartialEq)]
pub struct MusculotendonActuator<P> {
    /// The pathway.
    pub pathway: P,
    /// The musculotendon equations on that pathway.
    pub equations: MusculotendonEquations,
}

impl MusculotendonDeGroote2016 {
    /// Puts the musculotendon on `pathway`: [`MusculotendonDeGroote2016::equations`] with the
    /// pathway's length and extension velocity.
    pub fn on_pathway<'w, P: Pathway<'w>>(&self, pathway: P) -> Result<MusculotendonActuator<P>> {
        let a = pathway.attachments()[0].world().arena();
        let equations = self.equations(a, pathway.length()?, pathway.extension_velocity()?)?;
        Ok(MusculotendonActuator { pathway, equations })
    }
}

impl<'w, P: Pathway<'w>> Actuator<'w> for MusculotendonActuator<P> {
    /// The pathway's loads for the musculotendon's force `−F_T`: a tendon in tension pulls its
    /// attachments together.
    fn to_loads(&self) -> Result<Vec<Load<'w>>> {
        self.pathway.to_loads(self.equations.force())
    }
}
