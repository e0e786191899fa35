//! The rhs kernel's static pivoting on a model whose pivot order, chosen at the initial state,
//! goes bad along the trajectory: the threshold test must send those evaluations to the numeric
//! solver, and the trajectory must stay exact.
//!
//! States `s, y1, y2` with `M = [[1, 0, 0], [0, s, 1], [0, -1, 1]]`, `F = [1, 1, 0]`: `s' = 1`
//! (so `s = t`), `s y1' + y2' = 1` and `y2' = y1'`, so `y1' = y2' = 1/(1 + s)` (the block's
//! determinant `s + 1 > 0`) and `y1 = y2 = ln(1 + t)`. At
//! `s = 0` partial pivoting takes the third row first (|−1| > |0|); once `s > 10` that pivot is
//! below `τ = 0.1` of its candidate `s` and the kernel's result is not used.

use serde_json::json;
use sinew::Scenario;
use sinew::import::parse_model;
use sinew::{BuildOptions, CompiledModel, SimOptions, simulate};

const Y1: &str = "Function('y1')(Symbol('t'))";
const Y2: &str = "Function('y2')(Symbol('t'))";
const S: &str = "Function('s')(Symbol('t'))";

fn model() -> CompiledModel {
    let doc = json!({
        "format": "sympy-ode/1", "name": "static_pivoting", "time": "Symbol('t')",
        "states": [S, Y1, Y2], "inputs": [], "parameters": [],
        "mass_matrix": [
            ["Integer(1)", "Integer(0)", "Integer(0)"],
            ["Integer(0)", S, "Integer(1)"],
            ["Integer(0)", "Integer(-1)", "Integer(1)"],
        ],
        "forcing": ["Integer(1)", "Integer(1)", "Integer(0)"],
        "parameter_values": [], "initial_state": [0.0, 0.0, 0.0],
    });
    let m = parse_model(&doc.to_string()).expect("valid model");
    CompiledModel::build(&m, BuildOptions { jacobian: false }).expect("compiles")
}

/// The kernel's own checks: passed at `s = 0` and `s = 5`, failed at `s = 20`, where the order
/// chosen at `s = 0` has become a poor pivot.
#[test]
fn the_threshold_test_rejects_the_order_once_it_is_poor() {
    let c = model();
    let checks = c.rhs_checks;
    assert!(checks.candidates > 0, "the block is pivoted statically");
    let mut ev = c.rhs.evaluator();
    for (s, pass) in [(0.0, true), (5.0, true), (20.0, false)] {
        ev.input_mut(1).copy_from_slice(&[s, 0.0, 0.0]);
        ev.run();
        assert_eq!(checks.pass(ev.output(1)), pass, "s = {s}");
        assert_eq!(
            ev.output(2),
            [f64::from(u8::from(pass))],
            "s = {s}: the kernel's verdict"
        );
        if pass {
            // ẋ = (1, 1/(1+s), 1/(1+s)) from the kernel: a few roundings of O(1) values
            let want = 1.0 / (1.0 + s);
            for (g, w) in ev.output(0).iter().zip([1.0, want, want]) {
                assert!((g - w).abs() <= 1e-15, "s = {s}: {:?}", ev.output(0));
            }
        }
    }
}

/// The two-lane kernel's verdict, lane by lane: a lane past the threshold (`s = 20`) fails while
/// its partner (`s = 5`) passes, in either lane (what `PairSimulator` reads per right-hand side).
#[test]
fn the_two_lane_verdict_is_per_lane() {
    let c = model();
    let mut ev = c
        .rhs_x2()
        .expect("two-lane kernel")
        .evaluator_x2()
        .expect("evaluator");
    for (s, want) in [([5.0, 20.0], [1.0, 0.0]), ([20.0, 5.0], [0.0, 1.0])] {
        ev.input_mut(1).copy_from_slice(&[s, [0.0; 2], [0.0; 2]]);
        ev.run();
        assert_eq!(ev.output(2), [want], "s = {s:?}");
    }
}

/// Integrated to `t = 40` (the fallback in use for `t > 10`), DOPRI5 at rtol 1e-10 stays within
/// 1e-8 of `ln(1 + t)` in both states: the tolerance's promise (1e-10 relative per step, a few
/// hundred steps) with a margin, whichever solver computed `ẋ`.
#[test]
fn the_trajectory_is_exact_through_the_fallback() {
    let c = model();
    let t_eval: Vec<f64> = (0..=40).map(f64::from).collect();
    let sc = Scenario {
        t_span: Some([0.0, 40.0]),
        t_eval: Some(t_eval),
        ..Default::default()
    };
    let opts = SimOptions {
        rtol: 1e-10,
        atol: 1e-12,
        ..SimOptions::default()
    };
    let traj = simulate(&c, &sc, &opts).expect("integrates");
    for (t, x) in traj.t.iter().zip(&traj.x) {
        let want = t.ln_1p();
        assert!((x[0] - t).abs() <= 1e-9, "s({t}) = {}", x[0]);
        assert!((x[1] - want).abs() <= 1e-8, "y1({t}) = {} vs {want}", x[1]);
        assert!((x[2] - want).abs() <= 1e-8, "y2({t}) = {} vs {want}", x[2]);
    }
}

/// Two runs paired on the two-lane kernel (`PairSimulator`), from `s(0) = 0` and `s(0) = 8`: each
/// lane leaves the kernel's solve for the numeric one at its own time (`t > 10` and `t > 2`), and
/// both stay within 1e-8 of their exact solutions `y1 = y2 = ln((1 + s(0) + t) / (1 + s(0)))`, the
/// bound of the single run above (each lane is held to its own error norm at the same tolerance,
/// on the finer of the two step sequences).
#[test]
fn paired_runs_fall_back_lane_by_lane() {
    let c = model();
    let t_eval: Vec<f64> = (0..=40).map(f64::from).collect();
    let scenario = |s0: f64| Scenario {
        t_span: Some([0.0, 40.0]),
        t_eval: Some(t_eval.clone()),
        initial_state: Some(vec![s0, 0.0, 0.0].into()),
        ..Default::default()
    };
    let (a, b) = (scenario(0.0), scenario(8.0));
    let opts = SimOptions {
        rtol: 1e-10,
        atol: 1e-12,
        ..SimOptions::default()
    };
    let mut pair = sinew::PairSimulator::new(&c).expect("two-lane kernel");
    let runs = pair
        .simulate([&a, &b], &opts)
        .map(|r| r.expect("integrates"));
    // integrated as a pair (both lanes report the pair's one step sequence), not redone alone
    assert_eq!(runs[0].stats, runs[1].stats);
    for (traj, s0) in runs.into_iter().zip([0.0, 8.0]) {
        assert_eq!(traj.t.len(), 41, "paired on the shared samples");
        for (t, x) in traj.t.iter().zip(&traj.x) {
            let want = ((1.0 + s0 + t) / (1.0 + s0)).ln();
            assert!(
                (x[0] - (s0 + t)).abs() <= 1e-9,
                "s0 {s0}: s({t}) = {}",
                x[0]
            );
            assert!(
                (x[1] - want).abs() <= 1e-8,
                "s0 {s0}: y1({t}) = {} vs {want}",
                x[1]
            );
            assert!(
                (x[2] - want).abs() <= 1e-8,
                "s0 {s0}: y2({t}) = {} vs {want}",
                x[2]
            );
        }
    }
}
