//! Build and differentiate a synthetic expression DAG of about 10⁵ nodes.
//!
//! The DAG is a recurrence over a few state-like variables mixing every operation kind (sums,
//! products, powers, trig), shaped like a multibody model's kinematic chain: each level reuses the
//! previous level's values, so the unshared tree grows exponentially while the DAG grows linearly.

#![allow(missing_docs)] // `criterion_group!` generates an undocumented `pub fn`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sinew_sym::{Arena, Expr};

/// Builds the recurrence; returns the roots.
fn build(a: &Arena, levels: usize) -> Vec<Expr> {
    let q: Vec<Expr> = (0..4).map(|i| a.dynamic(&format!("q{i}"))).collect();
    let p: Vec<Expr> = (0..4).map(|i| a.symbol(&format!("p{i}"))).collect();
    let mut s = q.clone();
    for k in 0..levels {
        let i = k % 4;
        let c = a.cos(a.add(s[i], q[(k + 1) % 4]));
        let t = a.mul(p[i], a.sin(s[(i + 1) % 4]));
        let n = a.sum([
            a.mul(c, s[(i + 2) % 4]),
            t,
            a.powi(s[(i + 3) % 4], 2),
            a.int(k as i64),
        ]);
        s[i] = a.div(n, a.add(a.int(1), a.powi(c, 2)));
    }
    s
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("sym");
    g.sample_size(10);
    // ~12 nodes per level: 8_500 levels give ~10^5 nodes.
    let levels = 8_500;
    let probe = Arena::new();
    let roots = build(&probe, levels);
    let nodes = probe.len() as u64;
    let m = probe.metrics(&roots);
    eprintln!(
        "synthetic DAG: {} nodes, {} DAG ops, tree ops {}",
        m.dag_nodes, m.dag_ops, m.tree_ops
    );
    g.throughput(Throughput::Elements(nodes));
    g.bench_function("build_1e5", |b| {
        b.iter(|| {
            let a = Arena::new();
            build(&a, levels)
        })
    });
    g.bench_function("diff_1e5", |b| {
        b.iter_batched(
            || {
                let a = Arena::new();
                let r = build(&a, levels);
                (a, r)
            },
            |(a, r)| {
                let q0 = a.dynamic("q0");
                a.diff_many(&r, q0).unwrap()
            },
            criterion::BatchSize::LargeInput,
        )
    });
    g.bench_function("dt_1e5", |b| {
        b.iter_batched(
            || {
                let a = Arena::new();
                let r = build(&a, levels);
                (a, r)
            },
            |(a, r)| a.dt_many(&r),
            criterion::BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
