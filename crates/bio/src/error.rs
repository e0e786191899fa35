//! The crate's one error type.

use sinew_mech::MechError;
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
    /// A pathway needs more attachment points than it was given.
    #[error("a {what} needs at least {min} attachment points, got {got}")]
    TooFewAttachments {
        /// The kind of pathway.
        what: String,
        /// The minimum.
        min: usize,
        /// The number given.
        got: usize,
    },
    /// A wrapping pathway's attachment point is not on the wrapping surface (checked with a
    /// relative tolerance on the radius, not exact equality).
    #[error(
        "point `{point}` is {distance} from the axis or centre of a {geometry} of radius {radius}"
    )]
    PointNotOnSurface {
        /// The point's name.
        point: String,
        /// `sphere` or `cylinder`.
        geometry: String,
        /// Its distance from the centre (sphere) or the axis (cylinder).
        distance: f64,
        /// The radius.
        radius: f64,
    },
    /// The geodesic between two points is not unique or not defined (coincident or antipodal points
    /// on a sphere, points on the same generator of a cylinder with a zero angle).
    #[error("the geodesic between `{a}` and `{b}` on the {geometry} is degenerate: {reason}")]
    DegenerateGeodesic {
        /// First point's name.
        a: String,
        /// Second point's name.
        b: String,
        /// `sphere` or `cylinder`.
        geometry: String,
        /// Why.
        reason: String,
    },
    /// An error from the mechanics layer (frames, points, vectors).
    #[error(transparent)]
    Mech(#[from] MechError),
    /// An error from the symbolic core (for example an unbound atom during a numeric check).
    #[error(transparent)]
    Sym(#[from] SymError),
}

/// Result alias for the crate.
pub type Result<T> = std::result::Result<T, BioError>;
