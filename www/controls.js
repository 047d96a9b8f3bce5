// Controls: the parameter sliders and number boxes, the material and x-axis
// selects, the method toggle, the presets and pins, the error display, and
// the solving they trigger (a quick preview, then the converged curve), the
// URL-hash restore. Keyboard shortcuts live here too.
import {
  app, debug, $, begin, end, writeHash, emit,
  MATERIALS, PARAMS, DEFAULTS, VIEW_DEFAULTS, toInputs, decodeHash, PRESETS, presetStates,
  seaOf, PAPER_MODES,
} from './state.js';
import { redraw, redrawProfile } from './plots.js';
import { nearestIndex, nearestPoint, rangeText } from './page-helpers.js';
import { PIN_COLORS } from './palette.js';

const PROFILE_POINTS = 101;

const attr = (s) => String(s).replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;').replace(/>/g, '&gt;');

function fmtNum(v) {
  return Number.isFinite(v) ? String(v) : '';
}

/** "Nylon (2 GPa, 1140 kg/m³)" from a preset {label, youngs (Pa), density (kg/m³)}. */
export function materialLabel(m) {
  return `${m.label} (${+(m.youngs / 1e9).toPrecision(6)} GPa, ${m.density} kg/m³)`;
}

export function buildControls() {
  const main = $('#main-controls');
  const more = $('#more-controls');
  for (const p of PARAMS) {
    const row = document.createElement('div');
    row.className = 'param';
    row.dataset.key = p.key;
    const id = `in-${p.key}`;
    row.innerHTML = `
      <label for="${id}" title="${attr(p.help)}">${p.label}${p.unit ? ` <span class="unit">(${p.unit})</span>` : ''}</label>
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
  $('#reset').title = `Back to the base case: ${Object.entries(DEFAULTS).map(([k, v]) => `${k} = ${v}`).join(', ')}`;
  const mat = $('#in-material');
  // The presets from the solver's table (materials()), before "custom".
  for (const m of Object.values(MATERIALS)) {
    const o = document.createElement('option');
    o.value = m.name;
    o.textContent = materialLabel(m);
    mat.insertBefore(o, mat.querySelector('option[value="custom"]'));
  }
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
  // The "paper's truncation" toggle: method "plain" (eigenfunction matching with
  // N = the modes slider, 15 by default) instead of the converged "galerkin".
  const paper = $('#in-paper');
  paper.closest('.param').hidden = false;
  paper.addEventListener('change', () => {
    app.state.method = paper.checked ? 'plain' : 'galerkin';
    syncControls();
    solveCurrent();
  });
}

export function syncControls() {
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
  emit('state');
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
  // The solver's valid range of the field, as data (err.range).
  const range = rangeText(err);
  if (row) {
    row.classList.add('invalid');
    row.querySelector('.msg').textContent = err.message + range.note;
    row.querySelector('.msg').title = range.title;
    if (row.closest('details')) row.closest('details').open = true;
  }
  banner.hidden = false;
  const where = row ? ` (see ${row.querySelector('label')?.textContent.replace(/\s*\(.*\)$/, '') || key})` : '';
  banner.textContent = `Not solved${where}: showing the last valid curves, greyed. ${err.message}${range.note}`;
  banner.title = range.title;
  $('#plots').classList.add('stale');
}

// ------------------------------------------------------------------ solving

function methodLabel(state, final) {
  if (state.method === 'plain') return `plain matching, N = ${state.modes} (the paper's truncation)`;
  return final ? `converged (Galerkin, M = ${state.basis ?? app.client?.defaults?.basis})` : `preview: plain matching N = ${PAPER_MODES}, refining to the converged solution…`;
}

// The curve is drawn as soon as it arrives; the profile plot keeps the
// previous profile until the new one comes (requestProfile).
function show(res, state, inputs, final) {
  app.error = null;
  debug.error = null;
  const prev = app.current;
  app.current = {
    state, inputs, points: res.points, final, seaTable: res.cache && res.cache.sea_table,
    profile: prev ? prev.profile : null, profileError: prev ? prev.profileError : null,
  };
  debug.lastInputs = inputs;
  debug.lastPoints = res.points;
  debug.lastCache = res.cache || null;
  debug.final = final;
  $('#method-state').textContent = methodLabel(state, final);
  $('#method-state').classList.toggle('preview', !final);
  showError(null);
  redraw(false);
  debug.curveDrawn(inputs, final);
  if (final) emit('result', { state, inputs, points: res.points, seaTable: app.current.seaTable });
}

/**
 * The tether profile of the curve shown, at its grid period nearest the
 * selected one, from that curve's own solution (the worker that solved the
 * period); a background request, so a dragged slider's curves come first
 * and the profile follows when the slider rests.
 */
async function requestProfile() {
  const cur = app.current;
  const best = cur && cur.final ? nearestPoint(cur.points, app.view.at) : null;
  if (!best) return;
  begin();
  try {
    const res = await app.client.request({ kind: 'profile', inputs: cur.inputs, period: best.period, npoints: PROFILE_POINTS }, { coalesce: 'profile', background: true });
    if (res.superseded || app.current !== cur) return;
    if (!res.ok) {
      // stale: a newer curve has replaced this one (its own profile follows).
      if (res.error.parameter !== 'stale') cur.profileError = { ...res.error, period: best.period };
    } else {
      cur.profile = res.profile;
      cur.profileError = res.profileError;
    }
    debug.lastProfile = cur.profile;
    redrawProfile();
  } finally {
    end();
  }
}

function fail(res) {
  app.error = res.error;
  debug.error = res.error;
  showError(res.error);
}

// One request per change, in stages (client.js): a converged (Galerkin)
// curve whose fluid problem the solver does not hold yet costs more than a
// frame, so the solver first answers with a plain N = 15 preview (its own
// solver and fluid cache), drawn and labelled as such; then the converged
// curve, drawn at once. Only the newest request's converged result is
// labelled final, and only it hands the curve to the views ('result'),
// after the curve is drawn; then its profile is asked for.
export async function solveCurrent() {
  const seq = ++app.seq;
  begin();
  try {
    const state = { ...app.state };
    const inputs = toInputs(state);
    const onStage = (r) => {
      if (r.stage === 'preview') {
        debug.previews += 1;
        if (seq === app.seq) show(r, state, inputs, false);
      } else {
        show(r, state, inputs, seq === app.seq);
      }
    };
    const res = await app.client.request({ kind: 'curve', inputs, preview: PAPER_MODES }, { coalesce: true, onStage });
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
    if (seq === app.seq) requestProfile();
  } finally {
    end();
  }
}

/** A pin's curve: {points, seaTable} (the solver's key of its sea table). */
async function solveState(state) {
  const res = await app.client.request({ kind: 'curve', inputs: toInputs(state) });
  debug.fluid_solves = res.fluid_solves;
  if (!res.ok) throw Object.assign(new Error(res.error.message), res.error);
  return { points: res.points, seaTable: res.cache && res.cache.sea_table };
}

/** Selects the period shown by the profile and the scene (click, slider, keys). */
export function pickPeriod(period) {
  app.view.at = period;
  emit('period', period);
  solveCurrent();
}

// ------------------------------------------------------------------ pins, presets
function addPin(label, state, { points, seaTable }) {
  const color = PIN_COLORS[app.pins.length % PIN_COLORS.length];
  app.pins.push({ label, state: { ...state }, points, seaTable, color });
}

function pinCurrent() {
  if (!app.current) return;
  // The curve's state with the sea state as it is now (moving Hs, Tp or γ
  // changes no curve, so the last curve's state may hold older ones).
  const s = { ...app.current.state, ...seaOf(app.state) };
  const label = $('#pin-label').value.trim() || autoLabel(s);
  $('#pin-label').value = '';
  addPin(label, s, app.current);
  redraw(true);
  writeHash();
  emit('pins');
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
    emit('pins');
    $('#status').textContent = '';
    redraw(true);
    await solveCurrent();
  } catch (e) {
    $('#status').textContent = `Preset failed: ${e.message}`;
  } finally {
    end();
  }
}

/** The presets, Reset, Pin and Clear-pins buttons. */
export function mountButtons() {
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
    emit('pins');
  });
}

