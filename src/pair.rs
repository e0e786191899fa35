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
use sinew_ode::{Options, Solution, Solver, System};

use crate::compile::CompiledModel;
use crate::error::Error;
use crate::scenario::{InputSchedule, Resolved, Scenario};
use crate::selection::OutputSelection;
use crate::simulate::{
    ModelSystem, SimOptions, Simulator, initial_state, refill_pair, reset_columns, resolve,
    set_run_options, zero_schedule,
};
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
        let zero = || zero_schedule(model);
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

    fn reset(&mut self, runs: [&Resolved<'_>; 2]) {
        for (lane, rs) in runs.into_iter().enumerate() {
            set_lane_parameters(&mut self.ev, lane, &rs.p);
            self.schedules[lane].clone_from(rs.schedule);
            self.set_inputs(lane, f64::NEG_INFINITY);
            self.fallback[lane].reset(&rs.p, rs.schedule);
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
        if self.model.rhs_checks.is_empty() {
            return;
        }
        // the kernel's verdict on its pivot checks ([`RhsChecks::pass`]), lane by lane
        let verdict = self.ev.output(2)[0];
        if verdict == [1.0, 1.0] {
            return;
        }
        for lane in (0..2).filter(|&l| verdict[l] != 1.0) {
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
/// wherever pairing does not apply. Like [`Simulator`], it allocates nothing per pair once warm
/// when the trajectories are reused ([`PairSimulator::simulate_into`]).
pub struct PairSimulator<'a> {
    model: &'a CompiledModel,
    sys: PairSystem<'a>,
    solver: Solver,
    options: Options,
    solution: Solution,
    /// The interleaved initial state of a pair.
    x0: Vec<f64>,
    zero_inputs: InputSchedule,
    single: Simulator<'a>,
    /// The two-lane outputs evaluator, made on the first pair that needs outputs.
    outputs: Option<EvaluatorX2>,
    /// The outputs to evaluate: `None` for all the model's.
    selection: Option<&'a OutputSelection>,
    with_outputs: bool,
    /// The constraint residuals' evaluator, for constrained models.
    constraints: Option<sinew_jit::Evaluator>,
}

impl<'a> PairSimulator<'a> {
    /// A workspace for `model` (compiles the two-lane rhs kernel on first use, once per model).
    pub fn new(model: &'a CompiledModel) -> Result<PairSimulator<'a>, Error> {
        Ok(PairSimulator {
            model,
            sys: PairSystem::new(model)?,
            solver: Solver::new(2 * model.n_states()),
            options: Options::default().norm_groups(2),
            solution: Solution::new(2 * model.n_states()),
            x0: vec![0.0; 2 * model.n_states()],
            zero_inputs: zero_schedule(model),
            single: Simulator::new(model),
            outputs: None,
            selection: None,
            with_outputs: true,
            constraints: model.constraint_residuals.as_ref().map(|k| k.evaluator()),
        })
    }

    /// Whether trajectories carry the named outputs (default true: all of them, undoing an
    /// earlier [`PairSimulator::with_output_selection`]).
    pub fn with_outputs(mut self, on: bool) -> PairSimulator<'a> {
        self.with_outputs = on;
        if self.selection.take().is_some() {
            self.outputs = None;
        }
        self.single = Simulator::new(self.model).with_outputs(on);
        self
    }

    /// Trajectories carry only the outputs of `selection` (see
    /// [`Simulator::with_output_selection`]); the pairs evaluate its kernel on two lanes.
    pub fn with_output_selection(mut self, selection: &'a OutputSelection) -> PairSimulator<'a> {
        self.with_outputs = true;
        self.selection = Some(selection);
        self.outputs = None;
        self.single = Simulator::new(self.model).with_output_selection(selection);
        self
    }

    /// Simulates two scenarios together (both must have the same `t_span` and `t_eval`, and the
    /// method must be explicit); otherwise, or if the paired integration fails, each alone.
    pub fn simulate(
        &mut self,
        scenarios: [&Scenario; 2],
        opts: &SimOptions,
    ) -> [Result<Trajectory, Error>; 2] {
        let mut out = [Trajectory::default(), Trajectory::default()];
        let [a, b] = &mut out;
        let [ra, rb] = self.simulate_into(scenarios, opts, [a, b]);
        let [ta, tb] = out;
        [ra.map(|()| ta), rb.map(|()| tb)]
    }

    /// [`PairSimulator::simulate`] into `out`, reusing its buffers (see
    /// [`Simulator::simulate_into`] for what `out` holds after each kind of error).
    pub fn simulate_into(
        &mut self,
        scenarios: [&Scenario; 2],
        opts: &SimOptions,
        out: [&mut Trajectory; 2],
    ) -> [Result<(), Error>; 2] {
        let [oa, ob] = out;
        if self.try_pair(scenarios, opts, [&mut *oa, &mut *ob]) {
            return [Ok(()), Ok(())];
        }
        let [sa, sb] = scenarios;
        [
            self.single.simulate_into(sa, opts, oa),
            self.single.simulate_into(sb, opts, ob),
        ]
    }

    /// The paired run into `out`; false if the pair does not apply (a scenario rejected, spans or
    /// samples that differ, an implicit method) or its integration failed.
    fn try_pair(
        &mut self,
        scenarios: [&Scenario; 2],
        opts: &SimOptions,
        out: [&mut Trajectory; 2],
    ) -> bool {
        let model = self.model;
        let PairSimulator {
            sys,
            solver,
            options,
            solution,
            x0,
            zero_inputs,
            outputs,
            selection,
            with_outputs,
            constraints,
            ..
        } = self;
        let [Ok(mut a), Ok(mut b)] = scenarios.map(|sc| resolve(model, sc, zero_inputs, opts))
        else {
            return false;
        };
        for (rs, sc) in [(&mut a, scenarios[0]), (&mut b, scenarios[1])] {
            let tol = opts.constraint_tol;
            if initial_state(model, constraints.as_mut(), rs, sc.make_consistent, tol).is_err() {
                return false;
            }
        }
        if opts.method.is_implicit() || a.t0 != b.t0 || a.t1 != b.t1 || a.t_eval != b.t_eval {
            return false;
        }
        let outputs = if *with_outputs {
            match outputs {
                Some(ev) => Some(ev),
                none => match selection
                    .map_or_else(|| model.outputs_x2(), |s| s.kernel_x2())
                    .and_then(|k| Ok(k.evaluator_x2()?))
                {
                    Ok(ev) => Some(none.insert(ev)),
                    Err(_) => return false,
                },
            }
        } else {
            None
        };
        let names = selection.map_or(&model.output_names[..], |s| s.names());
        paired(model, sys, solver, options, solution, x0, [&a, &b], opts) && {
            fill_pair(model, solution, outputs, names, [&a, &b], out);
            true
        }
    }

    /// Simulates one scenario alone (the odd run of a sweep, or a partner that could not start).
    pub fn simulate_one(
        &mut self,
        scenario: &Scenario,
        opts: &SimOptions,
    ) -> Result<Trajectory, Error> {
        self.single.simulate(scenario, opts)
    }

    /// [`PairSimulator::simulate_one`] into `out`, reusing its buffers.
    pub fn simulate_one_into(
        &mut self,
        scenario: &Scenario,
        opts: &SimOptions,
        out: &mut Trajectory,
    ) -> Result<(), Error> {
        self.single.simulate_into(scenario, opts, out)
    }
}

/// Both lanes' trajectories from the paired solution `sol` into `out` (buffers reused), their
/// outputs (named `names`) on the two-lane evaluator `outputs` (none: no outputs).
fn fill_pair(
    model: &CompiledModel,
    sol: &Solution,
    outputs: Option<&mut EvaluatorX2>,
    names: &[String],
    rs: [&Resolved<'_>; 2],
    out: [&mut Trajectory; 2],
) {
    let [a, b] = out;
    refill_pair([&mut *a, &mut *b], model, sol);
    match outputs {
        Some(ev) => {
            reset_columns(names, &mut a.outputs);
            reset_columns(names, &mut b.outputs);
            eval_outputs_pair(
                ev,
                rs,
                &sol.t,
                sol.states(),
                [&mut a.outputs, &mut b.outputs],
            );
        }
        None => {
            a.outputs.clear();
            b.outputs.clear();
        }
    }
}

/// The paired integration of `rs` into `solution`; false if it failed (the caller redoes the runs
/// alone).
#[allow(clippy::too_many_arguments)]
fn paired(
    model: &CompiledModel,
    sys: &mut PairSystem<'_>,
    solver: &mut Solver,
    options: &mut Options,
    solution: &mut Solution,
    x0: &mut Vec<f64>,
    rs: [&Resolved<'_>; 2],
    opts: &SimOptions,
) -> bool {
    sys.reset(rs);
    let (t0, t1) = (rs[0].t0, rs[0].t1);
    set_run_options(
        options,
        opts,
        &[rs[0].schedule, rs[1].schedule],
        t0,
        t1,
        rs[0].t_eval,
    );
    x0.clear();
    x0.extend(
        rs[0]
            .x0
            .iter()
            .zip(rs[1].x0.iter())
            .flat_map(|(&a, &b)| [a, b]),
    );
    debug_assert_eq!(x0.len(), 2 * model.n_states());
    match solver.solve_into(sys, t0, t1, x0, options, solution) {
        Ok(()) => true,
        Err(f) => {
            *solution = *f.solution;
            false
        }
    }
}

/// The named outputs of both runs of a pair at their common sample times `t`, from the
/// interleaved states (`[a_1, b_1, a_2, b_2, …]` per sample, the two-lane kernel's layout), one
/// two-lane evaluation per sample.
fn eval_outputs_pair<'s>(
    ev: &mut EvaluatorX2,
    runs: [&Resolved<'_>; 2],
    t: &[f64],
    states: impl Iterator<Item = &'s [f64]>,
    cols: [&mut Vec<(String, Vec<f64>)>; 2],
) {
    for (lane, r) in runs.iter().enumerate() {
        set_lane_parameters(ev, lane, &r.p);
    }
    let [a, b] = cols;
    for (&ts, xs) in t.iter().zip(states) {
        ev.input_mut(0)[0] = [ts, ts];
        ev.input_mut(1).copy_from_slice(xs.as_chunks::<2>().0);
        for (lane, r) in runs.iter().enumerate() {
            write_lane(ev.input_mut(2), lane, r.schedule.value_at(ts));
        }
        ev.run();
        for ((v, (_, ca)), (_, cb)) in ev.output(0).iter().zip(a.iter_mut()).zip(b.iter_mut()) {
            ca.push(v[0]);
            cb.push(v[1]);
        }
    }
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
