// End to end in real headless Chromium: the page served by a real pitwall-server uploads FSG,
// solves its race line, draws it, and downloads exactly the bytes the API serves; a broken
// upload shows the API's own error text. Every wait is for a condition, never a fixed sleep.
//
// PITWALL_SERVER    path of pitwall-server (required; tests/browser/run.sh sets it)
// CHROMIUM          browser binary (default /usr/bin/chromium)
// PITWALL_SHARED    the shared data folder (default: ../shared beside the repository)
// PITWALL_SCREENSHOT where to save the screenshot after the LTO job (default: a temp file);
//                   PITWALL_SCREENSHOT=docs/web-page.png refreshes the one in the docs
// PITWALL_COMPARE_SCREENSHOT the same for the comparison view (docs/web-compare.png)
// PITWALL_ANALYSIS_SCREENSHOT the same for a sim's lap analysis (docs/web-analysis.png)
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from './server.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const shared = process.env.PITWALL_SHARED || path.resolve(repo, '../shared');
const fsgTrack = path.join(shared, 'data/tracks/amz_fssim/FSG.yaml');
const screenshotPath = path.resolve(
  process.env.PITWALL_SCREENSHOT || path.join(tmpdir(), 'pitwall-web-page.png'),
);
const compareScreenshotPath = path.resolve(
  process.env.PITWALL_COMPARE_SCREENSHOT || path.join(tmpdir(), 'pitwall-web-compare.png'),
);
const analysisScreenshotPath = path.resolve(
  process.env.PITWALL_ANALYSIS_SCREENSHOT || path.join(tmpdir(), 'pitwall-web-analysis.png'),
);
const SOLVE_TIMEOUT_MS = 300000; // ~2 s on an idle machine; CI shares two cores with builds

let server;
let browser;
let page;
const pageErrors = [];

before(async () => {
  assert.ok(process.env.PITWALL_SERVER, 'set PITWALL_SERVER to the pitwall-server binary');
  server = await startServer(path.resolve(process.env.PITWALL_SERVER), path.join(repo, 'clients/web'));
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    // Chromium's sandbox refuses to start as root, which CI is.
    args: process.getuid && process.getuid() === 0 ? ['--no-sandbox'] : [],
  });
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 } });
  page = await context.newPage();
  page.setDefaultTimeout(60000);
  page.on('pageerror', (e) => pageErrors.push(e.message));
  // Chromium logs every non-2xx response as a console error; the error test makes one on purpose.
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) pageErrors.push(m.text());
  });
  await page.goto(server.baseUrl + '/');
  await page.waitForSelector('body[data-ready="true"]');
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.stop();
});

async function apiBytes(urlPath) {
  const response = await fetch(server.baseUrl + urlPath);
  assert.equal(response.status, 200, `${urlPath}: ${response.status}`);
  return Buffer.from(await response.arrayBuffer());
}

// A multipart upload as a browser sends it. Node 18's fetch (undici 5) serialises FormData
// without the CRLF after the closing boundary, which cpp-httplib 0.11.4 refuses with a 400, so the
// test writes the body itself. parts: [{ name, value, filename?, type? }].
function multipartBody(parts) {
  const boundary = `----pitwall-browser-test-${Date.now().toString(16)}`;
  const chunks = [];
  for (const { name, value, filename, type } of parts) {
    let head = `--${boundary}\r\nContent-Disposition: form-data; name="${name}"`;
    if (filename) head += `; filename="${filename}"\r\nContent-Type: ${type || 'application/octet-stream'}`;
    chunks.push(Buffer.from(`${head}\r\n\r\n`), Buffer.from(value), Buffer.from('\r\n'));
  }
  chunks.push(Buffer.from(`--${boundary}--\r\n`));
  return { body: Buffer.concat(chunks), type: `multipart/form-data; boundary=${boundary}` };
}

function uploadTrack(base, parts, headers = {}) {
  const { body, type } = multipartBody(parts);
  return fetch(`${base}/v1/tracks`, { method: 'POST', body, headers: { ...headers, 'Content-Type': type } });
}

async function download(selector) {
  const [file] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  return readFile(await file.path());
}

// Pixels far from grey: the race line's colours (the track itself is drawn in greys).
// Drags across a plot over s from fraction f0 to f1 of its width; returns the s range it then
// shows (its data-range), once it differs from the one before.
async function dragAcross(p, selector, f0, f1) {
  // Mouse positions are the viewport's: a plot below the fold must be scrolled to first.
  await p.locator(selector).scrollIntoViewIfNeeded();
  const box = await p.locator(selector).boundingBox();
  const before = await p.getAttribute(selector, 'data-range');
  const y = box.y + Math.min(100, box.height * 0.3);
  await p.mouse.move(box.x + box.width * f0, y);
  await p.mouse.down();
  await p.mouse.move(box.x + box.width * f1, y, { steps: 4 });
  await p.mouse.up();
  await p.waitForFunction(([sel, b]) => document.querySelector(sel).dataset.range !== b, [selector, before]);
  return (await p.getAttribute(selector, 'data-range')).split(',').map(Number);
}

// The selected option's label of every visible select in `scope` fits the select (text width,
// in the select's own font, plus the room of its arrow): nothing is cut off.
function cutSelects(p, scope) {
  return p.$$eval(`${scope} select`, (selects) => {
    const ctx = document.createElement('canvas').getContext('2d');
    return selects.filter((s) => s.offsetParent !== null && s.selectedIndex >= 0).map((s) => {
      const style = getComputedStyle(s);
      ctx.font = `${style.fontWeight} ${style.fontSize} ${style.fontFamily}`;
      const text = s.options[s.selectedIndex].text;
      return { id: s.id, text, need: ctx.measureText(text).width + 28, has: s.clientWidth };
    }).filter((s) => s.need > s.has);
  });
}

function colouredPixels(canvasSelector) {
  return page.$eval(canvasSelector, (canvas) => {
    const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      const hi = Math.max(data[i], data[i + 1], data[i + 2]);
      const lo = Math.min(data[i], data[i + 1], data[i + 2]);
      if (data[i + 3] > 0 && hi - lo > 80) n++;
    }
    return n;
  });
}

