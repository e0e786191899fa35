//! The exporter's further test models (`tests/data/models/`, made by `python/make_test_models.py`):
//! explicit ẋ at their check points and their trajectories, through the JIT and the integrators.

use sinew::import::{load_checks, load_model};
use sinew::ode::Method;
use sinew::{CompiledModel, SimOptions, simulate};

fn max_err(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

/// Runs every scenario of `name` with `method` at `rtol` and returns the largest state error.
fn trajectory_error(name: &str, method: Method, rtol: f64) -> f64 {
    let model = load_model(format!("tests/data/models/{name}.json")).unwrap();
    let checks = load_checks(format!("tests/data/models/{name}_checks.json")).unwrap();
    let compiled = CompiledModel::new(&model).unwrap();
    let opts = SimOptions {
        method,
        rtol,
        atol: rtol * 1e-2,
        ..SimOptions::default()
    };
    let mut worst = 0.0f64;
    for sc in &checks.scenarios {
        let traj = simulate(&compiled, &sc.scenario, &opts)
            .unwrap_or_else(|e| panic!("{name} {:?}: {e}", sc.scenario.name));
        let e = max_err(&traj.x, sc.x.as_ref().unwrap());
        eprintln!(
            "{name} {:?} {method:?} rtol {rtol:e}: max error {e:.2e}, {:?}",
            sc.scenario.name, traj.stats
        );
        worst = worst.max(e);
    }
    worst
}

/// Each point's explicit ẋ (JIT kernel + planned solve) against the 50-digit reference. Tolerance
/// relative max(1e-12, 8·κ·ε) with κ the largest condition number the generator stored for the
/// point's forcing entries (an extension of the checks format): the stiff arm's fibre-length rate has
/// κ up to 1.4e5, so no f64 evaluation does better than ~1e-11 there.
#[test]
fn xdot_at_check_points() {
    for name in ["stiff_arm", "contact", "all_functions"] {
        let model = load_model(format!("tests/data/models/{name}.json")).unwrap();
        let checks = load_checks(format!("tests/data/models/{name}_checks.json")).unwrap();
        let compiled = CompiledModel::new(&model).unwrap();
        let n = compiled.n_states();
        let mut ev = compiled.mass_forcing.evaluator();
        ev.input_mut(3).copy_from_slice(&compiled.parameter_values);
        let mut solver = compiled.mass_solver.clone();
        let mut xdot = vec![0.0; n];
        let raw: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(format!("tests/data/models/{name}_checks.json")).unwrap(),
        )
        .unwrap();
        for (k, p) in checks.points.iter().enumerate() {
            let kappa = raw["points"][k]["condition"]["forcing"]
                .as_array()
                .map_or(1.0, |v| {
                    v.iter().filter_map(|x| x.as_f64()).fold(1.0, f64::max)
                });
            let rel = (1e-12f64).max(8.0 * kappa * f64::EPSILON);
            ev.input_mut(0)[0] = p.t;
            ev.input_mut(1).copy_from_slice(&p.x);
            ev.input_mut(2).copy_from_slice(&p.r);
            ev.run();
            solver.solve(ev.output(0), ev.output(1), &mut xdot).unwrap();
            let want = &p.reference.xdot;
            let scale = want.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for i in 0..n {
                let tol = rel * want[i].abs().max(1e-8 * scale);
                assert!(
                    (xdot[i] - want[i]).abs() <= tol,
                    "{name} point {k} xdot[{i}]: {} vs {}",
                    xdot[i],
                    want[i]
                );
            }
        }
    }
}

/// Smooth models at rtol 1e-10 with an explicit and an implicit method: within 1e-7 of the
/// references (DOP853 rtol = atol = 1e-12, agreeing with Radau to ~1e-10): the global error at
/// rtol 1e-10 over these 1–4 s runs is ~1e-9.
#[test]
fn smooth_model_trajectories() {
    for (name, method) in [
        ("stiff_arm", Method::Radau5),
        ("stiff_arm", Method::Dop853),
        ("all_functions", Method::Dop853),
        ("all_functions", Method::Rodas5P),
    ] {
        let e = trajectory_error(name, method, 1e-10);
        assert!(e < 1e-7, "{name} {method:?}: {e}");
    }
}

/// The contact model switches its force law inside `Piecewise`/`Max`/`Heaviside` as the state
/// crosses the ground. Without event location the adaptive step shrinks across each kink (46
/// rejected steps), which DOPRI5's error control handles: measured 2.5e-9 at rtol 1e-10 against the
/// reference (integrated with restarts at every switch), asserted below 1e-7 as for smooth models.
#[test]
fn contact_model_trajectories() {
    let e = trajectory_error("contact", Method::Dopri5, 1e-10);
    assert!(e < 1e-7, "contact: {e}");
}
