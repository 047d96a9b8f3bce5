// The page loads cleanly from a local server and from dist/tlp-surge.html
// (file://), both paths (worker, direct) give identical numbers, and a
// screenshot is kept under test-output/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { useBrowser, open, ensureOut, distUrl, DIST } from './helpers.mjs';

const env = useBrowser();

function checkPlotted(dbg) {
  assert.equal(dbg.error, null);
  assert.equal(dbg.points.length, 200, 'default sweep: 200 periods');
  assert.equal(dbg.points[0].period, 2);
  assert.equal(dbg.points[199].period, 20);
  for (const s of dbg.series) {
    assert.equal(s.length, 200);
  }
  for (const v of dbg.series[1]) assert.ok(Number.isFinite(v) && v > 0, `response ${v}`);
}

// The response plot's last series is the sea view's linearised transfer,
// whose work tlpSea.settled() counts (not tlpDebug.idle()): wait for both,
// or the two pages may be compared while one of them has it still pending.
const snapshot = async (page) => {
  await page.evaluate(() => window.tlpSea?.settled());
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
  return shot(page);
};
const shot = (page) => page.evaluate(() => ({
  error: tlpDebug.error,
  mode: tlpDebug.mode,
  fluid: tlpDebug.fluid_solves,
  points: tlpDebug.lastPoints,
  series: tlpDebug.plots.response.data.map((a) => Array.from(a)),
  profile: tlpDebug.lastProfile,
}));

test('page loads from the local server with no console error and no failed request', async () => {
  const { page, problems, requests, context } = await open(env.browser, env.server.url);
  const dbg = await snapshot(page);
  assert.equal(dbg.mode, 'worker');
  checkPlotted(dbg);
  // At most one fluid solve per period (none twice). The converged default
  // interpolates each worker's 100 periods in frequency (src/fluid/interp.rs:
  // a few dozen exact solves each), so fewer than 200.
  assert.ok(dbg.fluid >= 1 && dbg.fluid <= 200, `fluid solves ${dbg.fluid}: at most one per period`);
  assert.ok(dbg.profile && dbg.profile.z.length > 10, 'tether profile drawn');
  assert.deepEqual(problems, []);
  for (const u of requests) assert.ok(u.startsWith(env.server.url) || u.startsWith('data:') || u.startsWith('blob:'), `off-site request ${u}`);
  const wasm = requests.filter((u) => u.endsWith('.wasm'));
  const workers = await page.evaluate(() => tlpDebug.client.workers.length);
  assert.ok(workers >= 1);
  // The curve's workers and the sea view's own worker (sea.js), once each.
  assert.equal(wasm.length, workers + 1, 'only the workers load the wasm, once each (none on the main thread)');
  const dir = await ensureOut();
  await page.screenshot({ path: `${dir}/page.png` });
  await context.close();
});

test('dist/tlp-surge.html works from file:// with no console error', async () => {
  assert.ok(existsSync(DIST), 'run ./build.sh dist first');
  const { page, problems, requests, context } = await open(env.browser, distUrl());
  const dbg = await snapshot(page);
  assert.equal(dbg.mode, 'worker');
  checkPlotted(dbg);
  assert.deepEqual(problems, []);
  for (const u of requests) assert.ok(/^(file|data|blob):/.test(u), `request outside the file: ${u}`);
  assert.equal(requests.filter((u) => u.startsWith('file:')).length, 1, 'only the HTML file itself is read');
  // The same numbers as the served page.
  const served = await open(env.browser, env.server.url);
  assert.deepEqual(dbg.points, (await snapshot(served.page)).points);
  await page.click('button[data-preset=fig11]');
  await page.waitForFunction(() => tlpDebug.pins().length === 3);
  await page.evaluate(() => tlpDebug.idle());
  assert.deepEqual(problems, []);
  const dir = await ensureOut();
  await page.screenshot({ path: `${dir}/dist-fig11.png` });
  await served.context.close();
  await context.close();
});

test('worker path and direct (?direct) path give identical numbers', async () => {
  const hash = '#draft=3&mass=3000&amplitude=0.25&material=gfrp&points=60&at=12';
  const w = await open(env.browser, `${env.server.url}${hash}`);
  const d = await open(env.browser, `${env.server.url}?direct${hash}`);
  const a = await snapshot(w.page);
  const b = await snapshot(d.page);
  assert.equal(a.mode, 'worker');
  assert.equal(b.mode, 'direct');
  assert.equal(a.points.length, 60);
  assert.deepEqual(a.points, b.points);
  assert.deepEqual(a.series, b.series);
  assert.deepEqual(a.profile, b.profile);
  assert.deepEqual(w.problems, []);
  assert.deepEqual(d.problems, []);
  // And after the same slider move in both.
  for (const p of [w.page, d.page]) {
    await p.fill('#in-half_width-num', '5.5');
    await p.evaluate(() => tlpDebug.idle());
  }
  assert.deepEqual((await snapshot(w.page)).points, (await snapshot(d.page)).points);
  await w.context.close();
  await d.context.close();
});
