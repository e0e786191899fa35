//! Bad input gives typed errors that name the frames, points, coordinates and speeds involved.

use sinew_mech::{ConstraintSolver, KanesMethod, Load, MechError, Particle, World};

#[test]
fn point_without_a_velocity_path() {
    let w = World::new();
    let [n] = w.frames("N");
    let [o, p] = w.points("O, P");
    let [l] = w.symbols("l");
    p.set_pos(o, l * n.x());
    // Neither O nor P has a velocity in N.
    let err = p.vel(n).unwrap_err();
    assert_eq!(
        err,
        MechError::NoVelocity {
            point: "P".into(),
            frame: "N".into()
        }
    );
    assert!(err.to_string().contains("`P`") && err.to_string().contains("`N`"));
    // Once O has one, P's is derived along the position tree and stored.
    o.set_vel(n, w.zero());
    assert!(p.vel(n).unwrap().is_zero());
}

#[test]
fn unrelated_points_and_frames() {
    let w = World::new();
    let [n, b] = w.frames("N, B");
    let [o, p] = w.points("O, P");
    assert_eq!(
        p.pos_from(o).unwrap_err(),
        MechError::NoPositionPath {
            point: "P".into(),
            other: "O".into()
        }
    );
    assert_eq!(
        n.x().dot(&b.x()).unwrap_err(),
        MechError::NoOrientationPath {
            from: "N".into(),
            to: "B".into()
        }
    );
    assert_eq!(
        b.ang_vel_in(n).unwrap_err(),
        MechError::NoAngVelPath {
            frame: "B".into(),
            other: "N".into()
        }
    );
}

#[test]
fn orientation_loop_is_refused() {
    let w = World::new();
    let [q1, q2, q3] = w.dynamicsymbols("q1:4");
    let [n, a, b] = w.frames("N, A, B");
    a.orient_axis(n, q1, n.z()).unwrap();
    b.orient_axis(a, q2, a.x()).unwrap();
    let err = n.orient_axis(b, q3, b.y()).unwrap_err();
    assert_eq!(
        err,
        MechError::OrientationLoop {
            frame: "N".into(),
            parent: "B".into(),
            path: "N -> A -> B".into()
        }
    );
    // Re-orienting along an existing edge replaces it (SymPy does the same).
    b.orient_axis(a, q3, a.y()).unwrap();
    assert_eq!(
        n.orient_axis(n, q1, n.z()).unwrap_err(),
        MechError::SelfOrientation { frame: "N".into() }
    );
}

#[test]
fn axis_must_be_fixed_and_arguments_well_typed() {
    let w = World::new();
    let [q, s] = w.dynamicsymbols("q, s");
    let [n, b] = w.frames("N, B");
    let err = b.orient_axis(n, q, s * n.x() + n.y()).unwrap_err();
    assert_eq!(
        err,
        MechError::AxisNotFixed {
            frame: "B".into(),
            parent: "N".into(),
            atom: "s(t)".into()
        }
    );
    assert_eq!(
        b.orient_axis(n, n.x(), n.y()).unwrap_err(),
        MechError::AxisAngleArguments { frame: "B".into() }
    );
}

/// Velocity constraints that leave a dependent speed undetermined: structurally (it does not
/// appear) and numerically (two proportional constraints).
#[test]
fn undetermined_dependent_speeds() {
    let w = World::new();
    let a = w.arena();
    let [q1, q2, q3, u1, u2, u3] = w.dynamicsymbols("q1:4 u1:4");
    let [n] = w.frames("N");
    let kd = [
        a.sub(u1, a.dt(q1)),
        a.sub(u2, a.dt(q2)),
        a.sub(u3, a.dt(q3)),
    ];
    let builder = || {
        KanesMethod::builder(n, [q1, q2, q3], [u1])
            .kd_eqs(kd)
            .u_dependent([u2, u3])
    };
    // u3 appears in no constraint.
    let err = builder()
        .velocity_constraints([a.sub(u2, u1), a.sub(u2, a.mul(u1, a.cos(q1)))])
        .build()
        .err()
        .unwrap();
    assert_eq!(
        err,
        MechError::UndeterminedSpeeds {
            speeds: vec!["u3(t)".into()]
        }
    );
    // Both constraints involve u2 + u3 only: rank one, detected at the random sample point.
    let s = a.add(u2, a.mul(a.sin(q2), u3));
    let c1 = a.sub(s, u1);
    let c2 = a.sub(a.mul(a.int(2), s), a.mul(q1, u1));
    for solver in [ConstraintSolver::Symbolic, ConstraintSolver::Numeric] {
        let err = builder()
            .velocity_constraints([c1, c2])
            .constraint_solver(solver)
            .build()
            .err()
            .unwrap();
        match err {
            MechError::UndeterminedSpeeds { speeds } => {
                assert_eq!(speeds.len(), 1);
                assert!(speeds[0] == "u2(t)" || speeds[0] == "u3(t)", "{speeds:?}");
            }
            other => panic!("unexpected {other}"),
        }
    }
}

