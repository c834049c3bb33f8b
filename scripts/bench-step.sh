#!/usr/bin/env bash
# The model's time step natively and in WebAssembly, measured in one run and printed side by
# side: divan natively, wasm-bindgen-test's benchmark runner in node for WebAssembly (both the
# walk at 40 mm/s on flat ground of `crates/sim/benches/step.rs`). The page's own figure, in
# Chromium, is `wasm_step_ns` of the figures test (scripts/bench.sh).
#
#   scripts/bench-step.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# "670.7 ns" or "1.64 µs" → nanoseconds.
ns() { awk '{ v = $1; if ($2 == "µs" || $2 == "us") v *= 1000; printf "%.0f", v }'; }
native=$(cargo bench -q -p carausius-sim --bench step -- step_flat 2>/dev/null |
  grep -E "├─ 40 " | awk -F'│' '{print $4}' | xargs | ns)
wasm=$(cargo bench -q -p carausius-sim --bench step --target wasm32-unknown-unknown 2>/dev/null |
  sed 's/\x1b\[[0-9;]*m//g' | grep -E "step_flat 40 +time:" | sed -E 's/.*\[[^ ]+ [^ ]+ ([^ ]+ [^ ]+) .*/\1/' | ns)
awk -v n="$native" -v w="$wasm" 'BEGIN {
  printf "time step, 40 mm/s flat: native %d ns, WebAssembly (node) %d ns: %.2f x native\n", n, w, w / n }'
