//! # Sinew
//!
//! Symbolic musculoskeletal and multibody models compiled to native code and simulated fast. This
//! facade joins the layers: a model (imported from SymPy with [`import`], or built natively) is
//! lowered to kernels by [`jit`] ([`CompiledModel`]) and integrated by [`ode`] ([`simulate`]).
//!
//! ```no_run
//! let model = sinew::import::load_model("tests/data/arm_lever.json")?;
//! let compiled = sinew::CompiledModel::new(&model)?;
//! let scenario = sinew::import::Scenario { t_span: Some([0.0, 3.0]), ..Default::default() };
//! let traj = sinew::simulate(&compiled, &scenario, &sinew::SimOptions::default())?;
//! println!("{} samples, final state {:?}", traj.t.len(), traj.x.last());
//! # Ok::<(), sinew::Error>(())
//! ```
#![forbid(unsafe_code)]

pub mod compile;
pub mod diagnose;
pub mod error;
pub mod import;
pub mod init;
pub mod linsolve;
pub mod model;
pub mod native;
pub mod plot;
pub mod simulate;
pub mod trajectory;
pub mod tutorial;

pub use compile::{BuildOptions, CompiledModel};
pub use diagnose::{Diagnosis, FailingPoint, diagnose, explain_failure, locate_nonfinite};
pub use error::Error;
pub use init::{InitError, InitOptions, consistent_state};
pub use model::{OdeModel, Partition};
pub use native::ModelParts;
pub use simulate::{ModelSystem, SimOptions, simulate};
pub use sinew_jit as jit;
pub use sinew_ode as ode;
pub use sinew_sym as sym;
pub use trajectory::{Timing, Trajectory};
