//! Random expressions over every function kind: the JIT (scalar and two-lane), the IR interpreter
//! and `Arena::eval_many` agree.
//!
//! Bound: **0 ulp** (bit-identical, any NaN equal to any NaN). Every rewrite the lowering applies is
//! exact in IEEE arithmetic — integer powers use the very multiplication order of `powi`, negations
//! move only where the result is bit-identical (signed zeros included), sums and products keep the
//! interpreter's left-to-right order — and the (default) scalar JIT calls the same Rust `f64`
//! functions as the interpreter. The two-lane variant computes `exp`, `log`, `sin`, `cos`, `sincos`
//! and `tanh` inline (`src/vmath.rs`, within 2 ulp of the library, measured in `tests/vmath.rs`),
//! so its lanes are compared bit for bit with the scalar kernel compiled with
//! `CompileOptions::inline_math` (the same instruction sequence on one lane), and, per inline
//! function, with the library function of the lane's own argument within that 2-ulp bound
//! ([`inline_functions_per_lane_within_two_ulp`]; comparing whole expressions instead would
//! amplify the 2 ulp by the expressions' condition numbers). Two documented exceptions are tested separately: integral *float* exponents
//! (`x^3.0` as `x·x·x` vs `powf`, ≤ 5 ulp: at most three roundings in the chain plus `powf`'s own
//! sub-ulp error), and the sign of a zero returned by `min`/`max` of `+0` and `-0`, which Rust's
//! `f64::min`/`max` (the core's reference) leave unspecified while the JIT returns the IEEE
//! 754-2019 `minimum`/`maximum`; a case that meets such a pair is compared JIT vs interpreter only.
//!
//! Product factoring (`LowerOptions::factor`, on by default) reassociates products, which is not
//! exact, and in a random expression a sum or function after the product can amplify that few-ulp
//! change without bound. So the 0-ulp comparison with `eval_many` is made on the IR lowered with
//! `factor: false` (every other rewrite still applied), while the JIT variants are compared bit for
//! bit with the interpreter on the default, factored IR; the factored-vs-unfactored rounding bound
//! is tested on products, where it is provable, in `tests/factor.rs`.

use sinew_jit_testkit as common;

use common::{same, ulps};
use proptest::prelude::*;
use sinew_jit::{CompileOptions, Ir, Kernel, KernelSpec, LowerOptions};
use sinew_sym::{Arena, Cmp, Expr, Func, Func2, Node};

/// `spec` lowered without product factoring (see the module docs).
fn unfactored(a: &Arena, spec: &KernelSpec) -> Ir {
    // Neither reassociated nor contracted: the symbolic interpreter's operations exactly.
    let options = LowerOptions {
        factor: false,
        contract: false,
        ..LowerOptions::default()
    };
    Ir::lower_with(a, spec, &options).unwrap()
}

/// A recipe for an expression, built into an arena inside the test.
#[derive(Debug, Clone)]
enum E {
    Atom(usize),
    Int(i64),
    Rat(i64, i64),
    Float(f64),
    Add(Vec<E>),
    Mul(Vec<E>),
    Neg(Box<E>),
    Sub(Box<E>, Box<E>),
    Div(Box<E>, Box<E>),
    PowI(Box<E>, i64),
    PowQ(Box<E>, i64, i64),
    PowF(Box<E>, f64),
    PowX(Box<E>, Box<E>),
    Func(usize, Box<E>),
    Func2(usize, Box<E>, Box<E>),
    SinCos(Box<E>),
    Select(usize, Box<E>, Box<E>, Box<E>, Box<E>),
}

const N_ATOMS: usize = 6;

