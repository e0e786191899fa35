//! The driver: input checks, segments from `tstops`, output by dense
//! output, events, statistics and failure reports. Also the reusable
//! [`Solver`] workspace and the [`solve`] entry point.

use crate::bdf::Bdf;
use crate::dop853::{Dop853, Dop853Stages};
use crate::dopri5::Dopri5;
use crate::error::{Error, Failure};
use crate::events::{crosses, locate};
use crate::options::{Method, Options, ToleranceMode};
use crate::radau5::Radau5;
use crate::reverse::{Reversed, reversed_options, unreverse_failure, unreverse_solution};
use crate::rk54::Rk54;
use crate::rodas::Rodas5P;
use crate::solution::{EventRecord, Solution, Status};
use crate::stepper::{Ctx, Stepper};
use crate::system::{MassKind, System};
use crate::tsit5::Tsit5;

/// Driver scratch, allocated once per [`Solver`].
#[derive(Debug, Default)]
struct Scratch {
    rtol: Vec<f64>,
    atol: Vec<f64>,
    buf: Vec<f64>,
    start: Vec<f64>,
    bounds: Vec<f64>,
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    hits: Vec<(f64, usize)>,
}

/// A reusable integrator workspace for systems of dimension `n`.
///
/// Each method's buffers are allocated on its first use and reused by
/// every later [`Solver::solve`] (parameter sweeps allocate only their
/// output, and nothing at all with [`Solver::solve_into`] and a reused
/// [`Solution`]). No allocation happens per step except the growth of the
/// output vectors.
#[derive(Debug)]
pub struct Solver {
    n: usize,
    scratch: Scratch,
    dopri5: Option<Box<Dopri5>>,
    tsit5: Option<Box<Tsit5>>,
    dop853: Option<Box<Dop853>>,
    radau5: Option<Box<Radau5>>,
    rodas: Option<Box<Rodas5P>>,
    bdf: Option<Box<Bdf>>,
}

/// Integrate `M(t,x) x' = f(t,x)` from `(t0, x0)` to `t1 != t0` (forward
/// or backward) with a fresh [`Solver`] (see [`Solver::solve`]).
pub fn solve<S: System + ?Sized>(
    sys: &mut S,
    t0: f64,
    t1: f64,
    x0: &[f64],
    options: &Options,
) -> Result<Solution, Failure> {
    Solver::new(sys.dim()).solve(sys, t0, t1, x0, options)
}

impl Solver {
    /// A workspace for systems of dimension `n`.
    pub fn new(n: usize) -> Self {
        let scratch = Scratch {
            rtol: vec![0.0; n],
            atol: vec![0.0; n],
            buf: vec![0.0; n],
            start: vec![0.0; n],
            ..Scratch::default()
        };
        Self {
            n,
            scratch,
            dopri5: None,
            tsit5: None,
            dop853: None,
            radau5: None,
            rodas: None,
            bdf: None,
        }
    }

