//! The DeGroote 2016 musculotendon against SymPy 1.14 (`musculotendon_vectors.json`, made by the
//! spec's `scripts/mt_vectors.py`: 30-digit mpmath at the exact binary inputs) and against itself
//! across formulations.
//!
//! Setup as in the script: path length `l_MT = q`, extension velocity `v_MT = q̇`, `F_M_max = 500`,
//! `l_M_opt = 0.18`, `l_T_slack = 0.165`, `v_M_max = 10`, `β = 0.1`, SymPy's curve and activation
//! defaults, `α_opt ∈ {0, 0.3}`.

mod common;

use common::{Values, assert_abs, assert_rel, data, f, fs};
use sinew_bio::{
    BioError, DeGroote2016Curves, FirstOrderActivationDeGroote2016, Formulation,
    MusculotendonConstants, MusculotendonDeGroote2016, MusculotendonEquations,
    ZerothOrderActivation,
};
use sinew_sym::{Arena, Expr, FxHashMap};

/// Relative tolerance against the SymPy vectors. The references are exact to double rounding; the
/// largest amplification in our f64 evaluation is the tendon curve (condition ≈ 63 at F̃_T = 0.3)
/// after the subtraction `l_MT − l_M cos α` (condition ≈ 2), then `fv⁻¹` (condition ≲ 10): a few
/// hundred ulps ≈ 1e-13 at worst.
const REL: f64 = 1e-12;

fn formulation(name: &str) -> Formulation {
    match name {
        "RIGID_TENDON" => Formulation::RigidTendon,
        "FIBER_LENGTH_EXPLICIT" => Formulation::FiberLengthExplicit,
        "TENDON_FORCE_EXPLICIT" => Formulation::TendonForceExplicit,
        other => panic!("unknown formulation {other}"),
    }
}

fn constants(a: &Arena, alpha: f64, beta: f64) -> MusculotendonConstants {
    MusculotendonConstants {
        tendon_slack_length: a.float(0.165),
        peak_isometric_force: a.float(500.0),
        optimal_fiber_length: a.float(0.18),
        maximal_fiber_velocity: a.float(10.0),
        optimal_pennation_angle: a.float(alpha),
        fiber_damping_coefficient: a.float(beta),
    }
}

fn muscle(a: &Arena, form: Formulation, alpha: f64, beta: f64) -> MusculotendonEquations {
    let act = FirstOrderActivationDeGroote2016::with_defaults(a, "m").unwrap();
    let q = a.dynamic("q");
    MusculotendonDeGroote2016::new(
        "m",
        form,
        constants(a, alpha, beta),
        DeGroote2016Curves::with_defaults(a),
        act,
    )
    .unwrap()
    .equations(a, q, a.dt(q))
    .unwrap()
}

/// Values for the path, the excitation and the given states.
fn state_values(a: &Arena, l_mt: f64, v_mt: f64, e: f64, x: &[(Expr, f64)]) -> Values {
    let mut v = Values::new();
    let q = a.dynamic("q");
    v.set(q, l_mt).set(a.dt(q), v_mt).dynamic(a, "e_m", e);
    for &(s, val) in x {
        v.set(s, val);
    }
    v
}

struct Case {
    form: Formulation,
    alpha: f64,
    l_mt: f64,
    v_mt: f64,
    e: f64,
    x: Vec<f64>,
    x_names: Vec<String>,
    f_t: f64,
    xdot: Vec<f64>,
}

fn cases() -> Vec<Case> {
    let d = data("musculotendon_vectors");
    d["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Case {
            form: formulation(c["formulation"].as_str().unwrap()),
            alpha: f(&c["alpha_opt"]),
            l_mt: f(&c["l_MT"]),
            v_mt: f(&c["v_MT"]),
            e: f(&c["e"]),
            x: fs(&c["x"]),
            x_names: c["x_names"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s.as_str().unwrap().to_owned())
                .collect(),
            f_t: f(&c["F_T"]),
            xdot: fs(&c["xdot"]),
        })
        .collect()
}

