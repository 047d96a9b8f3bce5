// The "Sea state" view: the platform in an irregular (JONSWAP) sea, from the
// solver's 'sea' request (the same JSON as `tlp sea`): Hs, Tp and γ sliders
// that redraw live, one log-y plot of the wave spectrum S_η and the surge
// spectra S_ζ with and without tether drag, the statistics as numbers
// (significant surge amplitude 2√m0, mean zero-crossing period Tz, most
// probable maximum in the storm, with and without drag; β_j, converged or
// not), and on the response plot the sea state's linearised transfer |S|/A
// with Rd_j = β_j/ω beside the regular-wave curve.
//
// Units: ω in rad/s, spectra one-sided per rad/s (m²·s), amplitudes in m,
// periods in s, β in m/s. Every number is the solver's; this module only
// draws and formats.
//
// Work: the sea has its own solver lane, a SolverClient with one Web Worker
// of its own (also with ?direct), so a sea solve never holds up a curve.
// In that worker the current state's requests go to the `sea` lane of its
// TlpWorker, whose fluid table depends on the geometry, method and tether
// inset only: moving Hs, Tp or γ solves no fluid problem. Which table a
// request needs is the solver's key (`seaTable` of the curve's result,
// src/bindings/worker.rs), compared here, never computed. The curves come
// first: a request after a new curve waits until the curve inputs have
// rested for SEA_DELAY_MS; Hs/Tp/γ moves are sent at once; the page's one
// queue (queue.js) keeps one job in flight and only the newest current-state
// job waiting. A job that needs another table than the one being built
// supersedes it: the lane's worker is terminated and started again (the
// build cannot be interrupted otherwise). The lane's fluid solves are its
// own, never added to the curve's counter. Pins of the current table get
// their sea numbers at once; other pins on request (a button: each needs
// its own table, on the `sea_pins` lane). The view's outstanding work is
// counted by tlpSea.settled(), not by tlpDebug.idle().
import { app, debug, on, writeHash, toInputs, SEA_KEYS, SEA_PARAMS, seaOf } from './state.js';
import { SolverClient } from './client.js';
import { RequestQueue } from './queue.js';
import { rangeText } from './page-helpers.js';
import { redraw } from './plots.js';
import { V, el, fmt, plotBox, lineSeries, draw } from './views-plot.js';
import { SEA_CAPTION } from './views-text.js';
import { C_GREEN as C_ETA, C_DRAG, C_NODRAG } from './palette.js';


// A sea request after a new curve waits until the curve inputs have rested
// this long and the curves' client has nothing in flight or waiting.
const SEA_DELAY_MS = 400;
// The spectra plot's lowest value, relative to its largest (six decades).
export const SPECTRUM_DECADES_FLOOR = 1e-6;

export const sea = {
  result: null, // the last sea result of the current state (contracts: the JSON of `tlp sea`)
  shown: null, // the request {inputs, sea, periods} of `result`
  error: null, // the last refusal {parameter, message}, null after a success
  inflight: null, // the job in flight {send, seaTable, building, pin}
  requests: 0,
  restarts: 0, // lane workers terminated to supersede a table build
  times: [], // {ms, fluid_solves, built} of the current state's solves (in the worker)
  curve: null, // the last final curve result {state, inputs, points, seaTable}
  waiters: [],
  pinResults: new Map(), // pin object -> sea result, or {error}, or {pending}
  pinWanted: new Set(), // pins of other geometries asked for by the button
  tableKey: null, // the solver's key of the table the lane's `sea` solver holds (or is building)
  timer: 0,
  lane: null, // Promise of the lane's SolverClient
  abort: null,
  queue: null, // the view's RequestQueue (queue.js): the current state coalesced, pins in order
};

function lane() {
  sea.lane ??= SolverClient.create('worker', { workers: 1 }).catch(() => SolverClient.create('direct'));
  return sea.lane;
}

/**
 * Starts the sea's lane (its worker loads the wasm) beside the curve's
 * client at page start, so its first request finds it ready and no wasm
 * fetch is left running when the page is first idle.
 */
export function startSeaLane() {
  return lane();
}

