// The simulator's log (GET /v1/jobs/{id}/log) is a plain comma-separated table with a header
// row; the page needs only where the car was and how fast it went.

export function parseSimLog(text) {
  const lines = text.split(/\r?\n/).filter((l) => l && !l.startsWith('#'));
  const header = lines[0].split(',');
  const col = (name) => {
    const i = header.indexOf(name);
    if (i < 0) throw new Error(`simulation log has no column ${name}`);
    return i;
  };
  const idx = { s: col('s_m'), vx: col('vx_mps'), x: col('x_m'), y: col('y_m') };
  const out = { s: [], vx: [], x: [], y: [] };
  for (const line of lines.slice(1)) {
    const cells = line.split(',');
    for (const key of Object.keys(idx)) out[key].push(Number(cells[idx[key]]));
  }
  return out;
}
