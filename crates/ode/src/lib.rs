//! Adaptive integrators for `M(t, x) x' = f(t, x)`.
#![forbid(unsafe_code)]
// Numeric kernels index several arrays in lockstep; explicit ranges read clearer.
#![allow(clippy::needless_range_loop)]

mod control;
mod dop853;
mod dopri5;
mod driver;
mod error;
mod events;
mod jacobian;
mod linalg;
mod mass;
mod options;
mod radau5;
mod rodas;
mod solution;
mod stepper;
mod system;

pub use driver::{Solver, solve};
pub use error::{Error, Failure};
pub use options::{Direction, Event, EventFunction, Method, Options, Tolerance};
pub use solution::{EventRecord, Solution, Stats, Status};
pub use system::{FnSystem, MassKind, System};
