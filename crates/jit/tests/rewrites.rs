//! Each rewrite checked on the printed IR and the operation counts.

use sinew_jit::{Ir, JitError, KernelSpec, LowerOptions};
use sinew_sym::{Arena, Expr};

fn lower(a: &Arena, inputs: &[Expr], params: &[Expr], outs: &[Expr]) -> Ir {
    let spec = KernelSpec::new("k")
        .input("x", inputs.iter().copied())
        .params("p", params.iter().copied())
        .output("y", outs.iter().copied());
    Ir::lower_with(a, &spec, &uncontracted()).unwrap()
}

/// The default options without contraction into `fma` (tested on its own below), so that each
/// other rewrite shows in the printed IR as itself.
fn uncontracted() -> LowerOptions {
    LowerOptions {
        contract: false,
        ..LowerOptions::default()
    }
}

fn count(ir: &Ir, name: &str) -> usize {
    ir.op_counts().by_name(name)
}

#[test]
fn integer_powers_become_multiplication_chains() {
    let a = Arena::new();
    let x = a.symbol("x");
    let ir = lower(&a, &[x], &[], &[a.powi(x, 5)]);
    // x^5 = x * (x^2)^2: three multiplications, no call.
    assert_eq!(count(&ir, "fmul"), 3, "{ir}");
    assert_eq!(ir.op_counts().calls(), 0);
    let text = ir.main().to_string();
    assert!(text.contains("v1 = fmul v0, v0"), "{text}");
    assert!(text.contains("v2 = fmul v1, v1"), "{text}");
    assert!(text.contains("v3 = fmul v0, v2"), "{text}");

    let ir = lower(&a, &[x], &[], &[a.powi(x, -3)]);
    assert_eq!((count(&ir, "fmul"), count(&ir, "fdiv")), (2, 1), "{ir}");
    let ir = lower(&a, &[x], &[], &[a.powi(x, -1)]);
    assert_eq!((count(&ir, "fmul"), count(&ir, "fdiv")), (0, 1), "{ir}");
    let ir = lower(&a, &[x], &[], &[a.powi(x, 16)]);
    assert_eq!(count(&ir, "fmul"), 4, "{ir}");
}

#[test]
fn half_powers_become_square_roots() {
    let a = Arena::new();
    let x = a.symbol("x");
    let ir = lower(&a, &[x], &[], &[a.sqrt(x)]);
    assert_eq!(
        (count(&ir, "sqrt"), ir.op_counts().operations()),
        (1, 1),
        "{ir}"
    );
    let inv = a.pow(x, a.rational(-1, 2).unwrap());
    let ir = lower(&a, &[x], &[], &[inv]);
    assert_eq!((count(&ir, "sqrt"), count(&ir, "fdiv")), (1, 1), "{ir}");
    let ir = lower(&a, &[x], &[], &[a.pow(x, a.rational(3, 2).unwrap())]);
    assert_eq!(count(&ir, "pow"), 1, "{ir}");
}

#[test]
fn integral_float_exponents_are_integers_up_to_four() {
    let a = Arena::new();
    let x = a.symbol("x");
    let ir = lower(&a, &[x], &[], &[a.pow(x, a.float(3.0))]);
    assert_eq!((count(&ir, "fmul"), count(&ir, "pow")), (2, 0), "{ir}");
    let ir = lower(&a, &[x], &[], &[a.pow(x, a.float(-2.0))]);
    assert_eq!((count(&ir, "fmul"), count(&ir, "fdiv")), (1, 1), "{ir}");
    let ir = lower(&a, &[x], &[], &[a.pow(x, a.float(7.0))]);
    assert_eq!(count(&ir, "pow"), 1, "{ir}");
    let ir = lower(&a, &[x], &[], &[a.pow(x, a.float(2.5))]);
    assert_eq!(count(&ir, "pow"), 1, "{ir}");
}

#[test]
fn sin_and_cos_of_one_argument_share_a_sincos() {
    let a = Arena::new();
    let (x, y) = (a.symbol("x"), a.symbol("y"));
    let s = a.add(x, y);
    let ir = lower(&a, &[x, y], &[], &[a.mul(a.sin(s), a.cos(s)), a.cos(s)]);
    let c = ir.op_counts();
    assert_eq!(
        (c.by_name("sincos"), c.by_name("sin"), c.by_name("cos")),
        (1, 0, 0),
        "{ir}"
    );
    assert!(
        ir.main().to_string().contains("v3, v4 = call sincos v2"),
        "{ir}"
    );
    // A lone sin stays a sin.
    let ir = lower(&a, &[x, y], &[], &[a.sin(s), a.cos(x)]);
    let c = ir.op_counts();
    assert_eq!(
        (c.by_name("sincos"), c.by_name("sin"), c.by_name("cos")),
        (0, 1, 1),
        "{ir}"
    );
}

