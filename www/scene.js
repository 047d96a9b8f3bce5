// The animated scene at the selected period: the free surface η(x, t), the
// platform surging by Re(S e^{-iσt}), both tethers deflecting by
// Re(Z_j(z) e^{-iσt}) from their seabed anchors to the platform's bottom, the
// seabed and the still-water line.
//
// Conventions: x (m) positive down-wave (the incident wave comes from the
// left), z (m) up from the still-water line, time factor e^{-iσt}: a complex
// amplitude a = re + i·im is at time t the physical value
// re·cos(σt) + im·sin(σt). That one evaluation is all the JS does: η, S and
// Z_j are the solver's `field` (docs/architecture.md), under the active method.
//
// Scales: x and z are each linear and in metres; the depth is usually drawn
// taller than the x scale would give (the stated "vertical ×V"), and every
// motion (η, surge, tether deflection) is multiplied by the stated
// exaggeration factor E (default: the largest 1-2-5 number that keeps the
// drawn waves within 22% of the picture's height).
//
// Frames: requestAnimationFrame only, none while paused or while the tab is
// hidden (document.visibilityState); a paused scene is redrawn once when its
// data, size or settings change. The curves come first: while a curve is
// being solved, and until the curves have rested for VIEWS_REST_MS (as the
// views' requests wait), a playing scene keeps its clock but draws no frame
// (measured: a playing scene costs Chromium about 40 % of a core in raster
// and compositing, taken from the solver's workers on a 2-core machine).
// A recording draws every frame.
//
// Another source (the sea state's realisation, scene-sea.js) can take the
// picture over (`setSceneSource`): it hands a field of the same shape whose
// values are already those at time t (im = 0), its exaggeration and caption;
// `onSceneFrame` listeners (the sea trace, the recorder) run after each frame.
import { app, debug, on, $, begin, end } from './state.js';
import { C_DRAG, C_NODRAG } from './palette.js';
import { nearestPoint } from './page-helpers.js';
import { VIEWS_REST_MS } from './client.js';

const Z_SAMPLES = 41;
const X_PER_WAVELENGTH = 40;
const EXAGGERATIONS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];

const scene = {
  outstanding: 0, // field requests not answered yet
  field: null, // last field result (the JSON of `tlp field`)
  error: null,
  request: null, // the inputs/period/x/z of `field`
  playing: true,
  speed: 1,
  exaggeration: 'auto',
  show: 'drag', // 'drag' | 'no_drag' | 'both'
  wavelengths: 2,
  t: 0, // simulated time (s)
  lastNow: null,
  raf: 0,
  frames: 0,
  wanted: null, // {inputs, period} waiting while a field request is in flight
  inflight: false,
  drawn: null, // what the last frame drew, in canvas pixels (tests)
  source: null, // {field(t), exaggeration(f, L), caption(f, E, L, t)} while another source draws
  listeners: [], // called after each frame with (scene.drawn)
  curvesAt: -Infinity, // performance.now() of the last frame a curve was in flight
  recording: false, // set by the recorder: every frame drawn
};

/** Lets `source` draw the scene (null: back to the regular wave). */
export function setSceneSource(source) {
  scene.source = source;
  requestDraw();
}

/** Calls `cb(drawn)` after every drawn frame. */
export function onSceneFrame(cb) {
  scene.listeners.push(cb);
}

/** The scene's clock and settings: {t, speed, playing} (live object). */
export const sceneClock = () => scene;
/** Sets the simulated time (s) and draws (at once with `now`). */
export function setSceneTime(t, { now = false } = {}) {
  scene.t = t;
  if (!now) {
    requestDraw();
    return;
  }
  // The clock runs on from here (the next frame adds only the time since now).
  if (scene.lastNow != null) scene.lastNow = performance.now();
  draw(performance.now());
}

/** Re(a e^{-iσt}) for a = {re, im}. */
const at = (a, c, s) => a.re * c + a.im * s;

function niceFloor(v) {
  let best = EXAGGERATIONS[0];
  for (const e of EXAGGERATIONS) if (e <= v) best = e;
  return best;
}

