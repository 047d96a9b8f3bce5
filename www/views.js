// Teaching views below the curve plots: where the energy goes (R², T² and
// the absorbed fraction P_abs/P_inc from the work of the wave force), the
// hydrodynamic coefficients (the solver's `hydro`, from the cached fluid
// solutions of the curve: no extra fluid solve), convergence
// in N, live (plain matching N = 1..60 in the worker on its own solver lane,
// in small chunks, restarted when the inputs change), and the "what am I
// seeing" captions (views-text.js) with the symbol table. Convergence lives
// in views-convergence.js, the shared plot helpers in views-plot.js.
// Every number comes from the solver through ctx.request; this module only
// draws. SI units; R = |a_1|/A, T = |c_1|/A as in docs/model.md.
// ctx = { onResult(cb), selectedPeriod(), onPeriod(cb), request(req), projector(), convergence }
// (convergence false: the convergence view stays idle, main.js ?idle).
import { on, XAXES } from './state.js';
import { VIEWS_REST_MS } from './client.js';
import { CAPTIONS, VIEW_NAMES, SYMBOLS, ENERGY_SIGN_NOTE, hydroCaption } from './views-text.js';
import { V, el, fmt, lineSeries, plotBox, sizeOf, draw, table, xAxis, busy } from './views-plot.js';
import { conv, scheduleConvergence, drawConvergence } from './views-convergence.js';
import { mountNonlinear, drawNonlinear } from './views-nonlinear.js';
import { C_DRAG as C_R2, C_GREEN as C_T2, C_RED as C_ABS, C_PURPLE, C_ORANGE } from './palette.js';



V.last = null; // the last final curve result {state, inputs, points}
V.hydro = { token: 0, points: null, state: null, inputs: null, error: null, dimless: false, fluid_solves: null };

// ------------------------------------------------------------------ energy
/** Group velocity c_g (m/s) of linear waves at σ (rad/s), k (1/m), depth h (m). */
export const groupVelocity = (omega, k, h) => (omega / (2 * k)) * (1 + (2 * k * h) / Math.sinh(2 * k * h));

/**
 * R², T² and the absorbed fraction P_abs/P_inc of a curve point (with drag)
 * in the page state `s` (ρw, g, h). The absorbed fraction is the mean work
 * of the wave force on the moving platform, not 1 − R² − T²:
 * P_abs = ½ Re[F_w conj(−iσS)], P_inc = ½ ρw g A² c_g (docs/model.md §8),
 * from the point's F_w/(−iA) (wave_force_re/im) and S/(−iA) = |S|/A e^{iφ}
 * (response, phase), so that R² + T² + P_abs/P_inc = 1 is a check of the
 * solver (energy conservation in the fluid), not an identity of this code.
 */
export const energyOf = (p, s) => {
  if (p.reflection == null || p.transmission == null) return { r2: null, t2: null, absorbed: null };
  const r2 = p.reflection ** 2;
  const t2 = p.transmission ** 2;
  let absorbed = null;
  if (p.response != null && p.phase != null && p.wave_force_re != null && p.wave_force_im != null) {
    const phi = (p.phase * Math.PI) / 180;
    const sr = p.response * Math.cos(phi);
    const si = p.response * Math.sin(phi);
    // Re[f conj(−iσ s)] = σ (f_re s_im − f_im s_re).
    const work = p.omega * (p.wave_force_re * si - p.wave_force_im * sr);
    absorbed = work / (s.water_density * s.gravity * groupVelocity(p.omega, p.k, s.depth));
  }
  return { r2, t2, absorbed };
};

function drawEnergy() {
  const { state, points } = V.last;
  const e = points.map((p) => energyOf(p, state));
  const data = table(points.map((p, i) => ({ ...p, _e: e[i] })), state, [(p) => p._e.r2, (p) => p._e.t2, (p) => p._e.absorbed]);
  draw('vp-energy', [
    { label: XAXES[xAxis()].label, value: (u, v) => fmt(v, 6) },
    lineSeries('R² (reflected)', C_R2),
    lineSeries('T² (transmitted)', C_T2),
    lineSeries('P_abs/P_inc (absorbed: work on the platform)', C_ABS, { dash: [6, 4] }),
  ], data, { xLabel: XAXES[xAxis()].label, yLabel: 'power fraction', yRange: (u, min, max) => [Math.min(0, min * 1.1), Math.max(1.05, max * 1.05)] });
  const neg = e.filter((v) => v.absorbed != null && v.absorbed < -1e-9).length;
  document.getElementById('energy-live').textContent = neg
    ? ` Here P_abs/P_inc is negative at ${neg} of ${points.length} periods.`
    : '';
}

