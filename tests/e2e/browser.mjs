// Opening the built page in Debian's Chromium for the end-to-end tests: one home for the
// browser's flags, the console watch and the page's test bindings.

import { chromium } from 'playwright-core';

/// Opens `base` in a browser with WebGPU (`webgpu`) or without it (`webgl`, which also asks for
/// WebGL2 with `?renderer=webgl` unless `force` is false), once its 3D view has started.
export async function open(base, backend, query = '', hash = '', { args = [], init = null, viewport = { width: 1280, height: 1000 }, force = true } = {}) {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: [
      '--no-sandbox', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', '--disable-quic',
      // WebGPU, and (with ANGLE on SwiftShader's Vulkan) a compositor that shows WebGPU
      // canvases in screenshots; without these flags headless Chromium leaves them blank.
      ...(backend === 'webgpu'
        ? ['--enable-unsafe-webgpu', '--use-angle=vulkan', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--enable-unsafe-swiftshader']
        : []),
      ...args,
    ],
  });
  const page = await browser.newPage({ viewport });
  if (init) await page.addInitScript(init);
  const errors = [], downloads = [];
  page.on('request', (r) => downloads.push(new URL(r.url()).pathname));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  const q = [backend === 'webgl' && force ? 'renderer=webgl' : '', query].filter(Boolean).join('&');
  await page.goto(base + (q ? `?${q}` : '') + hash);
  await page.waitForFunction(() => {
    const r = document.getElementById('renderer')?.textContent ?? '';
    return !r.includes('starting') && !document.getElementById('loading');
  }, null, { timeout: 30000 });
  const state = () => page.evaluate(() => window.wasmBindings.carausius_state());
  const at = (what) => page.evaluate((w) => window.wasmBindings.carausius_screen_position(w), what);
  const forward = (s) => page.evaluate((x) => window.wasmBindings.carausius_fast_forward(x), s);
  return { browser, page, errors, state, at, forward, downloads };
}

/// The points [x, y] of an SVG path written as `M x,y L x,y …`.
export const points = (d) => d.split(/[ML]/).filter(Boolean).map((p) => p.split(',').map(Number));
