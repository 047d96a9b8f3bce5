// tlp-surge page: controls, plots (uPlot), pins, presets, URL state, export.
import uPlot from './vendor/uPlot.esm.js';
import { SolverClient } from './client.js';
import {
  MATERIALS, PARAMS, XAXES, DEFAULTS, VIEW_DEFAULTS, toInputs, encodeHash, decodeHash, PRESETS, presetStates,
  geometryKey, previewInputs,
} from './model.js';

// The "paper's truncation" toggle: method "plain" (eigenfunction matching with
// N = the modes slider, 15 by default) instead of the converged "galerkin".
const SUPPORTS_METHOD = true;

const $ = (sel) => document.querySelector(sel);
const PROFILE_POINTS = 101;
const PIN_COLORS = ['#8e44ad', '#16a085', '#c0392b', '#2c3e50', '#d35400', '#7f8c8d', '#27ae60', '#b7950b', '#1f618d', '#a04000'];
const C_DRAG = '#1f4e9c';
const C_NODRAG = '#e67e22';

const app = {
  state: { ...DEFAULTS },
  view: { ...VIEW_DEFAULTS },
  pins: [], // {label, state, points, color}
  current: null, // last valid result {points, profile, state}
  error: null,
  client: null,
  plots: {},
  plotShape: '',
  work: 0, // outstanding operations
  idleWaiters: [],
  lastHash: '',
  seq: 0, // solveCurrent calls; only the newest result is labelled final
  finalGeometry: null, // geometryKey of the last converged (main-solver) result
};

// ------------------------------------------------------------------ debug
const debug = {
  mode: null,
  fluid_solves: 0,
  lastInputs: null,
  lastPoints: null,
  lastProfile: null,
  error: null,
  isIdle: false,
  solves: 0,
  previews: 0,
  final: false,
  skipped: 0,
  redraws: 0,
  maxRedrawMs: 0,
  lastRedrawMs: 0,
  ready: false,
  pins: () => app.pins.map((p) => ({ label: p.label, state: { ...p.state }, points: p.points })),
  plots: app.plots,
  state: () => ({ ...app.state }),
  view: () => ({ ...app.view }),
  csv: () => buildCsv(),
  idle: () => (app.work === 0 && debug.ready ? Promise.resolve() : new Promise((r) => app.idleWaiters.push(r))),
};
window.tlpDebug = debug;

function begin() {
  app.work += 1;
  debug.isIdle = false;
}
function end() {
  app.work -= 1;
  if (app.work === 0) {
    writeHash();
    debug.isIdle = true;
    const w = app.idleWaiters;
    app.idleWaiters = [];
    w.forEach((r) => r());
  }
}

// ------------------------------------------------------------------ controls
function fmtNum(v) {
  return Number.isFinite(v) ? String(v) : '';
}

function buildControls() {
  const main = $('#main-controls');
  const more = $('#more-controls');
  for (const p of PARAMS) {
    const row = document.createElement('div');
    row.className = 'param';
    row.dataset.key = p.key;
    const id = `in-${p.key}`;
    row.innerHTML = `
      <label for="${id}">${p.label}${p.unit ? ` <span class="unit">(${p.unit})</span>` : ''}</label>
      <div class="inputs">
        <input type="range" id="${id}" min="${p.min}" max="${p.max}" step="${p.step}" aria-label="${p.label}">
        <input type="number" id="${id}-num" step="any" aria-label="${p.label} exact value${p.unit ? ' in ' + p.unit : ''}">
        <span class="unit-box">${p.unit}</span>
      </div>
      <div class="msg" role="alert" aria-live="polite"></div>`;
    (p.main ? main : more).appendChild(row);
    const range = row.querySelector('input[type=range]');
    const num = row.querySelector('input[type=number]');
    range.addEventListener('input', () => {
      num.value = range.value;
      setParam(p.key, Number(range.value));
    });
    range.addEventListener('change', () => writeHash());
    num.addEventListener('input', () => {
      if (num.value === '' || !Number.isFinite(num.valueAsNumber)) return;
      range.value = num.value;
      setParam(p.key, num.valueAsNumber);
    });
  }
  const mat = $('#in-material');
  mat.addEventListener('change', () => setParam('material', mat.value));
  for (const key of ['youngs_gpa', 'tether_density']) {
    const el = $(`#in-${key}`);
    el.addEventListener('input', () => {
      if (el.value === '' || !Number.isFinite(el.valueAsNumber)) return;
      setParam(key, el.valueAsNumber);
    });
  }
  $('#in-x').addEventListener('change', () => {
    app.view.x = $('#in-x').value;
    redraw(true);
    writeHash();
  });
  if (SUPPORTS_METHOD) {
    const t = $('#in-paper');
    t.closest('.param').hidden = false;
    t.addEventListener('change', () => {
      app.state.method = t.checked ? 'plain' : 'galerkin';
      syncControls();
      solveCurrent();
    });
  }
}