// ------------------------------------------------------------------ URL
export async function loadHash() {
  const { state, view, pins, notes } = decodeHash(location.hash);
  app.state = state;
  app.view = view;
  app.lastHash = location.hash === '#' ? '' : location.hash;
  syncControls();
  app.pins = [];
  begin();
  try {
    const msgs = [...notes];
    $('#status').textContent = msgs.join(' ');
    for (const p of pins) {
      try {
        if (p.error) throw p.error;
        addPin(p.label, p.state, await solveState(p.state));
      } catch (e) {
        msgs.push(`Pin "${p.label}" not restored: ${e.message}`);
        $('#status').textContent = msgs.join(' ');
      }
    }
    emit('pins');
    await solveCurrent();
  } finally {
    end();
  }
}

// ------------------------------------------------------------------ keys
/** The grid period `step` places from the selected one (the current curve's grid). */
export function stepPeriod(step) {
  const cur = app.current;
  if (!cur || !cur.points.length) return;
  const periods = cur.points.map((p) => p.period).sort((a, b) => a - b);
  const i = nearestIndex(periods, app.view.at);
  const k = Math.max(0, Math.min(periods.length - 1, i + step));
  if (k !== i) pickPeriod(periods[k]);
}

/** Space: play/pause, ←/→: period step, P: projector; not while typing in a box. */
export function mountKeys({ togglePlay, toggleProjector }) {
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const t = e.target;
    const typing = t && (t.tagName === 'TEXTAREA' || t.tagName === 'SELECT' || (t.tagName === 'INPUT' && t.type !== 'checkbox' && t.type !== 'button'));
    if (typing) return;
    if (e.key === ' ' && !(t && t.tagName === 'BUTTON')) {
      e.preventDefault();
      togglePlay();
    } else if (e.key === 'ArrowLeft' || e.key === 'ArrowRight') {
      e.preventDefault();
      stepPeriod(e.key === 'ArrowLeft' ? -1 : 1);
    } else if (e.key === 'p' || e.key === 'P') {
      toggleProjector();
    }
  });
}
