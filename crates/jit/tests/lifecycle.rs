//! Memory and threads: compiled code is freed with the last handle; one kernel serves many threads.

use sinew_jit_testkit as common;

use std::sync::Arc;

use common::{same, synthetic, synthetic_inputs};
use sinew_jit::{CompileOptions, Ir, Kernel, KernelSpec};
use sinew_sym::Arena;

/// Resident set size in bytes, from /proc/self/statm (Linux).
fn rss() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = s.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

fn small_kernel(i: usize) -> (Arena, KernelSpec) {
    let a = Arena::new();
    let (x, y, p) = (a.symbol("x"), a.symbol("y"), a.symbol("p"));
    let k = a.int(i as i64 % 7 + 1);
    let e = a.add(a.mul(a.sin(a.mul(k, x)), p), a.powi(y, (i % 5) as i64 + 2));
    let f = a.div(a.cos(x), a.add(a.mul(p, p), a.int(1)));
    let spec = KernelSpec::new("small")
        .input("u", [x, y])
        .params("p", [p])
        .output("f", [e, f]);
    (a, spec)
}

#[test]
fn compiling_and_dropping_ten_thousand_kernels_keeps_rss_flat() {
    let Some(_) = rss() else {
        eprintln!("SKIPPED: /proc/self/statm not readable");
        return;
    };
    let mut total = 0.0;
    let mut round = |range: std::ops::Range<usize>| {
        for i in range {
            let (a, spec) = small_kernel(i);
            let k = Kernel::compile(&a, &spec).unwrap();
            let mut out = [0.0; 2];
            k.eval(&[&[0.5, 1.5], &[2.0]], &mut [&mut out]).unwrap();
            total += out[0];
        }
    };
    round(0..1000); // warm-up: allocator pools, ISA, symbol tables
    let before = rss().unwrap();
    round(1000..10_000);
    let after = rss().unwrap();
    let growth = after as i64 - before as i64;
    eprintln!(
        "RSS after warm-up {:.1} MiB, after 10,000 kernels {:.1} MiB (growth {:.2} MiB); checksum {total}",
        before as f64 / 1048576.0,
        after as f64 / 1048576.0,
        growth as f64 / 1048576.0
    );
    // A leak of even one page of code per kernel would be 9,000 pages = 35 MiB.
    assert!(growth < 4 << 20, "RSS grew by {growth} bytes");
}

#[test]
fn clones_and_evaluators_keep_the_code_alive() {
    let (a, spec) = small_kernel(3);
    let k = Kernel::compile(&a, &spec).unwrap();
    let mut ev = k.evaluator();
    let k2 = k.clone();
    drop(k);
    ev.input_mut(0).copy_from_slice(&[0.5, 1.5]);
    ev.input_mut(1).copy_from_slice(&[2.0]);
    ev.run();
    let mut out = [0.0; 2];
    k2.eval(&[&[0.5, 1.5], &[2.0]], &mut [&mut out]).unwrap();
    drop(k2);
    assert_eq!(ev.output(0), &out);
    ev.run();
    assert_eq!(ev.output(0), &out);
}

#[test]
fn one_kernel_serves_many_threads_bit_for_bit() {
    let s = synthetic(400, 11);
    let k = Arc::new(Kernel::compile(&s.arena, &s.spec).unwrap());
    let points: Vec<Vec<Vec<f64>>> = (0..64).map(|i| synthetic_inputs(&s, 1000 + i)).collect();
    let single: Vec<Vec<f64>> = points
        .iter()
        .map(|p| {
            let ins: Vec<&[f64]> = p.iter().map(|x| x.as_slice()).collect();
            let mut out = vec![0.0; k.outputs()[0].len];
            k.eval(&ins, &mut [&mut out]).unwrap();
            out
        })
        .collect();
    let points = Arc::new(points);
    let threads: Vec<_> = (0..4)
        .map(|t| {
            let (k, points) = (Arc::clone(&k), Arc::clone(&points));
            std::thread::spawn(move || {
                let kernel: Kernel = (*k).clone();
                let mut ev = kernel.evaluator();
                let mut results = Vec::new();
                for round in 0..50 {
                    for (i, p) in points.iter().enumerate() {
                        if (i + t + round) % 2 == 0 {
                            // Shared handle, checked entry point.
                            let ins: Vec<&[f64]> = p.iter().map(|x| x.as_slice()).collect();
                            let mut out = vec![0.0; k.outputs()[0].len];
                            k.eval(&ins, &mut [&mut out]).unwrap();
                            results.push((i, out));
                        } else {
                            // Per-thread evaluator.
                            for (j, x) in p.iter().enumerate() {
                                ev.input_mut(j).copy_from_slice(x);
                            }
                            ev.run();
                            results.push((i, ev.output(0).to_vec()));
                        }
                    }
                }
                results
            })
        })
        .collect();
    for th in threads {
        for (i, out) in th.join().unwrap() {
            assert!(out.iter().zip(&single[i]).all(|(&a, &b)| same(a, b)));
            assert!(
                out.iter()
                    .zip(&single[i])
                    .all(|(&a, &b)| a.to_bits() == b.to_bits())
            );
        }
    }
}

