//! Lowering: the symbolic DAG of a [`KernelSpec`] → one SSA [`Function`], then the pass pipeline →
//! an [`Ir`] (prelude + main).

use sinew_sym::{Arena, Expr, Func, Func2, FxHashMap, Node, Number};

use crate::error::{JitError, Result};
use crate::factor::factor_products;
use crate::hoist::hoist;
use crate::ir::{ArrayDecl, Function, Ir, Value};
use crate::op::{BinaryOp, MathFn, MathFn2, UnaryOp};
use crate::passes::{
    contract, dce, fold_negations, fold_reciprocals, merge_sincos, pair_calls, schedule,
};
use crate::rewrite::Builder;
use crate::spec::KernelSpec;

/// Integral float exponents up to this magnitude become multiplication chains (see [`lower`]).
pub const MAX_FLOAT_POWI: i64 = 4;

/// Choices made while lowering.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LowerOptions {
    /// Move values that depend only on constant arrays into the prelude (default true). When false,
    /// the prelude is empty and the main function computes everything.
    pub hoist: bool,
    /// Compute sub-products shared by several products once (default true; see
    /// the `factor` module). Reassociates products, so results may differ from the
    /// symbolic interpreter's left-to-right products by a few ulps; false keeps every product in
    /// the symbolic factor order (bit-identical to [`sinew_sym::Arena::eval_many`]).
    pub factor: bool,
    /// Fuse each product used once, by a sum or difference, into a fused multiply-add
    /// ([`Inst::MulAdd`](crate::Inst::MulAdd), see the `passes` module). Default: true when this
    /// CPU has a hardware FMA ([`host_has_fma`]; x86-64 FMA3, always on AArch64). Each fused
    /// operation rounds once instead of twice (at least as accurate) and costs one instruction
    /// instead of two. In the same spirit, each `a·(1/x)` whose reciprocal has no other use becomes
    /// `a/x` (one division, one rounding). The interpreter and the C emitter compute the same, so kernels stay
    /// bit-identical to them, but results differ in the last bits from an uncontracted lowering
    /// and so between machines with and without FMA. False for reproducibility across machines.
    pub contract: bool,
}

/// True when this CPU has a hardware fused multiply-add (the default of
/// [`LowerOptions::contract`]).
pub fn host_has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(target_arch = "aarch64")]
    {
        true
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    {
        false
    }
}

impl Default for LowerOptions {
    fn default() -> Self {
        LowerOptions {
            hoist: true,
            factor: true,
            contract: host_has_fma(),
        }
    }
}

impl Ir {
    /// Lowers `spec` with the default options.
    pub fn lower(arena: &Arena, spec: &KernelSpec) -> Result<Ir> {
        lower(arena, spec, &LowerOptions::default())
    }

    /// Lowers `spec` with explicit options.
    pub fn lower_with(arena: &Arena, spec: &KernelSpec, options: &LowerOptions) -> Result<Ir> {
        lower(arena, spec, options)
    }
}

/// Lowers a spec to IR: DAG → instructions with CSE and local rewrites, dead values removed,
/// shared sub-products extracted ([`LowerOptions::factor`]), unabsorbed negations folded into constant factors, `sin`/`cos` pairs merged into `sincos`, then
/// parameter hoisting, and a demand-driven schedule (see `passes::schedule`).
///
/// Powers follow [`sinew_sym::pow_f64`]: `x^(1/2) → sqrt x`, `x^(-1/2) → 1/sqrt x`, integer `x^n` →
/// the `powi` multiplication chain (bit-identical to `powi`), other constant exponents → `pow`.
/// Float exponents with an integral value `|n| ≤` [`MAX_FLOAT_POWI`] are treated as integers too;
/// that one rewrite is not bit-exact against `powf` (≤ 5 ulp: at most 3 roundings in the chain plus
/// `powf`'s own sub-ulp error).
pub fn lower(arena: &Arena, spec: &KernelSpec, options: &LowerOptions) -> Result<Ir> {
    let atoms = spec.atom_map(arena)?;
    let roots: Vec<Expr> = spec
        .outputs()
        .iter()
        .flat_map(|o| o.exprs.iter().copied())
        .collect();
    let order = arena.reachable(&roots);
    let mut b = Builder::with_capacity(order.len());
    let mut val: FxHashMap<Expr, Value> = FxHashMap::default();
    val.reserve(order.len());
    for &e in &order {
        let v = lower_node(arena, &mut b, &val, &atoms, e)?;
        val.insert(e, v);
    }
    let inputs: Vec<ArrayDecl> = spec
        .inputs()
        .iter()
        .map(|a| ArrayDecl {
            name: a.name.clone(),
            len: a.atoms.len(),
            constant: a.constant,
        })
        .collect();
    let outputs: Vec<ArrayDecl> = spec
        .outputs()
        .iter()
        .map(|o| ArrayDecl {
            name: o.name.clone(),
            len: o.exprs.len(),
            constant: false,
        })
        .collect();
    let results = spec
        .outputs()
        .iter()
        .map(|o| o.exprs.iter().map(|e| val[e]).collect())
        .collect();
    let f = Function {
        name: spec.name().to_owned(),
        inputs,
        outputs,
        insts: b.finish(),
        results,
    };
    let mut f = dce(&f);
    if options.factor {
        f = factor_products(&f, options.hoist);
    }
    let f = merge_sincos(&dce(&fold_negations(&f)));
    let ir = hoist(&f, options.hoist);
    let finish = |g: &Function| {
        let g = if options.contract {
            dce(&contract(&dce(&fold_reciprocals(g))))
        } else {
            g.clone()
        };
        pair_calls(&schedule(&g))
    };
    Ok(Ir {
        name: ir.name,
        prelude: finish(&ir.prelude),
        main: finish(&ir.main),
    })
}

