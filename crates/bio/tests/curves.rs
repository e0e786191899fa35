//! The DeGroote 2016 curves against SymPy 1.14 (`tests/data/curve_values.json`, made by the spec's
//! `scripts/curves.py` with 30-digit mpmath at the exact binary inputs).
//!
//! Tolerance for every SymPy vector: relative 1e-12. The reference is exact to double rounding, so
//! our error is f64 evaluation error: a few ulps times the curve's condition number `|x·f′/f|`, which
//! at these points is at most ~600 (the tendon curve at `l̃_T = 1`, near its zero crossing) —
//! ~1e-13 at worst. Values that are exactly 0 (`fl_pas(1)`) must come out exactly 0.

mod common;

use common::{assert_abs, assert_rel, data, eval1, f, fs};
use sinew_bio::curves::*;
use sinew_sym::{Arena, Expr};

const REL: f64 = 1e-12;

fn pairs(v: &serde_json::Value) -> Vec<(f64, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| (f(&p[0]), f(&p[1])))
        .collect()
}

fn check(a: &Arena, key: &str, build: impl Fn(Expr) -> Expr) {
    let d = data("curve_values");
    let cases = pairs(&d[key]);
    assert!(!cases.is_empty(), "{key}: no cases");
    for (x, want) in cases {
        assert_rel(eval1(a, &build, x), want, REL, &format!("{key}({x})"));
    }
}

#[test]
fn tendon_force_length_and_inverse_match_sympy() {
    let a = Arena::new();
    let c = TendonForceLength::with_defaults(&a);
    check(&a, "TendonForceLengthDeGroote2016", |x| c.value(&a, x));
    check(&a, "TendonForceLengthInverseDeGroote2016", |x| {
        c.inverse(&a, x)
    });
}

// `check` with a nested key.
fn check_nested(a: &Arena, outer: &str, inner: &str, build: impl Fn(Expr) -> Expr) {
    let d = data("curve_values");
    let cases = pairs(&d[outer][inner]);
    assert!(!cases.is_empty(), "{outer}/{inner}: no cases");
    for (x, want) in cases {
        assert_rel(eval1(a, &build, x), want, REL, &format!("{inner}({x})"));
    }
}

#[test]
fn curve_derivatives_match_sympy() {
    let a = Arena::new();
    let k = DeGroote2016Curves::with_defaults(&a);
    check_nested(&a, "_derivatives", "dTendonForceLength_dl", |x| {
        k.tendon_force_length.derivative(&a, x)
    });
    check_nested(&a, "_derivatives", "dFiberForceLengthPassive_dl", |x| {
        k.fiber_force_length_passive.derivative(&a, x)
    });
    check_nested(&a, "_derivatives", "dFiberForceLengthActive_dl", |x| {
        k.fiber_force_length_active.derivative(&a, x)
    });
    check_nested(&a, "_derivatives", "dFiberForceVelocity_dv", |x| {
        k.fiber_force_velocity.derivative(&a, x)
    });
}

#[test]
fn fiber_curves_match_sympy() {
    let a = Arena::new();
    let k = DeGroote2016Curves::with_defaults(&a);
    check(&a, "FiberForceLengthPassiveDeGroote2016", |x| {
        k.fiber_force_length_passive.value(&a, x)
    });
    check(&a, "FiberForceLengthPassiveInverseDeGroote2016", |x| {
        k.fiber_force_length_passive.inverse(&a, x)
    });
    check(&a, "FiberForceLengthActiveDeGroote2016", |x| {
        k.fiber_force_length_active.value(&a, x)
    });
    check(&a, "FiberForceVelocityDeGroote2016", |x| {
        k.fiber_force_velocity.value(&a, x)
    });
    check(&a, "FiberForceVelocityInverseDeGroote2016", |x| {
        k.fiber_force_velocity.inverse(&a, x)
    });
}

