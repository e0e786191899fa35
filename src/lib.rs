//! # Sinew
//!
//! Symbolic musculoskeletal and multibody models compiled to native code and simulated fast. This
//! facade joins the layers: a model (imported from SymPy or built natively) is lowered to kernels by
//! [`jit`], and integrated by [`ode`].
#![forbid(unsafe_code)]

pub mod import;
pub mod model;

pub use model::{OdeModel, Partition};
pub use sinew_jit as jit;
pub use sinew_ode as ode;
pub use sinew_sym as sym;
