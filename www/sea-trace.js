// The two plots beside the scene in sea-state mode, drawn on plain canvases
// with their axes and units: the time trace of the surge ζ(t) (m) over a
// window of simulated time (min) with the lines ±2√m0 (significant
// amplitude), ± the storm's most probable maximum and ± the largest |ζ|
// seen so far; and the histogram of the surge maxima of a long realisation
// (one per zero up-crossing cycle, m) against the Rayleigh density
// a/m0·exp(−a²/(2m0)) of a narrow-band process with the same m0 (1/m).
//
// Nothing here is physics beyond that density: the values are the
// realisation's (scene-sea.js), this module only draws.
import { app } from './state.js';
import { fitCanvas } from './scene.js';
import { C_DRAG, C_GREEN, C_ORANGE as C_SIG, C_PURPLE as C_MPM, C_RED as C_MAX } from './palette.js';

/** About `n` round tick values (1, 2, 5 × 10^k) covering [lo, hi]. */
export function ticks(lo, hi, n = 5) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / n;
  const m = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((k) => k * m).find((v) => v >= raw);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

const num = (v) => String(+v.toPrecision(3));

/** The plot box and scales of one canvas; draws the frame, ticks, labels and title. */
function axes(ctx, canvas, dpr, { xr, yr, xLabel, yLabel, title }) {
  const big = app.projector ? 1.35 : 1;
  const font = Math.round(11 * big * dpr);
  const box = { l: Math.round(44 * big * dpr), r: canvas.width - Math.round(8 * dpr), t: Math.round(30 * big * dpr), b: canvas.height - Math.round(30 * big * dpr) };
  const X = (x) => box.l + ((x - xr[0]) / (xr[1] - xr[0])) * (box.r - box.l);
  const Y = (y) => box.b - ((y - yr[0]) / (yr[1] - yr[0])) * (box.b - box.t);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.strokeStyle = '#000';
  ctx.lineWidth = dpr;
  ctx.strokeRect(box.l, box.t, box.r - box.l, box.b - box.t);
  ctx.font = `${font}px system-ui, sans-serif`;
  ctx.fillStyle = '#000';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const v of ticks(xr[0], xr[1], 4)) {
    ctx.fillText(num(v), X(v), box.b + 3 * dpr);
    ctx.beginPath();
    ctx.moveTo(X(v), box.b);
    ctx.lineTo(X(v), box.b - 4 * dpr);
    ctx.stroke();
  }
  ctx.fillText(xLabel, (box.l + box.r) / 2, box.b + font + 5 * dpr);
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const v of ticks(yr[0], yr[1], 4)) {
    ctx.fillText(num(v), box.l - 3 * dpr, Y(v));
    ctx.beginPath();
    ctx.moveTo(box.l, Y(v));
    ctx.lineTo(box.l + 4 * dpr, Y(v));
    ctx.stroke();
  }
  ctx.save();
  ctx.translate(Math.round(10 * dpr), (box.t + box.b) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.fillText(yLabel, 0, 0);
  ctx.restore();
  ctx.textAlign = 'left';
  ctx.textBaseline = 'alphabetic';
  ctx.font = `${app.projector ? 'bold ' : ''}${Math.round(12 * big * dpr)}px system-ui, sans-serif`;
  ctx.fillText(title, box.l, Math.round(13 * big * dpr));
  return { box, X, Y, font, big };
}

function hline(ctx, P, y, color, dash, dpr) {
  ctx.save();
  ctx.strokeStyle = color;
  ctx.lineWidth = 1.5 * dpr * P.big;
  ctx.setLineDash(dash.map((d) => d * dpr));
  ctx.beginPath();
  ctx.moveTo(P.box.l, P.Y(y));
  ctx.lineTo(P.box.r, P.Y(y));
  ctx.stroke();
  ctx.restore();
}

/** One line of legend entries [color, dash, text] under the title. */
function legend(ctx, P, dpr, entries) {
  let x = P.box.l + 4 * dpr;
  let y = P.box.t + P.font + 2 * dpr;
  ctx.font = `${P.font}px system-ui, sans-serif`;
  for (const [color, dash, label] of entries) {
    const w = ctx.measureText(label).width;
    if (x + 22 * dpr + w > P.box.r) {
      x = P.box.l + 4 * dpr;
      y += P.font * 1.25;
    }
    ctx.save();
    ctx.strokeStyle = color;
    ctx.lineWidth = 2 * dpr;
    ctx.setLineDash(dash.map((d) => d * dpr));
    ctx.beginPath();
    ctx.moveTo(x, y - P.font / 3);
    ctx.lineTo(x + 16 * dpr, y - P.font / 3);
    ctx.stroke();
    ctx.restore();
    ctx.fillStyle = '#000';
    ctx.fillText(label, x + 19 * dpr, y);
    x += 28 * dpr + w;
  }
}