fn recipe() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![
        6 => (0..N_ATOMS).prop_map(E::Atom),
        1 => (-5i64..=5).prop_map(E::Int),
        1 => ((-7i64..=7), (1i64..=6)).prop_map(|(n, d)| E::Rat(n, d)),
        1 => prop_oneof![Just(0.5), Just(-1.25), Just(1e-3), Just(3.0e5), Just(-0.0)].prop_map(E::Float),
    ];
    leaf.prop_recursive(5, 48, 4, |inner| {
        let b = || inner.clone().prop_map(Box::new);
        prop_oneof![
            3 => prop::collection::vec(inner.clone(), 2..5).prop_map(E::Add),
            3 => prop::collection::vec(inner.clone(), 2..5).prop_map(E::Mul),
            1 => b().prop_map(E::Neg),
            2 => (b(), b()).prop_map(|(x, y)| E::Sub(x, y)),
            2 => (b(), b()).prop_map(|(x, y)| E::Div(x, y)),
            2 => (b(), prop_oneof![-9i64..=9, Just(31), Just(-17), Just(1 << 20)])
                .prop_map(|(x, n)| E::PowI(x, n)),
            1 => (b(), prop_oneof![Just((1, 2)), Just((-1, 2)), Just((3, 2)), Just((-2, 3))])
                .prop_map(|(x, (n, d))| E::PowQ(x, n, d)),
            1 => (b(), prop_oneof![Just(0.3), Just(2.5), Just(-1.5), Just(7.0), Just(-6.0)])
                .prop_map(|(x, f)| E::PowF(x, f)),
            1 => (b(), b()).prop_map(|(x, y)| E::PowX(x, y)),
            4 => ((0..Func::ALL.len()), b()).prop_map(|(f, x)| E::Func(f, x)),
            2 => ((0..3usize), b(), b()).prop_map(|(f, x, y)| E::Func2(f, x, y)),
            1 => b().prop_map(E::SinCos),
            1 => ((0..4usize), b(), b(), b(), b())
                .prop_map(|(c, l, r, t, o)| E::Select(c, l, r, t, o)),
        ]
    })
}

struct Atoms {
    all: [Expr; N_ATOMS],
}

impl Atoms {
    fn new(a: &Arena) -> Atoms {
        Atoms {
            all: [
                a.time(),
                a.dynamic("q0"),
                a.dynamic("q1"),
                a.dynamic_derivative("q0", 1),
                a.symbol("m"),
                a.symbol("l"),
            ],
        }
    }

    fn spec(&self, outs: &[Expr]) -> KernelSpec {
        let x = &self.all;
        KernelSpec::new("prop")
            .input("t", [x[0]])
            .input("x", [x[1], x[2], x[3]])
            .params("p", [x[4], x[5]])
            .output("y", outs.iter().copied())
    }

    /// Input arrays from 6 atom values.
    fn arrays(v: &[f64; N_ATOMS]) -> [Vec<f64>; 3] {
        [vec![v[0]], vec![v[1], v[2], v[3]], vec![v[4], v[5]]]
    }
}

fn build(a: &Arena, at: &Atoms, e: &E) -> Expr {
    let bx = |e: &E| build(a, at, e);
    match e {
        E::Atom(i) => at.all[*i],
        E::Int(n) => a.int(*n),
        E::Rat(n, d) => a.rational(*n, *d).unwrap(),
        E::Float(x) => a.float(*x),
        E::Add(xs) => a.sum(xs.iter().map(bx)),
        E::Mul(xs) => a.product(xs.iter().map(bx)),
        E::Neg(x) => a.neg(bx(x)),
        E::Sub(x, y) => a.sub(bx(x), bx(y)),
        E::Div(x, y) => a.div(bx(x), bx(y)),
        E::PowI(x, n) => a.powi(bx(x), *n),
        E::PowQ(x, n, d) => a.pow(bx(x), a.rational(*n, *d).unwrap()),
        E::PowF(x, f) => a.pow(bx(x), a.float(*f)),
        E::PowX(x, y) => a.pow(bx(x), bx(y)),
        E::Func(f, x) => a.func(Func::ALL[*f], bx(x)),
        E::Func2(f, x, y) => {
            let f = [Func2::Atan2, Func2::Min, Func2::Max][*f];
            a.func2(f, bx(x), bx(y))
        }
        E::SinCos(x) => {
            let x = bx(x);
            a.add(a.mul(a.sin(x), a.int(2)), a.cos(x))
        }
        E::Select(c, l, r, t, o) => {
            let c = [Cmp::Lt, Cmp::Le, Cmp::Gt, Cmp::Ge][*c];
            a.select(c, bx(l), bx(r), bx(t), bx(o))
        }
    }
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -3.0f64..3.0,
        2 => -1e3f64..1e3,
        1 => prop_oneof![
            Just(0.0), Just(-0.0), Just(1.0), Just(-1.0), Just(f64::INFINITY),
            Just(f64::NEG_INFINITY), Just(f64::NAN), Just(1e300), Just(-1e-300),
            Just(5e-324), Just(f64::MAX), Just(0.5)
        ],
    ]
}

