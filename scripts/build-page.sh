#!/usr/bin/env bash
# Builds the page into dist/ with Trunk (offline, tools pinned in Trunk.toml).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/.tools/node_modules/.bin:$PATH"
trunk build --release
