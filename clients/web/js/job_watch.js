// Follows one job to its end through the server's event stream (SSE), with polling as the
// fallback when the stream cannot be opened (e.g. the server's stream limit, 503).
import { api } from './api.js';

const FINAL = ['succeeded', 'failed', 'cancelled'];
const PROGRESS_EVENTS = ['queued', 'started', 'iteration', 'progress', 'point'];

// The events carry no fraction; these mirror how the worker estimates the job's "progress"
// (server/job_worker.cpp), so the bar moves with each event without polling the job.
function fractionOf(kind, data, estimate) {
  if (typeof data.progress === 'number') return data.progress;
  if (kind === 'iteration') return Math.min(0.99, 1 - Math.exp(-data.iteration / 30));
  if (kind === 'progress' && estimate.expectedSimTime > 0) {
    return Math.min(0.99, data.sim_time_s / estimate.expectedSimTime);
  }
  return kind === 'queued' ? 0 : null;
}

// Resolves with the final job JSON. onEvent(kind, data, fraction|null) is called per event.
// `estimate.expectedSimTime` (s) lets a sim job's bar advance with simulated time. Aborting
// `signal` (the user moved to another job) stops following and resolves with null.
export function watchJob(jobId, onEvent, estimate = {}, signal = null) {
  return new Promise((resolve, reject) => {
    let finished = false;
    const finish = async (source) => {
      if (finished) return;
      finished = true;
      if (source) source.close(); // otherwise EventSource reconnects once the stream ends
      try {
        resolve(await api.job(jobId));
      } catch (e) {
        reject(e);
      }
    };

    const poll = async () => {
      if (finished) return;
      try {
        const job = await api.job(jobId);
        onEvent(job.state, {}, job.progress);
        if (FINAL.includes(job.state)) finish(null);
        else setTimeout(poll, 1000);
      } catch (e) {
        reject(e);
      }
    };

    const source = new EventSource(`/v1/jobs/${jobId}/events`);
    for (const kind of PROGRESS_EVENTS) {
      source.addEventListener(kind, (ev) => {
        const data = JSON.parse(ev.data);
        onEvent(kind, data, fractionOf(kind, data, estimate));
      });
    }
    for (const kind of FINAL) {
      source.addEventListener(kind, (ev) => {
        onEvent(kind, JSON.parse(ev.data), kind === 'succeeded' ? 1 : null);
        finish(source);
      });
    }
    // A dropped connection is retried by EventSource itself (with Last-Event-ID, so nothing is
    // lost); only a refused one (CLOSED) needs the polling fallback.
    source.onerror = () => {
      if (!finished && source.readyState === EventSource.CLOSED) poll();
    };
    if (signal) {
      signal.addEventListener('abort', () => {
        finished = true;
        source.close();
        resolve(null);
      });
    }
  });
}