/// True if some `min`/`max` node of `roots` sees `+0` and `-0` (the reference's sign is
/// unspecified there).
fn signed_zero_min_max(a: &Arena, roots: &[Expr], v: &[f64; N_ATOMS], at: &Atoms) -> bool {
    let mut args = Vec::new();
    for e in a.reachable(roots) {
        if let Node::Func2(Func2::Min | Func2::Max, x, y) = a.node(e) {
            args.push(x);
            args.push(y);
        }
    }
    if args.is_empty() {
        return false;
    }
    let vals = a
        .eval_many(&args, |e| at.all.iter().position(|&x| x == e).map(|i| v[i]))
        .unwrap();
    vals.chunks(2)
        .any(|p| p[0] == 0.0 && p[1] == 0.0 && p[0].to_bits() != p[1].to_bits())
}

/// Whether an expression uses the one documented non-bit-exact lowering: a `Float` exponent with an
/// integral value `|n| ≤ MAX_FLOAT_POWI` becomes the `powi` chain, while the symbolic interpreter
/// calls `powf` (≤ 5 ulp apart, see `sinew_jit::lower`); a later cancellation can magnify that, so
/// such outputs are not compared bit for bit with the symbolic interpreter.
fn float_integer_power(a: &Arena, roots: &[Expr]) -> bool {
    a.reachable(roots).into_iter().any(|e| match a.node(e) {
        Node::Pow(_, x) => matches!(
            a.as_number(x),
            Some(sinew_sym::Number::Float(f))
                if f == f.trunc() && f != 0.0 && f.abs() <= sinew_jit::MAX_FLOAT_POWI as f64
        ),
        _ => false,
    })
}

