//! The CSV of a sweep: `run,status,message,<swept names>,<metrics>,nfev,naccept,nreject`, one
//! row per run, floats in shortest round-trip form; and the reader of such files (to merge shards
//! or resume an interrupted sweep).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::error::SweepError;
use crate::plan::Plan;
use crate::row::Row;

/// The CSV header: `run,status,message,<params>,<metrics>,nfev,naccept,nreject`.
pub fn header(plan: &Plan) -> String {
    let mut cols = vec!["run".to_string(), "status".into(), "message".into()];
    cols.extend(plan.parameter_names.iter().map(|n| quote(n)));
    cols.extend(plan.metric_names.iter().map(|n| quote(n)));
    cols.extend(["nfev".into(), "naccept".into(), "nreject".into()]);
    cols.join(",")
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One CSV line (no newline) for `row`; floats in shortest round-trip form.
pub fn format_row(row: &Row, n_metrics: usize) -> String {
    let mut s = String::new();
    let (status, msg) = match &row.failure {
        None => ("ok", String::new()),
        Some(m) => ("failed", quote(m)),
    };
    let _ = write!(s, "{},{status},{msg}", row.run);
    for v in &row.params {
        let _ = write!(s, ",{v:?}");
    }
    for k in 0..n_metrics {
        match row.metrics.get(k) {
            Some(v) => {
                let _ = write!(s, ",{v:?}");
            }
            None => s.push(','),
        }
    }
    for v in row.stats {
        let _ = write!(s, ",{v}");
    }
    s
}

/// The whole CSV document for `rows`.
pub fn to_csv(plan: &Plan, rows: &[Row]) -> String {
    let mut out = header(plan);
    out.push('\n');
    for r in rows {
        out.push_str(&format_row(r, plan.metric_names.len()));
        out.push('\n');
    }
    out
}

/// Splits one CSV line into fields (RFC 4180 quoting, no embedded newlines).
pub fn split_csv(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        let cur = fields.last_mut().expect("never empty");
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            _ => cur.push(c),
        }
    }
    fields
}

/// The rows of a sweep CSV by run index, each line as written (no newline), after checking its
/// header (`expect_header`, when given, must match exactly). `file` names the file in errors.
pub fn read_rows(
    file: &str,
    text: &str,
    expect_header: Option<&str>,
) -> Result<(String, BTreeMap<usize, String>), SweepError> {
    let err = |message: String| SweepError::Csv {
        file: file.into(),
        message,
    };
    let mut lines = text.lines();
    let header = lines
        .next()
        .ok_or_else(|| err("empty file (no header)".into()))?;
    if !header.starts_with("run,status,message") {
        return Err(err(
            "not a sweep CSV (header does not start with run,status,message)".into(),
        ));
    }
    if let Some(h) = expect_header
        && h != header
    {
        return Err(err(format!(
            "header `{header}` is not this sweep's `{h}` (another spec?)"
        )));
    }
    let mut rows = BTreeMap::new();
    for (ln, line) in lines.enumerate() {
        if line.is_empty() {
            continue;
        }
        let first = split_csv(line).into_iter().next().unwrap_or_default();
        let run: usize = first.parse().map_err(|_| {
            err(format!(
                "line {}: run index `{first}` is not a number",
                ln + 2
            ))
        })?;
        if rows.insert(run, line.to_string()).is_some() {
            return Err(err(format!("line {}: run {run} is duplicated", ln + 2)));
        }
    }
    Ok((header.to_string(), rows))
}
