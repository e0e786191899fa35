//! Product factoring (`LowerOptions::factor`): shared sub-products are computed once, and the
//! factored IR stays within a rounding bound of the unfactored one.
//!
//! Bound: both IRs multiply the *same* leaf values (atoms, constants, and integer powers, which
//! keep their `powi` chain), only in a different association. A product of `k` leaves is rounded
//! `k - 1` times, so each result is within a relative `(k-1)·u` (`u = 2^-53`, to first order) of
//! the exact product, and the two within `2(k-1)·u·|x| = (k-1)·2^-52·|x| < 2(k-1)` ulp of each
//! other (an ulp of `x` exceeds `|x|·2^-53`). Inputs stay in `±[0.5, 2]` so nothing overflows or
//! goes subnormal, where the relative bound would not hold.

use sinew_jit_testkit as common;

use common::{same, ulps};
use proptest::prelude::*;
use sinew_jit::{Ir, Kernel, KernelSpec, LowerOptions};
use sinew_sym::{Arena, Expr, Node};

fn options(hoist: bool, factor: bool) -> LowerOptions {
    // Uncontracted, so that products are counted as products.
    LowerOptions {
        hoist,
        factor,
        contract: false,
    }
}

fn fmuls(ir: &Ir) -> usize {
    ir.op_counts().by_name("fmul")
}

fn eval(ir: &Ir, arrays: &[Vec<f64>], outputs: usize) -> Vec<f64> {
    let ins: Vec<&[f64]> = arrays.iter().map(|x| x.as_slice()).collect();
    let mut out = vec![0.0; outputs];
    ir.eval(&ins, &mut [&mut out]).unwrap();
    out
}

#[test]
fn a_shared_sub_product_is_computed_once() {
    let a = Arena::new();
    // Creation order fixes the factor order: a·d·b·c and a·e·b·c share no prefix beyond `a`.
    let [x_a, x_d, x_e, x_b, x_c] = ["a", "d", "e", "b", "c"].map(|s| a.symbol(s));
    let p1 = a.product([x_a, x_b, x_c, x_d]);
    let p2 = a.product([x_a, x_b, x_c, x_e]);
    let spec = KernelSpec::new("k")
        .input("x", [x_a, x_b, x_c, x_d, x_e])
        .output("y", [a.add(p1, p2)]);
    let plain = Ir::lower_with(&a, &spec, &options(true, false)).unwrap();
    let factored = Ir::lower_with(&a, &spec, &options(true, true)).unwrap();
    // Left to right: a·d, ·b, ·c and a·e, ·b, ·c. Factored: a·b·c once, then ·d and ·e.
    assert_eq!(fmuls(&plain), 6, "{plain}");
    assert_eq!(fmuls(&factored), 4, "{factored}");
    assert_eq!(factored.op_counts().by_name("fadd"), 1);
    // 1, 2, 4, 8, 16 multiply exactly in any order.
    let x = vec![vec![1.0, 2.0, 4.0, 8.0, 16.0]];
    assert_eq!(eval(&factored, &x, 1), [8.0 * (8.0 + 16.0)]);
    let k = Kernel::from_ir(factored.clone(), &Default::default()).unwrap();
    let mut y = [0.0];
    let x = [0.3, -1.7, 2.9, 0.11, 5.3];
    k.eval(&[&x], &mut [&mut y]).unwrap();
    assert!(same(y[0], eval(&factored, &[x.to_vec()], 1)[0]));
}

#[test]
fn parameter_parts_of_products_are_grouped_for_the_prelude() {
    let a = Arena::new();
    // p·x·q·y: the symbolic order interleaves parameters and variables.
    let [p, x, q, y] = ["p", "x", "q", "y"].map(|s| a.symbol(s));
    let spec = KernelSpec::new("k")
        .input("x", [x, y])
        .params("p", [p, q])
        .output("out", [a.product([p, x, q, y]), a.product([p, q, x])]);
    let plain = Ir::lower_with(&a, &spec, &options(true, false)).unwrap();
    let factored = Ir::lower_with(&a, &spec, &options(true, true)).unwrap();
    // Unfactored: p·x, ·q, ·y in the main function (p·q·x is the prefix p·x·q).
    assert_eq!(plain.main().op_counts().by_name("fmul"), 3, "{plain}");
    // Factored: p·q in the prelude (cached); main computes (p·q)·x once, then ·y.
    assert_eq!(
        factored.prelude().op_counts().by_name("fmul"),
        1,
        "{factored}"
    );
    assert_eq!(factored.main().op_counts().by_name("fmul"), 2, "{factored}");
}

