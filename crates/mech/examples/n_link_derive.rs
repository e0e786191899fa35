//! Derives the n-link pendulum on a cart (PyDy's benchmark model) and reports the time and the size
//! of `mass_matrix_full` and `forcing_full`.
//!
//! ```text
//! cargo run --release -p sinew-mech --example n_link_derive -- 25
//! ```
//!
//! Prints a few human-readable lines, then one JSON line last:
//! `{"n": 25, "derive_s": ..., "dag_nodes": ..., "tree_ops": ...}` where `derive_s` is the wall time
//! from an empty world to `mass_matrix_full` and `forcing_full`, `dag_nodes` the distinct nodes
//! reachable from them, and `tree_ops` the operation count of the unshared trees (what SymPy's
//! `count_ops` would report).

use std::time::Instant;

use sinew_mech::World;
use sinew_mech::models::n_link_pendulum_on_cart;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("N must be a positive integer"))
        .unwrap_or(25);
    let start = Instant::now();
    let w = World::new();
    let model = n_link_pendulum_on_cart(&w, n, true, false).expect("model builds");
    let mm = model.kane.mass_matrix_full().expect("formed");
    let f = model.kane.forcing_full().expect("formed");
    let derive_s = start.elapsed().as_secs_f64();
    let roots: Vec<_> = mm.as_slice().iter().chain(f.as_slice()).copied().collect();
    let metrics = w.arena().metrics(&roots);
    println!("n-link pendulum on a cart, n = {n}: {} states", 2 * (n + 1));
    println!("derivation: {:.3} ms", derive_s * 1e3);
    println!(
        "mass_matrix_full + forcing_full: {} DAG nodes, {} DAG ops, {} tree ops; arena holds {} nodes",
        metrics.dag_nodes,
        metrics.dag_ops,
        metrics.tree_ops,
        w.arena().len()
    );
    println!(
        "{{\"n\": {n}, \"derive_s\": {derive_s:.6}, \"dag_nodes\": {}, \"tree_ops\": {}}}",
        metrics.dag_nodes, metrics.tree_ops
    );
}
