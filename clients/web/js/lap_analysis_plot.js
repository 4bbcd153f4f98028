// The lap analysis of one lap (GET /v1/jobs/{id}/analysis): its channels stacked on one shared
// centre-line s axis, the way MoTeC i2 shows a lap: v_x over the plan's, the time to the plan,
// steering, throttle, lateral offset n, a_y and the controller's solve time. The s range is the
// caller's (drag to zoom, double-click for the whole lap), the same for every panel; a cursor
// at s marks every panel and `readout` gives the values there.
import { extent, extentWithin, markRange, prepare } from './canvas.js';
import { panel } from './profile_plot.js';
import { rampColor } from './colormap.js';
import { sAxis } from './s_zoom.js';

const MARGIN = { left: 56, right: 12, top: 8, bottom: 28, gap: 8 };
export const DRIVEN_COLOR = '#d0108a';
export const PLAN_COLOR = '#1565c0';

// The panels, top to bottom: a label, the lap's channel, the plan's (if it has one) and a unit.
function panelsOf(analysis) {
  const c = analysis.channels;
  const plan = analysis.plan;
  const rows = [
    { key: 'vx', label: 'vₓ [m/s]', v: c.vx_mps, plan: plan && plan.vx_mps, digits: 2 },
  ];
  if (analysis.delta_to_plan) {
    rows.push({ key: 'delta_t', label: 'Δt [s]', s: analysis.delta_to_plan.s_m,
      v: analysis.delta_to_plan.delta_t_s, digits: 3, zero: true });
  }
  rows.push(
    { key: 'steering', label: 'δ [rad]', v: c.delta_rad, plan: plan && plan.delta_rad, digits: 3, zero: true },
    { key: 'throttle', label: 'T [-]', v: c.throttle, plan: plan && plan.throttle, digits: 2, zero: true },
    { key: 'n', label: 'n [m]', v: c.n_m, plan: plan && plan.n_m, digits: 2, zero: true },
    { key: 'ay', label: 'a_y [m/s²]', v: c.ay_mps2, plan: plan && plan.ay_mps2, digits: 2, zero: true },
  );
  if (c.solve_time_ms) {
    rows.push({ key: 'solve', label: 'solve [ms]', v: c.solve_time_ms, digits: 2, floor: 0 });
  }
  return rows;
}

// The value of (s, v) at s, by linear interpolation (s increasing); null outside.
function valueAt(s, v, at) {
  if (!s.length || at < s[0] || at > s[s.length - 1]) return null;
  let lo = 0;
  let hi = s.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (s[mid] <= at) lo = mid;
    else hi = mid;
  }
  const w = s[hi] > s[lo] ? (at - s[lo]) / (s[hi] - s[lo]) : 0;
  return v[lo] + w * (v[hi] - v[lo]);
}

// view: { range: [s0, s1], cursor: s | null }. Returns the geometry the caller needs to turn a
// mouse position into an s: { sAt(x) }.
export function drawLapChannels(canvas, analysis, view) {
  const { ctx, width, height } = prepare(canvas);
  const rows = panelsOf(analysis);
  const s = analysis.channels.s_m;
  const planS = analysis.plan ? analysis.plan.s_m : null;
  const w = width - MARGIN.left - MARGIN.right;
  const h = (height - MARGIN.top - MARGIN.bottom - MARGIN.gap * (rows.length - 1)) / rows.length;
  const range = view.range;
  rows.forEach((row, k) => {
    const box = { x: MARGIN.left, y: MARGIN.top + k * (h + MARGIN.gap), w, h };
    const rowS = row.s || s;
    const series = [];
    if (row.plan && planS) series.push({ s: planS, v: row.plan, color: PLAN_COLOR, width: 1.5 });
    series.push({ s: rowS, v: row.v, color: DRIVEN_COLOR, width: 1.5 });
    let [lo, hi] = extentWithin(row.v, rowS, range);
    if (row.plan && planS) {
      const [plo, phi] = extentWithin(row.plan, planS, range);
      lo = Math.min(lo, plo);
      hi = Math.max(hi, phi);
    }
    if (row.zero) {
      lo = Math.min(lo, 0);
      hi = Math.max(hi, 0);
    }
    if (row.floor != null) lo = Math.min(lo, row.floor);
    const pad = (hi - lo || 1) * 0.08;
    const last = k === rows.length - 1;
    const scale = panel(ctx, box, range, [lo - pad, hi + pad], series, row.label, last ? 's [m]' : '');
    if (view.cursor != null && view.cursor >= range[0] && view.cursor <= range[1]) {
      ctx.strokeStyle = '#222';
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(scale.sx(view.cursor), box.y);
      ctx.lineTo(scale.sx(view.cursor), box.y + box.h);
      ctx.stroke();
    }
  });
  canvas.dataset.layers = rows.map((r) => r.key).join(' ');
  markRange(canvas, range);
  return sAxis(MARGIN.left, w, range);
}

