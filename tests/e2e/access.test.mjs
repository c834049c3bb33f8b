// End-to-end tests of the page for every classroom: a host page of another origin that drives
// the embed, footfalls heard, and what a screen reader is told.
//
//   (cd tests/e2e && node --test access.test.mjs)      after scripts/build-page.sh

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, serveDist } from './serve.mjs';
import { launch, newPage, ready, frames, patience, axe } from './browser.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const example = fs.readFileSync(path.resolve(here, '../../docs/host-example.html'), 'utf8');
const shots = process.env.SCREENSHOTS;

let server, base, browser;
before(async () => {
  ({ server, base } = await serveDist());
  browser = await launch('webgl');
});
after(async () => { await browser?.close(); server?.close(); });

const state = (f) => f.evaluate(() => window.wasmBindings.carausius_state());

/// A fresh page (own context) of the page on WebGL2 at 1280 × 1000, started; `init` runs
/// before the page's own scripts.
async function open(init = null) {
  const opened = await newPage(browser, { viewport: { width: 1280, height: 1000 } }, { init });
  await opened.page.goto(base + '?renderer=webgl');
  await ready(opened.page);
  return opened;
}

test('host: a page of another origin drives the embed through every message and hears its reports', async () => {
  let html = '';
  const host = await serve(() => html);
  const origin = `http://127.0.0.1:${host.address().port}`;
  // docs/host-example.html, its embed at this page's address and allowing the host's origin;
  // a second embed that does not allow it hears nothing.
  const allowed = `${base}?embed&renderer=webgl&host=${encodeURIComponent(origin)}#v2&s=40`;
  html = example
    .replace('http://127.0.0.1:8080/?embed#v2', allowed)
    .replace('</body>', `<iframe id="other" src="${base}?embed&renderer=webgl#v2&s=40" width="400" height="300" title="another embed"></iframe>
      <script>
        window.received = [];
        addEventListener('message', (e) => received.push({
          origin: e.origin, data: e.data,
          from: e.source === document.getElementById('other').contentWindow ? 'other' : 'embed',
        }));
        window.send = (m, id = 'embed') => document.getElementById(id).contentWindow.postMessage({ carausius: 1, ...m }, '*');
      </script></body>`);
  const { context, page, errors } = await newPage(browser, { viewport: { width: 1200, height: 1200 } });
  try {
    await page.goto(`${origin}/`);
    const frame = await (await page.waitForSelector('#embed')).contentFrame();
    const other = await (await page.waitForSelector('#other')).contentFrame();
    await ready(frame);
    await ready(other);
    const send = (m, id) => page.evaluate(([m, id]) => window.send(m, id), [m, id]);
    const heard = (type) => page.evaluate((type) => received.filter((r) => r.data?.type === type), type);
    // The embed reports its time and gait to its host.
    await page.waitForFunction(() => received.some((r) => r.data?.type === 'time') && received.some((r) => r.data?.type === 'gait'));
    assert.ok((await heard('time')).every((r) => r.origin === new URL(base).origin && Number.isFinite(r.data.t)));
    // Every message, and what it did.
    await send({ type: 'pause' });
    await frame.waitForFunction(() => !window.wasmBindings.carausius_state().playing);
    await send({ type: 'speed', value: 80 });
    await frame.waitForFunction(() => window.wasmBindings.carausius_state().link.includes('s=80'));
    await send({ type: 'rule', path: '1', on: false });
    await frame.waitForFunction(() => /off=1\b/.test(window.wasmBindings.carausius_state().link));
    const t = (await state(frame)).t;
    await send({ type: 'seek', t: t + 2 });
    await frame.waitForFunction((t) => window.wasmBindings.carausius_state().t >= t + 1.99, t);
    await send({ type: 'hold', leg: 'R2', duration: 1 });
    await send({ type: 'subscribe', steps: true });
    await send({ type: 'play' });
    await frame.waitForFunction(() => window.wasmBindings.carausius_state().held.includes('R2'));
    await page.waitForFunction(() => ['lift_off', 'touch_down'].every((k) => received.some((r) => r.data?.type === 'step' && r.data.event === k)));
    const steps = await heard('step');
    assert.ok(steps.every((s) => /^[LR][123]$/.test(s.data.leg) && Number.isFinite(s.data.t)), JSON.stringify(steps.slice(0, 3)));
    await send({ type: 'load', link: 'v2&s=30' });
    await frame.waitForFunction(() => window.wasmBindings.carausius_state().link === 'v2&s=30');
    await send({ type: 'fly' });
    await page.waitForFunction(() => received.some((r) => r.data?.type === 'error'));
    // The other embed does not allow this origin: it is not driven, and says nothing to it.
    const before = (await state(other)).link;
    await send({ type: 'speed', value: 90 }, 'other');
    await frames(other, 10);
    assert.equal((await state(other)).link, before, 'a host not allowed is ignored');
    const from = new Set((await page.evaluate(() => received.map((r) => r.from))));
    assert.deepEqual([...from], ['embed'], 'only the embed that allows this host reports to it');
    assert.deepEqual(errors, []);
  } finally { await context.close(); host.close(); }
});

