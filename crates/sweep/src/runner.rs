//! The parallel runner: one compiled model shared by reference across rayon threads, one
//! simulator (or two-lane pair simulator) and one trajectory per worker, rows back in run order,
//! bit-identical for any thread count; a stop flag and a progress callback.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use sinew::{CompiledModel, PairSimulator, Scenario, Simulator, Trajectory};

use crate::consistency::{InitCache, Ready, check_initial_states};
use crate::error::{SweepError, invalid};
use crate::outputs::SweepOutputs;
use crate::pairing::pairing_order;
use crate::plan::Plan;
use crate::progress::Progress;
use crate::row::{Row, finish};

/// How a sweep runs: threads, a stop flag, a progress callback.
#[derive(Clone, Copy)]
pub struct Control<'a> {
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Once set, no further run starts; the running ones finish and come back.
    pub stop: Option<&'a AtomicBool>,
    /// Called after every run (from the worker that made it).
    pub progress: Option<&'a (dyn Fn(Progress) + Sync)>,
}

impl Control<'_> {
    /// `threads` threads, no stop flag, no progress.
    pub fn threads(threads: usize) -> Control<'static> {
        Control {
            threads,
            stop: None,
            progress: None,
        }
    }
}

impl Default for Control<'_> {
    /// One thread per core.
    fn default() -> Self {
        Control::threads(std::thread::available_parallelism().map_or(1, |n| n.get()))
    }
}

/// A plan made ready to run on a compiled model: the kernels it needs (the outputs its metrics
/// read, the two-lane rhs for `lanes: 2`) compiled once, before any run.
pub struct Sweep<'m> {
    compiled: &'m CompiledModel,
    plan: &'m Plan,
    outputs: SweepOutputs,
    constraint_parameters: Vec<usize>,
}

