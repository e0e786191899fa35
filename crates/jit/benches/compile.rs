//! Compile time (lowering + Cranelift) of synthetic model-like kernels of about 10^3, 10^4 and
//! 10^5 IR operations: `cargo bench -p sinew-jit --bench compile`.
#![allow(missing_docs)] // `criterion_group!` generates an undocumented `pub fn`

use sinew_jit_testkit as common;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sinew_jit::{CompileOptions, Ir, Kernel};

fn compile(c: &mut Criterion) {
    let mut g = c.benchmark_group("compile");
    g.sample_size(10);
    for (label, nodes) in [("1k", 200), ("10k", 2000), ("100k", 20_000)] {
        let s = common::synthetic(nodes, 1);
        let ops = Ir::lower(&s.arena, &s.spec)
            .unwrap()
            .op_counts()
            .operations();
        eprintln!("compile/{label}: {ops} IR operations");
        g.bench_with_input(BenchmarkId::new("lower", label), &s, |b, s| {
            b.iter(|| Ir::lower(&s.arena, &s.spec).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("lower+jit", label), &s, |b, s| {
            b.iter(|| {
                let ir = Ir::lower(&s.arena, &s.spec).unwrap();
                Kernel::from_ir(ir, &CompileOptions::default()).unwrap()
            })
        });
    }
    // The tutorial-mix kernel of issue #3 (target ≤ 5 ms), scalar only and with the two-lane
    // variant (inline transcendental functions).
    let s = common::tutorial_like(common::TUTORIAL_FILLER, 7);
    for (label, x2) in [("scalar", false), ("scalar+x2", true)] {
        let opts = CompileOptions {
            x2,
            ..CompileOptions::default()
        };
        g.bench_with_input(BenchmarkId::new("tutorial_like", label), &s, |b, s| {
            b.iter(|| {
                let ir = Ir::lower(&s.arena, &s.spec).unwrap();
                Kernel::from_ir(ir, &opts).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, compile);
criterion_main!(benches);
