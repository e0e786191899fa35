//! Driver behaviour for every method: tstops and segments, t_eval, events,
//! failures.

use sinew_ode::{
    Direction, Error, Event, FnSystem, Method, Options, Solver, Status, System, solve,
};

const METHODS: [Method; 6] = Method::ALL;

/// x' = -x + u(t), u piecewise constant switching at 0.5 and 1.5, set only
/// in `enter_segment`. Records every rhs time to check segment discipline.
struct Switched {
    seg: usize,
    bounds: [f64; 4],
    violations: usize,
    entered: Vec<(usize, f64)>,
}
const U: [f64; 3] = [1.0, -2.0, 3.0];
impl System for Switched {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let (a, b) = (self.bounds[self.seg], self.bounds[self.seg + 1]);
        if t < a || t > b {
            self.violations += 1;
        }
        dx[0] = -x[0] + U[self.seg];
    }
    fn jacobian(&mut self, _t: f64, _x: &[f64], jac: &mut [f64]) -> bool {
        jac[0] = -1.0;
        true
    }
    fn enter_segment(&mut self, index: usize, t: f64) {
        self.seg = index;
        self.entered.push((index, t));
    }
}

fn switched_exact(t: f64) -> f64 {
    // x(0) = 0; x = u + (x_a - u) e^{-(t - a)} on each segment.
    let mut x = 0.0;
    let bounds = [0.0, 0.5, 1.5, 2.0];
    for s in 0..3 {
        let (a, b) = (bounds[s], bounds[s + 1]);
        let te = t.min(b);
        x = U[s] + (x - U[s]) * (-(te - a)).exp();
        if t <= b {
            break;
        }
    }
    x
}

#[test]
fn tstops_land_exactly_and_segments_see_their_inputs() {
    for m in METHODS {
        let mut sys = Switched {
            seg: 0,
            bounds: [0.0, 0.5, 1.5, 2.0],
            violations: 0,
            entered: vec![],
        };
        let rtol = 1e-8;
        let o = Options::new(m)
            .rtol(rtol)
            .atol(1e-10)
            .tstops(vec![1.5, 0.5, 7.0]);
        let sol = solve(&mut sys, 0.0, 2.0, &[0.0], &o).unwrap();
        assert_eq!(sys.violations, 0, "{m:?}: rhs called outside its segment");
        assert_eq!(sys.entered, vec![(0, 0.0), (1, 0.5), (2, 1.5)], "{m:?}");
        for ts in [0.5, 1.5, 2.0] {
            assert!(sol.t.contains(&ts), "{m:?}: did not land exactly on {ts}");
        }
        let mut worst = 0.0f64;
        for (i, &t) in sol.t.iter().enumerate() {
            worst = worst.max((sol.state(i)[0] - switched_exact(t)).abs());
        }
        println!(
            "{m:?}: tstops max err {worst:.2e} steps {}",
            sol.stats.naccept
        );
        // |x| <= 3: an error of 100*rtol*|x| allows for the accumulation of
        // local errors over the ~tens of steps (global vs local error).
        assert!(worst < 300.0 * rtol, "{m:?}: error {worst}");
    }
}

#[test]
fn t_eval_by_dense_output_does_not_shorten_steps() {
    for m in METHODS {
        let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -x[0];
        };
        let base = Options::new(m).rtol(1e-8).atol(1e-10);
        let free = solve(&mut FnSystem::new(2, f), 0.0, 10.0, &[1.0, 0.0], &base).unwrap();
        let te: Vec<f64> = (0..=100).map(|i| 0.1 * i as f64).collect();
        let o = base.clone().t_eval(te.clone());
        let sol = solve(&mut FnSystem::new(2, f), 0.0, 10.0, &[1.0, 0.0], &o).unwrap();
        assert_eq!(sol.t, te, "{m:?}");
        assert_eq!(
            sol.stats.naccept, free.stats.naccept,
            "{m:?}: t_eval changed the steps"
        );
        let mut worst = 0.0f64;
        for (i, &t) in sol.t.iter().enumerate() {
            worst = worst.max((sol.state(i)[0] - t.cos()).abs());
        }
        println!("{m:?}: t_eval max err {worst:.2e}");
        // Dense output is one order lower than the step for DOPRI5 and
        // Rodas; 1e-6 is two orders above rtol, well above that effect.
        assert!(worst < 1e-6, "{m:?}: dense output error {worst}");

        let o = base.clone().t_eval(vec![0.0, 5.0]).every_step(true);
        let both = solve(&mut FnSystem::new(2, f), 0.0, 10.0, &[1.0, 0.0], &o).unwrap();
        assert_eq!(both.len(), free.len() + 1, "{m:?}: merged output");
        assert!(both.t.windows(2).all(|w| w[0] < w[1]));

        // Sparse output times: the explicit methods build dense output only for the steps that
        // hold one (DOP853 saves its three extra stages on the others). Same steps, and the
        // samples equal the ones from the dense run bit for bit.
        let sparse = base.clone().t_eval(vec![2.05, 7.5]);
        let few = solve(&mut FnSystem::new(2, f), 0.0, 10.0, &[1.0, 0.0], &sparse).unwrap();
        assert_eq!(few.stats.naccept, sol.stats.naccept, "{m:?}");
        let all = base.clone().t_eval(vec![0.1, 2.05, 3.0, 7.5]);
        let more = solve(&mut FnSystem::new(2, f), 0.0, 10.0, &[1.0, 0.0], &all).unwrap();
        assert_eq!(few.state(0), more.state(1), "{m:?}: t = 2.05");
        assert_eq!(few.state(1), more.state(3), "{m:?}: t = 7.5");
        if m == Method::Dop853 {
            // two accepted steps hold a sparse sample, nearly all (the first ones, shorter than
            // the 0.1 spacing, excepted) hold a dense one: 3 extra stages saved per step on at
            // least half of the steps
            let steps = sol.stats.naccept;
            assert!(
                few.stats.nfev + 3 * (steps / 2) <= sol.stats.nfev,
                "{m:?}: {} vs {} right-hand sides, {steps} steps",
                few.stats.nfev,
                sol.stats.nfev
            );
        }
    }
}

