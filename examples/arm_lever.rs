//! The SymPy biomechanics tutorial ("Biomechanical Model Example") end to end in Rust: define the
//! arm-and-lever model step by step beside the tutorial's SymPy lines (frames, points, bodies,
//! pathways, musculotendons, `System`), solve the holonomic constraints for the initial
//! configuration, evaluate the equations at the initial state, simulate the tutorial's two runs,
//! and write plots and CSVs. Run with `cargo run --release --example arm_lever`.
//!
//! The tutorial's custom `ExtensorPathway` class is `sinew_bio::tutorial::ExtensorPathway` (a
//! user-written [`Pathway`](sinew_bio::Pathway), as in the tutorial). The same model is the
//! library's `sinew::tutorial::arm_lever()` (used by the tests against SymPy, the benches, the
//! CLI); this example's test checks that the two agree.

use std::error::Error;
use std::path::Path;
use std::time::Instant;

use sinew::plot::{Panel, plot_panels};
use sinew::{
    BuildOptions, CompiledModel, InitOptions, InputSchedule, OdeModel, Scenario, SimOptions,
    Trajectory, consistent_state, simulate,
};
use sinew_bio::tutorial::ExtensorPathway;
use sinew_bio::{FirstOrderActivationDeGroote2016, LinearPathway, MusculotendonDeGroote2016};
use sinew_mech::{Inertia, Load, RigidBody, System, World, inertia_principal};

