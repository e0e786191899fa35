//! # Sinew
//!
//! Symbolic musculoskeletal and multibody models compiled to native code and simulated fast. This
//! facade joins the layers: a model (imported from SymPy with [`import`], or built natively) is
//! lowered to kernels by [`jit`] ([`CompiledModel`]) and integrated by [`ode`] ([`simulate()`]).
//!
//! ```no_run
//! let model = sinew::import::load_model("tests/data/arm_lever.json")?;
//! let compiled = sinew::CompiledModel::new(&model)?;
//! let scenario = sinew::Scenario::span(0.0, 3.0);
//! let traj = sinew::simulate(&compiled, &scenario, &sinew::SimOptions::default())?;
//! println!("{} samples, final state {:?}", traj.t.len(), traj.x.last());
//! # Ok::<(), sinew::Error>(())
//! ```
//!
//! The hot path is one kernel call per right-hand side: the rhs kernel computes `ẋ = M⁻¹F` with the
//! solve unrolled inside it, branch-free in the pivot order partial pivoting chose at the initial
//! state (static pivoting; see [`RhsChecks`] for the threshold test and how an order gone bad or a
//! near-singular `M` falls back to the numeric solver, which names the row). For many runs of one model, keep a [`Simulator`] per thread
//! (workspaces allocated once; [`Simulator::simulate_into`] a reused [`Trajectory`] allocates
//! nothing per run), or a [`PairSimulator`] to integrate runs two at a time on the
//! two-lane `f64x2` kernel, and an [`OutputSelection`] to evaluate only the outputs you read; [`CompiledModel::consistent_state`] makes initial states consistent with
//! the constraints on compiled kernels, from any thread. `examples/sweep.rs` builds parameter sweeps
//! on these.
//!
//! Results go to files with [`output`] (CSV, JSON, NumPy `.npy`/`.npz`, Parquet, by extension) and
//! to pictures with [`plot`] (PNG, SVG). Cargo features, both default: `plot` (plotters) and
//! `parquet` (the Arrow/Parquet crates); a library user can drop either.
#![forbid(unsafe_code)]

pub mod compile;
pub mod diagnose;
pub mod error;
mod explicit;
pub mod import;
pub mod init;
pub mod linsolve;
pub mod model;
pub mod names;
pub mod native;
pub mod output;
pub mod pair;
#[cfg(feature = "plot")]
pub mod plot;
pub mod scenario;
pub mod selection;
pub mod simulate;
pub mod trajectory;
pub mod tutorial;

pub use compile::{BuildOptions, CompiledModel, RhsChecks};
pub use diagnose::{Diagnosis, FailingPoint, diagnose, explain_failure, locate_nonfinite};
pub use error::Error;
pub use init::{InitError, InitOptions, consistent_state};
pub use model::{OdeModel, Partition};
pub use native::ModelParts;
pub use pair::PairSimulator;
pub use scenario::{InputSchedule, Scenario, ScenarioError, Values};
pub use selection::OutputSelection;
pub use simulate::{ModelSystem, SimOptions, Simulator, simulate};
pub use sinew_jit as jit;
pub use sinew_ode as ode;
pub use sinew_sym as sym;
pub use trajectory::{Timing, Trajectory};

/// The README's example, run as a doc-test so that the front page cannot drift from the API.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
