//! The `sinew` binary end to end: files in, JSON out, exit statuses.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::{Value, json};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(name)
}

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(args)
        .output()
        .expect("run sinew")
}

fn tmp(name: &str, content: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

fn checks() -> Value {
    serde_json::from_str(&std::fs::read_to_string(data("arm_lever_checks.json")).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// `sinew eval` at every check point: xdot and outputs to relative 1e-12 against the 50-digit
/// reference (same reasoning as the library test: a few hundred roundings, well-conditioned solve),
/// for SymPy's exported file and for the model derived natively (`@tutorial`).
#[test]
fn eval_matches_reference_points() {
    let file = data("arm_lever.json");
    for model in [file.to_str().unwrap(), "@tutorial"] {
        eval_matches_reference_points_for(model);
    }
}

fn eval_matches_reference_points_for(model: &str) {
    let c = checks();
    let pts: Vec<Value> = c["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| json!({"t": p["t"], "x": p["x"], "r": p["r"]}))
        .collect();
    let file = tmp("points.json", &Value::Array(pts).to_string());
    let out = sinew(&["eval", model, "--points", file.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let got: Vec<Value> = serde_json::from_slice(&out.stdout).unwrap();
    for (k, (g, p)) in got.iter().zip(c["points"].as_array().unwrap()).enumerate() {
        let want = floats(&p["reference"]["xdot"]);
        let have = floats(&g["xdot"]);
        let scale = want.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for (i, (h, w)) in have.iter().zip(&want).enumerate() {
            assert!(
                (h - w).abs() <= 1e-12 * w.abs().max(1e-8 * scale),
                "{model} point {k} xdot[{i}]: {h} vs {w}"
            );
        }
        for (name, w) in p["reference"]["outputs"].as_object().unwrap() {
            let (h, w) = (g["outputs"][name].as_f64().unwrap(), w.as_f64().unwrap());
            assert!(
                (h - w).abs() <= 1e-12 * w.abs().max(1e-12),
                "{model} point {k} {name}: {h} vs {w}"
            );
        }
    }
}

/// `sinew init` from the tutorial's fsolve guess (-10°, 0°, 75°) reproduces its printed angles
/// [5, -0.60986636, 9.44918589, 88.68812842]°. The tutorial prints 8 decimals (±5e-9°); Newton
/// converges to 1e-13 in the constraints, so the difference is the printing's rounding only.
#[test]
fn init_reproduces_tutorial_angles() {
    let deg = std::f64::consts::PI / 180.0;
    let x0 = [
        5.0 * deg,
        -10.0 * deg,
        0.0,
        75.0 * deg,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    let scen = tmp("init.json", &json!({"initial_state": x0}).to_string());
    let out = sinew(&[
        "init",
        data("arm_lever.json").to_str().unwrap(),
        "--scenario",
        scen.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let x = floats(&v["initial_state"]);
    let want = [5.0, -0.60986636, 9.44918589, 88.68812842];
    for i in 0..4 {
        assert!(
            (x[i] / deg - want[i]).abs() <= 5.1e-9,
            "q{}: {} deg",
            i + 1,
            x[i] / deg
        );
    }
}

/// The default method and tolerances on the pulse scenario: within 1e-3 of the tight reference in
/// every state (SciPy's RK45 call in the tutorial is off by 1.8e-2 because it steps over the
/// switches; the default here stops at them and measures ~1e-6).
#[test]
fn simulate_default_tolerances_is_accurate_and_writes_csv() {
    let c = checks();
    let sc = &c["scenarios"][1];
    let scen = json!({
        "t_span": sc["t_span"], "t_eval": sc["t_eval"], "input_schedule": sc["input_schedule"],
    });
    let file = tmp("pulse.json", &scen.to_string());
    let out = sinew(&[
        "simulate",
        data("arm_lever.json").to_str().unwrap(),
        "--scenario",
        file.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "ok");
    let xs = v["x"].as_array().unwrap();
    let refs = sc["x"].as_array().unwrap();
    assert_eq!(xs.len(), refs.len());
    let err = xs
        .iter()
        .zip(refs)
        .flat_map(|(a, b)| {
            floats(a)
                .into_iter()
                .zip(floats(b))
                .map(|(x, y)| (x - y).abs())
        })
        .fold(0.0, f64::max);
    assert!(err <= 1e-3, "max error {err}");
    let csv = std::env::temp_dir().join(format!("sinew-cli-{}/pulse.csv", std::process::id()));
    let out = sinew(&[
        "simulate",
        data("arm_lever.json").to_str().unwrap(),
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("t,q1,q2,q3,q4,u1,u2,u3,u4,a_biceps,a_triceps,")
    );
    assert_eq!(lines.count(), 301);
}

fn tiny_model(forcing: &str, parameter_value: &str) -> String {
    format!(
        r#"{{"format": "sympy-ode/1", "name": "tiny", "time": "Symbol('t')",
        "states": ["Function('x')(Symbol('t'))"], "inputs": [], "parameters": ["Symbol('k')"],
        "mass_matrix": [["Integer(1)"]], "forcing": ["{forcing}"],
        "parameter_values": [{parameter_value}], "initial_state": [1.0]}}"#
    )
}

fn fails_with(args: &[&str], code: i32, needle: &str) {
    let out = sinew(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    assert!(
        err.contains(needle),
        "stderr `{err}` should mention `{needle}`"
    );
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one line on stderr: {err}"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn bad_input_is_exit_2_with_one_line() {
    let text = std::fs::read_to_string(data("arm_lever.json")).unwrap();
    let truncated = tmp("truncated.json", &text[..text.len() / 2]);
    fails_with(
        &["simulate", truncated.to_str().unwrap(), "--t-end", "1"],
        2,
        "line",
    );
    let unknown = tmp(
        "unknown.json",
        &tiny_model("Mul(I, Function('x')(Symbol('t')))", "1.0"),
    );
    fails_with(
        &["simulate", unknown.to_str().unwrap(), "--t-end", "1"],
        2,
        "forcing[0]",
    );
    let undeclared = tmp(
        "undeclared.json",
        &tiny_model("Mul(Symbol('m'), Function('x')(Symbol('t')))", "1.0"),
    );
    fails_with(
        &["simulate", undeclared.to_str().unwrap(), "--t-end", "1"],
        2,
        "m",
    );
    let nonfinite = tmp("nonfinite.json", &tiny_model("Symbol('k')", "NaN"));
    fails_with(
        &["simulate", nonfinite.to_str().unwrap(), "--t-end", "1"],
        2,
        "k",
    );
    let shape = tmp(
        "shape.json",
        &tiny_model("Symbol('k')", "1.0")
            .replace(r#"[["Integer(1)"]]"#, r#"[["Integer(1)", "Integer(0)"]]"#),
    );
    fails_with(
        &["simulate", shape.to_str().unwrap(), "--t-end", "1"],
        2,
        "mass_matrix",
    );
    let ok = tmp(
        "ok.json",
        &tiny_model(
            "Mul(Integer(-1), Symbol('k'), Function('x')(Symbol('t')))",
            "1.0",
        ),
    );
    fails_with(&["simulate", ok.to_str().unwrap()], 2, "t_span");
    fails_with(
        &[
            "simulate",
            ok.to_str().unwrap(),
            "--t-end",
            "1",
            "--rtol=-1",
        ],
        2,
        "tolerance",
    );
}

/// x' = x² from x(0) = 1 blows up at t = 1: the integration fails (exit 1), the partial trajectory
/// is still written, and it reaches close to the singularity. The numerical blow-up time differs
/// from 1 by about the tolerance (rtol 1e-6 relative error in x delays the pole by ~1e-6), so the
/// last accepted time lies in (0.99, 1 + 1e-5).
#[test]
fn failed_integration_is_exit_1_and_keeps_the_partial_trajectory() {
    let model = tmp(
        "blowup.json",
        &tiny_model("Pow(Function('x')(Symbol('t')), Integer(2))", "1.0"),
    );
    let out_file =
        std::env::temp_dir().join(format!("sinew-cli-{}/blowup-out.json", std::process::id()));
    let out = sinew(&[
        "simulate",
        model.to_str().unwrap(),
        "--t-end",
        "2",
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    assert_eq!(v["status"], "failed");
    let t = floats(&v["t"]);
    let last = *t.last().unwrap();
    assert!(
        last > 0.99 && last < 1.0 + 1e-5,
        "partial trajectory ends at {last}"
    );
    let x_last = floats(v["x"].as_array().unwrap().last().unwrap())[0];
    assert!(x_last > 1e4, "the state was blowing up: {x_last}");
}

#[test]
fn emit_c_and_bench_run() {
    let out = sinew(&["emit-c", data("arm_lever.json").to_str().unwrap()]);
    assert!(out.status.success());
    let c = String::from_utf8_lossy(&out.stdout);
    assert!(c.contains("mass_forcing") && c.contains("double"));
    let out = sinew(&["bench", data("arm_lever.json").to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["parse_s", "lower_s", "compile_s"] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert!(v["ir_ops"]["fmul"].as_u64().unwrap() > 0);
    assert!(v["eval_ns"]["mass_forcing"].as_f64().unwrap() > 0.0);
}

/// `x' = -1` from 1 and `y' = sqrt(x - 1/2)`: the root's argument `1/2 - t` goes negative after
/// `t = 1/2`. `simulate` exits 1 with one line naming the operation, its negative argument and the
/// equation, and still writes the trajectory up to the failure (which ends just before `t = 1/2`:
/// within 1e-6 of it, since the step size collapses there).
#[test]
fn domain_error_is_diagnosed_and_partial_trajectory_written() {
    let model = tmp(
        "sqrt_negative.json",
        r#"{"format": "sympy-ode/1", "name": "sqrt_negative", "time": "Symbol('t')",
        "states": ["Function('x')(Symbol('t'))", "Function('y')(Symbol('t'))"],
        "mass_matrix": [["Integer(1)", "Integer(0)"], ["Integer(0)", "Integer(1)"]],
        "forcing": ["Integer(-1)",
          "Pow(Add(Function('x')(Symbol('t')), Rational(-1, 2)), Rational(1, 2))"],
        "parameter_values": [], "initial_state": [1.0, 0.0]}"#,
    );
    let out_file =
        std::env::temp_dir().join(format!("sinew-cli-{}/sqrt-out.json", std::process::id()));
    let args = [
        "simulate",
        model.to_str().unwrap(),
        "--t-end",
        "1",
        "--out",
        out_file.to_str().unwrap(),
    ];
    fails_with(&args, 1, "; cause: sqrt(-");
    fails_with(&args, 1, ") = NaN in forcing[1] at t = 0.5");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    assert_eq!(v["status"], "failed");
    assert!(
        v["message"].as_str().unwrap().contains("cause: sqrt(-"),
        "{}",
        v["message"]
    );
    let t = floats(&v["t"]);
    let last = *t.last().unwrap();
    assert!(last < 0.5 && last > 0.5 - 1e-6, "ends at {last}");
    let xs = v["x"].as_array().unwrap();
    assert_eq!(xs.len(), t.len());
    // x(t) = 1 - t is integrated exactly up to rounding (constant derivative).
    let x_last = floats(xs.last().unwrap())[0];
    assert!((x_last - (1.0 - last)).abs() <= 1e-14, "{x_last} at {last}");
}

/// `M = [[k]]` with `k = 0`: singular at the first evaluation. Exit 1, and the CSV still has its
/// header and the one sample (the initial state) computed before the failure.
#[test]
fn singular_mass_matrix_writes_partial_csv_and_exits_1() {
    let model = tmp(
        "singular.json",
        &tiny_model("Integer(1)", "0.0").replace(r#"[["Integer(1)"]]"#, r#"[["Symbol('k')"]]"#),
    );
    let csv = std::env::temp_dir().join(format!("sinew-cli-{}/singular.csv", std::process::id()));
    fails_with(
        &[
            "simulate",
            model.to_str().unwrap(),
            "--t-end",
            "1",
            "--out",
            csv.to_str().unwrap(),
        ],
        1,
        "singular mass matrix (row 0) at t = 0",
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines, ["t,x", "0.0,1.0"]);
}
