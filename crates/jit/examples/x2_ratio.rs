//! Bench script for issue #3 on a busy machine: the tutorial-mix kernel (`common::tutorial_like`)
//! evaluated scalar (library calls), scalar with `inline_math`, and two-lane (two argument sets per
//! call), in *interleaved* batches, reporting each variant's minimum time per batch. The minimum
//! over many short interleaved batches is what an unloaded core gives; criterion's means (the
//! `eval` bench) drift with the load of other jobs between its sequential runs.
//! `cargo run --release -p sinew-jit --example x2_ratio [BATCHES]`.

use sinew_jit_testkit as common;

use std::hint::black_box;
use std::time::Instant;

use sinew_jit::{CompileOptions, Ir, Kernel};

/// Evaluations per timed batch.
const PER_BATCH: usize = 2000;

fn main() {
    let batches: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let s = common::tutorial_like(common::TUTORIAL_FILLER, 7);
    let ir = Ir::lower(&s.arena, &s.spec).unwrap();
    println!("tutorial_like: {}", ir.op_counts());
    let opts = |x2, inline_math| CompileOptions {
        x2,
        inline_math,
        ..CompileOptions::default()
    };
    // Compile times (Cranelift only, lowering excluded), minimum of 20.
    for (label, x2, inline) in [
        ("scalar", false, false),
        ("scalar inline_math", false, true),
        ("scalar + x2", true, false),
    ] {
        let best = (0..20)
            .map(|_| {
                let t = Instant::now();
                black_box(Kernel::from_ir(ir.clone(), &opts(x2, inline)).unwrap());
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        println!("compile {label}: {:.2} ms", best * 1e3);
    }
    let k = Kernel::from_ir(ir.clone(), &opts(true, false)).unwrap();
    let k_inline = Kernel::from_ir(ir, &opts(false, true)).unwrap();
    let inputs = common::synthetic_inputs(&s, 3);
    let other = common::synthetic_inputs(&s, 4);
    let mut ev = k.evaluator();
    let mut ev_inline = k_inline.evaluator();
    for (i, x) in inputs.iter().enumerate() {
        ev.input_mut(i).copy_from_slice(x);
        ev_inline.input_mut(i).copy_from_slice(x);
    }
    let mut ev2 = k.evaluator_x2().unwrap();
    for (i, (x, y)) in inputs.iter().zip(&other).enumerate() {
        ev2.set_lane(0, i, x).unwrap();
        ev2.set_lane(1, i, y).unwrap();
    }
    let mut best = [f64::INFINITY; 3];
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..PER_BATCH {
            ev.input_mut(1)[0] += 1e-12;
            ev.run();
            black_box(ev.output(0)[0]);
        }
        best[0] = best[0].min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        for _ in 0..PER_BATCH {
            ev_inline.input_mut(1)[0] += 1e-12;
            ev_inline.run();
            black_box(ev_inline.output(0)[0]);
        }
        best[1] = best[1].min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        for _ in 0..PER_BATCH {
            ev2.input_mut(1)[0][1] += 1e-12;
            ev2.run();
            black_box(ev2.output(0)[0][0]);
        }
        best[2] = best[2].min(t.elapsed().as_secs_f64());
    }
    let ns = best.map(|b| b / PER_BATCH as f64 * 1e9);
    println!("scalar (calls):      {:8.1} ns / evaluation", ns[0]);
    println!("scalar inline_math:  {:8.1} ns / evaluation", ns[1]);
    println!("x2:                  {:8.1} ns / two evaluations", ns[2]);
    println!(
        "x2 throughput vs scalar: {:.2}x (vs scalar inline: {:.2}x)",
        2.0 * ns[0] / ns[2],
        2.0 * ns[1] / ns[2]
    );
}