/// Every SymPy case: state names, tendon force and state derivatives.
///
/// * `α_opt = 0`, all three formulations, and `α_opt = 0.3` for the two elastic ones: our equations
///   are SymPy's, so F_T and ẋ must match to `REL`.
/// * `α_opt = 0.3`, rigid tendon: SymPy projects the fibre force with `cos α_opt` (bug B1); we use
///   the current `cos α = (l_MT − l_T_slack)/l_M`. So our F_T must equal SymPy's F_T·cos α/cos α_opt
///   to `REL` (the fibre force itself is the same), and must differ from SymPy's by the documented
///   ~0.6 % at l_MT = 0.35.
#[test]
fn sympy_vectors() {
    let all = cases();
    assert_eq!(all.len(), 18);
    for c in &all {
        let a = Arena::new();
        let m = muscle(&a, c.form, c.alpha, 0.1);
        let names: Vec<String> = m
            .state()
            .iter()
            .map(|&s| a.display(s).to_string())
            .collect();
        assert_eq!(names, c.x_names, "{:?} state names", c.form);
        let x: Vec<(Expr, f64)> = m.state().iter().copied().zip(c.x.iter().copied()).collect();
        let v = state_values(&a, c.l_mt, c.v_mt, c.e, &x);
        m.validate(&a, v.get()).unwrap();
        let what = format!("{:?} α={} l_MT={}", c.form, c.alpha, c.l_mt);
        let out = v.eval_all(
            &a,
            &[
                m.outputs().tendon_force,
                m.force(),
                m.outputs().cos_pennation,
            ],
        );
        let (f_t, force, cos_alpha) = (out[0], out[1], out[2]);
        assert_eq!(force, -f_t, "force is −F_T (expansile convention)");
        let want_ft = if c.form == Formulation::RigidTendon && c.alpha != 0.0 {
            let sympy = c.f_t;
            let ours = sympy * cos_alpha / c.alpha.cos();
            if c.l_mt == 0.35 {
                let rel = (ours - sympy) / sympy;
                assert!((0.005..0.007).contains(&rel), "B1 difference {rel}");
            }
            ours
        } else {
            c.f_t
        };
        assert_rel(f_t, want_ft, REL, &format!("{what}: F_T"));
        let rhs = v.eval_all(&a, &m.rhs().unwrap());
        assert_eq!(rhs.len(), c.xdot.len());
        for (i, (&got, &want)) in rhs.iter().zip(&c.xdot).enumerate() {
            assert_rel(got, want, REL, &format!("{what}: ẋ[{i}]"));
        }
    }
}

