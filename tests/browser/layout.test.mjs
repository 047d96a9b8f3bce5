// Projector mode, phones and tablets, offline after one visit.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, idle, ensureOut, serve, until, IDLE } from './helpers.mjs';

const env = useBrowser();

const metrics = (page) => page.evaluate(() => {
  const w = (sel) => document.querySelector(sel).getBoundingClientRect();
  const canvasW = (sel) => { const c = document.querySelector(`${sel} canvas`); return c ? c.getBoundingClientRect().width : 0; };
  return {
    innerW: innerWidth, innerH: innerHeight,
    scrollW: document.documentElement.scrollWidth, scrollH: document.documentElement.scrollHeight,
    bodyScrollW: document.body.scrollWidth,
    scene: w('#scene').toJSON(), response: w('#plot-response').toJSON(),
    plotCanvas: { response: canvasW('#plot-response'), rt: canvasW('#plot-rt'), profile: canvasW('#plot-profile') },
    fontPx: parseFloat(getComputedStyle(document.body).fontSize),
    titlePx: parseFloat(getComputedStyle(document.querySelector('#plot-response .u-title')).fontSize),
    seriesWidth: tlpDebug.plots.response.series[1].width,
  };
});

test('projector mode (P key and button): larger type, thick lines, scene + response fit 1280x720 with no scrollbars', async () => {
  const { page, problems, context } = await open(env.browser, `${env.server.url}${IDLE}`);
  await page.evaluate(() => tlpDebug.scene.settled());
  const normal = await metrics(page);
  await page.keyboard.press('p');
  await idle(page);
  // The plots are resized after a debounce: poll for the projector layout
  // (thick lines, no scrollbars), then measure.
  await until(page, (w) => tlpDebug.projector && tlpDebug.plots.response.series[1].width >= 2 * w
    && document.documentElement.scrollWidth <= innerWidth && document.documentElement.scrollHeight <= innerHeight
    && document.querySelector('#plot-response').getBoundingClientRect().width >= 1000, normal.seriesWidth);
  const pm = await metrics(page);
  assert.equal(await page.evaluate(() => tlpDebug.projector), true);
  assert.ok(pm.fontPx >= 1.25 * normal.fontPx, `type ${normal.fontPx} -> ${pm.fontPx} px`);
  assert.ok(pm.titlePx >= 1.25 * normal.titlePx, `plot titles ${normal.titlePx} -> ${pm.titlePx} px`);
  assert.ok(pm.seriesWidth >= 2 * normal.seriesWidth, `line width ${normal.seriesWidth} -> ${pm.seriesWidth}`);
  assert.ok(pm.scrollW <= pm.innerW && pm.scrollH <= pm.innerH, `no scrollbars: ${pm.scrollW}x${pm.scrollH} in ${pm.innerW}x${pm.innerH}`);
  for (const k of ['scene', 'response']) {
    const r = pm[k];
    assert.ok(r.top >= 0 && r.bottom <= 720 && r.left >= 0 && r.right <= 1280, `${k} inside the viewport: ${JSON.stringify(r)}`);
    assert.ok(r.height >= 200 && r.width >= 1000, `${k} large: ${r.width}x${r.height}`);
  }
  const dir = await ensureOut();
  await page.evaluate(() => tlpDebug.scene.drawAt(0.8));
  await page.screenshot({ path: `${dir}/projector.png` });
  // The button turns it off again.
  await page.click('#projector');
  await idle(page);
  assert.equal(await page.evaluate(() => tlpDebug.projector), false);
  await page.screenshot({ path: `${dir}/normal.png` });
  assert.deepEqual(problems, []);
  await context.close();
});

for (const [w, h, name] of [[390, 844, 'phone'], [768, 1024, 'tablet']]) {
  test(`${name} ${w}x${h}: no sideways scrolling, plots at least 330 px wide, controls stacked`, async () => {
    const { page, problems, context } = await open(env.browser, env.server.url, { viewport: { width: w, height: h } });
    await page.evaluate(() => tlpDebug.scene.settled());
    // Poll for the plots' resize (debounced) to this width: every canvas inside it.
    await until(page, (width) => ['#plot-response', '#plot-rt', '#plot-profile'].every((sel) => {
      const c = document.querySelector(`${sel} canvas`);
      return c && c.getBoundingClientRect().width >= 330 && c.getBoundingClientRect().width <= width;
    }) && document.documentElement.scrollWidth <= width, w);
    const m = await metrics(page);
    assert.ok(m.scrollW <= w && m.bodyScrollW <= w, `no sideways scroll: ${m.scrollW} / ${m.bodyScrollW} > ${w}`);
    assert.ok(m.scene.width >= 330, `scene ${m.scene.width} px`);
    for (const [k, v] of Object.entries(m.plotCanvas)) assert.ok(v >= 330 && v <= w, `${k} plot ${v} px wide`);
    const ctl = await page.locator('#controls').boundingBox();
    const plots = await page.locator('#plot-response').boundingBox();
    assert.ok(ctl.y > plots.y && ctl.width >= w - 20, 'the controls are stacked below the plots, full width');
    // A slider is tall enough to touch and works by touch-like input.
    const slider = await page.locator('#in-draft').boundingBox();
    assert.ok(slider.height >= 30, `slider ${slider.height} px tall`);
    const dir = await ensureOut();
    await page.evaluate(() => tlpDebug.scene.drawAt(0.8));
    await page.screenshot({ path: `${dir}/${name}.png` });
    await page.screenshot({ path: `${dir}/${name}-full.png`, fullPage: true });
    assert.deepEqual(problems, []);
    await context.close();
  });
}

