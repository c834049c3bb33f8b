// Opening the built page in Debian's Chromium for the end-to-end tests: one home for the
// browser's flags, the slow-machine mode, the console watch and the page's test bindings.
//
// Slow-machine mode: CARAUSIUS_E2E_CPU_THROTTLE=4 (any rate ≥ 1) has every page opened here
// run its main thread that many times slower (Chrome's CPU throttling, as DevTools does), the
// way to check that a test does not depend on how fast the machine runs the page:
//
//   (cd tests/e2e && CARAUSIUS_E2E_CPU_THROTTLE=4 npm test)
//
// A test that asserts on the simulated walk (time, steps, metrics, texts, poses, pixels of the
// insect) gets there by deterministic means: paused, then `carausius_run_to(t)` (or
// `carausius_run_to`), or by waiting for the condition itself (`waitForFunction`), never by
// a wall-clock wait. Only the tests that measure speed by design (frame budget, scrub cost)
// read the clock, and they compare within one run.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const axeSource = fs.readFileSync(path.join(path.dirname(fileURLToPath(import.meta.url)), 'node_modules/axe-core/axe.min.js'), 'utf8');

/// The CPU throttling rate of the slow-machine mode (1: none).
export const throttle = (() => {
  const v = process.env.CARAUSIUS_E2E_CPU_THROTTLE;
  if (v === undefined || v === '') return 1;
  const rate = Number(v);
  if (!Number.isFinite(rate) || rate < 1) throw new Error(`CARAUSIUS_E2E_CPU_THROTTLE=${v}: a rate of 1 or more`);
  return rate;
})();

/// How long a test waits for a condition of the page before it fails, ms: generous, and longer
/// in the slow-machine mode (a passing test waits only until the condition holds).
export const patience = 30000 * throttle;

/// Launches Chromium for `backend` (`webgpu` adds the flags of WebGPU, `webgl` none).
export function launch(backend = 'webgl', args = []) {
  return chromium.launch({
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
}

/// A fresh page in its own context of `browser` (with the context `options`), throttled in the
/// slow-machine mode, its console errors collected into `errors` and its requests' paths into
/// `downloads`.
export async function newPage(browser, options = {}, { init = null } = {}) {
  const context = await browser.newContext(options);
  const page = await context.newPage();
  if (throttle > 1) {
    const cdp = await context.newCDPSession(page);
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: throttle });
  }
  page.setDefaultTimeout(patience);
  if (init) await page.addInitScript(init);
  const errors = [], downloads = [];
  page.on('request', (r) => downloads.push(new URL(r.url()).pathname));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  return { context, page, errors, downloads };
}

/// Waits until the page (or frame) has started: its 3D view started or given up, the loading
/// note gone, the test bindings there.
export const ready = (page) => page.waitForFunction(() => {
  const r = document.getElementById('renderer')?.textContent ?? '';
  return !r.includes('starting') && !document.getElementById('loading') && window.wasmBindings;
}, null, { timeout: patience });

/// Waits for `n` animation frames of the page (what a command changed is drawn on the next).
export const frames = (page, n = 3) => page.evaluate((n) => new Promise((resolve) => {
  const next = (k) => (k === 0 ? resolve() : requestAnimationFrame(() => next(k - 1)));
  next(n);
}), n);

/// Opens `base` in a browser with WebGPU (`webgpu`) or without it (`webgl`, which also asks for
/// WebGL2 with `?renderer=webgl` unless `force` is false), once its 3D view has started.
export async function open(base, backend, query = '', hash = '', { args = [], init = null, viewport = { width: 1280, height: 1000 }, force = true } = {}) {
  const browser = await launch(backend, args);
  const { page, errors, downloads } = await newPage(browser, { viewport }, { init });
  const q = [backend === 'webgl' && force ? 'renderer=webgl' : '', query].filter(Boolean).join('&');
  await page.goto(base + (q ? `?${q}` : '') + hash);
  await ready(page);
  const state = () => page.evaluate(() => window.wasmBindings.carausius_state());
  const at = (what) => page.evaluate((w) => window.wasmBindings.carausius_screen_position(w), what);
  const forward = (s) => page.evaluate((x) => window.wasmBindings.carausius_fast_forward(x), s);
  const runTo = (t) => page.evaluate((x) => window.wasmBindings.carausius_run_to(x), t);
  /// Pauses the walk (with the Play button, whatever has the focus) unless it is paused.
  const pause = async () => { if ((await state()).playing) await page.evaluate(() => document.getElementById('play').click()); };
  return { browser, page, errors, state, at, forward, runTo, pause, downloads };
}

/// The points [x, y] of an SVG path written as `M x,y L x,y …`.
export const points = (d) => d.split(/[ML]/).filter(Boolean).map((p) => p.split(',').map(Number));

/// axe-core on the page: no violations, and nothing left to review on the plots. axe cannot
/// measure text inside an SVG drawing (it reports it for review, "contains an image node"); the
/// drawings are hidden from assistive technology (the plot element is the named image), so they
/// are left to axe's other rules and their text's contrast on the plot's white is measured here.
export async function axe(page, what) {
  await page.evaluate(axeSource);
  const r = await page.evaluate(() => window.axe.run({ exclude: [['.plot > svg']] }, { resultTypes: ['violations', 'incomplete'] }));
  const why = (n) => [...n.any, ...n.all, ...n.none].map((c) => c.message).join('; ');
  const brief = (list) => list.map((v) => `${v.id}: ${v.nodes.slice(0, 3).map((n) => `${n.target.join(' ')} (${why(n)})`).join(', ')}`);
  assert.deepEqual(brief(r.violations), [], `${what}: axe violations`);
  const onPlots = await page.evaluate((list) => list
    .map((v) => ({ id: v.id, nodes: v.nodes.filter((n) => document.querySelector(n.target[0])?.closest('.plot, .plot-text')) }))
    .filter((v) => v.nodes.length).map((v) => v.id), r.incomplete);
  assert.deepEqual(onPlots, [], `${what}: axe "needs review" on the plots`);
  const low = await page.evaluate(() => {
    const lum = (c) => {
      const [r, g, b] = c.match(/[\d.]+/g).slice(0, 3).map((v) => { v /= 255; return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4; });
      return 0.2126 * r + 0.7152 * g + 0.0722 * b;
    };
    const out = [];
    let n = 0;
    for (const t of document.querySelectorAll('.plot > svg text')) {
      if (!t.getClientRects().length || !t.textContent.trim()) continue;
      n += 1;
      const ratio = 1.05 / (lum(getComputedStyle(t).fill) + 0.05);
      if (ratio < 4.5) out.push(`"${t.textContent}" ${getComputedStyle(t).fill} ${ratio.toFixed(2)}:1`);
    }
    return { n, low: [...new Set(out)] };
  });
  assert.ok(low.n > 0, `${what}: plot text measured`);
  assert.deepEqual(low.low, [], `${what}: plot text contrast on white (WCAG AA, 4.5:1)`);
}
