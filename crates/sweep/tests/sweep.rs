//! The sweep engine on a damped oscillator `q' = u, u' = −k q − c u`: analytic final states and
//! dissipated energy, determinism across thread counts, shard + merge equal to the unsharded run,
//! a failing run recorded while the others complete, and named errors for bad specs.

use serde_json::{Value, json};
use sinew::{BuildOptions, CompiledModel, OdeModel};
use sinew_sweep as core;
use sinew_sweep::{Plan, Row, Spec, SweepError};

/// The oscillator of `tests/data/damped_oscillator.json`: unit mass, `k = 4`, `c = 0.5`,
/// `q(0) = 1`, `u(0) = 0`; outputs `energy = (u² + k q²) / 2` and `power = c u²` (dissipation).
fn oscillator() -> (OdeModel, CompiledModel) {
    let model = sinew::import::load_model(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/damped_oscillator.json"
    ))
    .expect("valid model");
    let compiled =
        CompiledModel::build(&model, BuildOptions { jacobian: false }).expect("compiles");
    (model, compiled)
}

/// `(q, u)` at `t` for `q(0) = 1, u(0) = 0`, underdamped (`c² < 4k`).
fn analytic(k: f64, c: f64, t: f64) -> (f64, f64) {
    let (a, w) = (c / 2.0, (k - c * c / 4.0).sqrt());
    let e = (-a * t).exp();
    let q = e * ((w * t).cos() + a / w * (w * t).sin());
    let u = -e * (k / w) * (w * t).sin();
    (q, u)
}

fn spec(v: Value) -> Spec {
    Spec::parse(&v.to_string()).expect("valid spec")
}

fn lhs_spec() -> Spec {
    spec(json!({
        "parameters": [{"name": "k", "low": 1, "high": 10}, {"name": "c", "low": 0.1, "high": 1}],
        "design": {"kind": "latin_hypercube", "n": 24, "seed": 42},
        "t_span": [0, 5], "n_samples": 101,
        "metrics": ["final:q", "min:u", "max:power", "integral:power"]
    }))
}

fn sweep(compiled: &CompiledModel, plan: &Plan, runs: &[usize], threads: usize) -> Vec<Row> {
    core::run(compiled, plan, runs, threads).expect("sweep runs")
}

#[test]
fn final_states_and_dissipation_match_the_analytic_solution() {
    let (_, compiled) = oscillator();
    let s = spec(json!({
        "parameters": [
            {"name": "k", "low": 1, "high": 10, "points": 3},
            {"name": "c", "low": 0.1, "high": 1, "points": 2}
        ],
        "design": {"kind": "grid"},
        "t_span": [0, 10], "n_samples": 4001,
        "rtol": 1e-10, "atol": 1e-12,
        "metrics": ["final:q", "final:u", "integral:power"]
    }));
    let plan = Plan::new(&s, &compiled).unwrap();
    let all: Vec<usize> = (0..plan.points.len()).collect();
    let rows = sweep(&compiled, &plan, &all, 2);
    assert_eq!(rows.len(), 6);
    // First parameter slowest, ends included.
    assert_eq!(rows[0].params, [1.0, 0.1]);
    assert_eq!(rows[1].params, [1.0, 1.0]);
    assert_eq!(rows[2].params, [5.5, 0.1]);
    assert_eq!(rows[5].params, [10.0, 1.0]);
    for r in &rows {
        assert!(r.failure.is_none(), "run {} failed: {:?}", r.run, r.failure);
        let (k, c) = (r.params[0], r.params[1]);
        let (q, u) = analytic(k, c, 10.0);
        assert!(
            (r.metrics[0] - q).abs() < 1e-7,
            "run {}: q {} vs {q}",
            r.run,
            r.metrics[0]
        );
        assert!(
            (r.metrics[1] - u).abs() < 1e-7,
            "run {}: u {} vs {u}",
            r.run,
            r.metrics[1]
        );
        // Energy balance: ∫ c u² dt = E(0) − E(10), E = (k q² + u²)/2; trapezoid at dt = 2.5e-3.
        let dissipated = 0.5 * k - 0.5 * (k * q * q + u * u);
        assert!(
            (r.metrics[2] - dissipated).abs() < 1e-4 * dissipated.max(1.0),
            "run {}: integral {} vs {dissipated}",
            r.run,
            r.metrics[2]
        );
        assert!(r.stats[0] > 0 && r.stats[1] > 0);
    }
}

