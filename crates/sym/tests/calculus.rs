//! Derivatives of every function against their known formulas; errors; linear extraction.

use sinew_sym::{Arena, Binding, Cmp, Expr, Func, FxHashMap, SymError};

fn at(a: &Arena, e: Expr, x: Expr, v: f64) -> f64 {
    let mut b = Binding::default();
    b.insert(x, v);
    a.eval(e, &b).unwrap()
}

/// A function, a point and the textbook derivative.
type Case = (Func, f64, fn(f64) -> f64);

/// Each function's derivative, evaluated, against the textbook formula. Tolerance 4 ulp-ish relative:
/// both sides are a handful of correctly rounded operations on the same inputs.
#[test]
fn unary_derivatives_match_formulas() {
    let a = Arena::new();
    let x = a.symbol("x");
    let cases: [Case; 16] = [
        (Func::Sin, 0.7, |x| x.cos()),
        (Func::Cos, 0.7, |x| -x.sin()),
        (Func::Tan, 0.7, |x| 1.0 + x.tan().powi(2)),
        (Func::Asin, 0.3, |x| 1.0 / (1.0 - x * x).sqrt()),
        (Func::Acos, 0.3, |x| -1.0 / (1.0 - x * x).sqrt()),
        (Func::Atan, 0.3, |x| 1.0 / (1.0 + x * x)),
        (Func::Sinh, 0.3, |x| x.cosh()),
        (Func::Cosh, 0.3, |x| x.sinh()),
        (Func::Tanh, 0.3, |x| 1.0 - x.tanh().powi(2)),
        (Func::Asinh, 0.3, |x| 1.0 / (x * x + 1.0).sqrt()),
        (Func::Acosh, 1.3, |x| 1.0 / (x * x - 1.0).sqrt()),
        (Func::Atanh, 0.3, |x| 1.0 / (1.0 - x * x)),
        (Func::Exp, 0.3, |x| x.exp()),
        (Func::Log, 0.3, |x| 1.0 / x),
        (Func::Abs, -0.3, |_| -1.0),
        (Func::Sign, -0.3, |_| 0.0),
    ];
    for (f, v, df) in cases {
        let d = a.diff(a.func(f, x), x).unwrap();
        let got = at(&a, d, x, v);
        let want = df(v);
        assert!(
            (got - want).abs() <= 1e-15 * want.abs().max(1.0),
            "{f:?}: d/dx at {v} = {got}, expected {want}"
        );
    }
}

#[test]
fn binary_and_piecewise_derivatives() {
    let a = Arena::new();
    let (x, y) = (a.symbol("x"), a.symbol("y"));
    let mut b = Binding::default();
    b.insert(x, 0.4);
    b.insert(y, -1.3);
    let ev = |e| a.eval(e, &b).unwrap();
    // d atan2(y, x)/dx = -y/(x^2+y^2)
    let d = a.diff(a.atan2(y, x), x).unwrap();
    assert!((ev(d) - 1.3 / (0.16 + 1.69)).abs() < 1e-15);
    assert_eq!(ev(a.diff(a.min(x, y), x).unwrap()), 0.0); // y is the min
    assert_eq!(ev(a.diff(a.max(x, y), x).unwrap()), 1.0);
    let pw = a.select(Cmp::Gt, x, a.int(0), a.powi(x, 2), a.neg(x));
    assert_eq!(ev(a.diff(pw, x).unwrap()), 0.8);
    // x^y: d/dy = x^y log x
    let p = a.pow(x, y);
    let dp = a.diff(p, y).unwrap();
    assert!((ev(dp) - 0.4f64.powf(-1.3) * 0.4f64.ln()).abs() < 1e-14);
}

#[test]
fn time_derivative_uses_chain_rule_and_orders() {
    let a = Arena::new();
    let q = a.dynamic("q");
    let t = a.time();
    let e = a.mul(t, a.sin(q));
    let de = a.dt(e);
    // d/dt (t sin q) = sin q + t cos q q'
    let qd = a.dynamic_derivative("q", 1);
    let want = a.add(a.sin(q), a.product([t, a.cos(q), qd]));
    assert_eq!(de, want);
    assert_eq!(a.dt(qd), a.dynamic_derivative("q", 2));
    // partial wrt q treats q' as independent
    assert_eq!(a.diff(qd, q).unwrap(), a.int(0));
    assert_eq!(a.diff(e, t).unwrap(), a.sin(q));
}

#[test]
fn errors_are_typed() {
    let a = Arena::new();
    let x = a.symbol("x");
    let e = a.sin(x);
    assert_eq!(
        a.diff(x, e),
        Err(SymError::NotAnAtom {
            expr: "sin(x)".into()
        })
    );
    let q = a.dynamic("q2");
    assert_eq!(
        a.eval(a.add(x, q), &[(x, 1.0)].into_iter().collect()),
        Err(SymError::UnboundAtom {
            name: "q2(t)".into()
        })
    );
}

#[test]
fn substitution() {
    let a = Arena::new();
    let q = a.dynamic("q");
    let qd = a.dynamic_derivative("q", 1);
    let u = a.dynamic("u");
    let e = a.mul(a.cos(q), qd);
    let map: FxHashMap<Expr, Expr> = [(qd, u)].into_iter().collect();
    assert_eq!(a.subs(e, &map), a.mul(a.cos(q), u));
}

#[test]
fn linear_extraction() {
    let a = Arena::new();
    let (u1, u2) = (a.dynamic_derivative("u1", 1), a.dynamic_derivative("u2", 1));
    let (m, q) = (a.symbol("m"), a.dynamic("q"));
    // e0 = m u1' + cos(q) u2' + sin(q); e1 = 3 u2' - m
    let e0 = a.sum([a.mul(m, u1), a.mul(a.cos(q), u2), a.sin(q)]);
    let e1 = a.sub(a.mul(a.int(3), u2), m);
    let lin = a.linear_coefficients(&[e0, e1], &[u1, u2]).unwrap();
    assert_eq!(
        lin.matrix,
        vec![vec![m, a.cos(q)], vec![a.int(0), a.int(3)]]
    );
    assert_eq!(lin.remainder, vec![a.sin(q), a.neg(m)]);
    let bad = a.mul(u1, u1);
    assert!(matches!(
        a.linear_coefficients(&[e0, bad], &[u1, u2]),
        Err(SymError::NotLinear { row: 1, .. })
    ));
}

#[test]
fn interpreter_edge_values_follow_ieee() {
    let a = Arena::new();
    let x = a.symbol("x");
    let ev = |e: Expr, v: f64| at(&a, e, x, v);
    assert!(ev(a.sqrt(x), -1.0).is_nan());
    assert_eq!(ev(a.log(x), 0.0), f64::NEG_INFINITY);
    assert!(ev(a.asin(x), 2.0).is_nan());
    assert!(ev(a.min(x, a.int(1)), f64::NAN).is_nan());
    assert_eq!(ev(a.sign(x), 0.0), 0.0);
    assert!(ev(a.sign(x), f64::NAN).is_nan());
    // NaN comparison is false -> otherwise branch
    let s = a.select(Cmp::Lt, x, a.int(0), a.int(1), a.int(2));
    assert_eq!(ev(s, f64::NAN), 2.0);
    assert_eq!(ev(a.recip(x), 0.0), f64::INFINITY);
}
