// The table of past jobs (GET /v1/jobs, newest first) with their lap times. A finished job's
// row can be opened: its race line (LTO) or its driven line (sim) is drawn again.

function lapTimes(job) {
  const r = job.result;
  if (!r) return '';
  if (job.type === 'lto') return typeof r.lap_time_s === 'number' ? r.lap_time_s.toFixed(3) : '';
  return (r.lap_times_s || []).map((t) => (t == null ? '–' : t.toFixed(3))).join(', ');
}

function cell(text, className) {
  const td = document.createElement('td');
  td.textContent = text;
  if (className) td.className = className;
  return td;
}

// tracks: Map id → name; onOpen(job) is called when a row's "show" button is pressed.
export function renderJobsTable(tbody, jobs, tracks, onOpen) {
  tbody.replaceChildren();
  for (const job of jobs) {
    const tr = document.createElement('tr');
    tr.dataset.jobId = job.id;
    tr.append(
      cell(String(job.id)),
      cell(job.type === 'lto' ? 'LTO' : `sim of #${job.lto_job_id}`),
      cell(tracks.get(job.track_id) || `#${job.track_id}`),
      cell(String(job.vehicle_id)),
      cell(job.state, `state state-${job.state}`),
      cell(lapTimes(job), 'num'),
      cell((job.created_at || '').replace('T', ' ').replace(/\.\d+Z$/, 'Z')),
    );
    const action = document.createElement('td');
    const canOpen = job.type === 'lto' ? job.state === 'succeeded' : job.result != null;
    if (canOpen) {
      const button = document.createElement('button');
      button.type = 'button';
      button.textContent = 'show';
      button.addEventListener('click', () => onOpen(job));
      action.append(button);
    } else if (job.error) {
      action.textContent = job.error;
      action.className = 'error-text';
    }
    tr.append(action);
    tbody.append(tr);
  }
  if (!jobs.length) {
    const tr = document.createElement('tr');
    const td = cell('no jobs yet');
    td.colSpan = 8;
    tr.append(td);
    tbody.append(tr);
  }
}
