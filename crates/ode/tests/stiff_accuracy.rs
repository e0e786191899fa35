//! Accuracy of the stiff methods on the Test Set for IVP Solvers problems
//! HIRES, VDPOL (eps = 1e-6), ROBER (to t = 1e11), OREGO and POLLU, scored in
//! significant correct digits (`common::scd`, the Test Set's mixed error
//! `-log10 max_i |y_i - ref_i| / (atol/rtol + |ref_i|)`), with the
//! atol/rtol ratio each problem is run at.

mod common;
use common::*;
use sinew_ode::{Method, Options, Solution, ToleranceMode, solve};

/// The Test Set problem called `name` (`common::test_set_problems`).
fn problem(name: &str) -> Problem {
    test_set_problems()
        .into_iter()
        .find(|p| p.name == name)
        .expect("a Test Set problem")
}

fn run(name: &str, method: Method, rtol: f64, mode: ToleranceMode) -> (f64, Solution) {
    let p = problem(name);
    let o = Options::new(method)
        .rtol(rtol)
        .atol(rtol * p.ratio)
        .tolerance_mode(mode);
    let sol = solve(&mut *(p.make)(), 0.0, p.t1, p.y0, &o).unwrap();
    (scd(sol.last_state().unwrap(), p.reference, p.ratio), sol)
}

fn check(method: Method, name: &str, margin: f64) {
    for rtol in [1e-4, 1e-6, 1e-8] {
        let (d, sol) = run(name, method, rtol, ToleranceMode::Local);
        let s = sol.stats;
        println!(
            "{} {method:?} rtol {rtol:e}: scd {d:.2} steps {} rej {} nfev {} njev {} nlu {}",
            name, s.naccept, s.nreject, s.nfev, s.njev, s.nlu
        );
        if std::env::var("MEASURE").is_err() {
            assert!(
                d >= -rtol.log10() - margin,
                "{name} {method:?} rtol {rtol}: scd {d}"
            );
        }
    }
}

// The default `ToleranceMode::Local`: rtol and atol are the local error
// target as given. Measured scd (printed by `MEASURE=1 cargo test --test
// stiff_accuracy -- --nocapture`) at rtol 1e-4, 1e-6, 1e-8:
//   Radau5  HIRES 5.29 7.27 9.30 | VDPOL 6.36 8.63 10.93 | ROBER 6.01 9.45 11.44
//           OREGO 4.84 7.28 9.69 | POLLU 3.44 5.59 8.12
//   Rodas5P HIRES 3.97 6.73 9.11 | VDPOL 4.69 6.47 8.25 | ROBER 5.09 6.61 8.43
//           OREGO 4.46 6.26 8.59 | POLLU 5.92 7.79 8.59
//   Bdf     HIRES 3.03 5.08 7.32 | VDPOL 3.29 5.00 7.14 | ROBER 3.64 5.25 6.90
//           OREGO 2.75 4.18 5.87 | POLLU 4.40 5.71 7.67
// The global error relative to the tolerance, 10^(-log10(rtol) - scd): RADAU5
// 4e-4 to 3.6 (POLLU at 1e-4, a run of 16 steps), Rodas5P 0.01 to 1.1, BDF
// 0.04 to 135 (OREGO at 1e-8: a multistep method's local errors of many steps
// accumulate). Each method's margin is its largest shortfall below
// -log10(rtol) plus 0.5 digit of slack for floating-point differences
// between platforms.

const PROBLEMS: [&str; 5] = ["hires", "vdpol", "rober", "orego", "pollu"];

#[test]
fn radau5_test_set() {
    for name in PROBLEMS {
        check(Method::Radau5, name, 0.56 + 0.5);
    }
}

#[test]
fn rodas5p_test_set() {
    for name in PROBLEMS {
        check(Method::Rodas5P, name, 0.03 + 0.5);
    }
}

#[test]
fn bdf_test_set() {
    for name in PROBLEMS {
        check(Method::Bdf, name, 2.13 + 0.5);
    }
}

/// SciPy's Radau scores on the same problems and tolerances, written by
/// `benches/scipy_reference.py --write-scd` (problem, rtol, scd).
const SCIPY_RADAU_SCD: &str = include_str!("data/scipy_radau_scd.csv");

#[test]
fn tighten_to_scipy_radau_digits_reaches_scipy_radau_digits() {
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
            let (d, _) = run(name, method, rtol, ToleranceMode::TightenToScipyRadauDigits);
            println!("{name} {method:?} rtol {rtol:e}: scd {d:.2} vs SciPy Radau {scipy:.2}");
            // No slack: the mode's factors (`ToleranceMode::factor_at`) leave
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
