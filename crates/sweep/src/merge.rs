//! Merging shard CSVs into one: the same header everywhere, every run index exactly once, and
//! every missing run reported (as ranges), not just the first.

use std::collections::BTreeMap;

use crate::csv::read_rows;
use crate::error::SweepError;
use crate::select::ranges;

/// Merges shard CSVs (`(file name, contents)`): same header everywhere, every run index exactly
/// once, indices `0..N` with none missing (`expect`: the total N when known, else the largest
/// index plus one). Returns the merged document in run order.
pub fn merge(shards: &[(String, String)], expect: Option<usize>) -> Result<String, SweepError> {
    let mut header: Option<(String, &str)> = None;
    let mut rows: BTreeMap<usize, (String, &str)> = BTreeMap::new();
    for (file, text) in shards {
        let (h, lines) = read_rows(file, text, header.as_ref().map(|(h, _)| h.as_str()))?;
        if header.is_none() {
            header = Some((h, file));
        }
        for (run, line) in lines {
            if let Some((_, prev)) = rows.insert(run, (line, file)) {
                return Err(SweepError::Csv {
                    file: file.clone(),
                    message: format!("run {run} is duplicated (also in {prev})"),
                });
            }
        }
    }
    let (h, _) = header.ok_or_else(|| SweepError::Csv {
        file: "shards".into(),
        message: "no shard files given".into(),
    })?;
    let total = expect.unwrap_or_else(|| rows.keys().next_back().map_or(0, |&m| m + 1));
    let missing: Vec<usize> = (0..total).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(SweepError::MissingRuns {
            count: missing.len(),
            total,
            runs: ranges(&missing),
        });
    }
    if let Some(&extra) = rows.keys().find(|&&i| i >= total) {
        return Err(SweepError::Csv {
            file: "shards".into(),
            message: format!("run {extra} is beyond the expected {total} runs"),
        });
    }
    let mut out = h;
    out.push('\n');
    for (line, _) in rows.values() {
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}