    /// The dimension this workspace was made for.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Integrate `M(t,x) x' = f(t,x)` from `(t0, x0)` to `t1 != t0`.
    ///
    /// `t1 < t0` integrates backward (by reversing time, see the crate
    /// docs); `t_eval` must then be decreasing and the output times are
    /// decreasing.
    ///
    /// On failure the [`Failure`] carries the error, the last accepted time
    /// and state and the output computed up to there.
    pub fn solve<S: System + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        x0: &[f64],
        options: &Options,
    ) -> Result<Solution, Failure> {
        self.solve_recycling(sys, t0, t1, x0, options, Solution::new(self.n))
    }

    /// [`Solver::solve`] writing into `out`, whose buffers are reused: a forward solve on a warm
    /// solver allocates nothing when `out` already has room for the output (a sweep keeps one
    /// `Solution` per thread). On failure the partial output moves into the [`Failure`] and
    /// `out` is left empty.
    pub fn solve_into<S: System + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        x0: &[f64],
        options: &Options,
        out: &mut Solution,
    ) -> Result<(), Failure> {
        let recycled = std::mem::take(out);
        *out = self.solve_recycling(sys, t0, t1, x0, options, recycled)?;
        Ok(())
    }

    /// [`Solver::solve`] recording into `sol`'s buffers (cleared first).
    fn solve_recycling<S: System + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        x0: &[f64],
        options: &Options,
        mut sol: Solution,
    ) -> Result<Solution, Failure> {
        sol.reset(self.n);
        if t1 < t0 {
            let ro = reversed_options(options);
            return match self.solve_forward(&mut Reversed(sys), -t0, -t1, x0, &ro, sol) {
                Ok(mut sol) => {
                    unreverse_solution(&mut sol);
                    Ok(sol)
                }
                Err(f) => Err(unreverse_failure(f)),
            };
        }
        self.solve_forward(sys, t0, t1, x0, options, sol)
    }

    /// [`Solver::solve`] for `t1 > t0` (and the input checks).
    fn solve_forward<S: System + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        x0: &[f64],
        options: &Options,
        mut sol: Solution,
    ) -> Result<Solution, Failure> {
        let n = self.n;
        if let Err(what) = self.check(sys, t0, t1, x0, options) {
            sol.status = Status::Failed;
            return Err(Failure {
                error: Error::BadInput { what },
                t: t0,
                x: x0.to_vec(),
                solution: Box::new(sol),
            });
        }
        let sc = &mut self.scratch;
        match options.method {
            Method::Dopri5 => {
                let st = self
                    .dopri5
                    .get_or_insert_with(|| Box::new(Dopri5::new(Rk54::new(n))));
                run(&mut **st, sc, sys, t0, t1, x0, options, sol)
            }
            Method::Tsit5 => {
                let st = self
                    .tsit5
                    .get_or_insert_with(|| Box::new(Tsit5::new(Rk54::new(n))));
                run(&mut **st, sc, sys, t0, t1, x0, options, sol)
            }
            Method::Dop853 => {
                let st = self
                    .dop853
                    .get_or_insert_with(|| Box::new(Dop853::new(Dop853Stages::new(n))));
                run(&mut **st, sc, sys, t0, t1, x0, options, sol)
            }
            Method::Radau5 => {
                let st = self.radau5.get_or_insert_with(|| Box::new(Radau5::new(n)));
                run(&mut **st, sc, sys, t0, t1, x0, options, sol)
            }
            Method::Rodas5P => {
                let st = self.rodas.get_or_insert_with(|| Box::new(Rodas5P::new(n)));
                run(&mut **st, sc, sys, t0, t1, x0, options, sol)
            }
            Method::Bdf => {
                let st = self.bdf.get_or_insert_with(|| Box::new(Bdf::new(n)));
                run(&mut **st, sc, sys, t0, t1, x0, options, sol)
            }
        }
    }

    fn check<S: System + ?Sized>(
        &mut self,
        sys: &S,
        t0: f64,
        t1: f64,
        x0: &[f64],
        o: &Options,
    ) -> Result<(), String> {
        let n = self.n;
        if sys.dim() != n {
            return Err(format!(
                "system dimension {} != solver dimension {n}",
                sys.dim()
            ));
        }
        if x0.len() != n {
            return Err(format!("x0 has {} components, system has {n}", x0.len()));
        }
        if !t0.is_finite() || !t1.is_finite() || t1 == t0 {
            return Err(format!("need finite t0 != t1, got t0 = {t0}, t1 = {t1}"));
        }
        if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
            return Err(format!("x0[{i}] is not finite"));
        }
        o.rtol.expand("rtol", &mut self.scratch.rtol)?;
        o.atol.expand("atol", &mut self.scratch.atol)?;
        if self
            .scratch
            .rtol
            .iter()
            .zip(&self.scratch.atol)
            .any(|(r, a)| *r == 0.0 && *a == 0.0)
        {
            return Err("rtol and atol are both zero for some component".into());
        }
        let rtol_min = self
            .scratch
            .rtol
            .iter()
            .copied()
            .filter(|r| *r > 0.0)
            .fold(f64::INFINITY, f64::min);
        let factor = o.tolerance_mode.factor_at(o.method, rtol_min);
        for (r, a) in self.scratch.rtol.iter_mut().zip(&mut self.scratch.atol) {
            *r *= factor;
            *a *= factor;
        }
        if let Some(h0) = o.h0
            && !(h0 > 0.0 && h0.is_finite())
        {
            return Err(format!("h0 must be positive and finite, got {h0}"));
        }
        if o.h_max.is_nan() || o.h_max <= 0.0 {
            return Err(format!("h_max must be positive, got {}", o.h_max));
        }
        if let Some(te) = &o.t_eval {
            if let Some(i) = te.iter().position(|t| !(t0..=t1).contains(t)) {
                return Err(format!("t_eval[{i}] is outside the time span"));
            }
            if te.windows(2).any(|w| w[1] < w[0]) {
                return Err("t_eval must be sorted in the direction of integration".into());
            }
        }
        if o.tstops.iter().any(|t| t.is_nan()) {
            return Err("tstops contains NaN".into());
        }
        let g = o.norm_groups;
        if g == 0 || !n.is_multiple_of(g) {
            return Err(format!(
                "norm_groups = {g} must be at least 1 and divide the dimension {n}"
            ));
        }
        if g > 1 && o.method.is_implicit() {
            return Err(format!(
                "norm_groups = {g}: only the explicit methods treat interleaved systems \
                 separately, not {:?}",
                o.method
            ));
        }
        if !o.method.is_implicit() && sys.mass_kind() != MassKind::Identity {
            return Err(format!(
                "{:?} is explicit and needs an identity mass matrix",
                o.method
            ));
        }
        Ok(())
    }
}

