// The scene in sea-state mode: one random-phase realisation of the sea
// state's linearised response (the same transfer functions as the sea
// statistics, with the sea state's β), played in the scene: η(x, t), the
// platform surge ζ(t) and both tethers; beside it the time trace of ζ(t) and
// the histogram of the surge maxima of a 3 h realisation against the
// Rayleigh density of the same m0 (sea-trace.js draws them).
//
// Numbers: the solver's 'sea_realisation' (per component n: ω_n (rad/s),
// amplitude a_n (m), phase φ_n, and the complex responses H_n per unit wave
// amplitude at the scene's x and z samples, of η, ζ and the tether
// deflections; m0, 2√m0, the most probable maximum) and 'sea_series' (the
// series `tlp sea --series` prints), both on the sea view's lane (its
// worker, after its own job: sea.js seaLaneRequest), so a curve never waits.
// The JS only sums, per frame: q(t) = Σ_n Re(P_n) cos ω_n t + Im(P_n) sin ω_n t,
// with P_n = a_n H_n e^{iφ_n} (the scene's e^{-iωt} convention).
//
// The seed is shown and kept in the URL (`scene=sea&seed=S`); "new sea" draws
// another (crypto.getRandomValues). The same seed gives the same series as
// `tlp sea --series --seed S`.
import { app, debug, on, $, writeHash, seaOf } from './state.js';
import { setSceneSource, onSceneFrame, sceneClock, sampleX, sampleZ, exaggerationFor } from './scene.js';
import { seaLaneRequest } from './sea.js';
import { resizePlots } from './plots.js';
import { nearestPoint } from './page-helpers.js';
import { drawTrace, drawHistogram, drawMessage } from './sea-trace.js';

// The trace: a window of simulated time (s), sampled every TRACE_DT (s).
export const TRACE_WINDOW_S = 600;
const TRACE_DT = 0.25;
// The histogram's realisation: at least 3 h of simulated time.
export const LONG_DURATION_S = 3 * 3600;
// New seeds are drawn below 2^32 (the solver takes any integer up to 2^53 - 1).
const SEED_MAX = 2 ** 32;

const ss = {
  mode: 'regular',
  real: null, // the adapted realisation (see adapt)
  send: null, // the request of `real`
  error: null,
  pending: 0,
  long: null, // {maxima, m0, sampleSig, count, duration} of the 3 h series
  longError: null,
  trace: { k0: 0, values: [] }, // ζ at t = (k0 + i)·TRACE_DT
  maxSeen: 0,
  checked: 0, // performance.now() of the last check whether the realisation is current
  waiters: [],
};

export const seaMode = () => ss.mode === 'sea';
export const seaPanelCanvases = () => [$('#sea-trace'), $('#sea-hist')];

// ------------------------------------------------------------------ numbers
/** P = a H e^{iφ} per component for one channel (arrays over components). */
function coefficients(a, phi, re, im) {
  const n = a.length;
  const pr = new Float64Array(n);
  const pi = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    const c = Math.cos(phi[k]);
    const s = Math.sin(phi[k]);
    pr[k] = a[k] * (re[k] * c - im[k] * s);
    pi[k] = a[k] * (re[k] * s + im[k] * c);
  }
  return [pr, pi];
}

/** A sampled channel given per component ([{re: [m], im: [m]}] over n) → m coefficient pairs. */
function channels(a, phi, perComponent) {
  const m = perComponent[0].re.length;
  const out = [];
  for (let j = 0; j < m; j++) out.push(coefficients(a, phi, perComponent.map((h) => h.re[j]), perComponent.map((h) => h.im[j])));
  return out;
}

