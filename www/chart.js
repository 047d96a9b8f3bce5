// The page's one uPlot wrapper (the only module that imports uPlot): a
// plot in a box with the page's common options (a numeric x scale, a live
// legend, no zoom drag unless asked), and the join of curves on different
// x grids. Used by the curve plots (plots.js) and the views (views-plot.js).
import uPlot from './vendor/uPlot.esm.js';

/**
 * A uPlot of `data` in `box` (emptied first): `opts` are uPlot's, with
 * `scales.x.time` false, `legend.live` and no cursor drag by default.
 */
export function chart(box, opts, data) {
  box.innerHTML = '';
  const scales = { ...opts.scales, x: { time: false, ...(opts.scales && opts.scales.x) } };
  return new uPlot({
    legend: { live: true },
    cursor: { drag: { x: false, y: false } },
    ...opts,
    scales,
  }, data, box);
}

/**
 * Curves on different x grids as one table; real gaps (null: a tether
 * resonance) stay gaps, the alignment fill between grids is spanned.
 */
export function joinTables(tables) {
  return uPlot.join(tables);
}
