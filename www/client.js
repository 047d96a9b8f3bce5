// Solver client: Web Workers each owning one solver set (work.js; two on a
// 2-core machine, cores - 1 on larger ones, at most four; `?workers=K`
// overrides), or one set on the main thread (`?direct`). A curve (or hydro)
// request goes to every worker at once as part k of K: the solver validates
// it there, as part of the work, takes its share of the period list
// (src/bindings/worker.rs `share`: interleaved for plain matching, so each
// part costs the same; contiguous for Galerkin, whose parts interpolate in
// frequency over their own range and move the numbers within the fit's
// 1e-8) and answers with its points and their indices in the whole list;
// the parts are merged here, so the page sees one curve. A `nonlinear`
// request (the exact-drag view's lane) is shared the same way, interleaved,
// each part solving the Lorentz curve over the whole list. A field or profile
// request goes to the worker whose part holds its period (its cached
// solution, the curve's own Rd).
// No check, no period list and no cache key in JS: a refused request comes
// back as the work's own error, naming the parameter and its range.
//
// Stages: a converged curve whose fluid problem is new comes in two stages
// as the workers post them (a quick preview, then the curve);
// `onStage(result)` sees each merged stage at once, the request resolves
// with the last one. Requests go through the page's one queue (queue.js):
// interactive ones are coalesced, the views' wait until the curves rest.
import { createSolverSet, runRequest } from './work.js';
import { errorOf } from './page-helpers.js';
import { RequestQueue } from './queue.js';
import { MAX_PERIODS } from './state.js';

const DIST = globalThis.__TLP_DIST || null;
const SPLIT = new Set(['curve', 'hydro', 'nonlinear']);
// The views' requests wait until no curve has been asked for this long
// (queue.js `background`): the curves come first.
export const VIEWS_REST_MS = 150;

/** The worker count the page's URL asks for (`?workers=K`), else undefined (the default: the cores but one). */
export function urlWorkerCount() {
  return Number(new URLSearchParams(globalThis.location ? location.search : '').get('workers')) || undefined;
}

/** A part's answers so far (one per stage) for the request in flight. */
function mergedPoints(parts, stage) {
  const out = [];
  for (const p of parts) {
    const r = p.st[stage];
    r.points.forEach((pt, j) => { out[r.indices[j]] = pt; });
  }
  return out.filter((pt) => pt !== undefined);
}

