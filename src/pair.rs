//! Two runs of one model integrated together, each right-hand side one call of the two-lane
//! (`f64x2`) rhs kernel: the sweep path that fills both halves of a SIMD register.
//!
//! The pair is one system of dimension `2n` with the two states interleaved, `[a_1, b_1, a_2, b_2,
//! …]`: the kernel's two-lane layout, so the integrator's state is the kernel's input and its
//! derivative the kernel's output, with no copies. The explicit integrators run it with
//! [`Options::norm_groups`] = 2: both runs take the same steps, and a step is accepted when each
//! run's own error norm (over its `n` components, at its own tolerance) passes, so each run is at
//! least as accurate as it would be alone, at the price of the smaller of the two step sequences
//! (a pair of identical runs takes exactly the steps of one). The two
//! runs' input schedules switch at their own breaks (the union of the breaks is the pair's stop
//! times). If the paired integration fails, both runs are redone alone, so a failing run never
//! takes its partner down and the failure report is the single run's.

use sinew_jit::EvaluatorX2;
use sinew_ode::{Options, Solver, System};

use crate::compile::CompiledModel;
use crate::error::Error;
use crate::import::{InputSchedule, Scenario};
use crate::simulate::{ModelSystem, Resolved, SimOptions, Simulator, resolve, stops_within};
use crate::trajectory::Trajectory;

/// The `2n`-dimensional system of two runs.
struct PairSystem<'a> {
    model: &'a CompiledModel,
    ev: EvaluatorX2,
    schedules: [InputSchedule; 2],
    /// Scalar systems for a lane whose in-kernel solve fails its pivot checks.
    fallback: [ModelSystem<'a>; 2],
    /// One lane's state and derivative, de-interleaved for its fallback.
    lane_x: Vec<f64>,
    lane_dx: Vec<f64>,
}

impl<'a> PairSystem<'a> {
    fn new(model: &'a CompiledModel) -> Result<PairSystem<'a>, Error> {
        let ev = model.rhs_x2()?.evaluator_x2()?;
        let zero = || InputSchedule::constant(vec![0.0; model.n_inputs()]);
        Ok(PairSystem {
            model,
            ev,
            schedules: [zero(), zero()],
            fallback: [
                ModelSystem::new(model, &model.parameter_values, zero()),
                ModelSystem::new(model, &model.parameter_values, zero()),
            ],
            lane_x: vec![0.0; model.n_states()],
            lane_dx: vec![0.0; model.n_states()],
        })
    }

    fn reset(&mut self, runs: [&Resolved; 2]) {
        for (lane, rs) in runs.into_iter().enumerate() {
            set_lane_parameters(&mut self.ev, lane, &rs.p);
            self.schedules[lane] = rs.schedule.clone();
            self.set_inputs(lane, f64::NEG_INFINITY);
            self.fallback[lane].reset(&rs.p, rs.schedule.clone());
        }
    }

    fn set_inputs(&mut self, lane: usize, t: f64) {
        write_lane(self.ev.input_mut(2), lane, self.schedules[lane].value_at(t));
    }
}

impl System for PairSystem<'_> {
    fn dim(&self) -> usize {
        2 * self.model.n_states()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        // the state is interleaved, `[a_1, b_1, a_2, b_2, …]`: the kernel's own two-lane layout
        let (x2, _) = x.as_chunks::<2>();
        let (dx2, _) = dx.as_chunks_mut::<2>();
        self.ev.input_mut(0)[0] = [t, t];
        self.ev.run_io(1, x2, 0, dx2);
        let checks = self.model.rhs_checks;
        if checks.is_empty() {
            return;
        }
        let ok = checks.pass_lanes(self.ev.output(1));
        for lane in (0..2).filter(|&l| !ok[l]) {
            // rare: this lane's in-kernel solve failed its pivot checks; solve it numerically
            let (xs, ds) = (&mut self.lane_x, &mut self.lane_dx);
            for (s, v) in xs.iter_mut().zip(x2.iter()) {
                *s = v[lane];
            }
            self.fallback[lane].rhs(t, xs, ds);
            write_lane(dx.as_chunks_mut::<2>().0, lane, ds);
        }
    }

    fn enter_segment(&mut self, index: usize, t: f64) {
        for lane in 0..2 {
            self.set_inputs(lane, t);
            self.fallback[lane].enter_segment(index, t);
        }
    }
}

/// A reusable workspace for simulating runs of one model two at a time on one thread (explicit
/// methods only). Keep one per thread; [`PairSimulator::simulate`] falls back to single runs
/// wherever pairing does not apply.
pub struct PairSimulator<'a> {
    model: &'a CompiledModel,
    sys: PairSystem<'a>,
    solver: Solver,
    single: Simulator<'a>,
    /// The two-lane outputs evaluator, made on the first pair that needs outputs.
    outputs: Option<EvaluatorX2>,
    with_outputs: bool,
}

impl<'a> PairSimulator<'a> {
    /// A workspace for `model` (compiles the two-lane rhs kernel on first use, once per model).
    pub fn new(model: &'a CompiledModel) -> Result<PairSimulator<'a>, Error> {
        Ok(PairSimulator {
            model,
            sys: PairSystem::new(model)?,
            solver: Solver::new(2 * model.n_states()),
            single: Simulator::new(model),
            outputs: None,
            with_outputs: true,
        })
    }

    /// Whether trajectories carry the named outputs (default true).
    pub fn with_outputs(mut self, on: bool) -> PairSimulator<'a> {
        self.with_outputs = on;
        self.single = Simulator::new(self.model).with_outputs(on);
        self
    }

