// Record and Snapshot: the scene (and, in sea-state mode, the time trace and
// histogram beside it) saved as a WebM video (canvas.captureStream +
// MediaRecorder) or as a PNG.
//
// The picture is composed on one canvas of its own after each scene frame
// (scene.js onSceneFrame), and each composed frame is handed to the stream
// (captureStream(0) + requestFrame), so the video holds exactly the frames
// the page drew, at their wall-clock times.
//
// Length: in regular-wave mode one, two or four periods of simulated time,
// started at t = 0 (phase zero) and stopped at the frame nearest t = nT
// (halfFrame), so the video loops; its wall duration is n·T / speed. In
// sea-state mode a chosen wall duration (s), stopped the same way. Where the browser has no
// MediaRecorder, no canvas captureStream or no WebM codec, the Record
// button is disabled and the reason is shown beside it.
import { app, debug, $ } from './state.js';
import { onSceneFrame, sceneClock, togglePlay, setSceneTime } from './scene.js';
import { download } from './export.js';
import { seaPanelCanvases, seaMode } from './scene-sea.js';

// VP8 first: its encoder is the lighter one, so frames keep their capture times on a busy machine.
const WEBM_TYPES = ['video/webm;codecs=vp8', 'video/webm;codecs=vp9', 'video/webm'];
const PERIODS = [1, 2, 4];
const SEA_SECONDS = [5, 10, 30, 60];
// After the last frame, the time the encoder is given to take the frames still queued.
const FLUSH_MS = 1000;

const rec = {
  recorder: null,
  canvas: null,
  track: null,
  until: null, // stop test: (clock) => true when the next frame is past the request
  frames: 0,
  t0: null, // wall time (ms) of the first recorded frame
  requested: 0, // requested wall duration (s)
  wasPlaying: true,
  last: null, // {bytes, requested_s, frames, wall_s, mime} of the last recording
  unsupported: null, // why the browser cannot record, or null
};

/** Why this browser cannot record WebM from a canvas, or null. */
function whyNot() {
  if (typeof MediaRecorder === 'undefined') return 'this browser has no MediaRecorder';
  if (!HTMLCanvasElement.prototype.captureStream) return 'this browser cannot capture a canvas as a stream';
  if (!WEBM_TYPES.some((t) => MediaRecorder.isTypeSupported(t))) return 'this browser has no WebM video codec';
  return null;
}

/** The picture to save: the scene, and in sea mode its panel's plots to the right. */
function compose(out) {
  const scene = $('#scene');
  const extra = seaMode() ? seaPanelCanvases().filter((c) => c.width > 1 && c.offsetParent !== null) : [];
  const w = scene.width + extra.reduce((a, c) => a + c.width, 0);
  const h = Math.max(scene.height, ...extra.map((c) => c.height));
  // Even sizes (video encoders want them); fixed for a recording once started.
  if (!rec.recorder) {
    out.width = w + (w % 2);
    out.height = h + (h % 2);
  }
  const ctx = out.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.drawImage(scene, 0, 0);
  let x = scene.width;
  for (const c of extra) {
    ctx.drawImage(c, x, 0);
    x += c.width;
  }
  return out;
}

function lengthOptions() {
  const sel = $('#rec-length');
  const sea = seaMode();
  const opts = sea ? SEA_SECONDS.map((s) => [String(s), `${s} s`]) : PERIODS.map((n) => [String(n), `${n} T loop`]);
  const keep = sel.dataset.mode === String(sea) ? sel.value : null;
  sel.innerHTML = '';
  for (const [v, label] of opts) sel.appendChild(new Option(label, v));
  sel.value = keep && opts.some(([v]) => v === keep) ? keep : opts[sea ? 1 : 0][0];
  sel.dataset.mode = String(sea);
}

function status(text) {
  $('#rec-status').textContent = text;
}

