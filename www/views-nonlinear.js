// The view "Lorentz against the exact quadratic drag": the paper's Lorentz
// linearisation (one drag constant Rd per tether, fixed by equal work over
// the tether) beside the periodic steady state with the drag kept quadratic,
// ½ρw D Cd |V|V, solved by harmonic balance (the solver's `nonlinear`, the
// same JSON as `tlp nonlinear`; docs/model.md, harmonic balance).
//
// What it draws, every number the solver's (this module only draws):
// - over the period range on a coarser grid (NL_POINTS periods): |S_1|/A of
//   the Lorentz solution, of the pointwise first-harmonic balance and of the
//   harmonic balance, with the no-drag curve dashed (the page's curve); the
//   pins' harmonic-balance curves; below, Lorentz/exact − 1 in per cent;
// - at the selected period (the profile's grid period): one period of
//   ζ(t)/A and of the drag force per metre at the top and mid-length of
//   tether 1, exact and Lorentz (`nonlinear_series`), and the harmonic
//   content |S_n|/|S_1| as bars (log scale) with the status line's numbers
//   from a one-period `nonlinear` request at that period.
// x axis: the period T in s (the nonlinear JSON holds periods only); t/T
// dimensionless; forces in N/m; amplitudes over the wave amplitude A.
//
// Work: computed only while the view is open (a closed <details>; `nl=1` in
// the URL opens it), in Web Workers of its own (a SolverClient with the
// page's worker count: the curve's periods are shared between them, each
// solving the Lorentz curve over all of them), so it never waits in the
// curves' queue. A
// job starts only after the last final curve has rested NL_DELAY_MS and no
// curve is asked for. The selected period goes first (its series, then its
// one-period balance), then the curve, then the pins asked for (a pin of
// the curve's inputs takes the curve). A curve asked for with other inputs
// (a slider moves) abandons the job in flight: its worker is terminated (a
// harmonic-balance sweep cannot be interrupted otherwise) and its answer
// never lands. Outstanding work is counted by tlpNonlinear.settled(), not
// by tlpDebug.idle(). The plots of the selected period and the caption are
// in views-nonlinear-plots.js.
import { app, on, writeHash, toInputs } from './state.js';
import { SolverClient, urlWorkerCount } from './client.js';
import { joinTables } from './chart.js';
import { nearestPoint, errorOf } from './page-helpers.js';
import { V, el, fmt, clean, plotBox, lineSeries, draw } from './views-plot.js';
import { C_DRAG, C_NODRAG, C_RED, C_PURPLE } from './palette.js';
import { NL_CAPTION, drawTimePlots, drawHarmonics, periodMarker } from './views-nonlinear-plots.js';

// Periods of the view's curve (a coarser grid than the page's curve).
export const NL_POINTS = 60;
// A job starts when the last final curve has rested this long.
const NL_DELAY_MS = 400;
// How often a job in flight checks whether a curve is asked for.
const WATCH_MS = 40;
// The harmonics K offered (odd; the solver's default when none is chosen).
export const NL_HARMONICS = [1, 3, 5, 7, 9, 11, 15, 21];

export const nl = {
  open: false,
  harmonics: null, // K chosen on the page, null: the solver's default
  curve: null, // the last final curve result {state, inputs, points}
  job: null, // the shown curve {base, harmonics, points} or {…, error}
  series: null, // the shown series {base, harmonics, period, data} or {…, error}
  point: null, // the harmonic balance at the selected period {base, harmonics, period, data} or {…, error}
  pins: new Map(), // pin -> {harmonics, points} | {harmonics, error}
  lane: null, // Promise of the view's SolverClient
  inflight: null, // the task in flight {what, base, send, abort}
  timer: 0,
  running: false,
  pinsWanted: false, // the pins' exact curves were asked for (the pins button)
  requests: 0,
  abandoned: 0,
  landed: [], // what each landed answer belonged to, for the tests
  waiters: [],
};

const pct = (a, b) => (a == null || b == null || !(b > 0) ? null : 100 * (a / b - 1));

