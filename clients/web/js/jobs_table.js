// The table of past jobs (GET /v1/jobs, newest first) with their lap times. Each row links to
// the job's own address (#job=ID), which opens it; queued and running jobs can be cancelled.

function lapTimes(job) {
  const r = job.result;
  if (!r) return '';
  if (job.type === 'lto' || job.type === 'identify') {
    return typeof r.lap_time_s === 'number' ? r.lap_time_s.toFixed(3) : '';
  }
  if (job.type === 'sweep' || job.type === 'frontier') {
    const fastest = r.fastest && r.fastest.lap_time_s;
    return typeof fastest === 'number' ? `fastest ${fastest.toFixed(3)}` : '';
  }
  if (job.type === 'sweep_part') return '';
  return (r.lap_times_s || []).map((t) => (t == null ? '–' : t.toFixed(3))).join(', ');
}

function typeName(job) {
  if (job.type === 'lto') return 'LTO';
  if (job.type === 'sweep') return 'sweep';
  if (job.type === 'frontier') return 'frontier';
  if (job.type === 'sweep_part') return `part of #${job.parent_job_id}`;
  if (job.type === 'identify') return `identify (log #${job.log_id})`;
  return `sim of #${job.lto_job_id}`;
}

function cell(text, className) {
  const td = document.createElement('td');
  td.textContent = text;
  if (className) td.className = className;
  return td;
}

function row(job, tracks, onCancel) {
  const tr = document.createElement('tr');
  tr.dataset.jobId = job.id;
  tr.dataset.state = job.state;
  tr.append(
    cell(String(job.id)),
    cell(typeName(job)),
    cell(tracks.get(job.track_id) || `#${job.track_id}`),
    cell(String(job.vehicle_id)),
    cell(job.state, `state state-${job.state}`),
    cell(lapTimes(job), 'num'),
    cell((job.created_at || '').replace('T', ' ').replace(/\.\d+Z$/, 'Z')),
  );
  const action = document.createElement('td');
  const open = document.createElement('a');
  open.href = `#job=${job.id}`;
  open.className = 'open-job';
  open.textContent = 'open';
  action.append(open);
  if (job.state === 'queued' || job.state === 'running') {
    const cancel = document.createElement('button');
    cancel.type = 'button';
    cancel.className = 'cancel-job';
    cancel.textContent = 'cancel';
    cancel.addEventListener('click', () => onCancel(job));
    action.append(' ', cancel);
  } else if (job.error) {
    const why = document.createElement('span');
    why.className = 'error-text';
    why.textContent = ` ${job.error}`;
    action.append(why);
  }
  tr.append(action);
  return tr;
}

// tracks: Map id → name. append: add the rows below the ones shown (the next page).
export function renderJobsTable(tbody, jobs, tracks, onCancel, { append = false } = {}) {
  if (!append) tbody.replaceChildren();
  for (const job of jobs) tbody.append(row(job, tracks, onCancel));
  if (!tbody.children.length) {
    const tr = document.createElement('tr');
    const td = cell('no jobs');
    td.colSpan = 8;
    tr.append(td);
    tbody.append(tr);
  }
}
