// Solver client: Web Workers owning TlpSolvers (two on a 2-core machine,
// cores - 1 on larger ones, at most four; `?workers=K` overrides), each solving
// a contiguous part of the period list with its own fluid cache; the parts
// are merged, so the page sees one curve. Or one solver on the main thread
// (`?direct`). Periods are solved independently (the split changes no
// number) except in a Galerkin part of 100 periods or more, which the solver
// interpolates in frequency over its own range: there the split moves the
// numbers within the fit's 1e-8 (README, "Speed"). Interactive requests are coalesced: while one is
// being solved only the newest waiting one is kept, so intermediate slider
// positions may be skipped but the final one never is. Queued
// (non-coalesced) requests, e.g. the curves of a preset, all run in order.
import init, { TlpSolver, validate_inputs, defaults, fields, materials } from './pkg/tlp_surge.js';
import { compute, checkInputs, nearestIndex } from './engine.js';
import { MAX_PERIODS } from './state.js';

// Every request with `inputs` first passes the solver's own check
// (engine.js checkInputs: wasm `validate_inputs`, no fluid solve), in worker
// 0 (or on this thread with ?direct), which also returns the period list,
// at most MAX_PERIODS long; only then is it split and sent. So no list is
// ever built here from an unchecked `points`, and a refused request starts
// no work. The main thread loads no wasm in worker mode.

/**
 * Splits a curve request into one per worker (contiguous halves of the
 * periods, the profile asked of the part that holds the nearest period), or
 * returns null when the request is better sent whole (invalid ranges keep
 * their own error messages).
 */
function split(req, parts, periods) {
  if (parts < 2 || !periods || periods.length < 2 * parts) return null;
  const size = Math.ceil(periods.length / parts);
  const near = req.profile ? nearestIndex(periods, req.profile.at) : 0;
  const out = [];
  for (let k = 0; k < parts; k++) {
    const part = periods.slice(k * size, (k + 1) * size);
    if (!part.length) break;
    const inputs = { ...req.inputs, periods: part };
    delete inputs.period_min;
    delete inputs.period_max;
    delete inputs.points;
    const holds = near >= k * size && near < (k + 1) * size;
    out.push({ ...req, inputs, profile: req.profile && holds ? req.profile : null, part: k });
  }
  return out;
}

/**
 * A field request goes whole to the one worker whose part of the curve's
 * periods holds `period`, with that part as its period list, so the worker's
 * cached fluid solution of the curve is reused. Returns {piece, worker}.
 */
function routeField(req, parts, periods) {
  if (parts < 2 || !periods || periods.length < 2 * parts) return { piece: { ...req, part: 0 }, worker: 0 };
  const size = Math.ceil(periods.length / parts);
  const near = nearestIndex(periods, req.period);
  const k = Math.floor(near / size);
  const inputs = { ...req.inputs, periods: periods.slice(k * size, (k + 1) * size) };
  delete inputs.period_min;
  delete inputs.period_max;
  delete inputs.points;
  return { piece: { ...req, inputs, part: 0 }, worker: k };
}

/** Merges the per-worker results of one split request. */
function merge(id, results, counters) {
  const fluid_solves = counters.reduce((a, b) => a + b, 0);
  const bad = results.find((r) => !r.ok);
  if (bad) return { ...bad, id, fluid_solves };
  const withProfile = results.find((r) => r.profile || r.profileError);
  return {
    id, ok: true, points: results.flatMap((r) => r.points),
    profile: withProfile ? withProfile.profile : null, profileError: withProfile ? withProfile.profileError : null,
    fluid_solves, ms: Math.max(...results.map((r) => r.ms)),
  };
}

const DIST = globalThis.__TLP_DIST || null;

export class SolverClient {
  constructor(mode) {
    this.mode = mode;
    this.queue = [];
    this.pending = null;
    this.inflight = null;
    this.nextId = 1;
    this.fluid_solves = 0;
    this.skipped = 0;
    // The solver's default inputs (wasm `defaults()`), e.g. its basis size,
    // and its table of input fields (wasm `fields()`: name, unit, range,
    // bounds, default, help), from which the page builds its defaults and
    // units (state.js setSolverFields), and its material presets (wasm
    // `materials()`: name, label, youngs, density). In worker mode the
    // workers send them with 'ready' (the main thread loads no wasm).
    this.defaults = null;
    this.fields = null;
    this.materials = null;
  }

  /**
   * Workers for this machine: 2, or cores - 1 on more than 3 cores (at most
   * 4). Measured on 2 cores: two workers halve the solve time and cause no
   * main-thread task over 50 ms while a slider is dragged (bench.html).
   */
  static defaultWorkers() {
    return Math.max(2, Math.min(4, (navigator.hardwareConcurrency || 2) - 1));
  }

