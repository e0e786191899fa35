//! [`System`]: a multibody model assembled piece by piece, as `sympy.physics.mechanics.System`
//! (SymPy 1.14), and its [`EquationsOfMotion`].
//!
//! Every adder checks what it is given at the line that gives it (a coordinate that is not a
//! dynamic symbol, an object already added, an expression that is zero, a constraint whose negative
//! is already there) and returns a typed [`MechError`]. [`System::validate`] returns *every*
//! structural problem at once (counts of dependent coordinates and holonomic constraints, of
//! dependent speeds and velocity constraints, of coordinates and kinematic differential equations,
//! and Lagrange's requirements); [`System::form_eoms`] refuses a system with any.
//!
//! Unlike SymPy's, a `System` keeps no formed equations that a later mutation could leave stale:
//! [`System::form_eoms`] returns them as an owned value.

use sinew_sym::{Arena, Expr, FxHashMap, FxHashSet, Node};

use crate::actuator::Actuator;
use crate::body::{Body, RigidBody, kinetic_energy};
use crate::error::{MechError, Result};
use crate::frame::Frame;
use crate::generalized::generalized_forces;
use crate::joint::Joint;
use crate::kane::{ConstraintSolver, KanesMethod};
use crate::lagrange::LagrangesMethod;
use crate::loads::Load;
use crate::point::Point;
use crate::vector::Vector;
use crate::world::World;

/// Which method [`System::form_eoms`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EomMethod {
    /// Kane's method (SymPy's default `KanesMethod`), with the dependent speeds eliminated
    /// symbolically.
    #[default]
    Kane,
    /// Lagrange's method (`LagrangesMethod`): needs speeds that are the coordinates' derivatives
    /// (`u − q̇` kinematic equations) and no constraints (which would add multipliers).
    Lagrange,
}

/// A multibody system: its inertial frame and fixed point, coordinates, speeds, kinematic
/// differential equations, constraints, bodies, joints, loads and actuators.
///
/// A pendulum, each line beside SymPy's:
///
/// ```
/// use sinew_mech::{Particle, PinJoint, RigidBody, System, World};
/// let w = World::new();
/// let [m, l, g] = w.symbols_ex("m, l, g");
/// let [n] = w.frames("N");
/// let [o, p] = w.points("O, P");
/// let ground = RigidBody::ground("ground", o, n);          // ground = RigidBody('ground', frame=N, masscenter=O)
/// let mut sys = System::from_newtonian(&ground);           // system = System.from_newtonian(ground)
/// let [q, u] = w.dynamicsymbols("q, u");
/// let [b] = w.frames("B");
/// b.orient_axis(n, q, n.z())?;                             // B.orient_axis(N, q, N.z)
/// b.set_ang_vel(n, u * n.z());                             // B.set_ang_vel(N, u*N.z)
/// p.set_pos(o, -(l * b.y()));                              // P.set_pos(O, -l*B.y)
/// p.v2pt_theory(o, n, b)?;                                 // P.v2pt_theory(O, N, B)
/// sys.add_coordinates([q])?;                               // system.add_coordinates(q)
/// sys.add_speeds([u])?;                                    // system.add_speeds(u)
/// sys.add_kdes([w.ex(u) - w.ex(q).dt()])?;                 // system.add_kdes(u - q.diff())
/// sys.add_bodies([Particle::new("bob", p, m)])?;           // system.add_bodies(Particle('bob', P, m))
/// sys.apply_uniform_gravity(-(g * n.y()))?;                // system.apply_uniform_gravity(-g*N.y)
/// assert!(sys.validate().is_empty());                      // system.validate_system()
/// let eoms = sys.form_eoms()?;                             // system.form_eoms()
/// // m l² u̇ = −m g l sin q
/// let x = |e| Some(if e == q { 0.5 } else { 1.0 });
/// let a = w.arena();
/// let f = a.eval_many(&eoms.forcing, x)?;
/// let mm = a.eval_many(&eoms.mass_matrix[1], x)?;
/// assert!((f[1] / mm[1] + 0.5f64.sin()).abs() < 1e-15);
/// assert_eq!(eoms.states, [q, u]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct System<'w> {
    w: &'w World,
    frame: Frame<'w>,
    fixed_point: Point<'w>,
    q_ind: Vec<Expr>,
    q_dep: Vec<Expr>,
    u_ind: Vec<Expr>,
    u_dep: Vec<Expr>,
    kdes: Vec<Expr>,
    bodies: Vec<Body<'w>>,
    joints: Vec<Joint<'w>>,
    loads: Vec<Load<'w>>,
    actuators: Vec<Box<dyn Actuator<'w> + 'w>>,
    holonomic: Vec<Expr>,
    nonholonomic: Vec<Expr>,
    velocity_constraints: Option<Vec<Expr>>,
}