// ------------------------------------------------------------------ the lane
function lane() {
  // The page's worker count (`?workers=K` as for the curves' pool).
  nl.lane ??= SolverClient.create('worker', { workers: urlWorkerCount() }).catch(() => SolverClient.create('direct'));
  return nl.lane;
}

/** Abandons the task in flight: its worker is terminated, its answer dropped. */
async function abandon() {
  const task = nl.inflight;
  if (!task || task.abandoned) return;
  task.abandoned = true;
  const old = nl.lane;
  nl.lane = null;
  nl.abandoned += 1;
  task.abort();
  const c = await old;
  (c && c.workers ? c.workers : []).forEach((w) => w.terminate());
}

/** Runs one task on the lane; resolves with the answer or {aborted: true}. */
async function runTask(task) {
  const aborted = new Promise((r) => { task.abort = () => r({ aborted: true }); });
  nl.inflight = task;
  // A curve asked for with other inputs (a slider moved) abandons the task;
  // a new period pick (the same inputs) does not.
  const watch = setInterval(() => {
    if (app.client && app.client.curvesBusy && keyOf(toInputs(app.state)) !== task.base) abandon();
  }, WATCH_MS);
  try {
    const client = await Promise.race([lane(), aborted]);
    if (client.aborted) return client;
    nl.requests += 1;
    return await Promise.race([client.request(task.send), aborted]);
  } catch (e) {
    return { ok: false, error: errorOf(e) };
  } finally {
    clearInterval(watch);
    nl.inflight = null;
  }
}

// ------------------------------------------------------------------ what is wanted
const withK = (send) => (nl.harmonics == null ? send : { ...send, harmonics: nl.harmonics });

/** The selected grid period of the last final curve (the profile's). */
function selectedPeriod() {
  const p = nl.curve && nearestPoint(nl.curve.points, app.view.at);
  return p ? p.period : null;
}

/** What the view's numbers depend on: the curve's inputs, by value (a new period pick makes a new, equal inputs object). */
const keyOf = (inputs) => JSON.stringify(inputs);
const baseKey = () => (nl.curve ? keyOf(nl.curve.inputs) : null);

/** The next task the view needs, or null when everything shown is current. */
function nextTask() {
  const cur = nl.curve;
  if (!nl.open || !cur) return null;
  const base = baseKey();
  const K = nl.harmonics;
  const period = selectedPeriod();
  const s = nl.series;
  if (period != null && !(s && s.base === base && s.harmonics === K && s.period === period)) {
    return { what: 'series', base, harmonics: K, period, send: withK({ kind: 'nonlinear_series', inputs: cur.inputs, period }) };
  }
  const q = nl.point;
  if (period != null && !(q && q.base === base && q.harmonics === K && q.period === period)) {
    return { what: 'point', base, harmonics: K, period, send: withK({ kind: 'nonlinear', inputs: { ...cur.inputs, periods: [period] } }) };
  }
  const j = nl.job;
  if (!(j && j.base === base && j.harmonics === K)) {
    return { what: 'curve', base, harmonics: K, send: withK({ kind: 'nonlinear', inputs: { ...cur.inputs, points: NL_POINTS } }) };
  }
  adoptPins();
  const pin = nl.pinsWanted ? app.pins.find((p) => !(nl.pins.has(p) && nl.pins.get(p).harmonics === K)) : null;
  if (pin) return { what: 'pin', pin, base, harmonics: K, send: withK({ kind: 'nonlinear', inputs: { ...toInputs(pin.state), points: NL_POINTS } }) };
  return null;
}

/** Whether the answer to `task` still belongs to what the view shows. */
function current(task) {
  const cur = nl.curve;
  if (task.harmonics !== nl.harmonics || !nl.open) return false;
  if (task.what === 'pin') return app.pins.includes(task.pin);
  if (!cur || task.base !== baseKey()) return false;
  return task.period === undefined || task.period === selectedPeriod();
}

