//! The SymPy biomechanics tutorial model (arm and lever, `tests/data/arm_lever.json`, copied from
//! the shared reference) read from `sympy-ode/1` and evaluated against the 50-digit reference values
//! of its checks file.

use sinew::OdeModel;
use sinew::import::{Checks, load_checks, load_model};

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn model_and_checks() -> (OdeModel, Checks) {
    let model = load_model(data("arm_lever.json")).expect("model");
    let checks = load_checks(data("arm_lever_checks.json")).expect("checks");
    checks.validate(&model).expect("checks match the model");
    (model, checks)
}

/// `|a - b| / |b|`; an exact zero must be matched exactly.
fn rel(a: f64, b: f64) -> f64 {
    match (a == b, b == 0.0) {
        (true, _) => 0.0,
        (false, true) => f64::INFINITY,
        (false, false) => ((a - b) / b).abs(),
    }
}

#[test]
fn the_tutorial_model_is_read_completely() {
    let (m, _) = model_and_checks();
    assert_eq!(m.name, "arm_lever");
    assert_eq!(
        m.state_names,
        [
            "q1",
            "q2",
            "q3",
            "q4",
            "u1",
            "u2",
            "u3",
            "u4",
            "a_biceps",
            "a_triceps"
        ]
    );
    assert_eq!(m.input_names, ["e_biceps", "e_triceps"]);
    assert_eq!(m.parameter_names.len(), 19);
    assert_eq!(&m.parameter_names[..4], ["dx", "dy", "dz", "lA"]);
    assert_eq!(m.parameter_values[2], -0.31); // dz, declared nonnegative, given -0.31
    assert_eq!((m.holonomic.len(), m.velocity_constraints.len()), (3, 3));
    let c = m.coordinates.as_ref().unwrap();
    assert_eq!(
        (c.independent.as_slice(), c.dependent.as_slice()),
        (&[0][..], &[1, 2, 3][..])
    );
    let s = m.speeds.as_ref().unwrap();
    assert_eq!(
        (s.independent.as_slice(), s.dependent.as_slice()),
        (&[4][..], &[5, 6, 7][..])
    );
    assert_eq!(m.outputs.len(), 8);
    assert_eq!(m.outputs[2].0, "F_T_biceps");
    // blockdiag(I4, Md, I2): the identity blocks are the exact integers 1 and 0.
    let (one, zero) = (m.arena.int(1), m.arena.int(0));
    assert_eq!(m.mass_matrix[0][0], one);
    assert_eq!(m.mass_matrix[9][9], one);
    assert_eq!(m.mass_matrix[0][4], zero);
    assert_eq!(m.mass_matrix[4][8], zero);
    assert_eq!(m.forcing[0], m.states[4]); // q1' = u1
}

/// At every check point, M, F and the outputs against the 50-digit reference (rounded to f64).
///
/// Tolerance: relative 1e-12 per entry. The reference is exact to 5.7e-50 before rounding (half an
/// ulp, 1.1e-16); our interpreter evaluates each entry with a few hundred f64 operations in an order
/// of its own (canonical sums and products), so a few ulps of error times the entries' modest
/// condition numbers. Measured: max 6.8e-15 (M), 1.5e-14 (F), 6.1e-15 (outputs); SymPy's own
/// float64 `lambdify` shows 6.0e-15, 1.5e-14, 3.9e-15 (README, section 4).
#[test]
fn points_match_the_reference() {
    let (m, checks) = model_and_checks();
    let mut worst = [0.0f64; 3];
    for p in &checks.points {
        let v = m.evaluate(p.t, &p.x, &p.r, &m.parameter_values).unwrap();
        let r = &p.reference;
        for (row, ref_row) in v.mass_matrix.iter().zip(&r.mass_matrix) {
            for (&a, &b) in row.iter().zip(ref_row) {
                worst[0] = worst[0].max(rel(a, b));
            }
        }
        for (&a, &b) in v.forcing.iter().zip(&r.forcing) {
            worst[1] = worst[1].max(rel(a, b));
        }
        for ((name, _), &a) in m.outputs.iter().zip(&v.outputs) {
            worst[2] = worst[2].max(rel(a, *r.outputs.get(name).unwrap()));
        }
    }
    println!(
        "max relative difference to the reference: M {:.1e}, F {:.1e}, outputs {:.1e}",
        worst[0], worst[1], worst[2]
    );
    for w in worst {
        assert!(w <= 1e-12, "{worst:?}");
    }
}

#[test]
fn constraints_at_the_initial_state() {
    // The fsolve initial state satisfies the configuration constraints to 1.08e-12 (the checks
    // file's `holonomic_residual[0]`); with all speeds zero the velocity constraints vanish.
    let (m, _) = model_and_checks();
    let b = m
        .atom_values(0.0, &m.initial_state, &[0.0, 0.0], &m.parameter_values)
        .unwrap();
    let g = m
        .arena
        .eval_many(&m.holonomic, |a| b.get(&a).copied())
        .unwrap();
    let worst = g.iter().fold(0.0f64, |w, x| w.max(x.abs()));
    // Each residual is a difference of terms of size ~0.3: its f64 value is exact to ~1e-16.
    assert!((worst - 1.0828005159169152e-12).abs() < 1e-15, "{g:?}");
    let h = m
        .arena
        .eval_many(&m.velocity_constraints, |a| b.get(&a).copied())
        .unwrap();
    assert_eq!(h, [0.0, 0.0, 0.0]);
}

/// Sharing: the tree SymPy stores against the hash-consed DAG.
#[test]
fn the_dag_shares_the_repeated_subtrees() {
    let (m, _) = model_and_checks();
    let all = m.arena.metrics(&m.expressions());
    println!(
        "arm_lever: DAG {} nodes, {} ops; tree {} ops ({:.1}x); arena {} nodes",
        all.dag_nodes,
        all.dag_ops,
        all.tree_ops,
        all.tree_ops as f64 / all.dag_ops as f64,
        m.arena.len()
    );
    assert!(all.tree_ops > 10 * all.dag_ops);
}

#[test]
#[ignore = "timing; run with --release --ignored --nocapture"]
fn parse_time() {
    let text = std::fs::read_to_string(data("arm_lever.json")).unwrap();
    let n = 50;
    let start = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(sinew::import::parse_model(&text).unwrap());
    }
    println!(
        "parse_model: {:.3} ms",
        start.elapsed().as_secs_f64() * 1e3 / n as f64
    );
}