/// The spec's consistency check: at the same physical state (FLE's l̃_M is the fibre length for
/// F̃_T = 0.3), FLE and TFE give the same tendon force and the same dF̃_T/dt, where FLE's is
/// d/dt fl_T(l̃_T(l̃_M, q)) with l̃_M' and q̇ substituted (done symbolically here). The FLE state was
/// rounded once from F̃_T = 0.3 in the generator, so agreement is to ~1e-14 (the spec's own numbers
/// agree to 1.6e-14): tolerance 1e-12. The FLE-derived rate must also match the spec's
/// `dFTtilde_dt_from_FLE` to `REL`.
#[test]
fn elastic_formulations_agree() {
    let d = data("musculotendon_vectors");
    let checks = d["_FLE_consistency"].as_array().unwrap();
    assert_eq!(checks.len(), 6);
    let all = cases();
    for chk in checks {
        let (alpha, l_mt, v_mt) = (f(&chk["alpha_opt"]), f(&chk["l_MT"]), f(&chk["v_MT"]));
        let find = |form| {
            all.iter()
                .find(|c| c.form == form && c.alpha == alpha && c.l_mt == l_mt)
                .unwrap()
        };
        let (cf, ct) = (
            find(Formulation::FiberLengthExplicit),
            find(Formulation::TendonForceExplicit),
        );
        let a = Arena::new();
        let fle = muscle(&a, Formulation::FiberLengthExplicit, alpha, 0.1);
        let tfe = muscle(&a, Formulation::TendonForceExplicit, alpha, 0.1);

        let l_m_tilde = fle.state()[0];
        let rhs = fle.rhs().unwrap();
        let q = a.dynamic("q");
        let map: FxHashMap<Expr, Expr> = [(a.dt(l_m_tilde), rhs[0])].into_iter().collect();
        let df_fle = a.subs(a.dt(fle.outputs().normalized_tendon_force), &map);
        assert!(!a.atoms(&[df_fle]).contains(&a.dt(l_m_tilde)));
        let vf = state_values(
            &a,
            l_mt,
            v_mt,
            cf.e,
            &[(l_m_tilde, cf.x[0]), (fle.state()[1], cf.x[1])],
        );
        let vt = state_values(
            &a,
            l_mt,
            v_mt,
            ct.e,
            &[(tfe.state()[0], ct.x[0]), (tfe.state()[1], ct.x[1])],
        );
        assert_eq!(a.dt(q), a.dynamic_derivative("q", 1));
        let ft_fle = vf.eval(&a, fle.outputs().tendon_force);
        let ft_tfe = vt.eval(&a, tfe.outputs().tendon_force);
        assert_rel(ft_fle, ft_tfe, 1e-12, "F_T, FLE vs TFE");
        let rate_fle = vf.eval(&a, df_fle);
        let rate_tfe = vt.eval(&a, tfe.rhs().unwrap()[0]);
        assert_rel(rate_fle, rate_tfe, 1e-12, "dF̃_T/dt, FLE vs TFE");
        assert_rel(
            rate_fle,
            f(&chk["dFTtilde_dt_from_FLE"]),
            REL,
            "dF̃_T/dt from FLE vs spec",
        );
        // Same fibre velocity and fibre length too.
        let o = |m: &MusculotendonEquations, v: &Values| {
            v.eval_all(
                &a,
                &[
                    m.outputs().fiber_velocity,
                    m.outputs().fiber_length,
                    m.outputs().fiber_force,
                ],
            )
        };
        let (of, ot) = (o(&fle, &vf), o(&tfe, &vt));
        for i in 0..3 {
            assert_rel(of[i], ot[i], 1e-12, &format!("output {i}, FLE vs TFE"));
        }
    }
}

/// Bug B2: with symbolic curve constants SymPy's TFE rate collapses to dF̃_T/dt = dF̃_T/dt. Ours,
/// with every constant symbolic and then bound to the default values, equals the with-defaults rate
/// (same arithmetic up to constant-folding order: tolerance 1e-13) and depends on a, q and q̇.
#[test]
fn tendon_force_explicit_is_correct_with_symbolic_constants() {
    let a = Arena::new();
    let act = FirstOrderActivationDeGroote2016::with_defaults(&a, "m").unwrap();
    let q = a.dynamic("q");
    let sym = MusculotendonDeGroote2016::symbolic(&a, "m", act)
        .unwrap()
        .with_formulation(Formulation::TendonForceExplicit)
        .equations(&a, q, a.dt(q))
        .unwrap();
    let rate = sym.rhs().unwrap()[0];
    let atoms = a.atoms(&[rate]);
    for needed in [a.dynamic("a_m"), q, a.dt(q), a.dynamic("F_T_tilde_m")] {
        assert!(
            atoms.contains(&needed),
            "rate depends on {}",
            a.display(needed)
        );
    }
    assert!(
        !atoms.contains(&a.dt(a.dynamic("F_T_tilde_m"))),
        "no tautology"
    );
    let reference = muscle(&a, Formulation::TendonForceExplicit, 0.3, 0.1);
    let mut bind: Vec<(Expr, f64)> = vec![];
    let k = constants(&a, 0.3, 0.1);
    for (s, val) in sym.constants().to_array().iter().zip(k.to_array()) {
        bind.push((*s, a.as_number(val).unwrap().to_f64()));
    }
    let defaults = DeGroote2016Curves::with_defaults(&a);
    for (s, val) in sym.curves().constants().iter().zip(defaults.constants()) {
        bind.push((*s, a.as_number(val).unwrap().to_f64()));
    }
    for (ft, l_mt, v_mt) in [(0.3, 0.35, 0.0), (0.3, 0.36, -0.2), (0.6, 0.34, 0.3)] {
        let mut x = bind.clone();
        x.push((a.dynamic("F_T_tilde_m"), ft));
        x.push((a.dynamic("a_m"), 0.5));
        let v = state_values(&a, l_mt, v_mt, 0.6, &x);
        let want = v.eval(&a, reference.rhs().unwrap()[0]);
        assert_rel(v.eval(&a, rate), want, 1e-13, "symbolic TFE vs defaults");
    }
}