/** The solver's realisation (`sea_realisation`) → the coefficients of each channel and the statistics. */
function adapt(r) {
  const cs = r.components;
  const a = cs.map((c) => c.amplitude);
  const phi = cs.map((c) => c.phase);
  return {
    seed: r.seed,
    n: cs.length,
    omega: Float64Array.from(cs, (c) => c.omega),
    surge: coefficients(a, phi, cs.map((c) => c.surge.re), cs.map((c) => c.surge.im)),
    eta: channels(a, phi, r.scene.eta),
    tether1: channels(a, phi, r.scene.tether1),
    tether2: channels(a, phi, r.scene.tether2),
    x: r.scene.x,
    z: r.scene.z,
    tether_x: r.tether_x,
    m0: r.surge.m0,
    sig: r.surge.significant_amplitude,
    mpm: r.surge.mpm,
    hours: r.sea.duration / 3600,
    m0Eta: r.m0_eta,
  };
}

/** Σ_n Re(P_n) cos ω_n t + Im(P_n) sin ω_n t for each channel, with cos/sin computed once. */
function evaluate(R, t, list) {
  const n = R.n;
  const c = new Float64Array(n);
  const s = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    c[k] = Math.cos(R.omega[k] * t);
    s[k] = Math.sin(R.omega[k] * t);
  }
  return list.map(([pr, pi]) => {
    let v = 0;
    for (let k = 0; k < n; k++) v += pr[k] * c[k] + pi[k] * s[k];
    return v;
  });
}

/** ζ(t) (m) of the shown realisation. */
export function zetaAt(t) {
  return ss.real ? evaluate(ss.real, t, [ss.real.surge])[0] : null;
}

// ------------------------------------------------------------------ scene source
function fieldAt(t) {
  const R = ss.real;
  if (!R) return null;
  const all = evaluate(R, t, [R.surge, ...R.eta, ...R.tether1, ...R.tether2]);
  const nx = R.eta.length;
  const nz = R.tether1.length;
  const real = (v) => ({ re: v, im: new Array(v.length).fill(0) });
  const inputs = ss.send.inputs;
  return {
    x: R.x, z: R.z, depth: inputs.depth, draft: inputs.draft, half_width: inputs.half_width,
    tether_x: R.tether_x, period: ss.send.sea.tp, wavelength: R.lambda, omega: 0,
    drag: {
      status: 'converged',
      surge: { re: all[0], im: 0 },
      eta: real(all.slice(1, 1 + nx)),
      tether1: real(all.slice(1 + nx, 1 + nx + nz)),
      tether2: real(all.slice(1 + nx + nz)),
    },
  };
}

const SOURCE = {
  field: (t) => fieldAt(t),
  // The waves' scale: Hs = 4√m0 of η (the largest crests of a storm are about Hs).
  exaggeration: (f, L) => exaggerationFor(4 * Math.sqrt(ss.real.m0Eta), L.ph, L.sz),
  caption: (f, E, L, status, t) => {
    const V = L.sz / L.sx;
    const s = ss.send.sea;
    return `sea Hs = ${+s.hs.toPrecision(3)} m, Tp = ${+s.tp.toPrecision(3)} s, γ = ${+s.gamma.toPrecision(3)} · seed ${ss.real.seed}`
      + ` · motions ×${E}${V > 1.05 ? ` · depth ×${+V.toPrecision(2)} the x scale` : ''} · t = ${t.toFixed(1)} s${status}`;
  },
  waiting: () => (ss.error ? `No sea realisation: ${ss.error.message}` : 'Sea state: computing the realisation…'),
};

// ------------------------------------------------------------------ requests
function currentSend() {
  const cur = app.current;
  if (!cur || !cur.final || !cur.points.length) return null;
  const sea = seaOf(app.state);
  const p = nearestPoint(cur.points, sea.tp);
  if (!p || !(p.k > 0)) return null;
  const inputs = cur.inputs;
  const lambda = (2 * Math.PI) / p.k;
  const request = { x: sampleX(inputs.half_width, lambda, sceneClock().wavelengths, inputs.depth), z: sampleZ(inputs.depth, inputs.draft) };
  return { kind: 'sea_realisation', inputs, sea, seed: app.view.seed, request, lambda };
}

