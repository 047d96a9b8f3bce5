// The printed handout (print.css): on `beforeprint` a table of the current
// parameters (the symbol table with values) is written above the plots, and
// every uPlot is redrawn at the A4 page's width; on `afterprint` the plots
// get their screen sizes back. print.css hides the controls and the scene,
// keeps the plots, captions and statistics on white, and keeps each plot
// and its caption on one page (break-inside: avoid).
import { app, PARAMS, SEA_PARAMS, MATERIALS, $ } from './state.js';
import { resizePlots } from './plots.js';
import { V, sizeOf } from './views-plot.js';
import { SYMBOLS } from './views-text.js';

// The A4 page's printable width (210 mm − 2 × 12 mm margins) in CSS px.
export const PRINT_WIDTH_PX = Math.floor((186 / 25.4) * 96);
// The views' plots that span the page (the others: two side by side).
const FULL_WIDTH = new Set(['vp-sea', 'vp-energy']);

function symbolOf(label) {
  const row = SYMBOLS.find((r) => r[0] === label);
  return row ? row[1].replace(/_/g, '') : '';
}

const val = (v) => (typeof v === 'number' ? String(+v.toPrecision(6)) : String(v));

/** The table of the current parameters: control, symbol, value, unit. */
function paramsTable() {
  const s = app.state;
  const rows = [];
  for (const p of [...PARAMS, ...SEA_PARAMS]) {
    if (p.key === 'modes' && s.method !== 'plain') continue;
    rows.push([p.label, symbolOf(p.label), val(s[p.key]), p.unit]);
  }
  const mat = MATERIALS[s.material];
  rows.push(['Tether material', '', mat ? mat.label : 'custom', '']);
  rows.push(['Young\'s modulus', 'E', val(s.youngs_gpa), 'GPa']);
  rows.push(['Tether density', 'ρt', val(s.tether_density), 'kg/m³']);
  rows.push(['Fluid solver', '', s.method === 'plain' ? `plain matching, N = ${s.modes}` : 'converged Galerkin', '']);
  const tbl = document.createElement('table');
  tbl.className = 'symbols';
  tbl.innerHTML = '<tr><th>parameter</th><th>symbol</th><th>value</th><th>unit</th></tr>';
  for (const r of rows) {
    const tr = tbl.insertRow();
    r.forEach((c) => { tr.insertCell().textContent = c; });
  }
  return tbl;
}

/** Writes the parameters' section (hidden on screen) at the top of the plots. */
export function preparePrint() {
  let box = $('#print-params');
  if (!box) {
    box = document.createElement('section');
    box.id = 'print-params';
    $('#plots').prepend(box);
  }
  box.innerHTML = '';
  const h = document.createElement('h2');
  h.textContent = 'TLP surge: the parameters of this handout';
  const link = document.createElement('p');
  link.className = 'small';
  link.textContent = `Link: ${location.href}`;
  box.append(h, paramsTable(), link);
  // The plots at the page's width (the side legends stay beside the main ones).
  for (const [kind, u] of Object.entries(app.plots)) {
    if (!u || !u.setSize) continue;
    const legend = Number(document.getElementById(`plot-${kind}`)?.dataset.legend || 0);
    u.setSize({ width: PRINT_WIDTH_PX - legend - 8, height: kind === 'response' ? 300 : 260 });
  }
  for (const [id, u] of Object.entries(V.plots)) u.setSize({ width: FULL_WIDTH.has(id) ? PRINT_WIDTH_PX - 8 : Math.floor(PRINT_WIDTH_PX / 2) - 12, height: 200 });
  document.body.classList.add('printing');
}

/** The screen sizes again. */
export function endPrint() {
  document.body.classList.remove('printing');
  resizePlots();
  for (const [id, u] of Object.entries(V.plots)) {
    const box = document.getElementById(id);
    if (box) u.setSize(sizeOf(box));
  }
}

export function mountPrint() {
  window.addEventListener('beforeprint', preparePrint);
  window.addEventListener('afterprint', endPrint);
  window.tlpPrint = { prepare: preparePrint, end: endPrint, width: PRINT_WIDTH_PX };
}
