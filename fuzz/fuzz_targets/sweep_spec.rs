//! The sweep spec reader of the `sinew-sweep` crate on arbitrary text (key check, then the typed
//! reader), then the design's run list for specs that ask for few runs.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew_sweep::{Design, Spec, design_points};

/// The run list is materialised (`n` vectors), so specs asking for more runs than this are only
/// parsed: a spec within the sweep's documented limits (`MAX_RUNS` = 10⁷ runs, `MAX_VALUES` =
/// 5·10⁷ values) may still legitimately need a few hundred megabytes per fuzz input.
const MAX_FUZZ_RUNS: usize = 10_000;

fn runs(spec: &Spec) -> usize {
    match &spec.design {
        Design::Uniform { n, .. } | Design::LatinHypercube { n, .. } => *n,
        Design::Grid { points } => spec.parameters.iter().fold(1usize, |acc, r| {
            acc.saturating_mul(r.points.or(*points).unwrap_or(1).max(1))
        }),
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = sinew_sweep::parse_runs(text, 1000);
    let Ok(spec) = Spec::parse(text) else {
        return;
    };
    let _ = spec.method();
    if runs(&spec) <= MAX_FUZZ_RUNS {
        let _ = design_points(&spec);
    }
});
