//! Kane's equations against SymPy 1.14 (`data/kane_refs.json`, written by `data/make_refs.py`).
//!
//! For every model and point: `mass_matrix_full`, `forcing_full`, SymPy's reduced `mass_matrix` and
//! `forcing`, and the explicit `ẋ = mass_matrix_full⁻¹ forcing_full`, evaluated here in f64 by
//! `Arena::eval_many` and an LU solve with partial pivoting; plus the augmented (multiplier) form,
//! whose `[q̇; u̇]` must equal SymPy's `ẋ` as well.
//!
//! Tolerance: 1e-12, normwise relative (`max|a − b| / max|b|` per quantity and point). The references
//! are correctly rounded (mpmath at 40 digits), so the difference is Sinew's f64 error alone: each
//! entry is a DAG of at most a few hundred operations, each rounded to 1.1e-16, and the solve
//! multiplies by the condition number of the mass matrix (below 1e3 at these random states). The
//! largest difference observed is printed by each test (at most 2.6e-15, on the double pendulum and
//! the arm); any formula or sign mistake gives differences of order one.

mod common;

use common::*;
use sinew_mech::{ConstraintSolver, World};

const TOL: f64 = 1e-12;

fn model_ref(name: &str) -> serde_json::Value {
    let refs = load_json("kane_refs.json");
    refs["models"]
        .as_array()
        .expect("models")
        .iter()
        .find(|m| m["name"] == name)
        .unwrap_or_else(|| panic!("model {name} in kane_refs.json"))
        .clone()
}

/// Checks a built model against its references; returns the largest normwise difference seen.
fn check(name: &str, model: &Model<'_>, w: &World) -> f64 {
    let r = model_ref(name);
    let mut qu = names(&r["q"]);
    qu.extend(names(&r["u"]));
    let spec = names(&r["specified"]);
    let params = names(&r["parameters"]);
    // The same names, in the same order, as SymPy's KanesMethod.q and .u.
    let ours: Vec<String> = model
        .kane
        .q()
        .as_slice()
        .iter()
        .chain(model.kane.u().as_slice())
        .map(|&e| w.arena().display(e).to_string().replace("(t)", ""))
        .collect();
    assert_eq!(ours, qu, "{name}: state order");

    let kane = &model.kane;
    let (mmf, ff) = (
        kane.mass_matrix_full().unwrap(),
        kane.forcing_full().unwrap(),
    );
    let (mm, fo) = (kane.mass_matrix().unwrap(), kane.forcing().unwrap());
    let (amf, aff) = (
        kane.augmented_mass_matrix_full().unwrap(),
        kane.augmented_forcing_full().unwrap(),
    );
    let nx = qu.len();
    assert_eq!(mmf.shape(), (nx, nx), "{name}: mass_matrix_full shape");
    let mut worst = 0.0f64;
    for (k, pt) in r["points"].as_array().expect("points").iter().enumerate() {
        let b = binding(
            w,
            &qu,
            &f64s(&pt["state"]),
            &spec,
            &f64s(&pt["specified"]),
            &params,
            &f64s(&pt["parameters"]),
        );
        let m_val = eval(&mmf, &b);
        let f_val = eval(&ff, &b);
        let xdot = lu_solve(nx, &m_val, &f_val);
        let want_xdot = f64s(&pt["xdot"]);
        let am = eval(&amf, &b);
        let af = eval(&aff, &b);
        let sol = lu_solve(af.len(), &am, &af);
        let diffs = [
            (
                "mass_matrix_full",
                rel_diff(&m_val, &matrix_f64(&pt["mass_matrix_full"])),
            ),
            ("forcing_full", rel_diff(&f_val, &f64s(&pt["forcing_full"]))),
            (
                "mass_matrix",
                rel_diff(&eval(&mm, &b), &matrix_f64(&pt["mass_matrix"])),
            ),
            ("forcing", rel_diff(&eval(&fo, &b), &f64s(&pt["forcing"]))),
            ("xdot", rel_diff(&xdot, &want_xdot)),
            ("augmented xdot", rel_diff(&sol[..nx], &want_xdot)),
        ];
        for (what, d) in diffs {
            assert!(d <= TOL, "{name} point {k}: {what} differs by {d:e}");
            worst = worst.max(d);
        }
    }
    println!("{name}: largest normwise relative difference {worst:.2e}");
    worst
}

