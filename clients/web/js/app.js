// The page's wiring: what the user does → API calls → state → redraw. Drawing lives in
// track_map.js / profile_plot.js, the HTTP details in api.js, the event stream in job_watch.js.
import { addressOf, parseAddress, showAddress } from './address.js';
import { api, ApiError, downloadFile, raceLineUrl, setToken, token } from './api.js';
import { rampGradientCss } from './colormap.js';
import { extent } from './canvas.js';
import {
  clearErrorsOnEdit,
  clearFieldErrors,
  fillDefaults,
  placeFieldError,
  readOptions,
  placeUnreadableNumbers,
} from './job_options_form.js';
import { drawComparePlot, LINE_COLORS } from './compare_plot.js';
import { renderJobsTable } from './jobs_table.js';
import { renderSensitivityTable } from './sensitivity_table.js';
import {
  drawIntervals,
  drawResiduals,
  parseResiduals,
  renderIdentifyTable,
  renderResidualTable,
} from './identify_view.js';
import { drawGG, drawLapChannels, readout } from './lap_analysis_plot.js';
import { watchJob } from './job_watch.js';
import { drawProfile } from './profile_plot.js';
import { drawSweepPlot } from './sweep_plot.js';
import { wireSZoom } from './s_zoom.js';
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
  compare: null, // {data (GET /v1/compare), lineA, lineB (points)} while comparing
  // The lap analysis of the job shown (GET /v1/jobs/{id}/analysis): {data, jobId, cursor (s or
  // null)}.
  analysis: null,
  // The s range every plot over s shows (profile, comparison, lap analysis), null for the whole
  // lap: zoomed in one, zoomed in all; kept when the lap or the comparison changes.
  sRange: null,
  sweep: null, // {job, table (GET /v1/jobs/{id}/result)} of the sweep shown
  // The identify job shown: {job, residuals (parsed GET /v1/jobs/{id}/residuals) or null}.
  identify: null,
};
// What each plot over s last drew: mouse x → s (s_zoom.js).
const plotGeometry = { profile: null, compare: null, analysis: null };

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

function shownRange(length) {
  return state.sRange || [0, length];
}

