//! `System`: the adders' checks, `validate` listing every problem, the `q̇` substitution check, and
//! Lagrange's method against Kane's on a double pendulum built from joints.

mod common;

use common::lu_solve;
use sinew_mech::{
    Actuator, EomMethod, Inertia, Load, MechError, Particle, PinJoint, RigidBody, System, World,
    inertia_principal,
};
use sinew_sym::Expr;

/// A double pendulum of two uniform rods on pin joints under gravity, with a damper at the elbow.
fn double_pendulum(w: &World) -> System<'_> {
    let [q1, q2, u1, u2] = w.dynamicsymbols_ex("q1 q2 u1 u2");
    let [l, m, g, c] = w.symbols_ex("l m g c");
    let [n, a, b] = w.frames("N A B");
    let [o, ao, bo] = w.points("O Ao Bo");
    let ground = RigidBody::ground("ground", o, n);
    let rod = |name: &str, p, f| {
        let i = inertia_principal(f, 0, 0, m * l.powi(2) / 12);
        RigidBody::new(name, p, f, m, Inertia::new(i, p))
    };
    let (upper, lower) = (rod("upper", ao, a), rod("lower", bo, b));
    let shoulder = PinJoint::builder("shoulder", &ground, &upper)
        .coordinates(q1)
        .speeds(u1)
        .child_point(-(l / 2 * a.x()))
        .joint_axis(n.z())
        .build()
        .unwrap();
    let elbow = PinJoint::builder("elbow", &upper, &lower)
        .coordinates(q2)
        .speeds(u2)
        .parent_point(l / 2 * a.x())
        .child_point(-(l / 2 * b.x()))
        .joint_axis(a.z())
        .build()
        .unwrap();
    let mut s = System::from_newtonian(&ground);
    s.add_joints([shoulder, elbow]).unwrap();
    s.apply_uniform_gravity(-(g * n.y())).unwrap();
    s.add_loads([
        Load::torque(b, (-c * u2) * a.z()),
        Load::torque(a, (c * u2) * a.z()),
    ])
    .unwrap();
    s
}

fn xdot(w: &World, mm: &[Vec<Expr>], f: &[Expr], value: impl Fn(Expr) -> Option<f64>) -> Vec<f64> {
    let a = w.arena();
    let flat: Vec<Expr> = mm.iter().flatten().copied().collect();
    let m = a.eval_many(&flat, &value).unwrap();
    let f = a.eval_many(f, &value).unwrap();
    lu_solve(f.len(), &m, &f)
}

/// The joints bring their coordinates, speeds, kinematic equations and bodies; Lagrange's
/// equations (from the kinetic energy and the loads' generalized forces) and Kane's give the same
/// `ẋ` at a random state, to 1e-13 relative (two different float64 evaluations of a 4×4 solve).
#[test]
fn joints_and_lagrange_agree_with_kane() {
    let w = World::new();
    let s = double_pendulum(&w);
    assert_eq!(s.q().len(), 2);
    assert_eq!(s.kdes().len(), 2);
    assert_eq!(s.bodies().len(), 3);
    assert!(s.get_joint("elbow").is_some() && s.get_body("lower").is_some());
    assert!(s.validate().is_empty());
    let kane = s.form_eoms().unwrap();
    let lagrange = s.form_eoms_with(EomMethod::Lagrange).unwrap();
    assert_eq!(kane.states, lagrange.states);
    let names = ["q1", "q2", "u1", "u2"];
    let vals = [0.3, -0.7, 0.4, -1.1];
    let a = w.arena();
    let value = |e: Expr| {
        let s = a.display(e).to_string();
        let p = [("l", 0.8), ("m", 1.3), ("g", 9.81), ("c", 0.2)];
        names
            .iter()
            .zip(vals)
            .find(|(n, _)| s == format!("{n}(t)"))
            .map(|(_, v)| v)
            .or_else(|| p.iter().find(|(n, _)| *n == s).map(|&(_, v)| v))
    };
    let xk = xdot(&w, &kane.mass_matrix, &kane.forcing, value);
    let xl = xdot(&w, &lagrange.mass_matrix, &lagrange.forcing, value);
    for (k, l) in xk.iter().zip(&xl) {
        assert!(
            (k - l).abs() <= 1e-13 * k.abs().max(1.0),
            "{xk:?} vs {xl:?}"
        );
    }
    // The kinematic rows are q̇ = u.
    assert!((xk[0] - 0.4).abs() < 1e-15 && (xk[1] + 1.1).abs() < 1e-15);
    assert!(kane.constants.len() == 4 && kane.inputs.is_empty());
}

