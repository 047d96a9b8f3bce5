// Invalid input, presets, pins, CSV export, URL state, x axes, period pick.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, idle, setNumber, cli, close, ensureOut, TLP, IDLE } from './helpers.mjs';

const env = useBrowser();

const allData = (page) => page.evaluate(() => Object.fromEntries(
  Object.entries(tlpDebug.plots).map(([k, u]) => [k, u.data.map((a) => Array.from(a, (v) => (v === undefined ? 'undef' : v)))]),
));

function assertNoNaN(data) {
  for (const [k, series] of Object.entries(data)) {
    series.forEach((s, si) => s.forEach((v, i) => {
      assert.ok(v === null || v === 'undef' || Number.isFinite(v), `${k} series ${si} point ${i} is ${v}`);
    }));
  }
}

test('slack tethers: message beside the mass input, last curves kept greyed, no NaN', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}#points=60`);
  const good = await allData(page);
  await setNumber(page, 'mass', 20000);
  const row = page.locator('.param[data-key=mass]');
  assert.ok(await row.evaluate((el) => el.classList.contains('invalid')));
  const msg = await row.locator('.msg').textContent();
  assert.match(msg, /^mass: /);
  assert.match(msg, /slack/);
  assert.match(msg, /valid range/);
  assert.ok(await page.locator('#error').isVisible());
  assert.ok(await page.locator('#plots').evaluate((el) => el.classList.contains('stale')), 'curves greyed');
  const shown = await allData(page);
  assert.deepEqual(shown, good, 'the last valid curves stay');
  assertNoNaN(shown);
  assert.equal((await page.evaluate(() => tlpDebug.error)).parameter, 'mass');
  const dir = await ensureOut();
  await page.screenshot({ path: `${dir}/invalid-mass.png` });
  // Other invalid inputs name their own parameter.
  await setNumber(page, 'mass', 1000);
  assert.equal(await page.evaluate(() => tlpDebug.error), null);
  assert.ok(!(await page.locator('#plots').evaluate((el) => el.classList.contains('stale'))));
  await page.click('#more summary');
  for (const [key, value] of [['draft', 25], ['inset', 9], ['diameter', 0], ['modes', 0]]) {
    // N is read (and sent) only under plain matching (state.js toInputs).
    if (key === 'modes') {
      await page.check('#in-paper');
      await idle(page);
    }
    const old = await page.inputValue(`#in-${key}-num`);
    await setNumber(page, key, value);
    const err = await page.evaluate(() => tlpDebug.error);
    assert.equal(err?.parameter, key, `${key}=${value}`);
    assert.ok(await page.locator(`.param[data-key=${key}]`).evaluate((el) => el.classList.contains('invalid')));
    assert.notEqual(await page.locator(`.param[data-key=${key}] .msg`).textContent(), '');
    assertNoNaN(await allData(page));
    await setNumber(page, key, old);
    assert.equal(await page.evaluate(() => tlpDebug.error), null);
    if (key === 'modes') {
      await page.uncheck('#in-paper');
      await idle(page);
    }
  }
  assert.deepEqual(problems, []);
  await context.close();
});

const PRESET_COUNTS = { fig3: 6, fig4: 4, fig6: 4, fig8: 4, fig10: 5, fig11: 3, fig13: 3, fig15: 4 };

test('every preset draws its figure\'s curves', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}`);
  for (const [id, n] of Object.entries(PRESET_COUNTS)) {
    await page.click(`button[data-preset=${id}]`);
    await page.waitForFunction((k) => tlpDebug.pins().length === k && tlpDebug.isIdle, n);
    await idle(page);
    const r = await page.evaluate(() => ({
      pins: tlpDebug.pins(),
      response: tlpDebug.plots.response.series.length,
      rt: tlpDebug.plots.rt.series.length,
      data: tlpDebug.plots.response.data.map((a) => Array.from(a)),
    }));
    assert.equal(r.pins.length, n, id);
    assert.equal(r.response, 6 + n, `${id}: x, drag, no drag, 2 markers + one curve per case + the sea state's`);
    assert.equal(r.rt, 6 + 2 * n, `${id}: R and T per case`);
    for (let i = 0; i < n; i++) {
      const ys = r.data[5 + i].filter((v) => v != null);
      assert.equal(ys.length, r.pins[i].points.length, `${id} pin ${i} fully drawn`);
      assert.ok(ys.every(Number.isFinite));
    }
    if (id === 'fig15') {
      assert.deepEqual(r.pins.map((p) => p.label), ['D = 2.54 cm', 'D = 5.08 cm', 'D = 7.62 cm', 'D = 10.16 cm']);
      // A pin's numbers are the CLI's for its parameters.
      const ref = cli({ depth: 30, diameter: 0.1016, points: 200 });
      r.pins[3].points.forEach((p, i) => assert.ok(close(p.response, ref[i].response, 1e-7), `fig15 D=10.16 point ${i}`));
    }
    if (id === 'fig3') {
      assert.deepEqual(r.pins.map((p) => p.state.modes), [5, 10, 15, 20, 30, 40]);
      assert.ok(r.pins.every((p) => p.state.mass === 100));
    }
  }
  const dir = await ensureOut();
  await page.screenshot({ path: `${dir}/preset-fig15.png` });
  assert.deepEqual(problems, []);
  await context.close();
});

