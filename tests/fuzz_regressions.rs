//! Inputs that once made a reader hang, exhaust memory or accept nonsense, each now a clear typed
//! error. Where an input came from a fuzzing run (`fuzz/`, see `fuzz/README.md`) the test says so;
//! the others were found reading the parser while writing the fuzz targets.

use sinew::import::{ImportError, parse_expr, parse_model};
use sinew::sym::Arena;

fn expr_err(text: &str) -> ImportError {
    let a = Arena::new();
    match parse_expr(&a, text, "t") {
        Ok(e) => panic!("accepted `{text}` as {}", a.display(e)),
        Err(e) => e,
    }
}

/// `Derivative(k, (t, 4·10⁹))` used to differentiate four billion times (hours); the order of a
/// compound expression's derivative is now limited.
#[test]
fn huge_derivative_order_is_rejected_at_once() {
    let e = expr_err("Derivative(sin(Symbol('k')), Tuple(Symbol('t'), Integer(4000000000)))");
    let msg = e.to_string();
    assert!(
        matches!(e, ImportError::InvalidNode { offset: 0, .. }),
        "{e:?}"
    );
    assert!(
        msg.contains("order 4000000000") && msg.contains("limit 4"),
        "{msg}"
    );
}

/// The limits still allow what they are for: the 4th time derivative of `sin(q(t))`.
#[test]
fn derivatives_within_the_limits_are_computed() {
    let a = Arena::new();
    let d = parse_expr(
        &a,
        "Derivative(sin(Function('q')(Symbol('t'))), Tuple(Symbol('t'), Integer(4)))",
        "t",
    )
    .unwrap();
    let printed = a.display(d).to_string();
    assert!(printed.contains("Derivative(q(t), (t, 4))"), "{printed}");
    // A state's own derivative has no order limit: it is one symbol.
    let d = parse_expr(
        &a,
        "Derivative(Function('q')(Symbol('t')), Tuple(Symbol('t'), Integer(1000)))",
        "t",
    )
    .unwrap();
    assert_eq!(a.display(d).to_string(), "Derivative(q(t), (t, 1000))");
}

/// A product of 2,001 factors has more DAG nodes than a derivative may start from (each order
/// multiplies a product's size by its factor count).
#[test]
fn derivative_of_a_huge_expression_is_rejected() {
    let factors: Vec<String> = (0..2001).map(|i| format!("Symbol('k{i}')")).collect();
    let text = format!(
        "Derivative(Mul({}, Function('q')(Symbol('t'))), Symbol('t'))",
        factors.join(", ")
    );
    let msg = expr_err(&text).to_string();
    assert!(msg.contains("above the limit 2000"), "{msg}");
}

/// The order of a state's derivative is a `u32`: nested derivatives summing past it are an error,
/// not an overflow.
#[test]
fn derivative_order_overflow_is_an_error() {
    let q = "Function('q')(Symbol('t'))";
    let inner = format!("Derivative({q}, Tuple(Symbol('t'), Integer(4000000000)))");
    let msg = expr_err(&format!(
        "Derivative({inner}, Tuple(Symbol('t'), Integer(4000000000)))"
    ))
    .to_string();
    assert!(msg.contains("order overflows"), "{msg}");
}

/// Empty arguments `Add(, x)` and `Add(x,, y)` were read as if the gap were not there.
#[test]
fn empty_arguments_are_syntax_errors() {
    for (text, offset) in [
        ("Add(, Symbol('x'))", 4),
        ("Add(Symbol('x'),, Symbol('y'))", 16),
    ] {
        match expr_err(text) {
            ImportError::Syntax { offset: o, .. } => assert_eq!(o, offset, "{text}"),
            other => panic!("{text}: {other:?}"),
        }
    }
}

/// In a model file a derivative of a compound expression is named without being computed, so a
/// huge order costs nothing.
#[test]
fn model_derivative_is_not_computed() {
    let text = r#"{"format": "sympy-ode/1", "name": "d", "time": "Symbol('t')",
        "states": ["Function('x')(Symbol('t'))"], "parameters": ["Symbol('k')"],
        "mass_matrix": [["Integer(1)"]],
        "forcing": ["Derivative(cos(Symbol('k')), Tuple(Symbol('t'), Integer(4000000000)))"],
        "parameter_values": [1.0], "initial_state": [0.0]}"#;
    let msg = parse_model(text).err().expect("rejected").to_string();
    assert!(
        msg.contains("forcing[0]: derivative `Derivative(cos(k), (t, 4000000000))`"),
        "{msg}"
    );
}

/// Found by the `model` fuzz target in its first 3 seconds (`tests/data/fuzz/model-crash-9add80ba.json`,
/// a `contact.json` seed mutated with NUL bytes and a `ش` outside any string): the retry that
/// quotes Python's `NaN`/`Infinity` sliced the text inside that character and panicked. Now it is
/// the plain JSON error at the first bad byte (the NULs, line 8).
#[test]
fn non_ascii_outside_strings_is_a_json_error() {
    let bytes = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/fuzz/model-crash-9add80ba.json"
    ))
    .unwrap();
    let text = String::from_utf8(bytes).expect("the artifact is UTF-8");
    match parse_model(&text) {
        Err(ImportError::Json { line, .. }) => {
            let want = text[..text.find('\0').unwrap()].lines().count();
            assert_eq!((line, want), (8, 8));
        }
        Err(other) => panic!("expected a JSON error, got {other:?}"),
        Ok(_) => panic!("accepted"),
    }
    assert!(matches!(
        parse_model("{\"format\": é}"),
        Err(ImportError::Json { .. })
    ));
    // A bare NaN before the bad character is what a reader meets first: named as such, or
    // the format or the key is wrong.
    for text in ["[NaN, é]", "{\"a\": NaN ü}"] {
        let e = parse_model(text).err();
        assert!(
            matches!(
                e,
                Some(
                    ImportError::Json { .. }
                        | ImportError::NonFiniteToken { .. }
                        | ImportError::Format { .. }
                        | ImportError::UnknownKey { .. }
                )
            ),
            "{text}: {e:?}"
        );
    }
}