    /// Simulates two scenarios together (both must have the same `t_span` and `t_eval`, and the
    /// method must be explicit); otherwise, or if the paired integration fails, each alone.
    pub fn simulate(
        &mut self,
        scenarios: [&Scenario; 2],
        opts: &SimOptions,
    ) -> [Result<Trajectory, Error>; 2] {
        let model = self.model;
        let resolved = scenarios.map(|sc| resolve(model, sc));
        let pairable = match &resolved {
            [Ok(a), Ok(b)] => {
                !opts.method.is_implicit() && a.t0 == b.t0 && a.t1 == b.t1 && a.t_eval == b.t_eval
            }
            _ => false,
        };
        if pairable
            && let [Ok(a), Ok(b)] = &resolved
            && let Some(pair) = self.paired([a, b], opts)
        {
            return pair.map(Ok);
        }
        scenarios.map(|sc| self.single.simulate(sc, opts))
    }

    /// Simulates one scenario alone (the odd run of a sweep, or a partner that could not start).
    pub fn simulate_one(
        &mut self,
        scenario: &Scenario,
        opts: &SimOptions,
    ) -> Result<Trajectory, Error> {
        self.single.simulate(scenario, opts)
    }

    /// The paired integration, or `None` if it failed.
    fn paired(&mut self, rs: [&Resolved; 2], opts: &SimOptions) -> Option<[Trajectory; 2]> {
        let model = self.model;
        self.sys.reset(rs);
        let (t0, t1) = (rs[0].t0, rs[0].t1);
        let mut stops: Vec<f64> = rs
            .iter()
            .flat_map(|r| stops_within(&r.schedule, t0, t1))
            .collect();
        stops.sort_by(f64::total_cmp);
        stops.dedup();
        let x0: Vec<f64> = rs[0]
            .x0
            .iter()
            .zip(&rs[1].x0)
            .flat_map(|(&a, &b)| [a, b])
            .collect();
        let mut options = Options::new(opts.method)
            .rtol(opts.rtol)
            .atol(opts.atol)
            .norm_groups(2)
            .max_steps(opts.max_steps)
            .tstops(stops);
        options = match &rs[0].t_eval {
            Some(te) => options.t_eval(te.clone()),
            None => options.every_step(true),
        };
        let solution = self
            .solver
            .solve(&mut self.sys, t0, t1, &x0, &options)
            .ok()?;
        let mut out = [0, 1].map(|lane| Trajectory {
            state_names: model.state_names.clone(),
            t: solution.t.clone(),
            x: solution
                .states()
                .map(|s| s.as_chunks::<2>().0.iter().map(|v| v[lane]).collect())
                .collect(),
            outputs: Vec::new(),
            stats: solution.stats,
            failure: None,
            timing: Default::default(),
        });
        if self.with_outputs {
            let ev = match &mut self.outputs {
                Some(ev) => ev,
                none => none.insert(model.outputs_x2().ok()?.evaluator_x2().ok()?),
            };
            let [a, b] = eval_outputs_pair(model, ev, rs, &solution.t, solution.states());
            out[0].outputs = a;
            out[1].outputs = b;
        }
        Some(out)
    }
}

/// The named outputs of both runs of a pair at their common sample times `t`, from the
/// interleaved states (`[a_1, b_1, a_2, b_2, …]` per sample, the two-lane kernel's layout), one
/// two-lane evaluation per sample.
fn eval_outputs_pair<'s>(
    model: &CompiledModel,
    ev: &mut EvaluatorX2,
    runs: [&Resolved; 2],
    t: &[f64],
    states: impl Iterator<Item = &'s [f64]>,
) -> [Vec<(String, Vec<f64>)>; 2] {
    for (lane, r) in runs.iter().enumerate() {
        set_lane_parameters(ev, lane, &r.p);
    }
    let n_out = model.output_names.len();
    let mut cols: [Vec<Vec<f64>>; 2] = [0, 1].map(|_| vec![Vec::with_capacity(t.len()); n_out]);
    for (&ts, xs) in t.iter().zip(states) {
        ev.input_mut(0)[0] = [ts, ts];
        ev.input_mut(1).copy_from_slice(xs.as_chunks::<2>().0);
        for (lane, r) in runs.iter().enumerate() {
            write_lane(ev.input_mut(2), lane, r.schedule.value_at(ts));
        }
        ev.run();
        for (k, v) in ev.output(0).iter().enumerate() {
            cols[0][k].push(v[0]);
            cols[1][k].push(v[1]);
        }
    }
    cols.map(|c| model.output_names.iter().cloned().zip(c).collect())
}

/// Writes `p` into lane `lane` of the parameter array (input 3) of `ev`, only if it differs:
/// writing marks the prelude stale, and an unchanged parameter set need not re-run it.
fn set_lane_parameters(ev: &mut EvaluatorX2, lane: usize, p: &[f64]) {
    if ev.input(3).iter().zip(p).any(|(v, &q)| v[lane] != q) {
        write_lane(ev.input_mut(3), lane, p);
    }
}

/// Copies `values` into lane `lane` of a two-lane array.
fn write_lane(slots: &mut [[f64; 2]], lane: usize, values: &[f64]) {
    for (v, &x) in slots.iter_mut().zip(values) {
        v[lane] = x;
    }
}
