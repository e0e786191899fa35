//! Accuracy of the explicit methods on the Arenstorf orbit, a Kepler orbit
//! and the Test Set's Pleiades (PLEI), scored in significant correct digits
//! (see `common::scd`).

mod common;
use common::*;
use sinew_ode::{Method, Options, solve};

fn arenstorf_scd(method: Method, rtol: f64) -> (f64, usize) {
    // atol = rtol: all components are O(1), so scd is a relative measure.
    let o = Options::new(method).rtol(rtol).atol(rtol);
    let sol = solve(&mut Arenstorf, 0.0, ARENSTORF_PERIOD, &ARENSTORF_Y0, &o).unwrap();
    (
        scd(sol.last_state().unwrap(), &ARENSTORF_Y0, 1.0),
        sol.stats.nfev,
    )
}

fn kepler_scd(method: Method, rtol: f64, e: f64, t1: f64) -> (f64, f64, f64) {
    let o = Options::new(method).rtol(rtol).atol(rtol);
    let y0 = kepler_y0(e);
    let sol = solve(&mut Kepler, 0.0, t1, &y0, &o).unwrap();
    let y = sol.last_state().unwrap();
    let d = scd(y, &kepler_exact(e, t1), 1.0);
    let de = (kepler_energy(y) - kepler_energy(&y0)).abs();
    let dl = (kepler_angular_momentum(y) - kepler_angular_momentum(&y0)).abs();
    (d, de, dl)
}

/// Digits promised by a tolerance: -log10(rtol). The margins (digits below
/// promised) were set from the measured digits (printed with
/// `MEASURE=1 cargo test --test explicit_accuracy -- --nocapture`) plus 0.5
/// digit of slack. They are large because rtol bounds the *local* error per
/// step while these scores are *global* errors: the Arenstorf orbit has two
/// close approaches to the primary where errors are amplified by orders of
/// magnitude (Hairer–Nørsett–Wanner I, Fig. II.4.2), and the Kepler phase
/// error grows linearly over the three periods integrated.
fn promised(rtol: f64) -> f64 {
    -rtol.log10()
}

#[test]
fn arenstorf_digits() {
    for (method, margins) in [
        // measured margins (digits below promised) for rtol 1e-4, 1e-6, 1e-8
        (Method::Dopri5, [3.5, 5.0, 4.5]),
        // Tsit5 measured -0.13, 1.57, 4.02 (the loose run loses the orbit at
        // the first close approach, as DOPRI5's nearly does)
        (Method::Tsit5, [4.63, 4.93, 4.48]),
        (Method::Dop853, [2.8, 4.3, 4.4]),
    ] {
        for (k, rtol) in [1e-4, 1e-6, 1e-8].into_iter().enumerate() {
            let (d, nfev) = arenstorf_scd(method, rtol);
            println!("arenstorf {method:?} rtol {rtol:e}: scd {d:.2} nfev {nfev}");
            if std::env::var("MEASURE").is_err() {
                assert!(
                    d >= promised(rtol) - margins[k],
                    "{method:?} rtol {rtol}: scd {d}"
                );
            }
        }
    }
}

#[test]
fn kepler_digits_and_invariants() {
    let e = 0.6;
    let t1 = 20.0;
    for (method, margins) in [
        (Method::Dopri5, [3.3, 3.0, 2.1]),
        // Tsit5 measured 1.69, 4.97, 6.17
        (Method::Tsit5, [2.81, 1.53, 2.33]),
        (Method::Dop853, [1.4, 2.5, 2.6]),
    ] {
        for (k, rtol) in [1e-4, 1e-6, 1e-8].into_iter().enumerate() {
            let (d, de, dl) = kepler_scd(method, rtol, e, t1);
            println!("kepler {method:?} rtol {rtol:e}: scd {d:.2} dE {de:.1e} dL {dl:.1e}");
            if std::env::var("MEASURE").is_err() {
                assert!(
                    d >= promised(rtol) - margins[k],
                    "{method:?} rtol {rtol}: scd {d}"
                );
            }
            // Invariants drift no more than the solution error does (the
            // methods are not symplectic; drift is at the global-error level).
            let tol = 10f64.powf(-(promised(rtol) - margins[k]));
            if std::env::var("MEASURE").is_err() {
                assert!(
                    de < tol && dl < tol,
                    "{method:?} rtol {rtol}: dE {de} dL {dl}"
                );
            }
        }
    }
}

#[test]
fn pleiades_digits() {
    // atol = rtol: positions and velocities are O(1). The close encounters
    // amplify the local errors, so the global digits fall well below the
    // promise, as for every code on PLEI: SciPy's DOP853 scores 4.42, 6.06
    // and 10.98 at rtol 1e-6, 1e-8 and 1e-13 (the last confirms the
    // reference values).
    for (method, margins) in [
        // digits below promised for rtol 1e-4, 1e-6, 1e-8: measured (1.06,
        // 2.96, 5.52 and 2.61, 3.72, 5.79) minus 0.5 of slack
        (Method::Dopri5, [3.44, 3.54, 2.98]),
        // Tsit5 measured 1.47, 3.67, 6.15
        (Method::Tsit5, [3.03, 2.83, 2.35]),
        (Method::Dop853, [1.89, 2.78, 2.71]),
    ] {
        for (k, rtol) in [1e-4, 1e-6, 1e-8].into_iter().enumerate() {
            let o = Options::new(method).rtol(rtol).atol(rtol);
            let sol = solve(&mut Plei, 0.0, PLEI_T1, &PLEI_Y0, &o).unwrap();
            let d = scd(sol.last_state().unwrap(), &PLEI_REF, 1.0);
            println!(
                "pleiades {method:?} rtol {rtol:e}: scd {d:.2} nfev {}",
                sol.stats.nfev
            );
            if std::env::var("MEASURE").is_err() {
                assert!(
                    d >= promised(rtol) - margins[k],
                    "{method:?} rtol {rtol}: scd {d}"
                );
            }
        }
    }
}
