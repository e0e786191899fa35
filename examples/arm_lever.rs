//! The SymPy biomechanics tutorial ("Biomechanical Model Example") end to end in Rust: derive the
//! arm-and-lever model with Kane's method, solve the holonomic constraints for the initial
//! configuration, evaluate the equations at the initial state, simulate the tutorial's two runs,
//! and write plots and CSVs. Run with `cargo run --release --example arm_lever`.
//!
//! The model itself (frames N, A, B, C, D; points O, P1..P4, Co, Cm, Dm, Do; the biceps on a
//! `LinearPathway`, the triceps on the tutorial's `ExtensorPathway`; first-order DeGroote
//! activation; the lever's spring and damper; gravity) is `sinew_bio::tutorial::arm_model`,
//! assembled into `M ẋ = F` by `sinew::tutorial::arm_lever`; the test `tests/tutorial_native.rs`
//! checks the same code against SymPy.

use std::error::Error;
use std::path::Path;
use std::time::Instant;

use sinew::plot::{Panel, plot_panels};
use sinew::{
    BuildOptions, CompiledModel, InitOptions, SimOptions, Trajectory, consistent_state, simulate,
};
use sinew::{InputSchedule, Scenario};

fn main() -> Result<(), Box<dyn Error>> {
    let out_dir = Path::new("out");
    std::fs::create_dir_all(out_dir)?;

    // 1. Derive the equations of motion (Kane's method, three holonomic constraints).
    let (model, build) = sinew::tutorial::arm_lever()?;
    let m = model.arena.metrics(&model.forcing);
    println!(
        "derived {} states, {} inputs, {} parameters; forcing: {} DAG nodes ({} operations as a tree)",
        model.n_states(),
        model.inputs.len(),
        model.parameters.len(),
        m.dag_nodes,
        m.tree_ops
    );

    // 2. Solve the holonomic constraints for q2, q3, q4 (the tutorial's fsolve from -10°, 0°, 75°).
    let t = Instant::now();
    let x0 = consistent_state(
        &model,
        &model.initial_state,
        &model.parameter_values,
        InitOptions::default(),
    )?;
    let init_s = t.elapsed().as_secs_f64();
    let deg: Vec<f64> = x0[..4].iter().map(|q| q.to_degrees()).collect();
    println!("initial configuration [deg]: {deg:.8?}");

    // 3. Compile (the default explicit method needs no Jacobian kernel), then evaluate
    //    (M_d, g_d, da/dt) at the initial state.
    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: false })?;
    let mut mf = compiled.mass_forcing.evaluator();
    mf.input_mut(1).copy_from_slice(&x0);
    mf.input_mut(3).copy_from_slice(&compiled.parameter_values);
    mf.run();
    let (mm, f) = (mf.output(0), mf.output(1));
    let n = compiled.n_states();
    println!("M_d =");
    for i in 4..8 {
        println!("  {:>12.8?}", &mm[i * n + 4..i * n + 8]);
    }
    println!("g_d = {:.8?}", &f[4..8]);
    println!("g_a = {:.8?}", &f[8..10]);

    // 4. Both of the tutorial's runs: no excitation; biceps at 0.8 from 0.5 s to 1.5 s.
    let t_eval: Vec<f64> = (0..=300).map(|i| i as f64 * 0.01).collect();
    let runs = [
        ("rest", InputSchedule::constant(vec![0.0, 0.0])),
        (
            "biceps_pulse",
            InputSchedule::piecewise_constant(
                vec![0.5, 1.5],
                vec![vec![0.0, 0.0], vec![0.8, 0.0], vec![0.0, 0.0]],
            ),
        ),
    ];
    let opts = SimOptions::default();
    let mut simulate_s = 0.0;
    for (name, schedule) in runs {
        let scenario = Scenario {
            name: Some(name.into()),
            t_span: Some([0.0, 3.0]),
            t_eval: Some(t_eval.clone()),
            initial_state: Some(x0.clone().into()),
            input_schedule: Some(schedule),
            ..Scenario::default()
        };
        let traj = simulate(&compiled, &scenario, &opts)?;
        simulate_s += traj.timing.integrate_s;
        println!(
            "{name}: {} steps ({} rejected), {} right-hand sides, {:.3} ms",
            traj.stats.naccept,
            traj.stats.nreject,
            traj.stats.nfev,
            traj.timing.integrate_s * 1e3
        );
        // 5. Plots and CSV.
        let csv = out_dir.join(format!("arm_lever_{name}.csv"));
        traj.write_csv(std::io::BufWriter::new(std::fs::File::create(&csv)?))?;
        let states_png = out_dir.join(format!("arm_lever_{name}_states.png"));
        plot_states_like_tutorial(&states_png, name, &traj)?;
        let muscles_png = out_dir.join(format!("arm_lever_{name}_muscles.png"));
        plot_muscles(&muscles_png, name, &traj)?;
        println!(
            "  wrote {}, {}, {}",
            csv.display(),
            states_png.display(),
            muscles_png.display()
        );
    }

    // 6. Where the time went.
    println!(
        "timing: derive {:.1} ms, initial state {:.2} ms, lower {:.1} ms, compile {:.1} ms, simulate both runs {:.2} ms",
        build.derive_s * 1e3,
        init_s * 1e3,
        compiled.lower_s * 1e3,
        compiled.compile_s * 1e3,
        simulate_s * 1e3
    );
    Ok(())
}

/// The tutorial's 5 × 2 layout: coordinates (degrees), speeds (degrees per second), activations.
fn plot_states_like_tutorial(
    path: &Path,
    run: &str,
    traj: &Trajectory,
) -> Result<(), Box<dyn Error>> {
    let col = |i: usize, scale: f64| traj.x.iter().map(|x| x[i] * scale).collect::<Vec<f64>>();
    let d = 180.0 / std::f64::consts::PI;
    let mut panels = Vec::new();
    for i in 0..4 {
        panels.push(Panel {
            title: format!("q{}", i + 1),
            y_label: format!("q{} [deg]", i + 1),
            lines: vec![(format!("q{}", i + 1), col(i, d))],
        });
        panels.push(Panel {
            title: format!("u{}", i + 1),
            y_label: format!("u{} [deg/s]", i + 1),
            lines: vec![(format!("u{}", i + 1), col(4 + i, d))],
        });
    }
    for (i, name) in ["a_biceps", "a_triceps"].iter().enumerate() {
        panels.push(Panel {
            title: (*name).into(),
            y_label: "activation [-]".into(),
            lines: vec![((*name).into(), col(8 + i, 1.0))],
        });
    }
    plot_panels(path, &format!("arm and lever: {run}"), &traj.t, &panels, 2)?;
    Ok(())
}

/// Musculotendon lengths and tendon forces of both muscles.
fn plot_muscles(path: &Path, run: &str, traj: &Trajectory) -> Result<(), Box<dyn Error>> {
    let get = |name: &str| -> Vec<f64> {
        traj.outputs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.clone())
            .unwrap_or_default()
    };
    let panels = vec![
        Panel {
            title: "musculotendon length".into(),
            y_label: "length [m]".into(),
            lines: vec![
                ("biceps".into(), get("l_MT_biceps")),
                ("triceps".into(), get("l_MT_triceps")),
            ],
        },
        Panel {
            title: "tendon force".into(),
            y_label: "force [N]".into(),
            lines: vec![
                ("biceps".into(), get("F_T_biceps")),
                ("triceps".into(), get("F_T_triceps")),
            ],
        },
    ];
    plot_panels(path, &format!("muscles: {run}"), &traj.t, &panels, 2)?;
    Ok(())
}
