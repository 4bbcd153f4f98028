// Two race lines of one track compared on the centre-line s axis (GET /v1/compare): both
// v_x(s) above the cumulative time difference t_B(s) − t_A(s), the way race engineers read a
// time-variance plot. Where the difference falls B gains time (green), where it rises B loses
// it (red); the sectors that differ most are marked on both panels. The s range is the page's
// (drag to zoom, double-click for the whole lap: s_zoom.js).
import { extent, extentWithin, markRange, prepare } from './canvas.js';
import { panel } from './profile_plot.js';
import { sAxis } from './s_zoom.js';

const MARGIN = { left: 52, right: 12, top: 10, bottom: 28, gap: 26 };
export const LINE_COLORS = { a: '#1565c0', b: '#ef6c00' };
const WON = 'rgba(46, 125, 50, 0.35)';
const LOST = 'rgba(198, 40, 40, 0.35)';

// Fills between the curve and zero, segment by segment, in the colour of its slope.
function shadeWonAndLost(ctx, box, scale, s, delta) {
  ctx.save();
  ctx.beginPath();
  ctx.rect(box.x, box.y, box.w, box.h);
  ctx.clip();
  for (let i = 1; i < s.length; i++) {
    const slope = delta[i] - delta[i - 1];
    if (slope === 0) continue;
    ctx.beginPath();
    ctx.moveTo(scale.sx(s[i - 1]), scale.sy(0));
    ctx.lineTo(scale.sx(s[i - 1]), scale.sy(delta[i - 1]));
    ctx.lineTo(scale.sx(s[i]), scale.sy(delta[i]));
    ctx.lineTo(scale.sx(s[i]), scale.sy(0));
    ctx.closePath();
    ctx.fillStyle = slope < 0 ? WON : LOST;
    ctx.fill();
  }
  ctx.restore();
}

function markSectors(ctx, box, scale, sectors) {
  ctx.save();
  ctx.beginPath();
  ctx.rect(box.x, box.y, box.w, box.h);
  ctx.clip();
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'center';
  for (const sector of sectors) {
    const x0 = scale.sx(sector.s_start_m);
    const x1 = scale.sx(sector.s_end_m);
    ctx.fillStyle = sector.delta_s < 0 ? 'rgba(46, 125, 50, 0.08)' : 'rgba(198, 40, 40, 0.08)';
    ctx.fillRect(x0, box.y, x1 - x0, box.h);
    ctx.fillStyle = sector.delta_s < 0 ? '#2e7d32' : '#c62828';
    const sign = sector.delta_s > 0 ? '+' : '';
    ctx.fillText(`${sector.name} ${sign}${sector.delta_s.toFixed(3)} s`, (x0 + x1) / 2,
      box.y + 12);
  }
  ctx.restore();
}

// comparison: the GET /v1/compare body; range: the s range shown. Returns { sAt(x) }.
export function drawComparePlot(canvas, comparison, range) {
  const { ctx, width, height } = prepare(canvas);
  const { samples } = comparison;
  const s = samples.s_m;
  const xRange = range;
  const w = width - MARGIN.left - MARGIN.right;
  const h = (height - MARGIN.top - MARGIN.bottom - MARGIN.gap) / 2;
  const top = { x: MARGIN.left, y: MARGIN.top, w, h };
  const bottom = { x: MARGIN.left, y: MARGIN.top + h + MARGIN.gap, w, h };

  const vMax = Math.ceil(extent([...samples.vx_a_mps, ...samples.vx_b_mps])[1] / 5) * 5;
  panel(ctx, top, xRange, [0, vMax], [
    { s, v: samples.vx_a_mps, color: LINE_COLORS.a, width: 2 },
    { s, v: samples.vx_b_mps, color: LINE_COLORS.b, width: 2 },
  ], 'vₓ [m/s]', '');

  const [lo, hi] = extentWithin(samples.delta_t_s, s, xRange);
  const reach = Math.max(Math.abs(lo), Math.abs(hi), 1e-3) * 1.15;
  const scale = panel(ctx, bottom, xRange, [-reach, reach],
    [{ s, v: samples.delta_t_s, color: '#222', width: 1.5 }], 't_B − t_A [s]', 's [m]');
  shadeWonAndLost(ctx, bottom, scale, s, samples.delta_t_s);
  markSectors(ctx, bottom, scale, comparison.largest_sectors);
  canvas.dataset.layers = 'speed-a speed-b delta sectors';
  markRange(canvas, xRange);
  return sAxis(MARGIN.left, w, xRange);
}