#[test]
fn integer_powers_keep_their_chain() {
    let a = Arena::new();
    let [x, y, z, w] = ["x", "y", "z", "w"].map(|s| a.symbol(s));
    let x7 = a.powi(x, 7);
    let spec = KernelSpec::new("k")
        .input("x", [x, y, z, w])
        .output("out", [x7, a.product([x7, y, z]), a.product([x7, y, w])]);
    let ir = Ir::lower_with(&a, &spec, &options(true, true)).unwrap();
    // x^7: x², x⁴, x·x², ·x⁴ (4); x^7·y once (1); ·z and ·w (2).
    assert_eq!(fmuls(&ir), 7, "{ir}");
    let v = [1.3f64, 0.7, 1.1, 0.9];
    let out = eval(&ir, &[v.to_vec()], 3);
    let plain = Ir::lower_with(&a, &spec, &options(true, false)).unwrap();
    let want = eval(&plain, &[v.to_vec()], 3)[0];
    // The very chain of the unfactored IR, which is `powi`'s (compiler-rt; a constant exponent
    // would let LLVM expand `f64::powi` in another order, hence `black_box`).
    assert!(same(out[0], want), "{} vs {want}", out[0]);
    let powi = v[0].powi(std::hint::black_box(7));
    assert!(same(out[0], powi), "{} vs {powi}", out[0]);
}

#[test]
fn products_longer_than_the_flattening_cap_stay_correct() {
    let a = Arena::new();
    let xs: Vec<Expr> = (0..45).map(|i| a.symbol(&format!("x{i}"))).collect();
    let long1 = a.product(xs[..44].iter().copied());
    let long2 = a.product(xs[1..].iter().copied());
    let spec = KernelSpec::new("k")
        .input("x", xs.iter().copied())
        .output("y", [long1, long2]);
    let plain = Ir::lower_with(&a, &spec, &options(true, false)).unwrap();
    let factored = Ir::lower_with(&a, &spec, &options(true, true)).unwrap();
    assert!(fmuls(&factored) < fmuls(&plain), "{factored}");
    let v: Vec<f64> = (0..45).map(|i| 0.8 + 0.01 * i as f64).collect();
    let v = [v];
    let (p, f) = (eval(&plain, &v, 2), eval(&factored, &v, 2));
    for j in 0..2 {
        // 44 factors: < 2·43 ulp (module docs).
        assert!(ulps(p[j], f[j]) < 86, "{} vs {}", p[j], f[j]);
    }
}

/// A factor: atom `i` to the power `e` (1 mostly).
fn factor() -> impl Strategy<Value = (usize, i64)> {
    (
        0..8usize,
        prop_oneof![6 => Just(1i64), 1 => Just(2), 1 => Just(3), 1 => Just(-1)],
    )
}

proptest! {
    // 300 cases by default; PROPTEST_CASES overrides (e.g. 5000 for a soak run).
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(300),
        ..ProptestConfig::default()
    })]

    /// Several products over a few atoms (so they share factors), some parameters, a coefficient:
    /// factored and unfactored IR within `2(k-1)` ulp per product of `k` factors, and the JIT
    /// bit-identical to the factored IR.
    #[test]
    fn factored_products_stay_within_the_rounding_bound(
        products in prop::collection::vec(
            (prop::collection::vec(factor(), 1..9), prop_oneof![Just(1i64), Just(-1), Just(3), Just(-7)]),
            1..10,
        ),
        values in prop::collection::vec((0.5f64..2.0, any::<bool>()), 8),
        hoist in any::<bool>(),
    ) {
        let a = Arena::new();
        let atoms: Vec<Expr> = (0..8).map(|i| a.symbol(&format!("s{i}"))).collect();
        let roots: Vec<Expr> = products
            .iter()
            .map(|(fs, c)| {
                let mut parts = vec![a.int(*c)];
                parts.extend(fs.iter().map(|&(i, e)| a.powi(atoms[i], e)));
                a.product(parts)
            })
            .collect();
        let spec = KernelSpec::new("k")
            .input("x", atoms[..5].iter().copied())
            .params("p", atoms[5..].iter().copied())
            .output("y", roots.iter().copied());
        let plain = Ir::lower_with(&a, &spec, &options(hoist, false)).unwrap();
        let factored = Ir::lower_with(&a, &spec, &options(hoist, true)).unwrap();
        let main_fmuls = |ir: &Ir| ir.main().op_counts().by_name("fmul");
        prop_assert!(main_fmuls(&factored) <= main_fmuls(&plain));
        let v: Vec<f64> = values.iter().map(|&(x, neg)| if neg { -x } else { x }).collect();
        let arrays = vec![v[..5].to_vec(), v[5..].to_vec()];
        let (p, f) = (eval(&plain, &arrays, roots.len()), eval(&factored, &arrays, roots.len()));
        let k = Kernel::from_ir(factored.clone(), &Default::default()).unwrap();
        let mut jit = vec![0.0; roots.len()];
        k.eval(&[&arrays[0], &arrays[1]], &mut [&mut jit]).unwrap();
        for j in 0..roots.len() {
            let n_factors = match a.node(roots[j]) {
                Node::Mul(xs) => xs.len() as u64,
                _ => 1,
            };
            let bound = 2 * (n_factors.max(1) - 1);
            prop_assert!(
                ulps(p[j], f[j]) <= bound,
                "output {j}: {} vs {} ({} ulp > {bound}): {}\n{factored}",
                p[j], f[j], ulps(p[j], f[j]), a.display(roots[j])
            );
            prop_assert!(same(jit[j], f[j]), "jit {} vs ir {}", jit[j], f[j]);
        }
    }
}