test('pins persist across slider moves; clear pins removes them', async () => {
  const { page, context } = await open(env.browser, `${env.server.url}${IDLE}#points=50`);
  const first = await page.evaluate(() => tlpDebug.lastPoints);
  await page.fill('#pin-label', 'base');
  await page.click('#pin');
  await idle(page);
  await setNumber(page, 'mass', 3000);
  await page.click('#pin');
  await idle(page);
  await setNumber(page, 'half_width', 6);
  const r = await page.evaluate(() => ({ pins: tlpDebug.pins(), series: tlpDebug.plots.response.series.map((s) => s.label) }));
  assert.equal(r.pins.length, 2);
  assert.equal(r.pins[0].label, 'base');
  assert.equal(r.pins[1].label, 'mass=3000 points=50');
  assert.deepEqual(r.pins[0].points, first, 'a pin keeps its numbers');
  assert.ok(r.series.includes('base') && r.series.includes('mass=3000 points=50'));
  assert.equal(await page.locator('#pin-list li').count(), 2);
  await page.click('#clear-pins');
  await idle(page);
  assert.equal(await page.evaluate(() => tlpDebug.pins().length), 0);
  assert.equal(await page.evaluate(() => tlpDebug.plots.response.series.length), 6, 'x, drag, no drag, 2 markers, sea state');
  await context.close();
});

test('Enter in the pin label pins the current curve under that label', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}#points=30&mass=2200`);
  const cur = await page.evaluate(() => tlpDebug.lastPoints);
  await page.fill('#pin-label', 'typed label');
  await page.press('#pin-label', 'Enter');
  await idle(page);
  const r = await page.evaluate(() => ({ pins: tlpDebug.pins(), labels: tlpDebug.plots.response.series.map((s) => s.label), box: document.getElementById('pin-label').value, hash: location.hash }));
  assert.equal(r.pins.length, 1, 'one pin');
  assert.equal(r.pins[0].label, 'typed label');
  assert.equal(r.pins[0].state.mass, 2200);
  assert.deepEqual(r.pins[0].points, cur, 'the pin holds the current curve');
  assert.ok(r.labels.includes('typed label'), 'drawn on the response plot');
  assert.equal(r.box, '', 'the label box is emptied');
  assert.deepEqual(new URLSearchParams(r.hash.slice(1)).getAll('pin').map((p) => JSON.parse(p).label), ['typed label'], 'the pin is in the link');
  // Enter in another box pins nothing.
  await page.click('#more summary');
  await page.press('#in-points-num', 'Enter');
  await idle(page);
  assert.equal(await page.evaluate(() => tlpDebug.pins().length), 1);
  assert.deepEqual(problems, []);
  await context.close();
});