#[test]
fn evaluator_reruns_the_prelude_only_after_parameter_writes() {
    let (a, spec) = small_kernel(1);
    let k = Kernel::compile(&a, &spec).unwrap();
    assert!(k.ir().cache_len() > 0);
    let mut ev = k.evaluator();
    ev.set_input(0, &[0.5, 1.5]).unwrap();
    ev.set_input(1, &[2.0]).unwrap();
    ev.run();
    let first = ev.output(0).to_vec();
    ev.set_input(1, &[3.0]).unwrap();
    ev.run();
    let mut want = [0.0; 2];
    k.eval(&[&[0.5, 1.5], &[3.0]], &mut [&mut want]).unwrap();
    assert_eq!(ev.output(0), &want);
    assert_ne!(first, want);
    assert!(ev.set_input(1, &[1.0, 2.0]).is_err());
}

#[test]
fn checked_calls_reject_wrong_arrays() {
    let (a, spec) = small_kernel(1);
    let k = Kernel::compile(&a, &spec).unwrap();
    let mut out = [0.0; 2];
    assert!(matches!(
        k.eval(&[&[0.5, 1.5]], &mut [&mut out]),
        Err(sinew_jit::JitError::ArrayCount {
            what: "input",
            expected: 2,
            got: 1
        })
    ));
    assert!(matches!(
        k.eval(&[&[0.5], &[1.0]], &mut [&mut out]),
        Err(sinew_jit::JitError::ArrayLength {
            expected: 2,
            got: 1,
            ..
        })
    ));
    let mut short = [0.0; 1];
    assert!(k.eval(&[&[0.5, 1.5], &[1.0]], &mut [&mut short]).is_err());
    assert!(matches!(
        k.evaluator_x2(),
        Err(sinew_jit::JitError::NoX2Variant)
    ));
}

/// `run_io` (input read from the caller's slice, output written into the caller's slice) gives
/// what `run` with copies gives, bit for bit, on the hot path (cache valid) and on the cold one
/// (first run, and a parameter array passed as the input); wrong lengths panic.
#[test]
fn run_io_equals_run_with_copies() {
    let (a, spec) = small_kernel(2);
    let k = Kernel::compile(&a, &spec).unwrap();
    let mut ev = k.evaluator();
    let mut reference = k.evaluator();
    ev.set_input(1, &[2.0]).unwrap();
    reference.set_input(1, &[2.0]).unwrap();
    for x in [[0.5, 1.5], [-0.25, 3.0], [1e3, -7.0]] {
        let mut dst = [0.0; 2];
        ev.run_io(0, &x, 0, &mut dst);
        reference.set_input(0, &x).unwrap();
        reference.run();
        assert_eq!(
            dst.map(f64::to_bits),
            [0, 1].map(|i| reference.output(0)[i].to_bits())
        );
    }
    // a parameter array through run_io recomputes the cache
    let mut dst = [0.0; 2];
    ev.set_input(0, &[0.5, 1.5]).unwrap();
    ev.run_io(1, &[3.0], 0, &mut dst);
    let mut want = [0.0; 2];
    k.eval(&[&[0.5, 1.5], &[3.0]], &mut [&mut want]).unwrap();
    assert_eq!(dst, want);
    let wrong = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        ev.run_io(0, &[1.0], 0, &mut [0.0; 2]);
    }));
    assert!(wrong.is_err());
}

