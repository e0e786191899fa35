//! Issue #3's kernel benchmark: the tutorial's `(M, F)` kernel (mass matrix and forcing, the
//! activation dynamics `da/dt` included; `tests/data/arm_lever.json`) evaluated side by side, at
//! the same inputs (the first point of `tests/data/arm_lever_checks.json`), by
//!
//! - Sinew's JIT through [`Evaluator::run`](sinew::jit::Evaluator::run) with the parameter
//!   prelude cached (the hot-loop path), through the checked [`Kernel::eval`] (prelude and main
//!   on every call), and through the two-lane `f64x2` evaluator (two points per call);
//! - with `--features c-baseline`: gcc -O2 on Sinew's own C (`crates/jit/benches/c/tutorial_sinew.c`), main
//!   with the prelude cached and prelude + main, and gcc -O2 on SymPy's `cse` + `ccode` C
//!   (`crates/jit/benches/c/tutorial_sympy.c`), which recomputes everything on every call.
//!
//! Also the compile time of each kernel: lowering the `(M, F)` spec to IR, Cranelift on that IR
//! (the issue's "kernel compile ≤ 5 ms" is the sum), and Cranelift on the outputs and Jacobian
//! IRs. After the criterion figures, the scalar JIT, the f64x2 JIT and the two gcc builds are
//! timed again in alternation (2000 rounds of 200 calls each, minimum and median per call, and
//! each minimum relative to SymPy's C), because on a shared machine the load changes between
//! criterion's one-after-the-other measurements and skews their ratios. Last, the explicit
//! right-hand-side kernel scalar vs its two-lane variant, interleaved the same way (the x2
//! throughput ratio). Run with `cargo bench --bench tutorial_kernel --features c-baseline`
//! (`-- rhs`, a filter matching no criterion bench, runs only the interleaved timings).
#![allow(
    missing_docs,
    reason = "criterion_group! generates an undocumented public function"
)]

#[cfg(feature = "c-baseline")]
use sinew::jit::c_baseline;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use sinew::jit::{CompileOptions, Ir, Kernel, KernelSpec, LowerOptions};
use sinew::{BuildOptions, CompiledModel, OdeModel};

const MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm_lever.json");
const CHECKS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/arm_lever_checks.json"
);

/// The `(M, F)` spec as `src/compile.rs` builds it (arrays `t, x, r, p → m, f`).
fn mass_forcing_spec(model: &OdeModel) -> KernelSpec {
    KernelSpec::new("mass_forcing")
        .input("t", [model.time])
        .input("x", model.states.iter().copied())
        .input("r", model.inputs.iter().copied())
        .params("p", model.parameters.iter().copied())
        .output("m", model.mass_matrix.iter().flatten().copied())
        .output("f", model.forcing.iter().copied())
}

/// `(t, x, r)` of the first check point.
fn first_point() -> (f64, Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(CHECKS).expect("tests/data/arm_lever_checks.json");
    let doc: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    let pt = &doc["points"][0];
    let v = |k: &str| -> Vec<f64> {
        pt[k]
            .as_array()
            .expect("an array")
            .iter()
            .map(|x| x.as_f64().expect("a number"))
            .collect()
    };
    (pt["t"].as_f64().expect("t"), v("x"), v("r"))
}

/// A benchmarked function for [`interleaved`].
type Timed<'a> = (&'static str, Box<dyn FnMut() + 'a>);

