//! Simulation: a compiled model, a scenario and solver options in; a trajectory out.
//!
//! The integrator sees the explicit system `ẋ = M⁻¹F` (one kernel call: the solve is unrolled in
//! the rhs kernel, with the planned numeric solve of [`MassSolver`] as the fallback) with
//! the exact Jacobian `M⁻¹ ∂(F − M v)/∂x |_{v = ẋ}` from the Jacobian kernel. Piecewise-constant
//! inputs switch exactly at their breaks: the breaks are the integrator's stop times and the inputs
//! change when it enters a segment, so no step straddles a discontinuity.

use std::time::Instant;

use sinew_jit::Evaluator;
use sinew_ode::{Method, Options, Solution, Solver, System};

use crate::compile::CompiledModel;
use crate::error::Error;
use crate::linsolve::MassSolver;
use crate::scenario::{InputSchedule, Resolved, Scenario, ScenarioError};
use crate::selection::OutputSelection;
use crate::trajectory::{Timing, Trajectory};

/// Integrator choice and tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// The method.
    pub method: Method,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Step limit (accepted plus rejected).
    pub max_steps: usize,
    /// The largest constraint residual accepted at the initial state of a constrained model (in
    /// the constraints' own units: lengths, velocities); beyond it the run is refused unless the
    /// scenario asks for the state to be made consistent. Default `1e-6`: Newton's method
    /// (`sinew init`, [`CompiledModel::consistent_state`]) leaves residuals near `1e-13`, SciPy's
    /// `fsolve` in the tutorial ~1e-12, while a hand-set configuration is off by `1e-3` or more.
    pub constraint_tol: f64,
}

impl SimOptions {
    /// Checks the options: `rtol > 0` and `atol >= 0` finite, at least one step, a finite
    /// non-negative `constraint_tol`. The one place the facade checks them.
    pub fn check(&self) -> Result<(), Error> {
        let bad = |what, value: f64, problem| {
            Err(Error::Options {
                what,
                value,
                problem,
            })
        };
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return bad("rtol", self.rtol, "tolerances must be positive and finite");
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad(
                "atol",
                self.atol,
                "tolerances must be non-negative and finite",
            );
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "at least one step must be allowed");
        }
        if !(self.constraint_tol.is_finite() && self.constraint_tol >= 0.0) {
            return bad(
                "constraint_tol",
                self.constraint_tol,
                "tolerances must be non-negative and finite",
            );
        }
        Ok(())
    }
}

impl Default for SimOptions {
    /// DOPRI5 at `rtol = 1e-6`, `atol = 1e-8`. Measured on the tutorial's `biceps_pulse` against
    /// the tight reference (`sinew simulate --method M --rtol R`): DOPRI5 1e-6 → error 1.0e-6 with
    /// 930 right-hand sides; Tsit5 1e-6 → 3.5e-7 with 870 (DOPRI5 stays the default because it is
    /// SciPy's `RK45`, so a tutorial user gets the step sequence they know); DOP853 1e-6 → 7.5e-6
    /// with 1020 (it rejects 12 of 70 steps on the activation transients); RADAU5 and Rodas5P reach
    /// 1e-6 but cost 4–10× more on this nonstiff model.
    fn default() -> Self {
        SimOptions {
            method: Method::Dopri5,
            rtol: 1e-6,
            atol: 1e-8,
            max_steps: 1_000_000,
            constraint_tol: 1e-6,
        }
    }
}

/// The explicit system the integrator sees.
pub struct ModelSystem<'a> {
    model: &'a CompiledModel,
    schedule: InputSchedule,
    rhs: Evaluator,
    mf: Evaluator,
    jac: Option<Evaluator>,
    solver: MassSolver,
    xdot: Vec<f64>,
    col: Vec<f64>,
    sol: Vec<f64>,
    /// The latest failure seen inside `rhs` (a singular `M`: its row), with its time.
    failure: Option<(usize, f64)>,
}

