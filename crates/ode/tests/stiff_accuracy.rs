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
// floating-point differences between platforms, floored at zero. Measured:
//   Radau5  HIRES 5.07 6.47 7.52 | VDPOL 5.47 6.76 9.00 | ROBER 5.42 7.72 9.57
//   Rodas5P HIRES 3.97 6.73 9.11 | VDPOL 4.69 6.47 8.25 | ROBER 5.09 6.61 8.43
//   Bdf     HIRES 3.03 5.08 7.32 | VDPOL 3.29 5.00 7.15 | ROBER 3.64 5.25 6.90
// BDF is one to one and a half digits short everywhere, exactly as SciPy's
// BDF that it follows (same digits and function counts within 1%, see the
// crate docs): its local error estimate controls the error of one step of a
// multistep recursion whose errors accumulate.
// RADAU5 on HIRES at 1e-8 falls half a digit short: its internal
// tolerance transformation rtol' = 0.1 rtol^(2/3) asks for less than rtol
// at tight tolerances (by design, Hairer & Wanner IV.8). Rodas5P at
// 1e-4 on HIRES is similarly short on the fast transient.

#[test]
fn radau5_test_set() {
    check(Method::Radau5, &HIRES, [0.0, 0.0, 1.0]);
    check(Method::Radau5, &VDPOL, [0.0, 0.0, 0.0]);
    check(Method::Radau5, &ROBER, [0.0, 0.0, 0.0]);
}

#[test]
fn rodas5p_test_set() {
    check(Method::Rodas5P, &HIRES, [0.6, 0.0, 0.0]);
    check(Method::Rodas5P, &VDPOL, [0.0, 0.1, 0.3]);
    check(Method::Rodas5P, &ROBER, [0.0, 0.0, 0.1]);
}

#[test]
fn bdf_test_set() {
    check(Method::Bdf, &HIRES, [1.5, 1.5, 1.2]);
    check(Method::Bdf, &VDPOL, [1.3, 1.5, 1.4]);
    check(Method::Bdf, &ROBER, [0.9, 1.3, 1.6]);
}
