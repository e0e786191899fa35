//! The SymPy biomechanics tutorial's model (`sinew_bio::tutorial`): builds it, forms Kane's
//! equations and evaluates the forcing and activation dynamics at the tutorial's initial state.
//! `ExtensorPathway`, the tutorial's user-written pathway, is in `crates/bio/src/tutorial.rs`.

use std::error::Error;

use sinew_bio::tutorial::{PARAMETER_VALUES, arm_model};
use sinew_mech::World;
use sinew_sym::Expr;

fn main() -> Result<(), Box<dyn Error>> {
    let w = World::new();
    let start = std::time::Instant::now();
    let m = arm_model(&w)?;
    let built = start.elapsed();
    let a = w.arena();
    // The tutorial's initial configuration (q2…q4 solve the holonomic constraints), at rest, with
    // the biceps half activated and excited at 0.8.
    let q0 = [
        0.08726646259971647,
        -0.010644176007474032,
        0.16491940548292827,
        1.5478998484180497,
    ];
    let acts = [
        m.biceps.equations().activation(),
        m.triceps.equations().activation(),
    ];
    let excs = [
        m.biceps.equations().excitation(),
        m.triceps.equations().excitation(),
    ];
    let value = |e: Expr| -> Option<f64> {
        if let Some(i) = m.q.iter().position(|&q| q == e) {
            return Some(q0[i]);
        }
        // At rest: every speed and every coordinate rate (q̇ appears in the extension velocities)
        // is zero.
        if m.u.contains(&e) || m.q.iter().any(|&q| a.dt(q) == e) {
            return Some(0.0);
        }
        if let Some(i) = m.parameters.iter().position(|&p| p == e) {
            return Some(PARAMETER_VALUES[i]);
        }
        [
            (acts[0], 0.5),
            (acts[1], 0.3),
            (excs[0], 0.8),
            (excs[1], 0.1),
        ]
        .iter()
        .find(|(s, _)| *s == e)
        .map(|&(_, v)| v)
    };
    m.biceps.equations().validate(a, value)?;
    m.triceps.equations().validate(a, value)?;
    let forcing = m.kane.forcing()?.eval(value)?;
    let mut dadt = m.biceps.equations().rhs()?;
    dadt.extend(m.triceps.equations().rhs()?);
    let dadt = a.eval_many(&dadt, value)?;
    let tendon = [
        m.biceps.equations().outputs().tendon_force,
        m.triceps.equations().outputs().tendon_force,
    ];
    let tendon = a.eval_many(&tendon, value)?;
    let sizes = a.metrics(m.kane.forcing()?.as_slice());
    println!("forcing             = {forcing:?}");
    println!("d(a_biceps, a_triceps)/dt = {dadt:?}");
    println!("tendon forces (N)   = {tendon:?}");
    println!(
        "forcing size: {} DAG nodes, {} tree operations",
        sizes.dag_nodes, sizes.tree_ops
    );
    println!("model built and Kane's equations formed in {built:.2?}");
    Ok(())
}