const sameSend = (a, b) => !!a && !!b && a.inputs === b.inputs && a.seed === b.seed && a.request.x.length === b.request.x.length
  && JSON.stringify(a.sea) === JSON.stringify(b.sea) && a.lambda === b.lambda;

/** Asks for the realisation of the current curve, sea state and seed (unless shown or asked already). */
async function want() {
  if (!seaMode() || app.view.seed == null) return;
  const send = currentSend();
  if (!send || sameSend(send, ss.send) || sameSend(send, ss.asked)) return;
  ss.asked = send;
  ss.pending += 1;
  try {
    const { lambda, ...req } = send;
    const res = await seaLaneRequest(req);
    if (!sameSend(send, ss.asked)) return;
    if (res && res.ok) {
      ss.real = { ...adapt(res.realisation), lambda };
      ss.send = send;
      ss.error = null;
      resetTrace();
      wantLong(send);
    } else if (res && !res.aborted) {
      ss.error = res.error;
    }
  } finally {
    ss.pending -= 1;
    settle();
  }
  showSeed();
}

async function wantLong(send) {
  ss.long = null;
  ss.longError = null;
  ss.pending += 1;
  try {
    const { lambda, request, ...rest } = send;
    void lambda;
    void request;
    const res = await seaLaneRequest({ ...rest, kind: 'sea_series', duration: LONG_DURATION_S });
    if (send !== ss.send) return;
    if (res && res.ok) {
      const m = res.series.surge_maxima;
      ss.long = { maxima: m.values, count: m.count, a13: m.significant_amplitude, duration: res.series.duration, m0Sample: m.m0 };
    } else if (res && !res.aborted) {
      ss.longError = res.error;
    }
  } finally {
    ss.pending -= 1;
    settle();
  }
  drawPanel();
}

function settle() {
  if (ss.pending) return;
  for (const w of ss.waiters.splice(0)) w();
}

// ------------------------------------------------------------------ trace
function resetTrace() {
  ss.trace = { k0: 0, values: [] };
  ss.maxSeen = 0;
}

/** The trace's samples over [t − window, t], computing the ones not held yet. */
function traceUpTo(t) {
  const k1 = Math.floor(t / TRACE_DT);
  const k0 = Math.max(0, k1 - Math.ceil(TRACE_WINDOW_S / TRACE_DT));
  const tr = ss.trace;
  const have0 = tr.k0;
  const have1 = tr.k0 + tr.values.length - 1;
  if (k0 < have0 || k0 > have1 + 1) {
    tr.k0 = k0;
    tr.values = [];
  } else {
    tr.values.splice(0, k0 - have0);
    tr.k0 = k0;
  }
  // Back in time (a jump, a loop): the samples after t are dropped.
  if (tr.k0 + tr.values.length - 1 > k1) tr.values.length = Math.max(0, k1 - tr.k0 + 1);
  for (let k = tr.k0 + tr.values.length; k <= k1; k++) {
    const v = zetaAt(k * TRACE_DT);
    tr.values.push(v);
    ss.maxSeen = Math.max(ss.maxSeen, Math.abs(v));
  }
  return tr;
}

