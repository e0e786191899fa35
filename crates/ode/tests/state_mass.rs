//! State-dependent mass matrices `M(x) x' = f(t, x)` for the implicit
//! methods: accuracy against a known solution, the exact `d(M v)/dx` path
//! against finite differences, Rodas5P's order with the extra Jacobian
//! term, and backward integration.

use sinew_ode::{Error, Method, Options, System, solve};

/// `A = [[-1, 0.5], [0, -100]]` (stiff ratio 100).
const A: [[f64; 2]; 2] = [[-1.0, 0.5], [0.0, -100.0]];
const X0: [f64; 2] = [1.0, 1.0];

/// Exact solution of `x' = A x`, `x(0) = X0` (upper-triangular `A`).
fn exact(t: f64) -> [f64; 2] {
    let (a, b, d) = (A[0][0], A[0][1], A[1][1]);
    let x2 = X0[1] * (d * t).exp();
    let x1 = (a * t).exp() * (X0[0] + b * X0[1] * (((d - a) * t).exp() - 1.0) / (d - a));
    [x1, x2]
}

fn ax(x: &[f64]) -> [f64; 2] {
    [
        A[0][0] * x[0] + A[0][1] * x[1],
        A[1][0] * x[0] + A[1][1] * x[1],
    ]
}

/// `M(x) x' = M(x) A x` with `M(x) = [[1 + x1^2, x2 / 2], [3 x1 / 10, 2 + sin x2]]`
/// (nonsingular near the solution: `det >= 1 - 0.15 |x1 x2|`), so the
/// solution is that of `x' = A x`, while `M` changes by a factor 2 along it
/// and `d(M v)/dx` is as large as `A`'s slow part. `exact_mass_jacobian`
/// selects whether `d(M v)/dx` is provided; `calls` counts its calls.
struct StateMass {
    exact_mass_jacobian: bool,
    calls: usize,
}

fn mass_of(x: &[f64]) -> [f64; 4] {
    [1.0 + x[0] * x[0], 0.5 * x[1], 0.3 * x[0], 2.0 + x[1].sin()]
}

/// `d(M(x) v)/dx`, row-major.
fn dmv(x: &[f64], v: &[f64]) -> [f64; 4] {
    [2.0 * x[0] * v[0], 0.5 * v[1], 0.3 * v[0], x[1].cos() * v[1]]
}

impl System for StateMass {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], f: &mut [f64]) {
        let m = mass_of(x);
        let v = ax(x);
        f[0] = m[0] * v[0] + m[1] * v[1];
        f[1] = m[2] * v[0] + m[3] * v[1];
    }
    fn jacobian(&mut self, _t: f64, x: &[f64], j: &mut [f64]) -> bool {
        // d(M(x) A x)/dx = d(M v)/dx |_{v = A x} + M A.
        let m = mass_of(x);
        let d = dmv(x, &ax(x));
        for r in 0..2 {
            for c in 0..2 {
                j[r * 2 + c] = d[r * 2 + c] + m[r * 2] * A[0][c] + m[r * 2 + 1] * A[1][c];
            }
        }
        true
    }
    fn mass_kind(&self) -> sinew_ode::MassKind {
        sinew_ode::MassKind::StateDependent
    }
    fn mass(&mut self, _t: f64, x: &[f64], m: &mut [f64]) {
        m.copy_from_slice(&mass_of(x));
    }
    fn mass_jacobian(&mut self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) -> bool {
        if !self.exact_mass_jacobian {
            return false;
        }
        self.calls += 1;
        out.copy_from_slice(&dmv(x, v));
        true
    }
}

const IMPLICIT: [Method; 3] = [Method::Radau5, Method::Rodas5P, Method::Bdf];

fn max_error(sol: &sinew_ode::Solution) -> f64 {
    let mut worst = 0.0f64;
    for (i, &t) in sol.t.iter().enumerate() {
        let e = exact(t);
        let y = sol.state(i);
        worst = worst.max((y[0] - e[0]).abs()).max((y[1] - e[1]).abs());
    }
    worst
}

#[test]
fn known_solution_exact_and_finite_difference_mass_jacobian() {
    let rtol = 1e-8;
    for m in IMPLICIT {
        let o = Options::new(m).rtol(rtol).atol(1e-10);
        let mut errs = [0.0; 2];
        let mut steps = [0; 2];
        for (k, exact_mj) in [true, false].into_iter().enumerate() {
            let mut sys = StateMass {
                exact_mass_jacobian: exact_mj,
                calls: 0,
            };
            let sol = solve(&mut sys, 0.0, 5.0, &X0, &o).unwrap();
            errs[k] = max_error(&sol);
            steps[k] = sol.stats.naccept;
            println!(
                "{m:?} exact d(Mv)/dx {exact_mj}: max err {:.2e}, steps {}, rejected {}, mass_jacobian calls {}",
                errs[k], sol.stats.naccept, sol.stats.nreject, sys.calls
            );
            // Smooth after the initial layer, ~100 steps, errors of the
            // order of rtol accumulate: 100 rtol (BDF measured 1.3e-7 with
            // its uncalibrated tolerance; RADAU5 and Rodas5P far below).
            assert!(
                errs[k] < 100.0 * rtol,
                "{m:?} exact {exact_mj}: {}",
                errs[k]
            );
            // Rodas5P and BDF use d(M v)/dx; RADAU5 freezes M (simplified Newton).
            if exact_mj && m != Method::Radau5 {
                assert!(sys.calls > 0, "{m:?} did not use the exact d(M v)/dx");
            }
        }
        // The finite-difference d(M v)/dx (relative error ~1e-8) changes
        // the step sequence by at most a few steps.
        let (a, b) = (steps[0] as f64, steps[1] as f64);
        assert!((a - b).abs() <= 0.05 * a + 2.0, "{m:?}: steps {a} vs {b}");
    }
}