#[test]
fn special_points_match_sympy() {
    let a = Arena::new();
    let k = DeGroote2016Curves::with_defaults(&a);
    let sp = &data("curve_values")["_special_points"];
    let t = &k.tendon_force_length;
    let p = &k.fiber_force_length_passive;
    let act = &k.fiber_force_length_active;
    let v = &k.fiber_force_velocity;
    type Curve<'c> = &'c dyn Fn(Expr) -> Expr;
    let cases: [(&str, f64, Curve); 11] = [
        ("fl_T(1.0)", 1.0, &|x| t.value(&a, x)),
        ("fl_T(1.049)", 1.049, &|x| t.value(&a, x)),
        ("fl_T_inv(0)", 0.0, &|x| t.inverse(&a, x)),
        ("fl_T_inv(1)", 1.0, &|x| t.inverse(&a, x)),
        ("fl_M_pas(0.0)", 0.0, &|x| p.value(&a, x)),
        ("fl_M_pas_inv(1)", 1.0, &|x| p.inverse(&a, x)),
        ("fl_M_act(1.0)", 1.0, &|x| act.value(&a, x)),
        ("fv_M(0)", 0.0, &|x| v.value(&a, x)),
        ("fv_M(-1)", -1.0, &|x| v.value(&a, x)),
        ("fv_M_inv(1)", 1.0, &|x| v.inverse(&a, x)),
        ("fv_M_inv(0)", 0.0, &|x| v.inverse(&a, x)),
    ];
    for (key, x, build) in cases {
        assert_rel(eval1(&a, build, x), f(&sp[key]), REL, key);
    }
    // fl_pas(1) is exactly 0: exp(0) − 1 with no rounding.
    assert_eq!(eval1(&a, |x| p.value(&a, x), 1.0), 0.0);
    // The peak of SymPy's active curve: 0.99648 near 1.0196 (the spec's grid argmax, step 1e-5).
    let [xm, fm] = fs(&sp["argmax_fl_M_act"])[..] else {
        panic!()
    };
    assert_rel(
        eval1(&a, |x| act.value(&a, x), xm),
        fm,
        REL,
        "fl_act at argmax",
    );
    let slope = |x| eval1(&a, |y| act.derivative(&a, y), x);
    assert!(
        slope(xm - 1e-5) > 0.0 && slope(xm + 1e-5) < 0.0,
        "peak within one grid step"
    );
}

#[test]
fn sympy_default_constants_are_exact() {
    let d = data("curve_values");
    let c = &d["_constants"];
    let t = &c["TendonForceLengthDeGroote2016"];
    assert_eq!(
        TendonForceLength::SYMPY_DEFAULTS,
        [f(&t["c0"]), f(&t["c1"]), f(&t["c2"]), f(&t["c3"])]
    );
    let p = &c["FiberForceLengthPassiveDeGroote2016"];
    assert_eq!(
        FiberForceLengthPassive::SYMPY_DEFAULTS,
        [f(&p["c0"]), f(&p["c1"])]
    );
    let act = &c["FiberForceLengthActiveDeGroote2016"];
    let want: Vec<f64> = (0..12).map(|i| f(&act[format!("c{i}")])).collect();
    assert_eq!(FiberForceLengthActive::SYMPY_DEFAULTS.to_vec(), want);
    let v = &c["FiberForceVelocityDeGroote2016"];
    assert_eq!(
        FiberForceVelocity::SYMPY_DEFAULTS,
        [f(&v["c0"]), f(&v["c1"]), f(&v["c2"]), f(&v["c3"])]
    );
    let alt = &d["_alternative_constants_not_used_by_sympy"]["OpenSim_DeGrooteFregly2016Muscle"];
    assert_eq!(
        FiberForceLengthActive::OPENSIM.to_vec(),
        fs(&alt["active_fl_b"])
    );
    assert_eq!(FiberForceVelocity::OPENSIM.to_vec(), fs(&alt["fv_d"]));
}

