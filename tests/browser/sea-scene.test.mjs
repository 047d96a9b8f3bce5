// The scene's recording, snapshot and printed handout, and the scene in
// sea-state mode: the Record button's WebM holds frames over the requested
// duration (within one frame interval; read from the WebM's own block
// timestamps), or the page states why it cannot record; the Snapshot is a
// PNG of the scene's size; the print layout (A4, print media) shows no
// control, every plot and caption, and no plot taller than a page, each
// kept whole (break-inside: avoid), and page.pdf() prints it; in sea-state
// mode the drawn platform offset at t equals the realisation's ζ(t) × E
// (within a pixel), the page's ζ(t) equals `tlp sea --series` for the same
// seed (1e-9) and differs for another seed; screenshots of the sea scene in
// the normal, projector and phone layouts.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, ensureOut, flagOf, TLP, IDLE, until, platformEdgePx } from './helpers.mjs';

const env = useBrowser();

// ------------------------------------------------------------------ WebM
/** Reads an EBML variable-size integer at `i`: {value, length, unknown}. */
function vint(buf, i, keepMarker) {
  const b = buf[i];
  let len = 1;
  while (len <= 8 && !(b & (0x80 >> (len - 1)))) len++;
  let v = keepMarker ? b : b & (0xff >> len);
  let allOnes = v === (0xff >> len);
  for (let k = 1; k < len; k++) {
    v = v * 256 + buf[i + k];
    if (buf[i + k] !== 0xff) allOnes = false;
  }
  return { value: v, length: len, unknown: !keepMarker && allOnes };
}

const MASTERS = new Set([0x18538067, 0x1f43b675, 0xa0, 0x1549a966, 0x1654ae6b, 0xae]);

/**
 * The frame timestamps (s) of a WebM from its clusters' timecodes and its
 * blocks' relative timecodes (a flat walk: master elements are entered, so
 * the unknown sizes MediaRecorder writes need no special case), and the
 * first video track's codec.
 */
export function webmFrames(buf) {
  let scale = 1e6;
  let cluster = 0;
  const times = [];
  let codec = null;
  let i = 0;
  while (i < buf.length) {
    const id = vint(buf, i, true);
    const size = vint(buf, i + id.length, false);
    const start = i + id.length + size.length;
    if (MASTERS.has(id.value)) {
      i = start;
      continue;
    }
    const data = buf.subarray(start, start + size.value);
    if (id.value === 0x2ad7b1) scale = data.reduce((a, b) => a * 256 + b, 0);
    else if (id.value === 0xe7) cluster = data.reduce((a, b) => a * 256 + b, 0);
    else if (id.value === 0x86 && !codec) codec = Buffer.from(data).toString('latin1');
    else if (id.value === 0xa3 || id.value === 0xa1) {
      const track = vint(data, 0, false);
      const rel = (data[track.length] << 8) | data[track.length + 1];
      times.push(((cluster + (rel > 32767 ? rel - 65536 : rel)) * scale) / 1e9);
    }
    i = start + size.value;
  }
  return { times: times.sort((a, b) => a - b), codec };
}

/** Clicks Record and returns the downloaded file's bytes and the page's summary. */
async function record(page) {
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 120000 }), page.click('#scene-record')]);
  const bytes = await readFile(await download.path());
  return { bytes, name: download.suggestedFilename(), last: await page.evaluate(() => tlpRecord.last()) };
}

