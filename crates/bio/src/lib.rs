//! # sinew-bio: musculotendon models for Sinew
//!
//! The native replacement of `sympy.physics.biomechanics`: the DeGroote et al. (2016) characteristic
//! curves ([`curves`]), first- and zeroth-order activation dynamics ([`activation`]) and the
//! DeGroote 2016 musculotendon in five formulations ([`musculotendon`]), all as expressions of a
//! [`sinew_sym::Arena`], ready to be compiled.
//!
//! Constants, state names and the `M·ẋ = F` bookkeeping follow SymPy 1.14 so that models port
//! directly; SymPy's known bugs are not reproduced (see [`musculotendon`] for the list).
//!
//! ```
//! use sinew_bio::{FirstOrderActivationDeGroote2016, MusculotendonDeGroote2016};
//! use sinew_sym::Arena;
//!
//! let a = Arena::new();
//! let q = a.dynamic("q"); // the path length is q(t) here; usually it comes from a pathway
//! let act = FirstOrderActivationDeGroote2016::with_defaults(&a, "biceps")?;
//! let biceps = MusculotendonDeGroote2016::with_defaults(&a, "biceps", act)?;
//! let eqs = biceps.equations(&a, q, a.dt(q))?;
//! assert_eq!(eqs.state().len(), 1); // [a_biceps(t)]
//! let names: Vec<String> = eqs.parameters().iter().map(|&p| a.display(p).to_string()).collect();
//! assert_eq!(names, ["l_T_slack_biceps", "F_M_max_biceps", "l_M_opt_biceps"]);
//! # Ok::<(), sinew_bio::BioError>(())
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
