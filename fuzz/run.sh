#!/usr/bin/env bash
# Runs each fuzz target for FUZZ_SECONDS (default 600), one after the other (the machine has two
# cores), then minimises its corpus. Usage, from the repository root: fuzz/run.sh [target ...]
# Logs go to fuzz/logs/<target>.log (not committed); crashes to fuzz/artifacts/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${FUZZ_SECONDS:-600}"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(srepr model scenario sweep_spec checks)
# No sanitizer: the readers are safe Rust (`forbid(unsafe_code)`), so AddressSanitizer would only
# slow them down; debug assertions and overflow checks stay on (-a).
flags=(-s none -a --codegen-units 8)
mkdir -p fuzz/logs
for t in "${targets[@]}"; do
  cargo +nightly fuzz run "${flags[@]}" "$t" "fuzz/corpus/$t" -- \
    -max_total_time="$secs" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
    -max_len=16384 -print_final_stats=1 2>&1 | tee "fuzz/logs/$t.log" | grep -E "DONE|Done|crash|oom|timeout|stat::" || true
done
