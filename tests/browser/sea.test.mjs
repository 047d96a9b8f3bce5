// The "Sea state" view: its numbers are the native CLI's (`tlp sea`) for the
// same inputs and sea state; the sea's linearised transfer without drag is
// the regular-wave no-drag curve (two independent code paths: the curve's
// fluid solves and the sea's interpolated fluid table); moving Hs, Tp or γ
// solves no fluid problem and no curve; without drag m0 ∝ Hs² while the
// dragged response grows more slowly; the URL keeps hs, tp and gamma, pins
// and the CSV carry the sea state; a bad Hs is refused naming `hs` and its
// range; no console error. Screenshots: desktop, projector, phone.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, writeFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, idle, setSlider, setNumber, close, flagOf, ensureOut, TLP } from './helpers.mjs';

// As the slider tests (sliders.test.mjs): wasm's and the native libm differ
// in the last bits, which the solver amplifies to about 1e-8 without drag and
// 1e-7 with it. The largest deviations are written to test-output/sea-deviation.json.
const DRAG_RTOL = Number(process.env.TLP_DRAG_RTOL || 1e-7);
const RTOL = Number(process.env.TLP_RTOL || 1e-8);
const ATOL = 1e-10;
const worst = {};
const rel = (a, b) => Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);
const note = (k, a, b) => { worst[k] = Math.max(worst[k] || 0, rel(a, b)); };

let page, context, problems, requests;
const env = useBrowser(async (e) => {
  // Fewer periods keep the page quick; the sea's own frequencies are the solver's.
  ({ page, context, problems, requests } = await open(e.browser, `${e.server.url}#points=40`));
  await settled(page);
});
let times = null;
after(async () => {
  const dir = await ensureOut();
  await writeFile(`${dir}/sea-deviation.json`, JSON.stringify({ worst, times }, null, 2));
});

async function settled(p) {
  await idle(p);
  await p.evaluate(() => window.tlpSea.settled());
  await p.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
}

/** What the page shows: the sea result and the request it answers, the plotted arrays, the counters. */
const shown = (p = page) => p.evaluate(() => ({
  result: tlpSea.result(),
  request: tlpSea.shown(),
  error: tlpSea.error(),
  spectra: tlpSea.data(),
  transfer: tlpSea.transfer(),
  response: tlpDebug.plots.response.data.map((a) => Array.from(a)),
  seriesLabels: tlpDebug.plots.response.series.map((s) => s.label),
  points: tlpDebug.lastPoints,
  inputs: tlpDebug.lastInputs,
  curveFluid: tlpDebug.client.fluid_solves,
  solves: tlpDebug.solves,
  stats: Object.fromEntries([...document.querySelectorAll('#sea-stats-table tr[data-stat]')].map((tr) => [tr.dataset.stat,
    [tr.querySelector('[data-col=drag]').textContent, tr.querySelector('[data-col=no_drag]').textContent]])),
  status: document.getElementById('sea-status')?.textContent,
  state: tlpDebug.state(),
}));

// The curve flags `tlp sea` takes: all but the amplitude and the period list.
const NOT_SEA = new Set(['amplitude', 'period_min', 'period_max', 'points', 'periods']);