/// Per-call time of each function measured in alternation: `rounds` rounds, each timing a batch
/// of `batch` calls of every function in turn, so that load changes on a shared machine hit all
/// of them alike (criterion measures one function after the other). Prints, per function, the
/// minimum over the rounds (the undisturbed figure) and the median, and each minimum relative to
/// the last function's. Returns the minima, in order.
fn interleaved(fns: &mut [Timed<'_>], rounds: usize, batch: usize) -> Vec<f64> {
    let mut samples = vec![Vec::with_capacity(rounds); fns.len()];
    for _ in 0..rounds {
        for ((_, f), s) in fns.iter_mut().zip(&mut samples) {
            let start = Instant::now();
            for _ in 0..batch {
                f();
            }
            s.push(start.elapsed().as_secs_f64() * 1e9 / batch as f64);
        }
    }
    for s in &mut samples {
        s.sort_by(f64::total_cmp);
    }
    let last = samples.last().map_or(f64::NAN, |s| s[0]);
    for ((name, _), s) in fns.iter().zip(&samples) {
        eprintln!(
            "interleaved {name}: min {:.0} ns, median {:.0} ns, min / last min {:.2}",
            s[0],
            s[s.len() / 2],
            s[0] / last
        );
    }
    samples.iter().map(|s| s[0]).collect()
}

fn compile(c: &mut Criterion, model: &OdeModel, compiled: &CompiledModel) {
    let mut g = c.benchmark_group("tutorial_kernel/compile");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    let spec = mass_forcing_spec(model);
    g.bench_function("lower (M, F)", |b| {
        b.iter(|| Ir::lower(&model.arena, black_box(&spec)).expect("lowers"))
    });
    let opts = CompileOptions::default();
    g.bench_function("lower + cranelift (M, F)", |b| {
        b.iter(|| {
            let ir = Ir::lower(&model.arena, black_box(&spec)).expect("lowers");
            Kernel::from_ir(ir, &opts).expect("compiles")
        })
    });
    let jacobian = compiled.jacobian.as_ref().expect("built with the Jacobian");
    for (name, k) in [
        ("(M, F)", &compiled.mass_forcing),
        ("outputs", &compiled.outputs),
        ("jacobian", jacobian),
    ] {
        eprintln!("tutorial_kernel {name}: {}", k.ir().op_counts());
        g.bench_function(format!("cranelift {name}"), |b| {
            b.iter_batched(
                || k.ir().clone(),
                |ir| Kernel::from_ir(ir, &opts).expect("compiles"),
                BatchSize::SmallInput,
            )
        });
    }
    // What call pairing costs at compile time (its inline two-lane math is more code).
    let unpaired = CompileOptions {
        pair_calls: false,
        ..CompileOptions::default()
    };
    g.bench_function("cranelift (M, F), calls unpaired", |b| {
        b.iter_batched(
            || compiled.mass_forcing.ir().clone(),
            |ir| Kernel::from_ir(ir, &unpaired).expect("compiles"),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

fn eval(c: &mut Criterion, model: &OdeModel, compiled: &CompiledModel) {
    let mut g = c.benchmark_group("tutorial_kernel/eval");
    g.sample_size(50)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    let (t, x, r) = first_point();
    let p = model.parameter_values.clone();

    let k = &compiled.mass_forcing;
    // An evaluator of `kernel` at the first check point, run once (prelude cached).
    let ready = |kernel: &Kernel| {
        let mut ev = kernel.evaluator();
        for (i, a) in [&[t][..], &x, &r, &p].into_iter().enumerate() {
            ev.set_input(i, a).expect("lengths of the model");
        }
        ev.run();
        ev
    };
    let mut ev = ready(k);
    g.bench_function("jit evaluator (prelude cached)", |b| {
        b.iter(|| {
            ev.input_mut(1)[0] = black_box(x[0]);
            ev.run();
            black_box(ev.output(1)[9])
        })
    });
    let (mut m, mut f) = (vec![0.0; 100], vec![0.0; 10]);
    g.bench_function("jit Kernel::eval (prelude + main, checked)", |b| {
        b.iter(|| {
            k.eval(
                &[&[t], black_box(&x), &r, &p],
                &mut [m.as_mut_slice(), f.as_mut_slice()],
            )
            .expect("lengths of the model");
            black_box(f[9])
        })
    });
    let x2 = Kernel::from_ir(
        k.ir().clone(),
        &CompileOptions {
            x2: true,
            ..CompileOptions::default()
        },
    )
    .expect("compiles");
    let mut ev2 = x2.evaluator_x2().expect("has the x2 variant");
    for lane in 0..2 {
        for (i, a) in [&[t][..], &x, &r, &p].into_iter().enumerate() {
            ev2.set_lane(lane, i, a).expect("lengths of the model");
        }
    }
    ev2.run();
    g.bench_function("jit f64x2 evaluator (two points per call)", |b| {
        b.iter(|| {
            ev2.input_mut(1)[0][1] = black_box(x[0]);
            ev2.run();
            black_box(ev2.output(1)[9][1])
        })
    });

    #[cfg(feature = "c-baseline")]
    eval_c(&mut g, &c_inputs(t, &x, &r, &p));
    g.finish();

    // Library calls only (no two-lane inline pairs) and no fused multiply-adds: the kernel that is
    // bit-identical to the interpreter and to the C file, for what pairing and contraction buy.
    let uncontracted = LowerOptions {
        contract: false,
        ..LowerOptions::default()
    };
    let no_pairing = CompileOptions {
        pair_calls: false,
        ..CompileOptions::default()
    };
    let unpaired = Kernel::from_ir(
        Ir::lower_with(&model.arena, &mass_forcing_spec(model), &uncontracted).expect("lowers"),
        &no_pairing,
    )
    .expect("compiles");
    let mut ev_unpaired = ready(&unpaired);
    // Library calls per lane but fused multiply-adds: the scalar kernel issue #3's f64x2 target
    // was written against (before call pairing made the scalar kernel two-lane in its math).
    let calls = Kernel::from_ir(k.ir().clone(), &no_pairing).expect("compiles");
    let mut ev_calls = ready(&calls);

    // The same calls again, interleaved; SymPy's C (when linked) last, as the reference.
    let mut fns: Vec<Timed<'_>> = vec![
        (
            "jit evaluator, bit-identical (library calls, no fma)",
            Box::new(|| {
                ev_unpaired.input_mut(1)[0] = black_box(x[0]);
                ev_unpaired.run();
                black_box(ev_unpaired.output(1)[9]);
            }),
        ),
        (
            "jit evaluator, library calls (fma, no call pairing)",
            Box::new(|| {
                ev_calls.input_mut(1)[0] = black_box(x[0]);
                ev_calls.run();
                black_box(ev_calls.output(1)[9]);
            }),
        ),
        (
            "jit evaluator (prelude cached)",
            Box::new(|| {
                ev.input_mut(1)[0] = black_box(x[0]);
                ev.run();
                black_box(ev.output(1)[9]);
            }),
        ),
        (
            "jit f64x2 evaluator (two points per call)",
            Box::new(|| {
                ev2.input_mut(1)[0][1] = black_box(x[0]);
                ev2.run();
                black_box(ev2.output(1)[9][1]);
            }),
        ),
    ];
    #[cfg(feature = "c-baseline")]
    {
        use c_baseline::N_X;
        let a = c_inputs(t, &x, &r, &p);
        let b = a.clone();
        let (mut m1, mut f1, mut m2, mut f2) =
            ([0.0; N_X * N_X], [0.0; N_X], [0.0; N_X * N_X], [0.0; N_X]);
        fns.push((
            "gcc -O2 Sinew C (prelude cached)",
            Box::new(move || {
                c_baseline::sinew_main(
                    &a.t,
                    black_box(&a.x),
                    &a.r,
                    &a.p,
                    &a.cache,
                    &mut m1,
                    &mut f1,
                );
                black_box(f1[9]);
            }),
        ));
        fns.push((
            "gcc -O2 SymPy cse+ccode C",
            Box::new(move || {
                c_baseline::tutorial_sympy(&b.t, black_box(&b.x), &b.r, &b.p, &mut m2, &mut f2);
                black_box(f2[9]);
            }),
        ));
    }
    interleaved(&mut fns, 2000, 200);
}

/// The right-hand-side kernel `CompiledModel::rhs` (the hot path of the explicit integrators)
/// against its two-lane variant `CompiledModel::rhs_x2` (two points per call), interleaved; issue
/// #3's "f64x2 kernel ≥ 1.6× the scalar throughput" is `2 · scalar / x2`.
fn rhs(model: &OdeModel, compiled: &CompiledModel) {
    let (t, x, r) = first_point();
    let p = model.parameter_values.clone();
    let mut ev = compiled.rhs.evaluator();
    for (i, a) in [&[t][..], &x, &r, &p].into_iter().enumerate() {
        ev.set_input(i, a).expect("lengths of the model");
    }
    let x2 = compiled.rhs_x2().expect("compiles");
    let mut ev2 = x2.evaluator_x2().expect("has the x2 variant");
    for lane in 0..2 {
        for (i, a) in [&[t][..], &x, &r, &p].into_iter().enumerate() {
            ev2.set_lane(lane, i, a).expect("lengths of the model");
        }
    }
    ev.run();
    ev2.run();
    eprintln!(
        "tutorial rhs main: {}",
        compiled.rhs.ir().main().op_counts()
    );
    let mut fns: Vec<Timed<'_>> = vec![
        (
            "rhs scalar evaluator",
            Box::new(|| {
                ev.input_mut(1)[0] = black_box(x[0]);
                ev.run();
                black_box(ev.output(0)[0]);
            }),
        ),
        (
            "rhs f64x2 evaluator (two points per call)",
            Box::new(|| {
                ev2.input_mut(1)[0][1] = black_box(x[0]);
                ev2.run();
                black_box(ev2.output(0)[0][1]);
            }),
        ),
    ];
    let min = interleaved(&mut fns, 2000, 200);
    eprintln!("rhs x2 throughput vs scalar: {:.2}x", 2.0 * min[0] / min[1]);
}

/// The C baselines' fixed-length input arrays, with the cache of Sinew's prelude filled.
#[cfg(feature = "c-baseline")]
#[derive(Clone)]
struct CInputs {
    t: [f64; 1],
    x: [f64; c_baseline::N_X],
    r: [f64; c_baseline::N_R],
    p: [f64; c_baseline::N_P],
    cache: [f64; c_baseline::CACHE_LEN],
}

#[cfg(feature = "c-baseline")]
fn c_inputs(t: f64, x: &[f64], r: &[f64], p: &[f64]) -> CInputs {
    let mut a = CInputs {
        t: [t],
        x: x.try_into().expect("10 states"),
        r: r.try_into().expect("2 inputs"),
        p: p.try_into().expect("19 parameters"),
        cache: [0.0; c_baseline::CACHE_LEN],
    };
    c_baseline::sinew_prelude(&a.t, &a.x, &a.r, &a.p, &mut a.cache);
    a
}

/// The gcc -O2 baselines in criterion.
#[cfg(feature = "c-baseline")]
fn eval_c(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>, a: &CInputs) {
    use c_baseline::N_X;
    let mut cache = a.cache;
    let (mut m, mut f) = ([0.0; N_X * N_X], [0.0; N_X]);
    g.bench_function("gcc -O2 Sinew C (prelude cached)", |b| {
        b.iter(|| {
            c_baseline::sinew_main(&a.t, black_box(&a.x), &a.r, &a.p, &a.cache, &mut m, &mut f);
            black_box(f[9])
        })
    });
    g.bench_function("gcc -O2 Sinew C (prelude + main)", |b| {
        b.iter(|| {
            c_baseline::sinew_prelude(&a.t, &a.x, &a.r, black_box(&a.p), &mut cache);
            c_baseline::sinew_main(&a.t, black_box(&a.x), &a.r, &a.p, &cache, &mut m, &mut f);
            black_box(f[9])
        })
    });
    g.bench_function("gcc -O2 SymPy cse+ccode C", |b| {
        b.iter(|| {
            c_baseline::tutorial_sympy(&a.t, black_box(&a.x), &a.r, &a.p, &mut m, &mut f);
            black_box(f[9])
        })
    });
}

fn tutorial_kernel(c: &mut Criterion) {
    let model = sinew::import::load_model(MODEL).expect("tests/data/arm_lever.json");
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: true }).expect("builds");
    compile(c, &model, &compiled);
    eval(c, &model, &compiled);
    rhs(&model, &compiled);
}

criterion_group!(benches, tutorial_kernel);
criterion_main!(benches);
