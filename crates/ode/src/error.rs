//! The crate's error type and the failure report returned by [`crate::solve`].

use crate::solution::Solution;

/// Everything that can go wrong in an integration.
///
/// Times are the time at which the problem was detected (for step-size
/// failures, the last accepted time).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The step size fell below what floating point can resolve at `t`.
    #[error("step size {h:e} too small at t = {t}")]
    StepSizeTooSmall {
        /// Time of the last accepted step.
        t: f64,
        /// The step size that was about to be tried (negative when
        /// integrating backward).
        h: f64,
    },
    /// More than `Options::max_steps` step attempts (accepted plus rejected).
    #[error("more than {max_steps} steps needed, stopped at t = {t}")]
    TooManySteps {
        /// Time of the last accepted step.
        t: f64,
        /// The limit that was hit.
        max_steps: usize,
    },
    /// The (simplified) Newton iteration of an implicit method failed on
    /// `failures` consecutive attempts of one step (each retried with a
    /// smaller step, a fresh Jacobian when the old one was stale), or
    /// kept failing until the step size reached its floor.
    #[error(
        "Newton iteration did not converge at t = {t} ({failures} failures in a row, \
         last step size {h:e})"
    )]
    ConvergenceFailure {
        /// Time of the last accepted step.
        t: f64,
        /// The last step size tried (negative when integrating backward).
        h: f64,
        /// Consecutive Newton failures at `t`.
        failures: usize,
    },
    /// The local error test rejected `failures` consecutive attempts of one
    /// step: the error estimate does not fall with the step size as it must
    /// for a smooth solution (a discontinuity, a singularity, or noise in
    /// the right-hand side).
    #[error("local error test failed {failures} times in a row at t = {t} (last step size {h:e})")]
    ErrorTestFailures {
        /// Time of the last accepted step.
        t: f64,
        /// The last step size tried (negative when integrating backward).
        h: f64,
        /// Consecutive error-test failures at `t`.
        failures: usize,
    },
    /// `steps` accepted steps in a row were each shorter than `ratio |t|`:
    /// the integration is creeping (a singularity, or a solution that
    /// leaves every bound) and would otherwise run until `max_steps`.
    #[error(
        "integration stalled: {steps} accepted steps in a row shorter than {ratio:e} |t| up to \
         t = {t} (last step size {h:e})"
    )]
    Stalled {
        /// Time of the last accepted step.
        t: f64,
        /// The last accepted step size (negative when integrating backward).
        h: f64,
        /// Consecutive short steps.
        steps: usize,
        /// The relative step length below which a step counts as short.
        ratio: f64,
    },
    /// `System::rhs` (or `System::jacobian`, reported by row) produced a
    /// NaN or infinity, and shrinking the step did not avoid it.
    #[error("non-finite derivative in component {component} at t = {t}")]
    NonFiniteDerivative {
        /// Index of the offending component of `dx` (row of the Jacobian).
        component: usize,
        /// Time argument of the offending evaluation.
        t: f64,
    },
    /// The iteration matrix (`M/(h*gamma) - J` or similar) has a zero pivot
    /// for every step size tried.
    #[error("singular iteration matrix at t = {t} (zero pivot in column {column})")]
    SingularMatrix {
        /// Time of the last accepted step.
        t: f64,
        /// Column in which elimination found a zero pivot.
        column: usize,
    },
    /// The arguments of the call are inconsistent.
    #[error("bad input: {what}")]
    BadInput {
        /// What is wrong.
        what: String,
    },
}

/// A failed integration: the error, where it happened and everything that
/// had been computed up to there.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{error}")]
pub struct Failure {
    /// What went wrong.
    #[source]
    pub error: Error,
    /// Last accepted time (the start time if no step was accepted).
    pub t: f64,
    /// State at `t`.
    pub x: Vec<f64>,
    /// Output recorded up to `t` (its `status` is [`crate::Status::Failed`]).
    pub solution: Box<Solution>,
}