test('Copy link: the clipboard holds the address with the state and pins; opening it restores them', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}#points=30`);
  await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: env.server.url.replace(/\/$/, '') });
  await setNumber(page, 'draft', 3);
  await page.fill('#pin-label', 'deep');
  await page.click('#pin');
  await idle(page);
  await setNumber(page, 'mass', 2500);
  // A slider that moved without its change event has not written the hash yet: Copy link writes it.
  await page.evaluate(() => {
    const el = document.getElementById('in-amplitude');
    el.value = '0.3';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await idle(page);
  await page.click('#link');
  await page.waitForFunction(() => /Link copied|address bar/.test(document.getElementById('status').textContent));
  assert.equal(await page.locator('#status').textContent(), 'Link copied.');
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  assert.equal(copied, page.url(), 'the clipboard holds the page address');
  const q = new URLSearchParams(new URL(copied).hash.slice(1));
  for (const [k, v] of [['draft', '3'], ['mass', '2500'], ['amplitude', '0.3'], ['points', '30']]) assert.equal(q.get(k), v, `${k} in the copied link`);
  assert.deepEqual(q.getAll('pin').map((p) => JSON.parse(p).label), ['deep']);
  const mine = await page.evaluate(() => ({ state: tlpDebug.state(), pins: tlpDebug.pins(), points: tlpDebug.lastPoints }));
  const other = await open(env.browser, copied);
  const theirs = await other.page.evaluate(() => ({ state: tlpDebug.state(), pins: tlpDebug.pins(), points: tlpDebug.lastPoints }));
  assert.deepEqual(theirs.state, mine.state, 'the link restores the state');
  // The same curves (to the drag iteration's tolerance: the copied page's
  // curve was warm-started from the previous one, the link's is solved afresh).
  assert.equal(theirs.points.length, mine.points.length);
  theirs.points.forEach((p, i) => assert.ok(close(p.response, mine.points[i].response), `curve point ${i}`));
  assert.deepEqual(theirs.pins.map((p) => [p.label, p.state]), mine.pins.map((p) => [p.label, p.state]), 'and the pins');
  theirs.pins[0].points.forEach((p, i) => assert.ok(close(p.response, mine.pins[0].points[i].response), `pin point ${i}`));
  assert.deepEqual(other.problems, []);
  await other.context.close();
  assert.deepEqual(problems, []);
  await context.close();
});

test('CSV export matches the plotted data (current curve and pins)', async () => {
  const { page, context } = await open(env.browser, `${env.server.url}${IDLE}#points=30&mass=2000`);
  await page.click('#pin');
  await setNumber(page, 'amplitude', 0.3);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#csv')]);
  assert.equal(download.suggestedFilename(), 'tlp-surge.csv');
  const text = await readFile(await download.path(), 'utf8');
  const [head, ...rows] = text.trim().split('\n').map((l) => l.split(','));
  const col = (name) => head.indexOf(name);
  assert.ok(col('period') > 0 && col('response') > 0 && col('reflection') > 0);
  const r = await page.evaluate(() => ({ cur: tlpDebug.lastPoints, pins: tlpDebug.pins(), data: tlpDebug.plots.response.data.map((a) => Array.from(a)) }));
  const cur = rows.filter((x) => x[0] === 'current');
  const pin = rows.filter((x) => x[0] === r.pins[0].label);
  assert.equal(cur.length, 30);
  assert.equal(pin.length, 30);
  cur.forEach((x, i) => {
    for (const f of ['period', 'omega', 'k', 'response', 'response_no_drag', 'reflection', 'transmission', 'rd1', 'rd2']) {
      assert.equal(Number(x[col(f)]), r.cur[i][f], `${f} ${i}`);
    }
    assert.equal(x[col('status')], r.cur[i].status);
    assert.equal(Number(x[col('response')]), r.data[1][i], 'CSV = plotted |S|/A');
  });
  pin.forEach((x, i) => assert.equal(Number(x[col('response')]), r.pins[0].points[i].response));
  // PNG export produces an image.
  const [png] = await Promise.all([page.waitForEvent('download'), page.click('#png')]);
  assert.equal(png.suggestedFilename(), 'tlp-surge.png');
  const bytes = await readFile(await png.path());
  assert.equal(bytes.subarray(1, 4).toString(), 'PNG');
  assert.ok(bytes.length > 10000);
  await context.close();
});

