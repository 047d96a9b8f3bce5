// The teaching views (www/views.js): the energy identity R² + T² + P_abs/P_inc = 1, the
// hydrodynamic coefficients against `tlp hydro`, the live convergence view
// against `tlp curve --method plain --modes N`, and screenshots.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, idle, setSlider, close, ensureOut, TLP, flagOf, IDLE } from './helpers.mjs';

const env = useBrowser();
const TOL = Number(process.env.TLP_DRAG_RTOL || 1e-7);

/** `tlp <cmd>` for a solver inputs object (periods as a list allowed); returns its points. */
function tlp(cmd, inputs, skip = []) {
  const args = [cmd, '--format', 'json'];
  for (const [k, v] of Object.entries(inputs)) {
    if (skip.includes(k) || v === undefined) continue;
    if (k === 'periods') args.push('--periods', v.map(String).join(','));
    else if (flagOf(k)) args.push(flagOf(k), String(v));
    else throw new Error(`no CLI flag for ${k}`);
  }
  return JSON.parse(execFileSync(TLP, args, { encoding: 'utf8', maxBuffer: 64 << 20 })).points;
}
const DYNAMIC = ['mass', 'amplitude', 'material', 'youngs', 'tether_density', 'diameter', 'cd', 'cm', 'damping', 'inset'];

async function settled(page) {
  await idle(page);
  await page.evaluate(() => window.tlpViews.settled());
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
}

// R² + T² + P_abs/P_inc = 1: energy conservation in the fluid, for the
// dragged surge as for any other (docs/model.md §8). P_abs/P_inc is the page's
// work of the wave force on the moving platform (F_w, S from the solver), R
// and T its far-field amplitudes: two independent sets of numbers.
// TLP_ENERGY_TOL (default 5e-13, 3x the 1.7e-13 measured on the converged
// default, interpolated in frequency; 1e-15 plain): the worst error is printed.
const ENERGY_TOL = Number(process.env.TLP_ENERGY_TOL || 5e-13);

