//! Digits and work of one stiff method on the Test Set problems HIRES,
//! ROBER, VDPOL, OREGO and POLLU (`common::test_set_problems`) over a range
//! of tolerances, as in the crate docs' work–precision notes.
//!
//! `cargo run --release -p sinew-ode --example tolerance_scan -- [bdf|radau5|rodas5p] [local|scipy-digits]`
//!
//! `local` scans rtol 1e-8 … 1e-14 with [`ToleranceMode::Local`] (the
//! method's own error target, the default); `scipy-digits` scans the user
//! tolerances 1e-4, 1e-6, 1e-8 with [`ToleranceMode::TightenToScipyRadauDigits`]. `atol = ratio * rtol` per problem.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use sinew_ode::{Method, Options, Solver, ToleranceMode};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method = match args.get(1).map(String::as_str) {
        Some("radau5") => Method::Radau5,
        Some("rodas5p") => Method::Rodas5P,
        _ => Method::Bdf,
    };
    let mode = match args.get(2).map(String::as_str) {
        Some("scipy-digits") => ToleranceMode::TightenToScipyRadauDigits,
        _ => ToleranceMode::Local,
    };
    let problems = test_set_problems();
    let rtols: Vec<f64> = match mode {
        ToleranceMode::Local => (8..=14).map(|k| 10f64.powi(-k)).collect(),
        _ => vec![1e-4, 1e-6, 1e-8],
    };
    for p in &problems {
        for &rtol in &rtols {
            let o = Options::new(method)
                .rtol(rtol)
                .atol(rtol * p.ratio)
                .t_eval(vec![p.t1])
                .tolerance_mode(mode);
            let mut solver = Solver::new(p.y0.len());
            let mut sys = (p.make)();
            let start = std::time::Instant::now();
            let result = solver.solve(&mut *sys, 0.0, p.t1, p.y0, &o);
            let elapsed = start.elapsed();
            match result {
                Ok(sol) => {
                    let d = scd(sol.last_state().unwrap(), p.reference, p.ratio);
                    let s = sol.stats;
                    println!(
                        "{} {method:?} rtol={rtol:e} scd={d:.2} steps={} rejected={} nfev={} njev={} nlu={} {elapsed:?}",
                        p.name, s.naccept, s.nreject, s.nfev, s.njev, s.nlu
                    );
                }
                Err(e) => println!("{} {method:?} rtol={rtol:e} failed: {e}", p.name),
            }
        }
    }
}
