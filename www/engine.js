// The solver side shared by the worker and the direct (main-thread) path:
// one request in, one plain result out, errors turned into data.

/**
 * An error as data: the solver's Errors carry the field name in `parameter`
 * and, for a field of its table, the valid range in words in `range`.
 */
export function errorOf(e) {
  return { message: (e && e.message) || String(e), parameter: (e && e.parameter) || null, range: (e && e.range) || null };
}

/**
 * What the page shows of an error's `range` (the solver's table's valid
 * range in words): `{note, title}`; `note` (" Valid range of x: …") only when
 * the message does not state a valid range or values itself, `title` (the
 * tooltip) always when the error has a range.
 */
export function rangeText(err) {
  if (!err || !err.range) return { note: '', title: err ? err.message : '' };
  const line = `Valid ${/^[a-z]/i.test(err.range) && !/^whole/.test(err.range) ? 'values' : 'range'} of ${err.parameter}: ${err.range}`;
  const stated = /valid (range|values?)/i.test(err.message || '');
  return { note: stated ? '' : ` ${line}.`, title: `${err.message}\n${line}` };
}

/** Index of the value of `values` nearest `t` (the first of equals), -1 if none. */
export function nearestIndex(values, t) {
  let best = -1;
  values.forEach((v, i) => { if (best < 0 || Math.abs(v - t) < Math.abs(values[best] - t)) best = i; });
  return best;
}

/** The point of `points` whose `period` is nearest `t` (a grid period), or null. */
export function nearestPoint(points, t) {
  const i = nearestIndex(points.map((p) => p.period), t);
  return i < 0 ? null : points[i];
}

/**
 * solvers: {main, preview, convergence, sea} TlpSolvers, each with its own fluid
 * cache (the preview one serves the quick plain-N drafts shown while a
 * converged curve is computed, the convergence one the N = 1..60 sweeps of
 * the convergence view, the sea one the sea-state view's, so none evicts
 * another's cache or adds to the main one's fluid solves), and `validate`
 * (the wasm `validate_inputs`) and `fields` (the wasm `fields()` table).
 * req: {id, kind, ...}: dispatched on `kind` through HANDLERS.
 * -> {id, ok, ..., fluid_solves, ms} or {id, ok: false, error, fluid_solves}
 * fluid_solves always counts the main solver's fluid solves.
 */
export function compute(solvers, req) {
  const t0 = performance.now();
  const handler = HANDLERS[req.kind || 'curve'];
  try {
    if (!handler) throw Object.assign(new Error(`kind: unknown request kind "${req.kind}"`), { parameter: 'kind' });
    const out = handler(solvers, req);
    noteCache(solvers, req, true);
    return { id: req.id, part: req.part, ok: true, ...out, fluid_solves: solvers.main.fluid_solves, ms: performance.now() - t0 };
  } catch (e) {
    noteCache(solvers, req, false);
    return { id: req.id, part: req.part, ok: false, error: errorOf(e), fluid_solves: solvers.main.fluid_solves, ms: performance.now() - t0 };
  }
}

/**
 * 'curve': {solver?: 'main'|'preview', inputs, profile?: {at, npoints}}
 * -> {points, profile, profileError}
 */
function curve(solvers, req) {
  const solver = req.solver === 'preview' ? solvers.preview : solvers.main;
  const c = solver.curve(req.inputs);
  let profile = null;
  let profileError = null;
  if (req.profile && c.points.length) {
    // The grid period nearest the requested one: no extra fluid solve.
    const best = nearestPoint(c.points, req.profile.at);
    try {
      profile = solver.profile(req.inputs, best.period, req.profile.npoints || 101);
    } catch (e) {
      profileError = errorOf(e);
      profileError.period = best.period;
    }
  }
  return { points: c.points, profile, profileError };
}

/**
 * 'field': {inputs, period, request?: {x?, z?}} -> {field} (contracts.md §1),
 * from the main solver, so a grid period of the last curve (the same
 * `inputs`, hence the same period list) reuses its cached fluid solution.
 */
function field(solvers, req) {
  return { field: solvers.main.field(req.inputs, req.period, req.request) };
}

const has = (o, k) => Object.prototype.hasOwnProperty.call(o, k);

