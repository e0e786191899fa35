//! Force and torque actuators through Kane's method on a slider and a pin.
//!
//! Slider: `P = q·N.x` from a fixed `O`, a `LinearPathway(O, P)` (so `L = |q|`, `L̇ = q·q̇/|q|`), a
//! particle at P. Each actuator's generalised force must be its force law times `∂L̇/∂u = 1` (for
//! `q > 0`), evaluated by hand. Tolerance 1e-14 relative (a couple of roundings in each route).

mod common;

use common::assert_rel;
use sinew_bio::{
    Actuator, CoulombKineticFriction, DuffingSpring, ForceActuator, LinearDamper, LinearPathway,
    LinearSpring, TorqueActuator, loads_of,
};
use sinew_mech::{Inertia, KanesMethod, Load, Particle, RigidBody, World, inertia_principal};
use sinew_sym::Expr;

struct Slider<'w> {
    w: &'w World,
    kane: KanesMethod<'w>,
    path: LinearPathway<'w>,
    q: Expr,
    u: Expr,
    p: sinew_mech::Point<'w>,
}

fn slider(w: &World) -> Slider<'_> {
    let a = w.arena();
    let [q, u] = w.dynamicsymbols("q, u");
    let [n] = w.frames("N");
    let [o, p] = w.points("O, P");
    o.set_vel(n, w.zero());
    p.set_pos(o, q * n.x());
    p.set_vel(n, u * n.x());
    let kane = KanesMethod::builder(n, [q], [u])
        .kd_eqs([a.sub(u, a.dt(q))])
        .build()
        .unwrap();
    Slider {
        w,
        kane,
        path: LinearPathway::new(o, p),
        q,
        u,
        p,
    }
}

impl<'w> Slider<'w> {
    fn generalized_force(
        &mut self,
        loads: &[Load<'w>],
        q: f64,
        u: f64,
        extra: &[(Expr, f64)],
    ) -> f64 {
        let [m] = self.w.symbols("m");
        let (fr, _) = self
            .kane
            .kanes_equations(&[Particle::new("P", self.p, m).into()], loads)
            .unwrap();
        let (qq, uu) = (self.q, self.u);
        self.w
            .arena()
            .eval_many(&[fr.as_slice()[0]], |x| {
                if x == qq {
                    Some(q)
                } else if x == uu {
                    Some(u)
                } else {
                    extra.iter().find(|(s, _)| *s == x).map(|&(_, v)| v)
                }
            })
            .unwrap()[0]
    }
}

#[test]
fn path_actuators_apply_their_force_laws() {
    let w = World::new();
    let a = w.arena();
    let mut s = slider(&w);
    let [k, l0, c, beta, alpha, f] = w.symbols("k, l0, c, beta, alpha, F");
    let vals = [
        (k, 10.0),
        (l0, 0.1),
        (c, 2.0),
        (beta, 3.0),
        (alpha, 40.0),
        (f, 7.0),
    ];
    let (q, u) = (0.3, -0.4);

    let force = ForceActuator {
        force: f,
        pathway: s.path,
    };
    let got = s.generalized_force(&force.to_loads().unwrap(), q, u, &vals);
    assert_rel(got, 7.0, 1e-14, "ForceActuator: +F pushes P away from O");

    let spring = LinearSpring::new(k, s.path, l0);
    let got = s.generalized_force(&spring.to_loads().unwrap(), q, u, &vals);
    assert_rel(got, -10.0 * (0.3 - 0.1), 1e-14, "LinearSpring −k(L − L0)");

    let damper = LinearDamper::new(c, s.path);
    let got = s.generalized_force(&damper.to_loads().unwrap(), q, u, &vals);
    assert_rel(got, -2.0 * u, 1e-14, "LinearDamper −c L̇");

    let duffing = DuffingSpring::new(beta, alpha, s.path, l0);
    let got = s.generalized_force(&duffing.to_loads().unwrap(), q, u, &vals);
    let x = 0.3 - 0.1;
    assert_rel(
        got,
        -3.0 * x - 40.0 * x * x * x,
        1e-14,
        "DuffingSpring −βx − αx³",
    );

    let [mu_k, mu_s, f_n, sigma] = w.symbols("mu_k, mu_s, f_n, sigma");
    let mut friction = CoulombKineticFriction::new(&w, mu_k, f_n, s.path);
    let fv = [(mu_k, 0.3), (f_n, 20.0), (mu_s, 0.5), (sigma, 1.5)];
    let got = s.generalized_force(&friction.to_loads().unwrap(), q, u, &fv);
    assert_rel(
        got,
        0.3 * 20.0,
        1e-14,
        "Coulomb opposes the (negative) velocity",
    );
    friction.mu_s = mu_s;
    friction.sigma = sigma;
    friction.v_s = a.float(0.5);
    let got = s.generalized_force(&friction.to_loads().unwrap(), q, u, &fv);
    let stribeck = (-(u / 0.5f64).powi(2)).exp();
    let want = (0.3 * 20.0 + (0.5 - 0.3) * 20.0 * stribeck) - 1.5 * u;
    assert_rel(got, want, 1e-14, "Coulomb with Stribeck and viscous terms");
    // At rest the Coulomb force is zero (sign(0) = 0).
    let got = s.generalized_force(&friction.to_loads().unwrap(), q, 0.0, &fv);
    assert_eq!(got, 0.0);

    // Several at once.
    let all = loads_of(&[&force, &spring, &damper]).unwrap();
    let got = s.generalized_force(&all, q, u, &vals);
    assert_rel(got, 7.0 - 2.0 - 2.0 * u, 1e-14, "sum of actuators");
}

/// A torque `T·N.z` on a pinned body B (reaction on ground N) gives `Q = T`; with the reaction on a
/// second pinned body C, `Q = (T, −T)`. Exact arithmetic: tolerance 1e-15.
#[test]
fn torque_actuator_acts_and_reacts() {
    let w = World::new();
    let a = w.arena();
    let [q1, q2, u1, u2] = w.dynamicsymbols("q1, q2, u1, u2");
    let [t] = w.symbols("T");
    let [n, b, c] = w.frames("N, B, C");
    let [o] = w.points("O");
    o.set_vel(n, w.zero());
    b.orient_axis(n, q1, n.z()).unwrap();
    b.set_ang_vel(n, u1 * n.z());
    c.orient_axis(n, q2, n.z()).unwrap();
    c.set_ang_vel(n, u2 * n.z());
    let one = a.int(1);
    let body = |name: &str, f| {
        RigidBody::new(
            name,
            o,
            f,
            one,
            Inertia::new(inertia_principal(f, one, one, one), o),
        )
    };
    let mut kane = KanesMethod::builder(n, [q1, q2], [u1, u2])
        .kd_eqs([a.sub(u1, a.dt(q1)), a.sub(u2, a.dt(q2))])
        .build()
        .unwrap();
    let act = TorqueActuator::new(t, n.z(), b).with_reaction(c);
    let loads = act.to_loads().unwrap();
    assert_eq!(loads.len(), 2);
    let (fr, _) = kane
        .kanes_equations(&[body("B", b).into(), body("C", c).into()], &loads)
        .unwrap();
    let v = fr.eval(|x| (x == t).then_some(2.5).or(Some(0.1))).unwrap();
    assert_rel(v[0], 2.5, 1e-15, "torque on the target");
    assert_rel(v[1], -2.5, 1e-15, "reaction");
    let ground = TorqueActuator::new(t, n.z(), b);
    assert_eq!(ground.to_loads().unwrap().len(), 1);
}
