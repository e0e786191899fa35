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