// ------------------------------------------------------------------ requests
export function sampleX(b, lambda, n, depth) {
  // Uniform at X_PER_WAVELENGTH per wavelength over n wavelengths each side,
  // plus a graded cluster within one depth of each wall (the evanescent modes).
  const dx = lambda / X_PER_WAVELENGTH;
  const L = n * lambda;
  const right = new Set();
  for (let s = 0; s <= L + 1e-9; s += dx) right.add(b + s);
  for (let j = 1; j <= 12; j++) right.add(b + depth * (j / 12) ** 2);
  const r = [...right].filter((x) => x <= b + L + 1e-9).sort((p, q) => p - q);
  r[0] = b;
  return [...r.slice().reverse().map((x) => -x), ...r];
}

export function sampleZ(h, d) {
  return Array.from({ length: Z_SAMPLES }, (_, i) => (i === Z_SAMPLES - 1 ? -d : -h + (h - d) * i / (Z_SAMPLES - 1)));
}

/** The grid period of the current curve nearest the selected one (exact grid value). */
function gridPeriod() {
  const cur = app.current;
  if (!cur || !cur.points.length) return null;
  return nearestPoint(cur.points, app.view.at);
}

function want() {
  const cur = app.current;
  const p = gridPeriod();
  if (!cur || !cur.final || !p || !(p.k > 0)) return;
  const inputs = cur.inputs;
  const lambda = 2 * Math.PI / p.k;
  const request = { x: sampleX(inputs.half_width, lambda, scene.wavelengths, inputs.depth), z: sampleZ(inputs.depth, inputs.draft) };
  solveField({ kind: 'field', inputs, period: p.period, request });
}

// The page's queue coalesces the scene's requests in their own slot
// ('field', after the curve's): only the newest waits.
async function solveField(req) {
  scene.outstanding += 1;
  debug.sceneRequests = (debug.sceneRequests || 0) + 1;
  begin();
  let res;
  try {
    res = await app.client.request(req, { coalesce: 'field', background: true });
    if (res.superseded) return;
    if (res.ok) {
      scene.field = res.field;
      scene.error = null;
      scene.request = req;
      debug.fluid_solves = res.fluid_solves;
    } else {
      scene.error = res.error;
    }
  } finally {
    scene.outstanding -= 1;
    end();
  }
  updateBar();
  if (scene.outstanding === 0) {
    requestDraw();
    for (const w of waiters.splice(0)) w();
  }
}
const waiters = [];

// ------------------------------------------------------------------ drawing
function exaggerationOf(f, ph, sz) {
  let eta = 0;
  for (const sol of [f.drag, f.no_drag]) {
    if (!sol || !sol.eta) continue;
    sol.eta.re.forEach((re, i) => { eta = Math.max(eta, Math.hypot(re, sol.eta.im[i])); });
  }
  return exaggerationFor(eta, ph, sz);
}

/** The chosen exaggeration, or auto: the largest that keeps a wave of amplitude `eta` (m) within 22 % of the picture. */
export function exaggerationFor(eta, ph, sz) {
  if (scene.exaggeration !== 'auto') return Number(scene.exaggeration);
  if (!(eta > 0)) return 1;
  return niceFloor((0.22 * ph) / (eta * sz));
}

// `captionLines`: the caption's lines above the picture (it wraps on a narrow canvas).
function layout(canvas, f, captionLines = 1) {
  const dpr = window.devicePixelRatio || 1;
  const W = canvas.width;
  const H = canvas.height;
  const big = app.projector ? 1.5 : 1;
  const top = Math.round(30 * big * dpr + (captionLines - 1) * lineHeight());
  const bottom = Math.round(20 * big * dpr);
  const left = Math.round(8 * dpr);
  const right = Math.round(8 * dpr);
  const pw = W - left - right;
  const ph = H - top - bottom;
  const xmin = f.x[0];
  const xmax = f.x[f.x.length - 1];
  const sx = pw / (xmax - xmin);
  // Still-water line at 30% of the height, the seabed at 95%.
  const y0 = top + 0.3 * ph;
  const sz = (0.65 * ph) / f.depth;
  return {
    dpr, big, W, H, top, ph, pw, left, sx, sz, y0,
    X: (x) => left + (x - xmin) * sx,
    Y: (z) => y0 - z * sz,
  };
}

