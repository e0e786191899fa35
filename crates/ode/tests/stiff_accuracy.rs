//! Accuracy of the stiff methods on the Test Set for IVP Solvers problems
//! HIRES, VDPOL (eps = 1e-6), ROBER (to t = 1e11), OREGO and POLLU, scored in
//! significant correct digits (`common::scd`, the Test Set's mixed error
//! `-log10 max_i |y_i - ref_i| / (atol/rtol + |ref_i|)`), with the
//! atol/rtol ratio each problem is run at.

mod common;
use common::*;
use sinew_ode::{Method, Options, Solution, solve};

/// The Test Set problem called `name` (`common::test_set_problems`).
fn problem(name: &str) -> Problem {
    test_set_problems()
        .into_iter()
        .find(|p| p.name == name)
        .expect("a Test Set problem")
}

fn run(name: &str, method: Method, rtol: f64) -> (f64, Solution) {
    let p = problem(name);
    let o = Options::new(method).rtol(rtol).atol(rtol * p.ratio);
    let sol = solve(&mut *(p.make)(), 0.0, p.t1, p.y0, &o).unwrap();
    (scd(sol.last_state().unwrap(), p.reference, p.ratio), sol)
}

fn check(method: Method, name: &str, margins: [f64; 3]) {
    for (k, rtol) in [1e-4, 1e-6, 1e-8].into_iter().enumerate() {
        let (d, sol) = run(name, method, rtol);
        let s = sol.stats;
        println!(
            "{} {method:?} rtol {rtol:e}: scd {d:.2} steps {} rej {} nfev {} njev {} nlu {}",
            name, s.naccept, s.nreject, s.nfev, s.njev, s.nlu
        );
        if std::env::var("MEASURE").is_err() {
            assert!(
                d >= -rtol.log10() - margins[k],
                "{name} {method:?} rtol {rtol}: scd {d}"
            );
        }
    }
}

// Margins (digits below the promised -log10(rtol), for rtol 1e-4, 1e-6,
// 1e-8): measured scd (printed by `MEASURE=1 cargo test --test
// stiff_accuracy -- --nocapture`) minus 0.5 digit of slack against
// floating-point differences between platforms, floored at zero. Measured
// with the default `ToleranceMode::Calibrated`:
//   Radau5  HIRES 6.47 7.95 10.47 | VDPOL 6.76 9.87 12.15 | ROBER 7.72 10.42 12.37
//           OREGO 6.47 8.48 10.94 | POLLU 4.04 7.67 11.25
//   Rodas5P HIRES 7.70 10.11 11.80 | VDPOL 7.27 9.25 11.24 | ROBER 7.50 9.38 11.33
//           OREGO 7.47 9.63 11.74 | POLLU 8.06 9.49 11.87
//   Bdf     HIRES 5.99 8.67 11.23 | VDPOL 5.95 8.84 11.47 | ROBER 6.05 8.46 10.88
//           OREGO 4.95 7.47 9.96 | POLLU 6.40 9.02 11.46
// Every case meets the promise; only RADAU5 on POLLU at 1e-4 is within 0.5
// digit of it (a run of 22 steps whose error depends on where they fall:
// 4.0 to 5.5 digits for initial steps from 1e-12 to 1e-5), hence its margin.

const PROBLEMS: [&str; 5] = ["hires", "vdpol", "rober", "orego", "pollu"];

#[test]
fn radau5_test_set() {
    for name in PROBLEMS {
        let m = if name == "pollu" {
            [0.46, 0.0, 0.0]
        } else {
            [0.0; 3]
        };
        check(Method::Radau5, name, m);
    }
}

#[test]
fn rodas5p_test_set() {
    for name in PROBLEMS {
        check(Method::Rodas5P, name, [0.0; 3]);
    }
}

#[test]
fn bdf_test_set() {
    for name in PROBLEMS {
        check(Method::Bdf, name, [0.0; 3]);
    }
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
        let name = f[0];
        let rtol: f64 = f[1].parse().unwrap();
        let scipy: f64 = f[2].parse().unwrap();
        rows += 1;
        for method in [Method::Radau5, Method::Rodas5P, Method::Bdf] {
            let (d, _) = run(name, method, rtol);
            println!("{name} {method:?} rtol {rtol:e}: scd {d:.2} vs SciPy Radau {scipy:.2}");
            // No slack: the calibration (`ToleranceMode::factor_at`) leaves
            // a measured lead of at least 0.15 digit (BDF, OREGO, 1e-8; next
            // Rodas5P, VDPOL, 1e-8, 0.26), room for floating-point
            // differences between platforms.
            assert!(
                d >= scipy,
                "{name} {method:?} rtol {rtol}: scd {d} < SciPy Radau {scipy}"
            );
        }
    }
    assert_eq!(rows, 10, "five problems at rtol 1e-6 and 1e-8");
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