/// The inverses really invert: `f(f⁻¹(y)) = y`. Tolerance 1e-13 relative: two evaluations of
/// well-conditioned functions (condition ≤ ~35 at these points).
#[test]
fn inverses_round_trip() {
    let a = Arena::new();
    for k in [
        DeGroote2016Curves::with_defaults(&a),
        DeGroote2016Curves::opensim(&a),
    ] {
        for y in [-0.1, 0.05, 0.3, 0.7, 1.0, 1.4] {
            let t = &k.tendon_force_length;
            let got = eval1(&a, |x| t.value(&a, t.inverse(&a, x)), y);
            assert_rel(got, y, 1e-13, "fl_T(fl_T⁻¹)");
            // The passive inverse is defined only above fl_pas(−∞) = −1/(e⁴ − 1) ≈ −0.0187.
            let p = &k.fiber_force_length_passive;
            if y > -0.0186 {
                let got = eval1(&a, |x| p.value(&a, p.inverse(&a, x)), y);
                assert_rel(got, y, 1e-13, "fl_pas(fl_pas⁻¹)");
            }
            let v = &k.fiber_force_velocity;
            let got = eval1(&a, |x| v.value(&a, v.inverse(&a, x)), y);
            assert_rel(got, y, 1e-13, "fv(fv⁻¹)");
        }
    }
}

/// Inverse derivatives are the reciprocal slopes, and the tendon's `stiffness_at_force` is the slope
/// at the inverse. Tolerance 1e-12 relative (same reasoning as the vectors).
#[test]
fn inverse_derivatives_are_reciprocal_slopes() {
    let a = Arena::new();
    let k = DeGroote2016Curves::with_defaults(&a);
    let (t, p, v) = (
        &k.tendon_force_length,
        &k.fiber_force_length_passive,
        &k.fiber_force_velocity,
    );
    for y in [0.05, 0.3, 0.7, 1.2] {
        let lhs = eval1(&a, |x| t.inverse_derivative(&a, x), y);
        let rhs = 1.0 / eval1(&a, |x| t.derivative(&a, t.inverse(&a, x)), y);
        assert_rel(lhs, rhs, REL, "d fl_T⁻¹");
        let st = eval1(&a, |x| t.stiffness_at_force(&a, x), y);
        assert_rel(st, 1.0 / lhs, REL, "stiffness_at_force");
        let lhs = eval1(&a, |x| p.inverse_derivative(&a, x), y);
        let rhs = 1.0 / eval1(&a, |x| p.derivative(&a, p.inverse(&a, x)), y);
        assert_rel(lhs, rhs, REL, "d fl_pas⁻¹");
        let lhs = eval1(&a, |x| v.inverse_derivative(&a, x), y);
        let rhs = 1.0 / eval1(&a, |x| v.derivative(&a, v.inverse(&a, x)), y);
        assert_rel(lhs, rhs, REL, "d fv⁻¹");
    }
}

/// The hand-written derivatives equal symbolic differentiation of the values. Tolerance 1e-12.
#[test]
fn derivatives_agree_with_symbolic_differentiation() {
    let a = Arena::new();
    let x = a.symbol("x");
    for k in [
        DeGroote2016Curves::with_defaults(&a),
        DeGroote2016Curves::opensim(&a),
    ] {
        let pairs = [
            (
                k.tendon_force_length.value(&a, x),
                k.tendon_force_length.derivative(&a, x),
            ),
            (
                k.tendon_force_length.inverse(&a, x),
                k.tendon_force_length.inverse_derivative(&a, x),
            ),
            (
                k.fiber_force_length_passive.value(&a, x),
                k.fiber_force_length_passive.derivative(&a, x),
            ),
            (
                k.fiber_force_length_passive.inverse(&a, x),
                k.fiber_force_length_passive.inverse_derivative(&a, x),
            ),
            (
                k.fiber_force_length_active.value(&a, x),
                k.fiber_force_length_active.derivative(&a, x),
            ),
            (
                k.fiber_force_velocity.value(&a, x),
                k.fiber_force_velocity.derivative(&a, x),
            ),
            (
                k.fiber_force_velocity.inverse(&a, x),
                k.fiber_force_velocity.inverse_derivative(&a, x),
            ),
        ];
        for (value, deriv) in pairs {
            let auto = a.diff(value, x).unwrap();
            for xv in [0.3, 0.6, 0.95, 1.02, 1.3] {
                let at = |e| a.eval_many(&[e], |s| (s == x).then_some(xv)).unwrap()[0];
                let (want, got) = (at(deriv), at(auto));
                if want.is_finite() {
                    assert_rel(got, want, REL, &format!("derivative at {xv}"));
                }
            }
        }
    }
}

