#!/usr/bin/env bash
# Builds the page and serves it on http://127.0.0.1:8080/ (any static file server would do:
# dist/ is self-contained). Installs, once, what the build needs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-tools.sh serve
scripts/build-page.sh
port="${PORT:-8080}"
echo "serving dist/ on http://127.0.0.1:$port/  (Ctrl-C to stop)"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory dist
