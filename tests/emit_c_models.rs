//! The C of every kernel of real models (the tutorial derived natively, and every model file under
//! `tests/data/`), compiled by the system C compiler at `-std=c99 -Wall -Werror` with `-O2` and
//! `-O0`, run through its `-DSINEW_MAIN` driver at 20 points, against the JIT:
//! - bit for bit against the same IR compiled without call pairing (`pair_calls: false`), which
//!   the crate documents as equal to the IR interpreter and to the C, and against [`Ir::eval`];
//! - within a stated bound against the kernels `simulate` runs (paired calls evaluated inline,
//!   each within 2 ulp of the library's).
//!
//! The header is checked too: a separate file that includes it, calls a kernel and links against
//! the unit compiled without the driver.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use sinew::jit::{CompileOptions, Ir, Kernel};
use sinew::{CompiledModel, OdeModel};
use sinew_jit_testkit::{Rng, same, ulps};

/// The system C compiler (`CC`, or `cc`).
fn cc() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".into())
}

fn compile(args: &[&str], what: &str) {
    let out = Command::new(cc())
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{}`: {e}", cc()));
    assert!(
        out.status.success(),
        "{what}: {} {} failed:\n{}",
        cc(),
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// 20 points `[t, x, r, p, (v)]` near the model's initial state and at its parameters: states
/// perturbed by up to ±0.3 (relative for large ones), inputs in [0, 1], `v` in [-1, 1].
fn points(c: &CompiledModel, ir: &Ir, seed: u64) -> Vec<Vec<Vec<f64>>> {
    let mut rng = Rng(seed);
    (0..20)
        .map(|_| {
            ir.inputs()
                .iter()
                .map(|d| match d.name.as_str() {
                    "t" => vec![rng.uniform(0.0, 2.0)],
                    "x" => c
                        .initial_state
                        .iter()
                        .map(|&x| x + 0.3 * x.abs().max(1.0) * rng.uniform(-1.0, 1.0))
                        .collect(),
                    "r" => (0..d.len).map(|_| rng.uniform(0.0, 1.0)).collect(),
                    "p" => c.parameter_values.clone(),
                    _ => (0..d.len).map(|_| rng.uniform(-1.0, 1.0)).collect(),
                })
                .collect()
        })
        .collect()
}

fn parse(s: &str) -> f64 {
    match s {
        "nan" | "-nan" => f64::NAN,
        _ => s
            .parse()
            .unwrap_or_else(|e| panic!("driver printed {s:?}: {e}")),
    }
}

/// Runs the driver `exe` on kernel `name` at `points`; per point, per output array, the values.
fn run_driver(exe: &Path, ir: &Ir, pts: &[Vec<Vec<f64>>]) -> Vec<Vec<Vec<f64>>> {
    let mut input = String::new();
    for p in pts {
        for a in p {
            for x in a {
                input.push_str(&format!("{x:?} "));
            }
        }
        input.push('\n');
    }
    let mut child = Command::new(exe)
        .arg(ir.name())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "driver {} failed: {}",
        ir.name(),
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split_whitespace().map(parse).collect())
        .collect();
    let n_out = ir.outputs().len();
    assert_eq!(
        lines.len(),
        pts.len() * n_out,
        "{}: lines printed",
        ir.name()
    );
    lines.chunks(n_out).map(|c| c.to_vec()).collect()
}

fn eval(k: &Kernel, p: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let ins: Vec<&[f64]> = p.iter().map(|a| a.as_slice()).collect();
    let mut outs: Vec<Vec<f64>> = k.ir().outputs().iter().map(|d| vec![0.0; d.len]).collect();
    let mut refs: Vec<&mut [f64]> = outs.iter_mut().map(|o| o.as_mut_slice()).collect();
    k.eval(&ins, &mut refs).unwrap();
    outs
}

fn interp(ir: &Ir, p: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let ins: Vec<&[f64]> = p.iter().map(|a| a.as_slice()).collect();
    let mut outs: Vec<Vec<f64>> = ir.outputs().iter().map(|d| vec![0.0; d.len]).collect();
    let mut refs: Vec<&mut [f64]> = outs.iter_mut().map(|o| o.as_mut_slice()).collect();
    ir.eval(&ins, &mut refs).unwrap();
    outs
}

fn models() -> Vec<(String, OdeModel)> {
    let mut v = vec![(
        "tutorial".to_owned(),
        sinew::tutorial::arm_lever().unwrap().0,
    )];
    let mut files: Vec<PathBuf> = vec!["tests/data/arm_lever.json".into()];
    let mut more: Vec<PathBuf> = std::fs::read_dir("tests/data/models")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.ends_with(".json") && !name.ends_with("_checks.json")
        })
        .collect();
    more.sort();
    files.extend(more);
    for f in files {
        let m = sinew::import::load_model(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        v.push((f.file_stem().unwrap().to_string_lossy().into_owned(), m));
    }
    v
}

#[test]
fn emitted_c_compiles_and_agrees_with_the_jit() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("emit_c_models");
    std::fs::create_dir_all(&dir).unwrap();
    let models = models();
    assert!(models.len() >= 5, "the tutorial and the four model files");
    let unpaired = CompileOptions {
        pair_calls: false,
        ..CompileOptions::default()
    };
    for (name, model) in &models {
        let compiled = CompiledModel::new(model).unwrap();
        let unit = format!("sinew_{name}");
        let c = compiled.c_unit(&unit);
        let src = dir.join(format!("{unit}.c"));
        let hdr = dir.join(format!("{unit}.h"));
        std::fs::write(&src, &c.source).unwrap();
        std::fs::write(&hdr, &c.header).unwrap();
        let src_s = src.to_str().unwrap();

        // The header as a user includes it, linked against the unit compiled without the driver.
        let user = dir.join(format!("{unit}_user.c"));
        std::fs::write(
            &user,
            format!(
                "#include \"{unit}.h\"\n#include <stdio.h>\nint main(void) {{\n    \
                 double t[1] = {{0}}, x[rhs_LEN_x + 1], r[rhs_LEN_r + 1], p[rhs_LEN_p + 1], \
                 xdot[rhs_LEN_xdot];\n    for (int i = 0; i <= rhs_LEN_x; i++) x[i] = 0.1;\n    \
                 for (int i = 0; i <= rhs_LEN_r; i++) r[i] = 0.0;\n    \
                 for (int i = 0; i <= rhs_LEN_p; i++) p[i] = 1.0;\n    \
                 mass_forcing_eval(t, x, r, p, (double[mass_forcing_LEN_m + 1]){{0}}, \
                 (double[mass_forcing_LEN_f]){{0}});\n    rhs_eval(t, x, r, p, xdot{});\n    \
                 printf(\"%.17g\\n\", xdot[0]);\n    return 0;\n}}\n",
                if compiled.rhs_checks.is_empty() {
                    ""
                } else {
                    ", (double[rhs_LEN_checks]){0}, (double[1]){0}"
                }
            ),
        )
        .unwrap();
        let obj = dir.join(format!("{unit}.o"));
        let user_exe = dir.join(format!("{unit}_user"));
        let strict = ["-std=c99", "-Wall", "-Werror", "-ffp-contract=off"];
        compile(
            &[
                &strict[..],
                &["-O0", "-c", src_s, "-o", obj.to_str().unwrap()],
            ]
            .concat(),
            name,
        );
        compile(
            &[
                &strict[..],
                &[
                    "-O0",
                    "-I",
                    dir.to_str().unwrap(),
                    user.to_str().unwrap(),
                    obj.to_str().unwrap(),
                    "-o",
                    user_exe.to_str().unwrap(),
                    "-lm",
                ],
            ]
            .concat(),
            name,
        );
        let run = Command::new(&user_exe).output().unwrap();
        assert!(run.status.success(), "{name}: header user program failed");

        let mut kernels: Vec<&Kernel> =
            vec![&compiled.mass_forcing, &compiled.rhs, &compiled.outputs];
        kernels.extend(compiled.jacobian.as_ref());
        if let Ok(levels) = &compiled.constraints {
            kernels.extend(levels.iter().map(|l| &l.kernel));
        }
        for opt in ["-O2", "-O0"] {
            let exe = dir.join(format!("{unit}{opt}"));
            compile(
                &[
                    &strict[..],
                    &[
                        opt,
                        "-DSINEW_MAIN",
                        src_s,
                        "-o",
                        exe.to_str().unwrap(),
                        "-lm",
                    ],
                ]
                .concat(),
                name,
            );
            for (ki, k) in kernels.iter().enumerate() {
                let ir = k.ir();
                let pts = points(&compiled, ir, 17 + ki as u64);
                let from_c = run_driver(&exe, ir, &pts);
                let plain = Kernel::from_ir(ir.clone(), &unpaired).unwrap();
                let mut worst = 0u64;
                let mut finite = 0usize;
                for (p, c_out) in pts.iter().zip(&from_c) {
                    let (jit, ref_ir, hot) = (eval(&plain, p), interp(ir, p), eval(k, p));
                    for (j, d) in ir.outputs().iter().enumerate() {
                        assert_eq!(c_out[j].len(), d.len, "{name} {}.{}", ir.name(), d.name);
                        for e in 0..d.len {
                            let (c, u, i, h) = (c_out[j][e], jit[j][e], ref_ir[j][e], hot[j][e]);
                            let at =
                                || format!("{name} {opt} {}.{}[{e}] at {p:?}", ir.name(), d.name);
                            assert!(same(c, u), "C {c:e} vs unpaired JIT {u:e}: {}", at());
                            assert!(same(c, i), "C {c:e} vs Ir::eval {i:e}: {}", at());
                            finite += usize::from(c.is_finite());
                            // The paired kernel: each paired call within 2 ulp, propagated
                            // through the rest of the expression; bounded here relative to
                            // the value's magnitude or, for values from cancellation, to 1.
                            // 1e-11: the two-link arm's forcing sums terms that cancel to a
                            // few thousandths of their size (measured 2.8e-12 relative at
                            // f[2]), so a 2-ulp difference per call grows by that factor.
                            let tol = 1e-11 * c.abs().max(1.0);
                            assert!(
                                same(c, h) || (c - h).abs() <= tol,
                                "C {c:e} vs paired JIT {h:e} (tolerance {tol:e}): {}",
                                at()
                            );
                            if c.is_finite() {
                                worst = worst.max(ulps(c, h));
                            }
                        }
                    }
                }
                assert!(
                    finite > 0,
                    "{name} {}: no finite output at the points",
                    ir.name()
                );
                eprintln!(
                    "{name} {opt} {}: 20 points bit-identical to the unpaired JIT and Ir::eval; \
                     paired JIT within {worst} ulp",
                    ir.name()
                );
            }
        }
    }
}