/// The complete first-order model `M ẋ = F` of a [`System`], over the state
/// `x = [q_ind; q_dep; u_ind; u_dep; actuator states]`, with every coordinate derivative `q̇`
/// replaced by the kinematic differential equations' solution (in `M`, `F`, the constraints and the
/// outputs). Plain expression ids of the world's arena: no borrow of the world, so the arena can be
/// taken back (`World::into_arena`) to build a numeric model.
#[derive(Debug, Clone, PartialEq)]
pub struct EquationsOfMotion {
    /// The method used.
    pub method: EomMethod,
    /// The coordinates, independent then dependent.
    pub q: Vec<Expr>,
    /// How many of `q` are dependent (the last ones).
    pub n_q_dependent: usize,
    /// The speeds, independent then dependent.
    pub u: Vec<Expr>,
    /// How many of `u` are dependent (the last ones).
    pub n_u_dependent: usize,
    /// The actuators' state variables, actuator after actuator.
    pub actuator_states: Vec<Expr>,
    /// `[q; u; actuator_states]`.
    pub states: Vec<Expr>,
    /// The inputs: the actuators' input variables, then any other function of time the equations
    /// hold that is not a state (a specified torque `T(t)`), in order of creation.
    pub inputs: Vec<Expr>,
    /// The constant symbols the equations, constraints and outputs hold, in order of creation.
    pub constants: Vec<Expr>,
    /// `M`, row-major, `states × states`.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// `F`.
    pub forcing: Vec<Expr>,
    /// The holonomic constraints `f_h(q) = 0`.
    pub holonomic: Vec<Expr>,
    /// The velocity constraints in the speeds (the time derivative of the holonomic ones stacked on
    /// the nonholonomic ones, unless set explicitly).
    pub velocity_constraints: Vec<Expr>,
    /// The actuators' named outputs.
    pub outputs: Vec<(String, Expr)>,
    /// `q̇ᵢ → its solution`, the substitution applied everywhere.
    pub kindiff: Vec<(Expr, Expr)>,
}

fn is_dynamic(a: &Arena, e: Expr) -> bool {
    a.with_node(e, |n| matches!(n, Node::Dynamic(_, 0)))
}

fn is_zero(a: &Arena, e: Expr) -> bool {
    a.as_number(e).is_some_and(|n| n.is_zero())
}

