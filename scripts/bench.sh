#!/usr/bin/env bash
# Measures every figure of BENCHMARKS.md on this machine:
#   the native time step (divan), a sweep of 1,000 runs × 30 s, and the page's figures
#   (size, first insect frame, frame time, heap, the time step in WebAssembly in Chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-tools.sh test >/dev/null

echo "== native time step (divan)"
cargo bench -q -p carausius-sim --bench step 2>/dev/null | grep -vE "^(Timer precision|$)"

echo "== sweep: 1,000 runs × 30 s on $(nproc) cores"
cargo build -q --release -p carausius-cli
/usr/bin/time -f "wall %e s, max resident %M KB" target/release/carausius sweep \
  --speeds 10:100:100 --vary seed:0:10 --duration 30 --out target/sweep-1000.csv
/usr/bin/time -f "wall %e s, max resident %M KB (100 runs, for linearity)" target/release/carausius sweep \
  --speeds 10:100:10 --vary seed:0:10 --duration 30 --out target/sweep-100.csv

echo "== the page (Chromium; WebGPU and WebGL2)"
scripts/build-page.sh >/dev/null 2>&1
(cd tests/e2e && node --test --test-name-pattern='figures' page.test.mjs >/dev/null 2>&1 || true)
cat tests/e2e/artifacts/figures.json