/** How a value that is not a number is named in a message. */
export function describe(v) {
  if (v === null) return 'null';
  if (v === undefined) return 'missing';
  if (Array.isArray(v)) return 'an array';
  if (typeof v === 'object') return 'an object';
  if (typeof v === 'string') return `the text "${v.length > 24 ? v.slice(0, 24) + '…' : v}"`;
  return String(v);
}

// ------------------------------------------------------------------ the check before any work
// Every request's `inputs` (from the URL, a number box, a slider, a pin)
// passes the solver's own validation (wasm `validate_inputs`, no fluid
// solve) before the client splits or sends it; it also returns the period
// list, at most `max` long (the page's cap), so no list is ever built from
// an unchecked `points`. Values of the wrong type (text or objects from a
// pin) are refused with the parameter's name and the valid range from the
// solver's table of fields (wasm `fields()`: each field's JSON `kind` and
// its `range` in words), not with serde's "invalid type".

/** "; valid range is …" (or "; valid values are …") of the field `key`, from the solver's table. */
function rangeOf(spec) {
  if (!spec || !spec.range) return '';
  return spec.kind === 'text' ? `; valid values are ${spec.range}` : `; valid range is ${spec.range}`;
}

const refused = (parameter, message, spec) => ({ ok: false, error: { parameter, message, range: (spec && spec.range) || null } });

/**
 * {ok: true, periods} or {ok: false, error: {parameter, message}};
 * `validate` is the wasm validate_inputs, `fields` the wasm fields() table.
 */
export function checkInputs(inputs, validate, max, fields) {
  if (!inputs || typeof inputs !== 'object' || Array.isArray(inputs)) return refused('inputs', 'inputs: expected an object of named parameters');
  if (has(inputs, 'pin')) return refused('pin', `pin: ${describe(inputs.pin)} is not a pin; expected {"label": "…", "<parameter>": <number>, …}`);
  for (const [k, v] of Object.entries(inputs)) {
    const spec = fields.find((f) => f.name === k);
    if (!spec) continue; // the solver names an unknown field itself
    // An optional number (youngs, tether_density) may be absent.
    if (spec.kind === 'optional_number' && v === undefined) continue;
    if ((spec.kind === 'number' || spec.kind === 'optional_number') && typeof v !== 'number') return refused(k, `${k}: ${describe(v)} is not a number${rangeOf(spec)}`, spec);
    if (spec.kind === 'text' && typeof v !== 'string') return refused(k, `${k}: ${describe(v)} is not a name${rangeOf(spec)}`, spec);
    if (k === 'periods') {
      if (!Array.isArray(v)) return refused(k, `periods: ${describe(v)} is not a list of periods; valid range is 1 to ${max} periods`, spec);
      if (v.length > max) return refused(k, `periods: ${v.length} periods exceed the page's cap of ${max} per request; valid range is 1 to ${max} periods`, spec);
      const bad = v.find((t) => typeof t !== 'number');
      if (bad !== undefined) return refused(k, `periods: ${describe(bad)} is not a number${rangeOf(spec)}`, spec);
    }
  }
  try {
    return { ok: true, periods: validate(inputs, max).periods };
  } catch (e) {
    return { ok: false, error: errorOf(e) };
  }
}

// ------------------------------------------------------------------ views (helper B)
// The fluid problem's inputs (what the main solver's cache is keyed on):
// geometry, modes, method, basis and the period list.
export function fluidKey(inp) {
  const periods = Array.isArray(inp.periods) ? inp.periods : [inp.period_min, inp.period_max, inp.points];
  return JSON.stringify([inp.depth, inp.draft, inp.half_width, inp.gravity, inp.modes, inp.method, inp.basis, periods]);
}

/**
 * 'hydro': {inputs} -> {points} (the fields of `tlp hydro`) from the main
 * solver, only when its cache holds this geometry and period list (the
 * last main curve had these inputs): no fluid solve, nothing evicted.
 * Otherwise the error names `stale`: a newer curve has replaced the cache
 * and the page asks again when its result arrives.
 */
function hydro(solvers, req) {
  if (solvers.mainKey !== fluidKey(req.inputs)) {
    throw Object.assign(new Error('stale: the solver now holds another geometry; a newer curve is on its way'), { parameter: 'stale' });
  }
  return { points: solvers.main.hydro(req.inputs).points };
}

