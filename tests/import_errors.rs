//! Every way a `sympy-ode/1` document can be rejected, each with its own error variant, field and
//! position.

use serde_json::{Value, json};
use sinew::import::{ImportError, MAX_DEPTH, load_model, parse_model};

const K: &str = "Symbol('k', positive=True)";
const M: &str = "Symbol('m', positive=True)";
const Q: &str = "Function('q')(Symbol('t'))";
const U: &str = "Function('u')(Symbol('t'))";
const E: &str = "Function('e')(Symbol('t'))";

/// A valid two-state model: q' = u, m u' = e - k q.
fn tiny() -> Value {
    json!({
        "format": "sympy-ode/1",
        "name": "tiny",
        "sympy_version": "1.14.0",
        "time": "Symbol('t')",
        "states": [Q, U],
        "inputs": [E],
        "parameters": [K, M],
        "mass_matrix": [["Integer(1)", "Integer(0)"], ["Integer(0)", M]],
        "forcing": [U, format!("Add(Mul(Integer(-1), {K}, {Q}), {E})")],
        "parameter_values": [2.0, 0.5],
        "initial_state": [0.1, 0.0],
        "outputs": {"spring_force": format!("Mul({K}, {Q})")}
    })
}

fn text(v: &Value) -> String {
    serde_json::to_string_pretty(v).unwrap()
}

fn fails(text: &str) -> ImportError {
    match parse_model(text) {
        Ok(_) => panic!("accepted an invalid model"),
        Err(e) => e,
    }
}

fn err(v: &Value) -> ImportError {
    fails(&text(v))
}

/// Character offset of `needle` in `haystack` (what the errors report).
fn char_offset(haystack: &str, needle: &str) -> usize {
    let byte = haystack.find(needle).expect("needle present");
    haystack[..byte].chars().count()
}

#[test]
fn the_tiny_model_is_valid() {
    let m = parse_model(&text(&tiny())).unwrap();
    assert_eq!(m.state_names, ["q", "u"]);
    assert_eq!(m.input_names, ["e"]);
    assert_eq!(m.parameter_names, ["k", "m"]);
    // q = 0.1, u = 0.3, e = 1, k = 2, m = 0.5: M = diag(1, 0.5), F = [0.3, 1 - 0.2], spring 0.2.
    let v = m
        .evaluate(0.0, &[0.1, 0.3], &[1.0], &m.parameter_values)
        .unwrap();
    assert_eq!(v.mass_matrix, [[1.0, 0.0], [0.0, 0.5]]);
    assert_eq!(v.forcing, [0.3, 0.8]);
    assert_eq!(v.outputs, [0.2]);
}

#[test]
fn truncated_json_reports_line_and_column() {
    let full = text(&tiny());
    let cut = &full[..full.len() / 2];
    let (line, column) = match fails(cut) {
        ImportError::Json { line, column, .. } => (line, column),
        other => panic!("expected a JSON error, got {other:?}"),
    };
    // serde_json reports EOF at the last character of the text.
    assert_eq!(line, cut.lines().count());
    assert_eq!(column, cut.lines().last().unwrap().len());

    // The real 360 KB file, cut in the middle of an expression string.
    let arm = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/arm_lever.json"
    ))
    .unwrap();
    let cut = &arm[..100_000];
    match fails(cut) {
        e @ ImportError::Json { line, .. } => {
            assert_eq!(line, cut.lines().count());
            assert!(e.to_string().contains("EOF"), "{e}");
        }
        other => panic!("expected a JSON error, got {other:?}"),
    }
}