/// The implicit formulations at the explicit ones' states, with β = 0 (where they are the same
/// model): the algebraic variable solved from the residual equals the explicit fibre velocity (or
/// tendon-force rate), the residual vanishes there, and the differential rows equal the explicit
/// derivatives. Tolerance 1e-12 relative: the bisection converges to the last bit and the
/// residual's slope in the algebraic variable is O(1) here (a·fl_act·fv′·cos α ≈ 1), so the
/// solution inherits only the residual's rounding (≲ 1e-13 relative). The residual at the explicit
/// solution must be ≤ 1e-13 (F̃ is O(1)).
#[test]
fn implicit_and_explicit_give_the_same_derivatives() {
    for c in cases()
        .iter()
        .filter(|c| c.form != Formulation::RigidTendon)
    {
        let a = Arena::new();
        let explicit = muscle(&a, c.form, c.alpha, 0.0);
        let implicit_form = if c.form == Formulation::FiberLengthExplicit {
            Formulation::FiberLengthImplicit
        } else {
            Formulation::TendonForceImplicit
        };
        let implicit = muscle(&a, implicit_form, c.alpha, 0.0);
        let x: Vec<(Expr, f64)> = explicit
            .state()
            .iter()
            .copied()
            .zip(c.x.iter().copied())
            .collect();
        let v = state_values(&a, c.l_mt, c.v_mt, c.e, &x);
        let xdot = v.eval_all(&a, &explicit.rhs().unwrap());
        // The algebraic variable of the implicit form, from the explicit solution.
        let alg_explicit = if implicit_form == Formulation::FiberLengthImplicit {
            v.eval(&a, explicit.outputs().normalized_fiber_velocity)
        } else {
            xdot[0]
        };
        let alg = implicit.solve_algebraic(&a, v.get()).unwrap().unwrap();
        let what = format!("{implicit_form:?} α={} l_MT={}", c.alpha, c.l_mt);
        assert_rel(
            alg,
            alg_explicit,
            1e-12,
            &format!("{what}: algebraic variable"),
        );

        let var = implicit.algebraic()[0];
        let mut vi = v.clone();
        vi.set(var, alg_explicit);
        let rows = vi.eval_all(&a, implicit.forcing());
        assert_eq!(rows.len(), 3);
        assert_abs(
            rows[1],
            0.0,
            1e-13,
            &format!("{what}: residual at the explicit solution"),
        );
        assert_rel(
            rows[0],
            xdot[0],
            1e-12,
            &format!("{what}: differential row"),
        );
        assert_rel(rows[2], xdot[1], 1e-15, &format!("{what}: activation row"));
        // Same force.
        let fi = vi.eval(&a, implicit.force());
        let fe = v.eval(&a, explicit.force());
        assert_rel(fi, fe, 1e-15, &format!("{what}: force"));
    }
}