/// The tutorial's model, line by line.
fn arm_lever_model() -> Result<OdeModel, Box<dyn Error>> {
    let w = World::new();
    let a = w.arena();
    // q1, q2, q3, q4 = me.dynamicsymbols('q1, q2, q3, q4', real=True); u1..u4 likewise
    let [q1, q2, q3, q4] = w.dynamicsymbols_ex("q1, q2, q3, q4");
    let [u1, u2, u3, u4] = w.dynamicsymbols_ex("u1, u2, u3, u4");
    // dx, dy, dz = sm.symbols('dx, dy, dz', ...); lA, lC, lD; mA, mC, mD; g, k, c, r
    let [dx, dy, dz] = w.symbols_ex("dx, dy, dz");
    let [la, lc, ld] = w.symbols_ex("lA, lC, lD");
    let [ma, mc, md] = w.symbols_ex("mA, mC, mD");
    let [g, k, c, r] = w.symbols_ex("g, k, c, r");
    // N, A, B, C, D = sm.symbols('N, A, B, C, D', cls=me.ReferenceFrame); points likewise
    let [n, fa, fb, fc, fd] = w.frames("N, A, B, C, D");
    let [o, p1, p2, p3, p4] = w.points("O, P1, P2, P3, P4");
    let [ao, co, cm, dm, do_] = w.points("Ao, Co, Cm, Dm, Do");
    fa.orient_axis(n, q1, n.z())?; // A.orient_axis(N, q1, N.z)
    fb.orient_axis(n, q2, n.y())?; // B.orient_axis(N, q2, N.y)
    fc.orient_axis(fb, q3, fb.z())?; // C.orient_axis(B, q3, B.z)
    fd.orient_axis(fc, q4, fc.y())?; // D.orient_axis(C, q4, C.y)
    fa.set_ang_vel(n, u1 * n.z()); // A.set_ang_vel(N, u1*N.z)
    fb.set_ang_vel(n, u2 * n.y()); // B.set_ang_vel(N, u2*N.y)
    fc.set_ang_vel(fb, u3 * fb.z()); // C.set_ang_vel(B, u3*B.z)
    fd.set_ang_vel(fc, u4 * fc.y()); // D.set_ang_vel(C, u4*C.y)
    ao.set_pos(o, dx * n.x()); // Ao.set_pos(O, dx*N.x)
    p1.set_pos(ao, la * fa.y()); // P1.set_pos(Ao, lA*A.y)
    p2.set_pos(o, dy * n.y() + dz * n.z()); // P2.set_pos(O, dy*N.y + dz*N.z)
    co.set_pos(p2, lc / 2 * fc.z()); // Co.set_pos(P2, lC/2*C.z)
    cm.set_pos(p2, lc / 3 * fc.z()); // Cm.set_pos(P2, 1*lC/3*C.z)
    p3.set_pos(p2, lc * fc.z()); // P3.set_pos(P2, lC*C.z)
    dm.set_pos(p3, ld / 3 * fd.z()); // Dm.set_pos(P3, 1*lD/3*D.z)
    do_.set_pos(p3, ld / 2 * fd.z()); // Do.set_pos(P3, lD/2*D.z)
    p4.set_pos(p3, ld * fd.z()); // P4.set_pos(P3, lD*D.z)
    o.set_vel(n, w.zero()); // O.set_vel(N, 0)
    ao.set_vel(n, w.zero()); // Ao.set_vel(N, 0)
    p1.v2pt_theory(ao, n, fa)?; // P1.v2pt_theory(Ao, N, A)
    p2.set_vel(n, w.zero()); // P2.set_vel(N, 0)
    co.v2pt_theory(p2, n, fc)?; // Co.v2pt_theory(P2, N, C), and so on
    cm.v2pt_theory(p2, n, fc)?;
    p3.v2pt_theory(p2, n, fc)?;
    dm.v2pt_theory(p3, n, fd)?;
    do_.v2pt_theory(p3, n, fd)?;
    p4.v2pt_theory(p3, n, fd)?;
    // holonomic = (P4.pos_from(O) - P1.pos_from(O)).to_matrix(N)
    let holonomic = (p4.pos_from(o)? - p1.pos_from(o)?).to_matrix(n)?;
    // IA = me.Inertia(me.inertia(A, mA/12*lA**2, mA/2*lA**2, mA/12*lA**2), Ao), IC, ID likewise
    let ia = inertia_principal(
        fa,
        ma / 12 * la.powi(2),
        ma / 2 * la.powi(2),
        ma / 12 * la.powi(2),
    );
    let ic = inertia_principal(
        fc,
        mc / 12 * lc.powi(2),
        mc / 12 * lc.powi(2),
        mc / 2 * lc.powi(2),
    );
    let id = inertia_principal(
        fd,
        md / 12 * ld.powi(2),
        md / 12 * ld.powi(2),
        md / 2 * ld.powi(2),
    );
    // lever = me.RigidBody('lever', masscenter=Ao, frame=A, mass=mA, inertia=IA), u_arm, l_arm
    let lever = RigidBody::new("lever", ao, fa, ma, Inertia::new(ia, ao));
    let u_arm = RigidBody::new("upper arm", co, fc, mc, Inertia::new(ic, co));
    let l_arm = RigidBody::new("lower arm", do_, fd, md, Inertia::new(id, do_));
    // gravC = me.Force(u_arm, mC*g*N.z); gravD = me.Force(l_arm, mD*g*N.z)
    let grav_c = Load::force(&u_arm, mc * g * n.z());
    let grav_d = Load::force(&l_arm, md * g * n.z());
    // lever_resistance = me.Torque(A, (-k*q1 - c*u1)*N.z)
    let lever_resistance = Load::torque(fa, (-k * q1 - c * u1) * n.z());
    // biceps_pathway = me.LinearPathway(Cm, Dm)
    let biceps_pathway = LinearPathway::new(cm, dm);
    // biceps_activation = bm.FirstOrderActivationDeGroote2016.with_defaults('biceps')
    let biceps_activation = FirstOrderActivationDeGroote2016::with_defaults(a, "biceps")?;
    // biceps = bm.MusculotendonDeGroote2016.with_defaults('biceps', biceps_pathway, biceps_activation)
    let biceps = MusculotendonDeGroote2016::with_defaults(a, "biceps", biceps_activation)?
        .on_pathway(biceps_pathway)?;
    // triceps_pathway = ExtensorPathway(Cm, Dm, P3, B.y, -C.z, D.z, r, q4)
    let triceps_pathway =
        ExtensorPathway::new(cm, dm, p3, fb.y(), -fc.z(), fd.z(), r.id(), q4.id())?;
    let triceps_activation = FirstOrderActivationDeGroote2016::with_defaults(a, "triceps")?;
    let triceps = MusculotendonDeGroote2016::with_defaults(a, "triceps", triceps_activation)?
        .on_pathway(triceps_pathway)?;
    // The tutorial passes everything to KanesMethod(N, (q1,), (u1,), kd_eqs=..., q_dependent=...,
    // configuration_constraints=holonomic, velocity_constraints=holonomic.diff(t), u_dependent=...)
    // and kanes_equations(bodies, loads); with SymPy's System the same reads:
    let mut system = System::new(n, o); // system = me.System(N, O)
    system.add_coordinates([q1])?; // system.add_coordinates(q1)
    system.add_dependent_coordinates([q2, q3, q4])?; // (q2, q3, q4, independent=False)
    system.add_speeds([u1])?; // system.add_speeds(u1)
    system.add_dependent_speeds([u2, u3, u4])?; // (u2, u3, u4, independent=False)
    system.add_kdes([u1 - q1.dt(), u2 - q2.dt(), u3 - q3.dt(), u4 - q4.dt()])?; // add_kdes(...)
    system.add_holonomic_constraints(holonomic.into_vec())?; // add_holonomic_constraints(*holonomic)
    system.add_bodies([lever, u_arm, l_arm])?; // system.add_bodies(lever, u_arm, l_arm)
    system.add_loads([lever_resistance, grav_c, grav_d])?; // system.add_loads(...)
    system.add_actuator(biceps)?.add_actuator(triceps)?; // system.add_actuators(biceps, triceps)
    assert!(system.validate().is_empty()); // system.validate_system()
    let eoms = system.form_eoms()?; // system.form_eoms(); the muscles' rhs() included
    drop(system);
    // p_vals, by name (the tutorial's order and values), and its initial guess for fsolve
    let d = std::f64::consts::PI / 180.0;
    let values = [
        ("dx", 0.31),
        ("dy", 0.15),
        ("dz", -0.31),
        ("lA", 0.2),
        ("lC", 0.3),
        ("lD", 0.3),
        ("mA", 1.0),
        ("mC", 2.3),
        ("mD", 1.7),
        ("g", 9.81),
        ("k", 5.0),
        ("c", 0.5),
        ("r", 0.03),
        ("F_M_max_biceps", 500.0),
        ("l_M_opt_biceps", 0.6 * 0.3),
        ("l_T_slack_biceps", 0.55 * 0.3),
        ("F_M_max_triceps", 500.0),
        ("l_M_opt_triceps", 0.6 * 0.3),
        ("l_T_slack_triceps", 0.65 * 0.3),
        ("q1", 5.0 * d),
        ("q2", -10.0 * d),
        ("q3", 0.0),
        ("q4", 75.0 * d),
    ];
    Ok(OdeModel::from_system(
        "arm_lever",
        w.into_arena(),
        &eoms,
        &values,
    )?)
}

