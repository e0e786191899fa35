//! Index-1 DAEs with singular mass matrices (implicit methods only), and
//! the singular-matrix failure.

mod common;
use common::*;
use sinew_ode::{Error, FnSystem, MassKind, Method, Options, System, solve};

const IMPLICIT: [Method; 3] = [Method::Radau5, Method::Rodas5P, Method::Bdf];

/// x1' = -x1 + x2, 0 = x2 - sin t. Exact: x2 = sin t,
/// x1 = 1.5 e^{-t} + (sin t - cos t) / 2.
fn analytic(t: f64) -> [f64; 2] {
    [1.5 * (-t).exp() + 0.5 * (t.sin() - t.cos()), t.sin()]
}

/// The same DAE with the differential row scaled by (1 + x1^2), given as a
/// state-dependent mass matrix diag(1 + x1^2, 0).
struct StateMass;
impl System for StateMass {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = (1.0 + x[0] * x[0]) * (-x[0] + x[1]);
        dx[1] = x[1] - t.sin();
    }
    fn mass_kind(&self) -> MassKind {
        MassKind::StateDependent
    }
    fn mass(&mut self, _t: f64, x: &[f64], m: &mut [f64]) {
        m.copy_from_slice(&[1.0 + x[0] * x[0], 0.0, 0.0, 0.0]);
    }
}

#[test]
fn analytic_index1_dae_constant_and_state_dependent_mass() {
    for m in IMPLICIT {
        let rtol = 1e-8;
        let o = Options::new(m).rtol(rtol).atol(1e-10);
        let mut constant = FnSystem::new(2, |t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = -x[0] + x[1];
            dx[1] = x[1] - t.sin();
        })
        .with_constant_mass(vec![1.0, 0.0, 0.0, 0.0]);
        let mut sols = vec![solve(&mut constant, 0.0, 5.0, &[1.0, 0.0], &o).unwrap()];
        if m == Method::Rodas5P {
            // Rodas5P integrates x' = M(x)^-1 f: a singular M(t, x) is
            // refused with a typed error (tests/state_mass.rs covers the
            // nonsingular case).
            let f = solve(&mut StateMass, 0.0, 5.0, &[1.0, 0.0], &o).unwrap_err();
            match f.error {
                Error::BadInput { what } => assert!(what.contains("Rodas5P"), "{what}"),
                e => panic!("{m:?}: {e:?}"),
            }
        } else {
            sols.push(solve(&mut StateMass, 0.0, 5.0, &[1.0, 0.0], &o).unwrap());
        }
        for (k, sol) in sols.iter().enumerate() {
            let mut worst = 0.0f64;
            for (i, &t) in sol.t.iter().enumerate() {
                let e = analytic(t);
                let y = sol.state(i);
                worst = worst.max((y[0] - e[0]).abs()).max((y[1] - e[1]).abs());
            }
            println!(
                "{m:?} mass #{k}: max err {worst:.2e}, steps {}",
                sol.stats.naccept
            );
            // Global error of a smooth problem over ~50 steps: 100x rtol.
            assert!(worst < 100.0 * rtol, "{m:?} mass #{k}: {worst}");
        }
    }
}

#[test]
fn rober_as_dae_matches_the_reference() {
    for m in IMPLICIT {
        let rtol = 1e-6;
        let ratio = 1e-10;
        let o = Options::new(m).rtol(rtol).atol(rtol * ratio);
        let sol = solve(&mut RoberDae, 0.0, ROBER_T1, &[1.0, 0.0, 0.0], &o).unwrap();
        let y = sol.last_state().unwrap();
        let d = scd(y, &ROBER_REF, ratio);
        println!("{m:?} ROBER DAE: scd {d:.2}, steps {}", sol.stats.naccept);
        // The promised 6 digits minus 0.5 of slack (measured with the
        // tolerances as given: Radau5 9.45, Rodas5P 6.61); BDF, whose global
        // error accumulates over its 859 steps, 5.25 (error 5.6 rtol), minus
        // 0.5. BDF and RADAU5 reach this only with the round-off floor of
        // their algebraic components' error scale: without it Newton stalls
        // on y3 = 1 - y1 - y2 once atol falls below ~1e-16.
        let promised = if m == Method::Bdf { 5.25 } else { 6.0 };
        assert!(d >= promised - 0.5, "{m:?}: scd {d}");
        // The algebraic row is solved at every step: residual at round-off
        // times the Newton tolerance.
        for y in sol.states() {
            assert!((y[0] + y[1] + y[2] - 1.0).abs() < 1e-9, "{m:?}");
        }
    }
}

#[test]
fn singular_iteration_matrix_is_reported() {
    for m in IMPLICIT {
        // 0 * x' = 1: the iteration matrix M/(h gamma) - J is zero for every h.
        let mut sys = FnSystem::new(1, |_t, _x: &[f64], dx: &mut [f64]| dx[0] = 1.0)
            .with_constant_mass(vec![0.0]);
        let f = solve(&mut sys, 0.0, 1.0, &[0.0], &Options::new(m)).unwrap_err();
        assert!(
            matches!(f.error, Error::SingularMatrix { column: 0, .. }),
            "{m:?}: {:?}",
            f.error
        );
        assert_eq!(f.t, 0.0);
        assert_eq!(f.solution.len(), 1);
    }
}
