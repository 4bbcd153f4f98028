// Thin client for the Pitwall HTTP API. Every non-2xx answer becomes an ApiError carrying the
// server's problem+json document, so the page can show the API's own words (its "detail")
// instead of inventing messages of its own.

const TOKEN_KEY = 'pitwall.token';

export class ApiError extends Error {
  constructor(problem, status) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.problem = problem;
    this.status = status;
  }
}

export function token() {
  return localStorage.getItem(TOKEN_KEY) || '';
}

export function setToken(value) {
  if (value) localStorage.setItem(TOKEN_KEY, value);
  else localStorage.removeItem(TOKEN_KEY);
}

async function problemOf(response) {
  const text = await response.text();
  try {
    const doc = JSON.parse(text);
    if (doc && typeof doc === 'object') return doc;
  } catch (_) {
    // Not JSON: a proxy or a crash answered, not the API. Show its text as the detail.
  }
  return { title: `HTTP ${response.status}`, status: response.status, detail: text.trim() };
}

// One request; `as` says how to read a successful body ('json', 'text' or 'blob').
export async function request(method, path, { body, contentType, as = 'json' } = {}) {
  const headers = { Accept: as === 'json' ? 'application/json' : '*/*' };
  if (contentType) headers['Content-Type'] = contentType;
  if (token()) headers.Authorization = `Bearer ${token()}`;
  const response = await fetch(path, { method, headers, body });
  if (!response.ok) throw new ApiError(await problemOf(response), response.status);
  if (as === 'json') return response.json();
  return as === 'blob' ? response.blob() : response.text();
}

// The query of a comparison or an analysis; the server judges sector_starts and names it when
// it refuses them.
function lapQuery(params, sectorStarts) {
  const query = new URLSearchParams();
  for (const [key, value] of Object.entries(params)) if (value) query.set(key, String(value));
  const starts = (sectorStarts || '').split(/[\s,;]+/).filter(Boolean).join(',');
  if (starts) query.set('sector_starts', starts);
  return query.toString();
}

export const api = {
  vehicles: () => request('GET', '/v1/vehicles?limit=100'),
  tracks: () => request('GET', '/v1/tracks?limit=100'),
  track: (id) => request('GET', `/v1/tracks/${id}`),
  // filter: {state, type, track_id, limit, cursor}; empty values are left out.
  jobs(filter = {}) {
    const query = new URLSearchParams({ limit: '50' });
    for (const [key, value] of Object.entries(filter)) {
      if (value !== '' && value != null) query.set(key, String(value));
    }
    return request('GET', `/v1/jobs?${query}`);
  },
  job: (id) => request('GET', `/v1/jobs/${id}`),
  jobOptions: () => request('GET', '/v1/job-options'),
  cancelJob: (id) => request('POST', `/v1/jobs/${id}/cancel`),
  // sectorStarts: the user's own sector starts ("50, 150"), empty for the corners.
  compare: (a, b, sectorStarts) => request('GET', `/v1/compare?${lapQuery({ a, b }, sectorStarts)}`),
  raceLine: (id) => request('GET', `/v1/jobs/${id}/raceline?format=json`),
  // A sweep's table: every point, solved or not yet.
  result: (id) => request('GET', `/v1/jobs/${id}/result`),
  simLog: (id) => request('GET', `/v1/jobs/${id}/log`, { as: 'text' }),
  residuals: (id) => request('GET', `/v1/jobs/${id}/residuals`, { as: 'text' }),
  analysis: (id, lap, sectorStarts) =>
    request('GET', `/v1/jobs/${id}/analysis?${lapQuery({ lap }, sectorStarts)}`),

  // Multipart with the file's own name: the server tells the format partly by the extension.
  uploadTrack(file, name) {
    const form = new FormData();
    form.append('file', file, file.name);
    if (name) form.append('name', name);
    return request('POST', '/v1/tracks', { body: form });
  },

  async uploadVehicle(file) {
    return request('POST', '/v1/vehicles', {
      body: await file.text(),
      contentType: 'application/json',
    });
  },

  createJob: (job) =>
    request('POST', '/v1/jobs', { body: JSON.stringify(job), contentType: 'application/json' }),
};

export function raceLineUrl(jobId, format) {
  return `/v1/jobs/${jobId}/raceline?format=${format}`;
}

// A plain link cannot send the Authorization header (servers with --reads-need-token refuse
// it): fetch the file with the header, then hand the bytes to the browser as a download.
export async function downloadFile(path, filename) {
  const blob = await request('GET', path, { as: 'blob' });
  const url = URL.createObjectURL(blob);
  const link = document.createElement('a');
  link.href = url;
  link.download = filename;
  document.body.append(link);
  link.click();
  link.remove();
  // The download has started from the link's click; the object URL is freed a while later.
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}
