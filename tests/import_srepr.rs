//! The `srepr` reader node by node: literals, functions, piecewise semantics, derivatives and the
//! syntax SymPy writes.

use sinew::import::{ImportError, parse_expr};
use sinew::sym::{Arena, Binding, Expr, Func, Number};

fn parse(a: &Arena, text: &str) -> Expr {
    parse_expr(a, text, "t").unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// Value of `text` with `x` and `y` bound.
fn value(text: &str, x: f64, y: f64) -> f64 {
    let a = Arena::new();
    let e = parse(&a, text);
    let mut b = Binding::default();
    b.insert(a.symbol("x"), x);
    b.insert(a.symbol("y"), y);
    a.eval(e, &b).unwrap()
}

fn number(text: &str) -> Number {
    let a = Arena::new();
    let e = parse(&a, text);
    a.as_number(e)
        .unwrap_or_else(|| panic!("{text} is not a constant"))
}

const X: &str = "Symbol('x', real=True)";
const Y: &str = "Symbol('y', real=True)";

#[test]
fn integers_and_rationals_are_exact_within_i64() {
    assert_eq!(number("Integer(-3)"), Number::int(-3));
    assert_eq!(
        number("Integer(9223372036854775807)"),
        Number::int(i64::MAX)
    );
    assert_eq!(number("Rational(2, 6)"), Number::Rational(1, 3));
    assert_eq!(number("Rational(-1, 2)"), -Number::HALF);
    // Beyond i64: the nearest f64 (2^70 is exact).
    assert_eq!(
        number("Integer(1180591620717411303424)"),
        Number::Float(2f64.powi(70))
    );
    assert_eq!(
        number("Rational(1180591620717411303424, 3)"),
        Number::Float(2f64.powi(70) / 3.0)
    );
    assert_eq!(number("NegativeOne"), Number::int(-1));
    assert_eq!(number("Half()"), Number::HALF);
    assert_eq!(number("One"), Number::ONE);
    assert_eq!(number("Zero"), Number::ZERO);
}

#[test]
fn floats_round_the_decimal_string_to_the_nearest_f64() {
    // 17 significant digits identify a double: this string is the double nearest 0.0225.
    assert_eq!(
        number("Float('0.022499999999999999', precision=53)"),
        Number::Float(0.0225)
    );
    assert_eq!(number("Float('-0.5', precision=53)"), Number::Float(-0.5));
    assert_eq!(
        number("Float('1.0000000000000001e-5', precision=53)"),
        Number::Float(1e-5)
    );
    assert_eq!(number("Float('1.0e-5', precision=53)"), Number::Float(1e-5));
    // More digits than a double holds (precision 103 and 1335): rounded once, to nearest.
    assert_eq!(
        number("Float('0.1000000000000000000000000000001', precision=103)"),
        Number::Float(0.1)
    );
    let big = format!("Float('1{}.0', precision=1335)", "0".repeat(300));
    assert_eq!(number(&big), Number::Float(1e300));
    // Halfway between 1 and the next double (1 + 2^-53): ties to even, i.e. 1.
    assert_eq!(
        number("Float('1.00000000000000011102230246251565404236316680908203125', precision=200)"),
        Number::Float(1.0)
    );
    assert_eq!(
        number("Float('2.2250738585072014e-308', precision=53)"),
        Number::Float(f64::MIN_POSITIVE)
    );
}

#[test]
fn named_constants() {
    assert_eq!(number("pi"), Number::Float(std::f64::consts::PI));
    assert_eq!(number("E"), Number::Float(std::f64::consts::E));
    assert_eq!(number("oo"), Number::Float(f64::INFINITY));
    assert_eq!(number("-oo"), Number::Float(f64::NEG_INFINITY));
    assert_eq!(number("NegativeInfinity"), Number::Float(f64::NEG_INFINITY));
    assert!(number("nan").to_f64().is_nan());
    let a = Arena::new();
    for bad in ["zoo", "I", "Mul(I, Symbol('x'))", "EulerGamma"] {
        assert!(
            matches!(
                parse_expr(&a, bad, "t"),
                Err(ImportError::UnsupportedNode { .. })
            ),
            "{bad}"
        );
    }
}

#[test]
fn every_unary_function_of_the_core_by_its_sympy_name() {
    for f in Func::ALL {
        let name = if f == Func::Abs { "Abs" } else { f.name() };
        // Inside every domain: acosh needs x >= 1, the inverse sines and atanh |x| < 1.
        let x = if f == Func::Acosh { 1.7 } else { 0.3 };
        assert_eq!(value(&format!("{name}({X})"), x, 0.0), f.apply(x), "{name}");
    }
    assert_eq!(value(&format!("sqrt({X})"), 2.0, 0.0), 2f64.sqrt());
    assert_eq!(
        value(&format!("Pow({X}, Rational(1, 2))"), 2.0, 0.0),
        2f64.sqrt()
    );
    // log(x, b) is log(x) * log(b)^-1, as SymPy itself rewrites it.
    assert_eq!(
        value(&format!("log({X}, Integer(2))"), 8.0, 0.0),
        8f64.ln() * (1.0 / 2f64.ln())
    );
    assert_eq!(value(&format!("sign({X})"), -0.0, 0.0), 0.0);
    assert_eq!(value(&format!("sign({X})"), -2.0, 0.0), -1.0);
}

#[test]
fn binary_and_n_ary_functions() {
    // atan2(y, x): the angle of the point (x, y).
    assert_eq!(
        value(&format!("atan2({Y}, {X})"), -1.0, 1.0),
        3.0 * std::f64::consts::FRAC_PI_4
    );
    let min3 = format!("Min(Integer(1), {X}, {Y})");
    let max3 = format!("Max(Integer(1), {X}, {Y})");
    assert_eq!(value(&min3, 2.0, 3.0), 1.0);
    assert_eq!(value(&min3, -2.0, 3.0), -2.0);
    assert_eq!(value(&min3, 2.0, -3.0), -3.0);
    assert_eq!(value(&max3, 2.0, 3.0), 3.0);
    assert_eq!(value(&max3, -2.0, -3.0), 1.0);
    assert_eq!(value(&format!("Max({X})"), 5.0, 0.0), 5.0);
}

#[test]
fn heaviside_defaults_to_one_half_at_zero() {
    let h = format!("Heaviside({X})");
    let h1 = format!("Heaviside({X}, Integer(1))");
    assert_eq!([-1.0, 0.0, 2.0].map(|x| value(&h, x, 0.0)), [0.0, 0.5, 1.0]);
    assert_eq!(
        [-1.0, 0.0, 2.0].map(|x| value(&h1, x, 0.0)),
        [0.0, 1.0, 1.0]
    );
}

#[test]
fn piecewise_takes_the_first_true_branch() {
    // x if x < 1, y if x >= 2, else 0.
    let pw = format!(
        "Piecewise(ExprCondPair({X}, StrictLessThan({X}, Integer(1))), \
         ExprCondPair({Y}, GreaterThan({X}, Integer(2))), ExprCondPair(Integer(0), true))"
    );
    assert_eq!(
        [0.5, 1.0, 1.5, 2.0, 3.0].map(|x| value(&pw, x, 7.0)),
        [0.5, 0.0, 0.0, 7.0, 7.0]
    );
    // <= and >, a false branch (dropped) and branches after `true` (unreachable).
    let pw = format!(
        "Piecewise(ExprCondPair(Integer(5), false), ExprCondPair({X}, LessThan({X}, Integer(1))), \
         ExprCondPair({Y}, StrictGreaterThan({Y}, {X})), ExprCondPair(Integer(-1), BooleanTrue), \
         ExprCondPair(Integer(9), true))"
    );
    assert_eq!(value(&pw, 1.0, 0.0), 1.0);
    assert_eq!(value(&pw, 2.0, 3.0), 3.0);
    assert_eq!(value(&pw, 2.0, 1.0), -1.0);
    // Without a `true` branch the value where no condition holds is NaN.
    let partial = format!("Piecewise(ExprCondPair({X}, StrictLessThan({X}, Integer(1))))");
    assert_eq!(value(&partial, 0.5, 0.0), 0.5);
    assert!(value(&partial, 2.0, 0.0).is_nan());
}

#[test]
fn symbols_and_functions_ignore_assumptions() {
    let a = Arena::new();
    assert_eq!(
        parse(&a, "Symbol('x', real=True, positive=True)"),
        a.symbol("x")
    );
    assert_eq!(parse(&a, "Symbol('x')"), a.symbol("x"));
    assert_eq!(parse(&a, "Symbol('t', real=True)"), a.time());
    assert_eq!(parse(&a, "Function('q1')(Symbol('t'))"), a.dynamic("q1"));
    assert_eq!(
        parse(&a, "Function('q1', real=True)(Symbol('t'))"),
        a.dynamic("q1")
    );
    // Quotes and escapes as Python's repr writes them, and non-ASCII names.
    assert_eq!(parse(&a, r#"Symbol("x'")"#), a.symbol("x'"));
    assert_eq!(parse(&a, r"Symbol('a\'b\\c')"), a.symbol("a'b\\c"));
    assert_eq!(parse(&a, "Symbol('θ₁')"), a.symbol("θ₁"));
    // Whitespace anywhere between tokens.
    assert_eq!(
        parse(&a, " Add ( Symbol( 'x' ) ,\n Integer( 1 ) ) "),
        a.add(a.symbol("x"), a.int(1))
    );
    // The time symbol has another name in this call.
    assert_eq!(parse_expr(&a, "Symbol('tau')", "tau").unwrap(), a.time());
}

#[test]
fn arithmetic_nodes_build_canonical_sums_and_products() {
    let a = Arena::new();
    let (x, y) = (a.symbol("x"), a.symbol("y"));
    let e = parse(
        &a,
        &format!("Add(Mul(Integer(-1), {X}), Pow({Y}, Integer(-1)), Integer(2))"),
    );
    assert_eq!(e, a.sum([a.neg(x), a.recip(y), a.int(2)]));
    assert_eq!(parse(&a, &format!("-{X}")), a.neg(x));
    assert_eq!(parse(&a, &format!("Mul({X}, {X})")), a.powi(x, 2));
    assert_eq!(
        value(&format!("Add({X}, Mul(Rational(1, 2), {Y}))"), 1.0, 3.0),
        2.5
    );
}

#[test]
fn derivative_forms() {
    let a = Arena::new();
    let q = "Function('q')(Symbol('t'))";
    for (text, order) in [
        (
            format!("Derivative({q}, Tuple(Symbol('t'), Integer(1)))"),
            1,
        ),
        (
            format!("Derivative({q}, Tuple(Symbol('t'), Integer(2)))"),
            2,
        ),
        (format!("Derivative({q}, (Symbol('t'), Integer(3)))"), 3),
        (format!("Derivative({q}, (Symbol('t'), 2))"), 2),
        (format!("Derivative({q}, Symbol('t'))"), 1),
        (format!("Derivative({q}, Symbol('t'), Symbol('t'))"), 2),
    ] {
        assert_eq!(parse(&a, &text), a.dynamic_derivative("q", order), "{text}");
    }
    // Of a compound expression: the total time derivative.
    let e = parse(
        &a,
        &format!("Derivative(Pow({q}, Integer(2)), Tuple(Symbol('t'), Integer(1)))"),
    );
    assert_eq!(e, a.dt(a.powi(a.dynamic("q"), 2)));
    assert!(matches!(
        parse_expr(&a, &format!("Derivative({q}, Symbol('x'))"), "t"),
        Err(ImportError::InvalidNode { node, .. }) if node == "Derivative"
    ));
}

#[test]
fn non_expressions_at_the_top_are_rejected() {
    let a = Arena::new();
    for bad in [
        "true",
        "'text'",
        "Integer",
        "Function('q')",
        "Tuple(Integer(1))",
        "3",
    ] {
        assert!(parse_expr(&a, bad, "t").is_err(), "{bad}");
    }
}
