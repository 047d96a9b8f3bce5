// Converged default vs the paper's truncation: the toggle, the plain-N
// preview shown while a converged curve is computed, and the final label.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, idle, setSlider, cli, close, IDLE } from './helpers.mjs';

const env = useBrowser();

const TOL = Number(process.env.TLP_DRAG_RTOL || 1e-7);

function assertMatchesCli(points, inputs) {
  const ref = cli(inputs);
  assert.equal(points.length, ref.length);
  points.forEach((p, i) => {
    for (const f of ['response', 'response_no_drag', 'reflection', 'transmission']) {
      assert.ok(close(p[f], ref[i][f], TOL), `${inputs.method} T=${p.period} ${f}: ${p[f]} vs ${ref[i][f]}`);
    }
  });
}

test('default is the converged solver, labelled final, equal to tlp curve --method galerkin', async () => {
  const { page, problems } = await open(env.browser, `${env.server.url}${IDLE}#points=40`);
  const d = await page.evaluate(() => ({ final: tlpDebug.final, inputs: tlpDebug.lastInputs, points: tlpDebug.lastPoints }));
  assert.equal(d.inputs.method, 'galerkin');
  assert.equal(d.final, true);
  assert.match(await page.locator('#method-state').textContent(), /converged/);
  assertMatchesCli(d.points, d.inputs);
  assert.deepEqual(problems, []);
});

test('a geometry change shows a plain N = 15 preview first, then the converged curve as final', async () => {
  const { page } = await open(env.browser, `${env.server.url}${IDLE}#points=40`);
  const before = await page.evaluate(() => tlpDebug.previews);
  await setSlider(page, 'draft', 3);
  const d = await page.evaluate(() => ({ final: tlpDebug.final, previews: tlpDebug.previews, inputs: tlpDebug.lastInputs, points: tlpDebug.lastPoints }));
  assert.ok(d.previews > before, 'a preview was drawn');
  assert.equal(d.final, true, 'the last drawn curve is the converged one');
  assert.equal(d.inputs.draft, 3);
  assert.match(await page.locator('#method-state').textContent(), /converged/);
  assertMatchesCli(d.points, d.inputs);
  // A non-geometry change needs no preview.
  const p2 = d.previews;
  await setSlider(page, 'mass', 1500);
  assert.equal(await page.evaluate(() => tlpDebug.previews), p2);
});

test("the paper's-truncation toggle switches to plain matching with N modes and back", async () => {
  const { page } = await open(env.browser, `${env.server.url}${IDLE}#points=40`);
  const conv = await page.evaluate(() => tlpDebug.lastPoints);
  await page.check('#in-paper');
  await idle(page);
  const d = await page.evaluate(() => ({ inputs: tlpDebug.lastInputs, points: tlpDebug.lastPoints, hash: location.hash }));
  assert.equal(d.inputs.method, 'plain');
  assert.equal(d.inputs.modes, 15);
  assert.match(d.hash, /method=plain/);
  assert.match(await page.locator('#method-state').textContent(), /N = 15/);
  assertMatchesCli(d.points, d.inputs);
  // Truncation visibly changes the answer (percent level near resonance).
  const diff = Math.max(...d.points.map((p, i) => Math.abs(p.response - conv[i].response) / conv[i].response));
  assert.ok(diff > 1e-3, `plain N=15 vs converged differ by ${diff}`);
  await page.uncheck('#in-paper');
  await idle(page);
  assert.equal(await page.evaluate(() => tlpDebug.lastInputs.method), 'galerkin');
  // The URL reproduces the plain view.
  const { page: p2 } = await open(env.browser, `${env.server.url}${IDLE}${d.hash}`);
  assert.equal(await p2.evaluate(() => tlpDebug.lastInputs.method), 'plain');
  assert.ok(await p2.isChecked('#in-paper'));
});