impl<'a> ModelSystem<'a> {
    /// A system for `model` at parameters `p` with inputs `schedule`.
    pub fn new(model: &'a CompiledModel, p: &[f64], schedule: InputSchedule) -> ModelSystem<'a> {
        let mut sys = ModelSystem {
            model,
            rhs: model.rhs.evaluator(),
            mf: model.mass_forcing.evaluator(),
            jac: model.jacobian.as_ref().map(|k| k.evaluator()),
            schedule: InputSchedule::constant(Vec::new()),
            solver: model.mass_solver.clone(),
            xdot: vec![0.0; model.n_states()],
            col: vec![0.0; model.n_states()],
            sol: vec![0.0; model.n_states()],
            failure: None,
        };
        sys.reset(p, &schedule);
        sys
    }

    /// Makes the system ready for a new run at parameters `p` with inputs `schedule` (the kernels
    /// recompute their parameter caches only if `p` changed; the schedule is copied into this
    /// system's buffers, so a warm system allocates nothing).
    pub fn reset(&mut self, p: &[f64], schedule: &InputSchedule) {
        self.schedule.clone_from(schedule);
        let r0 = self.schedule.value_at(f64::NEG_INFINITY);
        let evs = [Some(&mut self.rhs), Some(&mut self.mf), self.jac.as_mut()];
        for e in evs.into_iter().flatten() {
            if e.input(3) != p {
                e.input_mut(3).copy_from_slice(p);
            }
            e.input_mut(2).copy_from_slice(r0);
        }
        self.failure = None;
    }

    /// Sets the inputs in force at `t`.
    fn set_inputs(&mut self, t: f64) {
        let r = self.schedule.value_at(t);
        self.rhs.input_mut(2).copy_from_slice(r);
        self.mf.input_mut(2).copy_from_slice(r);
        if let Some(j) = &mut self.jac {
            j.input_mut(2).copy_from_slice(r);
        }
    }

    /// `M` and `F` at `(t, x)` into the `(M, F)` evaluator's outputs.
    fn eval_mass_forcing(&mut self, t: f64, x: &[f64]) {
        self.mf.input_mut(0)[0] = t;
        self.mf.input_mut(1).copy_from_slice(x);
        self.mf.run();
    }

    /// `ẋ` at `(t, x)` into `dx` by the numeric solver; on a singular `M`, `dx` is NaN and the
    /// failure is recorded.
    fn solve_numeric(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> bool {
        self.eval_mass_forcing(t, x);
        let (m, f) = (self.mf.output(0), self.mf.output(1));
        match self.solver.solve(m, f, dx) {
            Ok(()) => true,
            Err(s) => {
                self.failure = Some((s.row, t));
                dx.fill(f64::NAN);
                false
            }
        }
    }

    /// `ẋ` at `(t, x)` into `dx` by the rhs kernel (the solve inside it); when its pivot checks
    /// fail, by the numeric solver, which reports the singular row.
    fn eval_rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> bool {
        self.rhs.input_mut(0)[0] = t;
        // x read and ẋ written in place (no copies)
        self.rhs.run_io(1, x, 0, dx);
        if self.model.rhs_checks.is_empty() || self.rhs.output(2)[0] == 1.0 {
            true
        } else {
            self.solve_numeric(t, x, dx)
        }
    }
}

impl System for ModelSystem<'_> {
    fn dim(&self) -> usize {
        self.model.n_states()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.eval_rhs(t, x, dx);
    }

    fn jacobian(&mut self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        let n = self.model.n_states();
        if self.jac.is_none() {
            return false;
        }
        let mut xdot = std::mem::take(&mut self.xdot);
        let ok = self.solve_numeric(t, x, &mut xdot);
        if let (true, Some(je)) = (ok, &mut self.jac) {
            je.input_mut(0)[0] = t;
            je.input_mut(1).copy_from_slice(x);
            je.input_mut(4).copy_from_slice(&xdot);
            je.run();
            // Column j of J solves M J[:, j] = R[:, j]; M is still in the (M, F) evaluator.
            let r = je.output(0);
            let m = self.mf.output(0);
            let (col, sol) = (&mut self.col, &mut self.sol);
            if self.solver.factor(m).is_err() {
                jac.fill(f64::NAN);
            } else {
                // M factored once for all n columns.
                for j in 0..n {
                    for i in 0..n {
                        col[i] = r[i * n + j];
                    }
                    self.solver.solve_factored(m, col, sol);
                    for i in 0..n {
                        jac[i * n + j] = sol[i];
                    }
                }
            }
        } else {
            jac.fill(f64::NAN);
        }
        self.xdot = xdot;
        true
    }

    fn enter_segment(&mut self, _index: usize, t: f64) {
        self.set_inputs(t);
    }
}

/// `sc` resolved against `model` (its defaults; `zero_inputs` for a scenario without a schedule)
/// with the options checked: the one entry of every simulator.
pub(crate) fn resolve<'s>(
    model: &'s CompiledModel,
    sc: &'s Scenario,
    zero_inputs: &'s InputSchedule,
    opts: &SimOptions,
) -> Result<Resolved<'s>, Error> {
    opts.check()?;
    Ok(sc.resolve(&model.signature(), zero_inputs)?)
}

