//! Evaluation time of synthetic model-like kernels (about 10^3, 10^4, 10^5 IR operations): the JIT
//! through an [`Evaluator`] (parameters fixed, so the prelude is skipped), the two-lane variant
//! (two argument sets per call), and, with `--features c-baseline`, the same IR emitted as C and
//! compiled by gcc -O2 (sizes 1k and 10k; gcc needs minutes for 100k).
//! `cargo bench -p sinew-jit --bench eval [--features c-baseline]`.
//!
//! `eval/tutorial_like/*` is the kernel of issue #3, with the tutorial arm model's mix (≈580
//! arithmetic operations, 8 `exp`, 4 `sincos`, 2 `tanh`, 2 `log`, 6 `sqrt`): the scalar kernel
//! (library calls), the scalar kernel with `inline_math`, and the two-lane kernel evaluating two
//! argument sets per call. Throughput ratio = 2 × scalar time / two-lane time (target ≥ 1.6).
#![allow(missing_docs)] // `criterion_group!` generates an undocumented `pub fn`

use sinew_jit_testkit as common;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sinew_jit::{CompileOptions, Ir, Kernel};

fn fill(ev: &mut sinew_jit::Evaluator, inputs: &[Vec<f64>]) {
    for (i, x) in inputs.iter().enumerate() {
        ev.input_mut(i).copy_from_slice(x);
    }
}

/// Call overhead on a tiny kernel (a pendulum: 2 outputs, one `sin`).
fn tiny(c: &mut Criterion) {
    use sinew_jit::KernelSpec;
    let a = sinew_sym::Arena::new();
    let (q, qd) = (a.dynamic("q"), a.dynamic_derivative("q", 1));
    let (l, g) = (a.symbol("l"), a.symbol("g"));
    let acc = a.mul(a.neg(a.div(g, l)), a.sin(q));
    let spec = KernelSpec::new("pendulum")
        .input("x", [q, qd])
        .params("p", [l, g])
        .output("xdot", [qd, acc]);
    let k = Kernel::compile(&a, &spec).unwrap();
    let mut ev = k.evaluator();
    ev.input_mut(0).copy_from_slice(&[0.5, 0.1]);
    ev.input_mut(1).copy_from_slice(&[2.0, 9.81]);
    let mut grp = c.benchmark_group("eval");
    grp.bench_function("pendulum/evaluator", |b| {
        b.iter(|| {
            ev.input_mut(0)[0] += 1e-12;
            ev.run();
            ev.output(0)[1]
        })
    });
    let mut x = [0.5, 0.1];
    let mut out = [0.0; 2];
    grp.bench_function("pendulum/checked_eval", |b| {
        b.iter(|| {
            x[0] += 1e-12;
            k.eval(&[&x, &[2.0, 9.81]], &mut [&mut out]).unwrap();
            out[1]
        })
    });
    grp.finish();
}

/// The tutorial-mix kernel (issue #3): scalar vs scalar-inline vs two lanes.
fn tutorial_like(c: &mut Criterion) {
    let s = common::tutorial_like(common::TUTORIAL_FILLER, 7);
    let ir = Ir::lower(&s.arena, &s.spec).unwrap();
    eprintln!("eval/tutorial_like: {}", ir.op_counts());
    let opts = |x2, inline_math| CompileOptions {
        x2,
        inline_math,
        ..CompileOptions::default()
    };
    let k = Kernel::from_ir(ir.clone(), &opts(true, false)).unwrap();
    let k_inline = Kernel::from_ir(ir, &opts(false, true)).unwrap();
    let inputs = common::synthetic_inputs(&s, 3);
    let mut g = c.benchmark_group("eval");
    for (label, k) in [("scalar", &k), ("scalar_inline", &k_inline)] {
        let mut ev = k.evaluator();
        fill(&mut ev, &inputs);
        ev.run();
        assert!(ev.output(0).iter().all(|x| x.is_finite()));
        g.bench_function(BenchmarkId::new("tutorial_like", label), |b| {
            b.iter(|| {
                ev.input_mut(1)[0] += 1e-12;
                ev.run();
                ev.output(0)[0]
            })
        });
    }
    let mut ev2 = k.evaluator_x2().unwrap();
    let other = common::synthetic_inputs(&s, 4);
    for (i, (x, y)) in inputs.iter().zip(&other).enumerate() {
        ev2.set_lane(0, i, x).unwrap();
        ev2.set_lane(1, i, y).unwrap();
    }
    ev2.run();
    g.bench_function(BenchmarkId::new("tutorial_like", "x2_two_sets"), |b| {
        b.iter(|| {
            ev2.input_mut(1)[0][1] += 1e-12;
            ev2.run();
            ev2.output(0)[0][0]
        })
    });
    g.finish();
}