/**
 * The drawn surface on one side (side -1: x <= -b, +1: x >= b), ordered by x.
 * The wall is drawn displaced by the exaggerated surge `off` (px) while η is
 * sampled at the rest wall (linear theory): the surface is cut at the
 * displaced wall, or held at η(wall) up to it when the wall moved away.
 */
function surface(ctx, L, f, sol, E, c, s, side, off = 0) {
  const pts = [];
  f.x.forEach((x, i) => {
    if ((side < 0 && x <= -f.half_width) || (side > 0 && x >= f.half_width)) {
      const eta = sol && sol.eta ? at({ re: sol.eta.re[i], im: sol.eta.im[i] }, c, s) : 0;
      pts.push([L.X(x), L.Y(E * eta)]);
    }
  });
  if (!pts.length) return pts;
  const wall = L.X(side * f.half_width) + off;
  if (side < 0) {
    const kept = pts.filter(([x]) => x <= wall);
    const last = kept.length ? kept[kept.length - 1] : pts[0];
    kept.push([wall, last[1]]);
    return kept;
  }
  const kept = pts.filter(([x]) => x >= wall);
  const first = kept.length ? kept[0] : pts[pts.length - 1];
  return [[wall, first[1]], ...kept];
}

function poly(ctx, pts) {
  ctx.beginPath();
  pts.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
}

function drawSolution(ctx, L, f, sol, E, c, s, style) {
  const { dpr, big } = L;
  const out = { platformLeft: null, platformRight: null, tetherTops: [], tetherBottoms: [], tethers: [] };
  const off = surgeOffset(L, sol, E, c, s);
  // Free surface (left and right of the platform).
  ctx.save();
  ctx.strokeStyle = style.surface;
  ctx.lineWidth = style.width * dpr * big;
  if (style.dash) ctx.setLineDash(style.dash.map((v) => v * dpr));
  for (const side of [-1, 1]) {
    poly(ctx, surface(ctx, L, f, sol, E, c, s, side, off));
    ctx.stroke();
  }
  // Tethers: anchors fixed on the seabed, tops at the platform's bottom.
  ctx.strokeStyle = style.tether;
  ['tether1', 'tether2'].forEach((key, j) => {
    const xt = f.tether_x[j];
    const Z = sol && sol[key];
    const pts = f.z.map((z, i) => [L.X(xt) + (Z ? E * at({ re: Z.re[i], im: Z.im[i] }, c, s) * L.sx : 0), L.Y(z)]);
    poly(ctx, pts);
    ctx.stroke();
    out.tethers.push(pts);
    out.tetherBottoms.push(pts[0]);
    out.tetherTops.push(pts[pts.length - 1]);
  });
  // The platform: x in [-b, b] + surge, z in [-d, freeboard].
  const fb = Math.max(0.35 * f.draft, 0.04 * f.depth);
  const x0 = L.X(-f.half_width) + off;
  const x1 = L.X(f.half_width) + off;
  const yTop = L.Y(fb);
  const yBot = L.Y(-f.draft);
  if (style.fill) {
    ctx.fillStyle = style.fill;
    ctx.fillRect(x0, yTop, x1 - x0, yBot - yTop);
  }
  ctx.strokeStyle = style.platform;
  ctx.lineWidth = Math.min(style.width * 1.2 * big, 3) * dpr;
  ctx.strokeRect(x0, yTop, x1 - x0, yBot - yTop);
  ctx.restore();
  out.platformLeft = x0;
  out.platformRight = x1;
  out.offsetPx = off;
  return out;
}

/** The drawn surge offset (px): E·Re(S e^{-iσt}) in the x scale. */
function surgeOffset(L, sol, E, c, s) {
  return sol && sol.surge ? E * at(sol.surge, c, s) * L.sx : 0;
}

const PLATFORM_FILL = 'rgb(120, 72, 32)';

function draw(now) {
  const t0 = performance.now();
  try {
    drawFrame(now);
  } finally {
    scene.drawMs = performance.now() - t0;
  }
}

