//! Parameter bookkeeping: which constant symbols a set of expressions depends on.

use sinew_sym::{Arena, Expr, FxHashSet, Node};

/// The constant symbols (not dynamic symbols, not the time) that `exprs` depend on, each once, in
/// the order the expressions list them (SymPy's `p`/`constants` order).
pub(crate) fn constant_symbols(a: &Arena, exprs: &[Expr]) -> Vec<Expr> {
    let mut seen = FxHashSet::default();
    let mut out = Vec::new();
    for &e in exprs {
        for atom in a.atoms(&[e]) {
            if matches!(a.node(atom), Node::Symbol(_)) && seen.insert(atom) {
                out.push(atom);
            }
        }
    }
    out
}

/// `constant_symbols(candidates)` restricted to the symbols that `used` depends on.
pub(crate) fn used_constant_symbols(a: &Arena, candidates: &[Expr], used: &[Expr]) -> Vec<Expr> {
    let in_use: FxHashSet<Expr> = a.atoms(used).into_iter().collect();
    constant_symbols(a, candidates)
        .into_iter()
        .filter(|s| in_use.contains(s))
        .collect()
}

/// The numeric value of `e` if it is a number.
pub(crate) fn numeric(a: &Arena, e: Expr) -> Option<f64> {
    a.as_number(e).map(|n| n.to_f64())
}
