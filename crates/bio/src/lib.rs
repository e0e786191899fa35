//! # sinew-bio: musculotendon models for Sinew
//!
//! The native replacement of `sympy.physics.biomechanics` (and of the pathways and actuators of
//! `sympy.physics.mechanics` it uses), on [`sinew_mech`]'s frames, points and loads and
//! [`sinew_sym`]'s expressions:
//!
//! * [`curves`]: the DeGroote et al. (2016) characteristic curves, inverses and derivatives, with
//!   SymPy's constants, symbolic constants, or OpenSim's re-fit;
//! * [`activation`]: first-order DeGroote 2016 and zeroth-order activation dynamics;
//! * [`musculotendon`]: the DeGroote 2016 musculotendon in five formulations (rigid tendon, the two
//!   explicit elastic ones, and the two implicit index-1 DAEs SymPy lacks), with named outputs and
//!   numeric validation;
//! * [`pathway`], [`wrapping`]: straight, via-point and wrapping (sphere, cylinder) pathways, and
//!   the [`Pathway`] trait for your own;
//! * [`actuator`]: springs, dampers, friction, torques, musculotendons on pathways, and the
//!   [`Actuator`] trait.
//!
//! Constants, symbol names and the `M·ẋ = F` bookkeeping follow SymPy 1.14 so that models port line
//! by line; SymPy's known bugs are not reproduced (each difference is documented where it applies:
//! the rigid tendon's pennation, the tendon-force formulation with symbolic constants, the wrapping
//! pathway's load sign, the exact on-surface test).
//!
//! The tutorial's biceps: a rigid-tendon muscle with first-order activation on a straight path
//! from the upper arm to the forearm, here with a forearm pinned at the elbow.
//!
//! ```
//! use sinew_bio::{
//!     Actuator, FirstOrderActivationDeGroote2016, LinearPathway, MusculotendonDeGroote2016,
//! };
//! use sinew_mech::{KanesMethod, Particle, World};
//!
//! let w = World::new();
//! let a = w.arena();
//! let [q, u] = w.dynamicsymbols("q, u");
//! let [n, b] = w.frames("N, B");
//! let [elbow, cm, dm] = w.points("O, Cm, Dm");
//! b.orient_axis(n, q, n.z())?;
//! b.set_ang_vel(n, u * n.z());
//! elbow.set_vel(n, w.zero());
//! cm.set_pos(elbow, 0.3 * n.y()); // origin, on the (fixed) upper arm
//! cm.set_vel(n, w.zero());
//! dm.set_pos(elbow, 0.05 * b.x()); // insertion, on the forearm
//! dm.v2pt_theory(elbow, n, b)?;
//!
//! let activation = FirstOrderActivationDeGroote2016::with_defaults(a, "biceps")?;
//! let biceps = MusculotendonDeGroote2016::with_defaults(a, "biceps", activation)?
//!     .on_pathway(LinearPathway::new(cm, dm))?;
//! let eqs = biceps.equations();
//! let show = |v: &[sinew_sym::Expr]| -> Vec<String> {
//!     v.iter().map(|&e| a.display(e).to_string()).collect()
//! };
//! assert_eq!(show(eqs.x()), ["a_biceps(t)"]);
//! assert_eq!(show(eqs.r()), ["e_biceps(t)"]);
//! assert_eq!(show(eqs.p()), ["l_T_slack_biceps", "F_M_max_biceps", "l_M_opt_biceps"]);
//!
//! let [m] = w.symbols("m");
//! let mut kane = KanesMethod::builder(n, [q], [u]).kd_eqs([a.sub(u, a.dt(q))]).build()?;
//! let hand = Particle::new("hand", dm, m).into();
//! kane.kanes_equations(&[hand], &biceps.to_loads()?)?;
//!
//! // Half-activated at q = 0, at rest: the tendon pulls and the elbow flexes (q increases).
//! let value = |e: sinew_sym::Expr| -> Option<f64> {
//!     let names = [
//!         ("F_M_max_biceps", 500.0),
//!         ("l_M_opt_biceps", 0.18),
//!         ("l_T_slack_biceps", 0.12),
//!         ("a_biceps(t)", 0.5),
//!         ("q(t)", 0.0),
//!         ("u(t)", 0.0),
//!         ("Derivative(q(t), t)", 0.0), // the extension velocity is in terms of q̇
//!         ("m", 1.0),
//!     ];
//!     let s = a.display(e).to_string();
//!     names.iter().find(|(k, _)| *k == s).map(|&(_, v)| v)
//! };
//! eqs.validate(a, value)?;
//! let tendon_force = a.eval_many(&[eqs.outputs().tendon_force], value)?[0];
//! assert!(tendon_force > 100.0);
//! let generalized_force = kane.forcing()?.eval(value)?[0];
//! assert!(generalized_force > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]

pub mod activation;
pub mod actuator;
pub mod curves;
mod equilibrium;
pub mod error;
pub mod musculotendon;
pub mod pathway;
mod symbols;
pub mod tutorial;
pub mod wrapping;

pub use activation::{Activation, FirstOrderActivationDeGroote2016, ZerothOrderActivation};
pub use actuator::{
    Actuator, CoulombKineticFriction, DuffingSpring, ForceActuator, LinearDamper, LinearSpring,
    MusculotendonActuator, TorqueActuator, loads_of,
};
pub use curves::{
    DeGroote2016Curves, FiberForceLengthActive, FiberForceLengthPassive, FiberForceVelocity,
    TendonForceLength,
};
pub use error::{BioError, Result};
pub use musculotendon::{
    Formulation, MusculotendonConstants, MusculotendonDeGroote2016, MusculotendonEquations,
    MusculotendonOutputs,
};
pub use pathway::{LinearPathway, ObstacleSetPathway, Pathway};
pub use wrapping::{
    DEFAULT_SURFACE_TOLERANCE, WrappingCylinder, WrappingGeometry, WrappingPathway, WrappingSphere,
};