/// Rodas5P's order under fixed step halving (`h0 = h_max = h`, loose
/// tolerances). A Rosenbrock method has its order only with the exact
/// Jacobian of `x' = M^-1 f`, which contains `d(M v)/dx`: with the term
/// zeroed (tried by editing the crate) the observed order here drops to 3.0
/// and the errors grow 10^5-fold; with it (exact or by differences) the
/// observed order is 5.6-5.8 (measured).
#[test]
fn rodas5p_keeps_order_5_with_state_dependent_mass() {
    for exact_mj in [true, false] {
        let err = |h: f64| {
            let o = Options::new(Method::Rodas5P)
                .h0(h)
                .h_max(h)
                .rtol(1e6)
                .atol(1e6);
            let mut sys = StateMass {
                exact_mass_jacobian: exact_mj,
                calls: 0,
            };
            // From t = 0.1, past the initial layer of the fast mode (which
            // the L-stable method damps at these steps, h * 100 >= 10):
            // the error is that of the slow mode, where d(M v)/dx matters.
            let x0 = exact(0.1);
            let sol = solve(&mut sys, 0.1, 3.3, &x0, &o).unwrap();
            let y = sol.last_state().unwrap();
            let e = exact(3.3);
            (y[0] - e[0]).abs().max((y[1] - e[1]).abs())
        };
        let (e1, e2, e3) = (err(0.4), err(0.2), err(0.1));
        let p1 = (e1 / e2).log2();
        let p2 = (e2 / e3).log2();
        println!(
            "exact d(Mv)/dx {exact_mj}: errors {e1:.2e} {e2:.2e} {e3:.2e}, orders {p1:.2} {p2:.2}"
        );
        // At least order 5 within half an order (3.0 without the term).
        assert!(p1 > 4.5 && p2 > 4.5, "exact {exact_mj}: orders {p1} {p2}");
    }
}

#[test]
fn backward_integration_with_state_dependent_mass() {
    for m in IMPLICIT {
        let o = Options::new(m).rtol(1e-8).atol(1e-10);
        let mut sys = StateMass {
            exact_mass_jacobian: true,
            calls: 0,
        };
        // Backward the fast mode grows like e^{100 (t1 - t)}: a short span
        // (amplification e^5 ~ 150 of errors of order rtol).
        let sol = solve(&mut sys, 0.05, 0.0, &exact(0.05), &o).unwrap();
        let y = sol.last_state().unwrap();
        let err = (y[0] - X0[0]).abs().max((y[1] - X0[1]).abs());
        println!("{m:?} backward: err {err:.2e}, steps {}", sol.stats.naccept);
        // Amplification 150 times 100 rtol accumulated: 1e-4 is a loose
        // upper bound; measured far below.
        assert!(err < 1e-4, "{m:?}: {y:?}");
    }
}

/// Rodas5P integrates `x' = M^-1 f`: a singular `M(t0, x0)` is refused
/// with a typed error naming the alternatives (RADAU5 and BDF handle it).
#[test]
fn rodas5p_refuses_singular_state_dependent_mass() {
    struct Singular;
    impl System for Singular {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, t: f64, x: &[f64], f: &mut [f64]) {
            f[0] = (1.0 + x[0] * x[0]) * (-x[0] + x[1]);
            f[1] = x[1] - t.sin();
        }
        fn mass_kind(&self) -> sinew_ode::MassKind {
            sinew_ode::MassKind::StateDependent
        }
        fn mass(&mut self, _t: f64, x: &[f64], m: &mut [f64]) {
            m.copy_from_slice(&[1.0 + x[0] * x[0], 0.0, 0.0, 0.0]);
        }
    }
    let f = solve(
        &mut Singular,
        0.0,
        1.0,
        &[1.0, 0.0],
        &Options::new(Method::Rodas5P),
    )
    .unwrap_err();
    match f.error {
        Error::BadInput { what } => {
            assert!(
                what.contains("nonsingular") && what.contains("Radau5"),
                "{what}"
            )
        }
        e => panic!("{e:?}"),
    }
    assert_eq!(f.t, 0.0);
}
