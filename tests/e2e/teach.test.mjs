// End-to-end tests of what the page teaches: the presets of Figs. 4a, 4b and 5 play into their
// key moment and pause with the event on screen, on WebGPU and on WebGL2; and the texts that
// said what the page did not do.
//
//   (cd tests/e2e && node --test teach.test.mjs)        after scripts/build-page.sh

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { serveDist } from './serve.mjs';
import { open as openPage, points, frames, patience } from './browser.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const artifacts = path.join(here, 'artifacts');

let server, base;
before(async () => {
  fs.mkdirSync(artifacts, { recursive: true });
  ({ server, base } = await serveDist());
});
after(() => server?.close());

/// The page served here, with WebGPU or WebGL2 (`browser.mjs`).
const open = (backend, options) => openPage(base, backend, '', '', options);

/// The step pattern's trace of `leg`: its points, and its box on the screen.
async function trace(page, leg) {
  return page.$eval(`#step-pattern path.leg-trace[data-leg="${leg}"]`, (p) => {
    const r = p.getBoundingClientRect();
    return { d: p.getAttribute('d'), top: r.top, bottom: r.bottom, left: r.left, right: r.right };
  });
}

/// The step pattern's time axis: pixel per second and the time at x, from its tick labels.
async function timeAxis(page) {
  const ticks = await page.$$eval('#step-pattern svg text[text-anchor="middle"]', (ts) => ts
    .map((t) => ({ x: Number(t.getAttribute('x')), v: Number(t.textContent) }))
    .filter((t) => Number.isFinite(t.v)));
  const [a, b] = [ticks[0], ticks[ticks.length - 1]];
  const perSecond = (b.x - a.x) / (b.v - a.v);
  return { first: a.v, at: (x) => a.v + (x - a.x) / perSecond, perSecond };
}

/// Opens preset `id` at playback rate 4 (so the walk reaches its moment sooner; the moment
/// itself always plays at 0.25×) and waits until the page pauses there.
async function playInto(page, state, id) {
  await page.fill('#rate', '4');
  await page.dispatchEvent('#rate', 'change');
  await page.selectOption('#preset', id);
  await page.waitForFunction(() => /^Slowed to 0\.25×/.test(document.getElementById('moment').textContent), null, { timeout: patience });
  assert.equal(Number(await page.inputValue('#rate')), 0.25, `${id}: slowed to 0.25×`);
  await page.waitForFunction(() => !window.wasmBindings.carausius_state().playing, null, { timeout: 2 * patience });
  await frames(page);
  const s = await state();
  assert.match(await page.textContent('#moment'), /Press play to go on\.$/, `${id}: the line says what to look at`);
  assert.equal(await page.isHidden('#moment'), false);
  assert.equal(await page.textContent('#play'), 'Play');
  assert.equal(Number(await page.inputValue('#rate')), 4, `${id}: the user's rate is back`);
  return s;
}

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: fig4a, fig4b and fig5 pause at their key moment with its event on screen`, async () => {
    const { browser, page, errors, state } = await open(backend);
    try {
      // Fig. 4a: R2 held from 6.43 to 6.93 s; paused at 7.6 s with its flat row in view.
      let s = await playInto(page, state, 'fig4a');
      assert.ok(Math.abs(s.t - 7.6) < 0.002, `paused at ${s.t}`);
      const axis = await timeAxis(page);
      const r2 = await trace(page, 'R2');
      assert.ok(r2.bottom <= 1000 && r2.top >= 0, 'R2\'s row is on the screen');
      // The longest stretch of R2's trace at one height, in seconds, and where it lies.
      const pts = points(r2.d);
      let best = { len: 0, from: 0 };
      for (let i = 0, j = 0; i < pts.length; i = j) {
        j = i + 1;
        while (j < pts.length && Math.abs(pts[j][1] - pts[i][1]) < 0.05) j++;
        const len = (pts[j - 1][0] - pts[i][0]) / axis.perSecond;
        if (len > best.len) best = { len, from: axis.at(pts[i][0]) };
      }
      assert.ok(best.len > 0.4, `R2's flat stretch lasts ${best.len.toFixed(2)} s`);
      assert.ok(Math.abs(best.from - 6.43) < 0.1, `and begins at ${best.from.toFixed(2)} s`);
      const others = points((await trace(page, 'L2')).d).filter(([x]) => Math.abs(axis.at(x) - 6.7) < 0.25);
      assert.ok(new Set(others.map(([, y]) => y)).size > 5, 'L2 walks on meanwhile');
      await page.screenshot({ path: path.join(artifacts, `fig4a-moment-${backend}.png`) });
      const keyMarks = await page.$$eval('#timeline svg line.mark[data-kind="key moment"]', (ls) => ls.map((l) => Number(l.dataset.t)));
      assert.deepEqual(keyMarks, [6, 7.6], 'the timeline marks the moment');

      // Play goes on, at the user's rate, and the line goes.
      await page.click('#play');
      await page.waitForFunction(() => window.wasmBindings.carausius_state().t > 7.7, null, { timeout: patience }).catch(() => {});
      assert.ok((await state()).t > 7.7);
      assert.equal(await page.isHidden('#moment'), true);

      // Fig. 4b: the hard start, slowed from t = 0, paused at 3 s: every leg's first steps in view.
      s = await playInto(page, state, 'fig4b');
      assert.ok(Math.abs(s.t - 3) < 0.002, `paused at ${s.t}`);
      const start = await timeAxis(page);
      assert.equal(start.first, 0, 'the step pattern begins at the start');
      for (const leg of ['L1', 'L2', 'L3', 'R1', 'R2', 'R3']) {
        const p = points((await trace(page, leg)).d);
        // Return strokes: the trace turns from falling to rising (return stroke up: y falls).
        let strokes = 0;
        for (let i = 2; i < p.length; i++) {
          if (p[i][1] < p[i - 1][1] - 0.2 && !(p[i - 1][1] < p[i - 2][1] - 0.2)) strokes++;
        }
        assert.ok(strokes >= 5, `${leg}: ${strokes} steps from the start`);
      }
      await page.locator('#step-pattern').screenshot({ path: path.join(artifacts, `fig4b-moment-${backend}.png`) });

      // Fig. 5: the climb, paused at 4.6 s: every leg's touchdown on the box marked.
      s = await playInto(page, state, 'fig5');
      assert.ok(Math.abs(s.t - 4.6) < 0.002, `paused at ${s.t}`);
      const contacts = await page.$$eval('#timeline svg line.mark[data-kind="terrain contact"]', (ls) => ls.map((l) => Number(l.dataset.t)));
      const legs = await page.$$eval('#timeline svg line.mark[data-kind="terrain contact"]', (ls) => ls.map((l) => l.getAttribute('y1')));
      assert.ok(contacts.length >= 6 && contacts.every((t) => t > 1 && t < 4.6), `touchdowns on the box: ${contacts}`);
      assert.equal(new Set(legs).size, 6, 'in every leg\'s row');
      await page.locator('#view').screenshot({ path: path.join(artifacts, `fig5-moment-${backend}.png`) });
      assert.deepEqual(errors, []);
    } finally { await browser.close(); }
  });
}