test('upload FSG, solve the race line, see it drawn, download what the API serves', {
  timeout: SOLVE_TIMEOUT_MS + 120000,
}, async () => {
  await page.setInputFiles('#track-file', fsgTrack);
  await page.waitForSelector('#track-map[data-layers~="track"]');
  assert.match(await page.textContent('#track-facts'), /307\.\d m long/);
  assert.equal(await colouredPixels('#track-map'), 0, 'no race line before the solve');

  // Record every status line the event stream writes, to prove the bar was fed live.
  await page.evaluate(() => {
    window.statusSeen = [];
    new MutationObserver(() => {
      window.statusSeen.push(document.getElementById('lto-status').textContent);
    }).observe(document.getElementById('lto-status'), { childList: true, characterData: true, subtree: true });
  });
  await page.click('#start-lto');
  await page.waitForSelector('#track-map[data-layers~="raceline"]', { timeout: SOLVE_TIMEOUT_MS });

  const statusSeen = await page.evaluate(() => window.statusSeen);
  assert.ok(statusSeen.some((s) => /Ipopt iteration \d+/.test(s)), statusSeen.join('\n'));
  assert.match(await page.textContent('#lto-status'), /job #\d+ succeeded/);
  assert.equal(await page.$eval('#lto-progress', (p) => p.value), 1);

  const lapTime = parseFloat(await page.textContent('#lap-time'));
  assert.ok(Math.abs(lapTime - 19.3) < 0.3, `lap time ${lapTime} s, expected about 19.3 s`);
  // The lap-time value of each parameter: the job's own sensitivities, as its result sorts them.
  assert.ok(!(await page.$eval('#sensitivities', (d) => d.hidden)), 'sensitivity table hidden');
  const tableKeys = await page.$$eval('#sensitivity-table tbody tr', (rows) => rows.map((r) => r.dataset.key));
  assert.ok(tableKeys.includes('mass_kg'), tableKeys.join(', '));
  const drawn = await colouredPixels('#track-map');
  assert.ok(drawn > 1000, `race line drawn with ${drawn} coloured pixels`);
  assert.match(await page.getAttribute('#profile', 'data-layers'), /\bspeed\b/);
  assert.ok(await page.isVisible('#speed-legend'));

  const href = await page.getAttribute('#download-tum', 'href');
  const jobId = href.match(/\/v1\/jobs\/(\d+)\/raceline/)[1];
  const stored = (await apiJson('GET', `/v1/jobs/${jobId}`)).body;
  assert.deepEqual(tableKeys, stored.result.sensitivities.parameters.map((p) => p.key));
  const tum = await download('#download-tum');
  assert.ok(tum.length > 1000);
  assert.ok(tum.equals(await apiBytes(`/v1/jobs/${jobId}/raceline?format=tum`)),
    'TUM download differs from the API race line');
  const json = await download('#download-json');
  assert.ok(json.equals(await apiBytes(`/v1/jobs/${jobId}/raceline?format=json`)),
    'JSON download differs from the API race line');

  // The LTO's own lap analysis: its channels, its g-g with the car's envelope, its corners.
  await page.waitForSelector('#analysis-plot[data-layers~="steering"]');
  const ltoAnalysis = (await apiJson('GET', `/v1/jobs/${jobId}/analysis`)).body;
  assert.equal(ltoAnalysis.sectors.source, 'corners');
  assert.equal(await page.$$eval('#analysis-sectors tr', (trs) => trs.length), ltoAnalysis.sectors.items.length);
  assert.equal(await page.textContent('#analysis-sectors tr:first-child td:first-child'),
    ltoAnalysis.sectors.items[0].name);
  assert.match(await page.getAttribute('#gg-plot', 'data-layers'), /points envelopes-[1-6]/);
  assert.equal(await page.isVisible('#download-log'), false, 'an LTO has no sim log');

  // Zoom: a drag across the speed profile zooms every plot over s into that range, the LTO's
  // analysis too; a double-click shows the whole lap again.
  const length = ltoAnalysis.track_length_m;
  const whole = `0.0,${length.toFixed(1)}`;
  assert.equal(await page.getAttribute('#profile', 'data-range'), whole);
  const [z0, z1] = await dragAcross(page, '#profile', 0.3, 0.5);
  assert.ok(z0 > 0.2 * length && z1 < 0.6 * length && z1 - z0 > 10, `profile zoomed to ${z0}..${z1}`);
  await page.waitForFunction(() => document.getElementById('analysis-plot').dataset.range ===
    document.getElementById('profile').dataset.range);
  await page.dblclick('#profile');
  await page.waitForFunction((w) => document.getElementById('profile').dataset.range === w &&
    document.getElementById('analysis-plot').dataset.range === w, whole);
  // The LTO's own sectors from the user's starts: the field sends them, the table shows the API's.
  const starts = (await apiJson('GET', `/v1/jobs/${jobId}/analysis?sector_starts=60,160`)).body;
  await page.fill('#analysis-sector-starts', '60, 160');
  await page.press('#analysis-sector-starts', 'Enter');
  await page.waitForFunction((n) => document.querySelectorAll('#analysis-sectors tr').length === n,
    starts.sectors.items.length);
  assert.deepEqual(await page.$$eval('#analysis-sectors tr td:first-child', (tds) => tds.map((td) => td.textContent)),
    starts.sectors.items.map((s) => s.name));
  assert.deepEqual(starts.sectors.items.map((s) => s.s_start_m), [0, 60, 160]);
  // Starts the API refuses: its words under the field, the table as it was, no banner.
  const refusedStarts = await fetch(`${server.baseUrl}/v1/jobs/${jobId}/analysis?sector_starts=${length + 5}`);
  assert.equal(refusedStarts.status, 400);
  await page.fill('#analysis-sector-starts', String(length + 5));
  await page.press('#analysis-sector-starts', 'Enter');
  await page.waitForSelector('.sector-starts.invalid #analysis-sector-starts');
  assert.equal(await page.textContent('#analysis-sector-starts-error'), (await refusedStarts.json()).detail);
  assert.equal(await page.$$eval('#analysis-sectors tr', (trs) => trs.length), starts.sectors.items.length);
  assert.equal(await page.isVisible('#error'), false, 'a refused field is shown at the field only');
  // Back to the corners for the pictures.
  await page.fill('#analysis-sector-starts', '');
  await page.press('#analysis-sector-starts', 'Enter');
  await page.waitForFunction((n) => document.querySelectorAll('#analysis-sectors tr').length === n,
    ltoAnalysis.sectors.items.length);
  assert.equal(await page.isVisible('.sector-starts.invalid'), false);

  // The job table lists the job with its lap time.
  await page.waitForSelector(`#jobs-body tr[data-job-id="${jobId}"] .state-succeeded`);
  assert.match(await page.textContent(`#jobs-body tr[data-job-id="${jobId}"]`), /19\.\d{3}/);

  await page.screenshot({ path: screenshotPath, fullPage: true });
  assert.deepEqual(pageErrors, []);
});

test('a broken track file dropped on the page shows the API\'s problem detail', async () => {
  const broken = 'garbage,\n1,2\n';
  // What the API itself says about this file, asked directly.
  const response = await uploadTrack(server.baseUrl,
    [{ name: 'file', value: broken, filename: 'broken.csv', type: 'text/csv' }]);
  assert.equal(response.status, 422);
  const problem = await response.json();
  assert.ok(problem.detail);

  // Drag and drop: a DataTransfer holding the file, dropped on the drop zone.
  const dataTransfer = await page.evaluateHandle((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'broken.csv', { type: 'text/csv' }));
    return dt;
  }, broken);
  await page.dispatchEvent('#drop-zone', 'drop', { dataTransfer });
  await page.waitForSelector('#error:not([hidden])');
  assert.equal(await page.textContent('#error-detail'), problem.detail);
  assert.equal(await page.textContent('#error-title'), problem.title);
  assert.deepEqual(pageErrors, []);
});

test('a vehicle file is uploaded and selected; a rejected one shows the API\'s detail', async () => {
  await page.click('#error-close');
  const good = { name: 'browser-test car', mass_kg: 185 };
  await page.setInputFiles('#vehicle-file', {
    name: 'car.json',
    mimeType: 'application/json',
    buffer: Buffer.from(JSON.stringify(good)),
  });
  await page.waitForFunction(() => {
    const select = document.getElementById('vehicle-select');
    return select.selectedOptions[0]?.textContent.startsWith('browser-test car');
  });

  const bad = JSON.stringify({ name: 'bad car', mass_kg: -1 });
  const response = await fetch(server.baseUrl + '/v1/vehicles', {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: bad,
  });
  const problem = await response.json();
  assert.equal(response.status, 422);
  await page.setInputFiles('#vehicle-file', {
    name: 'bad.json',
    mimeType: 'application/json',
    buffer: Buffer.from(bad),
  });
  await page.waitForSelector('#error:not([hidden])');
  assert.equal(await page.textContent('#error-detail'), problem.detail);

  // Back to the default car, for the simulation of the default car's race line below.
  const defaultId = await page.$eval('#vehicle-select', (select) =>
    [...select.options].find((o) => o.textContent.includes('(default)')).value);
  await page.selectOption('#vehicle-select', defaultId);
  assert.deepEqual(pageErrors, []);
});

