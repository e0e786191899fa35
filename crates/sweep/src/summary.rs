//! The one-line summary of a sweep: runs made, how many succeeded and failed, time and rate.

use std::fmt;

use crate::row::Row;

/// Counts of a finished (or stopped) sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Runs asked for.
    pub requested: usize,
    /// Runs that succeeded.
    pub ok: usize,
    /// Runs that failed (each row holds its message).
    pub failed: usize,
    /// Wall time of the runs, in seconds.
    pub seconds: f64,
}

impl Summary {
    /// The summary of `rows`, out of `requested` runs, made in `seconds`.
    pub fn of(rows: &[Row], requested: usize, seconds: f64) -> Summary {
        let failed = rows.iter().filter(|r| !r.is_ok()).count();
        Summary {
            requested,
            ok: rows.len() - failed,
            failed,
            seconds,
        }
    }

    /// Runs made (succeeded or failed).
    pub fn done(&self) -> usize {
        self.ok + self.failed
    }

    /// Runs not made (the sweep was stopped).
    pub fn missing(&self) -> usize {
        self.requested.saturating_sub(self.done())
    }
}

impl fmt::Display for Summary {
    /// `N runs in S s (R runs/s): X ok, Y failed`, and `, Z not run (stopped)` when stopped.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} runs in {:.3} s ({:.1} runs/s): {} ok, {} failed",
            self.done(),
            self.seconds,
            self.done() as f64 / self.seconds.max(1e-12),
            self.ok,
            self.failed
        )?;
        if self.missing() > 0 {
            write!(f, ", {} not run (stopped)", self.missing())?;
        }
        Ok(())
    }
}