#[test]
fn missing_file_is_an_io_error() {
    match load_model("/nonexistent/model.json").err() {
        Some(ImportError::Io { path, .. }) => {
            assert_eq!(path.to_str(), Some("/nonexistent/model.json"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn wrong_format_is_reported_before_missing_fields() {
    let mut v = tiny();
    v["format"] = json!("sympy-ode/2");
    assert!(matches!(err(&v), ImportError::Format { found, .. } if found == "sympy-ode/2"));
    // A checks file passed as a model: it has no `time`, but the format says why.
    let checks = json!({"format": "sympy-ode-checks/1", "points": []});
    assert!(
        matches!(err(&checks), ImportError::Format { found, .. } if found == "sympy-ode-checks/1")
    );
}

#[test]
fn wrong_matrix_shape_names_the_row() {
    let mut v = tiny();
    v["mass_matrix"][1] = json!([M]);
    match err(&v) {
        ImportError::Shape {
            field,
            expected,
            found,
        } => assert_eq!((field.as_str(), expected, found), ("mass_matrix[1]", 2, 1)),
        other => panic!("{other:?}"),
    }
    let mut v = tiny();
    v["mass_matrix"] = json!([["Integer(1)", "Integer(0)"]]);
    assert!(
        matches!(err(&v), ImportError::Shape { field, expected: 2, found: 1 } if field == "mass_matrix")
    );
    let mut v = tiny();
    v["forcing"].as_array_mut().unwrap().push(json!(U));
    assert!(
        matches!(err(&v), ImportError::Shape { field, expected: 2, found: 3 } if field == "forcing")
    );
    let mut v = tiny();
    v["parameter_values"] = json!([2.0]);
    assert!(
        matches!(err(&v), ImportError::Shape { field, expected: 2, found: 1 } if field == "parameter_values")
    );
    let mut v = tiny();
    v["initial_state"] = json!([0.0, 0.0, 0.0]);
    assert!(
        matches!(err(&v), ImportError::Shape { field, expected: 2, found: 3 } if field == "initial_state")
    );
}

#[test]
fn unknown_node_names_node_field_and_offset() {
    let mut v = tiny();
    let bad = format!("Add(Mul(I, {K}, {Q}), {E})");
    v["forcing"][1] = json!(bad);
    match err(&v) {
        ImportError::UnsupportedNode {
            field,
            node,
            offset,
        } => {
            assert_eq!(field, "forcing[1]");
            assert_eq!(node, "I");
            assert_eq!(offset, char_offset(&bad, "I,"));
            assert_eq!(offset, 8);
        }
        other => panic!("{other:?}"),
    }
    // In a mass-matrix entry and in an output, with other unsupported nodes.
    let mut v = tiny();
    v["mass_matrix"][1][0] = json!(format!("Integral({Q}, Tuple(Symbol('t')))"));
    assert!(
        matches!(err(&v), ImportError::UnsupportedNode { field, node, offset: 0 }
        if field == "mass_matrix[1][0]" && node == "Integral")
    );
    let mut v = tiny();
    let bad = format!(
        "Piecewise(ExprCondPair({K}, Equality({Q}, Integer(0))), ExprCondPair(Integer(0), true))"
    );
    v["outputs"]["spring_force"] = json!(bad);
    match err(&v) {
        ImportError::UnsupportedNode {
            field,
            node,
            offset,
        } => {
            assert_eq!(
                (field.as_str(), node.as_str()),
                ("outputs.spring_force", "Equality")
            );
            assert_eq!(offset, char_offset(&bad, "Equality"));
        }
        other => panic!("{other:?}"),
    }
    let mut v = tiny();
    v["forcing"][0] = json!(format!("Mul(zoo, {U})"));
    assert!(
        matches!(err(&v), ImportError::UnsupportedNode { node, offset: 4, .. } if node == "zoo")
    );
}

#[test]
fn undeclared_symbol_is_named() {
    let mut v = tiny();
    v["forcing"][0] = json!(format!("Mul(Symbol('c', real=True), {U})"));
    match err(&v) {
        ImportError::UndeclaredSymbol {
            field,
            name,
            offset,
        } => assert_eq!(
            (field.as_str(), name.as_str(), offset),
            ("forcing[0]", "c", 4)
        ),
        other => panic!("{other:?}"),
    }
    // An undeclared function of time, after a non-ASCII declared parameter: the offset counts
    // characters, not bytes.
    let mut v = tiny();
    v["parameters"][0] = json!("Symbol('κ')");
    let bad = format!("Add(Symbol('κ'), Function('w')(Symbol('t')), {E})");
    v["forcing"][1] = json!(bad);
    match err(&v) {
        ImportError::UndeclaredSymbol {
            field,
            name,
            offset,
        } => {
            assert_eq!((field.as_str(), name.as_str()), ("forcing[1]", "w(t)"));
            assert_eq!(offset, char_offset(&bad, "Function('w')"));
            assert_eq!(offset, 17);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn derivatives_are_rejected_in_model_expressions() {
    let mut v = tiny();
    v["forcing"][0] = json!(format!("Derivative({Q}, Tuple(Symbol('t'), Integer(1)))"));
    match err(&v) {
        ImportError::Derivative {
            field,
            expr,
            offset,
        } => {
            assert_eq!((field.as_str(), offset), ("forcing[0]", 0));
            assert_eq!(expr, "Derivative(q(t), t)");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_values_name_the_parameter_or_state() {
    // Python's json.dump writes NaN and Infinity as bare, non-standard tokens.
    let t = text(&tiny()).replace("0.5", "NaN");
    match fails(&t) {
        ImportError::NonFinite { field, name, value } => {
            assert_eq!(
                (field.as_str(), name.as_str()),
                ("parameter_values[1]", "m")
            );
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
    let t = text(&tiny()).replace("0.1", "-Infinity");
    match fails(&t) {
        ImportError::NonFinite { field, name, value } => {
            assert_eq!(
                (field.as_str(), name.as_str(), value),
                ("initial_state[0]", "q", f64::NEG_INFINITY)
            );
        }
        other => panic!("{other:?}"),
    }
    // A bare NaN anywhere else is named, with its line, as not JSON.
    let t = text(&tiny()).replace("\"tiny\"", "NaN");
    match parse_model(&t) {
        Err(ImportError::NonFiniteToken { token, line, .. }) => {
            assert_eq!(token, "NaN");
            assert_eq!(line, 1 + t[..t.find("NaN").unwrap()].matches('\n').count());
        }
        Err(other) => panic!("{other:?}"),
        Ok(_) => panic!("accepted a bare NaN"),
    }
}

#[test]
fn a_state_as_parameter_or_a_duplicate_name_is_rejected() {
    let mut v = tiny();
    v["parameters"][1] = json!(Q);
    match err(&v) {
        ImportError::StateAsParameter { field, name } => {
            assert_eq!((field.as_str(), name.as_str()), ("parameters[1]", "q"))
        }
        other => panic!("{other:?}"),
    }
    let mut v = tiny();
    v["parameters"][1] = json!("Symbol('q')");
    match err(&v) {
        ImportError::DuplicateName {
            name,
            first,
            second,
        } => {
            assert_eq!(
                (name.as_str(), first.as_str(), second.as_str()),
                ("q", "states[0]", "parameters[1]")
            );
        }
        other => panic!("{other:?}"),
    }
    let mut v = tiny();
    v["inputs"][0] = json!(U);
    assert!(
        matches!(err(&v), ImportError::DuplicateName { name, first, second }
        if name == "u" && first == "states[1]" && second == "inputs[0]")
    );
    let mut v = tiny();
    v["parameters"][0] = json!("Symbol('t')");
    assert!(
        matches!(err(&v), ImportError::DuplicateName { name, first, .. } if name == "t" && first == "time")
    );
    let mut v = tiny();
    v["states"][1] = json!(K);
    assert!(matches!(err(&v), ImportError::Declaration { field, .. } if field == "states[1]"));
}

#[test]
fn depth_bomb_is_a_typed_error() {
    let depth = 10_000;
    let bomb = format!("{}{K}{}", "Add(".repeat(depth), ")".repeat(depth));
    let mut v = tiny();
    v["forcing"][1] = json!(bomb);
    match err(&v) {
        ImportError::TooDeep {
            field,
            offset,
            limit,
        } => {
            assert_eq!(field, "forcing[1]");
            assert_eq!(limit, MAX_DEPTH);
            // The opening parenthesis of call number MAX_DEPTH + 1.
            assert_eq!(offset, 4 * MAX_DEPTH + 3);
        }
        other => panic!("{other:?}"),
    }
    // Bare tuples nest the same way.
    let bomb = format!("{}{K}{}", "(".repeat(depth), ",)".repeat(depth));
    let mut v = tiny();
    v["outputs"]["spring_force"] = json!(bomb);
    assert!(matches!(err(&v), ImportError::TooDeep { offset, .. } if offset == MAX_DEPTH));
    // Exactly MAX_DEPTH levels are fine.
    let deep = format!("{}{K}{}", "Add(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
    let mut v = tiny();
    v["outputs"]["spring_force"] = json!(deep);
    let m = parse_model(&text(&v)).unwrap();
    assert_eq!(m.outputs[0].1, m.parameters[0]);
}

#[test]
fn syntax_errors_point_at_the_token() {
    let cases = [
        (format!("Mul({K}, {Q}"), "missing `)`"),
        (format!("Mul({K}, {Q}))"), "unbalanced"),
        ("Symbol('k".to_owned(), "unterminated"),
        (format!("Mul({K} {Q})"), "expected `,` or `)`"),
        (
            "Integer(1) + Integer(2)".to_owned(),
            "unexpected character `+`",
        ),
        ("".to_owned(), "expected a value"),
    ];
    for (bad, message) in cases {
        let mut v = tiny();
        v["forcing"][0] = json!(bad);
        match err(&v) {
            ImportError::Syntax {
                field, message: m, ..
            } => {
                assert_eq!(field, "forcing[0]");
                assert!(m.contains(message), "{bad}: {m}");
            }
            other => panic!("{bad}: {other:?}"),
        }
    }
    let mut v = tiny();
    v["forcing"][0] = json!(format!("Mul({K} {Q})"));
    assert!(matches!(err(&v), ImportError::Syntax { offset: 31, .. }));
}

#[test]
fn invalid_arguments_and_literals() {
    let cases = [
        ("Rational(Integer(1), 0)", "Rational"),
        ("Rational(1, 0)", "Rational"),
        ("Float('1e400', precision=53)", "Float"),
        ("Float('inf', precision=53)", "Float"),
        ("Pow(Symbol('k', positive=True))", "Pow"),
        ("sin(Symbol('k'), Symbol('m'))", "sin"),
        ("Function('q')(Symbol('k'))", "q"),
    ];
    for (bad, node) in cases {
        let mut v = tiny();
        v["forcing"][0] = json!(bad);
        match err(&v) {
            ImportError::InvalidNode { field, node: n, .. } => {
                assert_eq!((field.as_str(), n.as_str()), ("forcing[0]", node), "{bad}");
            }
            other => panic!("{bad}: {other:?}"),
        }
    }
    let integer_beyond_f64 = format!("Integer(1{})", "0".repeat(400));
    let mut v = tiny();
    v["forcing"][0] = json!(integer_beyond_f64);
    assert!(matches!(err(&v), ImportError::InvalidNode { node, .. } if node == "Integer"));
}

#[test]
fn partitions_must_index_distinct_states() {
    let mut v = tiny();
    v["coordinates"] = json!({"independent": [0], "dependent": [2]});
    assert!(
        matches!(err(&v), ImportError::BadIndex { field, index: 2, problem: "out of range", len: 2 }
        if field == "coordinates.dependent[0]")
    );
    let mut v = tiny();
    v["speeds"] = json!({"independent": [1], "dependent": [1]});
    assert!(
        matches!(err(&v), ImportError::BadIndex { field, index: 1, problem: "listed twice", .. }
        if field == "speeds.dependent[0]")
    );
    let mut v = tiny();
    v["coordinates"] = json!({"independent": [0], "dependent": []});
    let m = parse_model(&text(&v)).unwrap();
    assert_eq!(m.coordinates.unwrap().independent, [0]);
    assert!(m.speeds.is_none());
}

#[test]
fn duplicate_output_names_are_a_json_error() {
    let t = text(&tiny()).replace(
        "\"spring_force\": ",
        &format!("\"spring_force\": \"{K}\",\n    \"spring_force\": "),
    );
    match fails(&t) {
        ImportError::Json { message, .. } => assert!(
            message.contains("duplicate key `spring_force`"),
            "{message}"
        ),
        other => panic!("{other:?}"),
    }
}
