//! Convergence order of every method under fixed step halving.
//!
//! Fixed steps are forced with `h0 = h_max = h` and tolerances so loose
//! that every step is accepted. The problem is linear with a constant exact
//! Jacobian, so RADAU5's simplified Newton converges to round-off (its
//! tolerance is loose here too) and the observed error is the method's
//! truncation error. It is non-autonomous to exercise Rodas5P's `df/dt`.

use sinew_ode::{FnSystem, Method, Options, System, solve};

/// x1' = x2, x2' = -x1, x3' = -2 x3 + cos t; x(0) = (1, 0, 0).
struct Lin;
impl System for Lin {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
        dx[2] = -2.0 * x[2] + t.cos();
    }
    fn jacobian(&mut self, _t: f64, _x: &[f64], j: &mut [f64]) -> bool {
        j.copy_from_slice(&[0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -2.0]);
        true
    }
}

fn exact(t: f64) -> [f64; 3] {
    [
        t.cos(),
        -t.sin(),
        -0.4 * (-2.0 * t).exp() + (2.0 * t.cos() + t.sin()) / 5.0,
    ]
}

fn fixed_step_error(method: Method, h: f64, dense: bool) -> f64 {
    let t1 = 4.0;
    let mut o = Options::new(method).h0(h).h_max(h).rtol(1e6).atol(1e6);
    if dense {
        // Dense output in the middle of every step.
        let n = (t1 / h).round() as usize;
        o = o.t_eval((0..n).map(|i| (i as f64 + 0.37) * h).collect());
    }
    let sol = solve(&mut Lin, 0.0, t1, &[1.0, 0.0, 0.0], &o).unwrap();
    let expected_steps = (t1 / h).round() as usize;
    assert_eq!(
        sol.stats.naccept, expected_steps,
        "{method:?}: not fixed-step"
    );
    let mut worst = 0.0f64;
    for (i, &t) in sol.t.iter().enumerate() {
        let e = exact(t);
        for (y, z) in sol.state(i).iter().zip(e) {
            worst = worst.max((y - z).abs());
        }
    }
    worst
}

fn observed_order(method: Method, h: f64, dense: bool) -> f64 {
    let e1 = fixed_step_error(method, h, dense);
    let e2 = fixed_step_error(method, h / 2.0, dense);
    let e3 = fixed_step_error(method, h / 4.0, dense);
    let p1 = (e1 / e2).log2();
    let p2 = (e2 / e3).log2();
    println!("{method:?} dense={dense}: errors {e1:.2e} {e2:.2e} {e3:.2e}, orders {p1:.2} {p2:.2}");
    p2
}

#[test]
fn step_orders() {
    // Step sizes keep the finest error well above round-off (>1e-12).
    // Observed orders are asymptotic estimates; 0.3 covers the
    // pre-asymptotic drift seen when measuring (printed with --nocapture).
    for (method, h, p) in [
        (Method::Dopri5, 0.1, 5.0),
        (Method::Tsit5, 0.1, 5.0),
        (Method::Dop853, 0.4, 8.0),
        (Method::Radau5, 0.2, 5.0),
        (Method::Rodas5P, 0.2, 5.0),
    ] {
        let q = observed_order(method, h, false);
        assert!(
            (q - p).abs() < 0.3,
            "{method:?}: observed order {q}, expected {p}"
        );
    }
}

#[test]
fn dense_output_orders() {
    // Error of the dense output inside steps: at least the interpolant's
    // order (DOPRI5 4, DOP853 7, RADAU5's collocation polynomial of degree 3
    // -> 4, Rodas5P 4); 0.3 allows for pre-asymptotic drift. Finer h for
    // RADAU5, whose interpolation error approaches its asymptote slowly.
    for (method, h, p) in [
        (Method::Dopri5, 0.1, 4.0),
        (Method::Tsit5, 0.1, 4.0),
        (Method::Dop853, 0.4, 7.0),
        (Method::Radau5, 0.05, 4.0),
        (Method::Rodas5P, 0.2, 4.0),
    ] {
        let q = observed_order(method, h, true);
        assert!(
            q > p - 0.3,
            "{method:?}: dense order {q}, expected at least {p}"
        );
    }
}

#[test]
fn tolerance_proportionality() {
    // Error must fall as rtol falls: monotonically, and by at least two
    // decades over four decades of rtol (the exact slope depends on the
    // controller; DOP853 is far more accurate than asked at loose rtol).
    for method in Method::ALL {
        let err = |rtol: f64| {
            let mut s = FnSystem::new(2, |_t, x: &[f64], dx: &mut [f64]| {
                dx[0] = x[1];
                dx[1] = -x[0];
            });
            let o = Options::new(method).rtol(rtol).atol(rtol);
            let sol = solve(&mut s, 0.0, 10.0, &[1.0, 0.0], &o).unwrap();
            (sol.last_state().unwrap()[0] - 10f64.cos()).abs()
        };
        let (a, b, c) = (err(1e-5), err(1e-7), err(1e-9));
        println!("{method:?}: err(1e-5) {a:.2e} err(1e-7) {b:.2e} err(1e-9) {c:.2e}");
        assert!(a > b && b > c && a / c > 100.0, "{method:?}");
    }
}
