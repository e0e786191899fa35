//! Benchmark models, as `pydy.models` and `sympy.physics.mechanics.models` provide them.

use sinew_sym::Expr;

use crate::body::{Body, Particle};
use crate::error::Result;
use crate::kane::KanesMethod;
use crate::loads::Load;
use crate::world::World;

/// A model with its equations formed, and the symbols it is made of (in the order SymPy's
/// generator lists them).
pub struct Model<'w> {
    /// Kane's method, after `kanes_equations`.
    pub kane: KanesMethod<'w>,
    /// Coordinates.
    pub q: Vec<Expr>,
    /// Speeds.
    pub u: Vec<Expr>,
    /// Constant parameters.
    pub parameters: Vec<Expr>,
    /// Specified inputs (functions of time that are not states).
    pub specified: Vec<Expr>,
}

/// PyDy's `n_link_pendulum_on_cart(n, cart_force, joint_torques)`: a cart (particle `m0` at
/// `q0·I.x`) carrying a chain of `n` massless links of lengths `l0…l(n−1)` with point masses
/// `m1…mn`, each link's angle `q(i+1)` measured from the inertial frame `I` about `I.z`, gravity
/// `−g I.y`, speeds `u = q̇`. With `cart_force` a specified force `F(t)·I.x` acts on the cart; with
/// `joint_torques` specified torques `T1(t)…Tn(t)` act between consecutive links (PyDy's sign
/// pattern).
///
/// # Panics
/// If `n == 0`.
pub fn n_link_pendulum_on_cart(
    w: &World,
    n: usize,
    cart_force: bool,
    joint_torques: bool,
) -> Result<Model<'_>> {
    assert!(n > 0, "the number of links must be positive");
    let a = w.arena();
    let q = w.dynamicsymbols_vec(&format!("q:{}", n + 1));
    let u = w.dynamicsymbols_vec(&format!("u:{}", n + 1));
    let torques = if joint_torques {
        w.dynamicsymbols_vec(&format!("T1:{}", n + 1))
    } else {
        Vec::new()
    };
    let m = w.symbols_vec(&format!("m:{}", n + 1));
    let l = w.symbols_vec(&format!("l:{n}"));
    let g = a.symbol("g");
    let frame_i = w.frame("I");
    let o = w.point("O");
    o.set_vel(frame_i, w.zero());
    let p0 = w.point("P0");
    p0.set_pos(o, q[0] * frame_i.x());
    p0.set_vel(frame_i, u[0] * frame_i.x());
    let weight = |mass: Expr| -(frame_i.y() * a.mul(mass, g));
    let mut points = vec![p0];
    let mut particles: Vec<Body<'_>> = vec![Particle::new("Pa0", p0, m[0]).into()];
    let mut loads = vec![Load::force(p0, weight(m[0]))];
    let mut kd = vec![a.sub(a.dt(q[0]), u[0])];
    let mut specified = Vec::new();
    for i in 0..n {
        let bi = w.frame(&format!("B{i}"));
        bi.orient_axis(frame_i, q[i + 1], frame_i.z())?;
        bi.set_ang_vel(frame_i, u[i + 1] * frame_i.z());
        let prev = points[points.len() - 1];
        let pi = prev.locatenew(&format!("P{}", i + 1), l[i] * bi.y());
        pi.v2pt_theory(prev, frame_i, bi)?;
        points.push(pi);
        particles.push(Particle::new(&format!("Pa{}", i + 1), pi, m[i + 1]).into());
        loads.push(Load::force(pi, weight(m[i + 1])));
        if joint_torques {
            specified.push(torques[i]);
            if i == 0 {
                loads.push(Load::torque(frame_i, -(torques[i] * frame_i.z())));
            }
            if i == n - 1 {
                loads.push(Load::torque(bi, torques[i] * frame_i.z()));
            } else {
                let t = a.sub(torques[i], torques[i + 1]);
                loads.push(Load::torque(bi, t * frame_i.z()));
            }
        }
        kd.push(a.sub(a.dt(q[i + 1]), u[i + 1]));
    }
    if cart_force {
        let f = a.dynamic("F");
        loads.push(Load::force(p0, f * frame_i.x()));
        specified.push(f);
    }
    let mut kane = KanesMethod::builder(frame_i, &q, &u).kd_eqs(kd).build()?;
    kane.kanes_equations(&particles, &loads)?;
    let mut parameters = m;
    parameters.extend(l);
    parameters.push(g);
    Ok(Model {
        kane,
        q,
        u,
        parameters,
        specified,
    })
}

