//! # sinew-mech: multibody mechanics on the Sinew symbolic core
//!
//! The native counterpart of `sympy.physics.mechanics`: reference frames in an orientation tree,
//! vectors and dyadics, points with velocities found along the position tree, rigid bodies and
//! particles, loads, and [`KanesMethod`] producing SymPy's `mass_matrix_full` and `forcing_full` as
//! expressions of a hash-consed [`sinew_sym::Arena`], in milliseconds.
//!
//! Names and semantics follow SymPy 1.14 so that a SymPy model translates line by line. Frames and
//! points are `Copy` handles into a [`World`], which owns the arena; every method takes `&self`.
//!
//! | SymPy | Sinew |
//! |---|---|
//! | `q1, u1 = dynamicsymbols('q1 u1')`, `symbols('m g')` | `let [q1, u1] = w.dynamicsymbols("q1 u1")`, `w.symbols("m g")` |
//! | `N, A = symbols('N A', cls=ReferenceFrame)`, `Point('O')` | `let [n, a] = w.frames("N A")`, `w.point("O")` |
//! | `A.orient_axis(N, q1, N.z)`, `orient_body_fixed(N, (a, b, c), '123')` | `a.orient_axis(n, q1, n.z())?`, `a.orient_body_fixed(n, [x, y, z], "123")?` |
//! | `A.set_ang_vel(N, u1*N.z)`, `A.ang_vel_in(N)`, `A.dcm(N)` | `a.set_ang_vel(n, u1 * n.z())`, `a.ang_vel_in(n)?`, `a.dcm(n)?` |
//! | `P.set_pos(O, l*A.x)`, `P.pos_from(O)`, `O.set_vel(N, 0)` | `p.set_pos(o, l * a.x())`, `p.pos_from(o)?`, `o.set_vel(n, w.zero())` |
//! | `P.v2pt_theory(O, N, A)`, `P.vel(N)`, `P.acc(N)` | `p.v2pt_theory(o, n, a)?`, `p.vel(n)?`, `p.acc(n)?` |
//! | `v.dot(u)`, `v.cross(u)`, `v.magnitude()`, `v.normalize()`, `v.express(A)`, `v.to_matrix(N)`, `v.dt(N)` | same names, returning `Result` |
//! | `inertia(A, ixx, iyy, izz)`, `Inertia(I, P)`, `RigidBody(...)`, `Particle(...)` | [`inertia`] / [`inertia_principal`], [`Inertia::new`], [`RigidBody::new`], [`Particle::new`] |
//! | `Force(body, F)`, `Torque(A, T)` | [`Load::force`]`(&body, f)`, [`Load::torque`]`(a, t)` |
//! | `KanesMethod(N, q_ind, u_ind, kd_eqs=..., q_dependent=..., ...)` | [`KanesMethod::builder`]`(n, q_ind, u_ind).kd_eqs(..).q_dependent(..)…build()?` |
//! | `kane.kanes_equations(bodies, loads)`, `kane.mass_matrix_full`, `kane.forcing_full` | `kane.kanes_equations(&bodies, &loads)?`, `kane.mass_matrix_full()?`, `kane.forcing_full()?` |
//! | `PinJoint('p', parent, child, ...)`, `LagrangesMethod(L, q, ...)` | [`PinJoint::builder`], [`LagrangesMethod::builder`] |
//! | `k, c = symbols('k c')` for arithmetic: `-k*q1 - c*u1` | `let [k, c] = w.symbols_ex("k c")` (operator handles, [`sinew_sym::Ex`]); `w.dynamicsymbols_ex(..)`; `-k * q1 - c * u1` |
//! | `ground = RigidBody('ground')`, `System.from_newtonian(ground)`, `System(N, O)` | [`RigidBody::ground`]`("ground", o, n)`, [`System::from_newtonian`]`(&ground)`, [`System::new`]`(n, o)` |
//! | `system.add_coordinates(q1)`, `add_coordinates(q2, independent=False)` | `sys.add_coordinates([q1])?`, `sys.add_dependent_coordinates([q2])?` |
//! | `system.add_speeds(u1)`, `add_speeds(u2, independent=False)`, `add_kdes(...)` | `sys.add_speeds([u1])?`, `sys.add_dependent_speeds([u2])?`, `sys.add_kdes([..])?` |
//! | `add_holonomic_constraints(...)`, `add_nonholonomic_constraints(...)`, `velocity_constraints = ...` | same names, and [`System::set_velocity_constraints`] |
//! | `add_bodies`, `add_joints`, `add_loads`, `add_actuators(a, b)`, `apply_uniform_gravity(-g*N.y)` | same names (`add_actuator(a)?.add_actuator(b)?` for actuators of different types) |
//! | `system.validate_system()`, `system.form_eoms()`, `form_eoms(eom_method=LagrangesMethod)` | [`System::validate`] (every problem, a `Vec`), [`System::form_eoms`], [`System::form_eoms_with`]`(`[`EomMethod::Lagrange`]`)` |
//! | `system.mass_matrix_full`, `forcing_full`, muscles' `rhs()` | [`EquationsOfMotion`]: `mass_matrix`, `forcing` over `[q; u; actuator states]`, `q̇` substituted |
//! | `ActuatorBase` (`to_loads`), a musculotendon's `x`, `r`, `p`, `M`, `F` | [`Actuator`] (`to_loads`, `state_vars`, `input_vars`, `constants`, `mass_matrix`, `forcing`, `outputs`) |
//!
//! Outputs are [`Matrix`] values of [`sinew_sym::Expr`] ids in `w.arena()`, ready for the JIT.
//!
//! ```
//! use sinew_mech::{KanesMethod, Load, Particle, World};
//! let w = World::new();
//! let a = w.arena();
//! let [q1, u1] = w.dynamicsymbols("q1, u1");
//! let [m, l, g] = w.symbols("m, l, g");
//! let [n, b] = w.frames("N, B");
//! let [o, p] = w.points("O, P");
//! b.orient_axis(n, q1, n.z())?;             // B.orient_axis(N, q1, N.z)
//! b.set_ang_vel(n, u1 * n.z());             // B.set_ang_vel(N, u1*N.z)
//! o.set_vel(n, w.zero());                   // O.set_vel(N, 0)
//! p.set_pos(o, -(l * b.y()));               // P.set_pos(O, -l*B.y)
//! p.v2pt_theory(o, n, b)?;                  // P.v2pt_theory(O, N, B)
//! let bob = Particle::new("bob", p, m);
//! let mut kane = KanesMethod::builder(n, [q1], [u1])
//!     .kd_eqs([a.sub(u1, a.dt(q1))])        // kd_eqs=[u1 - q1.diff()]
//!     .build()?;
//! kane.kanes_equations(&[bob.into()], &[Load::force(p, -(a.mul(m, g) * n.y()))])?;
//! let (mm, f) = (kane.mass_matrix_full()?, kane.forcing_full()?);
//! // m l² u1' = −m g l sin q1
//! let v = f.eval(|x| Some(if x == q1 { 0.5 } else { 1.0 }))?;
//! assert!((v[1] + 0.5f64.sin()).abs() < 1e-15);
//! assert_eq!(mm.shape(), (2, 2));
//! # Ok::<(), sinew_mech::MechError>(())
//! ```
#![forbid(unsafe_code)]

mod actuator;
mod body;
mod dyadic;
mod error;
mod frame;
mod generalized;
mod joint;
mod kane;
mod lagrange;
mod loads;
mod matrix;
pub mod models;
mod names;
mod point;
mod rotation;
mod solve;
mod system;
mod vector;
mod world;

pub use actuator::Actuator;
pub use body::{Body, Inertia, Particle, RigidBody, kinetic_energy};
pub use dyadic::{Dyadic, inertia, inertia_of_point_mass, inertia_principal};
pub use error::{MechError, Result};
pub use frame::{AxisArg, Frame};
pub use joint::{Attachment, Joint, JointBuilder, JointKind, PinJoint, PrismaticJoint};
pub use kane::{ConstraintSolver, KanesMethod, KanesMethodBuilder};
pub use lagrange::{LagrangesMethod, LagrangesMethodBuilder, lagrangian};
pub use loads::{ForceTarget, Load, TorqueTarget, gravity};
pub use matrix::Matrix;
pub use names::parse_names;
pub use point::Point;
pub use system::{EomMethod, EquationsOfMotion, System};
pub use vector::{Scalar, Vector};
pub use world::World;