impl<'m> Sweep<'m> {
    /// Compiles what `plan` needs of `compiled`.
    pub fn new(compiled: &'m CompiledModel, plan: &'m Plan) -> Result<Sweep<'m>, SweepError> {
        if plan.lanes == 2 {
            // Made before the workers need it, so a compile error is reported once.
            compiled
                .rhs_x2()
                .map_err(|e| invalid("lanes", e.to_string()))?;
        }
        Ok(Sweep {
            compiled,
            plan,
            outputs: SweepOutputs::new(plan, compiled)?,
            constraint_parameters: compiled.constraint_parameters(),
        })
    }

    /// The plan.
    pub fn plan(&self) -> &Plan {
        self.plan
    }

    /// Runs `runs` (indices into the plan's run list). Every index and every run's initial state
    /// is checked before the first run starts ([`check_initial_states`]). Rows come back in the
    /// order of `runs`, identical for any thread count; a failed run is a row with its message.
    /// Once `control.stop` is set no run starts: the finished ones come back (a subset of `runs`,
    /// in their order, each row identical to an uninterrupted sweep's).
    pub fn run(&self, runs: &[usize], control: &Control<'_>) -> Result<Vec<Row>, SweepError> {
        if let Some(&i) = runs.iter().find(|&&i| i >= self.plan.n_runs()) {
            return Err(SweepError::Runs {
                message: format!("run {i} does not exist ({} runs)", self.plan.n_runs()),
            });
        }
        check_initial_states(self.compiled, self.plan, runs)?;
        let (compiled, plan) = (self.compiled, self.plan);
        let scenarios: Vec<Scenario> = runs.iter().map(|&i| plan.scenario(i)).collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(control.threads.max(1))
            .build()
            .map_err(|e| invalid("threads", e.to_string()))?;
        let opts = plan.options;
        let outputs = &self.outputs;
        let (selection, metrics) = (outputs.selection.as_ref(), &outputs.metrics[..]);
        let simulator = || {
            let sim = Simulator::new(compiled);
            match selection {
                Some(s) => sim.with_output_selection(s),
                None => sim.with_outputs(outputs.needed),
            }
        };
        let pair_simulator = || {
            let sim = PairSimulator::new(compiled).expect("the two-lane kernel was compiled above");
            match selection {
                Some(s) => sim.with_output_selection(s),
                None => sim.with_outputs(outputs.needed),
            }
        };
        let ready = Ready::new(compiled, plan, &self.constraint_parameters);
        let never = AtomicBool::new(false);
        let stop = control.stop.unwrap_or(&never);
        let (done, start, total) = (AtomicUsize::new(0), Instant::now(), runs.len());
        let tick = || {
            let done = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(progress) = control.progress {
                progress(Progress {
                    done,
                    total,
                    elapsed: start.elapsed(),
                });
            }
        };
        let rows: Vec<Option<Row>> = if plan.lanes == 2 {
            // Partners are neighbours in parameter space (Z-order of the points), not in the run
            // list: similar runs take similar steps, so the shared step sequence wastes less.
            let order = pairing_order(&plan.points, runs);
            let runs: Vec<usize> = order.iter().map(|&k| runs[k]).collect();
            let scenarios: Vec<&Scenario> = order.iter().map(|&k| &scenarios[k]).collect();
            let paired: Vec<[Option<Row>; 2]> = pool.install(|| {
                runs.par_chunks(2)
                    .zip(scenarios.par_chunks(2))
                    .map_init(
                        || {
                            (
                                pair_simulator(),
                                [Trajectory::default(), Trajectory::default()],
                                InitCache::default(),
                            )
                        },
                        |(sim, [ta, tb], cache), (is, scs)| {
                            if stop.load(Ordering::Relaxed) {
                                return [None, None];
                            }
                            let mut alone = |i: usize, sc: &Scenario, cache: &mut InitCache| {
                                let r = ready
                                    .prepare(i, sc, cache)
                                    .map(|sc| sim.simulate_one_into(&sc, &opts, ta));
                                tick();
                                Some(finish(plan, metrics, i, r.map(|r| r.map(|()| &*ta))))
                            };
                            let ready_a = ready.prepare(is[0], scs[0], cache);
                            let ready_b = scs.get(1).map(|b| ready.prepare(is[1], b, cache));
                            match (is, ready_a, ready_b) {
                                (&[i, j], Ok(a), Some(Ok(b))) => {
                                    let [ra, rb] = sim.simulate_into([&a, &b], &opts, [ta, tb]);
                                    tick();
                                    tick();
                                    [
                                        Some(finish(plan, metrics, i, Ok(ra.map(|()| &*ta)))),
                                        Some(finish(plan, metrics, j, Ok(rb.map(|()| &*tb)))),
                                    ]
                                }
                                (&[i, j], _, Some(_)) => {
                                    [alone(i, scs[0], cache), alone(j, scs[1], cache)]
                                }
                                _ => [alone(is[0], scs[0], cache), None],
                            }
                        },
                    )
                    .collect()
            });
            // back to run order (an odd list's last chunk has one run and a padding `None`)
            let mut rows = vec![None; runs.len()];
            for (&k, row) in order.iter().zip(paired.into_iter().flatten()) {
                rows[k] = row;
            }
            rows
        } else {
            pool.install(|| {
                runs.par_iter()
                    .zip(scenarios.par_iter())
                    .map_init(
                        || (simulator(), Trajectory::default(), InitCache::default()),
                        |(sim, out, cache), (&i, sc)| {
                            if stop.load(Ordering::Relaxed) {
                                return None;
                            }
                            let result = ready
                                .prepare(i, sc, cache)
                                .map(|sc| sim.simulate_into(&sc, &opts, out));
                            tick();
                            Some(finish(plan, metrics, i, result.map(|r| r.map(|()| &*out))))
                        },
                    )
                    .collect()
            })
        };
        Ok(rows.into_iter().flatten().collect())
    }
}

/// Runs `runs` of `plan` on `compiled` with `threads` threads: [`Sweep::new`] then
/// [`Sweep::run`].
pub fn run(
    compiled: &CompiledModel,
    plan: &Plan,
    runs: &[usize],
    threads: usize,
) -> Result<Vec<Row>, SweepError> {
    Sweep::new(compiled, plan)?.run(runs, &Control::threads(threads))
}