/** Checks one recording: a WebM whose frames span the requested duration within one frame interval. */
function checkRecording({ bytes, last }, label) {
  assert.ok(bytes.length > 1000, `${label}: a non-empty file (${bytes.length} bytes)`);
  assert.deepEqual([...bytes.subarray(0, 4)], [0x1a, 0x45, 0xdf, 0xa3], `${label}: an EBML (WebM) file`);
  const { times, codec } = webmFrames(bytes);
  assert.ok(times.length >= 10, `${label}: ${times.length} frames in the WebM (page drew ${last.frames} in ${last.wall_s} s)`);
  const span = times[times.length - 1] - times[0];
  const interval = span / (times.length - 1);
  const duration = span + interval;
  // The frames come as the page draws them (irregular on a busy machine,
  // and the encoder may skip one): "one frame" is the longest gap between
  // consecutive frames of this recording.
  const longest = Math.max(...times.slice(1).map((t, i) => t - times[i]));
  console.log(`${label}: ${codec}, ${times.length} frames (page drew ${last.frames}), duration ${duration.toFixed(3)} s, requested ${last.requested_s.toFixed(3)} s (page: ${last.wall_s.toFixed(3)} s from its first frame to the stop), frame interval ${(interval * 1000).toFixed(1)} ms (longest ${(longest * 1000).toFixed(1)} ms), ${bytes.length} bytes`);
  assert.ok(Math.abs(duration - last.requested_s) <= longest, `${label}: duration ${duration} s vs requested ${last.requested_s} s (one frame: ${longest} s)`);
}

test('Record: a regular-wave loop of one period (n·T/speed) as WebM, or the page says why not; Snapshot: a PNG of the scene', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}#at=4`);
  await page.evaluate(() => tlpDebug.scene.settled());
  const why = await page.evaluate(() => tlpRecord.unsupported());
  if (why) {
    // The statement by the button is the test's subject then.
    const s = await page.evaluate(() => ({ disabled: document.getElementById('scene-record').disabled, text: document.getElementById('rec-status').textContent, title: document.getElementById('scene-record').title }));
    console.log(`recording unavailable: ${why}`);
    assert.ok(s.disabled && s.text.includes(why) && s.title.includes(why), JSON.stringify(s));
  } else {
    await page.selectOption('#scene-speed', '2');
    await page.selectOption('#rec-length', '1');
    const f = await page.evaluate(() => tlpDebug.scene.field());
    const r = await record(page);
    assert.equal(r.name, 'tlp-scene.webm');
    assert.ok(Math.abs(r.last.requested_s - f.period / 2) < 1e-9, `requested ${r.last.requested_s} s = T/2 at 2×`);
    checkRecording(r, 'regular wave, 1 period at 2×');
  }
  const [shot] = await Promise.all([page.waitForEvent('download'), page.click('#scene-snapshot')]);
  const png = await readFile(await shot.path());
  const size = await page.evaluate(() => [document.getElementById('scene').width, document.getElementById('scene').height]);
  assert.deepEqual([...png.subarray(1, 4)], [0x50, 0x4e, 0x47], 'a PNG');
  const w = png.readUInt32BE(16);
  const h = png.readUInt32BE(20);
  assert.ok(Math.abs(w - size[0]) <= 1 && Math.abs(h - size[1]) <= 1, `PNG ${w}×${h} vs scene ${size}`);
  assert.deepEqual(problems, []);
  await context.close();
});

// ------------------------------------------------------------------ print
const A4_CSS_PX = { width: Math.floor((186 / 25.4) * 96), height: Math.floor((273 / 25.4) * 96) };

