//! Backward integration (`t1 < t0`) for every method: analytic solutions
//! run backward, forward-then-back round trips, output and event times,
//! stop times and failures reported in the original time.

use sinew_ode::{Direction, Error, Event, FnSystem, Method, Options, Status, System, solve};

const METHODS: [Method; 6] = Method::ALL;

/// x' = cos(t) x, x = exp(sin t): non-autonomous (a wrong sign of t in the
/// reversed problem shows at once), with an exact Jacobian for the
/// implicit methods (its sign must be flipped too).
struct Growth;
impl System for Growth {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = t.cos() * x[0];
    }
    fn jacobian(&mut self, t: f64, _x: &[f64], jac: &mut [f64]) -> bool {
        jac[0] = t.cos();
        true
    }
}

#[test]
fn analytic_solution_backward() {
    for m in METHODS {
        let rtol = 1e-8;
        let (t0, t1) = (3.0, -1.0);
        let o = Options::new(m).rtol(rtol).atol(1e-12);
        let sol = solve(&mut Growth, t0, t1, &[t0.sin().exp()], &o).unwrap();
        assert_eq!(sol.t[0], t0, "{m:?}");
        assert_eq!(sol.last_time(), Some(t1), "{m:?}: must land on t1");
        assert!(
            sol.t.windows(2).all(|w| w[1] < w[0]),
            "{m:?}: times decrease"
        );
        let mut worst = 0.0f64;
        for (i, &t) in sol.t.iter().enumerate() {
            let e = t.sin().exp();
            worst = worst.max((sol.state(i)[0] - e).abs() / e);
        }
        println!(
            "{m:?}: backward exp(sin t) max rel err {worst:.2e}, steps {}",
            sol.stats.naccept
        );
        // Relative global error over ~tens of steps of a smooth problem:
        // 100 rtol covers accumulation of the local errors (same allowance
        // as the forward driver tests; BDF is the least accurate per rtol).
        assert!(worst < 100.0 * rtol, "{m:?}: {worst}");
    }
}

#[test]
fn forward_then_back_returns_to_the_initial_state() {
    for m in METHODS {
        let rtol = 1e-9;
        let o = Options::new(m).rtol(rtol).atol(1e-12);
        let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -x[0];
        };
        let x0 = [1.0, 0.0];
        let fwd = solve(&mut FnSystem::new(2, f), 0.0, 5.0, &x0, &o).unwrap();
        let x1 = fwd.last_state().unwrap().to_vec();
        let back = solve(&mut FnSystem::new(2, f), 5.0, 0.0, &x1, &o).unwrap();
        let xb = back.last_state().unwrap();
        let err = (xb[0] - x0[0]).abs().max((xb[1] - x0[1]).abs());
        println!(
            "{m:?}: round trip error {err:.2e} ({} + {} steps)",
            fwd.stats.naccept, back.stats.naccept
        );
        // Two legs, each with a global error of at most ~100 rtol on this
        // |x| <= 1 oscillator (the forward tests' allowance): 200 rtol.
        assert!(err < 200.0 * rtol, "{m:?}: {err}");
        // Not trivially reversed: the backward leg actually integrated.
        assert!(back.stats.naccept > 3, "{m:?}");
    }
}

