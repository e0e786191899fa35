//! The whole pipeline on the tutorial's arm-and-lever model, stage by stage: derive natively (and
//! the n-link pendulum on a cart, n = 5, 10, 25, for scale), import the SymPy export, compile
//! (with and without the Jacobian kernel), one `(M, F)` evaluation, one right-hand side
//! `ẋ = M⁻¹F`, the 3 s `biceps_pulse` simulation per method at default tolerances, and sweep
//! throughput (64 perturbed-parameter runs through `sinew::simulate`) at 1 and 2 threads. Small
//! sample sizes: the whole bench takes a few minutes. Run with `cargo bench --bench pipeline`;
//! the kernel against the C baselines is `benches/tutorial_kernel.rs`, the SymPy + SciPy,
//! CasADi and diffsol counterparts are in `benches/compare/` (`run_all.py`).
#![allow(
    missing_docs,
    reason = "criterion_group! generates an undocumented public function"
)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use sinew::ode::{Method, System};
use sinew::{
    BuildOptions, CompiledModel, InitOptions, ModelParts, ModelSystem, OdeModel, SimOptions,
};
use sinew::{InputSchedule, Scenario};
use sinew_mech::World;
use sinew_mech::models::n_link_pendulum_on_cart;

fn parameter_index(compiled: &CompiledModel, name: &str) -> usize {
    compiled
        .parameter_names
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("the tutorial model has a parameter {name}"))
}

/// Kane's method on PyDy's n-link pendulum on a cart, to the model `M ẋ = F`.
fn n_link_chain(n: usize) -> OdeModel {
    let w = World::new();
    let m = n_link_pendulum_on_cart(&w, n, false, false).expect("derives");
    let states: Vec<_> = m.q.iter().chain(&m.u).copied().collect();
    let parts = ModelParts {
        name: format!("n_link_pendulum_on_cart_{n}"),
        parameter_values: vec![1.0; m.parameters.len()],
        initial_state: vec![0.0; states.len()],
        mass_matrix: m.kane.mass_matrix_full().expect("M").to_rows(),
        forcing: m.kane.forcing_full().expect("F").into_vec(),
        states,
        parameters: m.parameters.clone(),
        ..ModelParts::default()
    };
    OdeModel::from_parts(w.into_arena(), parts).expect("a valid model")
}

fn biceps_pulse() -> InputSchedule {
    InputSchedule::piecewise_constant(
        vec![0.5, 1.5],
        vec![vec![0.0, 0.0], vec![0.8, 0.0], vec![0.0, 0.0]],
    )
}

fn pipeline(c: &mut Criterion) {
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));

    g.bench_function("derive tutorial (native)", |b| {
        b.iter(|| sinew::tutorial::arm_lever().expect("derives"))
    });
    for n in [5, 10, 25] {
        g.bench_function(format!("derive n-link pendulum on cart, n = {n}"), |b| {
            b.iter(|| n_link_chain(black_box(n)))
        });
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm_lever.json");
    let text = std::fs::read_to_string(path).expect("tests/data/arm_lever.json");
    g.bench_function("import arm_lever.json", |b| {
        b.iter(|| sinew::import::parse_model(black_box(&text)).expect("valid model"))
    });

    let (model, _) = sinew::tutorial::arm_lever().expect("derives");
    g.bench_function("compile without Jacobian", |b| {
        b.iter(|| CompiledModel::build(&model, BuildOptions { jacobian: false }).expect("builds"))
    });
    g.bench_function("compile with Jacobian", |b| {
        b.iter(|| CompiledModel::build(&model, BuildOptions { jacobian: true }).expect("builds"))
    });

    let x0 = sinew::consistent_state(
        &model,
        &model.initial_state,
        &model.parameter_values,
        InitOptions::default(),
    )
    .expect("consistent");
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: true }).expect("builds");
    let p = compiled.parameter_values.clone();

    g.sample_size(50).measurement_time(Duration::from_secs(2));
    let mut mf = compiled.mass_forcing.evaluator();
    mf.input_mut(0)[0] = 0.0;
    mf.input_mut(1).copy_from_slice(&x0);
    mf.input_mut(2).copy_from_slice(&[0.8, 0.0]);
    mf.input_mut(3).copy_from_slice(&p);
    g.bench_function("(M, F) kernel evaluation", |b| {
        b.iter(|| {
            mf.input_mut(1)[0] = black_box(x0[0]);
            mf.run();
            black_box(mf.output(1)[4])
        })
    });
    let mut sys = ModelSystem::new(&compiled, &p, InputSchedule::constant(vec![0.8, 0.0]));
    let mut dx = vec![0.0; compiled.n_states()];
    g.bench_function("rhs xdot = M^-1 F", |b| {
        b.iter(|| {
            sys.rhs(0.0, black_box(&x0), &mut dx);
            black_box(dx[4])
        })
    });

    g.sample_size(10).measurement_time(Duration::from_secs(3));
    let scenario = Scenario {
        t_span: Some([0.0, 3.0]),
        t_eval: Some((0..=300).map(|i| i as f64 * 0.01).collect()),
        initial_state: Some(x0.clone().into()),
        input_schedule: Some(biceps_pulse()),
        ..Default::default()
    };
    for method in Method::ALL {
        let name = method.name();
        let opts = SimOptions {
            method,
            ..SimOptions::default()
        };
        match sinew::simulate(&compiled, &scenario, &opts) {
            Ok(t) => eprintln!(
                "biceps_pulse {name}: nfev {}, naccept {}, nreject {}",
                t.stats.nfev, t.stats.naccept, t.stats.nreject
            ),
            Err(e) => {
                eprintln!("biceps_pulse {name}: skipped ({e})");
                continue;
            }
        }
        g.bench_function(format!("simulate biceps_pulse 3 s {name}"), |b| {
            b.iter(|| sinew::simulate(&compiled, &scenario, &opts).expect("simulates"))
        });
    }

    // Sweep throughput: 256 biceps runs with the lever stiffness k and the biceps' peak isometric
    // force perturbed (neither changes the consistent initial configuration), on the shared
    // compiled model, on a rayon pool of 1 or 2 threads with one `sinew::Simulator` per worker
    // (as `examples/sweep.rs` runs them; 256 runs, so the last run's wait is a small share).
    let fast = CompiledModel::build(&model, BuildOptions { jacobian: false }).expect("builds");
    let k_index = parameter_index(&fast, "k");
    let f_index = parameter_index(&fast, "F_M_max_biceps");
    let runs: Vec<Scenario> = (0..256)
        .map(|i| {
            let mut p = fast.parameter_values.clone();
            p[k_index] = 1.0 + 9.0 * (i % 16) as f64 / 15.0;
            p[f_index] *= 0.7 + 0.6 * (i / 16) as f64 / 15.0;
            Scenario {
                parameter_values: Some(p.into()),
                ..scenario.clone()
            }
        })
        .collect();
    let opts = SimOptions::default();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        g.bench_function(format!("sweep 256 runs, {threads} thread(s)"), |b| {
            b.iter(|| {
                pool.install(|| {
                    runs.par_iter()
                        .map_init(
                            || sinew::Simulator::new(&fast),
                            |sim, sc| sim.simulate(sc, &opts).expect("simulates").t.len(),
                        )
                        .sum::<usize>()
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
