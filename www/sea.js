// The "Sea state" view: the platform in an irregular (JONSWAP) sea, from the
// solver's `sea` (TlpSolver.sea, the same JSON as `tlp sea`; contracts.md §1):
// Hs, Tp and γ sliders that redraw live, one log-y plot of the wave spectrum
// S_η and the surge spectra S_ζ with and without tether drag, the statistics
// as numbers (significant surge amplitude 2√m0, mean zero-crossing period Tz,
// most probable maximum in the storm, with and without drag; β_j, converged
// or not), and on the response plot the sea state's linearised transfer
// |S|/A with Rd_j = β_j/ω beside the regular-wave curve.
//
// Units: ω in rad/s, spectra one-sided per rad/s (m²·s), amplitudes in m,
// periods in s, β in m/s. Every number is the solver's; this module only
// draws and formats.
//
// Work: a sea request goes to the workers' own `sea` TlpSolver (its fluid
// table is per geometry and tether inset, so moving Hs, Tp or γ solves no
// fluid problem; its `fluid_solves` is counted apart from the curve's). It
// is sent after every final curve result (the transfer is asked at that
// curve's periods) and on every Hs/Tp/γ move, coalesced here: while one is
// being solved only the newest wanted one waits. The curve requests are
// never superseded by it. The view's outstanding work is counted by
// tlpSea.settled() (not by tlpDebug.idle(): the curve's work is unchanged).
import { app, debug, on, writeHash, toInputs, SEA_KEYS, SEA_PARAMS, seaOf } from './state.js';
import { redraw } from './plots.js';
import { V, el, fmt, plotBox, lineSeries, draw } from './views-plot.js';
import { SEA_CAPTION } from './views-text.js';

const C_ETA = '#2e8b57';
const C_DRAG = '#1f4e9c';
const C_NODRAG = '#e67e22';

export const sea = {
  result: null, // the last sea result of the current state (contracts.md §1)
  shown: null, // the request {inputs, sea, periods} of `result`
  error: null, // the last refusal {parameter, message}, null after a success
  wanted: null, // the newest current-state request waiting while one is in flight
  inflight: false,
  requests: 0,
  curve: null, // the last final curve result {state, inputs, points}
  waiters: [],
  pinResults: new Map(), // pin object -> sea result, or {error}
};

// ------------------------------------------------------------------ requests
/** The sea request for the page's current state at the last final curve's inputs and periods. */
function currentRequest() {
  const cur = sea.curve;
  if (!cur) return null;
  return { kind: 'sea', inputs: cur.inputs, sea: seaOf(app.state), periods: cur.points.map((p) => p.period) };
}

/** Asks for the sea response of the current state (coalesced: only the newest waits). */
export function wantSea() {
  const req = currentRequest();
  if (!req) return;
  sea.wanted = req;
  pump();
}

/** The next pin without a sea result (after the first curve: pins wait for it). */
function nextPin() {
  if (!sea.curve) return null;
  return app.pins.find((p) => !sea.pinResults.has(p)) || null;
}

function idle() {
  return !sea.inflight && !sea.wanted && !nextPin();
}

function settle() {
  if (!idle()) return;
  const w = sea.waiters;
  sea.waiters = [];
  w.forEach((r) => r());
}

// One request at a time: the current state's first (the newest wanted one),
// then the pins' (each with its own inputs, sea state and periods).
async function pump() {
  if (sea.inflight) return;
  const req = sea.wanted;
  const pin = req ? null : nextPin();
  if (!req && !pin) {
    settle();
    return;
  }
  sea.wanted = null;
  sea.inflight = true;
  sea.requests += 1;
  try {
    if (req) {
      const res = await app.client.request(req);
      if (res.ok) {
        sea.result = res.sea;
        sea.shown = req;
        sea.error = null;
      } else {
        sea.error = res.error;
      }
      debug.seaError = sea.error;
      if (!sea.wanted) render();
    } else {
      const res = await app.client.request({ kind: 'sea', solver: 'pins', inputs: toInputs(pin.state), sea: seaOf(pin.state), periods: pin.points.map((p) => p.period) });
      sea.pinResults.set(pin, res.ok ? res.sea : { error: res.error });
      renderTable();
    }
  } finally {
    sea.inflight = false;
  }
  pump();
}