#[test]
fn rows_do_not_depend_on_the_thread_count() {
    let (_, compiled) = oscillator();
    let plan = Plan::new(&lhs_spec(), &compiled).unwrap();
    let all: Vec<usize> = (0..plan.points.len()).collect();
    let one = core::to_csv(&plan, &sweep(&compiled, &plan, &all, 1));
    let two = core::to_csv(&plan, &sweep(&compiled, &plan, &all, 2));
    assert_eq!(one, two);
    // Same seed, same runs; another seed, other runs.
    assert_eq!(
        plan.points,
        Plan::new(&lhs_spec(), &compiled).unwrap().points
    );
    let mut other = lhs_spec();
    other.design = core::Design::LatinHypercube { n: 24, seed: 43 };
    assert_ne!(plan.points, Plan::new(&other, &compiled).unwrap().points);
    // Latin hypercube: one sample in each of the 24 strata of every parameter.
    for (j, (lo, hi)) in [(1.0, 10.0), (0.1, 1.0)].into_iter().enumerate() {
        let mut strata: Vec<usize> = plan
            .points
            .iter()
            .map(|p| ((p[j] - lo) / (hi - lo) * 24.0).floor() as usize)
            .collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..24).collect::<Vec<_>>());
    }
}

#[test]
fn shards_merge_into_the_unsharded_output() {
    let (_, compiled) = oscillator();
    let plan = Plan::new(&lhs_spec(), &compiled).unwrap();
    let all: Vec<usize> = (0..plan.points.len()).collect();
    let whole = core::to_csv(&plan, &sweep(&compiled, &plan, &all, 2));
    let shards: Vec<(String, String)> = (0..5)
        .rev()
        .map(|k| {
            let runs = plan.shard(k, 5);
            assert!(runs.iter().all(|i| i % 5 == k));
            let rows = sweep(&compiled, &plan, &runs, 1);
            (format!("shard{k}.csv"), core::to_csv(&plan, &rows))
        })
        .collect();
    assert_eq!(core::merge(&shards, None).unwrap(), whole);
    assert_eq!(core::merge(&shards, Some(24)).unwrap(), whole);

    // A shard given twice: a duplicated run, named.
    let mut dup = shards.clone();
    dup.push(("again.csv".into(), shards[0].1.clone()));
    let e = core::merge(&dup, None).unwrap_err().to_string();
    assert!(e.contains("again.csv") && e.contains("duplicated"), "{e}");
    // A shard left out: every missing run, named (shard 4 of 5: runs 4, 9, 14, 19).
    let e = core::merge(&shards[1..], None).unwrap_err().to_string();
    assert_eq!(e, "merge: 4 of 24 runs missing: 4, 9, 14, 19");
    // The last runs missing are caught only with the expected count.
    let e = core::merge(&shards, Some(27)).unwrap_err().to_string();
    assert_eq!(e, "merge: 3 of 27 runs missing: 24-26");
    // Shards 4 and 3 left out: the last run, 23, is missing too but seen only with the count.
    let e = core::merge(&shards[2..], None).unwrap_err().to_string();
    assert_eq!(e, "merge: 8 of 23 runs missing: 3-4, 8-9, 13-14, 18-19");
    let e = core::merge(&shards[2..], Some(24)).unwrap_err().to_string();
    assert_eq!(e, "merge: 9 of 24 runs missing: 3-4, 8-9, 13-14, 18-19, 23");
}

