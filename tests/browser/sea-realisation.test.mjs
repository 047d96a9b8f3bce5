// The sea state's realisation through the page's worker: `sea_series` gives
// the series of `tlp sea --series` for the same inputs, sea state and seed
// (wasm against native: their libm differ in the last bits, which the β
// iteration carries into the transfer, as in sea.test.mjs); `sea_realisation`
// gives the components with the scene's samples (x on three wavelengths of
// the peak, z on the tethers) and the statistics of `tlp sea`; a bad seed is
// refused naming `seed`. The measured deviations are written to
// test-output/sea-realisation-deviation.json.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, idle, close, flagOf, ensureOut, TLP, IDLE } from './helpers.mjs';

const TOL = Number(process.env.TLP_SERIES_TOL || 1e-9);
const worst = {};
let page, context, problems;
useBrowser(async (e) => {
  ({ page, context, problems } = await open(e.browser, `${e.server.url}${IDLE}#points=20`));
  await idle(page);
});
after(async () => {
  const dir = await ensureOut();
  await writeFile(`${dir}/sea-realisation-deviation.json`, JSON.stringify(worst, null, 2));
  await close(context);
});

const NOT_SEA = new Set(['amplitude', 'period_min', 'period_max', 'points', 'periods']);
const SEA = { hs: 0.2, tp: 9.6, gamma: 3.3 };

/** `tlp sea --series` for the page's curve `inputs`, the sea state and `extra` flags. */
function cliSeries(inputs, extra) {
  const args = ['sea', '--series', '--format', 'json'];
  for (const [k, v] of Object.entries(inputs)) {
    if (NOT_SEA.has(k) || v == null) continue;
    args.push(flagOf(k), String(v));
  }
  for (const [k, v] of Object.entries({ ...SEA, ...extra })) args.push(flagOf(k), String(v));
  return JSON.parse(execFileSync(TLP, args, { encoding: 'utf8', maxBuffer: 256 << 20 }));
}

const request = (req) => page.evaluate((r) => tlpDebug.client.request({ ...r, inputs: tlpDebug.lastInputs }), req);

test('sea_series equals `tlp sea --series` for the same seed; another seed differs', async () => {
  const inputs = await page.evaluate(() => tlpDebug.lastInputs);
  const req = { kind: 'sea_series', sea: SEA, seed: 42, duration: 600, dt: 0.5 };
  const res = await request(req);
  assert.equal(res.ok, true, JSON.stringify(res.error));
  const page_ = res.series;
  const cli = cliSeries(inputs, { seed: 42, duration: 600, dt: 0.5 });
  for (const k of ['seed', 'components', 'dt', 'duration']) assert.equal(page_[k], cli[k], k);
  for (const k of ['t', 'eta_left', 'eta_right', 'zeta', 'tether1_mid', 'tether2_mid']) {
    assert.equal(page_[k].length, cli[k].length, k);
    let d = 0;
    for (let i = 0; i < cli[k].length; i += 1) d = Math.max(d, Math.abs(page_[k][i] - cli[k][i]));
    worst[k] = d;
    console.log(`${k}: max |page - CLI| = ${d.toExponential(2)} m`);
    assert.ok(d <= TOL, `${k}: ${d}`);
  }
  assert.equal(page_.surge_maxima.count, cli.surge_maxima.count);
  const other = (await request({ ...req, seed: 43 })).series;
  const diff = other.zeta.reduce((a, v, i) => a + (v - page_.zeta[i]) ** 2, 0) / other.zeta.length;
  console.log(`seeds 42 and 43: mean (Δζ)² / m0 = ${(diff / cli.surge.m0).toFixed(3)}`);
  assert.ok(diff > 0.3 * cli.surge.m0, String(diff));
  assert.deepEqual(problems, []);
});

test('sea_realisation gives the components, the scene\'s samples and the statistics', async () => {
  const res = await request({ kind: 'sea_realisation', sea: SEA, seed: 42 });
  assert.equal(res.ok, true, JSON.stringify(res.error));
  const r = res.realisation;
  const n = r.components.length;
  assert.ok(n >= 200, String(n));
  assert.equal(r.scene.eta.length, n);
  assert.equal(r.scene.tether1.length, n);
  assert.equal(r.scene.eta[0].re.length, r.scene.x.length);
  assert.equal(r.scene.tether2[n - 1].im.length, r.scene.z.length);
  // The tethers' tops are the platform: Z(-d) = ζ per component.
  let top = 0;
  for (let i = 0; i < n; i += 1) {
    const c = r.components[i];
    const j = r.scene.z.length - 1;
    top = Math.max(top, Math.hypot(r.scene.tether1[i].re[j] - c.surge.re, r.scene.tether1[i].im[j] - c.surge.im) / Math.hypot(c.surge.re, c.surge.im));
  }
  worst.tether_top = top;
  console.log(`tether top against the surge, per component: ${top.toExponential(2)} relative`);
  assert.ok(top < 1e-9, String(top));
  // The same seed's phases as the series'.
  const s = (await request({ kind: 'sea_series', sea: SEA, seed: 42, duration: 60 })).series;
  const zeta0 = r.components.reduce((a, c) => a + c.amplitude * (c.surge.re * Math.cos(c.phase) - c.surge.im * Math.sin(c.phase)), 0);
  worst.zeta0 = Math.abs(zeta0 - s.zeta[0]);
  assert.ok(Math.abs(zeta0 - s.zeta[0]) < 1e-12, `${zeta0} vs ${s.zeta[0]}`);
  const stats = r.surge;
  assert.ok(Math.abs(r.m0_surge / stats.m0 - 1) < 1e-3 && Math.abs(stats.significant_amplitude - 2 * Math.sqrt(stats.m0)) < 1e-12);
  const bad = await request({ kind: 'sea_realisation', sea: SEA, seed: -1 });
  assert.equal(bad.ok, false);
  assert.equal(bad.error.parameter, 'seed');
  assert.match(bad.error.message, /valid range/);
  assert.deepEqual(problems, []);
});
