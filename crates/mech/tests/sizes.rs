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
    // Measured when Kane's method moved the angular quantities into each body's frame and took
    // the other dot products in a frame among their parts' (at most 2 rotations): 490 and 276 (655
    // and 344 with everything rotated into N; 538 and 320 with only the angular quantities moved).
    // A few operations of margin for unrelated simplifier changes.
    assert!(
        total <= 500,
        "(M, F) of arm_lever grew to {total} DAG operations"
    );
    assert!(row <= 285, "F[4] of arm_lever grew to {row} DAG operations");
}

/// A chain keeps its far-flung dot products in the inertial frame, where each link's rotation is
/// computed once: taking the dot products of a chain point's velocity (parts in every link frame
/// above it) in a frame among its parts instead needs a rotation between each pair of links, and
/// doubled the 10-link DAG (without the `MAX_DOT_ROTATIONS` cut: 2,957 operations here; the 25-link
/// chain's 2,655 DAG nodes became 9,851).
#[test]
fn chain_equations_stay_linear_in_links() {
    let w = World::new();
    let m = models::n_link_pendulum_on_cart(&w, 10, false, false).unwrap();
    let a = w.arena();
    let mut all = m.kane.mass_matrix_full().unwrap().as_slice().to_vec();
    all.extend_from_slice(m.kane.forcing_full().unwrap().as_slice());
    let ops = a.metrics(&all).dag_ops;
    println!("10-link chain: (M, F) dag ops {ops}");
    // 1,575 measured with the cut at 2 rotations (1,417 with every such product in N); a few
    // operations of margin for unrelated simplifier changes.
    assert!(
        ops <= 1_600,
        "(M, F) of the 10-link chain grew to {ops} DAG operations"
    );
}

/// A body at the end of three rotations (`N →y B →z C →y D`) spinning about a fixed point: with
/// its angular velocity, partial angular velocities and inertia taken in its own frame `D`, the
/// mass matrix entries are the moments of inertia projected on the joint axes as seen in `D`
/// (`∂ω/∂u3 = C.y = D.y`, so `MM₃₃ = Iyy` exactly, and `∂ω/∂u2 = B.z = C.z` has the components
/// `(−sin q3, 0, cos q3)` in `D`), not products of the rotations from `N`.
#[test]
fn angular_quantities_are_taken_in_the_body_frame() {
    use sinew_mech::{Inertia, RigidBody, inertia_principal};
    let w = World::new();
    let a = w.arena();
    let q = w.dynamicsymbols_vec("q1:4");
    let u = w.dynamicsymbols_vec("u1:4");
    let [m, ixx, iyy, izz] = w.symbols("m, Ixx, Iyy, Izz");
    let [n, b, c, d] = w.frames("N, B, C, D");
    b.orient_axis(n, q[0], n.y()).unwrap();
    c.orient_axis(b, q[1], b.z()).unwrap();
    d.orient_axis(c, q[2], c.y()).unwrap();
    b.set_ang_vel(n, u[0] * n.y());
    c.set_ang_vel(b, u[1] * b.z());
    d.set_ang_vel(c, u[2] * c.y());
    let o = w.point("O");
    o.set_vel(n, w.zero());
    let body = RigidBody::new(
        "D",
        o,
        d,
        m,
        Inertia::new(inertia_principal(d, ixx, iyy, izz), o),
    );
    let kd: Vec<_> = (0..3).map(|i| a.sub(u[i], a.dt(q[i]))).collect();
    let mut kane = KanesMethod::builder(n, &q, &u).kd_eqs(kd).build().unwrap();
    kane.kanes_equations(&[body.into()], &[]).unwrap();
    let mm = kane.mass_matrix().unwrap();
    assert_eq!(mm[(2, 2)], iyy, "MM33 = {}", a.display(mm[(2, 2)]));
    assert_eq!(mm[(1, 2)], a.int(0));
    let (s3, c3) = (a.sin(q[2]), a.cos(q[2]));
    let want = a.add(a.mul(ixx, a.powi(s3, 2)), a.mul(izz, a.powi(c3, 2)));
    assert_eq!(mm[(1, 1)], want, "MM22 = {}", a.display(mm[(1, 1)]));
}