#[test]
fn a_failing_run_is_recorded_and_the_others_complete() {
    let (_, compiled) = oscillator();
    // k = 1e12 is so stiff that DOPRI5 needs ~1e7 steps: it hits the step limit.
    let s = spec(json!({
        "parameters": [{"name": "k", "low": 1, "high": 1e12, "points": 2}, {"name": "c", "low": 0.5, "high": 0.5}],
        "design": {"kind": "grid", "points": 1},
        "t_span": [0, 10], "n_samples": 11, "max_steps": 5000,
        "metrics": ["final:q"]
    }));
    let plan = Plan::new(&s, &compiled).unwrap();
    let rows = sweep(&compiled, &plan, &[0, 1], 2);
    assert!(rows[0].failure.is_none());
    assert!((rows[0].metrics[0] - analytic(1.0, 0.5, 10.0).0).abs() < 1e-5);
    let msg = rows[1].failure.as_deref().expect("the stiff run fails");
    assert!(msg.starts_with("integration failed"), "{msg}");
    assert!(!msg.contains('\n'));
    assert!(rows[1].metrics.is_empty() && rows[1].stats[0] > 0);
    let csv = core::to_csv(&plan, &rows);
    let line = csv.lines().nth(2).unwrap();
    let fields = core::split_csv(line);
    assert_eq!(fields.len(), 3 + 2 + 1 + 3, "{line}");
    assert_eq!((fields[0].as_str(), fields[1].as_str()), ("1", "failed"));
    assert_eq!(fields[2], msg);
    assert_eq!(fields[5], "");
}

