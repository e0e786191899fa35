//! Every error a user can meet, one test per row of `docs/errors.md`: each test triggers the error
//! with a small `sympy-ode/1` document (or the native API), asserts the variant, that the message
//! names the offending item, and that the message appears verbatim in the table, so the table shows
//! what is actually printed. (The command-line-only rows are tested in `crates/cli/tests/cli.rs`.)

mod common;
use common::documented;
use serde_json::{Value, json};
use sinew::import::{ImportError, MAX_DEPTH, parse_model};
use sinew::ode::Method;
use sinew::{
    BuildOptions, CompiledModel, Error, InitError, InitOptions, OdeModel, Scenario, ScenarioError,
    SimOptions, consistent_state, diagnose, explain_failure, simulate,
};

const X: &str = "Function('x')(Symbol('t'))";
const Y: &str = "Function('y')(Symbol('t'))";
const K: &str = "Symbol('k')";

/// One state `x`, one parameter `k = 1`: `x' = -k x`.
fn one_state() -> Value {
    json!({
        "format": "sympy-ode/1", "name": "one", "time": "Symbol('t')",
        "states": [X], "inputs": [], "parameters": [K],
        "mass_matrix": [["Integer(1)"]], "forcing": [format!("Mul(Integer(-1), {K}, {X})")],
        "parameter_values": [1.0], "initial_state": [1.0],
    })
}

/// `one_state` with `forcing[0]` replaced.
fn with_forcing(forcing: &str) -> Value {
    let mut m = one_state();
    m["forcing"] = json!([forcing]);
    m
}

/// Two states: `x' = -1` from `x = 1`, `y' = sqrt(x - 1/2)`. The square root's argument is
/// `1/2 - t`, negative after `t = 1/2`.
fn sqrt_goes_negative() -> Value {
    json!({
        "format": "sympy-ode/1", "name": "sqrt_negative", "time": "Symbol('t')",
        "states": [X, Y], "inputs": [], "parameters": [],
        "mass_matrix": [["Integer(1)", "Integer(0)"], ["Integer(0)", "Integer(1)"]],
        "forcing": ["Integer(-1)", format!("Pow(Add({X}, Rational(-1, 2)), Rational(1, 2))")],
        "parameter_values": [], "initial_state": [1.0, 0.0],
    })
}

fn import_err(v: &Value) -> ImportError {
    match parse_model(&v.to_string()) {
        Ok(_) => panic!("accepted an invalid model"),
        Err(e) => e,
    }
}

fn model(v: &Value) -> OdeModel {
    parse_model(&v.to_string()).expect("valid model")
}

fn compiled(m: &OdeModel) -> CompiledModel {
    CompiledModel::build(m, BuildOptions { jacobian: true }).expect("compiles")
}

fn span(t1: f64) -> Scenario {
    Scenario {
        t_span: Some([0.0, t1]),
        ..Default::default()
    }
}

/// The message of an integration failure, and its partial trajectory's length.
fn integration_failure(m: &OdeModel, sc: &Scenario, opts: &SimOptions) -> (String, usize) {
    match simulate(&compiled(m), sc, opts) {
        Err(e @ Error::Integration { .. }) => {
            let Error::Integration { partial, .. } = &e else {
                unreachable!()
            };
            assert_eq!(
                partial.failure.as_deref().map(|f| !f.is_empty()),
                Some(true)
            );
            assert_eq!(partial.t.len(), partial.x.len());
            (e.to_string(), partial.t.len())
        }
        Err(e) => panic!("expected an integration failure, got {e}"),
        Ok(_) => panic!("the integration succeeded"),
    }
}

#[test]
fn truncated_json() {
    let text = one_state().to_string();
    let e = parse_model(&text[..40]).err().expect("rejected");
    assert!(matches!(e, ImportError::Json { line: 1, .. }), "{e:?}");
    documented(&e.to_string(), &["line 1, column 40"]);
}

#[test]
fn wrong_format() {
    let mut v = one_state();
    v["format"] = json!("sympy-ode/2");
    let e = import_err(&v);
    assert!(matches!(e, ImportError::Format { .. }), "{e:?}");
    documented(&e.to_string(), &["sympy-ode/2", "sympy-ode/1"]);
}