/// With damping the implicit residual at the undamped solution is exactly the damping force
/// −β·ṽ_M·cos α: the only difference between the models (tolerance 1e-12 relative to that term).
#[test]
fn implicit_damping_is_the_only_difference() {
    for c in cases()
        .iter()
        .filter(|c| c.form == Formulation::FiberLengthExplicit)
    {
        let a = Arena::new();
        let explicit = muscle(&a, c.form, c.alpha, 0.0);
        let implicit = muscle(&a, Formulation::FiberLengthImplicit, c.alpha, 0.1);
        let x: Vec<(Expr, f64)> = explicit
            .state()
            .iter()
            .copied()
            .zip(c.x.iter().copied())
            .collect();
        let mut v = state_values(&a, c.l_mt, c.v_mt, c.e, &x);
        let vt = v.eval(&a, explicit.outputs().normalized_fiber_velocity);
        let cos_alpha = v.eval(&a, explicit.outputs().cos_pennation);
        v.set(implicit.algebraic()[0], vt);
        let r = v.eval(&a, implicit.forcing()[1]);
        assert_abs(
            r,
            -0.1 * vt * cos_alpha,
            1e-12 * (0.1 * vt).abs(),
            "residual = −β ṽ cos α",
        );
    }
}

#[test]
fn state_bookkeeping_of_every_formulation() {
    let a = Arena::new();
    let q = a.dynamic("q");
    let names = |m: &MusculotendonEquations| -> Vec<String> {
        m.state()
            .iter()
            .map(|&s| a.display(s).to_string())
            .collect()
    };
    let build = |form| {
        let act = FirstOrderActivationDeGroote2016::with_defaults(&a, "biceps").unwrap();
        MusculotendonDeGroote2016::with_defaults(&a, "biceps", act)
            .unwrap()
            .with_formulation(form)
            .equations(&a, q, a.dt(q))
            .unwrap()
    };
    let (one, zero) = (a.int(1), a.int(0));
    let expect = [
        (
            Formulation::RigidTendon,
            vec!["a_biceps(t)"],
            vec![vec![one]],
        ),
        (
            Formulation::FiberLengthExplicit,
            vec!["l_M_tilde_biceps(t)", "a_biceps(t)"],
            vec![vec![one, zero], vec![zero, one]],
        ),
        (
            Formulation::TendonForceExplicit,
            vec!["F_T_tilde_biceps(t)", "a_biceps(t)"],
            vec![vec![one, zero], vec![zero, one]],
        ),
        (
            Formulation::FiberLengthImplicit,
            vec!["l_M_tilde_biceps(t)", "v_M_tilde_biceps(t)", "a_biceps(t)"],
            vec![
                vec![one, zero, zero],
                vec![zero, zero, zero],
                vec![zero, zero, one],
            ],
        ),
        (
            Formulation::TendonForceImplicit,
            vec!["F_T_tilde_biceps(t)", "dF_T_tilde_biceps(t)", "a_biceps(t)"],
            vec![
                vec![one, zero, zero],
                vec![zero, zero, zero],
                vec![zero, zero, one],
            ],
        ),
    ];
    for (form, x, mm) in expect {
        let m = build(form);
        assert_eq!(names(&m), x, "{form:?}");
        assert_eq!(m.mass_matrix(), &mm[..], "{form:?} mass matrix");
        assert_eq!(m.forcing().len(), x.len());
        assert_eq!(m.inputs(), &[a.dynamic("e_biceps")]);
        assert_eq!(m.algebraic().len(), usize::from(form.is_implicit()));
        let p: Vec<String> = m
            .parameters()
            .iter()
            .map(|&s| a.display(s).to_string())
            .collect();
        assert_eq!(
            p,
            ["l_T_slack_biceps", "F_M_max_biceps", "l_M_opt_biceps"],
            "{form:?} p"
        );
        if form.is_implicit() {
            assert_eq!(
                m.rhs().unwrap_err(),
                BioError::NotExplicit { formulation: form }
            );
        }
        // Named outputs exist for every formulation and are what they say.
        let named = m.named_outputs();
        assert_eq!(named[0], ("l_M_biceps".into(), m.outputs().fiber_length));
        assert_eq!(named[1], ("v_M_biceps".into(), m.outputs().fiber_velocity));
        assert_eq!(named[2], ("F_T_biceps".into(), m.outputs().tendon_force));
        assert_eq!(named[3], ("F_M_biceps".into(), m.outputs().fiber_force));
        assert_eq!(m.force(), a.neg(m.outputs().tendon_force));
    }
    // The states are the outputs they name.
    assert_eq!(
        build(Formulation::FiberLengthExplicit)
            .outputs()
            .normalized_fiber_length,
        a.dynamic("l_M_tilde_biceps")
    );
    assert_eq!(
        build(Formulation::TendonForceExplicit)
            .outputs()
            .normalized_tendon_force,
        a.dynamic("F_T_tilde_biceps")
    );
    // The rigid tendon's force does not involve an extra state: x is just the activation.
    let z = ZerothOrderActivation::new(&a, "z").unwrap();
    let rigid0 = MusculotendonDeGroote2016::with_defaults(&a, "z", z)
        .unwrap()
        .equations(&a, q, a.dt(q))
        .unwrap();
    assert!(rigid0.state().is_empty() && rigid0.rhs().unwrap().is_empty());
    assert!(a.atoms(&[rigid0.force()]).contains(&a.dynamic("e_z")));
}

