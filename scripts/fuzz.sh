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
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
runs=${1:-1000000}
export RUSTC_BOOTSTRAP=1
# A working copy of the corpus: what the fuzzer adds stays out of the repository.
work=target/corpus-link_decode
mkdir -p "$work"
cp corpus/link_decode/link-* "$work"/
cargo fuzz build -O -s none link_decode
start=$(date +%s)
# The fuzzer's own status decides (a crash fails the run); the filter only shortens its output.
set +e
cargo fuzz run -O -s none link_decode "$work" -- \
  -runs="$runs" -max_total_time=1200 -print_final_stats=1 >"$work.log" 2>&1
status=$?
set -e
grep -E "^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb)|DONE|panicked|ERROR|SUMMARY|Test unit written" "$work.log" || true
[ "$status" = 0 ] || echo "the fuzzer found a crash: keep the input in fuzz/regressions/link_decode/ as a test" >&2
echo "fuzzed the link decoder in $(($(date +%s) - start)) s"
exit "$status"