function land(task, res) {
  if (res.superseded || res.aborted || !current(task)) return;
  nl.landed.push({ what: task.what, period: task.period ?? null, harmonics: task.harmonics, send: task.send, ms: res.ms ?? null });
  const r = res.ok ? { ok: true } : { error: res.error };
  if (task.what === 'series') {
    nl.series = { base: task.base, harmonics: task.harmonics, period: task.period, data: res.ok ? res : null, ...r };
    drawSeries();
  } else if (task.what === 'point') {
    nl.point = { base: task.base, harmonics: task.harmonics, period: task.period, data: res.ok ? res.points[0] : null, ...r };
    drawSeries();
  } else if (task.what === 'curve') {
    nl.job = { base: task.base, harmonics: task.harmonics, points: res.ok ? res.points : null, K: res.harmonics ?? null, ...r };
    adoptPins();
    pinButton();
    drawCurve();
    drawSeries();
  } else {
    nl.pins.set(task.pin, { harmonics: task.harmonics, points: res.ok ? res.points : null, ...r });
    drawCurve();
    pinButton();
  }
}

/** (Re)starts the view's work after the curves have rested. */
function schedule() {
  clearTimeout(nl.timer);
  nl.timer = 0;
  const t = nl.inflight;
  if (t && (t.what === 'curve' || t.what === 'pin') && !current(t)) abandon();
  if (!nl.open || !nl.curve) {
    settle();
    return;
  }
  nl.timer = setTimeout(pump, NL_DELAY_MS);
  status();
}

async function pump() {
  nl.timer = 0;
  if (nl.running) return;
  if (app.client && app.client.curvesBusy) {
    nl.timer = setTimeout(pump, NL_DELAY_MS);
    return;
  }
  const task = nextTask();
  if (!task) {
    status();
    settle();
    return;
  }
  nl.running = true;
  status(task);
  let res;
  try {
    res = await runTask(task);
  } finally {
    nl.running = false;
  }
  land(task, res);
  if (res.aborted) nl.timer = setTimeout(pump, NL_DELAY_MS);
  else pump();
}

function idle() {
  return !nl.running && !nl.timer && !nextTask();
}

function settle() {
  if (!idle()) return;
  const w = nl.waiters;
  nl.waiters = [];
  w.forEach((r) => r());
}

// ------------------------------------------------------------------ drawing
const marker = periodMarker(() => selectedPeriod());
const pinSeries = () => app.pins.filter((p) => nl.pins.get(p)?.points);

/**
 * A pin of the inputs of the view's curve takes that curve (no work); the
 * other pins are solved only on request (the pins button: each costs as
 * much as the view's curve).
 */
function adoptPins() {
  const j = nl.job;
  for (const k of [...nl.pins.keys()]) if (!app.pins.includes(k)) nl.pins.delete(k);
  if (!j || !j.points) return;
  for (const p of app.pins) {
    if (!nl.pins.has(p) && keyOf(toInputs(p.state)) === j.base) nl.pins.set(p, { harmonics: j.harmonics, points: j.points, ok: true });
  }
}

function pinButton() {
  const b = document.getElementById('nl-pins');
  if (!b) return;
  const missing = app.pins.filter((p) => !(nl.pins.get(p)?.harmonics === nl.harmonics)).length;
  b.hidden = !app.pins.length;
  b.disabled = !missing || nl.pinsWanted;
  b.textContent = missing ? `Solve the exact curves of ${missing} pin${missing > 1 ? 's' : ''}` : 'Every pin has its exact curve';
}

