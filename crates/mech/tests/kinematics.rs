//! Vectors, point kinematics, dyadics and inertia, checked numerically against independent
//! derivations (the tutorial's printed velocities, differentiation of expressed components, textbook
//! inertia formulas).
//!
//! Tolerance 1e-13 absolute throughout: the quantities are O(1) combinations of a few dozen
//! correctly rounded operations on O(1) inputs, so they agree to a few ulps; a kinematic mistake
//! gives O(1) differences.

use sinew_mech::{
    Frame, Inertia, Particle, RigidBody, Vector, World, inertia, inertia_of_point_mass,
    inertia_principal,
};
use sinew_sym::{Expr, FxHashMap};

const TOL: f64 = 1e-13;

/// Values for every atom: q-like dynamic symbols and their first two derivatives, and symbols.
fn values(w: &World, dynamic: &[&str], symbols: &[&str]) -> FxHashMap<Expr, f64> {
    let a = w.arena();
    let mut b = FxHashMap::default();
    let mut k = 0.37;
    let mut next = || {
        k = (k * 7.13f64 + 0.29).fract();
        0.2 + k
    };
    for name in dynamic {
        for order in 0..3 {
            b.insert(a.dynamic_derivative(name, order), next());
        }
    }
    for name in symbols {
        b.insert(a.symbol(name), next());
    }
    b
}

fn in_n(v: &Vector<'_>, n: Frame<'_>, b: &FxHashMap<Expr, f64>) -> [f64; 3] {
    let m = v
        .to_matrix(n)
        .unwrap()
        .eval(|e| b.get(&e).copied())
        .unwrap();
    [m[0], m[1], m[2]]
}

fn close(x: [f64; 3], y: [f64; 3], what: &str) {
    for k in 0..3 {
        assert!((x[k] - y[k]).abs() <= TOL, "{what}: {x:?} vs {y:?}");
    }
}

/// The tutorial's kinematics: velocities printed in its text, rebuilt term by term with our frames,
/// agree with `v2pt_theory` in N components.
#[test]
fn tutorial_velocities_match_the_printed_ones() {
    let w = World::new();
    let x = |e: Expr| w.ex(e);
    let arm = sinew_mech::models::arm_lever(&w).unwrap();
    let [_, u2, u3, u4] = arm.u;
    let u1 = arm.u[0];
    let [q3, q4] = [arm.q[2], arm.q[3]];
    let [la, lc, ld] = [arm.parameters[3], arm.parameters[4], arm.parameters[5]];
    let [n, fa, _, fc, fd] = arm.frames;
    let [o, p1, _, _, p4] = arm.points;
    let dm = arm.centres[3];
    let v_p1 = p1.vel(n).unwrap();
    let v_dm = dm.vel(n).unwrap();
    let v_p4 = p4.vel(n).unwrap();
    // Printed: - lA*u1(t)*A.x
    assert_eq!(v_p1, -(w.ex(la) * u1 * fa.x()));
    assert_eq!(v_p1.to_string(), "- u1(t)*lA*A.x");
    let b = values(
        &w,
        &["q1", "q2", "q3", "q4", "u1", "u2", "u3", "u4"],
        &["dx", "dy", "dz", "lA", "lC", "lD"],
    );
    // Printed: lC*u2*cos(q3)*C.x - lC*u2*sin(q3)*C.y + lD*(u2*cos(q3) + u4)*D.x
    //          - lD*(u2*sin(q3)*cos(q4) - u3*sin(q4))*D.y, and a third of the D terms for Dm.
    let printed = |frac: i64| {
        let c_part = x(lc) * u2 * x(q3).cos() * fc.x() - x(lc) * u2 * x(q3).sin() * fc.y();
        let dxc = x(ld) * (x(u2) * x(q3).cos() + u4) / frac;
        let dyc = x(ld) * (x(u2) * x(q3).sin() * x(q4).cos() - x(u3) * x(q4).sin()) / frac;
        c_part + dxc * fd.x() - dyc * fd.y()
    };
    close(in_n(&v_p4, n, &b), in_n(&printed(1), n, &b), "P4");
    close(in_n(&v_dm, n, &b), in_n(&printed(3), n, &b), "Dm");
    // The holonomic constraint vector: the hand P4 minus the lever tip P1, in N.
    let h = (p4.pos_from(o).unwrap() - p1.pos_from(o).unwrap())
        .to_matrix(n)
        .unwrap();
    assert_eq!(h.shape(), (3, 1));
}

