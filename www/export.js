// Export: the curves as CSV (with the sea state's transfer, statistics and
// spectra), the plots as one PNG, the link to this state.
import { app, $, writeHash } from './state.js';
import { seaResultOf } from './sea.js';
import { nonlinearCsvLines } from './views-nonlinear.js';

const CSV_COLS = ['period', 'omega', 'k', 'response', 'response_no_drag', 'reflection', 'transmission',
  'reflection_no_drag', 'transmission_no_drag', 'phase', 'rd1', 'rd2', 'iterations', 'converged', 'status'];

function csvCell(v) {
  if (v === null || v === undefined) return '';
  const s = String(v);
  return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

// The sea state's linearised transfer |S|/A (Rd = β/ω) at each period of a curve.
const SEA_COL = 'sea_surge_over_a';
const SEA_STATS_HEAD = ['sea_stats', 'curve', 'hs', 'tp', 'gamma', 'duration', 'wave_m0', 'significant_amplitude', 'tz', 'mpm', 'm0',
  'significant_amplitude_no_drag', 'tz_no_drag', 'mpm_no_drag', 'm0_no_drag', 'beta1', 'beta2', 'iterations', 'converged', 'status', 'accuracy'];
const SEA_SPECTRUM_HEAD = ['sea_spectrum', 'curve', 'omega', 's_eta', 's_surge', 's_surge_no_drag'];

/**
 * The CSV: one row per period of every curve (current, then the pins) with
 * the curve's fields and the sea state's transfer; after a blank line the
 * sea statistics (one row per curve) and the sea spectra (one row per
 * frequency), their first column naming the table (`sea_stats`,
 * `sea_spectrum`), the second the curve; then, while the nonlinear-drag view
 * shows them, its tables `nonlinear` (its curve and the pins') and
 * `nonlinear_series` (the selected period). Units as in `tlp curve` /
 * `tlp sea` / `tlp nonlinear`.
 */
export function buildCsv() {
  const lines = [['curve', ...CSV_COLS, SEA_COL].join(',')];
  const curves = [];
  if (app.current) curves.push(['current', app.current.points, seaResultOf('current')]);
  for (const p of app.pins) curves.push([p.label, p.points, seaResultOf(p)]);
  for (const [label, points, r] of curves) {
    const tf = new Map(((r && r.transfer) || []).map((t) => [t.period, t.surge_over_a]));
    for (const p of points) lines.push([csvCell(label), ...CSV_COLS.map((c) => csvCell(p[c])), csvCell(tf.get(p.period))].join(','));
  }
  const withSea = curves.filter(([, , r]) => r && r.surge);
  if (withSea.length) {
    lines.push('', SEA_STATS_HEAD.join(','));
    for (const [label, , r] of withSea) {
      const s = r.surge;
      const n = r.surge_no_drag;
      lines.push(['sea_stats', label, r.sea.hs, r.sea.tp, r.sea.gamma, r.sea.duration, r.sea.m0, s.significant_amplitude, s.tz, s.mpm, s.m0,
        n.significant_amplitude, n.tz, n.mpm, n.m0, r.beta[0], r.beta[1], r.iterations, r.converged, r.status, r.accuracy].map(csvCell).join(','));
    }
    lines.push('', SEA_SPECTRUM_HEAD.join(','));
    for (const [label, , r] of withSea) {
      for (const q of r.spectrum) lines.push(['sea_spectrum', label, q.omega, q.s_eta, q.s_surge, q.s_surge_no_drag].map(csvCell).join(','));
    }
  }
  lines.push(...nonlinearCsvLines(csvCell));
  return lines.join('\n') + '\n';
}

export function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

export function exportPng() {
  const canvases = ['response', 'rt', 'profile'].map((k) => app.plots[k] && app.plots[k].ctx.canvas).filter(Boolean);
  const pad = 10;
  const w = Math.max(...canvases.map((c) => c.width), canvases[1].width + canvases[2].width + pad);
  const h = canvases[0].height + Math.max(canvases[1].height, canvases[2].height) + 3 * pad;
  const out = document.createElement('canvas');
  out.width = w + 2 * pad;
  out.height = h;
  const ctx = out.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.drawImage(canvases[0], pad, pad);
  ctx.drawImage(canvases[1], pad, canvases[0].height + 2 * pad);
  ctx.drawImage(canvases[2], pad + canvases[1].width + pad, canvases[0].height + 2 * pad);
  out.toBlob((b) => download('tlp-surge.png', b), 'image/png');
}

/** Wires the CSV, PNG and Copy link buttons. */
export function mountExport() {
  $('#csv').addEventListener('click', () => download('tlp-surge.csv', new Blob([buildCsv()], { type: 'text/csv' })));
  $('#png').addEventListener('click', exportPng);
  $('#link').addEventListener('click', async () => {
    writeHash();
    try {
      await navigator.clipboard.writeText(location.href);
      $('#status').textContent = 'Link copied.';
    } catch {
      $('#status').textContent = 'Link is in the address bar.';
    }
  });
}