function drawCurve() {
  const j = nl.job;
  if (!nl.open || !j || !j.points) return;
  const pts = [...j.points].sort((a, b) => a.period - b.period);
  const hb = (p) => p.harmonic_balance.surge_over_a;
  const tables = [[pts.map((p) => p.period), ...[(p) => p.lorentz.surge_over_a, (p) => p.first_harmonic.surge_over_a, hb].map((f) => pts.map((p) => clean(f(p))))]];
  const cur = nl.curve;
  const own = cur && baseKey() === j.base ? [...cur.points].sort((a, b) => a.period - b.period) : [];
  tables.push([own.map((p) => p.period), own.map((p) => clean(p.response_no_drag))]);
  const pins = pinSeries();
  for (const pin of pins) {
    const q = [...nl.pins.get(pin).points].sort((a, b) => a.period - b.period);
    tables.push([q.map((p) => p.period), q.map((p) => clean(hb(p)))]);
  }
  const series = [
    { label: 'T (s)', value: (u, v) => fmt(v, 6) },
    lineSeries('Lorentz (one Rd per tether)', C_DRAG),
    lineSeries('first harmonic, pointwise', C_PURPLE, { dash: [3, 3] }),
    lineSeries('harmonic balance (exact drag)', C_RED),
    lineSeries('no drag', C_NODRAG, { dash: [6, 4], thin: 0.8 }),
    ...pins.map((p) => lineSeries(`${p.label} (harmonic balance)`, p.color + 'b0', { thin: 0.8 })),
  ];
  draw('vp-nl-curve', series, joinTables(tables), { xLabel: 'period T (s)', yLabel: '|S₁|/A', yRange: (u, min, max) => [0, Math.max(0.5, max * 1.05)], hooks: { draw: marker } });
  draw('vp-nl-diff', [
    { label: 'T (s)', value: (u, v) => fmt(v, 6) },
    lineSeries('Lorentz / exact − 1 (%)', C_DRAG),
    lineSeries('first harmonic / exact − 1 (%)', C_PURPLE, { dash: [3, 3] }),
  ], [pts.map((p) => p.period), pts.map((p) => clean(pct(p.lorentz.surge_over_a, hb(p)))), pts.map((p) => clean(pct(p.first_harmonic.surge_over_a, hb(p))))],
  { xLabel: 'period T (s)', yLabel: 'difference (%)', hooks: { draw: marker } });
}

function drawSeries() {
  const s = nl.series;
  if (!nl.open || !s || !s.data) {
    statusSeries();
    return;
  }
  drawTimePlots(s.data, nl.curve ? nl.curve.state.amplitude : 1);
  const q = nl.point;
  if (q && q.data && q.period === s.period && q.base === s.base) drawHarmonics(q.data.harmonic_balance);
  statusSeries();
}

// ------------------------------------------------------------------ words
function status(task) {
  const box = document.getElementById('nl-status');
  if (!box) return;
  const j = nl.job;
  if (task && task.what !== 'series') {
    box.textContent = task.what === 'pin' ? `Solving pin "${task.pin.label}" (harmonic balance at ${NL_POINTS} periods)…` : `Solving the harmonic balance at ${NL_POINTS} periods…`;
    return;
  }
  if (!nl.curve) {
    box.textContent = '';
    return;
  }
  if (j && j.error) {
    box.textContent = `Not computed: ${j.error.message}`;
    return;
  }
  if (!j || !j.points) {
    box.textContent = nl.running || nl.timer ? 'Waiting for the curves to rest…' : '';
    return;
  }
  const bad = j.points.filter((p) => p.status !== 'converged');
  let worst = 0;
  let at = null;
  for (const p of j.points) {
    const d = pct(p.lorentz.surge_over_a, p.harmonic_balance.surge_over_a);
    if (d != null && Math.abs(d) > Math.abs(worst)) {
      worst = d;
      at = p.period;
    }
  }
  const behind = j.base !== baseKey() ? ' (for the previous inputs; updating…)' : '';
  box.textContent = `${j.points.length} periods${behind}: the largest Lorentz/exact − 1 is ${fmt(worst, 3)} % at T = ${fmt(at, 4)} s. `
    + (bad.length ? `Not converged or at a tether resonance at ${bad.length} periods (see the CSV's status).` : 'Every period converged.');
}

