// Page state: parameters with units and ranges, the paper's base case,
// conversion to the solver's `inputs` object, URL-hash encoding, presets,
// the shared mutable app state, the tlpDebug object, work counting.

// Lookup tables keyed by strings from the URL have no prototype, so a key
// such as `__proto__` or `constructor` finds nothing.
const table = (o) => Object.freeze(Object.assign(Object.create(null), o));
export const has = (o, k) => Object.prototype.hasOwnProperty.call(o, k);

// The tether material presets by name, {name, label, youngs (Pa), density
// (kg/m³)}: the solver's table (wasm `materials()`, src/params.rs
// MATERIALS), filled in place by setSolverFields, frozen from then on.
export const MATERIALS = Object.create(null);

// The page's cap on the work of one request: at most this many periods
// (the solver itself accepts 100 000). A longer list is refused, before any
// list is built, with a message naming `points` (or `periods`) and the cap.
export const MAX_PERIODS = 10000;
// The paper's truncation: N = 15 modes per series in its plain matching
// (the page's quick preview, the convergence view's marker). A fact about
// the paper, not a default: the solver's `modes` default is in its table.
export const PAPER_MODES = 15;
// At most this many pins are restored from a link (the rest are dropped,
// and the page says so).
export const MAX_URL_PINS = 20;

// Numeric parameters. `main` ones get a slider in the first panel, the rest
// sit under "more". min/max/step are the slider's (a teaching range, inside
// the solver's valid range); the number box takes any value and the solver
// validates it. The unit (and the help shown as a tooltip) come from the
// solver's table of fields (`fields()`, src/inputs.rs) once it has loaded
// (`setSolverFields`).
export const PARAMS = [
  { key: 'draft', label: 'Draft d', min: 0.1, max: 15, step: 0.01, main: true, geometry: true },
  { key: 'half_width', label: 'Half-width b', min: 0.5, max: 20, step: 0.05, main: true, geometry: true },
  { key: 'mass', label: 'Mass M', min: 10, max: 20000, step: 10, main: true },
  { key: 'depth', label: 'Water depth h', min: 3, max: 60, step: 0.1, main: true, geometry: true },
  { key: 'amplitude', label: 'Wave amplitude A', min: 0.01, max: 2, step: 0.01, main: true },
  { key: 'diameter', label: 'Tether diameter D', min: 0.005, max: 0.3, step: 0.0001 },
  { key: 'cd', label: 'Drag coefficient Cd', min: 0, max: 3, step: 0.05 },
  { key: 'cm', label: 'Inertia coefficient Cm', min: 0, max: 3, step: 0.05 },
  { key: 'damping', label: 'Tether damping C', min: 0, max: 5000, step: 10 },
  { key: 'inset', label: 'Tether inset ε', min: 0.01, max: 5, step: 0.01 },
  { key: 'modes', label: 'Modes N', min: 1, max: 60, step: 1, geometry: true },
  { key: 'period_min', label: 'Period from', min: 0.5, max: 30, step: 0.1, geometry: true },
  { key: 'period_max', label: 'Period to', min: 1, max: 60, step: 0.1, geometry: true },
  { key: 'points', label: 'Points (at most 10 000)', min: 2, max: 1000, step: 1, geometry: true },
].map((p) => ({ unit: '', help: '', ...p }));

// The sea state (the "Sea state" view, sea.js): significant wave height,
// peak period and peak enhancement of a JONSWAP spectrum (src/sea/spectrum.rs).
// Slider ranges are the page's; the solver validates every value. Defaults,
// units and help come from the solver's table (its sea group, section
// "sea", setSolverFields).
export const SEA_PARAMS = [
  { key: 'hs', label: 'Significant wave height Hs', min: 0.01, max: 3, step: 0.01 },
  { key: 'tp', label: 'Peak period Tp', min: 2, max: 20, step: 0.05 },
  { key: 'gamma', label: 'Peak enhancement γ', min: 1, max: 10, step: 0.1 },
].map((p) => ({ unit: '', help: '', ...p }));
export const SEA_KEYS = SEA_PARAMS.map((p) => p.key);

