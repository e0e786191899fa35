//! The facade's error type.

use crate::trajectory::Trajectory;

/// Everything that can go wrong between a model file and a trajectory.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading a `sympy-ode/1` model, checks or scenario file failed.
    #[error(transparent)]
    Import(#[from] crate::import::ImportError),
    /// Lowering or compiling a kernel failed.
    #[error(transparent)]
    Jit(#[from] sinew_jit::JitError),
    /// A symbolic operation failed.
    #[error(transparent)]
    Sym(#[from] sinew_sym::SymError),
    /// Assembling a multibody system or forming its equations failed.
    #[error(transparent)]
    Mech(#[from] sinew_mech::MechError),
    /// Building a musculotendon or pathway failed.
    #[error(transparent)]
    Bio(#[from] sinew_bio::BioError),
    /// Making the initial state consistent failed.
    #[error(transparent)]
    Init(#[from] crate::init::InitError),
    /// `M` cannot be solved for `ẋ`.
    #[error("singular mass matrix: row {row}: {detail}")]
    SingularMass {
        /// Equation (row of `M`) without a usable pivot.
        row: usize,
        /// What was found, and where (time and state when during integration).
        detail: String,
    },
    /// A vector of the wrong length or with non-finite entries.
    #[error("{what}: expected {expected} finite values, got {got}")]
    Shape {
        /// Which vector (`initial_state`, `parameter_values`, `input_schedule.values[2]`, …).
        what: String,
        /// Required length.
        expected: usize,
        /// Length given (or the index of the first non-finite entry's vector length).
        got: usize,
    },
    /// A scenario or option that makes no sense (`t_span` reversed, no end time, …).
    #[error("invalid scenario: {0}")]
    Scenario(String),
    /// A natively built model that is inconsistent (undeclared atom, duplicate, wrong kind).
    #[error("invalid model: {0}")]
    Model(String),
    /// The integration stopped early; the partial trajectory is kept.
    #[error("integration failed: {message}")]
    Integration {
        /// What failed, when, and in which component.
        message: String,
        /// Everything computed up to the failure.
        partial: Box<Trajectory>,
    },
}
