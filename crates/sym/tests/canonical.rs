//! Canonical forms, hash-consing and printing.

use sinew_sym::{Arena, Cmp, Node, SymError};

#[test]
fn same_build_same_id() {
    let a = Arena::new();
    let build = || {
        let (x, y) = (a.symbol("x"), a.dynamic("y"));
        a.add(a.mul(a.sin(x), y), a.powi(x, 3))
    };
    let (e1, n1) = (build(), a.len());
    let e2 = build();
    assert_eq!(e1, e2);
    assert_eq!(a.len(), n1, "rebuilding must not create nodes");
}

#[test]
fn sums_and_products_are_order_independent_and_flat() {
    let a = Arena::new();
    let (x, y, z) = (a.symbol("x"), a.symbol("y"), a.symbol("z"));
    assert_eq!(a.add(a.add(x, y), z), a.add(z, a.add(y, x)));
    assert_eq!(a.mul(a.mul(x, y), z), a.mul(z, a.mul(y, x)));
    assert!(matches!(a.node(a.add(a.add(x, y), z)), Node::Add(xs) if xs.len() == 3));
}

#[test]
fn like_terms_and_powers_collect() {
    let a = Arena::new();
    let x = a.symbol("x");
    let two_x = a.mul(a.int(2), x);
    let three_x = a.mul(a.int(3), x);
    assert_eq!(a.add(two_x, three_x), a.mul(a.int(5), x));
    assert_eq!(a.mul(x, x), a.powi(x, 2));
    assert_eq!(a.mul(a.powi(x, 2), a.powi(x, -2)), a.int(1));
    assert_eq!(a.sub(x, x), a.int(0));
    assert_eq!(a.pow(a.powi(x, 2), a.int(3)), a.powi(x, 6));
    // Real symbols: √(x²) = |x|, (x²)^(-1/2) = 1/|x|, (x⁶)^(1/2) = |x|³, (x⁴)^(1/2) = x²,
    // but (x²)^(1/4) stays.
    let abs_x = a.abs(x);
    let half = a.rational(1, 2).unwrap();
    assert_eq!(a.sqrt(a.powi(x, 2)), abs_x);
    assert_eq!(
        a.pow(a.powi(x, 2), a.rational(-1, 2).unwrap()),
        a.powi(abs_x, -1)
    );
    assert_eq!(a.pow(a.powi(x, 6), half), a.powi(abs_x, 3));
    assert_eq!(a.pow(a.powi(x, 4), half), a.powi(x, 2));
    assert!(matches!(
        a.node(a.pow(a.powi(x, 2), a.rational(1, 4).unwrap())),
        Node::Pow(..)
    ));
    // (x*y)^2 -> x^2*y^2
    let y = a.symbol("y");
    assert_eq!(a.powi(a.mul(x, y), 2), a.mul(a.powi(x, 2), a.powi(y, 2)));
    // x^a * x^b -> x^(a+b) for symbolic exponents
    let (p, q) = (a.symbol("p"), a.symbol("q"));
    assert_eq!(a.mul(a.pow(x, p), a.pow(x, q)), a.pow(x, a.add(p, q)));
}

#[test]
fn identities() {
    let a = Arena::new();
    let x = a.symbol("x");
    let (zero, one) = (a.int(0), a.int(1));
    assert_eq!(a.add(x, zero), x);
    assert_eq!(a.mul(x, one), x);
    assert_eq!(a.mul(x, zero), zero);
    assert_eq!(a.pow(x, zero), one);
    assert_eq!(a.pow(x, one), x);
    assert_eq!(a.neg(a.neg(x)), x);
    assert_eq!(a.pow(one, x), one);
    assert_eq!(a.div(x, x), one);
}

#[test]
fn exact_rational_folding() {
    let a = Arena::new();
    let third = a.rational(1, 3).unwrap();
    let sixth = a.rational(1, 6).unwrap();
    assert_eq!(a.add(third, sixth), a.rational(1, 2).unwrap());
    assert_eq!(
        a.powi(a.rational(2, 3).unwrap(), -2),
        a.rational(9, 4).unwrap()
    );
    assert_eq!(a.rational(3, 0), Err(SymError::ZeroDenominator { num: 3 }));
    // sqrt(2) stays symbolic, 4^(1/2) too (no integer roots are folded), floats fold.
    assert!(matches!(a.node(a.sqrt(a.int(2))), Node::Pow(..)));
    assert_eq!(a.sqrt(a.float(2.0)), a.float(2f64.sqrt()));
}

