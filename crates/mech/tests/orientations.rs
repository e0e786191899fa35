//! Every orientation method against SymPy 1.14 (`data/orientation_refs.json`): the direction cosine
//! matrix `B.dcm(N)` and the angular velocity `ω_{B/N}` in B components at random angles and rates,
//! for the 12 body-fixed and 12 space-fixed orders, a quaternion, a non-unit symbolic axis, and a
//! DCM given explicitly (whose ω comes from differentiating it).
//!
//! Tolerance 1e-14 absolute: the entries are O(1) products of a few sines and cosines (rounding
//! ~1e-16 each) and the references are correctly rounded; the `orient_dcm` ω is compared at 1e-13
//! because SymPy `trigsimp`s it while Sinew evaluates `Ṙ Rᵀ` as is (nine products of sums of
//! products, a few ulps of cancellation).

mod common;

use common::{f64s, load_json, matrix_f64};
use sinew_mech::{Frame, World};
use sinew_sym::{Expr, FxHashMap};

fn values(w: &World, case: &serde_json::Value) -> FxHashMap<Expr, f64> {
    let a = w.arena();
    let mut b = FxHashMap::default();
    for (i, (q, qd)) in f64s(&case["q"])
        .into_iter()
        .zip(f64s(&case["qdot"]))
        .enumerate()
    {
        let name = format!("q{}", i + 1);
        b.insert(a.dynamic(&name), q);
        b.insert(a.dynamic_derivative(&name, 1), qd);
    }
    for (name, v) in ["a", "b", "c"].iter().zip(f64s(&case["abc"])) {
        b.insert(a.symbol(name), v);
    }
    b
}

fn orient<'w>(w: &'w World, kind: &str, order: &str) -> (Frame<'w>, Frame<'w>) {
    let q = w.dynamicsymbols_vec("q1:5");
    let [sa, sb, sc] = w.symbols("a b c");
    let [n, b] = w.frames("N B");
    match kind {
        "body" => b.orient_body_fixed(n, [q[0], q[1], q[2]], order).unwrap(),
        "space" => b.orient_space_fixed(n, [q[0], q[1], q[2]], order).unwrap(),
        "quaternion" => b.orient_quaternion(n, [q[0], q[1], q[2], q[3]]).unwrap(),
        "axis" => b
            .orient_axis(n, sa * n.x() + sb * n.y() + sc * n.z(), q[0])
            .unwrap(),
        "dcm" => {
            let fa = w.frame("A");
            fa.orient_body_fixed(n, [q[0], q[1], q[2]], order).unwrap();
            b.orient_dcm(n, &fa.dcm(n).unwrap()).unwrap();
        }
        other => panic!("unknown case {other}"),
    }
    (n, b)
}

#[test]
fn every_orientation_method_matches_sympy() {
    let refs = load_json("orientation_refs.json");
    let cases = refs["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 12 * 2 + 3);
    let mut worst = (0.0f64, 0.0f64);
    for case in cases {
        let kind = case["kind"].as_str().unwrap();
        let order = case["order"].as_str().unwrap();
        let w = World::new();
        let (n, b) = orient(&w, kind, order);
        let vals = values(&w, case);
        let dcm = b.dcm(n).unwrap().eval(|e| vals.get(&e).copied()).unwrap();
        let omega = b
            .ang_vel_in(n)
            .unwrap()
            .to_matrix(b)
            .unwrap()
            .eval(|e| vals.get(&e).copied())
            .unwrap();
        let dd = dcm
            .iter()
            .zip(matrix_f64(&case["dcm"]))
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        let dw = omega
            .iter()
            .zip(f64s(&case["omega_in_child"]))
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        let tol_w = if kind == "dcm" { 1e-13 } else { 1e-14 };
        assert!(dd <= 1e-14, "{kind} {order}: dcm differs by {dd:e}");
        assert!(dw <= tol_w, "{kind} {order}: omega differs by {dw:e}");
        worst = (worst.0.max(dd), worst.1.max(dw));
        // The transpose relation: N.dcm(B) = B.dcm(N)ᵀ.
        let back = n.dcm(b).unwrap().eval(|e| vals.get(&e).copied()).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(back[i * 3 + j], dcm[j * 3 + i]);
            }
        }
    }
    println!(
        "largest dcm difference {:.2e}, omega {:.2e}",
        worst.0, worst.1
    );
}

/// Invalid rotation orders are refused with the order named.
#[test]
fn invalid_rotation_order_is_a_typed_error() {
    let w = World::new();
    let q = w.dynamicsymbols_vec("q1:4");
    let [n, b] = w.frames("N B");
    let err = b
        .orient_body_fixed(n, [q[0], q[1], q[2]], "112")
        .unwrap_err();
    assert_eq!(
        err,
        sinew_mech::MechError::InvalidRotationOrder {
            order: "112".into()
        }
    );
    // Letters work as in SymPy.
    b.orient_space_fixed(n, [q[0], q[1], q[2]], "XYZ").unwrap();
}
