// Convergence, live: R and |S|/A of the paper's plain matching against N =
// 1..60 at the selected period and the period range's quarter points, with
// the converged (Galerkin) value as a line. Computed in the worker on its own
// lane (the wasm TlpWorker's 'convergence' solver), in chunks of about equal cost, after
// the inputs have been still for DEBOUNCE_MS; a newer result or period
// abandons the running sweep after its current chunk.
import { PAPER_MODES } from './state.js';
import { nearestPoint } from './page-helpers.js';
import { V, draw, lineSeries, fmt, clean, busy, vline } from './views-plot.js';
import { PERIOD_COLORS as C_PERIODS, MARKER_PAPER_N, MARKER_OWN_N } from './palette.js';

export const N_MAX = 60;
// The convergence job's requests: N = 1..60 split so that each chunk costs
// about the same (a plain solve costs ~N³), so a chunk is a few ms and the
// page's own curve requests are never held up for long.
export const N_CHUNKS = (() => {
  const total = (N_MAX * (N_MAX + 1) / 2) ** 2;
  const out = [];
  let cur = [];
  let acc = 0;
  for (let n = 1; n <= N_MAX; n++) {
    cur.push(n);
    acc += n ** 3;
    if (acc >= total / 16 || n === N_MAX) {
      out.push(cur);
      cur = [];
      acc = 0;
    }
  }
  return out;
})();
const DEBOUNCE_MS = 300;

export const conv = { token: 0, timer: 0, job: null, pending: false, last: null };

/** The three periods of the convergence view: the selected one (nearest grid period) and the range's quarter points. */
export function convergencePeriods(res, selected) {
  const pts = res.points;
  const best = nearestPoint(pts, selected);
  const a = res.state.period_min;
  const b = res.state.period_max;
  return [best.period, a + (b - a) / 4, a + (3 * (b - a)) / 4];
}

/** Restarts the sweep for `res` (the last final curve result) after the debounce. */
export function scheduleConvergence(res) {
  clearTimeout(conv.timer);
  conv.token += 1;
  conv.last = res;
  if (!res) return;
  if (!conv.pending) {
    conv.pending = true;
    busy(+1);
  }
  conv.timer = setTimeout(runConvergence, DEBOUNCE_MS);
}

async function runConvergence() {
  const C = conv;
  const t = C.token;
  const res = C.last;
  const periods = convergencePeriods(res, V.ctx.selectedPeriod());
  const inputs = { ...res.inputs };
  delete inputs.period_min;
  delete inputs.period_max;
  delete inputs.points;
  const job = { periods, state: res.state, inputs, modes: [], reflection: periods.map(() => []), response: periods.map(() => []), converged: null, done: false, error: null };
  C.job = job;
  try {
    for (let i = 0; i < N_CHUNKS.length; i++) {
      const r = await V.ctx.request({ kind: 'convergence', inputs, periods, modes: N_CHUNKS[i], converged: i === 0 });
      if (t !== C.token) return;
      if (!r.ok) {
        job.error = r.error;
        break;
      }
      if (r.converged) job.converged = r.converged;
      for (const row of r.rows) {
        job.modes.push(row.modes);
        row.reflection.forEach((v, k) => job.reflection[k].push(v));
        row.response.forEach((v, k) => job.response[k].push(v));
      }
      drawConvergence();
    }
    job.done = true;
    drawConvergence();
  } finally {
    if (t === C.token) {
      C.pending = false;
      busy(-1);
    }
  }
}

function nMarker(u) {
  // The paper's N = 15, and the page's own N when it shows plain matching.
  const job = conv.job;
  const marks = [[PAPER_MODES, [3, 3], MARKER_PAPER_N]];
  if (job && job.state.method === 'plain' && job.state.modes !== PAPER_MODES) marks.push([job.state.modes, [1, 3], MARKER_OWN_N]);
  for (const [x, dash, colour] of marks) vline(u, x, { stroke: colour, dash });
}

export function drawConvergence() {
  const job = conv.job;
  if (!job) return;
  const xs = job.modes.slice();
  for (const [id, key, yl] of [['vp-conv-r', 'reflection', 'R'], ['vp-conv-s', 'response', '|S|/A']]) {
    const series = [{ label: 'N', value: (u, v) => fmt(v, 3) }];
    const data = [xs];
    job.periods.forEach((t, k) => {
      series.push(lineSeries(`T = ${fmt(t, 4)} s${k === 0 ? ' (selected)' : ''}`, C_PERIODS[k], { points: { show: true, size: 4 } }));
      data.push(job[key][k].map(clean));
    });
    job.periods.forEach((t, k) => {
      series.push(lineSeries(`converged, T = ${fmt(t, 4)} s`, C_PERIODS[k] + 'a0', { dash: [8, 5], thin: 0.6 }));
      const c = job.converged ? clean(job.converged[key][k]) : null;
      data.push(xs.map(() => c));
    });
    draw(id, series, data, { xLabel: 'modes N (plain matching)', yLabel: yl, hooks: { draw: nMarker } });
  }
  const status = document.getElementById('conv-status');
  if (job.error) {
    status.textContent = `Not computed: ${job.error.message}`;
    return;
  }
  const n = xs.length;
  const at15 = job.modes.indexOf(PAPER_MODES);
  const parts = job.periods.map((t, k) => {
    const c = job.converged ? job.converged.reflection[k] : null;
    const r15 = at15 >= 0 ? job.reflection[k][at15] : null;
    return c != null && r15 != null ? `T = ${fmt(t, 4)} s: R(N = ${PAPER_MODES}) − R(converged) = ${fmt(r15 - c, 2)}` : null;
  }).filter(Boolean);
  status.textContent = (job.done ? `N = 1 to ${N_MAX} done. ` : `computing… N = 1 to ${n} of ${N_MAX}. `) + parts.join('; ') + (parts.length ? '.' : '');
}

