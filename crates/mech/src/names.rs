//! SymPy's name-list syntax for `symbols` and `dynamicsymbols`: `"q1, q2 q3"`, ranges `"u1:4"`.

/// Splits a SymPy-style list of names: separated by commas and/or whitespace, where a name of the form
/// `prefix{a}:{b}` (integers `a < b`, `a` optional and 0 by default) expands to `prefix{a} .. prefix{b-1}`,
/// as `sympy.symbols('q1:4')` gives `q1, q2, q3`.
///
/// ```
/// use sinew_mech::parse_names;
/// assert_eq!(parse_names("q1:4, u"), ["q1", "q2", "q3", "u"]);
/// assert_eq!(parse_names("m:2 l"), ["m0", "m1", "l"]);
/// assert_eq!(parse_names("N, A"), ["N", "A"]);
/// ```
pub fn parse_names(names: &str) -> Vec<String> {
    let mut out = Vec::new();
    for token in names.split(|c: char| c == ',' || c.is_whitespace()) {
        if token.is_empty() {
            continue;
        }
        match expand_range(token) {
            Some(list) => out.extend(list),
            None => out.push(token.to_owned()),
        }
    }
    out
}

/// `q1:4` → `[q1, q2, q3]`; `None` if `token` is not a range.
fn expand_range(token: &str) -> Option<Vec<String>> {
    let (left, right) = token.split_once(':')?;
    let end: u64 = right.parse().ok()?;
    let digits = left.len() - left.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (prefix, start) = left.split_at(left.len() - digits);
    let start: u64 = if start.is_empty() {
        0
    } else {
        start.parse().ok()?
    };
    if prefix.is_empty() || start >= end {
        return None;
    }
    Some((start..end).map(|i| format!("{prefix}{i}")).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_separators() {
        assert_eq!(parse_names("q1:6"), ["q1", "q2", "q3", "q4", "q5"]);
        assert_eq!(parse_names("a,b  c"), ["a", "b", "c"]);
        assert_eq!(parse_names("x:0"), ["x:0"]);
        assert!(parse_names("  ").is_empty());
    }
}
