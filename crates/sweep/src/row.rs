//! A run's outcome as plain data: its index, status and message, swept values, metrics and solver
//! work (and, for selected runs, the full trajectory).

use sinew::{Error, Trajectory};

use crate::metric::{self, Metric};
use crate::plan::Plan;

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Run index in the full run list.
    pub run: usize,
    /// `None` on success, the one-line failure message otherwise.
    pub failure: Option<String>,
    /// The swept values.
    pub params: Vec<f64>,
    /// The metrics (empty on failure).
    pub metrics: Vec<f64>,
    /// Right-hand side evaluations, accepted and rejected steps.
    pub stats: [usize; 3],
    /// The full trajectory, for runs the spec's `trajectories` selects (timing zeroed, so rows
    /// compare equal across machines and thread counts); partial for a failed run.
    pub trajectory: Option<Box<Trajectory>>,
}

impl Row {
    /// Whether the run succeeded.
    pub fn is_ok(&self) -> bool {
        self.failure.is_none()
    }
}

/// The row of run `i` from its outcome: not started (`Err(message)`), or simulated (the
/// trajectory is copied only for a run whose trajectory is kept).
pub(crate) fn finish(
    plan: &Plan,
    metrics: &[Metric],
    i: usize,
    outcome: Result<Result<&Trajectory, Error>, String>,
) -> Row {
    let mut row = Row {
        run: i,
        failure: None,
        params: plan.points[i].clone(),
        metrics: Vec::new(),
        stats: [0; 3],
        trajectory: None,
    };
    let keep = |t: Trajectory| {
        Some(Box::new(Trajectory {
            timing: Default::default(),
            ..t
        }))
    };
    match outcome {
        Err(message) => row.failure = Some(message),
        Ok(Ok(traj)) => {
            row.metrics = metrics.iter().map(|&m| metric::value(traj, m)).collect();
            row.stats = stats(traj);
            if plan.keeps_trajectory(i) {
                row.trajectory = keep(traj.clone());
            }
        }
        Ok(Err(e)) => {
            row.failure = Some(e.to_string());
            if let Error::Integration { partial, .. } = e {
                row.stats = stats(&partial);
                if plan.keeps_trajectory(i) {
                    row.trajectory = keep(*partial);
                }
            }
        }
    }
    if let Some(m) = &mut row.failure {
        *m = m.replace(['\n', '\r'], " ");
    }
    row
}

fn stats(t: &Trajectory) -> [usize; 3] {
    [t.stats.nfev, t.stats.naccept, t.stats.nreject]
}