/// The two-lane `run_io` (interleaved state in, interleaved derivative out, no copies) gives what
/// `run` with copies gives, bit for bit, per lane, with a different point in each lane; wrong
/// lengths panic.
#[test]
fn x2_run_io_equals_run_with_copies() {
    let (a, spec) = small_kernel(3);
    let opts = CompileOptions {
        x2: true,
        ..CompileOptions::default()
    };
    let k = Kernel::from_ir(Ir::lower(&a, &spec).unwrap(), &opts).unwrap();
    let mut ev = k.evaluator_x2().unwrap();
    let mut reference = k.evaluator_x2().unwrap();
    for e in [&mut ev, &mut reference] {
        e.set_lane(0, 1, &[2.0]).unwrap();
        e.set_lane(1, 1, &[-0.5]).unwrap();
    }
    for x in [[[0.5, -1.0], [1.5, 0.25]], [[-0.25, 4.0], [3.0, -2.0]]] {
        let mut dst = [[0.0; 2]; 2];
        ev.run_io(0, &x, 0, &mut dst);
        let [u, v] = x;
        for (lane, point) in [[u[0], v[0]], [u[1], v[1]]].iter().enumerate() {
            reference.set_lane(lane, 0, point).unwrap();
        }
        reference.run();
        for (got, want) in dst.iter().zip(reference.output(0)) {
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits));
        }
    }
    let wrong = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        ev.run_io(0, &[[1.0; 2]], 0, &mut [[0.0; 2]; 2]);
    }));
    assert!(wrong.is_err());
}

/// Constant outputs (here `0`, `2.5` and a whole array of ones) are not stored by the machine
/// code on every call: every way of running the kernel still delivers them, into its own buffers
/// or into the caller's slices, even when those start out as NaN.
#[test]
fn constant_outputs_reach_every_caller() {
    let a = Arena::new();
    let (x, y, p) = (a.symbol("x"), a.symbol("y"), a.symbol("p"));
    let varying = a.add(a.mul(x, p), a.sin(y));
    let spec = KernelSpec::new("consts")
        .input("u", [x, y])
        .params("p", [p])
        .output("f", [varying, a.int(0), a.float(2.5), a.mul(x, y)])
        .output("ones", [a.int(1), a.int(1)]);
    let opts = CompileOptions {
        x2: true,
        ..CompileOptions::default()
    };
    let k = Kernel::from_ir(Ir::lower(&a, &spec).unwrap(), &opts).unwrap();
    assert_eq!(k.constant_outputs(0), &[(1, 0.0), (2, 2.5)]);
    assert_eq!(k.constant_outputs(1), &[(0, 1.0), (1, 1.0)]);
    let (u, pv) = ([0.5, -1.25], [3.0]);
    let want_f = [0.5 * 3.0 + (-1.25f64).sin(), 0.0, 2.5, 0.5 * -1.25];
    let (mut f, mut ones) = ([f64::NAN; 4], [f64::NAN; 2]);
    k.eval(&[&u, &pv], &mut [&mut f, &mut ones]).unwrap();
    assert_eq!((f, ones), (want_f, [1.0, 1.0]));
    let mut ev = k.evaluator();
    ev.set_input(0, &u).unwrap();
    ev.set_input(1, &pv).unwrap();
    ev.run();
    assert_eq!((ev.output(0), ev.output(1)), (&want_f[..], &[1.0, 1.0][..]));
    let mut dst = [f64::NAN; 4];
    ev.run_io(0, &u, 0, &mut dst);
    assert_eq!(dst, want_f);
    let mut ones_dst = [f64::NAN; 2];
    ev.run_io(0, &u, 1, &mut ones_dst);
    assert_eq!(ones_dst, [1.0, 1.0]);
    let mut ev2 = k.evaluator_x2().unwrap();
    for lane in 0..2 {
        ev2.set_lane(lane, 1, &pv).unwrap();
    }
    let u2 = [[0.5, 0.5], [-1.25, -1.25]];
    let mut dst2 = [[f64::NAN; 2]; 4];
    ev2.run_io(0, &u2, 0, &mut dst2);
    assert_eq!(dst2, want_f.map(|v| [v, v]));
    assert_eq!(ev2.output(1), &[[1.0; 2]; 2]);
}
