//! Shared by the integration tests: the models of `data/make_refs.py` written with sinew-mech,
//! reference loading, evaluation by name, and a small dense LU solver.
#![allow(dead_code)]

use sinew_mech::{
    ConstraintSolver, Inertia, KanesMethod, Load, Matrix, Particle, PinJoint, PrismaticJoint,
    Result, RigidBody, World, inertia_principal, kinetic_energy,
};
use sinew_sym::{Expr, FxHashMap};

/// A model: its Kane's method and the parameter and specified symbols, in the script's order.
pub struct Model<'w> {
    pub kane: KanesMethod<'w>,
    pub params: Vec<Expr>,
    pub specified: Vec<Expr>,
    /// Holonomic constraints, when the model has them.
    pub holonomic: Option<Matrix<'w>>,
    /// Total mechanical energy, for conservative models.
    pub energy: Option<Expr>,
}

/// Reads a JSON file of `tests/data`.
pub fn load_json(name: &str) -> serde_json::Value {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).expect("valid JSON")
}

pub fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

pub fn matrix_f64(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().expect("rows").iter().flat_map(f64s).collect()
}

pub fn names(v: &serde_json::Value) -> Vec<String> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_str().expect("string").to_owned())
        .collect()
}

/// Values for the atoms of a model, by the names used in the references: the states are dynamic
/// symbols, the specified inputs dynamic symbols, the parameters constant symbols.
pub fn binding(
    w: &World,
    q_u: &[String],
    state: &[f64],
    specified: &[String],
    spec_vals: &[f64],
    params: &[String],
    param_vals: &[f64],
) -> FxHashMap<Expr, f64> {
    let a = w.arena();
    let mut b = FxHashMap::default();
    for (n, &v) in q_u.iter().zip(state) {
        b.insert(a.dynamic(n), v);
    }
    for (n, &v) in specified.iter().zip(spec_vals) {
        b.insert(a.dynamic(n), v);
    }
    for (n, &v) in params.iter().zip(param_vals) {
        b.insert(a.symbol(n), v);
    }
    b.insert(a.time(), 0.0);
    b
}

pub fn eval(m: &Matrix<'_>, b: &FxHashMap<Expr, f64>) -> Vec<f64> {
    m.eval(|e| b.get(&e).copied()).expect("every atom bound")
}

/// Solves `A x = b` (`A` n×n row-major) by LU with partial pivoting.
pub fn lu_solve(n: usize, a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i * n + k].abs().total_cmp(&m[j * n + k].abs()))
            .expect("rows left");
        assert!(m[p * n + k] != 0.0, "singular matrix");
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            x.swap(k, p);
        }
        for i in k + 1..n {
            let f = m[i * n + k] / m[k * n + k];
            if f == 0.0 {
                continue;
            }
            for j in k..n {
                m[i * n + j] -= f * m[k * n + j];
            }
            x[i] -= f * x[k];
        }
    }
    for k in (0..n).rev() {
        let mut s = x[k];
        for j in k + 1..n {
            s -= m[k * n + j] * x[j];
        }
        x[k] = s / m[k * n + k];
    }
    x
}

/// `max|a − b| / max|b|` (the normwise relative difference; `max|a − b|` if `b` is zero).
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths differ");
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if scale == 0.0 { diff } else { diff / scale }
}

// ---- the models of make_refs.py ----

pub fn simple_pendulum(w: &World) -> Result<Model<'_>> {
    let a = w.arena();
    let [q, u] = w.dynamicsymbols("q u");
    let [m, l, g] = w.symbols("m l g");
    let [n, b] = w.frames("N B");
    b.orient_axis(n, n.z(), q)?;
    b.set_ang_vel(n, u * n.z());
    let [o, p] = w.points("O P");
    o.set_vel(n, w.zero());
    p.set_pos(o, -(l * b.y()));
    p.v2pt_theory(o, n, b)?;
    let bob = Particle::new("bob", p, m);
    let mut kane = KanesMethod::builder(n, [q], [u])
        .kd_eqs([a.sub(u, a.dt(q))])
        .build()?;
    kane.kanes_equations(&[bob.into()], &[Load::force(p, -(w.ex(m) * g * n.y()))])?;
    Ok(Model {
        kane,
        params: vec![m, l, g],
        specified: vec![],
        holonomic: None,
        energy: None,
    })
}

