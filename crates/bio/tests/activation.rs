//! Activation dynamics against SymPy 1.14 (`curve_values.json → FirstOrderActivationDeGroote2016`,
//! `[e, a, da/dt]`, 30-digit mpmath) and SymPy's bookkeeping.

mod common;

use common::{Values, assert_rel, data, f};
use sinew_bio::{Activation, BioError, FirstOrderActivationDeGroote2016, ZerothOrderActivation};
use sinew_sym::Arena;

/// Relative 1e-12: da/dt is a handful of well-conditioned operations on exact binary inputs; the
/// worst case is (e, a) = (0.01, 0.02), where e − a = −0.01 is computed exactly and the rest has
/// condition ≲ 10. States with e = a give exactly 0 (a factor e − a = 0) and must be exactly 0.
#[test]
fn first_order_rate_matches_sympy() {
    let a = Arena::new();
    let act = FirstOrderActivationDeGroote2016::with_defaults(&a, "m").unwrap();
    let d = data("curve_values");
    let cases = d["FirstOrderActivationDeGroote2016"].as_array().unwrap();
    assert_eq!(cases.len(), 12);
    for c in cases {
        let (e, av, want) = (f(&c[0]), f(&c[1]), f(&c[2]));
        let mut v = Values::new();
        v.dynamic(&a, "e_m", e).dynamic(&a, "a_m", av);
        let got = v.eval(&a, act.rate());
        assert_rel(got, want, 1e-12, &format!("da/dt at e={e}, a={av}"));
    }
}

#[test]
fn first_order_bookkeeping_follows_sympy() {
    let a = Arena::new();
    let act: Activation = FirstOrderActivationDeGroote2016::with_defaults(&a, "biceps")
        .unwrap()
        .into();
    assert_eq!(act.order(), 1);
    assert_eq!(act.state(), vec![a.dynamic("a_biceps")]);
    assert_eq!(act.inputs(), vec![a.dynamic("e_biceps")]);
    assert_eq!(act.activation(), a.dynamic("a_biceps"));
    assert!(
        act.constants(&a).is_empty(),
        "with_defaults has no symbolic constants"
    );
    assert_eq!(act.mass_matrix(&a), vec![vec![a.int(1)]]);
    assert_eq!(act.rhs().len(), 1);
    // The rate depends on exactly a and e.
    let atoms = a.atoms(&act.rhs());
    assert_eq!(atoms.len(), 2);
    assert!(atoms.contains(&a.dynamic("a_biceps")) && atoms.contains(&a.dynamic("e_biceps")));

    let sym = FirstOrderActivationDeGroote2016::symbolic(&a, "biceps").unwrap();
    let p: Vec<String> = Activation::from(sym.clone())
        .constants(&a)
        .iter()
        .map(|&s| a.display(s).to_string())
        .collect();
    assert_eq!(p, ["tau_a_biceps", "tau_d_biceps", "b_biceps"]);
    // Symbolic constants bound to the defaults give the same rate (identical arithmetic up to
    // constant folding order: tolerance 1e-14).
    for (e, av) in [(1.0, 0.0), (0.2, 0.8), (0.55, 0.5)] {
        let mut v = Values::new();
        v.dynamic(&a, "e_biceps", e).dynamic(&a, "a_biceps", av);
        let want = v.eval(&a, act.rhs()[0]);
        v.sym(&a, "tau_a_biceps", 0.015)
            .sym(&a, "tau_d_biceps", 0.060)
            .sym(&a, "b_biceps", 10.0);
        assert_rel(v.eval(&a, sym.rate()), want, 1e-14, "symbolic vs defaults");
    }
}

#[test]
fn zeroth_order_is_the_identity() {
    let a = Arena::new();
    let act: Activation = ZerothOrderActivation::new(&a, "z").unwrap().into();
    assert_eq!(act.order(), 0);
    assert!(act.state().is_empty());
    assert_eq!(act.inputs(), vec![a.dynamic("e_z")]);
    assert_eq!(act.activation(), a.dynamic("e_z"));
    assert!(act.mass_matrix(&a).is_empty());
    assert!(act.rhs().is_empty());
    assert!(act.constants(&a).is_empty());
}

#[test]
fn bad_activation_input_is_a_typed_error() {
    let a = Arena::new();
    assert_eq!(
        FirstOrderActivationDeGroote2016::with_defaults(&a, "").unwrap_err(),
        BioError::EmptyName
    );
    let neg = FirstOrderActivationDeGroote2016::new(&a, "m", Some(a.float(-0.01)), None, None);
    assert!(matches!(neg, Err(BioError::NonPositive { value, .. }) if value == -0.01));
    let zero = FirstOrderActivationDeGroote2016::new(&a, "m", None, Some(a.float(0.0)), None);
    assert!(matches!(zero, Err(BioError::NonPositive { .. })));

    let act: Activation = FirstOrderActivationDeGroote2016::with_defaults(&a, "m")
        .unwrap()
        .into();
    for (av, ok) in [
        (0.0, true),
        (1.0, true),
        (0.4, true),
        (1.2, false),
        (-0.1, false),
    ] {
        let mut v = Values::new();
        v.dynamic(&a, "a_m", av);
        let r = act.validate(&a, v.get());
        if ok {
            r.unwrap();
        } else {
            assert_eq!(
                r.unwrap_err(),
                BioError::ActivationOutOfRange {
                    name: "m".into(),
                    value: av
                }
            );
        }
    }
    // Zeroth order: the excitation is the activation, so it is what is checked.
    let z: Activation = ZerothOrderActivation::new(&a, "z").unwrap().into();
    let mut v = Values::new();
    v.dynamic(&a, "e_z", 1.5);
    assert!(matches!(
        z.validate(&a, v.get()),
        Err(BioError::ActivationOutOfRange { value, .. }) if value == 1.5
    ));
    // Symbolic constants are checked once they have values.
    let s: Activation = FirstOrderActivationDeGroote2016::symbolic(&a, "s")
        .unwrap()
        .into();
    let mut v = Values::new();
    v.dynamic(&a, "a_s", 0.5)
        .sym(&a, "tau_a_s", 0.015)
        .sym(&a, "tau_d_s", -0.06)
        .sym(&a, "b_s", 10.0);
    assert!(
        matches!(s.validate(&a, v.get()), Err(BioError::NonPositive { value, .. }) if value == -0.06)
    );
    // And an unbound constant is reported, not guessed.
    let mut v = Values::new();
    v.dynamic(&a, "a_s", 0.5);
    assert!(matches!(s.validate(&a, v.get()), Err(BioError::Sym(_))));
}
