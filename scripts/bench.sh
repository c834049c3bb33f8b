#!/usr/bin/env bash
# Measures every figure of BENCHMARKS.md on this machine:
#   the native time step (divan), a sweep of 1,000 runs × 30 s, long runs (time and memory),
#   the fuzzer's speed, and the page's figures (the bytes a WebGPU and a WebGL2 visit download,
#   first insect frame, frame time, heap, the time step in WebAssembly in Chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-tools.sh test >/dev/null

echo "== native time step (divan)"
divan=$(cargo bench -q -p carausius-sim --bench step 2>/dev/null | grep -vE "^(Timer precision|$)")
echo "$divan"

echo "== the time step natively and in WebAssembly (node), one run"
scripts/bench-step.sh

echo "== sweep: 1,000 runs × 30 s on $(nproc) cores (the CLI of the dist profile, as for long runs)"
cargo build -q --profile dist -p carausius-cli
/usr/bin/time -f "wall %e s, max resident %M KB" target/dist/carausius sweep \
  --speeds 10:100:100 --vary seed:0:10 --duration 30 --out target/sweep-1000.csv
/usr/bin/time -f "wall %e s, max resident %M KB (100 runs, for linearity)" target/dist/carausius sweep \
  --speeds 10:100:10 --vary seed:0:10 --duration 30 --out target/sweep-100.csv

echo "== long runs, whole process: 600 s and 3600 s walked, without and with the full CSV (0.01 s)"
# A virtual machine's speed moves from minute to minute, so each run without CSV is timed ten
# times and the fastest and the median of its wall times are given, with real time's multiple.
for d in 600 3600; do
  for _ in $(seq 10); do
    /usr/bin/time -f "%e %M" target/dist/carausius run --duration "$d" 2>&1 >/dev/null | tail -1
  done | sort -n | awk -v d="$d" '{ t[NR] = $1; if ($2 > m) m = $2 }
    END { printf "run %d s, no CSV, 10 runs: fastest %.2f s (%.0f x), median %.2f s (%.0f x), max resident %d KB\n",
      d, t[1], d / t[1], (t[5] + t[6]) / 2, 2 * d / (t[5] + t[6]), m }'
done
for d in 600 3600; do
  /usr/bin/time -f "run ${d} s, CSV: wall %e s, user %U s, max resident %M KB" \
    target/dist/carausius run --duration "$d" --csv target/run-"$d".csv --sample 0.01 2>&1 | tail -1
  rm -f target/run-"$d".csv
done

echo "== the link decoder fuzzed (inputs per second)"
scripts/fuzz.sh 200000 2>&1 | grep -E "exec_per_sec|executed_units|fuzzed"

echo "== the page (Chromium; WebGPU and WebGL2)"
scripts/build-page.sh >/dev/null 2>&1
(cd tests/e2e && node --test --test-name-pattern='figures' page.test.mjs >/dev/null 2>&1 || true)
cat tests/e2e/artifacts/figures.json
echo
echo "== the time step, native (carausius bench-step) and in WebAssembly in Chromium, same run"
node -e '
  const f = JSON.parse(require("fs").readFileSync("tests/e2e/artifacts/figures.json"));
  for (const b of ["webgpu", "webgl"]) if (f[b]?.wasm_step_ns)
    console.log(`${b}: native ${f[b].native_step_ns} ns, Chromium ${f[b].wasm_step_ns} ns: ${f[b].wasm_step_ratio} x (fastest of the rounds; medians ${f[b].native_step_median_ns} and ${f[b].wasm_step_median_ns} ns)`);
'
