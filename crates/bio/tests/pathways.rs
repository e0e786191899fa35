//! Pathways and wrapping geometries: SymPy's geodesic vectors (`wrapping_vectors.json`, made by the
//! spec's `scripts/wrap_vectors.py`), the virtual-work identity `Q = F·∂L̇/∂u` through Kane's method
//! for every pathway (the physics SymPy's `WrappingPathway` gets backwards, bug B3), and the errors.

mod common;

use common::{assert_abs, assert_rel, data, f, fs};
use sinew_bio::{
    Actuator, BioError, DeGroote2016Curves, FirstOrderActivationDeGroote2016, ForceActuator,
    Formulation, LinearPathway, MusculotendonConstants, MusculotendonDeGroote2016,
    ObstacleSetPathway, Pathway, WrappingCylinder, WrappingGeometry, WrappingPathway,
    WrappingSphere,
};
use sinew_mech::{Frame, KanesMethod, Load, Particle, Point, Vector, World};
use sinew_sym::{Expr, FxHashMap};

/// Constant positions fold to numbers: evaluate with no atoms bound.
fn num(w: &World, e: Expr) -> f64 {
    w.arena().eval_many(&[e], |_| None).unwrap()[0]
}

fn comps<'w>(w: &'w World, v: &Vector<'w>, n: Frame<'w>) -> Vec<f64> {
    let c = v.components_in(n).unwrap();
    w.arena().eval_many(&c, |_| None).unwrap()
}

/// Unit-vector components are compared with absolute error 1e-12 (relative to the vector's norm 1:
/// a zero component comes out as ~1e-17, not 0); lengths with relative 1e-12. The references are
/// SymPy Floats (15-digit evalf of exact-ish inputs) and ours is f64 arithmetic on the same inputs:
/// both within ~1e-15 of the truth.
const TOL: f64 = 1e-12;

#[test]
fn cylinder_geodesics_match_sympy() {
    let d = data("wrapping_vectors");
    let cases = d["WrappingCylinder"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for c in cases {
        let w = World::new();
        let a = w.arena();
        let [n] = w.frames("N");
        let [o, pa, pb] = w.points("O, A, B");
        let r = 0.5;
        let [ta, za] = fs(&c["A_theta_z"])[..] else {
            panic!()
        };
        let [tb, zb] = fs(&c["B_theta_z"])[..] else {
            panic!()
        };
        let at = |t: f64, z: f64| {
            Vector::new(n, [a.float(r * t.cos()), a.float(r * t.sin()), a.float(z)])
        };
        pa.set_pos(o, at(ta, za));
        pb.set_pos(o, at(tb, zb));
        let cyl = WrappingCylinder::new(a.rational(1, 2).unwrap(), o, n.z()).unwrap();
        // Constant points are checked at construction; SymPy's exact test rejected case 2
        // (θ = 2.5 rad on R = 1/2, bug B4): ours accepts it within tolerance.
        let path = WrappingPathway::new(pa, pb, cyl.clone()).unwrap();
        let len = num(&w, path.length().unwrap());
        let (va, vb) = cyl.geodesic_end_vectors(pa, pb).unwrap();
        let (va, vb) = (comps(&w, &va, n), comps(&w, &vb, n));
        let (want_len, want_va, want_vb) = if c.get("error").is_some() {
            // The helix by hand: θ = 2.5, s = Rθ, h = 0.3, tangents y and (sin θ, −cos θ, 0).
            let (s, h) = (r * 2.5, 0.3);
            let l = (s * s + h * h).sqrt();
            (
                l,
                vec![0.0, s / l, h / l],
                vec![s * 2.5f64.sin() / l, -s * 2.5f64.cos() / l, -h / l],
            )
        } else {
            (f(&c["length"]), fs(&c["vA"]), fs(&c["vB"]))
        };
        assert_rel(len, want_len, TOL, "cylinder geodesic length");
        for i in 0..3 {
            assert_abs(va[i], want_va[i], TOL, "cylinder vA");
            assert_abs(vb[i], want_vb[i], TOL, "cylinder vB");
        }
    }
}

#[test]
fn sphere_geodesics_match_sympy() {
    let d = data("wrapping_vectors");
    let cases = d["WrappingSphere"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    for c in cases {
        let w = World::new();
        let a = w.arena();
        let [n] = w.frames("N");
        let [o, pa, pb] = w.points("O, A, B");
        let r = f(&c["radius"]);
        let place = |p: Point<'_>, u: Vec<f64>| {
            p.set_pos(o, Vector::new(n, [0, 1, 2].map(|i| a.float(r * u[i]))));
        };
        place(pa, fs(&c["A_unit"]));
        place(pb, fs(&c["B_unit"]));
        let sphere = WrappingSphere::new(a.float(r), o);
        let path = WrappingPathway::new(pa, pb, sphere).unwrap();
        assert_rel(
            num(&w, path.length().unwrap()),
            f(&c["length"]),
            TOL,
            "sphere length",
        );
        let (va, vb) = sphere.geodesic_end_vectors(pa, pb).unwrap();
        let (va, vb) = (comps(&w, &va, n), comps(&w, &vb, n));
        let (want_va, want_vb) = (fs(&c["vA"]), fs(&c["vB"]));
        for i in 0..3 {
            assert_abs(va[i], want_va[i], TOL, "sphere vA");
            assert_abs(vb[i], want_vb[i], TOL, "sphere vB");
        }
    }
}

/// A 1-DoF test rig (the spec's `wrap_sign.py`): `O` fixed, `A = r·N.x` fixed, `B = r(cos q, sin q, h)`
/// moving with speed `u = q̇`, a particle at B.
struct Rig<'w> {
    w: &'w World,
    n: Frame<'w>,
    o: Point<'w>,
    pa: Point<'w>,
    pb: Point<'w>,
    q: Expr,
    u: Expr,
    r: Expr,
}