fn check(recipes: &[E], points: &[[f64; N_ATOMS]]) -> Result<(), TestCaseError> {
    let a = Arena::new();
    let at = Atoms::new(&a);
    let roots: Vec<Expr> = recipes.iter().map(|r| build(&a, &at, r)).collect();
    let spec = at.spec(&roots);
    let ir = Ir::lower(&a, &spec).unwrap();
    let plain = unfactored(&a, &spec);
    // Library calls only: bit-identical to the interpreter.
    let k = Kernel::from_ir(
        ir.clone(),
        &CompileOptions {
            x2: true,
            pair_calls: false,
            ..CompileOptions::default()
        },
    )
    .unwrap();
    // The default scalar kernel: adjacent calls of one kind evaluated two at a time inline.
    let paired = Kernel::from_ir(ir.clone(), &CompileOptions::default()).unwrap();
    let (n_paired, n_single) = {
        let (a, b) = ir.prelude().paired_calls();
        let (c, d) = ir.main().paired_calls();
        (a + c, b + d)
    };
    // The scalar kernel with inline math: what each lane of the two-lane variant must equal.
    let inline = Kernel::from_ir(
        ir.clone(),
        &CompileOptions {
            inline_math: true,
            ..CompileOptions::default()
        },
    )
    .unwrap();
    // The same code cut into chunks of 3 instructions (values crossing through scratch).
    let chunked = Kernel::from_ir(
        ir.clone(),
        &CompileOptions {
            x2: true,
            chunk: 3,
            pair_calls: false,
            ..CompileOptions::default()
        },
    )
    .unwrap();
    let n = roots.len();
    let mut ev = k.evaluator();
    let mut ev_chunked = chunked.evaluator_x2().unwrap();
    let mut ev2 = k.evaluator_x2().unwrap();
    for (pi, v) in points.iter().enumerate() {
        let arrays = Atoms::arrays(v);
        let ins: Vec<&[f64]> = arrays.iter().map(|x| x.as_slice()).collect();
        let mut interp = vec![0.0; n];
        ir.eval(&ins, &mut [&mut interp]).unwrap();
        let mut interp_plain = vec![0.0; n];
        plain.eval(&ins, &mut [&mut interp_plain]).unwrap();
        let mut jit = vec![0.0; n];
        k.eval(&ins, &mut [&mut jit]).unwrap();
        let mut jit_inline = vec![0.0; n];
        inline.eval(&ins, &mut [&mut jit_inline]).unwrap();
        let mut jit_paired = vec![0.0; n];
        paired.eval(&ins, &mut [&mut jit_paired]).unwrap();
        for (i, x) in arrays.iter().enumerate() {
            ev.input_mut(i).copy_from_slice(x);
        }
        ev.run();
        // Two lanes: this point in lane (pi % 2), the previous point in the other lane.
        let other = &points[pi.saturating_sub(1)];
        let other_arrays = Atoms::arrays(other);
        for i in 0..3 {
            ev2.set_lane(pi % 2, i, &arrays[i]).unwrap();
            ev2.set_lane(1 - pi % 2, i, &other_arrays[i]).unwrap();
        }
        ev2.run();
        let mut chunked_jit = vec![0.0; n];
        chunked.eval(&ins, &mut [&mut chunked_jit]).unwrap();
        for i in 0..3 {
            ev_chunked.set_lane(0, i, &arrays[i]).unwrap();
            ev_chunked.set_lane(1, i, &other_arrays[i]).unwrap();
        }
        ev_chunked.run();
        let mut other_jit = vec![0.0; n];
        let other_ins: Vec<&[f64]> = other_arrays.iter().map(|x| x.as_slice()).collect();
        inline.eval(&other_ins, &mut [&mut other_jit]).unwrap();
        let reference = a
            .eval_many(&roots, |e| {
                at.all.iter().position(|&x| x == e).map(|i| v[i])
            })
            .unwrap();
        let ambiguous = signed_zero_min_max(&a, &roots, v, &at) || float_integer_power(&a, &roots);
        for j in 0..n {
            let ctx = || format!("output {j} at {v:?}\n{}\n{ir}", a.display(roots[j]));
            prop_assert!(
                same(jit[j], interp[j]),
                "jit {} vs interp {}: {}",
                jit[j],
                interp[j],
                ctx()
            );
            prop_assert!(same(ev.output(0)[j], jit[j]), "evaluator: {}", ctx());
            // A paired call computes what the inline code computes, an unpaired one what the
            // library computes: with all pairable calls paired the kernel is the inline kernel,
            // with none the library one (mixed kernels have no exact oracle here; see
            // tests/pairing.rs).
            if n_single == 0 {
                prop_assert!(same(jit_paired[j], jit_inline[j]), "paired: {}", ctx());
            } else if n_paired == 0 {
                prop_assert!(same(jit_paired[j], jit[j]), "unpaired: {}", ctx());
            }
            prop_assert!(same(chunked_jit[j], jit[j]), "chunked: {}", ctx());
            prop_assert!(
                same(ev2.output(0)[j][pi % 2], jit_inline[j]),
                "x2 lane: {} vs scalar inline {}: {}",
                ev2.output(0)[j][pi % 2],
                jit_inline[j],
                ctx()
            );
            prop_assert!(
                same(ev_chunked.output(0)[j][0], jit_inline[j]),
                "chunked x2 lane: {}",
                ctx()
            );
            prop_assert!(
                same(ev2.output(0)[j][1 - pi % 2], other_jit[j]),
                "x2 other lane: {}",
                ctx()
            );
            if !ambiguous {
                prop_assert!(
                    same(interp_plain[j], reference[j]),
                    "unfactored interp {} vs eval_many {} ({} ulp): {}",
                    interp_plain[j],
                    reference[j],
                    ulps(interp_plain[j], reference[j]),
                    ctx()
                );
            }
        }
    }
    Ok(())
}