function drawFrame(now) {
  const canvas = $('#scene');
  if (!canvas) return;
  const src = scene.source;
  const f = src ? src.field(scene.t) : scene.field;
  const ctx = canvas.getContext('2d');
  fitCanvas(canvas);
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  scene.frames += 1;
  debug.sceneFrames = scene.frames;
  if (!f) {
    const wait = src ? src.waiting() : 'Scene: waiting for the solution…';
    text(ctx, scene.error && !src ? `No scene: ${scene.error.message}` : wait, 10, 24, canvas);
    for (const cb of scene.listeners) cb(null);
    return;
  }
  // The caption's lines are counted before the layout (the picture starts
  // below them), with its widest values (E = 1000, t = T), so the picture
  // does not jump from frame to frame as t runs.
  // A source without a no-drag solution shows its drag one.
  const noDrag = scene.show === 'no_drag' && !!f.no_drag;
  const shown = noDrag ? f.no_drag : f.drag;
  const status = shown && shown.status !== 'converged' ? ` · ${shown.status.replace(/_/g, ' ')}${shown.surge ? '' : ': no bounded response'}` : '';
  const caption = src ? src.caption : captionText;
  const lines = captionLines(ctx, canvas, caption(f, 1000, layout(canvas, f), status, src ? 1e5 : f.period));
  const L = layout(canvas, f, lines.length);
  const E = src ? src.exaggeration(f, L) : exaggerationOf(f, L.ph, L.sz);
  // A source's values are those at time t already (re, with im = 0).
  const phase = src ? 0 : f.omega * scene.t;
  const c = Math.cos(phase);
  const s = Math.sin(phase);
  const { dpr, big } = L;
  // Water (to the still-water line between the walls: the platform covers it).
  const main = shown;
  const mainOff = surgeOffset(L, main, E, c, s);
  const left = surface(ctx, L, f, main, E, c, s, -1, mainOff);
  const right = surface(ctx, L, f, main, E, c, s, 1, mainOff);
  ctx.fillStyle = app.projector ? '#9cc9f0' : '#d6e9fa';
  poly(ctx, [[L.X(f.x[0]), L.Y(-f.depth)], ...left, [L.X(-f.half_width) + mainOff, L.Y(0)], [L.X(f.half_width) + mainOff, L.Y(0)], ...right, [L.X(f.x[f.x.length - 1]), L.Y(-f.depth)]]);
  ctx.fill();
  // Seabed.
  ctx.fillStyle = '#c8b48a';
  ctx.fillRect(0, L.Y(-f.depth), canvas.width, canvas.height - L.Y(-f.depth));
  ctx.strokeStyle = '#6b5530';
  ctx.lineWidth = 2 * dpr * big;
  ctx.beginPath();
  ctx.moveTo(0, L.Y(-f.depth));
  ctx.lineTo(canvas.width, L.Y(-f.depth));
  ctx.stroke();
  // Still-water line.
  ctx.save();
  ctx.strokeStyle = app.projector ? '#333' : '#777';
  ctx.setLineDash([6 * dpr, 5 * dpr]);
  ctx.lineWidth = dpr * big;
  ctx.beginPath();
  ctx.moveTo(L.left, L.y0);
  ctx.lineTo(L.left + L.pw, L.y0);
  ctx.stroke();
  ctx.restore();
  // Anchors.
  ctx.fillStyle = '#333';
  for (const xt of f.tether_x) ctx.fillRect(L.X(xt) - 4 * dpr, L.Y(-f.depth) - 2 * dpr, 8 * dpr, 5 * dpr);
  const w = app.projector ? 4 : 2;
  const drawn = {};
  const sol = shown;
  const col = noDrag ? C_NODRAG : C_DRAG;
  drawn[noDrag ? 'no_drag' : 'drag'] = drawSolution(ctx, L, f, sol, E, c, s, { surface: col, tether: app.projector ? '#000' : '#222', platform: '#000', width: w, fill: PLATFORM_FILL });
  if (scene.show === 'both' && f.no_drag) {
    // The no-drag solution as dashed outlines on top.
    drawn.no_drag = drawSolution(ctx, L, f, f.no_drag, E, c, s, { surface: C_NODRAG, tether: C_NODRAG, platform: C_NODRAG, width: w * 0.8, dash: [6, 4] });
  }
  // Labels: the scales, the exaggeration, the period (wrapped on a narrow canvas).
  const label = caption(f, E, L, status, src ? scene.t : scene.t % f.period);
  captionLines(ctx, canvas, label).forEach((line, i) => text(ctx, line, L.left, 20 * dpr * big + i * lineHeight(), canvas));
  scene.caption = label;
  scaleBar(ctx, L, f);
  scene.drawn = {
    ...drawn, t: scene.t, exaggeration: E, sx: L.sx, sz: L.sz, dpr,
    restLeft: L.X(-f.half_width), restRight: L.X(f.half_width), anchors: f.tether_x.map((x) => [L.X(x), L.Y(-f.depth)]),
    waterY: L.y0, bottomY: L.Y(-f.draft), topY: L.Y(Math.max(0.35 * f.draft, 0.04 * f.depth)), width: canvas.width, height: canvas.height,
  };
  debug.sceneDrawn = scene.drawn;
  for (const cb of scene.listeners) cb(scene.drawn);
  void now;
}

