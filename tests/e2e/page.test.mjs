// End-to-end tests of the built page (dist/) served on 127.0.0.1, in Debian's Chromium driven
// by playwright-core: once with WebGPU and once forced to WebGL2. Also measures the page's
// figures (size, first frame, frame time, heap) into artifacts/figures.json.
//
//   (cd tests/e2e && npm test)        after scripts/build-page.sh

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';
import { dist, serveDist } from './serve.mjs';
import { open as openPage, frames, patience } from './browser.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const artifacts = path.join(here, 'artifacts');
const figures = {};

/// Decodes a PNG screenshot (8-bit RGBA or RGB, not interlaced) into { width, height, rgba }.
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, channels = 4;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      channels = data[9] === 6 ? 4 : 3;
    } else if (type === 'IDAT') idat.push(data);
    pos += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels, out = Buffer.alloc(width * height * 4), prev = Buffer.alloc(stride);
  let row = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? row[i - channels] : 0, b = prev[i], c = i >= channels ? prev[i - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const pred = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][f];
      row[i] = (line[i] + pred) & 255;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 3; k++) out[(y * width + x) * 4 + k] = row[x * channels + k];
      out[(y * width + x) * 4 + 3] = 255;
    }
    row.copy(prev);
    row = Buffer.alloc(stride);
  }
  return { width, height, rgba: out };
}

let server, base;
before(async () => {
  fs.mkdirSync(artifacts, { recursive: true });
  ({ server, base } = await serveDist());
});
/// The page served here, with WebGPU or WebGL2 (`browser.mjs`).
const open = (backend, query, hash, options) => openPage(base, backend, query, hash, options);

after(() => {
  server?.close();
  fs.writeFileSync(path.join(artifacts, 'figures.json'), JSON.stringify(figures, null, 2));
  console.log('page figures:', JSON.stringify(figures));
});

/// The model's time step natively, `carausius bench-step` (the release CLI, built if needed; the
/// walk and rounds of `carausius_sim::bench`, as the page's `carausius_bench_step`).
const nativeStep = () => {
  const root = path.join(here, '..', '..');
  const out = execFileSync('cargo', ['run', '-q', '--release', '--locked', '-p', 'carausius-cli', '--', 'bench-step'], { cwd: root, encoding: 'utf8' });
  return JSON.parse(out);
};

/// Waits until the page shows its run fingerprint (computed a few steps per frame).
const hex = (p) => p.waitForFunction(() => /^[0-9a-f]{16}$/.test(document.getElementById('fingerprint').textContent), null, { timeout: patience });

/// Waits until the page function `condition(arg)` holds.
const until = (p, condition, arg) => p.waitForFunction(condition, arg, { timeout: patience });

