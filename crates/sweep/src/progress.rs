//! Progress of a running sweep, reported after every run, and its time estimate, measured from
//! the runs finished so far (none measured: no estimate).

use std::time::Duration;

/// Where a sweep stands, passed to the progress callback after every run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Runs finished.
    pub done: usize,
    /// Runs asked for.
    pub total: usize,
    /// Time since the first run started (model compilation and planning excluded).
    pub elapsed: Duration,
}

impl Progress {
    /// Runs per second so far; `None` before the first run finished.
    pub fn rate(&self) -> Option<f64> {
        let s = self.elapsed.as_secs_f64();
        (self.done > 0 && s > 0.0).then(|| self.done as f64 / s)
    }

    /// Time left at the rate measured so far; `None` before the first run finished (nothing
    /// measured yet).
    pub fn eta(&self) -> Option<Duration> {
        if self.done == 0 {
            return None;
        }
        let left = self.total.saturating_sub(self.done) as f64;
        Some(self.elapsed.mul_f64(left / self.done as f64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_starts_from_measured_runs() {
        let p = |done, ms| Progress {
            done,
            total: 100,
            elapsed: Duration::from_millis(ms),
        };
        // nothing finished: no estimate, however long the first runs take
        assert_eq!(p(0, 5000).eta(), None);
        assert_eq!(p(0, 5000).rate(), None);
        // 25 runs in 1 s: 75 left take 3 s
        assert_eq!(p(25, 1000).eta(), Some(Duration::from_secs(3)));
        assert_eq!(p(25, 1000).rate(), Some(25.0));
        assert_eq!(p(100, 4000).eta(), Some(Duration::ZERO));
    }
}