test('URL state round-trips: a link reproduces the view', async () => {
  const { page, context } = await open(env.browser, `${env.server.url}${IDLE}#points=40`);
  await setNumber(page, 'draft', 3);
  await setNumber(page, 'mass', 2000);
  await page.selectOption('#in-material', 'gfrp');
  await idle(page);
  await page.click('#pin');
  await idle(page);
  await setNumber(page, 'amplitude', 0.5);
  await page.selectOption('#in-x', 'kh');
  await idle(page);
  const url = page.url();
  assert.match(url, /#.*draft=3/);
  const a = await page.evaluate(() => ({ state: tlpDebug.state(), view: tlpDebug.view(), pins: tlpDebug.pins(), points: tlpDebug.lastPoints, x: tlpDebug.plots.response.data[0] }));
  const other = await open(env.browser, url);
  const b = await other.page.evaluate(() => ({ state: tlpDebug.state(), view: tlpDebug.view(), pins: tlpDebug.pins(), points: tlpDebug.lastPoints, x: tlpDebug.plots.response.data[0] }));
  assert.deepEqual(b.state, a.state);
  assert.deepEqual(b.view, a.view);
  assert.equal(b.pins.length, 1);
  assert.equal(b.pins[0].label, a.pins[0].label);
  assert.deepEqual(b.pins[0].state, a.pins[0].state);
  assert.equal(await other.page.inputValue('#in-draft-num'), '3');
  assert.equal(await other.page.inputValue('#in-material'), 'gfrp');
  assert.equal(await other.page.inputValue('#in-x'), 'kh');
  assert.equal(b.points.length, a.points.length);
  b.points.forEach((p, i) => assert.ok(close(p.response, a.points[i].response), `point ${i}`));
  assert.deepEqual(other.problems, []);
  await other.context.close();
  await context.close();
});

test('x axes: ω, kh and ω²h/g are computed from the plotted points', async () => {
  const { page, context } = await open(env.browser, `${env.server.url}${IDLE}#points=25&depth=15`);
  for (const x of ['omega', 'kh', 'nondim', 'T']) {
    await page.selectOption('#in-x', x);
    await idle(page);
    const r = await page.evaluate(() => ({ pts: tlpDebug.lastPoints, data: tlpDebug.plots.response.data.map((a) => Array.from(a)) }));
    const f = { T: (p) => p.period, omega: (p) => p.omega, kh: (p) => p.k * 15, nondim: (p) => p.omega ** 2 * 15 / 9.81 }[x];
    const pts = [...r.pts].sort((p, q) => f(p) - f(q));
    pts.forEach((p, i) => {
      assert.equal(r.data[0][i], f(p), `${x} ${i}`);
      assert.equal(r.data[1][i], p.response);
    });
  }
  await context.close();
});

test('clicking a curve picks the period of the tether profile', async () => {
  const { page, context } = await open(env.browser, `${env.server.url}${IDLE}#points=50`);
  const box = await page.locator('#plot-response .u-over').boundingBox();
  await page.mouse.move(box.x + box.width * 0.75, box.y + box.height / 2);
  await page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2);
  await idle(page);
  const r = await page.evaluate(() => ({ at: tlpDebug.view().at, prof: tlpDebug.lastProfile, pts: tlpDebug.lastPoints }));
  assert.ok(r.at > 14 && r.at < 17, `picked T = ${r.at}`);
  assert.ok(r.pts.some((p) => p.period === r.at), 'a grid period');
  assert.equal(r.prof.period, r.at);
  assert.equal(r.prof.z[0], -20);
  assert.ok(Math.abs(r.prof.tether1[0]) < 1e-12, 'fixed at the seabed');
  assert.ok(close(r.prof.tether1.at(-1), r.prof.surge, 1e-9), 'tether top moves with the platform');
  await context.close();
});

test('defaults, units and slider ranges come from / lie inside the solver\'s table of fields', async () => {
  const { page, context, problems } = await open(env.browser, `${env.server.url}${IDLE}#points=20`);
  const fields = JSON.parse(execFileSync(TLP, ['fields'], { encoding: 'utf8' }));
  const byName = Object.fromEntries(fields.map((f) => [f.name, f]));
  const r = await page.evaluate(() => ({
    sliders: [...document.querySelectorAll('.param input[type=range]')].map((el) => ({ key: el.closest('.param').dataset.key, min: Number(el.min), max: Number(el.max), unit: el.closest('.param').querySelector('.unit-box')?.textContent ?? '' })),
    reset: (() => { document.getElementById('reset').click(); return null; })(),
  }));
  await idle(page);
  const state = await page.evaluate(() => tlpDebug.state());
  for (const s of r.sliders) {
    const f = byName[s.key];
    if (!f) continue; // a page-only control
    assert.equal(s.unit, f.unit, `${s.key} unit`);
    if (f.bounds) {
      const [lo, hi, loIncluded] = f.bounds;
      assert.ok(loIncluded ? s.min >= lo : s.min > lo, `${s.key}: slider min ${s.min} inside ${f.range}`);
      assert.ok(s.max <= hi, `${s.key}: slider max ${s.max} inside ${f.range}`);
    }
  }
  // Reset gives the solver's defaults (the page's own: 200 points).
  for (const [k, v] of Object.entries(state)) {
    if (k === 'points') assert.equal(v, 200);
    else if (byName[k] && byName[k].default !== null) assert.equal(v, byName[k].default, `default ${k}`);
  }
  assert.deepEqual(problems, []);
  await context.close();
});