/// `p` with everything symbolic: the six musculotendon constants minus those a formulation does not
/// use (β in the explicit elastic ones, SymPy bug 4), the activation constants, then the curve
/// constants actually used (the rigid tendon does not use the tendon curve).
#[test]
fn symbolic_parameters_are_those_used() {
    let a = Arena::new();
    let q = a.dynamic("q");
    let p_of = |form| -> Vec<String> {
        let act = FirstOrderActivationDeGroote2016::symbolic(&a, "m").unwrap();
        MusculotendonDeGroote2016::symbolic(&a, "m", act)
            .unwrap()
            .with_formulation(form)
            .equations(&a, q, a.dt(q))
            .unwrap()
            .parameters()
            .iter()
            .map(|&s| a.display(s).to_string())
            .collect()
    };
    let head = [
        "l_T_slack_m",
        "F_M_max_m",
        "l_M_opt_m",
        "v_M_max_m",
        "alpha_opt_m",
    ];
    let act = ["tau_a_m", "tau_d_m", "b_m"];
    let fl_t: Vec<String> = (0..4).map(|i| format!("c_{i}_fl_T_m")).collect();
    let rest: Vec<String> = (0..2)
        .map(|i| format!("c_{i}_fl_M_pas_m"))
        .chain((0..12).map(|i| format!("c_{i}_fl_M_act_m")))
        .chain((0..4).map(|i| format!("c_{i}_fv_M_m")))
        .collect();
    let join = |beta: bool, tendon: bool| -> Vec<String> {
        let mut v: Vec<String> = head.iter().map(|s| s.to_string()).collect();
        if beta {
            v.push("beta_m".into());
        }
        v.extend(act.iter().map(|s| s.to_string()));
        if tendon {
            v.extend(fl_t.iter().cloned());
        }
        v.extend(rest.iter().cloned());
        v
    };
    assert_eq!(p_of(Formulation::RigidTendon), join(true, false));
    assert_eq!(p_of(Formulation::FiberLengthExplicit), join(false, true));
    assert_eq!(p_of(Formulation::TendonForceExplicit), join(false, true));
    assert_eq!(p_of(Formulation::FiberLengthImplicit), join(true, true));
    assert_eq!(p_of(Formulation::TendonForceImplicit), join(true, true));
}

/// The rigid tendon's power balance (the reason for not copying B1): F_T·v_MT equals the fibre
/// power F_M·v_M for α_opt = 0.3. Tolerance 1e-14 relative: both are products of the same few
/// rounded factors.
#[test]
fn rigid_tendon_conserves_power() {
    let a = Arena::new();
    let m = muscle(&a, Formulation::RigidTendon, 0.3, 0.1);
    for (l_mt, v_mt) in [(0.35, 0.1), (0.36, -0.2), (0.34, 0.3)] {
        let v = state_values(&a, l_mt, v_mt, 0.5, &[(a.dynamic("a_m"), 0.6)]);
        let o = m.outputs();
        let r = v.eval_all(&a, &[o.tendon_force, o.fiber_force, o.fiber_velocity]);
        assert_rel(r[0] * v_mt, r[1] * r[2], 1e-14, "F_T v_MT = F_M v_M");
    }
}