/// Every structural problem is reported at once, and `form_eoms` refuses the system with all of
/// them; the adders refuse duplicates (also negated), zero expressions and non-dynamic symbols.
#[test]
fn validate_lists_every_problem_and_adders_check() {
    let w = World::new();
    let [q1, q2, u1] = w.dynamicsymbols_ex("q1 q2 u1");
    let [m] = w.symbols_ex("m");
    let [n] = w.frames("N");
    let [o, p] = w.points("O P");
    let mut s = System::new(n, o);
    s.add_coordinates([q1]).unwrap();
    s.add_dependent_coordinates([q2]).unwrap();
    s.add_speeds([u1]).unwrap();
    s.add_kdes([u1 - q1.dt()]).unwrap();
    p.set_pos(o, q1 * n.x());
    s.add_bodies([Particle::new("bob", p, m)]).unwrap();
    let problems = s.validate();
    // no holonomic constraint for q2; 1 kinematic equation for 2 coordinates
    assert_eq!(problems.len(), 2, "{problems:?}");
    assert!(problems.iter().any(|e| matches!(e, MechError::Count { what, got: 0, expected: 1, .. } if what == "holonomic constraints")));
    assert!(problems.iter().any(|e| matches!(e, MechError::Count { what, got: 1, expected: 2, .. } if what == "kinematic differential equations")));
    let err = s.form_eoms().unwrap_err();
    let MechError::InvalidSystem { problems: all } = &err else {
        panic!("{err}")
    };
    assert_eq!(all, &problems);
    let msg = err.to_string();
    assert!(
        msg.contains("2 problem(s)") && msg.contains("holonomic constraints"),
        "{msg}"
    );

    assert!(matches!(
        s.add_coordinates([q1]),
        Err(MechError::AlreadyInSystem { what, name }) if what == "coordinate" && name == "q1(t)"
    ));
    assert!(matches!(
        s.add_speeds([m]),
        Err(MechError::NotADynamicSymbol { .. })
    ));
    assert!(matches!(
        s.add_kdes([q1.dt() - u1]),
        Err(MechError::AlreadyInSystem { .. })
    ));
    let zero = w.arena().int(0);
    assert!(matches!(
        s.add_holonomic_constraints([(q2 - q1).id(), zero]),
        Err(MechError::ZeroExpression { index: 1, .. })
    ));
    assert!(matches!(
        s.add_bodies([Particle::new("bob", p, m)]),
        Err(MechError::AlreadyInSystem { .. })
    ));
    assert!(matches!(
        s.form_eoms_with(EomMethod::Lagrange),
        Err(MechError::InvalidSystem { .. })
    ));
}

/// An actuator whose output holds `u̇` (a derivative the kinematic equations do not replace) is an
/// error naming the output; its `q̇` is replaced everywhere.
#[test]
fn leftover_derivative_names_its_field() {
    struct Probe<'w> {
        w: &'w World,
        q: Expr,
        u: Expr,
        x: Expr,
        bad: bool,
    }
    impl<'w> Actuator<'w> for Probe<'w> {
        fn name(&self) -> String {
            "probe".into()
        }
        fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
            Ok(vec![])
        }
        fn state_vars(&self) -> Vec<Expr> {
            vec![self.x]
        }
        fn forcing(&self) -> Vec<Expr> {
            vec![self.w.dt(self.q)]
        }
        fn outputs(&self) -> Vec<(String, Expr)> {
            let e = if self.bad { self.w.dt(self.u) } else { self.q };
            vec![("rate".into(), e)]
        }
    }
    let w = World::new();
    let [q, u, x] = w.dynamicsymbols("q u x");
    let [m] = w.symbols("m");
    let [n] = w.frames("N");
    let [o, p] = w.points("O P");
    let build = |bad: bool| {
        let mut s = System::new(n, o);
        p.set_pos(o, q * n.x());
        s.add_coordinates([q]).unwrap().add_speeds([u]).unwrap();
        s.add_kdes([w.ex(u) - w.ex(q).dt()]).unwrap();
        s.add_bodies([Particle::new("bob", p, m)]).unwrap();
        s.add_actuator(Probe {
            w: &w,
            q,
            u,
            x,
            bad,
        })
        .unwrap();
        s.form_eoms()
    };
    let ok = build(false).unwrap();
    assert_eq!(ok.states, [q, u, x]);
    assert_eq!(ok.forcing[2], u, "q̇ replaced by u in the actuator's row");
    let err = build(true).unwrap_err();
    assert!(
        matches!(&err, MechError::UnsubstitutedDerivative { field, .. } if field == "outputs[rate]"),
        "{err}"
    );
}