export class SolverClient {
  constructor(mode) {
    this.mode = mode;
    this.nextId = 1;
    this.queue = new RequestQueue((req, hooks) => this.solve(req, hooks), { restMs: VIEWS_REST_MS });
    // By kind, the worker-side times (ms from the start) of the stages of the last request done.
    this.lastStages = {};
    // The solver's default inputs, table of input fields and material
    // presets (wasm `defaults()`, `fields()`, `materials()`), from which the
    // page builds its controls (state.js setSolverFields).
    this.defaults = null;
    this.fields = null;
    this.materials = null;
    this.counters = [0];
    this.validationCounts = [0];
    this.messages = 0;
    this.current = null;
    // Per worker: the periods its part of the last curve holds (field routing).
    this.held = [];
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
      const set = await createSolverSet(DIST ? DIST.wasm() : undefined);
      Object.assign(c, { defaults: set.defaults, fields: set.fields, materials: set.materials });
      c.post = (k, msg) => runRequest(set, msg, (r) => c.onResult(0, r), (fn) => setTimeout(fn, 0));
      c.count = 1;
      return c;
    }
    const url = DIST ? DIST.workerUrl() : new URL('./worker.js', import.meta.url);
    c.count = Math.max(1, Math.min(4, Math.floor(workers || SolverClient.defaultWorkers())));
    c.workers = [];
    c.counters = new Array(c.count).fill(0);
    c.validationCounts = new Array(c.count).fill(0);
    for (let k = 0; k < c.count; k++) {
      const w = new Worker(url, DIST ? undefined : { type: 'module' });
      await new Promise((resolve, reject) => {
        w.onmessage = (ev) => {
          if (ev.data.type === 'ready') {
            Object.assign(c, { defaults: ev.data.defaults, fields: ev.data.fields, materials: ev.data.materials });
            resolve();
          } else if (ev.data.type === 'failed') reject(new Error(ev.data.message));
        };
        w.onerror = (ev) => reject(new Error(ev.message || 'worker failed to start'));
        w.postMessage({ type: 'init', wasm: DIST ? DIST.wasm() : null });
      });
      w.onmessage = (ev) => c.onResult(k, ev.data.result);
      c.workers.push(w);
    }
    c.post = (k, msg) => c.workers[k].postMessage(msg);
    return c;
  }

  /** Fluid problems the workers' main solvers have solved. */
  get fluid_solves() {
    return this.counters.reduce((a, b) => a + b, 0);
  }

  /** Validations of input objects in the solvers so far (one per message). */
  get validations() {
    return this.validationCounts.reduce((a, b) => a + b, 0);
  }

  get busy() {
    return this.queue.busy;
  }

  /** Whether a curve (not a view's request) is in flight or waiting. */
  get curvesBusy() {
    return this.queue.foregroundBusy;
  }

  get skipped() {
    return this.queue.skipped;
  }

  /**
   * Resolves with the result, or with {superseded: true} if skipped;
   * `coalesce`: an interactive request (only the newest waits); `onStage`:
   * sees each merged stage (preview, curve) before the request resolves;
   * `background`: a view's request, started once the curves have rested.
   */
  request(req, { coalesce = false, onStage, background = false } = {}) {
    return this.queue.request({ ...req, id: this.nextId++ }, { coalesce, onStage, background });
  }

  /** The worker whose part of the last curve holds `period` (else 0). */
  holderOf(period) {
    const k = this.held.findIndex((set) => set && set.has(period));
    return k < 0 ? 0 : k;
  }

  /** Sends `req` to its workers; resolves when every part is done. */
  solve(req, hooks = {}) {
    const kind = req.kind || 'curve';
    const K = this.count;
    const base = { ...req, max_periods: MAX_PERIODS };
    let targets;
    if (SPLIT.has(kind) && K > 1) targets = [...Array(K).keys()].map((k) => [k, { ...base, part: k, parts: K }]);
    else if ((kind === 'field' || kind === 'profile') && K > 1) {
      const k = this.holderOf(req.period);
      targets = [[k, { ...base, part: k, parts: K }]];
    } else targets = [[0, { ...base, part: 0, parts: 1 }]];
    return new Promise((resolve) => {
      this.current = { stages: {}, id: req.id, kind, hooks, resolve, t0: performance.now(), parts: targets.map(([k]) => ({ worker: k, finished: false, st: {} })), emitted: {} };
      for (const [k, msg] of targets) {
        this.messages += 1;
        this.post(k, msg);
      }
    });
  }

  /** One worker's answer to one stage of the request in flight. */
  onResult(k, r) {
    if (typeof r.fluid_solves === 'number') this.counters[k] = r.fluid_solves;
    if (typeof r.validations === 'number') this.validationCounts[k] = r.validations;
    const cur = this.current;
    if (!cur || r.id !== cur.id) return;
    const part = cur.parts.find((p) => p.worker === k);
    if (!part) return;
    if (r.stage) cur.stages[r.stage] = Math.max(cur.stages[r.stage] || 0, r.ms);
    if (!r.ok) part.error = r;
    else part.st[r.stage] = r;
    if (!r.more) part.finished = true;
    this.emitStages(cur);
    if (cur.parts.every((p) => p.finished)) {
      this.current = null;
      this.lastStages[cur.kind] = cur.stages;
      cur.resolve(this.finish(cur));
    }
  }

  /** Hands the merged preview and curve stages to onStage as soon as every part has one. */
  emitStages(cur) {
    if (!cur.hooks.onStage || cur.parts.some((p) => p.error)) return;
    for (const stage of ['preview', 'curve']) {
      if (cur.emitted[stage] || !cur.parts.every((p) => p.st[stage])) continue;
      cur.emitted[stage] = true;
      cur.hooks.onStage(this.merge(cur, stage));
    }
  }

  /** The merged result of `stage` of every part. */
  merge(cur, stage) {
    const parts = cur.parts;
    const rs = parts.map((p) => p.st[stage]);
    const cache = {
      fluid: rs.some((r) => r.cache && r.cache.fluid === 'miss') ? 'miss' : 'hit',
      fluid_solves: rs.reduce((a, r) => a + ((r.cache && r.cache.fluid_solves) || 0), 0),
      sea_table: rs[0].cache ? rs[0].cache.sea_table : undefined,
    };
    const out = { ...rs[0], id: cur.id, ok: true, stage, cache, fluid_solves: this.fluid_solves, ms: performance.now() - cur.t0 };
    if (rs[0].points && rs[0].indices) out.points = mergedPoints(parts, stage);
    delete out.indices;
    delete out.part;
    if (stage === 'curve') {
      this.held = [];
      parts.forEach((p) => { this.held[p.worker] = new Set(p.st.curve.points.map((pt) => pt.period)); });
    }
    return out;
  }

  /** The request's final result: the first error, else its last stage. */
  finish(cur) {
    const bad = cur.parts.find((p) => p.error);
    if (bad) return { ...bad.error, id: cur.id, fluid_solves: this.fluid_solves };
    const st = cur.parts[0].st;
    const stage = st.curve ? 'curve' : st.done ? 'done' : 'preview';
    if (!cur.parts.every((p) => p.st[stage])) return { id: cur.id, ok: false, error: { message: 'a worker gave no result', parameter: null, range: null }, fluid_solves: this.fluid_solves };
    const out = this.merge(cur, stage);
    if (cur.kind === 'profile') {
      out.profile = out.profile || null;
      out.profileError = out.profile_error ? { ...errorOf(out.profile_error), period: out.profile_error.period } : null;
    }
    return out;
  }
}
