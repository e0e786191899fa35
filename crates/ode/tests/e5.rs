//! E5 (chemical pyrolysis, Test Set for IVP Solvers, e5.f): components from
//! 1.76e-3 down to 1e-291, the Test Set's absolute tolerance 1.7e-24, horizon
//! 1e13. At the end y2 and y3 are 8.9e-23, only 52 atol: the global error of
//! every component is measured in units of atol against the published
//! reference (`common::E5_REF`).
//!
//! The stiff methods factor their iteration matrices equilibrated by the error
//! weights (`linalg::equilibrate`); without it Rodas5P ended y2 or y3 at about
//! zero (error 52 atol) at every rtol from 1e-4 to 1e-10.
//!
//! E5 is ill-conditioned in the rounding of its right-hand side: y2 - y3 - y4
//! is conserved, and a drift of 1e-21 in it (against y2 ~ 1e-12 early on)
//! removes y2 or y3 by t = 1e13. The Test Set writes `f3 = f2 - f4` so that
//! the computed derivative conserves it to `eps |f3|`; with the expanded
//! `f3 = prod1 - prod2 - prod3 + prod4` (`common::E5Expanded`) every method,
//! here and in SciPy, loses a component (printed by `MEASURE=1`, not asserted:
//! no error estimate can see a rounding of `f` that is smooth in `y`).

mod common;
use common::*;
use sinew_ode::{Method, Options, Status, System, solve};

/// Largest `|y_i - ref_i| / atol` at t = 1e13, and the step statistics printed.
fn error_in_atol(method: Method, rtol: f64, sys: &mut dyn System, label: &str) -> f64 {
    let o = Options::new(method).rtol(rtol).atol(E5_ATOL);
    let sol = solve(sys, 0.0, E5_T1, &E5_Y0, &o)
        .unwrap_or_else(|f| panic!("{method:?} {label} rtol {rtol}: {}", f.error));
    assert_eq!(sol.status, Status::Success);
    let y = sol.last_state().unwrap();
    let e = y
        .iter()
        .zip(&E5_REF)
        .map(|(a, r)| (a - r).abs() / E5_ATOL)
        .fold(0.0f64, f64::max);
    let s = sol.stats;
    println!(
        "E5 {label} {method:?} rtol {rtol:e}: error {e:.3} atol, y {y:?}, steps {} rej {} nfev {} njev {} nlu {}",
        s.naccept, s.nreject, s.nfev, s.njev, s.nlu
    );
    e
}

/// The bound of each method's error in atol at rtol 1e-4, 1e-6, 1e-8, 1e-10.
/// Measured (exact and finite-difference Jacobians, the larger): RADAU5 0.51,
/// 0.023, 0.038, 0.010; BDF 0.67, 0.11, 0.16, 0.12; Rodas5P 12.4, 5.2, 0.22,
/// 0.085. Bounds: 2 atol where the run is within the tolerance (the
/// reference's own invariant drift is 0.08 atol), 30 atol for Rodas5P at the
/// loose tolerances, where its step sequence of 166 and 409 steps is coarse.
fn bounds(method: Method) -> [f64; 4] {
    match method {
        Method::Rodas5P => [30.0, 30.0, 2.0, 2.0],
        _ => [2.0; 4],
    }
}

fn check(method: Method) {
    for (k, rtol) in [1e-4, 1e-6, 1e-8, 1e-10].into_iter().enumerate() {
        let b = bounds(method)[k];
        for (label, e) in [
            ("exact J", error_in_atol(method, rtol, &mut E5, "exact J")),
            ("FD J", error_in_atol(method, rtol, &mut E5NumJac, "FD J")),
        ] {
            if std::env::var("MEASURE").is_ok() {
                continue;
            }
            assert!(
                e <= b,
                "E5 {label} {method:?} rtol {rtol}: error {e} atol > {b}"
            );
        }
        if std::env::var("MEASURE").is_ok() {
            error_in_atol(method, rtol, &mut E5Expanded, "expanded f3");
        }
    }
}

#[test]
fn radau5_e5_within_atol() {
    check(Method::Radau5);
}

#[test]
fn bdf_e5_within_atol() {
    check(Method::Bdf);
}

#[test]
fn rodas5p_e5_within_atol() {
    check(Method::Rodas5P);
}
