//! "No allocation per step": a counting global allocator shows that a
//! solve with a reused [`Solver`] allocates the same number of times
//! whether it takes tens or thousands of steps (only the output, which is
//! the same here, allocates).

mod common;
use common::*;
use sinew_ode::{
    Event, FnSystem, MassKind, Method, Options, Solution, Solver, System, ToleranceMode,
};

// dhat's allocator counts every allocation (without unsafe code here).
#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Heap blocks allocated while `f` runs.
fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = dhat::HeapStats::get().total_blocks;
    f();
    dhat::HeapStats::get().total_blocks - before
}

/// Allocations of one solve of `sys` from 0 to `t1` with output at `t1`
/// only, on a warm solver; also returns the number of steps.
fn count<S: System>(
    solver: &mut Solver,
    sys: &mut S,
    x0: &[f64],
    o: &Options,
    t1: f64,
) -> (u64, usize) {
    let mut steps = 0;
    let o = o.clone().t_eval(vec![t1]);
    let n = allocations_during(|| {
        let sol = solver.solve(sys, 0.0, t1, x0, &o).unwrap();
        steps = sol.stats.naccept;
    });
    (n, steps)
}

#[test]
fn no_allocation_per_step() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for m in Method::ALL {
        // Explicit methods only over the non-stiff start of HIRES.
        let (short, long) = if m.is_implicit() {
            (1.0, HIRES_T1)
        } else {
            (0.05, 1.0)
        };
        let o = Options::new(m)
            .rtol(1e-8)
            .atol(1e-12)
            .tolerance_mode(ToleranceMode::Local)
            .event(Event::new(|_t: f64, x: &[f64]| x[0] - 10.0));
        let mut solver = Solver::new(Hires.dim());
        // Warm up: the method's workspace is allocated on first use. The
        // event function (never triggered) runs the event path every step.
        count(&mut solver, &mut Hires, &HIRES_Y0, &o, short);
        let (a_short, s_short) = count(&mut solver, &mut Hires, &HIRES_Y0, &o, short);
        let (a_long, s_long) = count(&mut solver, &mut Hires, &HIRES_Y0, &o, long);
        println!("{m:?}: {a_short} allocations / {s_short} steps, {a_long} / {s_long}");
        assert!(s_long > 2 * s_short, "{m:?}: spans must differ in steps");
        assert_eq!(a_short, a_long, "{m:?}: allocation count grows with steps");
        // Backward (a decaying oscillator run back in time): the reversed
        // options are built once per solve, nothing per step.
        let mut osc = FnSystem::new(2, |_t, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -x[0] - 0.1 * x[1];
        });
        let mut solver = Solver::new(2);
        count(&mut solver, &mut osc, &[1.0, 0.0], &o, -1.0);
        let (b_short, s_short) = count(&mut solver, &mut osc, &[1.0, 0.0], &o, -1.0);
        let (b_long, s_long) = count(&mut solver, &mut osc, &[1.0, 0.0], &o, -20.0);
        assert!(s_long > 2 * s_short, "{m:?}: backward spans must differ");
        assert_eq!(b_short, b_long, "{m:?} backward");
    }
    state_dependent_mass_case();
    solve_into_case();
}

/// Called from [`no_allocation_per_step`]: with [`Solver::solve_into`] and a reused
/// [`Solution`], a warm forward solve allocates nothing at all, whatever its number of steps
/// and samples (the buffers keep the largest run's capacity), for every method.
fn solve_into_case() {
    for m in Method::ALL {
        let t1 = if m.is_implicit() { HIRES_T1 } else { 1.0 };
        let o = Options::new(m)
            .rtol(1e-8)
            .atol(1e-12)
            .t_eval((0..=50).map(|k| t1 * f64::from(k) / 50.0).collect());
        let mut solver = Solver::new(Hires.dim());
        let mut out = Solution::new(Hires.dim());
        solver
            .solve_into(&mut Hires, 0.0, t1, &HIRES_Y0, &o, &mut out)
            .unwrap();
        let steps = out.stats.naccept;
        let short = o.clone().t_eval(vec![0.0, 0.25 * t1, 0.5 * t1]);
        let mut t_end = 0.0;
        let n = allocations_during(|| {
            solver
                .solve_into(&mut Hires, 0.0, t1, &HIRES_Y0, &o, &mut out)
                .unwrap();
            solver
                .solve_into(&mut Hires, 0.0, 0.5 * t1, &HIRES_Y0, &short, &mut out)
                .unwrap();
            t_end = out.last_time().unwrap();
        });
        println!("{m:?} solve_into: {n} allocations in two warm solves ({steps} steps)");
        assert_eq!(n, 0, "{m:?}: a warm solve_into allocates");
        assert_eq!(out.len(), 3, "{m:?}: the short run's samples");
        assert_eq!(t_end, 0.5 * t1);
    }
}

/// A decaying oscillator `x' = A x` written as `M(x) x' = M(x) A x` with a
/// state-dependent `M` and no exact `d(M v)/dx` (the finite-difference path).
struct OscillatorStateMass;
impl OscillatorStateMass {
    fn m(x: &[f64]) -> [f64; 4] {
        [1.0 + x[0] * x[0], 0.5 * x[1], 0.3 * x[0], 2.0 + x[1].sin()]
    }
}
impl System for OscillatorStateMass {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], f: &mut [f64]) {
        let m = Self::m(x);
        let v = [x[1], -x[0] - 0.1 * x[1]];
        f[0] = m[0] * v[0] + m[1] * v[1];
        f[1] = m[2] * v[0] + m[3] * v[1];
    }
    fn mass_kind(&self) -> MassKind {
        MassKind::StateDependent
    }
    fn mass(&mut self, _t: f64, x: &[f64], m: &mut [f64]) {
        m.copy_from_slice(&Self::m(x));
    }
}

/// Called from [`no_allocation_per_step`] (one dhat profiler at a time).
fn state_dependent_mass_case() {
    for m in [Method::Radau5, Method::Rodas5P, Method::Bdf] {
        let o = Options::new(m).rtol(1e-8).atol(1e-12);
        let mut solver = Solver::new(2);
        let x0 = [1.0, 0.0];
        count(&mut solver, &mut OscillatorStateMass, &x0, &o, 1.0);
        let (a_short, s_short) = count(&mut solver, &mut OscillatorStateMass, &x0, &o, 1.0);
        let (a_long, s_long) = count(&mut solver, &mut OscillatorStateMass, &x0, &o, 20.0);
        println!("{m:?} M(x): {a_short} allocations / {s_short} steps, {a_long} / {s_long}");
        assert!(s_long > 2 * s_short, "{m:?}: spans must differ in steps");
        assert_eq!(a_short, a_long, "{m:?}: allocation count grows with steps");
    }
}
