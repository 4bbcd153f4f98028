// The track seen from above at equal axis scale (1 m is as long in x as in y): the surface
// between the edges, the centre line, the race line coloured by speed and the driven line of a
// simulation over it. The canvas's data-layers attribute names what is drawn, so a test can
// tell a drawn map from an empty canvas without reading pixels.
import { extent, formatTick, prepare, strokePath, ticks } from './canvas.js';
import { rampColor } from './colormap.js';

const MARGIN = { left: 44, right: 12, top: 12, bottom: 28 };

// Equal scale: the larger relative extent fills its side, the other is centred.
function equalView(geometry, width, height) {
  const [x0, x1] = extent([...geometry.left_x, ...geometry.right_x]);
  const [y0, y1] = extent([...geometry.left_y, ...geometry.right_y]);
  const w = width - MARGIN.left - MARGIN.right;
  const h = height - MARGIN.top - MARGIN.bottom;
  const scale = Math.min(w / (x1 - x0 || 1), h / (y1 - y0 || 1));
  const cx = MARGIN.left + (w - (x1 - x0) * scale) / 2;
  const cy = MARGIN.top + (h + (y1 - y0) * scale) / 2;
  return {
    px: (x) => cx + (x - x0) * scale,
    py: (y) => cy - (y - y0) * scale, // canvas y grows downwards, the map's northwards
    xRange: [x0 - (cx - MARGIN.left) / scale, x0 + (width - MARGIN.right - cx) / scale],
    yRange: [y0 - (height - MARGIN.bottom - cy) / scale, y0 + (cy - MARGIN.top) / scale],
  };
}

function drawGrid(ctx, view, width, height) {
  ctx.fillStyle = '#666';
  ctx.strokeStyle = '#eee';
  ctx.lineWidth = 1;
  ctx.textAlign = 'center';
  for (const x of ticks(...view.xRange, 8)) {
    const p = view.px(x);
    ctx.beginPath();
    ctx.moveTo(p, MARGIN.top);
    ctx.lineTo(p, height - MARGIN.bottom);
    ctx.stroke();
    ctx.fillText(formatTick(x), p, height - MARGIN.bottom + 14);
  }
  ctx.textAlign = 'right';
  for (const y of ticks(...view.yRange, 6)) {
    const p = view.py(y);
    ctx.beginPath();
    ctx.moveTo(MARGIN.left, p);
    ctx.lineTo(width - MARGIN.right, p);
    ctx.stroke();
    ctx.fillText(formatTick(y), MARGIN.left - 4, p + 4);
  }
  ctx.textAlign = 'center';
  ctx.fillText('x [m]', width - MARGIN.right - 20, height - 2);
  ctx.save();
  ctx.translate(10, MARGIN.top + 20);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText('y [m]', 0, 0);
  ctx.restore();
}

function drawSurface(ctx, g, view) {
  // Even-odd fill of both edge loops paints exactly the ring between them.
  ctx.beginPath();
  for (const [xs, ys] of [
    [g.left_x, g.left_y],
    [g.right_x, g.right_y],
  ]) {
    ctx.moveTo(view.px(xs[0]), view.py(ys[0]));
    for (let i = 1; i < xs.length; i++) ctx.lineTo(view.px(xs[i]), view.py(ys[i]));
    ctx.closePath();
  }
  ctx.fillStyle = '#dcdcdc';
  ctx.fill('evenodd');
  const edge = { color: '#333', width: 1.5, closed: true };
  strokePath(ctx, g.left_x.map(view.px), g.left_y.map(view.py), edge);
  strokePath(ctx, g.right_x.map(view.px), g.right_y.map(view.py), edge);
  strokePath(ctx, g.x.map(view.px), g.y.map(view.py), {
    color: '#888',
    width: 1,
    closed: true,
    dash: [4, 4],
  });
  // Start/finish: a short bar across the track at s = 0.
  ctx.beginPath();
  ctx.moveTo(view.px(g.left_x[0]), view.py(g.left_y[0]));
  ctx.lineTo(view.px(g.right_x[0]), view.py(g.right_y[0]));
  ctx.strokeStyle = '#000';
  ctx.lineWidth = 3;
  ctx.stroke();
}

// Segment by segment, each in the colour of its starting node's speed.
function drawRaceLine(ctx, points, view, speedRange) {
  const [v0, v1] = speedRange;
  ctx.lineWidth = 3;
  ctx.lineCap = 'round';
  for (let i = 0; i < points.length; i++) {
    const a = points[i];
    const b = points[(i + 1) % points.length];
    ctx.beginPath();
    ctx.moveTo(view.px(a.x), view.py(a.y));
    ctx.lineTo(view.px(b.x), view.py(b.y));
    ctx.strokeStyle = rampColor((a.vx - v0) / (v1 - v0 || 1));
    ctx.stroke();
  }
  ctx.lineCap = 'butt';
}

// The lines of a comparison, each in its own colour, and a label at the centre line's middle
// of each sector that differs most.
function drawComparedLines(ctx, g, view, compared) {
  // Two lines of one track often lie on top of each other: the first is drawn wider, so both
  // stay visible where they coincide.
  compared.lines.forEach(({ points, color }, i) => {
    strokePath(ctx, points.map((p) => view.px(p.x)), points.map((p) => view.py(p.y)), {
      color,
      width: i === 0 ? 5 : 2,
      closed: true,
    });
  });
  ctx.font = 'bold 12px system-ui, sans-serif';
  ctx.textAlign = 'center';
  for (const sector of compared.sectors) {
    const middle = (sector.s_start_m + sector.s_end_m) / 2;
    let i = g.s.findIndex((s) => s >= middle);
    if (i < 0) i = g.s.length - 1;
    ctx.fillStyle = sector.delta_s < 0 ? '#2e7d32' : '#c62828';
    ctx.fillText(sector.name, view.px(g.x[i]), view.py(g.y[i]) - 6);
  }
}

// scene: { track (GET /v1/tracks/{id}), raceLine (its points) | null, speedRange, driven | null,
// compared: { lines: [{points, color}], sectors } | null (then the race line is not drawn) }
export function drawTrackMap(canvas, scene) {
  const { ctx, width, height } = prepare(canvas);
  const layers = [];
  if (scene.track) {
    const g = scene.track.geometry;
    const view = equalView(g, width, height);
    drawGrid(ctx, view, width, height);
    drawSurface(ctx, g, view);
    layers.push('track');
    if (scene.compared) {
      drawComparedLines(ctx, g, view, scene.compared);
      layers.push('compare-a', 'compare-b');
    } else if (scene.raceLine) {
      drawRaceLine(ctx, scene.raceLine, view, scene.speedRange);
      layers.push('raceline');
    }
    if (!scene.compared && scene.driven && scene.driven.x.length > 1) {
      strokePath(ctx, scene.driven.x.map(view.px), scene.driven.y.map(view.py), {
        color: '#d0108a',
        width: 1.5,
        dash: [6, 3],
      });
      const last = scene.driven.x.length - 1;
      ctx.fillStyle = '#d0108a';
      ctx.beginPath();
      ctx.arc(view.px(scene.driven.x[last]), view.py(scene.driven.y[last]), 4, 0, 2 * Math.PI);
      ctx.fill();
      layers.push('driven');
    }
  }
  canvas.dataset.layers = layers.join(' ');
}
