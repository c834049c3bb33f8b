// End-to-end tests of the classroom: compare mode, lessons, the embedded view in a page of
// another origin, a phone, offline after the first load, and axe-core on every view.
//
//   (cd tests/e2e && node --test classroom.test.mjs)      after scripts/build-page.sh
//
// SCREENSHOTS=dir writes the screenshots of docs/page.md there.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, serveDist } from './serve.mjs';
import { launch, newPage, ready, frames, patience, axe } from './browser.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const lessonsDir = path.resolve(here, '../../lessons');
const shots = process.env.SCREENSHOTS;

let server, base, browser;
before(async () => {
  ({ server, base } = await serveDist());
  browser = await launch('webgl');
  if (shots) fs.mkdirSync(shots, { recursive: true });
});
after(async () => { await browser?.close(); server?.close(); });

/// A fresh page (own context, `browser.mjs`) at `url`, with the context `options`.
async function open(url, options = {}) {
  const { context, page, errors } = await newPage(browser, { viewport: { width: 1280, height: 1000 }, ...options });
  await page.goto(url);
  await ready(page);
  return { context, page, errors };
}

const classroom = (page) => page.evaluate(() => window.wasmBindings.carausius_classroom());
const runTo = (page, t) => page.evaluate((x) => window.wasmBindings.carausius_run_to(x), t);
const pause = async (page) => {
  const s = await page.evaluate(() => window.wasmBindings.carausius_state());
  if (s.playing) await page.evaluate(() => document.getElementById('play').click());
};