/** The solver's `sea` object of a page state: {hs, tp, gamma} (the storm duration is the solver's default). */
export function seaOf(s) {
  return { hs: s.hs, tp: s.tp, gamma: s.gamma };
}

export const XAXES = table({
  T: { label: 'Period T (s)', of: (p) => p.period },
  omega: { label: 'ω (rad/s)', of: (p) => p.omega },
  kh: { label: 'kh', of: (p, s) => p.k * s.depth },
  nondim: { label: 'ω²h/g', of: (p, s) => (p.omega * p.omega * s.depth) / s.gravity },
});

// The page's own choices where it departs from the solver's defaults: a
// 200-point default sweep (the solver's is 50). Everything else is the
// solver's (`fields()`), see setSolverFields.
const PAGE_DEFAULTS = { points: 200 };

// The page state's keys, in the order of its URL keys and labels: solver
// fields of the same name, except `youngs_gpa` (E in GPa) and
// `tether_density`, which follow the material preset.
const PAGE_KEYS = ['depth', 'draft', 'half_width', 'mass', 'amplitude', 'material', 'youngs_gpa', 'tether_density', 'diameter', 'cd', 'cm',
  'damping', 'inset', 'modes', 'period_min', 'period_max', 'points', 'water_density', 'gravity', 'method'];
// The sea state's keys follow (hs, tp, gamma), with defaults from the
// solver's sea group (see SEA_PARAMS).
const FOLLOW_MATERIAL = ['youngs_gpa', 'tether_density'];

// The paper's base case, from the solver's table of fields (`fields()`,
// src/inputs.rs) plus PAGE_DEFAULTS: set once by setSolverFields when the
// solver has loaded (before any state is decoded), frozen from then on.
// `method` 'galerkin': converged (docs/model.md §10, the solver's default
// basis); 'plain': the paper's eigenfunction matching with N = `modes`.
// These are filled in place, never reassigned: the single-file dist
// (tools/inline.mjs) binds imports once, not live.
export const DEFAULTS = {};
export const STATE_KEYS = [];
/** The solver's table of fields by name (empty until it has loaded). */
export const FIELDS = Object.create(null);

/**
 * Takes the defaults, units and help of the page's parameters from the
 * solver's table of fields (`[{name, unit, default, help, range, bounds, section, ...}]`,
 * wasm `fields()`, the sea group included) and the material presets from
 * its `materials()` (`[{name, label, youngs, density}]`), before any state
 * is built from them. Throws if the table lacks one of the page's fields or
 * the default material (a solver the page does not match).
 */
export function setSolverFields(fields, materials) {
  if (Object.isFrozen(DEFAULTS)) throw new Error('the solver\'s fields were set already');
  for (const f of fields) FIELDS[f.name] = Object.freeze({ ...f });
  Object.freeze(FIELDS);
  for (const m of materials || []) MATERIALS[m.name] = Object.freeze({ ...m });
  Object.freeze(MATERIALS);
  const d = {};
  for (const k of PAGE_KEYS.filter((key) => !FOLLOW_MATERIAL.includes(key))) {
    if (!has(FIELDS, k)) throw new Error(`the solver has no input field "${k}"`);
    d[k] = has(PAGE_DEFAULTS, k) ? PAGE_DEFAULTS[k] : FIELDS[k].default;
  }
  const mat = MATERIALS[d.material];
  if (!mat) throw new Error(`the solver has no material preset "${d.material}"`);
  d.youngs_gpa = mat.youngs / 1e9;
  d.tether_density = mat.density;
  for (const k of PAGE_KEYS) DEFAULTS[k] = d[k];
  for (const p of SEA_PARAMS) {
    const f = FIELDS[p.key];
    if (!f || f.section !== 'sea') throw new Error(`the solver has no sea field "${p.key}"`);
    DEFAULTS[p.key] = f.default;
    p.unit = f.unit;
    p.help = (f.help || '').replace(/\n/g, ' ');
  }
  Object.freeze(DEFAULTS);
  STATE_KEYS.push(...Object.keys(DEFAULTS));
  Object.freeze(STATE_KEYS);
  for (const p of PARAMS) {
    p.unit = FIELDS[p.key].unit;
    p.help = FIELDS[p.key].help.replace(/\n/g, ' ');
  }
  app.state = { ...DEFAULTS };
}

