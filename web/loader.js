// Loads the page's WebAssembly: the WebGPU bundle where the browser gives a WebGPU adapter, the
// WebGL2 bundle otherwise, or always with `?renderer=webgl`. Both bundles are the same page
// (same model, same controls, same fingerprints); they differ only in the 3D view's backend, so
// a WebGPU visitor does not download the WebGL2 translation it would never use.
//
// scripts/build-page.sh builds both and writes their files into this script's tag:
// data-js / data-wasm (WebGPU) and data-webgl-js / data-webgl-wasm. A single Trunk build (e.g.
// `trunk serve`, default features: both backends in one bundle) has only the first pair, which
// then serves either way.

const tag = document.querySelector('script[data-js][src$="loader.js"]');

async function webgpuAdapter() {
  if (new URLSearchParams(location.search).get('renderer') === 'webgl' || !navigator.gpu) return false;
  try {
    return (await navigator.gpu.requestAdapter()) !== null;
  } catch {
    return false;
  }
}

const webgpu = await webgpuAdapter();
const { js, wasm } = webgpu
  ? { js: tag.dataset.js, wasm: tag.dataset.wasm }
  : { js: tag.dataset.webglJs ?? tag.dataset.js, wasm: tag.dataset.webglWasm ?? tag.dataset.wasm };
const bindings = await import(js);
await bindings.default({ module_or_path: wasm });
window.wasmBindings = bindings;
dispatchEvent(new CustomEvent('TrunkApplicationStarted', { detail: { bundle: webgpu ? 'webgpu' : 'webgl' } }));