/// A point whose velocity was never set gets it along the position tree (SymPy's automatic
/// `vel`), equal to the two-point theorem's result; accelerations from `a2pt_theory` equal the
/// time derivative of that velocity.
#[test]
fn automatic_velocity_and_two_point_accelerations() {
    let w = World::new();
    let [q1, q2] = w.dynamicsymbols("q1 q2");
    let [l1, l2] = w.symbols("l1 l2");
    let [n, fa, fb] = w.frames("N A B");
    fa.orient_axis(n, q1, n.z()).unwrap();
    fb.orient_axis(fa, q2, fa.x()).unwrap();
    let [o, p, r] = w.points("O P R");
    o.set_vel(n, w.zero());
    p.set_pos(o, l1 * fa.x());
    r.set_pos(p, l2 * fb.y());
    let b = values(&w, &["q1", "q2"], &["l1", "l2"]);
    // Found automatically from O (two hops), as d/dt(r_{R/O}) in N.
    let auto = r.vel(n).unwrap();
    p.v2pt_theory(o, n, fa).unwrap();
    let r2 = w.point("R2");
    r2.set_pos(p, l2 * fb.y());
    let two_point = r2.v2pt_theory(p, n, fb).unwrap();
    close(in_n(&auto, n, &b), in_n(&two_point, n, &b), "auto vs v2pt");
    // Position in N, differentiated component-wise, against the velocity.
    let pos = r.pos_from(o).unwrap().to_matrix(n).unwrap().dt();
    let pv = pos.eval(|e| b.get(&e).copied()).unwrap();
    close(in_n(&auto, n, &b), [pv[0], pv[1], pv[2]], "d/dt position");
    // a2pt_theory against vel.dt.
    o.set_acc(n, w.zero());
    p.a2pt_theory(o, n, fa).unwrap();
    let acc2 = r2.a2pt_theory(p, n, fb).unwrap();
    let acc = two_point.dt(n).unwrap();
    close(in_n(&acc2, n, &b), in_n(&acc, n, &b), "a2pt vs dt");
}

/// One-point theorems for a point sliding in a rotating frame, against differentiation in N.
#[test]
fn one_point_theorems() {
    let w = World::new();
    let [q, s] = w.dynamicsymbols("q s");
    let [n, fb] = w.frames("N B");
    fb.orient_axis(n, q, n.z()).unwrap();
    let [o, p] = w.points("O P");
    o.set_vel(n, w.zero());
    o.set_vel(fb, w.zero());
    o.set_acc(n, w.zero());
    o.set_acc(fb, w.zero());
    p.set_pos(o, s * fb.x() + w.ex(s) * w.ex(s) * fb.y());
    // Velocity and acceleration of P in B: derivatives of its B components.
    p.set_vel(fb, p.pos_from(o).unwrap().dt(fb).unwrap());
    p.set_acc(fb, p.vel(fb).unwrap().dt(fb).unwrap());
    let v = p.v1pt_theory(o, n, fb).unwrap();
    let acc = p.a1pt_theory(o, n, fb).unwrap();
    let b = values(&w, &["q", "s"], &[]);
    let pos = p.pos_from(o).unwrap().to_matrix(n).unwrap();
    let d1 = pos.dt().eval(|e| b.get(&e).copied()).unwrap();
    let d2 = pos.dt().dt().eval(|e| b.get(&e).copied()).unwrap();
    close(in_n(&v, n, &b), [d1[0], d1[1], d1[2]], "v1pt");
    close(in_n(&acc, n, &b), [d2[0], d2[1], d2[2]], "a1pt");
}

