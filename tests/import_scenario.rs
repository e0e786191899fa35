//! Scenarios (the typed `sinew::Scenario`, its file form), input schedules and the checks reader.

use sinew::import::{
    CHECKS_FORMAT, ImportError, load_checks, load_model, parse_checks, parse_model, parse_scenario,
};
use sinew::scenario::Field;
use sinew::{InputSchedule, Scenario, ScenarioError, Values};

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_scenario_field_is_optional() {
    assert_eq!(parse_scenario("{}").unwrap(), Scenario::default());
    let s = parse_scenario(
        r#"{"name": "pulse", "t_span": [0.0, 3.0], "t_eval": [0.0, 1.5, 3.0],
            "initial_state": [1, 2], "parameter_values": {"k": 3},
            "input_schedule": {"type": "piecewise_constant", "breaks": [0.5], "values": [[0], [0.8]]},
            "make_consistent": true}"#,
    )
    .unwrap();
    assert_eq!(s.name.as_deref(), Some("pulse"));
    assert_eq!(s.t_eval.as_deref(), Some(&[0.0, 1.5, 3.0][..]));
    assert_eq!(s.initial_state, Some(Values::Vector(vec![1.0, 2.0])));
    assert_eq!(s.parameter_values, Some(Values::named([("k", 3.0)])));
    assert!(s.make_consistent);
    let sched = s.input_schedule.as_ref().unwrap();
    assert_eq!(sched.values(), [[0.0], [0.8]]);
    assert_eq!(sched.breaks(), [0.5]);
    // Written back, only the fields present appear, and the text reads back to the same scenario.
    let back = serde_json::to_string(&parse_scenario(r#"{"t_span": [0, 1]}"#).unwrap()).unwrap();
    assert_eq!(back, r#"{"t_span":[0.0,1.0]}"#);
    assert_eq!(
        parse_scenario(&serde_json::to_string(&s).unwrap()).unwrap(),
        s
    );
    assert!(matches!(
        parse_scenario(r#"{"t_span": [0]}"#),
        Err(ImportError::Json { .. })
    ));
}

#[test]
fn an_unknown_key_is_an_error_with_the_nearest_key() {
    // A misspelt schedule must not vanish silently (the biceps pulse would).
    let e = parse_scenario(
        r#"{"t_span": [0, 3],
 "input_shedule": {"type": "piecewise_constant", "breaks": [0.5], "values": [[0], [0.8]]}}"#,
    )
    .expect_err("rejected");
    match &e {
        ImportError::UnknownKey {
            key,
            suggestion,
            line,
            ..
        } => {
            assert_eq!(key, "input_shedule");
            assert_eq!(suggestion.as_deref(), Some("input_schedule"));
            assert_eq!(*line, 2);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().contains("did you mean `input_schedule`"),
        "{e}"
    );
    // Inside the schedule too.
    let e = parse_scenario(
        r#"{"input_schedule": {"type": "piecewise_constant", "brakes": [0.5], "values": [[0], [0.8]]}}"#,
    )
    .expect_err("rejected");
    assert!(
        matches!(&e, ImportError::UnknownKey { key, suggestion: Some(s), .. } if key == "brakes" && s == "breaks"),
        "{e:?}"
    );
    // And in a model file.
    let text = std::fs::read_to_string(data("arm_lever.json")).unwrap();
    let bad = text.replacen("\"parameter_values\"", "\"parameter_value\"", 1);
    let e = parse_model(&bad).err().expect("rejected");
    assert!(
        matches!(&e, ImportError::UnknownKey { key, suggestion: Some(s), .. } if key == "parameter_value" && s == "parameter_values"),
        "{e:?}"
    );
}

#[test]
fn piecewise_constant_schedule_switches_at_the_breaks() {
    let s = InputSchedule::piecewise_constant(
        vec![0.5, 1.5],
        vec![vec![0.0, 0.0], vec![0.8, 0.0], vec![0.0, 0.1]],
    );
    let inputs = ["e1".to_owned(), "e2".to_owned()];
    s.validate(&inputs).unwrap();
    // v0 for t < b0, v1 for b0 <= t < b1, v2 for t >= b1.
    assert_eq!(s.value_at(0.0), [0.0, 0.0]);
    assert_eq!(s.value_at(0.5), [0.8, 0.0]);
    assert_eq!(s.value_at(1.4999), [0.8, 0.0]);
    assert_eq!(s.value_at(1.5), [0.0, 0.1]);
    assert_eq!(s.value_at(9.0), [0.0, 0.1]);
    assert_eq!([0.49, 0.5, 2.0].map(|t| s.segment(t)), [0, 1, 2]);
    let c = InputSchedule::constant(vec![0.3]);
    assert_eq!(
        (c.value_at(-1.0), c.value_at(1e9)),
        (&[0.3][..], &[0.3][..])
    );
    c.validate(&inputs[..1]).unwrap();
    // clone_from reuses the buffers and copies exactly.
    let mut d = InputSchedule::constant(vec![9.0, 9.0]);
    d.clone_from(&s);
    assert_eq!(d, s);
}

#[test]
fn invalid_schedules_name_the_place() {
    let base =
        InputSchedule::piecewise_constant(vec![0.5, 1.5], vec![vec![0.0], vec![1.0], vec![0.0]]);
    let one = ["e".to_owned()];
    let place = |s: &InputSchedule, inputs: &[String]| match s.validate(inputs) {
        Err(ScenarioError::Schedule { at, .. }) => at,
        other => panic!("{other:?}"),
    };
    let mut s = base.clone();
    *s.breaks_mut() = vec![1.5, 0.5];
    assert_eq!(place(&s, &one), "breaks[1]");
    let mut s = base.clone();
    s.values_mut().pop();
    assert_eq!(place(&s, &one), "values");
    assert_eq!(place(&base, &[]), "values[0]");
    let mut s = base.clone();
    s.values_mut()[2][0] = f64::NAN;
    assert_eq!(place(&s, &one), "values[2][0]");
    let e = s.validate(&one).unwrap_err();
    assert_eq!(
        e.to_string(),
        "input_schedule.values[2][0]: input `e` = NaN is not finite"
    );
}

#[test]
fn scenarios_are_checked_against_the_model() {
    let model = load_model(data("arm_lever.json")).unwrap();
    let sig = model.signature();
    let ok = parse_scenario(r#"{"t_span": [0, 1], "t_eval": [0, 0.5, 1]}"#).unwrap();
    ok.validate(&sig).unwrap();
    let err = |json: &str| parse_scenario(json).unwrap().validate(&sig).unwrap_err();
    let zero = InputSchedule::constant(vec![0.0; 2]);
    let no_span = parse_scenario(r#"{"t_eval": [0]}"#).unwrap();
    no_span.validate(&sig).unwrap();
    assert_eq!(
        no_span.resolve(&sig, &zero).unwrap_err(),
        ScenarioError::NoTimeSpan
    );
    assert_eq!(
        err(r#"{"t_span": [1, 0]}"#),
        ScenarioError::TimeSpan { t0: 1.0, t1: 0.0 }
    );
    assert!(matches!(
        err(r#"{"t_span": [0, 1], "t_eval": [0, 2]}"#),
        ScenarioError::Sample { index: 1, .. }
    ));
    assert!(matches!(
        err(r#"{"t_span": [0, 1], "t_eval": [0.5, 0.2]}"#),
        ScenarioError::Sample { index: 1, .. }
    ));
    let e = err(r#"{"t_span": [0, 1], "initial_state": [0, 0]}"#);
    assert_eq!(
        e.to_string(),
        "initial_state has 2 entries, the model has 10 states (q1, q2, …, a_triceps)"
    );
    assert!(matches!(
        err(r#"{"t_span": [0, 1], "parameter_values": [1]}"#),
        ScenarioError::Length {
            field: Field::ParameterValues,
            found: 1,
            expected: 19,
            ..
        }
    ));
    let e = err(r#"{"t_span": [0, 1], "parameter_values": {"F_M_max_bicep": 400}}"#);
    assert_eq!(
        e,
        ScenarioError::UnknownName {
            field: Field::ParameterValues,
            name: "F_M_max_bicep".into(),
            suggestion: Some("F_M_max_biceps".into()),
        }
    );
    assert_eq!(
        e.to_string(),
        "parameter_values: the model has no parameter named `F_M_max_bicep` (did you mean `F_M_max_biceps`?)"
    );
    // A name given twice: the file reader refuses the duplicate key, the type the duplicate pair.
    assert!(matches!(
        parse_scenario(r#"{"initial_state": {"q1": 0.1, "q1": 0.2}}"#),
        Err(ImportError::Json { .. })
    ));
    let twice = Scenario {
        initial_state: Some(Values::named([("q1", 0.1), ("q1", 0.2)])),
        ..Scenario::span(0.0, 1.0)
    };
    assert!(matches!(
        twice.validate(&sig),
        Err(ScenarioError::DuplicateName { .. })
    ));
    assert!(matches!(
        err(
            r#"{"t_span": [0, 1], "input_schedule": {"type": "piecewise_constant", "breaks": [], "values": [[0]]}}"#
        ),
        ScenarioError::Schedule { .. }
    ));
}

#[test]
fn values_by_name_fill_the_defaults() {
    let model = load_model(data("arm_lever.json")).unwrap();
    let sig = model.signature();
    let zero = InputSchedule::constant(vec![0.0; 2]);
    let sc = Scenario {
        parameter_values: Some(Values::named([("k", 5.0), ("c", 0.7)])),
        initial_state: Some(Values::named([("u1", 0.25)])),
        ..Scenario::span(0.0, 1.0)
    };
    let rs = sc.resolve(&sig, &zero).unwrap();
    let k = model.parameter_names.iter().position(|n| n == "k").unwrap();
    let c = model.parameter_names.iter().position(|n| n == "c").unwrap();
    for (i, (&got, &default)) in rs.p.iter().zip(&model.parameter_values).enumerate() {
        let want = match i {
            i if i == k => 5.0,
            i if i == c => 0.7,
            _ => default,
        };
        assert_eq!(
            got.to_bits(),
            want.to_bits(),
            "{}",
            model.parameter_names[i]
        );
    }
    let mut x = model.initial_state.clone();
    x[4] = 0.25;
    assert_eq!(&rs.x0[..], &x[..]);
    // A full vector is borrowed as it is.
    let sc = Scenario {
        parameter_values: Some(model.parameter_values.clone().into()),
        ..Scenario::span(0.0, 1.0)
    };
    let rs = sc.resolve(&sig, &zero).unwrap();
    assert!(matches!(rs.p, std::borrow::Cow::Borrowed(_)));
}

#[test]
fn the_tutorial_checks_file() {
    let model = load_model(data("arm_lever.json")).unwrap();
    let checks = load_checks(data("arm_lever_checks.json")).unwrap();
    checks.validate(&model).unwrap();
    assert_eq!(checks.format, CHECKS_FORMAT);
    assert_eq!(checks.model_file.as_deref(), Some("arm_lever.json"));
    assert_eq!(checks.points.len(), 20);
    assert_eq!(
        checks.parameter_values.as_deref(),
        Some(&model.parameter_values[..])
    );
    let names: Vec<_> = checks
        .scenarios
        .iter()
        .map(|s| s.scenario.name.clone().unwrap())
        .collect();
    assert_eq!(names, ["rest", "biceps_pulse"]);
    let pulse = &checks.scenarios[1];
    let sched = pulse.scenario.input_schedule.as_ref().unwrap();
    assert_eq!(sched.breaks(), [0.5, 1.5]);
    assert_eq!(sched.value_at(1.0), [0.8, 0.0]);
    assert_eq!(pulse.t.as_ref().unwrap().len(), 301);
    assert_eq!(pulse.x.as_ref().unwrap()[0], model.initial_state);
    let outputs = pulse.outputs.as_ref().unwrap();
    assert_eq!(
        outputs.keys().collect::<Vec<_>>(),
        model
            .outputs
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
    );
    // The point outputs keep the file order too.
    let first = &checks.points[0].reference.outputs;
    assert_eq!(first.keys().next(), Some("l_MT_biceps"));
    assert_eq!(first.get("F_T_biceps"), first.get("F_M_biceps"));
}

#[test]
fn a_model_file_is_not_a_checks_file() {
    let text = std::fs::read_to_string(data("arm_lever.json")).unwrap();
    assert!(
        matches!(parse_checks(&text), Err(ImportError::Format { found, .. }) if found == "sympy-ode/1")
    );
    assert!(matches!(
        parse_checks("{\"format\": \"sympy-ode-checks/1\", \"points\": [{\"t\": 0}]}"),
        Err(ImportError::Json { .. })
    ));
}
