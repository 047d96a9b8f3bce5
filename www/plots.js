// The uPlot curve plots: the surge response |S|/A, R and T, the tether
// deflection profile |χ(z)|, the selected-period marker (a click on a curve
// picks the period), the point notes and the pin list.
import { chart, joinTables } from './chart.js';
import { app, debug, XAXES, $ } from './state.js';
import { nearestPoint } from './page-helpers.js';
import { C_DRAG, C_NODRAG, C_GREEN, C_RED, C_GREY, C_NOT_CONVERGED, C_INK, MARKER, MARKER_STRONG } from './palette.js';

export const SEA_LABEL = 'sea state, Rd = β/ω';

function xOf(points, state) {
  const f = XAXES[app.view.x].of;
  return points.map((p) => f(p, state));
}

const clean = (v) => (v === null || v === undefined || !Number.isFinite(v) ? null : v);

// One table per curve, sorted by x ascending: [x, ...ys].
function table(points, state, cols) {
  const x = xOf(points, state);
  const order = x.map((_, i) => i).sort((a, b) => x[a] - x[b]);
  return [order.map((i) => x[i]), ...cols.map((c) => order.map((i) => clean(c(points[i]))))];
}

const RT = (p) => (p.reflection == null || p.transmission == null ? null : p.reflection ** 2 + p.transmission ** 2);
const markNotConverged = (p) => (p.status !== 'converged' && p.status !== 'tether_resonance' ? p.response : null);
const markResonance = (p) => (p.status === 'tether_resonance' ? 0 : null);

function selectedX() {
  if (!app.current) return null;
  const pts = app.current.points;
  const best = nearestPoint(pts, app.view.at);
  return best ? XAXES[app.view.x].of(best, app.current.state) : null;
}