// View settings kept in the hash beside the parameters: the x axis, the
// selected period, the nonlinear-drag view (views-nonlinear.js): `nl=1`
// open, `nlk` its highest harmonic K (null: the solver's default); `scene`:
// what the scene plays ('regular' wave or 'sea' state), `seed`: the sea
// realisation's seed (an integer in [0, 2^53 - 1], null: none drawn yet).
export const VIEW_DEFAULTS = Object.freeze({ x: 'T', at: 8, nl: 0, nlk: null, scene: 'regular', seed: null });

/** The solver's `inputs` object for a page state. */
export function toInputs(s) {
  const inp = {
    depth: s.depth, draft: s.draft, half_width: s.half_width, mass: s.mass,
    amplitude: s.amplitude, diameter: s.diameter, cd: s.cd, cm: s.cm,
    damping: s.damping, inset: s.inset,
    water_density: s.water_density, gravity: s.gravity,
    period_min: s.period_min, period_max: s.period_max, points: s.points,
  };
  if (s.material === 'custom') {
    inp.material = FIELDS.material.default; // any preset: youngs and tether_density override it
    inp.youngs = typeof s.youngs_gpa === "number" ? s.youngs_gpa * 1e9 : s.youngs_gpa;
    inp.tether_density = s.tether_density;
  } else {
    inp.material = s.material;
  }
  inp.method = s.method || FIELDS.method.default;
  // N is plain matching's truncation; the converged solver's caches ignore
  // it (a modes move under Galerkin solves no fluid problem).
  inp.modes = s.modes;
  return inp;
}

/** State differences from the defaults, as [key, value] pairs. */
export function diff(s) {
  const out = {};
  for (const k of STATE_KEYS) {
    if (s[k] !== DEFAULTS[k]) out[k] = s[k];
  }
  return out;
}

/** `#draft=3&x=kh&pin=...` */
export function encodeHash(state, view, pins) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(diff(state))) q.set(k, String(v));
  if (view.x !== VIEW_DEFAULTS.x) q.set('x', view.x);
  if (view.at !== VIEW_DEFAULTS.at) q.set('at', String(view.at));
  if (view.nl) q.set('nl', '1');
  if (view.nlk != null) q.set('nlk', String(view.nlk));
  if (view.scene === 'sea') q.set('scene', 'sea');
  if (view.seed != null) q.set('seed', String(view.seed));
  for (const p of pins) q.append('pin', JSON.stringify({ label: p.label, ...diff(p.state) }));
  const str = q.toString();
  return str ? '#' + str : '';
}

const STRING_KEYS = ['material', 'method'];

// A number from the URL as the solver will judge it: anything that is not a
// number becomes NaN, which the solver's validation refuses with the
// parameter's name and valid range (never silently the default).
function urlNumber(v) {
  return v.trim() === '' ? NaN : Number(v);
}

/**
 * One pin of a link, `{"label": ..., "<key>": value, ...}` -> {label, state}.
 * Numbers, and text that is a number, become numbers; anything else (other
 * text, objects, arrays, null) is kept as it is, so that the check before
 * any work (client.js) refuses the pin with the parameter's name and valid
 * range. Unknown keys (`__proto__`, `constructor`, ... included) are ignored.
 * Text that is not a JSON object gives a pin with `error` (naming `pin`) and no state.
 */