let redrawQueued = false;
function redraw() {
  if (redrawQueued) return;
  redrawQueued = true;
  requestAnimationFrame(() => {
    redrawQueued = false;
    const driven = state.simLog ? { x: state.simLog.x, y: state.simLog.y } : null;
    const c = state.compare;
    const compared = c
      ? {
        lines: [
          { points: c.lineA, color: LINE_COLORS.a },
          { points: c.lineB, color: LINE_COLORS.b },
        ],
        sectors: c.data.largest_sectors,
      }
      : null;
    drawTrackMap($('track-map'), { ...state, driven, compared });
    $('sweep-view').hidden = !state.sweep;
    const fit = state.identify;
    $('identify-view').hidden = !fit;
    if (fit && fit.job.result && fit.job.result.identification) {
      drawIntervals($('identify-intervals'), fit.job.result.identification);
    }
    $('identify-residuals').hidden = !(fit && fit.residuals);
    if (fit && fit.residuals) drawResiduals($('identify-residuals'), fit.residuals);
    if (state.sweep) $('sweep-caption').textContent = drawSweepPlot($('sweep-plot'), state.sweep.table);
    $('compare-view').hidden = !c;
    $('profile-view').hidden = Boolean(c);
    const length = state.track ? state.track.facts.length_m : 0;
    if (c) {
      plotGeometry.compare = drawComparePlot($('compare-plot'), c.data, shownRange(c.data.track_length_m));
    } else {
      plotGeometry.profile = drawProfile($('profile'), state, shownRange(length));
    }
    const a = state.analysis;
    $('analysis-view').hidden = !a || Boolean(c);
    if (a && !c) {
      plotGeometry.analysis = drawLapChannels($('analysis-plot'), a.data,
        { range: shownRange(a.data.track_length_m), cursor: a.cursor });
      drawGG($('gg-plot'), a.data.gg);
    }
    $('speed-legend').hidden = !state.raceLine || Boolean(c);
    for (const key of document.querySelectorAll('.key-lto')) key.hidden = !state.raceLine;
    for (const key of document.querySelectorAll('.key-sim')) key.hidden = !state.simLog || Boolean(c);
    for (const key of document.querySelectorAll('.key-compare')) key.hidden = !c;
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

// Counts selectTrack calls: the answer for a track the user has since moved away from is dropped.
let trackChoice = 0;

async function selectTrack(id) {
  const choice = ++trackChoice;
  state.track = null;
  state.ltoJob = state.raceLine = state.speedRange = state.simLog = state.analysis = null;
  state.sRange = null;
  for (const section of Object.values(sections)) {
    releaseSection(section);
    $(section.status).textContent = '';
    $(section.bar).value = 0;
  }
  showLapTime(null);
  $('downloads').hidden = true;
  $('sim-laps').textContent = '–';
  $('track-facts').textContent = '';
  // Until the track is loaded nothing can start on it: the buttons still showed the last track.
  updateButtons();
  // data-loading: how many choices are still being loaded (what a test waits for).
  const select = $('track-select');
  select.dataset.loading = String(Number(select.dataset.loading || 0) + 1);
  try {
    if (id) {
      const track = await api.track(id);
      if (choice !== trackChoice) return;
      state.track = track;
      const f = track.facts;
      $('track-facts').textContent =
        `${f.length_m.toFixed(1)} m long, ${f.min_width_m.toFixed(2)}–${f.max_width_m.toFixed(2)} m ` +
        `wide, tightest radius ${f.min_radius_m ? f.min_radius_m.toFixed(1) + ' m' : '–'}`;
      select.value = String(id);
    }
    await loadCompareChoices();
    if (choice !== trackChoice) return;
    updateButtons();
    redraw();
  } finally {
    const loading = Number(select.dataset.loading) - 1;
    if (loading > 0) select.dataset.loading = String(loading);
    else delete select.dataset.loading;
  }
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
  const plant = $('plant-vehicle');
  const plantChosen = plant.value;
  plant.replaceChildren(new Option("the job's car", ''));
  for (const v of items) {
    const name = `${v.name}${v.is_default ? ' (default)' : ''} #${v.id}`;
    select.append(new Option(name, v.id));
    plant.append(new Option(name, v.id));
  }
  plant.value = plantChosen;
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
    case 'iteration': {
      // Which grid (refinement round) the solve is on, as the API names it.
      const grid = d.grid === 0 ? `coarse start grid, ${d.grid_nodes} nodes`
        : d.grid ? `grid ${d.grid} of at most ${d.max_grids}, ${d.grid_nodes} nodes` : '';
      return `${grid ? grid + ': ' : ''}Ipopt iteration ${d.iteration}: objective ` +
        `${Number(d.objective).toFixed(3)}, primal infeasibility ${Number(d.inf_pr).toExponential(1)}`;
    }
    case 'point': {
      const s = d.summary || {};
      const at = Object.entries(s.values || {}).map(([k, v]) => `${k} = ${v}`).join(', ');
      const lap = typeof s.lap_time_s === 'number' ? `${s.lap_time_s.toFixed(3)} s` : s.status;
      return `point ${d.stored} of ${d.total} (${at}): ${lap}`;
    }
    case 'progress':
      return `lap ${Math.min(d.laps_completed + 1, d.laps || Infinity)}${d.laps ? ' of ' + d.laps : ''}, ` +
        `t = ${d.sim_time_s.toFixed(1)} s, s = ${d.s_m.toFixed(0)} m, ${d.laps_completed} lap(s) done`;
    default:
      return kind;
  }
}

// The LTO and the sim section each show one job: its bar, status line and cancel button.
const sections = {
  lto: { bar: 'lto-progress', status: 'lto-status', cancel: 'cancel-lto', job: null, watch: null },
  sim: { bar: 'sim-progress', status: 'sim-status', cancel: 'cancel-sim', job: null, watch: null },
  sweep: { bar: 'sweep-progress', status: 'sweep-status', cancel: 'cancel-sweep', job: null, watch: null },
};

function finishedText(job) {
  return `job #${job.id} ${job.state}` + (job.error ? `: ${job.error}` : '');
}

function updateButtons() {
  const following = sections.lto.watch || sections.sim.watch || sections.sweep.watch;
  $('start-lto').disabled = !state.track || Boolean(following);
  $('start-sweep').disabled = !state.track || Boolean(following);
  $('start-frontier').disabled = $('start-sweep').disabled;
  $('start-sim').disabled = !state.ltoJob || Boolean(following);
  $('start-compare').disabled = !$('compare-a').value || !$('compare-b').value ||
    $('compare-a').value === $('compare-b').value;
  for (const section of Object.values(sections)) {
    const job = section.job;
    $(section.cancel).hidden = !job || !['queued', 'running'].includes(job.state);
  }
}

// Stops following the job a section showed (the user moved on), without touching the job.
function releaseSection(section) {
  if (section.watch) section.watch.abort();
  section.watch = null;
  section.job = null;
}

// Follows a queued or running job in its section; resolves with the final job, or null when
// the user moved to another job first.
async function follow(kind, job, estimate, onEvent = null) {
  const section = sections[kind];
  releaseSection(section);
  const watch = new AbortController();
  section.job = job;
  section.watch = watch;
  updateButtons();
  const bar = $(section.bar);
  const status = $(section.status);
  bar.value = job.progress || 0;
  status.textContent = `job #${job.id} ${job.state}`;
  try {
    const done = await watchJob(
      job.id,
      (event, data, fraction) => {
        if (watch.signal.aborted) return;
        if (fraction != null) bar.value = fraction;
        if (['queued', 'started', 'running'].includes(event)) {
          section.job = { ...section.job, state: event === 'queued' ? 'queued' : 'running' };
          updateButtons();
        }
        status.textContent = `job #${job.id}: ${progressText(event, data)}`;
        if (onEvent) onEvent(event, data);
      },
      estimate,
      watch.signal,
    );
    if (!done || watch.signal.aborted) return null;
    section.job = done;
    status.textContent = finishedText(done);
    return done;
  } finally {
    if (section.watch === watch) section.watch = null;
    updateButtons();
    refreshJobs();
  }
}

// Submits a job with the options of its form; the API's complaint about an option is shown at
// that option's field.
async function submitJob(kind, request, estimate) {
  const fieldset = $(`${kind}-options`);
  clearFieldErrors(fieldset);
  if (placeUnreadableNumbers(fieldset)) return null;
  let job;
  try {
    job = await api.createJob({ ...request, options: readOptions(fieldset) });
  } catch (e) {
    if (e instanceof ApiError && placeFieldError(fieldset, e.problem)) return null;
    throw e;
  }
  showAddress({ view: 'job', job: job.id });
  route = addressOf({ view: 'job', job: job.id });
  refreshJobs();
  return follow(kind, job, estimate);
}

function showLapTime(seconds) {
  $('lap-time').textContent = seconds == null ? '–' : `${seconds.toFixed(3)} s`;
}

function setDownload(link, jobId, format, filename) {
  link.href = raceLineUrl(jobId, format);
  link.download = filename;
}

async function showLto(job) {
  const line = await api.raceLine(job.id);
  state.ltoJob = job;
  state.raceLine = line.points;
  state.speedRange = extent(line.points.map((p) => p.vx));
  state.simLog = null;
  $('sim-laps').textContent = '–';
  showLapTime(line.lap_time_s);
  $('sensitivities').hidden = !renderSensitivityTable($('sensitivity-table'), line.sensitivities);
  setDownload($('download-tum'), job.id, 'tum', `pitwall-job-${job.id}-raceline.csv`);
  setDownload($('download-json'), job.id, 'json', `pitwall-job-${job.id}-raceline.json`);
  $('downloads').hidden = false;
  await showAnalysisOrSay(job.id);
  await loadCompareChoices();
  updateButtons();
  redraw();
}

// An LTO job in its section: drawn when it has a race line, followed while it runs.
async function showLtoJob(job) {
  state.identify = null;
  const section = sections.lto;
  releaseSection(section);
  section.job = job;
  $('lto-progress').value = job.state === 'succeeded' ? 1 : job.progress || 0;
  $('lto-status').textContent = finishedText(job);
  if (job.state === 'succeeded') {
    await showLto(job);
  } else if (job.state === 'queued' || job.state === 'running') {
    // Followed in the background: opening a job does not wait for it to finish.
    follow('lto', job)
      .then((done) => (done && done.state === 'succeeded' ? showLto(done) : null))
      .catch(showError);
  }
  updateButtons();
}

// The track a job is started on; the start buttons are off while none is loaded, so this only
// names the cause should a click come through anyway.
function chosenTrack() {
  if (!state.track) throw new Error('no track is loaded yet: pick one (or wait until it has loaded)');
  return state.track;
}

async function startLto() {
  const job = await submitJob('lto', {
    type: 'lto',
    track_id: chosenTrack().id,
    vehicle_id: Number($('vehicle-select').value),
  });
  if (job && job.state === 'succeeded') await showLto(job);
}

// ---- parameter sweeps -----------------------------------------------------------------------

function sweepParams() {
  const params = [];
  for (const i of [0, 1]) {
    const name = $(`sweep-name-${i}`).value.trim();
    if (!name) continue;
    const number = (field) => Number($(`sweep-${field}-${i}`).value);
    params.push({ name, from: number('from'), to: number('to'), points: number('points') });
  }
  return params;
}

// The sweep's table, drawn; fetched again as its points come in. A fetch answered after a newer
// one (the final table's, say) is dropped: it would draw fewer points.
let sweepTableFetch = 0;

async function showSweepTable(job) {
  const asked = ++sweepTableFetch;
  const table = await api.result(job.id);
  if (asked !== sweepTableFetch) return;
  state.sweep = { job, table };
  const csv = $('download-sweep');
  csv.href = `/v1/jobs/${job.id}/result?format=csv`;
  csv.download = `pitwall-job-${job.id}-${job.type}.csv`;
  redraw();
}

async function showSweepJob(job) {
  state.identify = null;
  const section = sections.sweep;
  releaseSection(section);
  section.job = job;
  $('sweep-progress').value = job.state === 'succeeded' ? 1 : job.progress || 0;
  $('sweep-status').textContent = finishedText(job);
  await showSweepTable(job);
  if (job.state === 'queued' || job.state === 'running') {
    let fetching = null;
    follow('sweep', job, {}, (event) => {
      // One fetch at a time: points may come faster than the table's round trip.
      if (event === 'point' && !fetching) fetching = showSweepTable(job).finally(() => { fetching = null; });
    })
      .then((done) => (done ? showSweepTable(done) : null))
      .catch(showError);
  }
  updateButtons();
}

// A sweep, or a frontier (the energy budget swept: {from, to, points} kWh per lap), with the LTO
// options above.
async function startSweep(type) {
  clearError();
  const fieldset = $('lto-options');
  clearFieldErrors(fieldset);
  if (placeUnreadableNumbers(fieldset)) return;
  const own = type === 'frontier' ? {
    energy: {
      from: Number($('frontier-from').value),
      to: Number($('frontier-to').value),
      points: Number($('frontier-points').value)
    }
  } :
                                    {params: sweepParams()};
  const job = await api.createJob({
    type,
    track_id: chosenTrack().id,
    vehicle_id: Number($('vehicle-select').value),
    options: {...readOptions(fieldset), ...own},
  });
  showAddress({ view: 'job', job: job.id });
  route = addressOf({ view: 'job', job: job.id });
  refreshJobs();
  await showSweepJob(job);
}

// A failed simulation (the car left the track) still has a log: it is drawn as far as it got.
async function showSim(job) {
  const r = job.result || {};
  const laps = (r.lap_times_s || []).map((t) => `${t.toFixed(3)} s`);
  $('sim-laps').textContent = laps.length ? laps.join(', ') : 'no lap completed';
  state.simLog = parseSimLog(await api.simLog(job.id));
  await showAnalysisOrSay(job.id);
  redraw();
}

// The analysis of a job whose line or log is drawn anyway: a run that ended before its first
// timed lap has no lap to analyse (422), said nowhere; any other refusal is shown in the banner,
// the rest of the job stays on screen.
async function showAnalysisOrSay(jobId) {
  try {
    await showAnalysis(jobId);
  } catch (e) {
    state.analysis = null;
    if (!(e instanceof ApiError && e.status === 422)) showError(e);
  }
}

// ---- the lap analysis: channels, g-g, sectors -----------------------------------------------

function fixed(v, digits) {
  return typeof v === 'number' ? v.toFixed(digits) : '–';
}

function analysisSummary(data) {
  const lap = data.laps.find((l) => l.lap === data.lap);
  const parts = [`lap ${lap.lap}: ${lap.lap_time_s.toFixed(3)} s${lap.complete ? '' : ' (not finished)'}`];
  if (data.kind !== 'lto' && lap.gap_to_plan_s != null) {
    const sign = lap.gap_to_plan_s >= 0 ? '+' : '';
    parts.push(`gap to the LTO ${sign}${lap.gap_to_plan_s.toFixed(3)} s ` +
      `(${sign}${lap.gap_to_plan_pct.toFixed(1)} %, plan ${data.summary.plan_lap_time_s.toFixed(3)} s)`);
  }
  if (lap.deadline_misses != null) {
    parts.push(`${lap.deadline_misses} deadline misses, solve max ${lap.solve_ms_max.toFixed(2)} ms`);
  }
  parts.push(`max |n| ${lap.max_abs_n_m.toFixed(2)} m`);
  if (typeof data.summary.max_track_violation_m === 'number') {
    parts.push(`edge excess ${data.summary.max_track_violation_m.toFixed(3)} m`);
  }
  return parts.join(' · ');
}

function analysisSectorRow(item) {
  const tr = document.createElement('tr');
  const plan = item.plan;
  const cells = [
    item.name,
    `${item.s_start_m.toFixed(0)}–${item.s_end_m.toFixed(0)}`,
    fixed(item.time_s, 3),
    plan ? plan.time_s.toFixed(3) : '–',
    item.delta_s != null ? `${item.delta_s > 0 ? '+' : ''}${item.delta_s.toFixed(3)}` : '–',
    item.time_s != null
      ? `${item.v_entry_mps.toFixed(1)} / ${item.v_min_mps.toFixed(1)} / ${item.v_exit_mps.toFixed(1)}`
      : '–',
  ];
  for (const text of cells) {
    const td = document.createElement('td');
    td.textContent = text;
    tr.append(td);
  }
  if (item.delta_s != null) tr.children[4].className = item.delta_s < 0 ? 'gain' : 'loss';
  return tr;
}

// Runs a request with the sector starts typed into the field `id` (empty: the corners); when the
// API refuses them, its words go under that field only, the field is marked, and the answer is
// null (the view keeps what it shows).
async function withSectorStarts(id, request) {
  const field = $(id);
  const error = $(`${id}-error`);
  try {
    const data = await request(field.value);
    field.parentElement.classList.remove('invalid');
    error.textContent = '';
    return data;
  } catch (e) {
    if (e instanceof ApiError && e.problem && e.problem.parameter === 'sector_starts') {
      field.parentElement.classList.add('invalid');
      error.textContent = e.problem.detail;
      return null;
    }
    throw e;
  }
}

// Loads and shows the analysis of a job's lap (the fastest complete one unless `lap`); the s
// range is the page's, so a zoomed corner stays zoomed when the lap changes.
async function showAnalysis(jobId, lap) {
  const data = await withSectorStarts('analysis-sector-starts',
    (starts) => api.analysis(jobId, lap, starts));
  if (!data) return;
  state.analysis = { data, jobId, cursor: null };
  const select = $('analysis-lap');
  select.replaceChildren(...data.laps.map((l) => new Option(
    `${l.lap}: ${l.lap_time_s.toFixed(3)} s${l.complete ? '' : ' (unfinished)'}`, l.lap)));
  select.value = String(data.lap);
  $('analysis-summary').textContent = analysisSummary(data);
  $('analysis-sectors').replaceChildren(...data.sectors.items.map(analysisSectorRow));
  const log = $('download-log');
  log.hidden = data.kind !== 'sim';
  log.href = `/v1/jobs/${jobId}/log`;
  log.download = `pitwall-job-${jobId}-sim-log.csv`;
  for (const key of document.querySelectorAll('.key-plan')) key.hidden = !data.plan;
  redraw();
}

// Drag across any plot over s to zoom every one of them into that s range, double-click for the
// whole lap; over the channels, the cursor's s marks every panel and the readout gives every
// channel's value there.
function wireZoom() {
  const setRange = (range) => {
    state.sRange = range;
    redraw();
  };
  const range = (length) => () => shownRange(length());
  wireSZoom($('profile'), {
    geometry: () => plotGeometry.profile,
    range: range(() => (state.track ? state.track.facts.length_m : 0)),
    setRange,
  });
  wireSZoom($('compare-plot'), {
    geometry: () => (state.compare ? plotGeometry.compare : null),
    range: range(() => (state.compare ? state.compare.data.track_length_m : 0)),
    setRange,
  });
  wireSZoom($('analysis-plot'), {
    geometry: () => (state.analysis ? plotGeometry.analysis : null),
    range: range(() => (state.analysis ? state.analysis.data.track_length_m : 0)),
    setRange,
    onHover: (s) => {
      state.analysis.cursor = s;
      $('analysis-readout').textContent = readout(state.analysis.data, s);
      redraw();
    },
  });
}

async function showSimJob(job, lto) {
  const section = sections.sim;
  releaseSection(section);
  section.job = job;
  $('sim-progress').value = job.progress || 0;
  $('sim-status').textContent = finishedText(job);
  if (job.state === 'queued' || job.state === 'running') {
    follow('sim', job, { expectedSimTime: 1.1 * lto.result.lap_time_s })
      .then((done) => (done && done.result ? showSim(done) : null))
      .catch(showError);
  } else if (job.result) {
    await showSim(job);
  }
  updateButtons();
}

async function startSim() {
  const lto = state.ltoJob;
  releaseSection(sections.sim);
  state.simLog = null; // the last simulation's line would pass for this one's
  $('sim-laps').textContent = '–';
  redraw();
  const job = await submitJob(
    'sim',
    { type: 'sim', lto_job_id: lto.id, vehicle_id: lto.vehicle_id },
    { expectedSimTime: 1.1 * lto.result.lap_time_s }, // one lap, as the worker estimates it
  );
  if (job && job.result) await showSim(job);
}

async function cancelJob(job) {
  const after = await api.cancelJob(job.id);
  for (const section of Object.values(sections)) {
    if (section.job && section.job.id === job.id && !section.watch) {
      section.job = after;
      $(section.status).textContent = finishedText(after);
    }
  }
  updateButtons();
  refreshJobs();
}

// Opens any job on its own track: an LTO job in the LTO section, a sim job in the sim section
// over its LTO job's race line. Running jobs are followed live.
async function openJob(id) {
  hideCompare();
  const job = await api.job(id);
  state.identify = null;
  if (job.type === 'sweep_part') return openJob(job.parent_job_id);
  if (job.type === 'identify') {
    state.sweep = null;
    if (!state.track || state.track.id !== job.track_id) await selectTrack(job.track_id);
    return showIdentifyJob(job);
  }
  if (job.type === 'sweep' || job.type === 'frontier') {
    if (!state.track || state.track.id !== job.track_id) await selectTrack(job.track_id);
    return showSweepJob(job);
  }
  state.sweep = null;
  const lto = job.type === 'lto' ? job : await api.job(job.lto_job_id);
  if (!state.track || state.track.id !== job.track_id) await selectTrack(job.track_id);
  releaseSection(sections.sim);
  $('sim-status').textContent = '';
  $('sim-progress').value = 0;
  await showLtoJob(lto);
  if (job.type === 'sim') await showSimJob(job, lto);
}

// An identify job: its fit (values, intervals, residuals) once it has one, followed while it
// runs; the vehicle it stored and the race line solved for it are links.
async function showIdentifyJob(job) {
  const r = job.result || {};
  const identification = r.identification;
  const text = finishedText(job);
  const samples = identification ? `, ${identification.samples} samples (${identification.effective_samples.toFixed(0)} independent)` : '';
  const lap = typeof r.lap_time_s === 'number' ? `; its race line laps in ${r.lap_time_s.toFixed(3)} s` : '';
  $('identify-status').textContent = `identify ${text}, model ${r.model || job.options.model}, ` +
    `log #${job.log_id}, vehicle #${job.vehicle_id}${samples}${lap}`;
  $('identify-table').hidden = !identification;
  $('identify-residual-table').hidden = !identification;
  if (identification) {
    renderIdentifyTable($('identify-table'), identification);
    renderResidualTable($('identify-residual-table'), identification);
  }
  const vehicle = $('identify-vehicle');
  vehicle.hidden = job.identified_vehicle_id == null;
  if (!vehicle.hidden) {
    vehicle.textContent = `stored as vehicle #${job.identified_vehicle_id}`;
    vehicle.href = `/v1/vehicles/${job.identified_vehicle_id}`;
  }
  const line = $('download-identify-line');
  line.hidden = job.state !== 'succeeded';
  if (!line.hidden) setDownload(line, job.id, 'tum', `pitwall-job-${job.id}-raceline.csv`);
  state.identify = { job, residuals: null };
  if (job.state === 'succeeded') {
    const residuals = parseResiduals(await api.residuals(job.id));
    if (state.identify && state.identify.job.id === job.id) state.identify.residuals = residuals;
  } else if (job.state === 'queued' || job.state === 'running') {
    watchIdentify(job);
  }
  $('identify-view').dataset.job = String(job.id);
  redraw();
}

// Polls a running identify job's state until it ends (its fit arrives with the result).
function watchIdentify(job) {
  const poll = async () => {
    if (!state.identify || state.identify.job.id !== job.id) return;
    const now = await api.job(job.id);
    if (now.state === 'queued' || now.state === 'running') setTimeout(() => poll().catch(showError), 1000);
    else await showIdentifyJob(now);
  };
  setTimeout(() => poll().catch(showError), 1000);
}

// ---- comparing two race lines of one track ------------------------------------------------

function ltoLabel(job) {
  const r = job.result || {};
  const lap = typeof r.lap_time_s === 'number' ? `${r.lap_time_s.toFixed(3)} s` : '';
  return `#${job.id} ${lap} ${r.scheme || ''}, car ${job.vehicle_id}`;
}

function simLabel(job) {
  const laps = ((job.result || {}).lap_times_s || []).filter((l) => typeof l === 'number');
  const best = laps.length ? `${Math.min(...laps).toFixed(3)} s` : '';
  return `#${job.id} sim ${best} on #${job.lto_job_id}, car ${job.vehicle_id}`;
}

// Counts loadCompareChoices calls: only the newest one fills the menus, so the jobs of a track the
// user has since moved away from (its answer came late) never replace the chosen track's.
let compareChoicesCall = 0;

// The succeeded LTO jobs of the selected track, newest first: A defaults to the second newest,
// B to the newest, the usual question being "what did the last change do".
async function loadCompareChoices(chosen = {}) {
  const call = ++compareChoicesCall;
  const a = $('compare-a');
  const b = $('compare-b');
  const keepA = chosen.a ? String(chosen.a) : a.value;
  const keepB = chosen.b ? String(chosen.b) : b.value;
  a.replaceChildren();
  b.replaceChildren();
  if (state.track) {
    const [{ items }, sims] = await Promise.all([
      api.jobs({ type: 'lto', state: 'succeeded', track_id: state.track.id, limit: 200 }),
      api.jobs({ type: 'sim', state: 'succeeded', track_id: state.track.id, limit: 200 }),
    ]);
    if (call !== compareChoicesCall) return;
    for (const select of [a, b]) {
      const lines = document.createElement('optgroup');
      lines.label = 'race lines (LTO)';
      lines.append(...items.map((job) => new Option(ltoLabel(job), job.id)));
      // A driven lap (its fastest) against a race line, or against another sim's.
      const driven = document.createElement('optgroup');
      driven.label = 'driven laps (sim)';
      driven.append(...sims.items.map((job) => new Option(simLabel(job), job.id)));
      select.append(lines, driven);
    }
    const ids = items.map((j) => String(j.id));
    const all = [...ids, ...sims.items.map((j) => String(j.id))];
    a.value = all.includes(keepA) ? keepA : ids[1] || ids[0] || '';
    b.value = all.includes(keepB) ? keepB : ids[0] || '';
  }
  updateButtons();
}

function hideCompare() {
  if (!state.compare) return;
  state.compare = null;
  redraw();
}

function sectorRow(sector) {
  const tr = document.createElement('tr');
  const cells = [
    sector.name,
    `${sector.s_start_m.toFixed(0)}–${sector.s_end_m.toFixed(0)}`,
    sector.time_a_s.toFixed(3),
    sector.time_b_s.toFixed(3),
    `${sector.delta_s > 0 ? '+' : ''}${sector.delta_s.toFixed(3)}`,
    `${sector.a.v_min_mps.toFixed(1)} / ${sector.b.v_min_mps.toFixed(1)}`,
  ];
  for (const text of cells) {
    const td = document.createElement('td');
    td.textContent = text;
    tr.append(td);
  }
  tr.children[4].className = sector.delta_s < 0 ? 'gain' : 'loss';
  return tr;
}

function showCompareSummary(data) {
  const summary = $('compare-summary');
  const side = (label, d) => `${label} = ${d.type} job #${d.job_id}` +
    `${d.type === 'sim' ? ' lap ' + d.lap : ''} (${d.vehicle || 'vehicle'} #${d.vehicle_id}` +
    `${d.scheme ? ', ' + d.scheme : ''}): ${d.lap_time_s.toFixed(3)} s`;
  const verdict = data.delta_s < 0 ? 'B is faster' : data.delta_s > 0 ? 'A is faster' : 'equal';
  summary.replaceChildren();
  for (const text of [side('A', data.a), side('B', data.b)]) {
    const line = document.createElement('div');
    line.textContent = text;
    summary.append(line);
  }
  const delta = document.createElement('div');
  delta.className = 'delta';
  delta.id = 'compare-delta';
  delta.textContent = `B − A = ${data.delta_s > 0 ? '+' : ''}${data.delta_s.toFixed(3)} s (${verdict})`;
  summary.append(delta);
  // What differs besides the laps, so a changed parameter is named, not only the ids.
  const differences = document.createElement('div');
  differences.className = 'differences';
  differences.id = 'compare-differences';
  const value = (v) => (v == null ? '–' : typeof v === 'number' ? String(v) : JSON.stringify(v));
  differences.textContent = data.differences.length
    ? `differs: ${data.differences.map((d) => `${d.name} ${value(d.a)} → ${value(d.b)}`).join('; ')}`
    : 'same car, options and solver';
  summary.append(differences);
  $('compare-sectors').replaceChildren(...data.sectors.map(sectorRow));
}

// Both lines on the map, both v_x(s) and t_B − t_A over s; the API refuses pairs that cannot
// be compared (an unfinished job, two tracks) in its own words.
async function openCompare(a, b) {
  const data = await withSectorStarts('compare-sector-starts', (starts) => api.compare(a, b, starts));
  if (!data) return;
  // A race line's points, or where the car drove the compared lap (its analysis channels).
  const lineOf = async (side) => {
    if (side.type === 'lto') return (await api.raceLine(side.job_id)).points;
    const { channels } = await api.analysis(side.job_id, side.lap);
    return channels.x_m.map((x, i) => ({ x, y: channels.y_m[i] }));
  };
  const [pointsA, pointsB] = await Promise.all([lineOf(data.a), lineOf(data.b)]);
  if (!state.track || state.track.id !== data.track_id) await selectTrack(data.track_id);
  await loadCompareChoices({ a, b });
  state.compare = { data, lineA: pointsA, lineB: pointsB };
  showCompareSummary(data);
  redraw();
}

function startCompare() {
  const where = { view: 'compare', a: Number($('compare-a').value), b: Number($('compare-b').value) };
  showAddress(where);
  route = location.hash;
  return openCompare(where.a, where.b);
}

// ---- the past-jobs list: filters and pages of 50 ---------------------------------------------

let trackNames = new Map();
const jobsList = { cursor: null, generation: 0 };

function jobsFilter() {
  return { track_id: $('jobs-track').value, state: $('jobs-state').value };
}

function fillTrackFilter(tracks) {
  const select = $('jobs-track');
  const chosen = select.value;
  select.replaceChildren(new Option('any', ''));
  for (const t of tracks) select.append(new Option(`${t.name} (#${t.id})`, t.id));
  select.value = chosen;
}

async function loadJobsPage(append) {
  const generation = append ? jobsList.generation : ++jobsList.generation;
  const filter = jobsFilter();
  const [page, tracks] = await Promise.all([
    api.jobs({ ...filter, cursor: append ? jobsList.cursor : '' }),
    append ? null : api.tracks(),
  ]);
  if (generation !== jobsList.generation) return; // a newer filter's answer is on screen
  if (tracks) {
    trackNames = new Map(tracks.items.map((t) => [t.id, t.name]));
    fillTrackFilter(tracks.items);
  }
  jobsList.cursor = page.next_cursor;
  renderJobsTable($('jobs-body'), page.items, trackNames, guarded(cancelJob), { append });
  $('jobs-more').hidden = !page.next_cursor;
  const shown = $('jobs-body').querySelectorAll('tr[data-job-id]').length;
  $('jobs-count').textContent = `${shown} shown${page.next_cursor ? ', older ones below' : ''}`;
  $('jobs-body').dataset.loaded = String(jobsList.generation);
}

async function refreshJobs() {
  try {
    await loadJobsPage(false);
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

// ---- where the page is: #job=ID, #compare=A,B, or the newest job ---------------------------

let route = null; // the address last acted on, so a history move to it does not reload it

async function openNewest() {
  const { items } = await api.jobs({ limit: 1 });
  if (items.length) {
    showAddress({ view: 'job', job: items[0].id }, { replace: true });
    route = location.hash;
    await openJob(items[0].id);
  }
}

async function followAddress() {
  if (location.hash === route && route !== null) return;
  route = location.hash;
  const where = parseAddress();
  if (where.view === 'job') await openJob(where.job);
  else if (where.view === 'compare') await openCompare(where.a, where.b);
  else await openNewest();
}

function wireDownload(link) {
  // The link keeps its href (copyable, and enough where reads are open); the click fetches
  // with the token instead, which a plain link cannot send.
  link.addEventListener(
    'click',
    guarded(async (ev) => {
      ev.preventDefault();
      await downloadFile(link.getAttribute('href'), link.download);
    }),
  );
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
  $('start-sweep').addEventListener('click', guarded(() => startSweep('sweep')));
  $('start-frontier').addEventListener('click', guarded(() => startSweep('frontier')));
  $('cancel-sweep').addEventListener('click', guarded(() => cancelJob(sections.sweep.job)));
  $('cancel-lto').addEventListener('click', guarded(() => cancelJob(sections.lto.job)));
  $('cancel-sim').addEventListener('click', guarded(() => cancelJob(sections.sim.job)));
  $('refresh-jobs').addEventListener('click', refreshJobs);
  $('start-compare').addEventListener('click', guarded(startCompare));
  $('compare-a').addEventListener('change', updateButtons);
  $('compare-b').addEventListener('change', updateButtons);
  $('jobs-track').addEventListener('change', refreshJobs);
  $('jobs-state').addEventListener('change', refreshJobs);
  $('jobs-more').addEventListener('click', guarded(() => loadJobsPage(true)));
  clearErrorsOnEdit($('lto-options'));
  clearErrorsOnEdit($('sim-options'));
  wireDownload($('download-tum'));
  wireDownload($('download-json'));
  wireDownload($('download-log'));
  wireDownload($('download-sweep'));
  wireZoom();
  $('analysis-lap').addEventListener(
    'change',
    guarded((ev) => showAnalysis(state.analysis.jobId, Number(ev.target.value))),
  );
  $('analysis-sector-starts').addEventListener('change', guarded(() =>
    (state.analysis ? showAnalysis(state.analysis.jobId, state.analysis.data.lap) : null)));
  $('compare-sector-starts').addEventListener('change', guarded(() =>
    (state.compare ? openCompare(state.compare.data.a.job_id, state.compare.data.b.job_id) : null)));
  window.addEventListener('hashchange', guarded(followAddress));
  window.addEventListener('popstate', guarded(followAddress));

  new ResizeObserver(redraw).observe($('track-map'));
  new ResizeObserver(redraw).observe($('compare-plot'));
  new ResizeObserver(redraw).observe($('profile'));
  new ResizeObserver(redraw).observe($('sweep-plot'));
  new ResizeObserver(redraw).observe($('analysis-plot'));
  guarded(async () => {
    const [defaults] = await Promise.all([api.jobOptions(), loadTracks(), loadVehicles()]);
    fillDefaults($('lto-options'), defaults.lto);
    fillDefaults($('sim-options'), defaults.sim);
    await refreshJobs();
    try {
      await followAddress();
    } finally {
      document.body.dataset.ready = 'true'; // tests wait for this instead of sleeping
    }
  })();
}

init();
