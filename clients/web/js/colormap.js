// Speed → colour, slow blue to fast red (a perceptually ordered ramp that stays readable on
// white). The legend's CSS gradient is built from the same stops, so map and legend agree.

const STOPS = [
  [0.0, [48, 18, 59]],
  [0.25, [40, 120, 240]],
  [0.5, [30, 200, 140]],
  [0.75, [250, 190, 40]],
  [1.0, [200, 30, 20]],
];

function mix(a, b, t) {
  return a.map((v, i) => Math.round(v + (b[i] - v) * t));
}

// t in [0, 1]
export function rampColor(t) {
  const u = Math.min(1, Math.max(0, t));
  for (let i = 1; i < STOPS.length; i++) {
    const [t1, c1] = STOPS[i];
    const [t0, c0] = STOPS[i - 1];
    if (u <= t1) return `rgb(${mix(c0, c1, (u - t0) / (t1 - t0)).join(',')})`;
  }
  return `rgb(${STOPS[STOPS.length - 1][1].join(',')})`;
}

export function rampGradientCss() {
  const parts = STOPS.map(([t, c]) => `rgb(${c.join(',')}) ${t * 100}%`);
  return `linear-gradient(to right, ${parts.join(', ')})`;
}