proptest! {
    // 400 cases by default; PROPTEST_CASES overrides (e.g. 5000 for a soak run).
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(400),
        ..ProptestConfig::default()
    })]

    #[test]
    fn jit_interpreter_and_reference_agree_bit_for_bit(
        recipes in prop::collection::vec(recipe(), 1..4),
        points in prop::collection::vec(prop::array::uniform6(value()), 1..6),
    ) {
        check(&recipes, &points)?;
    }

    /// Each inline function (`exp`, `log`, `sin`, `cos`, `tanh`, and a fused `sincos`) of a random
    /// expression, two lanes in different regimes (the points include NaN, ±inf, huge and tiny
    /// values): per lane within **2 ulp** of the library function of that lane's argument (the
    /// expression's value, output by the same kernel), and NaN, ±inf and ±0 exactly. 2 ulp is the
    /// bound measured over 10^6 arguments per function in `tests/vmath.rs`.
    #[test]
    fn inline_functions_per_lane_within_two_ulp(
        inner in recipe(),
        f in 0..6usize,
        points in prop::collection::vec(prop::array::uniform6(value()), 2..6),
    ) {
        let a = Arena::new();
        let at = Atoms::new(&a);
        let x = build(&a, &at, &inner);
        let funcs = [Func::Exp, Func::Log, Func::Sin, Func::Cos, Func::Tanh];
        let roots: Vec<Expr> = match funcs.get(f) {
            Some(&g) => vec![a.func(g, x), x],
            None => vec![a.sin(x), a.cos(x), x],
        };
        let ir = Ir::lower(&a, &at.spec(&roots)).unwrap();
        let k = Kernel::from_ir(ir, &CompileOptions { x2: true, ..CompileOptions::default() }).unwrap();
        let mut ev2 = k.evaluator_x2().unwrap();
        let m = roots.len();
        for pair in points.windows(2) {
            for (lane, v) in pair.iter().enumerate() {
                for (i, arr) in Atoms::arrays(v).iter().enumerate() {
                    ev2.set_lane(lane, i, arr).unwrap();
                }
            }
            ev2.run();
            let out = ev2.output(0);
            for (lane, &arg) in out[m - 1].iter().enumerate() {
                let want: Vec<f64> = match funcs.get(f) {
                    Some(g) => vec![g.apply(arg)],
                    None => vec![arg.sin(), arg.cos()],
                };
                for (j, &w) in want.iter().enumerate() {
                    let got = out[j][lane];
                    if w.is_finite() && w != 0.0 {
                        prop_assert!(ulps(got, w) <= 2, "lane {lane}: {got:e} vs {w:e} ({} ulp) at {arg:e}: {}", ulps(got, w), a.display(roots[j]));
                    } else {
                        prop_assert!(same(got, w), "lane {lane}: {got:e} vs {w:e} at {arg:e}: {}", a.display(roots[j]));
                    }
                }
            }
        }
    }

    /// `e^k.0` for integral `|k| ≤ 4` is a multiplication chain: ≤ 5 ulp from `powf`.
    #[test]
    fn integral_float_exponents_stay_within_five_ulp(
        base in recipe(),
        k in prop_oneof![Just(2.0), Just(3.0), Just(4.0), Just(-1.0), Just(-2.0), Just(-3.0), Just(-4.0)],
        points in prop::collection::vec(prop::array::uniform6(value()), 1..6),
    ) {
        let a = Arena::new();
        let at = Atoms::new(&a);
        let b = build(&a, &at, &base);
        let root = a.pow(b, a.float(k));
        let spec = at.spec(&[root, b]);
        let ir = unfactored(&a, &spec);
        prop_assert_eq!(ir.op_counts().by_name("pow"), Ir::lower(&a, &at.spec(&[b])).unwrap().op_counts().by_name("pow"));
        // Library calls (bit-identical to the interpreter), so only the chain differs.
        let opts = CompileOptions { pair_calls: false, ..CompileOptions::default() };
        let kern = Kernel::from_ir(ir, &opts).unwrap();
        for v in &points {
            let arrays = Atoms::arrays(v);
            let ins: Vec<&[f64]> = arrays.iter().map(|x| x.as_slice()).collect();
            let mut y = [0.0; 2];
            kern.eval(&ins, &mut [&mut y]).unwrap();
            let r = a.eval_many(&[root, b], |e| at.all.iter().position(|&x| x == e).map(|i| v[i])).unwrap();
            if signed_zero_min_max(&a, &[b], v, &at) {
                continue; // the reference's sign of zero is unspecified here (see module docs)
            }
            // The base itself may hold an integral float power (`x²·x^-6.0` is built as
            // `x^-4.0`), the documented non-bit-exact lowering: then it is compared below only.
            if !float_integer_power(&a, &[b]) {
                prop_assert!(same(y[1], r[1]));
            }
            let base_v = r[1];
            // Where the chain over- or underflows differently from powf, both are extreme values;
            // compare only where the exact result is a normal double.
            let exact = base_v.powf(k);
            if exact.is_finite() && exact.abs() >= f64::MIN_POSITIVE && y[0].is_finite() {
                prop_assert!(ulps(y[0], r[0]) <= 5, "{} vs {} ({} ulp) for {}^{}", y[0], r[0], ulps(y[0], r[0]), base_v, k);
            } else {
                prop_assert_eq!(y[0].is_nan(), r[0].is_nan());
            }
        }
    }
}

