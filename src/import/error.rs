//! The import module's one error type.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong reading a `sympy-ode/1` model, a `sympy-ode-checks/1` file or a
/// scenario.
///
/// Expression errors name the field (`mass_matrix[3][2]`, `forcing[5]`, `outputs.F_T_biceps`) and
/// the character offset (0-based, counted in Unicode scalar values) inside that field's string.
#[derive(Debug, Error)]
pub enum ImportError {
    /// The file could not be read.
    #[error("cannot read `{}`: {source}", path.display())]
    Io {
        /// The path given.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not valid JSON, or not the JSON shape the format prescribes (missing field,
    /// wrong type, duplicate output name, truncated file, ...).
    #[error("invalid JSON at line {line}, column {column}: {message}")]
    Json {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What serde_json reported.
        message: String,
    },
    /// A key the format does not have (a misspelt key would otherwise be dropped silently).
    #[error("unknown key `{key}` at line {line}, column {column}{}; valid keys: {}", crate::names::did_you_mean(suggestion.as_deref()), expected.join(", "))]
    UnknownKey {
        /// The key found.
        key: String,
        /// The nearest valid key, if one is close.
        suggestion: Option<String>,
        /// The keys valid in that object.
        expected: Vec<String>,
        /// 1-based line of the key.
        line: usize,
        /// 1-based column just after the key.
        column: usize,
    },
    /// A bare `NaN`, `Infinity` or `-Infinity` token, as Python's `json.dump` writes a non-finite
    /// float: not a number in JSON.
    #[error(
        "{token} is not a number in JSON: write null or a string (line {line}, column {column})"
    )]
    NonFiniteToken {
        /// The token found.
        token: String,
        /// 1-based line of the token.
        line: usize,
        /// 1-based column of the token.
        column: usize,
    },
    /// The `format` field is not the expected one.
    #[error("unsupported format `{found}`: expected `{expected}`")]
    Format {
        /// The format this reader understands.
        expected: &'static str,
        /// The `format` field found (empty if there is none).
        found: String,
    },
    /// An array has the wrong length.
    #[error("{field}: expected {expected} entries, found {found}")]
    Shape {
        /// The array, e.g. `mass_matrix[2]` or `parameter_values`.
        field: String,
        /// The length required by the model's dimensions.
        expected: usize,
        /// The length found.
        found: usize,
    },
    /// The expression string is not well-formed `srepr` text.
    #[error("{field}: syntax error at offset {offset}: {message}")]
    Syntax {
        /// The field holding the expression.
        field: String,
        /// Character offset in the expression string.
        offset: usize,
        /// What was expected.
        message: String,
    },
    /// A SymPy node this reader does not support (`I`, `Integral`, `Equality`, `And`, `zoo`, ...).
    #[error("{field}: unsupported SymPy node `{node}` at offset {offset}")]
    UnsupportedNode {
        /// The field holding the expression.
        field: String,
        /// The node's name.
        node: String,
        /// Character offset of the node's name.
        offset: usize,
    },
    /// A supported node with arguments it cannot have (wrong count or kind, zero denominator, a
    /// literal out of the `f64` range, ...).
    #[error("{field}: invalid `{node}` at offset {offset}: {message}")]
    InvalidNode {
        /// The field holding the expression.
        field: String,
        /// The node's name.
        node: String,
        /// Character offset of the node's name.
        offset: usize,
        /// What is wrong.
        message: String,
    },
    /// Nesting deeper than the parser's limit.
    #[error("{field}: expression nested deeper than {limit} levels at offset {offset}")]
    TooDeep {
        /// The field holding the expression.
        field: String,
        /// Character offset of the opening parenthesis that exceeded the limit.
        offset: usize,
        /// The limit ([`MAX_DEPTH`](crate::import::MAX_DEPTH)).
        limit: usize,
    },
    /// A symbol or function of time that is not the time, a declared parameter, state or input.
    #[error("{field}: undeclared symbol `{name}` at offset {offset}")]
    UndeclaredSymbol {
        /// The field holding the expression.
        field: String,
        /// The symbol (`x`) or function application (`f(t)`).
        name: String,
        /// Character offset of the `Symbol` or `Function` node.
        offset: usize,
    },
    /// A time derivative inside a model expression (they must be replaced by the kinematic
    /// equations before export).
    #[error(
        "{field}: derivative `{expr}` at offset {offset}: model expressions must not contain derivatives"
    )]
    Derivative {
        /// The field holding the expression.
        field: String,
        /// The derivative, printed.
        expr: String,
        /// Character offset of the `Derivative` node.
        offset: usize,
    },
    /// A `time`, `states`, `inputs` or `parameters` entry of the wrong kind.
    #[error("{field}: `{found}` is not {expected}")]
    Declaration {
        /// The field, e.g. `states[2]`.
        field: String,
        /// What the field must hold.
        expected: &'static str,
        /// The expression found, printed.
        found: String,
    },
    /// A parameter that is a function of time (a state or input), not a constant symbol.
    #[error("{field}: `{name}(t)` is a function of time, not a constant parameter")]
    StateAsParameter {
        /// The field, e.g. `parameters[4]`.
        field: String,
        /// The function's name.
        name: String,
    },
    /// The same name declared twice (among time, states, inputs and parameters).
    #[error("name `{name}` is declared twice: {first} and {second}")]
    DuplicateName {
        /// The name.
        name: String,
        /// The first declaration's field.
        first: String,
        /// The second declaration's field.
        second: String,
    },
    /// A parameter value or initial state that is NaN or infinite.
    #[error("{field}: value {value} of `{name}` is not finite")]
    NonFinite {
        /// The field, e.g. `parameter_values[3]`.
        field: String,
        /// The parameter's or state's name.
        name: String,
        /// The value read.
        value: f64,
    },
    /// A partition index outside `0..n` or listed twice.
    #[error("{field}: index {index} is {problem} (the model has {len} states)")]
    BadIndex {
        /// The field, e.g. `coordinates.dependent[1]`.
        field: String,
        /// The index.
        index: usize,
        /// `out of range` or `listed twice`.
        problem: &'static str,
        /// Number of states.
        len: usize,
    },
    /// A checks file, scenario or input schedule inconsistent with itself or with the model.
    #[error("{field}: {message}")]
    Invalid {
        /// The field, e.g. `scenarios[1].input_schedule.breaks`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A scenario (of a checks file) that does not fit the model.
    #[error("{field}: {source}")]
    Scenario {
        /// The scenario, e.g. `scenarios[1]`.
        field: String,
        /// What is wrong.
        #[source]
        source: crate::scenario::ScenarioError,
    },
    /// Evaluation of an imported expression failed.
    #[error("evaluation failed: {0}")]
    Eval(#[from] sinew_sym::SymError),
}

impl ImportError {
    /// Maps a serde_json error to [`ImportError::Json`], keeping its position.
    /// An unknown key (serde's `deny_unknown_fields` message, which lists the valid keys) becomes
    /// [`ImportError::UnknownKey`] with the nearest valid key.
    pub(crate) fn json(e: &serde_json::Error) -> ImportError {
        let (line, column) = (e.line(), e.column());
        let full = e.to_string();
        let suffix = format!(" at line {line} column {column}");
        let message = full.strip_suffix(&suffix).unwrap_or(&full).to_owned();
        if let Some((key, expected)) = unknown_field(&message) {
            let suggestion =
                crate::names::nearest(&key, expected.iter().map(String::as_str)).map(str::to_owned);
            return ImportError::UnknownKey {
                key,
                suggestion,
                expected,
                line,
                column,
            };
        }
        ImportError::Json {
            line,
            column,
            message,
        }
    }

    /// [`ImportError::Invalid`] from anything printable.
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> ImportError {
        ImportError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// The key and the valid keys of serde's "unknown field `k`, expected one of `a`, `b`" (or
/// "expected `a`", or "there are no fields").
fn unknown_field(message: &str) -> Option<(String, Vec<String>)> {
    let rest = message.strip_prefix("unknown field `")?;
    let (key, rest) = rest.split_once('`')?;
    let expected = rest
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect();
    Some((key.to_owned(), expected))
}