fn rig(w: &World, rise: f64) -> Rig<'_> {
    let a = w.arena();
    let [q, u] = w.dynamicsymbols("q, u");
    let [r] = w.symbols("r");
    let [n] = w.frames("N");
    let [o, pa, pb] = w.points("pO, pA, pB");
    o.set_vel(n, w.zero());
    pa.set_pos(o, r * n.x());
    pa.set_vel(n, w.zero());
    let (c, s) = (a.mul(r, a.cos(q)), a.mul(r, a.sin(q)));
    pb.set_pos(o, Vector::new(n, [c, s, a.float(rise)]));
    Rig {
        w,
        n,
        o,
        pa,
        pb,
        q,
        u,
        r,
    }
}

impl<'w> Rig<'w> {
    /// `Fr[0]` of Kane's method with `loads`, and `∂L̇/∂u` of `path`.
    fn fr_and_dldu(&self, path: &dyn Pathway<'w>, loads: &[Load<'w>]) -> (Expr, Expr) {
        let a = self.w.arena();
        let [m] = self.w.symbols("m");
        let mut kane = KanesMethod::builder(self.n, [self.q], [self.u])
            .kd_eqs([a.sub(self.u, a.dt(self.q))])
            .build()
            .unwrap();
        let (fr, _) = kane
            .kanes_equations(&[Particle::new("P", self.pb, m).into()], loads)
            .unwrap();
        let qdot: FxHashMap<Expr, Expr> = [(a.dt(self.q), self.u)].into_iter().collect();
        let ldot = a.subs(path.extension_velocity().unwrap(), &qdot);
        (fr.as_slice()[0], a.diff(ldot, self.u).unwrap())
    }

    fn at(&self, e: Expr, q: f64, extra: &[(Expr, f64)]) -> f64 {
        let a = self.w.arena();
        a.eval_many(&[e], |x| {
            if x == self.q {
                Some(q)
            } else if x == self.r {
                Some(0.05)
            } else if x == self.u || x == a.dt(self.q) {
                Some(0.3)
            } else {
                extra.iter().find(|(s, _)| *s == x).map(|&(_, v)| v)
            }
        })
        .unwrap()[0]
    }
}

