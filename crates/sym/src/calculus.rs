//! Differentiation: partial derivatives with respect to an atom, and the total time derivative.
//!
//! Both walk the DAG once in topological order and memoise per node, so differentiating a DAG costs
//! O(nodes), not O(tree size). Dynamic symbols are atoms for partial derivatives (`∂ q(t)/∂ q(t) = 1`,
//! `∂ q'(t)/∂ q(t) = 0`), as in Kane's method; the time derivative applies the chain rule
//! `d/dt q⁽ᵏ⁾(t) = q⁽ᵏ⁺¹⁾(t)`.

use crate::arena::Arena;
use crate::error::{Result, SymError};
use crate::hash::FxHashMap;
use crate::node::{Cmp, Expr, Func, Func2, Node};
use crate::number::Number;

/// What a derivative is taken with respect to.
#[derive(Clone, Copy)]
enum Wrt {
    Atom(Expr),
    Time,
}

impl Arena {
    /// `∂e/∂var`, where `var` must be an atom (a symbol, the time or a dynamic symbol).
    ///
    /// With respect to the time symbol this is the *partial* derivative (explicit `t` only); use
    /// [`Arena::dt`] for the total derivative.
    pub fn diff(&self, e: Expr, var: Expr) -> Result<Expr> {
        Ok(self.diff_many(&[e], var)?[0])
    }

    /// `∂eᵢ/∂var` for several expressions, sharing one memo table.
    pub fn diff_many(&self, exprs: &[Expr], var: Expr) -> Result<Vec<Expr>> {
        if !self.is_atom(var) {
            return Err(SymError::NotAnAtom {
                expr: self.display(var).to_string(),
            });
        }
        Ok(self.derive(exprs, Wrt::Atom(var)))
    }

    /// The total time derivative `d e / dt`.
    pub fn dt(&self, e: Expr) -> Expr {
        self.derive(&[e], Wrt::Time)[0]
    }

    /// The total time derivatives of several expressions, sharing one memo table.
    pub fn dt_many(&self, exprs: &[Expr]) -> Vec<Expr> {
        self.derive(exprs, Wrt::Time)
    }

    fn derive(&self, roots: &[Expr], wrt: Wrt) -> Vec<Expr> {
        let order = self.reachable(roots);
        let mut d: FxHashMap<Expr, Expr> = FxHashMap::default();
        d.reserve(order.len());
        let zero = self.int(0);
        let one = self.int(1);
        for &e in &order {
            let node = self.node(e);
            let de = match node {
                Node::Num(_) => zero,
                Node::Symbol(_) => match wrt {
                    Wrt::Atom(v) if v == e => one,
                    _ => zero,
                },
                Node::Time => match wrt {
                    Wrt::Atom(v) if v != e => zero,
                    _ => one,
                },
                Node::Dynamic(name, k) => match wrt {
                    Wrt::Atom(v) => {
                        if v == e {
                            one
                        } else {
                            zero
                        }
                    }
                    Wrt::Time => self.intern(Node::Dynamic(name, k + 1)),
                },
                Node::Add(xs) => self.sum(xs.iter().map(|x| d[x])),
                Node::Mul(xs) => {
                    let mut terms = Vec::with_capacity(xs.len());
                    for (i, x) in xs.iter().enumerate() {
                        let dx = d[x];
                        if dx == zero {
                            continue;
                        }
                        let others = xs
                            .iter()
                            .enumerate()
                            .filter(|&(j, _)| j != i)
                            .map(|(_, &y)| y);
                        let rest = self.product(others);
                        terms.push(self.mul(rest, dx));
                    }
                    self.sum(terms)
                }
                Node::Pow(b, x) => self.diff_pow(e, b, x, d[&b], d[&x]),
                Node::Func(f, x) => {
                    let dx = d[&x];
                    if dx == zero {
                        zero
                    } else {
                        let fp = self.func_derivative(f, x, e);
                        self.mul(fp, dx)
                    }
                }
                Node::Func2(f, a, b) => self.diff_func2(f, a, b, d[&a], d[&b]),
                Node::Select {
                    cmp,
                    lhs,
                    rhs,
                    then,
                    otherwise,
                } => {
                    // Piecewise derivative, valid away from the switching set.
                    self.select(cmp, lhs, rhs, d[&then], d[&otherwise])
                }
            };
            d.insert(e, de);
        }
        roots.iter().map(|r| d[r]).collect()
    }

    /// `d(b^x)` given `db` and `dx`; `e` is `b^x` itself.
    fn diff_pow(&self, e: Expr, b: Expr, x: Expr, db: Expr, dx: Expr) -> Expr {
        let zero = self.int(0);
        let mut terms = Vec::new();
        if db != zero {
            // x · b^(x−1) · db
            let xm1 = self.sub(x, self.int(1));
            let p = self.pow(b, xm1);
            terms.push(self.product([x, p, db]));
        }
        if dx != zero {
            // b^x · log(b) · dx
            terms.push(self.product([e, self.log(b), dx]));
        }
        self.sum(terms)
    }

    /// `f'(x)`; `fx` is `f(x)` itself (reused by exp, tan, tanh).
    fn func_derivative(&self, f: Func, x: Expr, fx: Expr) -> Expr {
        let one = self.int(1);
        let x2 = self.powi(x, 2);
        let half = self.number(Number::Rational(-1, 2));
        match f {
            Func::Sin => self.cos(x),
            Func::Cos => self.neg(self.sin(x)),
            Func::Tan => self.add(one, self.powi(fx, 2)),
            Func::Asin => self.pow(self.sub(one, x2), half),
            Func::Acos => self.neg(self.pow(self.sub(one, x2), half)),
            Func::Atan => self.recip(self.add(one, x2)),
            Func::Sinh => self.cosh(x),
            Func::Cosh => self.sinh(x),
            Func::Tanh => self.sub(one, self.powi(fx, 2)),
            Func::Asinh => self.pow(self.add(x2, one), half),
            Func::Acosh => self.pow(self.sub(x2, one), half),
            Func::Atanh => self.recip(self.sub(one, x2)),
            Func::Exp => fx,
            Func::Log => self.recip(x),
            Func::Abs => self.sign(x),
            Func::Sign => self.int(0),
        }
    }

    fn diff_func2(&self, f: Func2, a: Expr, b: Expr, da: Expr, db: Expr) -> Expr {
        match f {
            Func2::Atan2 => {
                // d atan2(y, x) = (x dy − y dx) / (x² + y²)
                let num = self.sub(self.mul(b, da), self.mul(a, db));
                let den = self.add(self.powi(a, 2), self.powi(b, 2));
                self.div(num, den)
            }
            Func2::Min => self.select(Cmp::Le, a, b, da, db),
            Func2::Max => self.select(Cmp::Ge, a, b, da, db),
        }
    }
}