/// With symbolic constants, `Arena::diff` with respect to a constant reproduces SymPy's `fdiff`
/// formulas (spec §2–3), evaluated at the default constants. Tolerance 1e-12 relative.
#[test]
fn constant_partials_match_sympy_fdiff() {
    let a = Arena::new();
    let k = DeGroote2016Curves::symbolic(&a, "m");
    let x = a.symbol("x");
    let bind = |consts: &[Expr], vals: &[f64], xv: f64| {
        let map: Vec<(Expr, f64)> = consts.iter().copied().zip(vals.iter().copied()).collect();
        move |e: Expr| {
            if e == x {
                return Some(xv);
            }
            map.iter().find(|(c, _)| *c == e).map(|&(_, v)| v)
        }
    };

    // Tendon: E = exp(c3(l − c1)).
    let t = &k.tendon_force_length;
    let [c0, c1, c2, c3] = TendonForceLength::SYMPY_DEFAULTS;
    let fl = t.value(&a, x);
    let inv = t.inverse(&a, x);
    for l in [0.99, 1.0, 1.03] {
        let e = (c3 * (l - c1)).exp();
        let want = [e, -c0 * c3 * e, -1.0, c0 * (l - c1) * e];
        for (i, w) in want.iter().enumerate() {
            let d = a.diff(fl, t.c[i]).unwrap();
            let got = a
                .eval_many(&[d], bind(&t.c, &TendonForceLength::SYMPY_DEFAULTS, l))
                .unwrap()[0];
            assert_rel(got, *w, REL, &format!("∂fl_T/∂c{i} at {l}"));
        }
    }
    for fv in [0.1, 0.5, 1.0] {
        let want = [
            -1.0 / (c0 * c3),
            1.0,
            1.0 / (c3 * (fv + c2)),
            -((fv + c2) / c0).ln() / (c3 * c3),
        ];
        for (i, w) in want.iter().enumerate() {
            let d = a.diff(inv, t.c[i]).unwrap();
            let got = a
                .eval_many(&[d], bind(&t.c, &TendonForceLength::SYMPY_DEFAULTS, fv))
                .unwrap()[0];
            assert_rel(got, *w, REL, &format!("∂fl_T⁻¹/∂c{i} at {fv}"));
        }
    }

    // Passive.
    let p = &k.fiber_force_length_passive;
    let [p0, p1] = FiberForceLengthPassive::SYMPY_DEFAULTS;
    let fp = p.value(&a, x);
    for l in [0.9, 1.2, 1.5] {
        let ex = (p1 * (l - 1.0) / p0).exp();
        let s = p1.exp() - 1.0;
        let want = [
            -p1 * ex * (l - 1.0) / (p0 * p0 * s),
            -p1.exp() * (ex - 1.0) / (s * s) + ex * (l - 1.0) / (p0 * s),
        ];
        for (i, w) in want.iter().enumerate() {
            let d = a.diff(fp, p.c[i]).unwrap();
            let got = a
                .eval_many(
                    &[d],
                    bind(&p.c, &FiberForceLengthPassive::SYMPY_DEFAULTS, l),
                )
                .unwrap()[0];
            assert_rel(got, *w, REL, &format!("∂fl_pas/∂c{i} at {l}"));
        }
    }

    // Active, per Gaussian: amplitude, centre, width offset, width slope.
    let act = &k.fiber_force_length_active;
    let fa = act.value(&a, x);
    let cv = FiberForceLengthActive::SYMPY_DEFAULTS;
    for l in [0.6, 1.0, 1.4] {
        for g in 0..3 {
            let [amp, centre, off, slope] =
                [cv[4 * g], cv[4 * g + 1], cv[4 * g + 2], cv[4 * g + 3]];
            let s = off + slope * l;
            let ex = (-0.5 * ((l - centre) / s).powi(2)).exp();
            let want = [
                ex,
                amp * (l - centre) / (s * s) * ex,
                amp * (l - centre).powi(2) / s.powi(3) * ex,
                amp * l * (l - centre).powi(2) / s.powi(3) * ex,
            ];
            for (j, w) in want.iter().enumerate() {
                let d = a.diff(fa, act.c[4 * g + j]).unwrap();
                let got = a.eval_many(&[d], bind(&act.c, &cv, l)).unwrap()[0];
                if *w == 0.0 {
                    assert_eq!(got, 0.0, "∂fl_act/∂c{} at {l}", 4 * g + j);
                } else {
                    assert_rel(got, *w, REL, &format!("∂fl_act/∂c{} at {l}", 4 * g + j));
                }
            }
        }
    }

    // Force–velocity and its inverse.
    let v = &k.fiber_force_velocity;
    let [d0, d1, d2, d3] = FiberForceVelocity::SYMPY_DEFAULTS;
    let fvx = v.value(&a, x);
    let fvi = v.inverse(&a, x);
    for vv in [-0.7, 0.0, 0.4] {
        let r = ((d1 * vv + d2).powi(2) + 1.0).sqrt();
        let want = [(d1 * vv + d2).asinh(), d0 * vv / r, d0 / r, 1.0];
        for (i, w) in want.iter().enumerate() {
            let d = a.diff(fvx, v.c[i]).unwrap();
            let got = a
                .eval_many(&[d], bind(&v.c, &FiberForceVelocity::SYMPY_DEFAULTS, vv))
                .unwrap()[0];
            assert_rel(got, *w, REL, &format!("∂fv/∂c{i} at {vv}"));
        }
    }
    for fv in [0.2, 0.9, 1.3] {
        let u = (fv - d3) / d0;
        let want = [
            (d3 - fv) * u.cosh() / (d0 * d0 * d1),
            (d2 - u.sinh()) / (d1 * d1),
            -1.0 / d1,
            -u.cosh() / (d0 * d1),
        ];
        for (i, w) in want.iter().enumerate() {
            let d = a.diff(fvi, v.c[i]).unwrap();
            let got = a
                .eval_many(&[d], bind(&v.c, &FiberForceVelocity::SYMPY_DEFAULTS, fv))
                .unwrap()[0];
            assert_rel(got, *w, REL, &format!("∂fv⁻¹/∂c{i} at {fv}"));
        }
    }
}