/// An accepted step shorter than `STALL_RATIO |t|` is short: it moves `t` by
/// about 4500 ulps, so that its own time label is rounded at the 2e-4 level.
const STALL_RATIO: f64 = 1e-12;
/// [`STALL_STEPS`] short steps in a row end the integration
/// ([`Error::Stalled`]): together they advance `t` by less than `1e-9 |t|`.
const STALL_STEPS: usize = 1000;

fn fail<M: Stepper>(st: &M, mut sol: Solution, ctx: &Ctx<'_>, error: Error) -> Failure {
    sol.stats = ctx.stats;
    sol.status = Status::Failed;
    Failure {
        error,
        t: st.t(),
        x: st.x().to_vec(),
        solution: Box::new(sol),
    }
}

#[allow(clippy::too_many_arguments)]
fn run<S: System + ?Sized, M: Stepper>(
    st: &mut M,
    sc: &mut Scratch,
    sys: &mut S,
    t0: f64,
    t1: f64,
    x0: &[f64],
    o: &Options,
    mut sol: Solution,
) -> Result<Solution, Failure> {
    let n = x0.len();
    let mut ctx = Ctx {
        rtol: &sc.rtol,
        atol: &sc.atol,
        hairer_radau: o.tolerance_mode == ToleranceMode::Hairer,
        h0: o.h0,
        h_max: o.h_max,
        max_steps: o.max_steps,
        nsteps: 0,
        stats: Default::default(),
        need_dense: o.t_eval.is_some() || !o.events.is_empty(),
        has_events: !o.events.is_empty(),
        next_output: f64::INFINITY,
        norm_groups: o.norm_groups,
        error_fails: 0,
        newton_fails: 0,
    };
    let mut short_steps = 0usize;
    // With output times the output's size is known (plus the steps if also requested): one
    // allocation each instead of regrowing while integrating (none for a recycled solution).
    if let Some(te) = &o.t_eval
        && !o.every_step
    {
        sol.t.reserve_exact(te.len());
        sol.x.reserve_exact(te.len() * n);
    }
    let record_steps = o.t_eval.is_none() || o.every_step;
    let t_eval = o.t_eval.as_deref().unwrap_or(&[]);
    let mut ie = 0;

    sc.bounds.clear();
    sc.bounds.push(t0);
    sc.bounds
        .extend(o.tstops.iter().copied().filter(|&t| t > t0 && t < t1));
    sc.bounds.sort_by(f64::total_cmp);
    sc.bounds.dedup();
    sc.bounds.push(t1);

    while ie < t_eval.len() && t_eval[ie] <= t0 {
        sol.push(t0, x0);
        ie += 1;
    }
    if record_steps {
        sol.push(t0, x0);
    }
    let ne = o.events.len();
    sc.g_old.clear();
    sc.g_old
        .extend(o.events.iter().map(|e| e.function.value(t0, x0)));
    sc.g_new.clear();
    sc.g_new.resize(ne, 0.0);
    sc.start.copy_from_slice(x0);

    for seg in 0..sc.bounds.len() - 1 {
        let (ta, tb) = (sc.bounds[seg], sc.bounds[seg + 1]);
        sys.enter_segment(seg, ta);
        if seg > 0 {
            sc.start.copy_from_slice(st.x());
        }
        if let Err(e) = st.begin(&mut ctx, sys, ta, &sc.start, tb, seg) {
            return Err(fail(st, sol, &ctx, e));
        }
        while st.t() < tb {
            ctx.next_output = t_eval.get(ie).copied().unwrap_or(f64::INFINITY);
            if let Err(e) = st.step(&mut ctx, sys, tb) {
                return Err(fail(st, sol, &ctx, e));
            }
            ctx.stats.naccept += 1;
            ctx.accepted();
            let (ts, te) = (st.t_old(), st.t());
            if te - ts < STALL_RATIO * te.abs().max(ts.abs()) {
                short_steps += 1;
                if short_steps >= STALL_STEPS {
                    let e = Error::Stalled {
                        t: te,
                        h: te - ts,
                        steps: short_steps,
                        ratio: STALL_RATIO,
                    };
                    return Err(fail(st, sol, &ctx, e));
                }
            } else {
                short_steps = 0;
            }
            let mut t_stop = te;
            let mut terminal = None;
            if ne > 0 {
                sc.hits.clear();
                for (k, ev) in o.events.iter().enumerate() {
                    let g = ev.function.value(te, st.x());
                    sc.g_new[k] = g;
                    if crosses(ev.direction, sc.g_old[k], g) {
                        let tr = locate(&*st, ev, ts, sc.g_old[k], te, g, &mut sc.buf);
                        sc.hits.push((tr, k));
                    }
                }
                sc.hits.sort_by(|a, b| a.0.total_cmp(&b.0));
                for &(tr, k) in &sc.hits {
                    if tr == te {
                        sc.buf.copy_from_slice(st.x());
                    } else {
                        st.interpolate(tr, &mut sc.buf);
                    }
                    sol.events.push(EventRecord {
                        index: k,
                        t: tr,
                        x: sc.buf.clone(),
                    });
                    if o.events[k].terminal {
                        terminal = Some(k);
                        t_stop = tr;
                        break;
                    }
                }
                std::mem::swap(&mut sc.g_old, &mut sc.g_new);
            }
            while ie < t_eval.len() && t_eval[ie] <= t_stop {
                let t = t_eval[ie];
                if t == te {
                    sol.push(t, st.x());
                } else {
                    st.interpolate(t, &mut sc.buf);
                    sol.push(t, &sc.buf);
                }
                ie += 1;
            }
            if let Some(event) = terminal {
                if record_steps {
                    if t_stop == te {
                        sol.push(te, st.x());
                    } else {
                        st.interpolate(t_stop, &mut sc.buf);
                        sol.push(t_stop, &sc.buf);
                    }
                }
                sol.stats = ctx.stats;
                sol.status = Status::Terminated { event };
                return Ok(sol);
            }
            if record_steps {
                sol.push(te, st.x());
            }
        }
    }
    sol.stats = ctx.stats;
    sol.status = Status::Success;
    Ok(sol)
}
