//! Work-precision benchmark of the stiff methods on the Test Set problems
//! HIRES, ROBER, VDPOL (eps = 1e-6), OREGO and POLLU at rtol 1e-6 and 1e-8.
//!
//! Run: `cargo bench -p sinew-ode --bench work_precision`. For each case the
//! scored digits (Test Set mixed-error scd, see `tests/common/mod.rs`) and
//! work counters are printed once before timing.

#![allow(missing_docs)]

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use criterion::{Criterion, criterion_group, criterion_main};
use sinew_ode::{Method, Options, Solution, Solver};
use std::hint::black_box;
use std::time::Duration;

fn run(solver: &mut Solver, p: &Problem, o: &Options) -> Solution {
    let mut sys = (p.make)();
    solver.solve(&mut *sys, 0.0, p.t1, p.y0, o).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("work_precision");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(300));
    group.measurement_time(Duration::from_secs(2));
    for p in test_set_problems() {
        for method in [Method::Radau5, Method::Rodas5P, Method::Bdf] {
            for rtol in [1e-6, 1e-8] {
                // Only the final state is needed: output at t1 alone.
                let o = Options::new(method)
                    .rtol(rtol)
                    .atol(rtol * p.ratio)
                    .t_eval(vec![p.t1]);
                let mut solver = Solver::new(p.y0.len());
                let sol = run(&mut solver, &p, &o);
                let d = scd(sol.last_state().unwrap(), p.reference, p.ratio);
                let s = sol.stats;
                println!(
                    "WP {} {:?} rtol={rtol:e} scd={d:.2} steps={} rejected={} nfev={} njev={} nlu={}",
                    p.name, method, s.naccept, s.nreject, s.nfev, s.njev, s.nlu
                );
                let id = format!("{}/{:?}/rtol={rtol:e}", p.name, method);
                group.bench_function(id, |b| b.iter(|| black_box(run(&mut solver, &p, &o))));
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
