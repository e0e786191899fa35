//! The facade's error type: one enum, each lower layer's error kept typed as its cause.

use crate::trajectory::Trajectory;

/// Everything that can go wrong between a model and a trajectory.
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
    /// The scenario does not fit the model (a length, a name, a time, the schedule, a violated
    /// constraint).
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// The solver options make no sense (a tolerance that is not positive, no step allowed).
    #[error("{what} = {value:e}: {problem}")]
    Options {
        /// The option (`rtol`, `atol`, `max_steps`, `constraint_tol`).
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        problem: &'static str,
    },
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
        /// Which vector.
        what: String,
        /// Required length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A natively built model that is inconsistent (undeclared atom, duplicate, wrong kind).
    #[error("invalid model: {0}")]
    Model(String),
    /// A name the model does not have.
    #[error("the model has no {kind} named `{name}`{}", crate::names::did_you_mean(suggestion.as_deref()))]
    UnknownName {
        /// "state", "input", "parameter" or "output".
        kind: &'static str,
        /// The name given.
        name: String,
        /// The nearest valid name, if one is close.
        suggestion: Option<String>,
    },
    /// The integration stopped early. What stopped it comes first; the partial trajectory (every
    /// sample up to the last accepted step) is kept.
    #[error("integration failed: {}", crate::simulate::failure_message(source, *t, x, *singular_mass))]
    Integration {
        /// What stopped the integrator.
        source: sinew_ode::Error,
        /// The last accepted time.
        t: f64,
        /// The state there.
        x: Vec<f64>,
        /// An earlier diagnostic: `M` was singular at some stage evaluation (row, time), which
        /// made the right-hand side NaN there and the integrator shrink its steps.
        singular_mass: Option<(usize, f64)>,
        /// Everything computed up to the failure.
        partial: Box<Trajectory>,
    },
}
