// Speed profile v_x(s) above the track's curvature κ(s), two stacked panels on one shared s
// axis, so a reader sees the car brake where the curvature peaks. Both use the centre-line
// arc length s, the coordinate the track's curvature is given in. The s range is the page's
// (drag to zoom, double-click for the whole lap: s_zoom.js).
import { extent, formatTick, markRange, prepare, ticks } from './canvas.js';
import { sAxis } from './s_zoom.js';

const MARGIN = { left: 52, right: 12, top: 10, bottom: 28, gap: 26 };

// One panel of curves over s with its grid and axis labels; returns its scales, so a caller can
// draw more into it (the comparison shades where time is won and lost).
export function panel(ctx, box, xRange, yRange, series, yLabel, xLabel) {
  const sx = (v) => box.x + ((v - xRange[0]) / (xRange[1] - xRange[0])) * box.w;
  const sy = (v) => box.y + box.h - ((v - yRange[0]) / (yRange[1] - yRange[0] || 1)) * box.h;
  ctx.lineWidth = 1;
  ctx.fillStyle = '#666';
  ctx.textAlign = 'right';
  for (const y of ticks(...yRange, 4)) {
    ctx.strokeStyle = y === 0 ? '#bbb' : '#eee';
    ctx.beginPath();
    ctx.moveTo(box.x, sy(y));
    ctx.lineTo(box.x + box.w, sy(y));
    ctx.stroke();
    ctx.fillText(formatTick(y), box.x - 4, sy(y) + 4);
  }
  ctx.textAlign = 'center';
  for (const x of ticks(...xRange, 8)) {
    ctx.strokeStyle = '#eee';
    ctx.beginPath();
    ctx.moveTo(sx(x), box.y);
    ctx.lineTo(sx(x), box.y + box.h);
    ctx.stroke();
    if (xLabel) ctx.fillText(formatTick(x), sx(x), box.y + box.h + 14);
  }
  if (xLabel) ctx.fillText(xLabel, box.x + box.w - 20, box.y + box.h + 26);
  ctx.save();
  ctx.translate(12, box.y + box.h / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(yLabel, 0, 0);
  ctx.restore();
  ctx.strokeStyle = '#999';
  ctx.strokeRect(box.x, box.y, box.w, box.h);

  ctx.save();
  ctx.beginPath();
  ctx.rect(box.x, box.y, box.w, box.h);
  ctx.clip();
  for (const { s, v, color, width = 1.5, dash = [] } of series) {
    ctx.beginPath();
    for (let i = 0; i < s.length; i++) {
      // A new lap (s falls back) starts a new stroke instead of a line across the plot.
      if (i === 0 || s[i] < s[i - 1]) ctx.moveTo(sx(s[i]), sy(v[i]));
      else ctx.lineTo(sx(s[i]), sy(v[i]));
    }
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  ctx.restore();
  return { sx, sy };
}

// scene: { track, raceLine (points) | null, simLog ({s, vx}) | null }; range: the s range shown.
// Returns { sAt(x) }, or null with no track.
export function drawProfile(canvas, scene, range) {
  const { ctx, width, height } = prepare(canvas);
  canvas.dataset.layers = '';
  if (!scene.track) return null;
  const g = scene.track.geometry;
  const xRange = range;
  const w = width - MARGIN.left - MARGIN.right;
  const h = (height - MARGIN.top - MARGIN.bottom - MARGIN.gap) / 2;
  const top = { x: MARGIN.left, y: MARGIN.top, w, h };
  const bottom = { x: MARGIN.left, y: MARGIN.top + h + MARGIN.gap, w, h };

  const speed = [];
  if (scene.raceLine) {
    speed.push({
      s: scene.raceLine.map((p) => p.s),
      v: scene.raceLine.map((p) => p.vx),
      color: '#1565c0',
      width: 2,
    });
  }
  if (scene.simLog) {
    speed.push({ s: scene.simLog.s, v: scene.simLog.vx, color: '#d0108a', dash: [6, 3] });
  }
  const allV = speed.flatMap((series) => series.v);
  const vRange = allV.length ? [0, Math.ceil(extent(allV)[1] / 5) * 5] : [0, 30];
  panel(ctx, top, xRange, vRange, speed, 'vₓ [m/s]', '');

  const kMax = Math.max(extent(g.curvature.map(Math.abs))[1], 1e-3) * 1.1;
  panel(
    ctx,
    bottom,
    xRange,
    [-kMax, kMax],
    [{ s: g.s, v: g.curvature, color: '#444' }],
    'κ [1/m]',
    's [m]',
  );
  canvas.dataset.layers = ['curvature', ...(scene.raceLine ? ['speed'] : []),
    ...(scene.simLog ? ['sim'] : [])].join(' ');
  markRange(canvas, xRange);
  return sAxis(MARGIN.left, w, xRange);
}
