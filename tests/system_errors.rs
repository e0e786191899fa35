//! The errors of assembling a model with `System` and `OdeModel::from_system`: each names the
//! offending item and is shown verbatim in `docs/errors.md` (section "Assembling a model with
//! `System`").

mod common;
use common::documented;
use sinew::OdeModel;
use sinew_mech::{Actuator, EomMethod, Load, Particle, RigidBody, System, World};
use sinew_sym::Expr;

/// A pendulum: bob of mass `m` on a rod of length `l` about `O`, gravity `g`.
fn pendulum(w: &World) -> System<'_> {
    let [m, l, g] = w.symbols_ex("m l g");
    let [q, u] = w.dynamicsymbols_ex("q u");
    let [n, b] = w.frames("N B");
    let [o, p] = w.points("O P");
    let mut s = System::from_newtonian(&RigidBody::ground("ground", o, n));
    b.orient_axis(n, q, n.z()).unwrap();
    b.set_ang_vel(n, u * n.z());
    p.set_pos(o, -(l * b.y()));
    p.v2pt_theory(o, n, b).unwrap();
    s.add_coordinates([q]).unwrap().add_speeds([u]).unwrap();
    s.add_kdes([u - q.dt()]).unwrap();
    s.add_bodies([Particle::new("bob", p, m)]).unwrap();
    s.apply_uniform_gravity(-(g * n.y())).unwrap();
    s
}

#[test]
fn invalid_system() {
    let w = World::new();
    let mut s = pendulum(&w);
    let [q2, u2] = w.dynamicsymbols("q2 u2");
    s.add_dependent_coordinates([q2]).unwrap();
    s.add_dependent_speeds([u2]).unwrap();
    let e = s.form_eoms().unwrap_err();
    documented(
        &e.to_string(),
        &[
            "holonomic constraints",
            "velocity constraints",
            "3 problem(s)",
        ],
    );
}

#[test]
fn already_in_system() {
    let w = World::new();
    let mut s = pendulum(&w);
    let [q] = w.dynamicsymbols("q");
    let e = s.add_coordinates([q]).err().unwrap();
    documented(&e.to_string(), &["coordinate `q(t)`"]);
}

#[test]
fn zero_constraint() {
    let w = World::new();
    let mut s = pendulum(&w);
    let zero = w.arena().int(0);
    let e = s.add_holonomic_constraints([zero]).err().unwrap();
    documented(&e.to_string(), &["holonomic constraint number 0"]);
}

#[test]
fn lagrange_with_constraints() {
    let w = World::new();
    let mut s = pendulum(&w);
    let [q2, u2] = w.dynamicsymbols_ex("q2 u2");
    let [q] = w.dynamicsymbols("q");
    s.add_dependent_coordinates([q2])
        .unwrap()
        .add_dependent_speeds([u2])
        .unwrap()
        .add_kdes([u2 - q2.dt()])
        .unwrap()
        .add_holonomic_constraints([q2 - q])
        .unwrap();
    assert!(s.form_eoms().is_ok());
    let e = s.form_eoms_with(EomMethod::Lagrange).unwrap_err();
    documented(&e.to_string(), &["1 holonomic and 1 velocity constraints"]);
}

/// An actuator output that holds `u̇`.
struct Rate<'w> {
    w: &'w World,
}

impl<'w> Actuator<'w> for Rate<'w> {
    fn to_loads(&self) -> sinew_mech::Result<Vec<Load<'w>>> {
        Ok(vec![])
    }
    fn outputs(&self) -> Vec<(String, Expr)> {
        vec![("udot".into(), self.w.dt(self.w.arena().dynamic("u")))]
    }
}

#[test]
fn unsubstituted_derivative() {
    let w = World::new();
    let mut s = pendulum(&w);
    s.add_actuator(Rate { w: &w }).unwrap();
    let e = s.form_eoms().unwrap_err();
    documented(&e.to_string(), &["outputs[udot]", "Derivative(u(t), t)"]);
}

#[test]
fn from_system_unknown_name() {
    let w = World::new();
    let eoms = pendulum(&w).form_eoms().unwrap();
    let e = OdeModel::from_system("p", w.into_arena(), &eoms, &[("mm", 1.0)])
        .err()
        .unwrap();
    documented(
        &e.to_string(),
        &["`mm`", "states: q, u", "constants: m, l, g"],
    );
}

#[test]
fn from_system_missing_value() {
    let w = World::new();
    let eoms = pendulum(&w).form_eoms().unwrap();
    let e = OdeModel::from_system("p", w.into_arena(), &eoms, &[("m", 1.0), ("q", 0.1)])
        .err()
        .unwrap();
    documented(&e.to_string(), &["l, g"]);
}
