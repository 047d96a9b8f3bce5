// Web Worker owning one TlpSolver (and its fluid cache).
import init, { TlpSolver } from './pkg/tlp_surge.js';
import { compute } from './engine.js';

let solvers = null;

self.onmessage = async (ev) => {
  const msg = ev.data;
  if (msg.type === 'init') {
    try {
      await init(msg.wasm ? { module_or_path: msg.wasm } : undefined);
      solvers = { main: new TlpSolver(), preview: new TlpSolver() };
      self.postMessage({ type: 'ready' });
    } catch (e) {
      self.postMessage({ type: 'failed', message: String((e && e.message) || e) });
    }
    return;
  }
  self.postMessage({ type: 'result', result: compute(solvers, msg) });
};
