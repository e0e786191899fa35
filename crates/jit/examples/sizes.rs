//! Lowers and compiles synthetic model-like kernels of growing size and prints the phase timings:
//! `cargo run --release -p sinew-jit --example sizes [nodes...]`.

use sinew_jit_testkit as common;

use std::time::Instant;

use sinew_jit::{CompileOptions, Ir, Kernel};

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("a node count"))
        .collect();
    let sizes = if sizes.is_empty() {
        vec![300, 3000, 30000]
    } else {
        sizes
    };
    for n in sizes {
        let s = common::synthetic(n, 1);
        let t0 = Instant::now();
        let ir = Ir::lower(&s.arena, &s.spec).unwrap();
        let t1 = Instant::now();
        let ops = ir.op_counts();
        let chunk =
            std::env::var("SINEW_CHUNK").map_or(sinew_jit::DEFAULT_CHUNK, |s| s.parse().unwrap());
        let opts = CompileOptions {
            chunk,
            ..CompileOptions::default()
        };
        let k = Kernel::from_ir(ir, &opts).unwrap();
        let t2 = Instant::now();
        let inputs = common::synthetic_inputs(&s, 2);
        let mut ev = k.evaluator();
        for (i, x) in inputs.iter().enumerate() {
            ev.input_mut(i).copy_from_slice(x);
        }
        ev.run();
        let reps = (2_000_000 / (n + 100)).max(20);
        let mut best = f64::INFINITY;
        for _ in 0..7 {
            let t3 = Instant::now();
            for _ in 0..reps {
                ev.input_mut(1)[0] += 1e-9;
                ev.run();
            }
            best = best.min(t3.elapsed().as_secs_f64());
        }
        println!(
            "nodes {n}: {} operations ({} calls), prelude {} ops, cache {}; lower {:.1} ms, compile {:.1} ms, eval {:.2} us",
            ops.operations(),
            ops.calls(),
            k.ir().prelude().op_counts().operations(),
            k.ir().cache_len(),
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            best * 1e6 / reps as f64
        );
    }
}