fn plan_error(v: Value) -> String {
    let (_, compiled) = oscillator();
    match Plan::new(&spec(v), &compiled) {
        Ok(_) => panic!("accepted a bad spec"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_names_are_named_before_running() {
    let base = |params: Value, metrics: Value| {
        json!({
            "parameters": params, "design": {"kind": "uniform", "n": 4, "seed": 1},
            "t_span": [0, 1], "metrics": metrics
        })
    };
    let e = plan_error(base(
        json!([{"name": "kk", "low": 1, "high": 2}]),
        json!(["final:q"]),
    ));
    assert_eq!(
        e,
        "spec: parameters[0].name: unknown parameter `kk` (the model has: k, c)"
    );
    let e = plan_error(base(
        json!([{"name": "k", "low": 1, "high": 2}]),
        json!(["final:q", "max:zz"]),
    ));
    assert_eq!(
        e,
        "spec: metrics[1]: unknown state or output `zz` (the model has: q, u, energy, power)"
    );
    let e = plan_error(base(
        json!([{"name": "k", "low": 1, "high": 2}]),
        json!(["mean:q"]),
    ));
    assert!(e.contains("unknown metric kind `mean`"), "{e}");
    let e = plan_error(base(json!([{"name": "k", "low": 3, "high": 2}]), json!([])));
    assert!(
        e.contains("parameters[0] (k)") && e.contains("above high"),
        "{e}"
    );
    let e = plan_error(base(
        json!([{"name": "level:e:0", "low": 0, "high": 1}]),
        json!([]),
    ));
    assert!(e.contains("unknown input `e`"), "{e}");
    let e = plan_error(json!({
        "parameters": [{"name": "k", "low": 1, "high": 2}], "design": {"kind": "grid"},
        "t_span": [0, 1], "metrics": []
    }));
    assert!(e.contains("parameters[0] (k).points"), "{e}");
    // Unknown fields and designs are parse errors that name them.
    let e = Spec::parse(
        r#"{"parameters": [], "design": {"kind": "sobol"}, "t_span": [0, 1], "metrics": []}"#,
    )
    .unwrap_err();
    assert!(
        matches!(e, SweepError::Parse { .. }) && e.to_string().contains("sobol"),
        "{e}"
    );
    let e = Spec::parse(r#"{"parameters": [], "design": {"kind": "grid"}, "t_span": [0, 1], "metrics": [], "rtoll": 1}"#)
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "spec: top level: unknown key `rtoll` (did you mean `rtol`?)"
    );
}

#[test]
fn tutorial_geometry_sweeps_solve_the_constraints_per_run() {
    let (model, _) = sinew::tutorial::arm_lever().expect("derives");
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: false }).expect("builds");
    // The constraints read the geometry, not the lever's spring: a sweep over `lC` solves them
    // per run, one over `k` reuses a worker's last solution (the sweep caches by these values).
    let read: Vec<&str> = compiled
        .constraint_parameters()
        .iter()
        .map(|&i| compiled.parameter_names[i].as_str())
        .collect();
    assert!(read.contains(&"lC") && !read.contains(&"k"), "{read:?}");
    let k_sweep = spec(json!({
        "parameters": [{"name": "k", "low": 1, "high": 10, "points": 3}],
        "design": {"kind": "grid"},
        "t_span": [0, 0.2], "n_samples": 21,
        "make_consistent": true,
        "metrics": ["final:q1"]
    }));
    let k_plan = Plan::new(&k_sweep, &compiled).unwrap();
    let one = core::to_csv(&k_plan, &sweep(&compiled, &k_plan, &[0, 1, 2], 1));
    let each: Vec<String> = (0..3)
        .map(|i| core::to_csv(&k_plan, &sweep(&compiled, &k_plan, &[i], 1)))
        .collect();
    // run by run (nothing cached) the rows are those of the sweep that reused the solve
    let rows_of = |csv: &str| csv.lines().skip(1).map(str::to_owned).collect::<Vec<_>>();
    let joined: Vec<String> = each.iter().flat_map(|c| rows_of(c)).collect();
    assert_eq!(rows_of(&one), joined);
    // lC = 0.01 m: the hand cannot reach the lever, so the constraint solve fails for that run.
    let s = spec(json!({
        "parameters": [{"name": "lC", "low": 0.01, "high": 0.35, "points": 3}],
        "design": {"kind": "grid"},
        "t_span": [0, 0.2], "n_samples": 21,
        "make_consistent": true,
        "metrics": ["final:q1", "final:q4"]
    }));
    let plan = Plan::new(&s, &compiled).unwrap();
    let rows = sweep(&compiled, &plan, &[0, 1, 2], 2);
    let msg = rows[0]
        .failure
        .as_deref()
        .expect("unreachable geometry fails");
    assert!(msg.starts_with("initial state:"), "{msg}");
    let q4: Vec<f64> = rows[1..]
        .iter()
        .map(|r| {
            assert!(r.failure.is_none(), "lC = {}: {:?}", r.params[0], r.failure);
            r.metrics[1]
        })
        .collect();
    // A longer upper arm needs a different elbow angle to reach the same lever.
    assert!((q4[0] - q4[1]).abs() > 1e-3, "{q4:?}");
}

/// Ctrl-C's path: a stop flag raised after a few runs ends the sweep early; the rows that come back
/// are finished runs in run order, each identical to the uninterrupted sweep's row.
#[test]
fn a_stopped_sweep_returns_its_finished_rows() {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let (_, compiled) = oscillator();
    let plan = Plan::new(&lhs_spec(), &compiled).unwrap();
    let all: Vec<usize> = (0..plan.points.len()).collect();
    let full = sweep(&compiled, &plan, &all, 1);
    let (stop, calls) = (AtomicBool::new(false), AtomicUsize::new(0));
    let progress = |p: core::Progress| {
        // one call per finished run, counting up, out of the runs asked for
        assert_eq!(p.done, calls.fetch_add(1, Ordering::Relaxed) + 1);
        assert_eq!(p.total, all.len());
        if p.done == 5 {
            stop.store(true, Ordering::Relaxed);
        }
    };
    let control = core::Control {
        threads: 1,
        stop: Some(&stop),
        progress: Some(&progress),
    };
    let part = core::Sweep::new(&compiled, &plan)
        .unwrap()
        .run(&all, &control)
        .unwrap();
    assert!(
        (5..all.len()).contains(&part.len()),
        "{} rows after a stop at 5",
        part.len()
    );
    assert!(part.windows(2).all(|w| w[0].run < w[1].run), "run order");
    for row in &part {
        assert_eq!(row, &full[row.run], "run {}", row.run);
    }
}

/// `trajectories` keeps exactly the selected runs' full trajectories, each equal to a direct
/// simulation of that run (same scenario, same options: bit-identical), and a bad index is named.
#[test]
fn selected_runs_keep_their_trajectories() {
    let (_, compiled) = oscillator();
    let mut s = lhs_spec();
    s.trajectories = Some(core::TrajectorySubset {
        runs: vec![5],
        every: Some(10),
    });
    let plan = Plan::new(&s, &compiled).unwrap();
    let all: Vec<usize> = (0..plan.points.len()).collect();
    let rows = sweep(&compiled, &plan, &all, 2);
    let kept: Vec<usize> = rows
        .iter()
        .filter(|r| r.trajectory.is_some())
        .map(|r| r.run)
        .collect();
    assert_eq!(kept, [0, 5, 10, 20]);
    let opts = sinew::SimOptions {
        rtol: 1e-6,
        atol: 1e-8,
        ..Default::default()
    };
    let direct = sinew::simulate(&compiled, &plan.scenario(5), &opts).unwrap();
    let traj = rows[5].trajectory.as_ref().unwrap();
    assert_eq!(traj.t, direct.t);
    assert_eq!(traj.x, direct.x);
    assert_eq!(traj.outputs, direct.outputs, "outputs kept too");
    s.trajectories = Some(core::TrajectorySubset {
        runs: vec![24],
        every: None,
    });
    let err = Plan::new(&s, &compiled).unwrap_err().to_string();
    assert!(
        err.contains("trajectories.runs") && err.contains("24"),
        "{err}"
    );
}

/// Metrics that read one of the two outputs get a kernel of that output alone
/// (`CompiledModel::select_outputs`), on one lane and on two: the metric equals the one computed
/// from a direct simulation's full outputs bit for bit (the same instructions compute it, and with
/// no transcendental call nothing can be evaluated differently), and the energy decays, as a
/// damped oscillator's must.
#[test]
fn metrics_read_their_outputs_from_a_selection() {
    let (_, compiled) = oscillator();
    for lanes in [1, 2] {
        let s = spec(json!({
            "parameters": [{"name": "k", "low": 1, "high": 10}, {"name": "c", "low": 0.1, "high": 1}],
            "design": {"kind": "latin_hypercube", "n": 6, "seed": 5},
            "t_span": [0, 5], "n_samples": 51,
            "metrics": ["max:energy", "final:energy", "final:q"],
            "lanes": lanes
        }));
        let plan = Plan::new(&s, &compiled).unwrap();
        let all: Vec<usize> = (0..plan.points.len()).collect();
        let rows = sweep(&compiled, &plan, &all, 2);
        let opts = sinew::SimOptions {
            rtol: 1e-6,
            atol: 1e-8,
            ..Default::default()
        };
        for r in &rows {
            assert!(r.failure.is_none(), "run {}: {:?}", r.run, r.failure);
            let direct = sinew::simulate(&compiled, &plan.scenario(r.run), &opts);
            let direct = direct.unwrap();
            let energy = &direct
                .outputs
                .iter()
                .find(|(n, _)| n == "energy")
                .unwrap()
                .1;
            if lanes == 1 {
                let max = energy.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(r.metrics[0], max, "run {}", r.run);
                assert_eq!(r.metrics[1], *energy.last().unwrap(), "run {}", r.run);
            }
            // E(0) = k/2 is the maximum; dissipation makes the final energy smaller
            assert_eq!(r.metrics[0], 0.5 * r.params[0], "run {}", r.run);
            assert!(r.metrics[1] < r.metrics[0], "run {}", r.run);
        }
    }
    let e = compiled.select_outputs(&["energy", "nope"]).err().unwrap();
    let e = e.to_string();
    assert!(e.contains("`nope`") && e.contains("energy, power"), "{e}");
}

/// `lanes: 2` integrates runs in pairs on the two-lane kernel: every run still matches the analytic
/// solution (rtol 1e-10: the single-lane bound of 1e-7 above), an odd run count leaves one run
/// alone, the rows do not depend on the thread count, and an implicit method is
/// refused with a named field.
#[test]
fn two_lane_sweeps_match_the_analytic_solution() {
    let (_, compiled) = oscillator();
    let mut v = json!({
        "parameters": [{"name": "k", "low": 1, "high": 10}, {"name": "c", "low": 0.1, "high": 1}],
        "design": {"kind": "latin_hypercube", "n": 7, "seed": 3},
        "t_span": [0, 10], "n_samples": 11,
        "rtol": 1e-10, "atol": 1e-12,
        "metrics": ["final:q", "final:u"],
        "lanes": 2
    });
    let plan = Plan::new(&spec(v.clone()), &compiled).unwrap();
    let all: Vec<usize> = (0..plan.points.len()).collect();
    let rows = sweep(&compiled, &plan, &all, 2);
    assert_eq!(rows.len(), 7);
    for r in &rows {
        assert!(r.failure.is_none(), "run {}: {:?}", r.run, r.failure);
        let (q, u) = analytic(r.params[0], r.params[1], 10.0);
        assert!(
            (r.metrics[0] - q).abs() < 1e-7,
            "run {}: q {} vs {q}",
            r.run,
            r.metrics[0]
        );
        assert!(
            (r.metrics[1] - u).abs() < 1e-7,
            "run {}: u {} vs {u}",
            r.run,
            r.metrics[1]
        );
    }
    // Partners (consecutive in the pairing order) share one step sequence; the odd run is last.
    let order = core::pairing_order(&plan.points, &all);
    let mut sorted = order.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, all, "a permutation");
    for p in order.chunks_exact(2) {
        assert_eq!(rows[p[0]].stats[1], rows[p[1]].stats[1]);
    }
    let one = core::to_csv(&plan, &sweep(&compiled, &plan, &all, 1));
    assert_eq!(one, core::to_csv(&plan, &rows));
    v["method"] = json!("radau5");
    let err = Plan::new(&spec(v), &compiled).unwrap_err().to_string();
    assert!(err.contains("lanes"), "{err}");
}

