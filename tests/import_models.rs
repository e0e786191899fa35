//! The models of `tests/data/models/`, written by `python/make_test_models.py` with
//! `python/sinew_export.py`: read, and evaluated by the interpreter at every check point against
//! the 50-digit reference values.
//!
//! Tolerance: relative 1e-12 per entry, the reference being exact to 1e-50 before its rounding to
//! f64 (half an ulp, 1.1e-16) and our evaluation a few hundred f64 operations. Where an entry is
//! so ill-conditioned that f64 itself cannot reach 1e-12 (the checks file gives each entry's
//! condition number κ with respect to relative perturbations of all arguments), the bound is 8κε
//! (ε = 2⁻⁵³): the first-order error of any f64 evaluation is a small multiple of κε, measured at
//! most 0.74κε here for entries with κε > 1e-13. Only `stiff_arm`'s fiber-length rate (κ up to
//! 1.4e5: an inverse force-velocity curve fed by the steep tendon curve) needs it. Exact zeros
//! (`Integer(0)` entries, switched-off Piecewise branches, Heaviside and sign values) must be
//! matched exactly.

use serde_json::Value;
use sinew::OdeModel;
use sinew::import::{Checks, load_checks, load_model};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/models");
const EPS: f64 = f64::EPSILON / 2.0;

fn load(name: &str) -> (OdeModel, Checks, Value) {
    let model = load_model(format!("{DIR}/{name}.json")).expect("model");
    let checks = load_checks(format!("{DIR}/{name}_checks.json")).expect("checks");
    checks.validate(&model).expect("checks match the model");
    // The per-entry condition numbers are an extension of the format: read them raw.
    let raw: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{DIR}/{name}_checks.json")).unwrap(),
    )
    .unwrap();
    (model, checks, raw)
}

/// Worst `|a - b| / tol(b, κ)` over one model's points (≤ 1 passes), with the worst plain
/// relative difference.
struct Worst {
    ratio: f64,
    rel: f64,
    rel_over_kappa_eps: f64,
    at: String,
}

impl Worst {
    fn check(&mut self, a: f64, b: f64, kappa: f64, at: impl Fn() -> String) {
        let tol = (1e-12f64).max(8.0 * kappa * EPS);
        let (rel, ratio) = if b == 0.0 {
            let bad = if a == 0.0 { 0.0 } else { f64::INFINITY };
            (bad, bad)
        } else {
            let rel = ((a - b) / b).abs();
            (rel, rel / tol)
        };
        if kappa * EPS > 1e-13 {
            self.rel_over_kappa_eps = self.rel_over_kappa_eps.max(rel / (kappa * EPS));
        }
        self.rel = self.rel.max(rel);
        if ratio > self.ratio {
            self.ratio = ratio;
            self.at = at();
        }
    }
}

fn check_points(name: &str) -> Worst {
    let (model, checks, raw) = load(name);
    let mut w = Worst {
        ratio: 0.0,
        rel: 0.0,
        rel_over_kappa_eps: 0.0,
        at: String::new(),
    };
    assert_eq!(checks.points.len(), 20);
    for (k, p) in checks.points.iter().enumerate() {
        let v = model
            .evaluate(p.t, &p.x, &p.r, &model.parameter_values)
            .unwrap();
        let r = &p.reference;
        let kappa = &raw["points"][k]["condition"];
        for (i, row) in v.mass_matrix.iter().enumerate() {
            for (j, &a) in row.iter().enumerate() {
                let c = kappa["mass_matrix"][i][j].as_f64().unwrap();
                w.check(a, r.mass_matrix[i][j], c, || {
                    format!("point {k} mass_matrix[{i}][{j}]")
                });
            }
        }
        for (i, &a) in v.forcing.iter().enumerate() {
            let c = kappa["forcing"][i].as_f64().unwrap();
            w.check(a, r.forcing[i], c, || format!("point {k} forcing[{i}]"));
        }
        for ((out, _), &a) in model.outputs.iter().zip(&v.outputs) {
            let c = kappa["outputs"][out].as_f64().unwrap();
            let b = *r.outputs.get(out).expect("every output has a reference");
            w.check(a, b, c, || format!("point {k} outputs.{out}"));
        }
    }
    let m = model.arena.metrics(&model.expressions());
    println!(
        "{name}: max rel diff {:.2e}, max rel/(κε) {:.2} (κε > 1e-13), worst {:.3} of tolerance at {}; \
         DAG {} nodes, {} ops; tree {} ops",
        w.rel, w.rel_over_kappa_eps, w.ratio, w.at, m.dag_nodes, m.dag_ops, m.tree_ops
    );
    assert!(w.ratio <= 1.0, "{name}: {} exceeds the tolerance", w.at);
    w
}

#[test]
fn stiff_arm_points() {
    let w = check_points("stiff_arm");
    // The ill-conditioned entries are there (otherwise the 8κε branch would be untested).
    assert!(w.rel > 1e-12);
}

#[test]
fn contact_points() {
    check_points("contact");
}

#[test]
fn all_functions_points() {
    check_points("all_functions");
}

#[test]
fn models_read_as_written() {
    let (m, c, _) = load("stiff_arm");
    assert_eq!(m.state_names, ["q", "u", "l_M_tilde_flexor", "a_flexor"]);
    assert_eq!(m.input_names, ["e_flexor"]);
    assert_eq!(
        m.parameter_names,
        [
            "m",
            "l",
            "g",
            "d",
            "c",
            "l_T_slack_flexor",
            "F_M_max_flexor",
            "l_M_opt_flexor"
        ]
    );
    assert_eq!(
        m.outputs
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>(),
        ["F_T", "l_MT", "v_MT"]
    );
    assert_eq!(c.initial_state.as_deref(), Some(&m.initial_state[..]));
    // The activation equation's rate is nonzero but the fiber starts in equilibrium.
    let v = m
        .evaluate(0.0, &m.initial_state, &[0.05], &m.parameter_values)
        .unwrap();
    assert!(v.forcing[2].abs() < 1e-9, "{}", v.forcing[2]);

    let (m, _, _) = load("contact");
    assert_eq!(m.state_names, ["y", "v"]);
    assert_eq!(
        m.parameter_names,
        ["m", "g", "k", "c_d", "c_air", "F_max", "t_on"]
    );
    // In flight (y > 0) the contact force is exactly zero, before t_on there is no thrust.
    let v = m
        .evaluate(0.1, &[0.2, -1.0], &[1.0], &m.parameter_values)
        .unwrap();
    assert_eq!(&v.outputs[..2], [0.0, 0.0]);
    assert_eq!(v.forcing, [-1.0, -9.81 + 0.05]);

    let (m, c, _) = load("all_functions");
    assert_eq!(m.state_names, ["x1", "x2", "x3", "x4"]);
    for s in &c.scenarios {
        assert_eq!(s.x.as_ref().unwrap()[0], m.initial_state);
        assert_eq!(s.t.as_ref().unwrap().len(), 201);
    }
}
