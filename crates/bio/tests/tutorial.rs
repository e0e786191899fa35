//! The SymPy tutorial's arm and lever with both muscles (biceps on a `LinearPathway`, triceps on the
//! user-written `ExtensorPathway` of `examples/extensor_pathway.rs`, compiled in here), against
//! `tutorial_reference.json` (SymPy 1.14 + lambdify, f64).
//!
//! Tolerance 1e-12 relative: the reference is SymPy's symbolic forcing evaluated in f64 and ours is
//! ours evaluated in f64, two different expression forms of the same function; each carries a few
//! hundred ulps of rounding at most (the reduction by the dependent speeds is well conditioned at
//! this configuration: mech's own tests hold the mass matrix to 1e-12). Rows that are exactly zero
//! at rest (the acceleration-constraint rows, `f_dnh = 0` when `u = 0`) must be zero to 1e-15.

mod common;

use common::{assert_abs, assert_rel, data, f, fs};
use sinew_bio::tutorial::{PARAMETER_VALUES, arm_model};
use sinew_mech::World;
use sinew_sym::Expr;

#[test]
fn parameters_are_the_tutorials() {
    let w = World::new();
    let m = arm_model(&w).unwrap();
    let d = data("tutorial_reference");
    let names: Vec<String> = m
        .parameters
        .iter()
        .map(|&p| w.arena().display(p).to_string())
        .collect();
    let want: Vec<String> = d["p_order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(names, want);
    assert_eq!(PARAMETER_VALUES.to_vec(), fs(&d["p_vals"]));
}

/// The tutorial prints `find_dynamicsymbols(kane.forcing)` and `kane.forcing.free_symbols`: our
/// forcing depends on exactly those (SymPy's `t` is implicit in our dynamic symbols).
#[test]
fn forcing_depends_on_what_the_tutorial_lists() {
    let w = World::new();
    let a = w.arena();
    let m = arm_model(&w).unwrap();
    let forcing = m.kane.forcing().unwrap();
    let mut atoms: Vec<String> = a
        .atoms(forcing.as_slice())
        .iter()
        .map(|&e| a.display(e).to_string())
        .collect();
    atoms.sort();
    let mut want: Vec<String> = [
        "a_biceps(t)",
        "a_triceps(t)",
        "q1(t)",
        "q2(t)",
        "q3(t)",
        "q4(t)",
        "u1(t)",
        "u2(t)",
        "u3(t)",
        "u4(t)",
        "F_M_max_biceps",
        "F_M_max_triceps",
        "c",
        "g",
        "k",
        "lA",
        "lC",
        "lD",
        "l_M_opt_biceps",
        "l_M_opt_triceps",
        "l_T_slack_biceps",
        "l_T_slack_triceps",
        "mC",
        "mD",
        "r",
    ]
    .map(String::from)
    .to_vec();
    want.sort();
    assert_eq!(atoms, want);
    // The muscles' x, r as in the tutorial.
    let show =
        |v: &[Expr]| -> Vec<String> { v.iter().map(|&e| a.display(e).to_string()).collect() };
    assert_eq!(show(m.biceps.equations().state()), ["a_biceps(t)"]);
    assert_eq!(show(m.triceps.equations().inputs()), ["e_triceps(t)"]);
}

#[test]
fn forcing_mass_matrix_and_activation_match_sympy() {
    let d = data("tutorial_reference");
    let q0 = fs(&d["q0_rad"]);
    for key in ["state1", "state2"] {
        let s = &d[key];
        let (u, act, exc) = (fs(&s["u"]), fs(&s["a"]), fs(&s["e"]));
        let w = World::new();
        let a = w.arena();
        let m = arm_model(&w).unwrap();
        let acts = [
            m.biceps.equations().activation(),
            m.triceps.equations().activation(),
        ];
        let excs = [
            m.biceps.equations().excitation(),
            m.triceps.equations().excitation(),
        ];
        let value = |e: Expr| -> Option<f64> {
            if let Some(i) = m.q.iter().position(|&q| q == e) {
                return Some(q0[i]);
            }
            if let Some(i) = m.u.iter().position(|&x| x == e) {
                return Some(u[i]);
            }
            if let Some(i) = m.parameters.iter().position(|&p| p == e) {
                return Some(PARAMETER_VALUES[i]);
            }
            if let Some(i) = acts.iter().position(|&x| x == e) {
                return Some(act[i]);
            }
            excs.iter().position(|&x| x == e).map(|i| exc[i])
        };
        m.biceps.equations().validate(a, value).unwrap();
        m.triceps.equations().validate(a, value).unwrap();
        let forcing = m.kane.forcing().unwrap().eval(value).unwrap();
        let want = fs(&s["forcing"]);
        assert_rel(forcing[0], want[0], 1e-12, &format!("{key}: forcing[0]"));
        for i in 1..4 {
            assert_abs(forcing[i], want[i], 1e-15, &format!("{key}: forcing[{i}]"));
        }
        let mm = m.kane.mass_matrix().unwrap().eval(value).unwrap();
        let want_mm: Vec<f64> = s["mass_matrix"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(fs)
            .collect();
        for (i, (&g, &wv)) in mm.iter().zip(&want_mm).enumerate() {
            if wv == 0.0 {
                assert_abs(g, 0.0, 1e-15, &format!("{key}: M[{i}]"));
            } else {
                assert_rel(g, wv, 1e-12, &format!("{key}: M[{i}]"));
            }
        }
        let mut rhs = m.biceps.equations().rhs().unwrap();
        rhs.extend(m.triceps.equations().rhs().unwrap());
        let dadt = a.eval_many(&rhs, value).unwrap();
        for (i, (&g, want)) in dadt.iter().zip(s["dadt"].as_array().unwrap()).enumerate() {
            let wv = f(want);
            if wv == 0.0 {
                assert_eq!(g, 0.0, "{key}: da/dt[{i}] exactly 0 at e = a");
            } else {
                assert_rel(g, wv, 1e-12, &format!("{key}: da/dt[{i}]"));
            }
        }
    }
}

/// The size of the tutorial's equations: `mass_matrix_full` and `forcing_full` as one DAG.
#[test]
fn equations_stay_small() {
    let w = World::new();
    let m = arm_model(&w).unwrap();
    let a = w.arena();
    let mm = m.kane.mass_matrix_full().unwrap();
    let fo = m.kane.forcing_full().unwrap();
    let mut all = mm.as_slice().to_vec();
    all.extend_from_slice(fo.as_slice());
    let total = a.metrics(&all).dag_ops;
    let row = a.metrics(&[fo.as_slice()[4]]).dag_ops;
    println!("tutorial: (M, F) dag ops {total}, F[4] dag ops {row}");
    // Measured once Kane's method (sinew-mech) took each body's angular quantities in its own
    // frame and the other dot products in a nearby frame, and the extensor pathway stopped taking
    // cos/sin of asin: 876 and 670 DAG operations (1,191 and 887 before this session). A little
    // margin for unrelated simplifier changes.
    assert!(
        total <= 900,
        "(M, F) of the tutorial grew to {total} DAG operations"
    );
    assert!(
        row <= 690,
        "F[4] of the tutorial grew to {row} DAG operations"
    );
}