#[test]
fn vector_algebra() {
    let w = World::new();
    let a = w.arena();
    let [q1, q2, q3] = w.dynamicsymbols("q1:4");
    let [n, fb] = w.frames("N B");
    fb.orient_body_fixed(n, [q1, q2, q3], "123").unwrap();
    let b = values(&w, &["q1", "q2", "q3"], &[]);
    let u = n.x() * 2i64 + fb.y() * 0.5 - fb.z();
    let v = fb.x() + n.z() * 3i64;
    let ev = |e: Expr| a.eval(e, &b).unwrap();
    // Cross is orthogonal to both factors; |u × v|² = |u|²|v|² − (u·v)².
    let c = u.cross(&v).unwrap();
    assert!(ev(c.dot(&u).unwrap()).abs() < TOL);
    assert!(ev(c.dot(&v).unwrap()).abs() < TOL);
    let lhs = ev(c.dot(&c).unwrap());
    let (uu, vv, uv) = (
        ev(u.dot(&u).unwrap()),
        ev(v.dot(&v).unwrap()),
        ev(u.dot(&v).unwrap()),
    );
    assert!((lhs - (uu * vv - uv * uv)).abs() < 1e-12);
    // Normalisation and angles.
    let un = u.normalize().unwrap();
    assert!((ev(un.magnitude().unwrap()) - 1.0).abs() < TOL);
    let ang = ev(u.angle_between(&v).unwrap());
    assert!((ang.cos() - uv / (uu * vv).sqrt()).abs() < TOL);
    // Express round trip and the transport theorem.
    close(
        in_n(&u.express(fb).unwrap(), n, &b),
        in_n(&u, n, &b),
        "express",
    );
    let dn = u.dt(n).unwrap();
    let direct = u
        .to_matrix(n)
        .unwrap()
        .dt()
        .eval(|e| b.get(&e).copied())
        .unwrap();
    close(
        in_n(&dn, n, &b),
        [direct[0], direct[1], direct[2]],
        "transport theorem",
    );
    // Partial derivative in a frame where the DCM depends on the variable.
    let d = v.diff(q1, n).unwrap();
    let direct = v
        .to_matrix(n)
        .unwrap()
        .diff(q1)
        .unwrap()
        .eval(|e| b.get(&e).copied())
        .unwrap();
    close(
        in_n(&d, n, &b),
        [direct[0], direct[1], direct[2]],
        "diff in N",
    );
    // Zero and arithmetic identities.
    assert!((u.clone() - u.clone()).is_zero());
    assert_eq!((&u + &v).to_matrix(fb).unwrap().len(), 3);
    assert_eq!(w.zero().to_string(), "0");
    assert_eq!((n.x() * 2i64 - n.y()).to_string(), "2*N.x - N.y");
}