#[test]
fn negations_fold_into_subtractions() {
    let a = Arena::new();
    let (x, y, z) = (a.symbol("x"), a.symbol("y"), a.symbol("z"));
    // x - y: one fsub, no fneg, no multiplication by -1.
    let ir = lower(&a, &[x, y], &[], &[a.sub(x, y)]);
    assert_eq!(ir.op_counts().operations(), 1, "{ir}");
    assert_eq!(count(&ir, "fsub"), 1, "{ir}");
    // -x alone: one fneg.
    let ir = lower(&a, &[x], &[], &[a.neg(x)]);
    assert_eq!(
        (count(&ir, "fneg"), ir.op_counts().operations()),
        (1, 1),
        "{ir}"
    );
    // x - 2*y*z: fsub of the positive product.
    let e = a.sub(x, a.mul(a.int(2), a.mul(y, z)));
    let ir = lower(&a, &[x, y, z], &[], &[e]);
    assert_eq!(
        (count(&ir, "fsub"), count(&ir, "fneg"), count(&ir, "fmul")),
        (1, 0, 2),
        "{ir}"
    );
    assert!(ir.main().to_string().contains("fconst 2.0"), "{ir}");
    // -x - y: cannot become -(x + y) exactly (signed zeros), stays fneg + fsub.
    let ir = lower(&a, &[x, y], &[], &[a.sub(a.neg(x), y)]);
    assert_eq!((count(&ir, "fneg"), count(&ir, "fsub")), (1, 1), "{ir}");
    // -(2*x) alone: the sign folds into the constant.
    let ir = lower(&a, &[x], &[], &[a.mul(a.int(-2), x)]);
    assert_eq!((count(&ir, "fneg"), count(&ir, "fmul")), (0, 1), "{ir}");
    assert!(ir.main().to_string().contains("fconst -2.0"), "{ir}");
}

#[test]
fn n_ary_sums_and_products_become_binary_chains() {
    let a = Arena::new();
    let xs: Vec<Expr> = (0..5).map(|i| a.symbol(&format!("x{i}"))).collect();
    let ir = lower(
        &a,
        &xs,
        &[],
        &[a.sum(xs.iter().copied()), a.product(xs.iter().copied())],
    );
    assert_eq!((count(&ir, "fadd"), count(&ir, "fmul")), (4, 4), "{ir}");
}

#[test]
fn shared_values_are_computed_once() {
    let a = Arena::new();
    let (x, y) = (a.symbol("x"), a.symbol("y"));
    let s = a.sin(a.mul(x, y));
    let ir = lower(&a, &[x, y], &[], &[a.add(s, x), a.mul(s, y), s]);
    assert_eq!((count(&ir, "sin"), count(&ir, "fmul")), (1, 2), "{ir}");
    // Commuted operands are one value: (x*y) appears once even if built in both orders.
    assert_eq!(count(&ir, "load"), 2);
}

#[test]
fn constants_fold_and_pool() {
    let a = Arena::new();
    let x = a.symbol("x");
    // sin(1)*x + sqrt(2)*x + 3*x: sin(1) and sqrt(2) fold; each constant appears once.
    let e = a.sum([
        a.mul(a.sin(a.int(1)), x),
        a.mul(a.sqrt(a.int(2)), x),
        a.mul(a.int(3), x),
    ]);
    let ir = lower(&a, &[x], &[], &[e, a.mul(a.int(3), a.sin(x))]);
    assert_eq!(ir.op_counts().calls(), 1, "{ir}"); // only sin(x)
    assert_eq!(count(&ir, "sqrt"), 0, "{ir}");
    assert_eq!(count(&ir, "fconst"), 3, "{ir}");
    let text = ir.main().to_string();
    assert!(text.contains(&format!("fconst {:?}", 1f64.sin())), "{text}");
}