fn eval(c: &mut Criterion) {
    let mut g = c.benchmark_group("eval");
    for (label, name, nodes) in [
        ("1k", "synthetic_1k", 200),
        ("10k", "synthetic_10k", 2000),
        ("100k", "synthetic_100k", 20_000),
    ] {
        let s = common::synthetic_named(nodes, 1, name);
        let ir = Ir::lower(&s.arena, &s.spec).unwrap();
        eprintln!("eval/{label}: {}", ir.op_counts());
        let k = Kernel::from_ir(
            ir,
            &CompileOptions {
                x2: true,
                ..CompileOptions::default()
            },
        )
        .unwrap();
        let inputs = common::synthetic_inputs(&s, 2);
        let mut ev = k.evaluator();
        fill(&mut ev, &inputs);
        ev.run();
        g.bench_function(BenchmarkId::new("jit", label), |b| {
            b.iter(|| {
                ev.input_mut(1)[0] += 1e-12;
                ev.run();
                ev.output(0)[0]
            })
        });
        let mut ev2 = k.evaluator_x2().unwrap();
        for (i, x) in inputs.iter().enumerate() {
            ev2.set_lane(0, i, x).unwrap();
            ev2.set_lane(1, i, x).unwrap();
        }
        ev2.run();
        g.bench_function(BenchmarkId::new("jit_x2_two_sets", label), |b| {
            b.iter(|| {
                ev2.input_mut(1)[0][1] += 1e-12;
                ev2.run();
                ev2.output(0)[0][0]
            })
        });
        #[cfg(feature = "c-baseline")]
        if let Some(f) = c_baseline::get(name) {
            let mut out = vec![0.0; k.outputs()[0].len];
            let mut cache = vec![0.0; k.ir().cache_len()];
            let mut ins = inputs.clone();
            c_baseline::prelude(f, &ins, &mut cache);
            c_baseline::main(f, &ins, &cache, &mut out);
            fill(&mut ev, &ins);
            ev.run();
            let fresh = out
                .iter()
                .zip(ev.output(0))
                .all(|(a, b)| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
            if !fresh {
                eprintln!(
                    "WARNING: benches/c/{name}.c is stale (differs from the JIT); \
                     regenerate with `cargo run -p sinew-jit --example emit`"
                );
            }
            g.bench_function(BenchmarkId::new("gcc_O2", label), |b| {
                b.iter(|| {
                    ins[1][0] += 1e-12;
                    c_baseline::main(f, &ins, &cache, &mut out);
                    out[0]
                })
            });
        }
    }
    g.finish();
}

/// The gcc-compiled baseline (`build.rs` links it with `--features c-baseline`).
#[cfg(feature = "c-baseline")]
mod c_baseline {
    type Prelude = unsafe extern "C" fn(*const f64, *const f64, *const f64, *const f64, *mut f64);
    type Main =
        unsafe extern "C" fn(*const f64, *const f64, *const f64, *const f64, *const f64, *mut f64);

    unsafe extern "C" {
        fn synthetic_1k_prelude(
            t: *const f64,
            x: *const f64,
            r: *const f64,
            p: *const f64,
            c: *mut f64,
        );
        fn synthetic_1k(
            t: *const f64,
            x: *const f64,
            r: *const f64,
            p: *const f64,
            c: *const f64,
            f: *mut f64,
        );
        fn synthetic_10k_prelude(
            t: *const f64,
            x: *const f64,
            r: *const f64,
            p: *const f64,
            c: *mut f64,
        );
        fn synthetic_10k(
            t: *const f64,
            x: *const f64,
            r: *const f64,
            p: *const f64,
            c: *const f64,
            f: *mut f64,
        );
    }

    pub fn get(name: &str) -> Option<(Prelude, Main)> {
        match name {
            "synthetic_1k" => Some((synthetic_1k_prelude as Prelude, synthetic_1k as Main)),
            "synthetic_10k" => Some((synthetic_10k_prelude as Prelude, synthetic_10k as Main)),
            _ => None,
        }
    }

    /// Runs the C prelude. The arrays are the bench's own, sized from the same spec the C was
    /// emitted from (the staleness check above catches a mismatch in results).
    pub fn prelude(f: (Prelude, Main), ins: &[Vec<f64>], cache: &mut [f64]) {
        // SAFETY: the C function reads t, x, r, p and writes the cache, with the lengths of the
        // spec it was generated from, which built these vectors.
        unsafe {
            (f.0)(
                ins[0].as_ptr(),
                ins[1].as_ptr(),
                ins[2].as_ptr(),
                ins[3].as_ptr(),
                cache.as_mut_ptr(),
            )
        }
    }

    pub fn main(f: (Prelude, Main), ins: &[Vec<f64>], cache: &[f64], out: &mut [f64]) {
        // SAFETY: as for `prelude`; writes only `out`.
        unsafe {
            (f.1)(
                ins[0].as_ptr(),
                ins[1].as_ptr(),
                ins[2].as_ptr(),
                ins[3].as_ptr(),
                cache.as_ptr(),
                out.as_mut_ptr(),
            )
        }
    }
}

criterion_group!(benches, tiny, tutorial_like, eval);
criterion_main!(benches);