for (const [name, hash] of [['converged (Galerkin, interpolated in frequency)', '#points=60'], ['plain matching N = 15', '#points=60&method=plain'], ['plain, Cd = 0, linear damping', '#points=40&method=plain&cd=0&damping=300']]) {
  test(`energy view (${name}): R² + T² + P_abs/P_inc = 1 at every point, P_abs from the work of the wave force; R² and T² are the R/T plot's`, async () => {
    const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}${hash}`);
    await settled(page);
    const r = await page.evaluate(() => ({ e: tlpViews.data('vp-energy'), rt: tlpDebug.plots.rt.data.map((a) => Array.from(a)), n: tlpDebug.lastPoints.length }));
    const [x, r2, t2, ab] = r.e;
    assert.equal(x.length, r.n, 'one point per period');
    let drawn = 0;
    let negative = 0;
    let worst = 0;
    for (let i = 0; i < x.length; i++) {
      if (r2[i] == null) continue;
      drawn += 1;
      assert.ok(ab[i] != null, `T=${x[i]}: absorbed fraction drawn`);
      const err = Math.abs(r2[i] + t2[i] + ab[i] - 1);
      worst = Math.max(worst, err);
      assert.ok(err < ENERGY_TOL, `T=${x[i]}: R² + T² + P_abs/P_inc = ${r2[i]} + ${t2[i]} + ${ab[i]} = 1 + ${r2[i] + t2[i] + ab[i] - 1}`);
      // The same R and T as the reflection/transmission plot (same x order).
      assert.equal(r.rt[0][i], x[i]);
      assert.ok(close(r2[i], r.rt[1][i] ** 2, 1e-14), `R² at ${x[i]}`);
      assert.ok(close(t2[i], r.rt[2][i] ** 2, 1e-14), `T² at ${x[i]}`);
      if (ab[i] < -1e-9) negative += 1;
    }
    console.log(`energy identity (${name}): worst |R² + T² + P_abs/P_inc − 1| = ${worst.toExponential(2)} over ${drawn} periods (tolerance ${ENERGY_TOL})`);
    assert.ok(drawn > 30, `${drawn} points drawn`);
    // Some absorption, so that a lost or mis-scaled work term cannot pass.
    const most = Math.max(...ab.filter((v) => v != null).map(Math.abs));
    assert.ok(most > 1e-3, `|P_abs/P_inc| up to ${most}`);
    const caption = await page.locator('#view-energy .caption').textContent();
    assert.match(caption, /can change sign/);
    if (negative) assert.match(caption, /negative at \d+ of/);
    assert.deepEqual(problems, []);
    await context.close();
  });
}

test('hydrodynamic coefficients equal tlp hydro, from the cached fluid solutions (no extra fluid solve)', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}#points=40`);
  await settled(page);
  const check = async (label) => {
    const h = await page.evaluate(() => ({ ...tlpViews.hydro(), curveSolves: tlpDebug.fluid_solves, state: tlpDebug.state() }));
    assert.equal(h.error, null, label);
    assert.equal(h.fluid_solves, h.curveSolves, `${label}: hydro caused no fluid solve`);
    const ref = tlp('hydro', h.inputs, DYNAMIC);
    assert.equal(h.points.length, ref.length, label);
    // 1e-8 relative to the series' largest value: wasm's and glibc's libm
    // differ in the last bits, which the solver amplifies to ~1e-9 absolute
    // where a coefficient is tiny (T of the fixed body at T = 2 s is 1.6e-3).
    for (const f of ['period', 'added_mass', 'radiation_damping', 'excitation_force', 'fixed_reflection', 'fixed_transmission']) {
      const scale = Math.max(...ref.map((r) => Math.abs(r[f])));
      h.points.forEach((p, i) => {
        assert.ok(Math.abs(p[f] - ref[i][f]) <= 1e-8 * scale, `${label} T=${p.period} ${f}: ${p[f]} vs ${ref[i][f]}`);
      });
    }
    return h;
  };
  const h = await check('base case');
  // The plotted numbers are these, in both forms.
  const dim = await page.evaluate(() => tlpViews.data('vp-added'));
  const sorted = [...h.points].sort((a, b) => a.period - b.period);
  sorted.forEach((p, i) => assert.equal(dim[1][i], p.added_mass));
  await page.check('#hydro-dimless');
  const nd = await page.evaluate(() => ({ a: tlpViews.data('vp-added'), l: tlpViews.data('vp-damping'), f: tlpViews.data('vp-exc') }));
  const s = h.state;
  sorted.forEach((p, i) => {
    assert.ok(close(nd.a[1][i], p.added_mass / (s.water_density * 2 * s.half_width * s.draft), 1e-14));
    assert.ok(close(nd.l[1][i], p.radiation_damping / (s.water_density * p.omega * 2 * s.half_width * s.draft), 1e-14));
    assert.ok(close(nd.f[1][i], p.excitation_force / (s.water_density * s.gravity * 2 * s.draft), 1e-14));
  });
  assert.match(await page.locator('#hydro-caption').textContent(), /ρw·2bd/);
  // Physics, two routes to one number (Haskind, symmetric body): the plotted
  // damping equals |F_exc/A|² / (2ρw g c_g), F_exc from the scattering problem.
  for (const p of sorted) {
    const kh = p.k * s.depth;
    const cg = (p.omega / (2 * p.k)) * (1 + (2 * kh) / Math.sinh(2 * kh));
    const haskind = p.excitation_force ** 2 / (2 * s.water_density * s.gravity * cg);
    assert.ok(close(p.radiation_damping, haskind, 1e-6), `Haskind at T=${p.period}: ${p.radiation_damping} vs ${haskind}`);
  }
  // Non-geometry change: new curve, same fluid solutions, hydro unchanged and still no solve.
  await setSlider(page, 'mass', 1500);
  await settled(page);
  await check('mass 1500');
  // Geometry change and the paper's truncation: new numbers, still equal to the CLI.
  await setSlider(page, 'draft', 3);
  await settled(page);
  await check('draft 3');
  await page.check('#in-paper');
  await settled(page);
  const hp = await check('plain N = 15');
  assert.equal(hp.inputs.method, 'plain');
  assert.deepEqual(problems, []);
  await context.close();
});