const traceLengths = (page) => page.$$eval('#step-pattern path.leg-trace', (ps) => ps.map((p) => p.getAttribute('d').length));

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: loads without console errors and draws the insect`, async () => {
    const { browser, page, errors, state, at, pause, runTo } = await open(backend);
    try {
      const s = await state();
      assert.equal(s.renderer, backend === 'webgpu' ? 'WebGPU' : 'WebGL2');
      // Paused (so that the screenshot and the projection agree) at one pose for every run.
      await pause();
      await runTo(2);
      await frames(page);
      const shot = decodePng(await page.locator('#view').screenshot());
      fs.writeFileSync(path.join(artifacts, `view-${backend}.png`), await page.locator('#view').screenshot());
      const [x, y] = await at('body');
      const px = (x, y) => { const i = (Math.round(y) * shot.width + Math.round(x)) * 4; return [shot.rgba[i], shot.rgba[i + 1], shot.rgba[i + 2]]; };
      // The body's olive (no leg, arrow, polygon or ground colour is olive) covers a fair part
      // of the view and is centred near where the model's body projects; legs and rule arrows in
      // front of it may hide any one pixel of it, so no single pixel is asked for.
      const olive = ([r, g, b]) => g > r && r > b + 10 && g > b + 15;
      let n = 0;
      for (let j = 0; j < shot.height; j++) for (let i = 0; i < shot.width; i++) {
        n += olive(px(i, j));
      }
      let nearest = Infinity;
      for (let dy = -60; dy <= 60; dy++) for (let dx = -60; dx <= 60; dx++) {
        if (olive(px(x + dx, y + dy))) nearest = Math.min(nearest, Math.hypot(dx, dy));
      }
      const share = n / (shot.width * shot.height);
      assert.ok(share >= 0.01, `olive body pixels: ${(100 * share).toFixed(2)} % of the view`);
      assert.ok(nearest <= 40, `the body is drawn where it is: the nearest olive pixel ${nearest.toFixed(0)} px from its projection at ${x},${y}`);
      assert.ok(!olive(px(3, 3)), 'the background is not the body colour');
      assert.deepEqual(errors, [], 'no console errors');
      await page.screenshot({ path: path.join(artifacts, `page-${backend}.png`) });
    } finally { await browser.close(); }
  });

  test(`${backend}: six leg traces grow while playing and stop while paused; a paused view draws only what changed`, async () => {
    const { browser, page, errors } = await open(backend);
    try {
      assert.equal((await traceLengths(page)).length, 6);
      const a = await traceLengths(page);
      // Growing: every trace longer than it was, however many frames that takes.
      await until(page, (a) => [...document.querySelectorAll('#step-pattern path.leg-trace')]
        .every((p, i) => p.getAttribute('d').length > a[i]), a);
      const b = await traceLengths(page);
      assert.ok(b.every((v, i) => v > a[i]), `traces grow: ${a} → ${b}`);
      await page.keyboard.press(' ');
      await until(page, () => !window.wasmBindings.carausius_state().playing);
      await frames(page);
      const c = await traceLengths(page);
      const clock = await page.textContent('#clock');
      // Paused for 60 frames (while playing, every frame advances the walk).
      await frames(page, 60);
      assert.deepEqual(await traceLengths(page), c, 'paused traces stay');
      assert.equal(await page.textContent('#clock'), clock);
      // The 3D view: paused with a still camera, no frame is drawn again; a new camera is drawn.
      const drawn = () => page.evaluate(() => window.wasmBindings.carausius_state().frames_drawn);
      const still = await drawn();
      await frames(page, 30);
      assert.equal(await drawn(), still, 'a paused, still view is not drawn again');
      await page.keyboard.press('ArrowRight');
      await until(page, (c) => document.getElementById('clock').textContent !== c, clock).catch(() => {});
      assert.notEqual(await page.textContent('#clock'), clock, 'single step advances');
      const stepped = await drawn();
      assert.ok(stepped > still, 'the step is drawn');
      await frames(page, 10);
      await page.click('#view-top');
      await frames(page);
      assert.ok(await drawn() > stepped, 'a new camera is drawn while paused');
      assert.deepEqual(errors, []);
    } finally { await browser.close(); }
  });
}

test('the loader: the WebGPU bundle where WebGPU works, the WebGL2 bundle otherwise or when asked; same fingerprint on both', async () => {
  const fingerprints = [];
  const webgpuBundle = /^\/carausius-web-[0-9a-f]+_bg\.wasm$/, webglBundle = /^\/webgl\/carausius-web-[0-9a-f]+_bg\.wasm$/;
  for (const [backend, query, bundle, renderer] of [
    ['webgpu', '', webgpuBundle, 'WebGPU'],
    // (This browser's WebGL2 does not work while ANGLE runs on Vulkan for WebGPU, so only the
    // bundle is checked here; the WebGL2 runs of every other test draw with it.)
    ['webgpu', 'renderer=webgl', webglBundle, null],
    ['webgl', '', webglBundle, 'WebGL2'],
  ]) {
    const { browser, page, errors, state, downloads } = await open(backend, query, '', { force: false });
    try {
      const wasm = downloads.filter((p) => p.endsWith('.wasm'));
      assert.equal(wasm.length, 1, `${backend} ?${query}: one bundle downloaded: ${wasm}`);
      assert.match(wasm[0], bundle, `${backend} ?${query}`);
      if (renderer) {
        assert.equal((await state()).renderer, renderer, `${backend} ?${query}`);
        await hex(page);
        fingerprints.push(await page.textContent('#fingerprint'));
        assert.deepEqual(errors, []);
      }
    } finally { await browser.close(); }
  }
  assert.equal(fingerprints.length, 2);
  assert.equal(fingerprints[0], fingerprints[1], 'both bundles run the same model: the same fingerprint');
});

test('presets: Fig. 3a walks in a tripod, Fig. 4b slower in a tetrapod', async () => {
  const { browser, page, errors, runTo, pause } = await open('webgpu');
  try {
    // Paused and run to a set simulated time, so that the metrics' window does not depend on how
    // fast the page got there.
    await page.selectOption('#preset', 'fig3a');
    await pause();
    await runTo(9);
    assert.equal(await page.textContent('#gait'), 'tripod');
    assert.ok(Number(await page.textContent('#tcs')) >= 0.7);
    assert.match(await page.textContent('#caption'), /tripod/);
    await page.selectOption('#preset', 'fig4b');
    await pause();
    await runTo(11);
    assert.equal(await page.textContent('#gait'), 'tetrapod');
    assert.ok(Number(await page.textContent('#tcs')) < 0.3);
    assert.ok(Number(await page.inputValue('#speed')) < 100);
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});

test('switching rule 1 off changes the pattern', async () => {
  // At 20 mm/s, the slow wave of the rule 1 experiment: without rule 1 a leg would lift while
  // the leg behind it swings; the load condition of lift-off holds it down instead (its measure,
  // as in tests/rules.rs: load holds), or neighbours swing together, or the phases move.
  const { browser, page, errors, state, runTo, pause } = await open('webgpu', '', '#v2&s=20');
  try {
    // Paused, and the metrics read at set simulated times: 8 s with every rule, and 8 s after
    // rule 1 is switched off.
    await pause();
    await runTo(8);
    const before = (await state()).metrics;
    assert.equal(before.ipsilateral_overlaps, 0);
    assert.equal(before.load_holds, 0);
    await page.uncheck('#rule1');
    await page.uncheck('#rule1-contra');
    await runTo(16);
    const afterOff = (await state()).metrics;
    const phases = (m) => m.legs.map((l) => l.phase);
    const moved = Math.max(...phases(afterOff).map((p, i) => Math.min(Math.abs(p - phases(before)[i]), 1 - Math.abs(p - phases(before)[i]))));
    assert.ok(
      afterOff.load_holds > 0 || afterOff.ipsilateral_overlaps > 0 || moved > 0.1,
      `pattern changed: load holds ${afterOff.load_holds}, overlaps ${afterOff.ipsilateral_overlaps}, phase shift ${moved}`,
    );
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});

test('the load switch: next to the rules, reached by keyboard, a live change the link records', async () => {
  // Rule 1 off at 20 mm/s: legs are held by their load until the load condition is switched
  // off at 6 s; then none is, and neighbours of one side swing together. The same run,
  // natively: crates/session/tests/session.rs, the_load_switch_is_a_change_….
  const { browser, page, errors, state, runTo, pause } = await open('webgl', '', '#v2&s=20&off=1');
  try {
    assert.equal(await page.isChecked('#load'), true, 'on by default');
    // The switch's name comes from its one home (controls::LOAD); index.html ships none.
    assert.equal(await page.textContent('#load-name'), 'load holds lift-off');
    assert.match(await page.getAttribute('#load-label', 'title'), /an addition to the 1992 paper/);
    await pause();
    await runTo(6);
    assert.ok((await state()).metrics.load_holds > 0, 'rule 1 off: legs held by their load');
    await page.focus('#load');
    await page.keyboard.press(' ');
    await until(page, () => window.wasmBindings.carausius_state().link.includes('load=off'));
    assert.equal((await state()).link, 'v2&s=20&off=1&at=6:load=off');
    await runTo(12);
    const m = (await state()).metrics;
    assert.equal(m.load_holds, 0, 'none held since');
    assert.ok(m.ipsilateral_overlaps > 0, `neighbours swing together: ${m.ipsilateral_overlaps}`);
    assert.equal(await page.isChecked('#load'), false);
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
  const off = await open('webgl', '', '#v2&s=20&off=1&load=off');
  try {
    assert.equal(await off.page.isChecked('#load'), false, 'a link with load=off opens with the switch off');
    assert.equal(await off.page.isHidden('#warning'), true);
    assert.deepEqual(off.errors, []);
  } finally { await off.browser.close(); }
});

test('a click on a leg in the 3D view holds that leg', async () => {
  const { browser, page, errors, state, at, pause, runTo } = await open('webgpu');
  try {
    // Paused at one pose for every run, in the side view.
    await pause();
    await runTo(2);
    await page.click('#view-side');
    await frames(page);
    const [x, y] = await at('R2');
    const box = await page.locator('#view').boundingBox();
    await page.mouse.click(box.x + x, box.y + y);
    // R2 is in its return stroke at 2 s: it is held when it touches down, in its power stroke
    // as in Fig. 4a.
    await until(page, () => /R2 is swinging/.test(document.getElementById('status').textContent));
    assert.deepEqual((await state()).held, []);
    for (let t = 2.01; t < 2.5 && !(await state()).held.includes('R2'); t += 0.01) await runTo(t);
    const s = await state();
    assert.ok(s.held.includes('R2'), `held: ${s.held}`);
    assert.match(await page.textContent('#status'), /R2 held/);
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});

test('a front leg held up: the body waits for it, and the clock line says so and why', async () => {
  const { browser, page, errors, pause, runTo } = await open('webgl', '', '#v2&s=60&seed=5&h=L1:7.3:1');
  try {
    await pause();
    await runTo(7.8);
    await frames(page);
    const waiting = await page.textContent('#clock');
    assert.match(waiting, /^t = 7\.80 s · 0 of 60 mm\/s · the body waits\b/, waiting);
    // The line stays inside the view.
    const [bar, view] = await page.evaluate(() => ['.view-box .clock-bar', '#view'].map((q) => document.querySelector(q).getBoundingClientRect().right));
    assert.ok(bar <= view, `the clock line ends at ${bar}, the view at ${view}`);
    await runTo(9);
    await frames(page);
    assert.equal(await page.textContent('#clock'), 't = 9.00 s · 60 mm/s', 'walking as commanded again');
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: figures: size, first insect frame, frame time, heap`, async () => {
    const f = (figures[backend] = {});
    // The native step's CLI built (if needed) before the browser starts.
    nativeStep();
    let native = null;
    let wasm = null;
    const { browser, page, state, forward, downloads, pause } = await open(backend);
    try {
      // What this visit downloaded of the page's code (its WebAssembly and JavaScript), gzipped.
      const code = [...new Set(downloads)].filter((p) => p.endsWith('.wasm') || p.endsWith('.js'));
      const gz = code.reduce((n, p) => n + zlib.gzipSync(fs.readFileSync(path.join(dist, p)), { level: 9 }).length, 0);
      f.visit_wasm_js_gzip_kb = Math.round(gz / 1024);
      f.visit_files = code;
      assert.ok(code.some((p) => p.endsWith('.wasm')), `the visit loads a bundle: ${code}`);
      // WebGPU: the bundle without the WebGL2 translation, 300 KB; WebGL2: no larger than the
      // single bundle of both backends was, 949 KB (issue 12), the classroom features included.
      const limitKb = backend === 'webgpu' ? 300 : 949;
      assert.ok(gz <= limitKb * 1024, `${backend} visit downloads ${f.visit_wasm_js_gzip_kb} KB gzipped (limit ${limitKb} KB)`);
      // The frame figures over 4 s of the walk, and at least 30 frames.
      await page.waitForTimeout(4000);
      await until(page, () => window.wasmBindings.carausius_state().frames >= 30);
      const s = await state();
      f.first_insect_frame_ms = Math.round(s.first_insect_frame_ms);
      // The model's step in WebAssembly, timed where the page runs it but not with the page's
      // drawing, and natively in the same minutes: paused (a paused page with a still camera
      // draws no frame), a first call of the rounds of `carausius_sim::bench` that lets the
      // software GPU (SwiftShader, on the same two cores) finish the last frame, then seven
      // calls in the page alternating with seven native runs, the fastest round of each side
      // counting. (Timed at once after pausing, the WebGPU page's median round was 2–3 × its
      // fastest. This machine's speed changes by up to half every few seconds, so sides timed
      // apart see it at different speeds: one pair of calls gave ratios from 0.9 to 2.3 ×, the
      // fastest of five on each side 1.25–1.38 ×.)
      await pause();
      await page.evaluate(() => window.wasmBindings.carausius_bench_step());
      const pairs = [];
      for (let i = 0; i < 7; i++) {
        const w = await page.evaluate(() => window.wasmBindings.carausius_bench_step());
        if (!wasm || w.fastest_ns < wasm.fastest_ns) wasm = w;
        const n = nativeStep();
        if (!native || n.fastest_ns < native.fastest_ns) native = n;
        pairs.push(`${w.fastest_ns.toFixed(0)}/${n.fastest_ns.toFixed(0)}`);
      }
      f.step_pairs_wasm_native_ns = pairs;
      f.wasm_step_ns = Number(wasm.fastest_ns.toFixed(1));
      f.wasm_step_median_ns = Number(wasm.median_ns.toFixed(1));
      assert.ok(wasm.fastest_ns > 0 && Number.isFinite(wasm.fastest_ns), `wasm step ${wasm.fastest_ns} ns`);
      f.frame_main_thread_p95_ms = Number(s.frame_ms_p95.toFixed(2));
      f.frame_mean_ms_simulate_draw3d_plot = s.frame_mean_ms.map((v) => Number(v.toFixed(2)));
      f.frames_measured = s.frames;
      const cdp = await page.context().newCDPSession(page);
      const heap = async () => {
        await cdp.send('HeapProfiler.collectGarbage');
        const js = (await cdp.send('Runtime.getHeapUsage')).usedSize;
        return js + (await page.evaluate(() => window.wasmBindings.carausius_memory_bytes()));
      };
      await forward(60);
      const oneMinute = await heap();
      for (let i = 0; i < 9; i++) await forward(60);
      const tenMinutes = await heap();
      f.heap_after_1_min_mb = Number((oneMinute / 2 ** 20).toFixed(2));
      f.heap_after_10_min_mb = Number((tenMinutes / 2 ** 20).toFixed(2));
      f.heap_growth = Number((tenMinutes / oneMinute).toFixed(3));
      assert.ok(tenMinutes < 1.5 * oneMinute, `the page keeps bounded windows: ${oneMinute} → ${tenMinutes} bytes`);
    } finally { await browser.close(); }
    f.native_step_ns = Number(native.fastest_ns.toFixed(1));
    f.native_step_median_ns = Number(native.median_ns.toFixed(1));
    f.wasm_step_ratio = Number((f.wasm_step_ns / native.fastest_ns).toFixed(2));
    console.log(`time step, 40 mm/s flat, fastest (median) round: native ${f.native_step_ns} (${f.native_step_median_ns}) ns, Chromium ${backend} ${f.wasm_step_ns} (${f.wasm_step_median_ns}) ns: ${f.wasm_step_ratio} × native`);
  });
}