impl<'w> System<'w> {
    /// A system in the inertial `frame` with the fixed point `fixed_point` (its velocity in `frame`
    /// is set to zero), as `System(frame, fixed_point)`.
    pub fn new(frame: Frame<'w>, fixed_point: Point<'w>) -> System<'w> {
        let w = frame.w;
        fixed_point.set_vel(frame, w.zero());
        System {
            w,
            frame,
            fixed_point,
            q_ind: Vec::new(),
            q_dep: Vec::new(),
            u_ind: Vec::new(),
            u_dep: Vec::new(),
            kdes: Vec::new(),
            bodies: Vec::new(),
            joints: Vec::new(),
            loads: Vec::new(),
            actuators: Vec::new(),
            holonomic: Vec::new(),
            nonholonomic: Vec::new(),
            velocity_constraints: None,
        }
    }

    /// The system whose inertial frame and fixed point are `newtonian`'s frame and mass centre, with
    /// `newtonian` as its first body (SymPy's `System.from_newtonian(body)`; see
    /// [`RigidBody::ground`]).
    pub fn from_newtonian(newtonian: &RigidBody<'w>) -> System<'w> {
        let mut s = System::new(newtonian.frame, newtonian.masscenter);
        s.bodies.push(newtonian.into());
        s
    }

    /// The world.
    pub fn world(&self) -> &'w World {
        self.w
    }

    /// The inertial frame.
    pub fn frame(&self) -> Frame<'w> {
        self.frame
    }

    /// The fixed point.
    pub fn fixed_point(&self) -> Point<'w> {
        self.fixed_point
    }

    /// The inertial frame's `x̂`.
    pub fn x(&self) -> Vector<'w> {
        self.frame.x()
    }

    /// The inertial frame's `ŷ`.
    pub fn y(&self) -> Vector<'w> {
        self.frame.y()
    }

    /// The inertial frame's `ẑ`.
    pub fn z(&self) -> Vector<'w> {
        self.frame.z()
    }

    /// The coordinates `[q_ind; q_dep]`.
    pub fn q(&self) -> Vec<Expr> {
        self.q_ind.iter().chain(&self.q_dep).copied().collect()
    }

    /// The speeds `[u_ind; u_dep]`.
    pub fn u(&self) -> Vec<Expr> {
        self.u_ind.iter().chain(&self.u_dep).copied().collect()
    }

    /// The independent coordinates.
    pub fn q_ind(&self) -> &[Expr] {
        &self.q_ind
    }

    /// The dependent coordinates.
    pub fn q_dep(&self) -> &[Expr] {
        &self.q_dep
    }

    /// The independent speeds.
    pub fn u_ind(&self) -> &[Expr] {
        &self.u_ind
    }

    /// The dependent speeds.
    pub fn u_dep(&self) -> &[Expr] {
        &self.u_dep
    }

    /// The kinematic differential equations.
    pub fn kdes(&self) -> &[Expr] {
        &self.kdes
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body<'w>] {
        &self.bodies
    }

    /// The joints.
    pub fn joints(&self) -> &[Joint<'w>] {
        &self.joints
    }

    /// The loads added directly (the actuators' come on top in [`System::form_eoms`]).
    pub fn loads(&self) -> &[Load<'w>] {
        &self.loads
    }

    /// The actuators.
    pub fn actuators(&self) -> &[Box<dyn Actuator<'w> + 'w>] {
        &self.actuators
    }

    /// The holonomic constraints.
    pub fn holonomic_constraints(&self) -> &[Expr] {
        &self.holonomic
    }

    /// The nonholonomic constraints.
    pub fn nonholonomic_constraints(&self) -> &[Expr] {
        &self.nonholonomic
    }

    /// The velocity constraints: as set, or the time derivative of the holonomic constraints
    /// stacked on the nonholonomic ones.
    pub fn velocity_constraints(&self) -> Vec<Expr> {
        match &self.velocity_constraints {
            Some(v) => v.clone(),
            None => {
                let mut v = self.w.arena().dt_many(&self.holonomic);
                v.extend(&self.nonholonomic);
                v
            }
        }
    }

    /// The body called `name` (SymPy's `get_body`).
    pub fn get_body(&self, name: &str) -> Option<&Body<'w>> {
        self.bodies.iter().find(|b| b.name() == name)
    }

    /// The joint called `name` (SymPy's `get_joint`).
    pub fn get_joint(&self, name: &str) -> Option<&Joint<'w>> {
        self.joints.iter().find(|j| j.name == name)
    }

    fn check_symbols(&self, what: &str, new: &[Expr]) -> Result<()> {
        let a = self.w.arena();
        let known: FxHashSet<Expr> = self
            .q_ind
            .iter()
            .chain(&self.q_dep)
            .chain(&self.u_ind)
            .chain(&self.u_dep)
            .copied()
            .collect();
        let mut seen = FxHashSet::default();
        for &x in new {
            if !is_dynamic(a, x) {
                return Err(MechError::NotADynamicSymbol {
                    what: what.to_owned(),
                    expr: self.w.show(x),
                });
            }
            if known.contains(&x) || !seen.insert(x) {
                return Err(MechError::AlreadyInSystem {
                    what: what.to_owned(),
                    name: self.w.show(x),
                });
            }
        }
        Ok(())
    }

    /// Adds independent coordinates (`add_coordinates(*q)`).
    pub fn add_coordinates(
        &mut self,
        q: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        let q: Vec<Expr> = q.into_iter().map(Into::into).collect();
        self.check_symbols("coordinate", &q)?;
        self.q_ind.extend(q);
        Ok(self)
    }

    /// Adds dependent coordinates (`add_coordinates(*q, independent=False)`), one per holonomic
    /// constraint.
    pub fn add_dependent_coordinates(
        &mut self,
        q: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        let q: Vec<Expr> = q.into_iter().map(Into::into).collect();
        self.check_symbols("coordinate", &q)?;
        self.q_dep.extend(q);
        Ok(self)
    }

    /// Adds independent speeds (`add_speeds(*u)`).
    pub fn add_speeds(
        &mut self,
        u: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        let u: Vec<Expr> = u.into_iter().map(Into::into).collect();
        self.check_symbols("speed", &u)?;
        self.u_ind.extend(u);
        Ok(self)
    }

    /// Adds dependent speeds (`add_speeds(*u, independent=False)`), one per velocity constraint.
    pub fn add_dependent_speeds(
        &mut self,
        u: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        let u: Vec<Expr> = u.into_iter().map(Into::into).collect();
        self.check_symbols("speed", &u)?;
        self.u_dep.extend(u);
        Ok(self)
    }

    /// Appends expressions to `list` after SymPy's `_parse_expressions` checks: none zero, none
    /// already there (nor, with `negatives`, its negative).
    fn push_exprs(
        w: &World,
        list: &mut Vec<Expr>,
        what: &str,
        new: impl IntoIterator<Item = impl Into<Expr>>,
        negatives: bool,
    ) -> Result<()> {
        let a = w.arena();
        let new: Vec<Expr> = new.into_iter().map(Into::into).collect();
        let mut all: Vec<Expr> = list.clone();
        for (i, &e) in new.iter().enumerate() {
            if is_zero(a, e) {
                return Err(MechError::ZeroExpression {
                    what: what.to_owned(),
                    index: i,
                });
            }
            let negated = |&x: &Expr| is_zero(a, a.add(x, e));
            if all.contains(&e) || (negatives && all.iter().any(negated)) {
                return Err(MechError::AlreadyInSystem {
                    what: what.to_owned(),
                    name: w.show(e),
                });
            }
            all.push(e);
        }
        *list = all;
        Ok(())
    }

    /// Adds kinematic differential equations `f(q̇, u, q) = 0`, linear in `q̇` (`add_kdes`).
    pub fn add_kdes(
        &mut self,
        eqs: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        Self::push_exprs(
            self.w,
            &mut self.kdes,
            "kinematic differential equation",
            eqs,
            true,
        )?;
        Ok(self)
    }

    /// Adds holonomic constraints `f(q) = 0` (`add_holonomic_constraints`).
    pub fn add_holonomic_constraints(
        &mut self,
        eqs: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        Self::push_exprs(
            self.w,
            &mut self.holonomic,
            "holonomic constraint",
            eqs,
            true,
        )?;
        Ok(self)
    }

    /// Adds nonholonomic constraints, linear in the speeds (`add_nonholonomic_constraints`).
    pub fn add_nonholonomic_constraints(
        &mut self,
        eqs: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        Self::push_exprs(
            self.w,
            &mut self.nonholonomic,
            "nonholonomic constraint",
            eqs,
            true,
        )?;
        Ok(self)
    }

    /// Sets the velocity constraints explicitly (SymPy's `velocity_constraints` setter), replacing
    /// the default `[d/dt holonomic; nonholonomic]`.
    pub fn set_velocity_constraints(
        &mut self,
        eqs: impl IntoIterator<Item = impl Into<Expr>>,
    ) -> Result<&mut Self> {
        let mut v = Vec::new();
        Self::push_exprs(self.w, &mut v, "velocity constraint", eqs, true)?;
        self.velocity_constraints = Some(v);
        Ok(self)
    }

    /// Adds bodies (`add_bodies`); a body is known by its mass centre and name.
    pub fn add_bodies(
        &mut self,
        bodies: impl IntoIterator<Item = impl Into<Body<'w>>>,
    ) -> Result<&mut Self> {
        for b in bodies {
            let b = b.into();
            if self.has_body(&b) {
                return Err(MechError::AlreadyInSystem {
                    what: "body".into(),
                    name: b.name().to_owned(),
                });
            }
            self.bodies.push(b);
        }
        Ok(self)
    }

    fn has_body(&self, b: &Body<'w>) -> bool {
        self.bodies
            .iter()
            .any(|x| x.name() == b.name() && x.masscenter() == b.masscenter())
    }

    /// Adds joints (`add_joints`), and with each the coordinates, speeds, kinematic differential
    /// equations and parent and child bodies not yet in the system.
    pub fn add_joints(&mut self, joints: impl IntoIterator<Item = Joint<'w>>) -> Result<&mut Self> {
        for j in joints {
            if self.joints.iter().any(|x| x.name == j.name) {
                return Err(MechError::AlreadyInSystem {
                    what: "joint".into(),
                    name: j.name.clone(),
                });
            }
            let known: FxHashSet<Expr> = self.q().into_iter().chain(self.u()).collect();
            let q: Vec<Expr> = j
                .coordinates()
                .into_iter()
                .filter(|x| !known.contains(x))
                .collect();
            let u: Vec<Expr> = j
                .speeds()
                .into_iter()
                .filter(|x| !known.contains(x))
                .collect();
            self.add_coordinates(q)?;
            self.add_speeds(u)?;
            let a = self.w.arena();
            let kdes: Vec<Expr> = j
                .kdes()
                .into_iter()
                .filter(|&k| !self.kdes.contains(&k) && !self.kdes.contains(&a.neg(k)))
                .collect();
            self.add_kdes(kdes)?;
            for b in [j.parent.clone(), j.child.clone()] {
                let b: Body<'w> = b.into();
                if !self.has_body(&b) {
                    self.bodies.push(b);
                }
            }
            self.joints.push(j);
        }
        Ok(self)
    }

    /// Builds `joint` and adds it as [`System::add_joints`] does; returns the built joint (for
    /// its points and frames, or `TorqueActuator::at_pin_joint`).
    pub fn add_joint(&mut self, joint: crate::joint::JointBuilder<'w>) -> Result<Joint<'w>> {
        let j = joint.build()?;
        self.add_joints([j.clone()])?;
        Ok(j)
    }

    /// Adds loads (`add_loads`).
    pub fn add_loads(&mut self, loads: impl IntoIterator<Item = Load<'w>>) -> Result<&mut Self> {
        self.loads.extend(loads);
        Ok(self)
    }

    /// Adds the weight `m·acceleration` at the mass centre of every body in the system
    /// (`apply_uniform_gravity`; bodies added later get none).
    pub fn apply_uniform_gravity(&mut self, acceleration: Vector<'w>) -> Result<&mut Self> {
        let loads = crate::loads::gravity(&acceleration, &self.bodies);
        self.loads.extend(loads);
        Ok(self)
    }

    /// Adds one actuator (`add_actuators(act)`); its loads, states, inputs and outputs join the
    /// equations. An actuator whose state variables are already in the system is refused.
    pub fn add_actuator(&mut self, actuator: impl Actuator<'w> + 'w) -> Result<&mut Self> {
        let name = actuator.name();
        let mut known: FxHashSet<Expr> = self.q().into_iter().chain(self.u()).collect();
        for x in &self.actuators {
            known.extend(x.state_vars());
        }
        for x in actuator.state_vars() {
            if known.contains(&x) {
                return Err(MechError::AlreadyInSystem {
                    what: format!("state of actuator `{name}`"),
                    name: self.w.show(x),
                });
            }
        }
        self.actuators.push(Box::new(actuator));
        Ok(self)
    }

    /// Adds several actuators of one type (`add_actuators(*actuators)`); for mixed types call
    /// [`System::add_actuator`] for each or pass boxes.
    pub fn add_actuators<A: Actuator<'w> + 'w>(
        &mut self,
        actuators: impl IntoIterator<Item = A>,
    ) -> Result<&mut Self> {
        for a in actuators {
            self.add_actuator(a)?;
        }
        Ok(self)
    }

    /// Every structural problem of the system for `method` (SymPy's `validate_system`, which
    /// raises them joined): empty when the equations can be formed.
    pub fn validate_for(&self, method: EomMethod) -> Vec<MechError> {
        let mut out = Vec::new();
        let count = |what: &str, other: &str, got: usize, expected: usize| {
            (got != expected).then(|| MechError::Count {
                what: what.into(),
                other: other.into(),
                got,
                expected,
            })
        };
        let vel = self.velocity_constraints();
        out.extend(count(
            "holonomic constraints",
            "dependent coordinates",
            self.holonomic.len(),
            self.q_dep.len(),
        ));
        out.extend(count(
            "velocity constraints",
            "dependent speeds",
            vel.len(),
            self.u_dep.len(),
        ));
        let n_q = self.q_ind.len() + self.q_dep.len();
        out.extend(count(
            "kinematic differential equations",
            "coordinates",
            self.kdes.len(),
            n_q,
        ));
        if n_q == 0 {
            out.push(MechError::NoCoordinates);
        }
        for act in &self.actuators {
            let n = act.state_vars().len();
            let f = act.forcing().len();
            let m = act.mass_matrix();
            if f != n {
                out.push(MechError::ActuatorShape {
                    actuator: act.name(),
                    what: "forcing".into(),
                    got: f,
                    expected: n,
                });
            }
            if !m.is_empty() && (m.len() != n || m.iter().any(|r| r.len() != n)) {
                out.push(MechError::ActuatorShape {
                    actuator: act.name(),
                    what: "mass_matrix rows".into(),
                    got: m.len(),
                    expected: n,
                });
            }
        }
        if method == EomMethod::Lagrange {
            if !self.holonomic.is_empty() || !vel.is_empty() {
                out.push(MechError::LagrangeWithConstraints {
                    holonomic: self.holonomic.len(),
                    velocity: vel.len(),
                });
            }
            if let Ok(map) = self.kindiff_map() {
                let a = self.w.arena();
                for (q, u) in self.q().into_iter().zip(self.u()) {
                    if map.get(&a.dt(q)) != Some(&u) {
                        out.push(MechError::SpeedNotCoordinateRate {
                            speed: self.w.show(u),
                            coordinate: self.w.show(q),
                        });
                    }
                }
            }
        }
        out
    }

    /// [`System::validate_for`] Kane's method.
    pub fn validate(&self) -> Vec<MechError> {
        self.validate_for(EomMethod::Kane)
    }

    /// `q̇ → solution` from the kinematic differential equations, through Kane's construction.
    fn kindiff_map(&self) -> Result<FxHashMap<Expr, Expr>> {
        let kane = KanesMethod::builder(self.frame, self.q(), self.u())
            .kd_eqs(&self.kdes)
            .build()?;
        Ok(kane.kindiffdict().clone())
    }

    /// Forms the equations with Kane's method (SymPy's `form_eoms()`).
    pub fn form_eoms(&self) -> Result<EquationsOfMotion> {
        self.form_eoms_with(EomMethod::Kane)
    }

    /// Forms the equations with `method` (`form_eoms(eom_method=...)`): validates (every problem is
    /// reported, in [`MechError::InvalidSystem`]), folds the actuators' loads into the loads, forms
    /// `M ẋ = F` for `[q; u]`, appends each actuator's own rows, and replaces `q̇` everywhere.
    pub fn form_eoms_with(&self, method: EomMethod) -> Result<EquationsOfMotion> {
        let problems = self.validate_for(method);
        if !problems.is_empty() {
            return Err(MechError::InvalidSystem { problems });
        }
        let w = self.w;
        let a = w.arena();
        let mut loads = self.loads.clone();
        for act in &self.actuators {
            loads.extend(act.to_loads()?);
        }
        let (q, u) = (self.q(), self.u());
        let (mm, f, kindiff) = match method {
            EomMethod::Kane => {
                let mut kane = KanesMethod::builder(self.frame, &self.q_ind, &self.u_ind)
                    .kd_eqs(&self.kdes)
                    .q_dependent(&self.q_dep)
                    .configuration_constraints(&self.holonomic)
                    .u_dependent(&self.u_dep)
                    .velocity_constraints(self.velocity_constraints())
                    .constraint_solver(ConstraintSolver::Symbolic)
                    .build()?;
                kane.kanes_equations(&self.bodies, &loads)?;
                (
                    kane.mass_matrix_full()?.to_rows(),
                    kane.forcing_full()?.into_vec(),
                    kane.kindiffdict().clone(),
                )
            }
            EomMethod::Lagrange => self.lagrange(&loads)?,
        };
        let order: Vec<(Expr, Expr)> = q.iter().map(|&x| (a.dt(x), kindiff[&a.dt(x)])).collect();

        // The actuators' blocks.
        let mut states: Vec<Expr> = q.iter().chain(&u).copied().collect();
        let n_mech = states.len();
        let mut inputs = Vec::new();
        let mut act_states = Vec::new();
        let mut act_rows: Vec<(Vec<Vec<Expr>>, Vec<Expr>)> = Vec::new();
        let mut outputs = Vec::new();
        for act in &self.actuators {
            let x = act.state_vars();
            let m = act.mass_matrix();
            let m = if m.is_empty() {
                (0..x.len())
                    .map(|i| (0..x.len()).map(|j| a.int(i64::from(i == j))).collect())
                    .collect()
            } else {
                m
            };
            act_rows.push((m, act.forcing()));
            act_states.extend(&x);
            for r in act.input_vars() {
                if !inputs.contains(&r) {
                    inputs.push(r);
                }
            }
            outputs.extend(act.outputs());
        }
        states.extend(&act_states);
        let n = states.len();
        let zero = a.int(0);
        let mut mass = vec![vec![zero; n]; n];
        for (i, row) in mm.iter().enumerate() {
            mass[i][..n_mech].copy_from_slice(row);
        }
        let mut forcing = f;
        let mut off = n_mech;
        for (m, fa) in act_rows {
            for (i, row) in m.iter().enumerate() {
                mass[off + i][off..off + row.len()].copy_from_slice(row);
            }
            forcing.extend(fa);
            off += m.len();
        }

        // q̇ → solution everywhere.
        let flat: Vec<Expr> = mass.iter().flatten().copied().collect();
        let flat = a.subs_many(&flat, &kindiff);
        let mass: Vec<Vec<Expr>> = flat.chunks(n).map(<[Expr]>::to_vec).collect();
        let forcing = a.subs_many(&forcing, &kindiff);
        let holonomic = a.subs_many(&self.holonomic, &kindiff);
        let velocity_constraints = a.subs_many(&self.velocity_constraints(), &kindiff);
        let out_exprs: Vec<Expr> = outputs.iter().map(|(_, e)| *e).collect();
        let out_exprs = a.subs_many(&out_exprs, &kindiff);
        let outputs: Vec<(String, Expr)> = outputs
            .into_iter()
            .zip(out_exprs)
            .map(|((name, _), e)| (name, e))
            .collect();

        let check = |field: String, e: Expr| -> Result<()> {
            let d = a
                .atoms(&[e])
                .into_iter()
                .find(|&x| a.with_node(x, |nd| matches!(nd, Node::Dynamic(_, k) if *k > 0)));
            match d {
                Some(d) => Err(MechError::UnsubstitutedDerivative {
                    field,
                    derivative: w.show(d),
                }),
                None => Ok(()),
            }
        };
        for (i, row) in mass.iter().enumerate() {
            for (j, &e) in row.iter().enumerate() {
                check(format!("mass_matrix[{i}][{j}]"), e)?;
            }
        }
        for (i, &e) in forcing.iter().enumerate() {
            check(format!("forcing[{i}]"), e)?;
        }
        for (i, &e) in holonomic.iter().enumerate() {
            check(format!("holonomic[{i}]"), e)?;
        }
        for (i, &e) in velocity_constraints.iter().enumerate() {
            check(format!("velocity_constraints[{i}]"), e)?;
        }
        for (name, e) in &outputs {
            check(format!("outputs[{name}]"), *e)?;
        }

        // Inputs and constants: what the equations hold besides the states and time.
        let mut roots: Vec<Expr> = mass.iter().flatten().copied().collect();
        roots.extend(&forcing);
        roots.extend(&holonomic);
        roots.extend(&velocity_constraints);
        roots.extend(outputs.iter().map(|(_, e)| *e));
        let state_set: FxHashSet<Expr> = states.iter().copied().collect();
        let mut constants = Vec::new();
        for x in a.atoms(&roots) {
            match a.node(x) {
                Node::Symbol(_) => constants.push(x),
                Node::Dynamic(_, 0) if !state_set.contains(&x) && !inputs.contains(&x) => {
                    inputs.push(x)
                }
                _ => {}
            }
        }
        Ok(EquationsOfMotion {
            method,
            q,
            n_q_dependent: self.q_dep.len(),
            u,
            n_u_dependent: self.u_dep.len(),
            actuator_states: act_states,
            states,
            inputs,
            constants,
            mass_matrix: mass,
            forcing,
            holonomic,
            velocity_constraints,
            outputs,
            kindiff: order,
        })
    }

    /// Lagrange's equations for `[q; u]` with `u = q̇`: `L = T(q, q̇)` (the loads carry every force,
    /// gravity included), the loads' generalized forces `Σ ∂v/∂u_j·F`, then `q̇ → u`.
    #[allow(clippy::type_complexity)]
    fn lagrange(
        &self,
        loads: &[Load<'w>],
    ) -> Result<(Vec<Vec<Expr>>, Vec<Expr>, FxHashMap<Expr, Expr>)> {
        let a = self.w.arena();
        let (q, u) = (self.q(), self.u());
        let qd: Vec<Expr> = q.iter().map(|&x| a.dt(x)).collect();
        // u → q̇ for the Lagrangian (velocities are stored in the speeds), q̇ → u afterwards.
        let to_qd: FxHashMap<Expr, Expr> = u.iter().copied().zip(qd.iter().copied()).collect();
        let to_u: FxHashMap<Expr, Expr> = qd.iter().copied().zip(u.iter().copied()).collect();
        let t = a.subs(kinetic_energy(self.frame, &self.bodies)?, &to_qd);
        let mut lm = LagrangesMethod::builder(self.w, t, &q).build()?;
        lm.form_lagranges_equations()?;
        let m_d = lm.mass_matrix()?.to_rows();
        let f_d = lm.forcing()?.into_vec();
        let fr = generalized_forces(self.frame, &u, &to_u, &to_u, &[], loads)?.fr;
        let n = q.len();
        let mut mass = vec![vec![a.int(0); 2 * n]; 2 * n];
        let mut forcing = Vec::with_capacity(2 * n);
        for i in 0..n {
            mass[i][i] = a.int(1);
            forcing.push(u[i]);
        }
        for i in 0..n {
            mass[n + i][n..].copy_from_slice(&a.subs_many(&m_d[i][..n], &to_u));
            forcing.push(a.add(a.subs(f_d[i], &to_u), fr[i]));
        }
        Ok((mass, forcing, to_u))
    }
}
