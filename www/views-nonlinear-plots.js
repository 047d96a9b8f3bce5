// The plots and words of the nonlinear-drag view (views-nonlinear.js):
// one period in time (ζ/A, the drag force on tether 1), the harmonic
// content as bars on a log scale (its own chart: the x axis shows the odd
// n only), the period marker of its curve plots, and its caption. Every
// number is the solver's (the series and curve JSON of `tlp nonlinear`);
// these only draw. Units: t/T dimensionless, forces in N/m.
import { chart } from './chart.js';
import { V, fmt, clean, lineSeries, draw, sizeOf, vline } from './views-plot.js';
import { C_DRAG, C_RED, C_GREEN, C_ORANGE, C_AXIS, MARKER } from './palette.js';

export const NL_CAPTION = 'Lorentz\'s linearisation replaces the quadratic drag ½ρw D Cd |V|V on each tether by a linear damping with one '
  + 'constant Rd per tether, chosen so that it does the same work over the tether in one period (the paper\'s curve, blue). The exact '
  + 'drag is kept here: the periodic steady state in a regular wave, solved by harmonic balance with the odd harmonics n = 1, 3, 5, … '
  + 'up to K (red; the drag of a half-wave antisymmetric motion makes odd harmonics only). Purple: the first-harmonic balance, a drag '
  + 'coefficient that varies along the tether, (4/(3π))ρw D Cd |V₁(z)|, instead of one Rd. Dashed orange: no tether loads. Units: |S₁|/A '
  + 'and ζ/A dimensionless (A the wave amplitude), drag force per metre of tether in N/m, t/T the time over one wave period. The '
  + 'difference teaches two things. (1) One Rd per tether averages the drag over the water column, but the relative velocity V(z) is '
  + 'largest at the top (the platform moves the tether) and smallest near the anchor, so the drag is not uniform: the first-harmonic '
  + 'curve differs from Lorentz\'s by that alone. (2) The quadratic drag is not sinusoidal (the force curves are peaked, with a kink '
  + 'where V changes sign), so the motion has higher harmonics 3σ, 5σ, … (the bars, log scale): they are small where the drag is small '
  + 'and grow with the wave amplitude A, the diameter D and Cd; raise A to a sea-worthy amplitude to see the paper\'s answer drift from '
  + 'the exact one near resonance.';

/**
 * One period of the series JSON `d` (`tlp nonlinear --period T --series`),
 * closed (the first sample again at t/T = 1): ζ(t)/A (amplitude `A`, m)
 * exact and Lorentz, and the drag force at the top and mid-length of
 * tether 1 (N/m), exact and Lorentz.
 */
export function drawTimePlots(d, A) {
  const t = [...d.t.map((v) => v / d.period), 1];
  const closed = (xs, f = 1) => [...xs, xs[0]].map((v) => v * f);
  draw('vp-nl-time', [
    { label: 't/T', value: (u, v) => fmt(v, 4) },
    lineSeries('ζ/A exact (harmonic balance)', C_RED),
    lineSeries('ζ/A Lorentz', C_DRAG, { dash: [6, 4] }),
  ], [t, closed(d.surge_exact, 1 / A), closed(d.surge_lorentz, 1 / A)], { xLabel: 't/T', yLabel: 'ζ(t)/A' });
  const [top, mid] = d.drag;
  draw('vp-nl-drag', [
    { label: 't/T', value: (u, v) => fmt(v, 4) },
    lineSeries(`top (z = ${fmt(top.z, 4)} m), exact`, C_RED),
    lineSeries('top, Lorentz', C_RED, { dash: [6, 4], thin: 0.8 }),
    lineSeries(`mid-length (z = ${fmt(mid.z, 4)} m), exact`, C_GREEN),
    lineSeries('mid-length, Lorentz', C_GREEN, { dash: [6, 4], thin: 0.8 }),
  ], [t, closed(top.exact), closed(top.lorentz), closed(mid.exact), closed(mid.lorentz)], { xLabel: 't/T', yLabel: 'drag force (N/m)' });
}

/**
 * |S_n|/|S_1| of the harmonic balance `hb` for the odd n as bars on a log
 * scale (its own chart: the x axis shows the odd n only).
 */
export function drawHarmonics(hb) {
  const h = hb.harmonics || [];
  if (!h.length) return;
  const s1 = Math.hypot(h[0].re, h[0].im);
  const data = [h.map((q) => q.n), h.map((q) => clean(Math.hypot(q.re, q.im) / s1))];
  const id = 'vp-nl-harm';
  const shape = JSON.stringify([data[0], V.ctx.projector()]);
  const old = V.plots[id];
  if (old && old._shape === shape) {
    old.setData(data);
    return;
  }
  if (old) old.destroy();
  const box = document.getElementById(id);
  const big = V.ctx.projector();
  const font = big ? '16px system-ui, sans-serif' : '12px system-ui, sans-serif';
  const ax = { font, labelFont: font, size: big ? 56 : 44, stroke: C_AXIS };
  const last = data[0][data[0].length - 1];
  const u = chart(box.querySelector('.vplot-canvas'), {
    ...sizeOf(box),
    series: [
      { label: 'n', value: (uu, v) => fmt(v, 3) },
      { label: '|S_n|/|S₁|', stroke: C_ORANGE, value: (uu, v) => fmt(v, 4), paths: () => null, points: { show: false } },
    ],
    scales: { x: { range: () => [0, last + 1] }, y: { distr: 3, log: 10 } },
    axes: [{ label: 'harmonic n (odd)', ...ax, splits: () => data[0], values: (uu, v) => v.map(String) },
      { label: '|S_n|/|S₁|', ...ax, size: big ? 70 : 56, values: (uu, vs) => vs.map((v) => (v == null ? '' : v >= 0.01 ? String(+v.toPrecision(2)) : v.toExponential(0))) }],
    plugins: [{ hooks: { draw: bars } }],
  }, data);
  u._shape = shape;
  V.plots[id] = u;
}

/** Bars from the plot's bottom to each value of series 1. */
function bars(u) {
  const { ctx } = u;
  const xs = u.data[0];
  const ys = u.data[1];
  const w = Math.max(3, u.valToPos(1.6, 'x', true) - u.valToPos(0.4, 'x', true));
  const bottom = u.bbox.top + u.bbox.height;
  ctx.save();
  ctx.fillStyle = C_ORANGE;
  xs.forEach((x, i) => {
    if (ys[i] == null) return;
    const cx = u.valToPos(x, 'x', true);
    const cy = u.valToPos(ys[i], 'y', true);
    ctx.fillRect(cx - w / 2, Math.min(cy, bottom), w, Math.max(0, bottom - cy));
  });
  ctx.restore();
}

/** A uPlot draw hook: the period `at()` (s) as a dashed vertical line. */
export const periodMarker = (at) => (u) => {
  const t = at();
  if (t != null) vline(u, t, { stroke: MARKER, dash: [4, 4] });
};