#[test]
fn t_eval_events_and_tstops_backward() {
    for m in METHODS {
        // x' = 1 from x(0) = 0 towards t = -5: x = t, so x + 2 crosses zero
        // at t = -2, falling as the solver moves backward.
        let mut entered = Vec::new();
        {
            struct Line<'a>(&'a mut Vec<(usize, f64)>);
            impl System for Line<'_> {
                fn dim(&self) -> usize {
                    1
                }
                fn rhs(&mut self, _t: f64, _x: &[f64], dx: &mut [f64]) {
                    dx[0] = 1.0;
                }
                fn enter_segment(&mut self, index: usize, t: f64) {
                    self.0.push((index, t));
                }
            }
            let te = vec![-0.5, -1.0, -3.25, -5.0];
            let o = Options::new(m)
                .rtol(1e-8)
                .atol(1e-10)
                .t_eval(te.clone())
                .every_step(true)
                .tstops(vec![-1.0, 7.0])
                .event(Event::new(|_t: f64, x: &[f64]| x[0] + 2.0).direction(Direction::Rising))
                .event(Event::new(|_t: f64, x: &[f64]| x[0] + 2.0).direction(Direction::Falling))
                .event(Event::new(|t: f64, _x: &[f64]| t + 4.0).terminal(true));
            let sol = solve(&mut Line(&mut entered), 0.0, -5.0, &[0.0], &o).unwrap();
            assert_eq!(sol.status, Status::Terminated { event: 2 }, "{m:?}");
            for t in [-0.5, -1.0, -3.25] {
                let i =
                    sol.t.iter().position(|&s| s == t).unwrap_or_else(|| {
                        panic!("{m:?}: t_eval point {t} missing from {:?}", sol.t)
                    });
                // x = t is linear: every method and its dense output
                // reproduce it to round-off.
                assert!((sol.state(i)[0] - t).abs() < 1e-12, "{m:?}: at {t}");
            }
            assert!(!sol.t.contains(&-5.0), "{m:?}: stopped at -4");
            assert!(sol.t.windows(2).all(|w| w[1] < w[0]), "{m:?}");
            let idx: Vec<usize> = sol.events.iter().map(|e| e.index).collect();
            assert_eq!(idx, vec![1, 2], "{m:?}: direction along the integration");
            // Roots located on the dense output to a few ulps; the
            // solution is exact up to round-off.
            assert!((sol.events[0].t + 2.0).abs() < 1e-9, "{m:?}");
            assert!((sol.events[1].t + 4.0).abs() < 1e-9, "{m:?}");
            assert_eq!(sol.last_time(), Some(sol.events[1].t), "{m:?}");
        }
        assert_eq!(entered, vec![(0, 0.0), (1, -1.0)], "{m:?}: segments");
    }
}

#[test]
fn constant_mass_dae_backward() {
    // x1' = -x1 + x2, 0 = x2 - sin t from its exact state at t = 2 back to
    // t = 0; exact x1 = 1.5 e^{-t} + (sin t - cos t) / 2.
    let exact = |t: f64| [1.5 * (-t).exp() + 0.5 * (t.sin() - t.cos()), t.sin()];
    for m in [Method::Radau5, Method::Rodas5P, Method::Bdf] {
        let rtol = 1e-8;
        let o = Options::new(m).rtol(rtol).atol(1e-10);
        let mut sys = FnSystem::new(2, |t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = -x[0] + x[1];
            dx[1] = x[1] - t.sin();
        })
        .with_constant_mass(vec![1.0, 0.0, 0.0, 0.0]);
        let sol = solve(&mut sys, 2.0, 0.0, &exact(2.0), &o).unwrap();
        let y = sol.last_state().unwrap();
        let e = exact(0.0);
        let err = (y[0] - e[0]).abs().max((y[1] - e[1]).abs());
        println!("{m:?}: backward DAE error {err:.2e}");
        // Backward, x1 grows like e^{-t} (by e^2 ~ 7.4 over the span), so
        // the local errors are amplified: 1000 rtol.
        assert!(err < 1000.0 * rtol, "{m:?}: {err}");
    }
}

#[test]
fn backward_failure_reports_original_time() {
    for m in METHODS {
        // x' = -x^2, x(0) = 1: x = 1/(1 + t) blows up at t = -1.
        let mut sys = FnSystem::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = -x[0] * x[0]);
        let o = Options::new(m).rtol(1e-6).atol(1e-8);
        let f = solve(&mut sys, 0.0, -2.0, &[1.0], &o).unwrap_err();
        match f.error {
            Error::StepSizeTooSmall { t, h } => {
                assert_eq!(t, f.t, "{m:?}");
                assert!(h < 0.0, "{m:?}: backward step sizes are negative, got {h}");
            }
            e => panic!("{m:?}: {e:?}"),
        }
        // Step sizes collapse within a relative 1e-3 of the singularity.
        assert!((f.t + 1.0).abs() < 1e-3, "{m:?}: t {}", f.t);
        assert_eq!(f.solution.last_time(), Some(f.t));
        assert_eq!(f.solution.last_state().unwrap(), &f.x[..]);
        assert_eq!(f.solution.t[0], 0.0);
    }
}
