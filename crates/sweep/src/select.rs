//! Run selections as people write them: `0-99,150,200-209` (inclusive ranges), parsed and
//! printed, to rerun the runs a merge reported missing.

use crate::error::SweepError;

/// A [`SweepError::Runs`].
fn bad_selection(message: String) -> SweepError {
    SweepError::Runs { message }
}

/// The runs of `text`, a comma-separated list of indices and inclusive ranges `a-b`, sorted and
/// without duplicates; each must be below `n_runs`.
pub fn parse_runs(text: &str, n_runs: usize) -> Result<Vec<usize>, SweepError> {
    let mut runs = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let bad = || {
            bad_selection(format!(
                "`{part}`: expected a run index or a range like 10-19"
            ))
        };
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            ),
            None => {
                let a: usize = part.parse().map_err(|_| bad())?;
                (a, a)
            }
        };
        if a > b {
            return Err(bad_selection(format!("`{part}`: {a} is above {b}")));
        }
        if b >= n_runs {
            return Err(bad_selection(format!(
                "`{part}`: run {b} does not exist ({n_runs} runs)"
            )));
        }
        runs.extend(a..=b);
    }
    if runs.is_empty() {
        return Err(bad_selection(format!("`{text}` selects no run")));
    }
    runs.sort_unstable();
    runs.dedup();
    Ok(runs)
}

/// `runs` (sorted) as the list [`parse_runs`] reads: consecutive indices as ranges
/// (`4, 9, 14-19`).
pub fn ranges(runs: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut k = 0;
    while k < runs.len() {
        let mut e = k;
        while e + 1 < runs.len() && runs[e + 1] == runs[e] + 1 {
            e += 1;
        }
        parts.push(if e == k {
            runs[k].to_string()
        } else {
            format!("{}-{}", runs[k], runs[e])
        });
        k = e + 1;
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selections_round_trip_through_ranges() {
        let runs = parse_runs("14-19, 4,9,4", 25).unwrap();
        assert_eq!(runs, [4, 9, 14, 15, 16, 17, 18, 19]);
        assert_eq!(ranges(&runs), "4, 9, 14-19");
        assert_eq!(
            parse_runs(&ranges(&runs).replace(' ', ""), 25).unwrap(),
            runs
        );
        let e = parse_runs("3-30", 25).unwrap_err().to_string();
        assert_eq!(e, "run selection: `3-30`: run 30 does not exist (25 runs)");
        assert!(parse_runs("a", 25).unwrap_err().to_string().contains("`a`"));
        assert!(parse_runs("5-2", 25).is_err());
        assert!(parse_runs("", 25).is_err());
    }
}