/// The initial state of a run: made consistent with the constraints if the scenario asks for it,
/// else checked against them (`ev` evaluates the model's constraint residuals).
pub(crate) fn initial_state<'s>(
    model: &CompiledModel,
    ev: Option<&mut Evaluator>,
    rs: &mut Resolved<'s>,
    make_consistent: bool,
    tol: f64,
) -> Result<(), Error> {
    let Some(ev) = ev else {
        return Ok(());
    };
    if make_consistent {
        let x = model
            .consistent_state(&rs.x0, &rs.p, crate::InitOptions::default())
            .map_err(ScenarioError::Init)?;
        rs.x0 = std::borrow::Cow::Owned(x);
        return Ok(());
    }
    if let Some((what, index, residual)) =
        model.constraint_violation(ev, rs.t0, &rs.x0, rs.schedule.value_at(rs.t0), &rs.p, tol)
    {
        return Err(ScenarioError::Inconsistent {
            what,
            index,
            residual,
            tolerance: tol,
        }
        .into());
    }
    Ok(())
}

/// All inputs zero at all times: the schedule of a scenario that gives none.
pub(crate) fn zero_schedule(model: &CompiledModel) -> InputSchedule {
    InputSchedule::constant(vec![0.0; model.n_inputs()])
}

/// Sets the per-run fields of the integrator options `o` (kept by a simulator and reused, so
/// its `t_eval` and `tstops` buffers are too): method, tolerances, step limit, the breaks of
/// every schedule in `schedules` inside `(t0, t1)` as stop times, and the samples.
pub(crate) fn set_run_options(
    o: &mut Options,
    opts: &SimOptions,
    schedules: &[&InputSchedule],
    t0: f64,
    t1: f64,
    t_eval: Option<&[f64]>,
) {
    o.method = opts.method;
    o.rtol = opts.rtol.into();
    o.atol = opts.atol.into();
    o.max_steps = opts.max_steps;
    o.tstops.clear();
    for s in schedules {
        o.tstops
            .extend(s.breaks().iter().copied().filter(|&b| b > t0 && b < t1));
    }
    match (t_eval, &mut o.t_eval) {
        (Some(te), Some(buf)) => {
            buf.clear();
            buf.extend_from_slice(te);
        }
        (Some(te), none) => *none = Some(te.to_vec()),
        (None, te) => *te = None,
    }
    o.every_step = t_eval.is_none();
}

/// Simulates `scenario` (missing fields: the model's defaults, inputs zero). Samples at `t_eval` if
/// given, else at every accepted step. On failure, [`Error::Integration`] carries the partial
/// trajectory. For many runs of one model, keep a [`Simulator`] per thread instead.
pub fn simulate(
    model: &CompiledModel,
    scenario: &Scenario,
    opts: &SimOptions,
) -> Result<Trajectory, Error> {
    Simulator::new(model).simulate(scenario, opts)
}

