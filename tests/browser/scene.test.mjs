// The animated scene: the drawn platform offset is Re/Im of S times the
// exaggeration at t = 0 and a quarter period (read from the canvas pixels),
// the tether tops move with the platform and their bottoms stay on the
// anchors, the page's field arrays equal `tlp field`, and the animation runs
// on requestAnimationFrame with no frame while paused or hidden.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, idle, ensureOut, flagOf, TLP, distUrl, frames, IDLE, platformEdgePx } from './helpers.mjs';

const env = useBrowser();

/** `tlp field` for the page's inputs, period and sample points. */
function cliField(inputs, period, x, z) {
  const args = ['field', '--period', String(period)];
  for (const [k, v] of Object.entries(inputs)) {
    if (!flagOf(k)) throw new Error(`no CLI flag for ${k}`);
    args.push(flagOf(k), String(v));
  }
  args.push('--x', x.map(String).join(','), '--z', z.map(String).join(','));
  return JSON.parse(execFileSync(TLP, args, { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

const near = (a, b, rel) => Math.abs(a - b) <= rel * Math.max(Math.abs(a), Math.abs(b), 1e-300);

// Each exaggeration offered by the page, smallest first.
const EXAGGERATIONS = [1, 2, 5, 10, 20, 50, 100, 200, 500];

for (const [name, hash] of [['converged (Galerkin)', '#at=7'], ['plain matching N = 15', '#at=7&method=plain']]) {
  test(`scene (${name}): platform offset = E·Re S at t = 0 and E·Im S at a quarter period; tethers follow the platform, anchors stay`, async () => {
    const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}${hash}`);
    await page.evaluate(() => tlpDebug.scene.settled());
    const f = await page.evaluate(() => tlpDebug.scene.field());
    assert.ok(f, 'field received');
    assert.equal(f.method, hash.includes('plain') ? 'plain' : 'galerkin');
    const S = f.drag.surge;
    let d = await page.evaluate(() => tlpDebug.scene.drawAt(0));
    // An exaggeration that makes the offset large enough to measure (≥ 25 px).
    const mag = Math.hypot(S.re, S.im) * d.sx;
    const E = EXAGGERATIONS.find((e) => e * mag >= 25) || 500;
    await page.selectOption('#scene-exag', String(E));
    for (const [t, expectM] of [[0, S.re], [f.period / 4, S.im]]) {
      d = await page.evaluate((tt) => tlpDebug.scene.drawAt(tt), t);
      assert.equal(d.exaggeration, E);
      const expected = d.restLeft + E * expectM * d.sx;
      const edge = await platformEdgePx(page);
      assert.ok(edge != null, 'platform outline found on the canvas');
      assert.ok(Math.abs(edge - expected) <= 1.0 * d.dpr + 0.5, `t = ${t}: drawn left edge ${edge} px, expected ${expected} px (offset ${E * expectM * d.sx} px)`);
      // Tethers: bottoms on the anchors, tops moved by the platform's offset.
      const off = E * expectM * d.sx;
      d.drag.tetherBottoms.forEach(([x, y], j) => {
        assert.ok(Math.abs(x - d.anchors[j][0]) < 1e-6 && Math.abs(y - d.anchors[j][1]) < 1e-6, `tether ${j + 1} bottom on its anchor`);
      });
      d.drag.tetherTops.forEach(([x, y], j) => {
        const rest = d.anchors[j][0];
        assert.ok(Math.abs(x - rest - off) <= 1.0 * d.dpr, `t = ${t}: tether ${j + 1} top moved ${x - rest} px, platform ${off} px`);
        assert.ok(Math.abs(y - d.bottomY) < 1e-6, `tether ${j + 1} top at the platform bottom`);
      });
    }
    // The quarter-period frame really differs from t = 0 (the test can fail).
    assert.ok(Math.abs(S.re - S.im) * E * d.sx > 2, 'Re S and Im S distinguishable on the canvas');
    const dir = await ensureOut();
    await page.locator('#scene-box').screenshot({ path: `${dir}/scene-${hash.includes('plain') ? 'plain' : 'galerkin'}.png` });
    assert.deepEqual(problems, []);
    await context.close();
  });
}

// Page (wasm) against CLI (native), relative 1e-8 (measured: 3e-10 with
// drag, 4e-11 without; the field is solved on the exact fluid solution at
// its period on both sides). The worst deviation is printed.
const FIELD_RTOL = { drag: 1e-8, no_drag: 1e-8 };
test("the scene's field arrays equal `tlp field` for the same inputs (1e-8)", async () => {
  const worstDev = { drag: 0, no_drag: 0 };
  for (const hash of ['#at=9', '#at=5&method=plain&draft=3', '#at=12&damping=200&mass=3000']) {
    const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}${hash}`);
    await page.evaluate(() => tlpDebug.scene.settled());
    const { req, f } = await page.evaluate(() => ({ req: tlpDebug.scene.request(), f: tlpDebug.scene.field() }));
    assert.ok(req.x.length > 50 && req.z.length > 10);
    const ref = cliField(req.inputs, req.period, req.x, req.z);
    assert.equal(f.period, ref.period);
    for (const k of ['omega', 'k', 'wavelength', 'depth', 'draft', 'half_width']) assert.ok(near(f[k], ref[k], 1e-12), `${k}`);
    assert.deepEqual(f.x, ref.x);
    assert.deepEqual(f.z, ref.z);
    let n = 0;
    for (const sol of ['drag', 'no_drag']) {
      assert.equal(f[sol].status, ref[sol].status);
      for (const part of ['re', 'im']) {
        const sa = f[sol].surge[part], sb = ref[sol].surge[part];
        worstDev[sol] = Math.max(worstDev[sol], Math.abs(sa - sb) / Math.max(Math.abs(sa), Math.abs(sb), 1e-300));
        assert.ok(near(sa, sb, FIELD_RTOL[sol]), `${hash} ${sol} surge.${part}: ${sa} vs ${sb}`);
        for (const key of ['eta', 'tether1', 'tether2']) {
          const a = f[sol][key][part];
          const b = ref[sol][key][part];
          assert.equal(a.length, b.length);
          const scale = Math.max(...b.map(Math.abs));
          a.forEach((v, i) => {
            // Relative to the array's largest value (a sample near a node is ~0).
            worstDev[sol] = Math.max(worstDev[sol], Math.abs(v - b[i]) / scale);
            assert.ok(Math.abs(v - b[i]) <= FIELD_RTOL[sol] * scale, `${hash} ${sol} ${key}.${part}[${i}]: ${v} vs ${b[i]}`);
            n += 1;
          });
        }
      }
    }
    assert.ok(n > 400, `${n} values compared`);
    assert.deepEqual(problems, []);
    await context.close();
  }
  console.log(`field against tlp field: worst relative deviation ${worstDev.drag.toExponential(1)} with drag, ${worstDev.no_drag.toExponential(1)} without`);
});

// Frames are counted, not timed: the test waits a number of the page's own
// animation frames (through the unwrapped requestAnimationFrame, so they are
// not counted as the page's) and compares the scene's frame counter.
const WINDOW = 30;

test('animation: requestAnimationFrame only, a frame per display frame while playing, none while paused or hidden; Space toggles play', async () => {
  const context = await env.browser.newContext({ viewport: { width: 1280, height: 720 } });
  // Counts the page's requestAnimationFrame calls; the test's own go through __rawRaf.
  await context.addInitScript(() => {
    window.__raf = 0;
    const raf = window.requestAnimationFrame.bind(window);
    window.__rawRaf = raf;
    window.requestAnimationFrame = (cb) => { window.__raf += 1; return raf(cb); };
    let hidden = false;
    Object.defineProperty(document, 'visibilityState', { get: () => (hidden ? 'hidden' : 'visible'), configurable: true });
    Object.defineProperty(document, 'hidden', { get: () => hidden, configurable: true });
    window.__setHidden = (h) => { hidden = h; document.dispatchEvent(new Event('visibilitychange')); };
  });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push(m.text()); });
  page.on('pageerror', (e) => problems.push(e.message));
  await page.goto(`${env.server.url}${IDLE}`);
  await idle(page);
  await page.evaluate(() => tlpDebug.scene.settled());
  const snap = () => page.evaluate(() => ({ frames: tlpDebug.scene.state().frames, raf: window.__raf, t: tlpDebug.scene.state().t, playing: tlpDebug.scene.state().playing }));

  // Playing: the scene draws in (nearly) every one of WINDOW display frames,
  // each frame requested through requestAnimationFrame.
  let a = await snap();
  await frames(page, WINDOW);
  let b = await snap();
  assert.ok(a.playing, 'plays by default');
  console.log(`playing: ${b.frames - a.frames} scene frames in ${WINDOW} display frames`);
  assert.ok(b.frames - a.frames >= WINDOW - 2, `playing: ${b.frames - a.frames} scene frames in ${WINDOW} display frames`);
  assert.ok(b.raf - a.raf >= b.frames - a.frames, 'every frame was requested through requestAnimationFrame');
  assert.ok(b.t > a.t, 'time advances');

  // Pause (the button): no frames, no rAF requests, time stands still.
  await page.click('#scene-play');
  await frames(page, 2);
  a = await snap();
  await frames(page, WINDOW);
  b = await snap();
  assert.equal(a.playing, false);
  assert.equal(b.frames, a.frames, 'no frame while paused');
  assert.equal(b.raf, a.raf, 'no requestAnimationFrame while paused');
  assert.equal(b.t, a.t);

  // Space plays again.
  await page.evaluate(() => document.activeElement && document.activeElement.blur());
  await page.keyboard.press('Space');
  a = await snap();
  await frames(page, WINDOW);
  b = await snap();
  assert.ok(b.playing && b.frames - a.frames >= WINDOW - 2, `Space resumes the animation: ${b.frames - a.frames} frames`);

  // Hidden tab: nothing drawn, nothing requested; visible again: it resumes.
  await page.evaluate(() => window.__setHidden(true));
  await frames(page, 2);
  a = await snap();
  await frames(page, WINDOW);
  b = await snap();
  assert.equal(b.frames, a.frames, 'no frame while hidden');
  assert.equal(b.raf, a.raf, 'no requestAnimationFrame while hidden');
  await page.evaluate(() => window.__setHidden(false));
  await frames(page, WINDOW);
  const c = await snap();
  assert.ok(c.frames - b.frames >= WINDOW - 2, `visible again: animation resumes (${c.frames - b.frames} frames)`);

  // Arrow keys step the selected period along the curve's grid.
  const before = await page.evaluate(() => tlpDebug.view().at);
  await page.keyboard.press('ArrowRight');
  await idle(page);
  await page.evaluate(() => tlpDebug.scene.settled());
  const after = await page.evaluate(() => ({ at: tlpDebug.view().at, field: tlpDebug.scene.field().period }));
  assert.ok(after.at > before, `ArrowRight: ${before} -> ${after.at}`);
  assert.equal(after.field, after.at, 'the scene follows the selected period');
  assert.deepEqual(problems, []);
  await context.close();
});