/// Symbolic constants are named as SymPy names them.
#[test]
fn symbolic_constant_names_follow_sympy() {
    let a = Arena::new();
    let k = DeGroote2016Curves::symbolic(&a, "biceps");
    let names: Vec<String> = k
        .constants()
        .iter()
        .filter(|&&c| a.is_atom(c))
        .map(|&c| a.display(c).to_string())
        .collect();
    assert_eq!(names.len(), 4 + 2 + 12 + 4);
    assert_eq!(names[0], "c_0_fl_T_biceps");
    assert_eq!(names[3], "c_3_fl_T_biceps");
    assert_eq!(names[4], "c_0_fl_M_pas_biceps");
    assert_eq!(names[6], "c_0_fl_M_act_biceps");
    assert_eq!(names[17], "c_11_fl_M_act_biceps");
    assert_eq!(names[18], "c_0_fv_M_biceps");
    // The passive curve's zero-force length is the exact integer 1, not a symbol.
    assert_eq!(k.fiber_force_length_passive.zero_force_length, a.int(1));
}

/// OpenSim's re-fit: active curve 1 at the optimum, force–velocity 1 at zero velocity and 0 at
/// maximal shortening, tendon 0 at slack and 1 at 4.9 % strain, passive 0 at 0.2 and 1 at 1.6. The
/// constants are 16-digit decimals fitted in double precision, so "exactly" means to a few ulps:
/// tolerance 4e-16 absolute (2 ulps of 1).
#[test]
fn opensim_preset_is_exact_at_its_anchor_points() {
    let a = Arena::new();
    let k = DeGroote2016Curves::opensim(&a);
    let tol = 4e-16;
    let act = eval1(&a, |x| k.fiber_force_length_active.value(&a, x), 1.0);
    assert_abs(act, 1.0, tol, "OpenSim fl_act(1)");
    let fv0 = eval1(&a, |x| k.fiber_force_velocity.value(&a, x), 0.0);
    assert_abs(fv0, 1.0, tol, "OpenSim fv(0)");
    let fvm1 = eval1(&a, |x| k.fiber_force_velocity.value(&a, x), -1.0);
    assert_abs(fvm1, 0.0, tol, "OpenSim fv(-1)");
    let t1 = eval1(&a, |x| k.tendon_force_length.value(&a, x), 1.0);
    assert_abs(t1, 0.0, tol, "OpenSim fl_T(1)");
    let t049 = eval1(&a, |x| k.tendon_force_length.value(&a, x), 1.049);
    // Likewise 1.049's rounding times the slope ~7.3 (plus c3's rounding times 0.049·7.3).
    assert_abs(t049, 1.0, 8.0 * tol, "OpenSim fl_T(1.049) (slope ~7.3)");
    let p02 = eval1(&a, |x| k.fiber_force_length_passive.value(&a, x), 0.2);
    assert_abs(p02, 0.0, tol, "OpenSim fl_pas(0.2)");
    let p16 = eval1(&a, |x| k.fiber_force_length_passive.value(&a, x), 1.6);
    // 1.6 is not a binary number: its rounding (1.1e-16) times the slope 6.7 there is 7.4e-16.
    assert_abs(p16, 1.0, 4.0 * tol, "OpenSim fl_pas(1.6) (slope ~6.7)");
    // SymPy's constants miss these anchors by the documented amounts.
    let s = DeGroote2016Curves::with_defaults(&a);
    let act = eval1(&a, |x| s.fiber_force_length_active.value(&a, x), 1.0);
    assert!((act - 0.99414).abs() < 1e-5);
}

