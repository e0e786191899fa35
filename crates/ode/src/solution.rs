//! Integration output: trajectory, events, statistics and status.

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Right-hand side evaluations (including finite-difference Jacobians).
    pub nfev: usize,
    /// Jacobian evaluations (exact or finite-difference).
    pub njev: usize,
    /// LU decompositions (a real and a complex one of RADAU5 count as two).
    pub nlu: usize,
    /// Accepted steps.
    pub naccept: usize,
    /// Rejected steps (error test or Newton failure).
    pub nreject: usize,
}

/// How the integration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Status {
    /// Reached the final time.
    #[default]
    Success,
    /// Stopped at a terminal event, with its index in `Options::events`.
    Terminated {
        /// Index of the event.
        event: usize,
    },
    /// Stopped by an error (only seen in [`crate::Failure::solution`]).
    Failed,
}

/// One located event.
#[derive(Debug, Clone, PartialEq)]
pub struct EventRecord {
    /// Index in `Options::events`.
    pub index: usize,
    /// Time of the root.
    pub t: f64,
    /// State at the root (by dense output).
    pub x: Vec<f64>,
}

/// The computed trajectory.
///
/// States are stored flat, row by row: output `i` is at time `t[i]` with
/// state `x[i*n .. (i+1)*n]`; use [`Solution::state`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Solution {
    /// System dimension.
    pub n: usize,
    /// Output times, in the direction of integration (increasing, or
    /// decreasing for a backward integration).
    pub t: Vec<f64>,
    /// Output states, flat row-major (`t.len() * n` values).
    pub x: Vec<f64>,
    /// Located events in time order.
    pub events: Vec<EventRecord>,
    /// Work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
}

impl Solution {
    /// Empty solution for an `n`-dimensional system.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            ..Self::default()
        }
    }

    /// Empties the solution for an `n`-dimensional system, keeping its buffers' capacity.
    pub(crate) fn reset(&mut self, n: usize) {
        self.n = n;
        self.t.clear();
        self.x.clear();
        self.events.clear();
        self.stats = Stats::default();
        self.status = Status::default();
    }

    /// Number of output points.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there is no output point.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// State at output `i` (at time `t[i]`).
    ///
    /// # Panics
    /// If `i >= len()`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.x[i * self.n..(i + 1) * self.n]
    }

    /// Iterator over the output states.
    pub fn states(&self) -> impl ExactSizeIterator<Item = &[f64]> + DoubleEndedIterator {
        self.x.chunks_exact(self.n.max(1))
    }

    /// The last output state, if any.
    pub fn last_state(&self) -> Option<&[f64]> {
        if self.is_empty() {
            None
        } else {
            Some(self.state(self.len() - 1))
        }
    }

    /// The last output time, if any.
    pub fn last_time(&self) -> Option<f64> {
        self.t.last().copied()
    }

    /// Append an output point, skipping a repeat of the last time.
    pub(crate) fn push(&mut self, t: f64, x: &[f64]) {
        if self.t.last() == Some(&t) {
            return;
        }
        self.t.push(t);
        self.x.extend_from_slice(x);
    }
}
