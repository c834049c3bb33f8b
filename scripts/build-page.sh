#!/usr/bin/env bash
# Builds the page into dist/ with Trunk (offline, tools pinned in Trunk.toml), twice: the
# WebGPU bundle (wgpu's `webgpu` backend only) into dist/, then the WebGL2 bundle into
# dist/webgl/, and writes the WebGL2 bundle's files into the loader's tag of dist/index.html.
# web/loader.js then loads one of the two (WebGPU where the browser gives an adapter).
# Last, the page's JavaScript (wasm-bindgen's glue of each bundle, the loader) is minified with
# terser (pinned in scripts/install-tools.sh): about 3 KB less gzipped per visit. Trunk's own
# minifier cannot parse wasm-bindgen's glue and leaves it as it is.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/.tools/node_modules/.bin:$PATH"

trunk build --release --no-default-features --features webgpu
trunk build --release --no-default-features --features webgl --dist dist/webgl --public-url /webgl/

# The WebGL2 build's own page names its files in the loader's tag; keep only those files.
tag=$(grep -o '<script type="module" src="[^"]*loader.js"[^>]*>' dist/webgl/index.html)
webgl_js=$(sed -E 's/.* data-js="([^"]*)".*/\1/' <<<"$tag")
webgl_wasm=$(sed -E 's/.* data-wasm="([^"]*)".*/\1/' <<<"$tag")
find dist/webgl -mindepth 1 -not -name '*.js' -not -name '*.wasm' -delete
rm -f dist/webgl/loader.js
[ -f "dist${webgl_js}" ] && [ -f "dist${webgl_wasm}" ] || { echo "build-page: WebGL2 bundle missing" >&2; exit 1; }
sed -i "s#\(<script type=\"module\" src=\"[^\"]*loader.js\"\)#\1 data-webgl-js=\"${webgl_js}\" data-webgl-wasm=\"${webgl_wasm}\"#" dist/index.html
grep -q 'data-webgl-wasm=' dist/index.html || { echo "build-page: loader tag not found in dist/index.html" >&2; exit 1; }
# The teacher's guide beside the page, from the control table and the lesson files.
cargo run -q --release --locked -p carausius-session --bin guide > dist/guide.html
# Minified in place: the names stay those Trunk hashed (from the unminified source), and exports
# and import names are kept, so the loader and the tests find the same functions.
for js in dist/*.js dist/webgl/*.js; do
  [ "$(basename "$js")" = sw.js ] && continue
  terser "$js" --module --compress --mangle --output "$js.min" && mv "$js.min" "$js"
done
echo "built dist/: WebGPU $(basename "$(ls dist/*.wasm)"), WebGL2 webgl/$(basename "${webgl_wasm}")"