// The simulation's outcome is the solver's business (docs/mpc.md: the closed loop is not yet
// robust on FSG); the page's is to show it: lap times or the API's reason, and the driven line
// whenever the job stored a log.
test('simulate on the race line: lap times or the reason it stopped, and the driven line', {
  timeout: SOLVE_TIMEOUT_MS,
}, async () => {
  await page.click('#error-close');
  // The actuator wiring (docs/car.md): the field's choice is what the job is submitted with.
  const simOptionsOpen = (open) => page.$eval('details:has(#sim-options)', (d, o) => { d.open = o; }, open);
  await simOptionsOpen(true);
  assert.equal(await page.inputValue('#sim-options [data-option="actuator"]'), 'rates');
  await page.selectOption('#sim-options [data-option="actuator"]', 'targets');
  await simOptionsOpen(false);
  await page.click('#start-sim');
  await page.waitForFunction(
    () => /job #\d+ (succeeded|failed|cancelled)/.test(document.getElementById('sim-status').textContent),
    null,
    { timeout: SOLVE_TIMEOUT_MS },
  );
  const status = await page.textContent('#sim-status');
  const jobId = status.match(/job #(\d+)/)[1];
  const job = await (await fetch(`${server.baseUrl}/v1/jobs/${jobId}`)).json();
  assert.equal(job.options.actuator, 'targets', JSON.stringify(job.options));
  await simOptionsOpen(true); // back to the default for the tests below
  await page.selectOption('#sim-options [data-option="actuator"]', 'rates');
  await simOptionsOpen(false);
  assert.ok(status.includes(job.state));
  if (job.error) assert.ok(status.includes(job.error), `${status} lacks ${job.error}`);
  if (job.result) {
    await page.waitForSelector('#track-map[data-layers~="driven"]');
    assert.match(await page.getAttribute('#profile', 'data-layers'), /\bsim\b/);
    assert.notEqual(await page.textContent('#sim-laps'), '–');
  }
  const analysis = await apiJson('GET', `/v1/jobs/${jobId}/analysis`);
  if (analysis.status === 200) await checkSimAnalysis(jobId, analysis.body);
  assert.deepEqual(pageErrors, []);
});

// The sim's lap analysis as the page shows it: the lap against its plan on one s axis, the
// summary the API computes, a lap selector, zoom and cursor, the log download.
async function checkSimAnalysis(jobId, expected) {
  await page.waitForFunction((id) => document.getElementById('download-log').getAttribute('href') ===
    `/v1/jobs/${id}/log`, jobId);
  const lap = expected.laps.find((l) => l.lap === expected.lap);
  // The time to the plan needs a finished lap.
  const layers = lap.complete ? 'vx delta_t steering throttle n ay solve' : 'vx steering throttle n ay solve';
  await page.waitForSelector(`#analysis-plot[data-layers="${layers}"]`);
  assert.equal(await page.$$eval('#analysis-lap option', (o) => o.length), expected.laps.length);
  const summary = await page.textContent('#analysis-summary');
  assert.ok(summary.includes(`${lap.lap_time_s.toFixed(3)} s`), summary);
  if (lap.complete) assert.match(summary, /gap to the LTO [+-]\d+\.\d{3} s/);
  assert.match(summary, new RegExp(`${lap.deadline_misses} deadline misses`));
  assert.equal(await page.$$eval('#analysis-sectors tr', (trs) => trs.length), expected.sectors.items.length);
  // The lap (magenta) and its plan (blue) both drawn.
  assert.ok(await pixelsNear(page, '#analysis-plot', [0xd0, 0x10, 0x8a]) > 200, 'the lap drawn');
  assert.ok(await pixelsNear(page, '#analysis-plot', [0x15, 0x65, 0xc0]) > 200, 'its plan drawn');

  // Drag across the middle of the plot: every panel shows the s range dragged over.
  const full = await page.getAttribute('#analysis-plot', 'data-range');
  assert.equal(full, `0.0,${expected.track_length_m.toFixed(1)}`);
  const [s0, s1] = await dragAcross(page, '#analysis-plot', 0.4, 0.6);
  const box = await page.locator('#analysis-plot').boundingBox();
  assert.ok(s0 > 0.25 * expected.track_length_m && s1 < 0.75 * expected.track_length_m && s1 - s0 > 10,
    `zoomed to ${s0}..${s1}`);
  // The readout names the channels at the cursor.
  assert.match(await page.textContent('#analysis-readout'), /^s \d+\.\d m · vₓ \d+\.\d{2} \(plan \d+\.\d{2}\)/);
  await page.dblclick('#analysis-plot');
  await page.waitForFunction((f) => document.getElementById('analysis-plot').dataset.range === f, full);

  // The picture: the cursor in the zoomed-out lap, over the slowest corner of the plan.
  await page.mouse.move(box.x + box.width * 0.3, box.y + 100);
  await page.locator('#analysis-view').screenshot({ path: analysisScreenshotPath });
  const log = await download('#download-log');
  assert.ok(log.equals(await apiBytes(`/v1/jobs/${jobId}/log`)), 'log download differs from the API log');
}

async function apiJson(method, urlPath, body, headers = {}) {
  const response = await fetch(server.baseUrl + urlPath, {
    method,
    headers: body ? { 'Content-Type': 'application/json', ...headers } : headers,
    body: body ? JSON.stringify(body) : undefined,
  });
  return { status: response.status, body: await response.json() };
}

test('the job options are fields holding the API\'s defaults; its error is shown at the field', async () => {
  const defaults = (await apiJson('GET', '/v1/job-options')).body;
  for (const [kind, options] of Object.entries(defaults)) {
    for (const [key, value] of Object.entries(options)) {
      const selector = `#${kind}-options [data-option="${key}"]`;
      if (!(await page.$(selector))) continue; // not every option is a field (tolerance, …)
      const shown = await page.$eval(selector, (e) => (e.type === 'checkbox' ? e.checked : e.value));
      const expected = typeof value === 'boolean' ? value : value === null ? '' : String(value);
      assert.equal(shown, expected, `${kind}.${key}: field ${shown}, API default ${value}`);
    }
  }
  assert.equal(await page.inputValue('#lto-options [data-option="max_iterations"]'), '1000');

  // What the API says about nodes = -5, asked directly; the page must show exactly that there.
  const trackId = Number(await page.inputValue('#track-select'));
  const refused = await apiJson('POST', '/v1/jobs', { type: 'lto', track_id: trackId, options: { nodes: -5 } });
  assert.equal(refused.status, 400);
  assert.equal(refused.body.field, 'options.nodes');
  await page.fill('#lto-options [data-option="nodes"]', '-5');
  await page.click('#start-lto');
  const nodesField = '.field:has([data-option="nodes"])';
  await page.waitForSelector(`#lto-options ${nodesField}.invalid`);
  assert.equal(await page.textContent(`#lto-options ${nodesField} .field-error`), refused.body.detail);
  assert.equal(await page.isVisible('#error'), false, 'a field error is shown at the field only');

  // Text a number field cannot read ("1e": the browser reports an empty value) is named at the
  // field, not sent as the API's default.
  await page.fill('#lto-options [data-option="nodes"]', '');
  await page.focus('#lto-options [data-option="nodes"]');
  await page.keyboard.type('1e');
  const jobsBefore = (await apiJson('GET', '/v1/jobs?limit=1')).body.items[0]?.id;
  await page.click('#start-lto');
  await page.waitForSelector(`#lto-options ${nodesField}.invalid`);
  assert.match(await page.textContent(`#lto-options ${nodesField} .field-error`), /not a number/);
  assert.equal((await apiJson('GET', '/v1/jobs?limit=1')).body.items[0]?.id, jobsBefore,
    'nothing was submitted');

  // A sim option too: the horizon the API refuses.
  await page.click('details:has(#sim-options) > summary'); // opens the sim options
  await page.fill('#sim-options [data-option="horizon"]', '1');
  await page.click('#start-sim');
  await page.waitForSelector('#sim-options .field:has([data-option="horizon"]).invalid');
  assert.match(await page.textContent('#sim-options .field:has([data-option="horizon"]) .field-error'), /horizon/);
  await page.fill('#sim-options [data-option="horizon"]', String(defaults.sim.horizon));
  await page.fill('#lto-options [data-option="nodes"]', String(defaults.lto.nodes));
  assert.equal(await page.$$eval('.field.invalid', (f) => f.length), 0, 'an edited field drops its error');
  assert.deepEqual(pageErrors, []);
});

test('cancel a running job; page through more than 50 jobs, filtered by state and track', {
  timeout: SOLVE_TIMEOUT_MS,
}, async () => {
  // A solve long enough to be running while the rest happens (cancelled below).
  await page.fill('#lto-options [data-option="nodes"]', '6000');
  await page.click('#start-lto');
  await page.waitForSelector('#cancel-lto:not([hidden])');
  const longId = Number((await page.textContent('#lto-status')).match(/job #(\d+)/)[1]);
  assert.equal(await page.evaluate(() => location.hash), `#job=${longId}`);

  // 54 more jobs on this track and one on a second track, each cancelled while queued (the
  // one worker is busy with the long solve).
  const trackA = Number(await page.inputValue('#track-select'));
  // Another track: identical bytes would be the stored track (docs/api.md, identical uploads).
  const trackB = (await (await uploadTrack(server.baseUrl, [
    { name: 'file', value: Buffer.concat([await readFile(fsgTrack), Buffer.from('\n# a second copy\n')]), filename: 'FSG.yaml' },
    { name: 'name', value: 'FSG second copy' },
  ])).json()).id;
  const made = [];
  for (let i = 0; i < 55; i++) {
    const job = await apiJson('POST', '/v1/jobs', { type: 'lto', track_id: i === 54 ? trackB : trackA });
    assert.equal(job.status, 202);
    const cancelled = await apiJson('POST', `/v1/jobs/${job.body.id}/cancel`);
    assert.equal(cancelled.body.state, 'cancelled');
    made.push(job.body.id);
  }

  const rows = () => page.$$eval('#jobs-body tr[data-job-id]', (trs) => trs.map((tr) => ({
    id: Number(tr.dataset.jobId), state: tr.dataset.state, track: tr.children[2].textContent,
  })));
  await page.selectOption('#jobs-state', 'cancelled');
  await page.waitForFunction(() => document.querySelectorAll('#jobs-body tr[data-job-id]').length === 50 &&
    [...document.querySelectorAll('#jobs-body tr[data-job-id]')].every((tr) => tr.dataset.state === 'cancelled'));
  assert.ok(await page.isVisible('#jobs-more'), 'a 51st job means an "older jobs" button');
  await page.click('#jobs-more');
  await page.waitForFunction(() => document.querySelectorAll('#jobs-body tr[data-job-id]').length === 55);
  const all = await rows();
  assert.deepEqual(all.map((r) => r.id), [...made].reverse(), 'newest first, no job twice or missing');
  assert.equal(await page.isVisible('#jobs-more'), false);

  await page.selectOption('#jobs-track', String(trackB));
  await page.waitForFunction(() => document.querySelectorAll('#jobs-body tr[data-job-id]').length === 1);
  assert.deepEqual((await rows()).map((r) => r.id), [made[54]]);
  assert.equal((await rows())[0].track, 'FSG second copy');
  await page.selectOption('#jobs-track', '');
  await page.selectOption('#jobs-state', '');

  // The running job's cancel button: the job ends cancelled, as the API says too.
  await page.click('#cancel-lto');
  await page.waitForFunction((id) => document.getElementById('lto-status').textContent.startsWith(`job #${id} cancelled`),
    longId, { timeout: 60000 }).catch(async (e) => {
    throw new Error(`${e.message}; status: ${await page.textContent('#lto-status')}; rows ${JSON.stringify(await rows())}`);
  });
  assert.equal((await apiJson('GET', `/v1/jobs/${longId}`)).body.state, 'cancelled');
  assert.equal(await page.isVisible('#cancel-lto'), false);
  await page.fill('#lto-options [data-option="nodes"]', '0');
  assert.deepEqual(pageErrors, []);
});

async function newPage(url) {
  const p = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
  p.setDefaultTimeout(60000);
  p.on('pageerror', (e) => pageErrors.push(e.message));
  p.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) pageErrors.push(m.text());
  });
  await p.goto(url);
  await p.waitForSelector('body[data-ready="true"]');
  return p;
}