/// `static_equilibrium` puts the fibre at zero velocity: FLE's dl̃_M/dt and TFE's dF̃_T/dt vanish
/// there with v_MT = 0 (bisection to the last bit: |dl̃_M/dt| ≤ 1e-10 s⁻¹, |dF̃_T/dt| ≤ 1e-8 s⁻¹,
/// the rates being ~55 s⁻¹ and ~2000 s⁻¹ per unit of ṽ_M), and both formulations agree on the state
/// (the TFE value is the tendon force at the FLE fibre length: 1e-12 relative).
#[test]
fn static_equilibrium_is_isometric() {
    for alpha in [0.0, 0.3] {
        for act in [0.0, 0.5, 1.0] {
            let a = Arena::new();
            let fle = muscle(&a, Formulation::FiberLengthExplicit, alpha, 0.1);
            let tfe = muscle(&a, Formulation::TendonForceExplicit, alpha, 0.1);
            let v = state_values(&a, 0.35, 0.0, act, &[(a.dynamic("a_m"), act)]);
            let l = fle.static_equilibrium(&a, v.get()).unwrap().unwrap();
            let ft = tfe.static_equilibrium(&a, v.get()).unwrap().unwrap();
            let mut vf = v.clone();
            vf.set(fle.state()[0], l);
            let mut vt = v.clone();
            vt.set(tfe.state()[0], ft);
            if act > 0.0 {
                assert_abs(
                    vf.eval(&a, fle.rhs().unwrap()[0]),
                    0.0,
                    1e-10,
                    "FLE isometric",
                );
                assert_abs(
                    vt.eval(&a, tfe.rhs().unwrap()[0]),
                    0.0,
                    1e-8,
                    "TFE isometric",
                );
            }
            assert_rel(
                vf.eval(&a, fle.outputs().normalized_tendon_force),
                ft,
                1e-12,
                "same state",
            );
            fle.validate(&a, vf.get()).unwrap();
            tfe.validate(&a, vt.get()).unwrap();
        }
    }
    let a = Arena::new();
    let rigid = muscle(&a, Formulation::RigidTendon, 0.0, 0.1);
    let v = state_values(&a, 0.35, 0.0, 0.5, &[(a.dynamic("a_m"), 0.5)]);
    assert_eq!(rigid.static_equilibrium(&a, v.get()).unwrap(), None);
}