/** `tlp sea --format json` for the page's curve `inputs` and sea state. */
function cliSea(inputs, sea) {
  const args = ['sea', '--format', 'json'];
  for (const [k, v] of Object.entries(inputs)) {
    if (NOT_SEA.has(k)) continue;
    const flag = flagOf(k);
    if (!flag) throw new Error(`no CLI flag for ${k}`);
    args.push(flag, String(v));
  }
  for (const [k, v] of Object.entries(sea)) args.push(flagOf(k) || `--${k}`, String(v));
  return JSON.parse(execFileSync(TLP, args, { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

const fmt = (v, p) => (v == null || !Number.isFinite(v) ? '—' : String(+v.toPrecision(p)));

/** The page's sea numbers equal the CLI's; the numbers in the table are those numbers. */
function assertMatchesCli(s) {
  assert.equal(s.error, null, JSON.stringify(s.error));
  const r = s.result;
  const ref = cliSea(s.request.inputs, s.request.sea);
  assert.equal(r.method, ref.method);
  for (const k of ['hs', 'tp', 'gamma', 'duration']) assert.equal(r.sea[k], ref.sea[k], `sea.${k}`);
  assert.ok(close(r.sea.m0, ref.sea.m0, RTOL, 0), 'wave m0');
  for (const [group, tol] of [['surge_no_drag', RTOL], ['surge', DRAG_RTOL]]) {
    for (const k of ['m0', 'm2', 'significant_amplitude', 'tz', 'mpm']) {
      note(`${group}.${k}`, r[group][k], ref[group][k]);
      assert.ok(close(r[group][k], ref[group][k], tol, 0), `${group}.${k}: page ${r[group][k]} CLI ${ref[group][k]}`);
    }
  }
  r.beta.forEach((b, j) => {
    note('beta', b, ref.beta[j]);
    assert.ok(close(b, ref.beta[j], DRAG_RTOL, ATOL), `beta${j + 1}: page ${b} CLI ${ref.beta[j]}`);
  });
  assert.equal(r.converged, ref.converged);
  assert.equal(r.status, ref.status);
  assert.equal(r.spectrum.length, ref.spectrum.length, 'the same adaptive frequencies');
  r.spectrum.forEach((q, i) => {
    const c = ref.spectrum[i];
    assert.ok(close(q.omega, c.omega, RTOL, 0), `omega ${i}`);
    assert.ok(close(q.s_eta, c.s_eta, RTOL, 1e-300), `s_eta ${i}`);
    note('s_surge_no_drag', q.s_surge_no_drag, c.s_surge_no_drag);
    note('s_surge', q.s_surge, c.s_surge);
    assert.ok(close(q.s_surge_no_drag, c.s_surge_no_drag, RTOL, 1e-300), `s_surge_no_drag ${i}: ${q.s_surge_no_drag} vs ${c.s_surge_no_drag}`);
    assert.ok(close(q.s_surge, c.s_surge, DRAG_RTOL, 1e-300), `s_surge ${i}: ${q.s_surge} vs ${c.s_surge}`);
  });
  // The table shows those numbers (5 significant digits).
  for (const k of ['significant_amplitude', 'tz', 'mpm', 'm0']) {
    assert.deepEqual(s.stats[k], [fmt(r.surge[k], 5), fmt(r.surge_no_drag[k], 5)], `table ${k}`);
  }
  assert.match(s.status, r.converged ? /converged/ : /NOT converged/);
  // The spectra plot draws the result's arrays (log y: values more than six
  // decades below the peak are left out, and the frequencies where all are).
  const peak = Math.max(...r.spectrum.flatMap((q) => [q.s_eta, q.s_surge, q.s_surge_no_drag]));
  const kept = r.spectrum.filter((q) => [q.s_eta, q.s_surge, q.s_surge_no_drag].some((v) => v > peak * 1e-6));
  assert.ok(kept.length > 20, `${kept.length} plotted frequencies`);
  assert.deepEqual(s.spectra[0], kept.map((q) => q.omega));
  kept.forEach((q, i) => {
    for (const [col, v] of [[1, q.s_eta], [2, q.s_surge], [3, q.s_surge_no_drag]]) {
      assert.equal(s.spectra[col][i], v > peak * 1e-6 ? v : null, `plotted spectrum ${col} ${i}`);
    }
  });
  return ref;
}

/** The sea's transfer is at the curve's periods; without drag it is the regular-wave curve; it is plotted. */
function assertTransfer(s) {
  const t = s.result.transfer;
  assert.equal(t.length, s.points.length);
  const sea = s.seriesLabels.length - 1;
  assert.match(s.seriesLabels[sea], /sea state/);
  s.points.forEach((p, i) => {
    assert.equal(t[i].period, p.period);
    // Two code paths: the curve's own fluid solves and the sea's interpolated fluid table.
    note('transfer_no_drag_vs_curve', t[i].surge_over_a_no_drag, p.response_no_drag);
    assert.ok(close(t[i].surge_over_a_no_drag, p.response_no_drag, 1e-8, 1e-12), `no-drag transfer ${i}: ${t[i].surge_over_a_no_drag} vs curve ${p.response_no_drag}`);
    // Plotted (x = period, ascending, as the curve).
    assert.equal(s.response[0][i], p.period);
    assert.equal(s.response[sea][i], t[i].surge_over_a, `plotted sea transfer ${i}`);
    assert.equal(s.transfer[i], t[i].surge_over_a);
  });
}

test('the sea view\'s numbers at the defaults equal `tlp sea`; its transfer is at the curve\'s periods', async () => {
  const s = await shown();
  assert.ok(s.result, 'a sea result');
  assert.deepEqual(s.request.sea, { hs: s.state.hs, tp: s.state.tp, gamma: s.state.gamma });
  assert.deepEqual(s.request.inputs, s.inputs, 'the curve\'s inputs');
  assertMatchesCli(s);
  assertTransfer(s);
  // The drag linearisation damps the resonance: the dragged significant amplitude is the smaller.
  assert.ok(s.result.surge.significant_amplitude < s.result.surge_no_drag.significant_amplitude);
  assert.deepEqual(problems, []);
});

test('moving Hs, Tp and γ redraws from the sea solver without any fluid solve or curve solve', async () => {
  const before = await shown();
  const seaFluid0 = before.result.fluid_solves;
  assert.ok(seaFluid0 > 0, 'the sea solver built its fluid table once');
  let last = before;
  for (const [key, value] of [['hs', 0.4], ['tp', 8], ['gamma', 1.5], ['hs', 0.8]]) {
    await setSlider(page, key, value);
    await settled(page);
    const s = await shown();
    assert.equal(s.error, null, JSON.stringify(s.error));
    assert.equal(s.request.sea[key], value);
    assert.equal(await page.inputValue(`#in-${key}-num`), String(value), 'number box follows the slider');
    assert.equal(s.result.fluid_solves, seaFluid0, `${key}: no fluid solve in the sea solver`);
    assert.equal(s.curveFluid, before.curveFluid, `${key}: no fluid solve in the curve's solvers`);
    assert.equal(s.solves, before.solves, `${key}: the curve is not solved again`);
    assert.notEqual(s.result.surge.significant_amplitude, last.result.surge.significant_amplitude, `${key} changed the numbers`);
    assertMatchesCli(s);
    last = s;
  }
  // Scaling with Hs (hs 0.4 -> 0.8 at tp 8, γ 1.5): without drag m0 ∝ Hs² exactly;
  // with drag β grows with the sea, so m0 grows by less than 4.
  await setSlider(page, 'hs', 0.4);
  await settled(page);
  const half = await shown();
  const ratioNoDrag = last.result.surge_no_drag.m0 / half.result.surge_no_drag.m0;
  const ratioDrag = last.result.surge.m0 / half.result.surge.m0;
  assert.ok(Math.abs(ratioNoDrag - 4) < 1e-9, `no drag: m0 ratio ${ratioNoDrag}`);
  assert.ok(ratioDrag < 4 - 1e-3, `with drag: m0 ratio ${ratioDrag} < 4`);
  assert.ok(last.result.beta[0] > half.result.beta[0], 'β grows with Hs');
  assertTransfer(half);
  // The worker's times of these solves (reported, not asserted).
  times = await page.evaluate(() => tlpSea.times());
  assert.deepEqual(problems, []);
});

test('URL state: hs, tp and gamma round-trip (defaults are not written); pins and the CSV carry the sea state', async () => {
  await setSlider(page, 'hs', 0.5);
  await setSlider(page, 'tp', 7.5);
  await setSlider(page, 'gamma', 2);
  await settled(page);
  const url = page.url();
  assert.match(url, /[#&]hs=0\.5(&|$)/);
  assert.match(url, /[#&]tp=7\.5(&|$)/);
  assert.match(url, /[#&]gamma=2(&|$)/);
  const a = await shown();
  const other = await open(env.browser, url);
  await settled(other.page);
  const b = await shown(other.page);
  assert.deepEqual(b.state, a.state);
  assert.equal(await other.page.inputValue('#in-hs-num'), '0.5');
  assert.equal(await other.page.inputValue('#in-tp-num'), '7.5');
  assert.equal(await other.page.inputValue('#in-gamma'), '2');
  assert.deepEqual(b.result.sea, a.result.sea);
  assert.ok(close(b.result.surge.significant_amplitude, a.result.surge.significant_amplitude, 1e-12, 0));
  assert.deepEqual(other.problems, []);
  await other.context.close();
  // Back to the defaults: no sea key in the URL.
  // The defaults are the solver's sea group (`tlp fields`, section "sea"), not page constants.
  const seaRows = JSON.parse(execFileSync(TLP, ['fields'], { encoding: 'utf8' })).filter((f) => f.section === 'sea');
  assert.deepEqual(seaRows.map((f) => f.name), ['hs', 'tp', 'gamma', 'duration']);
  const defaults = Object.fromEntries(seaRows.filter((f) => f.name !== 'duration').map((f) => [f.name, f.default]));
  for (const [k, v] of Object.entries(defaults)) await setSlider(page, k, v);
  await settled(page);
  assert.doesNotMatch(page.url(), /[#&](hs|tp|gamma)=/);

  // A pin keeps its sea state and numbers; the link restores it; the CSV has them.
  await setSlider(page, 'hs', 0.3);
  await settled(page);
  await page.fill('#pin-label', 'calm');
  await page.click('#pin');
  await settled(page);
  await setSlider(page, 'hs', 0.9);
  await settled(page);
  const r = await page.evaluate(() => ({ pins: tlpDebug.pins(), seaPins: tlpSea.pins(), cur: tlpSea.result() }));
  assert.equal(r.pins[0].state.hs, 0.3);
  assert.equal(r.seaPins[0].sea.hs, 0.3);
  assert.equal(r.cur.sea.hs, 0.9);
  assert.ok(r.seaPins[0].surge.significant_amplitude < r.cur.surge.significant_amplitude);
  assert.equal(await page.locator('#sea-pins-table tr').count(), 3, 'header, current, the pin');
  const withPin = await open(env.browser, page.url());
  await settled(withPin.page);
  const rp = await withPin.page.evaluate(() => ({ pins: tlpDebug.pins(), seaPins: tlpSea.pins() }));
  assert.equal(rp.pins[0].state.hs, 0.3);
  assert.ok(close(rp.seaPins[0].surge.significant_amplitude, r.seaPins[0].surge.significant_amplitude, 1e-12, 0), 'the restored pin\'s sea numbers');
  await withPin.context.close();

  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#csv')]);
  const text = await readFile(await download.path(), 'utf8');
  const rows = text.trim().split('\n').map((l) => l.split(','));
  const head = rows[0];
  const seaCol = head.indexOf('sea_surge_over_a');
  assert.ok(seaCol > 0);
  const cur = rows.filter((x) => x[0] === 'current');
  const s = await shown();
  cur.forEach((x, i) => assert.equal(Number(x[seaCol]), s.result.transfer[i].surge_over_a, `CSV sea transfer ${i}`));
  const statsHead = rows.find((x) => x[0] === 'sea_stats' && x[1] === 'curve');
  const stats = rows.filter((x) => x[0] === 'sea_stats' && x[1] !== 'curve');
  assert.deepEqual(stats.map((x) => x[1]), ['current', 'calm']);
  const col = (n) => statsHead.indexOf(n);
  assert.equal(Number(stats[0][col('hs')]), 0.9);
  assert.equal(Number(stats[1][col('hs')]), 0.3);
  assert.equal(Number(stats[0][col('significant_amplitude')]), s.result.surge.significant_amplitude);
  assert.equal(Number(stats[0][col('mpm_no_drag')]), s.result.surge_no_drag.mpm);
  const spec = rows.filter((x) => x[0] === 'sea_spectrum' && x[1] === 'current');
  assert.equal(spec.length, s.result.spectrum.length);
  await page.click('#clear-pins');
  await settled(page);
  assert.deepEqual(problems, []);
});

test('a bad Hs is refused naming hs and its range, the last valid numbers stay; γ and Tp too; a link with hs=abc', async () => {
  const good = await shown();
  for (const [key, bad] of [['hs', -1], ['gamma', 0.5], ['tp', 0]]) {
    const old = await page.inputValue(`#in-${key}-num`);
    await setNumber(page, key, bad);
    await settled(page);
    const s = await shown();
    assert.equal(s.error?.parameter, key, JSON.stringify(s.error));
    assert.match(s.error.message, new RegExp(`^${key}: .*valid range`));
    const row = page.locator(`#view-sea .param[data-key=${key}]`);
    assert.ok(await row.evaluate((e) => e.classList.contains('invalid')));
    assert.match(await row.locator('.msg').textContent(), new RegExp(`^${key}: `));
    assert.ok(!(await page.locator('#sea-error').isHidden()));
    assert.deepEqual(s.result, good.result, 'the last valid sea numbers stay');
    assert.ok(s.transfer.every((v) => v === null), 'no sea curve for a refused sea state');
    await setNumber(page, key, old);
    await settled(page);
    assert.equal((await shown()).error, null);
  }
  // A link: hs=abc for the current state, a pin whose hs is text.
  const pin = encodeURIComponent(JSON.stringify({ label: 'text', hs: 'deep', points: 20 }));
  const link = await open(env.browser, `${env.server.url}#points=20&hs=abc&pin=${pin}`);
  await settled(link.page);
  const e = await link.page.evaluate(() => ({ sea: tlpSea.error(), curve: tlpDebug.error, points: tlpDebug.lastPoints.length, pin: tlpSea.pins()[0] }));
  assert.equal(e.sea?.parameter, 'hs');
  assert.match(e.sea.message, /^hs: .*valid range/);
  assert.equal(e.pin?.error?.parameter, 'hs', JSON.stringify(e.pin));
  assert.match(e.pin.error.message, /^hs: the text "deep" is not a number.*valid range/);
  assert.equal(e.curve, null, 'the curve does not depend on the sea state');
  assert.equal(e.points, 20);
  assert.deepEqual(link.problems, []);
  await link.context.close();
  assert.deepEqual(problems, []);
});

test('a pin of another geometry gets its sea numbers on request (its own table), equal to `tlp sea`', async () => {
  const pinned = { label: 'draft 3', draft: 3, points: 40 };
  const link = await open(env.browser, `${env.server.url}#points=40&pin=${encodeURIComponent(JSON.stringify(pinned))}`);
  await settled(link.page);
  const before = await link.page.evaluate(() => ({ pins: tlpSea.pins(), buttons: document.querySelectorAll('#sea-pins-table .sea-pin-solve').length, shown: tlpSea.shown() }));
  assert.equal(before.pins[0], null, 'another geometry: not solved without asking');
  assert.equal(before.buttons, 1, 'a compute button on the pin\'s row');
  await link.page.click('#sea-pins-table .sea-pin-solve');
  await settled(link.page);
  const r = await link.page.evaluate(() => ({ pin: tlpSea.pins()[0], cur: tlpSea.result(), row: [...document.querySelectorAll('#sea-pins-table tr')][2].textContent }));
  assert.ok(r.pin && r.pin.surge, JSON.stringify(r.pin && r.pin.error));
  assert.equal(r.pin.sea.hs, r.cur.sea.hs);
  // The pin's inputs: the current curve's with the pin's draft.
  const ref = cliSea({ ...before.shown.inputs, draft: 3 }, before.shown.sea);
  for (const k of ['m0', 'significant_amplitude', 'mpm']) {
    note(`pin.surge.${k}`, r.pin.surge[k], ref.surge[k]);
    assert.ok(close(r.pin.surge[k], ref.surge[k], DRAG_RTOL, 0), `pin surge.${k}: page ${r.pin.surge[k]} CLI ${ref.surge[k]}`);
    assert.ok(close(r.pin.surge_no_drag[k], ref.surge_no_drag[k], RTOL, 0), `pin surge_no_drag.${k}`);
  }
  assert.ok(!close(r.pin.surge.m0, r.cur.surge.m0, 1e-3, 0), 'the pin\'s geometry gives other numbers than the current one');
  assert.ok(r.row.includes(fmt(r.pin.surge.significant_amplitude, 4)), `the pin's row shows its numbers: ${r.row}`);
  assert.deepEqual(link.problems, []);
  await link.context.close();
});

test('a geometry change while the sea table is built restarts the sea worker; the numbers are the last geometry\'s', async () => {
  const r0 = await page.evaluate(() => tlpSea.restarts());
  const wasm0 = requests.filter((u) => u.endsWith('.wasm')).length;
  // The second move is made the moment the page reports the first table's build.
  const armed = page.evaluate(() => new Promise((resolve) => {
    const box = document.getElementById('sea-progress');
    const obs = new MutationObserver(() => {
      if (!/building the fluid table/.test(box.textContent)) return;
      obs.disconnect();
      const el = document.getElementById('in-draft');
      el.value = '3.5';
      el.dispatchEvent(new Event('input', { bubbles: true }));
      el.dispatchEvent(new Event('change', { bubbles: true }));
      resolve(true);
    });
    obs.observe(box, { childList: true, characterData: true, subtree: true });
  }));
  await setSlider(page, 'draft', 2.5);
  assert.equal(await armed, true, 'the first table build was reported');
  await idle(page);
  await settled(page);
  const s = await shown();
  assert.equal(await page.evaluate(() => tlpSea.restarts()), r0 + 1, 'the lane was restarted once');
  assert.equal(requests.filter((u) => u.endsWith('.wasm')).length, wasm0 + 1, 'a new sea worker loaded the wasm');
  assert.equal(s.request.inputs.draft, 3.5, 'the sea numbers are for the last geometry');
  assert.equal(s.inputs.draft, 3.5);
  assertMatchesCli(s);
  assertTransfer(s);
  assert.deepEqual(problems, []);
});

test('screenshots: desktop, projector and phone; the view fits the phone without sideways scrolling', async () => {
  const dir = await ensureOut();
  await page.locator('#view-sea').scrollIntoViewIfNeeded();
  // test-output/ only: docs/sea.png is updated on purpose by ./build.sh screenshots.
  await page.screenshot({ path: `${dir}/sea-desktop.png` });
  await page.click('#projector');
  await settled(page);
  assert.ok(await page.evaluate(() => tlpDebug.projector));
  await page.locator('#view-sea').scrollIntoViewIfNeeded();
  const proj = await page.evaluate(() => ({ data: tlpSea.data(), font: parseFloat(getComputedStyle(document.querySelector('#sea-stats-table')).fontSize) }));
  assert.ok(proj.data && proj.data[0].length > 10, 'the spectra plot is drawn again in projector mode');
  assert.ok(proj.font >= 17, `projector table type ${proj.font} px`);
  await page.screenshot({ path: `${dir}/sea-projector.png` });
  await context.close();

  const phone = await open(env.browser, `${env.server.url}#points=40`, { viewport: { width: 390, height: 844 } });
  await settled(phone.page);
  await phone.page.locator('#view-sea').scrollIntoViewIfNeeded();
  const m = await phone.page.evaluate(() => ({
    scroll: document.documentElement.scrollWidth, width: innerWidth,
    plot: document.querySelector('#vp-sea canvas').getBoundingClientRect().width,
    slider: document.querySelector('#in-hs').getBoundingClientRect().height,
  }));
  assert.ok(m.scroll <= m.width, `no sideways scrolling (${m.scroll} > ${m.width})`);
  assert.ok(m.plot >= 330, `spectra plot ${m.plot} px wide`);
  assert.ok(m.slider >= 30, `sea sliders ${m.slider} px tall`);
  await phone.page.screenshot({ path: `${dir}/sea-phone.png` });
  assert.deepEqual(phone.problems, []);
  await phone.context.close();
});
