// The page's wiring: what the user does → API calls → state → redraw. Drawing lives in
// track_map.js / profile_plot.js, the HTTP details in api.js, the event stream in job_watch.js.
import { api, ApiError, raceLineUrl, setToken, token } from './api.js';
import { rampGradientCss } from './colormap.js';
import { extent } from './canvas.js';
import { renderJobsTable } from './jobs_table.js';
import { watchJob } from './job_watch.js';
import { drawProfile } from './profile_plot.js';
import { parseSimLog } from './sim_log.js';
import { drawTrackMap } from './track_map.js';

const $ = (id) => document.getElementById(id);

// What is on screen. A new track clears the race line and the simulation drawn on the old one.
const state = {
  track: null, // GET /v1/tracks/{id}, with geometry
  ltoJob: null, // the succeeded LTO job whose race line is drawn
  raceLine: null, // its points (GET /v1/jobs/{id}/raceline?format=json)
  speedRange: null,
  simLog: null, // {s, vx, x, y} of the simulation drawn
  busy: false, // a job started here is running
};

// ---- messages -------------------------------------------------------------------------------

// API errors are shown in the API's words: its problem title and detail, untouched.
function showError(error) {
  const problem = error instanceof ApiError ? error.problem : null;
  $('error-title').textContent = problem ? problem.title || 'Error' : 'Error';
  $('error-detail').textContent = problem ? problem.detail || '' : String(error.message || error);
  $('error').hidden = false;
}

function clearError() {
  $('error').hidden = true;
}

// Runs an action of the user's; any failure lands in the error banner.
function guarded(action) {
  return async (...args) => {
    clearError();
    try {
      await action(...args);
    } catch (e) {
      showError(e);
    }
  };
}

// ---- drawing --------------------------------------------------------------------------------

let redrawQueued = false;
function redraw() {
  if (redrawQueued) return;
  redrawQueued = true;
  requestAnimationFrame(() => {
    redrawQueued = false;
    const driven = state.simLog ? { x: state.simLog.x, y: state.simLog.y } : null;
    drawTrackMap($('track-map'), { ...state, driven });
    drawProfile($('profile'), state);
    $('speed-legend').hidden = !state.raceLine;
    for (const key of document.querySelectorAll('.key-lto')) key.hidden = !state.raceLine;
    for (const key of document.querySelectorAll('.key-sim')) key.hidden = !state.simLog;
    if (state.speedRange) {
      $('legend-min').textContent = state.speedRange[0].toFixed(1);
      $('legend-max').textContent = state.speedRange[1].toFixed(1);
    }
  });
}

// ---- tracks and vehicles --------------------------------------------------------------------

async function loadTracks(selectedId) {
  const { items } = await api.tracks();
  const select = $('track-select');
  select.replaceChildren(new Option(items.length ? '— pick a track —' : '— none yet —', ''));
  for (const t of items) select.append(new Option(`${t.name} (#${t.id}, ${t.format})`, t.id));
  if (selectedId) select.value = String(selectedId);
  return items;
}

async function selectTrack(id) {
  state.track = null;
  state.ltoJob = state.raceLine = state.speedRange = state.simLog = null;
  showLapTime(null);
  $('start-sim').disabled = true;
  $('track-facts').textContent = '';
  if (id) {
    state.track = await api.track(id);
    const f = state.track.facts;
    $('track-facts').textContent =
      `${f.length_m.toFixed(1)} m long, ${f.min_width_m.toFixed(2)}–${f.max_width_m.toFixed(2)} m ` +
      `wide, tightest radius ${f.min_radius_m ? f.min_radius_m.toFixed(1) + ' m' : '–'}`;
    $('track-select').value = String(id);
  }
  $('start-lto').disabled = !state.track || state.busy;
  redraw();
}

async function uploadTrack(file) {
  if (!file) return;
  const track = await api.uploadTrack(file);
  await loadTracks(track.id);
  await selectTrack(track.id);
}

async function loadVehicles(selectedId) {
  const { items } = await api.vehicles();
  const select = $('vehicle-select');
  select.replaceChildren();
  for (const v of items) {
    select.append(new Option(`${v.name}${v.is_default ? ' (default)' : ''} #${v.id}`, v.id));
  }
  const chosen = selectedId || (items.find((v) => v.is_default) || items[0] || {}).id;
  if (chosen) select.value = String(chosen);
}

async function uploadVehicle(file) {
  if (!file) return;
  const vehicle = await api.uploadVehicle(file);
  await loadVehicles(vehicle.id);
}

// ---- jobs -----------------------------------------------------------------------------------

function progressText(kind, d) {
  switch (kind) {
    case 'queued':
      return 'queued';
    case 'started':
      return `running (attempt ${d.attempt ?? 1})`;
    case 'iteration':
      return `Ipopt iteration ${d.iteration}: objective ${Number(d.objective).toFixed(3)}, ` +
        `primal infeasibility ${Number(d.inf_pr).toExponential(1)}`;
    case 'progress':
      return `t = ${d.sim_time_s.toFixed(1)} s, s = ${d.s_m.toFixed(0)} m, ` +
        `${d.laps_completed} lap(s) done`;
    default:
      return kind;
  }
}