function syncControls() {
  const s = app.state;
  for (const p of PARAMS) {
    $(`#in-${p.key}`).value = String(s[p.key]);
    $(`#in-${p.key}-num`).value = fmtNum(s[p.key]);
  }
  $('#in-material').value = s.material;
  const custom = s.material === 'custom';
  $('#custom-material').hidden = !custom;
  if (!custom && MATERIALS[s.material]) {
    s.youngs_gpa = MATERIALS[s.material].youngs / 1e9;
    s.tether_density = MATERIALS[s.material].density;
  }
  $('#in-youngs_gpa').value = fmtNum(s.youngs_gpa);
  $('#in-tether_density').value = fmtNum(s.tether_density);
  $('#in-x').value = app.view.x;
  const paper = $('#in-paper');
  if (paper) paper.checked = s.method === 'plain';
  const modesRow = document.querySelector('.param[data-key="modes"]');
  if (modesRow) modesRow.classList.toggle('inactive', s.method !== 'plain');
}

function setParam(key, value) {
  app.state[key] = value;
  if (key === 'material') syncControls();
  solveCurrent();
}

function showError(err) {
  document.querySelectorAll('.param.invalid').forEach((el) => el.classList.remove('invalid'));
  document.querySelectorAll('.param .msg').forEach((el) => { el.textContent = ''; });
  const banner = $('#error');
  if (!err) {
    banner.hidden = true;
    banner.textContent = '';
    $('#plots').classList.remove('stale');
    return;
  }
  let key = err.parameter;
  if (key === 'youngs') key = 'youngs_gpa';
  if (key === 'period_min' || key === 'period_max' || key === 'periods') key = key === 'periods' ? 'period_min' : key;
  const row = document.querySelector(`.param[data-key="${key}"]`);
  if (row) {
    row.classList.add('invalid');
    row.querySelector('.msg').textContent = err.message;
    if (row.closest('details')) row.closest('details').open = true;
  }
  banner.hidden = false;
  const where = row ? ` (see ${row.querySelector('label')?.textContent.replace(/\s*\(.*\)$/, '') || key})` : '';
  banner.textContent = `Not solved${where}: showing the last valid curves, greyed. ${err.message}`;
  banner.title = err.message;
  $('#plots').classList.add('stale');
}

// ------------------------------------------------------------------ solving
function profileReq() {
  return { at: app.view.at, npoints: PROFILE_POINTS };
}

function methodLabel(state, final) {
  if (state.method === 'plain') return `plain matching, N = ${state.modes} (the paper's truncation)`;
  return final ? 'converged (Galerkin, M = 9)' : 'preview: plain matching N = 15, refining to the converged solution…';
}

function show(res, state, inputs, final) {
  app.error = null;
  debug.error = null;
  app.current = { state, inputs, points: res.points, profile: res.profile, profileError: res.profileError, final };
  debug.lastInputs = inputs;
  debug.lastPoints = res.points;
  debug.lastProfile = res.profile;
  debug.final = final;
  $('#method-state').textContent = methodLabel(state, final);
  $('#method-state').classList.toggle('preview', !final);
  showError(null);
  redraw(false);
}

