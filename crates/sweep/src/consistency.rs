//! Initial states and the model's constraints: before the first run, every run's initial state is
//! checked against the holonomic and velocity constraints (an error naming the run, the constraint
//! and its residual); or, when the spec asks for it, each run's state is made consistent at its
//! parameters by Newton's method on the compiled constraint kernels, inside the parallel loop.

use std::borrow::Cow;

use sinew::{CompiledModel, InitOptions, Scenario};

use crate::error::{SweepError, invalid};
use crate::plan::Plan;

/// The constraint parameters of run `i` (the only parameters a constraint solve depends on).
fn key<'a>(plan: &'a Plan, read: &'a [usize], i: usize) -> impl Iterator<Item = f64> + Clone + 'a {
    read.iter().map(move |&k| plan.parameter(i, k))
}

/// Checks, before anything runs, that the initial state of each of `runs` satisfies the model's
/// constraints at its parameters within the plan's `constraint_tolerance`; a plan that makes
/// states consistent is checked for a solvable constraint partition instead. The constraints are
/// evaluated once per distinct value of the parameters they read (once for a sweep that does not
/// touch the geometry).
pub fn check_initial_states(
    compiled: &CompiledModel,
    plan: &Plan,
    runs: &[usize],
) -> Result<(), SweepError> {
    let levels = match &compiled.constraints {
        Ok(levels) => levels,
        Err(e) if plan.make_consistent => return Err(invalid("make_consistent", e.to_string())),
        // Constraints without a usable partition have no compiled kernel to check them with.
        Err(_) => return Ok(()),
    };
    if plan.make_consistent || levels.is_empty() {
        return Ok(());
    }
    let read = compiled.constraint_parameters();
    let x0 = plan.initial_state();
    let mut last: Option<Vec<f64>> = None;
    for &i in runs {
        if last
            .as_ref()
            .is_some_and(|l| l.iter().copied().eq(key(plan, &read, i)))
        {
            continue;
        }
        last = Some(key(plan, &read, i).collect());
        let p = plan.parameters(i);
        for level in levels {
            let mut ev = level.kernel.evaluator();
            ev.input_mut(1).copy_from_slice(x0);
            ev.input_mut(3).copy_from_slice(&p);
            ev.run();
            let worst = ev
                .output(0)
                .iter()
                .enumerate()
                .map(|(k, g)| (k, g.abs()))
                .fold(None, |w: Option<(usize, f64)>, (k, g)| match w {
                    Some((_, gw)) if !(g > gw || g.is_nan()) => w,
                    _ => Some((k, g)),
                });
            if let Some((index, _)) = worst {
                let residual = ev.output(0)[index];
                // NaN counts as a violation
                if residual.is_nan() || residual.abs() > plan.constraint_tolerance {
                    return Err(SweepError::Inconsistent {
                        run: i,
                        what: level.what,
                        index,
                        residual,
                        tolerance: plan.constraint_tolerance,
                    });
                }
            }
        }
    }
    Ok(())
}

/// What makes a run ready to start.
#[derive(Clone, Copy)]
pub(crate) struct Ready<'m> {
    pub(crate) compiled: &'m CompiledModel,
    pub(crate) plan: &'m Plan,
    /// Each run's initial state is made consistent with the constraints first.
    pub(crate) consistent: bool,
    /// The parameters the constraints read (`CompiledModel::constraint_parameters`).
    pub(crate) constraint_parameters: &'m [usize],
}

/// A worker's last consistent initial state and the constraint parameters it was solved at:
/// the next run with the same values reuses it (the solve depends on nothing else), so a sweep
/// over parameters the constraints do not read solves them once per thread.
#[derive(Default)]
pub(crate) struct InitCache {
    key: Vec<f64>,
    x0: Option<Vec<f64>>,
}

impl<'m> Ready<'m> {
    /// What readies runs of `plan` on `compiled`.
    pub(crate) fn new(compiled: &'m CompiledModel, plan: &'m Plan, read: &'m [usize]) -> Self {
        let constrained = compiled.constraints.as_ref().is_ok_and(|l| !l.is_empty());
        Ready {
            compiled,
            plan,
            consistent: plan.make_consistent && constrained,
            constraint_parameters: read,
        }
    }

    /// Run `i` made ready: its scenario `sc` with a consistent initial state (when the plan asks
    /// for one) and a checked schedule, or why it cannot start.
    // `.into()`: the scenario's value fields take vectors or values by name.
    #[allow(clippy::useless_conversion)]
    pub(crate) fn prepare<'s>(
        &self,
        i: usize,
        sc: &'s Scenario,
        cache: &mut InitCache,
    ) -> Result<Cow<'s, Scenario>, String> {
        let mut sc = Cow::Borrowed(sc);
        if let Some(problem) = self.plan.schedule_problem(i) {
            return Err(problem);
        }
        if self.consistent {
            let key = key(self.plan, self.constraint_parameters, i);
            let x0 = match &cache.x0 {
                Some(x0) if cache.key.iter().copied().eq(key.clone()) => x0.clone(),
                _ => {
                    let x0 = self
                        .compiled
                        .consistent_state(
                            self.plan.initial_state(),
                            &self.plan.parameters(i),
                            InitOptions::default(),
                        )
                        .map_err(|e| format!("initial state: {e}"))?;
                    cache.key.clear();
                    cache.key.extend(key);
                    cache.x0 = Some(x0.clone());
                    x0
                }
            };
            sc.to_mut().initial_state = Some(x0.into());
        }
        Ok(sc)
    }
}
