//! The crate's one error type.

use sinew_sym::SymError;
use thiserror::Error;

use crate::musculotendon::Formulation;

/// Everything that can go wrong while building or checking a biomechanical model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BioError {
    /// A model name was empty (names become parts of symbol names such as `a_{name}`).
    #[error("a model name must not be empty")]
    EmptyName,
    /// A constant that must be strictly positive is zero, negative or not finite.
    #[error("`{name}` must be positive and finite, got {value}")]
    NonPositive {
        /// What the constant is (for example `optimal fibre length l_M_opt_biceps`).
        name: String,
        /// Its value.
        value: f64,
    },
    /// A constant that must not be negative is negative or not finite.
    #[error("`{name}` must be non-negative and finite, got {value}")]
    Negative {
        /// What the constant is.
        name: String,
        /// Its value.
        value: f64,
    },
    /// The optimal pennation angle is outside `[0, π/2)`.
    #[error("optimal pennation angle of `{name}` is {value} rad, outside [0, π/2)")]
    PennationOutOfRange {
        /// The musculotendon's name.
        name: String,
        /// The angle in radians.
        value: f64,
    },
    /// The tendon is at least as long as the whole musculotendon path, so the fibre has no room.
    #[error(
        "tendon of `{name}` ({tendon_length}) is not shorter than the musculotendon path ({path_length})"
    )]
    TendonTooLong {
        /// The musculotendon's name.
        name: String,
        /// The tendon length (the slack length, or the length implied by the state).
        tendon_length: f64,
        /// The path length `l_MT`.
        path_length: f64,
    },
    /// The fibre length implied by the state is not longer than the (constant) fibre width, so the
    /// pennation angle is undefined.
    #[error("fibre of `{name}` ({fiber_length}) is not longer than its width ({width})")]
    FiberShorterThanWidth {
        /// The musculotendon's name.
        name: String,
        /// The fibre length `l_M`.
        fiber_length: f64,
        /// The fibre width `l_M_opt·sin(α_opt)`.
        width: f64,
    },
    /// The normalised tendon force is outside the domain `F̃_T > −c2` of the inverse tendon curve.
    #[error("normalised tendon force of `{name}` is {value}, outside the curve's domain (> {min})")]
    TendonForceOutOfDomain {
        /// The musculotendon's name.
        name: String,
        /// The normalised tendon force `F̃_T`.
        value: f64,
        /// The lower bound `−c2` of the domain.
        min: f64,
    },
    /// Activation (or, for zeroth-order dynamics, excitation) is outside `[0, 1]`.
    #[error("activation of `{name}` is {value}, outside [0, 1]")]
    ActivationOutOfRange {
        /// The activation model's name.
        name: String,
        /// The value found.
        value: f64,
    },
    /// `rhs()` was asked of a formulation that is a DAE (it has an algebraic row).
    #[error(
        "the {formulation:?} formulation is an index-1 DAE: use `mass_matrix()` and `forcing()`"
    )]
    NotExplicit {
        /// The formulation.
        formulation: Formulation,
    },
    /// A Newton solve for an initial state did not converge.
    #[error("{what} did not converge (last residual {residual})")]
    NotConverged {
        /// What was being solved.
        what: String,
        /// The last residual.
        residual: f64,
    },
    /// An error from the symbolic core (for example an unbound atom during a numeric check).
    #[error(transparent)]
    Sym(#[from] SymError),
}

/// Result alias for the crate.
pub type Result<T> = std::result::Result<T, BioError>;