test('phone: a tap on a slider (touch input) sets the parameter and redraws', async () => {
  const context = await env.browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push(m.text()); });
  page.on('pageerror', (e) => problems.push(e.message));
  await page.goto(`${env.server.url}${IDLE}#points=60`);
  await idle(page);
  const slider = page.locator('#in-draft');
  await slider.scrollIntoViewIfNeeded();
  const box = await slider.boundingBox();
  await page.touchscreen.tap(box.x + box.width * 0.6, box.y + box.height / 2);
  await idle(page);
  const draft = await page.evaluate(() => tlpDebug.lastInputs.draft);
  // The slider spans 0.1..15 m: 60% of its track is about 9 m (thumb insets aside).
  assert.ok(draft > 6 && draft < 12, `draft after the tap: ${draft}`);
  assert.equal(await page.inputValue('#in-draft-num'), String(draft));
  assert.deepEqual(problems, []);
  await context.close();
});

test('offline after the first visit: a reload with the network off draws the plots and the scene', async () => {
  // Its own server, stopped after the first visit: Playwright's offline
  // emulation alone does not cover the service worker's own fetches in every
  // Chromium (Debian's 148 passes them to the network), so the origin itself
  // goes away.
  const own = await serve();
  const { page, problems, context } = await open(env.browser, own.url);
  // The service worker has installed (the shell is cached) and controls the page.
  await page.evaluate(async () => {
    await navigator.serviceWorker.ready;
    if (!navigator.serviceWorker.controller) await new Promise((r) => navigator.serviceWorker.addEventListener('controllerchange', r, { once: true }));
  });
  const cached = await page.evaluate(async () => {
    const keys = await caches.keys();
    const c = await caches.open(keys.find((k) => k.startsWith('tlp-surge-')));
    return { keys, urls: (await c.keys()).map((r) => new URL(r.url).pathname) };
  });
  assert.equal(cached.keys.filter((k) => k.startsWith('tlp-surge-')).length, 1, 'one cache, named by the build');
  for (const f of ['/index.html', '/main.js', '/scene.js', '/pkg/tlp_surge_bg.wasm', '/vendor/uPlot.esm.js', '/manifest.json']) {
    assert.ok(cached.urls.includes(f), `${f} cached (${cached.urls.join(' ')})`);
  }
  const manifest = await page.evaluate(() => fetch(document.querySelector('link[rel=manifest]').href).then((r) => r.json()));
  assert.ok(manifest.icons.some((i) => i.sizes === '512x512') && manifest.start_url, 'installable manifest');
  await context.setOffline(true);
  await own.close();
  problems.length = 0;
  await page.reload();
  await idle(page);
  await page.evaluate(() => tlpDebug.scene.settled());
  const dbg = await page.evaluate(() => ({
    error: tlpDebug.error, n: tlpDebug.lastPoints && tlpDebug.lastPoints.length,
    series: tlpDebug.plots.response.data[1].length, field: !!tlpDebug.scene.field(),
  }));
  // No network: a request the cache does not hold fails.
  const seen = problems.length;
  dbg.offline = await page.evaluate(() => fetch(`/offline-probe-${Date.now()}`).then(() => false, () => true));
  // The probe's own failed request is the one console error expected here.
  const probe = problems.splice(seen);
  assert.ok(probe.every((m) => /^(console error: Failed to load resource: net::ERR_[A-Z_]+|request failed: \S*\/offline-probe-\d+ net::ERR_[A-Z_]+)$/.test(m)), probe.join('\n'));
  assert.equal(dbg.offline, true, 'the browser is offline');
  assert.equal(dbg.error, null);
  assert.equal(dbg.n, 200);
  assert.equal(dbg.series, 200);
  assert.ok(dbg.field, 'scene drawn offline');
  // A page state in the hash opens offline too.
  await page.goto(`${own.url}?direct#draft=3`);
  await idle(page);
  assert.equal(await page.evaluate(() => tlpDebug.lastInputs.draft), 3);
  assert.deepEqual(problems, []);
  await context.close();
});