export function parsePin(text) {
  let o;
  try {
    o = JSON.parse(text);
  } catch {
    o = undefined;
  }
  if (!o || typeof o !== 'object' || Array.isArray(o)) {
    const short = text.length > 24 ? `${text.slice(0, 24)}…` : text;
    const message = `pin: the text "${short}" is not a pin; expected {"label": "…", "<parameter>": <number>, …}`;
    return { label: 'pin', error: { parameter: 'pin', message, range: null } };
  }
  const label = typeof o.label === 'string' || typeof o.label === 'number' ? String(o.label).slice(0, 80) : 'pin';
  const state = { ...DEFAULTS };
  for (const [k, v] of Object.entries(o)) {
    if (k === 'label' || !has(DEFAULTS, k)) continue;
    if (typeof v === 'string' && !STRING_KEYS.includes(k) && v.trim() !== '' && Number.isFinite(Number(v))) state[k] = Number(v);
    else state[k] = v;
  }
  return { label, state };
}

/**
 * `#draft=3&x=kh&pin=...` -> {state, view, pins, notes}. Values are parsed
 * into numbers but not judged here: the solver's validation judges them
 * before any work (client.js). Unknown keys (including `__proto__`,
 * `constructor`, `prototype`) change nothing and are listed in `notes`; at
 * most MAX_URL_PINS pins are kept. A pin that does not parse comes back with
 * `error` and no state.
 */
