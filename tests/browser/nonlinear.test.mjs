// The view "Lorentz against the exact quadratic drag" (www/views-nonlinear.js):
// its curve, its series and its balance at the selected period are the
// native CLI's (`tlp nonlinear`, `tlp nonlinear --period T --series`) for the
// same inputs, and the plots draw those numbers; a pin of the same inputs
// takes the view's curve; the view starts no work while a slider moves, and
// a job abandoned by a slider move never lands; the URL opens it and keeps
// K; the CSV carries its tables; no console error. Screenshots: desktop,
// projector, phone (test-output/). One page for the whole file: each
// 60-period harmonic balance costs seconds.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, idle, until, flagOf, ensureOut, distUrl, TLP, IDLE } from './helpers.mjs';

// The page's numbers against the native CLI's, relative to each series'
// largest value, drag peaks included. One period's fluid solution has the
// same bits in wasm and natively (tests/galerkin.rs
// `the_fluid_solver_source_calls_no_platform_math`); the tethers and the
// balance differ in the last bits of wasm's and glibc's libm and are well
// conditioned, and the view's two workers share the curve's periods with
// other warm starts than the CLI's sequence. Measured: 4.8e-11 on the curve
// (its Re S_3; |S_1| 6.9e-13, the drag peaks 3.3e-13), 2.3e-15 at one
// period, 1.2e-15 on the series; the bound is 1e-8, the view's stated
// agreement.
const RTOL = Number(process.env.TLP_NONLINEAR_RTOL || 1e-8);
// One page: the base case with a heavier wave (A = 0.5 m), the view open, K = 11.
let page, context, problems;
const env = useBrowser(async (e) => {
  ({ page, context, problems } = await open(e.browser, `${e.server.url}${IDLE}#points=40&amplitude=0.5&at=9&nl=1&nlk=11`));
  await settled(page);
});

async function settled(page) {
  await idle(page);
  await page.evaluate(() => window.tlpNonlinear.settled());
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
}

