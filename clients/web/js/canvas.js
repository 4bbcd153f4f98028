// Canvas helpers shared by the plots: a sharp backing store on HiDPI screens, axis ticks at
// round numbers, and a poly-line painter. Our own few lines instead of a plotting library
// keep the page free of dependencies and working offline.

// Sizes the backing store to the element's CSS size × devicePixelRatio and returns a context
// that draws in CSS pixels.
export function prepare(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const width = canvas.clientWidth;
  const height = canvas.clientHeight;
  canvas.width = Math.round(width * ratio);
  canvas.height = Math.round(height * ratio);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, width, height);
  ctx.font = '12px system-ui, sans-serif';
  return { ctx, width, height };
}

// About `count` ticks on 1-2-5 steps covering [min, max].
export function ticks(min, max, count = 5) {
  if (!(max > min)) return [min];
  const raw = (max - min) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw);
  const out = [];
  for (let v = Math.ceil(min / step) * step; v <= max + step * 1e-9; v += step) {
    out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return out;
}

export function extent(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  return [lo, hi];
}

// The extent of the values whose s lies in range (all of them if none does): a zoomed plot
// scales its y axis to what it shows.
export function extentWithin(values, s, range) {
  const inside = values.filter((_, i) => s[i] >= range[0] && s[i] <= range[1]);
  return extent(inside.length ? inside : values);
}

// The s range a plot shows, as its data-range attribute ("s0,s1", 0.1 m), for tests and readers.
export function markRange(canvas, range) {
  canvas.dataset.range = `${range[0].toFixed(1)},${range[1].toFixed(1)}`;
}

export function strokePath(ctx, xs, ys, { color, width = 1, closed = false, dash = [] }) {
  if (xs.length < 2) return;
  ctx.beginPath();
  ctx.moveTo(xs[0], ys[0]);
  for (let i = 1; i < xs.length; i++) ctx.lineTo(xs[i], ys[i]);
  if (closed) ctx.closePath();
  ctx.setLineDash(dash);
  ctx.strokeStyle = color;
  ctx.lineWidth = width;
  ctx.stroke();
  ctx.setLineDash([]);
}

export function formatTick(v) {
  return Math.abs(v) >= 100 || Number.isInteger(v) ? String(Math.round(v)) : v.toPrecision(2);
}
