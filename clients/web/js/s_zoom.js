// Drag across a plot's s axis to zoom into that range, double-click for the whole lap. The page
// keeps one s range for every plot over s (the profile, the comparison, the lap analysis), so a
// corner zoomed into in one plot is the same corner in the others.
//
// plot: {
//   geometry(): what the plot's last draw returned, { sAt(x) } (x in CSS pixels), or null,
//   range(): the s range shown, [s0, s1],
//   setRange([s0, s1] | null): null is the whole lap,
//   onHover(s): optional, the s under the mouse (a cursor and its readout),
// }
export function wireSZoom(canvas, plot) {
  let dragFrom = null;
  const sOf = (ev) => {
    const geometry = plot.geometry();
    if (!geometry) return null;
    const rect = canvas.getBoundingClientRect();
    const [lo, hi] = plot.range();
    return Math.min(hi, Math.max(lo, geometry.sAt(ev.clientX - rect.left)));
  };
  canvas.addEventListener('mousedown', (ev) => {
    dragFrom = sOf(ev);
  });
  canvas.addEventListener('mousemove', (ev) => {
    if (!plot.onHover) return;
    const s = sOf(ev);
    if (s != null) plot.onHover(s);
  });
  canvas.addEventListener('mouseup', (ev) => {
    const s = sOf(ev);
    // Less than a metre is a click, not a drag.
    if (dragFrom != null && s != null && Math.abs(s - dragFrom) > 1) {
      plot.setRange([Math.min(s, dragFrom), Math.max(s, dragFrom)]);
    }
    dragFrom = null;
  });
  canvas.addEventListener('dblclick', () => plot.setRange(null));
}

// x (CSS pixels) → s for a plot whose panels span [left, left + width] over `range`.
export function sAxis(left, width, range) {
  return { sAt: (x) => range[0] + ((x - left) / width) * (range[1] - range[0]) };
}
