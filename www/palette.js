// The page's one palette: every colour of the plots, the views and the
// scene's curves, by what it shows. The scene's drawing of water, sea bed
// and platform keeps its own neutral fills (scene.js).
export const C_DRAG = '#1f4e9c'; // with tether drag; R; the first of a series
export const C_NODRAG = '#e67e22'; // without tether drag
export const C_GREEN = '#2e8b57'; // T; the wave spectrum; the sea state's transfer
export const C_RED = '#c0392b'; // tether 2; absorbed energy; the second period
export const C_PURPLE = '#8e44ad'; // radiation damping
export const C_ORANGE = '#d35400'; // excitation force
export const C_GREY = '#777'; // R² + T²
export const C_NOT_CONVERGED = '#d62728';
export const C_INK = '#000'; // resonance marks, projector axes
export const C_AXIS = '#1b1f24';
export const MARKER = 'rgba(0,0,0,0.45)';
export const MARKER_STRONG = 'rgba(0,0,0,0.8)';
export const MARKER_PAPER_N = 'rgba(0,0,0,0.55)';
export const MARKER_OWN_N = 'rgba(179,89,0,0.9)';
export const PIN_COLORS = ['#8e44ad', '#16a085', '#c0392b', '#2c3e50', '#d35400', '#7f8c8d', '#27ae60', '#b7950b', '#1f618d', '#a04000'];
// The convergence view's three periods.
export const PERIOD_COLORS = [C_DRAG, C_RED, C_GREEN];