// The energy view follows the curves once they have rested (VIEWS_REST_MS,
// as the views' requests do): while a slider is dragged its plot is not
// redrawn at every curve, so its drawing does not take a core from the
// solver's workers. Counted by tlpViews.settled() while it waits.
let energyTimer = 0;
function drawEnergySoon() {
  if (energyTimer) clearTimeout(energyTimer);
  else busy(+1);
  energyTimer = setTimeout(() => {
    energyTimer = 0;
    try {
      if (V.last) drawEnergy();
    } finally {
      busy(-1);
    }
  }, VIEWS_REST_MS);
}

// ------------------------------------------------------------------ hydrodynamic coefficients
/** The dimensionless forms shown with the toggle (see the caption). */
export function dimensionless(p, s) {
  const rho = s.water_density;
  const bd2 = 2 * s.half_width * s.draft;
  return {
    added_mass: p.added_mass / (rho * bd2),
    radiation_damping: p.radiation_damping / (rho * p.omega * bd2),
    excitation_force: p.excitation_force / (rho * s.gravity * 2 * s.draft),
  };
}

async function refreshHydro() {
  const res = V.last;
  const H = V.hydro;
  const t = ++H.token;
  busy(+1);
  try {
    const r = await V.ctx.request({ kind: 'hydro', inputs: res.inputs });
    if (t !== H.token || r.superseded) return;
    if (!r.ok) {
      // stale: the worker's fluid cache holds another geometry by now (a
      // newer curve is on its way and will ask again); nothing to solve.
      if (r.error.parameter !== 'stale') {
        H.error = r.error;
        document.getElementById('hydro-live').textContent = ` Not available: ${r.error.message}`;
      }
      return;
    }
    H.points = r.points;
    H.state = res.state;
    H.inputs = res.inputs;
    H.error = null;
    H.fluid_solves = r.fluid_solves;
    drawHydro();
  } finally {
    busy(-1);
  }
}

function drawHydro() {
  const H = V.hydro;
  if (!H.points) return;
  const s = H.state;
  const d = H.dimless;
  const val = (key) => (p) => (d ? dimensionless(p, s)[key] : p[key]);
  const xl = XAXES[xAxis()].label;
  const x0 = { label: xl, value: (u, v) => fmt(v, 6) };
  const zero = (u, min, max) => [Math.min(0, min), max > 0 ? max * 1.08 : 1];
  draw('vp-added', [x0, lineSeries(d ? 'μa/(ρw·2bd)' : 'μa (kg/m)', C_R2)], table(H.points, s, [val('added_mass')]),
    { xLabel: xl, yLabel: d ? 'μa/(ρw·2bd)' : 'μa (kg/m)', yRange: zero });
  draw('vp-damping', [x0, lineSeries(d ? 'λr/(ρw·σ·2bd)' : 'λr (N s/m²)', C_PURPLE)], table(H.points, s, [val('radiation_damping')]),
    { xLabel: xl, yLabel: d ? 'λr/(ρw·σ·2bd)' : 'λr (N s/m²)', yRange: zero });
  draw('vp-exc', [x0, lineSeries(d ? '|F_exc/A|/(ρw·g·2d)' : '|F_exc|/A (N/m²)', C_ORANGE)], table(H.points, s, [val('excitation_force')]),
    { xLabel: xl, yLabel: d ? '|F_exc/A|/(ρw g 2d)' : '|F_exc|/A (N/m²)', yRange: zero });
  draw('vp-fixed', [x0, lineSeries('R fixed body', C_R2), lineSeries('T fixed body', C_T2, { dash: [6, 4] })],
    table(H.points, s, [(p) => p.fixed_reflection, (p) => p.fixed_transmission]),
    { xLabel: xl, yLabel: 'R, T (body held fixed)', yRange: () => [0, 1.05] });
  document.getElementById('hydro-caption').textContent = hydroCaption(d);
  document.getElementById('hydro-live').textContent = '';
}

// ------------------------------------------------------------------ help: captions and symbols
function buildHelp(root) {
  const det = el('details', { id: 'view-help', open: '' });
  det.appendChild(el('summary', {}, 'What am I seeing'));
  const dl = el('dl', { class: 'captions' });
  for (const [id, text] of Object.entries(CAPTIONS)) {
    const target = document.getElementById(id);
    if (!target && !id.startsWith('view-')) continue;
    const dt = el('dt', {}, VIEW_NAMES[id] || id);
    const dd = el('dd', { id: `caption-${id}` }, text);
    dl.append(dt, dd);
    if (target && !target.hasAttribute('aria-describedby')) target.setAttribute('aria-describedby', `caption-${id}`);
  }
  det.appendChild(dl);
  det.appendChild(el('h4', {}, 'Symbols: the controls in the paper\'s notation'));
  const tbl = el('table', { class: 'symbols' });
  const head = el('tr');
  for (const h of ['control', 'symbol', 'unit', 'in the paper']) head.appendChild(el('th', {}, h));
  tbl.appendChild(head);
  for (const row of SYMBOLS) {
    const tr = el('tr');
    row.forEach((c, i) => {
      const td = el('td', i === 1 ? { class: 'sym' } : i === 2 ? { class: 'unit' } : {}, i === 1 ? '' : c);
      // A_i, C_d, ...: the part after '_' as a subscript.
      if (i === 1) c.split(/_(\w+)/).forEach((part, j) => td.appendChild(j % 2 ? el('sub', {}, part) : document.createTextNode(part)));
      tr.appendChild(td);
    });
    tbl.appendChild(tr);
  }
  det.appendChild(tbl);
  root.appendChild(det);
}