#[test]
fn falling_ball_terminal_event() {
    let g: f64 = 9.81;
    let h0 = 10.0;
    let t_hit = (2.0 * h0 / g).sqrt();
    let t_five = (2.0 * 5.0 / g).sqrt();
    for m in METHODS {
        let mut sys = FnSystem::new(2, |_t, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -9.81;
        });
        let o = Options::new(m)
            .rtol(1e-8)
            .atol(1e-10)
            .event(Event::new(|_t: f64, x: &[f64]| x[0] - 5.0).direction(Direction::Rising))
            .event(Event::new(|_t: f64, x: &[f64]| x[0] - 5.0).direction(Direction::Falling))
            .event(Event::new(|_t: f64, x: &[f64]| x[0]).terminal(true));
        let sol = solve(&mut sys, 0.0, 10.0, &[h0, 0.0], &o).unwrap();
        assert_eq!(sol.status, Status::Terminated { event: 2 }, "{m:?}");
        let idx: Vec<usize> = sol.events.iter().map(|e| e.index).collect();
        assert_eq!(idx, vec![1, 2], "{m:?}: direction filtering");
        // The solution is a quadratic polynomial, which the one-step methods
        // and their dense output reproduce up to round-off; roots are located
        // to a few ulps, so 1e-9 leaves room for round-off in the stages
        // only. BDF starts at order 1 (backward Euler is not exact for
        // quadratics), so its event times carry its global error, measured
        // 2e-9 at rtol 1e-8: allow 1e-7.
        let tol = if m == Method::Bdf { 1e-7 } else { 1e-9 };
        println!(
            "{m:?}: event time errors {:.1e} {:.1e}",
            sol.events[0].t - t_five,
            sol.events[1].t - t_hit
        );
        assert!((sol.events[0].t - t_five).abs() < tol, "{m:?}");
        assert!((sol.events[1].t - t_hit).abs() < tol, "{m:?}");
        assert!(sol.events[1].x[0].abs() < 1e-8, "{m:?}");
        assert_eq!(sol.last_time(), Some(sol.events[1].t), "{m:?}");
    }
}

#[test]
fn non_terminal_events_with_direction_on_sine() {
    for m in METHODS {
        let mut sys = FnSystem::new(1, |t: f64, _x: &[f64], dx: &mut [f64]| dx[0] = t.cos());
        let o = Options::new(m)
            .rtol(1e-10)
            .atol(1e-12)
            .event(Event::new(|_t: f64, x: &[f64]| x[0]).direction(Direction::Rising))
            .event(Event::new(|_t: f64, x: &[f64]| x[0]).direction(Direction::Falling));
        let sol = solve(&mut sys, 0.0, 10.0, &[0.0], &o).unwrap();
        assert_eq!(sol.status, Status::Success);
        let got: Vec<(usize, f64)> = sol.events.iter().map(|e| (e.index, e.t)).collect();
        let pi = std::f64::consts::PI;
        let want = [(1, pi), (0, 2.0 * pi), (1, 3.0 * pi)];
        assert_eq!(got.len(), 3, "{m:?}: {got:?}");
        for (g, w) in got.iter().zip(want) {
            assert_eq!(g.0, w.0, "{m:?}");
            // Root of the interpolant: accurate to the global error, which
            // is ~1e-9 here (rtol 1e-10 accumulated over ~100 steps).
            assert!((g.1 - w.1).abs() < 1e-7, "{m:?}: {g:?} vs {w:?}");
        }
    }
}