function fail(res) {
  app.error = res.error;
  debug.error = res.error;
  showError(res.error);
}

// A converged (Galerkin) curve after a geometry change costs more than a
// frame, so a plain N = 15 preview (its own solver and fluid cache) is drawn
// first and labelled as such; the converged curve replaces it. Only the
// newest request's converged result is labelled final.
async function solveCurrent() {
  const seq = ++app.seq;
  begin();
  try {
    const state = { ...app.state };
    const inputs = toInputs(state);
    const key = geometryKey(state);
    if (state.method !== 'plain' && key !== app.finalGeometry) {
      const pre = await app.client.request({ kind: 'curve', solver: 'preview', inputs: previewInputs(inputs), profile: profileReq() }, { coalesce: true });
      if (pre.superseded) {
        debug.skipped += 1;
        return;
      }
      debug.previews += 1;
      if (!pre.ok) {
        fail(pre);
        return;
      }
      if (seq === app.seq) show(pre, state, inputs, false);
    }
    const res = await app.client.request({ kind: 'curve', inputs, profile: profileReq() }, { coalesce: true });
    if (res.superseded) {
      debug.skipped += 1;
      return;
    }
    debug.solves += 1;
    debug.fluid_solves = res.fluid_solves;
    if (!res.ok) {
      fail(res);
      return;
    }
    app.finalGeometry = key;
    show(res, state, inputs, seq === app.seq);
  } finally {
    end();
  }
}

async function solveState(state) {
  const res = await app.client.request({ kind: 'curve', inputs: toInputs(state) });
  debug.fluid_solves = res.fluid_solves;
  if (!res.ok) throw Object.assign(new Error(res.error.message), res.error);
  return res.points;
}

async function addPin(label, state, points) {
  const color = PIN_COLORS[app.pins.length % PIN_COLORS.length];
  app.pins.push({ label, state: { ...state }, points, color });
}

async function pinCurrent() {
  if (!app.current) return;
  const s = app.current.state;
  const label = $('#pin-label').value.trim() || autoLabel(s);
  $('#pin-label').value = '';
  await addPin(label, s, app.current.points);
  redraw(true);
  writeHash();
}

function autoLabel(s) {
  const parts = [];
  for (const [k, v] of Object.entries(s)) {
    if (v !== DEFAULTS[k] && !['youngs_gpa', 'tether_density'].includes(k)) parts.push(`${k}=${v}`);
  }
  return parts.length ? parts.join(' ') : 'base case';
}

async function runPreset(id) {
  const preset = PRESETS.find((p) => p.id === id);
  if (!preset) return;
  begin();
  try {
    const { current, curves } = presetStates(preset);
    $('#status').textContent = `Computing ${preset.title} (${curves.length} curves)…`;
    const results = [];
    for (const c of curves) results.push(await solveState(c.state));
    app.pins = [];
    curves.forEach((c, i) => addPin(c.label, c.state, results[i]));
    app.state = { ...current };
    $('#preset-title').textContent = preset.title;
    syncControls();
    $('#status').textContent = '';
    redraw(true);
    await solveCurrent();
  } catch (e) {
    $('#status').textContent = `Preset failed: ${e.message}`;
  } finally {
    end();
  }
}

// ------------------------------------------------------------------ plots
function xOf(points, state) {
  const f = XAXES[app.view.x].of;
  return points.map((p) => f(p, state));
}

const clean = (v) => (v === null || v === undefined || !Number.isFinite(v) ? null : v);

// One table per curve, sorted by x ascending: [x, ...ys].
function table(points, state, cols) {
  const x = xOf(points, state);
  const order = x.map((_, i) => i).sort((a, b) => x[a] - x[b]);
  return [order.map((i) => x[i]), ...cols.map((c) => order.map((i) => clean(c(points[i]))))];
}