#[test]
fn bad_input_is_a_typed_error() {
    let a = Arena::new();
    let q = a.dynamic("q");
    let act = || FirstOrderActivationDeGroote2016::with_defaults(&a, "m").unwrap();
    let with = |edit: &dyn Fn(&mut MusculotendonConstants)| {
        let mut k = constants(&a, 0.0, 0.1);
        edit(&mut k);
        MusculotendonDeGroote2016::new(
            "m",
            Formulation::RigidTendon,
            k,
            DeGroote2016Curves::with_defaults(&a),
            act(),
        )
        .unwrap()
        .equations(&a, q, a.dt(q))
    };
    // Zero or negative optimal fibre length, at construction when numeric.
    for bad in [0.0, -0.18] {
        let err = with(&|k| k.optimal_fiber_length = a.float(bad)).unwrap_err();
        assert!(
            matches!(err, BioError::NonPositive { value, ref name } if value == bad && name.contains("optimal fibre length")),
            "{err}"
        );
    }
    let err = with(&|k| k.peak_isometric_force = a.float(-1.0)).unwrap_err();
    assert!(matches!(err, BioError::NonPositive { .. }));
    let err = with(&|k| k.optimal_pennation_angle = a.float(1.6)).unwrap_err();
    assert!(matches!(err, BioError::PennationOutOfRange { value, .. } if value == 1.6));
    let err = with(&|k| k.fiber_damping_coefficient = a.float(-0.1)).unwrap_err();
    assert!(matches!(err, BioError::Negative { .. }));
    assert_eq!(
        MusculotendonDeGroote2016::with_defaults(&a, "", act()).unwrap_err(),
        BioError::EmptyName
    );

    // ... and when symbolic, once the value is known.
    let sym = MusculotendonDeGroote2016::with_defaults(&a, "m", act())
        .unwrap()
        .equations(&a, q, a.dt(q))
        .unwrap();
    let base = |l_mopt: f64, l_ts: f64, l_mt: f64, act: f64| {
        let mut v = state_values(&a, l_mt, 0.0, 0.5, &[(a.dynamic("a_m"), act)]);
        v.sym(&a, "F_M_max_m", 500.0)
            .sym(&a, "l_M_opt_m", l_mopt)
            .sym(&a, "l_T_slack_m", l_ts);
        v
    };
    sym.validate(&a, base(0.18, 0.165, 0.35, 0.5).get())
        .unwrap();
    let err = sym
        .validate(&a, base(-0.18, 0.165, 0.35, 0.5).get())
        .unwrap_err();
    assert!(matches!(err, BioError::NonPositive { value, .. } if value == -0.18));
    let err = sym
        .validate(&a, base(0.0, 0.165, 0.35, 0.5).get())
        .unwrap_err();
    assert!(matches!(err, BioError::NonPositive { value, .. } if value == 0.0));

    // Tendon slack longer than the path at the initial state.
    let err = sym
        .validate(&a, base(0.18, 0.165, 0.16, 0.5).get())
        .unwrap_err();
    assert_eq!(
        err,
        BioError::TendonTooLong {
            name: "m".into(),
            tendon_length: 0.165,
            path_length: 0.16
        }
    );
    // ... caught at construction when the path length is a number.
    let fixed = MusculotendonDeGroote2016::new(
        "m",
        Formulation::RigidTendon,
        constants(&a, 0.0, 0.1),
        DeGroote2016Curves::with_defaults(&a),
        act(),
    )
    .unwrap()
    .equations(&a, a.float(0.1), a.int(0));
    assert!(matches!(fixed, Err(BioError::TendonTooLong { .. })));

    // Activation outside [0, 1] at the initial state.
    for bad in [-0.01, 1.01] {
        let err = sym
            .validate(&a, base(0.18, 0.165, 0.35, bad).get())
            .unwrap_err();
        assert_eq!(
            err,
            BioError::ActivationOutOfRange {
                name: "m".into(),
                value: bad
            }
        );
    }

    // Elastic states that do not fit the path.
    let fle = muscle(&a, Formulation::FiberLengthExplicit, 0.3, 0.1);
    let lm = fle.state()[0];
    let v = state_values(&a, 0.35, 0.0, 0.5, &[(a.dynamic("a_m"), 0.5), (lm, 0.2)]);
    assert!(matches!(
        fle.validate(&a, v.get()),
        Err(BioError::FiberShorterThanWidth { .. })
    ));
    let v = state_values(&a, 0.35, 0.0, 0.5, &[(a.dynamic("a_m"), 0.5), (lm, 2.5)]);
    assert!(matches!(
        fle.validate(&a, v.get()),
        Err(BioError::NonPositive { .. })
    ));
    let tfe = muscle(&a, Formulation::TendonForceExplicit, 0.0, 0.1);
    let ft = tfe.state()[0];
    let v = state_values(&a, 0.35, 0.0, 0.5, &[(a.dynamic("a_m"), 0.5), (ft, -0.3)]);
    assert!(matches!(
        tfe.validate(&a, v.get()),
        Err(BioError::TendonForceOutOfDomain { value, min, .. }) if value == -0.3 && min == -0.25
    ));
    // A tendon force so high that the stretched tendon is longer than the path.
    let v = state_values(&a, 0.17, 0.0, 0.5, &[(a.dynamic("a_m"), 0.5), (ft, 5.0)]);
    assert!(matches!(
        tfe.validate(&a, v.get()),
        Err(BioError::TendonTooLong { .. })
    ));
}