fn main() -> Result<(), Box<dyn Error>> {
    let out_dir = Path::new("out");
    std::fs::create_dir_all(out_dir)?;

    // 1. Derive the equations of motion (Kane's method, three holonomic constraints).
    let start = Instant::now();
    let model = arm_lever_model()?;
    let derive_s = start.elapsed().as_secs_f64();
    let m = model.arena.metrics(&model.forcing);
    println!(
        "derived {} states {:?}, inputs {:?}, {} parameters; forcing: {} DAG nodes ({} operations as a tree)",
        model.n_states(),
        model.state_names,
        model.input_names,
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
    let rest = by_name(&model.input_names, &[("e_biceps", 0.0), ("e_triceps", 0.0)])?;
    let (mm, f) = mass_forcing_at(&model, &x0, &rest)?;
    let n = model.n_states();
    println!("M_d =");
    for i in 4..8 {
        println!("  {:>12.8?}", &mm[i * n + 4..i * n + 8]);
    }
    println!("g_d = {:.8?}", &f[4..8]);
    println!("g_a = {:.8?}", &f[8..10]);

    // 4. Both of the tutorial's runs: no excitation; biceps at 0.8 from 0.5 s to 1.5 s.
    let t_eval: Vec<f64> = (0..=300).map(|i| i as f64 * 0.01).collect();
    let pulse = by_name(&model.input_names, &[("e_biceps", 0.8), ("e_triceps", 0.0)])?;
    let runs = [
        ("rest", InputSchedule::constant(rest.clone())),
        (
            "biceps_pulse",
            InputSchedule::piecewise_constant(vec![0.5, 1.5], vec![rest.clone(), pulse, rest]),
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
        derive_s * 1e3,
        init_s * 1e3,
        compiled.lower_s * 1e3,
        compiled.compile_s * 1e3,
        simulate_s * 1e3
    );
    Ok(())
}

/// A vector in the order of `names` from `(name, value)` pairs; every name must be given.
fn by_name(names: &[String], values: &[(&str, f64)]) -> Result<Vec<f64>, Box<dyn Error>> {
    if let Some((k, _)) = values.iter().find(|(k, _)| !names.iter().any(|n| n == k)) {
        return Err(format!("unknown name `{k}` (known: {names:?})").into());
    }
    names
        .iter()
        .map(|n| {
            let v = values.iter().find(|(k, _)| k == n);
            v.map(|&(_, v)| v)
                .ok_or_else(|| format!("no value for `{n}`").into())
        })
        .collect()
}

/// `M` (row-major) and `F` at the state `x` and inputs `r`, the model's parameter values and
/// `t = 0`, by the expression interpreter (the compiled kernel computes the same).
fn mass_forcing_at(
    model: &OdeModel,
    x: &[f64],
    r: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), Box<dyn Error>> {
    let value = |e| {
        let find = |atoms: &[sinew::sym::Expr], v: &[f64]| {
            atoms.iter().position(|&s| s == e).map(|i| v[i])
        };
        (e == model.time).then_some(0.0).or_else(|| {
            find(&model.states, x)
                .or_else(|| find(&model.inputs, r))
                .or_else(|| find(&model.parameters, &model.parameter_values))
        })
    };
    let flat: Vec<_> = model.mass_matrix.iter().flatten().copied().collect();
    let mm = model.arena.eval_many(&flat, value)?;
    let f = model.arena.eval_many(&model.forcing, value)?;
    Ok((mm, f))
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

#[cfg(test)]
mod tests {
    /// The model written out above is the library's `sinew::tutorial::arm_lever()` (which the tests
    /// check against SymPy): same names, defaults, and `M`, `F` at the initial guess to 1e-14
    /// relative (the same expressions built in a different order of calls may round differently).
    #[test]
    fn the_example_model_is_the_library_tutorial() {
        let ours = super::arm_lever_model().unwrap();
        let (lib, _) = sinew::tutorial::arm_lever().unwrap();
        assert_eq!(ours.state_names, lib.state_names);
        assert_eq!(ours.input_names, lib.input_names);
        assert_eq!(ours.parameter_names, lib.parameter_names);
        assert_eq!(ours.parameter_values, lib.parameter_values);
        assert_eq!(ours.initial_state, lib.initial_state);
        let names: Vec<&String> = ours.outputs.iter().map(|(n, _)| n).collect();
        let lib_names: Vec<&String> = lib.outputs.iter().map(|(n, _)| n).collect();
        assert_eq!(names, lib_names);
        let r = [0.3, 0.7];
        let mut x = lib.initial_state.clone();
        x[4..].copy_from_slice(&[0.1, -0.2, 0.3, 0.05, 0.4, 0.6]);
        let (m1, f1) = super::mass_forcing_at(&ours, &x, &r).unwrap();
        let (m2, f2) = super::mass_forcing_at(&lib, &x, &r).unwrap();
        for (a, b) in m1.iter().chain(&f1).zip(m2.iter().chain(&f2)) {
            assert!((a - b).abs() <= 1e-14 * b.abs().max(1e-300), "{a} vs {b}");
        }
    }
}