test('Print: A4 layout with the parameters, every plot and caption, no control, no plot taller than a page or breakable; page.pdf() prints it', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}#points=60&at=7`, { viewport: { width: A4_CSS_PX.width, height: 900 } });
  await page.evaluate(() => tlpSea.settled());
  await page.emulateMedia({ media: 'print' });
  await page.evaluate(() => tlpPrint.prepare());
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const m = await page.evaluate(() => {
    const box = (el) => { const r = el.getBoundingClientRect(); return { w: r.width, h: r.height, top: r.top + scrollY, shown: r.width > 0 && r.height > 0 && getComputedStyle(el).visibility !== 'hidden' }; };
    const controls = [...document.querySelectorAll('button, select, input, #controls, .toolbar, #scene-box')].filter((el) => box(el).shown).map((el) => el.id || el.tagName);
    const plots = ['plot-response', 'plot-rt', 'plot-profile', 'vp-sea', 'vp-energy', 'vp-added', 'vp-damping', 'vp-exc', 'vp-fixed'].map((id) => {
      const el = document.getElementById(id);
      const c = el && el.querySelector('canvas');
      return { id, ...(el ? box(el) : { shown: false }), canvas: c ? box(c) : null, avoid: el ? getComputedStyle(el).breakInside : null };
    });
    const captions = ['#print-params table', '#sea-stats-table', '#sea-caption', '#caption-view-energy', '#hydro-caption', '#view-help table.symbols'].map((sel) => {
      const el = document.querySelector(sel);
      return { sel, shown: !!el && box(el).shown, text: el ? el.textContent.length : 0 };
    });
    const dark = [...document.querySelectorAll('body, header, #plots, #views, .view')].map((el) => getComputedStyle(el).backgroundColor).filter((c) => {
      const v = c.match(/\d+/g);
      return v && v.length >= 3 && (v.length < 4 || +v[3] > 0) && (+v[0] + +v[1] + +v[2]) / 3 < 200;
    });
    return { controls, plots, captions, dark, params: document.querySelector('#print-params').textContent };
  });
  console.log(`print: ${m.plots.map((p) => `${p.id} ${Math.round(p.w)}×${Math.round(p.h)}`).join(', ')}`);
  assert.deepEqual(m.controls, [], 'no control is printed');
  assert.deepEqual(m.dark, [], 'no dark background');
  for (const p of m.plots) {
    assert.ok(p.shown && p.canvas && p.canvas.shown, `${p.id} printed with its canvas`);
    assert.ok(p.canvas.w <= A4_CSS_PX.width + 1, `${p.id} canvas ${p.canvas.w} px fits the page width ${A4_CSS_PX.width}`);
    assert.ok(p.h < A4_CSS_PX.height, `${p.id} (${p.h} px) shorter than a page`);
    assert.equal(p.avoid, 'avoid', `${p.id} is not broken across pages`);
  }
  for (const c of m.captions) assert.ok(c.shown && c.text > 20, `${c.sel} printed`);
  assert.match(m.params, /Water depth h/);
  assert.match(m.params, /Significant wave height Hs/);
  const pdf = await page.pdf({ format: 'A4', margin: { top: '12mm', bottom: '12mm', left: '12mm', right: '12mm' }, printBackground: true });
  const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page[^s]/g) || []).length;
  const dir = await ensureOut();
  await (await import('node:fs/promises')).writeFile(`${dir}/handout.pdf`, pdf);
  console.log(`print: ${pages} A4 pages, ${pdf.length} bytes (test-output/handout.pdf)`);
  assert.ok(pages >= 2 && pages <= 12, `${pages} pages`);
  await page.evaluate(() => tlpPrint.end());
  assert.deepEqual(problems, []);
  await context.close();
});

// ------------------------------------------------------------------ sea state
const NOT_SEA = new Set(['amplitude', 'period_min', 'period_max', 'points', 'periods']);

/** `tlp sea --series` for the page's inputs and sea state. */
function cliSeries(inputs, sea, seed, duration, dt) {
  const args = ['sea', '--series', '--format', 'json', '--seed', String(seed), '--duration', String(duration), '--dt', String(dt)];
  for (const [k, v] of Object.entries(inputs)) {
    if (NOT_SEA.has(k)) continue;
    if (!flagOf(k)) throw new Error(`no CLI flag for ${k}`);
    args.push(flagOf(k), String(v));
  }
  for (const [k, v] of Object.entries(sea)) args.push(flagOf(k) || `--${k}`, String(v));
  return JSON.parse(execFileSync(TLP, args, { encoding: 'utf8', maxBuffer: 256 << 20 }));
}

