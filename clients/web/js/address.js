// What the page shows, kept in the address bar so it can be sent to a teammate: "#job=12" (one
// job) or "#compare=3,7" (two race lines side by side). Each move is a history entry, so the
// browser's back button returns to the previous view.

export function parseAddress(hash = location.hash) {
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  const positive = (text) => (/^[1-9]\d{0,17}$/.test(text || '') ? Number(text) : null);
  const job = positive(params.get('job'));
  if (job) return { view: 'job', job };
  const pair = (params.get('compare') || '').split(',');
  if (pair.length === 2 && positive(pair[0]) && positive(pair[1])) {
    return { view: 'compare', a: Number(pair[0]), b: Number(pair[1]) };
  }
  return { view: 'newest' };
}

export function addressOf(route) {
  if (route.view === 'job') return `#job=${route.job}`;
  if (route.view === 'compare') return `#compare=${route.a},${route.b}`;
  return '';
}

// Records a view the user moved to; no entry when the address already says it. `replace`
// for a view the page chose by itself (the newest job), which is no move of the user's.
export function showAddress(route, { replace = false } = {}) {
  const hash = addressOf(route);
  if (!hash || hash === location.hash) return;
  if (replace) history.replaceState(null, '', hash);
  else history.pushState(null, '', hash);
}