test('a link opens its job (#job=N); the page opens on the newest job; the address follows', async () => {
  const succeeded = (await apiJson('GET', '/v1/jobs?type=lto&state=succeeded&limit=200')).body.items;
  const firstLto = succeeded[succeeded.length - 1];
  const linked = await newPage(`${server.baseUrl}/#job=${firstLto.id}`);
  await linked.waitForSelector('#track-map[data-layers~="raceline"]');
  assert.equal(await linked.textContent('#lto-status'), `job #${firstLto.id} succeeded`);
  assert.equal(await linked.textContent('#lap-time'), `${firstLto.result.lap_time_s.toFixed(3)} s`);
  await linked.close();

  const newest = (await apiJson('GET', '/v1/jobs?limit=1')).body.items[0];
  const plain = await newPage(`${server.baseUrl}/`);
  await plain.waitForFunction((id) => location.hash === `#job=${id}`, newest.id);
  await plain.waitForFunction((id) => document.getElementById('lto-status').textContent.startsWith(`job #${id} `), newest.id);

  // Moving to another job through the table puts it in the address; back returns.
  await plain.selectOption('#jobs-state', 'succeeded');
  await plain.waitForSelector(`#jobs-body tr[data-job-id="${firstLto.id}"] a.open-job`);
  await plain.click(`#jobs-body tr[data-job-id="${firstLto.id}"] a.open-job`);
  await plain.waitForSelector('#track-map[data-layers~="raceline"]');
  assert.equal(await plain.evaluate(() => location.hash), `#job=${firstLto.id}`);
  assert.equal(await plain.textContent('#lto-status'), `job #${firstLto.id} succeeded`);
  await plain.goBack();
  await plain.waitForFunction((id) => document.getElementById('lto-status').textContent.startsWith(`job #${id} `), newest.id);
  assert.equal(await plain.evaluate(() => location.hash), `#job=${newest.id}`);
  await plain.close();
  assert.deepEqual(pageErrors, []);
});

