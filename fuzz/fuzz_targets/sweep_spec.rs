//! The sweep spec reader of `examples/sweep/core.rs` (compiled in unchanged by `#[path]`) on
//! arbitrary text, then the design's run list for specs that ask for few runs.
#![no_main]

#[allow(dead_code, missing_docs)]
#[path = "../../examples/sweep/core.rs"]
mod core;

use libfuzzer_sys::fuzz_target;

/// The run list is materialised (`n` vectors), so specs asking for more runs than this are only
/// parsed: a spec within the sweep's documented limits (`MAX_RUNS` = 10⁷ runs, `MAX_VALUES` =
/// 5·10⁷ values) may still legitimately need a few hundred megabytes per fuzz input.
const MAX_FUZZ_RUNS: usize = 10_000;

fn runs(spec: &core::Spec) -> usize {
    match &spec.design {
        core::Design::Uniform { n, .. } | core::Design::LatinHypercube { n, .. } => *n,
        core::Design::Grid { points } => spec.parameters.iter().fold(1usize, |acc, r| {
            acc.saturating_mul(r.points.or(*points).unwrap_or(1).max(1))
        }),
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(spec) = core::Spec::parse(text) else {
        return;
    };
    let _ = spec.method();
    if runs(&spec) <= MAX_FUZZ_RUNS {
        let _ = core::design_points(&spec);
    }
});
