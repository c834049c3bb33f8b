#!/usr/bin/env bash
# Fuzzes the link decoder with cargo-fuzz (libFuzzer) for RUNS inputs (default 1,000,000),
# starting from the corpus of real links (fuzz/corpus/link_decode). A crash stops it with the
# input in fuzz/artifacts/link_decode/; keep it in fuzz/regressions/link_decode/, where
# `cargo test -p carausius-sim --test fuzz_regressions` replays every file.
#
#   scripts/fuzz.sh [RUNS]
#
# Toolchain: cargo-fuzz needs unstable compiler flags (-Z…, sanitizer coverage). The project
# pins stable Rust 1.95.0 (rust-toolchain.toml) and CI must not depend on downloading a second
# toolchain, so the pinned compiler is told to accept them with RUSTC_BOOTSTRAP=1: the same
# compiler that builds the model, nothing fetched.
# Build: `-O`, optimised without debug assertions (cargo-fuzz's default keeps them, and they
# cost about a sixth of the run); integer overflow still panics (fuzz/Cargo.toml).
# Sanitizer: none. The decoder is safe Rust (`unsafe_code` is forbidden in the workspace), so
# AddressSanitizer would find nothing a panic does not, at several times the cost per input.
# Comparisons: not traced (`--no-trace-compares`). Tracing them lets libFuzzer guess the
# constants an input is compared with; the corpus of real links already holds every key and
# form, and the tracing cost a quarter of the CPU time per input (BENCHMARKS.md).
# Corpus: each run starts afresh from the real links (a working copy, so what the fuzzer adds
# stays out of the repository and a later run is not slowed by what an earlier one grew).
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
runs=${1:-1000000}
export RUSTC_BOOTSTRAP=1
work=target/corpus-link_decode
rm -rf "$work"
mkdir -p "$work"
cp corpus/link_decode/link-* "$work"/
cargo fuzz build -O -s none --no-trace-compares link_decode
start=$(date +%s)
# The fuzzer's own status decides (a crash fails the run); the filter only shortens its output.
set +e
# The fuzzer's CPU time too: on a shared machine the wall time says more about the others.
TIMEFORMAT="%U %S"
{ time cargo fuzz run -O -s none --no-trace-compares link_decode "$work" -- \
  -runs="$runs" -max_total_time=1200 -print_final_stats=1 >"$work.log" 2>&1; } 2>"$work.time"
status=$?
set -e
grep -E "^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb)|DONE|panicked|ERROR|SUMMARY|Test unit written" "$work.log" || true
[ "$status" = 0 ] || echo "the fuzzer found a crash: keep the input in fuzz/regressions/link_decode/ as a test" >&2
cpu=$(awk '{ printf "%.1f", $1 + $2 }' "$work.time")
echo "fuzzed the link decoder in $(($(date +%s) - start)) s (CPU $cpu s)"
exit "$status"