pub fn double_pendulum(w: &World) -> Result<Model<'_>> {
    let a = w.arena();
    let [q1, q2, u1, u2] = w.dynamicsymbols("q1 q2 u1 u2");
    let [m1, m2, l1, l2, g] = w.symbols("m1 m2 l1 l2 g");
    let [n, fa, fb] = w.frames("N A B");
    fa.orient_axis(n, q1, n.z())?;
    fb.orient_axis(fa, q2, fa.z())?;
    fa.set_ang_vel(n, u1 * n.z());
    fb.set_ang_vel(fa, u2 * fa.z());
    let [o, ao, p1, bo] = w.points("O Ao P1 Bo");
    o.set_vel(n, w.zero());
    let half = a.rational(1, 2)?;
    ao.set_pos(o, -(a.mul(half, l1) * fa.y()));
    p1.set_pos(o, -(l1 * fa.y()));
    bo.set_pos(p1, -(a.mul(half, l2) * fb.y()));
    ao.v2pt_theory(o, n, fa)?;
    p1.v2pt_theory(o, n, fa)?;
    bo.v2pt_theory(p1, n, fb)?;
    let rod = |m: Expr, l: Expr| w.ex(m) * w.ex(l).powi(2) / 12i64;
    let zero = a.int(0);
    let ia = inertia_principal(fa, rod(m1, l1).id(), zero, rod(m1, l1).id());
    let ib = inertia_principal(fb, rod(m2, l2).id(), zero, rod(m2, l2).id());
    let rod_a = RigidBody::new("rodA", ao, fa, m1, Inertia::new(ia, ao));
    let rod_b = RigidBody::new("rodB", bo, fb, m2, Inertia::new(ib, bo));
    let loads = [
        Load::force(&rod_a, -(w.ex(m1) * g * n.y())),
        Load::force(&rod_b, -(w.ex(m2) * g * n.y())),
    ];
    let mut kane = KanesMethod::builder(n, [q1, q2], [u1, u2])
        .kd_eqs([a.sub(u1, a.dt(q1)), a.sub(u2, a.dt(q2))])
        .build()?;
    let bodies = [rod_a.into(), rod_b.into()];
    kane.kanes_equations(&bodies, &loads)?;
    // Kinetic plus potential energy (heights along N.y from O).
    let ke = kinetic_energy(n, &bodies)?;
    let height = |p: sinew_mech::Point<'_>| p.pos_from(o)?.dot(&n.y());
    let pe = a.add(
        a.product([m1, g, height(ao)?]),
        a.product([m2, g, height(bo)?]),
    );
    Ok(Model {
        kane,
        params: vec![m1, m2, l1, l2, g],
        specified: vec![],
        holonomic: None,
        energy: Some(a.add(ke, pe)),
    })
}

/// SymPy's tests/test_kane5.py rolling disc.
pub fn rolling_disc(w: &World, explicit: bool, solver: ConstraintSolver) -> Result<Model<'_>> {
    let a = w.arena();
    let [q1, q2, q3, q4, q5, u1, u2, u3, u4, u5] = w.dynamicsymbols("q1:6 u1:6");
    let [g, r, m] = w.symbols("g r m");
    let ground = RigidBody::with_defaults(w, "ground");
    let mut disc = RigidBody::with_defaults(w, "disk");
    disc.mass = m;
    let one = a.int(1);
    let d = inertia_principal(disc.frame, one, a.int(2), one) * (w.ex(m) * w.ex(r).powi(2) / 4i64);
    disc.inertia = Inertia::new(d, disc.masscenter);
    let gf = ground.frame;
    ground.masscenter.set_vel(gf, w.zero());
    disc.masscenter.set_vel(disc.frame, w.zero());
    let int_frame = w.frame("int_frame");
    int_frame.orient_body_fixed(gf, [q1, q2, a.int(0)], "zxy")?;
    disc.frame.orient_axis(int_frame, int_frame.y(), q3)?;
    let g_w_d = disc.frame.ang_vel_in(gf)?;
    disc.frame
        .set_ang_vel(gf, u1 * disc.x() + u2 * disc.y() + u3 * disc.z());
    let cp = ground
        .masscenter
        .locatenew("contact_point", q4 * gf.x() + q5 * gf.y());
    cp.set_vel(gf, u4 * gf.x() + u5 * gf.y());
    disc.masscenter.set_pos(cp, r * int_frame.z());
    disc.masscenter.set_vel(
        gf,
        disc.frame
            .ang_vel_in(gf)?
            .cross(&disc.masscenter.pos_from(cp)?)?,
    );
    let kdes = [
        a.sub(g_w_d.dot(&disc.x())?, u1),
        a.sub(g_w_d.dot(&disc.y())?, u2),
        a.sub(g_w_d.dot(&disc.z())?, u3),
        a.sub(a.dt(q4), u4),
        a.sub(a.dt(q5), u5),
    ];
    let v0 = cp.vel(gf)?
        + disc
            .frame
            .ang_vel_in(int_frame)?
            .cross(&cp.pos_from(disc.masscenter)?)?;
    let fnh = [v0.dot(&gf.x())?, v0.dot(&gf.y())?];
    let loads = [Load::force(
        disc.masscenter,
        -(w.ex(disc.mass) * g * gf.z()),
    )];
    let mut kane = KanesMethod::builder(gf, [q1, q2, q3, q4, q5], [u1, u2, u3])
        .kd_eqs(kdes)
        .u_dependent([u4, u5])
        .velocity_constraints(fnh)
        .explicit_kinematics(explicit)
        .constraint_solver(solver)
        .build()?;
    kane.kanes_equations(&[disc.into()], &loads)?;
    Ok(Model {
        kane,
        params: vec![g, r, m],
        specified: vec![],
        holonomic: None,
        energy: None,
    })
}

