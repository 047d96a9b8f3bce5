// Hostile links and inputs: every state read from the URL, a number box or a
// pin passes the solver's own validation before any work; a refused one
// shows the parameter's name and valid range, with no console error, and
// nothing outside the state changes. The work is bounded by counting: a
// refused link solves no fluid problem and draws no point; a valid one
// solves at most one fluid problem per period and geometry. Nothing is
// timed: the page is awaited until idle (a generous timeout guards a hang
// only). The sea and convergence views are left idle (?idle).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { useBrowser, idle, setNumber, TLP, IDLE } from './helpers.mjs';

const env = useBrowser();
const HANG_MS = 120000;
const pin = (o) => `pin=${encodeURIComponent(typeof o === 'string' ? o : JSON.stringify(o))}`;

/** Opens `hash` (the sea and convergence views idle), waits until the page is idle; returns what it shows. */
async function hostile(hash) {
  const context = await env.browser.newContext({ viewport: { width: 1280, height: 720 } });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push(`console ${m.type()}: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.goto(`${env.server.url}${IDLE}${hash}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.tlpDebug && tlpDebug.ready, null, { timeout: HANG_MS, polling: 20 });
  await page.waitForFunction(() => tlpDebug.isIdle, null, { timeout: HANG_MS, polling: 20 });
  const r = await page.evaluate(() => ({
    error: tlpDebug.error,
    banner: document.getElementById('error').hidden ? '' : document.getElementById('error').textContent,
    bannerTitle: document.getElementById('error').title,
    status: document.getElementById('status').textContent,
    state: tlpDebug.state(),
    pins: tlpDebug.pins().length,
    points: tlpDebug.lastPoints ? tlpDebug.lastPoints.length : 0,
    polluted: ({}).polluted !== undefined || Object.prototype.depth !== undefined || Object.prototype.label !== undefined,
    fluid: tlpDebug.client.fluid_solves,
    invalidRows: [...document.querySelectorAll('.param.invalid')].map((e) => e.dataset.key),
  }));
  return { page, context, problems, ...r };
}

const CASES = [
  ['#points=100000000', 'points', /points.*10000/],
  ['#points=1e8', 'points', /points.*10000/],
  ['#points=10001', 'points', /10000/],
  ['#depth=NaN', 'depth', /valid range/],
  ['#mass=Infinity', 'mass', /valid range/],
  ['#draft=-Infinity', 'draft', /valid range/],
  ['#half_width=abc', 'half_width', /valid range/],
  ['#period_min=1e400', 'period_min', /valid range/],
  ['#material=__proto__', 'material', /valid values/],
];

for (const [hash, parameter, re] of CASES) {
  test(`hostile link ${hash}: refused, naming ${parameter}`, async () => {
    const r = await hostile(hash);
    assert.equal(r.error?.parameter, parameter, JSON.stringify(r.error));
    assert.match(r.error.message, re);
    assert.match(r.banner, new RegExp(parameter.replace('_', '.')));
    // The range as data: the solver's table (`tlp fields`), shown in the banner's tooltip.
    const range = JSON.parse(execFileSync(TLP, ['fields'], { encoding: 'utf8' })).find((f) => f.name === parameter).range;
    assert.equal(r.error.range, range, JSON.stringify(r.error));
    assert.ok(r.bannerTitle.includes(range), r.bannerTitle);
    assert.ok(r.invalidRows.includes(parameter) || parameter === 'material' || parameter === 'period_min', `row ${parameter} marked: ${r.invalidRows}`);
    assert.equal(r.points, 0, 'nothing solved');
    assert.equal(r.fluid, 0, 'no fluid solve started');
    assert.deepEqual(r.problems, []);
    await r.context.close();
  });
}

test('pins from a link: text and objects refused by name and range, numbers in text accepted', async () => {
  const r = await hostile(`#points=40&${pin({ label: 'text', depth: 'deep' })}&${pin({ label: 'object', mass: { a: 1 } })}&${pin({ label: 'array', cd: [1] })}&${pin({ label: 'ok', draft: '3', points: '40' })}&${pin('not json')}&${pin([1, 2])}`);
  assert.equal(r.pins, 1, 'only the numeric pin');
  assert.match(r.status, /Pin "text" not restored: depth: the text "deep" is not a number; valid range/);
  assert.match(r.status, /Pin "object" not restored: mass: an object is not a number; valid range/);
  assert.match(r.status, /Pin "array" not restored: cd: an array is not a number; valid range/);
  assert.match(r.status, /pin: .* is not a pin/);
  assert.doesNotMatch(r.status, /invalid type|JsValue/);
  assert.equal(r.error, null, 'the current state is fine');
  assert.ok(r.points > 0);
  const restored = await r.page.evaluate(() => tlpDebug.pins()[0].state.draft);
  assert.equal(restored, 3);
  // Work: the one restored pin (draft 3) and the current curve, 40 periods each.
  assert.ok(r.fluid <= 80, `${r.fluid} fluid solves`);
  assert.deepEqual(r.problems, []);
  await r.context.close();
});

test('60 pins in a link: at most 20 restored, and the page says so', async () => {
  const pins = Array.from({ length: 60 }, (_, i) => pin({ label: `p${i}`, mass: 900 + i, points: 40 }));
  const r = await hostile(`#points=40&${pins.join('&')}`);
  assert.equal(r.pins, 20);
  // One geometry: one fluid solve of the 40 periods, every other curve from the cache.
  // (A scene field at an off-grid period would add one.)
  assert.ok(r.fluid >= 40 && r.fluid <= 41, `${r.fluid} fluid solves`);
  assert.match(r.status, /60 pins.*at most 20/);
  assert.deepEqual(r.problems, []);
  await r.context.close();
});

test('unknown keys, __proto__, constructor and prototype change nothing', async () => {
  const base = await hostile('#points=40');
  const r = await hostile(`#points=40&foo=1&__proto__=5&constructor=7&prototype=9&x=constructor&x=__proto__&at=NaN&hasOwnProperty=1&${pin('{"label":"proto","__proto__":{"polluted":1,"depth":3},"constructor":{"prototype":{"polluted":1}},"prototype":3,"points":40}')}`);
  assert.deepEqual(r.state, base.state);
  assert.equal(r.polluted, false);
  assert.equal(r.error, null);
  assert.equal(r.points, base.points);
  assert.equal(r.pins, 1, 'the pin keeps only its known keys (none: the base case)');
  assert.match(r.status, /Ignored in the link: foo, __proto__, constructor, prototype/);
  assert.equal(await r.page.evaluate(() => tlpDebug.view().x), 'T');
  assert.deepEqual(r.problems, []);
  await base.context.close();
  await r.context.close();
});

test('a number box refuses a huge point count before any work and recovers', async () => {
  const r = await hostile('#points=40');
  await r.page.click('#more summary');
  const before = await r.page.evaluate(() => tlpDebug.client.fluid_solves);
  await setNumber(r.page, 'points', 100000000);
  const e = await r.page.evaluate(() => ({ error: tlpDebug.error, fluid: tlpDebug.client.fluid_solves }));
  assert.equal(e.error.parameter, 'points');
  assert.match(e.error.message, /10000/);
  assert.equal(e.fluid, before, 'no fluid solve started');
  assert.match(await r.page.locator('.param[data-key=points] .msg').textContent(), /points/);
  await setNumber(r.page, 'points', 50);
  assert.equal(await r.page.evaluate(() => tlpDebug.error), null);
  assert.equal(await r.page.evaluate(() => tlpDebug.lastPoints.length), 50);
  await idle(r.page);
  assert.deepEqual(r.problems, []);
  await r.context.close();
});
