// The viewer in a real browser: Debian's chromium, headless, driven by playwright-core (from npm,
// web/package.json; no browser is ever downloaded). Writes grasps, results and a disturbance
// surface for data/meshes/bunny.off with graspq itself, writes the page with `graspq view`, opens
// it from disk and checks: the first frame is drawn and not blank, the table lists every grasp,
// sorting works, clicking a row changes the scene, Save PNG downloads a PNG, no script errors.
// Keeps view.html and a screenshot (viewer.png) in --out.
//
//   node tests/viewer/view_browser_test.cjs --graspq build/apps/graspq/graspq --source . --out DIR
//   node tests/viewer/view_browser_test.cjs --graspq ... --out DIR --measure MESH [--grasps G]
//     [--query fast|full] (frame time on MESH: docs/viewer.md)
// NODE_PATH must hold playwright-core (CTest sets it to the build's web/node_modules).
'use strict';
const { execFileSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');

const CHROMIUM = '/usr/bin/chromium';

function parseArguments(argv) {
  const options = { source: process.cwd(), out: path.join(os.tmpdir(), 'graspq-viewer-test') };
  for (let i = 0; i < argv.length; i += 2) options[argv[i].replace(/^--/, '')] = argv[i + 1];
  if (!options.graspq) throw new Error('--graspq PATH is required');
  return options;
}

let failures = 0, passes = 0;
function check(condition, what) {
  if (condition) { passes += 1; console.log(`ok: ${what}`); } else { failures += 1; console.log(`FAILED: ${what}`); }
}

function run(graspq, args, stdoutFile) {
  const result = execFileSync(graspq, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], maxBuffer: 1 << 28 });
  if (stdoutFile) fs.writeFileSync(stdoutFile, result);
  return result;
}

async function launch(out) {
  if (!fs.existsSync(CHROMIUM)) {
    throw new Error(`${CHROMIUM} not found: install Debian's chromium (scripts/setup.sh does); the viewer test needs it`);
  }
  const { chromium } = require('playwright-core');
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'graspq-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1280, height: 760 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    // the fresh profile above is chromium's --user-data-dir (playwright passes it)
  });
  return { context, profile };
}

/// Pixel statistics of the WebGL canvas: distinct colours, share of pixels that are not the
/// background, and a checksum; read back through a 2-D canvas (preserveDrawingBuffer).
async function canvasStatistics(page) {
  return page.evaluate(() => {
    const source = document.querySelector('#gq-view canvas');
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const context = copy.getContext('2d');
    context.drawImage(source, 0, 0);
    const pixels = context.getImageData(0, 0, copy.width, copy.height).data;
    const colours = new Set();
    let foreground = 0, sum = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const rgb = (pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2];
      colours.add(rgb);
      if (rgb !== 0xf4f5f7) foreground += 1;
      sum = (sum * 31 + rgb) >>> 0;
    }
    return { width: copy.width, height: copy.height, colours: colours.size, foreground: foreground / (pixels.length / 4),
      checksum: sum, pixels: Array.from(pixels.filter((_, k) => k % 4 !== 3 && k % 16 < 4)) };
  });
}

function differingPixels(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 3) {
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) n += 1;
  }
  return n;
}

async function openPage(context, file, query = '') {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
  const requests = [];
  page.on('request', (request) => { if (!request.url().startsWith('file:') && !request.url().startsWith('data:') && !request.url().startsWith('blob:')) requests.push(request.url()); });
  const start = Date.now();
  await page.goto('file://' + path.resolve(file) + (query ? '?' + query : ''));
  await page.waitForFunction(() => window.graspqView && (window.graspqView.error || window.graspqView.frames >= 1), null, { timeout: 60000 });
  return { page, errors, requests, loadMs: Date.now() - start };
}

