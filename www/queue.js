// The page's one request queue: one request in flight at a time; waiting
// requests are either coalesced in a named slot (only the newest of a slot
// waits: intermediate slider positions may be skipped, the final one never
// is; a skipped one resolves {superseded: true}) or queued in order (the
// curves of a preset, the pins' sea states). Coalesced slots go first, in
// the order the slots were first used (the curves' slot, then the scene's
// fields), then the queued requests. A `background` request (a view's: the
// hydrodynamic coefficients, the scene's field, the convergence sweeps) is
// started only when no foreground one (a curve) has been asked for or
// answered in the last `restMs`, so the views never hold up a dragged
// slider's curve: they catch up when it rests. Used by the solver client (client.js) and by the
// sea view (sea.js) for its jobs on its own lane.
export class RequestQueue {
  /** `run(req, hooks)` starts one request and resolves with its result. */
  constructor(run, { restMs = 0 } = {}) {
    this.run = run;
    this.restMs = restMs;
    this.slots = new Map(); // slot name -> the newest waiting item (or null)
    this.queue = [];
    this.background = { slots: new Map(), queue: [] };
    this.inflight = null;
    this.skipped = 0;
    this.lastForeground = -Infinity;
    this.timer = 0;
  }

  /** Whether a coalesced foreground request is waiting. */
  get pending() {
    return [...this.slots.values()].some(Boolean);
  }

  /** Whether a foreground request (a curve) is in flight or waiting. */
  get foregroundBusy() {
    return !!((this.inflight && !this.inflight.background) || this.pending || this.queue.length);
  }

  get busy() {
    const bg = this.background;
    return !!(this.inflight || this.pending || this.queue.length || bg.queue.length || [...bg.slots.values()].some(Boolean));
  }

  /**
   * Resolves with the result, or with {superseded: true} if skipped.
   * `coalesce`: true (the default slot) or a slot name; `hooks` go to
   * `run` with the request (e.g. onStage for early stages).
   */
  request(req, { coalesce = false, background = false, ...hooks } = {}) {
    return new Promise((resolve) => {
      const item = { req, hooks, resolve };
      const lane = background ? this.background : this;
      if (!background) this.lastForeground = performance.now();
      if (coalesce) {
        const slot = coalesce === true ? 'default' : coalesce;
        const old = lane.slots.get(slot);
        if (old) {
          this.skipped += 1;
          old.resolve({ superseded: true });
        }
        lane.slots.set(slot, item);
      } else {
        lane.queue.push(item);
      }
      this.pump();
    });
  }

  /** The next item of `lane`: its first waiting slot's, else its first queued. */
  static take(lane) {
    for (const [slot, item] of lane.slots) {
      if (item) {
        lane.slots.set(slot, null);
        return item;
      }
    }
    return lane.queue.shift() || null;
  }

  /** The next item: a foreground one, else a background one once the curves have rested. */
  next() {
    const item = RequestQueue.take(this);
    if (item) return item;
    const wait = this.lastForeground + this.restMs - performance.now();
    if (wait > 0) {
      clearTimeout(this.timer);
      this.timer = setTimeout(() => this.pump(), wait);
      return null;
    }
    const bg = RequestQueue.take(this.background);
    if (bg) bg.background = true;
    return bg;
  }

  pump() {
    if (this.inflight) return;
    const item = this.next();
    if (!item) return;
    this.inflight = item;
    const foreground = !item.background;
    Promise.resolve(this.run(item.req, item.hooks)).then((res) => {
      this.inflight = null;
      if (foreground) this.lastForeground = performance.now();
      item.resolve(res);
      this.pump();
    });
  }
}