function statusSeries() {
  const box = document.getElementById('nl-series-status');
  if (!box) return;
  const s = nl.series;
  if (!s) {
    box.textContent = '';
    return;
  }
  if (s.error) {
    box.textContent = `Not computed at T = ${fmt(s.period, 5)} s: ${s.error.message}`;
    return;
  }
  const q = nl.point;
  const p = q && q.base === s.base && q.period === s.period ? q.data : null;
  if (q && q.error && q.period === s.period) {
    box.textContent = `At T = ${fmt(s.period, 5)} s: ${q.error.message}`;
    return;
  }
  const hb = p && p.harmonic_balance;
  box.textContent = `At T = ${fmt(s.period, 5)} s` + (hb
    ? `: |S₁|/A = ${fmt(p.lorentz.surge_over_a, 5)} Lorentz, ${fmt(p.first_harmonic.surge_over_a, 5)} first harmonic, ${fmt(hb.surge_over_a, 5)} exact `
      + `(Lorentz/exact − 1 = ${fmt(pct(p.lorentz.surge_over_a, hb.surge_over_a), 3)} %); max |ζ|/A = ${fmt(hb.peak_over_a, 5)}; `
      + `peak drag on tether 1: ${fmt((hb.drag_peak || [])[0], 4)} N/m at the top, ${fmt((hb.drag_peak || [])[1], 4)} N/m at mid-length; `
      + `K = ${hb.harmonics_used}, truncation estimate |S₁|(K) − |S₁|(K − 2) = ${hb.truncation_estimate == null ? '—' : hb.truncation_estimate.toExponential(1)} A; `
      + `${hb.iterations} Newton iterations, residual ${fmt(hb.residual, 2)}${hb.converged ? '' : ', NOT converged'}${p.status === 'converged' ? '' : ` (${p.status.replace(/_/g, ' ')})`}.`
    : '.');
}

// ------------------------------------------------------------------ CSV
const NL_HEAD = ['nonlinear', 'curve', 'period', 'lorentz_surge_over_a', 'rd1', 'rd2', 'first_harmonic_surge_over_a', 'first_harmonic_converged',
  'harmonic_balance_surge_over_a', 'lorentz_over_exact_minus_1', 'peak_over_a', 'drag_peak_top', 'drag_peak_mid', 'harmonics_used', 'truncation_estimate', 'iterations', 'residual', 'converged', 'status'];
const NL_SERIES_HEAD = ['nonlinear_series', 'period', 't', 'surge_exact', 'surge_lorentz', 'drag_top_exact', 'drag_top_lorentz', 'drag_mid_exact', 'drag_mid_lorentz'];

/** The view's CSV tables (export.js adds them after a blank line), or [] when it shows nothing. */
export function nonlinearCsvLines(cell) {
  const curves = [];
  if (nl.job && nl.job.points) curves.push(['current', nl.job.points]);
  for (const pin of pinSeries()) curves.push([pin.label, nl.pins.get(pin).points]);
  if (!curves.length) return [];
  const lines = ['', NL_HEAD.join(',')];
  for (const [label, pts] of curves) {
    for (const p of pts) {
      const h = p.harmonic_balance;
      const d = pct(p.lorentz.surge_over_a, h.surge_over_a);
      const rd = p.lorentz.rd || [];
      const peak = h.drag_peak || [];
      lines.push(['nonlinear', label, p.period, p.lorentz.surge_over_a, rd[0], rd[1], p.first_harmonic.surge_over_a, p.first_harmonic.converged,
        h.surge_over_a, d == null ? null : d / 100, h.peak_over_a, peak[0], peak[1], h.harmonics_used, h.truncation_estimate, h.iterations, h.residual, h.converged, p.status].map(cell).join(','));
    }
  }
  const s = nl.series;
  if (s && s.data) {
    const d = s.data;
    lines.push('', NL_SERIES_HEAD.join(','));
    d.t.forEach((t, i) => lines.push(['nonlinear_series', s.period, t, d.surge_exact[i], d.surge_lorentz[i], d.drag[0].exact[i], d.drag[0].lorentz[i], d.drag[1].exact[i], d.drag[1].lorentz[i]].map(cell).join(',')));
  }
  return lines;
}

// ------------------------------------------------------------------ the view
function setOpen(open) {
  nl.open = open;
  app.view.nl = open ? 1 : 0;
  writeHash();
  if (open) {
    drawCurve();
    drawSeries();
  }
  schedule();
}