test('convergence view equals tlp curve --method plain --modes N at its three periods; the main cache is kept', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}#points=40&at=9`);
  await settled(page);
  const job = await page.evaluate(() => tlpViews.convergence());
  assert.equal(job.done, true);
  assert.deepEqual(job.modes, Array.from({ length: 60 }, (_, i) => i + 1));
  const pts = await page.evaluate(() => tlpDebug.lastPoints.map((p) => p.period));
  const nearest = pts.reduce((a, b) => (Math.abs(b - 9) < Math.abs(a - 9) ? b : a));
  assert.deepEqual(job.periods, [nearest, 2 + 18 / 4, 2 + 3 * 18 / 4]);
  for (const n of [1, 4, 15, 33, 60]) {
    const ref = tlp('curve', { ...job.inputs, method: 'plain', modes: n, periods: job.periods });
    const i = job.modes.indexOf(n);
    job.periods.forEach((t, k) => {
      assert.ok(close(job.reflection[k][i], ref[k].reflection, TOL), `N=${n} T=${t} R: ${job.reflection[k][i]} vs ${ref[k].reflection}`);
      assert.ok(close(job.response[k][i], ref[k].response, TOL), `N=${n} T=${t} |S|/A`);
    });
  }
  const conv = tlp('curve', { ...job.inputs, method: 'galerkin', periods: job.periods });
  job.periods.forEach((t, k) => assert.ok(close(job.converged.reflection[k], conv[k].reflection, TOL), `converged R at ${t}`));
  // The plotted series are these numbers.
  const d = await page.evaluate(() => tlpViews.data('vp-conv-r'));
  assert.deepEqual(d[0], job.modes);
  assert.deepEqual(d[1], job.reflection[0]);
  assert.ok(d[4].every((v) => v === job.converged.reflection[0]), 'converged value as a horizontal line');
  // Convergence is real: N = 60 is much closer to the converged value than N = 1.
  for (let k = 0; k < 3; k++) {
    const c = job.converged.reflection[k];
    assert.ok(Math.abs(job.reflection[k][59] - c) < Math.abs(job.reflection[k][0] - c), `T=${job.periods[k]}`);
  }
  // Its own solver: a mass change after the sweep re-uses the curve's fluid cache.
  const before = await page.evaluate(() => tlpDebug.fluid_solves);
  await setSlider(page, 'mass', 1200);
  await settled(page);
  assert.equal(await page.evaluate(() => tlpDebug.fluid_solves), before, 'no fluid solve on the main solver');
  const job2 = await page.evaluate(() => tlpViews.convergence());
  assert.equal(job2.inputs.mass, 1200, 'the view follows the inputs');
  assert.equal(job2.done, true);
  assert.notDeepEqual(job2.response, job.response);
  assert.match(await page.locator('#conv-status').textContent(), /N = 1 to 60 done/);
  assert.deepEqual(problems, []);
  await context.close();
});

test('screenshots of the views: normal, projector, phone', async () => {
  const dir = await ensureOut();
  for (const [name, viewport, projector] of [['views', { width: 1280, height: 720 }, false], ['views-projector', { width: 1280, height: 720 }, true], ['views-phone', { width: 390, height: 844 }, false]]) {
    const { page, problems, context } = await open(env.browser, `${env.server.url}#points=100`, { viewport });
    if (projector && await page.locator('#projector').count()) {
      await page.click('#projector');
      await idle(page);
    }
    await settled(page);
    // Projector mode hides the views (page.js: the main view fits 1280x720 with no scrolling).
    if (projector) {
      assert.equal(await page.locator('#views').isVisible(), false);
      await page.screenshot({ path: `${dir}/${name}.png` });
    }
    for (const id of projector ? [] : ['view-energy', 'view-hydro', 'view-convergence', 'view-help']) {
      await page.locator(`#${id}`).scrollIntoViewIfNeeded();
      await page.locator(`#${id}`).screenshot({ path: `${dir}/${name}-${id.replace('view-', '')}.png` });
    }
    if (viewport.width < 500) {
      const w = await page.evaluate(() => ({ doc: document.documentElement.scrollWidth, win: innerWidth, plot: document.querySelector('#vp-energy canvas').getBoundingClientRect().width }));
      assert.ok(w.doc <= w.win, `no sideways scrolling: ${w.doc} > ${w.win}`);
      assert.ok(w.plot >= 330, `energy plot ${w.plot} px wide`);
    }
    assert.deepEqual(problems, []);
    await context.close();
  }
});