/** Starts a recording of the chosen length. */
function startRecording() {
  if (rec.recorder || rec.unsupported) return;
  const clock = sceneClock();
  const field = clock.field;
  const n = Number($('#rec-length').value);
  if (seaMode()) {
    rec.requested = n;
    rec.until = (now) => (now - rec.t0) / 1000 + halfFrame() >= n;
  } else {
    if (!field) {
      status('Record: no scene yet');
      return;
    }
    // n periods of simulated time from phase zero: a loop.
    const T = field.period;
    rec.requested = (n * T) / clock.speed;
    rec.until = () => clock.t + halfFrame() * clock.speed >= n * T - 1e-9;
  }
  // A loop starts at phase zero, drawn before the first frame is taken.
  if (!seaMode()) setSceneTime(0, { now: true });
  rec.canvas = compose(document.createElement('canvas'));
  const stream = rec.canvas.captureStream(0);
  rec.track = stream.getVideoTracks()[0];
  const mime = WEBM_TYPES.find((t) => MediaRecorder.isTypeSupported(t));
  const chunks = [];
  const recorder = new MediaRecorder(stream, { mimeType: mime, videoBitsPerSecond: 4e6 });
  recorder.ondataavailable = (e) => { if (e.data && e.data.size) chunks.push(e.data); };
  recorder.onstop = () => finish(new Blob(chunks, { type: 'video/webm' }), mime);

  rec.recorder = recorder;
  rec.frames = 0;
  rec.stopping = 0;
  rec.times = []; // wall time (s) of each recorded frame from the start
  rec.wasPlaying = clock.playing;
  clock.recording = true; // every frame drawn, even while a curve is solved
  // The video's time runs from start() (Chromium stamps frames from there,
  // the first at zero): the first frame is handed over at once.
  recorder.start();
  rec.t0 = performance.now();
  addFrame(rec.t0);
  togglePlay(true);
  $('#scene-record').textContent = 'Stop';
  $('#scene-record').setAttribute('aria-pressed', 'true');
  status(`recording ${fmtS(rec.requested)} s…`);
}

/**
 * Half the mean frame interval so far (s): a recording stops at the frame
 * nearest its requested end, when the next one would end past it by more
 * than half a frame.
 */
function halfFrame() {
  return rec.frames > 1 ? rec.times[rec.times.length - 1] / (rec.frames - 1) / 2 : 0;
}

const fmtS = (s) => (+s.toPrecision(3)).toString();

/** After each scene frame: compose it into the recording, or stop when the request is met. */
function onFrame() {
  if (!rec.recorder || rec.recorder.state !== 'recording' || rec.stopping) return;
  const now = performance.now();
  if (rec.until(now)) {
    // The frames handed over last are still being encoded: no more frames,
    // and the recorder stops once they are in (stop() drops pending ones).
    rec.wall = (now - rec.t0) / 1000;
    rec.stopping = setTimeout(stopRecording, FLUSH_MS);
    return;
  }
  addFrame(now);
}

function addFrame(now) {
  compose(rec.canvas);
  rec.track.requestFrame();
  rec.frames += 1;
  rec.times.push((now - rec.t0) / 1000);
}

function stopRecording() {
  if (!rec.recorder || rec.recorder.state === 'inactive') return;
  clearTimeout(rec.stopping);
  if (!rec.stopping) rec.wall = (performance.now() - rec.t0) / 1000;
  rec.stopping = 0;
  rec.recorder.stop();
  rec.track.stop();
}

function finish(blob, mime) {
  sceneClock().recording = false;
  rec.last = { bytes: blob.size, requested_s: rec.requested, frames: rec.frames, wall_s: rec.wall, mime, times: rec.times };
  debug.recording = rec.last;
  rec.recorder = null;
  rec.track = null;
  if (!rec.wasPlaying) togglePlay(false);
  $('#scene-record').textContent = 'Record';
  $('#scene-record').setAttribute('aria-pressed', 'false');
  status(`saved ${rec.frames} frames, ${fmtS(rec.wall)} s, ${Math.round(blob.size / 1024)} kB`);
  download(seaMode() ? 'tlp-sea.webm' : 'tlp-scene.webm', blob);
}

function snapshot() {
  compose(document.createElement('canvas')).toBlob((b) => download(seaMode() ? 'tlp-sea.png' : 'tlp-scene.png', b), 'image/png');
}

/** Wires the Record and Snapshot buttons (disabled with the reason where recording is impossible). */
export function mountRecorder() {
  rec.unsupported = whyNot();
  const button = $('#scene-record');
  if (rec.unsupported) {
    button.disabled = true;
    button.title = `Recording is not available: ${rec.unsupported}`;
    status(`Record unavailable: ${rec.unsupported}`);
  }
  button.addEventListener('click', () => (rec.recorder ? stopRecording() : startRecording()));
  $('#scene-snapshot').addEventListener('click', snapshot);
  lengthOptions();
  document.addEventListener('scene-mode', () => {
    stopRecording();
    lengthOptions();
  });
  onSceneFrame(onFrame);
  window.tlpRecord = {
    unsupported: () => rec.unsupported,
    last: () => rec.last,
    recording: () => !!rec.recorder,
    projector: () => app.projector,
  };
}
