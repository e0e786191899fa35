//! Backward integration (`t1 < t0`) by reversing time.
//!
//! With `s = -t` the problem `M(t, x) dx/dt = f(t, x)` becomes
//! `M(-s, x) dx/ds = -f(-s, x)`, integrated forward from `s0 = -t0` to
//! `s1 = -t1 > s0`. Its Jacobian is `-df/dx`, its mass matrix `M(-s, x)`.
//! Every method then runs unchanged; output times, event times, stop
//! times and the times in errors are mapped back by `t = -s`. Event
//! directions keep their meaning along the integration: `Rising` is a
//! crossing from negative to non-negative in the order the solver visits
//! the states (that is, as `t` decreases).

use std::sync::Arc;

use crate::error::{Error, Failure};
use crate::options::{Event, EventFunction, Options};
use crate::solution::Solution;
use crate::system::{MassKind, System};

/// `sys` seen in reversed time `s = -t`.
pub(crate) struct Reversed<'a, S: ?Sized>(pub(crate) &'a mut S);

impl<S: System + ?Sized> System for Reversed<'_, S> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&mut self, s: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(-s, x, dx);
        dx.iter_mut().for_each(|v| *v = -*v);
    }
    fn jacobian(&mut self, s: f64, x: &[f64], jac: &mut [f64]) -> bool {
        let exact = self.0.jacobian(-s, x, jac);
        if exact {
            jac.iter_mut().for_each(|v| *v = -*v);
        }
        exact
    }
    fn mass_kind(&self) -> MassKind {
        self.0.mass_kind()
    }
    fn mass(&mut self, s: f64, x: &[f64], m: &mut [f64]) {
        self.0.mass(-s, x, m)
    }
    fn mass_jacobian(&mut self, s: f64, x: &[f64], v: &[f64], out: &mut [f64]) -> bool {
        self.0.mass_jacobian(-s, x, v, out)
    }
    fn enter_segment(&mut self, index: usize, s: f64) {
        self.0.enter_segment(index, -s)
    }
}

/// An event function seen in reversed time.
struct ReversedEvent(Arc<dyn EventFunction>);

impl EventFunction for ReversedEvent {
    fn value(&self, s: f64, x: &[f64]) -> f64 {
        self.0.value(-s, x)
    }
}

/// `o` with its times (`t_eval`, `tstops`) and event functions mapped to
/// reversed time. Allocates once per solve.
pub(crate) fn reversed_options(o: &Options) -> Options {
    let mut r = o.clone();
    r.t_eval = o.t_eval.as_ref().map(|te| te.iter().map(|t| -t).collect());
    r.tstops = o.tstops.iter().map(|t| -t).collect();
    r.events = o
        .events
        .iter()
        .map(|e| Event {
            function: Arc::new(ReversedEvent(e.function.clone())),
            direction: e.direction,
            terminal: e.terminal,
        })
        .collect();
    r
}

/// Map a solution computed in reversed time back to `t`.
pub(crate) fn unreverse_solution(sol: &mut Solution) {
    sol.t.iter_mut().for_each(|t| *t = -*t);
    sol.events.iter_mut().for_each(|e| e.t = -e.t);
}

/// Map a failure computed in reversed time back to `t` (step sizes become
/// signed: negative, the direction of integration).
pub(crate) fn unreverse_failure(mut f: Failure) -> Failure {
    f.t = -f.t;
    unreverse_solution(&mut f.solution);
    f.error = match f.error {
        Error::StepSizeTooSmall { t, h } => Error::StepSizeTooSmall { t: -t, h: -h },
        Error::TooManySteps { t, max_steps } => Error::TooManySteps { t: -t, max_steps },
        Error::ConvergenceFailure { t, h, failures } => Error::ConvergenceFailure {
            t: -t,
            h: -h,
            failures,
        },
        Error::ErrorTestFailures { t, h, failures } => Error::ErrorTestFailures {
            t: -t,
            h: -h,
            failures,
        },
        Error::Stalled { t, h, steps, ratio } => Error::Stalled {
            t: -t,
            h: -h,
            steps,
            ratio,
        },
        Error::NonFiniteDerivative { component, t } => {
            Error::NonFiniteDerivative { component, t: -t }
        }
        Error::SingularMatrix { t, column } => Error::SingularMatrix { t: -t, column },
        e @ Error::BadInput { .. } => e,
    };
    f
}