/** A new pin of the current state takes the current sea result (the same inputs and sea state). */
function adoptPins() {
  for (const k of [...sea.pinResults.keys()]) if (!app.pins.includes(k)) sea.pinResults.delete(k);
  const r = sea.result;
  const shown = sea.shown;
  for (const p of app.pins) {
    if (sea.pinResults.has(p) || !r || !shown) continue;
    const same = JSON.stringify(toInputs(p.state)) === JSON.stringify(shown.inputs)
      && JSON.stringify(seaOf(p.state)) === JSON.stringify(shown.sea)
      && JSON.stringify(p.points.map((q) => q.period)) === JSON.stringify(shown.periods);
    if (same) sea.pinResults.set(p, r);
  }
}

// ------------------------------------------------------------------ drawing
/**
 * The transfer |S|/A (Rd = β/ω) of the shown sea state at `points`, the
 * curve solved for `inputs` (null where none: another curve, a resonance).
 */
export function seaTransferAt(points, inputs) {
  const r = sea.result;
  if (!r || !r.transfer || !sea.shown || sea.shown.inputs !== inputs || sea.error) return points.map(() => null);
  const byPeriod = new Map(r.transfer.map((t) => [t.period, t.surge_over_a]));
  return points.map((p) => (byPeriod.has(p.period) ? byPeriod.get(p.period) : null));
}

/**
 * The sea result of 'current' (only while it belongs to the current curve
 * and sea state) or of a pin, or null.
 */
export function seaResultOf(which) {
  if (which === 'current') {
    const cur = app.current;
    const ok = sea.result && sea.shown && cur && sea.shown.inputs === cur.inputs && !sea.error
      && JSON.stringify(sea.shown.sea) === JSON.stringify(seaOf(app.state));
    return ok ? sea.result : null;
  }
  const r = sea.pinResults.get(which);
  return r && r.surge ? r : null;
}

function drawSpectra() {
  const r = sea.result;
  if (!r || !document.getElementById('vp-sea')) return;
  const pts = r.spectrum;
  let peak = 0;
  for (const p of pts) peak = Math.max(peak, p.s_eta, p.s_surge, p.s_surge_no_drag);
  // Log y: the six decades below the largest value (zeros and the far tail are left out).
  const floor = peak * 1e-6;
  const pos = (v) => (v > floor && Number.isFinite(v) ? v : null);
  const data = [pts.map((p) => p.omega), pts.map((p) => pos(p.s_eta)), pts.map((p) => pos(p.s_surge)), pts.map((p) => pos(p.s_surge_no_drag))];
  draw('vp-sea', [
    { label: 'ω (rad/s)', value: (u, v) => fmt(v, 5) },
    lineSeries('S_η wave (m²·s)', C_ETA),
    lineSeries('S_ζ surge, with drag (m²·s)', C_DRAG),
    lineSeries('S_ζ surge, no drag (m²·s)', C_NODRAG, { dash: [6, 4] }),
  ], data, { xLabel: 'ω (rad/s)', yLabel: 'spectral density (m²·s)', yLog: true, yRange: () => [floor, peak * 2] });
}

const STAT_ROWS = [
  ['significant surge amplitude 2√m0', 'significant_amplitude', 'm'],
  ['mean zero-crossing period Tz', 'tz', 's'],
  ['most probable maximum in the storm', 'mpm', 'm'],
  ['m0 of the surge', 'm0', 'm²'],
];