#[test]
fn dead_values_are_removed() {
    let a = Arena::new();
    let (x, y) = (a.symbol("x"), a.symbol("y"));
    let ir = lower(&a, &[x, y], &[], &[a.mul(x, x)]);
    assert_eq!(count(&ir, "load"), 1, "{ir}");
    assert!(!ir.main().to_string().contains("x[1]"));
}

#[test]
fn parameter_only_values_land_in_the_prelude() {
    let a = Arena::new();
    let (x, m, l, g) = (a.symbol("x"), a.symbol("m"), a.symbol("l"), a.symbol("g"));
    // (m*g*l + sin(l)) * x + m: the bracket is parameter-only; m itself is a plain load.
    let k = a.add(a.mul(a.mul(m, a.mul(g, l)), a.int(1)), a.sin(l));
    let e = a.add(a.mul(k, x), m);
    let ir = lower(&a, &[x], &[m, l, g], &[e]);
    let (pre, main) = (ir.prelude().op_counts(), ir.main().op_counts());
    assert_eq!(pre.by_name("sin"), 1, "{ir}");
    assert_eq!(pre.by_name("fmul"), 2, "{ir}");
    assert_eq!(main.by_name("sin"), 0, "{ir}");
    assert_eq!((main.by_name("fmul"), main.by_name("fadd")), (1, 1), "{ir}");
    assert_eq!(ir.cache_len(), 1);
    let text = ir.main().to_string();
    assert!(
        text.contains("load cache[0]") && text.contains("load p[0]"),
        "{text}"
    );

    // Without hoisting everything stays in main.
    let spec = KernelSpec::new("k")
        .input("x", [x])
        .params("p", [m, l, g])
        .output("y", [e]);
    let flat = Ir::lower_with(
        &a,
        &spec,
        &LowerOptions {
            hoist: false,
            ..LowerOptions::default()
        },
    )
    .unwrap();
    assert!(flat.prelude().insts().is_empty());
    assert_eq!(flat.cache_len(), 0);
    assert_eq!(flat.main().op_counts().by_name("sin"), 1);
}

#[test]
fn parameter_only_outputs_are_cached() {
    let a = Arena::new();
    let (x, p) = (a.symbol("x"), a.symbol("p"));
    let ir = lower(&a, &[x], &[p], &[a.sin(p), p, a.mul(x, p)]);
    assert_eq!(ir.cache_len(), 1, "{ir}");
    assert_eq!(ir.main().op_counts().calls(), 0, "{ir}");
}

#[test]
fn selects_fold_when_the_comparison_is_constant() {
    let a = Arena::new();
    let x = a.symbol("x");
    let c = a.sin(a.int(2)); // not folded by the symbolic core, folded here
    let e = a.select(sinew_sym::Cmp::Gt, c, a.int(0), x, a.neg(x));
    let ir = lower(&a, &[x], &[], &[e]);
    assert_eq!(ir.op_counts().operations(), 0, "{ir}");
}

#[test]
fn unlisted_atoms_are_an_error_naming_them() {
    let a = Arena::new();
    let (x, q) = (a.symbol("x"), a.dynamic("q"));
    let spec = KernelSpec::new("k")
        .input("x", [x])
        .output("y", [a.mul(x, q)]);
    assert_eq!(
        Ir::lower(&a, &spec),
        Err(JitError::UnboundAtom {
            name: "q(t)".into()
        })
    );
}

#[test]
fn printed_ir_reads_like_clif() {
    let a = Arena::new();
    let (q, l) = (a.dynamic("q"), a.symbol("l"));
    let e = a.sub(a.mul(l, a.sin(q)), a.mul(a.cos(q), l));
    let spec = KernelSpec::new("demo")
        .input("x", [q])
        .params("p", [l])
        .output("y", [e]);
    let ir = Ir::lower_with(&a, &spec, &uncontracted()).unwrap();
    // The schedule loads `l` after the call, so it is not live (spilled) across it.
    let expected = "\
function demo_prelude(x: f64[1], p: f64[1] const) -> (cache: f64[0]) {
}
function demo(x: f64[1], p: f64[1] const, cache: f64[0]) -> (y: f64[1]) {
    v0 = load x[0]
    v1, v2 = call sincos v0
    v3 = load p[0]
    v4 = fmul v3, v1
    v5 = fmul v3, v2
    v6 = fsub v4, v5
    store y[0], v6
}
";
    assert_eq!(ir.to_string(), expected);
    assert_eq!(
        ir.op_counts().to_string(),
        "load 2, store 1, fsub 1, fmul 2, sincos 1, cos.of 1, (operations 4)"
    );
}