// The values of every channel at s, for the readout beside the plot: "vₓ 12.31 (plan 12.80)".
export function readout(analysis, at) {
  const s = analysis.channels.s_m;
  const planS = analysis.plan ? analysis.plan.s_m : null;
  const parts = [`s ${at.toFixed(1)} m`];
  for (const row of panelsOf(analysis)) {
    const v = valueAt(row.s || s, row.v, at);
    if (v == null) continue;
    let text = `${row.label.split(' ')[0]} ${v.toFixed(row.digits)}`;
    const p = row.plan && planS ? valueAt(planS, row.plan, at) : null;
    if (p != null) text += ` (plan ${p.toFixed(row.digits)})`;
    parts.push(text);
  }
  return parts.join(' · ');
}

// The g-g diagram: a_y across, a_x up, one dot per logged step coloured by v_x (the map's
// ramp), and the car's friction envelope at each speed the API gives, labelled.
export function drawGG(canvas, gg) {
  const { ctx, width, height } = prepare(canvas);
  const { points, envelopes } = gg;
  const all = [...points.ax_mps2, ...points.ay_mps2.map(Math.abs)];
  for (const e of envelopes) all.push(...e.ax_mps2.map(Math.abs), ...e.ay_mps2.map(Math.abs));
  const reach = Math.max(...all.map(Math.abs), 1) * 1.08;
  const size = Math.min(width, height) - 40;
  const cx = width / 2;
  const cy = 16 + size / 2;
  const px = (ay) => cx + (ay / reach) * (size / 2);
  const py = (ax) => cy - (ax / reach) * (size / 2);
  ctx.strokeStyle = '#ccc';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(px(-reach), py(0));
  ctx.lineTo(px(reach), py(0));
  ctx.moveTo(px(0), py(-reach));
  ctx.lineTo(px(0), py(reach));
  ctx.stroke();
  ctx.fillStyle = '#666';
  ctx.textAlign = 'center';
  ctx.fillText('a_y [m/s²]', cx, cy + size / 2 + 18);
  ctx.fillText(`${reach.toFixed(0)}`, px(reach) - 8, py(0) + 14);
  ctx.fillText(`${(-reach).toFixed(0)}`, px(-reach) + 10, py(0) + 14);
  ctx.textAlign = 'left';
  ctx.fillText('a_x [m/s²]', px(0) + 4, 12);
  const [vLo, vHi] = extent(points.vx_mps);
  const span = vHi - vLo || 1;
  envelopes.forEach((e, k) => {
    ctx.beginPath();
    e.ay_mps2.forEach((ay, i) => (i ? ctx.lineTo(px(ay), py(e.ax_mps2[i])) : ctx.moveTo(px(ay), py(e.ax_mps2[i]))));
    ctx.closePath();
    ctx.strokeStyle = rampColor((e.vx_mps - vLo) / span);
    ctx.lineWidth = 1.2;
    ctx.setLineDash(k % 2 ? [4, 3] : []);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = ctx.strokeStyle;
    ctx.fillText(`${e.vx_mps} m/s`, px(e.max_ay_mps2) + 3, py(0) - 4 - 12 * k);
  });
  for (let i = 0; i < points.ax_mps2.length; i++) {
    ctx.fillStyle = rampColor((points.vx_mps[i] - vLo) / span);
    ctx.fillRect(px(points.ay_mps2[i]) - 1, py(points.ax_mps2[i]) - 1, 2.5, 2.5);
  }
  canvas.dataset.layers = `points envelopes-${envelopes.length}`;
}