/** `tlp nonlinear` (with `extra` flags) for the solver request `send` ({inputs, harmonics?}); returns its JSON. */
function tlpNonlinear(send, extra = []) {
  const args = ['nonlinear', ...extra];
  for (const [k, v] of Object.entries(send.inputs)) {
    if (k === 'periods') args.push('--periods', v.map(String).join(','));
    else if (flagOf(k)) args.push(flagOf(k), String(v));
    else throw new Error(`no CLI flag for ${k}`);
  }
  if (send.harmonics != null) args.push('--harmonics', String(send.harmonics));
  return JSON.parse(execFileSync(TLP, args, { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

/** The largest deviation of `a` from `b` relative to b's largest magnitude. */
function deviation(a, b) {
  const scale = Math.max(...b.map(Math.abs), 1e-300);
  let worst = 0;
  a.forEach((v, i) => { worst = Math.max(worst, Math.abs(v - b[i]) / scale); });
  return worst;
}

/** deviation(a, b), asserted ≤ tol. */
function compare(label, a, b, tol = RTOL) {
  assert.equal(a.length, b.length, `${label}: length`);
  const worst = deviation(a, b);
  assert.ok(worst <= tol, `${label}: page differs from the CLI by ${worst.toExponential(2)} of its largest value (tolerance ${tol})`);
  return worst;
}

/** The curve's numbers a point carries, as named arrays. */
function curveArrays(points) {
  const hb = (p) => p.harmonic_balance;
  return {
    period: points.map((p) => p.period),
    lorentz: points.map((p) => p.lorentz.surge_over_a),
    first_harmonic: points.map((p) => p.first_harmonic.surge_over_a),
    harmonic_balance: points.map((p) => hb(p).surge_over_a),
    peak_over_a: points.map((p) => hb(p).peak_over_a),
    drag_top: points.map((p) => hb(p).drag_peak[0]),
    drag_mid: points.map((p) => hb(p).drag_peak[1]),
    s3_re: points.map((p) => hb(p).harmonics[1]?.re ?? 0),
    s3_im: points.map((p) => hb(p).harmonics[1]?.im ?? 0),
  };
}

/** Compares every named array of two curves; prints each deviation, then asserts them. */
function compareCurves(label, page, cli) {
  const a = curveArrays(page);
  const b = curveArrays(cli);
  const dev = Object.keys(a).map((k) => [k, deviation(a[k], b[k])]);
  const at = (k) => {
    const scale = Math.max(...b[k].map(Math.abs));
    const i = a[k].reduce((best, v, j) => (Math.abs(v - b[k][j]) > Math.abs(a[k][best] - b[k][best]) ? j : best), 0);
    return `T=${a.period[i]} ${a[k][i]} vs ${b[k][i]} (scale ${scale})`;
  };
  console.log(`${label} against the CLI: ${dev.map(([k, v]) => `${k} ${v.toExponential(1)}${v > RTOL ? ` (at ${at(k)})` : ''}`).join(', ')}`);
  let worst = 0;
  for (const k of Object.keys(a)) {
    const w = compare(`${label} ${k}`, a[k], b[k]);
    worst = Math.max(worst, w);
  }
  return worst;
}

test('the view\'s curve, its series and its balance at the selected period equal tlp nonlinear; the plots draw them; the URL keeps it', async () => {
  const r = await page.evaluate(() => ({ job: tlpNonlinear.job(), series: tlpNonlinear.series(), point: tlpNonlinear.point(), landed: tlpNonlinear.landed(), open: tlpNonlinear.open(),
    curve: tlpNonlinear.data('vp-nl-curve'), diff: tlpNonlinear.data('vp-nl-diff'), harm: tlpNonlinear.data('vp-nl-harm'), time: tlpNonlinear.data('vp-nl-time'),
    points: tlpDebug.lastPoints.map((p) => p.period), hash: location.hash, K: document.getElementById('nl-harmonics').value, status: document.getElementById('nl-series-status').textContent }));
  assert.equal(r.open, true, 'nl=1 opens the view');
  assert.equal(r.K, '11', 'nlk=11 sets K');
  assert.ok(r.job && r.job.ok, `curve solved: ${JSON.stringify(r.job && r.job.error)}`);
  const sendOf = (what) => r.landed.filter((l) => l.what === what).at(-1).send;
  const curveSend = sendOf('curve');
  assert.equal(curveSend.inputs.points, 60, 'the view\'s curve has 60 periods');
  assert.equal(curveSend.harmonics, 11);
  const cli = tlpNonlinear(curveSend).points;
  const wCurve = compareCurves('curve', r.job.points, cli);
  for (const p of r.job.points) assert.ok(p.harmonic_balance.converged && p.harmonic_balance.residual <= 1e-10, `T=${p.period}: converged, residual ${p.harmonic_balance.residual}`);
  // The selected period: the grid period of the page's curve nearest 9 s.
  const nearest = r.points.reduce((a, b) => (Math.abs(b - 9) < Math.abs(a - 9) ? b : a));
  assert.equal(r.series.period, nearest, 'the series is at the selected grid period');
  assert.equal(r.point.period, nearest, 'the balance is at the selected grid period');
  const seriesSend = sendOf('series');
  const ref = tlpNonlinear(seriesSend, ['--period', String(seriesSend.period), '--series']);
  let wSeries = 0;
  const seriesDev = SERIES_KEYS.map(([k, f]) => `${k} ${deviation(f(r.series.data), f(ref)).toExponential(1)}`);
  console.log(`series against the CLI: ${seriesDev.join(', ')}`);
  for (const [k, f] of SERIES_KEYS) {
    const w = compare(`series ${k}`, f(r.series.data), f(ref));
    wSeries = Math.max(wSeries, w);
  }
  const wPoint = compareCurves('point', [r.point.data], tlpNonlinear(sendOf('point')).points);
  const times = r.landed.map((l) => `${l.what} ${Math.round(l.ms)} ms`).join(', ');
  console.log(`nonlinear view against tlp nonlinear: curve ${wCurve.toExponential(2)}, series ${wSeries.toExponential(2)}, point ${wPoint.toExponential(2)} of the largest value (tolerance ${RTOL}); in the worker: ${times}`);
  // The plots draw these numbers: the three curves at the view's periods, the difference, the bars, one closed period.
  const sorted = [...r.job.points].sort((a, b) => a.period - b.period);
  const col = (data, k) => sorted.map((p) => data[k][data[0].indexOf(p.period)]);
  assert.deepEqual(col(r.curve, 1), sorted.map((p) => p.lorentz.surge_over_a));
  assert.deepEqual(col(r.curve, 2), sorted.map((p) => p.first_harmonic.surge_over_a));
  assert.deepEqual(col(r.curve, 3), sorted.map((p) => p.harmonic_balance.surge_over_a));
  sorted.forEach((p, i) => {
    const want = 100 * (p.lorentz.surge_over_a / p.harmonic_balance.surge_over_a - 1);
    assert.ok(Math.abs(r.diff[1][i] - want) <= 1e-12 * Math.max(1, Math.abs(want)), `difference at T=${p.period}`);
  });
  const h = r.point.data.harmonic_balance.harmonics;
  assert.deepEqual(h.map((q) => q.n), [1, 3, 5, 7, 9, 11]);
  const s1 = Math.hypot(h[0].re, h[0].im);
  assert.deepEqual(r.harm[0], h.map((q) => q.n));
  h.forEach((q, i) => assert.ok(Math.abs(r.harm[1][i] - Math.hypot(q.re, q.im) / s1) <= 1e-15, `|S_${q.n}|/|S_1|`));
  assert.equal(r.time[0].at(-1), 1, 'the period is closed at t/T = 1');
  assert.equal(r.time[1].at(-1), r.time[1][0]);
  assert.match(r.status, /Lorentz\/exact − 1 = /);
  assert.match(r.hash, /(^#|&)nl=1(&|$)/, 'the URL keeps the view open');
  assert.match(r.hash, /(^#|&)nlk=11(&|$)/, 'the URL keeps K');
  assert.deepEqual(problems, []);
});

const SERIES_KEYS = [
  ['t', (s) => s.t],
  ['surge exact', (s) => s.surge_exact],
  ['surge lorentz', (s) => s.surge_lorentz],
  ['drag top exact', (s) => s.drag[0].exact],
  ['drag top lorentz', (s) => s.drag[0].lorentz],
  ['drag mid exact', (s) => s.drag[1].exact],
  ['drag mid lorentz', (s) => s.drag[1].lorentz],
];

test('a pin of the same inputs takes the view\'s curve; the CSV carries the view\'s tables', async () => {
  await page.fill('#pin-label', 'A = 0.5 m');
  await page.click('#pin');
  await settled(page);
  const r = await page.evaluate(() => ({ job: tlpNonlinear.job(), pins: tlpNonlinear.pins(), requests: tlpNonlinear.requests(), csv: tlpDebug.csv(), curve: tlpNonlinear.data('vp-nl-curve'), labels: tlpNonlinear.labels('vp-nl-curve') }));
  assert.deepEqual(r.pins[0].points, r.job.points, 'the pin shows the view\'s curve');
  assert.ok(r.labels.includes('A = 0.5 m (harmonic balance)'), `pin drawn: ${r.labels}`);
  const rows = r.csv.split('\n');
  const head = rows.find((l) => l.startsWith('nonlinear,curve,'));
  assert.ok(head, 'the nonlinear table\'s header');
  const cols = head.split(',');
  const cur = rows.filter((l) => l.startsWith('nonlinear,current,'));
  assert.equal(cur.length, 60);
  assert.equal(rows.filter((l) => l.startsWith('nonlinear,A = 0.5 m,')).length, 60);
  const sorted = r.job.points;
  cur.forEach((l, i) => {
    const c = l.split(',');
    assert.equal(Number(c[cols.indexOf('harmonic_balance_surge_over_a')]), sorted[i].harmonic_balance.surge_over_a);
  });
  assert.ok(rows.filter((l) => l.startsWith('nonlinear_series,')).length >= 64);
  assert.deepEqual(problems, []);
});

test('screenshots of the view: normal, projector, phone (no sideways scrolling)', async () => {
  const dir = await ensureOut();
  const shoot = async (name) => {
    await settled(page);
    for (const part of ['nl-curves', 'nl-period']) {
      await page.locator(`#${part}`).scrollIntoViewIfNeeded();
      await page.locator(`#${part}`).screenshot({ path: `${dir}/${name}-${part.slice(3)}.png` });
    }
  };
  const before = await page.evaluate(() => tlpNonlinear.requests());
  await shoot('nonlinear');
  await page.click('#projector');
  await shoot('nonlinear-projector');
  await page.click('#projector');
  await page.setViewportSize({ width: 390, height: 844 });
  await page.evaluate(() => new Promise((r) => setTimeout(r, 300))); // the views' resize observer (100 ms)
  await shoot('nonlinear-phone');
  const w = await page.evaluate(() => ({ doc: document.documentElement.scrollWidth, win: innerWidth, plots: [...document.querySelectorAll('#view-nonlinear .vplot canvas')].map((c) => c.getBoundingClientRect().width) }));
  assert.ok(w.doc <= w.win, `no sideways scrolling: ${w.doc} > ${w.win}`);
  assert.ok(w.plots.length >= 5 && w.plots.every((x) => x >= 330), `plots ${w.plots} px wide`);
  assert.equal(await page.evaluate(() => tlpNonlinear.requests()), before, 'redrawing asks the solver nothing');
  await page.setViewportSize({ width: 1280, height: 720 });
  assert.deepEqual(problems, []);
});

test('from file:// (the single-file dist): the view opens and draws the selected period', async () => {
  const d = await open(env.browser, `${distUrl()}${IDLE}#points=20&nl=1`);
  const drawn = await until(d.page, () => tlpNonlinear.point() && tlpNonlinear.data('vp-nl-harm') && tlpNonlinear.data('vp-nl-time'), null, 120000);
  const r = await d.page.evaluate(() => ({ series: tlpNonlinear.series(), point: tlpNonlinear.point() }));
  assert.ok(drawn && r.series.ok && r.point.ok, `drawn from file://: ${JSON.stringify([r.series?.error, r.point?.error])}`);
  assert.deepEqual(d.problems, []);
  await d.context.close();
});

test('no work while a slider moves; a job abandoned by a slider move never lands', async () => {
  // A drag: mass steps 60 ms apart; the view asks nothing of its worker meanwhile.
  const before = await page.evaluate(() => tlpNonlinear.requests());
  const during = await page.evaluate(async () => {
    const el = document.getElementById('in-mass');
    let started = 0;
    for (let i = 1; i <= 10; i++) {
      el.value = String(1000 + 20 * i);
      el.dispatchEvent(new Event('input', { bubbles: true }));
      const r0 = tlpNonlinear.requests();
      await new Promise((r) => setTimeout(r, 60));
      started += tlpNonlinear.requests() - r0;
    }
    return started;
  });
  assert.equal(during, 0, 'no nonlinear request started during the drag');
  // A job in flight, then a slider move at once: it is abandoned, and its answer never lands.
  const { caught, abandoned0, landed0, dragged } = await page.evaluate(async () => {
    for (let i = 0; i < 4000 && tlpNonlinear.inflight() !== 'curve'; i++) await new Promise((r) => setTimeout(r, 2));
    const out = { caught: tlpNonlinear.inflight() === 'curve', abandoned0: tlpNonlinear.abandoned(), landed0: tlpNonlinear.landed().length, dragged: tlpDebug.state().mass };
    const el = document.getElementById('in-mass');
    el.value = '1500';
    el.dispatchEvent(new Event('input', { bubbles: true }));
    el.dispatchEvent(new Event('change', { bubbles: true }));
    return out;
  });
  assert.ok(caught, 'the curve job started after the drag');
  // The view catches up with the final inputs: their selected period lands,
  // then their curve is in flight (not waited for: it takes seconds).
  await page.waitForFunction(() => tlpNonlinear.landed().some((l) => l.what === 'point' && l.send.inputs.mass === 1500) && tlpNonlinear.inflight() === 'curve', null, { timeout: 120000, polling: 50 });
  const r = await page.evaluate(() => ({ abandoned: tlpNonlinear.abandoned(), landed: tlpNonlinear.landed(), requests: tlpNonlinear.requests(), job: tlpNonlinear.job() }));
  assert.equal(r.abandoned, abandoned0 + 1, 'the job in flight was abandoned');
  assert.ok(!r.landed.some((l) => l.what === 'curve' && l.send.inputs.mass === dragged), `the abandoned curve (mass ${dragged}) never landed`);
  const later = r.landed.slice(landed0);
  assert.ok(later.length >= 2 && later.every((l) => l.send.inputs.mass === 1500), `only the final inputs landed after the move: ${later.map((l) => `${l.what} ${l.send.inputs.mass}`)}`);
  assert.notEqual(JSON.parse(r.job.base).mass, dragged, 'the curve shown is not the abandoned one');
  assert.ok(r.requests > before, 'the view caught up after the drag');
  console.log(`slider drag: ${during} nonlinear requests during 10 steps, ${r.abandoned - abandoned0} job abandoned, ${r.requests - before} requests after`);
  assert.deepEqual(problems, []);
  await context.close();
});