test('a link carries the experiment: same controls and same fingerprint in a fresh page', async () => {
  const first = await open('webgl');
  let link, fingerprint;
  try {
    await first.page.$eval('#speed', (e) => { e.value = '70'; e.dispatchEvent(new Event('input')); });
    await first.page.uncheck('#rule2');
    await first.page.fill('#gain-rule3', '0.4');
    await first.page.dispatchEvent('#gain-rule3', 'change');
    await first.page.selectOption('#terrain', 'obstacle');
    await first.page.click('#copy-link');
    link = await first.page.inputValue('#link');
    await hex(first.page);
    fingerprint = await first.page.textContent('#fingerprint');
    assert.match(link, /#v2&/);
    assert.match(link, /s=70/);
    assert.equal(new URL(first.page.url()).hash, new URL(link).hash, 'the address bar holds the link');
    assert.match(fingerprint, /^[0-9a-f]{16}$/);
    assert.deepEqual(first.errors, []);
  } finally { await first.browser.close(); }

  const second = await open('webgl', '', new URL(link).hash);
  try {
    const p = second.page;
    await hex(p);
    assert.equal(await p.inputValue('#speed'), '70');
    assert.equal(await p.isChecked('#rule2'), false);
    assert.equal(await p.isChecked('#rule3'), true);
    assert.equal(Number(await p.inputValue('#gain-rule3')), 0.4);
    assert.equal(await p.inputValue('#terrain'), 'obstacle');
    assert.equal(await p.textContent('#fingerprint'), fingerprint, 'the same run');
    assert.equal(await p.isHidden('#warning'), true);
    assert.deepEqual(second.errors, []);
  } finally { await second.browser.close(); }
});

test('live changes are in the link: a fresh page replays the run, same fingerprint and step pattern', async () => {
  const first = await open('webgl');
  let link, fingerprint, t, steps;
  try {
    const p = first.page;
    // Paused, the changes made at set simulated times (the hold at one pose for every run).
    await first.pause();
    await first.runTo(2);
    await p.$eval('#speed', (e) => { e.value = '70'; e.dispatchEvent(new Event('input')); });
    await first.runTo(2.5);
    await p.uncheck('#rule2');
    await first.runTo(3);
    await p.click('#view-side');
    await frames(p);
    const [x, y] = await first.at('R2');
    const box = await p.locator('#view').boundingBox();
    await p.mouse.click(box.x + x, box.y + y);
    // Held at once in its power stroke, or, swinging at this pose, when it touches down.
    await until(p, () => /R2 held|R2 is swinging: it will be held/.test(document.getElementById('status').textContent)).catch(() => {});
    assert.match(await p.textContent('#status'), /R2 held|R2 is swinging: it will be held when it touches down/);
    await first.forward(5);
    await p.click('#copy-link');
    link = await p.inputValue('#link');
    assert.match(link, /#v2&.*at=[0-9.]+:s=70&at=[0-9.]+:off=2&at=[0-9.]+:h=R2:0\.5/);
    await hex(p);
    fingerprint = await p.textContent('#fingerprint');
    t = (await first.state()).t;
    steps = await p.innerHTML('#step-pattern');
    assert.ok(t > 5, `t = ${t}`);
    assert.deepEqual(first.errors, []);
  } finally { await first.browser.close(); }

  const second = await open('webgl', '', new URL(link).hash);
  try {
    const p = second.page;
    await p.keyboard.press(' ');
    await hex(p);
    assert.equal(await p.textContent('#fingerprint'), fingerprint, 'the same run');
    assert.ok((await second.state()).t < t, 'the fresh page is behind');
    await p.evaluate((x) => window.wasmBindings.carausius_run_to(x), t);
    assert.equal((await second.state()).t, t);
    assert.equal(await p.innerHTML('#step-pattern'), steps, 'the same step pattern');
    assert.equal(await p.inputValue('#speed'), '70');
    assert.equal(await p.isChecked('#rule2'), false);
    assert.ok((await second.state()).held.includes('R2'));
    assert.equal(await p.isHidden('#warning'), true);
    assert.deepEqual(second.errors, []);
  } finally { await second.browser.close(); }
});

test('a mangled link shows a warning and a working default run', async () => {
  const { browser, page, errors, state } = await open('webgl', '', '#v1&s=abc&t=lava:1&g2=9');
  try {
    await page.waitForSelector('#warning', { state: 'visible' }).catch(() => {});
    assert.equal(await page.isHidden('#warning'), false);
    const w = await page.textContent('#warning');
    assert.match(w, /s=abc/);
    assert.match(w, /t=lava/);
    assert.match(w, /rule2_ipsi\.gain.*clamped/);
    const t0 = (await state()).t;
    await until(page, (t0) => window.wasmBindings.carausius_state().t > t0, t0).catch(() => {});
    assert.ok((await state()).t > t0, 'the walk runs');
    assert.equal(await page.inputValue('#speed'), '40');
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
  const other = await open('webgl', '', '#v42&s=10');
  try {
    await until(other.page, () => document.getElementById('warning').textContent !== '').catch(() => {});
    assert.match(await other.page.textContent('#warning'), /v42/);
  } finally { await other.browser.close(); }
});

test('the speed sweep runs in the background and fills in its curve', async () => {
  const { browser, page, errors, state } = await open('webgl');
  try {
    // Every drawing of the curve, as the page makes it (a fixed share of the sweep a frame, so
    // the same drawings however fast the page runs).
    await page.evaluate(() => {
      window.sweepCircles = [];
      const sweep = document.getElementById('sweep');
      new MutationObserver(() => window.sweepCircles.push(sweep.querySelectorAll('circle').length))
        .observe(sweep, { childList: true, subtree: true });
    });
    await page.click('#sweep-run');
    // The walk's time every half second until the sweep is done: it goes on meanwhile.
    const times = [], end = Date.now() + 4 * patience;
    while (Date.now() < end) {
      await page.waitForTimeout(500);
      times.push((await state()).t);
      if ((await page.textContent('#sweep-progress')) === '10 of 10 runs') break;
    }
    const circles = await page.evaluate(() => window.sweepCircles);
    assert.equal(await page.textContent('#sweep-progress'), '10 of 10 runs');
    assert.equal(await page.locator('#sweep circle').count(), 30, 'stance, swing and TCS at 10 speeds');
    assert.ok(new Set(circles).size > 2, `the curve fills in run by run: ${circles}`);
    assert.ok(times.every((t, i) => i === 0 || t > times[i - 1]), 'the walk goes on meanwhile: the page is not frozen');
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});

// ----- Seeing why it walks: thresholds, rule shifts and arrows, support, explanations -----

/// The y coordinates of an SVG path's points.
const pathYs = (d) => d.split(/[ML]/).filter(Boolean).map((p) => Number(p.split(',')[1]));

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: the rules at work: thresholds move, shifts in rule colours, arrows, support polygon`, async () => {
    const { browser, page, errors, state, pause, runTo } = await open(backend);
    try {
      // Paused at 6 s (a full step pattern of the walk), the 3D view drawn at that moment.
      await pause();
      await runTo(6);
      await frames(page);
      const thpep = await page.$$eval('#step-pattern path.threshold[data-name="thPEP"]', (ps) => ps.map((p) => p.getAttribute('d')));
      assert.equal(thpep.length, 6, 'a thPEP line per leg');
      for (const d of thpep) {
        const ys = new Set(pathYs(d).map((y) => y.toFixed(0)));
        assert.ok(ys.size > 3, `the thPEP line moves: ${ys.size} levels`);
      }
      // Rule 1 (the leg behind swings), 2 (it has just landed), 3 and 4 mark their shifts.
      const paths = await page.$$eval('#step-pattern path.rule-shift', (ps) => [...new Set(ps.map((p) => p.dataset.path))]);
      for (const k of ['1', '2', '3', '4']) assert.ok(paths.includes(k), `rule ${k} marked: ${paths}`);
      const s = await state();
      assert.ok(s.rule_arrows > 0, `rule arrows drawn: ${s.rule_arrows}`);
      assert.ok(s.support_edges >= 3, `support polygon drawn: ${s.support_edges} edges`);
      assert.equal(await page.locator('#margin svg path.margin-positive').count() > 0, true, 'stability margin trace');
      assert.equal(await page.locator('#timeline svg path.history-trace').count(), 6, 'timeline of six legs');
      assert.equal(await page.locator('#timeline svg rect.history-window').count(), 1, 'the window on the timeline');
      assert.deepEqual(errors, []);
    } finally { await browser.close(); }
  });
}

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: a click on each of ten drawn lift-offs explains that lift-off, at three screen sizes`, async () => {
    for (const viewport of [{ width: 1280, height: 800 }, { width: 1366, height: 768 }, { width: 1920, height: 1080 }]) {
      const { browser, page, errors, state, pause, runTo } = await open(backend, '', '', { viewport });
      try {
        // Paused at 6 s: the same step pattern in every run.
        await pause();
        await runTo(6);
        await frames(page);
        const plot = page.locator('#step-pattern svg');
        await plot.scrollIntoViewIfNeeded();
        // Where each lift-off is drawn on screen, as the browser lays the SVG out.
        const lifts = await page.$$eval('#step-pattern svg circle.lift-off', (cs) => cs.map((c) => {
          const r = c.getBoundingClientRect();
          return { leg: c.dataset.leg, t: Number(c.dataset.t), x: r.x + r.width / 2, y: r.y + r.height / 2 };
        }));
        assert.ok(lifts.length >= 20, `${viewport.width}: ${lifts.length} lift-offs drawn`);
        const chosen = Array.from({ length: 10 }, (_, k) => lifts[Math.floor((k + 0.5) * lifts.length / 10)]);
        for (const [k, lift] of chosen.entries()) {
          // On it, or a few pixels beside it (a plain click: the page is paused and still).
          const off = [[0, 0], [3, -2], [-2, 3]][k % 3];
          await page.mouse.click(lift.x + off[0], lift.y + off[1]);
          const text = await page.textContent('#why');
          const m = /^(L[123]|R[123]) lifted off at (\d+\.\d\d) s/.exec(text);
          assert.ok(m, `${viewport.width}×${viewport.height}: ${lift.leg} at ${lift.t} s explained as: ${text}`);
          assert.equal(m[1], lift.leg, text);
          assert.ok(Math.abs(Number(m[2]) - lift.t) <= 0.016, `${lift.leg} drawn at ${lift.t} s: ${text}`);
          assert.ok(/thPEP/.test(text) || /full extension/.test(text), text);
        }
        // Far from any: says where to click.
        const box = await plot.boundingBox();
        await page.mouse.click(box.x + 5, box.y + 5);
        assert.match(await page.textContent('#why'), /^No lift-off or touchdown there/);
        assert.equal((await state()).explained, await page.textContent('#why'));
        assert.deepEqual(errors, []);
      } finally { await browser.close(); }
    }
  });
}

for (const [backend, viewport] of [['webgpu', { width: 1280, height: 800 }], ['webgl', { width: 1280, height: 800 }], ['webgl', { width: 390, height: 844 }]]) {
  test(`${backend} at ${viewport.width}×${viewport.height}: switching each rule off as the page suggests shows its loss within 10 s`, async () => {
    // Rule 1c is off to begin with (the paper's rules have no contralateral rule 1).
    for (const [id, key] of [['rule1', '1'], ['rule2', '2'], ['rule2-contra', '2c'], ['rule3', '3'], ['rule3-contra', '3c'], ['rule4', '4']]) {
      const { browser, page, errors, pause, runTo, state } = await open(backend, '', '', { viewport });
      try {
        if (viewport.width < 700) await page.click('#drawer');
        await pause();
        await runTo(4);
        // Off at the page's speed: the readout names the rule and the speed its loss shows at.
        await page.uncheck(`#${id}`);
        await runTo(7);
        await frames(page);
        let text = await page.textContent('#readout');
        assert.equal(await page.isVisible('#readout'), true, `${key}: the readout is shown`);
        assert.match(text, new RegExp(`^Since rule ${key} went off at 4\\.0 s: rule ${key} `));
        const suggested = /shows most clearly at (\d+) mm\/s/.exec(text);
        let off = 4;
        if (suggested) {
          // As it suggests: on again, that speed, and off after a few seconds.
          await page.check(`#${id}`);
          await page.fill('#speed', suggested[1]);
          await page.dispatchEvent('#speed', 'input');
          // 10 s walked as it now is, the span the readout compares with.
          await runTo(19);
          await page.uncheck(`#${id}`);
          off = 19;
        }
        await runTo(off + 10);
        await frames(page);
        text = await page.textContent('#readout');
        assert.match(text, / in the \d+ s before, .* in the 10 s since: (worse|about the same|better)\./, text);
        // Its loss shows: the measure reads worse. Rule 3's does in 17 of 20 fresh seeds, not in
        // the page's default one (crates/session/src/readout.rs).
        if (key !== '3') assert.match(text, /: worse\./, `rule ${key}: ${text}`);
        assert.deepEqual(errors, []);
      } finally { await browser.close(); }
    }
  });
}

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: each preset plays when chosen after any other, paused or not`, async () => {
    const { browser, page, errors, state, pause } = await open(backend);
    try {
      const ids = await page.$$eval('#preset option', (os) => os.map((o) => o.value).filter(Boolean));
      assert.ok(ids.length >= 8, ids.join(' '));
      // Each after the one before it, paused, and the first after the last.
      for (const id of [...ids, ids[0]]) {
        await pause();
        await page.selectOption('#preset', id);
        const t0 = (await state()).t;
        await until(page, (t0) => window.wasmBindings.carausius_state().t > t0, t0);
        assert.equal((await state()).playing, true, `${id} plays`);
      }
      assert.deepEqual(errors, []);
    } finally { await browser.close(); }
  });
}

test('Space and Enter press a focused button instead of toggling the walk', async () => {
  const { browser, page, errors, state } = await open('webgpu');
  try {
    await page.keyboard.press(' '); // on the page: pause
    await frames(page);
    assert.equal((await state()).playing, false);
    const t0 = (await state()).t;
    await page.focus('#step');
    await page.keyboard.press(' ');
    await page.keyboard.press('Enter');
    await frames(page);
    const s = await state();
    assert.equal(s.playing, false, 'still paused');
    assert.ok(Math.abs(s.t - t0 - 0.1) < 1e-6, `two single steps of 50 ms: ${t0} → ${s.t}`);
    await page.focus('#play');
    await page.keyboard.press('Enter');
    await frames(page);
    assert.equal((await state()).playing, true, 'Enter on Play plays');
    await page.focus('.about summary');
    await page.keyboard.press('Enter');
    assert.equal(await page.locator('details.about').getAttribute('open'), '', 'Enter opens About');
    assert.equal((await state()).playing, true, 'and leaves the walk alone');
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});

test('fig4a: the hold is marked on the timeline', async () => {
  const { browser, page, errors, pause, runTo } = await open('webgpu');
  try {
    await page.selectOption('#preset', 'fig4a');
    await pause();
    await runTo(8);
    const holds = await page.$$eval('#timeline svg line.mark[data-kind="hold"]', (ls) => ls.map((l) => Number(l.dataset.t)));
    assert.deepEqual(holds, [6.43]);
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});

test('a long bad link gives a short warning that can be dismissed and goes with the next change', async () => {
  const junk = Array.from({ length: 300 }, (_, i) => `q${i}=${'z'.repeat(30)}`).join('&');
  const { browser, page, errors } = await open('webgl', '', `#v1&s=abc&${junk}`);
  try {
    await page.waitForSelector('#warning-box', { state: 'visible' }).catch(() => {});
    assert.equal(await page.isHidden('#warning-box'), false);
    const box = await page.locator('#warning-box').boundingBox();
    assert.ok(box.height < 160, `the warning is ${box.height} px high`);
    assert.match(await page.textContent('#warning'), /and \d+ more/);
    await page.click('#warning-close');
    assert.equal(await page.isHidden('#warning-box'), true, 'dismissed');
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
  const other = await open('webgl', '', '#v1&s=abc');
  try {
    await other.page.waitForSelector('#warning-box', { state: 'visible' }).catch(() => {});
    assert.equal(await other.page.isHidden('#warning-box'), false);
    await other.page.fill('#speed', '60');
    await other.page.dispatchEvent('#speed', 'input');
    await other.page.waitForSelector('#warning-box', { state: 'hidden' }).catch(() => {});
    assert.equal(await other.page.isHidden('#warning-box'), true, 'gone with the next change');
  } finally { await other.browser.close(); }
});

test('without 3D graphics the page says so plainly and hides the view and its buttons', async () => {
  const { browser, page, state } = await open('webgl', '', '', { args: ['--disable-webgl', '--disable-3d-apis'] });
  try {
    const text = await page.textContent('#renderer');
    assert.match(text, /no 3D graphics/);
    assert.doesNotMatch(text, /Error|error:|\{|::/, 'no raw error text');
    assert.equal(await page.isHidden('#view'), true);
    assert.equal(await page.isHidden('#view-orbit'), true);
    assert.equal(await page.isHidden('#download-png'), true);
    const t0 = (await state()).t;
    await until(page, (t0) => window.wasmBindings.carausius_state().t > t0, t0).catch(() => {});
    assert.ok((await state()).t > t0, 'the walk and the plots go on');
    assert.equal(await page.locator('#step-pattern path.leg-trace').count(), 6);
  } finally { await browser.close(); }
});

test('when the graphics adapter never comes the view says so after a timeout', async () => {
  // Every adapter request hangs, as when another tab holds the adapter.
  const hang = () => {
    if (navigator.gpu) navigator.gpu.requestAdapter = () => new Promise(() => {});
  };
  const { browser, page } = await open('webgpu', '', '', { init: hang });
  try {
    const text = await page.textContent('#renderer');
    assert.match(text, /did not start/);
    assert.equal(await page.isHidden('#view'), true);
    assert.equal(await page.isHidden('#view-orbit'), true);
  } finally { await browser.close(); }
});

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: the first view at 1280×800: the insect fills the view, the step pattern is above the fold, a hint says what to try`, async () => {
    const { browser, page, errors, pause } = await open(backend, '', '', { viewport: { width: 1280, height: 800 } });
    try {
      await pause();
      // One pose for every run: the walk at 2 s (the share varies by a few per cent with the
      // pose, and the pose here would otherwise depend on how fast the page started).
      await page.evaluate(() => window.wasmBindings.carausius_run_to(2));
      await frames(page);
      // The image alone: the labels and the clock over it are hidden for the measure.
      const overlays = await page.addStyleTag({ content: '.view-labels, .view-box .clock-bar { visibility: hidden !important; }' });
      const insect = decodePng(await page.locator('#view').screenshot());
      fs.writeFileSync(path.join(artifacts, `first-view-${backend}.png`), await page.locator('#view').screenshot());
      await page.evaluate(() => window.wasmBindings.carausius_show_insect(false));
      await frames(page);
      const empty = decodePng(await page.locator('#view').screenshot());
      await page.evaluate(() => window.wasmBindings.carausius_show_insect(true));
      await overlays.evaluate((e) => e.remove());
      let differ = 0;
      for (let i = 0; i < insect.rgba.length; i += 4) {
        const d = Math.max(...[0, 1, 2].map((k) => Math.abs(insect.rgba[i + k] - empty.rgba[i + k])));
        if (d > 24) differ++;
      }
      const share = differ / (insect.width * insect.height);
      figures[`first_view_insect_share_${backend}`] = Number(share.toFixed(3));
      // Framed on its step reach and seen nearly from the side, the insect covers about 13 %
      // of this wide view (crates/render/tests/golden.rs measures the same natively): the
      // issue's 12 %.
      assert.ok(share >= 0.12, `the insect covers ${(100 * share).toFixed(1)} % of the view`);
      const view = await page.locator('#view').boundingBox();
      assert.ok(view.y + view.height <= 800, `3D view ends at ${view.y + view.height}`);
      const rows = await page.$$eval('#step-pattern path.leg-trace', (ps) => ps.map((p) => p.getBoundingClientRect().bottom));
      assert.equal(rows.length, 6);
      assert.ok(rows.every((b) => b <= 800), `step pattern rows end at ${rows.map(Math.round)}`);
      assert.match(await page.textContent('#caption'), /^Try:/);
      // Each leg named next to it in the view, and the head; A and B only in compare mode.
      const labels = await page.evaluate(() => {
        const c = document.getElementById('view').getBoundingClientRect();
        return [...document.querySelectorAll('#view-labels span')].map((e) => {
          const r = e.getBoundingClientRect();
          const at = ['L1', 'L2', 'L3', 'R1', 'R2', 'R3'].includes(e.textContent) ? window.wasmBindings.carausius_screen_position(`${e.textContent}.knee`) : null;
          return { text: e.textContent, shown: !e.hidden, x: r.x + r.width / 2 - c.x, y: r.bottom - c.y, at };
        });
      });
      // Each label just above its leg's knee (the leg's highest joint).
      for (const l of labels.slice(0, 6)) {
        const [dx, dy] = [l.x - l.at[0], l.at[1] - l.y];
        assert.ok(l.shown && Math.abs(dx) <= 20 && dy >= 0 && dy <= 40, `${l.text} labelled over its knee: ${JSON.stringify(l)}`);
      }
      assert.ok(labels[6].text === 'head' && labels[6].shown, 'the head labelled');
      assert.ok(labels.slice(7).every((l) => !l.shown), 'no A or B outside compare mode');
      // The first Tab stop skips to the 3D view.
      await page.evaluate(() => document.activeElement?.blur());
      await page.keyboard.press('Tab');
      assert.equal(await page.evaluate(() => document.activeElement.id), 'skip');
      await page.keyboard.press('Enter');
      assert.equal(await page.evaluate(() => document.activeElement.id), 'view', 'Enter on the skip button focuses the 3D view');
      // Fig. 2 is about the tarsus path: it comes first under the view, in the first screen.
      await page.selectOption('#preset', 'fig2');
      await frames(page);
      const tarsus = await page.evaluate(() => ({
        view: document.getElementById('view').getBoundingClientRect().bottom,
        plot: document.querySelector('#tarsus-path svg').getBoundingClientRect().toJSON(),
      }));
      assert.ok(tarsus.plot.top >= tarsus.view && tarsus.plot.bottom <= 800, `the tarsus path under the view, above the fold: ${JSON.stringify(tarsus)}`);
      await page.selectOption('#preset', 'fig3a');
      assert.match(await page.textContent('#caption'), /tripod/);
      await page.fill('#speed', '0');
      await page.dispatchEvent('#speed', 'input');
      await frames(page);
      assert.doesNotMatch(await page.textContent('#caption'), /100 mm\/s/, 'the caption goes with its settings');
      assert.deepEqual(errors, []);
    } finally { await browser.close(); }
  });
}

// A speed test by design. Each round is the same work: 60 frames (a simulated second at 1×, 60
// frames per second) of the page's walk played afresh from t = 30 s, run at once by
// `carausius_bench_frames`, so the cost does not depend on the frame rate the machine manages
// (in the slow-machine mode, at CPU throttling 4, it gave 0.95 on both backends). This
// machine's speed still swings by half within a second, so rounds with and without the
// explanation alternate (off-on, on-off, …) and the cost is the median of 21 adjacent pairs'
// ratios.
for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: frame budget: what explains the walk costs at most a fifth more main-thread time per frame`, async () => {
    const { browser, page } = await open(backend);
    try {
      // Paused, so that the page's own frames leave the main thread and the GPU idle between
      // rounds.
      await page.click('#play');
      await frames(page, 5);
      const round = (on) => page.evaluate((on) => window.wasmBindings.carausius_bench_frames(30, 60, on), on);
      await round(true);
      const pairs = [];
      for (let k = 0; k < 21; k++) {
        const m = {};
        for (const on of k % 2 ? [true, false] : [false, true]) m[on] = await round(on);
        pairs.push([m[false], m[true]]);
      }
      const sum = (parts) => parts.reduce((a, b) => a + b, 0);
      const median = (xs) => [...xs].sort((a, b) => a - b)[(xs.length - 1) / 2];
      const ratios = pairs.map(([o, w]) => sum(w) / sum(o));
      const ratio = median(ratios), off = median(pairs.map(([o]) => sum(o)));
      const middle = pairs[ratios.indexOf(ratio)];
      const fixed = (xs) => xs.map((v) => Number(v.toFixed(2)));
      figures[`frame_budget_${backend}`] = {
        without_ms: Number(off.toFixed(2)), with_ms: Number((ratio * off).toFixed(2)),
        parts_without: fixed(middle[0]), parts_with: fixed(middle[1]),
        ratio: Number(ratio.toFixed(3)),
        ratios_range: fixed([Math.min(...ratios), Math.max(...ratios)]),
      };
      assert.ok(ratio <= 1.2, `main-thread ms per frame: ${off.toFixed(2)} without, ratio ${ratio.toFixed(3)} with (pairs ${fixed(ratios)})`);
    } finally { await browser.close(); }
  });
}
