#!/usr/bin/env bash
# Installs, once, every tool the tests and the demo need, checking the version already there.
#   scripts/install-tools.sh test   everything the tests need: the wasm32 target, wasm-bindgen's
#                                   CLI, trunk, binaryen's wasm-opt and terser (to build the
#                                   page), Debian's chromium, chromium-driver and lavapipe, the
#                                   end-to-end tests' npm packages, wasm-pack (the wasm tests in
#                                   node and headless Chromium) and cargo-fuzz (the link
#                                   decoder's fuzzer, scripts/fuzz.sh), and a Python virtual
#                                   environment, target/py-venv, with the Python tests' pinned
#                                   packages (crates/py/requirements-test.txt: maturin, NumPy,
#                                   pandas, Dask, matplotlib, nbclient, pytest)
#   scripts/install-tools.sh serve  what building and serving the page needs
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-test}

WASM_BINDGEN_VERSION=0.2.130
TRUNK_VERSION=0.21.14
BINARYEN_VERSION=132
TERSER_VERSION=5.51.4
WASM_PACK_VERSION=0.15.1
CARGO_FUZZ_VERSION=0.13.2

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

# wasm-pack runs the wasm tests (scripts/test.sh); it finds the wasm-bindgen-test-runner above and
# Debian's chromedriver on PATH, so it downloads nothing.
if [ "$what" = test ] && ! have_version wasm-pack "$WASM_PACK_VERSION"; then
  say "installing wasm-pack $WASM_PACK_VERSION (about 10 minutes)"
  cargo_install wasm-pack "$WASM_PACK_VERSION"
fi

if [ "$what" = test ] && ! cargo fuzz --version 2>/dev/null | grep -q "$CARGO_FUZZ_VERSION"; then
  say "installing cargo-fuzz $CARGO_FUZZ_VERSION (about 3 minutes)"
  cargo_install cargo-fuzz "$CARGO_FUZZ_VERSION"
fi

# Debian packages: only what the chosen stage uses.
apt_packages=()
case "$what" in
  test) apt_packages+=(chromium chromium-driver mesa-vulkan-drivers) ;;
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

if ! have_version trunk "$TRUNK_VERSION"; then
  say "installing trunk $TRUNK_VERSION (3 to 15 minutes)"
  cargo_install trunk "$TRUNK_VERSION"
fi

# wasm-opt from npm's binaryen, into .tools/ (Debian's binaryen 108 breaks wgpu-sized output).
if ! [ -x .tools/node_modules/.bin/wasm-opt ] || ! .tools/node_modules/.bin/wasm-opt --version | grep -q "version_$BINARYEN_VERSION"; then
  say "installing binaryen $BINARYEN_VERSION (wasm-opt) into .tools/"
  mkdir -p .tools
  npm install --no-audit --no-fund --prefix .tools "binaryen@$BINARYEN_VERSION"
fi

# terser, into .tools/: scripts/build-page.sh minifies the page's JavaScript with it.
if ! [ -x .tools/node_modules/.bin/terser ] || ! .tools/node_modules/.bin/terser --version | grep -q "terser $TERSER_VERSION"; then
  say "installing terser $TERSER_VERSION into .tools/"
  mkdir -p .tools
  npm install --no-audit --no-fund --save-exact --prefix .tools "terser@$TERSER_VERSION"
fi

# Again whenever the lock file is newer than what npm last installed.
if [ "$what" = test ] && { [ ! -f tests/e2e/node_modules/.package-lock.json ] ||
  [ tests/e2e/package-lock.json -nt tests/e2e/node_modules/.package-lock.json ]; }; then
  say "installing end-to-end test packages"
  (cd tests/e2e && npm ci --no-audit --no-fund)
fi
# The Python tests' virtual environment; pip leaves the pinned packages already there alone.
if [ "$what" = test ]; then
  [ -x target/py-venv/bin/python ] || python3 -m venv target/py-venv
  # pip installs what is missing or of another version, and leaves the rest alone (about
  # 20 s when all is there, a minute on a fresh machine).
  say "the Python tests' packages in target/py-venv"
  target/py-venv/bin/pip install -q --disable-pip-version-check -r crates/py/requirements-test.txt
fi
say "tools ready"
