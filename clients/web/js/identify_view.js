// An identify job's fit (docs/identify.md): the identified values with their 95% intervals
// against the vehicle file's, and the model's residuals per sample before and after the fit.
import { extent, formatTick, prepare, strokePath, ticks } from './canvas.js';

const CHANNELS = [
  { name: 'dvx_mps2', label: 'dvₓ/dt residual [m/s²]' },
  { name: 'dvy_mps2', label: 'dv_y/dt residual [m/s²]' },
  { name: 'dr_radps2', label: 'dr/dt residual [rad/s²]' },
];
const FILE_COLOR = '#9a9a9a';
const FIT_COLOR = '#1f6fd1';

// GET /v1/jobs/{id}/residuals: time_s, then the three channels with the file's values, then
// with the identified ones.
export function parseResiduals(text) {
  const lines = text.split(/\r?\n/).filter((l) => l && !l.startsWith('#'));
  const header = lines[0].split(',');
  const col = (name) => {
    const i = header.indexOf(name);
    if (i < 0) throw new Error(`residuals have no column ${name}`);
    return i;
  };
  const t = col('time_s');
  const file = CHANNELS.map((c) => col(`${c.name}_file`));
  const fit = CHANNELS.map((c) => col(`${c.name}_identified`));
  const out = { time: [], file: CHANNELS.map(() => []), identified: CHANNELS.map(() => []) };
  for (const line of lines.slice(1)) {
    const cells = line.split(',').map(Number);
    out.time.push(cells[t]);
    file.forEach((i, c) => out.file[c].push(cells[i]));
    fit.forEach((i, c) => out.identified[c].push(cells[i]));
  }
  return out;
}

function rms(values) {
  let sum = 0;
  for (const v of values) sum += v * v;
  return values.length ? Math.sqrt(sum / values.length) : NaN;
}

function cell(text, className) {
  const td = document.createElement('td');
  td.textContent = text;
  if (className) td.className = className;
  return td;
}

const number = (v) => (typeof v === 'number' ? v.toPrecision(4) : '–');

// One row per identified parameter: the file's value, the identified one, the change and the
// 95% interval. Returns the rows written.
export function renderIdentifyTable(table, identification) {
  const body = table.tBodies[0];
  body.replaceChildren();
  for (const p of identification.parameters || []) {
    const tr = document.createElement('tr');
    tr.dataset.key = p.key;
    const change = 100 * (p.value / p.nominal - 1);
    tr.append(
      cell(p.key),
      cell(number(p.nominal), 'num'),
      cell(number(p.value), 'num'),
      cell(`${change >= 0 ? '+' : ''}${change.toFixed(2)} %`, 'num'),
      cell(`${number(p.ci95[0])} … ${number(p.ci95[1])}`, 'num'),
      cell(number(p.std_error), 'num'),
    );
    body.append(tr);
  }
  return body.rows.length;
}

// Each channel's rms with the file's values and the identified ones, as the result has them.
export function renderResidualTable(table, identification) {
  const body = table.tBodies[0];
  body.replaceChildren();
  for (const c of identification.residuals || []) {
    const tr = document.createElement('tr');
    tr.dataset.channel = c.name;
    tr.append(
      cell(c.name),
      cell(number(c.rms_nominal), 'num'),
      cell(number(c.rms_identified), 'num'),
      cell(typeof c.lag1_autocorrelation === 'number' ? c.lag1_autocorrelation.toFixed(2) : '–', 'num'),
    );
    body.append(tr);
  }
}

