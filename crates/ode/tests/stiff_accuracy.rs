//! Accuracy of the stiff methods on the Test Set for IVP Solvers problems
//! HIRES, VDPOL (eps = 1e-6) and ROBER (to t = 1e11), scored in
//! significant correct digits (`common::scd`, the Test Set's mixed error
//! `-log10 max_i |y_i - ref_i| / (atol/rtol + |ref_i|)`), with the
//! atol/rtol ratio each problem is run at.

mod common;
use common::*;
use sinew_ode::{Method, Options, Solution, solve};

struct Case {
    name: &'static str,
    ratio: f64,
}

const HIRES: Case = Case {
    name: "hires",
    ratio: 1e-4,
};
const VDPOL: Case = Case {
    name: "vdpol",
    ratio: 1.0,
};
const ROBER: Case = Case {
    name: "rober",
    ratio: 1e-10,
};

fn run(case: &Case, method: Method, rtol: f64) -> (f64, Solution) {
    let o = Options::new(method).rtol(rtol).atol(rtol * case.ratio);
    let (sol, reference): (Solution, &[f64]) = match case.name {
        "hires" => (
            solve(&mut Hires, 0.0, HIRES_T1, &HIRES_Y0, &o).unwrap(),
            &HIRES_REF,
        ),
        "vdpol" => (
            solve(&mut Vdpol, 0.0, 2.0, &VDPOL_Y0, &o).unwrap(),
            &VDPOL_REF,
        ),
        _ => (
            solve(&mut Rober, 0.0, ROBER_T1, &[1.0, 0.0, 0.0], &o).unwrap(),
            &ROBER_REF,
        ),
    };
    (scd(sol.last_state().unwrap(), reference, case.ratio), sol)
}

fn check(method: Method, case: &Case, margins: [f64; 3]) {
    for (k, rtol) in [1e-4, 1e-6, 1e-8].into_iter().enumerate() {
        let (d, sol) = run(case, method, rtol);
        let s = sol.stats;
        println!(
            "{} {method:?} rtol {rtol:e}: scd {d:.2} steps {} rej {} nfev {} njev {} nlu {}",
            case.name, s.naccept, s.nreject, s.nfev, s.njev, s.nlu
        );
        if std::env::var("MEASURE").is_err() {
            assert!(
                d >= -rtol.log10() - margins[k],
                "{} {method:?} rtol {rtol}: scd {d}",
                case.name
            );
        }
    }
}

// Margins (digits below the promised -log10(rtol), for rtol 1e-4, 1e-6,
// 1e-8): measured scd (printed by `MEASURE=1 cargo test --test
// stiff_accuracy -- --nocapture`) minus 0.5 digit of slack against
// floating-point differences between platforms, floored at zero. Measured
// with the default `ToleranceMode::Calibrated`:
//   Radau5  HIRES 5.37 7.59 9.92 | VDPOL 6.68 9.10 11.51 | ROBER 6.93 9.88 11.90
//   Rodas5P HIRES 7.70 10.11 11.80 | VDPOL 7.27 9.25 11.18 | ROBER 7.50 9.38 11.33
//   Bdf     HIRES 5.99 8.67 11.23 | VDPOL 5.95 8.84 11.47 | ROBER 6.05 8.46 10.88
// All three exceed the promise everywhere (margins 0; they were 1.0, 0.6
// and up to 1.6 before the tolerances were calibrated). BDF's lead is the
// smallest (1.95 digits, VDPOL at 1e-4).

#[test]
fn radau5_test_set() {
    check(Method::Radau5, &HIRES, [0.0, 0.0, 0.0]);
    check(Method::Radau5, &VDPOL, [0.0, 0.0, 0.0]);
    check(Method::Radau5, &ROBER, [0.0, 0.0, 0.0]);
}

#[test]
fn rodas5p_test_set() {
    check(Method::Rodas5P, &HIRES, [0.0, 0.0, 0.0]);
    check(Method::Rodas5P, &VDPOL, [0.0, 0.0, 0.0]);
    check(Method::Rodas5P, &ROBER, [0.0, 0.0, 0.0]);
}

#[test]
fn bdf_test_set() {
    check(Method::Bdf, &HIRES, [0.0, 0.0, 0.0]);
    check(Method::Bdf, &VDPOL, [0.0, 0.0, 0.0]);
    check(Method::Bdf, &ROBER, [0.0, 0.0, 0.0]);
}

/// SciPy's Radau scores on the same problems and tolerances, written by
/// `benches/scipy_reference.py --write-scd` (problem, rtol, scd).
const SCIPY_RADAU_SCD: &str = include_str!("data/scipy_radau_scd.csv");

#[test]
fn implicit_methods_reach_scipy_radau_digits() {
    let mut rows = 0;
    for line in SCIPY_RADAU_SCD.lines() {
        if line.starts_with('#') || line.starts_with("problem") || line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let case = match f[0] {
            "hires" => &HIRES,
            "vdpol" => &VDPOL,
            _ => &ROBER,
        };
        let rtol: f64 = f[1].parse().unwrap();
        let scipy: f64 = f[2].parse().unwrap();
        rows += 1;
        for method in [Method::Radau5, Method::Rodas5P, Method::Bdf] {
            let (d, _) = run(case, method, rtol);
            println!(
                "{} {method:?} rtol {rtol:e}: scd {d:.2} vs SciPy Radau {scipy:.2}",
                case.name
            );
            // No slack: the calibration (`ToleranceMode::factor_at`) leaves
            // a measured lead of at least 0.2 digit (Rodas5P, VDPOL, 1e-8;
            // BDF's smallest is 0.32, VDPOL at 1e-6), room for
            // floating-point differences between platforms.
            assert!(
                d >= scipy,
                "{} {method:?} rtol {rtol}: scd {d} < SciPy Radau {scipy}",
                case.name
            );
        }
    }
    assert_eq!(rows, 6, "three problems at rtol 1e-6 and 1e-8");
}

/// BDF at tight local tolerances through VDPOL's jumps. Correcting with
/// the rounded step `t_new - t` (SciPy's `BDF`) instead of the nominal step
/// the differences assume put a relative error of about 1e-6 into every
/// step's increment at t = 0.807 (steps near 1e-10), and the step
/// collapsed there (`StepSizeTooSmall`) from rtol 1e-11 on.
#[test]
fn bdf_passes_vdpol_jumps_at_tight_local_tolerances() {
    for (rtol, promised) in [(1e-11, 9.64), (1e-12, 10.60)] {
        let o = Options::new(Method::Bdf)
            .rtol(rtol)
            .atol(rtol)
            .tolerance_mode(sinew_ode::ToleranceMode::Local);
        let sol = solve(&mut Vdpol, 0.0, 2.0, &VDPOL_Y0, &o)
            .unwrap_or_else(|e| panic!("rtol {rtol}: {e}"));
        let d = scd(sol.last_state().unwrap(), &VDPOL_REF, 1.0);
        println!("vdpol Bdf local rtol {rtol:e}: scd {d:.2} {:?}", sol.stats);
        // Measured scd minus 0.5 digit of slack for platform differences.
        assert!(d >= promised - 0.5, "rtol {rtol}: scd {d}");
    }
}