// Polls the API until the job has ended (the test's own view, independent of the page).
async function jobEnded(id, headers = {}, baseUrl = server.baseUrl) {
  const deadline = Date.now() + SOLVE_TIMEOUT_MS;
  for (;;) {
    const job = await (await fetch(`${baseUrl}/v1/jobs/${id}`, { headers })).json();
    if (['succeeded', 'failed', 'cancelled'].includes(job.state)) return job;
    assert.ok(Date.now() < deadline, `job ${id} still ${job.state}`);
    await new Promise((resolve) => setTimeout(resolve, 250));
  }
}

function pixelsNear(p, selector, [r, g, b]) {
  return p.$eval(selector, (canvas, rgb) => {
    const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      const d = Math.abs(data[i] - rgb[0]) + Math.abs(data[i + 1] - rgb[1]) + Math.abs(data[i + 2] - rgb[2]);
      if (data[i + 3] > 200 && d < 60) n++;
    }
    return n;
  }, [r, g, b]);
}

test('compare two race lines: both on the map, both speeds, where time is won and lost', {
  timeout: SOLVE_TIMEOUT_MS + 60000,
}, async () => {
  const succeeded = (await apiJson('GET', '/v1/jobs?type=lto&state=succeeded&limit=200')).body.items;
  const a = succeeded[succeeded.length - 1];
  // The paper's scheme on the same track: a second line that differs from the first.
  const created = await apiJson('POST', '/v1/jobs', { type: 'lto', track_id: a.track_id, options: { scheme: 'euler' } });
  assert.equal(created.status, 202);
  const b = await jobEnded(created.body.id);
  assert.equal(b.state, 'succeeded', b.error);
  const expected = (await apiJson('GET', `/v1/compare?a=${a.id}&b=${b.id}`)).body;

  // Chosen in the page: the selects offer the track's succeeded LTO jobs.
  await page.goto(`${server.baseUrl}/#job=${a.id}`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForSelector(`#compare-b option[value="${b.id}"]`, { state: 'attached' });
  await page.selectOption('#compare-a', String(a.id));
  await page.selectOption('#compare-b', String(b.id));
  // Their labels (job, lap time, scheme, car) are not cut off, nor any other control's.
  assert.deepEqual(await cutSelects(page, '.controls'), []);
  await page.click('#start-compare');
  await page.waitForSelector('#compare-plot[data-layers~="delta"]');
  assert.equal(await page.evaluate(() => location.hash), `#compare=${a.id},${b.id}`);
  assert.match(await page.getAttribute('#track-map', 'data-layers'), /compare-a compare-b/);
  assert.equal(await page.isVisible('#profile'), false, 'the comparison replaces the single profile');

  const sign = expected.delta_s > 0 ? '+' : '';
  assert.match(await page.textContent('#compare-delta'), new RegExp(`B − A = \\${sign}?${expected.delta_s.toFixed(3).replace('-', '\\-')} s`));
  assert.match(await page.textContent('#compare-summary'), new RegExp(`${a.result.lap_time_s.toFixed(3)} s`));
  assert.match(await page.textContent('#compare-summary'), new RegExp(`${b.result.lap_time_s.toFixed(3)} s`));
  // Every sector, by the API's names, with its delta.
  const rows = await page.$$eval('#compare-sectors tr', (trs) => trs.map((tr) =>
    `${tr.children[0].textContent} ${tr.children[4].textContent}`));
  assert.deepEqual(rows, expected.sectors.map((d) => `${d.name} ${d.delta_s > 0 ? '+' : ''}${d.delta_s.toFixed(3)}`));
  // The scheme is what differs, and the summary says so.
  assert.ok(expected.differences.some((d) => d.name === 'options.scheme'), JSON.stringify(expected.differences));
  assert.match(await page.textContent('#compare-differences'), /options\.scheme "hermite-simpson" → "euler"/);

  // Pixels: line A blue and line B orange on the map; won (green) or lost (red) shading.
  assert.ok(await pixelsNear(page, '#track-map', [0x15, 0x65, 0xc0]) > 300, 'line A drawn');
  assert.ok(await pixelsNear(page, '#track-map', [0xef, 0x6c, 0x00]) > 300, 'line B drawn');
  assert.ok(await pixelsNear(page, '#compare-plot', [0xef, 0x6c, 0x00]) > 100, 'v_x of B drawn');
  const shaded = await page.$eval('#compare-plot', (canvas) => {
    const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
    let won = 0;
    let lost = 0;
    for (let i = 0; i < data.length; i += 4) {
      const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
      if (g > r + 40 && g > b + 40) won++;
      if (r > g + 60 && r > b + 60 && r < 250) lost++;
    }
    return { won, lost };
  });
  assert.ok(shaded.won + shaded.lost > 500, `time won/lost shaded: ${JSON.stringify(shaded)}`);
  await page.selectOption('#jobs-state', 'succeeded'); // a short table for the picture
  await page.waitForFunction(() => [...document.querySelectorAll('#jobs-body tr[data-job-id]')]
    .every((tr) => tr.dataset.state === 'succeeded'));
  await page.screenshot({ path: compareScreenshotPath, fullPage: true });

  // Zoom in the comparison: a drag zooms both panels; a double-click shows the whole lap.
  const [c0, c1] = await dragAcross(page, '#compare-plot', 0.5, 0.7);
  assert.ok(c0 > 0.4 * expected.track_length_m && c1 < 0.8 * expected.track_length_m && c1 - c0 > 10,
    `comparison zoomed to ${c0}..${c1}`);
  await page.dblclick('#compare-plot');
  await page.waitForFunction((w) => document.getElementById('compare-plot').dataset.range === w,
    `0.0,${expected.track_length_m.toFixed(1)}`);
  // The user's own sector starts: every sector of the API's answer for them, by name and delta.
  const own = (await apiJson('GET', `/v1/compare?a=${a.id}&b=${b.id}&sector_starts=50,150,250`)).body;
  await page.fill('#compare-sector-starts', '50 150 250');
  await page.press('#compare-sector-starts', 'Enter');
  await page.waitForFunction(() => document.querySelector('#compare-sectors tr td')?.textContent === 'S1');
  const ownRows = await page.$$eval('#compare-sectors tr', (trs) => trs.map((tr) =>
    `${tr.children[0].textContent} ${tr.children[4].textContent}`));
  assert.deepEqual(ownRows, own.sectors.map((d) => `${d.name} ${d.delta_s > 0 ? '+' : ''}${d.delta_s.toFixed(3)}`));
  assert.equal(own.sectors.length, 4);
  await page.fill('#compare-sector-starts', '');
  await page.press('#compare-sector-starts', 'Enter');
  await page.waitForFunction((n) => document.querySelectorAll('#compare-sectors tr').length === n,
    expected.sectors.length);

  // The same view from a link, and the API's words for a pair it refuses.
  const linked = await newPage(`${server.baseUrl}/#compare=${a.id},${b.id}`);
  await linked.waitForSelector('#compare-plot[data-layers~="delta"]');
  assert.equal(await linked.textContent('#compare-delta'), await page.textContent('#compare-delta'));
  const refused = await apiJson('GET', `/v1/compare?a=${a.id}&b=999999`);
  assert.equal(refused.status, 404);
  await linked.evaluate((hash) => { location.hash = hash; }, `#compare=${a.id},999999`);
  await linked.waitForSelector('#error:not([hidden])');
  assert.equal(await linked.textContent('#error-detail'), refused.body.detail);
  // A driven lap against its plan: the sim of the simulation test, when it completed a lap.
  // (A succeeded sim completed its laps: the simulator's lap times finish the last one.)
  const sim = (await apiJson('GET', '/v1/jobs?type=sim&state=succeeded&limit=1')).body.items[0];
  if (sim) {
    const driven = (await apiJson('GET', `/v1/compare?a=${sim.lto_job_id}&b=${sim.id}`)).body;
    await linked.evaluate((hash) => { location.hash = hash; }, `#compare=${sim.lto_job_id},${sim.id}`);
    await linked.waitForFunction((text) => document.getElementById('compare-delta').textContent.includes(text),
      `${driven.delta_s > 0 ? '+' : ''}${driven.delta_s.toFixed(3)} s`);
    assert.match(await linked.textContent('#compare-summary'), new RegExp(`B = sim job #${sim.id} lap ${driven.b.lap}`));
    assert.match(await linked.getAttribute('#track-map', 'data-layers'), /compare-a compare-b/);
  }
  await linked.close();
  assert.deepEqual(pageErrors, []);
});

test('with --reads-need-token the download links send the token and save what the API serves', {
  timeout: SOLVE_TIMEOUT_MS + 60000,
}, async () => {
  const secret = 'browser-test-token';
  const guardedServer = await startServer(path.resolve(process.env.PITWALL_SERVER),
    path.join(repo, 'clients/web'), { extraArgs: ['--reads-need-token'], env: { PITWALL_TOKENS: secret } });
  const context = await browser.newContext({ viewport: { width: 1280, height: 1000 } });
  try {
    const base = guardedServer.baseUrl;
    const auth = { Authorization: `Bearer ${secret}` };
    const track = await (await uploadTrack(base,
      [{ name: 'file', value: await readFile(fsgTrack), filename: 'FSG.yaml' }], auth)).json();
    const created = await (await fetch(`${base}/v1/jobs`, {
      method: 'POST',
      headers: { ...auth, 'Content-Type': 'application/json' },
      body: JSON.stringify({ type: 'lto', track_id: track.id }),
    })).json();
    const job = await jobEnded(created.id, auth, base);
    assert.equal(job.state, 'succeeded', job.error);
    const tumPath = `/v1/jobs/${job.id}/raceline?format=tum`;
    assert.equal((await fetch(base + tumPath)).status, 401, 'a plain link would be refused');

    // The token as the page keeps it (typed once under "API token", kept in localStorage).
    await context.addInitScript((t) => localStorage.setItem('pitwall.token', t), secret);
    const p = await context.newPage();
    p.setDefaultTimeout(60000);
    p.on('pageerror', (e) => pageErrors.push(e.message));
    await p.goto(`${base}/#job=${job.id}`);
    await p.waitForSelector('body[data-ready="true"]');
    await p.waitForSelector('#track-map[data-layers~="raceline"]');
    for (const [selector, format] of [['#download-tum', 'tum'], ['#download-json', 'json']]) {
      const [file] = await Promise.all([p.waitForEvent('download'), p.click(selector)]);
      assert.equal(file.suggestedFilename(), `pitwall-job-${job.id}-raceline.${format === 'tum' ? 'csv' : 'json'}`);
      const saved = await readFile(await file.path());
      const served = Buffer.from(await (await fetch(`${base}/v1/jobs/${job.id}/raceline?format=${format}`,
        { headers: auth })).arrayBuffer());
      assert.ok(served.length > 1000);
      assert.ok(saved.equals(served), `${format} download differs from what the API serves`);
    }
    assert.equal(await p.isVisible('#error'), false);
  } finally {
    await context.close();
    await guardedServer.stop();
  }
  assert.deepEqual(pageErrors, []);
});

// FSG as the first test uploaded it (an identical upload is the stored track), selected on a
// fresh page, with a small grid for the sweeps' and frontiers' points.
async function openFsgForSweeps() {
  const fsg = await (await uploadTrack(server.baseUrl,
    [{ name: 'file', value: await readFile(fsgTrack), filename: 'FSG.yaml' }])).json();
  assert.ok(fsg.id, JSON.stringify(fsg));
  await page.goto(`${server.baseUrl}/`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.selectOption('#track-select', String(fsg.id));
  await page.waitForSelector('#track-select:not([data-loading])');
  await page.waitForSelector('#start-sweep:not([disabled])');
  await page.fill('#lto-options [data-option="nodes"]', '300');
}

// A click on a start button while the chosen track is still loading used to start nothing but a
// "Cannot read properties of null" (the buttons were still on from the last track); and a track
// the user moved away from while it loaded must not replace the one chosen after it.
test('no job starts on a track that is still loading; a track left while loading is not shown', async () => {
  const upload = async (file, filename) => (await (await uploadTrack(server.baseUrl,
    [{ name: 'file', value: await readFile(file), filename }])).json());
  const fsg = await upload(fsgTrack, 'FSG.yaml');
  const thin = await upload(path.join(shared, 'data/tracks/amz_fssim/thin.yaml'), 'thin.yaml');
  assert.ok(fsg.id && thin.id && fsg.id !== thin.id, JSON.stringify([fsg, thin]));
  await page.goto(`${server.baseUrl}/`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.selectOption('#track-select', String(thin.id));
  await page.waitForSelector('#track-select:not([data-loading])');
  await page.waitForSelector('#start-sweep:not([disabled])');
  const thinFacts = await page.textContent('#track-facts');
  assert.match(thinFacts, /m long/);

  // FSG's answer is held back until the test lets it through.
  let letThrough;
  const held = new Promise((resolve) => { letThrough = resolve; });
  const isFsg = (url) => url.pathname === `/v1/tracks/${fsg.id}`;
  await page.route(isFsg, async (route) => { await held; await route.continue(); });
  try {
    await page.selectOption('#track-select', String(fsg.id));
    for (const button of ['#start-lto', '#start-sweep', '#start-frontier']) {
      assert.ok(await page.isDisabled(button), `${button} is on while FSG loads`);
    }
    assert.equal(await page.textContent('#track-facts'), '');
    // Back to thin before FSG's answer came: thin is loaded and shown, and stays so once FSG's
    // late answer arrives.
    await page.selectOption('#track-select', String(thin.id));
    await page.waitForFunction((facts) => document.getElementById('track-facts').textContent === facts, thinFacts);
    letThrough();
    await page.waitForSelector('#track-select:not([data-loading])');
  } finally {
    letThrough();
    await page.unroute(isFsg);
  }
  assert.equal(await page.textContent('#track-facts'), thinFacts);
  assert.equal(await page.inputValue('#track-select'), String(thin.id));
  assert.ok(!(await page.isDisabled('#start-sweep')), "thin's start buttons are on after FSG's late answer");
  assert.deepEqual(pageErrors, []);
});

// The comparison menus list the chosen track's jobs. Their fetch for a track the user has left
// used to be answered after the next track's and fill the menus with the left track's jobs.
test('the comparison menus hold the chosen track\'s jobs when the last track\'s answer comes late', async () => {
  const upload = async (file, filename) => (await (await uploadTrack(server.baseUrl,
    [{ name: 'file', value: await readFile(file), filename }])).json());
  const thin = await upload(path.join(shared, 'data/tracks/amz_fssim/thin.yaml'), 'thin.yaml');
  const small = await upload(path.join(shared, 'data/tracks/eufs_sim_qut/small_track.csv'), 'small_track.csv');
  assert.ok(thin.id && small.id && thin.id !== small.id, JSON.stringify([thin, small]));
  const queued = await apiJson('POST', '/v1/jobs', { type: 'lto', track_id: thin.id });
  assert.equal(queued.status, 202, JSON.stringify(queued.body));
  assert.equal((await jobEnded(queued.body.id)).state, 'succeeded');
  const succeededLtos = async (trackId) => (await apiJson('GET',
    `/v1/jobs?type=lto&state=succeeded&track_id=${trackId}&limit=200`)).body.items.map((j) => String(j.id));
  const thinJobs = await succeededLtos(thin.id);
  assert.ok(thinJobs.includes(String(queued.body.id)), JSON.stringify(thinJobs));

  await page.goto(`${server.baseUrl}/`);
  await page.waitForSelector('body[data-ready="true"]');
  // thin's list of LTO jobs is held back until small_track is chosen and shown.
  let letThrough;
  const held = new Promise((resolve) => { letThrough = resolve; });
  let seen;
  const asked = new Promise((resolve) => { seen = resolve; });
  const isThinsLtos = (url) => url.pathname === '/v1/jobs' && url.searchParams.get('type') === 'lto' &&
    url.searchParams.get('track_id') === String(thin.id);
  await page.route(isThinsLtos, async (route) => { seen(); await held; await route.continue(); });
  try {
    await page.selectOption('#track-select', String(thin.id));
    await asked;
    await page.selectOption('#track-select', String(small.id));
    await page.waitForFunction((n) => document.getElementById('track-select').dataset.loading === n, '1');
    letThrough();
    await page.waitForSelector('#track-select:not([data-loading])');
  } finally {
    letThrough();
    await page.unroute(isThinsLtos);
  }
  const smallJobs = await succeededLtos(small.id);
  const listed = await page.$$eval('#compare-a optgroup[label="race lines (LTO)"] option', (os) => os.map((o) => o.value));
  assert.deepEqual(listed, smallJobs, `thin's jobs ${JSON.stringify(thinJobs)} in small_track's menu`);
  assert.equal(await page.inputValue('#track-select'), String(small.id));
  assert.deepEqual(pageErrors, []);
});

// Starts a sweep or a frontier with its button and waits until it succeeded. The status still
// names the last one's end until the new one is queued: wait for a new end, not that one.
async function runToItsEnd(button) {
  const before = await page.textContent('#sweep-status');
  await page.click(button);
  try {
    await page.waitForFunction((previous) => {
      const status = document.getElementById('sweep-status').textContent;
      return status !== previous && /job #\d+ (succeeded|failed|cancelled)/.test(status);
    }, before, { timeout: SOLVE_TIMEOUT_MS });
  } catch (e) {
    throw new Error(`${e.message}\n${await whatTheServerWasDoing('#sweep-status')}`);
  }
  assert.match(await page.textContent('#sweep-status'), /job #\d+ succeeded/);
}

// For a wait that timed out: what the page showed, the newest jobs as the API has them, and
// the server's log, so a failure says whether the job hung or the page missed its end.
async function whatTheServerWasDoing(statusSelector) {
  const shown = await page.textContent(statusSelector).catch((e) => `(unreadable: ${e.message})`);
  const error = await page.evaluate(() => (document.getElementById('error').hidden ? 'none' :
    document.getElementById('error').textContent.trim())).catch((e) => `(unreadable: ${e.message})`);
  const jobs = await apiJson('GET', '/v1/jobs?limit=8').then((r) => r.body.items || r.body)
    .catch((e) => `(unreadable: ${e.message})`);
  const brief = Array.isArray(jobs) ? jobs.map((j) => ({
    id: j.id, type: j.type, state: j.state, progress: j.progress, attempts: j.attempts,
    parent: j.parent_job_id, error: j.error, started_at: j.started_at, finished_at: j.finished_at,
  })) : jobs;
  return `page shows "${shown}", its error box: ${error}, page errors: ${JSON.stringify(pageErrors)}\nnewest jobs: ${JSON.stringify(brief, null, 1)}\n` +
    `server log (last 4000 characters):\n${server.log().slice(-4000)}`;
}

// A sweep from the page: lap time against one parameter as a line, against two as a heat map,
// each drawn from the API's table (the plot's points are its solved rows), the caption naming
// its fastest point, and the CSV download the bytes the API serves.
test('a parameter sweep is plotted: a line for one parameter, a heat map for two', {
  timeout: 2 * SOLVE_TIMEOUT_MS,
}, async () => {
  await openFsgForSweeps();
  const runSweep = async (kind, points) => {
    await runToItsEnd('#start-sweep');
    await page.waitForSelector(`#sweep-plot[data-kind="${kind}"][data-points="${points}"]`);
    const id = (await page.getAttribute('#download-sweep', 'href')).match(/\/v1\/jobs\/(\d+)\/result/)[1];
    const table = (await apiJson('GET', `/v1/jobs/${id}/result`)).body;
    assert.equal(table.solved, points);
    const fastest = Math.min(...table.points.map((p) => p.lap_time_s));
    assert.match(await page.textContent('#sweep-caption'), new RegExp(`fastest ${fastest.toFixed(3)} s`));
    const drawn = await colouredPixels('#sweep-plot');
    return { id, drawn };
  };
  await page.fill('#sweep-name-0', 'mass_kg');
  await page.fill('#sweep-from-0', '170');
  await page.fill('#sweep-to-0', '230');
  await page.fill('#sweep-points-0', '4');
  const line = await runSweep('line', 4);
  assert.ok(line.drawn > 200, `the line has ${line.drawn} coloured pixels`);
  const csv = await download('#download-sweep');
  assert.ok(csv.equals(await apiBytes(`/v1/jobs/${line.id}/result?format=csv`)), 'CSV download differs');

  await page.fill('#sweep-points-0', '2');
  await page.fill('#sweep-name-1', 'tire_front.D');
  await page.fill('#sweep-from-1', '1.3');
  await page.fill('#sweep-to-1', '1.5');
  await page.fill('#sweep-points-1', '2');
  const heat = await runSweep('heatmap', 4);
  // Four cells fill most of the plot's area in the ramp's colours.
  assert.ok(heat.drawn > 20000, `the heat map has ${heat.drawn} coloured pixels`);
  await page.locator('#sweep-plot').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(tmpdir(), 'pitwall-web-sweep.png'), fullPage: true });
  // The page opens a sweep at its address too.
  await page.goto(`${server.baseUrl}/#job=${line.id}`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForSelector('#sweep-plot[data-kind="line"][data-points="4"]');
  assert.deepEqual(pageErrors, []);
});

// An identify job's fit as the page shows it: a lap the full plant drove with 10% less grip
// than the job's car, its log uploaded, the car identified. The table must hold the stored
// result's values, the interval plot the stored changes, and the residual plot every stored
// sample, with the rms the result has recomputed from what it drew.
test('an identify job shows its identified values, their intervals and the residuals', {
  timeout: 3 * SOLVE_TIMEOUT_MS,
}, async () => {
  const succeeded = (await apiJson('GET', '/v1/jobs?type=lto&state=succeeded&limit=200')).body.items;
  const lto = succeeded[succeeded.length - 1];
  const car = (await apiJson('GET', `/v1/vehicles/${lto.vehicle_id}`)).body.params;
  const plantCar = {
    ...car,
    name: 'less grip',
    tire_front: { ...car.tire_front, D: 0.9 * car.tire_front.D },
    tire_rear: { ...car.tire_rear, D: 0.9 * car.tire_rear.D },
  };
  const plant = await apiJson('POST', '/v1/vehicles', plantCar);
  assert.equal(plant.status, 201, JSON.stringify(plant.body));
  const sim = await apiJson('POST', '/v1/jobs', {
    type: 'sim', lto_job_id: lto.id, options: { laps: 1, plant_vehicle_id: plant.body.id },
  });
  assert.equal(sim.status, 202, JSON.stringify(sim.body));
  const simDone = await jobEnded(sim.body.id);
  assert.equal(simDone.state, 'succeeded', JSON.stringify(simDone));
  const log = await (await fetch(`${server.baseUrl}/v1/jobs/${sim.body.id}/log`)).text();
  const uploaded = await fetch(`${server.baseUrl}/v1/logs?name=less-grip-lap`, {
    method: 'POST', body: log, headers: { 'Content-Type': 'text/csv' },
  });
  assert.equal(uploaded.status, 201);
  const logId = (await uploaded.json()).id;
  const job = await apiJson('POST', '/v1/jobs', { type: 'identify', track_id: lto.track_id, log_id: logId });
  assert.equal(job.status, 202, JSON.stringify(job.body));
  const done = await jobEnded(job.body.id);
  assert.equal(done.state, 'succeeded', JSON.stringify(done));

  await page.goto(`${server.baseUrl}/#job=${done.id}`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForSelector('#identify-residuals[data-samples]');
  assert.match(await page.textContent('#identify-status'), new RegExp(`job #${done.id} succeeded`));
  const parameters = done.result.identification.parameters;
  for (const p of parameters) {
    const cells = await page.$$eval(`#identify-table tr[data-key="${p.key}"] td`, (tds) => tds.map((td) => td.textContent));
    assert.equal(cells[0], p.key);
    assert.ok(Math.abs(Number(cells[1]) / p.nominal - 1) < 1e-3, `${p.key} file ${cells[1]} vs ${p.nominal}`);
    assert.ok(Math.abs(Number(cells[2]) / p.value - 1) < 1e-3, `${p.key} identified ${cells[2]} vs ${p.value}`);
    const [lo, hi] = cells[4].split('…').map(Number);
    assert.ok(Math.abs(lo / p.ci95[0] - 1) < 1e-3 && Math.abs(hi / p.ci95[1] - 1) < 1e-3, `${p.key} interval ${cells[4]}`);
  }
  // The grip it found is the plant's, not the file's (the page shows what the fit found).
  const front = parameters.find((p) => p.key === 'tire_front.D');
  assert.ok(Math.abs(front.value / plantCar.tire_front.D - 1) < 0.03, `front D ${front.value}`);
  const changes = (await page.getAttribute('#identify-intervals', 'data-changes-pct')).split(',').map(Number);
  assert.deepEqual(changes, parameters.map((p) => Number((100 * (p.value / p.nominal - 1)).toFixed(2))));
  // Every stored sample is drawn, with the rms the result has.
  const csv = await (await fetch(`${server.baseUrl}/v1/jobs/${done.id}/residuals`)).text();
  const rows = csv.trim().split('\n').length - 1;
  assert.equal(Number(await page.getAttribute('#identify-residuals', 'data-samples')), rows);
  const rms = (await page.getAttribute('#identify-residuals', 'data-rms')).split(',').map((pair) => pair.split('/').map(Number));
  done.result.identification.residuals.forEach((c, k) => {
    assert.ok(Math.abs(rms[k][0] - c.rms_nominal) <= 1e-3 * (1 + c.rms_nominal), `${c.name} ${rms[k][0]} vs ${c.rms_nominal}`);
    assert.ok(Math.abs(rms[k][1] - c.rms_identified) <= 1e-3 * (1 + c.rms_identified), `${c.name} ${rms[k][1]} vs ${c.rms_identified}`);
  });
  // Both series are drawn in their colours.
  assert.ok(await pixelsNear(page, '#identify-residuals', [0x1f, 0x6f, 0xd1]) > 300, 'no identified residuals drawn');
  assert.ok(await pixelsNear(page, '#identify-residuals', [0x9a, 0x9a, 0x9a]) > 300, 'no file residuals drawn');
  assert.equal(await page.textContent('#identify-vehicle'), `stored as vehicle #${done.identified_vehicle_id}`);
  await page.locator('#identify-view').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(tmpdir(), 'pitwall-web-identify.png'), fullPage: true });
  assert.deepEqual(pageErrors, []);
});

// An energy frontier from the page: lap time against the energy each lap used, every plotted
// point the stored table's (its energy and lap time, in budget order), drawn where the axes put
// it (the canvas's pixel there is the line's blue), slower laps higher up at smaller budgets.
test('an energy frontier is plotted: lap time against the energy used, the stored points', {
  timeout: 2 * SOLVE_TIMEOUT_MS,
}, async () => {
  await openFsgForSweeps();
  // From a budget that binds hard to one above what FSG's free lap takes (0.0698 kWh on the default model, car).
  await page.fill('#frontier-from', '0.05');
  await page.fill('#frontier-to', '0.08');
  await page.fill('#frontier-points', '3');
  await runToItsEnd('#start-frontier');
  await page.waitForSelector('#sweep-plot[data-kind="frontier"][data-points="3"]');
  const id = (await page.getAttribute('#download-sweep', 'href')).match(/\/v1\/jobs\/(\d+)\/result/)[1];
  const job = (await apiJson('GET', `/v1/jobs/${id}`)).body;
  assert.equal(job.type, 'frontier');
  const table = (await apiJson('GET', `/v1/jobs/${id}/result`)).body;
  assert.equal(table.solved, 3);
  const plotted = JSON.parse(await page.getAttribute('#sweep-plot', 'data-plotted'));
  assert.equal(plotted.length, 3);
  table.points.forEach((row, i) => {
    const [energy, lap] = plotted[i];
    assert.equal(energy, row.energy_per_lap_kwh, `point ${i}: energy`);
    assert.equal(lap, row.lap_time_s, `point ${i}: lap time`);
    assert.ok(row.energy_per_lap_kwh <= row.values.energy_per_lap_kwh * (1 + 1e-6), `point ${i} over its budget`);
  });
  for (let i = 1; i < plotted.length; i++) {
    assert.ok(plotted[i][2] > plotted[i - 1][2], 'more energy is further right');
    assert.ok(plotted[i][3] >= plotted[i - 1][3], 'a faster lap is not higher up');
  }
  // The tightest budget's lap is the slowest: at the top of the plot, the free lap's at the bottom.
  assert.ok(plotted[0][1] > plotted[2][1] + 0.3, JSON.stringify(plotted));
  const colours = await page.$eval('#sweep-plot', (canvas, points) => {
    const ratio = canvas.width / canvas.clientWidth;
    const ctx = canvas.getContext('2d');
    return points.map(([, , x, y]) => Array.from(
      ctx.getImageData(Math.round(x * ratio), Math.round(y * ratio), 1, 1).data));
  }, plotted);
  for (const [r, g, b, a] of colours) {
    assert.ok(a > 200 && b > 150 && r < 100, `the point's pixel is rgba(${r}, ${g}, ${b}, ${a})`);
  }
  assert.match(await page.textContent('#sweep-caption'),
    new RegExp(`fastest ${Math.min(...table.points.map((p) => p.lap_time_s)).toFixed(3)} s`));
  const csv = await download('#download-sweep');
  assert.ok(csv.equals(await apiBytes(`/v1/jobs/${id}/result?format=csv`)), 'CSV download differs');
  assert.deepEqual(pageErrors, []);
});