// Each parameter on its own row, in percent of the file's value: the file at 0 (dashed), the
// identified value (a dot) and its 95% interval (a bar).
export function drawIntervals(canvas, identification) {
  const params = identification.parameters || [];
  const { ctx, width, height } = prepare(canvas);
  const pct = (p, v) => 100 * (v / p.nominal - 1);
  const all = params.flatMap((p) => [pct(p, p.ci95[0]), pct(p, p.ci95[1]), 0]);
  let [lo, hi] = extent(all);
  const pad = Math.max(1, 0.15 * (hi - lo));
  lo -= pad;
  hi += pad;
  const left = 110;
  const right = width - 16;
  const top = 10;
  const rowHeight = (height - top - 28) / Math.max(1, params.length);
  const x = (v) => left + ((v - lo) / (hi - lo)) * (right - left);
  ctx.fillStyle = '#444';
  ctx.textAlign = 'center';
  for (const v of ticks(lo, hi, 6)) {
    strokePath(ctx, [x(v), x(v)], [top, height - 28], { color: '#eee' });
    ctx.fillText(`${formatTick(v)} %`, x(v), height - 12);
  }
  strokePath(ctx, [x(0), x(0)], [top, height - 28], { color: FILE_COLOR, dash: [4, 3] });
  params.forEach((p, i) => {
    const y = top + (i + 0.5) * rowHeight;
    ctx.fillStyle = '#222';
    ctx.textAlign = 'right';
    ctx.fillText(p.key, left - 8, y + 4);
    strokePath(ctx, [x(pct(p, p.ci95[0])), x(pct(p, p.ci95[1]))], [y, y], { color: FIT_COLOR, width: 6 });
    ctx.beginPath();
    ctx.arc(x(pct(p, p.value)), y, 4.5, 0, 2 * Math.PI);
    ctx.fillStyle = '#0b3d80';
    ctx.fill();
  });
  canvas.dataset.parameters = String(params.length);
  canvas.dataset.changesPct = params.map((p) => pct(p, p.value).toFixed(2)).join(',');
}

// Three panels over time, one per channel: the residuals with the file's values (grey) and the
// identified ones (blue). Each panel's title has both rms, recomputed from what is drawn.
export function drawResiduals(canvas, data) {
  const { ctx, width, height } = prepare(canvas);
  const left = 56;
  const right = width - 12;
  const panel = height / CHANNELS.length;
  const [t0, t1] = extent(data.time);
  const x = (t) => left + ((t - t0) / (t1 - t0 || 1)) * (right - left);
  const xs = data.time.map(x);
  const rmsShown = [];
  CHANNELS.forEach((c, k) => {
    const top = k * panel + 20;
    const bottom = (k + 1) * panel - (k === CHANNELS.length - 1 ? 22 : 8);
    const [lo, hi] = extent([...data.file[k], ...data.identified[k]]);
    const span = hi - lo || 1;
    const y = (v) => bottom - ((v - lo) / span) * (bottom - top);
    ctx.fillStyle = '#444';
    ctx.textAlign = 'right';
    for (const v of ticks(lo, hi, 3)) {
      strokePath(ctx, [left, right], [y(v), y(v)], { color: v === 0 ? '#bbb' : '#f0f0f0' });
      ctx.fillText(formatTick(v), left - 6, y(v) + 4);
    }
    strokePath(ctx, xs, data.file[k].map(y), { color: FILE_COLOR });
    strokePath(ctx, xs, data.identified[k].map(y), { color: FIT_COLOR });
    const before = rms(data.file[k]);
    const after = rms(data.identified[k]);
    rmsShown.push([before, after]);
    ctx.textAlign = 'left';
    ctx.fillStyle = '#222';
    ctx.fillText(
      `${c.label}: rms ${before.toPrecision(3)} with the file's values, ${after.toPrecision(3)} identified`,
      left,
      top - 6,
    );
  });
  ctx.textAlign = 'center';
  ctx.fillStyle = '#444';
  for (const t of ticks(t0, t1, 8)) ctx.fillText(`${formatTick(t)} s`, x(t), height - 6);
  canvas.dataset.samples = String(data.time.length);
  canvas.dataset.rms = rmsShown.map(([a, b]) => `${a.toPrecision(4)}/${b.toPrecision(4)}`).join(',');
}
