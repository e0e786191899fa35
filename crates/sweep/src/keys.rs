//! The keys a spec document may hold, checked before it is read: an unknown key is an error that
//! names it and the nearest valid key (`input_shedule` → `input_schedule`), never silently
//! dropped.

use serde_json::Value;

use crate::error::SweepError;

/// The keys of the spec's top level.
pub const TOP: &[&str] = &[
    "parameters",
    "design",
    "t_span",
    "t_eval",
    "n_samples",
    "input_schedule",
    "initial_state",
    "parameter_values",
    "make_consistent",
    "constraint_tolerance",
    "method",
    "rtol",
    "atol",
    "max_steps",
    "metrics",
    "trajectories",
    "lanes",
];

/// The keys of one entry of `parameters`.
pub const RANGE: &[&str] = &["name", "low", "high", "points"];

/// The keys of `input_schedule`.
pub const SCHEDULE: &[&str] = &["type", "breaks", "values"];

/// The keys of `trajectories`.
pub const TRAJECTORIES: &[&str] = &["runs", "every"];

/// The keys of `design`, by its `kind` (every design key when the kind is unknown or missing:
/// the reader names a bad kind itself).
pub fn design_keys(kind: Option<&str>) -> &'static [&'static str] {
    match kind {
        Some("grid") => &["kind", "points"],
        Some("uniform" | "latin_hypercube") => &["kind", "n", "seed"],
        _ => &["kind", "points", "n", "seed"],
    }
}

/// Checks every object of the spec document `doc` for keys the format does not have. Values of
/// the wrong type are left to the reader, which names them.
pub fn check(doc: &Value) -> Result<(), SweepError> {
    let Some(top) = doc.as_object() else {
        return Ok(());
    };
    check_object(doc, "top level", TOP)?;
    if let Some(Value::Array(ranges)) = top.get("parameters") {
        for (i, r) in ranges.iter().enumerate() {
            check_object(r, &format!("parameters[{i}]"), RANGE)?;
        }
    }
    if let Some(d) = top.get("design") {
        let kind = d.get("kind").and_then(Value::as_str);
        check_object(d, "design", design_keys(kind))?;
    }
    if let Some(s) = top.get("input_schedule") {
        check_object(s, "input_schedule", SCHEDULE)?;
    }
    if let Some(t) = top.get("trajectories") {
        check_object(t, "trajectories", TRAJECTORIES)?;
    }
    Ok(())
}

/// The keys of `v` (when an object) against `valid`.
fn check_object(v: &Value, at: &str, valid: &[&str]) -> Result<(), SweepError> {
    let Some(map) = v.as_object() else {
        return Ok(());
    };
    match map.keys().find(|k| !valid.contains(&k.as_str())) {
        Some(key) => Err(SweepError::UnknownKey {
            at: at.into(),
            key: key.clone(),
            nearest: nearest(key, valid.iter().copied()).unwrap_or_default(),
        }),
        None => Ok(()),
    }
}

/// The candidate nearest to `name` by edit distance (the first of equally near ones), if any.
pub fn nearest<'c>(name: &str, candidates: impl IntoIterator<Item = &'c str>) -> Option<String> {
    candidates
        .into_iter()
        .min_by_key(|c| edit_distance(name, c))
        .map(str::to_owned)
}

pub use sinew::names::edit_distance;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distances() {
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("input_shedule", "input_schedule"), 1);
        assert_eq!(edit_distance("rtol", "rtol"), 0);
    }

    #[test]
    fn misspelt_keys_get_the_nearest_valid_key() {
        let doc: Value = serde_json::json!({"input_shedule": {}, "t_span": [0, 1]});
        let e = check(&doc).unwrap_err();
        assert_eq!(
            e.to_string(),
            "spec: top level: unknown key `input_shedule` (did you mean `input_schedule`?)"
        );
        let doc: Value = serde_json::json!({"parameters": [{"name": "k", "lo": 1}]});
        let e = check(&doc).unwrap_err().to_string();
        assert!(e.contains("parameters[0]") && e.contains("`low`"), "{e}");
        // a grid has no `n`: the nearest grid key is named
        let doc: Value = serde_json::json!({"design": {"kind": "grid", "pionts": 3}});
        let e = check(&doc).unwrap_err().to_string();
        assert!(e.contains("design") && e.contains("`points`"), "{e}");
        let doc: Value =
            serde_json::json!({"input_schedule": {"type": "piecewise_constant", "brakes": []}});
        assert!(check(&doc).unwrap_err().to_string().contains("`breaks`"));
    }
}