fn lower_node(
    arena: &Arena,
    b: &mut Builder,
    val: &FxHashMap<Expr, Value>,
    atoms: &FxHashMap<Expr, (u32, u32)>,
    e: Expr,
) -> Result<Value> {
    Ok(match arena.node(e) {
        Node::Num(n) => b.constant(n.to_f64()),
        Node::Symbol(_) | Node::Time | Node::Dynamic(..) => match atoms.get(&e) {
            Some(&(array, index)) => b.load(array, index),
            None => {
                return Err(JitError::UnboundAtom {
                    name: arena.display(e).to_string(),
                });
            }
        },
        Node::Add(xs) => {
            let mut acc = val[&xs[0]];
            for x in &xs[1..] {
                acc = b.add(acc, val[x]);
            }
            acc
        }
        Node::Mul(xs) => {
            // A leading numeric coefficient c < 0 becomes -(|c|·...) so the sign can fold into an
            // enclosing sum; |c| = 1 is dropped. Exact: (c·x)·y = -((|c|·x)·y).
            let (neg, rest): (bool, &[Expr]) = match arena.as_number(xs[0]) {
                Some(c) if c.is_negative() => (true, &xs[..]),
                _ => (false, &xs[..]),
            };
            let mut acc: Option<Value> = None;
            for (i, x) in rest.iter().enumerate() {
                let v = if i == 0 && neg {
                    let c = -arena.as_number(*x).expect("checked");
                    if c.is_one() {
                        continue;
                    }
                    b.constant(c.to_f64())
                } else {
                    val[x]
                };
                acc = Some(match acc {
                    None => v,
                    Some(a) => b.mul(a, v),
                });
            }
            let acc = acc.expect("a product has at least two factors");
            if neg { b.neg(acc) } else { acc }
        }
        Node::Pow(base, exp) => lower_pow(arena, b, val[&base], exp, val[&exp]),
        Node::Func(f, x) => {
            let x = val[&x];
            match f {
                Func::Abs => b.unary(UnaryOp::Abs, x),
                Func::Sign => b.unary(UnaryOp::Sign, x),
                _ => b.call(MathFn::from_func(f).expect("a libm function"), x),
            }
        }
        Node::Func2(f, x, y) => {
            let (x, y) = (val[&x], val[&y]);
            match f {
                Func2::Atan2 => b.call2(MathFn2::Atan2, x, y),
                Func2::Min => b.binary(BinaryOp::Min, x, y),
                Func2::Max => b.binary(BinaryOp::Max, x, y),
            }
        }
        Node::Select {
            cmp,
            lhs,
            rhs,
            then,
            otherwise,
        } => b.select(cmp, val[&lhs], val[&rhs], val[&then], val[&otherwise]),
    })
}

fn lower_pow(arena: &Arena, b: &mut Builder, base: Value, exp: Expr, exp_v: Value) -> Value {
    match arena.as_number(exp) {
        Some(Number::Rational(1, 2)) => b.unary(UnaryOp::Sqrt, base),
        Some(Number::Rational(-1, 2)) => {
            let s = b.unary(UnaryOp::Sqrt, base);
            let one = b.constant(1.0);
            b.div(one, s)
        }
        Some(Number::Rational(n, 1)) if i32::try_from(n).is_ok() => b.powi(base, n),
        Some(Number::Float(x))
            if x == x.trunc() && x.abs() <= MAX_FLOAT_POWI as f64 && x != 0.0 =>
        {
            b.powi(base, x as i64)
        }
        _ => b.call2(MathFn2::Pow, base, exp_v),
    }
}