/// A reusable workspace for simulating one compiled model many times on one thread: the kernels'
/// evaluators, the integrator's workspace and options, the raw solution and the outputs evaluator
/// are allocated once. With [`Simulator::simulate_into`] and a reused [`Trajectory`], a run of the
/// same shape as the last allocates nothing. Results are bit-identical to [`simulate`]'s (every
/// run starts from a reset state: parameters reload the kernels' caches, the integrator picks its
/// first step afresh).
pub struct Simulator<'a> {
    model: &'a CompiledModel,
    sys: ModelSystem<'a>,
    solver: Solver,
    options: Options,
    solution: Solution,
    zero_inputs: InputSchedule,
    outputs: Evaluator,
    /// The outputs `outputs` computes: `None` for all the model's.
    selection: Option<&'a OutputSelection>,
    with_outputs: bool,
    /// The constraint residuals' evaluator, for constrained models.
    constraints: Option<Evaluator>,
}

impl<'a> Simulator<'a> {
    /// A workspace for `model`.
    pub fn new(model: &'a CompiledModel) -> Simulator<'a> {
        let zero_inputs = zero_schedule(model);
        Simulator {
            model,
            sys: ModelSystem::new(model, &model.parameter_values, zero_inputs.clone()),
            solver: Solver::new(model.n_states()),
            options: Options::default(),
            solution: Solution::new(model.n_states()),
            zero_inputs,
            outputs: model.outputs.evaluator(),
            selection: None,
            with_outputs: true,
            constraints: model.constraint_residuals.as_ref().map(|k| k.evaluator()),
        }
    }

    /// Whether trajectories carry the named outputs (default true: all of them, undoing an
    /// earlier [`Simulator::with_output_selection`]). Sweeps whose metrics read only states skip
    /// them: one outputs-kernel call per sample saved.
    pub fn with_outputs(mut self, on: bool) -> Simulator<'a> {
        if self.selection.take().is_some() {
            self.outputs = self.model.outputs.evaluator();
        }
        self.with_outputs = on;
        self
    }

