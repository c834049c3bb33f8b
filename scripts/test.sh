#!/usr/bin/env bash
# Runs every test of the project, after installing (once) the tools they need.
# This is the README's test command; .ci/run calls it and nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "tools"
scripts/install-tools.sh test
export CHROMEDRIVER=/usr/bin/chromedriver
# wasm-bindgen's test runner gives a browser test binary 20 s in all (the browser's start
# included) and chromedriver 5 s to start: tight on a fresh or loaded machine, so more here.
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-300}"
export WASM_BINDGEN_TEST_DRIVER_TIMEOUT="${WASM_BINDGEN_TEST_DRIVER_TIMEOUT:-30}"

step "format"
cargo fmt --all -- --check

step "lint, native"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "lint, wasm32"
cargo clippy -p carausius-sim -p carausius-plot -p carausius-session -p carausius-render -p carausius-web \
  --all-targets --target wasm32-unknown-unknown --locked -- -D warnings

step "tests, native (the paper's results, properties, CLI, renderer golden image)"
cargo test --workspace --release --locked

step "Python: the wheel built into target/py-venv, its tests against the CLI (runs, presets, 100 random scenarios, messages, sweeps, a Dask sweep on a two-worker local cluster), the paper's notebook, and its benchmarks against the CLI"
(
  export PATH="$PWD/target/py-venv/bin:$PATH" CARAUSIUS_CLI="$PWD/target/release/carausius"
  pip install -q --disable-pip-version-check --no-build-isolation --no-deps --force-reinstall ./crates/py
  python -m pytest -q crates/py/tests
  python -m pytest -q -s crates/py/tests/bench_python_vs_cli.py
)

step "tests, wasm32 through wasm-pack (the simulation crate's tests in headless Chromium, its digests and run fingerprints equal to the pinned native ones; the session's in node)"
# Every test binary of crates/sim runs in the browser (crates/sim/.cargo/config.toml), those of
# crates/session in node (`--mode no-install`: the tools installed above, nothing downloaded).
wasm-pack test --mode no-install --headless --chrome --chromedriver "$CHROMEDRIVER" crates/sim --locked
wasm-pack test --mode no-install --node crates/session --locked

step "tests, wasm32 in headless Chromium through wasm-pack (the renderer on WebGPU and WebGL2)"
wasm-pack test --mode no-install --headless --chrome --chromedriver "$CHROMEDRIVER" crates/render --locked --test browser

step "fuzz the link decoder: 10^6 inputs from the corpus of real links (build about 2 min, run 1 to 2 min)"
scripts/fuzz.sh 1000000

step "benchmarks build"
cargo bench -p carausius-sim --no-run --locked

step "the page: build dist/ and test it end to end in Chromium (WebGPU and WebGL2)"
scripts/build-page.sh
(cd tests/e2e && npm test)

printf '\nall tests passed\n'