const RT = (p) => (p.reflection == null || p.transmission == null ? null : p.reflection ** 2 + p.transmission ** 2);
const markNotConverged = (p) => (p.status !== 'converged' && p.status !== 'tether_resonance' ? p.response : null);
const markResonance = (p) => (p.status === 'tether_resonance' ? 0 : null);

function joinTables(tables) {
  // Real gaps (null: tether resonance) stay gaps (NULL_RETAIN); the
  // alignment fill between curves on different x grids is undefined and spanned.
  return uPlot.join(tables);
}

function selectedX() {
  if (!app.current) return null;
  const pts = app.current.points;
  let best = null;
  for (const p of pts) if (!best || Math.abs(p.period - app.view.at) < Math.abs(best.period - app.view.at)) best = p;
  return best ? XAXES[app.view.x].of(best, app.current.state) : null;
}

function markerPlugin() {
  return {
    hooks: {
      draw: (u) => {
        const x = selectedX();
        if (x == null) return;
        const cx = u.valToPos(x, 'x', true);
        if (cx < u.bbox.left || cx > u.bbox.left + u.bbox.width) return;
        const { ctx } = u;
        ctx.save();
        ctx.strokeStyle = 'rgba(0,0,0,0.45)';
        ctx.setLineDash([4, 4]);
        ctx.lineWidth = 1.5 * devicePixelRatio;
        ctx.beginPath();
        ctx.moveTo(cx, u.bbox.top);
        ctx.lineTo(cx, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      },
      ready: (u) => {
        u.over.addEventListener('click', () => {
          const idx = u.cursor.idx;
          if (idx == null || !app.current) return;
          const xv = u.data[0][idx];
          const f = XAXES[app.view.x].of;
          let best = null;
          for (const p of app.current.points) {
            const d = Math.abs(f(p, app.current.state) - xv);
            if (!best || d < best.d) best = { d, p };
          }
          if (best) pickPeriod(best.p.period);
        });
      },
    },
  };
}

function pickPeriod(period) {
  app.view.at = period;
  solveCurrent();
}

const fmtLegend = (u, v) => (v == null ? '—' : (+v.toPrecision(6)).toString());

// The plot boxes have fixed sizes from the CSS grid: the canvas gets what
// the title and the (scrolling, fixed-height) legend leave, so nothing moves
// while a slider is dragged or pins are added.
const legendWidth = (plotEl) => Number(plotEl.dataset.legend || 0);
function size(box) {
  const r = box.getBoundingClientRect();
  const lw = legendWidth(box.parentElement);
  const side = lw > 0;
  return {
    width: Math.max(160, Math.floor(r.width) - lw),
    height: Math.max(100, Math.floor(r.height) - 26 - (side ? 0 : 40)),
  };
}

function fitLegend(u) {
  const lg = u.root.querySelector('.u-legend');
  const lw = legendWidth(u.root.parentElement.parentElement);
  if (lg && lw) {
    lg.style.maxHeight = `${u.height}px`;
    lg.style.width = `${lw}px`;
    u.root.style.gridTemplateColumns = `auto ${lw}px`;
  }
}

function makeSeries(cur, pins, kind) {
  const s = [{ label: XAXES[app.view.x].label, value: fmtLegend }];
  const line = (label, stroke, extra = {}) => ({ label, stroke, width: 2, value: fmtLegend, spanGaps: false, points: { show: false }, ...extra });
  const marks = (label, stroke, shape) => ({
    label, stroke, fill: stroke, value: fmtLegend, paths: () => null,
    points: { show: true, size: 9, stroke, fill: shape === 'hollow' ? '#fff' : stroke, width: 2 },
  });
  if (kind === 'response') {
    s.push(line('with drag', C_DRAG));
    s.push(line('no drag', C_NODRAG, { dash: [6, 4] }));
    s.push(marks('not converged', '#d62728', 'hollow'));
    s.push(marks('resonance', '#000', 'solid'));
    pins.forEach((p) => s.push(line(`${p.label}`, p.color + 'b0', { width: 1.6 })));
  } else {
    s.push(line('R', C_DRAG));
    s.push(line('T', '#2e8b57'));
    s.push(line('R² + T²', '#777', { width: 1.5, dash: [2, 3] }));
    s.push(line('R no drag', C_DRAG + '80', { width: 1.2, dash: [6, 4] }));
    s.push(line('T no drag', '#2e8b5780', { width: 1.2, dash: [6, 4] }));
    pins.forEach((p) => {
      s.push(line(`R ${p.label}`, p.color + 'b0', { width: 1.6 }));
      s.push(line(`T ${p.label}`, p.color + 'b0', { width: 1.2, dash: [3, 3] }));
    });
  }
  return s;
}

function buildData(kind) {
  const cur = app.current;
  const tables = [];
  if (kind === 'response') {
    tables.push(table(cur.points, cur.state, [(p) => p.response, (p) => p.response_no_drag, markNotConverged, markResonance]));
    for (const p of app.pins) tables.push(table(p.points, p.state, [(q) => q.response]));
  } else {
    tables.push(table(cur.points, cur.state, [(p) => p.reflection, (p) => p.transmission, RT, (p) => p.reflection_no_drag, (p) => p.transmission_no_drag]));
    for (const p of app.pins) tables.push(table(p.points, p.state, [(q) => q.reflection, (q) => q.transmission]));
  }
  return tables.length === 1 ? tables[0] : joinTables(tables);
}

function makePlot(kind, el, data) {
  const opts = {
    ...size(el.querySelector('.canvas-box')),
    title: kind === 'response' ? 'Surge response |S|/A' : 'Reflection R and transmission T',
    series: makeSeries(app.current, app.pins, kind),
    scales: { x: { time: false }, y: { range: (u, min, max) => [0, Math.max(kind === 'response' ? 0.5 : 1.05, max * 1.05)] } },
    axes: [{ label: XAXES[app.view.x].label }, { label: kind === 'response' ? '|S|/A' : 'R, T' }],
    cursor: { drag: { x: true, y: false } },
    legend: { live: true },
    plugins: [markerPlugin()],
  };
  const box = el.querySelector('.canvas-box');
  box.innerHTML = '';
  const u = new uPlot(opts, data, box);
  fitLegend(u);
  return u;
}

function makeProfilePlot(el, data) {
  const opts = {
    ...size(el.querySelector('.canvas-box')),
    title: 'Tether deflection |χ(z)|',
    series: [
      { label: 'z (m)', value: fmtLegend },
      { label: 'tether 1', stroke: C_DRAG, width: 2, value: fmtLegend },
      { label: 'tether 2', stroke: '#c0392b', width: 2, dash: [6, 4], value: fmtLegend },
    ],
    scales: { x: { time: false, ori: 1, dir: 1 }, y: { ori: 0, dir: 1, range: (u, min, max) => [0, max > 0 ? max * 1.08 : 1] } },
    axes: [{ label: 'z (m)', side: 3 }, { label: '|χ| (m)', side: 2 }],
    legend: { live: true },
  };
  const box = el.querySelector('.canvas-box');
  box.innerHTML = '';
  const u = new uPlot(opts, data, box);
  fitLegend(u);
  return u;
}

function profileData() {
  const pr = app.current && app.current.profile;
  if (!pr) return [[], [], []];
  return [pr.z.slice(), pr.tether1.map(clean), pr.tether2.map(clean)];
}

function redraw(rebuild) {
  if (!app.current) return;
  const t0 = performance.now();
  try {
    redrawPlots(rebuild);
  } finally {
    const ms = performance.now() - t0;
    debug.maxRedrawMs = Math.max(debug.maxRedrawMs, ms);
    debug.lastRedrawMs = ms;
  }
}

function redrawPlots(rebuild) {
  const shape = `${app.view.x}|${app.pins.map((p) => p.label).join('\u0001')}`;
  if (shape !== app.plotShape) rebuild = true;
  for (const kind of ['response', 'rt']) {
    const data = buildData(kind);
    if (rebuild || !app.plots[kind]) {
      if (app.plots[kind]) app.plots[kind].destroy();
      app.plots[kind] = makePlot(kind, document.getElementById(`plot-${kind}`), data);
    } else {
      app.plots[kind].setData(data);
    }
  }
  const pd = profileData();
  if (!app.plots.profile) app.plots.profile = makeProfilePlot($('#plot-profile'), pd);
  else app.plots.profile.setData(pd);
  app.plotShape = shape;
  debug.redraws += 1;
  updateNotes();
  updatePinList();
}

function updateNotes() {
  const cur = app.current;
  const pts = cur.points;
  const nc = pts.filter((p) => p.status === 'not_converged').length;
  const res = pts.filter((p) => p.status === 'tether_resonance').length;
  const bad = pts.filter((p) => p.status !== 'tether_resonance' && [p.response, p.reflection, p.transmission].some((v) => v == null || !Number.isFinite(v))).length;
  const msgs = [];
  if (nc) msgs.push(`${nc} point${nc > 1 ? 's' : ''} where the drag iteration did not converge (hollow red circles).`);
  if (res) msgs.push(`${res} tether string resonance point${res > 1 ? 's' : ''}: no bounded response without tether damping (black dots on the axis).`);
  if (bad) msgs.push(`${bad} point${bad > 1 ? 's' : ''} with no finite value (left as gaps).`);
  const pr = cur.profile;
  const prof = $('#profile-caption');
  if (pr) {
    prof.textContent = `T = ${(+pr.period.toPrecision(5))} s, |S| = ${(+pr.surge.toPrecision(4))} m (click a curve for another T)`;
  } else if (cur.profileError) {
    prof.textContent = `at T = ${+cur.profileError.period.toPrecision(6)} s: ${cur.profileError.message}`;
  }
  $('#point-notes').textContent = msgs.join(' ');
  let above = null;
  for (const p of pts) {
    if (p.response != null && p.response_no_drag != null && p.response > p.response_no_drag * (1 + 1e-9)) {
      if (!above || p.period < above) above = p.period;
    }
  }
  $('#drag-note-live').textContent = above != null
    ? ` Here the drag curve is above the no-drag one from T ≈ ${(+above.toPrecision(3))} s.`
    : '';
}

function updatePinList() {
  const ul = $('#pin-list');
  ul.innerHTML = '';
  for (const p of app.pins) {
    const li = document.createElement('li');
    li.innerHTML = `<span class="swatch" style="background:${p.color}"></span>`;
    li.appendChild(document.createTextNode(p.label));
    ul.appendChild(li);
  }
  $('#clear-pins').disabled = app.pins.length === 0;
}

function resizePlots() {
  for (const kind of ['response', 'rt', 'profile']) {
    const u = app.plots[kind];
    if (u) {
      u.setSize(size(document.getElementById(`plot-${kind}`).querySelector('.canvas-box')));
      fitLegend(u);
    }
  }
}

// ------------------------------------------------------------------ export
const CSV_COLS = ['period', 'omega', 'k', 'response', 'response_no_drag', 'reflection', 'transmission',
  'reflection_no_drag', 'transmission_no_drag', 'phase', 'rd1', 'rd2', 'iterations', 'converged', 'status'];

function csvCell(v) {
  if (v === null || v === undefined) return '';
  const s = String(v);
  return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

function buildCsv() {
  const lines = [['curve', ...CSV_COLS].join(',')];
  const add = (label, points) => {
    for (const p of points) lines.push([csvCell(label), ...CSV_COLS.map((c) => csvCell(p[c]))].join(','));
  };
  if (app.current) add('current', app.current.points);
  for (const p of app.pins) add(p.label, p.points);
  return lines.join('\n') + '\n';
}

function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

function exportPng() {
  const canvases = ['response', 'rt', 'profile'].map((k) => app.plots[k] && app.plots[k].ctx.canvas).filter(Boolean);
  const pad = 10;
  const w = Math.max(...canvases.map((c) => c.width), canvases[1].width + canvases[2].width + pad);
  const h = canvases[0].height + Math.max(canvases[1].height, canvases[2].height) + 3 * pad;
  const out = document.createElement('canvas');
  out.width = w + 2 * pad;
  out.height = h;
  const ctx = out.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.drawImage(canvases[0], pad, pad);
  ctx.drawImage(canvases[1], pad, canvases[0].height + 2 * pad);
  ctx.drawImage(canvases[2], pad + canvases[1].width + pad, canvases[0].height + 2 * pad);
  out.toBlob((b) => download('tlp-surge.png', b), 'image/png');
}

// ------------------------------------------------------------------ URL
function writeHash() {
  const h = encodeHash(app.state, app.view, app.pins);
  if (h === app.lastHash) return;
  app.lastHash = h;
  history.replaceState(null, '', h || location.pathname + location.search);
}

async function loadHash() {
  const { state, view, pins } = decodeHash(location.hash);
  app.state = state;
  app.view = view;
  app.lastHash = location.hash === '#' ? '' : location.hash;
  syncControls();
  app.pins = [];
  begin();
  try {
    for (const p of pins) {
      try {
        addPin(p.label, p.state, await solveState(p.state));
      } catch (e) {
        $('#status').textContent = `Pin "${p.label}" not restored: ${e.message}`;
      }
    }
    await solveCurrent();
  } finally {
    end();
  }
}

// ------------------------------------------------------------------ main
async function main() {
  const params = new URLSearchParams(location.search);
  const mode = params.has('direct') || localStorage.getItem('tlpDirect') === '1' ? 'direct' : 'worker';
  debug.mode = mode;
  $('#mode').textContent = mode === 'direct' ? 'main thread (?direct)' : 'Web Workers';
  buildControls();
  const presetBox = $('#presets');
  for (const p of PRESETS) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = p.title.split(':')[0];
    b.title = p.title;
    b.setAttribute('aria-label', `Preset ${p.title}`);
    b.dataset.preset = p.id;
    b.addEventListener('click', () => runPreset(p.id));
    presetBox.appendChild(b);
  }
  $('#reset').addEventListener('click', () => {
    app.state = { ...DEFAULTS };
    app.view = { ...app.view, at: VIEW_DEFAULTS.at };
    $('#preset-title').textContent = '';
    syncControls();
    solveCurrent();
  });
  $('#pin').addEventListener('click', pinCurrent);
  $('#pin-label').addEventListener('keydown', (e) => { if (e.key === 'Enter') pinCurrent(); });
  $('#clear-pins').addEventListener('click', () => {
    app.pins = [];
    $('#preset-title').textContent = '';
    redraw(true);
    writeHash();
  });
  $('#csv').addEventListener('click', () => download('tlp-surge.csv', new Blob([buildCsv()], { type: 'text/csv' })));
  $('#png').addEventListener('click', exportPng);
  $('#link').addEventListener('click', async () => {
    writeHash();
    try {
      await navigator.clipboard.writeText(location.href);
      $('#status').textContent = 'Link copied.';
    } catch {
      $('#status').textContent = 'Link is in the address bar.';
    }
  });
  window.addEventListener('hashchange', () => {
    if (location.hash !== app.lastHash) loadHash();
  });
  let rt = 0;
  window.addEventListener('resize', () => { clearTimeout(rt); rt = setTimeout(resizePlots, 100); });
  begin();
  try {
    app.client = await SolverClient.create(mode, { workers: Number(params.get('workers')) || undefined });
    if (app.client.workers) {
      const n = app.client.workers.length;
      $('#mode').textContent = `${n} Web Worker${n > 1 ? 's' : ''}, each solving part of the periods`;
    }
    debug.client = app.client;
    debug.ready = true;
    await loadHash();
  } catch (e) {
    $('#error').hidden = false;
    $('#error').textContent = `The solver failed to start: ${e.message}`;
    throw e;
  } finally {
    end();
  }
}

main();