function buildViews(root) {
  root.appendChild(el('h2', {}, 'Teaching views'));
  const energy = el('div', { class: 'view', id: 'view-energy' });
  energy.appendChild(el('h3', {}, 'Where the energy goes'));
  energy.appendChild(plotBox('vp-energy', 'R², T² and P_abs/P_inc (with tether drag)'));
  const ec = el('p', { class: 'caption' }, CAPTIONS['view-energy'] + ' ');
  ec.appendChild(el('strong', {}, ENERGY_SIGN_NOTE));
  ec.appendChild(el('span', { id: 'energy-live' }));
  energy.appendChild(ec);

  const hydro = el('div', { class: 'view', id: 'view-hydro' });
  hydro.appendChild(el('h3', {}, 'Hydrodynamic coefficients'));
  const tog = el('label', { class: 'toggle' });
  const cb = el('input', { type: 'checkbox', id: 'hydro-dimless' });
  tog.append(cb, document.createTextNode(' dimensionless forms'));
  hydro.appendChild(tog);
  const hg = el('div', { class: 'vgrid' });
  hg.append(plotBox('vp-added', 'Added mass'), plotBox('vp-damping', 'Radiation damping'),
    plotBox('vp-exc', 'Excitation force per unit wave amplitude'), plotBox('vp-fixed', 'Fixed body: R and T'));
  hydro.appendChild(hg);
  const hc = el('p', { class: 'caption' });
  hc.append(el('span', { id: 'hydro-caption' }, hydroCaption(false)), el('span', { id: 'hydro-live' }));
  hydro.appendChild(hc);
  cb.addEventListener('change', () => {
    V.hydro.dimless = cb.checked;
    drawHydro();
  });

  const conv = el('div', { class: 'view', id: 'view-convergence' });
  conv.appendChild(el('h3', {}, 'Convergence, live'));
  const cg = el('div', { class: 'vgrid vgrid2' });
  cg.append(plotBox('vp-conv-r', 'Reflection R against N'), plotBox('vp-conv-s', 'Surge response |S|/A against N'));
  conv.appendChild(cg);
  conv.appendChild(el('p', { class: 'caption' }, CAPTIONS['view-convergence']));
  conv.appendChild(el('p', { class: 'caption live', id: 'conv-status', 'aria-live': 'polite' }));

  root.append(energy, hydro, conv);
  mountNonlinear(root);
  buildHelp(root);
}

function redrawAll() {
  for (const [id, u] of Object.entries(V.plots)) {
    u.destroy();
    delete V.plots[id];
  }
  if (V.last) drawEnergy();
  drawHydro();
  drawConvergence();
  drawNonlinear();
}

export function mountViews(ctx) {
  V.ctx = ctx;
  const root = document.getElementById('views');
  if (!root) return;
  buildViews(root);
  ctx.onResult((res) => {
    V.last = res;
    drawEnergySoon();
    refreshHydro();
    if (ctx.convergence) scheduleConvergence(res);
  });
  if (ctx.convergence) ctx.onPeriod(() => scheduleConvergence(V.last));
  else document.getElementById('conv-status').textContent = 'Idle (?idle in the page address): not computed.';
  on('projector', () => redrawAll());
  document.getElementById('in-x')?.addEventListener('change', () => {
    if (!V.last) return;
    drawEnergy();
    drawHydro();
  });
  let rt = 0;
  new ResizeObserver(() => {
    clearTimeout(rt);
    rt = setTimeout(() => {
      for (const [id, u] of Object.entries(V.plots)) u.setSize(sizeOf(document.getElementById(id)));
    }, 100);
  }).observe(root);
  window.tlpViews = {
    plots: V.plots,
    data: (id) => (V.plots[id] ? V.plots[id].data.map((a) => Array.from(a)) : null),
    hydro: () => ({ points: V.hydro.points, inputs: V.hydro.inputs, dimless: V.hydro.dimless, fluid_solves: V.hydro.fluid_solves, error: V.hydro.error }),
    convergence: () => conv.job && { ...conv.job },
    // Resolves when the hydro and convergence views have caught up with the last result.
    settled: () => (V.outstanding === 0 ? Promise.resolve() : new Promise((r) => V.waiters.push(r))),
  };
}
