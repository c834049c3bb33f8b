// End-to-end tests of going back through the history, in Debian's Chromium on WebGPU and on
// WebGL2: hold a leg, walk on, scrub back into the hold on the timeline (a click, a drag and
// the keys), and the held leg is flat in the step pattern and in place in the 3D view while
// another leg moves; then go on from there, and back to live.
//
//   (cd tests/e2e && node --test history.test.mjs)        after scripts/build-page.sh

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { serveDist } from './serve.mjs';
import { open as openPage, points, frames, patience } from './browser.mjs';

let server, base;
before(async () => {
  ({ server, base } = await serveDist());
});
after(() => server?.close());

/// The page served here, with WebGPU or WebGL2 (`browser.mjs`).
const open = (backend, options) => openPage(base, backend, '', '', options);

for (const backend of ['webgpu', 'webgl']) {
  test(`${backend}: scrubbing to a hold shows the held leg flat in the step pattern and in place in 3D; go on; back to live`, async () => {
    const { browser, page, errors, state, at, forward } = await open(backend);
    try {
      assert.equal((await state()).renderer, backend === 'webgpu' ? 'WebGPU' : 'WebGL2');
      // At 7.7 s (so that the step pattern's 6 s lie within the run), hold R2 for 2 s by clicking
      // it in the side view (paused, so that the click finds it). Paused first and run to that
      // time, so that the hold comes at the same step whatever the page's start-up took. 7.7 s
      // is the middle of R2's power stroke (7.55-7.92 s): held there, as in Fig. 4a, the others
      // step on (4-5 steps each in the 2 s) and support holds. Held in its return stroke (as at
      // 8.0 s, 7.92-8.02 s), R2 keeps R1 from lifting by rule 1 for the whole hold (see
      // `carausius run --at 8:h=R2:2 --csv -`).
      if ((await state()).playing) await page.click('#play');
      await page.evaluate(() => window.wasmBindings.carausius_run_to(7.7));
      await page.click('#view-side');
      await page.fill('#hold-duration', '2');
      await frames(page);
      const [lx, ly] = await at('R2');
      const view = await page.locator('#view').boundingBox();
      await page.mouse.click(view.x + lx, view.y + ly);
      await frames(page);
      let s = await state();
      assert.ok(s.held.includes('R2'), `held: ${s.held}`);
      const hold = Number((await page.textContent('#status')).match(/at t = ([\d.]+) s/)[1]);
      // Walk on, past the hold.
      await forward(6);
      await frames(page);
      const live = (await state()).t;
      assert.equal((await state()).scrubbing, false);
      assert.equal(await page.locator('#history-bar').isVisible(), false, 'no history buttons while live');

      // The timeline's time axis, from two of its marks: the hold and the cursor at the live end.
      const timeline = page.locator('#timeline svg');
      const markX = Number(await page.getAttribute('#timeline svg line.mark[data-kind="hold"]', 'x1'));
      const cursor = page.locator('#timeline svg line.history-cursor');
      const liveX = Number(await cursor.getAttribute('x1'));
      assert.equal(Number(await cursor.getAttribute('data-t')).toFixed(2), live.toFixed(2), 'the cursor at the live end');
      const box = await timeline.boundingBox();
      const scale = box.width / 720;
      const xOf = (t) => (markX + (t - hold) * (liveX - markX) / (live - hold)) * scale;
      const y = box.height / 2;

      // A click inside the hold: paused there, the plots end at that moment.
      const t1 = hold + 0.8, t2 = hold + 1.6;
      await timeline.click({ position: { x: xOf(t1), y } });
      await frames(page);
      s = await state();
      assert.equal(s.scrubbing, true);
      assert.equal(s.playing, false);
      assert.ok(Math.abs(s.shown_t - t1) < 0.03, `shown ${s.shown_t}, clicked ${t1}`);
      assert.equal(s.t, live, 'the live run left alone');
      assert.match(await page.textContent('#status'), /^Viewing t = \d+\.\d\d s \(paused\)$/);
      assert.equal(await page.locator('#history-bar').isVisible(), true, 'Go on / Back to live shown');
      assert.equal(Number(await page.getAttribute('#timeline', 'aria-valuenow')).toFixed(2), s.shown_t.toFixed(2));
      assert.match(await page.getAttribute('#timeline', 'aria-valuetext'), /viewing the past/);
      assert.equal(Number(await cursor.getAttribute('data-t')).toFixed(2), s.shown_t.toFixed(2), 'the cursor at the moment shown');
      const shownA = s.shown_t;

      // The step pattern ends at the moment shown; across the hold the R2 row is flat (no swing)
      // while the others step.
      const trace = async (leg) => points(await page.getAttribute(`#step-pattern svg path.leg-trace[data-leg="${leg}"]`, 'd'));
      const inHold = (pts) => {
        const [x0, x1] = [pts[0][0], pts[pts.length - 1][0]];
        const tOf = (x) => shownA - 6 + (x - x0) / (x1 - x0) * 6;
        return pts.filter(([x]) => tOf(x) > hold + 0.1 && tOf(x) < shownA - 0.05).map(([, y]) => y);
      };
      const r2 = inHold(await trace('R2'));
      assert.ok(r2.length >= 15, `R2 points in the hold: ${r2.length}`);
      assert.ok(Math.max(...r2) - Math.min(...r2) < 0.2, `R2 flat in the hold: ${Math.min(...r2)}…${Math.max(...r2)}`);
      for (const leg of ['L1', 'R1', 'L3']) {
        const ys = inHold(await trace(leg));
        assert.ok(Math.max(...ys) - Math.min(...ys) > 5, `${leg} steps meanwhile`);
      }

      // A drag further into the hold, through six moments: R2's tarsus in place on screen while
      // the others step.
      const legs = ['L1', 'L2', 'L3', 'R1', 'R2', 'R3'];
      const tarsi = async () => Promise.all(legs.map((l) => at(`${l}.tarsus`)));
      const seen = [await tarsi()];
      await timeline.scrollIntoViewIfNeeded();
      const drag = await timeline.boundingBox();
      await page.mouse.move(drag.x + xOf(t1), drag.y + y);
      await page.mouse.down();
      for (let k = 1; k <= 5; k++) {
        await page.mouse.move(drag.x + xOf(t1 + (t2 - t1) * k / 5), drag.y + y);
        await frames(page);
        seen.push(await tarsi());
      }
      await page.mouse.up();
      await frames(page);
      s = await state();
      assert.ok(Math.abs(s.shown_t - t2) < 0.03, `dragged to ${s.shown_t}, meant ${t2}`);
      // How far each tarsus gets on screen from where it was at the first moment.
      const spread = legs.map((_, i) => Math.max(...seen.map((p) => Math.hypot(p[i][0] - seen[0][i][0], p[i][1] - seen[0][i][1]))));
      const held = spread[4], stepping = Math.max(...spread.filter((_, i) => i !== 4));
      console.log(`${backend}: R2 held at ${hold} s; over ${(t2 - t1).toFixed(1)} s of the hold its tarsus moved at most ${held.toFixed(1)} px on screen, the others ${spread.filter((_, i) => i !== 4).map((v) => v.toFixed(0)).join(', ')} px`);
      // The camera follows the body and the held tarsus is carried with it (a held leg is not
      // stepped); it moves on screen only as the body sinks and tilts a little (about a mm)
      // while the other legs carry it, where a stepping tarsus moves a whole stroke.
      assert.ok(stepping > 30, `the other legs step: ${spread}`);
      assert.ok(held < 0.2 * stepping, `R2 in place: ${held} px, the others up to ${stepping} px`);

      // The keys of the slider.
      await page.focus('#timeline');
      await page.keyboard.press('ArrowLeft');
      s = await state();
      assert.ok(Math.abs(s.shown_t - (t2 - 0.1)) < 0.03, `ArrowLeft: ${s.shown_t}`);
      await page.keyboard.press('Shift+ArrowRight');
      s = await state();
      assert.ok(Math.abs(s.shown_t - (t2 + 0.9)) < 0.03, `Shift+ArrowRight: ${s.shown_t}`);
      await page.keyboard.press('Home');
      s = await state();
      assert.equal(s.shown_t, s.history[0], 'Home: the oldest moment kept');

      // What a scrub costs on the main thread (a replay from the nearest snapshot and every
      // plot redrawn): from 0.9 s, 20 times 5 s up or down, each 0.9 s of simulation from the
      // nearest snapshot (at most 1 s).
      const scrubMs = await page.evaluate(() => {
        const el = document.getElementById('timeline');
        for (let k = 0; k < 9; k++) el.dispatchEvent(new KeyboardEvent('keydown', { key: 'ArrowRight', bubbles: true }));
        const t0 = performance.now();
        for (let k = 0; k < 20; k++) el.dispatchEvent(new KeyboardEvent('keydown', { key: k % 2 ? 'PageDown' : 'PageUp', bubbles: true }));
        return (performance.now() - t0) / 20;
      });
      console.log(`${backend}: one scrub (replay and every plot) ${scrubMs.toFixed(2)} ms; history ${((await state()).history_bytes / 2 ** 20).toFixed(2)} MB`);

      // Back to live: the live run's end as it was, paused as before scrubbing.
      await page.click('#back-to-live');
      await frames(page);
      s = await state();
      assert.equal(s.scrubbing, false);
      assert.equal(s.t, live);
      assert.equal(s.shown_t, live);
      assert.equal(s.playing, false);
      assert.equal(await page.locator('#history-bar').isVisible(), false);

      // Into the hold again, and go on from there: the run from that moment, playing, its link
      // without the interventions after it.
      await timeline.click({ position: { x: xOf(t1), y } });
      await frames(page);
      const from = (await state()).shown_t;
      await page.click('#go-on');
      await frames(page);
      s = await state();
      assert.equal(s.scrubbing, false);
      assert.equal(s.playing, true);
      // From that moment (the status says which, as the run went on from it; how far it has
      // walked since depends on how fast the machine draws its frames).
      assert.ok(s.t >= from, `going on from ${from}: ${s.t}`);
      assert.ok(s.held.includes('R2'), 'the hold made before that moment stays');
      const status = await page.textContent('#status');
      const said = Number(status.match(/going on from t = ([0-9.]+) s/)?.[1]);
      assert.ok(Math.abs(said - from) <= 0.005, `going on from ${from}: ${status}`);
      await page.waitForFunction((t) => window.wasmBindings.carausius_state().t > t, s.t, { timeout: patience }).catch(() => {});
      assert.ok((await state()).t > s.t, 'walking on');
      assert.deepEqual(errors, [], 'no console errors');
    } finally { await browser.close(); }
  });
}
