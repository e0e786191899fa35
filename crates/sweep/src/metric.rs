//! Metrics: one number per run from a state or output trajectory (`final:`, `min:`, `max:`,
//! `integral:` by the trapezoid rule on the samples), resolved by name against the model.

use sinew::{CompiledModel, Trajectory};

use crate::error::SweepError;
use crate::error::invalid;

/// A state or an output column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Source {
    State(usize),
    Output(usize),
}

/// A statistic of one state or output over a run's samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Metric {
    Final(Source),
    Min(Source),
    Max(Source),
    Integral(Source),
}

impl Metric {
    /// The state or output it reads.
    pub(crate) fn source(self) -> Source {
        let (Metric::Final(s) | Metric::Min(s) | Metric::Max(s) | Metric::Integral(s)) = self;
        s
    }

    /// The same statistic of another source.
    pub(crate) fn with_source(self, s: Source) -> Metric {
        match self {
            Metric::Final(_) => Metric::Final(s),
            Metric::Min(_) => Metric::Min(s),
            Metric::Max(_) => Metric::Max(s),
            Metric::Integral(_) => Metric::Integral(s),
        }
    }
}

/// The metric `text` (`kind:name`) of the spec's `field`, resolved against `model`.
pub(crate) fn resolve(
    text: &str,
    field: &str,
    model: &CompiledModel,
) -> Result<Metric, SweepError> {
    let (kind, name) = text.split_once(':').ok_or_else(|| {
        invalid(
            field,
            format!("`{text}`: expected final:<state>, min:<name>, max:<name> or integral:<name>"),
        )
    })?;
    let source = || -> Result<Source, SweepError> {
        if let Some(i) = model.state_names.iter().position(|n| n == name) {
            return Ok(Source::State(i));
        }
        if let Some(i) = model.output_names.iter().position(|n| n == name) {
            return Ok(Source::Output(i));
        }
        let mut all = model.state_names.clone();
        all.extend(model.output_names.iter().cloned());
        Err(SweepError::UnknownName {
            field: field.into(),
            kind: "state or output",
            name: name.into(),
            known: crate::error::known(&all),
        })
    };
    match kind {
        "final" => match source()? {
            Source::State(i) => Ok(Metric::Final(Source::State(i))),
            Source::Output(i) => Ok(Metric::Final(Source::Output(i))),
        },
        "min" => Ok(Metric::Min(source()?)),
        "max" => Ok(Metric::Max(source()?)),
        "integral" => Ok(Metric::Integral(source()?)),
        _ => Err(SweepError::UnknownName {
            field: field.into(),
            kind: "metric kind",
            name: kind.into(),
            known: "final, min, max, integral".into(),
        }),
    }
}

/// Sample `k` of a state or output.
fn sample(traj: &Trajectory, s: Source, k: usize) -> f64 {
    match s {
        Source::State(i) => traj.x[k][i],
        Source::Output(i) => traj.outputs[i].1[k],
    }
}

/// Samples of a state or output, in time order (no copy: the metrics run once per run).
fn column(traj: &Trajectory, s: Source) -> impl ExactSizeIterator<Item = f64> + '_ {
    let n = match s {
        Source::State(_) => traj.x.len(),
        Source::Output(i) => traj.outputs[i].1.len(),
    };
    (0..n).map(move |k| sample(traj, s, k))
}

pub(crate) fn value(traj: &Trajectory, m: Metric) -> f64 {
    match m {
        Metric::Final(s) => column(traj, s).last().unwrap_or(f64::NAN),
        Metric::Min(s) => column(traj, s).fold(f64::INFINITY, f64::min),
        Metric::Max(s) => column(traj, s).fold(f64::NEG_INFINITY, f64::max),
        Metric::Integral(s) => {
            let n = column(traj, s).len().min(traj.t.len());
            (1..n)
                .map(|k| {
                    let (t0, t1) = (traj.t[k - 1], traj.t[k]);
                    0.5 * (t1 - t0) * (sample(traj, s, k - 1) + sample(traj, s, k))
                })
                .sum()
        }
    }
}