async function measure(options) {
  fs.mkdirSync(options.out, { recursive: true });
  const html = path.join(options.out, 'measure.html');
  let grasps = options.grasps;
  if (!grasps) {
    grasps = path.join(options.out, 'measure.grasps.jsonl');
    run(options.graspq, ['plan', '--mesh', options.measure, '--contacts', '3', '--samples', '60', '--top', '5', '--seed', '1'], grasps);
  }
  run(options.graspq, ['view', '--mesh', options.measure, '--grasps', grasps, '--out', html]);
  const { context, profile } = await launch(options.out);
  try {
    const { page, errors, loadMs } = await openPage(context, html, options.query || '');
    const state = await page.evaluate(() => ({ error: window.graspqView.error, renderer: (() => {
      const gl = document.querySelector('canvas').getContext('webgl2');
      const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
      return info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : 'unknown';
    })() }));
    const frames = await page.evaluate(() => window.graspqView.measure(60));
    console.log(JSON.stringify({ mesh: options.measure, query: options.query || '', page_bytes: fs.statSync(html).size, load_to_first_frame_ms: loadMs, renderer: state.renderer, ...frames, errors }));
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

async function main() {
  const options = parseArguments(process.argv.slice(2));
  if (options.measure) return measure(options);
  const out = options.out;
  fs.mkdirSync(out, { recursive: true });
  const mesh = path.join(options.source, 'data', 'meshes', 'bunny.off');
  const grasps = path.join(out, 'bunny.grasps.jsonl');
  const results = path.join(out, 'bunny.results.jsonl');
  const surface = path.join(out, 'bunny.surface.ply');
  const html = path.join(out, 'view.html');
  const t0 = Date.now();
  run(options.graspq, ['plan', '--mesh', mesh, '--contacts', '3', '--samples', '120', '--top', '8', '--seed', '3', '--sampler', 'antipodal'], grasps);
  run(options.graspq, ['eval', '--mesh', mesh, '--grasps', grasps], results);
  run(options.graspq, ['surface', '--mesh', mesh, '--grasp', grasps, '--directions', '642', '--ply', surface]);
  run(options.graspq, ['view', '--mesh', mesh, '--grasps', grasps, '--results', results, '--surface', surface, '--out', html]);
  const ids = fs.readFileSync(grasps, 'utf8').split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l).id);
  const metrics = fs.readFileSync(results, 'utf8').split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l));
  console.log(`graspq plan, eval, surface, view: ${Date.now() - t0} ms; ${ids.length} grasps`);
  check(ids.length >= 3, `the plan gave at least 3 grasps (${ids.length})`);

  const { context, profile } = await launch(out);
  try {
    const { page, errors, requests, loadMs } = await openPage(context, html);
    console.log(`page open to first frame: ${loadMs} ms`);
    const error = await page.evaluate(() => window.graspqView.error);
    check(!error, `the page draws (WebGL) ${error ? ': ' + error : ''}`);
    const first = await canvasStatistics(page);
    console.log(`first frame: ${first.width}x${first.height}, ${first.colours} colours, ${(100 * first.foreground).toFixed(1)}% not background`);
    check(first.colours > 200, 'the first frame is not blank (more than 200 distinct colours)');
    check(first.foreground > 0.05 && first.foreground < 0.95, 'the object covers part of the view (5% to 95% of the pixels)');

    const rows = await page.$$eval('#gq-table tbody tr', (trs) => trs.map((tr) => tr.dataset.id));
    check(rows.length === ids.length && ids.every((id) => rows.includes(id)), `the table lists every grasp (${rows.length} of ${ids.length})`);
    const headers = await page.$$eval('#gq-table th', (ths) => ths.map((th) => th.dataset.key));
    check(['q1', 'qows', 'force_closure', 'status'].every((k) => headers.includes(k)), `the table has the metrics columns (${headers.join(', ')})`);
    const q1Column = headers.indexOf('q1');
    const tableQ1 = await page.$$eval(`#gq-table tbody tr td:nth-child(${q1Column + 1})`, (tds) => tds.map((td) => Number(td.textContent)));
    const byId = new Map(metrics.map((m) => [m.id, m]));
    check(rows.every((id, k) => Math.abs(tableQ1[k] - byId.get(id).q1) <= 1e-5 * Math.max(1, Math.abs(byId.get(id).q1))),
      'the q1 column shows each grasp\'s result (matched by id)');

    // Sorting: by qows, descending on the first click.
    await page.click('#gq-table th[data-key="qows"]');
    const qowsColumn = headers.indexOf('qows');
    const sorted = await page.$$eval(`#gq-table tbody tr td:nth-child(${qowsColumn + 1})`, (tds) => tds.map((td) => Number(td.textContent)));
    check(sorted.every((v, k) => k === 0 || sorted[k - 1] >= v), `sorting by qows orders the rows (${sorted.join(', ')})`);
    await page.click('#gq-table th[data-key="qows"]');
    const ascending = await page.$$eval(`#gq-table tbody tr td:nth-child(${qowsColumn + 1})`, (tds) => tds.map((td) => Number(td.textContent)));
    check(ascending.every((v, k) => k === 0 || ascending[k - 1] <= v), 'a second click reverses the order');

    // Clicking a row shows that grasp: the row is highlighted and the scene changes.
    const before = await canvasStatistics(page);
    const selectedBefore = await page.evaluate(() => window.graspqView.selected);
    const target = await page.$$eval('#gq-table tbody tr', (trs, s) => trs.findIndex((tr) => Number(tr.dataset.index) !== s), selectedBefore);
    const framesBefore = await page.evaluate(() => window.graspqView.frames);
    await page.click(`#gq-table tbody tr:nth-child(${target + 1})`);
    await page.waitForFunction((n) => window.graspqView.frames > n, framesBefore);
    const after = await canvasStatistics(page);
    const selected = await page.$$eval('#gq-table tbody tr.selected', (trs) => trs.map((tr) => tr.dataset.index));
    check(selected.length === 1 && Number(selected[0]) !== selectedBefore, 'the clicked row is the one highlighted');
    const changed = differingPixels(before.pixels, after.pixels);
    check(changed > 50, `clicking a row changes the scene (${changed} sampled pixels differ)`);
    const detail = await page.textContent('#gq-detail');
    check(detail.includes(ids[Number(selected[0])]), 'the details name the selected grasp');

    // The disturbance surface and its colour bar.
    const bar = await page.$('#gq-colourbar');
    check(bar !== null, 'the disturbance surface has its colour bar');
    const framesShown = await page.evaluate(() => window.graspqView.frames);
    await page.uncheck('#gq-surface');
    await page.waitForFunction((n) => window.graspqView.frames > n, framesShown);
    const noSurface = await canvasStatistics(page);
    check(differingPixels(after.pixels, noSurface.pixels) > 20, 'hiding the disturbance surface changes the picture');
    await page.check('#gq-surface');

    // Camera controls: a drag turns the view.
    const box = await (await page.$('#gq-view canvas')).boundingBox();
    const preDrag = await canvasStatistics(page);
    const framesBeforeDrag = await page.evaluate(() => window.graspqView.frames);
    await page.mouse.move(box.x + box.width * 0.4, box.y + box.height * 0.5);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.55, box.y + box.height * 0.45, { steps: 8 });
    await page.mouse.up();
    await page.waitForFunction((n) => window.graspqView.frames > n, framesBeforeDrag);
    await page.waitForTimeout(100);
    const postDrag = await canvasStatistics(page);
    check(differingPixels(preDrag.pixels, postDrag.pixels) > 50, 'dragging turns the view (orbit controls)');
    await page.click('#gq-reset');
    await page.waitForTimeout(100);

    // Save PNG.
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#gq-png')]);
    const png = path.join(out, 'saved.png');
    await download.saveAs(png);
    const signature = fs.readFileSync(png).subarray(0, 8).toString('hex');
    check(signature === '89504e470d0a1a0a' && fs.statSync(png).size > 10000, `Save PNG downloads a PNG (${fs.statSync(png).size} bytes)`);

    // The screenshot shows the grasp of the disturbance surface, from the default camera.
    const surfaceGrasp = await page.evaluate(() => JSON.parse(document.getElementById('graspq-data').textContent).surface.grasp);
    await page.click(`#gq-table tbody tr[data-id="${surfaceGrasp}"]`);
    await page.click('#gq-table th[data-key="qows"]');  // best Q_OWS first
    await page.click('#gq-reset');
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(out, 'viewer.png') });
    console.log(`screenshot: ${path.join(out, 'viewer.png')}`);
    const footer = await page.textContent('footer');
    check(/three\.js \d+\.\d+\.\d+/.test(footer) && footer.includes('MIT'), `the footer names three.js's version and licence (${footer})`);
    check(errors.length === 0, `no script errors (${errors.join(' | ')})`);
    check(requests.length === 0, `no network requests (${requests.join(', ')})`);

    // Without results the table lists the grasps without metrics.
    const bare = path.join(out, 'view-no-results.html');
    run(options.graspq, ['view', '--mesh', mesh, '--grasps', grasps, '--out', bare]);
    const second = await openPage(context, bare);
    const bareHeaders = await second.page.$$eval('#gq-table th', (ths) => ths.map((th) => th.dataset.key));
    const bareRows = await second.page.$$eval('#gq-table tbody tr', (trs) => trs.length);
    check(bareRows === ids.length && !bareHeaders.includes('q1'), 'without --results the table lists the grasps without metrics');
    check(second.errors.length === 0, 'no script errors without results and surface');
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(`${passes} passed, ${failures} failed`);
  if (failures > 0) process.exitCode = 1;
}

main().catch((error) => {
  console.log(`FAILED: ${error && error.stack || error}`);
  process.exitCode = 1;
});
