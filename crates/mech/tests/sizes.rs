//! Sizes of the derived equations: regressions of the frames Kane's method works in show up here as
//! larger DAGs (the values themselves are checked against SymPy in `sympy_refs.rs`).

use sinew_mech::{KanesMethod, World, models};

/// The arm-and-lever mechanics (`models::arm_lever`, without muscles), with its three dependent
/// speeds eliminated: the DAG operations of `mass_matrix_full` and `forcing_full` together, and of
/// the dynamic forcing row alone.
fn arm_lever_ops() -> (u64, u64) {
    let w = World::new();
    let arm = models::arm_lever(&w).unwrap();
    let [q1, q2, q3, q4] = arm.q;
    let [u1, u2, u3, u4] = arm.u;
    let n = arm.frames[0];
    let mut kane = KanesMethod::builder(n, [q1], [u1])
        .kd_eqs(arm.kd_eqs)
        .q_dependent([q2, q3, q4])
        .configuration_constraints(&arm.holonomic)
        .velocity_constraints(arm.holonomic.dt())
        .u_dependent([u2, u3, u4])
        .build()
        .unwrap();
    let [lever, u_arm, l_arm] = arm.bodies;
    kane.kanes_equations(&[lever.into(), u_arm.into(), l_arm.into()], &arm.loads)
        .unwrap();
    let a = w.arena();
    let mm = kane.mass_matrix_full().unwrap();
    let f = kane.forcing_full().unwrap();
    let mut all = mm.as_slice().to_vec();
    all.extend_from_slice(f.as_slice());
    let total = a.metrics(&all).dag_ops;
    let row = a.metrics(&[f.as_slice()[4]]).dag_ops;
    (total, row)
}

#[test]
fn arm_lever_equations_stay_small() {
    let (total, row) = arm_lever_ops();
    println!("arm_lever: (M, F) dag ops {total}, F[4] dag ops {row}");
    // Measured when Kane's method moved the angular quantities into each body's frame and chose
    // the frame of every dot product among its vectors' frames: 512 and 291 (655 and 344 before,
    // with everything rotated into N). A few operations of margin for unrelated simplifier changes.
    assert!(total <= 530, "(M, F) of arm_lever grew to {total} DAG operations");
    assert!(row <= 300, "F[4] of arm_lever grew to {row} DAG operations");
}