#[test]
fn wrong_shape() {
    let mut v = one_state();
    v["mass_matrix"] = json!([["Integer(1)", "Integer(0)"]]);
    let e = import_err(&v);
    assert!(
        matches!(
            e,
            ImportError::Shape {
                expected: 1,
                found: 2,
                ..
            }
        ),
        "{e:?}"
    );
    documented(&e.to_string(), &["mass_matrix[0]"]);
}

#[test]
fn syntax_error() {
    let e = import_err(&with_forcing("Add(Symbol('k'),, Integer(1))"));
    assert!(matches!(e, ImportError::Syntax { offset: 16, .. }), "{e:?}");
    documented(&e.to_string(), &["forcing[0]", "offset 16"]);
}

#[test]
fn unknown_node() {
    let e = import_err(&with_forcing(&format!("Mul(I, {X})")));
    assert!(
        matches!(e, ImportError::UnsupportedNode { offset: 4, .. }),
        "{e:?}"
    );
    documented(&e.to_string(), &["forcing[0]", "`I`"]);
}

#[test]
fn unknown_function() {
    let e = import_err(&with_forcing(&format!("besselj(Integer(0), {X})")));
    assert!(
        matches!(e, ImportError::UnsupportedNode { offset: 0, .. }),
        "{e:?}"
    );
    documented(&e.to_string(), &["forcing[0]", "`besselj`"]);
}

#[test]
fn wrong_arity() {
    let e = import_err(&with_forcing(&format!("sin({X}, {K})")));
    assert!(matches!(e, ImportError::InvalidNode { .. }), "{e:?}");
    documented(
        &e.to_string(),
        &["forcing[0]", "`sin`", "expects 1", "found 2"],
    );
}

#[test]
fn nesting_too_deep() {
    let deep = format!(
        "{}{X}{}",
        "sin(".repeat(MAX_DEPTH + 1),
        ")".repeat(MAX_DEPTH + 1)
    );
    let e = import_err(&with_forcing(&deep));
    // The root frame counts as one level, so the (MAX_DEPTH)-th `sin(` opens the level too many.
    assert!(
        matches!(
            e,
            ImportError::TooDeep {
                limit: MAX_DEPTH,
                ..
            }
        ),
        "{e:?}"
    );
    documented(&e.to_string(), &["forcing[0]", "1000 levels"]);
}

#[test]
fn undeclared_symbol() {
    let e = import_err(&with_forcing(&format!("Mul(Symbol('m'), {X})")));
    assert!(
        matches!(e, ImportError::UndeclaredSymbol { offset: 4, .. }),
        "{e:?}"
    );
    documented(&e.to_string(), &["forcing[0]", "`m`"]);
}

#[test]
fn undeclared_function_of_time() {
    let e = import_err(&with_forcing(Y));
    assert!(matches!(e, ImportError::UndeclaredSymbol { .. }), "{e:?}");
    documented(&e.to_string(), &["forcing[0]", "`y(t)`"]);
}

#[test]
fn duplicate_symbol() {
    let mut v = one_state();
    v["parameters"] = json!([K, K]);
    v["parameter_values"] = json!([1.0, 2.0]);
    let e = import_err(&v);
    assert!(matches!(e, ImportError::DuplicateName { .. }), "{e:?}");
    documented(&e.to_string(), &["`k`", "parameters[0]", "parameters[1]"]);
}

#[test]
fn state_declared_as_parameter() {
    let mut v = one_state();
    v["parameters"] = json!([X]);
    let e = import_err(&v);
    assert!(matches!(e, ImportError::StateAsParameter { .. }), "{e:?}");
    documented(&e.to_string(), &["parameters[0]", "`x(t)`"]);
}

#[test]
fn state_that_is_not_a_function_of_time() {
    let mut v = one_state();
    v["states"] = json!(["Symbol('x')"]);
    let e = import_err(&v);
    assert!(matches!(e, ImportError::Declaration { .. }), "{e:?}");
    documented(&e.to_string(), &["states[0]", "`x`"]);
}