/// Gaussian 2's width `c6 + c7·l̃` vanishes at `l̃ = 0.1495`: the guarded value and derivative stay
/// finite there (the limits are 0), and the guard does not change the curve anywhere else.
#[test]
fn active_curve_is_finite_where_a_width_vanishes() {
    let a = Arena::new();
    let act = FiberForceLengthActive::with_defaults(&a);
    let l0 = 0.0299 / 0.2;
    let x = a.symbol("x");
    let value = act.value(&a, x);
    let slope = act.derivative(&a, x);
    let auto = a.diff(value, x).unwrap();
    for xv in [l0, l0 * (1.0 + f64::EPSILON), l0 * (1.0 - f64::EPSILON)] {
        let v = a
            .eval_many(&[value, slope, auto], |s| (s == x).then_some(xv))
            .unwrap();
        assert!(v.iter().all(|y| y.is_finite()), "finite at {xv}: {v:?}");
    }
    // At the singular point only the first and third bumps contribute.
    let c = FiberForceLengthActive::SYMPY_DEFAULTS;
    let bump = |k: usize, l: f64| {
        c[4 * k] * (-0.5 * ((l - c[4 * k + 1]) / (c[4 * k + 2] + c[4 * k + 3] * l)).powi(2)).exp()
    };
    let got = a.eval_many(&[value], |s| (s == x).then_some(l0)).unwrap()[0];
    assert_rel(
        got,
        bump(0, l0) + bump(2, l0),
        REL,
        "fl_act at the vanishing width",
    );
}
