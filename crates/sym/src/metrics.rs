//! Size metrics: how big an expression is as a DAG and as the tree SymPy would store.

use crate::arena::Arena;
use crate::hash::FxHashMap;
use crate::node::{Expr, Node};

/// Sizes of a set of expressions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Metrics {
    /// Distinct nodes reachable (atoms and numbers included).
    pub dag_nodes: usize,
    /// Operations counted once per distinct node (what CSE'd code executes, before the IR's rewrites).
    pub dag_ops: u64,
    /// Operations counted over the unshared tree, as SymPy's `count_ops` sees it (an n-ary sum or
    /// product counts n − 1, any power, function or select 1). Saturates at `u64::MAX`.
    pub tree_ops: u64,
}

/// Operations performed by one node itself.
fn own_ops(node: &Node) -> u64 {
    match node {
        Node::Add(xs) | Node::Mul(xs) => xs.len() as u64 - 1,
        Node::Pow(..) | Node::Func(..) | Node::Func2(..) | Node::Select { .. } => 1,
        _ => 0,
    }
}

impl Arena {
    /// The metrics of `roots` taken together.
    pub fn metrics(&self, roots: &[Expr]) -> Metrics {
        let order = self.reachable(roots);
        let mut tree: FxHashMap<Expr, u64> = FxHashMap::default();
        let mut dag_ops = 0u64;
        for &e in &order {
            let t = self.with_node(e, |n| {
                let own = own_ops(n);
                dag_ops += own;
                let mut t = own;
                n.for_each_child(|c| t = t.saturating_add(tree[&c]));
                t
            });
            tree.insert(e, t);
        }
        let tree_ops = roots
            .iter()
            .fold(0u64, |acc, r| acc.saturating_add(tree[r]));
        Metrics {
            dag_nodes: order.len(),
            dag_ops,
            tree_ops,
        }
    }
}
