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

/// Every row of `docs/errors.md` whose test column names `test` as *cli*: its message (the text
/// between the first pair of backticks; `…` stands for any text) appears in `stderr`.
fn documented(test: &str, stderr: &str) {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/errors.md"))
            .unwrap();
    let rows: Vec<&str> = doc
        .lines()
        .filter(|l| l.starts_with('|') && l.trim_end().ends_with(&format!("*cli* `{test}` |")))
        .collect();
    assert!(
        !rows.is_empty(),
        "docs/errors.md has no *cli* row for `{test}`"
    );
    for row in rows {
        let cell = row.split('|').nth(2).unwrap().trim();
        let message = cell.trim_matches('`').trim();
        for fragment in message.split('…').map(str::trim).filter(|f| !f.is_empty()) {
            assert!(
                stderr.contains(fragment),
                "docs/errors.md row `{message}`: `{fragment}` not in stderr:\n{stderr}"
            );
        }
    }
}

/// Runs `args`, checks the exit status and one line on stderr; returns stderr.
fn stderr_of(args: &[&str], code: i32) -> String {
    let out = sinew(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// `x' = -k x`, `k = 1`, written to a file of its own per caller (tests run in parallel).
fn decay_model(tag: &str) -> PathBuf {
    tmp(
        &format!("decay_{tag}.json"),
        &tiny_model(
            "Mul(Integer(-1), Symbol('k'), Function('x')(Symbol('t')))",
            "1.0",
        ),
    )
}

/// `x' = -x` from 1: `x(1) = e^-1`, to a few times the tolerance whatever the method.
fn final_state(args: &[&str]) -> f64 {
    let out = sinew(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    floats(v["x"].as_array().unwrap().last().unwrap())[0]
}

#[test]
fn tolerances_negative_in_both_spellings_and_floored_when_tiny() {
    let m = decay_model("d1");
    let m = m.to_str().unwrap();
    let mut all = String::new();
    for args in [
        &["simulate", m, "--t-end", "1", "--rtol=-1"][..],
        &["simulate", m, "--t-end", "1", "--rtol", "-1"],
        &["simulate", m, "--t-end", "1", "--atol", "0"],
        &["bench", m, "--rtol", "-1e-3"],
    ] {
        let err = stderr_of(args, 2);
        assert!(
            err.contains("tolerances must be positive"),
            "{args:?}: {err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        all.push_str(&err);
    }
    documented(
        "tolerances_negative_in_both_spellings_and_floored_when_tiny",
        &all,
    );
    // Below what f64 can deliver: raised to 100 ε with a warning, and the run succeeds, as
    // accurate as rtol 1e-13 can be (x(1) = e^-1 within 1e-11: the floor's target plus the
    // accumulation over ~1000 steps).
    let out = sinew(&[
        "simulate", m, "--t-end", "1", "--rtol", "1e-300", "--atol", "1e-300",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains(
            "warning: rtol 1e-300 is below what f64 can deliver; raised to 2.220446049250313e-14"
        ),
        "{err}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let x1 = floats(v["x"].as_array().unwrap().last().unwrap())[0];
    assert!((x1 - (-1f64).exp()).abs() < 1e-11, "{x1}");
    documented("tiny_rtol_is_raised_with_a_warning", &err);
}

#[test]
fn tiny_rtol_is_raised_with_a_warning() {
    // The row's wording is checked with the run above; this one checks the floor is a floor:
    // an rtol just above it is used unchanged (no warning).
    let m = decay_model("d2");
    let out = sinew(&[
        "simulate",
        m.to_str().unwrap(),
        "--t-end",
        "1",
        "--rtol",
        "1e-13",
    ]);
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn method_names_any_case_with_scipy_aliases() {
    let m = decay_model("d3");
    let m = m.to_str().unwrap();
    let exact = (-1f64).exp();
    for name in [
        "dopri5", "DOPRI5", "RK45", "rk45", "DOP853", "Radau", "RADAU5", "BDF", "rodas5p", "Tsit5",
    ] {
        let x1 = final_state(&[
            "simulate", m, "--t-end", "1", "--method", name, "--rtol", "1e-8", "--atol", "1e-10",
        ]);
        // rtol 1e-8: every method within 1e-6 of e^-1 (BDF's accumulated error the largest).
        assert!((x1 - exact).abs() < 1e-6, "{name}: {x1}");
    }
    let out = sinew(&["simulate", m, "--t-end", "1", "--method", "LSODA"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(err.contains("`radau5` or `bdf`"), "{err}");
    let out = sinew(&["simulate", m, "--t-end", "1", "--method", "euler"]);
    assert_eq!(out.status.code(), Some(2));
    let err2 = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(err2.contains("RK45 (= dopri5)"), "{err2}");
    documented("method_names_any_case_with_scipy_aliases", &(err + &err2));
}

#[test]
fn nan_tokens_in_json_files_are_named_with_their_line() {
    let m = decay_model("d4");
    let m = m.to_str().unwrap();
    let scen = tmp(
        "nan_scenario.json",
        "{\n  \"t_span\": [0, 1],\n  \"initial_state\": [NaN]\n}\n",
    );
    let e1 = stderr_of(&["simulate", m, "--scenario", scen.to_str().unwrap()], 2);
    assert!(
        e1.contains("NaN is not a number in JSON: write null or a string (line 3, column 21)"),
        "{e1}"
    );
    let pts = tmp("inf_points.json", "[\n {\"t\": 0,\n  \"x\": [Infinity]}]");
    let e2 = stderr_of(&["eval", m, "--points", pts.to_str().unwrap()], 2);
    assert!(e2.contains("inf_points.json: Infinity is not a number in JSON: write null or a string (line 3, column 9)"), "{e2}");
    documented(
        "nan_tokens_in_json_files_are_named_with_their_line",
        &(e1 + &e2),
    );
}

/// `x' = x²` from `1e308`: the square overflows at once. The failure line prints the state as
/// `1e308`, never as a 309-digit integer.
#[test]
fn huge_numbers_in_messages_are_in_e_form() {
    let model = tmp(
        "square.json",
        &tiny_model("Pow(Function('x')(Symbol('t')), Integer(2))", "1.0"),
    );
    let scen = tmp(
        "huge.json",
        r#"{"t_span": [0, 1], "initial_state": [1e308]}"#,
    );
    let out = std::env::temp_dir().join(format!("sinew-cli-{}/huge-out.json", std::process::id()));
    let err = stderr_of(
        &[
            "simulate",
            model.to_str().unwrap(),
            "--scenario",
            scen.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        1,
    );
    assert!(err.contains("x = [1e308]"), "{err}");
    assert!(!err.contains("0000000000"), "{err}");
    documented("huge_numbers_in_messages_are_in_e_form", &err);
}

#[test]
fn every_subcommand_has_runnable_examples_and_version() {
    let out = sinew(&["--version"]);
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        format!("sinew {}", env!("CARGO_PKG_VERSION"))
    );
    let dir = std::env::temp_dir().join(format!("sinew-cli-{}/examples", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut ran = 0;
    for sub in ["simulate", "eval", "init", "bench", "emit-c"] {
        let out = sinew(&[sub, "--help"]);
        assert!(out.status.success());
        let help = String::from_utf8_lossy(&out.stdout).into_owned();
        let lines: Vec<&str> = help.lines().map(str::trim).collect();
        let examples: Vec<&&str> = lines
            .iter()
            .filter(|l| l.starts_with(&format!("sinew {sub} ")))
            .collect();
        assert!(
            !examples.is_empty(),
            "`sinew {sub} --help` has no example:\n{help}"
        );
        // The examples on the built-in model run as printed (comments after `#` dropped), after
        // the `echo` lines that write their input files.
        for line in &lines {
            let line = line.split('#').next().unwrap().trim();
            if line.starts_with("echo ") {
                let out = Command::new("sh")
                    .args(["-c", line])
                    .current_dir(&dir)
                    .output()
                    .unwrap();
                assert!(out.status.success(), "`{line}`");
                continue;
            }
            if !(line.starts_with(&format!("sinew {sub} ")) && line.contains("@tutorial")) {
                continue;
            }
            let args: Vec<&str> = line.split_whitespace().skip(1).collect();
            let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
                .args(&args)
                .current_dir(&dir)
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "`{line}`: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            ran += 1;
        }
    }
    assert!(ran >= 5, "{ran} examples ran");
    // What the examples wrote is what they say.
    assert!(dir.join("states.csv").exists() && dir.join("run.npz").exists());
    assert_eq!(
        &std::fs::read(dir.join("states.png")).unwrap()[..8],
        b"\x89PNG\r\n\x1a\n"
    );
    let header = std::fs::read_to_string(dir.join("arm.h")).unwrap();
    assert!(header.contains("void rhs_eval("), "{header}");
}

#[test]
fn unsupported_extensions_are_refused_before_the_run() {
    let m = decay_model("d5");
    let m = m.to_str().unwrap();
    let dir = std::env::temp_dir().join(format!("sinew-cli-{}", std::process::id()));
    let xlsx = dir.join("run.xlsx");
    let e1 = stderr_of(
        &[
            "simulate",
            m,
            "--t-end",
            "1",
            "--out",
            xlsx.to_str().unwrap(),
        ],
        2,
    );
    assert!(!xlsx.exists());
    let pdf = dir.join("run.pdf");
    let e2 = stderr_of(
        &[
            "simulate",
            m,
            "--t-end",
            "1",
            "--plot",
            pdf.to_str().unwrap(),
        ],
        2,
    );
    assert!(!pdf.exists());
    documented(
        "unsupported_extensions_are_refused_before_the_run",
        &(e1 + &e2),
    );
}

/// The plot in both formats: a PNG of the documented size (2 columns of 520 px, 5 rows of 210 px
/// and the 44 px title for the tutorial's ten states) whose pixels are not all one colour and
/// include intermediate greys (anti-aliasing), and an SVG with the unit-carrying labels.
#[test]
fn plots_png_and_svg_with_units() {
    let dir = std::env::temp_dir().join(format!("sinew-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("states.png");
    let svg = dir.join("states.svg");
    for p in [&png, &svg] {
        let out = sinew(&[
            "simulate",
            "@tutorial",
            "--t-end",
            "1",
            "--out",
            dir.join("p.csv").to_str().unwrap(),
            "--plot",
            p.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), (2 * 520, 5 * 210 + 44));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..80]);
    for label in [
        "q1 [deg]",
        "u1 [deg/s]",
        "a_biceps [-]",
        "time [s]",
        "arm_lever: default scenario",
    ] {
        assert!(text.contains(label), "{label} missing from the SVG");
    }
    assert!(
        !text.contains(">-0.0<") && !text.contains(">-0<"),
        "a -0 tick"
    );
    let out = sinew(&[
        "simulate",
        "@tutorial",
        "--t-end",
        "1",
        "--out",
        dir.join("p.csv").to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--radians",
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("q1 [rad]") && text.contains("u1 [rad/s]"));
}

/// A scenario that fails: `sinew bench` prints what it measured (parse, lower, each kernel's
/// compile time) and then the failure, exit 1. The kernels listed are those `simulate` builds for
/// the method: no Jacobian for an explicit one.
#[test]
fn bench_reports_measurements_before_a_failure_and_names_kernels() {
    let model = tmp(
        "blowup_bench.json",
        &tiny_model("Pow(Function('x')(Symbol('t')), Integer(2))", "1.0"),
    );
    let scen = tmp("blowup_scen.json", r#"{"t_span": [0, 2]}"#);
    let out = sinew(&[
        "bench",
        model.to_str().unwrap(),
        "--scenario",
        scen.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        stdout.contains("compile") && stdout.contains("mass_forcing") && stdout.contains("rhs"),
        "{stdout}"
    );
    assert!(!stdout.contains("jacobian"), "{stdout}");
    assert!(err.contains("integration failed: step size"), "{err}");
    documented(
        "bench_reports_measurements_before_a_failure_and_names_kernels",
        &err,
    );
    let out = sinew(&[
        "bench",
        model.to_str().unwrap(),
        "--method",
        "radau5",
        "--json",
    ]);
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let kernels = v["compile_kernels_s"].as_object().unwrap();
    assert!(
        kernels.contains_key("jacobian") && kernels.contains_key("rhs"),
        "{kernels:?}"
    );
    let sum: f64 = kernels.values().map(|s| s.as_f64().unwrap()).sum();
    let total = v["compile_s"].as_f64().unwrap();
    assert!(
        sum <= total && sum > 0.5 * total,
        "kernels {sum} of {total} s"
    );
}

/// `emit-c --out X.c` writes the unit and its header; the unit compiled with the driver lists
/// its kernels when run without one (exit 2), and evaluates `rhs` from stdin: for `x' = -k x`
/// at `x = 2`, `k = 1` (the record `t x p`), `xdot = -2`.
#[test]
fn emit_c_writes_source_and_header_that_compile() {
    let dir = std::env::temp_dir().join(format!("sinew-cli-{}/emit", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let c = dir.join("decay.c");
    let out = sinew(&[
        "emit-c",
        decay_model("d6").to_str().unwrap(),
        "--out",
        c.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("decay.h").exists());
    let exe = dir.join("decay");
    let cc = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-O2", "-DSINEW_MAIN"])
        .arg(&c)
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .unwrap();
    assert!(
        cc.status.success(),
        "{}",
        String::from_utf8_lossy(&cc.stderr)
    );
    let list = Command::new(&exe).output().unwrap();
    assert_eq!(list.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&list.stderr)
            .contains("rhs: reads t[1] x[1] r[0] p[1]; prints xdot[1]")
    );
    use std::io::Write;
    let mut child = Command::new(&exe)
        .arg("rhs")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"0 2 1\n0.5 3 2\n")
        .unwrap();
    let res = child.wait_with_output().unwrap();
    assert!(res.status.success());
    assert_eq!(String::from_utf8_lossy(&res.stdout), "-2\n-6\n");
    let out = sinew(&[
        "emit-c",
        decay_model("d7").to_str().unwrap(),
        "--out",
        dir.join("x.txt").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}