function buildView(root) {
  const det = el('details', { class: 'view', id: 'view-nonlinear' });
  det.appendChild(el('summary', {}, 'Lorentz against the exact quadratic drag'));
  const bar = el('div', { class: 'nl-bar' });
  const lab = el('label', { for: 'nl-harmonics' }, 'harmonics up to K = ');
  const sel = el('select', { id: 'nl-harmonics', 'aria-label': 'Highest odd harmonic K of the harmonic balance' });
  sel.appendChild(el('option', { value: '' }, 'solver default'));
  for (const k of NL_HARMONICS) sel.appendChild(el('option', { value: String(k) }, String(k)));
  lab.appendChild(sel);
  const pins = el('button', { type: 'button', id: 'nl-pins', hidden: '' });
  pins.addEventListener('click', () => {
    nl.pinsWanted = true;
    pinButton();
    schedule();
  });
  bar.append(lab, ' ', pins);
  det.appendChild(bar);
  const curves = el('div', { id: 'nl-curves' });
  curves.appendChild(el('p', { class: 'caption live', id: 'nl-status', 'aria-live': 'polite' }));
  const g = el('div', { class: 'vgrid' });
  g.append(plotBox('vp-nl-curve', `Surge |S₁|/A over the period range (${NL_POINTS} periods)`), plotBox('vp-nl-diff', 'Relative difference Lorentz / exact − 1'));
  curves.appendChild(g);
  const period = el('div', { id: 'nl-period' });
  period.appendChild(el('p', { class: 'caption live', id: 'nl-series-status', 'aria-live': 'polite' }));
  const g2 = el('div', { class: 'vgrid vgrid3' });
  g2.append(plotBox('vp-nl-time', 'One period of the surge ζ(t)/A'), plotBox('vp-nl-drag', 'Drag force on tether 1'), plotBox('vp-nl-harm', 'Harmonic content |S_n|/|S₁|'));
  period.appendChild(g2);
  det.append(curves, period);
  det.appendChild(el('p', { class: 'caption', id: 'nl-caption' }, NL_CAPTION));
  det.addEventListener('toggle', () => {
    if (det.open !== nl.open) setOpen(det.open);
  });
  sel.addEventListener('change', () => {
    nl.harmonics = sel.value === '' ? null : Number(sel.value);
    app.view.nlk = nl.harmonics;
    writeHash();
    schedule();
  });
  return det;
}

/** The view's state from the page's view settings (URL: `nl`, `nlk`). */
function syncFromView() {
  const det = document.getElementById('view-nonlinear');
  const open = !!app.view.nl;
  const K = app.view.nlk ?? null;
  const sel = document.getElementById('nl-harmonics');
  if (sel) sel.value = K == null ? '' : String(K);
  const changed = open !== nl.open || K !== nl.harmonics;
  nl.harmonics = K;
  nl.open = open;
  if (det && det.open !== open) det.open = open;
  if (changed) schedule();
}

/** Mounts the view at the end of `root` (views.js). */
export function mountNonlinear(root) {
  root.appendChild(buildView(root));
  on('result', (res) => {
    nl.curve = res;
    syncFromView();
    schedule();
  });
  on('period', () => {
    for (const id of ['vp-nl-curve', 'vp-nl-diff']) V.plots[id]?.redraw();
    schedule();
  });
  on('state', () => syncFromView());
  on('pins', () => {
    adoptPins();
    pinButton();
    drawCurve();
    schedule();
  });
  window.tlpNonlinear = {
    open: () => nl.open,
    job: () => nl.job && { ...nl.job },
    series: () => nl.series && { ...nl.series },
    point: () => nl.point && { ...nl.point },
    pins: () => app.pins.map((p) => nl.pins.get(p) || null),
    data: (id) => (V.plots[id] ? V.plots[id].data.map((a) => Array.from(a)) : null),
    labels: (id) => (V.plots[id] ? V.plots[id].series.map((x) => x.label) : null),
    requests: () => nl.requests,
    abandoned: () => nl.abandoned,
    landed: () => nl.landed.slice(),
    running: () => nl.running,
    inflight: () => (nl.inflight ? nl.inflight.what : null),
    settled: () => (idle() ? Promise.resolve() : new Promise((r) => nl.waiters.push(r))),
  };
}

/** Redraws the view's plots (projector toggle, resize: views.js destroys them first). */
export function drawNonlinear() {
  drawCurve();
  drawSeries();
}