#[test]
fn functions_fold_at_exact_zero_and_floats() {
    let a = Arena::new();
    let (zero, one) = (a.int(0), a.int(1));
    assert_eq!(a.sin(zero), zero);
    assert_eq!(a.cos(zero), one);
    assert_eq!(a.exp(zero), one);
    assert_eq!(a.log(one), zero);
    assert_eq!(a.abs(a.int(-3)), a.int(3));
    assert_eq!(a.sign(a.rational(-1, 2).unwrap()), a.int(-1));
    assert_eq!(a.sin(a.float(0.5)), a.float(0.5f64.sin()));
    let x = a.symbol("x");
    assert_eq!(a.abs(a.abs(x)), a.abs(x));
    assert_eq!(a.min(x, x), x);
    assert_eq!(a.max(a.int(2), a.int(5)), a.int(5));
    let y = a.symbol("y");
    assert_eq!(a.select(Cmp::Lt, x, y, one, one), one);
    assert_eq!(a.select(Cmp::Lt, a.int(1), a.int(2), x, y), x);
}

#[test]
fn printing_is_sympy_like() {
    let a = Arena::new();
    let (x, y) = (a.symbol("x"), a.symbol("y"));
    let q = a.dynamic("q1");
    let s = |e| a.display(e).to_string();
    assert_eq!(s(a.sub(x, y)), "x - y");
    assert_eq!(s(a.div(x, y)), "x/y");
    assert_eq!(s(a.mul(a.rational(1, 3).unwrap(), x)), "(1/3)*x");
    assert_eq!(s(a.powi(a.add(x, y), 2)), "(x + y)**2");
    assert_eq!(s(a.sqrt(x)), "sqrt(x)");
    assert_eq!(
        s(a.mul(a.cos(q), a.dt(q))),
        "cos(q1(t))*Derivative(q1(t), t)"
    );
    assert_eq!(s(a.neg(x)), "-x");
}

#[test]
fn metrics_count_tree_and_dag() {
    let a = Arena::new();
    let x = a.symbol("x");
    // e_{k+1} = sin(e_k) + e_k*e_k*... builds a DAG whose tree doubles each level.
    let mut e = x;
    for _ in 0..40 {
        e = a.add(a.sin(e), a.cos(e));
    }
    let m = a.metrics(&[e]);
    assert_eq!(m.dag_nodes, 1 + 3 * 40);
    assert_eq!(m.dag_ops, 3 * 40);
    // tree ops: T(k+1) = 3 + 2 T(k), T(0) = 0 -> T(k) = 3 (2^k - 1)
    assert_eq!(m.tree_ops, 3 * ((1u64 << 40) - 1));
}

/// The Pythagorean identity in sums: equal coefficients cancel to the common rest, nested pairs
/// (an inertia expressed across two rotations) collapse completely, unequal ones keep one `sin²`.
#[test]
fn sums_apply_the_pythagorean_identity() {
    let a = Arena::new();
    let (x, y, m, l) = (a.dynamic("x"), a.dynamic("y"), a.symbol("m"), a.symbol("l"));
    let s2 = |v| a.powi(a.sin(v), 2);
    let c2 = |v| a.powi(a.cos(v), 2);
    let ml2 = a.mul(m, a.powi(l, 2));
    // m·l²·sin²x + m·l²·cos²x = m·l²
    assert_eq!(a.add(a.mul(ml2, s2(x)), a.mul(ml2, c2(x))), ml2);
    // (1/12)m l² (cos²y + sin²y cos²x + sin²y sin²x) + (1/4) m l² = (1/3) m l²
    let twelfth = a.rational(1, 12).unwrap();
    let inner = a.sum([c2(y), a.mul(s2(y), c2(x)), a.mul(s2(y), s2(x))]);
    let expanded = a.sum([
        a.mul(a.mul(twelfth, ml2), c2(y)),
        a.mul(a.mul(twelfth, ml2), a.mul(s2(y), c2(x))),
        a.mul(a.mul(twelfth, ml2), a.mul(s2(y), s2(x))),
        a.mul(a.rational(1, 4).unwrap(), ml2),
    ]);
    assert_eq!(expanded, a.mul(a.rational(1, 3).unwrap(), ml2));
    assert_eq!(inner, a.int(1));
    // 2 sin²x + 3 cos²x = 3 − sin²x
    let mixed = a.add(a.mul(a.int(2), s2(x)), a.mul(a.int(3), c2(x)));
    assert_eq!(mixed, a.sub(a.int(3), s2(x)));
    // a lone sin² or cos² term, or a pair with different rests, is left alone
    assert!(matches!(a.node(a.add(s2(x), c2(y))), Node::Add(xs) if xs.len() == 2));
    assert!(matches!(a.node(a.add(a.mul(m, s2(x)), c2(x))), Node::Add(xs) if xs.len() == 2));
}
