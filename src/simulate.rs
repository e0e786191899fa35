//! Simulation: a compiled model, a scenario and solver options in; a trajectory out.
//!
//! The integrator sees the explicit system `ẋ = M⁻¹F` (one kernel call: the solve is unrolled in
//! the rhs kernel, with the planned numeric solve of [`MassSolver`] as the fallback) with
//! the exact Jacobian `M⁻¹ ∂(F − M v)/∂x |_{v = ẋ}` from the Jacobian kernel. Piecewise-constant
//! inputs switch exactly at their breaks: the breaks are the integrator's stop times and the inputs
//! change when it enters a segment, so no step straddles a discontinuity.

use std::time::Instant;

use sinew_jit::Evaluator;
use sinew_ode::{Method, Options, Solver, System};

use crate::compile::CompiledModel;
use crate::error::Error;
use crate::import::{InputSchedule, Scenario};
use crate::linsolve::MassSolver;
use crate::trajectory::Trajectory;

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
    /// The first failure seen inside `rhs` (a singular `M`), with its time.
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
        sys.reset(p, schedule);
        sys
    }

    /// Makes the system ready for a new run at parameters `p` with inputs `schedule` (the kernels
    /// recompute their parameter caches only if `p` changed).
    pub fn reset(&mut self, p: &[f64], schedule: InputSchedule) {
        let r0 = schedule.value_at(f64::NEG_INFINITY).to_vec();
        self.schedule = schedule;
        let evs = [Some(&mut self.rhs), Some(&mut self.mf), self.jac.as_mut()];
        for e in evs.into_iter().flatten() {
            if e.input(3) != p {
                e.input_mut(3).copy_from_slice(p);
            }
            e.input_mut(2).copy_from_slice(&r0);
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
                self.failure.get_or_insert((s.row, t));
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
        let checks = self.model.rhs_checks;
        if checks.is_empty() || checks.pass(self.rhs.output(1)) {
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
            for j in 0..n {
                for i in 0..n {
                    col[i] = r[i * n + j];
                }
                if self.solver.solve(m, col, sol).is_err() {
                    jac.fill(f64::NAN);
                    break;
                }
                for i in 0..n {
                    jac[i * n + j] = sol[i];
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

/// The values a scenario resolves to against a model's defaults.
pub(crate) struct Resolved {
    pub(crate) t0: f64,
    pub(crate) t1: f64,
    pub(crate) x0: Vec<f64>,
    pub(crate) p: Vec<f64>,
    pub(crate) schedule: InputSchedule,
    pub(crate) t_eval: Option<Vec<f64>>,
}

fn check_vec(what: &str, v: &[f64], n: usize) -> Result<(), Error> {
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(Error::Shape {
            what: what.into(),
            expected: n,
            got: v.len(),
        });
    }
    Ok(())
}

pub(crate) fn resolve(model: &CompiledModel, sc: &Scenario) -> Result<Resolved, Error> {
    let [t0, t1] = sc
        .t_span
        .ok_or_else(|| Error::Scenario("no t_span (give one in the scenario or --t-end)".into()))?;
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(Error::Scenario(format!(
            "t_span [{t0}, {t1}] must be finite and increasing"
        )));
    }
    let x0 = sc
        .initial_state
        .clone()
        .unwrap_or_else(|| model.initial_state.clone());
    let p = sc
        .parameter_values
        .clone()
        .unwrap_or_else(|| model.parameter_values.clone());
    // A non-finite entry is named (index and state or parameter) before the length check.
    for (what, v, names) in [
        ("initial_state", &x0, &model.state_names),
        ("parameter_values", &p, &model.parameter_names),
    ] {
        if let Some(i) = v.iter().position(|x| !x.is_finite())
            && v.len() == names.len()
        {
            return Err(Error::Scenario(format!(
                "{what}[{i}] (`{}`) = {} is not finite",
                names[i], v[i]
            )));
        }
    }
    check_vec("initial_state", &x0, model.n_states())?;
    check_vec("parameter_values", &p, model.n_parameters())?;
    let schedule = sc
        .input_schedule
        .clone()
        .unwrap_or_else(|| InputSchedule::constant(vec![0.0; model.n_inputs()]));
    schedule.validate(model.n_inputs(), "input_schedule")?;
    if let Some(te) = &sc.t_eval
        && (te.iter().any(|&t| !(t >= t0 && t <= t1)) || te.windows(2).any(|w| w[1] < w[0]))
    {
        return Err(Error::Scenario(
            "t_eval must be nondecreasing and inside t_span".into(),
        ));
    }
    Ok(Resolved {
        t0,
        t1,
        x0,
        p,
        schedule,
        t_eval: sc.t_eval.clone(),
    })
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
/// evaluators, the integrator's workspace and the outputs evaluator are allocated once, so a run
/// allocates only its resolved scenario and its trajectory. Results are bit-identical to [`simulate`]'s (every run starts
/// from a reset state: parameters reload the kernels' caches, the integrator picks its first step
/// afresh).
pub struct Simulator<'a> {
    model: &'a CompiledModel,
    sys: ModelSystem<'a>,
    solver: Solver,
    outputs: Evaluator,
    with_outputs: bool,
}

impl<'a> Simulator<'a> {
    /// A workspace for `model`.
    pub fn new(model: &'a CompiledModel) -> Simulator<'a> {
        let schedule = InputSchedule::constant(vec![0.0; model.n_inputs()]);
        Simulator {
            model,
            sys: ModelSystem::new(model, &model.parameter_values, schedule),
            solver: Solver::new(model.n_states()),
            outputs: model.outputs.evaluator(),
            with_outputs: true,
        }
    }

    /// Whether trajectories carry the named outputs (default true). Sweeps whose metrics read only
    /// states skip them: one outputs-kernel call per sample saved.
    pub fn with_outputs(mut self, on: bool) -> Simulator<'a> {
        self.with_outputs = on;
        self
    }

    /// Simulates `scenario` as [`simulate`] does.
    pub fn simulate(
        &mut self,
        scenario: &Scenario,
        opts: &SimOptions,
    ) -> Result<Trajectory, Error> {
        let rs = resolve(self.model, scenario)?;
        let model = self.model;
        self.sys.reset(&rs.p, rs.schedule.clone());
        let mut options = Options::new(opts.method)
            .rtol(opts.rtol)
            .atol(opts.atol)
            .max_steps(opts.max_steps)
            .tstops(stops_within(&rs.schedule, rs.t0, rs.t1));
        options = match &rs.t_eval {
            Some(te) => options.t_eval(te.clone()),
            None => options.every_step(true),
        };
        let start = Instant::now();
        let result = self
            .solver
            .solve(&mut self.sys, rs.t0, rs.t1, &rs.x0, &options);
        let integrate_s = start.elapsed().as_secs_f64();
        let (solution, failure) = match result {
            Ok(s) => (s, None),
            Err(f) => {
                let msg = match self.sys.failure {
                    Some((row, t)) => format!(
                        "singular mass matrix (row {row}) at t = {t}; integrator: {} (last accepted t = {}, x = {:?})",
                        f.error, f.t, f.x
                    ),
                    None => format!("{} (last accepted t = {}, x = {:?})", f.error, f.t, f.x),
                };
                (*f.solution, Some(msg))
            }
        };
        let mut traj = Trajectory {
            state_names: model.state_names.clone(),
            x: solution.states().map(<[f64]>::to_vec).collect(),
            t: solution.t,
            outputs: Vec::new(),
            stats: solution.stats,
            failure,
            timing: Default::default(),
        };
        traj.timing.integrate_s = integrate_s;
        if self.with_outputs {
            traj.outputs = eval_outputs(
                model,
                &mut self.outputs,
                &rs.p,
                &rs.schedule,
                &traj.t,
                &traj.x,
            );
        }
        match traj.failure.clone() {
            None => Ok(traj),
            Some(message) => Err(Error::Integration {
                message,
                partial: Box::new(traj),
            }),
        }
    }
}

/// The breaks strictly inside `(t0, t1)`.
pub(crate) fn stops_within(s: &InputSchedule, t0: f64, t1: f64) -> Vec<f64> {
    s.breaks
        .iter()
        .copied()
        .filter(|&b| b > t0 && b < t1)
        .collect()
}

/// Every named output at every sample.
pub(crate) fn eval_outputs(
    model: &CompiledModel,
    ev: &mut Evaluator,
    p: &[f64],
    schedule: &InputSchedule,
    t: &[f64],
    x: &[Vec<f64>],
) -> Vec<(String, Vec<f64>)> {
    if ev.input(3) != p {
        ev.input_mut(3).copy_from_slice(p);
    }
    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(t.len()); model.output_names.len()];
    for (ts, xs) in t.iter().zip(x) {
        ev.input_mut(0)[0] = *ts;
        ev.input_mut(1).copy_from_slice(xs);
        ev.input_mut(2).copy_from_slice(schedule.value_at(*ts));
        ev.run();
        for (c, v) in cols.iter_mut().zip(ev.output(0)) {
            c.push(*v);
        }
    }
    model.output_names.iter().cloned().zip(cols).collect()
}