/** Terminates the lane's worker (a table build in flight is abandoned) and resolves the job in flight. */
async function restartLane() {
  const old = sea.lane;
  sea.lane = null;
  sea.tableKey = null;
  sea.restarts += 1;
  if (sea.abort) sea.abort();
  const c = await old;
  (c.workers || []).forEach((w) => w.terminate());
}

/** Restarts the lane when the current state's table build in flight is not of the tables `seaTable` (once per build). */
function abandonBuildOtherThan(seaTable) {
  const f = sea.inflight;
  if (!f || !f.building || f.pin || f.seaTable === seaTable) return;
  f.building = false;
  restartLane();
}

// ------------------------------------------------------------------ requests
/** The sea job of the page's current state at the last final curve's inputs and periods. */
function currentJob() {
  const cur = sea.curve;
  if (!cur) return null;
  return { send: { kind: 'sea', inputs: cur.inputs, sea: seaOf(app.state), periods: cur.points.map((p) => p.period) }, seaTable: cur.seaTable, pin: null };
}

/**
 * Asks for the sea response of the current state. After a new curve the
 * request waits until the curve inputs have rested for SEA_DELAY_MS (the
 * curves come first: no sea work while a curve slider is dragged); a move
 * of Hs, Tp or γ (`now`) is sent at once. A final curve of another table's
 * geometry abandons a table build in flight at once (the lane's worker is
 * restarted: the build is of no use and would take a core from the
 * curves). Only the newest current-state job waits (the queue coalesces).
 */
export function wantSea({ now = false } = {}) {
  if (!sea.curve) return;
  abandonBuildOtherThan(sea.curve.seaTable);
  clearTimeout(sea.timer);
  sea.timer = setTimeout(function send() {
    if (!now && app.client && app.client.curvesBusy) {
      sea.timer = setTimeout(send, SEA_DELAY_MS);
      return;
    }
    sea.timer = 0;
    const job = currentJob();
    abandonBuildOtherThan(job.seaTable);
    sea.queue.request(job, { coalesce: true }).then(settle);
  }, now ? 0 : SEA_DELAY_MS);
}

/** The next pin to solve: one of the current table's geometry, or one asked for by the button. */
function nextPin() {
  if (!sea.curve) return null;
  return app.pins.find((p) => !sea.pinResults.has(p) && (sea.pinWanted.has(p) || p.seaTable === sea.curve.seaTable)) || null;
}

/** Queues the pins that want their sea numbers (after the current state's). */
function queuePins() {
  for (let pin = nextPin(); pin; pin = nextPin()) {
    const sameTable = pin.seaTable === sea.curve.seaTable;
    sea.pinResults.set(pin, { pending: true });
    const send = { kind: 'sea', solver: sameTable ? undefined : 'pins', inputs: toInputs(pin.state), sea: seaOf(pin.state), periods: pin.points.map((p) => p.period) };
    sea.queue.request({ send, seaTable: pin.seaTable, pin }).then(settle);
  }
}

function idle() {
  return !sea.queue.busy && !sea.timer && !nextPin();
}

function settle() {
  queuePins();
  if (!idle()) return;
  const w = sea.waiters;
  sea.waiters = [];
  w.forEach((r) => r());
}

/**
 * Runs `send` (a 'sea_realisation' or 'sea_series' request, scene-sea.js) on
 * the lane's worker, in turn with the view's own jobs; resolves with its
 * result, or {aborted: true} when the lane was restarted meanwhile.
 */
export function seaLaneRequest(send) {
  return sea.queue.request({ send, raw: true });
}

async function runRaw(send) {
  const aborted = new Promise((r) => { sea.abort = () => r({ aborted: true }); });
  try {
    const client = await lane();
    return await Promise.race([client.request(send), aborted]);
  } catch (e) {
    return { ok: false, error: { parameter: null, message: `The sea solver failed: ${(e && e.message) || e}` } };
  } finally {
    sea.abort = null;
  }
}

