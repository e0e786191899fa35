//! Names: finding a state, input, parameter, output or key by name, and the nearest valid name to
//! suggest when a name is misspelt.
//!
//! ```
//! use sinew::names::nearest;
//! let keys = ["t_span", "t_eval", "initial_state", "parameter_values", "input_schedule"];
//! assert_eq!(nearest("input_shedule", keys), Some("input_schedule"));
//! assert_eq!(nearest("F_M_max_biceps", ["F_M_max_triceps", "F_M_max_biceps"]), Some("F_M_max_biceps"));
//! assert_eq!(nearest("zzz", keys), None);
//! ```

/// Optimal string alignment distance (Levenshtein with adjacent transpositions), on characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for (j, v) in d.iter_mut().take(w).enumerate() {
        *v = j;
    }
    for i in 1..=a.len() {
        d[i * w] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[(i - 1) * w + j] + 1)
                .min(d[i * w + j - 1] + 1)
                .min(d[(i - 1) * w + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[(i - 2) * w + j - 2] + 1);
            }
            d[i * w + j] = v;
        }
    }
    d[a.len() * w + b.len()]
}

/// The candidate closest to `name`, if one is close enough to be what was meant: an edit distance
/// of at most a third of the longer name (at least 1, at most 4), or equal ignoring ASCII case.
/// Ties go to the first candidate.
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        let d = if c.eq_ignore_ascii_case(name) {
            0
        } else {
            edit_distance(name, c)
        };
        let limit = (name.chars().count().max(c.chars().count()) / 3).clamp(1, 4);
        if d <= limit && best.is_none_or(|(b, _)| d < b) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `" (did you mean `x`?)"` for a suggestion, empty without one: the tail of every "unknown name"
/// message.
pub fn did_you_mean(suggestion: Option<&str>) -> String {
    suggestion.map_or_else(String::new, |s| format!(" (did you mean `{s}`?)"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("ab", "ba"), 1);
        assert_eq!(edit_distance("q1", "q1"), 0);
    }

    #[test]
    fn suggestions() {
        let states = ["q1", "q2", "u1", "a_biceps"];
        assert_eq!(nearest("q3", states), Some("q1"));
        assert_eq!(nearest("A_BICEPS", states), Some("a_biceps"));
        assert_eq!(nearest("a_bicep", states), Some("a_biceps"));
        assert_eq!(nearest("lever_angle", states), None);
    }
}
