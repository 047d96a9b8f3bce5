// Solver client: a Web Worker owning a TlpSolver (default) or the same solver
// on the main thread (`?direct`). Interactive requests are coalesced: while
// one is being solved only the newest waiting one is kept, so intermediate
// slider positions may be skipped but the final one never is. Queued
// (non-coalesced) requests, e.g. the curves of a preset, all run in order.
import init, { TlpSolver } from './pkg/tlp_surge.js';
import { compute } from './engine.js';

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
  }

  static async create(mode) {
    const c = new SolverClient(mode);
    if (mode === 'direct') {
      await init(DIST ? { module_or_path: DIST.wasm() } : undefined);
      c.solvers = { main: new TlpSolver(), preview: new TlpSolver() };
      c.send = (req) => setTimeout(() => c.receive(compute(c.solvers, req)), 0);
    } else {
      const url = DIST ? DIST.workerUrl() : new URL('./worker.js', import.meta.url);
      const w = new Worker(url, DIST ? undefined : { type: 'module' });
      c.worker = w;
      await new Promise((resolve, reject) => {
        w.onmessage = (ev) => {
          if (ev.data.type === 'ready') resolve();
          else if (ev.data.type === 'failed') reject(new Error(ev.data.message));
          else c.receive(ev.data.result);
        };
        w.onerror = (ev) => reject(new Error(ev.message || 'worker failed to start'));
        w.postMessage({ type: 'init', wasm: DIST ? DIST.wasm() : null });
      });
      w.onmessage = (ev) => c.receive(ev.data.result);
      c.send = (req) => w.postMessage(req);
    }
    return c;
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

  receive(result) {
    const item = this.inflight;
    this.inflight = null;
    if (typeof result.fluid_solves === 'number') this.fluid_solves = result.fluid_solves;
    if (item) item.resolve(result);
    this.pump();
  }
}
