// A sweep's table (GET /v1/jobs/{id}/result) drawn: lap time against the parameter for one
// parameter (a line through the solved points), a heat map of the lap time over both for two
// (fast blue to slow red, the map's ramp; a point not solved yet or failed stays blank).
// A frontier job's table is its own line: lap time against energy per lap. The canvas says what it
// drew in data-kind ("line" | "heatmap" | "frontier") and data-points (the solved points drawn),
// for tests and readers.
import { extent, formatTick, prepare, strokePath, ticks } from './canvas.js';
import { rampColor } from './colormap.js';

const MARGIN = { left: 64, right: 16, top: 14, bottom: 40 };

function solvedRows(table) {
  return table.points.filter((p) => p.state === 'solved' && typeof p.lap_time_s === 'number');
}

function label(param) {
  return param.unit ? `${param.name} [${param.unit}]` : param.name;
}

function axes(ctx, width, height, xr, yr, xLabel, yLabel) {
  const x = (v) => MARGIN.left + ((v - xr[0]) / (xr[1] - xr[0] || 1)) * (width - MARGIN.left - MARGIN.right);
  const y = (v) => height - MARGIN.bottom - ((v - yr[0]) / (yr[1] - yr[0] || 1)) *
    (height - MARGIN.top - MARGIN.bottom);
  ctx.fillStyle = '#333';
  ctx.strokeStyle = '#ccc';
  ctx.textAlign = 'center';
  for (const t of ticks(xr[0], xr[1])) {
    ctx.fillText(formatTick(t), x(t), height - MARGIN.bottom + 14);
  }
  ctx.fillText(xLabel, (MARGIN.left + width - MARGIN.right) / 2, height - 6);
  ctx.textAlign = 'right';
  for (const t of ticks(yr[0], yr[1])) {
    ctx.fillText(formatTick(t), MARGIN.left - 6, y(t) + 4);
  }
  ctx.save();
  ctx.translate(12, (MARGIN.top + height - MARGIN.bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.fillText(yLabel, 0, 0);
  ctx.restore();
  ctx.strokeRect(MARGIN.left, MARGIN.top, width - MARGIN.left - MARGIN.right,
    height - MARGIN.top - MARGIN.bottom);
  return { x, y };
}

// A line through the points, each marked with a dot.
function drawCurve(ctx, xs, ys) {
  strokePath(ctx, xs, ys, {color: '#1f5fbf', width: 2});
  ctx.fillStyle = '#1f5fbf';
  for (let i = 0; i < xs.length; i++) {
    ctx.beginPath();
    ctx.arc(xs[i], ys[i], 3, 0, 2 * Math.PI);
    ctx.fill();
  }
}

function drawLine(canvas, table) {
  const { ctx, width, height } = prepare(canvas);
  const param = table.params[0];
  const rows = solvedRows(table);
  const xr = extent(param.values);
  let yr = rows.length ? extent(rows.map((r) => r.lap_time_s)) : [0, 1];
  if (yr[1] - yr[0] < 1e-6) yr = [yr[0] - 0.01, yr[1] + 0.01];
  const { x, y } = axes(ctx, width, height, xr, yr, label(param), 'lap time [s]');
  const xs = rows.map((r) => x(r.values[param.name]));
  const ys = rows.map((r) => y(r.lap_time_s));
  drawCurve(ctx, xs, ys);
  canvas.dataset.kind = 'line';
  canvas.dataset.points = String(rows.length);
}

function drawHeatmap(canvas, table) {
  const { ctx, width, height } = prepare(canvas);
  const [p0, p1] = table.params;
  const rows = solvedRows(table);
  const n0 = p0.values.length;
  const n1 = p1.values.length;
  const lap = rows.length ? extent(rows.map((r) => r.lap_time_s)) : [0, 1];
  // Cells centred on the points: the axes span half a step beyond the ends.
  const half = (values) => (values.length > 1 ? (values[1] - values[0]) / 2 : 0.5);
  const xr = [p1.values[0] - half(p1.values), p1.values[n1 - 1] + half(p1.values)];
  const yr = [p0.values[0] - half(p0.values), p0.values[n0 - 1] + half(p0.values)];
  const { x, y } = axes(ctx, width, height, [Math.min(...xr), Math.max(...xr)],
    [Math.min(...yr), Math.max(...yr)], label(p1), label(p0));
  for (const r of rows) {
    const i0 = Math.floor(r.point / n1);
    const i1 = r.point % n1;
    const xa = x(p1.values[i1] - half(p1.values));
    const xb = x(p1.values[i1] + half(p1.values));
    const ya = y(p0.values[i0] - half(p0.values));
    const yb = y(p0.values[i0] + half(p0.values));
    ctx.fillStyle = rampColor(lap[1] > lap[0] ? (r.lap_time_s - lap[0]) / (lap[1] - lap[0]) : 0);
    ctx.fillRect(Math.min(xa, xb), Math.min(ya, yb), Math.abs(xb - xa) + 0.5, Math.abs(yb - ya) + 0.5);
  }
  canvas.dataset.kind = 'heatmap';
  canvas.dataset.points = String(rows.length);
}

// A frontier's table: lap time against the energy each lap used (at most its budget; a budget
// above what the free lap takes gives the free lap's energy), in budget order. data-plotted lists
// the points drawn, [energy kWh, lap s, x px, y px] each, so a test can check them against the
// stored table and the canvas's pixels.
function drawFrontier(canvas, table) {
  const {ctx, width, height} = prepare(canvas);
  const rows = solvedRows(table).filter((r) => typeof r.energy_per_lap_kwh === 'number');
  const energy = rows.map((r) => r.energy_per_lap_kwh);
  let xr = rows.length ? extent(energy) : extent(table.params[0].values);
  if (xr[1] - xr[0] < 1e-9) xr = [xr[0] - 0.001, xr[1] + 0.001];
  let yr = rows.length ? extent(rows.map((r) => r.lap_time_s)) : [0, 1];
  if (yr[1] - yr[0] < 1e-6) yr = [yr[0] - 0.01, yr[1] + 0.01];
  const {x, y} = axes(ctx, width, height, xr, yr, 'energy per lap [kWh]', 'lap time [s]');
  const xs = rows.map((r) => x(r.energy_per_lap_kwh));
  const ys = rows.map((r) => y(r.lap_time_s));
  drawCurve(ctx, xs, ys);
  canvas.dataset.kind = 'frontier';
  canvas.dataset.points = String(rows.length);
  canvas.dataset.plotted =
      JSON.stringify(rows.map((r, i) => [r.energy_per_lap_kwh, r.lap_time_s, xs[i], ys[i]]));
}

function frontierCaption(table) {
  const rows = solvedRows(table);
  if (!rows.length) return `${table.total} budgets, none solved yet`;
  const best = rows.reduce((a, b) => (b.lap_time_s < a.lap_time_s ? b : a));
  const tight = rows[0];
  const slope = typeof tight.seconds_per_kwh === 'number' ?
      `, ${tight.seconds_per_kwh.toFixed(1)} s per kWh there` :
      '';
  return `${rows.length} of ${table.total} budgets solved; fastest ${
             best.lap_time_s.toFixed(3)} s ` +
      `using ${best.energy_per_lap_kwh.toFixed(4)} kWh; at ${
             tight.values.energy_per_lap_kwh} kWh ` +
      `${tight.lap_time_s.toFixed(3)} s${slope}`;
}

// Draws the table; returns the caption's text (the fastest point, the lap-time range).
export function drawSweepPlot(canvas, table) {
  delete canvas.dataset.plotted;
  if (table.type === 'frontier') {
    drawFrontier(canvas, table);
    return frontierCaption(table);
  }
  if (table.params.length === 1) drawLine(canvas, table);
  else drawHeatmap(canvas, table);
  const rows = solvedRows(table);
  if (!rows.length) return `${table.total} points, none solved yet`;
  const best = rows.reduce((a, b) => (b.lap_time_s < a.lap_time_s ? b : a));
  const worst = rows.reduce((a, b) => (b.lap_time_s > a.lap_time_s ? b : a));
  const at = (r) => Object.entries(r.values).map(([k, v]) => `${k} = ${v}`).join(', ');
  const range = table.params.length === 2
    ? ` (blue ${best.lap_time_s.toFixed(3)} s to red ${worst.lap_time_s.toFixed(3)} s)` : '';
  return `${rows.length} of ${table.total} points solved; fastest ${best.lap_time_s.toFixed(3)} s ` +
    `at ${at(best)}${range}`;
}