/** The scene's caption: period, wavelength, exaggeration, vertical scale, time, status. */
function captionText(f, E, L, status, t) {
  const V = L.sz / L.sx;
  return `T = ${(+f.period.toPrecision(4))} s · λ = ${(+f.wavelength.toPrecision(3))} m · motions ×${E}`
    + `${V > 1.05 ? ` · depth drawn ×${(+V.toPrecision(2))} the x scale` : ''} · t = ${t.toFixed(2)} s${status}`;
}

const fontPx = () => (app.projector ? 19 : 13) * (window.devicePixelRatio || 1);
const lineHeight = () => Math.round(fontPx() * 1.3);
function setFont(ctx) {
  ctx.font = `${app.projector ? 'bold ' : ''}${fontPx()}px system-ui, sans-serif`;
}

/**
 * The caption split into lines that fit the canvas, broken at its ' · '
 * separators (a single part wider than the canvas is cut with '…' by text()).
 */
function captionLines(ctx, canvas, str) {
  setFont(ctx);
  const room = canvas.width - Math.round(8 * (window.devicePixelRatio || 1)) - 4;
  const lines = [];
  for (const part of str.split(' · ')) {
    const last = lines.length ? `${lines[lines.length - 1]} · ${part}` : null;
    if (last !== null && ctx.measureText(last).width <= room) lines[lines.length - 1] = last;
    else lines.push(part);
  }
  return lines;
}

function text(ctx, str, x, y, canvas) {
  setFont(ctx);
  ctx.fillStyle = '#000';
  let s = str;
  while (s.length > 10 && ctx.measureText(s).width > canvas.width - x - 4) s = s.slice(0, -2);
  if (s !== str) s = s.slice(0, -1) + '…';
  ctx.fillText(s, x, y);
}

function scaleBar(ctx, L, f) {
  const { dpr, big } = L;
  const span = (f.x[f.x.length - 1] - f.x[0]) / 5;
  const m = 10 ** Math.floor(Math.log10(span));
  const len = [1, 2, 5].map((k) => k * m).filter((v) => v <= span).pop() || m;
  const x = L.left + 6 * dpr;
  const y = L.H - 6 * dpr;
  ctx.strokeStyle = '#000';
  ctx.lineWidth = 2 * dpr * big;
  ctx.beginPath();
  ctx.moveTo(x, y - 4 * dpr);
  ctx.lineTo(x, y);
  ctx.lineTo(x + len * L.sx, y);
  ctx.lineTo(x + len * L.sx, y - 4 * dpr);
  ctx.stroke();
  ctx.font = `${(app.projector ? 17 : 12) * dpr}px system-ui, sans-serif`;
  ctx.fillStyle = '#000';
  ctx.fillText(`${len} m`, x + len * L.sx + 5 * dpr, y);
  ctx.fillText(`h = ${f.depth} m`, L.left + L.pw - ctx.measureText(`h = ${f.depth} m`).width, y);
}

/** Sizes the canvas's pixels to its box × devicePixelRatio; returns the ratio. */
export function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const r = canvas.getBoundingClientRect();
  const w = Math.max(1, Math.round(r.width * dpr));
  const h = Math.max(1, Math.round(r.height * dpr));
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  return dpr;
}

