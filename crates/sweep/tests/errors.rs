//! The sweep errors of `docs/errors.md` (section *Sweeps*), one test per row: each triggers the
//! error, checks what the message names, and that the message appears verbatim in the table.
//! (The rows marked *cli* are tested in `crates/cli/tests/sweep.rs`.)

use serde_json::{Value, json};
use sinew::{BuildOptions, CompiledModel, OdeModel};
use sinew_sweep::{Plan, Spec, SweepError, parse_runs};

/// Asserts that `message` appears verbatim in `docs/errors.md`.
fn documented(message: &str) {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/errors.md"))
        .expect("docs/errors.md");
    assert!(
        doc.contains(&format!("`{message}`")) || doc.contains(&format!("`` {message} ``")),
        "docs/errors.md does not show the message as printed:\n{message}"
    );
}

/// `tests/data/damped_oscillator.json`: states `q, u`, parameters `k, c`.
fn oscillator() -> CompiledModel {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/damped_oscillator.json"
    );
    let model = sinew::import::load_model(path).expect("valid model");
    CompiledModel::new(&model).expect("compiles")
}

fn base() -> Value {
    json!({
        "parameters": [{"name": "k", "low": 1, "high": 2}],
        "design": {"kind": "uniform", "n": 4, "seed": 1},
        "t_span": [0, 1], "metrics": ["final:q"]
    })
}

fn plan_error(v: Value) -> SweepError {
    let spec = Spec::from_value(v).expect("parses");
    Plan::new(&spec, &oscillator()).expect_err("a bad spec")
}

#[test]
fn sweep_unknown_key() {
    let mut v = base();
    v["input_shedule"] = json!({"type": "piecewise_constant", "values": [[]]});
    let e = Spec::parse(&v.to_string()).unwrap_err();
    assert!(matches!(&e, SweepError::UnknownKey { key, nearest, .. }
        if key == "input_shedule" && nearest == "input_schedule"));
    documented(&e.to_string());
    // in a nested object, the nearest key of that object
    let mut v = base();
    v["parameters"][0]["hihg"] = json!(3);
    let e = Spec::from_value(v).unwrap_err().to_string();
    assert_eq!(
        e,
        "spec: parameters[0]: unknown key `hihg` (did you mean `high`?)"
    );
}

#[test]
fn sweep_unknown_name() {
    let mut v = base();
    v["parameters"][0]["name"] = json!("kk");
    let e = plan_error(v).to_string();
    documented(&e);
    let mut v = base();
    v["initial_state"] = json!({"q": 0.5, "v": 1.0});
    let e = plan_error(v).to_string();
    assert_eq!(
        e,
        "spec: initial_state: unknown state `v` (the model has: q, u)"
    );
    documented(&e);
}

#[test]
fn sweep_wrong_vector_length() {
    let mut v = base();
    v["parameter_values"] = json!([1.0]);
    let e = plan_error(v).to_string();
    assert_eq!(
        e,
        "spec: parameter_values: expected 2 values (one per parameter: k, c), found 1"
    );
    documented(&e);
}

#[test]
fn sweep_bad_run_selection() {
    let e = parse_runs("3-30", 25).unwrap_err().to_string();
    documented(&e);
}

/// The SymPy export of the tutorial, its initial state `fsolve`'s solution of the constraints.
fn arm_lever() -> OdeModel {
    sinew::import::load_model(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/arm_lever.json"
    ))
    .expect("loads")
}

/// A sweep of the tutorial's lever stiffness `k` from `x0` (by name).
fn arm_spec(x0: Value, consistent: bool) -> Spec {
    Spec::from_value(json!({
        "parameters": [{"name": "k", "low": 1, "high": 10}],
        "design": {"kind": "grid", "points": 2},
        "t_span": [0, 0.2], "n_samples": 3,
        "initial_state": x0, "make_consistent": consistent,
        "metrics": ["final:q1", "final:q4"]
    }))
    .expect("parses")
}

/// The exported state satisfies the constraints (to `fsolve`'s ~1e-12, well inside the 1e-8
/// tolerance) and runs; moving `q4` (the lever angle, a dependent coordinate) by 0.01 rad breaks
/// the holonomic constraints, and the sweep stops before its first run naming the constraint and
/// its residual, unless asked to make the state consistent, which gives back the exported angle.
#[test]
fn sweep_inconsistent_initial_state() {
    let model = arm_lever();
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: false }).unwrap();
    let q4 = model.initial_state[3];
    let exported = Plan::new(&arm_spec(json!({}), false), &compiled).unwrap();
    let ok = sinew_sweep::run(&compiled, &exported, &[0, 1], 1).expect("a consistent state runs");
    assert!(ok.iter().all(|r| r.is_ok()), "{ok:?}");

    let moved = json!({"q4": q4 + 0.01});
    let plan = Plan::new(&arm_spec(moved.clone(), false), &compiled).unwrap();
    let e = sinew_sweep::run(&compiled, &plan, &[0, 1], 1).unwrap_err();
    let SweepError::Inconsistent {
        run,
        what,
        residual,
        tolerance,
        ..
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!((run, what), (0, "holonomic"));
    assert!(residual.abs() > 1e-4 && tolerance == 1e-8, "{residual}");
    documented(&e.to_string());

    let plan = Plan::new(&arm_spec(moved, true), &compiled).unwrap();
    let fixed = sinew_sweep::run(&compiled, &plan, &[0, 1], 1).expect("made consistent");
    for (a, b) in fixed.iter().zip(&ok) {
        assert!(a.is_ok(), "{a:?}");
        // the same consistent state up to Newton's tolerance (1e-13) and SymPy's `fsolve`
        // (~1e-12), integrated at rtol 1e-6: the final angles agree to well below 1e-6
        for (x, y) in a.metrics.iter().zip(&b.metrics) {
            assert!((x - y).abs() < 1e-6, "{x} vs {y}");
        }
    }
}