function renderStats() {
  const box = document.getElementById('sea-stats');
  if (!box) return;
  const r = sea.result;
  box.innerHTML = '';
  if (!r) {
    box.appendChild(el('p', { class: 'caption' }, sea.error ? '' : 'Waiting for the sea-state solution…'));
    return;
  }
  const hours = r.sea.duration / 3600;
  const tbl = el('table', { class: 'sea-stats', id: 'sea-stats-table' });
  const head = el('tr');
  for (const h of ['', 'with drag', 'no drag', '']) head.appendChild(el('th', {}, h));
  tbl.appendChild(head);
  for (const [label, key, unit] of STAT_ROWS) {
    const tr = el('tr', { 'data-stat': key });
    const name = key === 'mpm' ? `${label} (${fmt(hours, 3)} h)` : label;
    tr.append(el('td', {}, name), el('td', { class: 'num', 'data-col': 'drag' }, fmt(r.surge[key], 5)), el('td', { class: 'num', 'data-col': 'no_drag' }, fmt(r.surge_no_drag[key], 5)), el('td', { class: 'unit' }, unit));
    tbl.appendChild(tr);
  }
  box.appendChild(tbl);
  const ok = r.converged;
  const line = el('p', { class: `caption live${ok ? '' : ' warn'}`, id: 'sea-status' });
  line.textContent = `β₁ = ${fmt(r.beta[0], 5)} m/s, β₂ = ${fmt(r.beta[1], 5)} m/s (equivalent drag velocities); `
    + `${ok ? 'converged' : `NOT converged (${r.status.replace(/_/g, ' ')}, residual ${fmt(r.residual, 2)})`} after ${r.iterations} iterations; `
    + `wave Hs = 4√m0 = ${fmt(4 * Math.sqrt(r.sea.m0), 5)} m; quadrature accuracy ${fmt(r.accuracy, 2)} (relative); ${r.method}; `
    + `${r.spectrum.length} frequencies.`;
  box.appendChild(line);
}

/** The statistics of the current state and of every pin, one row each. */
function renderTable() {
  const box = document.getElementById('sea-pins');
  if (!box) return;
  box.innerHTML = '';
  if (!app.pins.length) return;
  const tbl = el('table', { class: 'sea-stats', id: 'sea-pins-table' });
  const head = el('tr');
  for (const h of ['curve', 'Hs (m)', 'Tp (s)', 'γ', '2√m0 drag (m)', '2√m0 no drag (m)', 'max drag (m)', 'max no drag (m)', 'converged']) head.appendChild(el('th', {}, h));
  tbl.appendChild(head);
  const rows = [['current', sea.result], ...app.pins.map((p) => [p.label, sea.pinResults.get(p)])];
  for (const [label, r] of rows) {
    const tr = el('tr');
    tr.appendChild(el('td', {}, label));
    if (!r || r.pending) {
      tr.appendChild(el('td', { colspan: '8' }, '…'));
    } else if (r.error) {
      tr.appendChild(el('td', { colspan: '8' }, r.error.message));
    } else {
      for (const v of [r.sea.hs, r.sea.tp, r.sea.gamma, r.surge.significant_amplitude, r.surge_no_drag.significant_amplitude, r.surge.mpm, r.surge_no_drag.mpm]) tr.appendChild(el('td', { class: 'num' }, fmt(v, 4)));
      tr.appendChild(el('td', {}, r.converged ? 'yes' : 'no'));
    }
    tbl.appendChild(tr);
  }
  box.appendChild(tbl);
}

function showError() {
  for (const k of SEA_KEYS) {
    const row = document.querySelector(`#view-sea .param[data-key="${k}"]`);
    if (!row) continue;
    const bad = sea.error && sea.error.parameter === k;
    row.classList.toggle('invalid', !!bad);
    row.querySelector('.msg').textContent = bad ? sea.error.message : '';
  }
  const msg = document.getElementById('sea-error');
  if (msg) {
    msg.hidden = !sea.error;
    msg.textContent = sea.error ? `Sea state not solved: ${sea.result ? 'showing the last valid one, greyed. ' : ''}${sea.error.message}` : '';
  }
  document.getElementById('view-sea')?.classList.toggle('stale', !!sea.error);
}