#[test]
fn bad_kinematic_differential_equations() {
    let w = World::new();
    let a = w.arena();
    let [q1, q2, u1, u2] = w.dynamicsymbols("q1 q2 u1 u2");
    let [m] = w.symbols("m");
    let [n] = w.frames("N");
    // q2' appears nowhere.
    let err = KanesMethod::builder(n, [q1, q2], [u1, u2])
        .kd_eqs([a.sub(u1, a.dt(q1)), a.sub(u2, a.dt(q1))])
        .build()
        .err()
        .unwrap();
    assert_eq!(
        err,
        MechError::SingularKinematics {
            coordinates: vec!["q2(t)".into()]
        }
    );
    // Nonlinear in q1'.
    let err = KanesMethod::builder(n, [q1], [u1])
        .kd_eqs([a.sub(u1, a.powi(a.dt(q1), 2))])
        .build()
        .err()
        .unwrap();
    assert!(
        matches!(err, MechError::NotLinear { ref var, .. } if var == "Derivative(q1(t), t)"),
        "{err}"
    );
    // Wrong count.
    let err = KanesMethod::builder(n, [q1, q2], [u1, u2])
        .kd_eqs([a.sub(u1, a.dt(q1))])
        .build()
        .err()
        .unwrap();
    assert_eq!(
        err,
        MechError::Count {
            what: "kinematic differential equations".into(),
            other: "coordinates".into(),
            got: 1,
            expected: 2
        }
    );
    // A constant symbol is not a coordinate; a symbol may not be used twice.
    let err = KanesMethod::builder(n, [m], [u1]).build().err().unwrap();
    assert_eq!(
        err,
        MechError::NotADynamicSymbol {
            what: "coordinate".into(),
            expr: "m".into()
        }
    );
    let err = KanesMethod::builder(n, [q1], [q1]).build().err().unwrap();
    assert_eq!(
        err,
        MechError::Duplicate {
            name: "q1(t)".into()
        }
    );
    // Velocity constraints without dependent speeds.
    let err = KanesMethod::builder(n, [q1], [u1])
        .kd_eqs([a.sub(u1, a.dt(q1))])
        .velocity_constraints([u1])
        .build()
        .err()
        .unwrap();
    assert!(
        matches!(
            err,
            MechError::Count {
                got: 1,
                expected: 0,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn equations_must_be_formed_and_bodies_must_move() {
    let w = World::new();
    let a = w.arena();
    let [q, u] = w.dynamicsymbols("q u");
    let [m] = w.symbols("m");
    let [n] = w.frames("N");
    let [p] = w.points("P");
    let mut kane = KanesMethod::builder(n, [q], [u])
        .kd_eqs([a.sub(u, a.dt(q))])
        .build()
        .unwrap();
    assert_eq!(
        kane.mass_matrix_full().err().unwrap(),
        MechError::NotFormed {
            what: "mass_matrix".into()
        }
    );
    let bob = Particle::new("bob", p, m);
    let err = kane
        .kanes_equations(&[bob.into()], &[Load::force(p, m * n.x())])
        .unwrap_err();
    assert_eq!(
        err,
        MechError::Body {
            body: "bob".into(),
            source: Box::new(MechError::NoVelocity {
                point: "P".into(),
                frame: "N".into()
            })
        }
    );
    assert_eq!(
        err.to_string(),
        "body `bob`: velocity of point `P` in frame `N` is not set and no point connected to it by \
         positions has a velocity in `N`"
    );
}

/// A joint attachment point that moves in its body is refused, naming the point and the body.
#[test]
fn joint_attachment_must_be_fixed_in_the_body() {
    use sinew_mech::{PinJoint, RigidBody};
    let w = World::new();
    let [s] = w.dynamicsymbols("s");
    let parent = RigidBody::with_defaults(&w, "parent");
    let child = RigidBody::with_defaults(&w, "child");
    let err = PinJoint::builder("pin", &parent, &child)
        .child_point(s * child.x())
        .build()
        .unwrap_err();
    assert_eq!(
        err,
        MechError::NotFixedInBody {
            what: "point `pin_child_joint`".into(),
            body: "child".into()
        }
    );
}