/**
 * 'convergence': {inputs, periods, modes: [N...], converged?: bool} ->
 * {rows: [{modes, reflection[], response[], status[]}], converged?: {...}}:
 * plain matching with each N at `periods`, on the convergence solver (its
 * own fluid cache, so the main cache is never evicted); `converged` adds
 * the Galerkin values at the same periods.
 */
function convergence(solvers, req) {
  const solver = solvers.convergence || solvers.preview;
  const base = { ...req.inputs, periods: req.periods };
  delete base.period_min;
  delete base.period_max;
  delete base.points;
  const pick = (pts) => ({
    reflection: pts.map((p) => p.reflection),
    response: pts.map((p) => p.response),
    status: pts.map((p) => p.status),
  });
  const rows = req.modes.map((n) => ({ modes: n, ...pick(solver.curve({ ...base, method: 'plain', modes: n }).points) }));
  const converged = req.converged ? pick(solver.curve({ ...base, method: 'galerkin' }).points) : null;
  return { rows, converged };
}

/** 'validate': {inputs, max} -> {periods} (contracts.md §2 and checkInputs), or the named error. */
function validate(solvers, req) {
  const chk = checkInputs(req.inputs, solvers.validate, req.max, solvers.fields);
  if (!chk.ok) throw Object.assign(new Error(chk.error.message), { parameter: chk.error.parameter, range: chk.error.range });
  return { periods: chk.periods };
}

// ------------------------------------------------------------------ sea state (sea.js)
/** The sea group of the solver's table (`fields()` rows with section "sea"). */
const seaSpecs = (fields) => (fields || []).filter((f) => f.section === 'sea');

/**
 * The sea object's own check before any work: an object of numbers named
 * by the solver's sea group (hs, tp, gamma, duration). A value that is not
 * a number (text from a pin) is refused with its name and its valid range
 * from the solver's table. The solver judges the numbers (NaN included)
 * itself.
 */
export function checkSea(sea, fields) {
  const specs = seaSpecs(fields);
  const names = specs.map((f) => f.name);
  if (!sea || typeof sea !== 'object' || Array.isArray(sea)) return refused('sea', `sea: ${describe(sea)} is not a sea state; expected {${names.join(', ')}}`);
  for (const [k, v] of Object.entries(sea)) {
    const spec = specs.find((f) => f.name === k);
    if (!spec) return refused('sea', `sea: unknown field \`${k}\`, expected one of ${names.join(', ')}`);
    if (k === 'duration' && v === undefined) continue;
    if (typeof v !== 'number') return refused(k, `${k}: ${describe(v)} is not a number${rangeOf(spec)}`, spec);
  }
  return { ok: true };
}

/**
 * 'sea': {inputs, sea: {hs, tp, gamma, duration?}, periods: number[]} ->
 * {sea} (the solver's `sea`, contracts.md §1: statistics with and without
 * drag, β, spectrum, transfer at `periods`, and that solver's own
 * `fluid_solves`), from the workers' `sea` TlpSolver (its own caches, so
 * the curve's main solver and its counter are untouched), or with
 * `solver: 'pins'` from `seaPins` (the pins' geometries never evict the
 * current one's fluid table).
 */
function seaState(solvers, req) {
  const solver = (req.solver === 'pins' ? solvers.seaPins : solvers.sea) || solvers.main;
  const chk = checkSea(req.sea, solvers.fields);
  if (!chk.ok) throw Object.assign(new Error(chk.error.message), { parameter: chk.error.parameter, range: chk.error.range });
  return { sea: solver.sea(req.inputs, req.sea, req.periods || []) };
}

export const HANDLERS = { curve, field, hydro, convergence, validate, sea: seaState };

// The main solver's cache after a request: a main-solver curve (or hydro,
// on a cache hit) leaves it holding that request's fluid problem.
export function noteCache(solvers, req, ok) {
  const kind = req.kind || 'curve';
  if (kind === 'curve' && req.solver !== 'preview') solvers.mainKey = ok ? fluidKey(req.inputs) : null;
  // A field at a period of its list goes through the same cache (profile-like);
  // any other field solves its one period apart and leaves the cache alone.
  if (kind === 'field' && ok) {
    const inList = Array.isArray(req.inputs.periods) && req.inputs.periods.includes(req.period);
    if (inList) solvers.mainKey = fluidKey(req.inputs);
  }
}
