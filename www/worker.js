// Web Worker owning one solver set (work.js: the wasm TlpWorker and its
// lanes, each with its own caches). Messages in: {type: 'init', wasm?},
// then requests {id, part, kind, ...}; out: {type: 'ready', defaults,
// fields, materials} or {type: 'failed', message}, then one
// {type: 'result', result} per stage of each request.
import { createSolverSet, runRequest } from './work.js';

let set = null;

self.onmessage = async (ev) => {
  const msg = ev.data;
  if (msg.type === 'init') {
    try {
      set = await createSolverSet(msg.wasm);
      self.postMessage({ type: 'ready', defaults: set.defaults, fields: set.fields, materials: set.materials });
    } catch (e) {
      self.postMessage({ type: 'failed', message: String((e && e.message) || e) });
    }
    return;
  }
  runRequest(set, msg, (result) => self.postMessage({ type: 'result', result }));
};
