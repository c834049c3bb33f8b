#!/usr/bin/env bash
# Installs, once, every tool the tests and the demo need, checking the version already there.
#   scripts/install-tools.sh test     tools for the test suite (wasm target, wasm-bindgen)
#   scripts/install-tools.sh browser  adds Debian chromium, chromium-driver and lavapipe
#   scripts/install-tools.sh serve    adds trunk, for building and serving the page
#   scripts/install-tools.sh all      everything
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-test}

WASM_BINDGEN_VERSION=0.2.130
TRUNK_VERSION=0.21.14

say() { printf '[install-tools] %s\n' "$*"; }

rustup show active-toolchain >/dev/null 2>&1 || rustup toolchain install
rustup target list --installed | grep -q wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown

# The crate's own lock file first; where the registry here lacks a locked version, the newest
# compatible versions instead (the tool's own version stays pinned).
cargo_install() {
  cargo install "$1" --version "$2" --locked || cargo install "$1" --version "$2"
}

have_version() { # command, expected version substring
  command -v "$1" >/dev/null 2>&1 && "$1" --version 2>/dev/null | grep -q "$2"
}

if ! have_version wasm-bindgen-test-runner "$WASM_BINDGEN_VERSION"; then
  say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (about 6 minutes)"
  cargo_install wasm-bindgen-cli "$WASM_BINDGEN_VERSION"
fi

# Debian packages: only what the chosen stage uses.
apt_packages=()
case "$what" in
  browser|all) apt_packages+=(chromium chromium-driver mesa-vulkan-drivers) ;;
esac
apt_need=()
for pkg in "${apt_packages[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || apt_need+=("$pkg")
done
if [ ${#apt_need[@]} -gt 0 ]; then
  say "installing Debian packages: ${apt_need[*]}"
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${apt_need[@]}"
fi

if [ "$what" = serve ] || [ "$what" = all ]; then
  if ! have_version trunk "$TRUNK_VERSION"; then
    say "installing trunk $TRUNK_VERSION (about 15 minutes)"
    cargo_install trunk "$TRUNK_VERSION"
  fi
fi

if [ -f tests/e2e/package.json ] && [ ! -d tests/e2e/node_modules ]; then
  say "installing end-to-end test packages"
  (cd tests/e2e && npm ci --no-audit --no-fund)
fi
say "tools ready"
