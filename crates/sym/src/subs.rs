//! Substitution of atoms by expressions, memoised over the DAG.

use crate::arena::Arena;
use crate::hash::FxHashMap;
use crate::node::{Expr, Node};

impl Arena {
    /// Replaces every occurrence of each key of `map` by its value (keys are usually atoms, e.g.
    /// `q'(t) → u(t)`; any node can be a key). One walk in topological order, O(nodes).
    pub fn subs(&self, e: Expr, map: &FxHashMap<Expr, Expr>) -> Expr {
        self.subs_many(&[e], map)[0]
    }

    /// [`Arena::subs`] for several expressions sharing one memo table.
    pub fn subs_many(&self, exprs: &[Expr], map: &FxHashMap<Expr, Expr>) -> Vec<Expr> {
        if map.is_empty() {
            return exprs.to_vec();
        }
        let order = self.reachable(exprs);
        let mut out: FxHashMap<Expr, Expr> = FxHashMap::default();
        out.reserve(order.len());
        for &e in &order {
            if let Some(&v) = map.get(&e) {
                out.insert(e, v);
                continue;
            }
            let node = self.node(e);
            let new = self.rebuild(&node, |c| out[&c]);
            out.insert(e, new.unwrap_or(e));
        }
        exprs.iter().map(|e| out[e]).collect()
    }

    /// Rebuilds `node` with each child `c` replaced by `f(c)`, through the canonicalising
    /// constructors. `None` when no child changed (the node is reused as it is).
    pub fn rebuild(&self, node: &Node, f: impl Fn(Expr) -> Expr) -> Option<Expr> {
        let mut changed = false;
        let mut g = |c: Expr| {
            let n = f(c);
            changed |= n != c;
            n
        };
        let e = match node {
            Node::Num(_) | Node::Symbol(_) | Node::Time | Node::Dynamic(..) => return None,
            Node::Add(xs) => {
                let v: Vec<Expr> = xs.iter().map(|&x| g(x)).collect();
                if !changed {
                    return None;
                }
                self.sum(v)
            }
            Node::Mul(xs) => {
                let v: Vec<Expr> = xs.iter().map(|&x| g(x)).collect();
                if !changed {
                    return None;
                }
                self.product(v)
            }
            Node::Pow(a, b) => {
                let (a, b) = (g(*a), g(*b));
                if !changed {
                    return None;
                }
                self.pow(a, b)
            }
            Node::Func(fun, a) => {
                let a = g(*a);
                if !changed {
                    return None;
                }
                self.func(*fun, a)
            }
            Node::Func2(fun, a, b) => {
                let (a, b) = (g(*a), g(*b));
                if !changed {
                    return None;
                }
                self.func2(*fun, a, b)
            }
            Node::Select {
                cmp,
                lhs,
                rhs,
                then,
                otherwise,
            } => {
                let (l, r, t, o) = (g(*lhs), g(*rhs), g(*then), g(*otherwise));
                if !changed {
                    return None;
                }
                self.select(*cmp, l, r, t, o)
            }
        };
        Some(e)
    }
}
