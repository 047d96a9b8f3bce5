// tlp-surge page entry: wiring only (the solver client, the controls, the
// plots, the views, export, the URL hash).
import { SolverClient, urlWorkerCount } from './client.js';
import { app, debug, $, begin, end, on, emit, setSolverFields } from './state.js';
import { redraw, resizePlots } from './plots.js';
import { mountScene, togglePlay } from './scene.js';
import { mountViews } from './views.js';
import { mountSea, startSeaLane } from './sea.js';
import { buildControls, mountButtons, mountKeys, loadHash, pickPeriod } from './controls.js';
import { buildCsv, mountExport } from './export.js';
import { mountSeaScene } from './scene-sea.js';
import { mountRecorder } from './scene-record.js';
import { mountPrint } from './print.js';

debug.csv = () => buildCsv();
app.pickPeriod = pickPeriod;

/** Projector mode: larger type, thick lines, high contrast, scene + response only. */
function setProjector(on) {
  app.projector = on;
  document.body.classList.toggle('projector', on);
  $('#projector').setAttribute('aria-pressed', String(on));
  redraw(true);
  resizePlots();
  emit('projector', on);
  debug.projector = on;
}

async function main() {
  const params = new URLSearchParams(location.search);
  const mode = params.has('direct') || localStorage.getItem('tlpDirect') === '1' ? 'direct' : 'worker';
  debug.mode = mode;
  // ?idle=sea,convergence (?idle alone: both) leaves those views without
  // work (the sea view is not mounted, the convergence sweep never runs):
  // for tests that do not look at them. Without it every view runs.
  const idleViews = new Set(params.has('idle') ? (params.get('idle') || 'sea,convergence').split(',') : []);
  debug.idleViews = [...idleViews];
  $('#mode').textContent = mode === 'direct' ? 'main thread (?direct)' : 'Web Workers';
  mountButtons();
  mountExport();
  mountScene();
  mountSeaScene();
  mountRecorder();
  mountPrint();
  mountKeys({ togglePlay: () => togglePlay(), toggleProjector: () => setProjector(!app.projector) });
  $('#projector').addEventListener('click', () => setProjector(!app.projector));
  if (params.has('projector')) setProjector(true);
  mountViews({
    onResult: (cb) => on('result', cb),
    selectedPeriod: () => app.view.at,
    onPeriod: (cb) => on('period', cb),
    // The views' requests wait until the curves have rested (client.js).
    request: (req) => app.client.request(req, { background: true }),
    projector: () => app.projector,
    convergence: !idleViews.has('convergence'),
  });
  // The sea-state view goes first among the views (it prepends itself).
  if (!idleViews.has('sea')) mountSea();
  window.addEventListener('hashchange', () => {
    if (location.hash !== app.lastHash) loadHash();
  });
  let rt = 0;
  window.addEventListener('resize', () => { clearTimeout(rt); rt = setTimeout(resizePlots, 100); });
  begin();
  try {
    const seaLane = idleViews.has('sea') ? Promise.resolve() : startSeaLane();
    app.client = await SolverClient.create(mode, { workers: urlWorkerCount() });
    await seaLane.catch(() => null); // the sea view reports its own failure
    if (app.client.workers) {
      const n = app.client.workers.length;
      $('#mode').textContent = `${n} Web Worker${n > 1 ? 's' : ''}, each solving part of the periods`;
    }
    debug.client = app.client;
    // The defaults, units and help of the parameters are the solver's own
    // (its table of fields and its material presets), so the controls are
    // built once it has loaded.
    setSolverFields(app.client.fields, app.client.materials);
    buildControls();
    debug.ready = true;
    await loadHash();
  } catch (e) {
    $('#error').hidden = false;
    $('#error').textContent = `The solver failed to start: ${e.message}`;
    throw e;
  } finally {
    end();
  }
}

// Offline after the first visit (sw.js); not from file:// (dist), where
// service workers do not run.
function registerServiceWorker() {
  if (!('serviceWorker' in navigator) || globalThis.__TLP_DIST || !/^https?:$/.test(location.protocol)) return;
  navigator.serviceWorker.register('sw.js').then(
    (reg) => { debug.serviceWorker = reg; },
    (e) => { debug.serviceWorkerError = String(e && e.message || e); },
  );
}

registerServiceWorker();
main();
