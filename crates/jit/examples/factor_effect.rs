//! Product factoring on and off (`LowerOptions::factor`) for synthetic kernels of about 10^3,
//! 10^4 and 10^5 IR operations and the tutorial-mix kernel: multiplications, operations, lowering
//! and compile time, and evaluation time (minimum of 7 runs):
//! `cargo run --release -p sinew-jit --example factor_effect`.

use sinew_jit_testkit as common;

use std::time::Instant;

use sinew_jit::{CompileOptions, Ir, Kernel, LowerOptions};

fn main() {
    let kernels = [
        ("1k", common::synthetic(200, 1)),
        ("10k", common::synthetic(2000, 1)),
        ("100k", common::synthetic(20_000, 1)),
        (
            "tutorial_like",
            common::tutorial_like(common::TUTORIAL_FILLER, 7),
        ),
    ];
    for (label, s) in &kernels {
        for factor in [false, true] {
            let options = LowerOptions {
                factor,
                ..LowerOptions::default()
            };
            let (mut lower, mut compile) = (f64::INFINITY, f64::INFINITY);
            let mut kernel = None;
            for _ in 0..3 {
                let t0 = Instant::now();
                let ir = Ir::lower_with(&s.arena, &s.spec, &options).unwrap();
                let t1 = Instant::now();
                let k = Kernel::from_ir(ir, &CompileOptions::default()).unwrap();
                let t2 = Instant::now();
                lower = lower.min((t1 - t0).as_secs_f64());
                compile = compile.min((t2 - t1).as_secs_f64());
                kernel = Some(k);
            }
            let k = kernel.expect("compiled");
            let mut ev = k.evaluator();
            for (i, x) in common::synthetic_inputs(s, 2).iter().enumerate() {
                ev.input_mut(i).copy_from_slice(x);
            }
            ev.run();
            let ops = k.ir().op_counts();
            let reps = (2_000_000 / (ops.operations() + 100)).max(20);
            let mut best = f64::INFINITY;
            for _ in 0..7 {
                let t = Instant::now();
                for _ in 0..reps {
                    ev.input_mut(1)[0] += 1e-9;
                    ev.run();
                }
                best = best.min(t.elapsed().as_secs_f64());
            }
            let main = k.ir().main().op_counts();
            println!(
                "{label:>13} factor={factor:<5}: fmul {} (main {}), operations {} (main {}); lower {:.2} ms, compile {:.2} ms, eval {:.3} us",
                ops.by_name("fmul"),
                main.by_name("fmul"),
                ops.operations(),
                main.operations(),
                lower * 1e3,
                compile * 1e3,
                best * 1e6 / reps as f64
            );
        }
    }
}