function drawPanel() {
  if (!seaMode()) return;
  const [trace, hist] = seaPanelCanvases();
  const R = ss.real;
  if (!R) {
    drawMessage(trace, ss.error ? 'no realisation' : 'computing the realisation…');
    drawMessage(hist, '');
    return;
  }
  const t = sceneClock().t;
  const tr = traceUpTo(Math.max(0, t));
  const ts = tr.values.map((_, i) => (tr.k0 + i) * TRACE_DT);
  drawTrace(trace, { t: ts, zeta: tr.values, t1: Math.max(t, TRACE_WINDOW_S), window: TRACE_WINDOW_S, sig: R.sig, mpm: R.mpm, maxSeen: ss.maxSeen, hours: R.hours });
  const L = ss.long;
  if (L) drawHistogram(hist, { maxima: L.maxima, m0: R.m0, note: `${L.duration / 3600} h, N = ${L.count}` });
  else drawMessage(hist, ss.longError ? `no 3 h series: ${ss.longError.message}` : 'computing a 3 h realisation…');
  const cap = $('#sea-panel-caption');
  cap.textContent = `2√m0 = ${fmt(R.sig)} m (significant amplitude) · most probable maximum in ${fmt(R.hours)} h = ${fmt(R.mpm)} m · largest |ζ| so far ${fmt(ss.maxSeen)} m`
    + (L ? ` · histogram: ${L.count} maxima of ${L.duration / 3600} h, sample significant amplitude ${fmt(L.a13)} m (mean of the highest third)` : '')
    + ` · ${R.n} components`;
}

const fmt = (v) => String(+v.toPrecision(3));

// ------------------------------------------------------------------ controls
function showSeed() {
  $('#sea-seed').textContent = app.view.seed == null ? '–' : String(app.view.seed);
  $('#sea-link').href = `${location.href.split('#')[0]}${location.hash}`;
}

function newSeed() {
  const u = new Uint32Array(1);
  crypto.getRandomValues(u);
  return u[0] % SEED_MAX;
}

/** Switches the scene between the regular wave and the sea state. */
export function setSceneMode(mode) {
  ss.mode = mode === 'sea' ? 'sea' : 'regular';
  const sea = seaMode();
  if (sea && app.view.seed == null) app.view.seed = newSeed();
  app.view.scene = ss.mode;
  writeHash();
  $('#scene-mode-regular').setAttribute('aria-pressed', String(!sea));
  $('#scene-mode-sea').setAttribute('aria-pressed', String(sea));
  $('#scene-box').classList.toggle('sea-mode', sea);
  document.body.classList.toggle('sea-scene', sea);
  resizePlots();
  $('#sea-bar').hidden = !sea;
  $('#sea-panel').hidden = !sea;
  setSceneSource(sea ? SOURCE : null);
  document.dispatchEvent(new Event('scene-mode'));
  showSeed();
  want();
}

export function mountSeaScene() {
  $('#scene-mode-regular').addEventListener('click', () => setSceneMode('regular'));
  $('#scene-mode-sea').addEventListener('click', () => setSceneMode('sea'));
  $('#sea-new').addEventListener('click', () => {
    app.view.seed = newSeed();
    writeHash();
    showSeed();
    want();
  });
  onSceneFrame(() => {
    if (!seaMode()) return;
    drawPanel();
    // The realisation follows the curve, the sea state and the seed.
    const now = performance.now();
    if (now - ss.checked > 250) {
      ss.checked = now;
      want();
    }
  });
  on('result', () => want());
  // A link with scene=sea (or its absence) sets the mode once the state is loaded.
  on('state', () => {
    if ((app.view.scene === 'sea') !== seaMode()) setSceneMode(app.view.scene);
    else if (seaMode()) want();
  });
  window.addEventListener('hashchange', () => showSeed());
  debug.seaScene = {
    mode: () => ss.mode,
    seed: () => app.view.seed,
    realisation: () => ss.real && { seed: ss.real.seed, n: ss.real.n, m0: ss.real.m0, sig: ss.real.sig, mpm: ss.real.mpm },
    send: () => ss.send && { ...ss.send },
    zeta: (ts) => ts.map((t) => zetaAt(t)),
    long: () => ss.long && { count: ss.long.count, a13: ss.long.a13, maxima: ss.long.maxima.slice(0, 5) },
    error: () => ss.error,
    longError: () => ss.longError,
    maxSeen: () => ss.maxSeen,
    setMode: (m) => setSceneMode(m),
    settled: () => (ss.pending ? new Promise((r) => ss.waiters.push(r)) : Promise.resolve()),
  };
}
