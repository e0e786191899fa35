//! The f64 interpreter over the DAG: the reference semantics that compiled kernels are checked against.
//!
//! Semantics are IEEE 754 double precision, evaluated node by node in topological order:
//! NaN propagates through arithmetic and functions (`sqrt(-1) = NaN`, `log(0) = -inf`, `asin(2) = NaN`);
//! integer powers use `powi`, `x^(1/2)` is `sqrt(x)`, `x^(-1/2)` is `1/sqrt(x)`, other powers `powf`;
//! `min`/`max` return NaN if either argument is NaN; a comparison with NaN is false, so a
//! [`Select`](crate::Node::Select) then takes its `otherwise` branch; `sign(±0) = 0`.

use crate::arena::Arena;
use crate::error::{Result, SymError};
use crate::hash::FxHashMap;
use crate::node::{Expr, Node};
use crate::number::Number;

/// Values of atoms for evaluation.
pub type Binding = FxHashMap<Expr, f64>;

/// `base^exp` as the interpreter (and the compiled code) computes it.
pub fn pow_f64(base: f64, exp: Number) -> f64 {
    match exp {
        Number::Rational(1, 2) => base.sqrt(),
        Number::Rational(-1, 2) => 1.0 / base.sqrt(),
        Number::Rational(n, 1) if i32::try_from(n).is_ok() => base.powi(n as i32),
        e => base.powf(e.to_f64()),
    }
}

impl Arena {
    /// Evaluates `e` with atom values from `binding`.
    pub fn eval(&self, e: Expr, binding: &Binding) -> Result<f64> {
        Ok(self.eval_many(&[e], |a| binding.get(&a).copied())?[0])
    }

    /// Evaluates several expressions at once (shared subexpressions computed once); `value` gives
    /// each atom's value, or `None` if unbound (an error naming the atom).
    pub fn eval_many(
        &self,
        exprs: &[Expr],
        value: impl Fn(Expr) -> Option<f64>,
    ) -> Result<Vec<f64>> {
        let order = self.reachable(exprs);
        let mut v: FxHashMap<Expr, f64> = FxHashMap::default();
        v.reserve(order.len());
        for &e in &order {
            let node = self.node(e);
            let x = match &node {
                Node::Num(n) => n.to_f64(),
                Node::Symbol(_) | Node::Time | Node::Dynamic(..) => {
                    value(e).ok_or_else(|| SymError::UnboundAtom {
                        name: self.display(e).to_string(),
                    })?
                }
                Node::Add(xs) => xs.iter().map(|x| v[x]).sum(),
                Node::Mul(xs) => xs.iter().map(|x| v[x]).product(),
                Node::Pow(b, x) => match self.as_number(*x) {
                    Some(n) => pow_f64(v[b], n),
                    None => v[b].powf(v[x]),
                },
                Node::Func(f, x) => f.apply(v[x]),
                Node::Func2(f, a, b) => f.apply(v[a], v[b]),
                Node::Select {
                    cmp,
                    lhs,
                    rhs,
                    then,
                    otherwise,
                } => {
                    if cmp.holds(v[lhs], v[rhs]) {
                        v[then]
                    } else {
                        v[otherwise]
                    }
                }
            };
            v.insert(e, x);
        }
        Ok(exprs.iter().map(|e| v[e]).collect())
    }
}
