//! The hash-consing arena: every distinct node is stored once and named by an [`Expr`] id.

use std::cell::RefCell;

use crate::error::{Result, SymError};
use crate::hash::FxHashMap;
use crate::node::{Expr, Name, Node};
use crate::number::Number;

/// The store of all expressions of a model.
///
/// Building the same expression twice yields the same id, so structurally equal subexpressions are
/// shared and equality is an id comparison. Methods take `&self` (the tables sit behind a `RefCell`),
/// so calls nest: `a.add(a.mul(x, y), z)`. An arena is `Send` but not `Sync`: symbolic work happens on
/// one thread; compiled kernels are what threads share.
///
/// ```
/// use sinew_sym::Arena;
/// let a = Arena::new();
/// let x = a.symbol("x");
/// let e1 = a.add(a.mul(a.int(2), x), a.mul(a.int(3), x));
/// assert_eq!(e1, a.mul(a.int(5), x)); // 2*x + 3*x -> 5*x
/// assert_eq!(a.mul(x, x), a.pow(x, a.int(2)));
/// ```
#[derive(Default)]
pub struct Arena {
    inner: RefCell<Inner>,
}

#[derive(Default)]
struct Inner {
    nodes: Vec<Node>,
    index: FxHashMap<Node, Expr>,
    names: Vec<String>,
    name_index: FxHashMap<String, Name>,
}

impl Arena {
    /// An empty arena.
    pub fn new() -> Arena {
        Arena::default()
    }

    /// Number of distinct nodes stored.
    pub fn len(&self) -> usize {
        self.inner.borrow().nodes.len()
    }

    /// True if no node has been created.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A copy of the node behind `e`.
    pub fn node(&self, e: Expr) -> Node {
        self.inner.borrow().nodes[e.index()].clone()
    }

    /// Runs `f` on the node behind `e` without cloning it.
    pub fn with_node<R>(&self, e: Expr, f: impl FnOnce(&Node) -> R) -> R {
        f(&self.inner.borrow().nodes[e.index()])
    }

    /// The text of an interned name.
    pub fn name_str(&self, n: Name) -> String {
        self.inner.borrow().names[n.0 as usize].clone()
    }

    /// Interns a name.
    pub fn name(&self, s: &str) -> Name {
        let mut inner = self.inner.borrow_mut();
        if let Some(&n) = inner.name_index.get(s) {
            return n;
        }
        let n = Name(inner.names.len() as u32);
        inner.names.push(s.to_owned());
        inner.name_index.insert(s.to_owned(), n);
        n
    }

    /// Interns an already canonical node.
    pub(crate) fn intern(&self, node: Node) -> Expr {
        let mut inner = self.inner.borrow_mut();
        if let Some(&e) = inner.index.get(&node) {
            return e;
        }
        let id = u32::try_from(inner.nodes.len()).expect("more than 2^32 expression nodes");
        let e = Expr(id);
        inner.nodes.push(node.clone());
        inner.index.insert(node, e);
        e
    }

    /// The numeric value of `e` if it is a constant node.
    pub fn as_number(&self, e: Expr) -> Option<Number> {
        self.with_node(e, |n| match n {
            Node::Num(x) => Some(*x),
            _ => None,
        })
    }

    /// True if `e` is a symbol, the time, or a dynamic symbol.
    pub fn is_atom(&self, e: Expr) -> bool {
        self.with_node(e, Node::is_atom)
    }

    // ---- atoms and numbers ----

    /// A numeric constant.
    pub fn number(&self, x: Number) -> Expr {
        self.intern(Node::Num(x))
    }

    /// The exact integer `n`.
    pub fn int(&self, n: i64) -> Expr {
        self.number(Number::int(n))
    }

    /// The exact rational `num/den` in lowest terms.
    pub fn rational(&self, num: i64, den: i64) -> Result<Expr> {
        Number::rational(num, den)
            .map(|n| self.number(n))
            .ok_or(SymError::ZeroDenominator { num })
    }

    /// The float constant `x`.
    pub fn float(&self, x: f64) -> Expr {
        self.number(Number::Float(x))
    }

    /// The constant symbol (parameter) called `name`.
    pub fn symbol(&self, name: &str) -> Expr {
        let n = self.name(name);
        self.intern(Node::Symbol(n))
    }

    /// The time symbol `t`.
    pub fn time(&self) -> Expr {
        self.intern(Node::Time)
    }

    /// The dynamic symbol `name(t)`.
    pub fn dynamic(&self, name: &str) -> Expr {
        self.dynamic_derivative(name, 0)
    }

    /// The `order`-th time derivative of the dynamic symbol `name(t)`.
    pub fn dynamic_derivative(&self, name: &str, order: u32) -> Expr {
        let n = self.name(name);
        self.intern(Node::Dynamic(n, order))
    }

    /// Every node reachable from `roots`, in ascending id order (a topological order: children first).
    pub fn reachable(&self, roots: &[Expr]) -> Vec<Expr> {
        let inner = self.inner.borrow();
        let mut seen = vec![false; inner.nodes.len()];
        let mut stack: Vec<Expr> = Vec::new();
        let mut out = Vec::new();
        for &r in roots {
            if !seen[r.index()] {
                seen[r.index()] = true;
                stack.push(r);
            }
        }
        while let Some(e) = stack.pop() {
            out.push(e);
            inner.nodes[e.index()].for_each_child(|c| {
                if !seen[c.index()] {
                    seen[c.index()] = true;
                    stack.push(c);
                }
            });
        }
        out.sort_unstable();
        out
    }

    /// The atoms (symbols, time, dynamic symbols) that `roots` depend on, ascending.
    pub fn atoms(&self, roots: &[Expr]) -> Vec<Expr> {
        self.reachable(roots)
            .into_iter()
            .filter(|&e| self.is_atom(e))
            .collect()
    }
}
