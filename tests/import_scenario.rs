//! Scenarios, input schedules and the checks reader.

use sinew::import::{
    CHECKS_FORMAT, ImportError, InputSchedule, Scenario, load_checks, load_model, parse_checks,
    parse_scenario,
};

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_scenario_field_is_optional() {
    assert_eq!(parse_scenario("{}").unwrap(), Scenario::default());
    let s = parse_scenario(r#"{"t_span": [0, 2.5], "unknown_field": 1}"#).unwrap();
    assert_eq!(s.t_span, Some([0.0, 2.5]));
    assert_eq!(s.input_schedule, None);
    let s = parse_scenario(
        r#"{"name": "pulse", "t_span": [0.0, 3.0], "t_eval": [0.0, 1.5, 3.0],
            "initial_state": [1, 2], "parameter_values": [3],
            "input_schedule": {"type": "piecewise_constant", "breaks": [0.5], "values": [[0], [0.8]]}}"#,
    )
    .unwrap();
    assert_eq!(s.name.as_deref(), Some("pulse"));
    assert_eq!(s.t_eval.as_deref(), Some(&[0.0, 1.5, 3.0][..]));
    assert_eq!(s.initial_state.as_deref(), Some(&[1.0, 2.0][..]));
    let sched = s.input_schedule.unwrap();
    assert_eq!(sched.kind, InputSchedule::PIECEWISE_CONSTANT);
    assert_eq!(sched.values, [[0.0], [0.8]]);
    // Written back, only the fields present appear.
    let back = serde_json::to_string(&parse_scenario(r#"{"t_span": [0, 1]}"#).unwrap()).unwrap();
    assert_eq!(back, r#"{"t_span":[0.0,1.0]}"#);
    assert!(matches!(
        parse_scenario(r#"{"t_span": [0]}"#),
        Err(ImportError::Json { .. })
    ));
}

#[test]
fn piecewise_constant_schedule_switches_at_the_breaks() {
    let s = InputSchedule {
        kind: InputSchedule::PIECEWISE_CONSTANT.into(),
        breaks: vec![0.5, 1.5],
        values: vec![vec![0.0, 0.0], vec![0.8, 0.0], vec![0.0, 0.1]],
    };
    s.validate(2, "s").unwrap();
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
    c.validate(1, "c").unwrap();
}

#[test]
fn invalid_schedules_name_the_field() {
    let base = InputSchedule {
        kind: InputSchedule::PIECEWISE_CONSTANT.into(),
        breaks: vec![0.5, 1.5],
        values: vec![vec![0.0], vec![1.0], vec![0.0]],
    };
    let field_of = |s: &InputSchedule, m| match s.validate(m, "sched") {
        Err(ImportError::Invalid { field, .. } | ImportError::Shape { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    let mut s = base.clone();
    s.kind = "linear".into();
    assert_eq!(field_of(&s, 1), "sched.type");
    let mut s = base.clone();
    s.breaks = vec![1.5, 0.5];
    assert_eq!(field_of(&s, 1), "sched.breaks[1]");
    let mut s = base.clone();
    s.values.pop();
    assert_eq!(field_of(&s, 1), "sched.values");
    assert_eq!(field_of(&base, 2), "sched.values[0]");
    let mut s = base.clone();
    s.values[2][0] = f64::NAN;
    assert_eq!(field_of(&s, 1), "sched.values[2][0]");
}

#[test]
fn scenarios_are_checked_against_the_model() {
    let model = load_model(data("arm_lever.json")).unwrap();
    let ok = parse_scenario(r#"{"t_span": [0, 1], "t_eval": [0, 0.5, 1]}"#).unwrap();
    ok.validate(&model, "scenario").unwrap();
    for (json, field) in [
        (r#"{"t_span": [1, 0]}"#, "scenario.t_span"),
        (
            r#"{"t_span": [0, 1], "t_eval": [0, 2]}"#,
            "scenario.t_eval[1]",
        ),
        (r#"{"t_eval": [1, 0]}"#, "scenario.t_eval[1]"),
        (r#"{"initial_state": [0, 0]}"#, "scenario.initial_state"),
        (r#"{"parameter_values": [1]}"#, "scenario.parameter_values"),
        (
            r#"{"input_schedule": {"type": "piecewise_constant", "breaks": [], "values": [[0]]}}"#,
            "scenario.input_schedule.values[0]",
        ),
        (r#"{"t": [0, 1], "x": [[0]]}"#, "scenario.x"),
    ] {
        match parse_scenario(json).unwrap().validate(&model, "scenario") {
            Err(ImportError::Invalid { field: f, .. } | ImportError::Shape { field: f, .. }) => {
                assert_eq!(f, field, "{json}")
            }
            other => panic!("{json}: {other:?}"),
        }
    }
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
        .map(|s| s.name.clone().unwrap())
        .collect();
    assert_eq!(names, ["rest", "biceps_pulse"]);
    let pulse = &checks.scenarios[1];
    let sched = pulse.input_schedule.as_ref().unwrap();
    assert_eq!(sched.breaks, [0.5, 1.5]);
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
