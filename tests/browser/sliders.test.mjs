// Every slider changes the numbers behind the plots, and those numbers equal
// what the native CLI (`target/release/tlp curve`) prints for the same
// parameters. A non-geometry slider reuses the fluid solution; a geometry
// one re-solves it.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile } from 'node:fs/promises';
import { useBrowser, open, idle, setSlider, cli, close, ensureOut, IDLE } from './helpers.mjs';

let page, context;
useBrowser(async (env) => {
  // Fewer periods keep the CLI comparisons quick; the page's default is 200.
  ({ page, context } = await open(env.browser, `${env.server.url}${IDLE}#points=40`));
});
after(async () => {
  const dir = await ensureOut();
  await writeFile(`${dir}/cli-deviation.json`, JSON.stringify(worst, null, 2));
});

// The page (wasm) and the CLI (native): wasm's and the native libm differ
// in the last bits and the solver (fast Lorentz quadrature, shared sin/cos)
// amplifies that to about 2e-9 without drag (R at T = 2 s) and 3e-8 in Rd. Tolerances:
// TLP_RTOL (default 1e-8, absolute 1e-10) for the no-drag fields and
// TLP_DRAG_RTOL (default 1e-7) for the drag ones. The largest deviations seen
// are written to test-output/cli-deviation.json.
const EXACT = ['period', 'omega', 'k', 'response_no_drag', 'reflection_no_drag', 'transmission_no_drag'];
const DRAG = ['response', 'reflection', 'transmission', 'phase', 'rd1', 'rd2'];
const DRAG_RTOL = Number(process.env.TLP_DRAG_RTOL || 1e-7);
const RTOL = Number(process.env.TLP_RTOL || 1e-8);
const ATOL = 1e-10;
const worst = {};
const rel = (a, b) => Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);

const plotted = () => page.evaluate(() => ({
  inputs: tlpDebug.lastInputs,
  points: tlpDebug.lastPoints,
  fluid: tlpDebug.fluid_solves,
  error: tlpDebug.error,
  response: tlpDebug.plots.response.data.map((a) => Array.from(a)),
  rt: tlpDebug.plots.rt.data.map((a) => Array.from(a)),
  x: tlpDebug.view().x,
}));

function assertMatchesCli(p) {
  const ref = cli(p.inputs);
  assert.equal(p.points.length, ref.length);
  for (let i = 0; i < ref.length; i++) {
    for (const f of [...EXACT, ...DRAG]) {
      const tol = EXACT.includes(f) ? RTOL : DRAG_RTOL;
      if (p.points[i][f] !== null && ref[i][f] !== null) worst[f] = Math.max(worst[f] || 0, rel(p.points[i][f], ref[i][f]));
      assert.ok(close(p.points[i][f], ref[i][f], tol, ATOL), `point ${i} ${f}: page ${p.points[i][f]} CLI ${ref[i][f]}`);
    }
    assert.equal(p.points[i].status, ref[i].status);
  }
  // The arrays the plots draw (x axis = period, ascending) are those numbers.
  assert.equal(p.x, 'T');
  for (let i = 0; i < ref.length; i++) {
    assert.ok(close(p.response[0][i], ref[i].period, RTOL, ATOL));
    assert.ok(close(p.response[1][i], ref[i].response, DRAG_RTOL, ATOL), `plotted |S|/A ${i}`);
    assert.ok(close(p.response[2][i], ref[i].response_no_drag, RTOL, ATOL), `plotted no-drag ${i}`);
    assert.ok(close(p.rt[1][i], ref[i].reflection, DRAG_RTOL, ATOL), `plotted R ${i}`);
    assert.ok(close(p.rt[2][i], ref[i].transmission, DRAG_RTOL, ATOL), `plotted T ${i}`);
    assert.ok(close(p.rt[3][i], ref[i].reflection ** 2 + ref[i].transmission ** 2, DRAG_RTOL, ATOL), `plotted R²+T² ${i}`);
    // And exactly the page's own numbers.
    assert.equal(p.response[1][i], p.points[i].response);
    assert.equal(p.rt[1][i], p.points[i].reflection);
  }
}

// "The plot changed": the largest relative change of the plotted x, |S|/A
// and R arrays (a changed length counts as a change), against CHANGE_MIN.
// Round-off and the drag iteration's tolerance move them by < 1e-9; every
// slider move below changes them by more than 1e-4.
const CHANGE_MIN = 1e-6;
function change(a, b) {
  let worstRel = 0;
  for (const [p, q] of [[a.response[0], b.response[0]], [a.response[1], b.response[1]], [a.rt[1], b.rt[1]]]) {
    if (p.length !== q.length) return Infinity;
    p.forEach((v, i) => { if (v != null && q[i] != null) worstRel = Math.max(worstRel, rel(v, q[i])); });
  }
  return worstRel;
}
const changed = (a, b) => change(a, b) > CHANGE_MIN;

test('the starting curve equals the CLI', async () => {
  const p = await plotted();
  assert.equal(p.error, null);
  assertMatchesCli(p);
});