const seaReady = (page) => until(page, () => tlpDebug.seaScene && tlpDebug.seaScene.realisation() && (tlpDebug.seaScene.long() || tlpDebug.seaScene.longError()), null, 240000);
// The page's sum (wasm responses, JS cos/sin) against the native series:
// measured 2.3e-10 of max|ζ| at the defaults.
const SERIES_RTOL = Number(process.env.TLP_SERIES_RTOL || 1e-9);
const SEED = 2024;

test('sea-state scene: ζ(t) = `tlp sea --series` (same seed), another seed differs; drawn offset = E·ζ(t); seed in the URL; trace and histogram; screenshots', async () => {
  const dir = await ensureOut();
  const { page, problems, context } = await open(env.browser, `${env.server.url}#points=60&at=7&scene=sea&seed=${SEED}`, { viewport: { width: 1600, height: 1000 } });
  // One wavelength each side: the platform wide enough on the canvas to find its edge.
  await page.selectOption('#scene-waves', '1');
  assert.ok(await seaReady(page), 'realisation and 3 h series received');
  const st = await page.evaluate(() => ({ mode: tlpDebug.seaScene.mode(), seed: tlpDebug.seaScene.seed(), send: tlpDebug.seaScene.send(), real: tlpDebug.seaScene.realisation(), long: tlpDebug.seaScene.long(), longError: tlpDebug.seaScene.longError(), error: tlpDebug.seaScene.error(), hash: location.hash, link: document.getElementById('sea-link').href, shownSeed: document.getElementById('sea-seed').textContent }));
  assert.equal(st.mode, 'sea');
  assert.equal(st.seed, SEED);
  assert.equal(st.error, null);
  assert.equal(st.longError, null);
  assert.equal(st.shownSeed, String(SEED));
  assert.match(st.hash, new RegExp(`scene=sea.*seed=${SEED}|seed=${SEED}.*scene=sea`));
  assert.ok(st.link.endsWith(st.hash), `link ${st.link}`);
  assert.ok(st.real.n >= 200, `${st.real.n} components`);

  // The page's sum at the CLI's times equals the CLI's series.
  const ref = cliSeries(st.send.inputs, st.send.sea, SEED, 300, 0.5);
  const z = await page.evaluate((ts) => tlpDebug.seaScene.zeta(ts), ref.t);
  const scale = Math.max(...ref.zeta.map(Math.abs));
  const dev = Math.max(...z.map((v, i) => Math.abs(v - ref.zeta[i]))) / scale;
  const other = cliSeries(st.send.inputs, st.send.sea, SEED + 1, 300, 0.5);
  const apart = Math.max(...other.zeta.map((v, i) => Math.abs(v - ref.zeta[i]))) / scale;
  console.log(`sea series: page vs tlp sea --series (seed ${SEED}, ${ref.t.length} samples): max |Δζ|/max|ζ| = ${dev.toExponential(2)}; seed ${SEED + 1} differs by ${apart.toFixed(2)} × max|ζ|`);
  assert.ok(dev <= SERIES_RTOL, `page ζ vs CLI: ${dev}`);
  assert.ok(apart > 0.3, `another seed gives another series (${apart})`);
  assert.ok(Math.abs(st.real.m0 - ref.surge.m0) <= 1e-6 * ref.surge.m0, `m0 ${st.real.m0} vs ${ref.surge.m0}`);

  // The drawn platform at the series' largest |ζ|: offset E·ζ(t)·sx within a pixel.
  const k = ref.zeta.reduce((b, v, i) => (Math.abs(v) > Math.abs(ref.zeta[b]) ? i : b), 0);
  let d = await page.evaluate((t) => tlpDebug.scene.drawAt(t), ref.t[k]);
  const E = [1, 2, 5, 10, 20, 50, 100, 200, 500].find((e) => e * Math.abs(ref.zeta[k]) * d.sx >= 25) || 500;
  await page.selectOption('#scene-exag', String(E));
  for (const t of [ref.t[k], ref.t[Math.floor(k / 2)]]) {
    d = await page.evaluate((tt) => tlpDebug.scene.drawAt(tt), t);
    const zeta = ref.zeta[ref.t.indexOf(t)];
    const expected = d.restLeft + E * zeta * d.sx;
    const edge = await platformEdgePx(page);
    console.log(`sea scene at t = ${t} s: ζ = ${zeta.toExponential(3)} m, E = ${E}: drawn edge ${edge} px, expected ${expected.toFixed(2)} px (page: left ${d.drag.platformLeft.toFixed(2)}, offset ${d.drag.offsetPx.toFixed(2)} px, rest ${d.restLeft.toFixed(2)}, sx ${d.sx.toFixed(4)})`);
    assert.equal(d.exaggeration, E);
    assert.ok(edge != null && Math.abs(edge - expected) <= 1.0 * d.dpr + 0.5, `t = ${t}: edge ${edge} vs ${expected}`);
    d.drag.tetherBottoms.forEach(([x], j) => assert.ok(Math.abs(x - d.anchors[j][0]) < 1e-6, `tether ${j + 1} on its anchor`));
  }
  // The trace and the histogram: the statistics named with their values.
  const cap = await page.evaluate(() => document.getElementById('sea-panel-caption').textContent);
  assert.match(cap, /2√m0 = [\d.]+ m \(significant amplitude\)/);
  assert.match(cap, /most probable maximum in 3 h = [\d.]+ m/);
  assert.match(cap, /histogram: \d+ maxima of 3 h, sample significant amplitude/);
  assert.ok(st.long.count > 500, `${st.long.count} maxima in 3 h`);
  await page.evaluate(() => tlpDebug.scene.play(true));
  await page.screenshot({ path: `${dir}/sea-scene-desktop.png` });
  // A recording of the sea: the scene with the trace and histogram, 5 s.
  if (!(await page.evaluate(() => tlpRecord.unsupported()))) {
    await page.setViewportSize({ width: 1280, height: 720 });
    await page.selectOption('#rec-length', '5');
    const r = await record(page);
    assert.equal(r.name, 'tlp-sea.webm');
    assert.equal(r.last.requested_s, 5);
    checkRecording(r, 'sea state, 5 s');
  }
  // "new sea": another seed, in the URL, another realisation.
  await page.click('#sea-new');
  assert.ok(await until(page, (s) => tlpDebug.seaScene.realisation() && tlpDebug.seaScene.realisation().seed !== s, SEED, 120000), 'new sea drawn');
  const again = await page.evaluate(() => ({ seed: tlpDebug.seaScene.seed(), hash: location.hash }));
  assert.notEqual(again.seed, SEED);
  assert.ok(again.hash.includes(`seed=${again.seed}`));
  await page.click('#projector');
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await page.screenshot({ path: `${dir}/sea-scene-projector.png` });
  // Back to the regular wave: the scene draws the field again.
  await page.click('#scene-mode-regular');
  d = await page.evaluate(() => tlpDebug.scene.drawAt(0));
  assert.equal(await page.evaluate(() => tlpDebug.seaScene.mode()), 'regular');
  assert.ok(!(await page.evaluate(() => location.hash)).includes('scene=sea'));
  assert.deepEqual(problems, []);
  await context.close();

  const phone = await open(env.browser, `${env.server.url}#points=60&at=7&scene=sea&seed=${SEED}`, { viewport: { width: 390, height: 844 } });
  assert.ok(await seaReady(phone.page));
  const m = await phone.page.evaluate(() => ({ scroll: document.documentElement.scrollWidth, width: innerWidth, trace: document.getElementById('sea-trace').getBoundingClientRect().width }));
  assert.ok(m.scroll <= m.width, `no sideways scrolling (${m.scroll} > ${m.width})`);
  assert.ok(m.trace >= 330, `trace ${m.trace} px wide`);
  await phone.page.screenshot({ path: `${dir}/sea-scene-phone.png`, fullPage: false });
  assert.deepEqual(phone.problems, []);
  await phone.context.close();
});