/** Runs one job on the lane: the current state's (coalesced) or a pin's. */
async function runJob(job) {
  if (job.raw) return runRaw(job.send);
  const { send, pin } = job;
  job.building = !send.solver && job.seaTable !== sea.tableKey;
  sea.inflight = job;
  sea.requests += 1;
  progress(!pin ? (job.building ? 'Solving the sea state: building the fluid table of this geometry…' : 'Solving the sea state…') : `Solving the sea state of pin "${pin.label}"…`);
  try {
    const aborted = new Promise((r) => { sea.abort = () => r({ aborted: true }); });
    const failed = (e) => ({ ok: false, error: { parameter: null, message: `The sea solver failed to start: ${(e && e.message) || e}` } });
    const client = await Promise.race([lane(), aborted]).catch(failed);
    if (!send.solver) sea.tableKey = job.seaTable;
    const res = client.request ? await Promise.race([client.request(send), aborted]) : client;
    if (res.aborted) {
      if (pin) sea.pinResults.delete(pin);
    } else if (!pin) {
      sea.times.push({ ms: res.ms, fluid_solves: res.sea ? res.sea.fluid_solves : null, built: job.building });
      if (res.ok) {
        sea.result = res.sea;
        sea.shown = send;
        sea.error = null;
      } else {
        sea.error = res.error;
      }
      debug.seaError = sea.error;
      if (!sea.queue.pending) render();
    } else {
      sea.pinResults.set(pin, res.ok ? res.sea : { error: res.error });
      renderTable();
    }
  } finally {
    sea.abort = null;
    sea.inflight = null;
    progress('');
  }
}
sea.queue = new RequestQueue(runJob);

function progress(text) {
  const p = document.getElementById('sea-progress');
  if (p) p.textContent = text;
  // The numbers shown belong to another curve while the new ones are solved.
  const cur = app.current;
  const behind = !!(text && sea.shown && cur && sea.shown.inputs !== cur.inputs);
  document.getElementById('view-sea')?.classList.toggle('behind', behind);
}