#[test]
fn blow_up_reports_step_size_too_small_with_partial_solution() {
    for m in METHODS {
        let mut sys = FnSystem::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = x[0] * x[0]);
        let o = Options::new(m).rtol(1e-6).atol(1e-8);
        let f = solve(&mut sys, 0.0, 2.0, &[1.0], &o).unwrap_err();
        assert!(
            matches!(f.error, Error::StepSizeTooSmall { .. }),
            "{m:?}: {:?}",
            f.error
        );
        // Exact blow-up at t = 1; step sizes collapse within a relative
        // 1e-6 of it (the solution is ~1e8 there).
        assert!((f.t - 1.0).abs() < 1e-3, "{m:?}: t {}", f.t);
        assert_eq!(f.solution.status, Status::Failed);
        assert!(f.solution.len() > 10);
        assert_eq!(f.solution.last_time(), Some(f.t));
        assert_eq!(f.solution.last_state().unwrap(), &f.x[..]);
    }
}

#[test]
fn nan_in_rhs_names_the_component() {
    for m in METHODS {
        let mut sys = FnSystem::new(3, |t: f64, _x: &[f64], dx: &mut [f64]| {
            dx[0] = 1.0;
            dx[1] = 1.0;
            dx[2] = if t > 0.5 { f64::NAN } else { 1.0 };
        });
        let o = Options::new(m);
        let f = solve(&mut sys, 0.0, 1.0, &[0.0; 3], &o).unwrap_err();
        match f.error {
            Error::NonFiniteDerivative { component, t } => {
                assert_eq!(component, 2, "{m:?}");
                assert!(t > 0.5, "{m:?}");
            }
            e => panic!("{m:?}: {e:?}"),
        }
        // The solver shrinks the step towards the first bad time.
        assert!(f.t <= 0.5 && f.t > 0.49, "{m:?}: {}", f.t);
        assert!(!f.solution.is_empty());
    }
}

#[test]
fn max_steps_exceeded() {
    for m in METHODS {
        let mut sys = FnSystem::new(2, |_t, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -x[0];
        });
        let o = Options::new(m).max_steps(10);
        let f = solve(&mut sys, 0.0, 100.0, &[1.0, 0.0], &o).unwrap_err();
        assert!(
            matches!(f.error, Error::TooManySteps { max_steps: 10, .. }),
            "{m:?}: {:?}",
            f.error
        );
        assert!(f.t > 0.0 && f.t < 100.0);
        assert_eq!(
            f.solution.stats.naccept + f.solution.stats.nreject,
            10,
            "{m:?}"
        );
    }
}

#[test]
fn bad_input_is_reported() {
    let mut sys = FnSystem::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
    let o = Options::new(Method::Dopri5);
    for (t0, t1, x0) in [
        (1.0, 1.0, vec![1.0]),
        (0.0, f64::NAN, vec![1.0]),
        (0.0, 1.0, vec![1.0, 2.0]),
        (0.0, 1.0, vec![f64::NAN]),
    ] {
        let f = solve(&mut sys, t0, t1, &x0, &o).unwrap_err();
        assert!(matches!(f.error, Error::BadInput { .. }));
    }
    let o = Options::new(Method::Dopri5).rtol(vec![1e-6, 1e-6]);
    assert!(matches!(
        solve(&mut sys, 0.0, 1.0, &[1.0], &o).unwrap_err().error,
        Error::BadInput { .. }
    ));
    let o = Options::new(Method::Dopri5).t_eval(vec![0.5, 0.2]);
    assert!(matches!(
        solve(&mut sys, 0.0, 1.0, &[1.0], &o).unwrap_err().error,
        Error::BadInput { .. }
    ));
    let mut dae = FnSystem::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = -x[0])
        .with_constant_mass(vec![0.0]);
    assert!(matches!(
        solve(&mut dae, 0.0, 1.0, &[1.0], &o).unwrap_err().error,
        Error::BadInput { .. }
    ));
}

#[test]
fn per_component_tolerances_and_workspace_reuse() {
    let mut solver = Solver::new(2);
    for m in METHODS {
        for k in 1..4 {
            let a = k as f64;
            let mut sys = FnSystem::new(2, move |_t, x: &[f64], dx: &mut [f64]| {
                dx[0] = -a * x[0];
                dx[1] = -x[1];
            });
            let o = Options::new(m)
                .rtol(vec![1e-8, 1e-3])
                .atol(vec![1e-12, 1e-3]);
            let sol = solver.solve(&mut sys, 0.0, 1.0, &[1.0, 1.0], &o).unwrap();
            let y = sol.last_state().unwrap();
            // Component 0 is held to rtol 1e-8: allow 100x for global accumulation.
            assert!((y[0] - (-a).exp()).abs() < 1e-6, "{m:?}");
            // Component 1 to 1e-3 (same allowance).
            assert!((y[1] - (-1f64).exp()).abs() < 1e-1, "{m:?}");
        }
    }
}

#[test]
fn pure_absolute_tolerance() {
    for m in METHODS {
        let mut sys = FnSystem::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
        let o = Options::new(m).rtol(0.0).atol(1e-10);
        let sol = solve(&mut sys, 0.0, 5.0, &[1.0], &o).unwrap();
        let err = (sol.last_state().unwrap()[0] - (-5f64).exp()).abs();
        println!("{m:?}: rtol 0, atol 1e-10: err {err:.1e}");
        // Absolute error control only: 100x atol for global accumulation.
        assert!(err < 1e-8, "{m:?}: {err}");
    }
}
