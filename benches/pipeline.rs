//! The whole pipeline on the tutorial's arm-and-lever model, stage by stage: derive natively, import
//! the SymPy export, compile (with and without the Jacobian kernel), one `(M, F)` evaluation, one
//! right-hand side `ẋ = M⁻¹F`, the 3 s `biceps_pulse` simulation per method at default
//! tolerances, and sweep throughput (64 runs) at 1 and 2 threads. Small sample sizes: the whole
//! bench takes a few minutes. Run with `cargo bench --bench pipeline`; the SymPy + SciPy
//! counterpart is `benches/compare/tutorial_scipy.py`.
#![allow(
    missing_docs,
    reason = "criterion_group! generates an undocumented public function"
)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use serde_json::json;
use sinew::import::{InputSchedule, Scenario};
use sinew::ode::{Method, System};
use sinew::{BuildOptions, CompiledModel, InitOptions, ModelSystem, SimOptions};

#[allow(dead_code)]
#[path = "../examples/sweep/core.rs"]
mod core;

fn biceps_pulse() -> InputSchedule {
    InputSchedule {
        kind: InputSchedule::PIECEWISE_CONSTANT.into(),
        breaks: vec![0.5, 1.5],
        values: vec![vec![0.0, 0.0], vec![0.8, 0.0], vec![0.0, 0.0]],
    }
}

fn pipeline(c: &mut Criterion) {
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));

    g.bench_function("derive tutorial (native)", |b| {
        b.iter(|| sinew::tutorial::arm_lever().expect("derives"))
    });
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
        initial_state: Some(x0.clone()),
        input_schedule: Some(biceps_pulse()),
        ..Default::default()
    };
    for (name, method) in [
        ("dopri5", Method::Dopri5),
        ("dop853", Method::Dop853),
        ("radau5", Method::Radau5),
        ("rodas5p", Method::Rodas5P),
        ("bdf", Method::Bdf),
    ] {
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

    let spec = core::Spec::parse(
        &json!({
            "parameters": [
                {"name": "k", "low": 1, "high": 10},
                {"name": "level:e_biceps:1", "low": 0.2, "high": 1.0}
            ],
            "design": {"kind": "latin_hypercube", "n": 64, "seed": 1},
            "t_span": [0, 3], "n_samples": 301,
            "input_schedule": biceps_pulse(),
            "metrics": ["final:q1", "max:F_T_biceps", "integral:F_M_biceps"]
        })
        .to_string(),
    )
    .expect("valid spec");
    let fast = CompiledModel::build(&model, BuildOptions { jacobian: false }).expect("builds");
    let plan = core::Plan::new(&spec, &fast).expect("valid plan");
    let runs: Vec<usize> = (0..plan.points.len()).collect();
    for threads in [1, 2] {
        g.bench_function(format!("sweep 64 runs, {threads} thread(s)"), |b| {
            b.iter(|| {
                core::run_sweep(&fast, Some(&model), &plan, &runs, threads, &|| {}).expect("sweeps")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
