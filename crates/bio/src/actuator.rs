//! Force and torque actuators (SymPy's `mechanics.actuator`), and musculotendons on pathways.
//!
//! Every actuator implements [`sinew_mech::Actuator`] (re-exported here): its loads, and for a
//! musculotendon its activation and fibre states, inputs, constants, rows `M ẋ = F` and named
//! outputs, all of which [`sinew_mech::System::add_actuator`] folds into the equations. The
//! path-based ones compute a scalar force (positive = expansile) and hand it to their pathway.

use sinew_mech::{Joint, Load, MechError, TorqueTarget, Vector, World};
use sinew_sym::Expr;

pub use sinew_mech::Actuator;

use crate::error::{BioError, Result};
use crate::musculotendon::{MusculotendonDeGroote2016, MusculotendonEquations};
use crate::pathway::Pathway;

/// A pathway's error as the mechanics crate's: geometry errors as they are, the others printed.
fn to_mech(actuator: &str, e: BioError) -> MechError {
    match e {
        BioError::Mech(m) => m,
        other => MechError::Actuator {
            actuator: actuator.to_owned(),
            message: other.to_string(),
        },
    }
}

/// The loads of a force along a pathway, for [`Actuator::to_loads`].
fn path_loads<'w, P: Pathway<'w>>(
    name: &str,
    pathway: &P,
    force: Result<Expr>,
) -> sinew_mech::Result<Vec<Load<'w>>> {
    force
        .and_then(|f| pathway.to_loads(f))
        .map_err(|e| to_mech(name, e))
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
    fn name(&self) -> String {
        "force actuator".into()
    }
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        path_loads(&self.name(), &self.pathway, Ok(self.force))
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
    fn name(&self) -> String {
        "linear spring".into()
    }
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        path_loads(&self.name(), &self.pathway, self.force())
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
    fn name(&self) -> String {
        "linear damper".into()
    }
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        path_loads(&self.name(), &self.pathway, self.force())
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
    fn name(&self) -> String {
        "Duffing spring".into()
    }
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        path_loads(&self.name(), &self.pathway, self.force())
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
    fn name(&self) -> String {
        "Coulomb friction".into()
    }
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        path_loads(&self.name(), &self.pathway, self.force())
    }
}

/// A torque `T·axis` on a target frame and its reaction `−T·axis` on another (SymPy's
/// `TorqueActuator(torque, axis, target_frame, reaction_frame)`; the axis is used as given, not
/// normalised). Target and reaction are frames or rigid bodies, as in SymPy.
///
/// ```
/// use sinew_bio::{Actuator, TorqueActuator};
/// use sinew_mech::{Inertia, PinJoint, RigidBody, World, inertia_principal};
/// let w = World::new();
/// let [m, k, b] = w.symbols_ex("m, k, b");
/// let [q, u] = w.dynamicsymbols_ex("q, u");
/// let [n, a] = w.frames("N, A");
/// let [o, ao] = w.points("O, Ao");
/// let ground = RigidBody::ground("ground", o, n);
/// let link = RigidBody::new("link", ao, a, m, Inertia::new(inertia_principal(a, m, m, m), ao));
/// let pin = PinJoint::builder("pin", &ground, &link).coordinates(q.id()).speeds(u.id())
///     .joint_axis(n.z()).build()?;
/// // a spring-damper at the joint: TorqueActuator.at_pin_joint(-k*q - b*u, pin)
/// let spring = TorqueActuator::at_pin_joint(-k * q - b * u, &pin);
/// assert_eq!(spring.to_loads()?.len(), 2);
/// let on_link = TorqueActuator::new(-k * q, n.z(), &link).with_reaction(&ground);
/// assert_eq!(on_link.reaction, Some(n));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueActuator<'w> {
    /// The torque magnitude `T`.
    pub torque: Expr,
    /// The axis.
    pub axis: Vector<'w>,
    /// The frame the torque acts on.
    pub target: sinew_mech::Frame<'w>,
    /// The frame the reaction acts on (none: the reaction goes to ground).
    pub reaction: Option<sinew_mech::Frame<'w>>,
}

impl<'w> TorqueActuator<'w> {
    /// A torque `torque·axis` on `target` (a frame or a rigid body), with no reaction.
    pub fn new(torque: impl Into<Expr>, axis: Vector<'w>, target: impl TorqueTarget<'w>) -> Self {
        Self {
            torque: torque.into(),
            axis,
            target: target.torque_frame(),
            reaction: None,
        }
    }