#[test]
fn edge_values_propagate_like_the_reference() {
    // Every function at NaN, ±inf, ±0 and out-of-domain points.
    let a = Arena::new();
    let at = Atoms::new(&a);
    let x = at.all[1];
    let mut roots: Vec<Expr> = Func::ALL.iter().map(|&f| a.func(f, x)).collect();
    roots.extend([
        a.atan2(x, at.all[2]),
        a.min(x, at.all[2]),
        a.max(x, at.all[2]),
        a.pow(x, at.all[2]),
        a.powi(x, -3),
        a.sqrt(x),
        a.pow(x, a.rational(-1, 2).unwrap()),
        a.select(Cmp::Lt, x, at.all[2], a.int(1), a.int(2)),
    ]);
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        2.0,
        -2.0,
        0.5,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1e308,
        -1e-310,
    ];
    let mut points = Vec::new();
    for &s in &specials {
        for &t in &specials {
            points.push([0.0, s, t, 0.0, 1.0, 1.0]);
        }
    }
    let checked = check_roots(&a, &at, &roots, &points);
    assert!(checked > 0);
}

fn check_roots(a: &Arena, at: &Atoms, roots: &[Expr], points: &[[f64; N_ATOMS]]) -> usize {
    let k = Kernel::compile(a, &at.spec(roots)).unwrap();
    let mut checked = 0;
    for v in points {
        let arrays = Atoms::arrays(v);
        let ins: Vec<&[f64]> = arrays.iter().map(|x| x.as_slice()).collect();
        let mut y = vec![0.0; roots.len()];
        k.eval(&ins, &mut [&mut y]).unwrap();
        let r = a
            .eval_many(roots, |e| at.all.iter().position(|&x| x == e).map(|i| v[i]))
            .unwrap();
        for j in 0..roots.len() {
            let is_min_max = matches!(a.node(roots[j]), Node::Func2(Func2::Min | Func2::Max, ..));
            if is_min_max && v[1] == 0.0 && v[2] == 0.0 {
                // IEEE minimum/maximum: -0 < +0.
                let want = if matches!(a.node(roots[j]), Node::Func2(Func2::Min, ..)) {
                    v[1].min(v[2])
                        .copysign(if v[1].is_sign_negative() || v[2].is_sign_negative() {
                            -1.0
                        } else {
                            1.0
                        })
                } else {
                    v[1].max(v[2])
                        .copysign(if v[1].is_sign_positive() || v[2].is_sign_positive() {
                            1.0
                        } else {
                            -1.0
                        })
                };
                assert!(
                    same(y[j], want),
                    "{} at {v:?}: {} vs {}",
                    a.display(roots[j]),
                    y[j],
                    want
                );
                continue;
            }
            assert!(
                same(y[j], r[j]),
                "{} at {v:?}: jit {} vs reference {}",
                a.display(roots[j]),
                y[j],
                r[j]
            );
            checked += 1;
        }
    }
    checked
}

