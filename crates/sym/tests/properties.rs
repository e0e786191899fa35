//! Property tests on random expressions: canonical forms keep values, derivatives agree with finite
//! differences, substitution commutes with evaluation, hash-consing dedups.
//!
//! Expressions are generated as recipes (plain trees) that are evaluated directly in f64 and built
//! into the arena. Function arguments are wrapped so they stay inside the function's domain and away
//! from poles (`log(1 + a²)`, `asin(tanh(a)/2)`, `a / (1 + b²)`, …), so values are finite and smooth
//! and a finite difference is meaningful.

use proptest::prelude::*;
use sinew_sym::{Arena, Cmp, Expr, Func, Func2, FxHashMap};

const NVARS: usize = 3;

#[derive(Debug, Clone)]
enum Recipe {
    Var(usize),
    Int(i64),
    Float(f64),
    Add(Box<Recipe>, Box<Recipe>),
    Sub(Box<Recipe>, Box<Recipe>),
    Mul(Box<Recipe>, Box<Recipe>),
    /// a / (1 + b²)
    Div(Box<Recipe>, Box<Recipe>),
    /// (1 + a²)^n or a^n for n ≥ 0
    PowI(Box<Recipe>, i64),
    /// (1 + a²)^(p/q)
    PowQ(Box<Recipe>, i64, i64),
    Func(Func, Box<Recipe>),
    Atan2(Box<Recipe>, Box<Recipe>),
    /// min/max and select on two variables (exact inputs, so branches agree between evaluators).
    MinMax(bool, usize, usize),
    Select(usize, usize, Box<Recipe>, Box<Recipe>),
}

fn recipe(smooth: bool) -> impl Strategy<Value = Recipe> {
    let leaf = prop_oneof![
        (0..NVARS).prop_map(Recipe::Var),
        (-3i64..=3).prop_map(Recipe::Int),
        (-2.0f64..2.0).prop_map(Recipe::Float),
    ];
    leaf.prop_recursive(4, 24, 2, move |inner| {
        let funcs: Vec<Func> = Func::ALL
            .iter()
            .copied()
            .filter(|f| !smooth || !matches!(f, Func::Abs | Func::Sign))
            .collect();
        let b = |r: Recipe| Box::new(r);
        let mut options: Vec<BoxedStrategy<Recipe>> = vec![
            (inner.clone(), inner.clone())
                .prop_map(move |(x, y)| Recipe::Add(b(x), b(y)))
                .boxed(),
            (inner.clone(), inner.clone())
                .prop_map(move |(x, y)| Recipe::Sub(b(x), b(y)))
                .boxed(),
            (inner.clone(), inner.clone())
                .prop_map(move |(x, y)| Recipe::Mul(b(x), b(y)))
                .boxed(),
            (inner.clone(), inner.clone())
                .prop_map(move |(x, y)| Recipe::Div(b(x), b(y)))
                .boxed(),
            (inner.clone(), -3i64..=4)
                .prop_map(move |(x, n)| Recipe::PowI(b(x), n))
                .boxed(),
            (inner.clone(), -3i64..=3, 2i64..=3)
                .prop_map(move |(x, p, q)| Recipe::PowQ(b(x), p, q))
                .boxed(),
            (proptest::sample::select(funcs), inner.clone())
                .prop_map(move |(f, x)| Recipe::Func(f, b(x)))
                .boxed(),
            (inner.clone(), inner.clone())
                .prop_map(move |(x, y)| Recipe::Atan2(b(x), b(y)))
                .boxed(),
        ];
        if !smooth {
            options.push(
                (any::<bool>(), 0..NVARS, 0..NVARS)
                    .prop_map(|(m, i, j)| Recipe::MinMax(m, i, j))
                    .boxed(),
            );
            options.push(
                (0..NVARS, 0..NVARS, inner.clone(), inner)
                    .prop_map(move |(i, j, x, y)| Recipe::Select(i, j, b(x), b(y)))
                    .boxed(),
            );
        }
        proptest::strategy::Union::new(options)
    })
}

