//! The scale benchmark of the mechanics pipeline: PyDy's n-link pendulum on a cart, derived with
//! Kane's method, compiled to native kernels, and its explicit right-hand side timed. SymPy needs
//! 27.9 s to derive n = 25 and 88 s more to `lambdify` it (sympy#24743).
//!
//! `cargo run --release --example n_link_pendulum -- 25` prints a summary and, last, one JSON line
//! `{"n", "derive_s", "compile_s", "dag_nodes", "ir_ops", "rhs_eval_ns"}`.

use std::error::Error;
use std::time::Instant;

use sinew::ode::System;
use sinew::{BuildOptions, CompiledModel, ModelParts, ModelSystem, OdeModel};
use sinew_mech::World;
use sinew_mech::models::n_link_pendulum_on_cart;

fn main() -> Result<(), Box<dyn Error>> {
    let n: usize = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|_| format!("the number of links must be a positive integer, got `{s}`"))?,
        None => 25,
    };
    if n == 0 {
        return Err("the number of links must be positive".into());
    }
    let start = Instant::now();
    let w = World::new();
    let parts = {
        let m = n_link_pendulum_on_cart(&w, n, false, false)?;
        let states: Vec<_> = m.q.iter().chain(&m.u).copied().collect();
        ModelParts {
            name: format!("n_link_pendulum_on_cart_{n}"),
            parameter_values: vec![1.0; m.parameters.len()],
            initial_state: (0..states.len())
                .map(|i| if i <= n && i > 0 { 0.1 } else { 0.0 })
                .collect(),
            mass_matrix: m.kane.mass_matrix_full()?.to_rows(),
            forcing: m.kane.forcing_full()?.into_vec(),
            states,
            parameters: m.parameters.clone(),
            ..ModelParts::default()
        }
    };
    let model = OdeModel::from_parts(w.into_arena(), parts)?;
    let derive_s = start.elapsed().as_secs_f64();
    let roots: Vec<_> = model
        .mass_matrix
        .iter()
        .flatten()
        .chain(&model.forcing)
        .copied()
        .collect();
    let metrics = model.arena.metrics(&roots);

    let compiled = CompiledModel::build(&model, BuildOptions { jacobian: false })?;
    let compile_s = compiled.lower_s + compiled.compile_s;
    let ir_ops = compiled.mass_forcing_ops.operations();

    let mut sys = ModelSystem::new(
        &compiled,
        &compiled.parameter_values,
        sinew::InputSchedule::constant(Vec::new()),
    );
    let x = compiled.initial_state.clone();
    let mut dx = vec![0.0; x.len()];
    let reps = 2000;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..reps {
            sys.rhs(0.0, &x, &mut dx);
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / reps as f64);
    }
    println!(
        "n = {n}: derived in {:.1} ms ({} DAG nodes, {} tree operations), lowered + compiled in {:.1} ms ({} IR operations), rhs {:.0} ns",
        derive_s * 1e3,
        metrics.dag_nodes,
        metrics.tree_ops,
        compile_s * 1e3,
        ir_ops,
        best
    );
    println!(
        "{}",
        serde_json::json!({
            "n": n, "derive_s": derive_s, "compile_s": compile_s, "dag_nodes": metrics.dag_nodes,
            "ir_ops": ir_ops, "rhs_eval_ns": best,
        })
    );
    Ok(())
}
