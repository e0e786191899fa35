//! The mechanics of SymPy's "Biomechanical Model Example" (the arm and lever), written with
//! sinew-mech line by line as the tutorial writes it, without the two muscles: three holonomic
//! constraints, the lever's spring and damper, gravity on the arm.
//!
//! ```text
//! cargo run --release -p sinew-mech --example arm_lever
//! ```
//!
//! Prints the tutorial's 4×4 `kane.mass_matrix` at its initial state (the printout
//! `[[0.00333333 -0.15174161 -0.00109772 -0.00152436] ...]`), which the muscles do not change.

use std::time::Instant;

use sinew_mech::{Inertia, KanesMethod, Load, MechError, RigidBody, World, inertia_principal};

fn main() -> Result<(), MechError> {
    let start = Instant::now();
    let w = World::new();
    let a = w.arena();
    let x = |e| w.ex(e);

    // q1, q2, q3, q4 = me.dynamicsymbols('q1, q2, q3, q4', real=True) ...
    let [q1, q2, q3, q4] = w.dynamicsymbols("q1, q2, q3, q4");
    let [u1, u2, u3, u4] = w.dynamicsymbols("u1, u2, u3, u4");
    let [dx, dy, dz] = w.symbols("dx, dy, dz");
    let [la, lc, ld] = w.symbols("lA, lC, lD");
    let [ma, mc, md] = w.symbols("mA, mC, mD");
    let [g, k, c, _r] = w.symbols("g, k, c, r");

    // N, A, B, C, D = sm.symbols('N, A, B, C, D', cls=me.ReferenceFrame) ...
    let [n, fa, fb, fc, fd] = w.frames("N, A, B, C, D");
    let [o, p1, p2, p3, p4] = w.points("O, P1, P2, P3, P4");
    let [ao, co, cm, dm, do_] = w.points("Ao, Co, Cm, Dm, Do");

    fa.orient_axis(n, q1, n.z())?; // A.orient_axis(N, q1, N.z)
    fb.orient_axis(n, q2, n.y())?;
    fc.orient_axis(fb, q3, fb.z())?;
    fd.orient_axis(fc, q4, fc.y())?;
    fa.set_ang_vel(n, u1 * n.z()); // A.set_ang_vel(N, u1*N.z)
    fb.set_ang_vel(n, u2 * n.y());
    fc.set_ang_vel(fb, u3 * fb.z());
    fd.set_ang_vel(fc, u4 * fc.y());

    ao.set_pos(o, dx * n.x()); // Ao.set_pos(O, dx*N.x)
    p1.set_pos(ao, la * fa.y());
    p2.set_pos(o, dy * n.y() + dz * n.z());
    co.set_pos(p2, x(lc) / 2i64 * fc.z());
    cm.set_pos(p2, x(lc) / 3i64 * fc.z());
    p3.set_pos(p2, lc * fc.z());
    dm.set_pos(p3, x(ld) / 3i64 * fd.z());
    do_.set_pos(p3, x(ld) / 2i64 * fd.z());
    p4.set_pos(p3, ld * fd.z());
    o.set_vel(n, w.zero()); // O.set_vel(N, 0)
    ao.set_vel(n, w.zero());
    println!("P1 velocity: {}", p1.v2pt_theory(ao, n, fa)?); // - lA*u1(t)*A.x
    p2.set_vel(n, w.zero());
    co.v2pt_theory(p2, n, fc)?;
    cm.v2pt_theory(p2, n, fc)?;
    p3.v2pt_theory(p2, n, fc)?;
    dm.v2pt_theory(p3, n, fd)?;
    do_.v2pt_theory(p3, n, fd)?;
    println!("P4 velocity: {}", p4.v2pt_theory(p3, n, fd)?);

    // holonomic = (P4.pos_from(O) - P1.pos_from(O)).to_matrix(N)
    let holonomic = (p4.pos_from(o)? - p1.pos_from(o)?).to_matrix(n)?;

    // IA = me.Inertia(me.inertia(A, mA/12*lA**2, mA/2*lA**2, mA/12*lA**2), Ao) ...
    let sq = |l| x(l).powi(2);
    let ia = inertia_principal(
        fa,
        (x(ma) / 12i64 * sq(la)).id(),
        (x(ma) / 2i64 * sq(la)).id(),
        (x(ma) / 12i64 * sq(la)).id(),
    );
    let ic = inertia_principal(
        fc,
        (x(mc) / 12i64 * sq(lc)).id(),
        (x(mc) / 12i64 * sq(lc)).id(),
        (x(mc) / 2i64 * sq(lc)).id(),
    );
    let id = inertia_principal(
        fd,
        (x(md) / 12i64 * sq(ld)).id(),
        (x(md) / 12i64 * sq(ld)).id(),
        (x(md) / 2i64 * sq(ld)).id(),
    );
    let lever = RigidBody::new("lever", ao, fa, ma, Inertia::new(ia, ao));
    let u_arm = RigidBody::new("upper arm", co, fc, mc, Inertia::new(ic, co));
    let l_arm = RigidBody::new("lower arm", do_, fd, md, Inertia::new(id, do_));

    // gravC = me.Force(u_arm, mC*g*N.z); lever_resistance = me.Torque(A, (-k*q1 - c*u1)*N.z)
    let grav_c = Load::force(&u_arm, x(mc) * g * n.z());
    let grav_d = Load::force(&l_arm, x(md) * g * n.z());
    let lever_resistance = Load::torque(fa, (-x(k) * q1 - x(c) * u1) * n.z());
    let loads = [lever_resistance, grav_c, grav_d];

    let mut kane = KanesMethod::builder(n, [q1], [u1])
        .kd_eqs([
            a.sub(u1, a.dt(q1)),
            a.sub(u2, a.dt(q2)),
            a.sub(u3, a.dt(q3)),
            a.sub(u4, a.dt(q4)),
        ])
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
