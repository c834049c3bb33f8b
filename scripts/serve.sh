#!/usr/bin/env bash
# Builds and serves the demo page on 127.0.0.1. The page is not built yet: until it is, this
# says so and points to the command line, which draws every figure the page will show.
set -euo pipefail
cd "$(dirname "$0")/.."
cat <<'MSG'
The browser page is not built yet.

Meanwhile the same model runs from the command line, and draws the paper's figures:
  cargo run --release -p carausius-cli -- run --speed 100 --duration 3 --svg-dir figs/
MSG
exit 1