/// pydy.models.n_link_pendulum_on_cart(n, cart_force=True, joint_torques=False), from the library.
pub fn n_link_pendulum_on_cart(w: &World, n: usize) -> Result<Model<'_>> {
    let m = sinew_mech::models::n_link_pendulum_on_cart(w, n, true, false)?;
    Ok(Model {
        kane: m.kane,
        params: m.parameters,
        specified: m.specified,
        holonomic: None,
        energy: None,
    })
}

/// A cart on a prismatic joint carrying a rod on a pin joint (make_refs.py `joints`).
pub fn joints(w: &World) -> Result<Model<'_>> {
    let a = w.arena();
    let [q1, q2, u1, u2] = w.dynamicsymbols("q1 q2 u1 u2");
    let [mc, mr, l, d, g, c] = w.symbols("mc mr l d g c");
    let ground = RigidBody::with_defaults(w, "ground");
    let n = ground.frame;
    ground.masscenter.set_vel(n, w.zero());
    let mut cart = RigidBody::with_defaults(w, "cart");
    cart.mass = mc;
    let mut rod = RigidBody::with_defaults(w, "rod");
    rod.mass = mr;
    let slider = PrismaticJoint::builder("slider", &ground, &cart)
        .coordinates(q1)
        .speeds(u1)
        .joint_axis(ground.x())
        .build()?;
    let pin = PinJoint::builder("pin", &cart, &rod)
        .coordinates(q2)
        .speeds(u2)
        .parent_point(d * cart.y())
        .child_point(-(l * rod.y()))
        .joint_axis(cart.z())
        .build()?;
    let cu = a.mul(c, u2);
    let loads = [
        Load::force(&cart, -(w.ex(mc) * g * n.y())),
        Load::force(&rod, -(w.ex(mr) * g * n.y())),
        Load::torque(&rod, -(cu * cart.z())),
        Load::torque(&cart, cu * cart.z()),
    ];
    let mut kd = slider.kdes();
    kd.extend(pin.kdes());
    let mut kane = KanesMethod::builder(n, [q1, q2], [u1, u2])
        .kd_eqs(kd)
        .build()?;
    kane.kanes_equations(&[cart.into(), rod.into()], &loads)?;
    let mut params = vec![mc, mr, l, d, g, c];
    params.extend(w.symbols_vec("rod_ixx rod_iyy rod_izz rod_ixy rod_iyz rod_izx"));
    Ok(Model {
        kane,
        params,
        specified: vec![],
        holonomic: None,
        energy: None,
    })
}

/// The tutorial's arm and lever without muscles.
pub fn arm_lever(w: &World, solver: ConstraintSolver) -> Result<Model<'_>> {
    arm_lever_with(w, solver, false)
}

/// The arm and lever; with `explicit_acc` the acceleration constraints are passed explicitly as
/// the time derivative of the velocity constraints written in the speeds (what KanesMethod derives
/// by default), exercising `acceleration_constraints`.
pub fn arm_lever_with(
    w: &World,
    solver: ConstraintSolver,
    explicit_acc: bool,
) -> Result<Model<'_>> {
    let a = w.arena();
    let arm = sinew_mech::models::arm_lever(w)?;
    let [q1, q2, q3, q4] = arm.q;
    let [u1, u2, u3, u4] = arm.u;
    let n = arm.frames[0];
    let holonomic = arm.holonomic;
    let [lever, u_arm, l_arm] = arm.bodies;
    let loads = arm.loads;

    let mut builder = KanesMethod::builder(n, [q1], [u1])
        .kd_eqs(arm.kd_eqs)
        .q_dependent([q2, q3, q4])
        .configuration_constraints(&holonomic)
        .velocity_constraints(holonomic.dt())
        .u_dependent([u2, u3, u4])
        .constraint_solver(solver);
    if explicit_acc {
        let qu: FxHashMap<Expr, Expr> = [(q1, u1), (q2, u2), (q3, u3), (q4, u4)]
            .into_iter()
            .map(|(q, u)| (a.dt(q), u))
            .collect();
        let vel_u = holonomic.dt().subs(&qu);
        builder = builder.acceleration_constraints(vel_u.dt());
    }
    let mut kane = builder.build()?;
    kane.kanes_equations(&[lever.into(), u_arm.into(), l_arm.into()], &loads)?;
    Ok(Model {
        kane,
        params: arm.parameters.to_vec(),
        specified: vec![],
        holonomic: Some(holonomic),
        energy: None,
    })
}
