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

// How long the loader waits for the adapter, ms. When it does not answer (another tab may hold
// it), the WebGPU bundle is loaded anyway: the browser has WebGPU, and the page itself then says
// plainly that the 3D view did not start, while its plots and controls work.
const ADAPTER_WAIT_MS = 3000;

async function webgpuAdapter() {
  if (new URLSearchParams(location.search).get('renderer') === 'webgl' || !navigator.gpu) return false;
  try {
    const late = new Promise((resolve) => setTimeout(() => resolve('late'), ADAPTER_WAIT_MS));
    const adapter = await Promise.race([navigator.gpu.requestAdapter(), late]);
    return adapter === 'late' || adapter !== null;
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
