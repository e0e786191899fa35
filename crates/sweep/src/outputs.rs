//! The outputs a sweep evaluates: only those its metrics read, by a kernel cut down to them
//! (`CompiledModel::select_outputs`), compiled once before the runs.

use sinew::{CompiledModel, OutputSelection};

use crate::error::{SweepError, invalid};
use crate::metric::{Metric, Source};
use crate::plan::Plan;

/// What a sweep evaluates of the model's outputs: those its metrics read, by a kernel of their
/// own (all of them when trajectories are kept, since those list every output; none when no
/// metric reads one), and the metrics re-indexed to that selection. Made once per sweep, before
/// the runs (it compiles).
pub(crate) struct SweepOutputs {
    pub(crate) selection: Option<OutputSelection>,
    pub(crate) metrics: Vec<Metric>,
    pub(crate) needed: bool,
}

impl SweepOutputs {
    /// The outputs `plan`'s metrics read, compiled for `compiled` (and their two-lane kernel too
    /// for a `lanes: 2` plan).
    pub(crate) fn new(plan: &Plan, compiled: &CompiledModel) -> Result<SweepOutputs, SweepError> {
        // The outputs the metrics read get a kernel of their own (unless trajectories are kept: those
        // list every output), and the metrics index that selection; no output read, none evaluated.
        let mut read: Vec<usize> = plan
            .metrics
            .iter()
            .filter_map(|m| match m.source() {
                Source::Output(k) => Some(k),
                Source::State(_) => None,
            })
            .collect();
        read.sort_unstable();
        read.dedup();
        let selection = if plan.keeps_trajectories() || read.is_empty() {
            None
        } else {
            let names: Vec<&str> = read
                .iter()
                .map(|&k| compiled.output_names[k].as_str())
                .collect();
            Some(
                compiled
                    .select_outputs(&names)
                    .map_err(|e| invalid("metrics", e.to_string()))?,
            )
        };
        let needs_outputs = !read.is_empty() || plan.keeps_trajectories();
        let metrics: Vec<Metric> = match &selection {
            None => plan.metrics.clone(),
            Some(_) => plan
                .metrics
                .iter()
                .map(|m| match m.source() {
                    Source::Output(k) => m.with_source(Source::Output(
                        read.binary_search(&k).expect("listed above"),
                    )),
                    Source::State(_) => *m,
                })
                .collect(),
        };
        if plan.lanes == 2
            && let Some(s) = &selection
        {
            s.kernel_x2().map_err(|e| invalid("lanes", e.to_string()))?;
        }
        Ok(SweepOutputs {
            selection,
            metrics,
            needed: needs_outputs,
        })
    }
}