/// The argument transform that keeps `f` in its domain.
fn guard(f: Func, a: f64) -> f64 {
    match f {
        Func::Log => 1.0 + a * a,
        Func::Asin | Func::Acos | Func::Atanh => a.tanh() / 2.0,
        Func::Acosh => 2.0 + a * a,
        Func::Exp | Func::Sinh | Func::Cosh | Func::Tan => a.tanh(),
        _ => a,
    }
}

fn guard_expr(ar: &Arena, f: Func, a: Expr) -> Expr {
    let one = ar.int(1);
    match f {
        Func::Log => ar.add(one, ar.powi(a, 2)),
        Func::Asin | Func::Acos | Func::Atanh => ar.div(ar.tanh(a), ar.int(2)),
        Func::Acosh => ar.add(ar.int(2), ar.powi(a, 2)),
        Func::Exp | Func::Sinh | Func::Cosh | Func::Tan => ar.tanh(a),
        _ => a,
    }
}

/// Direct f64 evaluation, plus a magnitude bound (the same tree with every value replaced by its
/// absolute value and every operation by its absolute counterpart) that scales the rounding error.
fn direct(r: &Recipe, x: &[f64; NVARS]) -> (f64, f64) {
    match r {
        Recipe::Var(i) => (x[*i], x[*i].abs()),
        Recipe::Int(n) => (*n as f64, n.abs() as f64),
        Recipe::Float(v) => (*v, v.abs()),
        Recipe::Add(a, b) => {
            let ((va, ma), (vb, mb)) = (direct(a, x), direct(b, x));
            (va + vb, ma + mb)
        }
        Recipe::Sub(a, b) => {
            let ((va, ma), (vb, mb)) = (direct(a, x), direct(b, x));
            (va - vb, ma + mb)
        }
        Recipe::Mul(a, b) => {
            let ((va, ma), (vb, mb)) = (direct(a, x), direct(b, x));
            (va * vb, ma * mb)
        }
        Recipe::Div(a, b) => {
            let ((va, ma), (vb, mb)) = (direct(a, x), direct(b, x));
            (va / (1.0 + vb * vb), ma * (1.0 + mb * mb))
        }
        Recipe::PowI(a, n) => {
            let (va, ma) = direct(a, x);
            if *n >= 0 {
                (va.powi(*n as i32), ma.powi(*n as i32))
            } else {
                let base = 1.0 + va * va;
                (
                    base.powi(*n as i32),
                    (1.0 + ma * ma).powi(n.unsigned_abs() as i32),
                )
            }
        }
        Recipe::PowQ(a, p, q) => {
            let (va, ma) = direct(a, x);
            let base = 1.0 + va * va;
            let e = *p as f64 / *q as f64;
            let v = if (*p, *q) == (1, 2) {
                base.sqrt()
            } else if (*p, *q) == (-1, 2) {
                1.0 / base.sqrt()
            } else {
                base.powf(e)
            };
            (v, (1.0 + ma * ma).powf(e.abs()).max(1.0))
        }
        Recipe::Func(f, a) => {
            let (va, ma) = direct(a, x);
            let v = f.apply(guard(*f, va));
            // Function values are bounded by construction except cosh/exp of tanh (≤ e) and
            // acosh/log of 2 + a² (~log), so the magnitude of the argument bounds the error growth.
            (v, v.abs().max(1.0) * (1.0 + ma))
        }
        Recipe::Atan2(a, b) => {
            let ((va, ma), (vb, mb)) = (direct(a, x), direct(b, x));
            // atan2 jumps by 2π across y = 0 for x < 0 and depends on the direction at the origin:
            // where y is within its rounding of 0 there, the sign of a zero decides (0·x folds to +0
            // in the canonical form, IEEE gives -0 for 0·(negative)), so the value is not
            // determined by the tolerance argument: infinite magnitude, and the cases skip it.
            let tiny = |v: f64, m: f64| v.abs() <= 1e-11 * (1.0 + m);
            let on_cut = tiny(va, ma) && (vb < 0.0 || tiny(vb, mb));
            let mag = if on_cut {
                f64::INFINITY
            } else {
                4.0 * (1.0 + ma + mb)
            };
            (va.atan2(vb), mag)
        }
        Recipe::MinMax(m, i, j) => {
            let f = if *m { Func2::Min } else { Func2::Max };
            let v = f.apply(x[*i], x[*j]);
            (v, v.abs())
        }
        Recipe::Select(i, j, a, b) => {
            if x[*i] < x[*j] {
                direct(a, x)
            } else {
                direct(b, x)
            }
        }
    }
}