    /// The same with the reaction `−torque·axis` on `reaction` (a frame or a rigid body).
    pub fn with_reaction(mut self, reaction: impl TorqueTarget<'w>) -> Self {
        self.reaction = Some(reaction.torque_frame());
        self
    }

    /// The torque of a pin joint (SymPy's `TorqueActuator.at_pin_joint`): about the joint axis, on
    /// the child interframe, the reaction on the parent interframe.
    pub fn at_pin_joint(torque: impl Into<Expr>, joint: &Joint<'w>) -> Self {
        Self::new(torque, joint.joint_axis.clone(), joint.child_interframe)
            .with_reaction(joint.parent_interframe)
    }
}

impl<'w> Actuator<'w> for TorqueActuator<'w> {
    fn name(&self) -> String {
        "torque actuator".into()
    }
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        let t = self.axis.scale(self.torque);
        let mut loads = vec![Load::torque(self.target, t.clone())];
        if let Some(r) = self.reaction {
            loads.push(Load::torque(r, -t));
        }
        Ok(loads)
    }
}

/// A DeGroote 2016 musculotendon on a pathway: its equations (built from the pathway's length and
/// extension velocity) and the pathway that turns its force into loads. Made by
/// [`MusculotendonDeGroote2016::on_pathway`], which consumes the definition: its constants cannot be
/// changed afterwards without building it again.
///
/// As an [`Actuator`] it brings its states (`x`), excitation (`r`), constants (`p`), rows
/// `M ẋ = F` and outputs: `l_MT_{name}` (path length), `v_MT_{name}` (extension velocity), then
/// [`MusculotendonEquations::named_outputs`] (`l_M`, `v_M`, `F_T`, `F_M`, `l_T`, `cos_alpha` and
/// the normalised ones), leaving out the names of its own states.
#[derive(Clone, Debug, PartialEq)]
pub struct MusculotendonActuator<P> {
    pathway: P,
    equations: MusculotendonEquations,
}

impl<P> MusculotendonActuator<P> {
    /// The pathway.
    pub fn pathway(&self) -> &P {
        &self.pathway
    }

    /// The musculotendon equations on that pathway.
    pub fn equations(&self) -> &MusculotendonEquations {
        &self.equations
    }
}

impl MusculotendonDeGroote2016 {
    /// Puts the musculotendon on `pathway`: [`MusculotendonDeGroote2016::equations`] with the
    /// pathway's length and extension velocity.
    pub fn on_pathway<'w, P: Pathway<'w>>(self, pathway: P) -> Result<MusculotendonActuator<P>> {
        let a = pathway.attachments()[0].world().arena();
        let equations = self.equations(a, pathway.length()?, pathway.extension_velocity()?)?;
        Ok(MusculotendonActuator { pathway, equations })
    }
}

impl<'w, P: Pathway<'w>> Actuator<'w> for MusculotendonActuator<P> {
    fn name(&self) -> String {
        self.equations().name().to_owned()
    }

    /// The pathway's loads for the musculotendon's force `−F_T`: a tendon in tension pulls its
    /// attachments together.
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        path_loads(&self.name(), &self.pathway, Ok(self.equations().force()))
    }

    fn state_vars(&self) -> Vec<Expr> {
        self.equations().x().to_vec()
    }

    fn input_vars(&self) -> Vec<Expr> {
        self.equations().r().to_vec()
    }

    fn constants(&self) -> Vec<Expr> {
        self.equations().p().to_vec()
    }

    fn mass_matrix(&self) -> Vec<Vec<Expr>> {
        self.equations().mass_matrix().to_vec()
    }

    fn forcing(&self) -> Vec<Expr> {
        self.equations().forcing().to_vec()
    }

    fn outputs(&self) -> Vec<(String, Expr)> {
        let eq = &self.equations;
        let n = eq.name();
        let mut out = vec![
            (format!("l_MT_{n}"), eq.length()),
            (format!("v_MT_{n}"), eq.extension_velocity()),
        ];
        out.extend(eq.named_outputs());
        // A state's own name is its state column, not an output.
        out.retain(|(_, e)| !eq.x().contains(e));
        out
    }
}