#[test]
fn derivative_of_a_state_in_an_equation() {
    let e = import_err(&with_forcing(&format!(
        "Derivative({X}, Tuple(Symbol('t'), Integer(1)))"
    )));
    assert!(
        matches!(e, ImportError::Derivative { offset: 0, .. }),
        "{e:?}"
    );
    documented(&e.to_string(), &["forcing[0]", "Derivative(x(t), t)"]);
}

#[test]
fn derivative_of_a_non_state() {
    // `k` is a constant parameter, not a state: the export confused the two. It is rejected like
    // any derivative, named without being differentiated.
    let e = import_err(&with_forcing(&format!(
        "Derivative({K}, Tuple(Symbol('t'), Integer(1)))"
    )));
    assert!(
        matches!(e, ImportError::Derivative { offset: 0, .. }),
        "{e:?}"
    );
    documented(&e.to_string(), &["forcing[0]", "Derivative(k, (t, 1))"]);
}

#[test]
fn non_finite_parameter() {
    let text = one_state()
        .to_string()
        .replace("\"parameter_values\":[1.0]", "\"parameter_values\":[NaN]");
    let e = parse_model(&text).err().expect("rejected");
    assert!(matches!(e, ImportError::NonFinite { .. }), "{e:?}");
    documented(&e.to_string(), &["parameter_values[0]", "`k`", "NaN"]);
}

#[test]
fn partition_index_out_of_range() {
    let mut v = one_state();
    v["coordinates"] = json!({"independent": [0], "dependent": [3]});
    let e = import_err(&v);
    assert!(matches!(e, ImportError::BadIndex { index: 3, .. }), "{e:?}");
    documented(&e.to_string(), &["coordinates.dependent[0]", "index 3"]);
}

#[test]
fn missing_file() {
    let e = sinew::import::load_model("tests/data/no_such_model.json")
        .err()
        .expect("no such file");
    assert!(matches!(e, ImportError::Io { .. }), "{e:?}");
    documented(&e.to_string(), &["tests/data/no_such_model.json"]);
}

#[test]
fn scenario_breaks_not_increasing() {
    let m = model(&one_state());
    let sc: Scenario = sinew::import::parse_scenario(
        r#"{"t_span": [0, 1], "input_schedule": {"type": "piecewise_constant",
            "breaks": [0.5, 0.2], "values": [[], [], []]}}"#,
    )
    .unwrap();
    let e = sc.validate(&m.signature()).expect_err("rejected");
    assert!(matches!(e, ScenarioError::Schedule { .. }), "{e:?}");
    documented(
        &e.to_string(),
        &["input_schedule.breaks[1]", "0.2 follows 0.5"],
    );
}