// Starts a job and follows it; resolves with the final job JSON.
async function runJob(request, bar, status, estimate) {
  state.busy = true;
  $('start-lto').disabled = $('start-sim').disabled = true;
  bar.value = 0;
  status.textContent = 'submitting…';
  try {
    const job = await api.createJob(request);
    refreshJobs();
    status.textContent = `job #${job.id} queued`;
    const done = await watchJob(
      job.id,
      (kind, data, fraction) => {
        if (fraction != null) bar.value = fraction;
        status.textContent = `job #${job.id}: ${progressText(kind, data)}`;
      },
      estimate,
    );
    status.textContent = `job #${done.id} ${done.state}` + (done.error ? `: ${done.error}` : '');
    return done;
  } finally {
    state.busy = false;
    $('start-lto').disabled = !state.track;
    $('start-sim').disabled = !state.ltoJob;
    refreshJobs();
  }
}

function showLapTime(seconds) {
  $('lap-time').textContent = seconds == null ? '–' : `${seconds.toFixed(3)} s`;
}

async function showLto(job) {
  const line = await api.raceLine(job.id);
  state.ltoJob = job;
  state.raceLine = line.points;
  state.speedRange = extent(line.points.map((p) => p.vx));
  state.simLog = null;
  $('sim-laps').textContent = '–';
  showLapTime(line.lap_time_s);
  $('download-tum').href = raceLineUrl(job.id, 'tum');
  $('download-tum').download = `pitwall-job-${job.id}-raceline.csv`;
  $('download-json').href = raceLineUrl(job.id, 'json');
  $('download-json').download = `pitwall-job-${job.id}-raceline.json`;
  $('downloads').hidden = false;
  $('start-sim').disabled = state.busy;
  redraw();
}

async function startLto() {
  const job = await runJob(
    { type: 'lto', track_id: state.track.id, vehicle_id: Number($('vehicle-select').value) },
    $('lto-progress'),
    $('lto-status'),
  );
  if (job.state === 'succeeded') await showLto(job);
}

// A failed simulation (the car left the track) still has a log: it is drawn as far as it got.
async function showSim(job) {
  const r = job.result || {};
  const laps = (r.lap_times_s || []).map((t) => `${t.toFixed(3)} s`);
  $('sim-laps').textContent = laps.length ? laps.join(', ') : 'no lap completed';
  state.simLog = parseSimLog(await api.simLog(job.id));
  redraw();
}

async function startSim() {
  const lto = state.ltoJob;
  state.simLog = null; // the last simulation's line would pass for this one's
  $('sim-laps').textContent = '–';
  redraw();
  const job = await runJob(
    { type: 'sim', lto_job_id: lto.id, vehicle_id: lto.vehicle_id },
    $('sim-progress'),
    $('sim-status'),
    { expectedSimTime: 1.1 * lto.result.lap_time_s }, // one lap, as the worker estimates it
  );
  if (job.result) await showSim(job);
}

// Re-opens a finished job from the table on its own track.
async function openJob(job) {
  const lto = job.type === 'lto' ? job : await api.job(job.lto_job_id);
  if (!state.track || state.track.id !== job.track_id) await selectTrack(job.track_id);
  await showLto(lto);
  $('lto-progress').value = 1;
  $('lto-status').textContent = `job #${lto.id} ${lto.state}`;
  if (job.type === 'sim') {
    $('sim-progress').value = job.progress;
    $('sim-status').textContent = `job #${job.id} ${job.state}` + (job.error ? `: ${job.error}` : '');
    await showSim(job);
  }
}

let trackNames = new Map();
async function refreshJobs() {
  try {
    const [{ items: jobs }, { items: tracks }] = await Promise.all([api.jobs(), api.tracks()]);
    trackNames = new Map(tracks.map((t) => [t.id, t.name]));
    renderJobsTable($('jobs-body'), jobs, trackNames, guarded(openJob));
  } catch (e) {
    showError(e);
  }
}

// ---- wiring ---------------------------------------------------------------------------------

function wireDropZone(zone, onFile) {
  zone.addEventListener('dragover', (ev) => {
    ev.preventDefault();
    zone.classList.add('over');
  });
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (ev) => {
    ev.preventDefault();
    zone.classList.remove('over');
    onFile(ev.dataTransfer.files[0]);
  });
  // A file dropped beside the zone would make the browser leave the page to show it.
  window.addEventListener('dragover', (ev) => ev.preventDefault());
  window.addEventListener('drop', (ev) => ev.preventDefault());
}

function init() {
  $('legend-ramp').style.background = rampGradientCss();
  $('token').value = token();
  $('token').addEventListener('change', (ev) => setToken(ev.target.value.trim()));
  $('error-close').addEventListener('click', clearError);

  const uploadTrackFromInput = guarded(async (ev) => {
    await uploadTrack(ev.target.files[0]);
    ev.target.value = ''; // so choosing the same file again uploads again
  });
  $('track-file').addEventListener('change', uploadTrackFromInput);
  wireDropZone($('drop-zone'), guarded(uploadTrack));
  $('track-select').addEventListener('change', guarded((ev) => selectTrack(ev.target.value)));
  $('vehicle-file').addEventListener(
    'change',
    guarded(async (ev) => {
      await uploadVehicle(ev.target.files[0]);
      ev.target.value = '';
    }),
  );
  $('start-lto').addEventListener('click', guarded(startLto));
  $('start-sim').addEventListener('click', guarded(startSim));
  $('refresh-jobs').addEventListener('click', refreshJobs);

  new ResizeObserver(redraw).observe($('track-map'));
  guarded(async () => {
    await Promise.all([loadTracks(), loadVehicles()]);
    await refreshJobs();
    document.body.dataset.ready = 'true'; // tests wait for this instead of sleeping
  })();
}

init();