/// The mechanics of SymPy's ["Biomechanical Model Example"] (an arm pressing a lever), built line
/// by line as the tutorial builds it, without its muscles and before Kane's method: the one
/// definition that the muscle model of `sinew-bio`'s tutorial, this crate's `arm_lever_mechanics` example and
/// the mechanics tests share.
///
/// ["Biomechanical Model Example"]: https://docs.sympy.org/latest/tutorials/physics/biomechanics/biomechanical-model-example.html
pub struct ArmLever<'w> {
    /// `[q1, q2, q3, q4]`: the lever angle, then the shoulder (two) and elbow angles.
    pub q: [Expr; 4],
    /// `[u1, u2, u3, u4] = q̇`.
    pub u: [Expr; 4],
    /// `dx, dy, dz, lA, lC, lD, mA, mC, mD, g, k, c, r`, in the tutorial's order.
    pub parameters: [Expr; 13],
    /// Frames `N, A, B, C, D` (inertial, lever, shoulder, upper arm, lower arm).
    pub frames: [crate::Frame<'w>; 5],
    /// Points `O, P1, P2, P3, P4` (origin, lever handle, shoulder, elbow, hand).
    pub points: [crate::Point<'w>; 5],
    /// Points `Ao, Co, Cm, Dm, Do` (lever axle, upper-arm centre, muscle attachments, lower-arm
    /// centre).
    pub centres: [crate::Point<'w>; 5],
    /// The lever, the upper arm and the lower arm.
    pub bodies: [crate::RigidBody<'w>; 3],
    /// The lever's spring and damper torque, gravity on the upper and on the lower arm.
    pub loads: [Load<'w>; 3],
    /// The three holonomic constraints: the hand `P4` on the lever handle `P1`.
    pub holonomic: crate::Matrix<'w>,
    /// The kinematic differential equations `uᵢ − q̇ᵢ`.
    pub kd_eqs: [Expr; 4],
}

/// Builds [`ArmLever`] in world `w`.
pub fn arm_lever(w: &World) -> Result<ArmLever<'_>> {
    use crate::{Inertia, RigidBody, inertia_principal};
    let a = w.arena();
    let x = |e: Expr| w.ex(e);
    // q1, q2, q3, q4 = me.dynamicsymbols('q1, q2, q3, q4', real=True), likewise u1..u4
    let [q1, q2, q3, q4] = w.dynamicsymbols("q1, q2, q3, q4");
    let [u1, u2, u3, u4] = w.dynamicsymbols("u1, u2, u3, u4");
    let [dx, dy, dz] = w.symbols("dx, dy, dz");
    let [la, lc, ld] = w.symbols("lA, lC, lD");
    let [ma, mc, md] = w.symbols("mA, mC, mD");
    let [g, k, c, r] = w.symbols("g, k, c, r");

    let [n, fa, fb, fc, fd] = w.frames("N, A, B, C, D");
    let [o, p1, p2, p3, p4] = w.points("O, P1, P2, P3, P4");
    let [ao, co, cm, dm, do_] = w.points("Ao, Co, Cm, Dm, Do");

    // A.orient_axis(N, q1, N.z); B.orient_axis(N, q2, N.y); C.orient_axis(B, q3, B.z);
    // D.orient_axis(C, q4, C.y), and the angular velocities in the speeds
    fa.orient_axis(n, q1, n.z())?;
    fb.orient_axis(n, q2, n.y())?;
    fc.orient_axis(fb, q3, fb.z())?;
    fd.orient_axis(fc, q4, fc.y())?;
    fa.set_ang_vel(n, u1 * n.z());
    fb.set_ang_vel(n, u2 * n.y());
    fc.set_ang_vel(fb, u3 * fb.z());
    fd.set_ang_vel(fc, u4 * fc.y());

    ao.set_pos(o, dx * n.x());
    p1.set_pos(ao, la * fa.y());
    p2.set_pos(o, dy * n.y() + dz * n.z());
    co.set_pos(p2, x(lc) / 2i64 * fc.z());
    cm.set_pos(p2, x(lc) / 3i64 * fc.z());
    p3.set_pos(p2, lc * fc.z());
    dm.set_pos(p3, x(ld) / 3i64 * fd.z());
    do_.set_pos(p3, x(ld) / 2i64 * fd.z());
    p4.set_pos(p3, ld * fd.z());
    o.set_vel(n, w.zero());
    ao.set_vel(n, w.zero());
    p1.v2pt_theory(ao, n, fa)?;
    p2.set_vel(n, w.zero());
    co.v2pt_theory(p2, n, fc)?;
    cm.v2pt_theory(p2, n, fc)?;
    p3.v2pt_theory(p2, n, fc)?;
    dm.v2pt_theory(p3, n, fd)?;
    do_.v2pt_theory(p3, n, fd)?;
    p4.v2pt_theory(p3, n, fd)?;

    // holonomic = (P4.pos_from(O) - P1.pos_from(O)).to_matrix(N)
    let holonomic = (p4.pos_from(o)? - p1.pos_from(o)?).to_matrix(n)?;

    let sq = |l: Expr| x(l).powi(2);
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

    // gravC = me.Force(u_arm, mC*g*N.z); gravD likewise; lever_resistance = me.Torque(A, (-k*q1 - c*u1)*N.z)
    let grav_c = Load::force(&u_arm, x(mc) * g * n.z());
    let grav_d = Load::force(&l_arm, x(md) * g * n.z());
    let lever_resistance = Load::torque(fa, (-x(k) * q1 - x(c) * u1) * n.z());

    Ok(ArmLever {
        q: [q1, q2, q3, q4],
        u: [u1, u2, u3, u4],
        parameters: [dx, dy, dz, la, lc, ld, ma, mc, md, g, k, c, r],
        frames: [n, fa, fb, fc, fd],
        points: [o, p1, p2, p3, p4],
        centres: [ao, co, cm, dm, do_],
        bodies: [lever, u_arm, l_arm],
        loads: [lever_resistance, grav_c, grav_d],
        holonomic,
        kd_eqs: [
            a.sub(u1, a.dt(q1)),
            a.sub(u2, a.dt(q2)),
            a.sub(u3, a.dt(q3)),
            a.sub(u4, a.dt(q4)),
        ],
    })
}