#[test]
fn inertia_dyadics_and_bodies() {
    let w = World::new();
    let a = w.arena();
    let [q, u] = w.dynamicsymbols("q u");
    let [m, ixx, iyy, izz, ixy, iyz, izx, l] = w.symbols("m ixx iyy izz ixy iyz izx l");
    let [n, fb] = w.frames("N B");
    fb.orient_axis(n, q, n.z()).unwrap();
    fb.set_ang_vel(n, u * n.z());
    let b = values(
        &w,
        &["q", "u"],
        &["m", "ixx", "iyy", "izz", "ixy", "iyz", "izx", "l"],
    );
    let ev = |e: Expr| a.eval(e, &b).unwrap();
    let d = inertia(fb, ixx, iyy, izz, ixy, iyz, izx);
    // Components: [[ixx, ixy, izx], [ixy, iyy, iyz], [izx, iyz, izz]].
    let mat = d.to_matrix(fb, fb).unwrap();
    assert_eq!(mat[(0, 1)], ixy);
    assert_eq!(mat[(2, 0)], izx);
    assert_eq!(mat[(1, 2)], iyz);
    // x̂·D·ŷ from dot and rdot agree.
    let dy = d.dot(&fb.y()).unwrap();
    let xd = d.rdot(&fb.x()).unwrap();
    assert!((ev(fb.x().dot(&dy).unwrap()) - ev(xd.dot(&fb.y()).unwrap())).abs() < TOL);
    // Point mass at l·B.x: m[(r·r)U − r⊗r] = m l² (ŷŷ + ẑẑ).
    let r = l * fb.x();
    let pm = inertia_of_point_mass(m, &r, fb)
        .unwrap()
        .to_matrix(fb, fb)
        .unwrap();
    let vals = pm.eval(|e| b.get(&e).copied()).unwrap();
    let ml2 = ev(m) * ev(l) * ev(l);
    let want = [0.0, 0.0, 0.0, 0.0, ml2, 0.0, 0.0, 0.0, ml2];
    for (x, y) in vals.iter().zip(want) {
        assert!((x - y).abs() < TOL);
    }
    // Inertia given about a point P: central inertia subtracts the point-mass term, and
    // parallel_axis back to P restores it.
    let [o, g] = w.points("O G");
    o.set_vel(n, w.zero());
    g.set_pos(o, l * fb.x());
    g.v2pt_theory(o, n, fb).unwrap();
    let ip = inertia_principal(fb, ixx, iyy, izz);
    let body = RigidBody::new("rod", g, fb, m, Inertia::new(ip.clone(), o));
    let central = body.central_inertia().unwrap().to_matrix(fb, fb).unwrap();
    let c = central.eval(|e| b.get(&e).copied()).unwrap();
    assert!((c[4] - (ev(iyy) - ml2)).abs() < TOL && (c[0] - ev(ixx)).abs() < TOL);
    let back = body
        .parallel_axis(o, fb)
        .unwrap()
        .to_matrix(fb, fb)
        .unwrap();
    let bv = back.eval(|e| b.get(&e).copied()).unwrap();
    let pv = ip
        .to_matrix(fb, fb)
        .unwrap()
        .eval(|e| b.get(&e).copied())
        .unwrap();
    for (x, y) in bv.iter().zip(pv) {
        assert!((x - y).abs() < TOL);
    }
    // Kinetic energy of a body rotating about O: ½ I_O,zz u², whichever point the inertia is about.
    let ke = ev(body.kinetic_energy(n).unwrap());
    assert!((ke - 0.5 * ev(izz) * ev(u) * ev(u)).abs() < TOL, "{ke}");
    let ang = body.angular_momentum(o, n).unwrap();
    close(
        in_n(&ang, n, &b),
        [0.0, 0.0, ev(izz) * ev(u)],
        "angular momentum about O",
    );
    // A particle's energy and momentum.
    let pa = Particle::new("pa", g, m);
    assert!((ev(pa.kinetic_energy(n).unwrap()) - 0.5 * ml2 * ev(u) * ev(u)).abs() < TOL);
    close(
        in_n(&pa.angular_momentum(o, n).unwrap(), n, &b),
        [0.0, 0.0, ml2 * ev(u)],
        "particle angular momentum",
    );
    // The inertia dyadic's time derivative in the body frame is zero for constant components.
    assert!(d.dt(fb).unwrap().is_zero());
}

#[test]
fn rigid_body_defaults_follow_sympy_names() {
    let w = World::new();
    let body = RigidBody::with_defaults(&w, "disk");
    assert_eq!(body.frame.name(), "disk_frame");
    assert_eq!(body.masscenter.name(), "disk_masscenter");
    assert_eq!(w.arena().display(body.mass).to_string(), "disk_mass");
    let i = body
        .inertia
        .dyadic
        .to_matrix(body.frame, body.frame)
        .unwrap();
    assert_eq!(w.arena().display(i[(2, 0)]).to_string(), "disk_izx");
}

/// `gravity` gives one force `m·g` at each body's mass centre.
#[test]
fn gravity_applies_weight_at_mass_centres() {
    use sinew_mech::{Load, gravity};
    let w = World::new();
    let [m1, g] = w.symbols("m1 g");
    let [n] = w.frames("N");
    let [p1] = w.points("P1");
    let bodies = [
        Particle::new("a", p1, m1).into(),
        RigidBody::with_defaults(&w, "b").into(),
    ];
    let loads = gravity(&-(g * n.y()), &bodies);
    assert_eq!(loads.len(), 2);
    match &loads[0] {
        Load::Force { point, vector } => {
            assert_eq!(*point, p1);
            assert_eq!(*vector, -(w.ex(m1) * g * n.y()));
        }
        other => panic!("{other:?}"),
    }
    match &loads[1] {
        Load::Force { point, .. } => assert_eq!(point.name(), "b_masscenter"),
        other => panic!("{other:?}"),
    }
}