/// The pairing order puts neighbours in parameter space next to each other: on a line it is the
/// sorted order; on a 4 × 4 grid (any run order) it is the Z-order, so each consecutive pair
/// differs in one coordinate by one grid step and in the other not at all.
#[test]
fn pairing_order_pairs_neighbours() {
    let line: Vec<Vec<f64>> = [0.7, 0.1, 0.9, 0.3, 0.5].iter().map(|&x| vec![x]).collect();
    let order = core::pairing_order(&line, &[0, 1, 2, 3, 4]);
    assert_eq!(order, [1, 3, 4, 0, 2]);
    // a sub-list (a shard) is ordered within itself, positions refer to it
    assert_eq!(core::pairing_order(&line, &[2, 4, 0]), [1, 2, 0]);
    let mut grid: Vec<Vec<f64>> = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            grid.push(vec![f64::from(j) * 2.5, 10.0 + f64::from(i)]);
        }
    }
    grid.reverse();
    let all: Vec<usize> = (0..16).collect();
    let order = core::pairing_order(&grid, &all);
    for p in order.chunks_exact(2) {
        let (a, b) = (&grid[p[0]], &grid[p[1]]);
        let steps = ((a[0] - b[0]) / 2.5).abs() + (a[1] - b[1]).abs();
        assert_eq!(steps, 1.0, "{a:?} and {b:?} are not grid neighbours");
    }
}

/// A design too large to hold in memory is refused before anything is allocated, naming the field.
#[test]
fn oversized_designs_are_refused() {
    let (_, compiled) = oscillator();
    let mut v = json!({
        "parameters": [{"name": "k", "low": 1, "high": 10}, {"name": "c", "low": 0.1, "high": 1}],
        "design": {"kind": "uniform", "n": 30_000_000u64, "seed": 1},
        "t_span": [0, 1],
        "metrics": ["final:q"]
    });
    let err = Plan::new(&spec(v.clone()), &compiled)
        .unwrap_err()
        .to_string();
    assert!(err.contains("design") && err.contains("30000000"), "{err}");
    v["design"] = json!({"kind": "grid", "points": 5000});
    let err = Plan::new(&spec(v), &compiled).unwrap_err().to_string();
    assert!(err.contains("design"), "{err}");
}