// [key, new value, geometry?] — every slider of the page but the modes
// (tested under both methods below).
const MOVES = [
  ['mass', 2500, false], ['amplitude', 0.4, false], ['draft', 3, true], ['half_width', 5, true],
  ['depth', 25, true], ['diameter', 0.08, false], ['cd', 0.6, false], ['cm', 1.6, false],
  ['damping', 200, false], ['inset', 0.3, false],
  ['period_min', 3, true], ['period_max', 18, true], ['points', 30, true],
];

for (const [key, value, geometry] of MOVES) {
  test(`slider ${key} changes the plot to the CLI's numbers (${geometry ? 'fluid re-solved' : 'fluid cache reused'})`, async () => {
    const before = await plotted();
    await setSlider(page, key, value);
    const after = await plotted();
    assert.equal(after.error, null, JSON.stringify(after.error));
    assert.equal(after.inputs[key], value);
    assert.equal(await page.inputValue(`#in-${key}-num`), String(value), 'number box follows the slider');
    const c = change(after, before);
    console.log(`slider ${key}: largest relative change of the plotted arrays ${c}`);
    assert.ok(c > CHANGE_MIN, `plotted data changed by ${c} (at least ${CHANGE_MIN} relative)`);
    if (geometry) {
      assert.equal(after.fluid - before.fluid, after.points.length, 'geometry change: one fluid solve per period');
    } else {
      assert.equal(after.fluid, before.fluid, 'non-geometry change: no fluid solve');
    }
    assertMatchesCli(after);
  });
}

// The converged (Galerkin) solver does not read N: the modes slider solves no
// fluid problem and leaves the numbers as they were (to the drag iteration's
// tolerance: a warm-started re-solve of the dynamics may land a few 1e-11
// away). Under plain matching N is the truncation: a fluid re-solve and new
// numbers.
test('slider modes under the converged method: no fluid solve, the same numbers', async () => {
  const before = await plotted();
  assert.equal(before.inputs.method, 'galerkin');
  await setSlider(page, 'modes', 12);
  const after = await plotted();
  assert.equal(after.error, null, JSON.stringify(after.error));
  assert.equal(await page.inputValue('#in-modes-num'), '12', 'number box follows the slider');
  assert.equal(after.fluid, before.fluid, 'no fluid solve: the converged solver does not read N');
  const c = change(after, before);
  console.log(`slider modes (Galerkin): largest relative change ${c}`);
  assert.ok(c <= 1e-9, `the numbers stay (relative change ${c})`);
  assertMatchesCli(after);
});

test('slider modes under plain matching: fluid re-solved, new numbers equal to the CLI', async () => {
  await page.check('#in-paper');
  await idle(page);
  const before = await plotted();
  assert.equal(before.inputs.method, 'plain');
  assert.equal(before.inputs.modes, 12, 'the slider\'s N (set above) is used');
  await setSlider(page, 'modes', 20);
  const after = await plotted();
  assert.equal(after.error, null, JSON.stringify(after.error));
  assert.equal(after.inputs.modes, 20);
  const c = change(after, before);
  console.log(`slider modes (plain): largest relative change ${c}`);
  assert.ok(c > CHANGE_MIN, `plotted data changed by ${c}`);
  assert.equal(after.fluid - before.fluid, after.points.length, 'N under plain matching: one fluid solve per period');
  assertMatchesCli(after);
  await page.uncheck('#in-paper');
  await idle(page);
  assert.equal((await plotted()).inputs.method, 'galerkin');
});

test('material selector and custom E/density: no fluid solve, CLI numbers', async () => {
  for (const m of ['polyethylene', 'gfrp', 'custom']) {
    const before = await plotted();
    await page.selectOption('#in-material', m);
    await idle(page);
    if (m === 'custom') {
      await page.fill('#in-youngs_gpa', '4.5');
      await page.fill('#in-tether_density', '1300');
      await idle(page);
    }
    const after = await plotted();
    assert.equal(after.error, null);
    assert.equal(after.fluid, before.fluid);
    assert.ok(changed(after, before), `${m} changed the curve`);
    if (m === 'custom') {
      assert.equal(after.inputs.youngs, 4.5e9);
      assert.equal(after.inputs.tether_density, 1300);
    } else {
      assert.equal(after.inputs.material, m);
    }
    assertMatchesCli(after);
  }
});

test('keyboard: arrow keys move a focused slider and redraw', async () => {
  const before = await plotted();
  await page.focus('#in-mass');
  for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowRight');
  await idle(page);
  const after = await plotted();
  assert.equal(after.inputs.mass, before.inputs.mass + 5 * 10);
  assert.equal(after.fluid, before.fluid);
  assertMatchesCli(after);
});

test('a rapid drag is coalesced and ends on the final position', async () => {
  const before = await plotted();
  await page.evaluate(() => {
    const el = document.getElementById('in-draft');
    for (let i = 0; i <= 40; i++) {
      el.value = String(2 + i * 0.05);
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }
  });
  await idle(page);
  const after = await plotted();
  assert.equal(after.inputs.draft, 4);
  const skipped = await page.evaluate(() => tlpDebug.skipped);
  assert.ok(skipped > 0, 'intermediate positions were skipped');
  assert.ok(after.fluid - before.fluid < 41 * after.points.length, 'not every position was solved');
  assertMatchesCli(after);
  await context.close();
});