test('the material choice and its values are the solver\'s presets (materials(), the CLI\'s help)', async () => {
  const { page, context, problems } = await open(env.browser, `${env.server.url}${IDLE}#points=20`);
  // The presets as the CLI prints them (src/params.rs MATERIALS through native code).
  const help = execFileSync(TLP, ['--help'], { encoding: 'utf8' });
  const cliPresets = [...help.matchAll(/^\s+([a-z]+): E ([0-9.e+]+) GPa, ([0-9.e+]+) kg\/m\^3$/gm)].map((m) => ({ name: m[1], youngs: Number(m[2]) * 1e9, density: Number(m[3]) }));
  assert.ok(cliPresets.length >= 3, help);
  const r = await page.evaluate(() => ({
    materials: tlpDebug.client.materials,
    options: [...document.querySelectorAll('#in-material option')].map((o) => ({ value: o.value, text: o.textContent })),
  }));
  assert.deepEqual(r.materials.map((m) => ({ name: m.name, youngs: m.youngs, density: m.density })), cliPresets);
  // One option per preset, in the solver's order, then "custom"; each label shows the solver's numbers.
  assert.deepEqual(r.options.map((o) => o.value), [...r.materials.map((m) => m.name), 'custom']);
  r.materials.forEach((m, i) => {
    assert.ok(r.options[i].text.startsWith(m.label), r.options[i].text);
    assert.ok(r.options[i].text.includes(`${m.youngs / 1e9} GPa`) && r.options[i].text.includes(`${m.density} kg/m³`), r.options[i].text);
  });
  // Choosing a preset sets E and ρt to its values (shown in the custom boxes and sent to the solver by name).
  for (const m of r.materials) {
    await page.selectOption('#in-material', m.name);
    await idle(page);
    const s = await page.evaluate(() => ({ state: tlpDebug.state(), inputs: tlpDebug.lastInputs }));
    assert.equal(s.state.youngs_gpa * 1e9, m.youngs, m.name);
    assert.equal(s.state.tether_density, m.density, m.name);
    assert.equal(s.inputs.material, m.name);
  }
  // "custom" starts from the last preset's values: the solver gets them as numbers and answers the same.
  const last = r.materials.at(-1);
  const before = await page.evaluate(() => tlpDebug.lastPoints.map((p) => p.response));
  await page.selectOption('#in-material', 'custom');
  await idle(page);
  const c = await page.evaluate(() => ({ inputs: tlpDebug.lastInputs, resp: tlpDebug.lastPoints.map((p) => p.response) }));
  assert.equal(c.inputs.youngs, last.youngs);
  assert.equal(c.inputs.tether_density, last.density);
  c.resp.forEach((v, i) => assert.ok(close(v, before[i], 1e-12), `point ${i}`));
  assert.deepEqual(problems, []);
  await context.close();
});

test('a truncated gap series is named in the notes; the converged one is not', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}#points=12&inset=0.002`);
  const notes = () => page.evaluate(() => document.getElementById('point-notes').textContent);
  assert.match(await notes(), /Drag results not converged in the gap modes: inset below/);
  assert.ok(await page.evaluate(() => tlpDebug.lastPoints.every((p) => p.gap_truncated === true)));
  assert.deepEqual(problems, []);
  await context.close();
  // The page's smallest inset on its slider: converged, no note.
  const b = await open(env.browser, `${env.server.url}${IDLE}#points=12&inset=0.01`);
  assert.doesNotMatch(await b.page.evaluate(() => document.getElementById('point-notes').textContent), /not converged in the gap modes/);
  assert.ok(await b.page.evaluate(() => tlpDebug.lastPoints.every((p) => p.gap_truncated === false)));
  assert.deepEqual(b.problems, []);
  await b.context.close();
});
