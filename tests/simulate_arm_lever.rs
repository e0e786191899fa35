//! The tutorial model imported from SymPy, compiled and simulated, against the SymPy/SciPy reference
//! values in `tests/data/` (copies of `shared/reference/`).

use sinew::import::{Checks, load_checks, load_model};
use sinew::ode::Method;
use sinew::{CompiledModel, OdeModel, SimOptions, simulate};

fn setup() -> (OdeModel, Checks, CompiledModel) {
    let model = load_model("tests/data/arm_lever.json").expect("model");
    let checks = load_checks("tests/data/arm_lever_checks.json").expect("checks");
    let compiled = CompiledModel::new(&model).expect("compile");
    (model, checks, compiled)
}

/// JIT `(M, F)`, the planned solve and the rhs kernel against the 50-digit reference at all 20 points. Relative
/// 1e-12 per entry (entries below 1e-8 of the largest compared absolutely): the kernel is ~600 f64
/// operations whose rounding errors stay near 1e-14 relative (SymPy's own lambdify agrees with the
/// reference to 1.5e-14 elementwise), and the 4 × 4 solve is well conditioned at these points.
#[test]
fn jit_mass_forcing_and_xdot_match_reference() {
    let (_, checks, compiled) = setup();
    let n = compiled.n_states();
    let mut ev = compiled.mass_forcing.evaluator();
    ev.input_mut(3).copy_from_slice(&compiled.parameter_values);
    let mut solver = compiled.mass_solver.clone();
    let mut xdot = vec![0.0; n];
    let mut rhs = compiled.rhs.evaluator();
    rhs.input_mut(3).copy_from_slice(&compiled.parameter_values);
    assert_eq!(
        compiled.mass_solver.block_size(),
        4,
        "tutorial: one dense 4 x 4 block"
    );
    for (k, p) in checks.points.iter().enumerate() {
        ev.input_mut(0)[0] = p.t;
        ev.input_mut(1).copy_from_slice(&p.x);
        ev.input_mut(2).copy_from_slice(&p.r);
        ev.run();
        let m = ev.output(0).to_vec();
        let f = ev.output(1).to_vec();
        let close = |got: &[f64], want: &[f64], what: &str| {
            let scale = want.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for (i, (g, w)) in got.iter().zip(want).enumerate() {
                let tol = if w.abs() > 1e-8 * scale {
                    1e-12 * w.abs()
                } else {
                    1e-12 * scale
                };
                assert!((g - w).abs() <= tol, "point {k} {what}[{i}]: {g} vs {w}");
            }
        };
        let mref: Vec<f64> = p.reference.mass_matrix.iter().flatten().copied().collect();
        close(&m, &mref, "M");
        close(&f, &p.reference.forcing, "F");
        solver.solve(&m, &f, &mut xdot).unwrap();
        close(&xdot, &p.reference.xdot, "xdot");
        // The rhs kernel (solve unrolled in the kernel, pivoting by selects) to the same bound.
        rhs.input_mut(0)[0] = p.t;
        rhs.input_mut(1).copy_from_slice(&p.x);
        rhs.input_mut(2).copy_from_slice(&p.r);
        rhs.run();
        assert!(compiled.rhs_checks.pass(rhs.output(1)), "point {k}: pivots");
        close(rhs.output(0), &p.reference.xdot, "rhs kernel xdot");
    }
}

fn max_traj_error(traj: &sinew::Trajectory, reference: &[Vec<f64>]) -> f64 {
    assert_eq!(traj.x.len(), reference.len());
    traj.x
        .iter()
        .zip(reference)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max)
}

/// Both scenarios with each method at rtol 1e-10 within 1e-7 of the DOP853 rtol = atol = 1e-12
/// reference at all 301 samples. The reference itself agrees with Radau at 1e-10 to 2.2e-11; at
/// rtol 1e-10 (atol 1e-12) the global error of a 3 s run of this damped system stays around 1e-9,
/// so 1e-7 leaves two orders of margin while still catching a missed input switch (1.8e-2).
#[test]
fn trajectories_match_reference_for_each_method() {
    let (_, checks, compiled) = setup();
    for method in [
        Method::Dopri5,
        Method::Tsit5,
        Method::Dop853,
        Method::Radau5,
    ] {
        for sc in &checks.scenarios {
            let opts = SimOptions {
                method,
                rtol: 1e-10,
                atol: 1e-12,
                ..SimOptions::default()
            };
            let traj = simulate(&compiled, &sc.scenario, &opts).expect("simulate");
            let err = max_traj_error(&traj, sc.x.as_ref().unwrap());
            eprintln!(
                "{method:?} {:?}: max error {err:.2e}, {:?}",
                sc.scenario.name, traj.stats
            );
            assert!(err < 1e-7, "{method:?} {:?}: error {err}", sc.scenario.name);
        }
    }
}