/// The two-lane variant at special values with the lanes at *different* points, every pair: both
/// lanes' selects agree (all true or all false) or disagree (the blend in the cold block), so each
/// path of the branching selects, `min`/`max` and the inline functions' special-value tests is
/// taken; every lane must equal the scalar inline kernel at its own point (NaN payloads aside).
#[test]
fn x2_lanes_at_special_values_match_scalar_inline_in_every_lane_combination() {
    let a = Arena::new();
    let at = Atoms::new(&a);
    let (x, y) = (at.all[1], at.all[2]);
    let mut roots: Vec<Expr> = Func::ALL.iter().map(|&f| a.func(f, x)).collect();
    roots.extend([
        a.sin(y),
        a.cos(y),
        a.min(x, y),
        a.max(x, y),
        a.min(a.max(x, y), a.mul(x, y)),
        a.select(Cmp::Lt, x, y, a.int(1), a.int(2)),
        a.select(Cmp::Ge, x, y, a.exp(y), a.log(x)),
        a.select(Cmp::Le, a.tanh(x), y, a.sin(x), a.cos(y)),
        // a +0.0 arm: two lanes and the other arm with the lane mask, no branch
        a.select(Cmp::Gt, x, y, a.mul(x, y), a.int(0)),
        a.select(Cmp::Lt, x, y, a.int(0), a.neg(y)),
        a.select(Cmp::Ge, x, a.int(0), a.int(1), a.int(0)),
        a.sign(x),
    ]);
    let spec = at.spec(&roots);
    let ir = Ir::lower(&a, &spec).unwrap();
    let k = Kernel::from_ir(
        ir,
        &CompileOptions {
            x2: true,
            inline_math: true,
            ..CompileOptions::default()
        },
    )
    .unwrap();
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        2.5,
        -710.0,
        800.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1e7,
        1e308,
        -1e-310,
        f64::MIN_POSITIVE / 4.0,
    ];
    let mut points = Vec::new();
    for &s in &specials {
        for &t in &specials {
            points.push([0.0, s, t, 0.0, 1.0, 1.0]);
        }
    }
    let mut ev = k.evaluator();
    let mut ev2 = k.evaluator_x2().unwrap();
    let scalar = |ev: &mut sinew_jit::Evaluator, v: &[f64; N_ATOMS]| {
        for (i, arr) in Atoms::arrays(v).iter().enumerate() {
            ev.input_mut(i).copy_from_slice(arr);
        }
        ev.run();
        ev.output(0).to_vec()
    };
    let want: Vec<Vec<f64>> = points.iter().map(|v| scalar(&mut ev, v)).collect();
    // Lane 0 at point i, lane 1 at point (i·7 + j) for a few j: agreeing and disagreeing masks.
    for (i, p) in points.iter().enumerate() {
        for j in [0, 1, 2, 13, 101] {
            let o = (i * 7 + j) % points.len();
            let q = &points[o];
            for (n, (u, w)) in Atoms::arrays(p).iter().zip(Atoms::arrays(q)).enumerate() {
                ev2.set_lane(0, n, u).unwrap();
                ev2.set_lane(1, n, &w).unwrap();
            }
            ev2.run();
            for r in 0..roots.len() {
                for (lane, pi) in [(0, i), (1, o)] {
                    let got = ev2.output(0)[r][lane];
                    assert!(
                        same(got, want[pi][r]),
                        "{} lane {lane} at {:?} (other lane at {:?}): x2 {got:e} vs scalar inline {:e}",
                        a.display(roots[r]),
                        points[pi],
                        if lane == 0 { q } else { p },
                        want[pi][r]
                    );
                }
            }
        }
    }
}