  static async create(mode, { workers } = {}) {
    const c = new SolverClient(mode);
    if (mode === 'direct') {
      await init(DIST ? { module_or_path: DIST.wasm() } : undefined);
      c.solvers = { main: new TlpSolver(), preview: new TlpSolver(), convergence: new TlpSolver(), sea: new TlpSolver(), seaPins: new TlpSolver(), validate: validate_inputs, fields: fields() };
      c.defaults = defaults();
      c.fields = c.solvers.fields;
      c.materials = materials();
      c.send = (req) => {
        const chk = req.inputs ? checkInputs(req.inputs, validate_inputs, MAX_PERIODS, c.solvers.fields) : { ok: true };
        if (!chk.ok) return c.refuse(req, chk.error);
        return setTimeout(() => c.receive(compute(c.solvers, req)), 0);
      };
    } else {
      const url = DIST ? DIST.workerUrl() : new URL('./worker.js', import.meta.url);
      const count = Math.max(1, Math.min(4, Math.floor(workers || SolverClient.defaultWorkers())));
      c.workers = [];
      c.counters = new Array(count).fill(0);
      for (let k = 0; k < count; k++) {
        const w = new Worker(url, DIST ? undefined : { type: 'module' });
        await new Promise((resolve, reject) => {
          w.onmessage = (ev) => {
            if (ev.data.type === 'ready') {
              c.defaults = ev.data.defaults;
              c.fields = ev.data.fields;
              c.materials = ev.data.materials;
              resolve();
            }
            else if (ev.data.type === 'failed') reject(new Error(ev.data.message));
          };
          w.onerror = (ev) => reject(new Error(ev.message || 'worker failed to start'));
          w.postMessage({ type: 'init', wasm: DIST ? DIST.wasm() : null });
        });
        w.onmessage = (ev) => c.receivePart(k, ev.data.result);
        c.workers.push(w);
      }
      c.worker = c.workers[0];
      c.parts = null;
      // First the check (worker 0, which is idle: one request is in flight
      // at a time), then the work, split by the checked period list.
      c.send = (req) => {
        if (!req.inputs) return c.dispatch(req, null);
        c.checking = req;
        c.workers[0].postMessage({ kind: 'validate', id: req.id, part: 'check', inputs: req.inputs, max: MAX_PERIODS });
        return undefined;
      };
      c.dispatch = (req, periods) => {
        if (req.kind === 'field') {
          const { piece, worker } = routeField(req, c.workers.length, periods);
          c.parts = { id: req.id, results: [null], left: 1 };
          c.workers[worker].postMessage(piece);
          return;
        }
        // A hydro request is split exactly like the curve of the same inputs,
        // so each worker finds its part of the periods in its fluid cache.
        const whole = [{ ...req, part: 0 }];
        const pieces = ['curve', 'hydro'].includes(req.kind || 'curve') ? split(req, c.workers.length, periods) || whole : whole;
        c.parts = { id: req.id, results: new Array(pieces.length), left: pieces.length };
        pieces.forEach((piece) => c.workers[piece.part].postMessage(piece));
      };
    }
    return c;
  }

  /** The check's answer for the request in flight: refuse it, or send the work. */
  checked(result) {
    const req = this.checking;
    if (!req || result.id !== req.id) return;
    this.checking = null;
    if (!result.ok) this.receive({ id: req.id, ok: false, error: result.error, fluid_solves: this.fluid_solves });
    else this.dispatch(req, result.periods);
  }

  /** Answers a request the check refused, in turn (no work was started). */
  refuse(req, error) {
    setTimeout(() => this.receive({ id: req.id, part: req.part, ok: false, error, fluid_solves: this.fluid_solves }), 0);
  }

  get busy() {
    return !!(this.inflight || this.pending || this.queue.length);
  }

  /** Resolves with the result, or with {superseded: true} if skipped. */
  request(req, { coalesce = false } = {}) {
    return new Promise((resolve) => {
      const item = { req: { ...req, id: this.nextId++ }, resolve };
      if (coalesce) {
        if (this.pending) {
          this.skipped += 1;
          this.pending.resolve({ superseded: true });
        }
        this.pending = item;
      } else {
        this.queue.push(item);
      }
      this.pump();
    });
  }

  pump() {
    if (this.inflight) return;
    let item = null;
    if (this.pending) {
      item = this.pending;
      this.pending = null;
    } else if (this.queue.length) {
      item = this.queue.shift();
    }
    if (!item) return;
    this.inflight = item;
    this.send(item.req);
  }

  /** One worker's part of the request in flight. */
  receivePart(k, result) {
    if (result.part === 'check') return this.checked(result);
    if (typeof result.fluid_solves === 'number') this.counters[k] = result.fluid_solves;
    const p = this.parts;
    if (!p || result.id !== p.id) return;
    p.results[result.part ?? k] = result;
    p.left -= 1;
    if (p.left > 0) return;
    this.parts = null;
    this.receive(p.results.length === 1 ? { ...p.results[0], fluid_solves: this.counters.reduce((a, b) => a + b, 0) } : merge(p.id, p.results, this.counters));
  }

  receive(result) {
    const item = this.inflight;
    this.inflight = null;
    if (typeof result.fluid_solves === 'number') this.fluid_solves = result.fluid_solves;
    if (item) item.resolve(result);
    this.pump();
  }
}
