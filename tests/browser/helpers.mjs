// Shared helpers of the browser tests: a static server for www/, headless
// Debian Chromium through playwright-core, page loading with console and
// request-failure capture, and the native CLI's numbers.
import { before, after } from 'node:test';
import { createServer } from 'node:http';
import { readFile, mkdir } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { extname, join, normalize, resolve, dirname } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const WWW = join(ROOT, 'www');
export const DIST = join(ROOT, 'dist/tlp-surge.html');
export const OUT = join(ROOT, 'test-output');
export const TLP = process.env.TLP_BIN || join(ROOT, 'target/release/tlp');
export const distUrl = () => pathToFileURL(DIST).href;
/**
 * The page switch (main.js) that leaves the sea and convergence views idle:
 * `${url}${IDLE}#...` for a test that does not look at them.
 */
export const IDLE = '?idle=sea,convergence';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png',
};

/**
 * A local server of www/ and a headless browser shared by the tests of one
 * file: `const env = useBrowser();`, then `env.server.url`, `env.browser`.
 * `setup(env)`, if given, runs once after both are up (e.g. to open a page
 * that every test of the file shares).
 */
export function useBrowser(setup) {
  const env = {};
  before(async () => {
    env.server = await serve();
    env.browser = await launch();
    if (setup) await setup(env);
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.close();
  });
  return env;
}

/** Serves www/ on 127.0.0.1 at a free port; resolves {url, close}. */
export async function serve(dir = WWW) {
  const server = createServer(async (req, res) => {
    try {
      let p = decodeURIComponent(new URL(req.url, 'http://x').pathname);
      if (p.endsWith('/')) p += 'index.html';
      const file = normalize(join(dir, p));
      if (!file.startsWith(dir)) throw new Error('outside');
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': TYPES[extname(file)] || 'application/octet-stream', 'cache-control': 'no-store' });
      res.end(body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' });
      res.end('not found');
    }
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const { port } = server.address();
  // close() also drops the browser's keep-alive connections, so that the
  // origin is unreachable at once (the offline test relies on it).
  return { url: `http://127.0.0.1:${port}/`, close: () => new Promise((r) => { server.close(r); server.closeAllConnections(); }) };
}

export async function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', '--disable-quic'],
  });
}

/**
 * Opens `url` in a fresh context and waits until the page is idle.
 * Returns {page, problems}: console errors/warnings, page errors and failed
 * requests seen so far (and later: the array keeps filling).
 */
export async function open(browser, url, { viewport = { width: 1280, height: 720 } } = {}) {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  const problems = [];
  const requests = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') problems.push(`console ${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(url);
  await idle(page);
  return { page, context, problems, requests };
}

export async function idle(page) {
  await page.waitForFunction(() => window.tlpDebug && window.tlpDebug.ready, null, { timeout: 60000 });
  await page.evaluate(() => window.tlpDebug.idle());
  // One more frame so uPlot has painted.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
}

/**
 * Waits `n` animation frames of the page (its own requestAnimationFrame
 * callbacks, through the unwrapped function when a test counts the page's
 * calls in `window.__rawRaf`): a count of frames, not a wall-clock time.
 */
export async function frames(page, n) {
  await page.evaluate((k) => new Promise((r) => {
    const raf = window.__rawRaf || window.requestAnimationFrame.bind(window);
    let i = 0;
    const step = () => { i += 1; if (i >= k) r(); else raf(step); };
    raf(step);
  }), n);
}

/**
 * Polls `fn(arg)` in the page until it is truthy (generous timeout: the
 * machine may be loaded); resolves true, or false on the timeout, so that
 * the caller's own assertions report what the page shows.
 */
export async function until(page, fn, arg, timeout = 60000) {
  try {
    await page.waitForFunction(fn, arg, { timeout, polling: 25 });
    return true;
  } catch {
    return false;
  }
}

/** Sets a slider like a user (keyboard/pointer input events) to `value`. */
export async function setSlider(page, key, value) {
  await page.evaluate(([k, v]) => {
    const el = document.getElementById(`in-${k}`);
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
    el.dispatchEvent(new Event('change', { bubbles: true }));
  }, [key, value]);
  await idle(page);
}

/** Types an exact value into a parameter's number box. */
export async function setNumber(page, key, value) {
  const sel = key === 'youngs_gpa' || key === 'tether_density' ? `#in-${key}` : `#in-${key}-num`;
  await page.fill(sel, String(value));
  await idle(page);
}

let flags = null;
/** Field name → CLI flag, from the solver's own table (`tlp fields`). */
export function flagOf(field) {
  flags ??= new Map(JSON.parse(execFileSync(TLP, ['fields'], { encoding: 'utf8' })).map((f) => [f.name, f.flag]));
  return flags.get(field);
}

/** `tlp curve` for a solver `inputs` object; returns its points. */
export function cli(inputs) {
  const args = ['curve', '--format', 'json'];
  for (const [k, v] of Object.entries(inputs)) {
    const flag = flagOf(k);
    if (!flag) throw new Error(`no CLI flag for ${k}`);
    args.push(flag, String(v));
  }
  const out = execFileSync(TLP, args, { encoding: 'utf8', maxBuffer: 64 << 20 });
  return JSON.parse(out).points;
}

export function close(a, b, rel = 1e-9, abs = 1e-12) {
  if (a === null || b === null) return a === b;
  return Math.abs(a - b) <= abs + rel * Math.max(Math.abs(a), Math.abs(b));
}

export async function ensureOut() {
  await mkdir(OUT, { recursive: true });
  return OUT;
}

/**
 * The platform's drawn left edge in canvas pixels: the centre of the first
 * run of black outline pixels on the row half-way between the still-water
 * line and the platform's bottom (pixel i spans [i, i + 1]).
 */
export async function platformEdgePx(page) {
  return page.evaluate(() => {
    const d = tlpDebug.scene.drawn();
    const canvas = document.getElementById('scene');
    // A copy for the readback (reading the page's own canvas more than once warns).
    const copy = document.createElement('canvas');
    copy.width = canvas.width;
    copy.height = canvas.height;
    const ctx = copy.getContext('2d', { willReadFrequently: true });
    ctx.drawImage(canvas, 0, 0);
    const y = Math.round((d.waterY + d.bottomY) / 2);
    const row = ctx.getImageData(0, y, canvas.width, 1).data;
    const dark = (i) => row[4 * i] < 70 && row[4 * i + 1] < 70 && row[4 * i + 2] < 70;
    let i = 0;
    while (i < canvas.width && !dark(i)) i++;
    let j = i;
    while (j < canvas.width && dark(j)) j++;
    return i < canvas.width ? (i + j) / 2 : null;
  });
}