/** A new pin of the current state takes the current sea result (the same inputs and sea state). */
function adoptPins() {
  for (const k of [...sea.pinResults.keys()]) if (!app.pins.includes(k)) sea.pinResults.delete(k);
  for (const k of [...sea.pinWanted]) if (!app.pins.includes(k)) sea.pinWanted.delete(k);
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
  let peak = 0;
  for (const p of r.spectrum) peak = Math.max(peak, p.s_eta, p.s_surge, p.s_surge_no_drag);
  // Log y: the six decades below the largest value; values below them are
  // left out, and so are the frequencies where all three are.
  const floor = peak * SPECTRUM_DECADES_FLOOR;
  const pos = (v) => (v > floor && Number.isFinite(v) ? v : null);
  const pts = r.spectrum.filter((p) => pos(p.s_eta) !== null || pos(p.s_surge) !== null || pos(p.s_surge_no_drag) !== null);
  const data = [pts.map((p) => p.omega), pts.map((p) => pos(p.s_eta)), pts.map((p) => pos(p.s_surge)), pts.map((p) => pos(p.s_surge_no_drag))];
  draw('vp-sea', [
    { label: 'ω (rad/s)', value: (u, v) => fmt(v, 5) },
    lineSeries('S_η wave (m²·s)', C_ETA),
    lineSeries('S_ζ surge, with drag (m²·s)', C_DRAG),
    lineSeries('S_ζ surge, no drag (m²·s)', C_NODRAG, { dash: [6, 4] }),
  ], data, {
    xLabel: 'ω (rad/s)', yLabel: 'spectral density (m²·s)', yLog: true, yRange: () => [floor, peak * 2],
    yValues: (u, vals) => vals.map((v) => (v == null ? '' : v.toExponential(0).replace('e+0', '').replace('e+', 'e'))),
  });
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
  const line = el('p', { class: `caption live${ok && !r.gap_truncated ? '' : ' warn'}`, id: 'sea-status' });
  line.textContent = `β₁ = ${fmt(r.beta[0], 5)} m/s, β₂ = ${fmt(r.beta[1], 5)} m/s (equivalent drag velocities); `
    + `${ok ? 'converged' : `NOT converged (${r.status.replace(/_/g, ' ')}, residual ${fmt(r.residual, 2)})`} after ${r.iterations} iterations; `
    + `wave Hs = 4√m0 = ${fmt(4 * Math.sqrt(r.sea.m0), 5)} m; quadrature accuracy ${fmt(r.accuracy, 2)} (relative); ${r.method}; `
    + `${r.spectrum.length} frequencies.`
    + (r.gap_truncated ? ' Inset below 20ℓ/(1200π): the sea state\'s tether flow is truncated at 1200 gap modes, so β and the drag statistics are not converged.' : '');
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
  const rows = [['current', null, seaResultOf('current')], ...app.pins.map((p) => [p.label, p, sea.pinResults.get(p)])];
  for (const [label, pin, r] of rows) {
    const tr = el('tr');
    tr.appendChild(el('td', {}, label));
    const wide = el('td', { colspan: '8' });
    if (r && r.surge) {
      for (const v of [r.sea.hs, r.sea.tp, r.sea.gamma, r.surge.significant_amplitude, r.surge_no_drag.significant_amplitude, r.surge.mpm, r.surge_no_drag.mpm]) tr.appendChild(el('td', { class: 'num' }, fmt(v, 4)));
      tr.appendChild(el('td', {}, r.converged ? 'yes' : 'no'));
    } else if (r && r.error) {
      wide.textContent = r.error.message;
      tr.appendChild(wide);
    } else if (pin && !r && !sea.pinWanted.has(pin)) {
      // Another geometry: its own fluid table (seconds of work) on request.
      const b = el('button', { type: 'button', class: 'sea-pin-solve' }, 'compute (another geometry: its own fluid table)');
      b.addEventListener('click', () => {
        sea.pinWanted.add(pin);
        renderTable();
        settle();
      });
      wide.appendChild(b);
      tr.appendChild(wide);
    } else {
      wide.textContent = '…';
      tr.appendChild(wide);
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
    row.querySelector('.msg').textContent = bad ? sea.error.message + rangeText(sea.error).note : '';
    row.querySelector('.msg').title = bad ? rangeText(sea.error).title : '';
  }
  const msg = document.getElementById('sea-error');
  if (msg) {
    msg.hidden = !sea.error;
    msg.textContent = sea.error ? `Sea state not solved: ${sea.result ? 'showing the last valid one, greyed. ' : ''}${sea.error.message}${rangeText(sea.error).note}` : '';
    msg.title = sea.error ? rangeText(sea.error).title : '';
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
    labelRow(p);
  }
}

// A row's unit and help: the solver's sea group (state.js setSolverFields
// fills SEA_PARAMS once the solver has loaded, after the view is built).
function labelRow(p) {
  const row = document.querySelector(`#view-sea .param[data-key="${p.key}"]`);
  if (!row) return;
  const label = row.querySelector('label');
  label.title = p.help;
  label.querySelector('.unit')?.remove();
  if (p.unit) label.appendChild(el('span', { class: 'unit' }, ` (${p.unit})`));
  row.querySelector('.unit-box').textContent = p.unit;
  row.querySelector('input[type=number]').setAttribute('aria-label', `${p.label} exact value${p.unit ? ' in ' + p.unit : ''}`);
}

function setSea(key, value) {
  app.state[key] = value;
  writeHash();
  wantSea({ now: true });
}

function buildView(root) {
  const view = el('div', { class: 'view', id: 'view-sea' });
  view.appendChild(el('h2', {}, 'Sea state: irregular waves'));
  const ctl = el('div', { class: 'sea-controls', role: 'group', 'aria-label': 'Sea state' });
  for (const p of SEA_PARAMS) {
    const row = el('div', { class: 'param', 'data-key': p.key });
    const id = `in-${p.key}`;
    const label = el('label', { for: id }, p.label);
    const inputs = el('div', { class: 'inputs' });
    const range = el('input', { type: 'range', id, min: String(p.min), max: String(p.max), step: String(p.step), 'aria-label': p.label });
    const num = el('input', { type: 'number', id: `${id}-num`, step: 'any' });
    inputs.append(range, num, el('span', { class: 'unit-box' }));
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
    labelRow(p);
  }
  view.appendChild(ctl);
  view.appendChild(el('div', { class: 'sea-error', id: 'sea-error', role: 'alert', hidden: '' }));
  view.appendChild(el('p', { class: 'caption live', id: 'sea-progress', 'aria-live': 'polite' }));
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
    settle();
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
    restarts: () => sea.restarts,
    times: () => sea.times.slice(),
    settled: () => (idle() ? Promise.resolve() : new Promise((r) => sea.waiters.push(r))),
  };
}
