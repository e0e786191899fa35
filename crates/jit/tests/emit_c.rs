//! Cross-check: the emitted C, compiled by gcc, computes the JIT's results bit for bit.
//!
//! Each kernel's C is compiled together with a generated `main` that evaluates baked-in inputs
//! (as bit patterns) and prints the outputs' bit patterns. Skipped, with a message, without gcc.

use sinew_jit_testkit as common;

use std::fmt::Write;
use std::path::PathBuf;
use std::process::Command;

use common::{same, synthetic, synthetic_inputs};
use sinew_jit::{CompileOptions, Ir, Kernel, KernelSpec, emit_c};
use sinew_sym::{Arena, Cmp, Func};

fn gcc() -> Option<&'static str> {
    let ok = Command::new("gcc")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some("gcc")
}

/// Compiles `kernel`'s C with a harness over `points` and returns the outputs per point.
fn run_c(kernel: &Kernel, points: &[Vec<Vec<f64>>], tag: &str) -> Vec<Vec<Vec<f64>>> {
    let ir = kernel.ir();
    let name = ir.name();
    let mut c = emit_c(ir);
    c.push_str("\n#include <stdio.h>\n#include <stdint.h>\n#include <string.h>\n");
    c.push_str("static double from_bits(uint64_t b) { double x; memcpy(&x, &b, 8); return x; }\n");
    c.push_str("int main(void) {\n");
    for (k, p) in points.iter().enumerate() {
        c.push_str("    {\n");
        for (i, arr) in p.iter().enumerate() {
            let _ = write!(c, "        double in{i}[{}] = {{", arr.len().max(1));
            for x in arr {
                let _ = write!(c, "from_bits(0x{:016x}ULL), ", x.to_bits());
            }
            c.push_str("0};\n");
        }
        for (j, d) in ir.outputs().iter().enumerate() {
            let _ = writeln!(c, "        double out{j}[{}] = {{0}};", d.len.max(1));
        }
        let mut args: Vec<String> = (0..p.len()).map(|i| format!("in{i}")).collect();
        args.extend((0..ir.outputs().len()).map(|j| format!("out{j}")));
        let _ = writeln!(c, "        {name}_eval({});", args.join(", "));
        for (j, d) in ir.outputs().iter().enumerate() {
            let _ = writeln!(
                c,
                "        for (int i = 0; i < {}; i++) {{ uint64_t b; memcpy(&b, &out{j}[i], 8); \
                 printf(\"%d %d %016llx\\n\", {k}, {j}, (unsigned long long)b); }}",
                d.len
            );
        }
        c.push_str("    }\n");
    }
    c.push_str("    return 0;\n}\n");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("emit_c");
    std::fs::create_dir_all(&dir).unwrap();
    let src = dir.join(format!("{tag}.c"));
    let exe = dir.join(tag);
    std::fs::write(&src, &c).unwrap();
    let out = Command::new("gcc")
        .args(["-std=c99", "-O2", "-ffp-contract=off", "-o"])
        .arg(&exe)
        .arg(&src)
        .arg("-lm")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "gcc failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    assert!(run.status.success());
    let mut res: Vec<Vec<Vec<f64>>> = points
        .iter()
        .map(|_| ir.outputs().iter().map(|_| Vec::new()).collect())
        .collect();
    for line in String::from_utf8(run.stdout).unwrap().lines() {
        let f: Vec<&str> = line.split(' ').collect();
        let (k, j): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
        res[k][j].push(f64::from_bits(u64::from_str_radix(f[2], 16).unwrap()));
    }
    res
}

/// The kernel with library calls only (no inline pairs): what the C file computes, bit for bit.
fn library_kernel(a: &Arena, spec: &KernelSpec) -> Kernel {
    let opts = CompileOptions {
        pair_calls: false,
        ..CompileOptions::default()
    };
    Kernel::from_ir(Ir::lower(a, spec).unwrap(), &opts).unwrap()
}

fn cross_check(kernel: &Kernel, points: &[Vec<Vec<f64>>], tag: &str) -> usize {
    let c = run_c(kernel, points, tag);
    let mut compared = 0;
    for (k, p) in points.iter().enumerate() {
        let ins: Vec<&[f64]> = p.iter().map(|x| x.as_slice()).collect();
        let mut outs: Vec<Vec<f64>> = kernel.outputs().iter().map(|d| vec![0.0; d.len]).collect();
        let mut refs: Vec<&mut [f64]> = outs.iter_mut().map(|x| x.as_mut_slice()).collect();
        kernel.eval(&ins, &mut refs).unwrap();
        for (j, o) in outs.iter().enumerate() {
            assert_eq!(o.len(), c[k][j].len());
            for (i, (&x, &y)) in o.iter().zip(&c[k][j]).enumerate() {
                assert!(
                    same(x, y),
                    "{tag}: point {k} output {j}[{i}]: jit {x} vs C {y}"
                );
                compared += 1;
            }
        }
    }
    compared
}

#[test]
fn c_matches_jit_on_every_function_kind() {
    if gcc().is_none() {
        eprintln!("SKIPPED: gcc not found; the C cross-check needs gcc on PATH");
        return;
    }
    let a = Arena::new();
    let (x, y, p) = (a.symbol("x"), a.symbol("y"), a.symbol("p"));
    let mut outs: Vec<_> = Func::ALL.iter().map(|&f| a.func(f, x)).collect();
    outs.extend([
        a.atan2(x, y),
        a.min(x, y),
        a.max(x, y),
        a.pow(x, y),
        a.powi(x, 7),
        a.powi(y, -4),
        a.pow(x, a.float(3.0)),
        a.sqrt(x),
        a.pow(y, a.rational(-1, 2).unwrap()),
        a.pow(x, a.rational(3, 2).unwrap()),
        a.select(Cmp::Le, x, y, a.sin(y), a.cos(y)),
        a.mul(a.sin(a.mul(p, x)), a.cos(a.mul(p, x))),
        a.sub(a.mul(p, x), a.mul(a.int(3), a.exp(a.mul(p, p)))),
        a.heaviside(x, a.rational(1, 2).unwrap()),
    ]);
    let spec = KernelSpec::new("funcs")
        .input("u", [x, y])
        .params("p", [p])
        .output("f", outs.clone());
    let k = library_kernel(&a, &spec);
    let specials = [
        0.0,
        -0.0,
        0.3,
        -0.7,
        1.0,
        -1.0,
        2.5,
        -3.0,
        1e-310,
        1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let mut points = Vec::new();
    for &s in &specials {
        for &t in &specials {
            points.push(vec![vec![s, t], vec![0.75]]);
        }
    }
    let n = cross_check(&k, &points, "funcs");
    assert_eq!(n, points.len() * outs.len());
}

#[test]
fn c_matches_jit_on_a_synthetic_model() {
    if gcc().is_none() {
        eprintln!("SKIPPED: gcc not found; the C cross-check needs gcc on PATH");
        return;
    }
    let s = synthetic(1500, 7);
    let k = library_kernel(&s.arena, &s.spec);
    assert!(k.ir().op_counts().operations() > 1000);
    let points: Vec<Vec<Vec<f64>>> = (0..4).map(|i| synthetic_inputs(&s, 100 + i)).collect();
    cross_check(&k, &points, "synthetic");
}
