// The worker side: the one solver-set factory and the one way a request is
// run, shared by the Web Workers (worker.js) and the main-thread path
// (`?direct`, client.js). The solvers are the wasm TlpWorker's (its lanes:
// main, preview, profile, convergence, sea, sea pins; src/bindings/worker.rs),
// which validates each request once, as part of its work, and reports which
// caches it hit; nothing is checked or keyed here.
import init, { TlpWorker, defaults, fields, materials, validations } from './pkg/tlp_surge.js';
import { errorOf } from './page-helpers.js';

/**
 * Loads the wasm (`wasm`: a module, bytes or URL, or undefined for the
 * default path) and returns the solver set {worker, defaults, fields,
 * materials}: the solver's defaults, its table of input fields and its
 * material presets, which the page builds its controls from.
 */
export async function createSolverSet(wasm) {
  await init(wasm ? { module_or_path: wasm } : undefined);
  return { worker: new TlpWorker(), defaults: defaults(), fields: fields(), materials: materials() };
}

/**
 * Runs request `req` ({id, part, kind, ...}) on `set`, handing each stage's
 * result to `post` as it is ready: {id, part, ok, stage, more, ...,
 * fluid_solves, validations, ms}, or {id, part, ok: false, error, more:
 * false}. `between(fn)` runs the next stage (default: at once); the direct
 * path passes a setTimeout so the page draws a stage before the next one.
 */
export function runRequest(set, req, post, between = (fn) => fn()) {
  const t0 = performance.now();
  const tag = (out) => ({ ...out, id: req.id, part: req.part, ok: true, more: set.worker.more, fluid_solves: set.worker.fluid_solves, validations: validations(), ms: performance.now() - t0 });
  const fail = (e) => post({ id: req.id, part: req.part, ok: false, more: false, error: errorOf(e), fluid_solves: set.worker.fluid_solves, validations: validations(), ms: performance.now() - t0 });
  let first;
  try {
    first = tag(set.worker.run(req));
  } catch (e) {
    fail(e);
    return;
  }
  post(first);
  const step = () => {
    let out;
    try {
      out = tag(set.worker.next());
    } catch (e) {
      fail(e);
      return;
    }
    post(out);
    if (out.more) between(step);
  };
  if (first.more) between(step);
}