export function decodeHash(hash) {
  const q = new URLSearchParams(String(hash || '').replace(/^#/, ''));
  const state = { ...DEFAULTS };
  const view = { ...VIEW_DEFAULTS };
  const pins = [];
  const ignored = [];
  let dropped = 0;
  for (const [k, v] of q) {
    if (k === 'x') {
      if (has(XAXES, v)) view.x = v;
      else ignored.push(`x=${v.slice(0, 16)}`);
    } else if (k === 'at') {
      const t = urlNumber(v);
      if (Number.isFinite(t) && t > 0) view.at = t;
      else ignored.push(`at=${v.slice(0, 16)}`);
    } else if (k === 'nl') {
      view.nl = v === '1' ? 1 : 0;
    } else if (k === 'nlk') {
      // Judged by the solver (a bad K is refused with its valid range).
      view.nlk = urlNumber(v);
    } else if (k === 'scene') {
      if (v === 'sea' || v === 'regular') view.scene = v;
      else ignored.push(`scene=${v.slice(0, 16)}`);
    } else if (k === 'seed') {
      const n = urlNumber(v);
      if (Number.isSafeInteger(n) && n >= 0) view.seed = n;
      else ignored.push(`seed=${v.slice(0, 16)} (an integer in [0, 2^53 - 1])`);
    } else if (k === 'pin') {
      if (pins.length >= MAX_URL_PINS) dropped += 1;
      else pins.push(parsePin(v));
    } else if (has(DEFAULTS, k)) {
      state[k] = STRING_KEYS.includes(k) ? v : urlNumber(v);
    } else {
      ignored.push(k.slice(0, 24));
    }
  }
  const notes = [];
  if (dropped) notes.push(`The link has ${pins.length + dropped} pins; the page restores at most ${MAX_URL_PINS} (the first ${MAX_URL_PINS}).`);
  if (ignored.length) notes.push(`Ignored in the link: ${[...new Set(ignored)].slice(0, 6).join(', ')}${ignored.length > 6 ? ', …' : ''} (not a parameter or not valid).`);
  return { state, view, pins, notes };
}

const fmt = (v) => String(+v.toPrecision(6));

// The paper's figure studies: every value of `vary` becomes one pinned curve.
export const PRESETS = [
  { id: 'fig3', title: 'Fig 3: R against N (plain matching)', extra: { mass: 100, method: 'plain' }, vary: 'modes', values: [5, 10, 15, 20, 30, 40], label: (v) => `N = ${v}` },
  { id: 'fig4', title: 'Figs 4-5: half-width b', extra: {}, vary: 'half_width', values: [2, 4, 6, 8], label: (v) => `b = ${fmt(v)} m` },
  { id: 'fig6', title: 'Figs 6-7: draft d', extra: {}, vary: 'draft', values: [1, 2, 4, 6], label: (v) => `d = ${fmt(v)} m` },
  { id: 'fig8', title: 'Figs 8-9: mass M', extra: {}, vary: 'mass', values: [500, 1000, 3000, 5000], label: (v) => `M = ${fmt(v)} kg/m` },
  { id: 'fig10', title: 'Fig 10: depth h', extra: {}, vary: 'depth', values: [10, 15, 20, 25, 30], label: (v) => `h = ${fmt(v)} m` },
  { id: 'fig11', title: 'Figs 11-12: amplitude A', extra: {}, vary: 'amplitude', values: [0.1, 0.25, 0.5], label: (v) => `A = ${fmt(v)} m` },
  // Every preset of the solver's table (materials()), in its order.
  { id: 'fig13', title: 'Figs 13-14: material (h = 30 m)', extra: { depth: 30 }, vary: 'material', get values() { return Object.keys(MATERIALS); }, label: (v) => MATERIALS[v].label },
  { id: 'fig15', title: 'Fig 15: diameter (h = 30 m)', extra: { depth: 30 }, vary: 'diameter', values: [0.0254, 0.0508, 0.0762, 0.1016], label: (v) => `D = ${fmt(v * 100)} cm` },
];

/** The states of a preset's curves, and the state the page shows after it. */
export function presetStates(preset) {
  const base = { ...DEFAULTS, ...preset.extra };
  return {
    current: base,
    curves: preset.values.map((v) => ({ label: preset.label(v), state: { ...base, [preset.vary]: v } })),
  };
}

// ------------------------------------------------------------------ app state
// The one mutable page state shared by the modules (controls, plots, scene,
// views, export): what is shown, the pins, the solver client, the plots.
export const app = {
  state: { ...DEFAULTS },
  view: { ...VIEW_DEFAULTS },
  pins: [], // {label, state, points, color}
  current: null, // last valid result {points, profile, state, inputs, final}
  error: null,
  client: null,
  plots: {},
  plotShape: '',
  work: 0, // outstanding operations
  idleWaiters: [],
  lastHash: '',
  seq: 0, // solveCurrent calls; only the newest result is labelled final
  projector: false,
  listeners: { result: [], period: [], projector: [], state: [], pins: [] },
};

/**
 * Subscribes to 'result' (final curve result {state, inputs, points}), 'period' (T), 'projector' (bool),
 * 'state' (the whole state was replaced: link, reset, preset), 'pins' (the pins changed).
 */
export function on(name, cb) {
  app.listeners[name].push(cb);
}
export function emit(name, ...args) {
  for (const cb of app.listeners[name]) {
    try {
      cb(...args);
    } catch (e) {
      console.error(e);
    }
  }
}

// ------------------------------------------------------------------ debug
// window.tlpDebug: what the browser tests read.
export const debug = {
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
  idle: () => (app.work === 0 && debug.ready ? Promise.resolve() : new Promise((r) => app.idleWaiters.push(r))),
  // The page's own timing hook: nextCurve(test) resolves with the
  // performance.now() at which a curve whose (inputs, final) pass `test`
  // has been drawn (controls.js calls curveDrawn after each redraw).
  drawWaiters: [],
  nextCurve: (test) => new Promise((resolve) => debug.drawWaiters.push({ test, resolve })),
  curveDrawn(inputs, final) {
    const at = performance.now();
    debug.drawWaiters = debug.drawWaiters.filter((w) => {
      if (!w.test(inputs, final)) return true;
      w.resolve(at);
      return false;
    });
  },
};
if (typeof window !== 'undefined') window.tlpDebug = debug;

/** Writes the state, view and pins into the URL hash (no history entry). */
export function writeHash() {
  const h = encodeHash(app.state, app.view, app.pins);
  if (h === app.lastHash) return;
  app.lastHash = h;
  history.replaceState(null, '', h || location.pathname + location.search);
}

/** Outstanding-work counting: tlpDebug.idle() resolves when it drops to zero. */
export function begin() {
  app.work += 1;
  debug.isIdle = false;
}
export function end() {
  app.work -= 1;
  if (app.work === 0) {
    writeHash();
    debug.isIdle = true;
    const w = app.idleWaiters;
    app.idleWaiters = [];
    w.forEach((r) => r());
  }
}

export const $ = (sel) => document.querySelector(sel);