/// For every pathway, `Q = F·∂L̇/∂u` (expansile F): the generalised force of `to_loads(F)` through
/// Kane's method is the virtual work of F along the length. SymPy's `WrappingPathway` gives
/// `−F·∂L̇/∂u` here (`scripts/wrap_sign*.py`: ratio −1.0); ours gives +1 like `LinearPathway`.
/// Tolerance 1e-12 relative: two f64 evaluations of the same quantity by different routes (loads
/// dotted with partial velocities vs derivative of the length), each a few ulps.
#[test]
fn every_pathway_does_virtual_work_f_times_ldot() {
    for rise in [0.0, 0.02] {
        let w = World::new();
        let a = w.arena();
        let g = rig(&w, rise);
        let [force] = w.symbols("F");
        let via = g.o.locatenew(
            "V",
            Vector::new(g.n, [a.int(0), a.mul(a.int(2), g.r), a.int(0)]),
        );
        via.set_vel(g.n, w.zero());
        let mut paths: Vec<(&str, Box<dyn Pathway<'_> + '_>)> = vec![
            ("linear", Box::new(LinearPathway::new(g.pa, g.pb))),
            (
                "obstacle set",
                Box::new(ObstacleSetPathway::new([g.pa, via, g.pb]).unwrap()),
            ),
            (
                "cylinder",
                Box::new(
                    WrappingPathway::new(
                        g.pa,
                        g.pb,
                        WrappingCylinder::new(g.r, g.o, g.n.z()).unwrap(),
                    )
                    .unwrap(),
                ),
            ),
        ];
        if rise == 0.0 {
            paths.push((
                "sphere",
                Box::new(WrappingPathway::new(g.pa, g.pb, WrappingSphere::new(g.r, g.o)).unwrap()),
            ));
        }
        for (name, path) in &paths {
            let loads = ForceActuator {
                force,
                pathway: path.as_ref(),
            }
            .to_loads()
            .unwrap();
            let (fr, dldu) = g.fr_and_dldu(path.as_ref(), &loads);
            for q in [0.3, 1.1, 2.0, 2.9] {
                let fv = [(force, 1.7)];
                let got = g.at(fr, q, &fv);
                let want = 1.7 * g.at(dldu, q, &fv);
                assert_rel(
                    got,
                    want,
                    1e-12,
                    &format!("{name} (rise {rise}) at q = {q}"),
                );
                assert!(want.abs() > 1e-6, "a non-trivial check");
            }
        }
    }
}

