//! SymPy import: `sympy-ode/1` models, `sympy-ode-checks/1` reference values and scenarios.
//!
//! ```no_run
//! let model = sinew::import::load_model("arm_lever.json")?;
//! let checks = sinew::import::load_checks("arm_lever_checks.json")?;
//! checks.validate(&model)?;
//! let p = &checks.points[0];
//! let values = model.evaluate(p.t, &p.x, &p.r, &model.parameter_values)?;
//! # Ok::<(), sinew::import::ImportError>(())
//! ```
//!
//! Expressions are `sympy.srepr` strings, read by a hand-written parser ([`parse_expr`]) straight
//! into the model's hash-consed arena. The node types and their meaning are listed in
//! [`nodes`](self#supported-nodes) below.
//!
//! # Validation
//!
//! [`parse_model`] rejects, each with its own [`ImportError`] variant: invalid or truncated JSON
//! (line and column), a `format` other than [`MODEL_FORMAT`], a `time`/`states`/`inputs`/
//! `parameters` entry of the wrong kind, a parameter that is a function of time, a name declared
//! twice, arrays of the wrong shape, non-finite parameter values or initial states (also when
//! Python wrote them as `NaN`/`Infinity`), partition indices out of range or repeated, and in the
//! expressions: syntax errors, unsupported nodes, nesting deeper than [`MAX_DEPTH`], undeclared
//! symbols or functions, and derivatives. Expression errors name the field (`mass_matrix[3][2]`,
//! `forcing[5]`, `outputs.F_T_biceps`) and the character offset in its string. In a checks,
//! scenario or points file, Python's bare `NaN`/`Infinity` literals are
//! [`ImportError::NonFiniteToken`] (with their line and column). Floats are read correctly rounded
//! (serde_json's `float_roundtrip`): a number printed by Python's `repr` or Rust reads back bit
//! for bit.
//!
//! # Supported nodes
//!
//! `Add`, `Mul`, `Pow`, `Symbol` (assumption keywords ignored), `Function('f')(t)` (keywords
//! ignored), `Integer`, `Rational`, `Float`, `pi`, `E`, `oo`, `-oo`, `nan`, `Zero`, `One`,
//! `NegativeOne`, `Half`, the functions `sin cos tan asin acos atan sinh cosh tanh asinh acosh
//! atanh exp log Abs sign sqrt atan2 Min Max Heaviside`, `Piecewise` with `ExprCondPair` and the
//! conditions `StrictLessThan LessThan StrictGreaterThan GreaterThan true false`, `Tuple` and
//! `Derivative` (outside model expressions). Everything else (`I`, `zoo`, `Integral`, `Equality`,
//! `And`, ...) is [`ImportError::UnsupportedNode`]. Numeric details are in the source of `nodes.rs`:
//! `Float` strings are rounded to the nearest `f64` whatever their precision; integers beyond `i64`
//! become the nearest `f64` (beyond the `f64` range: an error); `oo` is `+inf` and `nan` is NaN;
//! `Heaviside(x)` is `Heaviside(x, 1/2)`; a `Piecewise` without a `true` branch is NaN where no
//! condition holds.

mod checks;
mod error;
mod evaluate;
mod format;
mod json;
mod nodes;
mod ordered;
mod scenario;
mod srepr;

use std::path::Path;

use sinew_sym::{Arena, Expr};

pub use checks::{CHECKS_FORMAT, Checks, Point, PointValues, load_checks, parse_checks};
pub use error::ImportError;
pub use evaluate::Evaluation;
pub use format::{MODEL_FORMAT, parse_model};
pub use json::parse_json;
pub use ordered::OrderedMap;
pub use scenario::{ReferenceRun, SCENARIO_KEYS, load_scenario, parse_scenario};
pub use srepr::MAX_DEPTH;

use crate::model::OdeModel;

/// Reads and validates a `sympy-ode/1` model file.
pub fn load_model(path: impl AsRef<Path>) -> Result<OdeModel, ImportError> {
    parse_model(&json::read(path.as_ref())?)
}

/// Parses one `srepr` expression into `arena`. `time` is the name of the time symbol: `Symbol(time)`
/// becomes [`Arena::time`], `Function('f')(Symbol(time))` the dynamic symbol `f(t)`. Any other
/// symbol is a parameter; derivatives are allowed. Errors name the field `expression`.
pub fn parse_expr(arena: &Arena, text: &str, time: &str) -> Result<Expr, ImportError> {
    let scope = srepr::Scope::new(arena, time, None);
    srepr::parse_expr_in(text, &scope).map_err(|f| f.into_error("expression", text))
}