    /// Trajectories carry only the outputs of `selection` (made by
    /// [`CompiledModel::select_outputs`] for this model), evaluated by its smaller kernel.
    pub fn with_output_selection(mut self, selection: &'a OutputSelection) -> Simulator<'a> {
        self.outputs = selection.kernel().evaluator();
        self.selection = Some(selection);
        self.with_outputs = true;
        self
    }

    /// Simulates `scenario` as [`simulate`] does.
    pub fn simulate(
        &mut self,
        scenario: &Scenario,
        opts: &SimOptions,
    ) -> Result<Trajectory, Error> {
        let mut traj = Trajectory::default();
        self.simulate_into(scenario, opts, &mut traj)?;
        Ok(traj)
    }

    /// Simulates `scenario` into `out`, reusing its buffers: once `out` has held a run with as
    /// many samples, a run allocates nothing (the sweep's hot loop). On an integration failure the
    /// partial trajectory moves into [`Error::Integration`] and `out` is left empty; on a
    /// rejected scenario `out` is unchanged.
    pub fn simulate_into(
        &mut self,
        scenario: &Scenario,
        opts: &SimOptions,
        out: &mut Trajectory,
    ) -> Result<(), Error> {
        let model = self.model;
        let mut rs = resolve(model, scenario, &self.zero_inputs, opts)?;
        initial_state(
            model,
            self.constraints.as_mut(),
            &mut rs,
            scenario.make_consistent,
            opts.constraint_tol,
        )?;
        self.sys.reset(&rs.p, rs.schedule);
        set_run_options(
            &mut self.options,
            opts,
            &[rs.schedule],
            rs.t0,
            rs.t1,
            rs.t_eval,
        );
        let start = Instant::now();
        let result = self.solver.solve_into(
            &mut self.sys,
            rs.t0,
            rs.t1,
            &rs.x0,
            &self.options,
            &mut self.solution,
        );
        let integrate_s = start.elapsed().as_secs_f64();
        let failure = match result {
            Ok(()) => None,
            Err(f) => {
                self.solution = *f.solution;
                Some((f.error, f.t, f.x, self.sys.failure))
            }
        };
        let sol = &self.solution;
        refill(out, model, sol);
        out.timing.integrate_s = integrate_s;
        if self.with_outputs {
            let names = self
                .selection
                .map_or(&model.output_names[..], OutputSelection::names);
            eval_outputs(
                names,
                &mut self.outputs,
                &rs.p,
                rs.schedule,
                &out.t,
                &out.x,
                &mut out.outputs,
            );
        } else {
            out.outputs.clear();
        }
        match failure {
            None => Ok(()),
            Some((source, t, x, singular_mass)) => {
                Err(integration_error(out, source, t, x, singular_mass))
            }
        }
    }
}

/// [`Error::Integration`] taking the partial trajectory out of `out` (left empty), its failure
/// message set.
pub(crate) fn integration_error(
    out: &mut Trajectory,
    source: sinew_ode::Error,
    t: f64,
    x: Vec<f64>,
    singular_mass: Option<(usize, f64)>,
) -> Error {
    let mut partial = Box::new(std::mem::take(out));
    partial.failure = Some(failure_message(&source, t, &x, singular_mass));
    Error::Integration {
        source,
        t,
        x,
        singular_mass,
        partial,
    }
}

/// The message of a failed integration: what stopped the run (the integrator's error, or the
/// singular mass matrix that made the derivative non-finite at that very time), the last
/// accepted time and state, then, marked as such, a singular mass matrix met in the rejected
/// attempts after that time, or earlier in a step that was rejected (not what stopped the run). Numbers as [`crate::diagnose::number`] prints
/// them.
pub fn failure_message(
    error: &sinew_ode::Error,
    t: f64,
    x: &[f64],
    singular: Option<(usize, f64)>,
) -> String {
    use crate::diagnose::{number, numbers};
    let last = format!("(last accepted t = {}, x = {})", number(t), numbers(x));
    match (error, singular) {
        (sinew_ode::Error::NonFiniteDerivative { component, t: te }, Some((row, ts)))
            if ts == *te =>
        {
            format!(
                "singular mass matrix (row {row}) at t = {}: non-finite derivative in component \
                 {component} {last}",
                number(ts)
            )
        }
        (_, Some((row, ts))) if ts > t => format!(
            "{error} {last}; in the rejected attempts after it: singular mass matrix (row {row}) \
             at t = {}",
            number(ts)
        ),
        (_, Some((row, ts))) => format!(
            "{error} {last}; earlier, in a rejected step (not what stopped the run): singular \
             mass matrix (row {row}) at t = {}",
            number(ts)
        ),
        (_, None) => format!("{error} {last}"),
    }
}

/// Refills `out` (buffers reused) with the state names, sample times, work counters and state
/// rows of `sol`; no failure, zero timings, the outputs left as they are.
pub(crate) fn refill(out: &mut Trajectory, model: &CompiledModel, sol: &Solution) {
    refill_meta(out, model, sol);
    shape_rows(&mut out.x, sol.len(), sol.n);
    for (row, s) in out.x.iter_mut().zip(sol.states()) {
        row.copy_from_slice(s);
    }
}

/// [`refill`] for both runs of a paired solution `sol`, whose states interleave the two
/// (`[a_1, b_1, a_2, b_2, …]`): one pass over the rows writes both trajectories' rows.
pub(crate) fn refill_pair(out: [&mut Trajectory; 2], model: &CompiledModel, sol: &Solution) {
    let [a, b] = out;
    for o in [&mut *a, &mut *b] {
        refill_meta(o, model, sol);
        shape_rows(&mut o.x, sol.len(), sol.n / 2);
    }
    for ((ra, rb), s) in a.x.iter_mut().zip(b.x.iter_mut()).zip(sol.states()) {
        let pairs = s.as_chunks::<2>().0;
        for ((p, x), y) in pairs.iter().zip(ra.iter_mut()).zip(rb.iter_mut()) {
            *x = p[0];
            *y = p[1];
        }
    }
}

/// The state names, sample times and work counters of `sol` into `out`; no failure, zero
/// timings.
fn refill_meta(out: &mut Trajectory, model: &CompiledModel, sol: &Solution) {
    out.state_names.clone_from(&model.state_names);
    out.t.clone_from(&sol.t);
    out.stats = sol.stats;
    out.failure = None;
    out.timing = Timing::default();
}

/// Makes `x` `rows` rows of `n` elements, reusing the rows already there (their contents are
/// then overwritten by the caller). Writing rows in place, rather than clearing and extending
/// them element by element, took the copy of a 301-sample, 10-state trajectory from ~85 to
/// ~35 instructions per row (callgrind).
fn shape_rows(x: &mut Vec<Vec<f64>>, rows: usize, n: usize) {
    x.truncate(rows);
    for r in x.iter_mut() {
        r.resize(n, 0.0);
    }
    x.resize_with(rows, || vec![0.0; n]);
}

/// Resizes `outputs` to the named outputs `names`, each column empty (names and column buffers
/// reused).
pub(crate) fn reset_columns(names: &[String], outputs: &mut Vec<(String, Vec<f64>)>) {
    outputs.truncate(names.len());
    for (slot, name) in outputs.iter_mut().zip(names) {
        slot.0.clone_from(name);
        slot.1.clear();
    }
    let have = outputs.len();
    outputs.extend(names[have..].iter().map(|n| (n.clone(), Vec::new())));
}

/// Every named output at every sample, into `out` (buffers reused).
pub(crate) fn eval_outputs(
    names: &[String],
    ev: &mut Evaluator,
    p: &[f64],
    schedule: &InputSchedule,
    t: &[f64],
    x: &[Vec<f64>],
    out: &mut Vec<(String, Vec<f64>)>,
) {
    if ev.input(3) != p {
        ev.input_mut(3).copy_from_slice(p);
    }
    reset_columns(names, out);
    for (ts, xs) in t.iter().zip(x) {
        ev.input_mut(0)[0] = *ts;
        ev.input_mut(1).copy_from_slice(xs);
        ev.input_mut(2).copy_from_slice(schedule.value_at(*ts));
        ev.run();
        for ((_, c), v) in out.iter_mut().zip(ev.output(0)) {
            c.push(*v);
        }
    }
}

#[cfg(test)]
mod failure_message_tests {
    use super::failure_message;
    use sinew_ode::Error as OdeError;

