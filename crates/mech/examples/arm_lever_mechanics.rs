//! The mechanics of SymPy's "Biomechanical Model Example" (the arm and lever) with sinew-mech,
//! built by `sinew_mech::models::arm_lever` line by line as the tutorial writes it, without the two
//! muscles: three holonomic
//! constraints, the lever's spring and damper, gravity on the arm.
//!
//! ```text
//! cargo run --release -p sinew-mech --example arm_lever_mechanics
//! ```
//!
//! Prints the tutorial's 4×4 `kane.mass_matrix` at its initial state (the printout
//! `[[0.00333333 -0.15174161 -0.00109772 -0.00152436] ...]`), which the muscles do not change.

use std::time::Instant;

use sinew_mech::{KanesMethod, MechError, World, models};

fn main() -> Result<(), MechError> {
    let start = Instant::now();
    let w = World::new();

    // Everything up to KanesMethod, line by line as the tutorial writes it (frames, points,
    // velocities, the holonomic constraints, inertias, bodies, gravity and the lever's resistance):
    let arm = models::arm_lever(&w)?;
    let [q1, q2, q3, q4] = arm.q;
    let [u1, u2, u3, u4] = arm.u;
    let [dx, dy, dz, la, lc, ld, ma, mc, md, g, k, c, _r] = arm.parameters;
    let n = arm.frames[0];
    let [_, p1, _, _, p4] = arm.points;
    println!("P1 velocity: {}", p1.vel(n)?); // - lA*u1(t)*A.x
    println!("P4 velocity: {}", p4.vel(n)?);
    let holonomic = arm.holonomic;
    let [lever, u_arm, l_arm] = arm.bodies;
    let loads = arm.loads;

    let mut kane = KanesMethod::builder(n, [q1], [u1])
        .kd_eqs(arm.kd_eqs)
        .q_dependent([q2, q3, q4])
        .configuration_constraints(&holonomic)
        .velocity_constraints(holonomic.dt())
        .u_dependent([u2, u3, u4])
        .build()?;
    kane.kanes_equations(&[lever.into(), u_arm.into(), l_arm.into()], &loads)?;
    let mm = kane.mass_matrix()?;
    let forcing = kane.forcing()?;
    let elapsed = start.elapsed();

    println!(
        "dynamic symbols in forcing: {}",
        forcing.find_dynamicsymbols().len()
    );
    let p_vals = [
        0.31, 0.15, -0.31, 0.2, 0.3, 0.3, 1.0, 2.3, 1.7, 9.81, 5.0, 0.5,
    ];
    let params = [dx, dy, dz, la, lc, ld, ma, mc, md, g, k, c];
    let q_vals = [
        0.08726646259971647,
        -0.010644176003745788,
        0.16491940548323492,
        1.54789984841225,
    ];
    let value = |e| {
        params
            .iter()
            .position(|&p| p == e)
            .map(|i| p_vals[i])
            .or_else(|| {
                [q1, q2, q3, q4]
                    .iter()
                    .position(|&q| q == e)
                    .map(|i| q_vals[i])
            })
            .or_else(|| [u1, u2, u3, u4].contains(&e).then_some(0.0))
    };
    let m = mm.eval(value)?;
    println!("mass_matrix at the tutorial's initial state:");
    for row in m.chunks(4) {
        println!("  {:>12.8?}", row);
    }
    println!("forcing (no muscles): {:?}", forcing.eval(value)?);
    println!("derived in {:.2} ms", elapsed.as_secs_f64() * 1e3);
    Ok(())
}