function render() {
  const t0 = performance.now();
  showError();
  drawSpectra();
  renderStats();
  renderTable();
  // The response plot's sea curve (plots.js reads app.seaTransfer).
  redraw(false);
  debug.seaRedrawMs = performance.now() - t0;
}

// ------------------------------------------------------------------ controls
function syncSliders() {
  for (const p of SEA_PARAMS) {
    const v = app.state[p.key];
    const range = document.getElementById(`in-${p.key}`);
    const num = document.getElementById(`in-${p.key}-num`);
    if (!range) continue;
    range.value = String(v);
    num.value = Number.isFinite(v) ? String(v) : '';
  }
}

function setSea(key, value) {
  app.state[key] = value;
  writeHash();
  wantSea();
}

function buildView(root) {
  const view = el('div', { class: 'view', id: 'view-sea' });
  view.appendChild(el('h2', {}, 'Sea state: irregular waves'));
  const ctl = el('div', { class: 'sea-controls', role: 'group', 'aria-label': 'Sea state' });
  for (const p of SEA_PARAMS) {
    const row = el('div', { class: 'param', 'data-key': p.key });
    const id = `in-${p.key}`;
    const label = el('label', { for: id, title: p.help }, p.label);
    if (p.unit) label.appendChild(el('span', { class: 'unit' }, ` (${p.unit})`));
    const inputs = el('div', { class: 'inputs' });
    const range = el('input', { type: 'range', id, min: String(p.min), max: String(p.max), step: String(p.step), 'aria-label': p.label });
    const num = el('input', { type: 'number', id: `${id}-num`, step: 'any', 'aria-label': `${p.label} exact value${p.unit ? ' in ' + p.unit : ''}` });
    inputs.append(range, num, el('span', { class: 'unit-box' }, p.unit));
    row.append(label, inputs, el('div', { class: 'msg', role: 'alert', 'aria-live': 'polite' }));
    range.addEventListener('input', () => {
      num.value = range.value;
      setSea(p.key, Number(range.value));
    });
    num.addEventListener('input', () => {
      if (num.value === '' || !Number.isFinite(num.valueAsNumber)) return;
      range.value = num.value;
      setSea(p.key, num.valueAsNumber);
    });
    ctl.appendChild(row);
  }
  view.appendChild(ctl);
  view.appendChild(el('div', { class: 'sea-error', id: 'sea-error', role: 'alert', hidden: '' }));
  const grid = el('div', { class: 'vgrid sea-grid' });
  grid.appendChild(plotBox('vp-sea', 'Wave and surge spectra (log scale)'));
  grid.appendChild(el('div', { id: 'sea-stats', 'aria-live': 'polite' }));
  view.appendChild(grid);
  view.appendChild(el('div', { id: 'sea-pins' }));
  view.appendChild(el('p', { class: 'caption', id: 'sea-caption' }, SEA_CAPTION));
  root.prepend(view);
}

export function mountSea() {
  const root = document.getElementById('views');
  if (!root) return;
  buildView(root);
  app.seaTransfer = seaTransferAt;
  on('result', (res) => {
    sea.curve = res;
    wantSea();
  });
  on('state', () => syncSliders());
  on('pins', () => {
    adoptPins();
    renderTable();
    pump();
  });
  on('projector', () => {
    delete V.plots['vp-sea'];
    drawSpectra();
  });
  window.tlpSea = {
    result: () => sea.result,
    shown: () => sea.shown,
    error: () => sea.error,
    requests: () => sea.requests,
    transfer: () => (app.current ? seaTransferAt(app.current.points, app.current.inputs) : null),
    data: () => (V.plots['vp-sea'] ? V.plots['vp-sea'].data.map((a) => Array.from(a)) : null),
    pins: () => app.pins.map((p) => sea.pinResults.get(p) || null),
    // Resolves when no sea request is waiting or in flight.
    settled: () => (idle() ? Promise.resolve() : new Promise((r) => sea.waiters.push(r))),
  };
}