/// A cylinder fixed in a rotating frame: `B_f` rotates about `N.x` by `q1`, the cylinder's axis is
/// `B_f.z`; `A` is fixed in `B_f`, `P` in a frame `C` turning about `B_f.z` by `q2`, at a rise of
/// 0.02 (a helix). The length depends on `q2` only, so a rigid rotation `q1` of the whole system
/// must do no work: `Q1 = 0`. That holds only with the contact-force moment on `B_f`
/// (`fixed_in`); without it `Q1 ≠ 0`. And `Q2 = F·dL/dq2` either way. Tolerance: `Q1` to 1e-15
/// absolute (it is a sum of O(F·r) terms that cancel), `Q2` 1e-12 relative.
#[test]
fn rotating_cylinder_needs_the_contact_moment() {
    let w = World::new();
    let a = w.arena();
    let [q1, q2, u1, u2] = w.dynamicsymbols("q1, q2, u1, u2");
    let [n, bf, cf] = w.frames("N, Bf, C");
    let [o, pa, pp] = w.points("O, A, P");
    bf.orient_axis(n, q1, n.x()).unwrap();
    bf.set_ang_vel(n, u1 * n.x());
    cf.orient_axis(bf, q2, bf.z()).unwrap();
    cf.set_ang_vel(bf, u2 * bf.z());
    o.set_vel(n, w.zero());
    let r = a.float(0.05);
    pa.set_pos(o, r * bf.x());
    pa.v2pt_theory(o, n, bf).unwrap();
    pp.set_pos(o, r * cf.x() + 0.02 * bf.z());
    pp.v2pt_theory(o, n, cf).unwrap();
    let [force, m] = w.symbols("F, m");
    let values = |q2v: f64| {
        move |x: Expr| {
            Some(if x == q1 {
                0.4
            } else if x == q2 {
                q2v
            } else if x == force {
                -3.0
            } else {
                0.2
            })
        }
    };
    for fixed in [true, false] {
        let cyl = WrappingCylinder::new(r, o, bf.z()).unwrap();
        let cyl = if fixed { cyl.fixed_in(bf) } else { cyl };
        let path = WrappingPathway::new(pa, pp, cyl).unwrap();
        let loads = path.to_loads(force).unwrap();
        assert_eq!(loads.len(), if fixed { 4 } else { 3 });
        let mut kane = KanesMethod::builder(n, [q1, q2], [u1, u2])
            .kd_eqs([a.sub(u1, a.dt(q1)), a.sub(u2, a.dt(q2))])
            .build()
            .unwrap();
        let bodies = [
            Particle::new("pa", pa, m).into(),
            Particle::new("pp", pp, m).into(),
        ];
        let (fr, _) = kane.kanes_equations(&bodies, &loads).unwrap();
        let dl = a.diff(path.length().unwrap(), q2).unwrap();
        for q2v in [0.7, 2.2, 4.0] {
            let v = a
                .eval_many(&[fr.as_slice()[0], fr.as_slice()[1], dl], values(q2v))
                .unwrap();
            assert_rel(v[1], -3.0 * v[2], 1e-12, "Q2 = F dL/dq2");
            if fixed {
                assert_abs(v[0], 0.0, 1e-15, "Q1 = 0 with the contact moment");
            } else {
                assert!(
                    v[0].abs() > 1e-4,
                    "without the moment a rigid rotation does work: {}",
                    v[0]
                );
            }
        }
    }
}

/// The brief's physics check: the same contracting muscle on the wrapping path (over the cylinder)
/// and on the straight chord between the same points gives generalised forces of the same sign
/// (negative: both lengths grow with q, and a muscle in tension shortens its path), each equal to
/// `force·dL/dq` (1e-12). SymPy's wrapping pathway gives the opposite sign.
#[test]
fn muscle_on_wrapping_and_linear_paths_pulls_the_same_way() {
    let w = World::new();
    let a = w.arena();
    let g = rig(&w, 0.0);
    let constants = MusculotendonConstants {
        tendon_slack_length: a.float(0.01),
        peak_isometric_force: a.float(500.0),
        optimal_fiber_length: a.float(0.05),
        maximal_fiber_velocity: a.float(10.0),
        optimal_pennation_angle: a.float(0.0),
        fiber_damping_coefficient: a.float(0.1),
    };
    let act = FirstOrderActivationDeGroote2016::with_defaults(a, "m").unwrap();
    let muscle = MusculotendonDeGroote2016::new(
        "m",
        Formulation::RigidTendon,
        constants,
        DeGroote2016Curves::with_defaults(a),
        act,
    )
    .unwrap();
    let wrap = muscle
        .clone()
        .on_pathway(
            WrappingPathway::new(
                g.pa,
                g.pb,
                WrappingCylinder::new(g.r, g.o, g.n.z()).unwrap(),
            )
            .unwrap(),
        )
        .unwrap();
    let line = muscle.on_pathway(LinearPathway::new(g.pa, g.pb)).unwrap();
    let act_state = [(a.dynamic("a_m"), 0.7)];
    for q in [0.9, 1.4, 2.2] {
        let mut signs = vec![];
        for (name, path, loads, force) in [
            (
                "wrapping",
                wrap.pathway() as &dyn Pathway<'_>,
                wrap.to_loads().unwrap(),
                wrap.equations().force(),
            ),
            (
                "linear",
                line.pathway() as &dyn Pathway<'_>,
                line.to_loads().unwrap(),
                line.equations().force(),
            ),
        ] {
            let (fr, _) = g.fr_and_dldu(path, &loads);
            let dl = a.diff(path.length().unwrap(), g.q).unwrap();
            let q_gen = g.at(fr, q, &act_state);
            let f_t = -g.at(force, q, &act_state);
            assert!(f_t > 0.0, "{name}: the tendon is in tension ({f_t} N)");
            assert!(g.at(dl, q, &act_state) > 0.0, "{name}: L grows with q");
            assert_rel(q_gen, -f_t * g.at(dl, q, &act_state), 1e-12, name);
            signs.push(q_gen.signum());
        }
        assert_eq!(signs, [-1.0, -1.0], "both pull at q = {q}");
    }
}