test('compare: rule 1 off on B changes B, not A; the link reopens both', async () => {
  const { context, page, errors } = await open(base);
  try {
    await page.click('#compare');
    await page.selectOption('#side', 'b');
    await page.uncheck('#rule1');
    await pause(page);
    await runTo(page, 14);
    const s = await classroom(page);
    assert.ok(s.b, 'compare mode has insect B');
    assert.equal(s.a.t, s.b.t, 'one clock');
    assert.match(s.b.link, /off=1/);
    assert.doesNotMatch(s.a.link, /off=|at=/, 'A is unchanged');
    assert.notEqual(s.a.digest, s.b.digest, 'B walks differently');
    const [svgA, svgB] = await Promise.all(['#step-pattern', '#step-pattern-b'].map((id) => page.innerHTML(id)));
    assert.notEqual(svgA, svgB, 'the step patterns differ');
    assert.match(await page.textContent('#step-pattern-b-text'), /^B: \w+ gait; .* lift in turn/);
    // Both patterns on one time axis, in pixels: the same box, the same ticks at the same places.
    const axes = await page.evaluate(() => ['#step-pattern svg', '#step-pattern-b svg'].map((q) => {
      const svg = document.querySelector(q);
      const b = svg.getBoundingClientRect();
      const ticks = [...svg.querySelectorAll('text')].filter((t) => /^\d+(\.\d+)?$/.test(t.textContent))
        .map((t) => [t.textContent, Math.round(t.getBoundingClientRect().x)]);
      return { x: Math.round(b.x), width: Math.round(b.width), ticks };
    }));
    assert.ok(axes[0].ticks.length >= 4, JSON.stringify(axes[0]));
    assert.deepEqual(axes[1], axes[0], 'A and B on one time axis');
    // The difference in words, not in the link's syntax.
    const label = await page.textContent('#compare-difference');
    assert.match(label, /B: rule 1 off from \d+\.\d s/);
    assert.doesNotMatch(label, /=|defaults/);
    if (shots) await page.screenshot({ path: path.join(shots, 'compare.png') });
    await axe(page, 'compare mode');
    // A alone walks exactly as A in the comparison.
    const alone = await open(base + '#' + s.a.link);
    await pause(alone.page);
    await runTo(alone.page, s.a.t);
    assert.equal((await classroom(alone.page)).a.digest, s.a.digest, 'the same step pattern on A');
    await alone.context.close();
    // The link reopens both.
    await page.waitForFunction(() => location.hash.includes('&vs&'));
    const url = page.url();
    assert.ok(url.includes('&vs&'), `the link carries both: ${url}`);
    const again = await open(url);
    await pause(again.page);
    await runTo(again.page, s.a.t);
    const r = await classroom(again.page);
    assert.equal(r.a.digest, s.a.digest, 'A reopens');
    assert.equal(r.b?.digest, s.b.digest, 'B reopens');
    assert.equal(await again.page.isVisible('#step-pattern-b'), true);
    await again.context.close();
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('compare at 1280×800: both step patterns in the first screen, the margins of both, B beside A in every view', async () => {
  const { context, page, errors } = await open(base, { viewport: { width: 1280, height: 800 } });
  try {
    await page.click('#compare');
    await pause(page);
    await runTo(page, 7);
    await frames(page);
    const boxes = await page.evaluate(() => ['#step-pattern svg', '#step-pattern-b svg'].map((q) => {
      const svg = document.querySelector(q);
      const b = svg.getBoundingClientRect();
      const px = Math.min(...[...svg.querySelectorAll('text')].map((t) => parseFloat(t.getAttribute('font-size')) * svg.getScreenCTM().a));
      return { top: b.top + scrollY, bottom: b.bottom + scrollY, width: b.width, px };
    }));
    for (const [k, b] of boxes.entries()) {
      assert.ok(b.top >= 0 && b.bottom <= 800, `step pattern ${'AB'[k]} within the first screen: ${JSON.stringify(b)}`);
      assert.ok(b.px >= 10, `its text at ${b.px.toFixed(1)} px`);
    }
    assert.equal(boxes[0].width, boxes[1].width, 'the same width');
    await page.evaluate(() => window.scrollTo(0, 0));
    const margin = await page.innerHTML('#margin');
    assert.match(margin, />A<\/text>/, 'the margin of A');
    assert.match(margin, />B<\/text>/, 'and of B, on the same axes');
    // In each view both insects' labels are on the canvas and apart.
    for (const view of ['side', 'top', 'orbit']) {
      await page.click(`#view-${view}`);
      await frames(page);
      const tags = await page.evaluate(() => {
        const c = document.getElementById('view').getBoundingClientRect();
        return [...document.querySelectorAll('#view-labels .insect')].map((e) => {
          const r = e.getBoundingClientRect();
          return { shown: !e.hidden, inside: r.left >= c.left && r.right <= c.right && r.top >= c.top && r.bottom <= c.bottom, x: r.x, y: r.y, w: r.width, h: r.height };
        });
      });
      assert.ok(tags.every((t) => t.shown && t.inside), `${view}: A and B labelled in the view ${JSON.stringify(tags)}`);
      const [a, b] = tags;
      const apart = a.x + a.w <= b.x || b.x + b.w <= a.x || a.y + a.h <= b.y || b.y + b.h <= a.y;
      assert.ok(apart, `${view}: A's and B's labels apart ${JSON.stringify(tags)}`);
    }
    if (shots) await page.screenshot({ path: path.join(shots, 'compare-1280x800.png') });
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('a lesson: every step sets up its experiment, and the link to step 3 opens step 3', async () => {
  const lesson = JSON.parse(fs.readFileSync(path.join(lessonsDir, 'paper.json'), 'utf8'));
  const { context, page, errors } = await open(base + '?lesson=paper');
  try {
    for (const [k, step] of lesson.steps.entries()) {
      const s = await classroom(page);
      assert.equal(s.step, k + 1);
      assert.match(await page.textContent('#lesson-step'), new RegExp(`step ${k + 1} of ${lesson.steps.length}: `));
      assert.equal(await page.textContent('#lesson-question'), step.question);
      if (step.preset) assert.equal(await page.inputValue('#preset'), step.preset, `step ${k + 1}`);
      else if (step.link.includes('mystery=')) assert.ok(s.url.endsWith(`#${step.link}`), `step ${k + 1}: the page's link keeps the mystery hidden: ${s.url}`);
      else assert.equal(s.a.link, step.link, `step ${k + 1}`);
      assert.equal(s.b?.link ?? null, step.b ?? null, `step ${k + 1}: B`);
      assert.ok(s.a.t < 1.5, `step ${k + 1} starts from t = 0`);
      await pause(page);
      await runTo(page, step.watch_at + 0.05);
      await frames(page);
      assert.match(await page.getAttribute('#lesson-watch', 'class'), /now/, `step ${k + 1}: the moment to watch`);
      // The lesson stands beside the view, and the plot the step asks about is in the first
      // screen (1280 × 1000): the tarsus path for Fig. 2, the step pattern otherwise.
      const plot = step.preset === 'fig2' ? '#tarsus-path svg' : '#step-pattern svg';
      const place = await page.evaluate((q) => ({
        view: document.getElementById('view').getBoundingClientRect().top + scrollY,
        plot: document.querySelector(q).getBoundingClientRect().bottom + scrollY,
      }), plot);
      assert.ok(place.view < 260, `step ${k + 1}: the 3D view at ${place.view}`);
      assert.ok(place.plot <= 1000, `step ${k + 1}: ${plot} ends at ${place.plot}`);
      if (k === 2) {
        await page.click('#lesson-answer summary');
        assert.equal(await page.isVisible('#lesson-seen'), true);
        if (shots) await page.screenshot({ path: path.join(shots, 'lesson.png') });
        await axe(page, 'a lesson');
      }
      if (k + 1 < lesson.steps.length) await page.click('#lesson-next');
    }
    assert.equal(await page.isDisabled('#lesson-next'), true);
    await page.click('#lesson-back');
    assert.equal((await classroom(page)).step, lesson.steps.length - 1);
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
  const three = await open(base + '?lesson=paper&step=3');
  try {
    assert.equal((await classroom(three.page)).step, 3);
    assert.equal(await three.page.inputValue('#preset'), lesson.steps[2].preset);
    await three.page.waitForFunction(() => location.hash.startsWith('#v2'));
    assert.match(three.page.url(), /lesson=paper&step=3#v2/, 'the link keeps lesson and step');
  } finally { await three.context.close(); }
});

test('embed: the view plays inside an <iframe> of another origin and asks for nothing else', async () => {
  let src = '';
  const host = await serve(() => `<!doctype html><html lang="en"><title>A course</title><h1>A course page</h1>${src}</html>`);
  const other = `http://127.0.0.1:${host.address().port}/`;
  const { context, page, errors } = await open(base + '?lesson=paper&step=3');
  try {
    await page.click('.share summary');
    await page.waitForFunction(() => document.getElementById('embed-code').value.includes('#v2'));
    src = await page.inputValue('#embed-code');
    assert.match(src, /^<iframe src="http:\/\/127\.0\.0\.1:\d+\/\?embed#v2[^"]*"/);
    assert.doesNotMatch(src, /lesson=/, 'the embed shows the experiment, not the lesson');
    assert.ok((await page.inputValue('#share-link')).includes('lesson=paper&step=3'));
  } finally { await context.close(); }
  const { context: course, page: page2 } = await newPage(browser, { viewport: { width: 900, height: 800 } });
  const requests = [];
  course.on('request', (r) => requests.push(r.url()));
  try {
    await page2.goto(other);
    const frame = await (await page2.waitForSelector('iframe')).contentFrame();
    await ready(frame);
    const t0 = (await frame.evaluate(() => window.wasmBindings.carausius_state())).t;
    await frame.waitForFunction((t0) => window.wasmBindings.carausius_state().t > t0, t0, { timeout: patience }).catch(() => {});
    const t1 = (await frame.evaluate(() => window.wasmBindings.carausius_state())).t;
    assert.ok(t1 > t0, `it plays: ${t0} → ${t1}`);
    assert.equal(await frame.isVisible('#view'), true);
    assert.equal(await frame.isVisible('#step-pattern'), true);
    assert.equal(await frame.isVisible('#controls'), false, 'no controls');
    const box = await frame.$eval('#view', (c) => c.getBoundingClientRect().width);
    const inner = await frame.evaluate(() => window.innerWidth);
    assert.ok(box <= inner, 'sized to its frame');
    // At the size the Share box offers, the whole step pattern is in the frame, its text 11 px
    // or more.
    const plot = await frame.evaluate(() => {
      const svg = document.querySelector('#step-pattern svg');
      const b = svg.getBoundingClientRect();
      const px = Math.min(...[...svg.querySelectorAll('text')].map((t) => parseFloat(t.getAttribute('font-size')) * svg.getScreenCTM().a));
      return { right: b.right, bottom: b.bottom, px, w: innerWidth, h: innerHeight };
    });
    assert.equal(plot.w, 720);
    assert.ok(plot.px >= 11, `the plot's text at ${plot.px.toFixed(1)} px`);
    assert.ok(plot.right <= plot.w + 0.5 && plot.bottom <= plot.h + 0.5, `the step pattern within the frame: ${JSON.stringify(plot)}`);
    await frame.click('#embed-play');
    assert.equal((await frame.evaluate(() => window.wasmBindings.carausius_state())).playing, false);
    assert.equal(await frame.textContent('#embed-play'), 'Play');
    const full = await frame.getAttribute('#full-page', 'href');
    assert.ok(full.startsWith(base) && !full.includes('embed'), `open the full page: ${full}`);
    const origins = new Set(requests.map((u) => new URL(u).origin));
    assert.deepEqual([...origins].sort(), [new URL(base).origin, new URL(other).origin].sort(), 'no request beyond the page\'s own files');
    if (shots) await page2.screenshot({ path: path.join(shots, 'embed.png') });
    await axe(frame, 'the embed view');
    assert.deepEqual(errors, []);
  } finally { await course.close(); host.close(); }
});

test('a phone: the 3D view in the first screen, controls in a drawer, a leg held only on a long press', async () => {
  const { context, page, errors } = await open(base, {
    viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2,
  });
  try {
    const view = await page.$eval('#view', (c) => c.getBoundingClientRect().toJSON());
    assert.ok(view.top >= 0 && view.bottom <= 844 && view.height >= 200, `3D view within the first screen: ${JSON.stringify(view)}`);
    assert.equal(await page.isVisible('#controls'), false, 'controls wait in the drawer');
    const order = await page.evaluate(() => ['#step-pattern', '.plot-bar'].map((q) => document.querySelector(q).getBoundingClientRect().top));
    assert.ok(order[0] > view.bottom && order[0] < order[1], `the step pattern right under the view: ${order}`);
    assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= 390), 'nothing wider than the screen');
    // Play and pause at hand under the view; the step pattern shows its live end.
    assert.equal(await page.isVisible('#embed-play'), true, 'a play button under the view');
    assert.ok(await page.$eval('#step-pattern', (e) => e.scrollLeft + e.clientWidth >= e.scrollWidth - 2), 'the step pattern at its live end');
    await page.tap('#drawer');
    assert.equal(await page.isVisible('#controls'), true);
    const panel = await page.$eval('#controls', (e) => e.getBoundingClientRect().top);
    assert.ok(panel > -2 && panel < 844 / 2, `the drawer brought into sight: its top at ${panel}`);
    // Text at least 12 px, targets at least 24 px, for everything shown.
    const small = await page.evaluate(() => {
      const out = [];
      const shown = (e) => e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
      for (const e of document.querySelectorAll('body *')) {
        if (!shown(e) || e.closest('svg')) continue;
        const own = [...e.childNodes].some((n) => n.nodeType === 3 && n.textContent.trim());
        if (own && parseFloat(getComputedStyle(e).fontSize) < 12) out.push(`text ${e.id || e.tagName} ${getComputedStyle(e).fontSize}`);
        if (e.matches('button, select, input, textarea, summary, a[href]')) {
          const r = e.getBoundingClientRect();
          if (r.width < 24 || r.height < 24) out.push(`target ${e.id || e.tagName} ${r.width}×${r.height}`);
        }
      }
      for (const t of document.querySelectorAll('.plot svg text')) {
        if (!shown(t)) continue;
        const px = parseFloat(t.getAttribute('font-size') ?? '12') * Math.hypot(t.getScreenCTM().a, t.getScreenCTM().b);
        if (px < 11.95) { out.push(`plot text "${t.textContent}" ${px.toFixed(1)} px`); break; }
      }
      return out;
    });
    assert.deepEqual(small, [], 'text ≥ 12 px and targets ≥ 24 px');
    await page.tap('#drawer');
    // One pose for every run, however long the checks above took (a slow machine may have
    // walked past it): the walk opened afresh, paused, then run to 4 s.
    await page.evaluate(() => { location.hash = '#v2&s=40'; });
    await page.waitForFunction(() => window.wasmBindings.carausius_state().t < 2);
    await pause(page);
    await runTo(page, 4);
    await frames(page);
    const [x, y] = await page.evaluate(() => window.wasmBindings.carausius_screen_position('L2'));
    const c = await page.$eval('#view', (e) => e.getBoundingClientRect().toJSON());
    const at = { x: c.left + x, y: c.top + y };
    await page.touchscreen.tap(at.x, at.y);
    await frames(page);
    assert.deepEqual((await page.evaluate(() => window.wasmBindings.carausius_state())).held, [], 'a tap holds no leg');
    // Measured again for the press: the page may have moved since (a line above the view that
    // changed its length).
    const [x2, y2] = await page.evaluate(() => window.wasmBindings.carausius_screen_position('L2'));
    const c2 = await page.$eval('#view', (e) => e.getBoundingClientRect().toJSON());
    const press = { x: c2.left + x2, y: c2.top + y2 };
    const cdp = await context.newCDPSession(page);
    const touch = (type) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : [{ x: press.x, y: press.y }] });
    await touch('touchStart');
    await page.waitForTimeout(700);
    await touch('touchEnd');
    // L2 swings at 4 s: held when it touches down.
    await page.waitForFunction(() => /L2 is swinging/.test(document.getElementById('status').textContent), null, { timeout: patience })
      .catch(async (e) => { throw new Error(`${e.message}; the status reads "${await page.textContent('#status')}", the press at ${JSON.stringify(press)} of the view ${JSON.stringify(c2)}`); });
    for (let t = 4.01; t < 4.5 && (await page.evaluate(() => window.wasmBindings.carausius_state())).held.length === 0; t += 0.01) await runTo(page, t);
    assert.deepEqual((await page.evaluate(() => window.wasmBindings.carausius_state())).held, ['L2'], 'a long press holds the leg');
    if (shots) await page.screenshot({ path: path.join(shots, 'phone.png') });
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('reduced motion starts paused; a dark scheme is dark and passes axe; the canvas takes focus and keys', async () => {
  const { context, page, errors } = await open(base, { reducedMotion: 'reduce', colorScheme: 'dark' });
  try {
    const s = await page.evaluate(() => window.wasmBindings.carausius_state());
    assert.equal(s.playing, false, 'paused for prefers-reduced-motion');
    assert.match(await page.textContent('#status'), /reduced motion: press Play/, 'and says why');
    const bg = await page.evaluate(() => getComputedStyle(document.documentElement).backgroundColor);
    assert.equal(bg, 'rgb(23, 25, 28)');
    await page.focus('#view');
    const before = await page.evaluate(() => window.wasmBindings.carausius_screen_position('body'));
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('+');
    await frames(page);
    const afterKeys = await page.evaluate(() => window.wasmBindings.carausius_screen_position('body'));
    assert.notDeepEqual(afterKeys, before, 'arrow and + keys turn and zoom the view');
    assert.equal((await page.evaluate(() => window.wasmBindings.carausius_state())).t, s.t, 'arrows on the view do not step the walk');
    await axe(page, 'the full page, dark');
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('the full page passes axe', async () => {
  const { context, page, errors } = await open(base);
  try {
    // The text at a set moment of the walk (after the first complete steps), not after a wait
    // whose length in simulated time depends on how fast the page runs.
    await pause(page);
    await page.evaluate(() => window.wasmBindings.carausius_run_to(6));
    const pattern = /^(wave|tetrapod|tripod|irregular) gait; .* lift in turn; \d legs? in swing at most/;
    await page.waitForFunction((re) => new RegExp(re).test(document.getElementById('step-pattern-text').textContent), pattern.source, { timeout: patience }).catch(() => {});
    const text = await page.textContent('#step-pattern-text');
    assert.match(text, pattern);
    assert.equal(await page.getAttribute('#step-pattern', 'role'), 'img');
    await axe(page, 'the full page');
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('offline: with the network cut after the first load, a reload still works', async () => {
  const { context, page, errors } = await open(base + '#v2&s=60');
  try {
    await page.evaluate(() => navigator.serviceWorker.ready);
    // Until the worker keeps every file of the page's own that it loaded (index.html names them).
    await page.waitForFunction(async () => {
      const names = await caches.keys();
      if (!names.length) return false;
      const cache = await caches.open(names[0]);
      const keys = await cache.keys();
      const loaded = [location.href.split('#')[0], ...performance.getEntriesByType('resource')
        .filter((e) => new URL(e.name).origin === location.origin && (e.responseStatus ?? 200) === 200)
        .map((e) => e.name)];
      const kept = await Promise.all(loaded.map((u) => cache.match(u)));
      return keys.some((r) => r.url.endsWith('.wasm')) && kept.every(Boolean);
    }, null, { timeout: patience });
    await context.setOffline(true);
    await page.reload();
    await ready(page);
    const t0 = (await page.evaluate(() => window.wasmBindings.carausius_state())).t;
    await page.waitForFunction((t0) => window.wasmBindings.carausius_state().t > t0, t0, { timeout: patience }).catch(() => {});
    const s = await page.evaluate(() => window.wasmBindings.carausius_state());
    assert.ok(s.t > t0, 'it walks offline');
    assert.match(s.link, /s=60/);
    assert.deepEqual(errors.filter((e) => !/net::ERR_INTERNET_DISCONNECTED/.test(e)), []);
  } finally { await context.close(); }
});
