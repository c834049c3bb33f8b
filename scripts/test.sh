#!/usr/bin/env bash
# Runs every test of the project, after installing (once) the tools they need.
# This is the README's test command; .ci/run calls it and nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "tools"
scripts/install-tools.sh test

step "format"
cargo fmt --all -- --check

step "lint, native"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "lint, wasm32"
cargo clippy -p carausius-sim -p carausius-plot --all-targets --target wasm32-unknown-unknown --locked -- -D warnings

step "tests, native (the paper's results, properties, CLI)"
cargo test --workspace --release --locked

step "tests, wasm32 (the simulation crate's tests in WebAssembly, digests equal to native)"
cargo test -p carausius-sim --target wasm32-unknown-unknown --locked

step "benchmarks build"
cargo bench --workspace --no-run --locked

printf '\nall tests passed\n'
