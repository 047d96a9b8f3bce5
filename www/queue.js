// The page's one request queue: one request in flight at a time; waiting
// requests are either coalesced in a named slot (only the newest of a slot
// waits: intermediate slider positions may be skipped, the final one never
// is; a skipped one resolves {superseded: true}) or queued in order (the
// curves of a preset, the pins' sea states). Coalesced slots go first, in
// the order the slots were first used (the curves' slot, then the scene's
// fields), then the queued requests. Used by the solver client (client.js)
// and by the sea view (sea.js) for its jobs on its own lane.
export class RequestQueue {
  /** `run(req, hooks)` starts one request and resolves with its result. */
  constructor(run) {
    this.run = run;
    this.slots = new Map(); // slot name -> the newest waiting item (or null)
    this.queue = [];
    this.inflight = null;
    this.skipped = 0;
  }

  /** Whether a coalesced request is waiting. */
  get pending() {
    return [...this.slots.values()].some(Boolean);
  }

  get busy() {
    return !!(this.inflight || this.pending || this.queue.length);
  }

  /**
   * Resolves with the result, or with {superseded: true} if skipped.
   * `coalesce`: true (the default slot) or a slot name; `hooks` go to
   * `run` with the request (e.g. onStage for early stages).
   */
  request(req, { coalesce = false, ...hooks } = {}) {
    return new Promise((resolve) => {
      const item = { req, hooks, resolve };
      if (coalesce) {
        const slot = coalesce === true ? 'default' : coalesce;
        const old = this.slots.get(slot);
        if (old) {
          this.skipped += 1;
          old.resolve({ superseded: true });
        }
        this.slots.set(slot, item);
      } else {
        this.queue.push(item);
      }
      this.pump();
    });
  }

  /** The next item: the first waiting slot's, else the first queued. */
  take() {
    for (const [slot, item] of this.slots) {
      if (item) {
        this.slots.set(slot, null);
        return item;
      }
    }
    return this.queue.shift() || null;
  }

  pump() {
    if (this.inflight) return;
    const item = this.take();
    if (!item) return;
    this.inflight = item;
    Promise.resolve(this.run(item.req, item.hooks)).then((res) => {
      this.inflight = null;
      item.resolve(res);
      this.pump();
    });
  }
}