fn build(ar: &Arena, r: &Recipe, vars: &[Expr; NVARS]) -> Expr {
    let one = ar.int(1);
    match r {
        Recipe::Var(i) => vars[*i],
        Recipe::Int(n) => ar.int(*n),
        Recipe::Float(v) => ar.float(*v),
        Recipe::Add(a, b) => ar.add(build(ar, a, vars), build(ar, b, vars)),
        Recipe::Sub(a, b) => ar.sub(build(ar, a, vars), build(ar, b, vars)),
        Recipe::Mul(a, b) => ar.mul(build(ar, a, vars), build(ar, b, vars)),
        Recipe::Div(a, b) => {
            let den = ar.add(one, ar.powi(build(ar, b, vars), 2));
            ar.div(build(ar, a, vars), den)
        }
        Recipe::PowI(a, n) => {
            let base = build(ar, a, vars);
            if *n >= 0 {
                ar.powi(base, *n)
            } else {
                ar.powi(ar.add(one, ar.powi(base, 2)), *n)
            }
        }
        Recipe::PowQ(a, p, q) => {
            let base = ar.add(one, ar.powi(build(ar, a, vars), 2));
            ar.pow(base, ar.rational(*p, *q).unwrap())
        }
        Recipe::Func(f, a) => {
            let arg = guard_expr(ar, *f, build(ar, a, vars));
            ar.func(*f, arg)
        }
        Recipe::Atan2(a, b) => ar.atan2(build(ar, a, vars), build(ar, b, vars)),
        Recipe::MinMax(m, i, j) => {
            if *m {
                ar.min(vars[*i], vars[*j])
            } else {
                ar.max(vars[*i], vars[*j])
            }
        }
        Recipe::Select(i, j, a, b) => {
            let (ta, tb) = (build(ar, a, vars), build(ar, b, vars));
            ar.select(Cmp::Lt, vars[*i], vars[*j], ta, tb)
        }
    }
}

fn setup() -> (Arena, [Expr; NVARS]) {
    let ar = Arena::new();
    let vars = [ar.symbol("x"), ar.dynamic("q"), ar.time()];
    (ar, vars)
}

fn eval_at(ar: &Arena, e: Expr, vars: &[Expr; NVARS], x: &[f64; NVARS]) -> f64 {
    ar.eval_many(&[e], |a| vars.iter().position(|&v| v == a).map(|i| x[i]))
        .unwrap()[0]
}