/**
 * The scene's simulated time per second of frame time over `n` display
 * frames: Δt / Δ(rAF timestamp), both read in the test's own frame callbacks
 * (the scene advances t by the same timestamps times its speed).
 */
const sceneRate = (page, n = 60) => page.evaluate((k) => new Promise((r) => {
  const s = [];
  const step = (now) => {
    s.push([now, tlpDebug.scene.state().t]);
    if (s.length < k) requestAnimationFrame(step);
    else r((s[k - 1][1] - s[1][1]) / ((s[k - 1][0] - s[1][0]) / 1000));
  };
  requestAnimationFrame(step);
}), n);

test('scene controls: speed scales the time, show picks the drawn solution (canvas pixels), waves sets the span, the period slider picks the period', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}#at=9`);
  await page.evaluate(() => tlpDebug.scene.settled());

  // Speed: t runs at speed × frame time (timestamps, not a wall clock):
  // measured to 1e-4 and better; 2 % leaves room for a frame where the
  // test's and the scene's callbacks run in the other order.
  for (const speed of [0.25, 2, 1]) {
    await page.selectOption('#scene-speed', String(speed));
    const rate = await sceneRate(page);
    console.log(`speed ${speed}: scene time rate ${rate.toFixed(6)}`);
    assert.ok(Math.abs(rate - speed) <= 0.02 * speed, `speed ${speed}: t advances at ${rate} s per s of frame time`);
  }

  // Show: the platform's drawn left edge (black outline, read from the
  // canvas) sits at E·Re S of the chosen solution at t = 0.
  const f = await page.evaluate(() => tlpDebug.scene.field());
  let d = await page.evaluate(() => tlpDebug.scene.drawAt(0));
  const apart = Math.abs(f.drag.surge.re - f.no_drag.surge.re) * d.sx;
  const E = EXAGGERATIONS.find((e) => e * apart >= 6) || 500;
  await page.selectOption('#scene-exag', String(E));
  assert.ok(E * apart >= 6, `drag and no-drag offsets ${E * apart} px apart at ×${E}`);
  for (const [show, key, S] of [['no_drag', 'no_drag', f.no_drag.surge], ['drag', 'drag', f.drag.surge], ['both', 'drag', f.drag.surge]]) {
    await page.selectOption('#scene-show', show);
    d = await page.evaluate(() => tlpDebug.scene.drawAt(0));
    const expected = d.restLeft + E * S.re * d.sx;
    const edge = await platformEdgePx(page);
    assert.ok(edge != null && Math.abs(edge - expected) <= 1.0 * d.dpr + 0.5, `show ${show}: drawn left edge ${edge} px, expected ${expected} px`);
    assert.equal(!!d.no_drag, show !== 'drag', `show ${show}: the no-drag solution drawn or not`);
    assert.equal(!!d.drag, show !== 'no_drag', `show ${show}: the drag solution drawn or not`);
    if (show === 'both') assert.ok(Math.abs(d.no_drag.platformLeft - (d.restLeft + E * f.no_drag.surge.re * d.sx)) < 1e-6, 'both: the no-drag outline at its own offset');
  }

  // Waves: the field's x samples span n wavelengths each side of the platform.
  for (const n of [3, 1, 2]) {
    await page.selectOption('#scene-waves', String(n));
    await idle(page);
    await page.evaluate(() => tlpDebug.scene.settled());
    const r = await page.evaluate(() => ({ req: tlpDebug.scene.request(), f: tlpDebug.scene.field() }));
    const span = r.f.x[r.f.x.length - 1] - r.f.half_width;
    assert.ok(Math.abs(span - n * r.f.wavelength) < 1e-9 * r.f.wavelength, `waves ${n}: x reaches b + ${span / r.f.wavelength} λ`);
    assert.ok(Math.abs(-r.f.x[0] - r.f.x[r.f.x.length - 1]) < 1e-12, 'symmetric span');
    assert.deepEqual(r.f.x, r.req.x);
  }

  // The period slider (grid index): selects that grid period for the view and the scene.
  const periods = await page.evaluate(() => tlpDebug.lastPoints.map((p) => p.period).sort((x, y) => x - y));
  const slider = await page.evaluate(() => ({ max: Number(document.getElementById('scene-period').max), value: Number(document.getElementById('scene-period').value) }));
  assert.equal(slider.max, periods.length - 1, 'one slider step per grid period');
  assert.equal(periods[slider.value], await page.evaluate(() => tlpDebug.scene.field().period), 'the slider shows the scene\'s period');
  const k = Math.round(periods.length * 0.8);
  await page.evaluate((i) => {
    const el = document.getElementById('scene-period');
    el.value = String(i);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, k);
  await idle(page);
  await page.evaluate(() => tlpDebug.scene.settled());
  const picked = await page.evaluate(() => ({ at: tlpDebug.view().at, field: tlpDebug.scene.field().period, profile: tlpDebug.lastProfile.period, label: document.getElementById('scene-period-val').textContent }));
  assert.equal(picked.at, periods[k], 'the selected period');
  assert.equal(picked.field, periods[k], 'the scene\'s field');
  assert.equal(picked.profile, periods[k], 'the tether profile');
  assert.equal(picked.label, `${+periods[k].toPrecision(4)} s`);
  assert.deepEqual(problems, []);
  await context.close();
});

test('dist/tlp-surge.html (file://): the scene gets its field and animates', async () => {
  const { page, problems, context } = await open(env.browser, distUrl());
  await page.evaluate(() => tlpDebug.scene.settled());
  const f = await page.evaluate(() => tlpDebug.scene.field());
  assert.ok(f && f.drag.surge && f.x.length > 50, 'field in the single-file page');
  const a = await page.evaluate(() => tlpDebug.scene.state().frames);
  await frames(page, WINDOW);
  const b = await page.evaluate(() => tlpDebug.scene.state().frames);
  assert.ok(b - a >= WINDOW - 2, `animating: ${b - a} frames in ${WINDOW}`);
  assert.deepEqual(problems, []);
  await context.close();
});