test('sound: no audio before the click, then one tone per touchdown of the model', async () => {
  // Counts the audio contexts made and the oscillators started.
  const init = () => {
    window.audit = { contexts: 0, tones: 0 };
    const Real = window.AudioContext;
    window.AudioContext = class extends Real {
      constructor(...a) { super(...a); window.audit.contexts += 1; }
      createOscillator() { window.audit.tones += 1; return super.createOscillator(); }
    };
  };
  const { context, page, errors } = await open(init);
  try {
    assert.equal(await page.textContent('#sound'), 'Sound: off', 'silent by default');
    await frames(page, 30);
    assert.equal(await page.evaluate(() => window.audit.contexts), 0, 'no audio context before the click');
    if ((await state(page)).playing) await page.click('#play');
    await page.click('#sound');
    assert.equal(await page.evaluate(() => window.audit.contexts), 1, 'made on the click');
    assert.equal(await page.getAttribute('#sound', 'aria-pressed'), 'true');
    const t0 = (await state(page)).t;
    await page.click('#play');
    await page.waitForFunction((t0) => window.wasmBindings.carausius_state().t >= t0 + 10, t0, { timeout: 4 * patience });
    await page.click('#play');
    const t1 = (await state(page)).t;
    const [touchdowns, tones] = await page.evaluate(([a, b]) => window.wasmBindings.carausius_footfalls(a, b), [t0, t1]);
    const played = await page.evaluate(() => window.audit.tones);
    assert.ok(touchdowns >= 30, `${touchdowns} touchdowns in ${(t1 - t0).toFixed(2)} s`);
    assert.equal(tones, touchdowns, 'a tone for each touchdown');
    assert.equal(played, touchdowns, 'each tone an oscillator started');
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('a screen reader hears what changes, politely, and reads which legs are on the ground', async () => {
  const { context, page, errors } = await open();
  try {
    assert.equal(await page.getAttribute('#live', 'aria-live'), 'polite');
    await page.click('#rule2');
    await page.waitForFunction(() => document.getElementById('live').textContent.includes('Rule 2 off'));
    await page.selectOption('#leg', 'L2');
    await page.click('#hold');
    await page.waitForFunction(() => document.getElementById('live').textContent.includes('L2 held'));
    const described = await page.getAttribute('#view', 'aria-describedby');
    const text = await page.textContent(`#${described}`);
    assert.match(text, /^On the ground: [LR][123](, [LR][123])*\. Swinging: /, text);
    const named = text.match(/[LR][123]/g);
    assert.deepEqual([...new Set(named)].sort(), ['L1', 'L2', 'L3', 'R1', 'R2', 'R3'], 'every leg is named');
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('the teacher\'s guide: reached from the page, every control listed, a lesson printed as a worksheet', async () => {
  const { context, page, errors } = await open();
  try {
    await page.click('#guide');
    await page.waitForSelector('h1');
    assert.match(await page.title(), /teacher's guide/);
    const rows = await page.$$eval('#keys ~ table tbody tr', (r) => r.length);
    assert.ok(rows >= 18, `${rows} link keys`);
    // Each example link opens the page with its setting and no warning.
    const href = await page.getAttribute('#keys ~ table a[href*="s=60"]', 'href');
    await axe(page, 'the guide');
    if (shots) await page.screenshot({ path: path.join(shots, 'guide.png'), fullPage: false });
    await page.emulateMedia({ media: 'print' });
    assert.equal(await page.isVisible('#keys'), false, 'the tables do not print');
    assert.equal(await page.isVisible('.worksheet .answer'), true, 'the worksheet prints, with room to answer');
    if (shots) await page.pdf({ path: path.join(shots, 'worksheet.pdf'), format: 'A4' });
    await page.emulateMedia({ media: 'screen' });
    await page.goto(new URL(href, page.url()).href);
    await ready(page);
    const s = await page.evaluate(() => window.wasmBindings.carausius_state());
    assert.equal(s.link, 'v2&s=60');
    assert.equal(await page.isVisible('#warning-box'), false);
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('?projector: large text, thick lines, full contrast', async () => {
  const { context, page, errors } = await newPage(browser, { viewport: { width: 1280, height: 1000 } });
  try {
    const size = async (query) => {
      await page.goto(base + '?renderer=webgl' + query);
      await ready(page);
      await frames(page, 5);
      return page.evaluate(() => ({
        text: parseFloat(getComputedStyle(document.getElementById('step-pattern-text')).fontSize),
        line: parseFloat(getComputedStyle(document.querySelector('#step-pattern svg polyline, #step-pattern svg path')).strokeWidth),
        projector: document.body.classList.contains('projector'),
      }));
    };
    const plain = await size('');
    const big = await size('&projector');
    assert.ok(big.projector && !plain.projector);
    assert.ok(big.text >= 1.3 * plain.text, `text ${plain.text} → ${big.text} px`);
    assert.ok(big.line >= 3, `lines ${plain.line} → ${big.line} px`);
    if (shots) await page.screenshot({ path: path.join(shots, 'projector.png') });
    await axe(page, 'the projector mode');
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('a mystery insect: the change is in neither the controls nor the link, a guess is judged, the run is the plain link\'s', async () => {
  const token = '7977895390'; // rule 1 off (crates/session/src/mystery.rs)
  const { context, page, errors } = await newPage(browser, { viewport: { width: 1280, height: 1000 } });
  const fingerprint = async (p) => {
    await p.waitForFunction(() => /^[0-9a-f]{16}$/.test(document.getElementById('fingerprint').textContent));
    return p.textContent('#fingerprint');
  };
  try {
    await page.goto(`${base}?renderer=webgl#v2&s=20&mystery=${token}`);
    await ready(page);
    assert.equal(await page.isVisible('#mystery-panel'), true);
    assert.equal(await page.isChecked('#rule1'), true, 'the controls show rule 1 on');
    await frames(page, 30);
    const link = await page.inputValue('#link');
    assert.ok(link.endsWith(`#v2&s=20&mystery=${token}`) && !/off=/.test(link), link);
    assert.doesNotMatch(page.url(), /off=/);
    const hidden = await fingerprint(page);
    await page.selectOption('#mystery-answer', 'rule2');
    await page.click('#mystery-check');
    assert.match(await page.textContent('#mystery-verdict'), /^Not rule 2 is off/);
    assert.equal(await page.isChecked('#rule1'), true, 'still hidden');
    await axe(page, 'the mystery insect');
    if (shots) await page.screenshot({ path: path.join(shots, 'mystery.png') });
    await page.selectOption('#mystery-answer', 'rule1');
    await page.click('#mystery-check');
    assert.match(await page.textContent('#mystery-verdict'), /^Right: rule 1 is off/);
    assert.equal(await page.isChecked('#rule1'), false, 'shown once named');
    const plain = await context.newPage();
    await plain.goto(`${base}?renderer=webgl#v2&s=20&off=1`);
    await ready(plain);
    assert.equal(await fingerprint(plain), hidden, 'the same run as the plain link, bit for bit');
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});