fn point() -> impl Strategy<Value = [f64; NVARS]> {
    [-1.5f64..1.5, -1.5f64..1.5, -1.5f64..1.5]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Canonicalisation (reordering, collecting, folding) preserves the value. The tolerance is
    /// 1e-11 relative to the magnitude bound: reassociation changes each rounding by ≤ 1 ulp per
    /// operation, and ≤ 24 nodes give a few dozen operations with error growth bounded by the
    /// magnitude tree.
    #[test]
    fn canonical_forms_preserve_value(r in recipe(false), x in point()) {
        let (ar, vars) = setup();
        let e = build(&ar, &r, &vars);
        let (want, mag) = direct(&r, &x);
        let got = eval_at(&ar, e, &vars, &x);
        prop_assume!(want.is_finite() && mag.is_finite() && mag < 1e12);
        prop_assert!((got - want).abs() <= 1e-11 * (1.0 + mag), "got {got}, want {want}, mag {mag}: {}", ar.display(e));
    }

    /// Building the same recipe twice gives the same id and no new nodes.
    #[test]
    fn hash_consing_dedups(r in recipe(false)) {
        let (ar, vars) = setup();
        let e1 = build(&ar, &r, &vars);
        let n = ar.len();
        let e2 = build(&ar, &r, &vars);
        prop_assert_eq!(e1, e2);
        prop_assert_eq!(ar.len(), n);
    }

    /// ∂e/∂v against central differences of the interpreter, Richardson-extrapolated from steps
    /// h = 1e-5 and h/2 (truncation O(h⁴ f⁽⁵⁾)). The rounding error is O(ε·|f|/h) ≈ 1e-11·|f|, so
    /// 1e-6 relative to (1 + |f| + |f'|) covers it; where the curvature is large (atan2 near the
    /// origin, 1/x near 0) the truncation error is not small, and the difference of the two
    /// central differences, which estimates it, is added to the tolerance.
    #[test]
    fn derivatives_match_finite_differences(r in recipe(true), x in point(), k in 0..NVARS) {
        let (ar, vars) = setup();
        let e = build(&ar, &r, &vars);
        let de = ar.diff(e, vars[k]).unwrap();
        let central = |h: f64| {
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            (eval_at(&ar, e, &vars, &xp) - eval_at(&ar, e, &vars, &xm)) / (2.0 * h)
        };
        let (fd1, fd2) = (central(1e-5), central(0.5e-5));
        let fd = (4.0 * fd2 - fd1) / 3.0;
        let got = eval_at(&ar, de, &vars, &x);
        let f = eval_at(&ar, e, &vars, &x);
        prop_assume!(fd.is_finite() && got.is_finite() && f.abs() < 1e6 && got.abs() < 1e6);
        let tol = 1e-6 * (1.0 + f.abs() + got.abs()) + (fd1 - fd2).abs();
        prop_assert!((got - fd).abs() <= tol, "d/d{k}: {got} vs fd {fd} ({fd1}, {fd2}): {}", ar.display(e));
    }

    /// Substituting an expression for an atom, then evaluating, equals evaluating with the atom bound
    /// to the expression's value. Same rounding argument as above, 1e-11 of the magnitude.
    #[test]
    fn substitution_commutes_with_evaluation(r in recipe(false), s in recipe(false), x in point()) {
        let (ar, vars) = setup();
        let e = build(&ar, &r, &vars);
        // replace q by s(x, q, t) evaluated with the original point
        let se = build(&ar, &s, &vars);
        let map: FxHashMap<Expr, Expr> = [(vars[1], se)].into_iter().collect();
        let sub = ar.subs(e, &map);
        let sval = eval_at(&ar, se, &vars, &x);
        let mut x2 = x;
        x2[1] = sval;
        let want = eval_at(&ar, e, &vars, &x2);
        let got = eval_at(&ar, sub, &vars, &x);
        let (_, mag) = direct(&r, &x2);
        prop_assume!(want.is_finite() && mag < 1e12);
        prop_assert!((got - want).abs() <= 1e-9 * (1.0 + mag + want.abs()), "{got} vs {want}");
    }

    /// The time derivative of an expression in q(t) and t equals ∂e/∂t + ∂e/∂q · q'.
    #[test]
    fn total_derivative_is_chain_rule(r in recipe(true), x in point(), qd in -2.0f64..2.0) {
        let (ar, vars) = setup();
        let e = build(&ar, &r, &vars);
        let dt = ar.dt(e);
        let qdot = ar.dynamic_derivative("q", 1);
        let chain = ar.add(ar.diff(e, vars[2]).unwrap(), ar.mul(ar.diff(e, vars[1]).unwrap(), qdot));
        let val = |e| ar.eval_many(&[e], |a| if a == qdot { Some(qd) } else { vars.iter().position(|&v| v == a).map(|i| x[i]) }).unwrap()[0];
        let (a, b) = (val(dt), val(chain));
        prop_assume!(a.is_finite() && b.is_finite());
        prop_assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()), "{a} vs {b}");
    }
}