#[test]
fn scenario_wrong_length() {
    let m = model(&one_state());
    let sc = sinew::import::parse_scenario(r#"{"initial_state": [1, 2, 3]}"#).unwrap();
    let e = Scenario {
        t_span: Some([0.0, 1.0]),
        ..sc
    }
    .validate(&m.signature())
    .expect_err("rejected");
    assert!(
        matches!(
            e,
            ScenarioError::Length {
                expected: 1,
                found: 3,
                ..
            }
        ),
        "{e:?}"
    );
    documented(&e.to_string(), &["initial_state", "(x)"]);
}

#[test]
fn simulate_non_finite_parameter() {
    let c = compiled(&model(&one_state()));
    let sc = Scenario {
        parameter_values: Some(vec![f64::INFINITY].into()),
        ..span(1.0)
    };
    let e = simulate(&c, &sc, &SimOptions::default()).expect_err("rejected");
    assert!(matches!(e, Error::Scenario(_)), "{e:?}");
    documented(&e.to_string(), &["parameter_values[0]", "`k`", "inf"]);
}

#[test]
fn simulate_no_t_span() {
    let c = compiled(&model(&one_state()));
    let e = simulate(&c, &Scenario::default(), &SimOptions::default()).expect_err("rejected");
    assert!(matches!(e, Error::Scenario(_)), "{e:?}");
    documented(&e.to_string(), &["t_span"]);
}

#[test]
fn structurally_singular_mass_matrix() {
    let mut v = sqrt_goes_negative();
    v["mass_matrix"] = json!([["Integer(1)", "Integer(0)"], ["Integer(0)", "Integer(0)"]]);
    let e = CompiledModel::new(&model(&v)).err().expect("rejected");
    assert!(matches!(e, Error::SingularMass { row: 1, .. }), "{e:?}");
    documented(&e.to_string(), &["row 1"]);
}

#[test]
fn mass_matrix_singular_during_integration() {
    // M = [[k]] with k = 0: no zero in the pattern, a zero pivot at the first evaluation.
    let mut v = one_state();
    v["mass_matrix"] = json!([[K]]);
    v["parameter_values"] = json!([0.0]);
    let (msg, samples) = integration_failure(&model(&v), &span(1.0), &SimOptions::default());
    // Nothing was accepted: the partial trajectory holds the initial sample only.
    assert_eq!(samples, 1);
    documented(&msg, &["singular mass matrix (row 0) at t = 0"]);
}

#[test]
fn non_finite_derivative() {
    let (msg, samples) = integration_failure(
        &model(&sqrt_goes_negative()),
        &span(1.0),
        &SimOptions::default(),
    );
    assert!(samples > 1, "steps before t = 1/2 were accepted");
    // The NaN appears at a stage from t = 1/2 on; the last accepted step ends just below.
    documented(
        &msg,
        &[
            "non-finite derivative in component 1 at t = 0.5 (last accepted",
            "last accepted t = 0.4999999",
        ],
    );
}

/// The diagnosis of the run above: `sqrt` of `x - 1/2` at a trial state just past `t = 1/2`.
/// `x(t) = 1 - t` is integrated exactly (a constant derivative), so the argument is `1/2 - t`
/// up to the rounding of `t` and `x` (a few ulps of 1/2).
#[test]
fn domain_error_sqrt_of_a_negative_is_diagnosed() {
    let m = model(&sqrt_goes_negative());
    let c = compiled(&m);
    let opts = SimOptions::default();
    let d = explain_failure(&m, &c, &span(1.0), &opts)
        .unwrap()
        .expect("a non-finite value is found");
    assert_eq!(d.function, "sqrt");
    assert_eq!(d.equation, "forcing[1]");
    assert!(d.value.is_nan());
    let arg = d.arguments[0];
    assert!(arg < 0.0, "argument {arg}");
    // x - 1/2 is exact (Sterbenz), so the argument is the recorded state's x - 1/2 bit for bit.
    assert_eq!(arg, d.x[0] - 0.5);
    assert!(
        (arg - (0.5 - d.t)).abs() <= 1e-14,
        "argument {arg} vs 1/2 - t = {}",
        0.5 - d.t
    );
    assert!(d.t > 0.5 && d.t < 0.5 + 1e-3, "t = {}", d.t);
    let text = d.to_string();
    assert!(text.starts_with("sqrt(-0.000"), "{text}");
    assert!(
        text.contains(") = NaN in forcing[1] at t = 0.500"),
        "{text}"
    );
    assert!(text.ends_with(": sqrt(-1/2 + x(t))"), "{text}");
    documented(&text, &["sqrt(-", "forcing[1]"]);
}

/// `diagnose` at a chosen point, for each kind of domain error: the culprit node and its finite
/// argument are reported even where the NaN or infinity spreads through later operations.
fn diagnosis_at(forcing: &str, x: f64) -> sinew::Diagnosis {
    let m = model(&with_forcing(forcing));
    diagnose(&m, 0.25, &[x], &[], &[1.0])
        .unwrap()
        .expect("non-finite")
}

#[test]
fn domain_error_log_of_zero() {
    let d = diagnosis_at(&format!("Add(Integer(2), log({X}))"), 0.0);
    assert_eq!(
        (d.function.as_str(), d.arguments.as_slice()),
        ("log", &[0.0][..])
    );
    assert_eq!(d.value, f64::NEG_INFINITY);
    documented(
        &d.to_string(),
        &["log(0) = -inf", "forcing[0]", "log(x(t))"],
    );
}

#[test]
fn domain_error_asin_outside_its_domain() {
    let d = diagnosis_at(&format!("Mul({K}, asin({X}))"), 1.2);
    assert_eq!(
        (d.function.as_str(), d.arguments.as_slice()),
        ("asin", &[1.2][..])
    );
    documented(&d.to_string(), &["asin(1.2) = NaN", "forcing[0]"]);
}

#[test]
fn domain_error_division_by_zero() {
    let d = diagnosis_at(&format!("Pow(Add({X}, Integer(-1)), Integer(-1))"), 1.0);
    assert_eq!(
        (d.function.as_str(), d.arguments.as_slice()),
        ("division", &[0.0][..])
    );
    assert_eq!(d.value, f64::INFINITY);
    documented(&d.to_string(), &["division by 0 = inf", "forcing[0]"]);
}

#[test]
fn domain_error_finite_everywhere_is_none() {
    let m = model(&with_forcing(&format!("log({X})")));
    assert_eq!(diagnose(&m, 0.0, &[2.0], &[], &[1.0]).unwrap(), None);
}

#[test]
fn step_size_underflow() {
    // x' = x² from x(0) = 1 blows up at t = 1; the steps shrink until they vanish next to t.
    let m = model(&with_forcing(&format!("Pow({X}, Integer(2))")));
    let (msg, _) = integration_failure(&m, &span(2.0), &SimOptions::default());
    // The numerical solution reaches the pole later than 1 by about the tolerance.
    documented(&msg, &["step size", "too small at t = 1.000000"]);
}

#[test]
fn too_many_steps() {
    let m = model(&one_state());
    let opts = SimOptions {
        max_steps: 5,
        ..SimOptions::default()
    };
    let (msg, samples) = integration_failure(&m, &span(100.0), &opts);
    assert!(samples > 1 && samples <= 6, "{samples} samples");
    documented(&msg, &["more than 5 steps"]);
}

#[test]
fn newton_divergence() {
    // BDF on x' = -1000 sign(x) from x = 1: x reaches 0 at t = 1/1000, where the right-hand side
    // jumps and the implicit equation x₁ = x₀ + h f(x₁) has no solution for any step size, so
    // Newton fails until the step vanishes.
    let m = model(&with_forcing(&format!("Mul(Integer(-1000), sign({X}))")));
    let opts = SimOptions {
        method: Method::Bdf,
        ..SimOptions::default()
    };
    let (msg, _) = integration_failure(&m, &span(1.0), &opts);
    documented(
        &msg,
        &["Newton iteration did not converge at t = 0.000999999"],
    );
}

/// `x² + 1 = 0` has no real root: Newton cannot reach the tolerance.
#[test]
fn constraint_initialisation_does_not_converge() {
    let mut v = sqrt_goes_negative();
    v["holonomic"] = json!([format!("Add(Pow({X}, Integer(2)), Integer(1))")]);
    v["coordinates"] = json!({"independent": [1], "dependent": [0]});
    v["initial_state"] = json!([0.5, 0.0]);
    let m = model(&v);
    let e =
        consistent_state(&m, &m.initial_state, &[], InitOptions::default()).expect_err("no root");
    assert!(
        matches!(
            e,
            InitError::NoConvergence { index: 0, .. } | InitError::Singular { .. }
        ),
        "{e:?}"
    );
    documented(&Error::from(e).to_string(), &["holonomic constraint"]);
}

#[test]
fn constraint_without_partition() {
    let mut v = sqrt_goes_negative();
    v["holonomic"] = json!([format!("Add({X}, Integer(-1))")]);
    let m = model(&v);
    let e = consistent_state(&m, &m.initial_state, &[], InitOptions::default())
        .expect_err("no partition");
    assert!(matches!(e, InitError::NoPartition { .. }), "{e:?}");
    documented(&e.to_string(), &["`coordinates`"]);
}

#[test]
fn constraint_not_finite_at_the_initial_state() {
    let mut v = sqrt_goes_negative();
    v["holonomic"] = json!([format!("Add(log({X}), Integer(-1))")]);
    v["coordinates"] = json!({"independent": [1], "dependent": [0]});
    v["initial_state"] = json!([-1.0, 0.0]);
    let m = model(&v);
    let e = consistent_state(&m, &m.initial_state, &[], InitOptions::default())
        .expect_err("log of a negative");
    assert!(matches!(e, InitError::NonFinite { index: 0, .. }), "{e:?}");
    documented(&e.to_string(), &["holonomic constraint 0"]);
}

#[test]
fn native_model_with_a_symbol_as_state() {
    let a = sinew::sym::Arena::new();
    let x = a.symbol("x");
    let parts = sinew::ModelParts {
        name: "bad".into(),
        states: vec![x],
        mass_matrix: vec![vec![a.int(1)]],
        forcing: vec![a.neg(x)],
        initial_state: vec![1.0],
        ..Default::default()
    };
    let e = OdeModel::from_parts(a, parts).err().expect("rejected");
    assert!(matches!(e, Error::Model(_)), "{e:?}");
    documented(&e.to_string(), &["state `x`"]);
}

#[test]
fn input_schedule_wrong_type() {
    let e =
        sinew::import::parse_scenario(r#"{"input_schedule": {"type": "linear", "values": [[]]}}"#)
            .expect_err("rejected");
    assert!(matches!(e, ImportError::Json { .. }), "{e:?}");
    documented(&e.to_string(), &["`linear`", "`piecewise_constant`"]);
}

#[test]
fn nan_token_in_a_scenario() {
    let text = "{\n  \"t_span\": [0, 1],\n  \"initial_state\": [NaN]\n}";
    let e = sinew::import::parse_scenario(text).expect_err("rejected");
    assert!(
        matches!(&e, ImportError::NonFiniteToken { token, line: 3, column: 21 } if token == "NaN"),
        "{e:?}"
    );
    documented(&e.to_string(), &["NaN", "line 3"]);
}

#[test]
fn scenario_unknown_key() {
    let e = sinew::import::parse_scenario(r#"{"t_span": [0, 1], "input_shedule": {}}"#)
        .expect_err("rejected");
    assert!(matches!(e, ImportError::UnknownKey { .. }), "{e:?}");
    documented(&e.to_string(), &["`input_shedule`", "`input_schedule`"]);
}

#[test]
fn scenario_unknown_name() {
    let c = compiled(&model(&one_state()));
    let sc = Scenario {
        parameter_values: Some(sinew::Values::named([("kk", 2.0)])),
        ..span(1.0)
    };
    let e = simulate(&c, &sc, &SimOptions::default()).expect_err("rejected");
    assert!(
        matches!(&e, Error::Scenario(ScenarioError::UnknownName { suggestion: Some(s), .. }) if s == "k"),
        "{e:?}"
    );
    documented(&e.to_string(), &["`kk`", "`k`"]);
}

/// `x = 0` as a holonomic constraint (x dependent, no independent coordinate), started at 0.1.
#[test]
fn scenario_inconsistent_state() {
    let mut v = one_state();
    v["holonomic"] = json!([X]);
    v["coordinates"] = json!({"independent": [], "dependent": [0]});
    v["initial_state"] = json!([0.1]);
    let c = compiled(&model(&v));
    let e = simulate(&c, &span(1.0), &SimOptions::default()).expect_err("rejected");
    assert!(
        matches!(
            e,
            Error::Scenario(ScenarioError::Inconsistent {
                what: "holonomic",
                index: 0,
                ..
            })
        ),
        "{e:?}"
    );
    documented(
        &e.to_string(),
        &["holonomic constraint 0", "1e-1", "make_consistent"],
    );
    // Asked to, the simulator makes it consistent: x = 0 stays 0 under x' = -k x.
    let sc = Scenario {
        make_consistent: true,
        ..span(1.0)
    };
    let traj = simulate(&c, &sc, &SimOptions::default()).expect("made consistent");
    assert_eq!(traj.x[0], [0.0]);
}
