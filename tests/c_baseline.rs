//! The gcc-compiled C baselines of `benches/tutorial_kernel.rs` (`--features c-baseline`) compute
//! the same `(M, F)` as Sinew's JIT kernel at the 20 points of
//! `tests/data/arm_lever_checks.json`, and the committed `crates/jit/benches/c/tutorial_sinew.c` is the
//! current C emitter output (regenerate with `crates/jit/benches/c/regenerate_tutorial.sh`).
//!
//! `cargo test --features c-baseline --test c_baseline`
#![cfg(feature = "c-baseline")]

use sinew::jit::c_baseline;

use c_baseline::{CACHE_LEN, N_P, N_R, N_X};
use sinew::{BuildOptions, CompiledModel};

const MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm_lever.json");
const CHECKS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/arm_lever_checks.json"
);

/// Max relative difference between SymPy's C and the JIT, normwise per array and point
/// (`max |a − b| / max |b|`, the measure of the checks file): SymPy's CSE and printing order the
/// same operations differently (other association of sums and products, `pow(y, 2)` for
/// `y·y`, `1.0/2.0*y` for `0.5·y`), so the results differ by rounding only. The file's own
/// float64 values differ from the 50-digit reference by at most 4.1e-16 normwise (F), and the
/// measured maximum here is 9.1e-16; 1e-13 leaves two orders of magnitude for other compilers'
/// libm while any wrong or missing term shows far above it.
const REORDERED_REL: f64 = 1e-13;

/// Both kernels against the checks file's 50-digit reference, normwise per array: the checks
/// file's float64 evaluation is within 4.1e-16 of it (F, README section 4); a reordered
/// float64 evaluation loses a few more ulps through cancellation in F (measured maximum 9.3e-16
/// over both kernels), hence 1e-14.
const REFERENCE_REL: f64 = 1e-14;

struct Point {
    t: f64,
    x: [f64; N_X],
    r: [f64; N_R],
    m: Vec<f64>,
    f: Vec<f64>,
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    let mut out = Vec::new();
    let mut walk = vec![v];
    // Flattens nested arrays (the mass matrix is n rows of n) in order.
    while let Some(v) = walk.pop() {
        match v {
            serde_json::Value::Array(a) => walk.extend(a.iter().rev()),
            other => out.push(other.as_f64().expect("a number")),
        }
    }
    out
}

fn points() -> Vec<Point> {
    let text = std::fs::read_to_string(CHECKS).expect("tests/data/arm_lever_checks.json");
    let doc: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    doc["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|pt| Point {
            t: pt["t"].as_f64().expect("t"),
            x: floats(&pt["x"]).try_into().expect("10 states"),
            r: floats(&pt["r"]).try_into().expect("2 inputs"),
            m: floats(&pt["reference"]["mass_matrix"]),
            f: floats(&pt["reference"]["forcing"]),
        })
        .collect()
}

fn normwise(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()));
    diff / scale
}

#[test]
fn committed_sinew_c_is_the_current_emitter_output() {
    let model = sinew::import::load_model(MODEL).expect("tests/data/arm_lever.json");
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: false }).expect("builds");
    let ir = compiled.mass_forcing.ir();
    assert_eq!(
        ir.cache_len(),
        CACHE_LEN,
        "sinew_jit::c_baseline::CACHE_LEN"
    );
    let lens: Vec<usize> = ir.inputs().iter().map(|d| d.len).collect();
    assert_eq!(lens, [1, N_X, N_R, N_P], "input arrays t, x, r, p");
    let lens: Vec<usize> = ir.outputs().iter().map(|d| d.len).collect();
    assert_eq!(lens, [N_X * N_X, N_X], "output arrays m, f");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/jit/benches/c/tutorial_sinew.c"
    );
    let committed = std::fs::read_to_string(path).expect("crates/jit/benches/c/tutorial_sinew.c");
    // `sinew emit-c` separates kernels with a blank line, which the cut keeps.
    assert!(
        committed.trim_end() == sinew::jit::emit_c(ir).trim_end(),
        "crates/jit/benches/c/tutorial_sinew.c is stale: run crates/jit/benches/c/regenerate_tutorial.sh"
    );
}

#[test]
fn jit_sinew_c_and_sympy_c_agree_at_the_check_points() {
    let model = sinew::import::load_model(MODEL).expect("tests/data/arm_lever.json");
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: false }).expect("builds");
    let p: [f64; N_P] = model.parameter_values.clone().try_into().expect("19");
    let mut ev = compiled.mass_forcing.evaluator();
    ev.set_input(3, &p).expect("19 parameters");
    let mut cache = [0.0; CACHE_LEN];
    let (mut worst_sympy, mut worst_ref) = (0.0_f64, 0.0_f64);
    let pts = points();
    assert_eq!(pts.len(), 20);
    for (i, pt) in pts.iter().enumerate() {
        ev.set_input(0, &[pt.t]).expect("t");
        ev.set_input(1, &pt.x).expect("x");
        ev.set_input(2, &pt.r).expect("r");
        ev.run();
        let (jm, jf) = (ev.output(0), ev.output(1));

        let (mut cm, mut cf) = ([0.0; N_X * N_X], [0.0; N_X]);
        c_baseline::sinew_prelude(&[pt.t], &pt.x, &pt.r, &p, &mut cache);
        c_baseline::sinew_main(&[pt.t], &pt.x, &pt.r, &p, &cache, &mut cm, &mut cf);
        // Same IR, same operation order, no contraction, the same libm: bit for bit (the C
        // emitter's documented contract).
        for (k, (a, b)) in jm.iter().chain(jf).zip(cm.iter().chain(&cf)).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "point {i}, entry {k}: JIT {a:e} vs gcc on Sinew's C {b:e}"
            );
        }

        let (mut sm, mut sf) = ([0.0; N_X * N_X], [0.0; N_X]);
        c_baseline::tutorial_sympy(&[pt.t], &pt.x, &pt.r, &p, &mut sm, &mut sf);
        for (what, a, b) in [("M", &sm[..], jm), ("F", &sf[..], jf)] {
            let d = normwise(a, b);
            worst_sympy = worst_sympy.max(d);
            assert!(
                d <= REORDERED_REL,
                "point {i}, {what}: SymPy C vs JIT {d:e}"
            );
        }
        for (what, a, b) in [
            ("JIT M", jm, &pt.m[..]),
            ("JIT F", jf, &pt.f[..]),
            ("SymPy M", &sm[..], &pt.m[..]),
            ("SymPy F", &sf[..], &pt.f[..]),
        ] {
            let d = normwise(a, b);
            worst_ref = worst_ref.max(d);
            assert!(d <= REFERENCE_REL, "point {i}, {what} vs reference {d:e}");
        }
    }
    eprintln!("max normwise: SymPy C vs JIT {worst_sympy:e}, vs 50-digit reference {worst_ref:e}");
}