#[test]
fn simple_pendulum_matches_sympy() {
    let w = World::new();
    let m = simple_pendulum(&w).unwrap();
    check("simple_pendulum", &m, &w);
}

#[test]
fn double_pendulum_matches_sympy() {
    let w = World::new();
    let m = double_pendulum(&w).unwrap();
    check("double_pendulum", &m, &w);
}

#[test]
fn rolling_disc_matches_sympy() {
    let w = World::new();
    let m = rolling_disc(&w, true, ConstraintSolver::Symbolic).unwrap();
    // Two dependent speeds: 5 coordinates + 3 reduced rows + 2 constraint rows.
    assert_eq!(m.kane.mass_matrix().unwrap().shape(), (5, 5));
    check("rolling_disc", &m, &w);
}

#[test]
fn rolling_disc_implicit_kinematics_matches_sympy() {
    let w = World::new();
    let m = rolling_disc(&w, false, ConstraintSolver::Symbolic).unwrap();
    check("rolling_disc_implicit", &m, &w);
}

#[test]
fn n_link_pendulum_on_cart_matches_sympy() {
    for n in [1, 3, 5] {
        let w = World::new();
        let m = n_link_pendulum_on_cart(&w, n).unwrap();
        check(&format!("n_link_pendulum_on_cart_{n}"), &m, &w);
    }
}

#[test]
fn pin_and_prismatic_joints_match_sympy() {
    let w = World::new();
    let m = joints(&w).unwrap();
    check("joints", &m, &w);
}

#[test]
fn arm_lever_without_muscles_matches_sympy() {
    let w = World::new();
    let m = arm_lever(&w, ConstraintSolver::Symbolic).unwrap();
    assert_eq!(m.kane.mass_matrix().unwrap().shape(), (4, 4));
    check("arm_lever", &m, &w);
    // The same acceleration constraints given explicitly (in u̇, u, q) give the same equations.
    let w2 = World::new();
    let m2 = arm_lever_with(&w2, ConstraintSolver::Symbolic, true).unwrap();
    check("arm_lever", &m2, &w2);
}

/// The 4×4 mass matrix (1 dynamical row, 3 acceleration-constraint rows) of the tutorial at the 20
/// points of the independent reference `shared/reference/arm_lever_checks.json` (its muscles do not
/// enter the mass matrix), copied by make_refs.py. Same tolerance and reason as above.
#[test]
fn arm_lever_mass_matrix_matches_the_tutorial_reference() {
    let w = World::new();
    let m = arm_lever(&w, ConstraintSolver::Symbolic).unwrap();
    let r = model_ref("arm_lever");
    let cross = &r["tutorial_crosscheck"];
    assert!(cross.is_object(), "make_refs.py found the shared reference");
    let params = names(&r["parameters"]);
    let pv = f64s(&cross["parameters"]);
    let qu: Vec<String> = ["q1", "q2", "q3", "q4", "u1", "u2", "u3", "u4"]
        .map(String::from)
        .to_vec();
    let mm = m.kane.mass_matrix().unwrap();
    let points = cross["points"].as_array().expect("points");
    assert_eq!(points.len(), 20);
    for pt in points {
        let b = binding(&w, &qu, &f64s(&pt["state"]), &[], &[], &params, &pv);
        let d = rel_diff(&eval(&mm, &b), &matrix_f64(&pt["mass_matrix"]));
        assert!(d <= TOL, "tutorial mass matrix differs by {d:e}");
    }
    // The tutorial's printed value at its initial state, first row (8 digits printed).
    let x0 = [
        0.08726646259971647,
        -0.010644176003745788,
        0.16491940548323492,
        1.54789984841225,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    let b = binding(&w, &qu, &x0, &[], &[], &params, &pv);
    let v = eval(&mm, &b);
    let printed = [0.00333333, -0.15174161, -0.00109772, -0.00152436];
    for (got, want) in v[..4].iter().zip(printed) {
        assert!(
            (got - want).abs() < 5e-9,
            "printed to 8 decimals: {got} vs {want}"
        );
    }
}

/// With `ConstraintSolver::Numeric` nothing is eliminated symbolically: SymPy's reduced forms are
/// refused with a typed error and the augmented system still gives SymPy's `ẋ`.
#[test]
fn numeric_constraint_solver_keeps_the_solve_numeric() {
    fn arm(w: &World) -> sinew_mech::Result<Model<'_>> {
        arm_lever(w, ConstraintSolver::Numeric)
    }
    fn disc(w: &World) -> sinew_mech::Result<Model<'_>> {
        rolling_disc(w, true, ConstraintSolver::Numeric)
    }
    type Build = for<'w> fn(&'w World) -> sinew_mech::Result<Model<'w>>;
    for (name, build) in [("arm_lever", arm as Build), ("rolling_disc", disc as Build)] {
        let w = World::new();
        let m = build(&w).unwrap();
        assert!(matches!(
            m.kane.mass_matrix_full(),
            Err(sinew_mech::MechError::EliminationSkipped { .. })
        ));
        let r = model_ref(name);
        let mut qu = names(&r["q"]);
        qu.extend(names(&r["u"]));
        let params = names(&r["parameters"]);
        let amf = m.kane.augmented_mass_matrix_full().unwrap();
        let aff = m.kane.augmented_forcing_full().unwrap();
        for pt in r["points"].as_array().expect("points") {
            let b = binding(
                &w,
                &qu,
                &f64s(&pt["state"]),
                &[],
                &[],
                &params,
                &f64s(&pt["parameters"]),
            );
            let sol = lu_solve(aff.len(), &eval(&amf, &b), &eval(&aff, &b));
            let d = rel_diff(&sol[..qu.len()], &f64s(&pt["xdot"]));
            assert!(d <= TOL, "{name}: augmented xdot differs by {d:e}");
        }
    }
}