#[test]
fn single_use_products_contract_into_fma() {
    let a = Arena::new();
    let [x, y, z, w] = ["x", "y", "z", "w"].map(|s| a.symbol(s));
    let contracted = |outs: &[Expr]| {
        let spec = KernelSpec::new("k")
            .input("x", [x, y, z, w])
            .output("y", outs.iter().copied());
        let options = LowerOptions {
            contract: true,
            ..LowerOptions::default()
        };
        Ir::lower_with(&a, &spec, &options).unwrap()
    };
    // x + y·z: one fma, no product left.
    let ir = contracted(&[a.add(x, a.mul(y, z))]);
    assert_eq!(
        (count(&ir, "fma"), count(&ir, "fmul"), count(&ir, "fadd")),
        (1, 0, 0),
        "{ir}"
    );
    // x − y·z = (−y)·z + x and y·z − x = y·z + (−x): the negation is an operand, not a rounding.
    let ir = contracted(&[a.sub(x, a.mul(y, z))]);
    assert_eq!(
        (count(&ir, "fma"), count(&ir, "fneg"), count(&ir, "fsub")),
        (1, 1, 0),
        "{ir}"
    );
    assert!(ir.main().to_string().contains("fneg"), "{ir}");
    // A product with a second use stays a product (fusing would compute it twice).
    let p = a.mul(y, z);
    let ir = contracted(&[a.add(x, p), a.add(w, a.mul(p, x))]);
    assert_eq!(count(&ir, "fmul"), 1, "{ir}");
    assert_eq!(count(&ir, "fma"), 1, "{ir}"); // w + p·x fuses; x + p cannot
    // The interpreter rounds once, as the hardware does: (1 + 2⁻³⁰)² − 1 keeps the 2⁻⁶⁰ term that
    // a rounded product loses.
    let e = 1.0 + 2f64.powi(-30);
    let ir = contracted(&[a.sub(a.mul(x, y), z)]);
    let mut out = [0.0];
    ir.eval(&[&[e, e, 1.0, 0.0]], &mut [&mut out]).unwrap();
    assert_eq!(out[0], 2f64.powi(-29) + 2f64.powi(-60));
    assert_eq!(
        e * e - 1.0,
        2f64.powi(-29),
        "the unfused value, for contrast"
    );
}

#[test]
fn single_use_reciprocals_fold_into_divisions() {
    let a = Arena::new();
    let [x, y, z] = ["x", "y", "z"].map(|s| a.symbol(s));
    let lowered = |contract: bool, outs: &[Expr]| {
        let spec = KernelSpec::new("k")
            .input("x", [x, y, z])
            .output("y", outs.iter().copied());
        let options = LowerOptions {
            contract,
            ..LowerOptions::default()
        };
        Ir::lower_with(&a, &spec, &options).unwrap()
    };
    // x·y⁻¹: one division x/y, no product, no constant 1.
    let q = a.mul(x, a.powi(y, -1));
    let ir = lowered(true, &[q]);
    assert_eq!((count(&ir, "fdiv"), count(&ir, "fmul")), (1, 0), "{ir}");
    assert!(!ir.main().to_string().contains("fconst"), "{ir}");
    // Rounded once: the quotient is the correctly rounded x/y, bit for bit.
    for (xv, yv) in [(5.0, 3.0), (1.0, 49.0), (7.0, 10.0), (1e300, 3e-10)] {
        let mut out = [0.0];
        ir.eval(&[&[xv, yv, 0.0]], &mut [&mut out]).unwrap();
        assert_eq!(out[0].to_bits(), (xv / yv).to_bits(), "{xv}/{yv}");
    }
    assert_ne!(
        49.0 * (1.0 / 49.0),
        1.0,
        "two roundings differ here, for contrast"
    );
    // A reciprocal with a second use stays (the division would be computed twice).
    let r = a.powi(y, -1);
    let ir = lowered(true, &[a.mul(x, r), a.mul(z, r)]);
    assert_eq!((count(&ir, "fdiv"), count(&ir, "fmul")), (1, 2), "{ir}");
    // Without contraction the lowering stays bit-identical to the symbolic interpreter: x·(1/y).
    let ir = lowered(false, &[q]);
    assert_eq!((count(&ir, "fdiv"), count(&ir, "fmul")), (1, 1), "{ir}");
}