test('texts: the start-and-ground settings say they restart the walk, and do; fig3b says what the metrics show; no-targeting shows footprints', async () => {
  const { browser, page, errors, state, forward, pause, runTo } = await open('webgl');
  try {
    const legend = await page.textContent('fieldset:has(#seed) legend');
    assert.match(legend, /restarts the walk/);
    assert.doesNotMatch(legend, /reset/);
    await forward(3);
    assert.ok((await state()).t > 3);
    await page.fill('#seed', '7');
    await page.dispatchEvent('#seed', 'change');
    assert.ok((await state()).t < 0.5, 'a new seed restarts the walk at once');
    // Legs lost: the menu restarts the walk without them; their rows read "lost".
    await forward(3);
    await page.selectOption('#without', 'L2+R2');
    const lost = await state();
    assert.ok(lost.t < 0.5 && lost.link.includes('without=L2+R2'), `restarted without L2 and R2: ${lost.link}`);
    await forward(4);
    await frames(page);
    assert.equal(await page.locator('#step-pattern path.leg-trace').count(), 4);
    assert.equal(await page.locator('#step-pattern text', { hasText: /^lost$/ }).count(), 2);
    await page.selectOption('#without', 'none');
    assert.ok(!(await state()).link.includes('without'), 'all six legs again');
    // Steering: a turns left by a step, d right, s straight on; the slider and its text follow.
    await page.evaluate(() => document.activeElement?.blur());
    await page.keyboard.press('a');
    await page.keyboard.press('a');
    await frames(page);
    assert.match((await state()).link, /at=[\d.]+:turn=2$/);
    assert.match(await page.textContent('#turn-value'), /^left, 2 1\/m \(radius 500 mm\)$/);
    assert.equal(await page.inputValue('#turn'), '2');
    await page.keyboard.press('s');
    await frames(page);
    assert.equal(await page.textContent('#turn-value'), 'straight');

    await page.selectOption('#preset', 'fig3b');
    // Paused, the metrics at 12 s of the preset's walk.
    await pause();
    await runTo(12);
    assert.equal(await page.textContent('#in-swing'), '3');
    assert.match(await page.textContent('#caption'), /mostly two at a time and for moments three/);

    assert.equal(await page.isChecked('#trails'), false);
    await page.selectOption('#preset', 'no-targeting');
    assert.match(await page.textContent('#caption'), /touchdown points spread/);
    assert.equal(await page.isChecked('#trails'), true, 'its footprints are on');

    // The terrain's fields show the experiment's own terrain, never an earlier one's.
    await page.selectOption('#preset', 'fig5');
    assert.equal(await page.inputValue('#terrain'), 'obstacle');
    assert.equal(await page.isDisabled('#terrain-x0'), false);
    assert.equal(await page.textContent('#terrain-size-name'), 'height');
    const box = await page.inputValue('#terrain-x0');
    await page.selectOption('#preset', 'fig3a');
    assert.equal(await page.inputValue('#terrain'), 'flat');
    for (const id of ['#terrain-x0', '#terrain-length', '#terrain-size']) {
      assert.equal(await page.isDisabled(id), true, `${id} is not a setting of flat ground`);
    }
    await page.selectOption('#preset', 'fig2');
    assert.equal(await page.textContent('#terrain-size-name'), 'depth');
    assert.notEqual(await page.inputValue('#terrain-x0'), box, "the hole's own x0, not the box's");
    assert.deepEqual(errors, []);
  } finally { await browser.close(); }
});
