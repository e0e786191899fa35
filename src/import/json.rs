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
        _ => ImportError::json(e),
    }
}

/// Deserializes a document whose `format` must be `expected`.
pub(crate) fn parse_doc<T: DeserializeOwned>(
    text: &str,
    expected: &'static str,
) -> Result<T, ImportError> {
    serde_json::from_str(text).map_err(|e| explain(text, &e, expected))
}

/// `text` with every bare `NaN`, `Infinity` and `-Infinity` token outside strings quoted, or `None`
/// if there is none.
pub(crate) fn quote_nonfinite(text: &str) -> Option<String> {
    let b = text.as_bytes();
    let mut out = String::new();
    let mut copied = 0; // bytes of `text` already in `out`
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
                out.push_str(&text[copied..i]);
                out.push('"');
                out.push_str(t);
                out.push('"');
                i += t.len();
                copied = i;
            }
            None => i += 1,
        }
    }
    if copied == 0 {
        return None;
    }
    out.push_str(&text[copied..]);
    Some(out)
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