#[test]
fn bad_pathways_are_typed_errors() {
    let w = World::new();
    let a = w.arena();
    let [n] = w.frames("N");
    let [o, pa, pb, pc] = w.points("O, A, B, C");
    pa.set_pos(o, 0.5 * n.x());
    pb.set_pos(o, 0.6 * n.y());
    pc.set_pos(o, -0.5 * n.x());
    assert_eq!(
        ObstacleSetPathway::new([pa]).unwrap_err(),
        BioError::TooFewAttachments {
            what: "ObstacleSetPathway".into(),
            min: 2,
            got: 1
        }
    );
    let half = a.float(0.5);
    let cyl = WrappingCylinder::new(half, o, n.z()).unwrap();
    let err = WrappingPathway::new(pa, pb, cyl).unwrap_err();
    assert!(
        matches!(err, BioError::PointNotOnSurface { ref point, distance, radius, .. }
        if point == "B" && (distance - 0.6).abs() < 1e-15 && radius == 0.5),
        "{err}"
    );
    let err = WrappingPathway::new(pa, pb, WrappingSphere::new(half, o)).unwrap_err();
    assert!(matches!(err, BioError::PointNotOnSurface { .. }));
    let err = WrappingPathway::new(pa, pc, WrappingSphere::new(half, o)).unwrap_err();
    assert!(matches!(err, BioError::DegenerateGeodesic { .. }), "{err}");
    let err =
        WrappingPathway::new(pa, pa, WrappingCylinder::new(half, o, n.z()).unwrap()).unwrap_err();
    assert!(
        matches!(err, BioError::DegenerateGeodesic { ref geometry, .. } if geometry == "cylinder")
    );
    // Within tolerance is on the surface; beyond it is not (default 1e-9 relative).
    pb.set_pos(o, (0.5 * (1.0 + 1e-12)) * n.y());
    WrappingPathway::new(pa, pb, WrappingSphere::new(half, o)).unwrap();
    pb.set_pos(o, (0.5 * (1.0 + 1e-6)) * n.y());
    assert!(WrappingPathway::new(pa, pb, WrappingSphere::new(half, o)).is_err());
    // Moving points are checked at a numeric state.
    let [q] = w.dynamicsymbols("q");
    let [pm] = w.points("M");
    pm.set_pos(
        o,
        Vector::new(
            n,
            [
                a.mul(a.float(0.6), a.cos(q)),
                a.mul(a.float(0.6), a.sin(q)),
                a.int(0),
            ],
        ),
    );
    let path =
        WrappingPathway::new(pa, pm, WrappingCylinder::new(half, o, n.z()).unwrap()).unwrap();
    let err = path.validate(|x| (x == q).then_some(1.0)).unwrap_err();
    assert!(matches!(err, BioError::PointNotOnSurface { ref point, .. } if point == "M"));
}