/**
 * The trace: `t` (s) and `zeta` (m) arrays over [t1 − window, t1]; `stats`
 * {sig: 2√m0, mpm, maxSeen} (m). Time on the axis in minutes.
 */
export function drawTrace(canvas, { t, zeta, t1, window, sig, mpm, maxSeen, hours }) {
  const dpr = fitCanvas(canvas);
  const ctx = canvas.getContext('2d');
  const top = Math.max(mpm || 0, maxSeen || 0, sig || 0) * 1.15 || 1;
  const t0 = t1 - window;
  const P = axes(ctx, canvas, dpr, { xr: [t0 / 60, t1 / 60], yr: [-top, top], xLabel: 'simulated time t (min)', yLabel: 'surge ζ (m)', title: `Surge ζ(t), last ${num(window / 60)} min` });
  ctx.save();
  ctx.beginPath();
  ctx.rect(P.box.l, P.box.t, P.box.r - P.box.l, P.box.b - P.box.t);
  ctx.clip();
  hline(ctx, P, 0, '#999', [2, 3], dpr);
  for (const s of [1, -1]) {
    if (sig) hline(ctx, P, s * sig, C_SIG, [6, 4], dpr);
    if (mpm) hline(ctx, P, s * mpm, C_MPM, [2, 3], dpr);
    if (maxSeen) hline(ctx, P, s * maxSeen, C_MAX, [], dpr);
  }
  ctx.strokeStyle = C_DRAG;
  ctx.lineWidth = 1.5 * dpr * P.big;
  ctx.beginPath();
  let started = false;
  for (let i = 0; i < t.length; i++) {
    if (t[i] < t0) continue;
    const x = P.X(t[i] / 60);
    const y = P.Y(zeta[i]);
    if (started) ctx.lineTo(x, y);
    else ctx.moveTo(x, y);
    started = true;
  }
  ctx.stroke();
  ctx.restore();
  legend(ctx, P, dpr, [[C_SIG, [6, 4], '±2√m0'], [C_MPM, [2, 3], `±max. prob. ${num(hours)} h`], [C_MAX, [], '±largest seen']]);
}

/**
 * The histogram of the maxima `maxima` (m) as a probability density (1/m)
 * against the Rayleigh density with `m0` (m²).
 */
export function drawHistogram(canvas, { maxima, m0, bins = 24, note }) {
  const dpr = fitCanvas(canvas);
  const ctx = canvas.getContext('2d');
  const sigma = Math.sqrt(m0);
  const amax = Math.max(4 * sigma, ...(maxima.length ? [Math.max(...maxima)] : []));
  const width = amax / bins;
  const counts = new Array(bins).fill(0);
  for (const a of maxima) if (a >= 0) counts[Math.min(bins - 1, Math.floor(a / width))] += 1;
  const dens = counts.map((c) => c / (maxima.length * width || 1));
  const ray = (a) => (a / m0) * Math.exp((-a * a) / (2 * m0));
  const peak = Math.max(...dens, ray(sigma)) * 1.3;
  const P = axes(ctx, canvas, dpr, { xr: [0, amax], yr: [0, peak], xLabel: 'surge maximum a (m)', yLabel: 'density (1/m)', title: `Maxima of ζ, ${note}` });
  ctx.fillStyle = 'rgba(31, 78, 156, 0.35)';
  ctx.strokeStyle = C_DRAG;
  ctx.lineWidth = dpr;
  dens.forEach((d, i) => {
    const x0 = P.X(i * width);
    const x1 = P.X((i + 1) * width);
    ctx.fillRect(x0, P.Y(d), x1 - x0, P.Y(0) - P.Y(d));
    ctx.strokeRect(x0, P.Y(d), x1 - x0, P.Y(0) - P.Y(d));
  });
  ctx.strokeStyle = C_GREEN;
  ctx.lineWidth = 2 * dpr * P.big;
  ctx.beginPath();
  for (let i = 0; i <= 100; i++) {
    const a = (amax * i) / 100;
    if (i) ctx.lineTo(P.X(a), P.Y(ray(a)));
    else ctx.moveTo(P.X(a), P.Y(ray(a)));
  }
  ctx.stroke();
  legend(ctx, P, dpr, [[C_DRAG, [], 'sample'], [C_GREEN, [], 'Rayleigh, same m0']]);
  return { counts, width };
}

/** A canvas with a message in place of a plot. */
export function drawMessage(canvas, message) {
  const dpr = fitCanvas(canvas);
  const ctx = canvas.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = '#000';
  ctx.font = `${Math.round(12 * dpr)}px system-ui, sans-serif`;
  ctx.fillText(message, 8 * dpr, 20 * dpr);
}