/// `LagrangesMethod` for a particle in Cartesian coordinates with one holonomic constraint (one
/// multiplier) and viscous damping through the force list: `mass_matrix_full`, `forcing_full` and
/// the solution `[q̇; q̈; λ]` against SymPy. Same tolerance and reason as above.
#[test]
fn lagranges_method_with_a_constraint_matches_sympy() {
    use sinew_mech::{LagrangesMethod, Particle, lagrangian};
    let w = World::new();
    let a = w.arena();
    let [x, y] = w.dynamicsymbols("x y");
    let [m, g, l, c] = w.symbols("m g l c");
    let [n] = w.frames("N");
    let [o] = w.points("O");
    o.set_vel(n, w.zero());
    let p = o.locatenew("P", x * n.x() + y * n.y());
    p.set_vel(n, a.dt(x) * n.x() + a.dt(y) * n.y());
    let bob = Particle::new("bob", p, m);
    let lag = lagrangian(n, &[bob.into()], a.product([m, g, y])).unwrap();
    let damping = -(p.vel(n).unwrap() * c);
    let hol = a.sum([a.powi(x, 2), a.powi(y, 2), a.neg(a.powi(l, 2))]);
    let mut lm = LagrangesMethod::builder(&w, lag, [x, y])
        .forcelist(&[sinew_mech::Load::force(p, damping)], n)
        .hol_coneqs([hol])
        .build()
        .unwrap();
    lm.form_lagranges_equations().unwrap();
    let (mf, ff) = (lm.mass_matrix_full().unwrap(), lm.forcing_full().unwrap());
    assert_eq!(mf.shape(), (5, 5));
    assert_eq!(lm.mass_matrix().unwrap().shape(), (2, 3));
    let refs = load_json("kane_refs.json");
    let r = &refs["lagrange"][0];
    let params = names(&r["parameters"]);
    for pt in r["points"].as_array().expect("points") {
        let st = f64s(&pt["state"]);
        let mut b = binding(&w, &[], &[], &[], &[], &params, &f64s(&pt["parameters"]));
        for (k, name) in ["x", "y"].iter().enumerate() {
            b.insert(a.dynamic(name), st[k]);
            b.insert(a.dynamic_derivative(name, 1), st[2 + k]);
        }
        let mv = eval(&mf, &b);
        let fv = eval(&ff, &b);
        let sol = lu_solve(5, &mv, &fv);
        for (what, d) in [
            (
                "mass_matrix_full",
                rel_diff(&mv, &matrix_f64(&pt["mass_matrix_full"])),
            ),
            ("forcing_full", rel_diff(&fv, &f64s(&pt["forcing_full"]))),
            ("solution", rel_diff(&sol, &f64s(&pt["solution"]))),
        ] {
            assert!(d <= TOL, "lagrange: {what} differs by {d:e}");
        }
    }
}
