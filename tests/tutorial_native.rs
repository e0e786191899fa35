//! The tutorial's model built natively (mech + bio, `sinew::tutorial::arm_lever`, the same code the
//! `arm_lever` example runs) against the SymPy/SciPy reference in `tests/data/` (copies of
//! `shared/reference/`).

use sinew::import::{Checks, load_checks};
use sinew::ode::Method;
use sinew::{CompiledModel, InitOptions, SimOptions, consistent_state, simulate};

fn checks() -> Checks {
    load_checks("tests/data/arm_lever_checks.json").expect("checks")
}

/// Newton from the tutorial's guess lands on its fsolve solution. fsolve's own residual is 1.1e-12
/// (reference README), so the two solutions differ by ~1e-12 rad = 6e-11°: 1e-8° is the issue's
/// bound and still catches any wrong constraint (which moves the angles by whole degrees).
#[test]
fn initial_configuration_matches_tutorial() {
    let (model, _) = sinew::tutorial::arm_lever().unwrap();
    let x = consistent_state(
        &model,
        &model.initial_state,
        &model.parameter_values,
        InitOptions::default(),
    )
    .unwrap();
    let c = checks();
    let want = c.initial_state.as_ref().unwrap();
    for i in 0..4 {
        let d = (x[i] - want[i]).to_degrees().abs();
        assert!(
            d <= 1e-8,
            "q{}: {}° vs {}°",
            i + 1,
            x[i].to_degrees(),
            want[i].to_degrees()
        );
    }
    let printed = [5.0, -0.60986636, 9.44918589, 88.68812842];
    for i in 0..4 {
        assert!(
            (x[i].to_degrees() - printed[i]).abs() <= 5.1e-9,
            "printed to 8 decimals"
        );
    }
    // The same Newton iteration on the compiled constraint kernels: both stop below the 1e-13
    // residual tolerance on a well-conditioned 3 × 3 system (Jacobian entries ~0.1–1 m), so the
    // two answers agree to ~1e-12.
    let compiled = CompiledModel::build(&model, sinew::BuildOptions { jacobian: false }).unwrap();
    let xc = compiled
        .consistent_state(
            &model.initial_state,
            &model.parameter_values,
            InitOptions::default(),
        )
        .unwrap();
    for (i, (a, b)) in xc.iter().zip(&x).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12,
            "state {i}: compiled {a} vs interpreted {b}"
        );
    }
    let wrong = compiled.consistent_state(
        &model.initial_state[1..],
        &model.parameter_values,
        InitOptions::default(),
    );
    assert!(
        matches!(
            wrong,
            Err(sinew::InitError::Shape {
                what: "initial_state",
                ..
            })
        ),
        "{wrong:?}"
    );
}

/// `(M, F)` and the outputs at the 20 reference points to relative 1e-12 (entries below 1e-8 of the
/// row's largest compared absolutely). Our expressions are a different but equivalent form (Kane's
/// method with symbolic elimination of dependent speeds, done by us rather than SymPy), each
/// evaluated with a few hundred roundings; the reference is 50-digit.
#[test]
fn mass_forcing_and_outputs_match_reference_points() {
    let (model, _) = sinew::tutorial::arm_lever().unwrap();
    let compiled = CompiledModel::new(&model).unwrap();
    let c = checks();
    let mut mf = compiled.mass_forcing.evaluator();
    let mut ys = compiled.outputs.evaluator();
    for ev in [&mut mf, &mut ys] {
        ev.input_mut(3).copy_from_slice(&compiled.parameter_values);
    }
    let close = |got: &[f64], want: &[f64], what: &str| {
        let scale = want.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            let tol = 1e-12 * w.abs().max(1e-8 * scale);
            assert!((g - w).abs() <= tol, "{what}[{i}]: {g} vs {w}");
        }
    };
    for (k, p) in c.points.iter().enumerate() {
        for ev in [&mut mf, &mut ys] {
            ev.input_mut(0)[0] = p.t;
            ev.input_mut(1).copy_from_slice(&p.x);
            ev.input_mut(2).copy_from_slice(&p.r);
            ev.run();
        }
        let n = compiled.n_states();
        for i in 0..n {
            close(
                &mf.output(0)[i * n..(i + 1) * n],
                &p.reference.mass_matrix[i],
                &format!("point {k} M row {i}"),
            );
        }
        close(mf.output(1), &p.reference.forcing, &format!("point {k} F"));
        // Every output of the reference (l_MT, v_MT, F_T, F_M of both muscles) is among the
        // model's, which also has the fibre quantities the reference does not record.
        assert_eq!(p.reference.outputs.entries.len(), 8);
        for (name, want) in &p.reference.outputs.entries {
            let want = *want;
            let j = compiled
                .output_names
                .iter()
                .position(|n| n == name)
                .unwrap_or_else(|| panic!("output {name} missing"));
            close(&[ys.output(0)[j]], &[want], &format!("point {k} {name}"));
        }
    }
}

/// Both scenarios at rtol 1e-10 within 1e-7 of the reference at every sample (same reasoning as
/// `tests/simulate_arm_lever.rs`: the reference is good to ~2e-11, our global error at 1e-10 is
/// ~1e-9).
#[test]
fn trajectories_match_reference() {
    let (model, _) = sinew::tutorial::arm_lever().unwrap();
    let compiled = CompiledModel::new(&model).unwrap();
    let c = checks();
    for sc in &c.scenarios {
        let opts = SimOptions {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-12,
            ..SimOptions::default()
        };
        let traj = simulate(&compiled, &sc.scenario, &opts).unwrap();
        let reference = sc.x.as_ref().unwrap();
        let err = traj
            .x
            .iter()
            .zip(reference)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max);
        assert!(err < 1e-7, "{:?}: max error {err}", sc.scenario.name);
    }
}
