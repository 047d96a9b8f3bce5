// Shared drawing helpers of the teaching views (views.js, views-convergence.js):
// small uPlot line plots sized to their box, tables sorted by the page's x
// axis, number formatting, and the views' outstanding-work count (tests wait
// on it through tlpViews.settled()).
import { chart } from './chart.js';
import { C_AXIS } from './palette.js';
import { app, XAXES, has } from './state.js';

export const V = { ctx: null, plots: {}, waiters: [], outstanding: 0 };

export const el = (tag, attrs = {}, text = '') => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
};
export const fmt = (v, p = 4) => (v == null || !Number.isFinite(v) ? '—' : String(+v.toPrecision(p)));
export const clean = (v) => (v == null || !Number.isFinite(v) ? null : v);


// ------------------------------------------------------------------ plots
export function lineSeries(label, stroke, { thin = 1, ...extra } = {}) {
  const w = V.ctx.projector() ? 3.5 : 2;
  return { label, stroke, width: w * thin, value: (u, v) => fmt(v, 6), spanGaps: false, points: { show: false }, ...extra };
}

export function plotBox(id, title) {
  const box = el('div', { class: 'vplot', id });
  box.appendChild(el('div', { class: 'vplot-title' }, title));
  box.appendChild(el('div', { class: 'vplot-canvas' }));
  return box;
}

export function sizeOf(box) {
  const w = Math.max(240, Math.floor(box.querySelector('.vplot-canvas').getBoundingClientRect().width));
  return { width: w, height: V.ctx.projector() ? 300 : 210 };
}

/** (Re)builds or updates the uPlot in `id` with series `series` and `data`. */
export function draw(id, series, data, { xLabel, yLabel, yRange, yLog = false, yValues, hooks } = {}) {
  const box = document.getElementById(id);
  const shape = JSON.stringify([series.map((s) => s.label + s.width), xLabel, yLabel, yLog]);
  let u = V.plots[id];
  if (u && u._shape === shape) {
    u.setData(data);
    return u;
  }
  if (u) u.destroy();
  const canvas = box.querySelector('.vplot-canvas');
  const big = V.ctx.projector();
  const font = big ? '16px system-ui, sans-serif' : '12px system-ui, sans-serif';
  const ax = { font, labelFont: font, size: big ? 56 : 44, stroke: C_AXIS };
  u = chart(canvas, {
    ...sizeOf(box),
    series,
    // yLog: a base-10 log y scale (the values must be positive or null).
    scales: { y: { ...(yRange ? { range: yRange } : {}), ...(yLog ? { distr: 3, log: 10 } : {}) } },
    axes: [{ label: xLabel, ...ax }, { label: yLabel, ...ax, size: big ? 70 : 56, ...(yValues ? { values: yValues } : {}) }],
    plugins: hooks ? [{ hooks }] : [],
  }, data);
  u._shape = shape;
  V.plots[id] = u;
  return u;
}

/** A vertical line at x (in the x scale's units) across the plot area of `u`, if x is inside it. */
export function vline(u, x, { stroke, dash, width = 1.5 }) {
  const cx = u.valToPos(x, 'x', true);
  if (!(cx >= u.bbox.left && cx <= u.bbox.left + u.bbox.width)) return;
  const { ctx } = u;
  ctx.save();
  ctx.strokeStyle = stroke;
  ctx.setLineDash(dash);
  ctx.lineWidth = width * devicePixelRatio;
  ctx.beginPath();
  ctx.moveTo(cx, u.bbox.top);
  ctx.lineTo(cx, u.bbox.top + u.bbox.height);
  ctx.stroke();
  ctx.restore();
}

// One table sorted by x ascending: [x, ...ys].
export function table(points, state, cols) {
  const f = XAXES[xAxis()].of;
  const x = points.map((p) => f(p, state));
  const order = x.map((_, i) => i).sort((a, b) => x[a] - x[b]);
  return [order.map((i) => x[i]), ...cols.map((c) => order.map((i) => clean(c(points[i]))))];
}

export const xAxis = () => (has(XAXES, app.view.x) ? app.view.x : 'T');

/** Counts the views' outstanding requests; resolves tlpViews.settled() at zero. */
export function busy(d) {
  V.outstanding += d;
  if (V.outstanding === 0) {
    const w = V.waiters;
    V.waiters = [];
    w.forEach((r) => r());
  }
}
