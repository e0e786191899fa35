//! JSON plumbing shared by the readers: file reading, serde_json errors with positions, the
//! `format` probe, and Python's non-standard `NaN`/`Infinity` literals.
//!
//! Python's `json.dump` writes a non-finite float as the bare token `NaN`, `Infinity` or
//! `-Infinity`, which is not JSON. So that such a value in `parameter_values` or `initial_state`
//! can be reported by name ([`ImportError::NonFinite`]) rather than as a syntax error, the model
//! reader retries a failed parse once with those tokens quoted, and [`Lenient`] numbers accept the
//! quoted forms.

use std::fmt;
use std::path::Path;

use serde::Deserialize;
use serde::de::{DeserializeOwned, Deserializer, Visitor};

use super::error::ImportError;

/// Reads a whole file as UTF-8.
pub(crate) fn read(path: &Path) -> Result<String, ImportError> {
    std::fs::read_to_string(path).map_err(|source| ImportError::Io {
        path: path.to_owned(),
        source,
    })
}

#[derive(Deserialize)]
struct Probe {
    #[serde(default)]
    format: Option<String>,
}

/// Checks the `format` field.
pub(crate) fn check_format(found: &str, expected: &'static str) -> Result<(), ImportError> {
    if found == expected {
        Ok(())
    } else {
        Err(ImportError::Format {
            expected,
            found: found.to_owned(),
        })
    }
}

/// When a document failed to deserialize: a wrong or missing `format` explains it better than the
/// first missing field does, so report that if the text is at least valid JSON.
pub(crate) fn explain(text: &str, e: &serde_json::Error, expected: &'static str) -> ImportError {
    match serde_json::from_str::<Probe>(text) {
        Ok(Probe { format }) if format.as_deref() != Some(expected) => ImportError::Format {
            expected,
            found: format.unwrap_or_default(),
        },
        _ => error(text, e),
    }
}

/// Deserializes a document whose `format` must be `expected`.
pub(crate) fn parse_doc<T: DeserializeOwned>(
    text: &str,
    expected: &'static str,
) -> Result<T, ImportError> {
    serde_json::from_str(text).map_err(|e| explain(text, &e, expected))
}

/// Every bare `NaN`, `Infinity` and `-Infinity` token outside strings: its byte offset and text.
fn nonfinite_tokens(text: &str) -> Vec<(usize, &'static str)> {
    let b = text.as_bytes();
    let mut found = Vec::new();
    let (mut i, mut in_str) = (0, false);
    while i < b.len() {
        if in_str {
            match b[i] {
                b'\\' => i += 1,
                b'"' => in_str = false,
                _ => {}
            }
            i += 1;
            continue;
        }
        if b[i] == b'"' {
            in_str = true;
            i += 1;
            continue;
        }
        // Compare bytes: `i` may be inside a multi-byte character (outside strings that is
        // invalid JSON, but slicing the `str` there would panic; found by fuzzing).
        let token = ["-Infinity", "Infinity", "NaN"]
            .into_iter()
            .find(|t| b[i..].starts_with(t.as_bytes()));
        match token {
            Some(t) => {
                found.push((i, t));
                i += t.len();
            }
            None => i += 1,
        }
    }
    found
}

/// `text` with every bare `NaN`, `Infinity` and `-Infinity` token outside strings quoted, or `None`
/// if there is none.
pub(crate) fn quote_nonfinite(text: &str) -> Option<String> {
    let tokens = nonfinite_tokens(text);
    if tokens.is_empty() {
        return None;
    }
    let mut out = String::with_capacity(text.len() + 2 * tokens.len());
    let mut copied = 0;
    for (i, t) in tokens {
        out.push_str(&text[copied..i]);
        out.push('"');
        out.push_str(t);
        out.push('"');
        copied = i + t.len();
    }
    out.push_str(&text[copied..]);
    Some(out)
}

/// The error of a document serde_json rejected: [`ImportError::NonFiniteToken`] when the first
/// bare `NaN`/`Infinity` token comes at or before the syntax error (it is what serde_json choked
/// on), else [`ImportError::Json`] with its position.
pub(crate) fn error(text: &str, e: &serde_json::Error) -> ImportError {
    if e.is_syntax()
        && let Some(&(offset, token)) = nonfinite_tokens(text).first()
    {
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
        if (line, column) <= (e.line(), e.column()) {
            return ImportError::NonFiniteToken {
                token: token.to_owned(),
                line,
                column,
            };
        }
    }
    ImportError::json(e)
}

/// Parses a JSON document of any shape (a points file, a sweep file), with [`error`]'s reports:
/// floats correctly rounded, a bare `NaN` or `Infinity` named with its line.
pub fn parse_json<T: DeserializeOwned>(text: &str) -> Result<T, ImportError> {
    serde_json::from_str(text).map_err(|e| error(text, &e))
}

/// A JSON number, or one of the strings `"NaN"`, `"Infinity"`, `"-Infinity"` (what
/// [`quote_nonfinite`] makes of Python's literals), read as the non-finite `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Lenient(pub f64);

impl<'de> Deserialize<'de> for Lenient {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Lenient;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number")
            }
            fn visit_f64<E>(self, x: f64) -> Result<Lenient, E> {
                Ok(Lenient(x))
            }
            fn visit_i64<E>(self, x: i64) -> Result<Lenient, E> {
                Ok(Lenient(x as f64))
            }
            fn visit_u64<E>(self, x: u64) -> Result<Lenient, E> {
                Ok(Lenient(x as f64))
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<Lenient, E> {
                match s {
                    "NaN" => Ok(Lenient(f64::NAN)),
                    "Infinity" => Ok(Lenient(f64::INFINITY)),
                    "-Infinity" => Ok(Lenient(f64::NEG_INFINITY)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(s), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_only_bare_tokens() {
        let t = r#"{"a": [NaN, -Infinity, 1], "NaN": "x NaN \" Infinity"}"#;
        assert_eq!(
            quote_nonfinite(t).unwrap(),
            r#"{"a": ["NaN", "-Infinity", 1], "NaN": "x NaN \" Infinity"}"#
        );
        assert_eq!(quote_nonfinite(r#"{"NaN": 1}"#), None);
    }
}

#[cfg(test)]
mod token_tests {
    use super::*;

    #[test]
    fn a_bare_token_is_named_with_its_line() {
        let t = "{\n  \"a\": [1,\n   NaN]}";
        let e = serde_json::from_str::<serde_json::Value>(t).unwrap_err();
        match error(t, &e) {
            ImportError::NonFiniteToken {
                token,
                line,
                column,
            } => assert_eq!((token.as_str(), line, column), ("NaN", 3, 4)),
            other => panic!("{other}"),
        }
        // A syntax error before the token is reported as itself.
        let t = "{\"a\": [1,, NaN]}";
        let e = serde_json::from_str::<serde_json::Value>(t).unwrap_err();
        assert!(matches!(error(t, &e), ImportError::Json { .. }));
    }
}