// ------------------------------------------------------------------ animation
function frame(now) {
  scene.raf = 0;
  if (!scene.playing || document.visibilityState === 'hidden') return;
  if (scene.lastNow != null) scene.t += ((now - scene.lastNow) / 1000) * scene.speed;
  scene.lastNow = now;
  if (app.client && app.client.curvesBusy) scene.curvesAt = now;
  if (scene.recording || now - scene.curvesAt >= VIEWS_REST_MS) draw(now);
  scene.raf = requestAnimationFrame(frame);
}

function start() {
  if (scene.raf || !scene.playing || document.visibilityState === 'hidden') return;
  scene.lastNow = null;
  scene.raf = requestAnimationFrame(frame);
}

function stop() {
  if (scene.raf) cancelAnimationFrame(scene.raf);
  scene.raf = 0;
  scene.lastNow = null;
}

/** One frame now if paused (a running animation draws on its own). */
function requestDraw() {
  if (scene.playing && document.visibilityState !== 'hidden') {
    start();
    return;
  }
  if (scene.pendingDraw || document.visibilityState === 'hidden') return;
  scene.pendingDraw = requestAnimationFrame((now) => {
    scene.pendingDraw = 0;
    draw(now);
  });
}

export function togglePlay(play = !scene.playing) {
  scene.playing = play;
  $('#scene-play').textContent = play ? 'Pause' : 'Play';
  $('#scene-play').setAttribute('aria-pressed', String(!play));
  if (play) start();
  else stop();
}

function updateBar() {
  const cur = app.current;
  const slider = $('#scene-period');
  if (cur && cur.points.length) {
    const periods = cur.points.map((p) => p.period).sort((a, b) => a - b);
    const p = gridPeriod();
    slider.max = String(periods.length - 1);
    slider.value = String(periods.indexOf(p.period));
    $('#scene-period-val').textContent = `${(+p.period.toPrecision(4))} s`;
  }
}

export function mountScene() {
  $('#scene-play').addEventListener('click', () => togglePlay());
  $('#scene-speed').addEventListener('change', (e) => { scene.speed = Number(e.target.value); });
  $('#scene-exag').addEventListener('change', (e) => { scene.exaggeration = e.target.value; requestDraw(); });
  $('#scene-show').addEventListener('change', (e) => { scene.show = e.target.value; requestDraw(); });
  $('#scene-waves').addEventListener('change', (e) => { scene.wavelengths = Number(e.target.value); want(); });
  $('#scene-period').addEventListener('input', (e) => {
    const cur = app.current;
    if (!cur) return;
    const periods = cur.points.map((p) => p.period).sort((a, b) => a - b);
    const T = periods[Number(e.target.value)];
    $('#scene-period-val').textContent = `${(+T.toPrecision(4))} s`;
    if (app.pickPeriod) app.pickPeriod(T);
  });
  on('result', () => { updateBar(); want(); });
  on('period', () => updateBar());
  on('projector', () => requestDraw());
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState === 'hidden') stop();
    else if (scene.playing) start();
    else requestDraw();
  });
  let rt = 0;
  window.addEventListener('resize', () => { clearTimeout(rt); rt = setTimeout(requestDraw, 100); });
  debug.scene = {
    state: () => ({ playing: scene.playing, speed: scene.speed, show: scene.show, exaggeration: scene.exaggeration, frames: scene.frames, t: scene.t, drawMs: scene.drawMs }),
    field: () => scene.field,
    request: () => scene.request && { inputs: scene.request.inputs, period: scene.request.period, ...scene.request.request },
    drawn: () => scene.drawn,
    /** Pauses and draws the frame at time t (s); resolves after it is drawn. */
    drawAt: (t) => {
      togglePlay(false);
      scene.t = t;
      return new Promise((r) => requestAnimationFrame((now) => { draw(now); r(scene.drawn); }));
    },
    settled: () => (scene.outstanding === 0 ? Promise.resolve() : new Promise((r) => waiters.push(r))),
    play: (p) => togglePlay(p),
  };
  start();
}
