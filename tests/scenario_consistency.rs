//! A constrained model started from a state that violates its constraints: refused with the
//! constraint and its residual named, or made consistent on request (`Scenario::make_consistent`),
//! exactly as `CompiledModel::consistent_state` makes it.

use sinew::import::load_model;
use sinew::{
    CompiledModel, Error, InitOptions, Scenario, ScenarioError, SimOptions, Values, simulate,
};

fn compiled() -> CompiledModel {
    let m = load_model(format!(
        "{}/tests/data/arm_lever.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    CompiledModel::new(&m).unwrap()
}

#[test]
fn an_inconsistent_state_is_refused_naming_the_constraint() {
    let c = compiled();
    // q2 moved by 0.1 rad: the hand leaves the lever.
    let mut x = c.initial_state.clone();
    x[1] += 0.1;
    let sc = Scenario {
        initial_state: Some(x.clone().into()),
        ..Scenario::span(0.0, 0.1)
    };
    let e = simulate(&c, &sc, &SimOptions::default()).expect_err("refused");
    let Error::Scenario(ScenarioError::Inconsistent {
        what,
        residual,
        tolerance,
        ..
    }) = &e
    else {
        panic!("{e:?}")
    };
    assert_eq!(*what, "holonomic");
    assert!(residual.abs() > 1e-3, "{residual}");
    assert_eq!(*tolerance, SimOptions::default().constraint_tol);
    assert!(e.to_string().contains("holonomic constraint"), "{e}");

    // A speed that violates the velocity constraints only.
    let mut xv = c.initial_state.clone();
    xv[5] = 0.3;
    let sc = Scenario {
        initial_state: Some(xv.into()),
        ..Scenario::span(0.0, 0.1)
    };
    let e = simulate(&c, &sc, &SimOptions::default()).expect_err("refused");
    assert!(
        matches!(
            e,
            Error::Scenario(ScenarioError::Inconsistent {
                what: "velocity",
                ..
            })
        ),
        "{e:?}"
    );

    // The default (exported) state is consistent: it runs.
    simulate(&c, &Scenario::span(0.0, 0.1), &SimOptions::default()).unwrap();
}

#[test]
fn make_consistent_solves_the_dependent_coordinates_first() {
    let c = compiled();
    let mut x = c.initial_state.clone();
    x[1] += 0.1;
    let fixed = c
        .consistent_state(&x, &c.parameter_values, InitOptions::default())
        .unwrap();
    let by_hand = Scenario {
        initial_state: Some(fixed.clone().into()),
        ..Scenario::span(0.0, 0.5)
    };
    let asked = Scenario {
        initial_state: Some(Values::named([("q2", x[1])])),
        make_consistent: true,
        ..Scenario::span(0.0, 0.5)
    };
    let opts = SimOptions::default();
    let a = simulate(&c, &by_hand, &opts).unwrap();
    let b = simulate(&c, &asked, &opts).unwrap();
    assert_eq!(b.x[0], fixed);
    assert_eq!(a.x, b.x, "the same run, bit for bit");
    // The independent coordinate is kept; the dependent ones moved back onto the lever.
    assert_eq!(b.x[0][0], c.initial_state[0]);
    assert!((b.x[0][1] - c.initial_state[1]).abs() < 1e-9);
}