    /// The case: a singular `M` met at a time before the last accepted step (in a step
    /// that was then rejected) is not what stopped the run: the step-size failure leads, with the
    /// last accepted time and state, and the singular matrix follows, marked as earlier.
    #[test]
    fn what_stopped_the_run_leads() {
        let e = OdeError::StepSizeTooSmall {
            t: 4.127296149802022,
            h: 9.06e-15,
        };
        let m = failure_message(
            &e,
            4.127296149802022,
            &[1e308, -0.5],
            Some((8, 4.12729614857032)),
        );
        assert_eq!(
            m,
            "step size 9.06e-15 too small at t = 4.127296149802022 (last accepted t = \
             4.127296149802022, x = [1e308, -0.5]); earlier, in a rejected step (not what \
             stopped the run): singular mass matrix (row 8) at t = 4.12729614857032"
        );
        // Met in the attempts after the last accepted step: reported as such.
        let m = failure_message(&e, 1.0, &[2.0], Some((0, 1.5)));
        assert!(
            m.ends_with(
                "; in the rejected attempts after it: singular mass matrix (row 0) at t = 1.5"
            ),
            "{m}"
        );
        // The singular matrix that made the derivative non-finite at that time is the cause.
        let e = OdeError::NonFiniteDerivative {
            component: 0,
            t: 0.25,
        };
        let m = failure_message(&e, 0.0, &[1.0], Some((0, 0.25)));
        assert_eq!(
            m,
            "singular mass matrix (row 0) at t = 0.25: non-finite derivative in component 0 \
             (last accepted t = 0, x = [1])"
        );
        let m = failure_message(&e, 0.0, &[1.0], None);
        assert_eq!(
            m,
            "non-finite derivative in component 0 at t = 0.25 (last accepted t = 0, x = [1])"
        );
    }
}