function markerPlugin() {
  return {
    hooks: {
      draw: (u) => {
        const x = selectedX();
        if (x == null) return;
        const cx = u.valToPos(x, 'x', true);
        if (cx < u.bbox.left || cx > u.bbox.left + u.bbox.width) return;
        const { ctx } = u;
        ctx.save();
        ctx.strokeStyle = app.projector ? MARKER_STRONG : MARKER;
        ctx.setLineDash([4, 4]);
        ctx.lineWidth = (app.projector ? 3 : 1.5) * devicePixelRatio;
        ctx.beginPath();
        ctx.moveTo(cx, u.bbox.top);
        ctx.lineTo(cx, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      },
      ready: (u) => {
        u.over.addEventListener('click', () => {
          const idx = u.cursor.idx;
          if (idx == null || !app.current) return;
          const xv = u.data[0][idx];
          const f = XAXES[app.view.x].of;
          let best = null;
          for (const p of app.current.points) {
            const d = Math.abs(f(p, app.current.state) - xv);
            if (!best || d < best.d) best = { d, p };
          }
          if (best && app.pickPeriod) app.pickPeriod(best.p.period);
        });
      },
    },
  };
}

const fmtLegend = (u, v) => (v == null ? '—' : (+v.toPrecision(6)).toString());

// The plot boxes have fixed sizes from the CSS grid: the canvas gets what
// the title and the (scrolling, fixed-height) legend leave, so nothing moves
// while a slider is dragged or pins are added. On a narrow screen (the
// stacked layout, ≤ 900 px) a box under 600 px wide (a phone) puts its
// legend below the plot, so the plot keeps the screen's width.
const NARROW = '(max-width: 900px)';
// The side legend's width (px): the plot's data-legend, widened in the
// projector layout for its larger type (17 px bold against 12.5 px), so
// the longest entry ("sea state, Rd = β/ω: value") stays on one line.
const PROJECTOR_LEGEND_SCALE = 1.4;
const legendWidth = (plotEl) => (matchMedia(NARROW).matches && plotEl.getBoundingClientRect().width < 600
  ? 0
  : Math.round(Number(plotEl.dataset.legend || 0) * (app.projector ? PROJECTOR_LEGEND_SCALE : 1)));
// The height kept for a legend below the plot: three rows on a narrow screen.
const legendBelow = () => (matchMedia(NARROW).matches ? 72 : 40);
function size(box) {
  const r = box.getBoundingClientRect();
  const lw = legendWidth(box.parentElement);
  const side = lw > 0;
  return {
    width: Math.max(160, Math.floor(r.width) - lw),
    height: Math.max(100, Math.floor(r.height) - 26 - (side ? 0 : legendBelow())),
  };
}

function fitLegend(u) {
  const lg = u.root.querySelector('.u-legend');
  const plotEl = u.root.parentElement.parentElement;
  const lw = legendWidth(plotEl);
  plotEl.classList.toggle('side-legend', lw > 0);
  if (lg && lw) {
    lg.style.maxHeight = `${u.height}px`;
    lg.style.width = `${lw}px`;
    u.root.style.gridTemplateColumns = `auto ${lw}px`;
  } else if (lg) {
    lg.style.maxHeight = '';
    lg.style.width = '';
    u.root.style.gridTemplateColumns = '';
  }
}

const lw = (w) => (app.projector ? w * 2 : w);

function makeSeries(cur, pins, kind) {
  const s = [{ label: XAXES[app.view.x].label, value: fmtLegend }];
  const line = (label, stroke, extra = {}) => ({ label, stroke, width: lw(2), value: fmtLegend, spanGaps: false, points: { show: false }, ...extra });
  const marks = (label, stroke, shape) => ({
    label, stroke, fill: stroke, value: fmtLegend, paths: () => null,
    points: { show: true, size: 9, stroke, fill: shape === 'hollow' ? '#fff' : stroke, width: 2 },
  });
  if (kind === 'response') {
    s.push(line('with drag', C_DRAG));
    s.push(line('no drag', C_NODRAG, { dash: [6, 4] }));
    s.push(marks('not converged', C_NOT_CONVERGED, 'hollow'));
    s.push(marks('resonance', C_INK, 'solid'));
    pins.forEach((p) => s.push(line(`${p.label}`, p.color + 'b0', { width: lw(1.6) })));
    // The sea state's linearised transfer (sea.js), last so the pins keep their places.
    s.push(line(SEA_LABEL, C_GREEN, { dash: [2, 3], width: lw(2.2) }));
  } else {
    s.push(line('R', C_DRAG));
    s.push(line('T', C_GREEN));
    s.push(line('R² + T²', C_GREY, { width: lw(1.5), dash: [2, 3] }));
    s.push(line('R no drag', C_DRAG + '80', { width: lw(1.2), dash: [6, 4] }));
    s.push(line('T no drag', C_GREEN + '80', { width: lw(1.2), dash: [6, 4] }));
    pins.forEach((p) => {
      s.push(line(`R ${p.label}`, p.color + 'b0', { width: lw(1.6) }));
      s.push(line(`T ${p.label}`, p.color + 'b0', { width: lw(1.2), dash: [3, 3] }));
    });
  }
  return s;
}

function buildData(kind) {
  const cur = app.current;
  const tables = [];
  if (kind === 'response') {
    tables.push(table(cur.points, cur.state, [(p) => p.response, (p) => p.response_no_drag, markNotConverged, markResonance]));
    for (const p of app.pins) tables.push(table(p.points, p.state, [(q) => q.response]));
    const sea = app.seaTransfer ? app.seaTransfer(cur.points, cur.inputs) : cur.points.map(() => null);
    const seaAt = new Map(cur.points.map((p, i) => [p, sea[i]]));
    tables.push(table(cur.points, cur.state, [(p) => seaAt.get(p)]));
  } else {
    tables.push(table(cur.points, cur.state, [(p) => p.reflection, (p) => p.transmission, RT, (p) => p.reflection_no_drag, (p) => p.transmission_no_drag]));
    for (const p of app.pins) tables.push(table(p.points, p.state, [(q) => q.reflection, (q) => q.transmission]));
  }
  return tables.length === 1 ? tables[0] : joinTables(tables);
}

function axisFont() {
  return app.projector ? { font: 'bold 17px system-ui, sans-serif', labelFont: 'bold 18px system-ui, sans-serif', size: 58, labelSize: 26, stroke: C_INK } : {};
}

function makePlot(kind, el, data) {
  const ax = axisFont();
  const opts = {
    ...size(el.querySelector('.canvas-box')),
    title: kind === 'response' ? 'Surge response |S|/A' : 'Reflection R and transmission T',
    series: makeSeries(app.current, app.pins, kind),
    scales: { x: { time: false }, y: { range: (u, min, max) => [0, Math.max(kind === 'response' ? 0.5 : 1.05, max * 1.05)] } },
    axes: [{ label: XAXES[app.view.x].label, ...ax }, { label: kind === 'response' ? '|S|/A' : 'R, T', ...ax }],
    cursor: { drag: { x: true, y: false } },
    plugins: [markerPlugin()],
  };
  const u = chart(el.querySelector('.canvas-box'), opts, data);
  fitLegend(u);
  return u;
}

function makeProfilePlot(el, data) {
  const ax = axisFont();
  const opts = {
    ...size(el.querySelector('.canvas-box')),
    title: 'Tether deflection |χ(z)|',
    series: [
      { label: 'z (m)', value: fmtLegend },
      { label: 'tether 1', stroke: C_DRAG, width: lw(2), value: fmtLegend },
      { label: 'tether 2', stroke: C_RED, width: lw(2), dash: [6, 4], value: fmtLegend },
    ],
    scales: { x: { time: false, ori: 1, dir: 1 }, y: { ori: 0, dir: 1, range: (u, min, max) => [0, max > 0 ? max * 1.08 : 1] } },
    axes: [{ label: 'z (m)', side: 3, ...ax }, { label: '|χ| (m)', side: 2, ...ax }],
    cursor: { drag: { x: true, y: false } },
  };
  const u = chart(el.querySelector('.canvas-box'), opts, data);
  fitLegend(u);
  return u;
}

function profileData() {
  const pr = app.current && app.current.profile;
  if (!pr) return [[], [], []];
  return [pr.z.slice(), pr.tether1.map(clean), pr.tether2.map(clean)];
}

/** Redraws the curve plots from app.current (rebuild: new series or sizes). */
export function redraw(rebuild) {
  if (!app.current) return;
  const t0 = performance.now();
  try {
    redrawPlots(rebuild);
  } finally {
    const ms = performance.now() - t0;
    debug.maxRedrawMs = Math.max(debug.maxRedrawMs, ms);
    debug.lastRedrawMs = ms;
  }
}

function redrawPlots(rebuild) {
  const shape = `${app.view.x}|${app.projector}|${app.pins.map((p) => p.label).join('\u0001')}`;
  if (shape !== app.plotShape) rebuild = true;
  for (const kind of ['response', 'rt']) {
    const data = buildData(kind);
    if (rebuild || !app.plots[kind]) {
      if (app.plots[kind]) app.plots[kind].destroy();
      app.plots[kind] = makePlot(kind, document.getElementById(`plot-${kind}`), data);
    } else {
      app.plots[kind].setData(data);
    }
  }
  drawProfile(rebuild);
  // The pin list changes with the pins only (the shape holds their labels).
  if (rebuild || shape !== app.plotShape) updatePinList();
  app.plotShape = shape;
  debug.redraws += 1;
  updateNotes();
}

// The profile plot is redrawn when its profile changes (a new curve keeps
// the previous profile until its own arrives: nothing to draw then).
function drawProfile(rebuild) {
  const source = app.current && app.current.profile;
  if (rebuild && app.plots.profile) {
    app.plots.profile.destroy();
    app.plots.profile = null;
  }
  if (!app.plots.profile) app.plots.profile = makeProfilePlot($('#plot-profile'), profileData());
  else if (app.plots.profile.tlpSource !== source) app.plots.profile.setData(profileData());
  app.plots.profile.tlpSource = source;
}

/** Redraws the profile plot and its caption only (the profile arrives after its curve). */
export function redrawProfile() {
  if (!app.current) return;
  drawProfile(false);
  updateNotes();
}

function updateNotes() {
  const cur = app.current;
  const pts = cur.points;
  const nc = pts.filter((p) => p.status === 'not_converged').length;
  const res = pts.filter((p) => p.status === 'tether_resonance').length;
  const bad = pts.filter((p) => p.status !== 'tether_resonance' && [p.response, p.reflection, p.transmission].some((v) => v == null || !Number.isFinite(v))).length;
  const msgs = [];
  if (nc) msgs.push(`${nc} point${nc > 1 ? 's' : ''} where the drag iteration did not converge (hollow red circles).`);
  if (res) msgs.push(`${res} tether string resonance point${res > 1 ? 's' : ''}: no bounded response without tether damping (black dots on the axis).`);
  if (bad) msgs.push(`${bad} point${bad > 1 ? 's' : ''} with no finite value (left as gaps).`);
  if (pts.some((p) => p.gap_truncated)) msgs.push('Drag results not converged in the gap modes: inset below 20ℓ/(50 000π), tether flow cut at 1200 modes.');
  const pr = cur.profile;
  const prof = $('#profile-caption');
  if (pr) {
    prof.textContent = `T = ${(+pr.period.toPrecision(5))} s, |S| = ${(+pr.surge.toPrecision(4))} m (click a curve for another T)`;
  } else if (cur.profileError) {
    prof.textContent = `at T = ${+cur.profileError.period.toPrecision(6)} s: ${cur.profileError.message}`;
  }
  $('#point-notes').textContent = msgs.join(' ');
  let above = null;
  for (const p of pts) {
    if (p.response != null && p.response_no_drag != null && p.response > p.response_no_drag * (1 + 1e-9)) {
      if (!above || p.period < above) above = p.period;
    }
  }
  $('#drag-note-live').textContent = above != null
    ? ` Here the drag curve is above the no-drag one from T ≈ ${(+above.toPrecision(3))} s.`
    : '';
}

function updatePinList() {
  const ul = $('#pin-list');
  ul.innerHTML = '';
  for (const p of app.pins) {
    const li = document.createElement('li');
    li.innerHTML = `<span class="swatch" style="background:${p.color}"></span>`;
    li.appendChild(document.createTextNode(p.label));
    ul.appendChild(li);
  }
  $('#clear-pins').disabled = app.pins.length === 0;
}

export function resizePlots() {
  for (const kind of ['response', 'rt', 'profile']) {
    const u = app.plots[kind];
    if (u) {
      u.setSize(size(document.getElementById(`plot-${kind}`).querySelector('.canvas-box')));
      fitLegend(u);
    }
  }
}
