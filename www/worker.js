// Web Worker owning the TlpSolvers (each with its own fluid cache): main,
// preview, convergence (the convergence view's N = 1..60 sweeps, kept
// apart so that they never evict the curve's cached fluid solutions) and
// sea (the sea-state view's; its fluid solves are not the curve's).
import init, { TlpSolver, validate_inputs, defaults, fields, materials } from './pkg/tlp_surge.js';
import { compute } from './engine.js';

let solvers = null;

self.onmessage = async (ev) => {
  const msg = ev.data;
  if (msg.type === 'init') {
    try {
      await init(msg.wasm ? { module_or_path: msg.wasm } : undefined);
      solvers = { main: new TlpSolver(), preview: new TlpSolver(), convergence: new TlpSolver(), sea: new TlpSolver(), seaPins: new TlpSolver(), validate: validate_inputs, fields: fields() };
      self.postMessage({ type: 'ready', defaults: defaults(), fields: solvers.fields, materials: materials() });
    } catch (e) {
      self.postMessage({ type: 'failed', message: String((e && e.message) || e) });
    }
    return;
  }
  self.postMessage({ type: 'result', result: compute(solvers, msg) });
};
