// Browser tests of the Floquet Lab page: headless Debian Chromium driven by playwright-core.
//
// Starts its own static server (python3 -m http.server on a free localhost port) over www/,
// runs every test in a fresh page, stops the server, prints "N passed, M failed" and exits
// non-zero when any test failed.
//
// Needs: www/pkg built (./build.sh wasm), the native CLI (target/release/floquet-lab, or
// FLOQUET_CLI), Chromium at /usr/bin/chromium (or CHROMIUM).
import { execFileSync, spawn } from 'node:child_process';
import { appendFileSync, cpSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const WWW = path.join(ROOT, 'www');
const SHOTS = path.join(HERE, 'screenshots');
const CLI = process.env.FLOQUET_CLI ?? path.join(ROOT, 'target/release/floquet-lab');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
// Flags for a closed network and for running as root (see docs/build.md).
const CHROMIUM_ARGS = [
  '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];
// Bounds that only catch a hang: generous, so a loaded machine never fails a test.
const TEST_TIMEOUT_MS = 600_000;
const EXPONENT_TOL = 1e-9;

class Failure extends Error {}
function check(cond, what) {
  if (!cond) throw new Failure(what);
}

/** python3 -m http.server over `dir` on `port` (0: a free one); resolves to {url, stop} once it says which port it took. */
function startServer(dir = WWW, port = 0) {
  return new Promise((resolve, reject) => {
    const proc = spawn('python3', ['-u', '-m', 'http.server', String(port), '--bind', '127.0.0.1', '--directory', dir], {
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    // Never leave the server behind, whatever ends this process (an exception, a closed
    // stdout pipe, Ctrl-C).
    process.on('exit', () => proc.kill());
    for (const sig of ['SIGINT', 'SIGTERM', 'SIGHUP']) process.on(sig, () => process.exit(130));
    let out = '';
    let log = '';
    const timer = setTimeout(() => {
      proc.kill();
      reject(new Error(`static server did not start within 10 s; it printed: ${out}${log}`));
    }, 10_000);
    proc.stderr.on('data', (d) => { log += d; });
    proc.stdout.on('data', (d) => {
      out += d;
      const m = /port (\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        const stop = () => new Promise((done) => {
          if (proc.exitCode !== null || proc.signalCode !== null) return done();
          proc.once('exit', () => done());
          proc.kill('SIGTERM');
        });
        resolve({ url: `http://127.0.0.1:${m[1]}/`, stop, log: () => log });
      }
    });
    proc.on('error', (e) => { clearTimeout(timer); reject(new Error(`cannot start python3: ${e.message}`)); });
    proc.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`static server exited (code ${code}) before serving: ${out}${log}`));
    });
  });
}

/** A fresh page that records every console error, page error, failed request and HTTP error. */
// Opened on the Model view by default (`#v=1`: every field at its default); the bare
// address opens Start, and a test of that passes hash ''.
async function openPage(browser, url, { hash = '#v=1', viewport = { width: 1366, height: 768 }, init = null, reducedMotion = 'no-preference' } = {}) {
  const context = await browser.newContext({ viewport, acceptDownloads: true, reducedMotion });
  if (init) await context.addInitScript(init);
  const page = await context.newPage();
  const problems = [];
  const onConsole = (where) => (msg) => {
    if (msg.type() === 'error') problems.push(`${where} console error: ${msg.text()}`);
  };
  page.on('console', onConsole('page'));
  page.on('worker', (w) => w.on('console', onConsole('worker')));
  page.on('pageerror', (e) => problems.push(`uncaught exception: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  // Everything comes from the page's own server: no CDN, works offline.
  context.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(url) && !u.startsWith('data:') && !u.startsWith('blob:')) problems.push(`request to another origin: ${u}`);
  });
  await page.goto(url + hash);
  // Ready: a worker has loaded the wasm and the views are mounted.
  await page.waitForFunction(() => document.body.dataset.ready === 'true' || /Unavailable|Failed/.test(document.getElementById('app-status').textContent), null, { timeout: 60_000 });
  const status = await page.locator('#app-status').textContent();
  check(status === 'Ready.', `the page did not start: status "${status}", ${problems.join('; ')}`);
  return { page, context, problems };
}

/**
 * Wait until the Result view has finished (done, its report built whole, or failed) and
 * return its status text. The blocks below the first screen are built after Done is shown
 * (`#result-body[data-complete]`).
 */
async function resultDone(page) {
  await page.waitForFunction(() => {
    const status = document.getElementById('result-status').textContent;
    return /^Done/.test(status) ? document.getElementById('result-body').dataset.complete === 'true' : /^(Failed|Cancelled|Not computed)/.test(status);
  }, null, { timeout: 180_000 });
  return page.locator('#result-status').textContent();
}

/** Wait until the Ground resonance view has computed (Done) or failed; its status text. */
async function hubDone(page) {
  await page.waitForFunction(() => /^(Done|Failed|Cancelled)/.test(document.getElementById('hub-status').textContent), null, { timeout: 120_000 });
  return page.locator('#hub-status').textContent();
}

async function hubReport(page) {
  return JSON.parse(await page.locator('#hub-json').textContent());
}

/** A number as the stability map's cell titles write it (dom.js fmt, 6 figures). */
function fmt6(text) {
  const x = Number(text);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a < 1e-4 || a >= 1e9) return x.toExponential(5).replace(/\.?0+e/, 'e');
  return String(Number(x.toPrecision(6)));
}

async function pageReport(page) {
  return JSON.parse(await page.locator('#raw-json').textContent());
}

/** The time response shown, once drawn (Done) and its JSON written (`#response-out[data-complete]`,
 * after the chart and the rotor, when the page is idle). */
async function pageResponse(page) {
  await page.waitForFunction(() => /^Done/.test(document.getElementById('response-status')?.textContent ?? '') && document.getElementById('response-out').dataset.complete === 'true', null, { timeout: 120_000 });
  return JSON.parse(await page.locator('#response-json').textContent());
}

/** Set a text field in the page the way a user does (type, then leave the field). */
async function setField(page, selector, value) {
  await page.fill(selector, value);
  await page.locator(selector).dispatchEvent('change');
}

/** The structure of a JSON value: keys and value types, arrays by their first element. */
function shape(v) {
  if (v === null) return 'null';
  if (Array.isArray(v)) return v.length ? [shape(v[0])] : [];
  if (typeof v === 'object') return Object.fromEntries(Object.keys(v).sort().map((k) => [k, shape(v[k])]));
  return typeof v;
}

function cliReport(args) {
  check(existsSync(CLI), `the native CLI is missing at ${CLI} (cargo build --release)`);
  const out = execFileSync(CLI, ['ftm', ...args, '--json'], { encoding: 'utf8', timeout: 240_000 });
  return JSON.parse(out);
}

/** Each case of tests/data/`file` run in one worker of the page through its own entry (kind
 *  'hub', wasm compute_hub), DOP853 at 1e-12, all in one evaluate. */
async function referenceCasesInWorker(page, file) {
  const cases = JSON.parse(readFileSync(path.join(ROOT, 'tests', 'data', file), 'utf8')).cases;
  const got = await page.evaluate(async (list) => {
    const w = new Worker('js/worker.js', { type: 'module' });
    await new Promise((resolve) => { w.onmessage = (e) => { if (e.data.type === 'ready') resolve(); }; });
    const out = [];
    for (const [id, params] of list.entries()) {
      const request = { params, method: 'dop853', tol: 1e-12 };
      out.push(await new Promise((resolve) => { w.onmessage = (e) => resolve(e.data); w.postMessage({ id, kind: 'hub', payload: request }); }));
    }
    w.terminate();
    return out;
  }, cases.map((c) => c.params));
  return { cases, got };
}

/** Each of `ref`'s exponents' distance (Im modulo 1) to one of `got`'s, each used once: the
 *  closest pairs first, so a conjugate or a repeated exponent cannot serve twice. */
function matchedOnce(ref, got) {
  const dist = (a, b) => { const di = a.im - b.im; return Math.hypot(a.re - b.re, di - Math.round(di)); };
  const pairs = ref.flatMap((a, i) => got.map((b, j) => [dist(a, b), i, j])).sort((x, y) => x[0] - y[0]);
  const [out, used] = [ref.map(() => Infinity), new Set()];
  for (const [d, i, j] of pairs) if (out[i] === Infinity && !used.has(j)) { out[i] = d; used.add(j); }
  return out;
}

function compareExponents(got, expected, tol, what) {
  check(got.length === expected.length, `${what}: ${got.length} exponents against ${expected.length}`);
  let largest = 0;
  got.forEach((z, i) => {
    const e = expected[i];
    const d = Math.max(Math.abs(z.re - e.re), Math.abs(z.im - e.im));
    largest = Math.max(largest, d);
    check(d <= tol, `${what}: exponent ${i}: ${z.re}${z.im >= 0 ? '+' : ''}${z.im}i against ${e.re}${e.im >= 0 ? '+' : ''}${e.im}i (differ by ${d})`);
  });
  return largest;
}

/** RFC 4180 CSV (quoted fields, CRLF) into rows of strings. */
function parseCsv(text) {
  const rows = [];
  let row = [];
  let field = '';
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; i++; } else if (c === '"') quoted = false; else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { row.push(field); field = ''; } else if (c === '\r') { /* CRLF */ } else if (c === '\n') { row.push(field); rows.push(row); row = []; field = ''; } else field += c;
  }
  if (field !== '' || row.length) { row.push(field); rows.push(row); }
  return rows;
}

/** An export's CSV: its leading `# ` provenance lines and its RFC 4180 rows. */
function csvParts(text) {
  const lines = text.split('\r\n');
  const n = lines.findIndex((l) => !l.startsWith('# '));
  return { comments: lines.slice(0, n), rows: parseCsv(lines.slice(n).join('\r\n')) };
}

/** PNG signature and the IHDR width and height. */
function pngInfo(buf) {
  const sig = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
  check(buf.length > 33 && sig.every((b, i) => buf[i] === b), 'the download is not a PNG (bad signature)');
  check(buf.toString('latin1', 12, 16) === 'IHDR', 'the PNG has no IHDR chunk first');
  return { width: buf.readUInt32BE(16), height: buf.readUInt32BE(20) };
}

/** Click a button that starts a download and return the file's name and bytes. */
async function download(page, locator) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), locator.click()]);
  const file = await dl.path();
  return { name: dl.suggestedFilename(), bytes: readFileSync(file) };
}

/** A chart figure's data table (built when its <details> is first opened): the table's locator. */
async function chartData(fig) {
  await fig.locator('details.chart-data').evaluate((d) => { d.open = true; });
  const table = fig.locator('.chart-data table');
  await table.waitFor({ state: 'attached', timeout: 60_000 });
  return table;
}

/**
 * A chart's log axis labels every decade of its data: the decades the data's range spans
 * (from the figure's own data table) against the labels the chart drew. Returns the count.
 */
async function checkDecades(fig, axis, what) {
  const drawn = JSON.parse(await fig.getAttribute(`data-${axis}-decades`) ?? 'null');
  check(drawn, `${what}: no ${axis} axis decades recorded`);
  const cols = await (await chartData(fig)).locator('tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((td) => Number(td.textContent))));
  const vals = (axis === 'x' ? cols.map((r) => r[0]) : cols.flatMap((r) => r.slice(1))).filter((v) => v > 0 && Number.isFinite(v));
  const [lo, hi] = [Math.ceil(Math.log10(Math.min(...vals)) - 1e-9), Math.floor(Math.log10(Math.max(...vals)) + 1e-9)];
  const labels = new Set(drawn.labels.map(Number).map((v) => Math.round(Math.log10(v))));
  for (let k = lo; k <= hi; k++) check(labels.has(k), `${what}: the decade 1e${k} is not labelled (labels ${drawn.labels})`);
  return hi - lo + 1;
}

/** The point shapes of a chart's legend, one per series (a polygon's vertices, or 'circle'). */
async function legendShapes(fig) {
  return fig.locator('.u-legend .legend-icon').evaluateAll((icons) => icons.map((i) => {
    const p = i.querySelector('polygon');
    return p ? p.getAttribute('points') : i.querySelector('circle') ? 'circle' : 'none';
  }));
}

/** Until every shown figure has been redrawn for its box's current width (fit.js, charts.js). */
async function figuresFitted(page) {
  await page.waitForFunction(() => [...document.querySelectorAll('.figure-scroll, figure.chart')]
    .every((b) => b.clientWidth === 0 || Number(b.dataset.fitFor) === b.clientWidth), null, { timeout: 60_000 });
}

async function shot(page, name) {
  mkdirSync(SHOTS, { recursive: true });
  await page.screenshot({ path: path.join(SHOTS, `${name}.png`) });
}

const tests = {
  async 'page loads with no console errors, every view opens'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    const version = await page.locator('#version').textContent();
    check(/^floquet-lab \d+\.\d+\.\d+/.test(version), `version line is "${version}"`);
    const cores = await page.evaluate(() => navigator.hardwareConcurrency);
    check(version.includes(`${cores} worker`), `the pool is not sized to the ${cores} cores: "${version}"`);
    const methods = await page.locator('#f-method option').count();
    check(methods > 2, `the method list has ${methods} entries: the catalogue did not arrive`);
    const presets = await page.locator('#f-preset option').evaluateAll((os) => os.map((o) => o.value));
    check(presets.includes('paper-nearest') && presets.includes('paper-fitted'), `the preset list is [${presets}]`);
    const params = await page.locator('.param').count();
    check(params >= 20, `the Model view shows ${params} parameters`);
    const mu = await page.locator('.param[data-param=mu] .help').textContent();
    check(/advance ratio/.test(mu) && /Range 0 to 1/.test(mu), `mu's line does not give its meaning and range: "${mu}"`);
    for (const v of ['start', 'model', 'result', 'paper', 'compare', 'sweep', 'learn']) {
      await page.click(`#tab-${v}`);
      check(await page.locator(`#view-${v}`).isVisible(), `the ${v} view does not show`);
      check((await page.locator(`#tab-${v}`).getAttribute('aria-selected')) === 'true', `the ${v} tab is not selected`);
    }
    await page.click('#tab-result');
    check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute');
    await page.waitForTimeout(300); // late console errors (favicon and the like)
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'offline: installable; after one load a reload and a shared link compute with the network cut; a new release replaces the old copy'({ browser }) {
    // A server of its own over a copy of www/: the network is really cut (the server
    // stopped, the context offline), and a release is made by changing a file of the copy.
    const dir = mkdtempSync(path.join(tmpdir(), 'floquet-offline-'));
    cpSync(WWW, dir, { recursive: true, filter: (f) => !f.includes(`${path.sep}bench-pkg`) });
    const release = () => {
      execFileSync('bash', [path.join(ROOT, 'build.sh'), 'offline', dir], { stdio: 'ignore' });
      return /version: '([0-9a-f]+)'/.exec(readFileSync(path.join(dir, 'pkg', 'offline.js'), 'utf8'))[1];
    };
    const v1 = release();
    let server = await startServer(dir);
    const port = new URL(server.url).port;
    try {
      const { page, context, problems } = await openPage(browser, server.url, { hash: '#v=1&view=result&preset=hover' });
      check((await resultDone(page)).startsWith('Done'), 'the first load did not compute');
      const online = await pageReport(page);
      // Installable: Chromium's own criteria (manifest, icons, service worker) find nothing missing.
      const cdp = await context.newCDPSession(page);
      const app = await cdp.send('Page.getAppManifest');
      check(app.errors?.length === 0 && JSON.parse(app.data ?? '{}').name === 'Floquet Lab' && app.manifest?.icons?.some((i) => i.sizes === '512x512'), `the web manifest: ${JSON.stringify(app)}`);
      const { installabilityErrors } = await cdp.send('Page.getInstallabilityErrors');
      check(installabilityErrors.every((e) => e.errorId === 'in-incognito'), `not installable: ${JSON.stringify(installabilityErrors)}`);
      // The service worker active, its copy made: every listed file in one cache named by the version.
      const copy = () => page.evaluate(async () => {
        for (let i = 0; i < 600; i++) {
          const reg = await navigator.serviceWorker.getRegistration();
          if (reg?.active?.state === 'activated' && !reg.installing && !reg.waiting) break;
          await new Promise((r) => setTimeout(r, 100));
        }
        const names = await caches.keys();
        const keys = names.length === 1 ? (await (await caches.open(names[0])).keys()).map((r) => new URL(r.url).pathname) : [];
        return { names, keys };
      });
      const files = [...readFileSync(path.join(dir, 'pkg', 'offline.js'), 'utf8').matchAll(/^ {4}'([^']+)',$/gm)].map((m) => `/${m[1]}`);
      for (const f of ['/index.html', '/js/worker.js', '/pkg/floquet_lab_bg.wasm', '/vendor/uplot/uPlot.esm.js', '/manifest.webmanifest']) check(files.includes(f), `the offline list lacks ${f}`);
      const first = await copy();
      check(first.names.length === 1 && first.names[0] === `floquet-lab-${v1}`, `the caches are [${first.names}], not floquet-lab-${v1}`);
      const missing = ['/', ...files].filter((f) => !first.keys.includes(f));
      check(missing.length === 0, `the offline copy lacks ${missing.join(', ')}`);
      // Network cut: the reload opens, computes and gives the same numbers.
      await server.stop();
      await context.setOffline(true);
      const before = problems.length;
      await page.reload();
      await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 60_000 });
      check((await resultDone(page)).startsWith('Done'), 'the reload offline did not compute');
      check(JSON.stringify((await pageReport(page)).exponents) === JSON.stringify(online.exponents), 'offline the reload computes other numbers');
      // A shared link in a new tab, offline: the CLI's numbers.
      const tab = await context.newPage();
      tab.on('pageerror', (e) => problems.push(`uncaught exception: ${e.message}`));
      await tab.goto(`${server.url}#v=1&view=result&preset=paper-nearest&p.mu=0.2`);
      await tab.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 60_000 });
      check((await resultDone(tab)).startsWith('Done'), 'a shared link opened offline did not compute');
      compareExponents((await pageReport(tab)).exponents, cliReport(['--preset', 'paper-nearest', '--mu', '0.2']).exponents, EXPONENT_TOL, 'a shared link offline');
      const after = problems.slice(before).filter((p) => !/^request failed: .*(ERR_INTERNET_DISCONNECTED|ERR_CONNECTION_REFUSED|ERR_FAILED)/.test(p));
      check(problems.slice(0, before).length === 0 && after.length === 0, problems.join('\n'));
      await tab.close();
      // A new release (one file changed): back online, the browser's check finds it, and its
      // copy replaces the old one.
      appendFileSync(path.join(dir, 'style.css'), '\n/* release 2 */\n');
      const v2 = release();
      check(v2 !== v1, `changing style.css left the version at ${v1}`);
      server = await startServer(dir, Number(port));
      await context.setOffline(false);
      // The browser's own check (registration.update(), as on opening the page), asked again
      // while the old copy is the one kept: one check can stall on a connection to the stopped server.
      let second = { names: [] };
      for (let i = 0; i < 20 && second.names.join() !== `floquet-lab-${v2}`; i++) {
        await page.evaluate(async () => {
          const reg = await navigator.serviceWorker.getRegistration();
          await Promise.race([reg.update().catch(() => {}), new Promise((r) => setTimeout(r, 10_000))]);
        });
        second = await copy();
      }
      check(second.names.length === 1 && second.names[0] === `floquet-lab-${v2}`, `after a release the caches are [${second.names}], not only floquet-lab-${v2}`);
      const css = await page.evaluate(async (name) => (await (await caches.open(name)).match('style.css')).text(), second.names[0]);
      check(css.includes('release 2'), 'the new copy has the old style.css');
      await context.close();
    } finally {
      await server.stop();
      rmSync(dir, { recursive: true, force: true });
    }
  },

  async 'on a phone a map started at the bottom of Sweep shows its percentage, time left and Cancel in the viewport'({ browser, url }) {
    // Slow points (five blades, N-pass, full, 4000 RK4 steps), a 6 × 6 map.
    const slow = 'preset=paper-5-blade&method=rk4&scheme=n-pass&eval=full&acc=steps&steps=4000';
    // A three-point sweep first: its charts and table stand above the map's controls.
    const { page, context, problems } = await openPage(browser, url, { hash: `#v=1&view=sweep&${slow}&s1n=3&mxn=6&myn=6`, viewport: { width: 390, height: 844 } });
    await page.waitForFunction(() => /^3 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 240_000 });
    const run = page.locator('#map-run');
    await run.scrollIntoViewIfNeeded();
    const scrolled = await page.evaluate(() => window.scrollY);
    check(scrolled > 844, `the map's Run button is not below the first screen (scrolled ${scrolled} px)`);
    await run.click();
    const job = page.locator('#jobs .job');
    await page.waitForFunction(() => /\d+ % · \d+ of 36 .* about .* left/.test(document.querySelector('#jobs .job')?.textContent ?? ''), null, { timeout: 120_000 });
    const inView = async (loc) => {
      const b = await loc.boundingBox();
      return b !== null && b.y < 844 && b.y + b.height > 0 && b.x < 390 && b.x + b.width > 0;
    };
    const y = await page.evaluate(() => window.scrollY);
    check(y > 844, `the page is back near its top (scrolled ${y} px): the progress would be in view without staying on screen`);
    const cancel = job.locator('button:has-text("Cancel")');
    check(await inView(job.locator('progress')) && await inView(job.locator('.progress-text')) && await inView(cancel), `the progress is off screen: ${JSON.stringify(await job.boundingBox())}`);
    await shot(page, 'phone-map-progress');
    await cancel.click();
    await page.waitForFunction(() => document.getElementById('map-status').textContent === 'Cancelled.', null, { timeout: 120_000 });
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'the page marks when it is ready and when its first result is drawn, in that order'({ browser, url }) {
    const marks = (page) => page.evaluate(() => ['floquet-ready', 'floquet-first-result'].map((n) => performance.getEntriesByName(n).map((e) => e.startTime)));
    // Start computes nothing: ready, no result yet.
    const start = await openPage(browser, url, { hash: '' });
    const [r0, f0] = await marks(start.page);
    check(r0.length === 1 && r0[0] > 0 && f0.length === 0, `on Start the marks are ready ${r0}, first result ${f0}`);
    await start.context.close();
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result' });
    check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute');
    await page.waitForFunction(() => performance.getEntriesByName('floquet-first-result').length > 0, null, { timeout: 60_000 });
    await page.click('#view-result .view-head button');
    check((await resultDone(page)).startsWith('Done'), 'Recompute did not compute');
    const [ready, first] = await marks(page);
    check(ready.length === 1 && first.length === 1, `the marks are set ${ready.length} and ${first.length} times, not once each`);
    check(ready[0] > 0 && first[0] > ready[0], `ready at ${ready[0]} ms, first result at ${first[0]} ms`);
    console.log(`      ready ${ready[0].toFixed(0)} ms, first result ${first[0].toFixed(0)} ms after the navigation started (not a test of speed: BENCHMARKS.md)`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'projector mode: larger text and multiplier figure, every column of the modes table in view, no label across the unit circle'({ browser, url }) {
    const measure = async (projector) => {
      const init = projector ? () => localStorage.setItem('floquet-lab-projector', '1') : null;
      const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=hover', viewport: { width: 1280, height: 800 }, init });
      check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute');
      await figuresFitted(page);
      const m = await page.evaluate(() => {
        const table = document.querySelector('#view-result .table-block[data-name="modes"] table');
        const box = table.closest('.table-scroll').getBoundingClientRect();
        const heads = [...table.querySelectorAll('thead th')];
        const inView = heads.filter((th) => { const b = th.getBoundingClientRect(); return b.left >= box.left - 1 && b.right <= box.right + 1; });
        const plane = document.querySelector('#view-result figure[data-name="multipliers"] svg.plane');
        const circle = plane.querySelector('circle');
        const [cx, cy, r] = ['cx', 'cy', 'r'].map((a) => Number(circle.getAttribute(a)));
        // A label's box lies wholly inside the circle or wholly outside it (in the SVG's units).
        const across = [...plane.querySelectorAll('text')].filter((t) => {
          const b = t.getBBox();
          const corners = [[b.x, b.y], [b.x + b.width, b.y], [b.x, b.y + b.height], [b.x + b.width, b.y + b.height]].map(([x, y]) => Math.hypot(x - cx, y - cy));
          const nearest = Math.hypot(Math.max(b.x - cx, 0, cx - b.x - b.width), Math.max(b.y - cy, 0, cy - b.y - b.height));
          return !(Math.max(...corners) < r - 1 || nearest > r + 1);
        }).map((t) => t.textContent);
        return {
          projector: document.documentElement.classList.contains('projector'), columns: heads.length, inView: inView.length,
          tablePx: Number.parseFloat(getComputedStyle(table).fontSize), rootPx: Number.parseFloat(getComputedStyle(document.documentElement).fontSize),
          planeWidth: plane.getBoundingClientRect().width, across,
        };
      });
      check(problems.length === 0, problems.join('\n'));
      if (projector) await shot(page, 'projector-result');
      await context.close();
      return m;
    };
    const normal = await measure(false);
    const big = await measure(true);
    check(!normal.projector && big.projector, 'the projector setting was not applied');
    check(big.rootPx > normal.rootPx && big.tablePx > normal.tablePx, `text: ${normal.rootPx} px and ${normal.tablePx} px in the table, with the projector ${big.rootPx} px and ${big.tablePx} px`);
    check(big.columns === normal.columns && big.inView === big.columns, `the modes table with the projector shows ${big.inView} of ${big.columns} columns (normal: ${normal.columns})`);
    check(big.planeWidth >= normal.planeWidth, `the multiplier figure: ${normal.planeWidth} px, with the projector ${big.planeWidth} px`);
    for (const m of [normal, big]) check(m.across.length === 0, `${m.projector ? 'with' : 'without'} the projector, labels across the unit circle: ${m.across.join(', ')}`);
  },

  async 'a crashed worker is reported and replaced, and the page keeps computing'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    const workers = page.workers();
    check(workers.length >= 1, 'no compute worker is running');
    // An uncaught error in the worker's global scope: the browser fires "error" on the Worker.
    await workers[0].evaluate(() => { setTimeout(() => { throw new Error('injected crash'); }, 0); });
    await page.waitForFunction(() => [...document.querySelectorAll('#notices .notice')].some((n) => /crashed/.test(n.textContent)), null, { timeout: 60_000 });
    const status = await page.locator('#app-status').textContent();
    check(status === 'Ready.', `after the crash the page says "${status}"`);
    // Every worker, the fresh one included, still computes: a 4-point sweep uses them all.
    await page.click('#tab-result');
    check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute after the crash');
    const r = await pageReport(page);
    check(r.exponents.length === 4, `after the crash the report has ${r.exponents.length} exponents`);
    check(page.workers().length >= workers.length, `${page.workers().length} workers after the crash, ${workers.length} before`);
    await context.close();
  },

  async 'a sweep with a failing point marks it and completes the rest'({ browser, url }) {
    // ωζ = 1 at μ = 0.4 is a 1/rev lag resonance: no periodic orbit, the library refuses it.
    const { page, context } = await openPage(browser, url, { hash: '#v=1&view=sweep&preset=paper-nearest&s1=wz&s1a=0.9&s1b=1.1&s1n=3' });
    await page.click('#sweep-run');
    await page.waitForFunction(() => /points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 120_000 });
    const status = await page.locator('#sweep-status').textContent();
    check(/3 points in .*1 failed .*wz = 1.*orbit/.test(status), `the sweep status does not mark the failed point: "${status}"`);
    const rows = await page.locator('#sweep-table tbody tr').count();
    check(rows === 3, `the sweep table has ${rows} rows, not 3`);
    await context.close();
  },

  async 'Compute refuses while an entry is out of range, naming it'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    const mu = page.locator('.param[data-param=mu] input');
    await mu.fill('5');
    await mu.dispatchEvent('change');
    await page.click('#compute');
    await page.waitForFunction(() => [...document.querySelectorAll('#notices .notice')].some((n) => /Not computed/.test(n.textContent)), null, { timeout: 60_000 });
    const text = await page.locator('#notices .notice').last().textContent();
    check(/μ|mu/.test(text), `the notice does not name the advance ratio: "${text}"`);
    check(await page.locator('#view-model').isVisible(), 'Compute left the Model view although an entry was refused');
    await mu.fill('0.3');
    await mu.dispatchEvent('change');
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), 'after correcting the entry Compute did not run');
    check(Math.abs((await pageReport(page)).config.params.mu - 0.3) < 1e-12, 'the corrected μ was not used');
    await context.close();
  },

  async 'tabs work from the keyboard (arrows, Home, End)'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    await page.focus('#tab-model');
    await page.keyboard.press('ArrowRight');
    check((await page.locator('#tab-result').getAttribute('aria-selected')) === 'true', 'ArrowRight did not select Result');
    check(await page.evaluate(() => document.activeElement.id) === 'tab-result', 'focus did not follow to the Result tab');
    await page.keyboard.press('End');
    check(await page.locator('#view-learn').isVisible(), 'End did not open Learn');
    await page.keyboard.press('ArrowRight');
    check(await page.locator('#view-start').isVisible(), 'ArrowRight from the last tab did not wrap to Start');
    await page.keyboard.press('ArrowRight');
    check(await page.locator('#view-model').isVisible(), 'ArrowRight from Start did not go to Model');
    await context.close();
  },

  async 'the content security policy is in force (inline script is blocked)'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    const result = await page.evaluate(() => new Promise((resolve) => {
      document.addEventListener('securitypolicyviolation', (e) => resolve({ blocked: e.violatedDirective }));
      const s = document.createElement('script');
      s.textContent = 'window.__inlineRan = true';
      document.head.append(s);
      // Only a fallback: the violation event fires as the script is inserted.
      setTimeout(() => resolve({ blocked: null }), 10_000);
    }));
    check(result.blocked === 'script-src-elem', `an injected inline script was not blocked (${JSON.stringify(result)})`);
    check(!(await page.evaluate(() => window.__inlineRan)), 'the injected inline script ran');
    await context.close();
  },

  async 'a coupled preset (dynamic inflow) in the page equals the CLI; the inflow choice is in the form and the link'({ browser, url }) {
    const expected = cliReport(['--preset', 'inflow-4-blade-mu0.3', '--method', 'dop853', '--tol', '1e-12']);
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=model&preset=inflow-4-blade-mu0.3&method=dop853&acc=tol&tol=1e-12' });
    check((await page.locator('#f-inflow').inputValue()) === '', 'the inflow select does not stand for the preset');
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), `the Result view did not compute: ${await page.locator('#result-error').textContent()}`);
    const got = await pageReport(page);
    check(got.n === 19 && got.config.inflow === 'dynamic', `n = ${got.n}, inflow = ${got.config.inflow}`);
    const largest = compareExponents(got.exponents, expected.exponents, EXPONENT_TOL, 'coupled rotor, page against CLI');
    console.log(`      ${got.exponents.length} exponents, largest |page - CLI| = ${largest.toExponential(2)}`);
    // The first exponent of the reference case mu0.3_n4 (tests/data/inflow_cases.json).
    check(Math.abs(got.exponents[0].re + 0.001531340673091) < 1e-9, `least damped ${got.exponents[0].re}`);
    await page.click('#tab-model');
    await page.selectOption('#f-inflow', 'quasi-steady');
    check(page.url().includes('inflow=quasi-steady'), `the link lacks the inflow choice: ${page.url()}`);
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), 'the quasi-steady rotor did not compute');
    const qs = await pageReport(page);
    check(qs.n === 16 && qs.config.inflow === 'quasi-steady', `quasi-steady: n = ${qs.n}, inflow = ${qs.config.inflow}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'paper-nearest (tol 1e-10) in the page equals the CLI to 1e-9'({ browser, url }) {
    const expected = cliReport(['--preset', 'paper-nearest', '--tol', '1e-10']);
    const { page, context, problems } = await openPage(browser, url);
    await page.selectOption('#f-preset', 'paper-nearest');
    await page.check('#f-acc-tol');
    await setField(page, '#f-tol', '1e-10');
    await page.click('#compute');
    const status = await resultDone(page);
    check(status.startsWith('Done'), `the Result view says "${status}": ${await page.locator('#result-error').textContent()}`);
    const got = await pageReport(page);
    const largest = compareExponents(got.exponents, expected.exponents, EXPONENT_TOL, 'page against CLI');
    console.log(`      ${got.exponents.length} exponents, largest |page - CLI| = ${largest.toExponential(2)}`);
    check(got.n === expected.n && got.ftm.length === expected.n ** 2, `n or the FTM size differ: page ${got.n}, CLI ${expected.n}`);
    const [gotShape, cliShape] = [JSON.stringify(shape(got)), JSON.stringify(shape(expected))];
    check(gotShape === cliShape, `the page's report differs in shape from the CLI's:\npage ${gotShape}\nCLI  ${cliShape}`);
    // The modes table shows the CLI's damping to its 10 figures.
    const cells = await page.locator('#modes tbody tr td:nth-child(3)').allTextContents();
    check(cells.length === expected.modes.length, `the modes table has ${cells.length} rows, the CLI ${expected.modes.length} modes`);
    cells.forEach((c, i) => {
      const d = Math.abs(Number(c) - expected.modes[i].damping);
      check(d <= 1e-9 * Math.max(1, Math.abs(expected.modes[i].damping)) + 1e-12, `mode ${i + 1}: the table shows ${c}, the CLI ${expected.modes[i].damping}`);
    });
    const circle = await page.locator('#view-result svg.plane circle').count();
    check(circle >= 1 + expected.multipliers.length, `the complex plane has ${circle} circles (unit circle + ${expected.multipliers.length} multipliers expected)`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'every Run button refuses refused entries, naming each by its label; a decimal comma is read'({ browser, url }) {
    // Opened on Model (a link to Sweep would run it), then to Sweep.
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&preset=hover' });
    await page.click('#tab-sweep');
    const notices = () => page.locator('#notices .notice').count();
    // Two bad entries of the one-parameter sweep: both marked, both named, nothing run.
    await setField(page, '#sw-s1n', '500');
    await setField(page, '#sw-s1b', 'abc');
    const msgOf = (sel) => page.locator(`${sel} ~ .field-error`).textContent();
    check(/^points: .*out of range/.test(await msgOf('#sw-s1n')), `points: "${await msgOf('#sw-s1n')}"`);
    check(/^to: "abc" is not a number/.test(await msgOf('#sw-s1b')), `to: "${await msgOf('#sw-s1b')}"`);
    const before = await notices();
    await page.click('#sweep-run');
    await page.waitForFunction((n) => document.querySelectorAll('#notices .notice').length > n, before, { timeout: 60_000 });
    const text = await page.locator('#notices .notice').last().textContent();
    check(/^Sweep not run: 2 fields/.test(text) && text.includes('points: ') && text.includes('to: "abc" is not a number'), `the sweep's refusal does not name both fields: "${text}"`);
    check((await page.locator('#sweep-out').textContent()) === '' && /^Not run yet/.test(await page.locator('#sweep-status').textContent()), 'the sweep ran with refused entries');
    // The map likewise.
    await setField(page, '#map-mxn', '300');
    const before2 = await notices();
    await page.click('#map-run');
    await page.waitForFunction((n) => document.querySelectorAll('#notices .notice').length > n, before2, { timeout: 60_000 });
    const text2 = await page.locator('#notices .notice').last().textContent();
    check(/^Map not run: a field/.test(text2) && text2.includes('x points: '), `the map's refusal does not name x points: "${text2}"`);
    check((await page.locator('#map-out').textContent()) === '', 'the map ran with a refused entry');
    // Model: a parameter's message uses its symbol and name; a decimal comma is a point.
    await page.click('#tab-model');
    const mu = page.locator('#f-p\\.mu');
    await setField(page, '#f-p\\.mu', '7');
    const muMsg = await page.locator('.param[data-param=mu] .field-error').textContent();
    check(/^μ \(mu\): 7 is out of range/.test(muMsg), `the parameter's message: "${muMsg}"`);
    await setField(page, '#f-p\\.mu', '0,3');
    check(await page.locator('.param[data-param=mu] .field-error').isHidden() && await mu.inputValue() === '0.3', `"0,3" is not read as 0.3: "${await mu.inputValue()}"`);
    const note = await page.locator('#preset-note').textContent();
    check(note.includes('Changed here from the preset: mu = 0.3 (preset 0)'), `the preset note does not say what differs: "${note}"`);
    // A shown share link follows later changes.
    await page.click('#view-model button:has-text("Copy link")');
    await setField(page, '#f-p\\.th0', '0.25');
    check((await page.locator('#share-link').inputValue()).includes('p.th0=0.25'), 'the shown share link is stale');
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), 'Compute did not run after the corrections');
    check((await pageReport(page)).config.params.mu === 0.3, 'the decimal comma did not give μ = 0.3');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'a single Compute runs ahead of a running map, not behind its queued points'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&preset=hover&method=rk4&acc=steps&steps=4000' });
    await page.click('#tab-sweep');
    // The largest map: thousands of points per worker on a 2-core machine, and still dozens
    // each on 64 workers, against one point's wait for a Compute in the priority lane.
    await setField(page, '#map-mxn', '61');
    await setField(page, '#map-myn', '61');
    await page.click('#map-run');
    await page.waitForFunction(() => /\d+ of 3721/.test(document.querySelector('#jobs .job')?.textContent ?? ''), null, { timeout: 60_000 });
    await page.click('#tab-model');
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), 'the Compute during the map failed');
    // Ordering, not time: the map's 1600 points are still being computed when the FTM is done.
    const mapStatus = await page.locator('#map-status').textContent();
    const left = await page.locator('#jobs .job').count();
    check(!/^3721 points in/.test(mapStatus) && left === 1, `the Compute waited for the map (map: "${mapStatus}", ${left} job rows)`);
    await page.locator('#jobs .job button:has-text("Cancel")').click();
    await page.waitForFunction(() => document.getElementById('map-status').textContent === 'Cancelled.', null, { timeout: 120_000 });
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'bad input: the field is named, in the form and from the library'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    await page.check('#f-acc-tol');
    await setField(page, '#f-tol', '-1');
    const msg = await page.locator('#f-tol ~ .field-error').textContent();
    check(/^Tolerance/.test(msg) && msg.includes('-1') && /range/.test(msg), `the form's message does not name the tolerance by its label, -1 and the range: "${msg}"`);
    await setField(page, '#f-tol', 'abc');
    const msg2 = await page.locator('#f-tol ~ .field-error').textContent();
    check(msg2.includes('abc') && /not a number/.test(msg2), `"abc" is not refused as a number: "${msg2}"`);
    await setField(page, '#f-tol', '1e-6');
    check(await page.locator('#f-tol ~ .field-error').isHidden(), 'the message stays after a good value');
    // A combination only the library checks: a tolerance for a fixed-step method.
    await page.selectOption('#f-method', 'rk4');
    await page.click('#compute');
    const status = await resultDone(page);
    check(status === 'Failed.', `rk4 with a tolerance ended with "${status}"`);
    const err = await page.locator('#result-error').textContent();
    check(/\btol\b/.test(err) && /rk4/.test(err), `the library's error does not name tol and rk4: "${err}"`);
    check(await page.locator('#result-body').isHidden(), 'results are shown for a refused request');
    await shot(page, 'error-tol');
    await context.close();
  },

  async 'a share link round-trips: opening it gives the same numbers'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    await page.selectOption('#f-preset', 'hover');
    await setField(page, '#f-p\\.mu', '0.15');
    await setField(page, '#f-p\\.th0', '0.25');
    await page.selectOption('#f-method', 'rk4');
    await page.selectOption('#f-scheme', 'n-pass');
    await page.check('#f-acc-steps');
    await setField(page, '#f-steps', '300');
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), 'the first computation failed');
    const first = await pageReport(page);
    check(first.config.method === 'rk4' && first.config.steps === 300 && first.config.params.mu === 0.15, `the run did not use the form: ${JSON.stringify(first.config)}`);
    await page.click('#view-result button:has-text("Copy link")');
    const link = await page.locator('#share-link').inputValue();
    check(link.startsWith(url) && /[#&]v=1(&|$)/.test(link), `the link "${link}" is not a versioned link of this page`);
    for (const part of ['view=result', 'preset=hover', 'p.mu=0.15', 'p.th0=0.25', 'method=rk4', 'scheme=n-pass', 'acc=steps', 'steps=300']) {
      check(link.includes(part), `the link "${link}" lacks ${part}`);
    }
    const second = await openPage(browser, link.slice(0, link.indexOf('#')), { hash: link.slice(link.indexOf('#')) });
    check((await resultDone(second.page)).startsWith('Done'), 'the link did not compute its result');
    const again = await pageReport(second.page);
    check(JSON.stringify(again.exponents) === JSON.stringify(first.exponents), `the link gives other exponents:\n${JSON.stringify(again.exponents)}\n${JSON.stringify(first.exponents)}`);
    check(JSON.stringify(again.ftm) === JSON.stringify(first.ftm), 'the link gives another FTM');
    check(await second.page.locator('#f-p\\.mu').inputValue() === '0.15', 'the form does not show the link\'s mu');
    check((await second.page.locator('.notice').count()) === 0, `a good link shows messages: ${await second.page.locator('#notices').textContent()}`);
    check(problems.length === 0 && second.problems.length === 0, [...problems, ...second.problems].join('\n'));
    await second.context.close();
    await context.close();
  },

  async 'the address bar is the state: a pasted link, Back and Forward show their view and numbers'({ browser, url }) {
    const first = '#v=1&view=result&preset=hover';
    const second = '#v=1&view=result&preset=paper-nearest&p.mu=0.15';
    // The numbers each link gives in a page opened with it.
    const numbers = async (hash) => {
      const fresh = await openPage(browser, url, { hash });
      check((await resultDone(fresh.page)).startsWith('Done'), `${hash} did not compute`);
      const ex = JSON.stringify((await pageReport(fresh.page)).exponents);
      await fresh.context.close();
      return ex;
    };
    const [exFirst, exSecond] = [await numbers(first), await numbers(second)];
    check(exFirst !== exSecond, 'the two links must give different numbers');
    const { page, context, problems } = await openPage(browser, url, { hash: first });
    const shows = async (view, ex, what) => {
      await page.waitForFunction(([v, w]) => {
        if (document.getElementById(`view-${v}`).hidden) return false;
        try {
          return /^Done/.test(document.getElementById('result-status').textContent)
            && JSON.stringify(JSON.parse(document.getElementById('raw-json').textContent).exponents) === w;
        } catch { return false; }
      }, [view, ex], { timeout: 180_000 }).catch(() => { throw new Failure(`${what}: the ${view} view with the link's numbers did not come (${page.url()})`); });
    };
    await shows('result', exFirst, 'the opened link');
    // A second link pasted into the same tab.
    await page.evaluate((h) => { location.hash = h; }, second);
    await shows('result', exSecond, 'the pasted link');
    check(await page.locator('#f-p\\.mu').inputValue() === '0.15' && await page.locator('#f-preset').inputValue() === 'paper-nearest', 'the form does not show the pasted link');
    // A view change is a history entry: Back returns to it, then to the first link.
    await page.click('#tab-model');
    check(!page.url().includes('view=result') && !(await page.locator('#view-model').isHidden()), `the tab did not switch: ${page.url()}`);
    await page.evaluate(() => history.back());
    await shows('result', exSecond, 'Back from the tab');
    await page.evaluate(() => history.back());
    await shows('result', exFirst, 'Back to the first link');
    check(await page.locator('#f-preset').inputValue() === 'hover', 'Back does not restore the form');
    await page.evaluate(() => history.forward());
    await shows('result', exSecond, 'Forward to the pasted link');
    await page.evaluate(() => history.forward());
    await page.waitForFunction(() => !document.getElementById('view-model').hidden, null, { timeout: 60_000 });
    check(await page.locator('#f-p\\.mu').inputValue() === '0.15', 'Forward to the Model view lost the state');
    check((await page.locator('.notice').count()) === 0, `good links show messages: ${await page.locator('#notices').textContent()}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'a tampered link field falls back to its default alone, with a message'({ browser, url }) {
    const hash = '#v=1&view=result&preset=hover&p.mu=7&p.th0=0.3&steps=12x&method=nosuch&acc=steps&evil=%3Cimg%20src%3Dx%3E';
    const { page, context, problems } = await openPage(browser, url, { hash });
    const text = await page.locator('#notices').textContent();
    check(/p\.mu/.test(text) && /7 is out of range/.test(text), `no message names p.mu = 7 out of range: "${text}"`);
    check(/steps/.test(text) && /12x/.test(text), `no message names steps = 12x: "${text}"`);
    check(/method/.test(text) && /nosuch/.test(text), `no message names method = nosuch: "${text}"`);
    check(/unknown field evil/.test(text), `the unknown field is not reported: "${text}"`);
    check(await page.locator('#notices img').count() === 0, 'markup from the link was rendered');
    check((await resultDone(page)).startsWith('Done'), 'the tampered link did not compute with its good fields');
    const r = await pageReport(page);
    check(r.config.preset === 'hover' && r.config.params.th0 === 0.3, `the good fields were not kept: ${JSON.stringify(r.config)}`);
    check(r.config.params.mu === 0, `mu did not fall back to the preset's value: ${r.config.params.mu}`);
    check(r.config.steps === 200 && r.config.method === 'dopri5', `steps/method did not fall back: ${JSON.stringify(r.config)}`);
    await shot(page, 'tampered-link');
    // An unknown version falls back entirely.
    const v2 = await openPage(browser, url, { hash: '#v=2&view=sweep&preset=hover' });
    const t2 = await v2.page.locator('#notices').textContent();
    check(/v=2/.test(t2) && /defaults/.test(t2), `version 2 is not refused: "${t2}"`);
    check(await v2.page.locator('#view-model').isVisible(), 'version 2 did not fall back to the default view');
    // An over-long link is refused as a whole.
    const v3 = await openPage(browser, url, { hash: `#v=1&preset=${'x'.repeat(5000)}` });
    check(/longer than/.test(await v3.page.locator('#notices').textContent()), 'an over-long link is not refused');
    check(problems.length === 0, problems.join('\n'));
    await v3.context.close();
    await v2.context.close();
    await context.close();
  },

  async 'a sweep shows progress with the time left, can be cancelled, and the pool recovers'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    // Slow points: five blades, N-pass, full, fixed RK4 steps.
    await page.selectOption('#f-preset', 'paper-5-blade');
    await page.selectOption('#f-method', 'rk4');
    await page.selectOption('#f-scheme', 'n-pass');
    await page.selectOption('#f-eval', 'full');
    await page.check('#f-acc-steps');
    await setField(page, '#f-steps', '4000');
    await page.click('#tab-sweep');
    await setField(page, '#sw-s1n', '40');
    await page.click('#sweep-run');
    const job = page.locator('#jobs .job');
    await job.waitFor({ state: 'visible', timeout: 60_000 });
    await page.waitForFunction(() => /\d+ of 40 .* about .* left/.test(document.querySelector('#jobs .job')?.textContent ?? ''), null, { timeout: 60_000 });
    const progress = await job.textContent();
    check(await job.locator('progress').count() === 1, 'no progress bar');
    // The page still answers while the workers compute (a bound that only catches a hang).
    await withTimeout(page.evaluate(() => 1 + 1), 30_000, 'the page answering during a sweep');
    await shot(page, 'sweep-progress');
    // Cancel is checked by its outcome, with no clock: the sweep ends "Cancelled."
    // instead of with its 40 points, the job's row goes, and the workers that were
    // computing its points are terminated (a wasm call cannot be interrupted otherwise).
    const closed = [];
    for (const w of page.workers()) w.on('close', () => closed.push(w.url()));
    const doneAtCancel = Number(/(\d+) of 40/.exec(await job.textContent())[1]);
    await job.locator('button:has-text("Cancel")').click();
    await page.waitForFunction(() => document.getElementById('sweep-status').textContent === 'Cancelled.', null, { timeout: 120_000 });
    await job.waitFor({ state: 'detached', timeout: 120_000 });
    for (let i = 0; i < 300 && closed.length === 0; i++) await new Promise((r) => setTimeout(r, 100));
    check(closed.length >= 1, 'no worker was terminated by Cancel');
    console.log(`      progress seen: "${progress.replace(/\s+/g, ' ').trim()}"; cancelled at ${doneAtCancel} of 40 points, ${closed.length} worker(s) terminated`);
    // Fresh workers compute the next sweep.
    await page.click('#tab-model');
    await page.selectOption('#f-preset', 'hover');
    await page.click('#tab-sweep');
    await setField(page, '#sw-s1n', '6');
    await page.click('#sweep-run');
    await page.waitForFunction(() => /^6 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 60_000 });
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'a sweep finds the lag boundary; CSV, JSON, PNG and SVG downloads parse'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=sweep&preset=hover&s1=th0&s1a=0&s1b=0.6&s1n=13' });
    await page.waitForFunction(() => /^13 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 120_000 });
    const boundary = await page.locator('#sweep-boundary').textContent();
    const m = /th0 ≈ ([0-9.]+) \(stable → unstable\)/.exec(boundary);
    check(m, `no stable → unstable boundary reported: "${boundary}"`);
    // The boundary lies between the CLI's last stable and first unstable grid points.
    const lagAt = (th0) => cliReport(['--preset', 'hover', '--th0', String(th0)]).modes.find((x) => x.dof === 'lag').damping;
    const b = Number(m[1]);
    const lo = Math.floor(b / 0.05) * 0.05;
    check(lagAt(Number(lo.toFixed(2))) < 0 && lagAt(Number((lo + 0.05).toFixed(2))) > 0, `the CLI does not put the boundary between ${lo} and ${lo + 0.05} (page: ${b})`);
    // The root loci: exponents per mode and multipliers against the unit circle, the lag mode's
    // crossing marked at the boundary the library found (its margin interpolated, not the
    // page's), and th0 written along the traces.
    for (const name of ['locus-exponents-th0', 'locus-multipliers-th0']) {
      const fig = page.locator(`#view-sweep figure[data-name="${name}"]`);
      const labels = await fig.locator('svg .locus-crossing-label').allTextContents();
      check(labels.length === (name.includes('multipliers') ? 2 : 1), `${name}: crossings ${labels}`);
      for (const l of labels) check(Math.abs(Number(/≈ ([0-9.]+)/.exec(l)[1]) - b) < 5e-4, `${name}: crossing at ${l}, the boundary at ${b}`);
      check(await fig.locator('svg .locus-value').count() >= 3, `${name}: no parameter values along the traces`);
      check(/lag at th0 ≈ 0\.3/.test(await fig.locator('.chart-summary').textContent()), `${name}: the summary does not say the crossing`);
    }
    const csv = await download(page, page.locator('#view-sweep .table-block[data-name="sweep-th0"] button:has-text("CSV")'));
    check(/^hover_sweep-th0_\d{4}-\d\d-\d\dT\d{6}\.csv$/.test(csv.name), `CSV file name ${csv.name}`);
    const { comments, rows } = csvParts(csv.bytes.toString('utf8'));
    check(rows.length === 14, `the CSV has ${rows.length} lines, 1 header + 13 expected`);
    // The CSV says where its numbers come from: version, link, preset, method, columns.
    const says = (re, what) => check(comments.some((l) => re.test(l)), `the CSV's comments lack ${what}:\n${comments.join('\n')}`);
    says(/^# floquet-lab \d+\.\d+\.\d+; table drawn \d{4}-/, 'the version');
    says(/^# link: http.*#v=1&.*preset=hover/, 'the share link');
    says(/^# preset: hover; blades: as the preset/, 'the preset');
    says(/^# parameters changed from the preset: none$/, 'the parameters');
    // The method, scheme, evaluation and tolerance the CLI uses by default for this case.
    const cfg = cliReport(['--preset', 'hover']).config;
    says(new RegExp(`^# method: ${cfg.method} \\(default\\); scheme: ${cfg.scheme} \\(default\\); evaluation: ${cfg.eval} \\(default\\); accuracy: tol = ${cfg.tol} \\(default\\)$`), 'the method');
    says(/^# column lag_damping: lag Re η \[per rad of ψ\]$/, 'the lag damping column and its unit');
    check(rows[0][0] === 'th0' && rows[0].includes('lag_damping'), `CSV header: ${rows[0]}`);
    const col = rows[0].indexOf('lag_damping');
    const th0s = rows.slice(1).map((r) => Number(r[0]));
    check(th0s[0] === 0 && th0s[12] === 0.6 && Math.abs(th0s[6] - 0.3) < 1e-15, `CSV th0 column: ${th0s}`);
    const cliLag = lagAt(0.3);
    const csvLag = Number(rows[7][col]);
    check(Math.abs(csvLag - cliLag) < 1e-7, `CSV lag damping at th0 = 0.3 is ${csvLag}, the CLI's ${cliLag}`);
    // Each point's margin carries the error estimate of its least damped mode, as the CLI's.
    const ecol = rows[0].indexOf('max_damping_error');
    const cliErr = cliReport(['--preset', 'hover', '--th0', '0.3']).modes.find((x) => x.dof === 'lag').error;
    const csvErr = Number(rows[7][ecol]);
    check(ecol > 0 && cliErr > 0 && Math.abs(csvErr - cliErr) <= 1e-6 * cliErr, `CSV max_damping_error at th0 = 0.3 is ${rows[7][ecol]}, the CLI's ${cliErr}`);
    const json = await download(page, page.locator('#view-sweep .table-block[data-name="sweep-th0"] button:has-text("JSON")'));
    const data = JSON.parse(json.bytes.toString('utf8'));
    check(Array.isArray(data.rows) && data.rows.length === 13 && data.rows[6].lag_damping === csvLag && data.rows[6].th0 === th0s[6], 'the JSON export does not match the CSV');
    check(data.boundaries.length === 1 && Math.abs(data.boundaries[0] - b) < 1e-4, `the JSON export's boundaries ${data.boundaries} differ from the page's ${b}`);
    check(data.meta.preset === 'hover' && /preset=hover/.test(data.meta.link) && data.meta.method === `${cfg.method} (default)`
      && data.meta.columns.find((c) => c.key === 'lag_damping')?.unit === 'per rad of ψ', `the JSON export's meta: ${JSON.stringify(data.meta)}`);
    const png = await download(page, page.locator('#view-sweep figure.chart[data-name="sweep-th0-lag-damping"] button:has-text("PNG")'));
    const info = pngInfo(png.bytes);
    const canvas = await page.locator('#view-sweep figure.chart[data-name="sweep-th0-lag-damping"] canvas').evaluate((c) => ({ w: c.width, h: c.height }));
    check(info.width === canvas.w && info.height > canvas.h, `PNG ${info.width}×${info.height} against the chart canvas ${canvas.w}×${canvas.h}`);
    const svgFile = await download(page, page.locator('#view-sweep figure.chart[data-name="sweep-th0-lag-damping"] button:has-text("SVG")'));
    const svgText = svgFile.bytes.toString('utf8');
    check(/<svg[^>]*xmlns="http:\/\/www.w3.org\/2000\/svg"/.test(svgText) && (svgText.match(/<polyline/g) ?? []).length === 1 && /lag mode/.test(svgText), "the chart SVG lacks the lag curve");
    // The boundary's label beside its dashed line, not over it.
    const marker = /<line x1="([\d.]+)"[^>]*stroke-dasharray="6 4"[^>]*>/.exec(svgText);
    const mlabel = /<text x="([\d.]+)" y="[\d.]+" fill="#a4262c" font-size="13">([^<]+)<\/text>/.exec(svgText);
    check(marker && mlabel && (Number(mlabel[1]) >= Number(marker[1]) + 3 || Number(mlabel[1]) + 7.5 * mlabel[2].length <= Number(marker[1]) - 3),
      `the boundary label is not beside its line: ${marker?.[0]} ${mlabel?.[0]}`);
    // The parameter line, wrapped to the figure's width, read as one line.
    const paramLine = [...svgText.matchAll(/class="parameter-line"[^>]*>([^<]*)</g)].map((x) => x[1]).join(' ');
    check(paramLine.startsWith(`preset hover · method ${cfg.method} · scheme ${cfg.scheme} · tol = ${cfg.tol} · floquet-lab `) && svgText.includes('lag mode: damping Re η against th0'), `the chart SVG lacks its title or its parameter line: "${paramLine}"`);
    // The map and the complex plane are our own SVG: PNG from the SVG at twice its size.
    await setField(page, '#map-mxn', '5');
    await setField(page, '#map-myn', '4');
    await page.click('#map-run');
    await page.waitForFunction(() => /^20 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 120_000 });
    const mapPng = pngInfo((await download(page, page.locator('#view-sweep figure[data-name="stability-map"] button:has-text("PNG")'))).bytes);
    // Twice the 640×484 map, with its parameter line (one or more 16 px lines) below.
    check(mapPng.width === 1280 && mapPng.height >= 2 * (484 + 24), `map PNG is ${mapPng.width}×${mapPng.height}, 1280 wide and at least ${2 * (484 + 24)} high expected`);
    // No two of the map's labels overlap (the colour bar's words and values included).
    const overlapsIn = (locator) => locator.evaluate((root) => {
      // Boxes on screen, rotations included.
      const boxes = [...root.querySelectorAll('text')].map((t) => ({ t: t.textContent, b: t.getBoundingClientRect() })).filter((x) => x.b.width > 0);
      const out = [];
      boxes.forEach((p, i) => boxes.slice(i + 1).forEach((q) => {
        if (p.b.x < q.b.x + q.b.width && q.b.x < p.b.x + p.b.width && p.b.y < q.b.y + q.b.height && q.b.y < p.b.y + p.b.height) out.push(`"${p.t}" and "${q.t}"`);
      }));
      return out;
    });
    const overlaps = await overlapsIn(page.locator('#view-sweep figure[data-name="stability-map"] svg').first());
    check(overlaps.length === 0, `the map's labels overlap: ${overlaps.join('; ')}`);
    check(await page.locator('#view-sweep details.map-points').evaluate((d) => !d.open && d.querySelector('#map-table tbody').rows.length === 20), 'the map\'s points table is not collapsed with its 20 rows');
    await page.click('#tab-result');
    await resultDone(page);
    const modesCsv = csvParts((await download(page, page.locator('#view-result .table-block[data-name="modes"] button:has-text("CSV")'))).bytes.toString('utf8')).rows;
    const rep = await pageReport(page);
    check(modesCsv.length === 1 + rep.modes.length, `modes CSV has ${modesCsv.length} lines`);
    check(Number(modesCsv[1][modesCsv[0].indexOf('damping')]) === rep.modes[0].damping, 'the modes CSV does not carry the damping at full precision');
    const planeOverlaps = await overlapsIn(page.locator('#view-result figure[data-name="multipliers"] svg').first());
    check(planeOverlaps.length === 0, `the complex plane's labels overlap: ${planeOverlaps.join('; ')}`);
    const planePng = pngInfo((await download(page, page.locator('#view-result figure[data-name="multipliers"] button:has-text("PNG")'))).bytes);
    // Twice the 380×420 plane, with its parameter line below.
    check(planePng.width === 760 && planePng.height >= 2 * (420 + 24), `complex-plane PNG is ${planePng.width}×${planePng.height}, 760 wide and at least ${2 * (420 + 24)} high expected`);
    // A parameter changed from the preset, and the method, are in the Result's exports.
    await page.click('#tab-model');
    await setField(page, '#f-p\\.mu', '0.2');
    await page.selectOption('#f-method', 'rk4');
    await page.check('#f-acc-steps');
    await setField(page, '#f-steps', '300');
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), 'the changed rotor did not compute');
    const changed = csvParts((await download(page, page.locator('#view-result .table-block[data-name="modes"] button:has-text("CSV")'))).bytes.toString('utf8')).comments;
    check(changed.includes('# parameters changed from the preset: mu = 0.2 (preset 0)') && changed.includes(`# method: rk4; scheme: ${cfg.scheme} (default); evaluation: ${cfg.eval} (default); accuracy: steps = 300`),
      `the modes CSV does not state the change and the method:\n${changed.join('\n')}`);
    const changedJson = JSON.parse((await download(page, page.locator('#view-result .table-block[data-name="modes"] button:has-text("JSON")'))).bytes.toString('utf8'));
    check(changedJson.meta.parameters_changed.mu?.value === 0.2 && changedJson.meta.accuracy === 'steps = 300' && /p\.mu=0\.2/.test(changedJson.meta.link),
      `the modes JSON's meta: ${JSON.stringify(changedJson.meta)}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'Compare: work-precision and calibrated runs from the study module'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=compare&cm=dopri5,hamming,rk4&digits=4' });
    await page.waitForFunction(() => /calibrations in/.test(document.getElementById('compare-status').textContent), null, { timeout: 240_000 });
    const status = await page.locator('#compare-status').textContent();
    check(/Reference dop853/.test(status) && !/failed/.test(status), `Compare status: "${status}"`);
    check(await page.locator('#view-compare figure.chart').count() === 2, 'the Compare view does not draw its two charts');
    // The relative damping error of dopri5 falls by orders of magnitude from tol 1e-2 to 1e-12.
    const cells = await page.locator('#compare-table tbody tr:has(td:text-is("dopri5")) td:nth-child(7)').allTextContents();
    const errs = cells.map(Number).filter((x) => x > 0);
    check(errs.length >= 8 && errs[errs.length - 1] < errs[0] * 1e-5, `dopri5's errors do not fall: ${cells}`);
    // Every calibrated run reaches the 4 figures asked for.
    const cal = await page.locator('#calibrated-table tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
    check(cal.length === 3, `the calibrated table has ${cal.length} rows`);
    for (const row of cal) check(Number(row[3]) >= 4, `a calibrated run has ${row[3]} figures: ${row}`);
    // The calibration equals the CLI's.
    const cli = JSON.parse(execFileSync(CLI, ['study', 'calibrate', '--preset', 'paper-nearest', '--method', 'hamming', '--figures', '4', '--json'], { encoding: 'utf8', timeout: 240_000 }));
    const ham = cal.find((r) => r[0] === 'hamming');
    const cliSetting = cli.setting.tol !== undefined ? `tol ${cli.setting.tol.toExponential(2)}` : `${cli.setting.steps} steps`;
    check(ham && ham[2] === cliSetting, `hamming calibrated to "${ham?.[2]}" in the page, "${cliSetting}" by the CLI`);
    // Each chart says what to notice, the paper's finding and ours; RK4 shows order 4.
    const captions = await page.locator('#view-compare figure.chart .caption').allTextContents();
    check(captions.length === 2, `${captions.length} Compare captions`);
    for (const c of captions) check(/^What to notice: /.test(c) && /The paper[^.]*Hamming/.test(c) && /Ours, calibrated to 4 figures[^:]*: fastest \w+ at [\d.]+ (µs|ms)/.test(c) && !/\.\./.test(c), `a Compare caption: "${c}"`);
    check(!/slope/.test(captions[1]), `the time chart's caption gives slopes: "${captions[1]}"`);
    // RK4's slope in the caption is the least-squares slope of the CLI's own runs (errors in
    // 1e-11 to 1e-1 against A evaluations), and an order near RK4's 4 (its damping error
    // falls a little faster on this rotor: about 5).
    const wp = JSON.parse(execFileSync(CLI, ['study', 'work-precision', '--preset', 'paper-nearest', '--methods', 'rk4', '--json'], { encoding: 'utf8', timeout: 240_000 }));
    const pts = wp.series[0].points.filter((q) => q.max_damping_rel_error >= 1e-11 && q.max_damping_rel_error <= 1e-1)
      .map((q) => [Math.log10(q.a_evaluations), Math.log10(q.max_damping_rel_error)]);
    const [mx, my] = [0, 1].map((k) => pts.reduce((a, q) => a + q[k], 0) / pts.length);
    const slope = pts.reduce((a, q) => a + (q[0] - mx) * (q[1] - my), 0) / pts.reduce((a, q) => a + (q[0] - mx) ** 2, 0);
    const p4 = /rk4 ([\d.]+)/.exec(captions[0]);
    check(p4 && Math.abs(Number(p4[1]) + slope) < 0.06 && Number(p4[1]) > 3.5 && Number(p4[1]) < 6, `RK4's slope in the caption ${p4?.[1]}, from the CLI's runs ${-slope}`);
    // Every decade labelled on both log axes; the three series differ in point shape too.
    for (const fig of await page.locator('#view-compare figure.chart').all()) {
      check(await checkDecades(fig, 'y', 'Compare') >= 5, 'Compare: the error axis spans fewer than 5 decades');
      await checkDecades(fig, 'x', 'Compare');
      const shapes = await legendShapes(fig);
      check(shapes.length === 3 && new Set(shapes).size === 3, `Compare legend shapes: ${shapes}`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'Paper: Tables 2 to 5 and Figures 1 to 4 computed, the paper beside, the fit labelled'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=paper' });
    await page.waitForFunction(() => /^Computed in/.test(document.getElementById('paper-status').textContent), null, { timeout: 300_000 });
    const status = await page.locator('#paper-status').textContent();
    check(!/failed/.test(status), `Paper status: "${status}"`);
    const known = await page.locator('#paper-known').textContent();
    check(/No round parameter set reproduces Table 2/.test(known) && /is a fit/.test(known) && /Peters/.test(known) && /trim/.test(known), 'the note on what is known of the paper is missing');
    const rows = await page.locator('#table2-data tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
    const methods = await page.locator('#f-method option').count() - 1;
    check(rows.filter((r) => r[0] === 'paper').length === 7, 'Table 2 lacks the paper\'s seven rows');
    check(rows.filter((r) => r[0] === 'ours').length === methods + 1, `Table 2 has ${rows.filter((r) => r[0] === 'ours').length} rows of ours for ${methods} methods and the reference`);
    for (const r of rows.filter((x) => x[0] === 'ours' && !/reference/.test(x[1]))) check(Number(r[7]) >= 3, `${r[1]} reaches ${r[7]} figures, not 3`);
    // Each of the paper's rows is followed by ours for the same method (column "ours").
    const oursCol = (await page.locator('#table2-data thead th').allTextContents()).findIndex((t) => /^our method/.test(t));
    rows.forEach((r, i) => {
      if (r[0] === 'paper' && r[oursCol] && r[oursCol] !== '—') check(rows[i + 1]?.[0] === 'ours' && rows[i + 1][oursCol] === r[oursCol], `the paper's ${r[1]} is not followed by our ${r[oursCol]}`);
    });
    for (const id of ['table3-data', 'table4-data', 'table5-data']) {
      check(await page.locator(`#${id} tbody tr`).count() === 4, `${id} does not have the 4 blade counts`);
    }
    check(await page.locator('#figures figure.chart').count() === 4, 'Figures 1 to 4 are not all drawn');
    // Each figure says what to notice, with the paper's numbers beside ours.
    for (const c of await page.locator('#figures figure.chart .caption').allTextContents()) {
      check(/^What to notice: /.test(c) && /The paper[^.]*\d/.test(c) && /Ours[^.]*\d/.test(c) && !/not computed/.test(c), `a figure caption lacks its finding or numbers: "${c}"`);
    }
    check(await page.locator('#figures figure.chart .caption').count() === 4, 'not every figure has a caption');
    // Figures 1 and 3 have log time axes: every decade labelled; eight series, eight shapes.
    for (const n of [1, 3]) {
      const fig = page.locator(`#figures figure.chart[data-name="figure${n}"]`);
      await checkDecades(fig, 'y', `Fig. ${n}`);
      const shapes = await legendShapes(fig);
      check(shapes.length === 8 && new Set(shapes).size === 8, `Fig. ${n} legend shapes: ${shapes}`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'Result: calibrate to r digits, then compute at that setting'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    await page.check('#f-acc-digits');
    await setField(page, '#f-digits', '5');
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), `calibration ended with "${await page.locator('#result-status').textContent()}": ${await page.locator('#result-error').textContent()}`);
    const note = await page.locator('#result-calibration').textContent();
    const m = /^Calibrated: tol ([0-9.e+-]+) /.exec(note);
    check(m && /gives 5 significant figures/.test(note), `no calibration note: "${note}"`);
    const rep = await pageReport(page);
    check(rep.config.tol === Number(m[1]) || Math.abs(rep.config.tol / Number(m[1]) - 1) < 0.01, `the run used tol ${rep.config.tol}, the calibration ${m[1]}`);
    check(page.url().includes('acc=digits') && page.url().includes('digits=5'), `the link does not carry the calibration: ${page.url()}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'Learn: equations render and guided examples set a case and compute it'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=learn' });
    const maths = await page.locator('#view-learn math').count();
    check(maths >= 6, `the Learn view has ${maths} equations`);
    const h = await page.locator('#view-learn math').first().evaluate((m) => m.getBoundingClientRect().height);
    check(h > 10, `MathML is not laid out (height ${h})`);
    await page.click('#example-hover');
    check((await resultDone(page)).startsWith('Done'), 'the hover example did not compute');
    check((await pageReport(page)).config.preset === 'hover', 'the hover example did not set the preset');
    await page.click('#tab-learn');
    await page.click('#example-calibrate');
    check((await resultDone(page)).startsWith('Done'), 'the calibration example did not compute');
    check(/gives 3 significant figures/.test(await page.locator('#result-calibration').textContent()), 'the calibration example shows no calibration');
    check((await pageReport(page)).config.method === 'hamming', 'the calibration example did not run Hamming');
    await page.click('#tab-learn');
    await page.click('#example-lag-boundary');
    await page.waitForFunction(() => /^25 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 120_000 });
    check(/th0 ≈ 0\.3\d+ \(stable → unstable\)/.test(await page.locator('#sweep-boundary').textContent()), `the lag-boundary example: "${await page.locator('#sweep-boundary').textContent()}"`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'a Learn example starts from its own state: the lag-boundary sweep after a map run has the link of the example opened first'({ browser, url }) {
    // A map run (sv=map) with a method of its own: the example sets neither.
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=sweep&preset=hover&method=rk4&sv=map&mxn=2&myn=2' });
    await page.waitForFunction(() => /^4 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 120_000 });
    await page.click('#tab-learn');
    await page.click('#example-lag-boundary');
    const lineRun = (p) => p.waitForFunction(() => /^25 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 120_000 })
      .then(() => true, () => false);
    check(await lineRun(page), `the example after a map run did not run its sweep: "${await page.locator('#sweep-status').textContent()}", link ${page.url()}`);
    const after = { hash: new URL(page.url()).hash, boundary: await page.locator('#sweep-boundary').textContent() };
    const fresh = await openPage(browser, url, { hash: '#v=1&view=learn' });
    await fresh.page.click('#example-lag-boundary');
    check(await lineRun(fresh.page), 'the example opened first did not run its sweep');
    const first = { hash: new URL(fresh.page.url()).hash, boundary: await fresh.page.locator('#sweep-boundary').textContent() };
    check(after.hash === first.hash, `the example's link depends on what was open before: after a map run "${after.hash}", opened first "${first.hash}"`);
    check(!/sv=map|method=/.test(first.hash) && /s1n=25/.test(first.hash), `the example's link: ${first.hash}`);
    check(after.boundary === first.boundary && /th0 ≈ 0\.3/.test(first.boundary), `the boundary after a map run "${after.boundary}", opened first "${first.boundary}"`);
    check(problems.length === 0 && fresh.problems.length === 0, [...problems, ...fresh.problems].join('\n'));
    await fresh.context.close();
    await context.close();
  },

  async 'layout: the frequency-locking equation fits its column and the box of a shows its whole value, wide and on a phone'({ browser, url }) {
    for (const viewport of [{ width: 1280, height: 800 }, { width: 390, height: 844 }]) {
      const size = `${viewport.width}×${viewport.height}`;
      const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=learn', viewport });
      // Each part of the equation inside the column, and the column itself not scrolling.
      const eq = await page.locator('#lock-equation').evaluate((e) => {
        const box = e.getBoundingClientRect();
        const col = e.parentElement;
        return { sw: col.scrollWidth, cw: col.clientWidth, parts: e.children.length,
          out: [...e.querySelectorAll('math')].map((m) => m.firstElementChild.getBoundingClientRect()).filter((r) => r.right > box.right + 0.5 || r.left < box.left - 0.5).length };
      });
      check(eq.parts > 1 && eq.out === 0 && eq.sw <= eq.cw, `${size}: the locking equation overflows its column: ${JSON.stringify(eq)}`);
      await page.click('#tab-model');
      const a = await page.locator('#f-p\\.a').evaluate((i) => ({ v: i.value, sw: i.scrollWidth, cw: i.clientWidth }));
      check(a.v === String(2 * Math.PI) && a.sw <= a.cw, `${size}: the box of a shows ${a.cw} of the ${a.sw} px of "${a.v}"`);
      const note = await page.locator('#view-model .note', { hasText: 'non-dimensional' }).textContent();
      check(!/radius R\b/.test(note) && /R is the elastic coupling/.test(note), `the units note: "${note}"`);
      check(problems.length === 0, problems.join('\n'));
      await context.close();
    }
  },

  async 'URL codec: random valid states round-trip, random garbage decodes to valid values'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    // The catalogue as the page has it, then the codec itself (www/js/state.js) in Node.
    const cat = await page.evaluate(async () => {
      const w = new Worker('js/worker.js', { type: 'module' });
      return new Promise((resolve) => { w.onmessage = (e) => { if (e.data.type === 'ready') { w.terminate(); resolve(e.data.catalogue); } }; });
    });
    await context.close();
    const codec = await import(pathToFileURL(path.join(WWW, 'js', 'state.js')).href);
    const fields = codec.schema(cat);
    let seed = 12345;
    const rand = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
    const pick = (a) => a[Math.floor(rand() * a.length)];
    const valid = (f, state) => {
      if (f.kind === 'enum') return pick(f.values);
      if (f.kind === 'list') return f.values.filter(() => rand() < 0.5);
      if (f.kind === 'nums') return Array.from({ length: Math.floor(rand() * 6) }, () => (rand() - 0.5) * 10 ** Math.floor(rand() * 7 - 3));
      const b = f.bounds ? f.bounds(state) : f;
      const v = b.min + rand() * (b.max - b.min);
      return f.kind === 'int' ? Math.round(v) : v;
    };
    for (let n = 0; n < 2000; n++) {
      const state = {};
      for (const f of fields) state[f.key] = rand() < 0.3 ? f.fallback(state) : valid(f, state);
      const { state: back, messages } = codec.decode(fields, codec.encode(fields, state));
      check(messages.length === 0, `a valid state gives messages: ${messages.join('; ')}`);
      for (const f of fields) {
        check(JSON.stringify(back[f.key]) === JSON.stringify(state[f.key]), `${f.key}: ${JSON.stringify(state[f.key])} came back as ${JSON.stringify(back[f.key])}`);
      }
    }
    const junk = ['', 'v=1', '=', '&&&', 'v=1&p.mu=1e999', 'v=1&p.mu=0x10', 'v=1&p.mu=%ZZ', 'v=1&blades=2.5', 'v=1&blades=-0', 'v=1&cm=rk4,rk4', 'v=1&view=__proto__', 'v=1&__proto__=1', 'v=1&constructor=x', 'v=1&p.mu=NaN', 'v=1&p.mu=Infinity', 'v=1&p.mu= 0.1', 'v=1&tol=1e-300'];
    for (let n = 0; n < 3000; n++) {
      const keys = [...fields.map((f) => f.key), 'v', 'x', '__proto__'];
      const chars = 'v=1&.,-+e0123456789abcxyz%_';
      const parts = Array.from({ length: Math.floor(rand() * 6) }, () => `${pick(keys)}=${Array.from({ length: Math.floor(rand() * 8) }, () => pick([...chars])).join('')}`);
      junk.push(`v=1&${parts.join('&')}`);
    }
    for (const text of junk) {
      const { state } = codec.decode(fields, `#${text}`);
      for (const f of fields) {
        const v = state[f.key];
        if (v === null) continue;
        let ok = true;
        try { codec.parseField(f, Array.isArray(v) ? v.join(',') : String(v), state); } catch { ok = false; }
        check(ok, `"${text}" decoded ${f.key} to the invalid ${JSON.stringify(v)}`);
      }
      check(!Object.prototype.hasOwnProperty.call(Object.prototype, 'polluted'), 'the prototype was polluted');
    }
    console.log(`      2000 random states round-tripped; ${junk.length} malformed links decoded to valid values`);
  },

  async 'a screenshot of every view at 1366×768'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    await shot(page, 'model');
    await page.click('#tab-result');
    await resultDone(page);
    await shot(page, 'result');
    await page.click('#tab-paper');
    await page.click('#paper-run');
    await page.waitForFunction(() => /^Computed in/.test(document.getElementById('paper-status').textContent), null, { timeout: 300_000 });
    await shot(page, 'paper');
    await page.locator('#table3-data').scrollIntoViewIfNeeded();
    await shot(page, 'paper-tables');
    await page.locator('#figures').scrollIntoViewIfNeeded();
    await shot(page, 'paper-figures');
    await page.click('#tab-compare');
    await page.click('#compare-run');
    await page.waitForFunction(() => /calibrations in/.test(document.getElementById('compare-status').textContent), null, { timeout: 240_000 });
    await shot(page, 'compare');
    await page.locator('#calibrated').scrollIntoViewIfNeeded();
    await shot(page, 'compare-calibrated');
    await page.click('#tab-sweep');
    await page.click('#sweep-run');
    await page.click('#map-run');
    await page.waitForFunction(() => /points in/.test(document.getElementById('sweep-status').textContent) && /points in/.test(document.getElementById('map-status').textContent), null, { timeout: 180_000 });
    await shot(page, 'sweep');
    await page.locator('#map-out figure').scrollIntoViewIfNeeded();
    await shot(page, 'sweep-map');
    await page.click('#tab-learn');
    await shot(page, 'learn');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'accessibility: axe finds no serious or critical violation in any view, with results shown'({ browser, url }) {
    const axePath = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
    const waitStatus = (id, re, timeout) => (page) => page.waitForFunction(([i, r]) => new RegExp(r).test(document.getElementById(i).textContent), [id, re], { timeout });
    const sweepAndMap = async (page) => {
      await waitStatus('sweep-status', '^5 points in', 120_000)(page);
      await setField(page, '#map-mxn', '4');
      await setField(page, '#map-myn', '3');
      await page.click('#map-run');
      await waitStatus('map-status', '^12 points in', 120_000)(page);
    };
    // Each view as a share link opens it, with its numbers computed where it computes.
    const views = [
      ['start', '', async () => {}],
      ['model', '#v=1&view=model', async () => {}],
      ['result', '#v=1&view=result&preset=hover', resultDone],
      ['paper', '#v=1&view=paper', waitStatus('paper-status', '^Computed in', 300_000)],
      ['compare', '#v=1&view=compare&cm=dopri5,hamming,rk4&digits=3', waitStatus('compare-status', 'calibrations in', 240_000)],
      ['sweep', '#v=1&view=sweep&preset=hover&s1=th0&s1a=0&s1b=0.6&s1n=5', sweepAndMap],
      ['hub', '#v=1&view=hub&hp=coleman-4-deutsch&hmap=on&hgn=4', waitStatus('hubmap-status', '^4 × 4 points', 120_000)],
      ['learn', '#v=1&view=learn', async () => {}],
    ];
    const found = [];
    for (const [v, hash, ready] of views) {
      const { page, context, problems } = await openPage(browser, url, { hash });
      await ready(page);
      // The page's CSP refuses inline script (addScriptTag's `path`), so axe is served as a
      // same-origin file: the audit runs under the policy the page ships with.
      await page.route(`${url}axe.min.js`, (route) => route.fulfill({ path: axePath, contentType: 'text/javascript' }));
      await page.addScriptTag({ url: `${url}axe.min.js` });
      // At the desktop size, then as a tablet and a phone see it (tables and figures scroll
      // in their own boxes there).
      for (const width of [null, 768, 390]) {
        if (width) {
          await page.setViewportSize({ width, height: 900 });
          await page.waitForFunction((w) => window.innerWidth === w, width, { timeout: 60_000 });
        }
        // The figures redrawn for the new width (debounced), so that axe audits what is shown.
        await figuresFitted(page);
        const tag = width ? `${v} at ${width} px` : v;
        // The whole document, so that the header and the tab bar are checked too (axe skips
        // the hidden panels).
        const violations = await page.evaluate(async () => {
          // The figures' data tables are built when opened: open them, so that axe sees them too.
          for (const d of document.querySelectorAll('details.chart-data')) d.open = true;
          await new Promise((done) => setTimeout(done, 100));
          const r = await window.axe.run(document, { resultTypes: ['violations'] });
          return r.violations.map((x) => ({ id: x.id, impact: x.impact, help: x.help, count: x.nodes.length, targets: x.nodes.slice(0, 3).map((n) => n.target.join(' ')) }));
        });
        for (const x of violations) {
          const line = `${tag}: ${x.id} (${x.impact}, ${x.count}×): ${x.help}; e.g. ${x.targets.join(' | ')}`;
          if (x.impact === 'serious' || x.impact === 'critical') found.push(line);
          else console.log(`      axe, not failing: ${line}`);
        }
        // What axe does not check: a scrolling table container must be reachable from the
        // keyboard and named, and every chart needs its words and its numbers as text.
        const gaps = await page.evaluate((id) => {
          const view = document.getElementById(id);
          const out = [];
          const scrollers = new Set([...view.querySelectorAll('table')].map((t) => {
            for (let n = t.parentElement; n && n !== view; n = n.parentElement) if (/auto|scroll/.test(getComputedStyle(n).overflowX + getComputedStyle(n).overflowY)) return n;
            return null;
          }).filter(Boolean));
          for (const s of scrollers) {
            const name = s.getAttribute('aria-label') || (s.getAttribute('aria-labelledby') ?? '').split(' ').map((i) => document.getElementById(i)?.textContent ?? '').join('').trim();
            if (s.tabIndex !== 0 || !name) out.push(`a scrolling table container (${s.querySelector('table').id || 'table'}) has tabindex ${s.getAttribute('tabindex')} and name "${name}"`);
          }
          for (const f of view.querySelectorAll('figure')) {
            const described = (f.getAttribute('aria-describedby') ?? '').split(' ').some((i) => document.getElementById(i)?.textContent.trim());
            if (!described) out.push(`figure ${f.dataset.name} has no summary (aria-describedby)`);
            const details = f.getAttribute('aria-details') && document.getElementById(f.getAttribute('aria-details'));
            if (!f.querySelector('details table tbody tr') && !details?.querySelector('tbody tr')) out.push(`figure ${f.dataset.name} has no table of its data`);
          }
          return out;
        }, `view-${v}`);
        for (const g of gaps) found.push(`${tag}: ${g}`);
      }
      if (v === 'model') {
        // Enter on Compute: focus goes to the Result view, not back to <body>.
        await page.focus('#compute');
        await page.keyboard.press('Enter');
        check((await resultDone(page)).startsWith('Done'), 'Enter on Compute did not compute');
        const focus = await page.evaluate(() => ({ tag: document.activeElement.tagName, inResult: Boolean(document.activeElement.closest('#view-result')), id: document.activeElement.id }));
        if (focus.tag === 'BODY' || !focus.inResult) found.push(`model: after Enter on Compute focus is on ${focus.tag}#${focus.id}, not in the Result view`);
      }
      await shot(page, `a11y-${v}`);
      check(problems.length === 0, `${v}: ${problems.join('\n')}`);
      await context.close();
    }
    check(found.length === 0, `${found.length} accessibility problems:\n${found.join('\n')}`);
  },

  async 'phones and tablets: no sideways page scroll at 390, 768 and 1366 px, chart labels at least 11 px'({ browser, url }) {
    const sizes = [[390, 844], [768, 1024], [1366, 768]];
    const statusIs = (id, re) => page => page.waitForFunction(([i, r]) => new RegExp(r).test(document.getElementById(i).textContent), [id, re.source], { timeout: 300_000 });
    // Each view opened by its link, with its results shown where it computes.
    const views = {
      start: [''],
      model: ['#v=1&view=model'],
      result: ['#v=1&view=result&preset=hover', async (page) => check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute')],
      paper: ['#v=1&view=paper', statusIs('paper-status', /^Computed in/)],
      compare: ['#v=1&view=compare&cm=dopri5,hamming,rk4&digits=4', statusIs('compare-status', /calibrations in/)],
      sweep: ['#v=1&view=sweep&preset=hover&s1=th0&s1a=0&s1b=0.6&s1n=5&mxn=5&myn=4', async (page) => {
        await statusIs('sweep-status', /^5 points in/)(page);
        await page.click('#map-run');
        await statusIs('map-status', /^20 points in/)(page);
      }],
      hub: ['#v=1&view=hub&hp=coleman-4-deutsch&hmap=on&hgn=4', statusIs('hubmap-status', /^4 × 4 points/)],
      learn: ['#v=1&view=learn'],
    };
    const report = [];
    for (const [view, [hash, computed]] of Object.entries(views)) {
      // Opened on a phone, then the window widened: the figures must follow it.
      const { page, context, problems } = await openPage(browser, url, { hash, viewport: { width: sizes[0][0], height: sizes[0][1] } });
      await computed?.(page);
      // Content-visibility (the Result's off-screen blocks) contains their paint, which would
      // hide an overflow from this test: every block is laid out and painted here.
      await page.evaluate(() => { for (const e of document.querySelectorAll('body *')) if (getComputedStyle(e).contentVisibility !== 'visible') e.style.contentVisibility = 'visible'; });
      const drawn = [];
      for (const [w, h] of sizes) {
        await page.setViewportSize({ width: w, height: h });
        await figuresFitted(page);
        const m = await page.evaluate(() => {
          const iw = window.innerWidth;
          const clipped = (e) => { for (let a = e.parentElement; a; a = a.parentElement) if (a !== document.body && a !== document.documentElement && getComputedStyle(a).overflowX !== 'visible') return true; return false; };
          const name = (e) => `${e.tagName.toLowerCase()}${e.id ? `#${e.id}` : ''}${e.classList.length ? `.${[...e.classList].join('.')}` : ''}`;
          let widest = null;
          for (const e of document.querySelectorAll('body *')) {
            const r = e.getBoundingClientRect();
            if (r.right > iw + 0.5 && !clipped(e) && (!widest || r.right > widest.right)) widest = { what: name(e), right: Math.round(r.right) };
          }
          // Text sizes as drawn on screen: the size a figure draws with times its scale.
          const fonts = [];
          for (const f of document.querySelectorAll('figure.chart')) {
            if (f.clientWidth === 0) continue;
            const c = f.querySelector('canvas');
            const scale = c.getBoundingClientRect().width / (c.width / devicePixelRatio);
            fonts.push({ what: `chart ${f.dataset.name}`, px: Number(f.dataset.minFont) * scale });
            fonts.push({ what: `legend of ${f.dataset.name}`, px: parseFloat(getComputedStyle(f.querySelector('.u-legend')).fontSize) });
          }
          for (const s of document.querySelectorAll('svg[data-min-font]')) {
            if (s.clientWidth === 0) continue;
            fonts.push({ what: `figure ${s.getAttribute('class')}`, px: Number(s.dataset.minFont) * (s.getBoundingClientRect().width / s.viewBox.baseVal.width) });
          }
          const first = document.querySelector('.view:not([hidden]) :is(.figure-scroll svg, figure.chart canvas)');
          return { sw: document.documentElement.scrollWidth, iw, widest, fonts, figure: first ? Math.round(first.getBoundingClientRect().width) : null };
        });
        check(m.sw <= m.iw, `${view} at ${w}×${h}: the page is ${m.sw} px wide for ${m.iw}; widest overflow: ${m.widest ? `${m.widest.what} to ${m.widest.right} px` : 'none found outside scroll boxes'}`);
        const small = m.fonts.filter((f) => !(f.px >= 11));
        check(small.length === 0, `${view} at ${w}×${h}: text under 11 px: ${small.map((f) => `${f.what} ${f.px.toFixed(1)} px`).join(', ')}`);
        drawn.push(m.figure);
        report.push(`${view} ${w}: ${m.sw}${m.fonts.length ? `, smallest label ${Math.min(...m.fonts.map((f) => f.px)).toFixed(1)} px` : ''}`);
        const fig = page.locator(`#view-${view} :is(figure, .table-block)`).first();
        if (await fig.count()) await fig.scrollIntoViewIfNeeded(); else await page.evaluate(() => window.scrollTo(0, 0));
        await shot(page, `phone-${view}-${w}`);
      }
      if (drawn[0] !== null) check(drawn[2] > drawn[0], `${view}: the first figure is ${drawn[0]} px wide at 390 and ${drawn[2]} px at 1366: it did not follow the window`);
      check(problems.length === 0, problems.join('\n'));
      await context.close();
    }
    console.log(`      scrollWidth per view and size: ${report.join('; ')}`);
    // A running job's row at 390: it wraps and its Cancel button stays on screen.
    const { page, context } = await openPage(browser, url, {
      hash: '#v=1&view=sweep&preset=paper-5-blade&method=rk4&scheme=n-pass&eval=full&acc=steps&steps=4000&s1n=40',
      viewport: { width: 390, height: 844 },
    });
    const cancel = page.locator('#jobs .job button:has-text("Cancel")');
    await cancel.waitFor({ state: 'visible', timeout: 60_000 });
    const box = await cancel.boundingBox();
    const sw = await page.evaluate(() => document.documentElement.scrollWidth);
    check(box.x >= 0 && box.x + box.width <= 390 && sw <= 390, `the progress row at 390 px: Cancel spans ${box.x}–${box.x + box.width} px, the page is ${sw} px wide`);
    await page.evaluate(() => window.scrollTo(0, 0));
    await shot(page, 'phone-progress-390');
    await cancel.click();
    await page.waitForFunction(() => document.getElementById('sweep-status').textContent === 'Cancelled.', null, { timeout: 120_000 });
    await context.close();
  },

  async 'Back and Forward rerun a view only when it shows other inputs; never a view not run'({ browser, url }) {
    // Count the computations each view starts (its status line turning to "Computing").
    const init = () => {
      window.runs = { sweep: 0, compare: 0, paper: 0 };
      new MutationObserver((ms) => {
        for (const m of ms) {
          const t = m.target.nodeType === 1 ? m.target : m.target.parentElement;
          for (const v of Object.keys(window.runs)) if (t?.id === `${v}-status` && /^Comput/.test(t.textContent) && m.type === 'childList') window.runs[v]++;
        }
      }).observe(document, { childList: true, subtree: true });
    };
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=sweep&preset=hover&s1=th0&s1a=0&s1b=0.6&s1n=7', init });
    const swept = (n) => page.waitForFunction((k) => window.runs.sweep === k && /^7 points in/.test(document.getElementById('sweep-status').textContent), n, { timeout: 120_000 });
    await swept(1);
    const lag = async () => (await page.locator('#sweep-table tbody tr').nth(3).locator('td').nth(1).textContent());
    const lagFirst = await lag();
    await page.click('#tab-model');
    await setField(page, '#f-p\\.mu', '0.1');
    await page.click('#tab-compare');
    await page.click('#tab-sweep');
    check(await lag() === lagFirst, 'a tab change alone reran the sweep');
    const back = async (k) => { for (let i = 0; i < k; i++) await page.evaluate(() => history.back()); await page.waitForTimeout(400); };
    // Back to Compare (never run): it stays empty, and Back to the sweep's own entry keeps it.
    await back(1);
    await page.waitForFunction(() => !document.getElementById('view-compare').hidden, null, { timeout: 30_000 });
    await page.waitForTimeout(600);
    check(await page.evaluate(() => window.runs.compare) === 0, 'Back to a Compare view never run started a comparison');
    await back(3);
    await page.waitForFunction(() => !document.getElementById('view-sweep').hidden, null, { timeout: 30_000 });
    await page.waitForTimeout(600);
    check(await page.evaluate(() => window.runs.sweep) === 1 && await lag() === lagFirst, `Back to the sweep's own entry reran it (${await page.evaluate(() => window.runs.sweep)} runs)`);
    // Forward to the entry with μ = 0.1: the sweep shows other inputs, so it reruns once.
    await page.evaluate(() => { for (let i = 0; i < 4; i++) history.forward(); });
    await swept(2);
    check(await lag() !== lagFirst && page.url().includes('p.mu=0.1'), `Forward to μ = 0.1 does not show its sweep (${page.url()})`);
    // Compare's r has its own key: a refused entry there does not touch the Model's digits.
    await page.click('#tab-compare');
    await setField(page, '#c-digits', '0');
    await page.click('#tab-model');
    await page.check('#f-acc-digits');
    check(await page.locator('#f-digits').inputValue() === '3', `the Model's digits show ${await page.locator('#f-digits').inputValue()}`);
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), 'Compute was refused for Compare\'s entry');
    // An older link's digits still set Compare's r; a newer one sets each its own.
    await page.evaluate(() => { location.hash = '#v=1&view=compare&digits=4&cm=rk4'; });
    await page.waitForFunction(() => /calibrations in/.test(document.getElementById('compare-status').textContent), null, { timeout: 120_000 });
    check(await page.locator('#c-digits').inputValue() === '4' && /giving 4 significant figures/.test(await page.locator('#calibrated h3').textContent()), 'an older link with digits=4 does not calibrate Compare to 4 figures');
    await page.evaluate(() => { location.hash = '#v=1&view=compare&acc=digits&digits=4&cd=5&cm=rk4'; });
    await page.waitForFunction(() => /giving 5 significant figures/.test(document.querySelector('#calibrated h3')?.textContent ?? ''), null, { timeout: 120_000 });
    check(await page.locator('#f-digits').inputValue() === '4', `the Model's digits with cd=5: ${await page.locator('#f-digits').inputValue()}`);
    await setField(page, '#c-digits', '4');
    check(!page.url().includes('cd=') && page.url().includes('digits=4'), `cd equal to digits is still written: ${page.url()}`);
    // A history entry computed before a reload is computed again on Back after it.
    const fresh = await openPage(browser, url, { hash: '#v=1&view=sweep&preset=hover&s1=th0&s1a=0&s1b=0.6&s1n=7', init });
    await fresh.page.waitForFunction(() => window.runs.sweep === 1 && /^7 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 120_000 });
    await fresh.page.click('#tab-model');
    await fresh.page.reload();
    await fresh.page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 60_000 });
    await fresh.page.evaluate(() => history.back());
    await fresh.page.waitForFunction(() => window.runs.sweep === 1 && /^7 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 120_000 })
      .catch(() => { throw new Failure('Back to a sweep computed before a reload does not show it'); });
    await fresh.context.close();
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'Start: the bare address opens lessons; a lesson sets its case, computes it and says what to notice; the projector setting'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '' });
    check(!(await page.locator('#view-start').isHidden()), 'the bare address does not open Start');
    check(/stable/.test(await page.locator('#view-start .start-line').textContent()), 'Start has no line saying what the tool does');
    const lessons = await page.locator('#view-start button.lesson').count();
    check(lessons >= 3 && lessons <= 6, `${lessons} lessons`);
    // Lesson 1: hover in Result; the callout's |Λ| are the CLI's e^(2π Re η).
    await page.click('#lesson-multiplier');
    check((await resultDone(page)).startsWith('Done'), 'lesson 1 did not compute');
    check((await pageReport(page)).config.preset === 'hover' && page.url().includes('lesson=1'), `lesson 1 did not set its case: ${page.url()}`);
    const call = await page.locator('#view-result #lesson-callout').textContent();
    const cli = cliReport(['--preset', 'hover']);
    for (const dof of ['lag', 'flap']) {
      const mag = Math.exp(2 * Math.PI * cli.modes.find((x) => x.dof === dof).damping);
      check(call.includes(`|Λ| ≈ ${mag.toFixed(3)}`), `lesson 1 says ${call}; the CLI's ${dof} |Λ| is ${mag}`);
    }
    // Lesson 2: the trimmed rotor's μ sweep; its numbers are the CLI's.
    await page.click('#lesson-next');
    await page.waitForFunction(() => /^21 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 180_000 });
    const lag = (mu) => cliReport(['--preset', 'propulsive-trim', '--CT_sigma', '0.2', '--mu', String(mu)]).modes.find((x) => x.dof === 'lag').damping;
    const [l0, l2] = [lag(0), lag(0.2)];
    check(Math.abs(l0 + 0.0020) < 0.00005 && Math.abs(l2 + 0.00007) < 0.000005 && Math.abs(l0 / l2 - 30) < 3, `lesson 2's "−0.0020 … −0.00007, thirty times" against the CLI's ${l0} and ${l2}`);
    check(/Lesson 2 of/.test(await page.locator('#view-sweep #lesson-callout').textContent()), 'lesson 2 has no callout');
    // The last lesson: the wake couples the blades; its numbers are the CLI's, with and without inflow.
    const wakeLink = await openPage(browser, url, { hash: '' });
    await wakeLink.page.click('#lesson-wake');
    check((await resultDone(wakeLink.page)).startsWith('Done'), 'the wake lesson did not compute');
    const wake = await wakeLink.page.locator('#view-result #lesson-callout').textContent();
    const coupled = cliReport(['--preset', 'inflow-4-blade-hover']).modes;
    const alone = cliReport(['--preset', 'inflow-4-blade-hover', '--inflow', 'none']).modes;
    const lagC = coupled.filter((x) => x.dof === 'lag').map((x) => x.damping);
    const said = (v, d) => wake.includes(v.toFixed(d).replace('-', '−'));
    check(alone.filter((x) => x.dof === 'lag').length === 4 && new Set(alone.map((x) => x.damping.toFixed(9))).size === 2, `without inflow the modes are not four copies: ${JSON.stringify(alone.map((x) => x.damping))}`);
    check(said(alone.find((x) => x.dof === 'lag').damping, 6) && said(alone.find((x) => x.dof === 'flap').damping, 4), `the wake lesson's uncoupled values: ${wake}`);
    check(said(Math.max(...lagC), 5) && said(Math.min(...lagC), 5) && said(Math.max(...coupled.filter((x) => x.dof === 'flap').map((x) => x.damping)), 3), `the wake lesson's coupled values: ${wake}`);
    for (const dof of ['lag', 'flap']) {
      const a = alone.find((x) => x.dof === dof).damping;
      check(coupled.some((x) => Math.abs(x.damping - a) < 1e-6), `no coupled ${dof} mode keeps the lone blade's damping ${a}`);
    }
    await wakeLink.context.close();
    // A lesson is a link: opened fresh it shows the same callout; ending it removes it.
    const link = page.url();
    await page.click('#lesson-end');
    check(await page.locator('#lesson-callout').count() === 0 && !page.url().includes('lesson='), 'ending the lesson left its callout');
    const again = await openPage(browser, url, { hash: new URL(link).hash });
    await again.page.waitForFunction(() => /^21 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 180_000 });
    check(/Lesson 2 of/.test(await again.page.locator('#view-sweep #lesson-callout').textContent()), 'a lesson link does not show its lesson');
    await again.context.close();
    // The projector setting: larger text (help text at least 15 px) and larger chart type.
    const helpPx = async () => page.evaluate(() => Number.parseFloat(getComputedStyle(document.querySelector('.help')).fontSize));
    const before = await helpPx();
    await Promise.all([page.waitForEvent('load'), page.click('#projector')]);
    await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 60_000 });
    await page.waitForFunction(() => /^21 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 180_000 });
    const after = await helpPx();
    check(before >= 12 && after >= 15 && await page.getAttribute('#projector', 'aria-pressed') === 'true', `help text ${before} px, with the projector ${after} px`);
    const minFont = Number(await page.locator('#view-sweep figure.chart').first().getAttribute('data-min-font'));
    check(minFont >= 18, `chart text with the projector: ${minFont} px`);
    await shot(page, 'projector-sweep');
    await page.click('#projector');
    await page.waitForFunction(() => document.body.dataset.ready === 'true' && document.getElementById('projector').getAttribute('aria-pressed') === 'false', null, { timeout: 60_000 });
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'a lesson starts from its own state: lesson 5 after lesson 2 (its sweep changed) has the link and numbers of lesson 5 opened first'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '' });
    // Lesson 2 sets a sweep range of its own (μ to 0.4, 21 points) and runs it.
    await page.click('#lesson-forward-flight');
    await page.waitForFunction(() => /^21 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 240_000 });
    check(/s1b=0\.4/.test(page.url()) && /s1n=21/.test(page.url()), `lesson 2 did not set its range: ${page.url()}`);
    // The student changes the sweep (its end and its points) before moving on.
    await setField(page, '#sw-s1b', '0.3');
    await setField(page, '#sw-s1n', '7');
    await page.waitForFunction(() => /s1b=0\.3/.test(location.hash) && /s1n=7/.test(location.hash), null, { timeout: 60_000 });
    await page.click('#lesson-all');
    await page.click('#lesson-wake');
    check((await resultDone(page)).startsWith('Done'), 'lesson 5 after lesson 2 did not compute');
    const after = { hash: new URL(page.url()).hash, report: await pageReport(page) };
    const fresh = await openPage(browser, url, { hash: '' });
    await fresh.page.click('#lesson-wake');
    check((await resultDone(fresh.page)).startsWith('Done'), 'lesson 5 opened first did not compute');
    const first = { hash: new URL(fresh.page.url()).hash, report: await pageReport(fresh.page) };
    check(after.hash === first.hash, `lesson 5's link depends on what was open before: after lesson 2 "${after.hash}", opened first "${first.hash}"`);
    check(/lesson=5/.test(first.hash) && /preset=inflow-4-blade-hover/.test(first.hash), `lesson 5's link: ${first.hash}`);
    check(JSON.stringify(after.report.config) === JSON.stringify(first.report.config) && JSON.stringify(after.report.exponents) === JSON.stringify(first.report.exponents),
      'lesson 5 after lesson 2 computes other numbers than lesson 5 opened first');
    check(problems.length === 0 && fresh.problems.length === 0, [...problems, ...fresh.problems].join('\n'));
    await fresh.context.close();
    await context.close();
  },

  async 'Sweep: the uncoupled box sits with its label; the view opens empty and says what to do; no code names in the text shown'({ browser, url }) {
    // A trimmed rotor's report (its trim and orbit tables), then every view.
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=propulsive-trim' });
    check((await resultDone(page)).startsWith('Done'), 'the trimmed rotor did not compute');
    await page.click('#tab-sweep');
    // The checkbox and its words on one line, next to each other.
    const g = await page.evaluate(() => {
      const box = document.getElementById('sweep-uncoupled').getBoundingClientRect();
      const label = document.querySelector('label[for="sweep-uncoupled"]');
      const text = [...label.childNodes].find((n) => n.nodeType === Node.TEXT_NODE && n.textContent.trim() !== '');
      const range = document.createRange();
      range.selectNodeContents(text);
      const t = range.getClientRects()[0];
      return { box: [box.left, box.right, box.top, box.bottom], text: [t.left, t.right, t.top, t.bottom] };
    });
    const gap = g.text[0] - g.box[1];
    const overlap = Math.min(g.box[3], g.text[3]) - Math.max(g.box[2], g.text[2]);
    check(gap >= 0 && gap <= 12 && overlap > 0.5 * (g.box[3] - g.box[2]), `the uncoupled checkbox is away from its label: box ${g.box}, words ${g.text}`);
    // Opened by its tab, the Sweep view has computed nothing and says what to do.
    check(await page.locator('#sweep-out').textContent() === '' && await page.locator('#map-out').textContent() === '', 'the Sweep view computed on opening');
    for (const [id, button] of [['sweep-status', 'Run sweep'], ['map-status', 'Run map']]) {
      const says = await page.locator(`#${id}`).textContent();
      check(says.includes(button) && /^[^.]+\.$/.test(says), `the empty ${id} does not say in one sentence what to do: "${says}"`);
    }
    // No source paths or code names in any view's text, nor in any preset's note.
    const codeName = /::|\btests\/|\bdocs\/|\bsrc\/|\.rs\b|wasm module/;
    for (const v of ['start', 'model', 'result', 'paper', 'compare', 'sweep', 'learn']) {
      await page.click(`#tab-${v}`);
      const text = await page.locator(`#view-${v}`).evaluate((s) => { const c = s.cloneNode(true); c.querySelector('#raw-json')?.remove(); return c.textContent; });
      const m = codeName.exec(text);
      check(!m, `the ${v} view shows "${m && text.slice(Math.max(0, m.index - 60), m.index + 40)}"`);
    }
    // A coupled preset's report (its note names the library's reference cases) and a sweep run.
    for (const [hash, done] of [['#v=1&view=result&preset=inflow-4-blade-hover', resultDone],
      ['#v=1&view=sweep&preset=inflow-3-blade-hover&s1=mu&s1a=0&s1b=0.2&s1n=3', (p) => p.waitForFunction(() => /^3 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 180_000 })]]) {
      const run = await openPage(browser, url, { hash });
      await done(run.page);
      const v = new URLSearchParams(hash.slice(1)).get('view');
      const text = await run.page.locator(`#view-${v}`).evaluate((s) => { const c = s.cloneNode(true); c.querySelector('#raw-json')?.remove(); return c.textContent; });
      const m = codeName.exec(text);
      check(!m, `${hash} shows "${m && text.slice(Math.max(0, m.index - 60), m.index + 40)}"`);
      check(run.problems.length === 0, run.problems.join('\n'));
      await run.context.close();
    }
    await page.click('#tab-model');
    for (const p of await page.locator('#f-preset option').evaluateAll((os) => os.map((o) => o.value))) {
      await page.selectOption('#f-preset', p);
      const note = await page.locator('#preset-note').textContent();
      check(!codeName.test(note) && note.length > 40, `${p}'s note: "${note}"`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'exports state the method, scheme and tolerance used (a calibrated one too), and two cases or two methods export under two file names'({ browser, url }) {
    const modesCsv = async (hash) => {
      const { page, context, problems } = await openPage(browser, url, { hash });
      check((await resultDone(page)).startsWith('Done'), `${hash} did not compute`);
      const file = await download(page, page.locator('#view-result .table-block[data-name="modes"] button:has-text("CSV")'));
      const json = JSON.parse((await download(page, page.locator('#view-result .table-block[data-name="modes"] button:has-text("JSON")'))).bytes.toString('utf8'));
      const out = { name: file.name, comments: csvParts(file.bytes.toString('utf8')).comments, json, report: await pageReport(page) };
      check(problems.length === 0, problems.join('\n'));
      await context.close();
      return out;
    };
    const methodLine = (c) => c.find((l) => l.startsWith('# method: ')) ?? '(none)';
    // The library's defaults for this rotor, as the CLI applies them.
    const d = cliReport(['--preset', 'hover']).config;
    // A method and a tolerance set, the rest at the library's defaults: the CLI's values.
    const set = await modesCsv('#v=1&view=result&preset=hover&method=rkf45&acc=tol&tol=1e-6');
    const cfg = cliReport(['--preset', 'hover', '--method', 'rkf45', '--tol', '1e-6']).config;
    const want = `# method: ${cfg.method}; scheme: ${cfg.scheme} (default); evaluation: ${cfg.eval} (default); accuracy: tol = ${cfg.tol}`;
    check(methodLine(set.comments) === want, `the CSV says "${methodLine(set.comments)}", the CLI computes with "${want}"`);
    check(set.json.meta.method === 'rkf45' && set.json.meta.scheme === `${cfg.scheme} (default)` && set.json.meta.accuracy === `tol = ${cfg.tol}`, `the JSON's meta: ${JSON.stringify(set.json.meta)}`);
    // Calibrated: the tolerance the calibration found, which the link does not hold.
    const cal = await modesCsv('#v=1&view=result&preset=hover&acc=digits&digits=3');
    const tol = cal.report.config.tol;
    check(typeof tol === 'number' && tol !== 1e-8, `the calibrated report's tolerance: ${tol}`);
    check(cal.report.config.method === d.method && methodLine(cal.comments) === `# method: ${d.method} (default); scheme: ${d.scheme} (default); evaluation: ${d.eval} (default); accuracy: tol = ${tol}, calibrated to 3 digits`,
      `the calibrated CSV says "${methodLine(cal.comments)}" (the report: ${cal.report.config.method} at tol ${tol})`);
    // Two cases, two names: the preset, the parameters changed from it, the time computed.
    const stamp = '_\\d{4}-\\d\\d-\\d\\dT\\d{6}\\.csv$';
    const changed = await modesCsv('#v=1&view=result&preset=hover&p.mu=0.2');
    const other = await modesCsv('#v=1&view=result&preset=paper-nearest');
    check(new RegExp(`^hover-mu=0\\.2_modes${stamp}`).test(changed.name) && new RegExp(`^paper-nearest_modes${stamp}`).test(other.name) && changed.name !== other.name,
      `two cases export as "${changed.name}" and "${other.name}"`);
    check(new RegExp(`^hover_rkf45_modes${stamp}`).test(set.name), `the file name "${set.name}"`);
    // The stamp is the local time the computation started, to the second.
    const t = new Date(changed.json.meta.drawn);
    const two = (n) => String(n).padStart(2, '0');
    const when = `${t.getFullYear()}-${two(t.getMonth() + 1)}-${two(t.getDate())}T${two(t.getHours())}${two(t.getMinutes())}${two(t.getSeconds())}`;
    check(changed.name.endsWith(`_${when}.csv`), `"${changed.name}" is not stamped with its computation's time ${changed.json.meta.drawn}`);
    // One case, two methods set: two names, each with its method after the case.
    const rk4 = await modesCsv('#v=1&view=result&preset=hover&p.mu=0.2&method=rk4');
    const rkf = await modesCsv('#v=1&view=result&preset=hover&p.mu=0.2&method=rkf45');
    check(new RegExp(`^hover-mu=0\\.2_rk4_modes${stamp}`).test(rk4.name) && new RegExp(`^hover-mu=0\\.2_rkf45_modes${stamp}`).test(rkf.name) && rk4.name !== rkf.name,
      `one case with two methods exports as "${rk4.name}" and "${rkf.name}"`);
    // A map has no report per point: it states the library's defaults as the CLI applies them.
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=sweep&preset=hover&sv=map&mxn=2&myn=2' });
    await page.waitForFunction(() => /^4 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 120_000 });
    await page.locator('#view-sweep details.map-points summary').click();
    const map = await download(page, page.locator('#view-sweep .table-block[data-name="map-mu-th0"] button:has-text("CSV")'));
    const mapLine = methodLine(csvParts(map.bytes.toString('utf8')).comments);
    check(mapLine === `# method: ${d.method} (default); scheme: ${d.scheme} (default); evaluation: ${d.eval} (default); accuracy: tol = ${d.tol} (default)`, `the map's CSV says "${mapLine}"`);
    check(new RegExp(`^hover_map-mu-th0${stamp}`).test(map.name), `the map's file name "${map.name}"`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'the lag kink is frequency locking: both branches drawn, the interval shaded and said, Learn explains it'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=learn' });
    check(/Frequency locking/.test(await page.locator('#l-lock').textContent()), 'Learn has no section on frequency locking');
    await page.click('#example-locking');
    await page.waitForFunction(() => /^26 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 180_000 });
    const text = await page.locator('#sweep-boundary').textContent();
    const m = /From th0 = ([0-9.]+) to ([0-9.]+) \(shaded[^)]*\) the lag mode’s frequency locks at 1\.5 per rev \(Im η = ½\)[^(]*\(at th0 = ([0-9.]+): (-[0-9.]+) and (-[0-9.]+)\)/.exec(text);
    check(m, `the sweep's sentence does not say where the lag frequency locks: "${text}"`);
    check(Number(m[1]) === 0.56 && Number(m[2]) === 0.58, `locked from ${m[1]} to ${m[2]}, expected 0.56 to 0.58`);
    // The two dampings said are the CLI's two real negative multipliers at that θ0.
    const cli = cliReport(['--preset', 'paper-nearest', '--th0', m[3]]);
    const reals = cli.modes.filter((x) => !x.pair && x.multiplier.re < 0).map((x) => x.damping).sort((a, b) => b - a);
    check(reals.length === 2 && cli.modes.filter((x) => !x.pair).every((x) => x.dof === 'lag'), `the CLI at th0 = ${m[3]}: ${JSON.stringify(cli.modes)}`);
    check(Math.abs(Number(m[4]) - reals[0]) < 1e-4 && Math.abs(Number(m[5]) - reals[1]) < 1e-4, `the sentence says ${m[4]} and ${m[5]}, the CLI ${reals}`);
    // Both branches in the lag damping chart's data: through the interval, apart inside it.
    const fig = page.locator('#view-sweep figure.chart[data-name="sweep-th0-lag-damping"]');
    const data = await chartData(fig);
    const head = await data.locator('thead th').allTextContents();
    check(head.length === 3 && /second branch/.test(head[2]), `the lag damping chart does not plot a second branch: ${head}`);
    const rows = await data.locator('tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
    const at = (x) => rows.find((r) => Math.abs(Number(r[0]) - x) < 1e-9);
    for (const x of [0.56, 0.57, 0.58]) check(Math.abs(Number(at(x)[1]) - Number(at(x)[2])) > 1e-3, `at th0 = ${x} the branches are not apart: ${at(x)}`);
    for (const x of [0.55, 0.59]) check(Math.abs(Number(at(x)[1]) - Number(at(x)[2])) < 1e-6, `at th0 = ${x} the two branches should meet: ${at(x)}`);
    check(at(0.5)[2] === '—' && at(0.65)[2] === '—', 'the second branch is drawn outside the interval');
    // The shaded interval is in the figure's summary and in its SVG.
    check(/shaded band from 0\.56 to 0\.58: lag locked at 1\.5\/rev/.test(await fig.locator('.chart-summary').textContent()), 'the chart summary does not mention the shaded interval');
    const svgText = (await download(page, fig.locator('button:has-text("SVG")'))).bytes.toString('utf8');
    check(/<rect [^>]*fill="rgba\(240, 228, 66, 0.35\)"/.test(svgText) && />lag locked at 1\.5\/rev</.test(svgText), 'the SVG has no labelled shaded interval');
    check((svgText.match(/<polyline/g) ?? []).length === 2, 'the SVG does not draw two branches');
    // The table has the second branch's column, filled only inside the interval.
    const tableHead = await page.locator('#sweep-table thead th').allTextContents();
    check(tableHead.some((t) => /lag Re η, second branch/.test(t)), `the sweep table has no second-branch column: ${tableHead}`);
    // The table fits its half of the page at 1366 px: not clipped, no sideways scroll.
    const fit = await page.locator('#sweep-table').evaluate((t) => { const b = t.closest('.table-scroll'); return { sw: b.scrollWidth, cw: b.clientWidth }; });
    check(fit.sw <= fit.cw + 1, `the sweep table is ${fit.sw} px wide in a ${fit.cw} px box`);
    await shot(page, 'sweep-locking');
    // On a tablet and a phone: the same sentence, shading and branches, no sideways page scroll.
    for (const w of [768, 390]) {
      await page.setViewportSize({ width: w, height: 900 });
      await page.waitForFunction((x) => window.innerWidth === x, w, { timeout: 60_000 });
      await figuresFitted(page);
      const sw = await page.evaluate(() => document.documentElement.scrollWidth);
      check(sw <= w, `the sweep with a locked interval is ${sw} px wide at ${w} px`);
      check(await (await chartData(fig)).locator('thead th').count() === 3, `at ${w} px the lag chart lost its second branch`);
      await shot(page, `sweep-locking-${w}`);
    }
    await page.setViewportSize({ width: 1366, height: 768 });
    // Result at θ0 = 0.58 names both real multipliers lag, locked (the CLI's labels agree).
    await page.goto(`${url}#v=1&view=result&preset=paper-nearest&p.th0=0.58`);
    check((await resultDone(page)).startsWith('Done'), 'Result at th0 = 0.58 did not compute');
    const dofs = await page.locator('#modes tbody tr td:nth-child(2)').allTextContents();
    check(dofs.filter((d) => d === 'lag, locked at 1.5/rev').length === 2 && dofs.filter((d) => d === 'flap').length === 1, `Result's modes at th0 = 0.58: ${dofs}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'time response: the plot appears, its samples equal the CLI\'s, the envelope is drawn, its settings are in the link'({ browser, url }) {
    const cliResponse = (args) => JSON.parse(execFileSync(CLI, ['response', ...args, '--json'], { encoding: 'utf8', timeout: 240_000 }));
    const responseOf = async (page, init, revs) => {
      await page.waitForFunction(([i, k]) => {
        const t = document.getElementById('response-json')?.textContent;
        return t && t.includes(`"init":"${i}"`) && t.includes(`"revs":${k},`) && /^Done/.test(document.getElementById('response-status').textContent) &&
          document.getElementById('response-out').dataset.complete === 'true';
      }, [init, revs], { timeout: 120_000 });
      return JSON.parse(await page.locator('#response-json').textContent());
    };
    const sameStates = (got, want, what) => {
      check(got.states.length === want.states.length && got.n === want.n, `${what}: ${got.states.length} numbers against the CLI's ${want.states.length}`);
      const scale = want.states.reduce((a, v) => Math.max(a, Math.abs(v)), 0);
      const dev = got.states.reduce((a, v, i) => Math.max(a, Math.abs(v - want.states[i])), 0) / scale;
      check(dev <= 1e-9, `${what}: the page's response differs from the CLI's by ${dev} (relative)`);
      check(JSON.stringify(got.labels) === JSON.stringify(want.labels) && got.revolutions.every((x, i) => x === want.revolutions[i]), `${what}: other labels or sample times`);
      return dev;
    };
    const hash = '#v=1&view=result&preset=hover&p.th0=0.5&acc=tol&tol=1e-10&rk=12&ri=lag';
    const { page, context, problems } = await openPage(browser, url, { hash });
    check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute');
    const got = await responseOf(page, 'lag:1', 12);
    const want = cliResponse(['--preset', 'hover', '--th0', '0.5', '--tol', '1e-10', '--revs', '12', '--init', 'lag:1']);
    const dev = sameStates(got, want, 'lag:1 over 12 revolutions');
    // The chart: a curve for β1 and ζ1 and the two envelope curves, on the canvas.
    const fig = page.locator('#view-result figure[data-name="response"]');
    check(await fig.locator('canvas').count() >= 1, 'the response chart is not drawn');
    const legend = await fig.locator('.u-legend').textContent();
    check(/β1/.test(legend) && /ζ1/.test(legend) && /envelope/.test(legend), `the chart's legend is "${legend}"`);
    // The envelope's numbers (in the figure's table) are A₀ e^(2π Re η r) of the CLI's mode.
    const m = want.modes[want.envelope.mode - 1];
    check(m.dof === 'lag' && want.envelope.damping === m.damping && m.damping > 0, `the envelope of lag:1 is mode ${want.envelope.mode} (${m.dof}, ${m.damping})`);
    const rows = await (await chartData(fig)).locator('tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((c) => Number(c.textContent))));
    check(rows.length === want.revolutions.length, `the figure's table has ${rows.length} rows for ${want.revolutions.length} samples`);
    for (let i = 0; i < rows.length; i += 48) {
      const env = want.envelope.amplitude * Math.exp(2 * Math.PI * m.damping * want.revolutions[i]);
      const [r, beta, zeta, up, down] = rows[i];
      check(Math.abs(r - want.revolutions[i]) < 1e-9 && Math.abs(up - env) <= 1e-5 * env && Math.abs(down + env) <= 1e-5 * env, `row ${i}: envelope ${up}, ${down} against ±${env}`);
      check(Math.abs(beta - want.states[i * 4]) <= 1e-5 * Math.max(1e-3, Math.abs(want.states[i * 4])) + 1e-9 && Math.abs(zeta - want.states[i * 4 + 1]) <= 1e-5, `row ${i}: β ${beta}, ζ ${zeta} against the CLI's`);
    }
    // Drawn: the envelope is the chart's only pure black (every other line and text is coloured or grey).
    const black = await fig.locator('canvas').first().evaluate((c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let k = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 200 && d[i] < 12 && d[i + 1] < 12 && d[i + 2] < 12) k++;
      return k;
    });
    check(black > 100, `the envelope is not on the canvas (${black} black pixels)`);
    // The form: another mode and revolutions recompute, and the link follows.
    await page.selectOption('#f-ri', 'mode');
    await setField(page, '#f-rn', '2');
    await setField(page, '#f-rk', '3');
    const mode2 = await responseOf(page, 'mode:2', 3);
    sameStates(mode2, cliResponse(['--preset', 'hover', '--th0', '0.5', '--tol', '1e-10', '--revs', '3', '--init', 'mode:2']), 'mode:2 over 3 revolutions');
    const link = await page.evaluate(() => location.hash);
    check(/[&]rk=3(&|$)/.test(link) && /[&]rn=2(&|$)/.test(link) && !/ri=/.test(link), `the link "${link}" does not hold the response's settings`);
    // Each response computed keeps its history entry: Back shows the one before, Forward returns.
    await page.evaluate(() => history.back());
    await responseOf(page, 'mode:2', 12);
    await page.evaluate(() => history.forward());
    check((await responseOf(page, 'mode:2', 3)).states.length === mode2.states.length, 'Forward does not return to 3 revolutions');
    // A vector starts from the state shown; its link opens with the same numbers.
    await page.selectOption('#f-ri', 'vec');
    const vec = await responseOf(page, `vec:${mode2.x0.map((v) => Number(v.toPrecision(6))).join(',')}`, 3);
    const vecHash = await page.evaluate(() => location.hash);
    check(/ri=vec/.test(vecHash) && /rv=/.test(vecHash), `the link "${vecHash}" lacks the vector`);
    const second = await openPage(browser, url, { hash: vecHash });
    const again = await responseOf(second.page, vec.init, 3);
    check(JSON.stringify(again.states) === JSON.stringify(vec.states), 'the vector\'s link gives another response');
    await second.context.close();
    // Refusals: the form names the field and its range; the library names the mode's range.
    await setField(page, '#f-rk', '51');
    const msg = await page.locator('#f-rk').evaluate((i) => i.dataset.refusal);
    check(/Revolutions k \(1 to 50\): 51 is out of range: allowed 1 to 50/.test(msg), `51 revolutions: "${msg}"`);
    await setField(page, '#f-rk', '3');
    await page.selectOption('#f-ri', 'mode');
    await setField(page, '#f-rn', '9');
    await page.waitForFunction(() => !document.getElementById('response-error').hidden, null, { timeout: 60_000 });
    const err = await page.locator('#response-error').textContent();
    check(/init mode = 9 is out of range: allowed 1 ≤ init mode ≤ 2/.test(err), `mode 9: "${err}"`);
    console.log(`      lag:1 over 12 revolutions: the page's response is the CLI's to ${dev.toExponential(1)}; ${black} envelope pixels`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'time response: a link made before its fields existed opens with the same numbers and the defaults'({ browser, url }) {
    const old = '#v=1&view=result&preset=hover&acc=tol&tol=1e-10';
    const { page, context, problems } = await openPage(browser, url, { hash: old });
    check((await resultDone(page)).startsWith('Done'), 'the old link did not compute');
    const report = await pageReport(page);
    const cli = cliReport(['--preset', 'hover', '--tol', '1e-10']);
    const d = compareExponents(report.exponents, cli.exponents, EXPONENT_TOL, 'an old link');
    check((await page.locator('#notices .notice').count()) === 0, `the old link shows messages: ${await page.locator('#notices').textContent()}`);
    check(await page.evaluate(() => location.hash) === old, 'the old link was rewritten');
    const r = await pageResponse(page);
    check(r.init === 'mode:1' && r.revs === 20, `the old link's response is ${r.init} over ${r.revs} revolutions, mode:1 over 20 expected`);
    // The page's defaults are the CLI's.
    const cliDefault = JSON.parse(execFileSync(CLI, ['response', '--preset', 'hover', '--tol', '1e-10', '--json'], { encoding: 'utf8', timeout: 240_000 }));
    check(cliDefault.init === r.init && cliDefault.revs === r.revs && cliDefault.states.every((v, i) => Math.abs(v - r.states[i]) <= 1e-9), 'the page\'s default response is not the CLI\'s');
    console.log(`      the old link's exponents equal the CLI's to ${d.toExponential(1)}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'verdict first: one sentence on an unstable and a stable case, its numbers from the CLI, unstable multipliers marked by shape'({ browser, url }) {
    const cases = [
      ['#v=1&view=result&preset=hover&p.th0=0.5', ['--preset', 'hover', '--th0', '0.5'], false],
      ['#v=1&view=result&preset=paper-nearest', ['--preset', 'paper-nearest'], true],
    ];
    for (const [hash, args, stable] of cases) {
      const { page, context, problems } = await openPage(browser, url, { hash });
      check((await resultDone(page)).startsWith('Done'), `${hash}: not computed`);
      const first = await page.locator('#result-body > *').first().getAttribute('id');
      check(first === 'verdict', `${hash}: the Result opens with #${first}, not the verdict`);
      const text = await page.locator('#verdict').textContent();
      const cli = cliReport(args);
      const least = cli.modes.reduce((a, m) => (m.damping > a.damping ? m : a));
      const revs = Math.LN2 / (2 * Math.PI * Math.abs(least.damping));
      const num = (re) => { const x = re.exec(text); check(x, `${hash}: "${text}" lacks ${re}`); return Number(x[1].replace('−', '-')); };
      const near3 = (a, b) => Math.abs(a - b) <= 0.006 * Math.abs(b);
      check(text.startsWith(stable ? 'Stable:' : 'Unstable:'), `${hash}: "${text}"`);
      check(text.includes(`the ${least.dof} mode`), `${hash}: "${text}" does not name the ${least.dof} mode`);
      check(near3(num(/at ([\d.]+)\/rev/), least.per_rev), `${hash}: the frequency in "${text}" is not ${least.per_rev}`);
      check(near3(num(/damping ratio (−?[\d.]+)/), least.damping_ratio), `${hash}: the damping ratio in "${text}" is not ${least.damping_ratio}`);
      check(near3(num(stable ? /takes ([\d.]+) revolutions to halve/ : /doubles every ([\d.]+) revolutions/), revs), `${hash}: "${text}": ln 2 / (2π |Re η|) = ${revs}`);
      // The plane: each multiplier outside the circle is a diamond, each inside a circle.
      const outside = cli.multipliers.filter((z) => Math.hypot(z.re, z.im) > 1).length;
      const plane = page.locator('#view-result svg.plane');
      const marks = await plane.evaluate((s) => ({ out: s.querySelectorAll('polygon.multiplier.outside').length, in: s.querySelectorAll('circle.multiplier.inside').length,
        stroke: [...s.querySelectorAll('.multiplier')].map((e) => e.getAttribute('stroke')) }));
      check(marks.out === outside && marks.in === cli.multipliers.length - outside, `${hash}: ${marks.out} diamonds and ${marks.in} circles for ${outside} of ${cli.multipliers.length} multipliers outside`);
      if (outside) check(new Set(marks.stroke).size === 2, `${hash}: the outside marks' edge is not another colour: ${marks.stroke}`);
      console.log(`      ${stable ? 'stable' : 'unstable'}: "${text}"`);
      await shot(page, `verdict-${stable ? 'stable' : 'unstable'}`);
      check(problems.length === 0, problems.join('\n'));
      await context.close();
    }
  },
  async 'time response: axe finds no serious or critical violation in its panel, figure described, no sideways scroll, at 1366, 768 and 390 px'({ browser, url }) {
    const axePath = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
    // Three blades (six curves and a wide table) and the vector field shown.
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=paper-3-blade&rk=5&ri=flap&rn=2' });
    check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute');
    await page.waitForFunction(() => /^Done/.test(document.getElementById('response-status').textContent), null, { timeout: 120_000 });
    await page.selectOption('#f-ri', 'vec');
    await page.waitForFunction(() => /^Done/.test(document.getElementById('response-status').textContent) && document.getElementById('response-out').dataset.complete === 'true' && document.getElementById('response-json').textContent.includes('"init":"vec:'), null, { timeout: 120_000 });
    await page.route(`${url}axe.min.js`, (route) => route.fulfill({ path: axePath, contentType: 'text/javascript' }));
    await page.addScriptTag({ url: `${url}axe.min.js` });
    const found = [];
    for (const width of [1366, 768, 390]) {
      await page.setViewportSize({ width, height: 900 });
      await page.waitForFunction((w) => window.innerWidth === w, width, { timeout: 60_000 });
      await figuresFitted(page);
      const out = await page.evaluate(async () => {
        for (const d of document.querySelectorAll('#response details.chart-data')) d.open = true;
        await new Promise((done) => setTimeout(done, 100));
        const r = await window.axe.run(document.getElementById('response'), { resultTypes: ['violations'] });
        const bad = r.violations.filter((x) => x.impact === 'serious' || x.impact === 'critical').map((x) => `${x.id}: ${x.help} (${x.nodes.map((n) => n.target.join(' ')).slice(0, 2).join(' | ')})`);
        const fig = document.querySelector('#response figure');
        const described = (fig.getAttribute('aria-describedby') ?? '').split(' ').some((i) => document.getElementById(i)?.textContent.trim());
        if (!described) bad.push('the response figure has no summary');
        if (!fig.querySelector('details table tbody tr')) bad.push('the response figure has no table of its numbers');
        for (const s of document.querySelectorAll('#response .table-scroll, #response .chart-plot, #response pre')) {
          if (s.tabIndex !== 0 || !s.getAttribute('aria-label')) bad.push(`a scroll region (${s.className || s.tagName}) is not focusable and named`);
        }
        return { bad, sw: document.documentElement.scrollWidth, iw: window.innerWidth };
      });
      for (const b of out.bad) found.push(`${width} px: ${b}`);
      if (out.sw > out.iw) found.push(`${width} px: the page is ${out.sw} px wide for ${out.iw}`);
      await page.locator('#response').scrollIntoViewIfNeeded();
      await shot(page, `response-${width}`);
    }
    check(found.length === 0, `${found.length} problems:\n${found.join('\n')}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'the rotor, animated: frames advance from the response without a computation; scrub, frame and exaggeration'({ browser, url }) {
    // Count every message the page sends its workers: playing must send none.
    const init = () => {
      window.posted = 0;
      const post = Worker.prototype.postMessage;
      Worker.prototype.postMessage = function counted(...args) { window.posted++; return post.apply(this, args); };
    };
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=paper-3-blade&rk=6&ri=flap&rn=2', init });
    check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute');
    await page.waitForFunction(() => /^Done/.test(document.getElementById('response-status')?.textContent ?? ''), null, { timeout: 120_000 });
    const canvas = page.locator('#rotor canvas.rotor-canvas');
    await canvas.waitFor({ state: 'visible', timeout: 30_000 });
    const frames = async () => Number(await canvas.getAttribute('data-frames'));
    const sent = await page.evaluate(() => window.posted);
    const f0 = await frames();
    await page.click('#rotor-play');
    await page.waitForFunction((f) => Number(document.querySelector('#rotor canvas').dataset.frames) > f + 20, f0, { timeout: 30_000 });
    await page.click('#rotor-play');
    const t = Number(await canvas.getAttribute('data-t'));
    check(t > 0 && t <= 6, `the animation did not advance in revolutions: t = ${t}`);
    check(await page.evaluate(() => window.posted) === sent, `playing sent ${await page.evaluate(() => window.posted) - sent} messages to the workers`);
    // Scrubbing to a revolution draws that revolution; the picture differs between two times
    // and between the hub and the fixed frame.
    const pixels = () => canvas.evaluate((c) => { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let h = 0; for (let i = 0; i < d.length; i += 97) h = (h * 31 + d[i]) >>> 0; return h; });
    await page.locator('#rotor-scrub').fill('0');
    const at0 = await pixels();
    await page.locator('#rotor-scrub').fill('2.5');
    check(Number(await canvas.getAttribute('data-t')) === 2.5 && await pixels() !== at0, 'scrubbing to revolution 2.5 did not redraw');
    const hub = await pixels();
    await page.check('#rotor-fixed');
    check(await pixels() !== hub, 'the fixed frame draws the same picture as the hub frame');
    // A bad exaggeration is refused and the one in use kept.
    const ex = await page.locator('#rotor-ex').inputValue();
    await page.fill('#rotor-ex', '0');
    await page.locator('#rotor-ex').dispatchEvent('change');
    check(await page.locator('#rotor-ex').inputValue() === ex, 'an exaggeration of 0 was taken');
    // The state drawn at a revolution is the response's own sample there (blade 2, flap).
    const r = await pageResponse(page);
    const k = r.revolutions.findIndex((x) => Math.abs(x - 2.5) < 1e-12);
    const drawn = await page.evaluate(async (t2) => (await import('./js/rotor.js')).stateAt(JSON.parse(document.getElementById('response-json').textContent), t2), 2.5);
    check(k > 0 && Math.abs(drawn[1].beta - r.states[k * r.n + 4]) < 1e-12, `blade 2's β at revolution 2.5: drawn ${drawn[1].beta}, sampled ${r.states[k * r.n + 4]}`);
    for (const w of [1366, 390]) {
      await page.setViewportSize({ width: w, height: w === 390 ? 844 : 768 });
      await page.waitForFunction((x) => window.innerWidth === x, w, { timeout: 60_000 });
      await canvas.scrollIntoViewIfNeeded();
      const sw = await page.evaluate(() => document.documentElement.scrollWidth);
      check(sw <= w, `the animation makes the page ${sw} px wide at ${w} px`);
      await shot(page, `rotor-${w}`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'live sliders: a drag recomputes while it moves, the latest value wins, no queue of stale jobs'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=paper-5-blade&rk=3' });
    check((await resultDone(page)).startsWith('Done'), 'the Result view did not compute');
    await page.waitForFunction(() => /^Done/.test(document.getElementById('response-status')?.textContent ?? ''), null, { timeout: 120_000 });
    await page.click('#live summary');
    const entries = await page.evaluate(() => history.length);
    // Seven moves in one go, as a fast drag gives: the first computes, the six others wait
    // and are replaced by the last, so two computations in all.
    await page.evaluate(() => {
      const s = document.getElementById('live-mu');
      for (const v of [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4]) { s.value = v; s.dispatchEvent(new Event('input', { bubbles: true })); }
      s.dispatchEvent(new Event('change', { bubbles: true }));
    });
    await page.waitForFunction(() => document.getElementById('view-result').dataset.liveDrawn === '2', null, { timeout: 120_000 });
    await page.waitForTimeout(500);
    check(await page.evaluate(() => document.getElementById('view-result').dataset.liveDrawn) === '2', 'more than two computations for seven moves');
    // The JSON and the tables below the live blocks follow when the page is idle.
    await page.waitForFunction(() => document.getElementById('result-body').dataset.complete === 'true' && document.getElementById('response-out').dataset.complete === 'true', null, { timeout: 60_000 });
    const rep = await pageReport(page);
    const cli = cliReport(['--preset', 'paper-5-blade', '--mu', '0.4']);
    check(rep.config.params.mu === 0.4 && page.url().includes('p.mu=0.4'), `the result is not for the last value: μ = ${rep.config.params.mu}, ${page.url()}`);
    compareExponents(rep.exponents, cli.exponents, 1e-9, 'live μ = 0.4');
    // The tables below the live blocks are for the last value too.
    const shownRe = await page.locator('#exponents tbody tr').evaluateAll((trs) => trs.map((tr) => Number(tr.cells[1].textContent)));
    check(shownRe.length === cli.exponents.length && shownRe.every((v, i) => Math.abs(v - cli.exponents[i].re) <= 1e-5 * Math.abs(cli.exponents[i].re) + 1e-12),
      `the exponents table after the drag is not the CLI's at μ = 0.4: ${shownRe.slice(0, 3)} against ${cli.exponents.slice(0, 3).map((z) => z.re)}`);
    check(await page.locator('#result-body [aria-busy]').count() === 0, 'a table is still marked busy after the drag');
    const resp = JSON.parse(await page.locator('#response-json').textContent());
    check(resp.config.params.mu === 0.4, `the response is for μ = ${resp.config.params.mu}`);
    check(await page.locator('#live-mu + output').textContent() === '0.4', 'the slider does not show its value');
    check(await page.evaluate(() => history.length) === entries + 1, `one drag made ${await page.evaluate(() => history.length) - entries} history entries`);
    // While a drag goes on (no change event yet) the address bar follows within a moment.
    await page.evaluate(() => {
      const s = document.getElementById('live-th0');
      for (const v of [0.2, 0.21, 0.22]) { s.value = v; s.dispatchEvent(new Event('input', { bubbles: true })); }
    });
    await page.waitForFunction(() => location.hash.includes('p.th0=0.22'), null, { timeout: 5_000 });
    await page.evaluate(() => document.getElementById('live-th0').dispatchEvent(new Event('change', { bubbles: true })));
    await page.waitForFunction(() => document.getElementById('view-result').dataset.liveDrawn === '4', null, { timeout: 120_000 });
    // The blades slider too: three blades, N = 12.
    await page.evaluate(() => { const s = document.getElementById('live-blades'); s.value = 3; s.dispatchEvent(new Event('input', { bubbles: true })); s.dispatchEvent(new Event('change', { bubbles: true })); });
    await page.waitForFunction(() => document.getElementById('view-result').dataset.liveDrawn === '5' && document.getElementById('result-body').dataset.complete === 'true', null, { timeout: 120_000 });
    check((await pageReport(page)).n === 12, 'the blades slider did not give N = 12');
    await shot(page, 'live-1366');
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForFunction(() => window.innerWidth === 390, null, { timeout: 60_000 });
    check(await page.evaluate(() => document.documentElement.scrollWidth) <= 390, 'the live panel scrolls sideways at 390 px');
    await shot(page, 'live-390');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'a 101 × 101 map: a coarse picture first, refined in place, one image not one element per cell'({ browser, url }) {
    // Long tasks are logged, not asserted (times are not tested): the structure is.
    const init = () => {
      window.longest = 0;
      new PerformanceObserver((l) => { for (const e of l.getEntries()) window.longest = Math.max(window.longest, e.duration); }).observe({ type: 'longtask', buffered: true });
      window.partials = new Set();
      new MutationObserver(() => { const f = document.querySelector('#map-out figure'); if (f?.dataset.partial) window.partials.add(f.dataset.partial); }).observe(document, { subtree: true, childList: true, attributes: true });
    };
    const hash = '#v=1&view=sweep&preset=hover&method=rk4&acc=steps&steps=32&sv=map&mx=mu&mxa=0&mxb=0.5&mxn=101&my=th0&mya=0&myb=0.5&myn=101';
    const { page, context, problems } = await openPage(browser, url, { hash, init });
    await page.waitForFunction(() => /^10201 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 300_000 });
    const partials = await page.evaluate(() => [...window.partials].map(Number));
    check(partials.length >= 2 && partials.every((p) => p > 0 && p < 10201), `the map was not drawn coarse first and refined: partial pictures at ${partials}`);
    const fig = page.locator('#map-out figure[data-name="stability-map"]');
    const svgInfo = await fig.locator('svg').first().evaluate((g) => ({ all: g.querySelectorAll('*').length, rects: g.querySelectorAll('rect').length, image: g.querySelector('image.map-cells')?.getAttribute('href') ?? '' }));
    check(svgInfo.all < 400 && svgInfo.rects < 100 && svgInfo.image.startsWith('data:image/png'), `the map draws ${svgInfo.all} elements (${svgInfo.rects} rectangles)`);
    const px = await page.evaluate((src) => new Promise((res) => { const im = new Image(); im.onload = () => res([im.width, im.height]); im.src = src; }), svgInfo.image);
    check(px[0] === 200 && px[1] === 200, `the cell image is ${px}, not 2 × 100 half-cells a side`);
    // The numbers: nodes against the CLI's least damped mode.
    const table = page.locator('#map-table');
    check(await table.getAttribute('data-rows') === '10201' && await table.locator('tbody tr').count() === 500, 'the points table does not show 500 of its 10201 rows');
    await page.click('#map-out details.map-points summary');
    const csv = await download(page, page.locator('#map-out .table-block button:has-text("CSV")'));
    const { rows } = csvParts(csv.bytes.toString('utf8'));
    check(rows.length === 10202, `the map CSV has ${rows.length} lines`);
    for (const k of [0, 5050, 10200, 3333]) {
      const [mu, th0, d] = rows[1 + k].map(Number);
      const cli = cliReport(['--preset', 'hover', '--method', 'rk4', '--steps', '32', '--mu', String(mu), '--th0', String(th0)]);
      const least = Math.max(...cli.modes.map((m) => m.damping));
      check(Math.abs(d - least) < 1e-9, `map node ${k} (μ ${mu}, θ0 ${th0}): ${d} against the CLI's ${least}`);
    }
    console.log(`      ${partials.length} partial pictures; the longest main-thread task ${(await page.evaluate(() => window.longest)).toFixed(0)} ms (logged, not tested)`);
    await shot(page, 'map-101');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'mode shapes: the phasor table equals the CLI\'s shapes, one phasor figure per mode with an arrow per drawn component'({ browser, url }) {
    const amp = (z) => Math.hypot(z.re, z.im);
    const deg = (z) => (Math.atan2(z.im, z.re) * 180) / Math.PI;
    const MIN_DRAWN = 0.01;
    const seen = [];
    // One blade, three blades, and two flap-only blades.
    for (const [preset, blades] of [['paper-nearest', null], ['paper-3-blade', null], ['classic-flap', 2]]) {
      const expected = cliReport(['--preset', preset, ...(blades ? ['--blades', String(blades)] : [])]);
      const { page, context, problems } = await openPage(browser, url, { hash: `#v=1&view=result&preset=${preset}${blades ? `&blades=${blades}` : ''}` });
      check((await resultDone(page)).startsWith('Done'), `${preset}: the Result view did not compute`);
      check(expected.config.blades === (blades ?? expected.config.blades) && (await pageReport(page)).config.blades === expected.config.blades, `${preset}: the page did not take the blades`);
      const n = expected.config.blades;
      const rows = await page.locator('#mode-shapes tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
      check(rows.length === expected.modes.length * n, `${preset}: the shapes table has ${rows.length} rows for ${expected.modes.length} modes × ${n} blades`);
      let largest = 0;
      // Identical blades' copies of a mode may come in another order in the page (their
      // exponents agree to rounding): each page mode is matched to the CLI's by its name.
      const pageModes = (await pageReport(page)).modes;
      const match = (i) => expected.modes.find((x) => x.name === pageModes[i].name && Math.abs(x.damping - pageModes[i].damping) < 1e-8) ?? expected.modes[i];
      expected.modes.map((_, i) => match(i)).forEach((m, i) => m.shape.forEach((b, j) => {
        const r = rows[i * n + j];
        check(Number(r[0]) === i + 1 && r[1] === m.dof && Number(r[2]) === j + 1, `${preset}: row ${i * n + j + 1} is ${r.slice(0, 3)}, not mode ${i + 1} (${m.dof}) blade ${j + 1}`);
        for (const [dof, col] of [['flap', 3], ['lag', 5]]) {
          const z = b[dof];
          if (z === null) { check(r[col] === '—' && r[col + 1] === '—', `${preset}: mode ${i + 1} blade ${j + 1} has no ${dof}, the table shows ${r[col]}, ${r[col + 1]}`); continue; }
          const d = Math.abs(Number(r[col]) - amp(z));
          largest = Math.max(largest, d);
          check(d <= 1e-6, `${preset}: mode ${i + 1} blade ${j + 1}: |${dof}| ${r[col]} in the page, ${amp(z)} from the CLI`);
          if (amp(z) === 0) check(r[col + 1] === '—', `${preset}: a still ${dof} has the phase ${r[col + 1]}`);
          else if (amp(z) > 1e-9) {
            const dp = Math.abs(((Number(r[col + 1]) - deg(z) + 540) % 360) - 180);
            largest = Math.max(largest, dp);
            check(dp <= 1e-6, `${preset}: mode ${i + 1} blade ${j + 1}: arg ${dof} ${r[col + 1]}° in the page, ${deg(z)}° from the CLI`);
          }
        }
      }));
      // One phasor figure per mode, described; one arrow per component drawn, flap and lag
      // told apart by line and head as well as colour, each labelled by its blade.
      const figs = page.locator('#shapes figure.phasor-figure');
      check(await figs.count() === expected.modes.length, `${preset}: ${await figs.count()} phasor figures for ${expected.modes.length} modes`);
      for (const [i, m] of expected.modes.map((_, k) => match(k)).entries()) {
        const fig = figs.nth(i);
        const want = (dof) => m.shape.filter((b) => b[dof] && amp(b[dof]) >= MIN_DRAWN).length;
        const drawn = await fig.evaluate((f) => ({
          flap: f.querySelectorAll('svg g.phasor-arrow.flap').length,
          lag: f.querySelectorAll('svg g.phasor-arrow.lag').length,
          dashedFlap: f.querySelectorAll('g.phasor-arrow.flap line[stroke-dasharray]').length,
          solidLag: [...f.querySelectorAll('g.phasor-arrow.lag line')].filter((l) => !l.getAttribute('stroke-dasharray')).length,
          openFlap: [...f.querySelectorAll('g.phasor-arrow.flap polygon')].filter((p) => p.getAttribute('fill') === '#fff').length,
          labels: [...f.querySelectorAll('g.phasor-arrow')].map((g) => `${g.classList[1]}:${g.dataset.blade}:${g.querySelector('text').textContent}`),
          summary: document.getElementById(f.getAttribute('aria-describedby'))?.textContent ?? '',
          details: f.getAttribute('aria-details'),
        }));
        check(drawn.flap === want('flap') && drawn.lag === want('lag'), `${preset} mode ${i + 1}: ${drawn.flap} flap and ${drawn.lag} lag arrows, ${want('flap')} and ${want('lag')} expected`);
        check(drawn.dashedFlap === 0 && drawn.solidLag === 0 && drawn.openFlap === 0, `${preset} mode ${i + 1}: flap and lag arrows differ only by colour`);
        for (const l of drawn.labels) {
          const [dof, blade, text] = l.split(':');
          check(text === `${dof === 'flap' ? 'β' : 'ζ'}${blade}`, `${preset} mode ${i + 1}: an arrow of ${dof} of blade ${blade} is labelled "${text}"`);
        }
        check(drawn.summary.startsWith(`Mode ${i + 1} (${m.dof})`) && drawn.details === 'mode-shapes', `${preset} mode ${i + 1}: summary "${drawn.summary}", details ${drawn.details}`);
      }
      seen.push(`${preset}: ${expected.modes.length} modes, largest |page − CLI| ${largest.toExponential(1)}`);
      check(problems.length === 0, problems.join('\n'));
      await context.close();
    }
    console.log(`      ${seen.join('; ')}`);
  },

  async 'mode names and multiblade shares in Result equal the CLI (coupled 4-blade hover, paper-4-blade)'({ browser, url }) {
    for (const preset of ['inflow-4-blade-hover', 'paper-4-blade']) {
      const expected = cliReport(['--preset', preset, '--method', 'dop853', '--tol', '1e-12']);
      const { page, context, problems } = await openPage(browser, url, { hash: `#v=1&view=result&preset=${preset}&method=dop853&acc=tol&tol=1e-12` });
      check((await resultDone(page)).startsWith('Done'), `${preset}: the Result view did not compute: ${await page.locator('#result-error').textContent()}`);
      const got = await pageReport(page);
      const header = await page.locator('#modes thead th').allTextContents();
      const col = (label) => header.findIndex((h) => h.startsWith(label)) + 1;
      check(col('name') > 0 && col('multiblade shares') > 0, `${preset}: the modes table's columns: ${header}`);
      const names = await page.locator(`#modes tbody tr td:nth-child(${col('name')})`).allTextContents();
      const shares = await page.locator(`#modes tbody tr td:nth-child(${col('multiblade shares')})`).allTextContents();
      check(names.length === expected.modes.length, `${preset}: ${names.length} rows, the CLI ${expected.modes.length} modes`);
      // Identical blades' copies of one mode share a multiplier to rounding, so their order
      // is the eigen-solver's: modes are matched by name, each name once.
      const byName = (modes) => new Map(modes.map((m) => [m.name, m]));
      const cli = byName(expected.modes);
      check(cli.size === expected.modes.length, `${preset}: the CLI names two modes alike: ${expected.modes.map((m) => m.name)}`);
      check(JSON.stringify([...names].sort()) === JSON.stringify([...cli.keys()].sort()), `${preset}: page names ${names}\nCLI names ${[...cli.keys()]}`);
      for (const [i, m] of got.modes.entries()) {
        const e = cli.get(m.name);
        check(e && names[i] === m.name, `${preset}: row ${i + 1} shows "${names[i]}", the report "${m.name}"`);
        check(Math.abs(m.damping - e.damping) < 1e-9, `${preset} ${m.name}: damping ${m.damping} against ${e.damping}`);
        const keys = Object.keys(e.multiblade);
        check(JSON.stringify(Object.keys(m.multiblade)) === JSON.stringify(keys), `${preset} ${m.name}: components ${Object.keys(m.multiblade)} against ${keys}`);
        for (const k of keys) check(Math.abs(m.multiblade[k] - e.multiblade[k]) < 1e-6, `${preset} ${m.name}: ${k} ${m.multiblade[k]} against ${e.multiblade[k]}`);
        // The cell: the largest shares (≥ 0.05), two decimals, as the CLI's.
        const top = Object.entries(e.multiblade).filter(([, v]) => v >= 0.05).sort((a, b) => b[1] - a[1]).slice(0, 3);
        for (const [k, v] of top) check(shares[i].includes(`${k} ${v.toFixed(2)}`), `${preset} ${m.name}: the shares cell "${shares[i]}" lacks ${k} ${v.toFixed(2)}`);
      }
      if (preset === 'paper-4-blade') {
        for (const dof of ['flap', 'lag']) {
          for (const part of ['collective', 'differential', 'progressive (1c/1s)', 'regressive (1c/1s)']) {
            check(names.some((n) => n.startsWith(`${dof} ${part}`)), `${preset}: no "${dof} ${part}" mode among ${names}`);
          }
        }
      } else {
        check(names.filter((n) => n.startsWith('inflow')).length === 2, `${preset}: inflow modes among ${names}`);
      }
      check(problems.length === 0, problems.join('\n'));
      await context.close();
    }
  },

  async 'the cyclic scheme is in the select; a coupled preset computed with it equals the CLI (cyclic and full revolution) to 1e-9'({ browser, url }) {
    const args = ['--preset', 'inflow-4-blade-mu0.3', '--method', 'dop853', '--tol', '1e-12'];
    const full = cliReport(args);
    const cyclic = cliReport([...args, '--scheme', 'cyclic']);
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=model&preset=inflow-4-blade-mu0.3&method=dop853&acc=tol&tol=1e-12' });
    const schemes = await page.locator('#f-scheme option').evaluateAll((os) => os.map((o) => o.value));
    check(schemes.includes('cyclic') && schemes.includes('cyclic-n-pass'), `the scheme select offers ${schemes.join(', ')}`);
    await page.selectOption('#f-scheme', 'cyclic');
    check(page.url().includes('scheme=cyclic'), `the link lacks the scheme: ${page.url()}`);
    await page.click('#compute');
    check((await resultDone(page)).startsWith('Done'), `the Result view did not compute: ${await page.locator('#result-error').textContent()}`);
    const got = await pageReport(page);
    check(got.n === 19 && got.config.scheme === 'cyclic', `n = ${got.n}, scheme = ${got.config.scheme}`);
    const dc = compareExponents(got.exponents, cyclic.exponents, EXPONENT_TOL, 'cyclic, page against CLI');
    const df = compareExponents(got.exponents, full.exponents, EXPONENT_TOL, 'cyclic page against the full-revolution CLI');
    console.log(`      largest |page - CLI cyclic| = ${dc.toExponential(2)}, |page - CLI full revolution| = ${df.toExponential(2)}`);
    check(got.stats.a_evaluations * 3 < full.stats.a_evaluations, `A evaluations: ${got.stats.a_evaluations} cyclic, ${full.stats.a_evaluations} full`);
    check(got.modes.every((m) => typeof m.passage_frequency === 'number'), 'a cyclic mode lacks its passage frequency');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'a coupled sweep and map draw the uncoupled rotor beside on request, its numbers the CLI\'s with --inflow none'({ browser, url }) {
    const base = '#v=1&view=sweep&preset=inflow-4-blade-mu0.3&s1=kz&s1a=-0.4&s1b=0.4&s1n=5';
    const cliSweep = (extra) => JSON.parse(execFileSync(CLI, ['study', 'sweep', '--preset', 'inflow-4-blade-mu0.3', ...extra, '--json'], { encoding: 'utf8', timeout: 240_000 }));
    const line = ['--param', 'kz', '--from', '-0.4', '--to', '0.4', '--points', '5'];
    const [none, dynamic] = [cliSweep([...line, '--inflow', 'none']), cliSweep(line)];
    const { page, context, problems } = await openPage(browser, url, { hash: `${base}&su=on` });
    await page.waitForFunction(() => /^5 points in/.test(document.getElementById('sweep-status').textContent), null, { timeout: 240_000 });
    check(await page.locator('#sweep-uncoupled').isChecked() && await page.locator('#sweep-uncoupled').isEnabled(), 'the checkbox is not checked and enabled');
    const { rows } = csvParts((await download(page, page.locator('#view-sweep .table-block[data-name="sweep-kz"] button:has-text("CSV")'))).bytes.toString('utf8'));
    const col = (k) => { const i = rows[0].indexOf(k); check(i >= 0, `the CSV lacks ${k}: ${rows[0]}`); return rows.slice(1).map((r) => Number(r[i])); };
    const [um, cm, ul, uf] = ['uncoupled_max_damping', 'max_damping', 'uncoupled_lag_damping', 'uncoupled_flap_damping'].map(col);
    let worst = 0;
    for (let i = 0; i < 5; i++) {
      const near = (v) => Math.min(...none.points[i].exponents.map((e) => Math.abs(e.re - v)));
      worst = Math.max(worst, Math.abs(um[i] - none.points[i].margin), near(ul[i]), near(uf[i]));
      check(Math.abs(cm[i] - dynamic.points[i].margin) < 1e-9, `coupled max Re η at point ${i}: ${cm[i]} against the CLI's ${dynamic.points[i].margin}`);
      check(Math.abs(uf[i] - ul[i]) > 0.1, `the uncoupled flap and lag columns are one mode at point ${i}: ${uf[i]}, ${ul[i]}`);
    }
    check(worst < 1e-9, `the uncoupled curve differs from the CLI's --inflow none by ${worst}`);
    check(Math.abs(um[0] - cm[0]) > 1e-5, `the uncoupled and coupled margins are the same at kz = -0.4: ${um[0]}, ${cm[0]}`);
    console.log(`      uncoupled columns within ${worst.toExponential(2)} of the CLI; max Re η at kz = -0.4: coupled ${cm[0]}, uncoupled ${um[0]}`);
    const boundary = await page.locator('#sweep-boundary').textContent();
    check((boundary.match(/kz ≈ [0-9.]+ \(stable → unstable\)/g) ?? []).length === 2 && boundary.includes('uncoupled rotor (inflow none'), `the boundary text does not give both boundaries: "${boundary}"`);
    // The lag1 chart's SVG draws both, each in its own stroke and dash, both named.
    const svgText = (await download(page, page.locator('#view-sweep figure.chart[data-name="sweep-kz-lag1-damping"] button:has-text("SVG")'))).bytes.toString('utf8');
    const attr = (tag, a) => new RegExp(`\\s${a}="([^"]*)"`).exec(tag)?.[1] ?? '';
    const lines = (svgText.match(/<polyline[^>]*>/g) ?? []).map((t) => `${attr(t, 'stroke')}|${attr(t, 'stroke-dasharray')}`);
    check(lines.length === 2 && lines[0] !== lines[1] && svgText.includes('lag mode, uncoupled (inflow none)'), `the lag1 chart SVG: ${lines} ${svgText.includes('uncoupled')}`);
    // Off: the key leaves the link, the columns go.
    await page.uncheck('#sweep-uncoupled');
    check(!page.url().includes('su='), `the link keeps su: ${page.url()}`);
    // The map, with the uncoupled boundary over it.
    await page.goto(`${url}${base}&su=on&sv=map&mx=kz&mxa=-0.4&mxb=0.4&mxn=3&my=mu&mya=0.2&myb=0.3&myn=2`);
    await page.waitForFunction(() => /^6 points in .*uncoupled/.test(document.getElementById('map-status').textContent), null, { timeout: 240_000 });
    const map = cliSweep(['--param', 'kz', '--from', '-0.4', '--to', '0.4', '--points', '3', '--param2', 'mu', '--from2', '0.2', '--to2', '0.3', '--points2', '2', '--inflow', 'none']);
    await page.locator('#view-sweep details.map-points summary').click();
    const mrows = csvParts((await download(page, page.locator('#view-sweep .table-block[data-name="map-kz-mu"] button:has-text("CSV")'))).bytes.toString('utf8')).rows;
    const [ix, iy, iu] = ['kz', 'mu', 'uncoupled_max_damping'].map((k) => mrows[0].indexOf(k));
    let mworst = 0;
    for (const r of mrows.slice(1)) {
      const pt = map.points.find((q) => Math.abs(q.values[0] - Number(r[ix])) < 1e-12 && Math.abs(q.values[1] - Number(r[iy])) < 1e-12);
      check(pt, `no CLI point at kz = ${r[ix]}, mu = ${r[iy]}`);
      if (pt) mworst = Math.max(mworst, Math.abs(Number(r[iu]) - pt.margin));
    }
    check(mrows.length === 7 && mworst < 1e-9, `the map's uncoupled column: ${mrows.length - 1} rows, within ${mworst} of the CLI`);
    const dashed = await page.locator('#view-sweep figure[data-name="stability-map"] svg path.map-boundary-uncoupled').evaluate((p) => (p.getAttribute('d').match(/M/g) ?? []).length).catch(() => 0);
    check(dashed >= 1, `the map draws ${dashed} segments of the uncoupled boundary`);
    const mapSvg = (await download(page, page.locator('#view-sweep figure[data-name="stability-map"] button:has-text("SVG")'))).bytes.toString('utf8');
    check(mapSvg.includes('map-boundary-uncoupled') && mapSvg.includes('uncoupled (inflow none)'), 'the map SVG lacks the uncoupled boundary or its legend');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'Paper: beyond the paper, the coupled rotor calibrated in four schemes, its counts the CLI\'s'({ browser, url }) {
    const cli = JSON.parse(execFileSync(CLI, ['study', 'coupled', '--methods', 'rk4,dopri5,hamming', '--json'], { encoding: 'utf8', timeout: 240_000 }));
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=model' });
    await page.click('#tab-paper');
    await page.click('#coupled-run');
    await page.waitForFunction(() => /^Computed in/.test(document.getElementById('coupled-status').textContent), null, { timeout: 600_000 });
    const status = await page.locator('#coupled-status').textContent();
    check(!/failed/.test(status), `status: "${status}"`);
    const head = await page.locator('#coupled-data thead th').allTextContents();
    const rows = await page.locator('#coupled-data tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
    const col = (re) => head.findIndex((t) => re.test(t));
    const [im, is, ist, ia, ifig] = [/^method/, /^scheme/, /^steps/, /^A evals/, /^sig\. fig\./].map(col);
    const methods = await page.locator('#f-method option').count() - 1;
    check(rows.length === 4 * methods, `${rows.length} rows for ${methods} methods in 4 schemes`);
    for (const r of rows) check(Number(r[ifig]) >= 3, `${r[im]} ${r[is]}: ${r[ifig]} figures`);
    // Steps and A evaluations are counts: the page's equal the CLI's, method by method.
    let compared = 0;
    for (const row of cli.rows) {
      for (const c of row.cells) {
        const r = rows.find((x) => x[im] === row.method && x[is] === c.scheme);
        check(r && Number(r[ist]) === c.steps && Number(r[ia]) === c.a_evaluations, `${row.method} ${c.scheme}: page ${r?.[ist]} steps, ${r?.[ia]} A evaluations; CLI ${c.steps}, ${c.a_evaluations}`);
        compared += 1;
      }
    }
    check(compared === 12, `${compared} cells compared`);
    const findings = await page.locator('#coupled-findings').textContent();
    check(findings.includes('121 nonzeros of 361') && findings.includes('40 of 256'), `the findings lack the nonzeros: ${findings}`);
    const d = Number(/differ by (\d(?:\.\d+)?e[+-]?\d+)/.exec(findings)?.[1]);
    check(d < 1e-10, `cyclic against full revolution: ${d}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'the trim table states what the trim was solved to and its bound on the exponent error, as the CLI'({ browser, url }) {
    const expected = cliReport(['--preset', 'propulsive-trim']);
    const { page, context, problems } = await openPage(browser, url);
    await page.selectOption('#f-preset', 'propulsive-trim');
    await page.click('#compute');
    const status = await resultDone(page);
    check(status.startsWith('Done'), `the Result view says "${status}"`);
    const cell = async (q) => (await page.locator('#view-result tr', { hasText: q }).first().locator('td').nth(1).textContent()).trim();
    const tol = Number(await cell('orbit and trim solved to'));
    const bound = Number(await cell('exponent error from the trim'));
    check(tol === expected.trim.tolerance, `solved to ${tol} in the page, ${expected.trim.tolerance} from the CLI`);
    // At the tightest trim the bound's inputs (shooting and trim residuals near 1e-13) are
    // rounding-level and differ between the native and the wasm build in their last digits.
    check(expected.trim.bound && Math.abs(bound - expected.trim.bound.bound) <= 1e-3 * expected.trim.bound.bound, `bound ${bound} in the page, ${expected.trim.bound?.bound} from the CLI`);
    check(bound > 0 && bound < 1e-9, `the tightest trim's bound is ${bound}, not between 0 and 1e-9`);
    console.log(`      solved to ${tol}, exponent error from the trim ≤ ${bound}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'a map at a loose tolerance draws the points it cannot tell in their own colour, with a legend, as the CLI counts them'({ browser, url }) {
    const grid = ['--param', 'mu', '--from', '0.3', '--to', '0.4', '--points', '3', '--param2', 'th0', '--from2', '0.18', '--to2', '0.22', '--points2', '3'];
    const cli = JSON.parse(execFileSync(CLI, ['study', 'sweep', '--preset', 'paper-nearest', '--method', 'dopri5', '--tol', '1e-2', ...grid, '--json'], { encoding: 'utf8', timeout: 120_000 }));
    const open = cli.points.filter((p) => Math.abs(p.margin) <= p.margin_error).length;
    check(open > 0 && cli.points.every((p) => p.margin_error > 0), `the CLI's points: ${open} undecided of ${cli.points.length}`);
    const hash = '#v=1&view=sweep&preset=paper-nearest&method=dopri5&acc=tol&tol=1e-2&sv=map&mx=mu&mxa=0.3&mxb=0.4&mxn=3&my=th0&mya=0.18&myb=0.22&myn=3';
    const { page, context, problems } = await openPage(browser, url, { hash });
    await page.waitForFunction(() => /^9 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 120_000 });
    const summary = await page.locator('#map-summary').textContent();
    check(summary.includes(`${open} cannot tell at this accuracy`), `the summary: "${summary}" (the CLI: ${open})`);
    check(await page.locator('#view-sweep svg.stabmap .map-undecided-key').count() === 1, 'no legend for the undecided colour');
    const fills = await page.locator('#view-sweep svg.stabmap rect[fill="rgb(204,187,68)"]').count();
    // The legend's swatch is one of them.
    check(fills === open + 1, `${fills - 1} cells drawn undecided, the CLI has ${open}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'a map trimmed to what 3 figures need keeps them against the CLI\'s tightest, and says so'({ browser, url }) {
    const grid = ['--param', 'mu', '--from', '0.2', '--to', '0.35', '--points', '4', '--param2', 'th0', '--from2', '0.2', '--to2', '0.28', '--points2', '3'];
    const cli = (extra) => JSON.parse(execFileSync(CLI, ['study', 'sweep', '--preset', 'paper-5-blade', '--trim', 'moment-propulsive', '--method', 'dop853', '--tol', '1e-9', ...grid, ...extra, '--json'], { encoding: 'utf8', timeout: 240_000 }));
    const [tight, loose] = [cli([]), cli(['--trim-figures', '3'])];
    const base = '#v=1&view=sweep&preset=paper-5-blade&trim=moment-propulsive&method=dop853&acc=tol&tol=1e-9&sv=map&mx=mu&mxa=0.2&mxb=0.35&mxn=4&my=th0&mya=0.2&myb=0.28&myn=3';
    const { page, context, problems } = await openPage(browser, url, { hash: `${base}&mf=3` });
    await page.waitForFunction(() => /^12 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 240_000 });
    const status = await page.locator('#map-status').textContent();
    check(status.includes('what 3 figures of the damping need') && (await page.locator('#map-figures').inputValue()) === '3', `the map's status or setting: "${status}"`);
    const rowsOf = async () => {
      await page.locator('#view-sweep details.map-points summary').click();
      const r = csvParts((await download(page, page.locator('#view-sweep .table-block[data-name="map-mu-th0"] button:has-text("CSV")'))).bytes.toString('utf8')).rows;
      await page.locator('#view-sweep details.map-points summary').click();
      return r;
    };
    const compare = (rows, ref) => {
      const [ix, iy, id] = ['mu', 'th0', 'max_damping'].map((k) => rows[0].indexOf(k));
      let worst = 0;
      for (const r of rows.slice(1)) {
        const pt = ref.points.find((q) => Math.abs(q.values[0] - Number(r[ix])) < 1e-12 && Math.abs(q.values[1] - Number(r[iy])) < 1e-12);
        check(pt, `no CLI point at mu = ${r[ix]}, th0 = ${r[iy]}`);
        if (pt) worst = Math.max(worst, Math.abs(Number(r[id]) - pt.margin) / Math.abs(pt.margin));
      }
      return worst;
    };
    const rows = await rowsOf();
    const [vsTight, vsLoose] = [compare(rows, tight), compare(rows, loose)];
    // Each point says what its trim was solved to (looser than the tightest, 1e-12).
    const tols = rows.slice(1).map((r) => Number(r[rows[0].indexOf('trim_tolerance')]));
    check(tols.length === 12 && tols.every((t) => t > 1e-12 && t <= 1e-5), `the points' trim tolerances: ${tols}`);
    // And how each was checked: an uncoupled rotor's points each with their own bound
    // (docs/trim.md §7).
    const checkedWith = rows.slice(1).map((r) => r[rows[0].indexOf('trim_checked')]);
    check(checkedWith.every((c) => c === 'own bound') && !status.includes('checked with the bound coefficients'), `the points' checks: ${checkedWith} / "${status}"`);
    // Three figures: within half a unit of the third of the tightest trim's damping; not the
    // tightest's numbers themselves (else the setting did nothing).
    check(rows.length === 13 && vsTight <= 0.5e-3 && vsTight > 1e-12, `3 figures: ${rows.length - 1} rows, ${vsTight} from the tightest`);
    check(vsLoose <= 0.5e-3, `3 figures: ${vsLoose} from the CLI's --trim-figures 3`);
    // Back to the tightest: the key leaves the link and the map is the CLI's tightest.
    await page.selectOption('#map-figures', 'tight');
    await page.click('#map-run');
    await page.waitForFunction(() => /^12 points in/.test(document.getElementById('map-status').textContent) && !/figures/.test(document.getElementById('map-status').textContent), null, { timeout: 240_000 });
    check(!page.url().includes('mf='), `the link keeps mf: ${page.url()}`);
    const tightWorst = compare(await rowsOf(), tight);
    check(tightWorst < 1e-9, `the tightest map is ${tightWorst} from the CLI's`);
    console.log(`      3 figures: ${vsTight.toExponential(2)} from the tightest, ${vsLoose.toExponential(2)} from the CLI's; tightest ${tightWorst.toExponential(2)}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'Result: the first screen at once, the blocks below it built when scrolled to, idle or printed, each with its own Compute\'s numbers'({ browser, url }) {
    // The page's idle callbacks are held here and run when the test says.
    const init = () => {
      let id = 0;
      window.heldIdle = new Map();
      window.requestIdleCallback = (f) => { window.heldIdle.set(++id, f); return id; };
      window.cancelIdleCallback = (k) => { window.heldIdle.delete(k); };
    };
    const base = '#v=1&view=result&preset=paper-5-blade&acc=tol&tol=1e-10';
    const { page, context, problems } = await openPage(browser, url, { hash: base, init });
    // Drawn: the modes table (built at once) shows the CLI's least damped mode.
    const drawn = (want) => page.waitForFunction((w) => {
      const td = document.querySelector('#modes tbody tr td:nth-child(3)');
      return /^Done/.test(document.getElementById('result-status').textContent) && td && Math.abs(Number(td.textContent) - w) < 1e-8;
    }, want.modes[0].damping, { timeout: 120_000 });
    const state = () => page.evaluate(() => ({
      complete: document.getElementById('result-body').dataset.complete,
      busy: document.querySelectorAll('#result-body [aria-busy="true"]').length,
      waiting: [...document.querySelectorAll('#result-body .pending-block')].map((e) => e.dataset.part),
      ftm: !!document.getElementById('ftm'), raw: !!document.getElementById('raw-json'), held: window.heldIdle.size,
    }));
    // The FTM table's cells (6 figures) against a report's Φ(2π), and the raw JSON's exponents.
    const sameNumbers = async (want, what) => {
      const cells = await page.locator('#ftm tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].slice(1).map((c) => Number(c.textContent))));
      const n = want.n;
      check(cells.length === n && cells.every((r) => r.length === n), `${what}: the FTM table is ${cells.length}×${cells[0]?.length}, not ${n}×${n}`);
      cells.forEach((r, i) => r.forEach((v, j) => { const w = want.ftm[i * n + j]; check(Math.abs(v - w) <= 1e-5 * Math.abs(w) + 1e-12, `${what}: Φ[${i + 1}][${j + 1}] is ${v} in the page, ${w} from the CLI`); }));
      compareExponents((await pageReport(page)).exponents, want.exponents, 1e-9, `${what}: the raw JSON`);
      check(await page.locator('#shapes figure.phasor-figure').count() === want.modes.length, `${what}: not one phasor figure per mode`);
    };
    const first = cliReport(['--preset', 'paper-5-blade', '--tol', '1e-10']);
    await drawn(first);
    let s = await state();
    check(s.complete === 'false' && s.held >= 1 && !s.ftm && !s.raw && s.waiting.includes('ftm') && s.waiting.includes('raw') && s.busy === s.waiting.length,
      `a whole report before the page was idle: ${JSON.stringify(s)}, not the first screen with the FTM and the JSON waiting, busy`);
    // Scrolled to (no idle callback run): the FTM is built, the checks far above it wait (the
    // mode shapes, next to the first screen below the modes table, may be built already).
    await page.evaluate(() => document.querySelector('.pending-block[data-part="ftm"]').scrollIntoView());
    await page.locator('#ftm').waitFor({ state: 'attached', timeout: 30_000 });
    s = await state();
    check(s.complete === 'false' && s.waiting.includes('checks') && !s.waiting.includes('ftm'), `after scrolling to the FTM: ${JSON.stringify(s)}`);
    // Printed: everything is built first.
    const printed = await page.evaluate(() => { dispatchEvent(new Event('beforeprint')); return document.getElementById('result-body').dataset.complete; });
    s = await state();
    check(printed === 'true' && s.busy === 0 && s.waiting.length === 0, `before printing the report is not whole: ${JSON.stringify(s)}`);
    await sameNumbers(first, 'paper-5-blade');
    // Another μ, the same size: the blocks below are the previous report's, marked busy,
    // until the page is idle; the animation off screen is drawn when scrolled to.
    await page.evaluate(() => scrollTo(0, 0));
    const frames = Number(await page.locator('#rotor canvas').getAttribute('data-frames'));
    const second = cliReport(['--preset', 'paper-5-blade', '--tol', '1e-10', '--mu', '0.3']);
    await page.evaluate((h) => { location.hash = h; }, `${base}&p.mu=0.3`);
    await drawn(second);
    s = await state();
    // Of the six blocks below the first screen, the mode shapes (within a quarter screen of it,
    // below the modes table) may be built at once; the others are the previous report's, busy.
    check(s.complete === 'false' && s.ftm && s.raw && s.busy >= 5 && s.held >= 1, `μ = 0.3 drawn: ${JSON.stringify(s)}, not the previous blocks marked busy`);
    check(Number(await page.locator('#rotor canvas').getAttribute('data-frames')) === frames, 'the animation was drawn off screen');
    const ran = await page.evaluate(() => {
      let k = 0;
      while (window.heldIdle.size && k < 100) for (const [id, f] of [...window.heldIdle]) { window.heldIdle.delete(id); f({ timeRemaining: () => 50, didTimeout: false }); k++; }
      return k;
    });
    s = await state();
    check(s.complete === 'true' && s.busy === 0 && ran >= 5, `after ${ran} idle callbacks: ${JSON.stringify(s)}`);
    await sameNumbers(second, 'μ = 0.3');
    await page.locator('#rotor canvas').scrollIntoViewIfNeeded();
    await page.waitForFunction((f) => Number(document.querySelector('#rotor canvas').dataset.frames) > f, frames, { timeout: 30_000 });
    // A third μ with the animation off screen: printing draws it.
    await page.evaluate(() => scrollTo(0, 0));
    const before = Number(await page.locator('#rotor canvas').getAttribute('data-frames'));
    await page.evaluate((h) => { location.hash = h; }, `${base}&p.mu=0.35`);
    await page.waitForFunction((w) => {
      const td = document.querySelector('#modes tbody tr td:nth-child(3)');
      return /^Done/.test(document.getElementById('response-status').textContent) && td && Math.abs(Number(td.textContent) - w) > 1e-6;
    }, second.modes[0].damping, { timeout: 120_000 });
    const printedFrames = await page.evaluate(() => {
      const c = document.querySelector('#rotor canvas');
      const off = Number(c.dataset.frames);
      dispatchEvent(new Event('beforeprint'));
      return [off, Number(c.dataset.frames)];
    });
    check(printedFrames[0] === before && printedFrames[1] === before + 1, `the animation off screen: ${printedFrames[0] - before} frames drawn before printing, ${printedFrames[1] - printedFrames[0]} for it`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'a coupled rotor\'s map trimmed to what 3 figures need keeps them against the CLI\'s tightest'({ browser, url }) {
    const grid = ['--param', 'mu', '--from', '0.25', '--to', '0.35', '--points', '3', '--param2', 'th0', '--from2', '0.2', '--to2', '0.24', '--points2', '2'];
    const cli = (extra) => JSON.parse(execFileSync(CLI, ['study', 'sweep', '--preset', 'inflow-4-blade-mu0.3', '--method', 'dop853', '--tol', '1e-9', ...grid, ...extra, '--json'], { encoding: 'utf8', timeout: 240_000 }));
    const [tight, loose] = [cli([]), cli(['--trim-figures', '3'])];
    const hash = '#v=1&view=sweep&preset=inflow-4-blade-mu0.3&method=dop853&acc=tol&tol=1e-9&sv=map&mx=mu&mxa=0.25&mxb=0.35&mxn=3&my=th0&mya=0.2&myb=0.24&myn=2&mf=3';
    const { page, context, problems } = await openPage(browser, url, { hash });
    await page.waitForFunction(() => /^6 points in .*3 figures/.test(document.getElementById('map-status').textContent), null, { timeout: 240_000 });
    await page.locator('#view-sweep details.map-points summary').click();
    const rows = csvParts((await download(page, page.locator('#view-sweep .table-block[data-name="map-mu-th0"] button:has-text("CSV")'))).bytes.toString('utf8')).rows;
    const [ix, iy, id] = ['mu', 'th0', 'max_damping'].map((k) => rows[0].indexOf(k));
    const worst = (ref) => Math.max(...rows.slice(1).map((r) => {
      const pt = ref.points.find((q) => Math.abs(q.values[0] - Number(r[ix])) < 1e-12 && Math.abs(q.values[1] - Number(r[iy])) < 1e-12);
      return pt ? Math.abs(Number(r[id]) - pt.margin) / Math.abs(pt.margin) : Infinity;
    }));
    const [vsTight, vsLoose] = [worst(tight), worst(loose)];
    check(rows.length === 7 && vsTight <= 0.5e-3 && vsTight > 1e-12, `coupled, 3 figures: ${rows.length - 1} rows, ${vsTight} from the tightest`);
    check(vsLoose <= 0.5e-3, `coupled, 3 figures: ${vsLoose} from the CLI's --trim-figures 3`);
    console.log(`      coupled, 3 figures: ${vsTight.toExponential(2)} from the tightest, ${vsLoose.toExponential(2)} from the CLI's`);
    // A cyclic coupled map: every point's trim checked with its own bound on its own FTM's
    // exponents, within half a unit of the third figure of the tightest trim.
    {
      const g = ['--param', 'mu', '--from', '0.25', '--to', '0.35', '--points', '5', '--param2', 'wz', '--from2', '1.2', '--to2', '1.3', '--points2', '2'];
      const ref = JSON.parse(execFileSync(CLI, ['study', 'sweep', '--preset', 'inflow-4-blade-mu0.3', '--method', 'dverk', '--scheme', 'cyclic', '--tol', '0.0195', ...g, '--json'], { encoding: 'utf8', timeout: 240_000 }));
      await page.goto(`${url}#v=1&view=sweep&preset=inflow-4-blade-mu0.3&method=dverk&scheme=cyclic&acc=tol&tol=0.0195&sv=map&mx=mu&mxa=0.25&mxb=0.35&mxn=5&my=wz&mya=1.2&myb=1.3&myn=2&mf=3`);
      await page.waitForFunction(() => /^10 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 240_000 });
      const st = await page.locator('#map-status').textContent();
      await page.locator('#view-sweep details.map-points summary').click();
      const cr = csvParts((await download(page, page.locator('#view-sweep .table-block[data-name="map-mu-wz"] button:has-text("CSV")'))).bytes.toString('utf8')).rows;
      const [cx, cy, cd, cc] = ['mu', 'wz', 'max_damping', 'trim_checked'].map((k) => cr[0].indexOf(k));
      const far = Math.max(...cr.slice(1).map((r) => {
        const pt = ref.points.find((q) => Math.abs(q.values[0] - Number(r[cx])) < 1e-12 && Math.abs(q.values[1] - Number(r[cy])) < 1e-12);
        return pt ? Math.abs(Number(r[cd]) - pt.margin) / Math.abs(pt.margin) : Infinity;
      }));
      const words = cr.slice(1).map((r) => r[cc]);
      check(cr.length === 11 && far <= 0.5e-3 && far > 1e-12, `cyclic coupled map, 3 figures: ${cr.length - 1} rows, ${far} from the tightest`);
      check(words.includes('own bound') && words.every((w) => w === 'own bound' || w === 'none (tightest trim)'), `cyclic coupled map: ${words}`);
      check(!st.includes('neighbour'), `the status names no neighbour's check: "${st}"`);
      console.log(`      cyclic coupled, 3 figures: ${far.toExponential(2)} from the tightest`);
    }
    // Quasi-steady inflow has no trim bound: the map says its trims stayed the tightest.
    await page.goto(`${url}${hash.replace('&mf=3', '&inflow=quasi-steady&mf=3')}`);
    await page.waitForFunction(() => /^6 points in.*tightest/.test(document.getElementById('map-status').textContent), null, { timeout: 240_000 }).catch(() => {});
    const qs = await page.locator('#map-status').textContent();
    check(qs.includes('every trim at the tightest') && !qs.includes('each trim solved'), `quasi-steady map status: "${qs}"`);
    // Points that fail (ωζ at the 1/rev resonance) have no trim: none of them is counted as
    // trimmed at the tightest.
    await page.goto(`${url}#v=1&view=sweep&preset=inflow-4-blade-mu0.3&method=dverk&scheme=cyclic&acc=tol&tol=0.0195&sv=map&mx=mu&mxa=0.2444&mxb=0.2525&mxn=2&my=wz&mya=0.99394&myb=1.2&myn=2&mf=3`);
    await page.waitForFunction(() => /^4 points in/.test(document.getElementById('map-status').textContent), null, { timeout: 240_000 });
    const [rs, summary] = [await page.locator('#map-status').textContent(), await page.locator('#map-summary').textContent()];
    check(/; 2 failed \(grey\)/.test(summary) && rs.includes('each trim solved to what 3 figures') && !rs.includes('at the tightest'), `a map with 2 failed points: "${summary}" / "${rs}"`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: every reference case through the page\'s worker API to 8 significant figures'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    const { cases, got } = await referenceCasesInWorker(page, 'ground_resonance_cases.json');
    for (const [k, c] of cases.entries()) {
      const r = got[k];
      check(r.ok, `${c.name}: ${r.error}`);
      // Each reference exponent's nearest computed one, modulo i, within 0.5e-8 of its size.
      const dist = (a, b) => { const di = a.im - b.im; return Math.hypot(a.re - b.re, di - Math.round(di)); };
      const worst = Math.max(...c.exponents.map(([re, im]) => Math.min(...r.value.exponents.map((e) => dist(e, { re, im }))) / Math.max(Math.hypot(re, im), 1e-3)));
      check(r.value.exponents.length === c.N && worst <= 0.5e-8, `${c.name}: ${r.value.exponents.length} exponents, the worst ${worst.toExponential(1)} relative from the reference`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'air resonance: every reference case through the page\'s worker API, each reference exponent matched once within 1e-8'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    const { cases, got } = await referenceCasesInWorker(page, 'air_resonance_cases.json');
    check(cases.length === 10, `${cases.length} air-resonance cases`);
    for (const [k, c] of cases.entries()) {
      const r = got[k];
      check(r.ok, `${c.name}: ${r.error}`);
      const ref = c.exponents.map(([re, im]) => ({ re, im }));
      const d = matchedOnce(ref, r.value.exponents);
      const worst = Math.max(...d.map((x, i) => x / Math.max(Math.hypot(ref[i].re, ref[i].im), 1e-3)));
      check(r.value.exponents.length === c.N && worst <= 1e-8, `${c.name}: ${r.value.exponents.length} exponents for N = ${c.N}, the worst ${worst.toExponential(1)} relative from the reference`);
      console.log(`      ${c.name}: worst ${Math.max(...d).toExponential(1)} absolute, ${worst.toExponential(1)} relative`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: hammond-4-one-out at 26 rad/s equals the CLI to 1e-9, its verdict, route and exports'({ browser, url }) {
    const expected = cliReport(['--preset', 'hammond-4-one-out', '--omega', '26', '--method', 'dop853', '--tol', '1e-10']);
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=hammond-4-one-out&ho=26&hme=dop853&ha=tol&ht=1e-10' });
    check((await hubDone(page)).startsWith('Done'), `the view did not compute: ${await page.locator('#hub-error').textContent()}`);
    const got = await hubReport(page);
    const largest = compareExponents(got.exponents, expected.exponents, EXPONENT_TOL, 'hub, page against CLI');
    console.log(`      ${got.exponents.length} exponents, largest |page - CLI| = ${largest.toExponential(2)}`);
    check((await page.getAttribute('#hub-verdict', 'data-kind')) === 'unstable' && expected.exponents[0].re > expected.error_estimate.exponents[0], 'the verdict is not unstable');
    check(/^Periodic in every frame: Floquet is the only exact route/.test(await page.locator('#hub-route').textContent()), 'the route line does not say periodic');
    check(await page.locator('#hf-out-3').isChecked() && !(await page.locator('#hf-out-0').isChecked()), 'blade 3 is not shown with its damper out');
    // The exponents' CSV: every exponent with its error estimate, the link in its provenance.
    const csv = csvParts((await download(page, page.locator('.table-block[data-name="hub-exponents"] button:has-text("CSV")'))).bytes.toString('utf8'));
    const [ire, ierr] = ['re', 'error'].map((k) => csv.rows[0].indexOf(k));
    check(csv.rows.length === 13 && csv.rows.slice(1).every((r, i) => Number(r[ire]) === got.exponents[i].re && Number(r[ierr]) === got.error_estimate.exponents[i]), 'the CSV does not carry the exponents and their errors');
    check(csv.comments.some((l) => l.includes('hp=hammond-4-one-out')) && csv.comments.some((l) => /method: dop853/.test(l)), `the CSV's provenance: ${csv.comments.join(' | ')}`);
    // The cyclic scheme is refused for dissimilar blades, the library's words at the scheme.
    await page.selectOption('#hf-hsc', 'cyclic');
    await page.waitForFunction(() => /^Failed/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    check(/^scheme = cyclic: the cyclic scheme needs identical blades: blade 3/.test(await page.locator('#hf-hsc ~ .field-error').textContent()), 'the cyclic refusal is not at the scheme');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: bad input shows the library\'s error at the field it names, and correcting it computes'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=coleman-4-light' });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    const failed = () => page.waitForFunction(() => /^Failed/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    for (const [sel, value, words] of [['#hf-h-e', '0.2', 'e = 0.2 is out of range: allowed 0 ≤ e ≤ 0.15'], ['#hf-c_lag-2', '2', 'c_lag[2] = 2 is out of range: allowed 0 ≤ c_lag[2] ≤ 1'], ['#hf-h-Mx', '0.5', 'Mx = 0.5 is out of range']]) {
      await setField(page, sel, value);
      await failed();
      const text = await page.locator(`${sel} ~ .field-error`).textContent();
      check(text.startsWith(words) && (await page.getAttribute(sel, 'aria-invalid')) === 'true', `${sel} = ${value}: the field says "${text}"`);
      await setField(page, sel, sel === '#hf-c_lag-2' ? '0.01' : '');
      await page.waitForFunction(() => document.getElementById('hub-out').dataset.stale === 'false' && /^Done/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
      check(await page.locator(`${sel} ~ .field-error`).isHidden(), `${sel}: correcting it did not clear its message`);
    }
    await setField(page, '#hf-h-kx', 'abc');
    check(/"abc" is not a number/.test(await page.locator('#hf-h-kx ~ .field-error').textContent()), 'a word in kx is not refused at the field');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: the Coleman diagram draws, its unstable band for hammond-4-one-out where the CLI\'s margins are positive'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=hammond-4-one-out&hcn=31' });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    await page.waitForFunction(() => /^31 points in/.test(document.getElementById('coleman-status').textContent), null, { timeout: 120_000 });
    const fig = page.locator('#coleman-figure svg.coleman');
    check(await fig.locator('polyline.coleman-ref').count() === 4 && await fig.locator('circle.coleman-point').count() >= 25, 'the diagram lacks its reference curves or its points');
    const kinds = (await page.getAttribute('#coleman-out', 'data-kinds')).split(',');
    const bands = await fig.locator('rect.band-unstable').evaluateAll((rs) => rs.map((r) => [Number(r.dataset.from), Number(r.dataset.to)]));
    check(bands.length >= 1, 'no unstable band');
    // Every 3rd point of the 31 (Ω = 10 … 40 rad/s) against the CLI at that speed.
    let agree = 0;
    for (let i = 0; i < 31; i += 3) {
      const omega = 10 + i;
      const r = cliReport(['--preset', 'hammond-4-one-out', '--omega', String(omega)]);
      const k = r.exponents.reduce((a, e, j) => (e.re > r.exponents[a].re ? j : a), 0);
      const cli = r.exponents[k].re > r.error_estimate.exponents[k] ? 'unstable' : Math.abs(r.exponents[k].re) <= r.error_estimate.exponents[k] ? 'undecided' : 'stable';
      const inBand = bands.some(([a, b]) => omega >= a && omega <= b);
      check(kinds[i] === cli && inBand === (cli === 'unstable'), `Ω = ${omega}: the page says ${kinds[i]} (in a band: ${inBand}), the CLI's margin ${r.exponents[k].re}`);
      agree++;
    }
    console.log(`      ${agree} speeds agree with the CLI; unstable band(s) ${bands.map(([a, b]) => `${a}–${b}`).join(', ')} rad/s`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: the Coleman diagram\'s points carry named modes, the coupled pair inside the band and the regressing lag alone outside'({ browser, url }) {
    // Coleman's tuned light rotor at ω_b = 0.45, 0.775 (inside the band 0.620–0.872) and 1.1.
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=coleman-4-light&hcf=0.45&hct=1.1&hcn=3' });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    await page.waitForFunction(() => /^3 points in/.test(document.getElementById('coleman-status').textContent), null, { timeout: 120_000 });
    const p = (await hubReport(page)).params;
    const nu = Math.sqrt(p.wz * p.wz + p.e * p.s_star);
    const marks = await page.locator('#coleman-figure svg.coleman circle[data-i]').evaluateAll((cs) => cs.map((c) => ({ i: Number(c.dataset.i), name: c.dataset.name, f: Number(c.dataset.f), least: c.classList.contains('coleman-point') })));
    const least = marks.filter((m) => m.least);
    check(least.length === 3 && marks.filter((m) => m.i === 1).length >= 5, `${marks.length} marks, ${least.length} least damped`);
    const inside = least.find((m) => m.i === 1);
    check(inside.name.includes('lag regressing') && inside.name.includes('body whirl'), `inside the band the least damped mode is "${inside.name}"`);
    const bands = await page.locator('#coleman-figure rect.band-unstable').evaluateAll((rs) => rs.map((r) => [Number(r.dataset.from), Number(r.dataset.to)]));
    check(bands.some(([a, b]) => a <= 0.775 && b >= 0.775) && !bands.some(([a, b]) => a <= 0.45 && b >= 0.45), `the unstable bands ${JSON.stringify(bands)}`);
    // Outside: "lag regressing" alone, at the CLI's (sampled) modes' frequency there, near 1 − ν.
    const dir = mkdtempSync(path.join(tmpdir(), 'coleman-'));
    const m = p.Mx + p.n * p.m_star;
    for (const [i, w] of [[0, 0.45], [2, 1.1]]) {
      const reg = marks.filter((k) => k.i === i && k.name === 'lag regressing');
      const file = path.join(dir, 'p.json');
      writeFileSync(file, JSON.stringify({ kx: w * w * m, ky: w * w * m }));
      const cli = cliReport(['--preset', 'coleman-4-light', '--params', file]).modes.find((k) => k.name === 'lag regressing');
      check(reg.length === 1 && cli && Math.abs(reg[0].f - cli.fixed_frame_frequency) <= 1e-6 && Math.abs(reg[0].f - (1 - nu)) < 0.02,
        `ω_b = ${w}: the page's lag regressing ${reg.map((r) => r.f)}, the CLI's ${cli?.fixed_frame_frequency}, 1 − ν = ${1 - nu}`);
      console.log(`      ω_b = ${w}: lag regressing at ${reg[0]?.f} (CLI ${cli?.fixed_frame_frequency}, 1 − ν = ${(1 - nu).toFixed(6)})`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'hub slider: a move drops the Coleman sweep still running (its queued tasks never sent), redraws the result in place and writes no history of its own'({ browser, url }) {
    // Count the tasks sent to the workers by kind, the workers started and the history writes.
    const init = () => {
      Object.assign(window, { sent: {}, workers: 0, writes: 0 });
      const post = Worker.prototype.postMessage;
      Worker.prototype.postMessage = function counted(msg, ...rest) { if (msg?.kind) window.sent[msg.kind] = (window.sent[msg.kind] ?? 0) + 1; return post.call(this, msg, ...rest); };
      const Base = window.Worker;
      window.Worker = class extends Base { constructor(...a) { super(...a); window.workers++; } };
      const replace = history.replaceState.bind(history);
      history.replaceState = (...a) => { window.writes++; return replace(...a); };
    };
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=coleman-4-light', init });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    await page.waitForFunction(() => /^61 points in/.test(document.getElementById('coleman-status').textContent), null, { timeout: 120_000 });
    // Two moves: the second as soon as the first's Coleman sweep has started (its drag pause over).
    await page.evaluate(() => {
      Object.assign(window, { sent: {}, writes: 0, started: window.workers, atDrop: null });
      document.getElementById('hub-exponents').kept = true;
      const s = document.getElementById('hub-live-cx');
      const move = (v) => { s.value = v; s.dispatchEvent(new Event('input', { bubbles: true })); };
      const status = document.getElementById('coleman-status');
      const watch = new MutationObserver(() => {
        if (!/^Computing/.test(status.textContent)) return;
        watch.disconnect();
        window.atDrop = window.sent['hub-coleman'] ?? 0;
        move(0.9);
      });
      watch.observe(status, { childList: true, characterData: true, subtree: true });
      move(0.6);
    });
    await page.waitForFunction(() => window.atDrop !== null && /^61 points in/.test(document.getElementById('coleman-status').textContent), null, { timeout: 120_000 });
    const got = await page.evaluate(() => ({ sent: window.sent, atDrop: window.atDrop, workers: window.workers - window.started, writes: window.writes, computed: history.state?.computed ?? [],
      kept: document.getElementById('hub-exponents').kept === true, cx: JSON.parse(document.getElementById('hub-json').textContent).params.cx, size: navigator.hardwareConcurrency }));
    const full = got.sent['hub-coleman'] - got.atDrop;
    // 61 points in tasks of 6: 11. The dropped sweep sent only what the idle workers took at
    // once: a task each and one ahead.
    check(full === 11 && got.atDrop >= 1 && got.atDrop <= Math.min(11, 2 * got.size), `the dropped sweep sent ${got.atDrop} tasks, the latest ${full} (${got.size} cores)`);
    check(got.sent.hub === 2 && got.workers === 0, `${got.sent.hub} FTMs for two moves, ${got.workers} workers started`);
    check(got.cx === 0.9 && got.kept, `the result is not the last move's (cx = ${got.cx}) or was rebuilt, not redrawn in place`);
    // The drag's lazy address-bar writes only (at most one per move here): none for noting the computation again.
    check(got.writes <= 2 && got.computed.includes('hub'), `${got.writes} history writes for two moves; computed noted: ${got.computed}`);
    const shown = await page.evaluate(() => ({ re: [...document.querySelectorAll('#hub-exponents tbody tr')].map((tr) => Number(tr.cells[1].textContent)), json: JSON.parse(document.getElementById('hub-json').textContent).exponents.map((e) => e.re) }));
    check(shown.re.length === shown.json.length && shown.re.every((v, i) => Math.abs(v - shown.json[i]) <= 1e-9 * Math.abs(shown.json[i]) + 1e-15), `the table redrawn in place is not the report's: ${shown.re.slice(0, 2)} against ${shown.json.slice(0, 2)}`);
    // Its export buttons are the new report's, not the first one's.
    const csv = csvParts((await download(page, page.locator('.table-block[data-name="hub-exponents"] button:has-text("CSV")'))).bytes.toString('utf8'));
    const ire = csv.rows[0].indexOf('re');
    check(csv.rows.slice(1).every((r, i) => Number(r[ire]) === shown.json[i]), 'the CSV after the drag is not the last report\'s');
    // The other views are not told of the Ground resonance view's fields alone.
    const told = await page.evaluate(async () => {
      const { Store } = await import('./js/state.js');
      const w = new Worker('js/worker.js', { type: 'module' });
      const cat = await new Promise((resolve) => { w.onmessage = (e) => { if (e.data.type === 'ready') resolve(e.data.catalogue); }; });
      w.terminate();
      const store = new Store(cat);
      const seen = [];
      store.subscribe((s, changes) => seen.push(Object.keys(changes).join(' ')), { skip: store.isHubKey });
      for (const c of [{ 'h.cx': 2 }, { hcn: 31 }, { 'p.mu': 0.2 }, { 'h.cy': 1, view: 'model' }]) store.set(c, { replace: true });
      return seen;
    });
    check(JSON.stringify(told) === JSON.stringify(['p.mu', 'h.cy view']), `a listener that skips the hub's fields was told of ${JSON.stringify(told)}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: the animation moves the hub with the blades in the coupled mode, not in the lag collective; reduced motion waits for Play'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=coleman-4-light' });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    const canvas = page.locator('#hub-anim-canvas');
    // Off screen it draws nothing (a drag would paint a canvas no one sees).
    check(Number(await canvas.getAttribute('data-frames') ?? 0) === 0, 'the animation draws off screen');
    await canvas.scrollIntoViewIfNeeded();
    await page.waitForFunction(() => Number(document.getElementById('hub-anim-canvas')?.dataset.frames) > 3, null, { timeout: 30_000 });
    check((await page.locator('#hub-anim-play').textContent()) === 'Pause', 'the animation does not play by itself');
    await page.click('#hub-anim-play');
    const at = async (t) => {
      await page.locator('#hub-anim-t').evaluate((s, v) => { s.value = v; s.dispatchEvent(new Event('input', { bubbles: true })); }, t);
      return [Number(await canvas.getAttribute('data-hub-x')), Number(await canvas.getAttribute('data-hub-y'))];
    };
    const [a, b] = [await at(0), await at(0.3)];
    const moved = Math.hypot(a[0] - b[0], a[1] - b[1]);
    check(/lag regressing/.test(await canvas.getAttribute('data-mode')) && moved > 3 && Math.hypot(...a) > 3, `the coupled mode's hub at ${a} and ${b} px`);
    const collective = await page.locator('#hub-anim-mode option').evaluateAll((os) => os.find((o) => / lag collective /.test(o.textContent))?.value);
    await page.selectOption('#hub-anim-mode', collective);
    const [c, d] = [await at(0), await at(0.3)];
    check(Math.max(Math.hypot(...c), Math.hypot(...d)) < 0.01, `the lag collective mode moves the hub: ${c}, ${d} px`);
    console.log(`      coupled mode: the hub ${moved.toFixed(1)} px apart at revolutions 0 and 0.3; lag collective: ${Math.hypot(...c).toExponential(1)} px`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
    const still = await openPage(browser, url, { hash: '#v=1&view=hub&hp=coleman-4-light', reducedMotion: 'reduce' });
    check((await hubDone(still.page)).startsWith('Done'), 'the view did not compute');
    await still.page.locator('#hub-anim-canvas').scrollIntoViewIfNeeded();
    await still.page.waitForFunction(() => Number(document.getElementById('hub-anim-canvas')?.dataset.frames) >= 1, null, { timeout: 30_000 });
    await still.page.waitForTimeout(600);
    const frames = Number(await still.page.locator('#hub-anim-canvas').getAttribute('data-frames'));
    check(frames === 1 && (await still.page.locator('#hub-anim-play').textContent()) === 'Play', `with reduced motion ${frames} frames were drawn by themselves`);
    await still.context.close();
  },

  async 'ground resonance: an SI rotor shows its springs, dampers, masses and frequencies in SI units, its link unchanged'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=hammond-4' });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    const num = (text, unit) => Number((new RegExp(`= (-?[0-9.e+-]+) ${unit}`).exec(text) ?? [])[1]);
    // Hammond's rotor at 20 rad/s, back in SI: the numbers of docs/ground_resonance.md.
    for (const [sel, unit, want] of [['#hf-h-kx-si', 'N/m', 1240481.8], ['#hf-h-cy-si', 'N·s/m', 25539.3], ['#hf-h-Mx-si', 'kg', 8026.6], ['#hf-c_lag-0-si', 'N·m·s/rad', 4067.5], ['#hf-h-e-si', 'm', 0.3048]]) {
      const text = await page.locator(sel).textContent();
      check(Math.abs(num(text, unit) - want) <= 1e-5 * want, `${sel}: "${text}" against ${want} ${unit}`);
    }
    check(/N·s\/m/.test(await page.locator('#hub-live-cx ~ output').textContent()), 'the cx slider does not say its SI value');
    const r = await hubReport(page);
    const row = await page.locator('#hub-modes tbody tr').first().evaluate((tr) => [...tr.children].map((td) => td.textContent));
    const perRev = r.modes[0].fixed_frame_frequency;
    check(row.at(-1).startsWith(`${r.modes[0].shares[0][0]} ${Number((100 * r.modes[0].shares[0][1]).toPrecision(3))} %`), `the modes table's shares: "${row.at(-1)}"`);
    check(Math.abs(Number(row[4]) - perRev * 20) <= 1e-6 * perRev * 20 && Math.abs(Number(row[5]) - (perRev * 20) / (2 * Math.PI)) <= 1e-6 * perRev * 20, `the modes table's SI columns: ${row}`);
    check(!new URL(page.url()).hash.includes('N') && r.params.kx > 0 && r.omega === 20, `the link: ${page.url()}`);
    // A nondimensional rotor shows none.
    await page.selectOption('#hf-preset', 'coleman-4-light');
    await page.waitForFunction(() => document.getElementById('hub-out').dataset.hp === 'coleman-4-light' && /^Done/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    check(await page.locator('#hf-h-kx-si').isHidden(), 'a nondimensional rotor shows SI values');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: the damper map draws with the Deutsch hyperbola, its colours those of the CLI\'s margins at two points'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=coleman-4-deutsch&hmap=on&hgn=8' });
    await page.waitForFunction(() => /^8 × 8 points/.test(document.getElementById('hubmap-status').textContent), null, { timeout: 120_000 });
    const map = page.locator('#hubmap-figure svg.stabmap');
    check(await map.locator('polyline.deutsch-hyperbola').count() === 1 && await map.locator('path.deutsch-required').count() === 1, 'the hyperbola or the threshold mark is missing');
    check(/cx = 31\.4565/.test(await page.locator('#hubmap-status').textContent()), 'the status does not give the threshold at c_lag 0.2');
    const rows = await page.locator('#hubmap-table tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((td) => td.textContent)));
    check(rows.length === 64, `${rows.length} rows in the map's table`);
    // The stable point and the unstable point nearest the hyperbola (c · cx = 6.2913).
    const near = (kind) => rows.filter((r) => r[4] === kind && Number(r[0]) > 0).sort((a, b) => Math.abs(Math.log(a[0] * a[1] / 6.2913)) - Math.abs(Math.log(b[0] * b[1] / 6.2913)))[0];
    const dir = mkdtempSync(path.join(tmpdir(), 'hubmap-'));
    for (const r of [near('stable'), near('unstable')]) {
      const file = path.join(dir, 'p.json');
      writeFileSync(file, JSON.stringify({ c_lag: Number(r[0]), cx: Number(r[1]), cy: Number(r[1]) }));
      const cli = cliReport(['--preset', 'coleman-4-deutsch', '--params', file]);
      const margin = Math.max(...cli.exponents.map((e) => e.re));
      check(Math.abs(margin - Number(r[2])) <= 1e-8 && (margin > 0) === (r[4] === 'unstable'), `c_lag ${r[0]}, cx ${r[1]}: the page ${r[2]} (${r[4]}), the CLI ${margin}`);
      const fill = await map.locator('rect').evaluateAll((rs, [x, y]) => rs.find((e) => e.querySelector('title')?.textContent.startsWith(`c_lag (working blades) = ${x}, cx = cy = ${y}:`))?.getAttribute('fill'), [fmt6(r[0]), fmt6(r[1])]);
      const [red, , blue] = (fill ?? '').match(/\d+/g)?.map(Number) ?? [];
      check(fill && (r[4] === 'unstable' ? red > blue : blue > red), `c_lag ${r[0]}, cx ${r[1]}: the cell's colour ${fill} is not ${r[4]}`);
      console.log(`      c_lag ${r[0]}, cx = cy ${r[1]}: ${r[4]}, page ${r[2]}, CLI ${margin.toExponential(6)}`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: the lesson runs its first three steps, each with its rotor and what to notice'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '' });
    await page.click('#lesson-ground-resonance');
    const steps = [['unstable', 'coleman-4-light', /\+0\.05583/], ['stable', 'coleman-4-deutsch', /cx = 31\.4565/], ['unstable', 'hammond-4-one-out', /\+0\.01225/]];
    for (const [k, [kind, hp, said]] of steps.entries()) {
      if (k > 0) await page.click('#lesson-step-next');
      await page.waitForFunction((p) => document.getElementById('hub-out').dataset.hp === p && /^Done/.test(document.getElementById('hub-status').textContent), hp, { timeout: 60_000 });
      const callout = await page.locator('#view-hub #lesson-callout').textContent();
      check(callout.includes(`step ${k + 1} of 5`) && said.test(callout), `step ${k + 1}'s callout: ${callout}`);
      check((await page.getAttribute('#hub-verdict', 'data-kind')) === kind, `step ${k + 1} is not ${kind}`);
      if (k === 1) await page.waitForFunction(() => document.querySelector('#hubmap-figure polyline.deutsch-hyperbola'), null, { timeout: 120_000 });
    }
    check(/^Periodic in every frame/.test(await page.locator('#hub-route').textContent()) && /air resonance/.test(await page.locator('#lesson-step-next').textContent()), 'the third step is not the periodic rotor, or no air-resonance step follows');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'air resonance: the gimballed presets are listed; their body\'s own entries and dampers shown, no Coleman diagram, map or cx/cy; the note says the values are representative'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=gimbal-hingeless-0' });
    const names = await page.locator('#hf-preset option').evaluateAll((os) => os.map((o) => o.value));
    check(names.includes('gimbal-hingeless-0') && names.includes('gimbal-hingeless-9') && names.includes('coleman-4-light'), `the preset list: ${names}`);
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    check((await hubReport(page)).params.trans === false, 'the gimballed preset translates');
    check(/representative/.test(await page.locator('#hub-preset-note').textContent()) && /not the test article/.test(await page.locator('#hub-preset-note').textContent()), 'the preset note does not say its values are representative');
    const shown = (sel) => page.locator(sel).evaluate((n) => n.offsetParent !== null && !n.closest('[hidden]'));
    for (const sel of ['#hf-h-h', '#hf-h-Ix', '#hf-h-Iy', '#hf-h-kphi', '#hf-h-kth', '#hf-h-cphi', '#hf-h-cth', '#hf-h-roll', '#hf-h-pitch', '#hub-live-cphi', '#hub-live-cth', '#hub-live-c_lag', '#air-panel']) check(await shown(sel), `${sel} is not shown for a gimballed body`);
    for (const sel of ['#hf-h-kx', '#hf-h-cx', '#hf-h-Mx', '#hub-live-cx', '#hub-live-cy', '#coleman-status', '#hubmap-status']) {
      if (await page.locator(sel).count() === 0) continue;
      check(!(await shown(sel)), `${sel} is shown for a body that does not translate`);
    }
    // The roll damper's slider computes the rotor with that damper.
    await page.locator('#hub-live-cphi').fill('0.5');
    await page.locator('#hub-live-cphi').dispatchEvent('change');
    await page.waitForFunction(() => JSON.parse(document.getElementById('hub-json').textContent).params.cphi === 0.5 && /^Done/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    check(new URL(page.url()).hash.includes('h.cphi=0.5'), `the link lacks the roll damper: ${page.url()}`);
    // Back to a translating body: the Coleman diagram and cx return, the body's entries go.
    await page.selectOption('#hf-preset', 'coleman-4-light');
    await page.waitForFunction(() => document.getElementById('hub-out').dataset.hp === 'coleman-4-light' && /^Done/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    check(await shown('#coleman-status') && await shown('#hub-live-cx') && await shown('#hf-h-kx') && !(await shown('#hf-h-Ix')) && !(await shown('#air-panel')), 'a translating body does not get its own view back');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'air resonance: the rotor-speed sweep of gimbal-hingeless-9, its lag-regressing damping at speed 1 the CLI\'s and its band where the CLI is unstable'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=gimbal-hingeless-9' });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    await page.waitForFunction(() => /^100 speeds in/.test(document.getElementById('air-status').textContent), null, { timeout: 180_000 });
    const fig = page.locator('#air-figure svg.air-sweep');
    const drawn = await Promise.all(['circle.air-point-lagDamping', 'circle.air-point-rollFrequency', 'circle.air-point-pitchFrequency'].map((c) => fig.locator(c).count()));
    // Where the lag and a body mode are coupled, the mode's largest share may be the body's:
    // such a speed has no point led by the regressing lag (a gap, not a wrong value).
    check(drawn.every((k) => k >= 95), `the sweep lacks its damping or body frequencies (points drawn: lag damping, roll, pitch ${drawn})`);
    const lag = JSON.parse(await page.getAttribute('#air-out', 'data-lag-damping'));
    const at1 = Number(await fig.locator('circle.air-point-lagDamping[data-x="1"]').getAttribute('data-v'));
    // No scheme chosen, identical blades in hover: each speed by the constant multiblade
    // matrix (nothing integrated), the CLI's constant-route sweep to rounding and a tight
    // FTM's within 1e-9; with the cyclic scheme chosen, the CLI's cyclic FTM.
    const lagOf = (args) => cliReport(['--preset', 'gimbal-hingeless-9', ...args]).modes.filter((m) => m.name === 'lag regressing').reduce((a, m) => Math.max(a, m.damping), -Infinity);
    const [tight, single] = [lagOf(['--method', 'dop853', '--tol', '1e-12', '--scheme', 'cyclic']), lagOf([])];
    const cliSweep = JSON.parse(execFileSync(CLI, ['study', 'sweep', '--preset', 'gimbal-hingeless-9', '--param', 'speed', '--from', '1', '--to', '1', '--points', '1', '--route', 'constant', '--json'], { encoding: 'utf8' })).points[0];
    const margins = JSON.parse(await page.getAttribute('#air-out', 'data-margin'));
    check((await page.getAttribute('#air-out', 'data-route')) === 'constant', 'the sweep of identical blades in hover does not take the constant route');
    check(Math.abs(margins[35] - cliSweep.margin) <= 1e-13 && cliSweep.error < 1e-10, `max Re η at speed 1: page ${margins[35]}, the CLI's constant route ${cliSweep.margin} ± ${cliSweep.error}`);
    check(Math.abs(lag[35] - tight) <= 1e-9 && Math.abs(at1 - tight) <= 1e-9 && Math.abs(lag[35] - single) <= 1e-8, `the lag-regressing damping at speed 1: page ${lag[35]} (plotted ${at1}), CLI ${tight} (DOP853 1e-12), ${single} (single pass)`);
    const bands = await fig.locator('rect.band-unstable').evaluateAll((rs) => rs.map((r) => [Number(r.dataset.from), Number(r.dataset.to)]));
    const inBand = (x) => bands.some(([a, b]) => x >= a && x <= b);
    for (const x of [1.0, 1.1]) check(inBand(x), `speed ${x} is not in an unstable band (${JSON.stringify(bands)})`);
    for (const x of [0.7, 1.3]) check(!inBand(x), `speed ${x} is in an unstable band (${JSON.stringify(bands)})`);
    const kinds = (await page.getAttribute('#air-out', 'data-kinds')).split(',');
    for (const [x, kind] of [[0.7, 'stable'], [0.8, 'stable'], [0.9, 'stable'], [1.0, 'unstable'], [1.1, 'unstable'], [1.2, 'stable'], [1.3, 'stable']]) check(kinds[Math.round(x * 100) - 65] === kind, `speed ${x}: ${kinds[Math.round(x * 100) - 65]}, the CLI ${kind}`);
    check(await page.evaluate(() => performance.getEntriesByName('air-speed-sweep').length) >= 1 && !kinds.includes('failed'), 'no air-speed-sweep measure, or a speed refused');
    console.log(`      points drawn (lag damping, roll, pitch): ${drawn}; lag regressing at speed 1: ${lag[35]} (CLI ${tight}); unstable band(s) ${bands.filter((_, i) => i % 2 === 0).map(([a, b]) => `${a}–${b}`).join(', ')}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
    const chosen = await openPage(browser, url, { hash: '#v=1&view=hub&hp=gimbal-hingeless-9&hsc=cyclic' });
    check((await hubDone(chosen.page)).startsWith('Done'), 'the view with the cyclic scheme did not compute');
    await chosen.page.waitForFunction(() => /^100 speeds in/.test(document.getElementById('air-status').textContent), null, { timeout: 180_000 });
    const cyclic = JSON.parse(await chosen.page.getAttribute('#air-out', 'data-lag-damping'))[35];
    const cli = lagOf(['--scheme', 'cyclic']);
    check((await chosen.page.getAttribute('#air-out', 'data-route')) === 'ftm' && (await chosen.page.getAttribute('#air-out', 'data-scheme')) === 'cyclic' && Math.abs(cyclic - cli) <= 1e-11, `the chosen cyclic scheme: page ${cyclic}, CLI ${cli}`);
    check(chosen.problems.length === 0, chosen.problems.join('\n'));
    await chosen.context.close();
  },

  async 'air resonance: an SI rotor with roll switched on sweeps omega over 0.65 to 1.64 of its own speed, its overrides scaled; the point at 26 rad/s the CLI\'s'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=hammond-4&h.roll=true&h.h=0.3&h.kphi=4' });
    check((await hubDone(page)).startsWith('Done'), `the view did not compute: ${await page.locator('#hub-error').textContent()}`);
    await page.waitForFunction(() => /^100 speeds in/.test(document.getElementById('air-status').textContent), null, { timeout: 180_000 });
    const status = await page.locator('#air-status').textContent();
    const kinds = (await page.getAttribute('#air-out', 'data-kinds')).split(',');
    check(!kinds.includes('failed') && / 0 refused\.$/.test(status), `speeds refused: ${status}`);
    const fig = page.locator('#air-figure svg.air-sweep');
    const axis = await fig.locator('text').allTextContents();
    check(axis.some((t) => t.startsWith('rotor speed Ω (rad/s; 0.65 to 1.64 × Ω₀ = 20 rad/s')), `no axis in rad/s: ${axis.filter((t) => t.includes('rotor speed'))}`);
    const xs = await fig.locator('circle.air-point-rollFrequency').evaluateAll((cs) => cs.map((c) => Number(c.dataset.x)));
    check(xs.length === 100 && xs[0] === 13 && xs[65] === 26 && xs[99] === 32.8, `the speeds drawn: ${xs.length}, ${xs[0]} to ${xs[99]} rad/s`);
    // At 1.3 Ω₀ = 26 rad/s: the SI rotor converted there, the roll spring K_φ held, so the
    // nondimensional kphi = 4 at 20 rad/s is 4 (20/26)² there; its least damped mode is the
    // body roll, whose damping moves with kphi.
    const margin = JSON.parse(await page.getAttribute('#air-out', 'data-margin'))[65];
    const dir = mkdtempSync(path.join(tmpdir(), 'floquet-air-si-'));
    writeFileSync(path.join(dir, 'p.json'), JSON.stringify({ roll: true, h: 0.3, kphi: 4 * (20 / 26) ** 2 }));
    // Hammond's blades are identical, in hover: the sweep takes the constant route.
    check((await page.getAttribute('#air-out', 'data-route')) === 'constant', 'the sweep of identical blades in hover does not take the constant route');
    const cli = Math.max(...cliReport(['--preset', 'hammond-4', '--omega', '26', '--method', 'dop853', '--tol', '1e-12', '--scheme', 'cyclic', '--params', path.join(dir, 'p.json')]).exponents.map((e) => e.re));
    rmSync(dir, { recursive: true, force: true });
    check(Math.abs(margin - cli) <= 1e-8 * Math.max(Math.abs(cli), 1e-3), `max Re η at 26 rad/s: page ${margin}, CLI ${cli}`);
    console.log(`      ${status}; max Re η at 26 rad/s ${margin} (CLI ${cli})`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'air resonance: the lesson\'s air-resonance steps open the gimballed rotor with its speed sweep, then the roll damper that stabilises it; their numbers the CLI\'s'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '' });
    await page.click('#lesson-ground-resonance');
    for (let k = 0; k < 3; k++) await page.click('#lesson-step-next');
    await page.waitForFunction(() => document.getElementById('hub-out').dataset.hp === 'gimbal-hingeless-9' && /^Done/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    await page.waitForFunction(() => /^100 speeds in/.test(document.getElementById('air-status').textContent), null, { timeout: 180_000 });
    let callout = await page.locator('#view-hub #lesson-callout').textContent();
    const margin = (r) => Math.max(...r.exponents.map((e) => e.re));
    const cli9 = cliReport(['--preset', 'gimbal-hingeless-9']);
    check(callout.includes('step 4 of 5') && callout.includes(`+${margin(cli9).toFixed(6)}`) && /H0 θ φ′/.test(callout), `step 4's callout against the CLI's ${margin(cli9)}: ${callout}`);
    check(await page.locator('#air-figure svg.air-sweep rect.band-unstable').count() >= 1 && (await page.getAttribute('#hub-verdict', 'data-kind')) === 'unstable', 'step 4 shows no unstable sweep band or verdict');
    await page.click('#lesson-step-next');
    await page.waitForFunction(() => JSON.parse(document.getElementById('hub-json').textContent).params.cphi === 2 && /^Done/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    callout = await page.locator('#view-hub #lesson-callout').textContent();
    const dir = mkdtempSync(path.join(tmpdir(), 'air-lesson-'));
    const cli = (params) => { const f = path.join(dir, 'p.json'); writeFileSync(f, JSON.stringify(params)); return margin(cliReport(['--preset', 'gimbal-hingeless-9', '--params', f])); };
    const said = (v, d) => callout.includes(`${v < 0 ? '−' : '+'}${Math.abs(v).toFixed(d)}`);
    const [damped, noRoll, noPitch, heavy] = [cli({ cphi: 2 }), cli({ roll: false }), cli({ pitch: false }), cli({ Ix: 60 })];
    rmSync(dir, { recursive: true, force: true });
    check(callout.includes('step 5 of 5') && said(damped, 5) && said(noRoll, 5) && said(noPitch, 5) && said(heavy, 5), `step 5's callout against the CLI's ${damped}, ${noRoll}, ${noPitch}, ${heavy}: ${callout}`);
    check((await page.getAttribute('#hub-verdict', 'data-kind')) === 'stable' && Math.abs(margin(await hubReport(page)) - damped) < 1e-9, 'step 5 is not the CLI\'s stable rotor');
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'air resonance: a link carries the body\'s keys and round-trips; the exports say the method, scheme and tolerance used; older hub links decode as before'({ browser, url }) {
    const hash = '#v=1&view=hub&hp=gimbal-hingeless-9&h.pitch=false&h.Ix=30&h.cphi=0.5';
    const { page, context, problems } = await openPage(browser, url, { hash });
    check((await hubDone(page)).startsWith('Done'), `the view did not compute: ${await page.locator('#hub-error').textContent()}`);
    const report = await hubReport(page);
    check(report.params.pitch === false && report.params.roll === true && report.params.Ix === 30 && report.params.cphi === 0.5 && await page.inputValue('#hf-h-Ix') === '30' && await page.inputValue('#hf-h-pitch') === 'false', `the link's body keys are not the report's: ${JSON.stringify(report.params)}`);
    check(new URL(page.url()).hash === hash, `the link came back as ${page.url()}`);
    const cli = mkdtempSync(path.join(tmpdir(), 'air-link-'));
    writeFileSync(path.join(cli, 'p.json'), JSON.stringify({ pitch: false, Ix: 30, cphi: 0.5 }));
    const expected = cliReport(['--preset', 'gimbal-hingeless-9', '--params', path.join(cli, 'p.json')]);
    rmSync(cli, { recursive: true, force: true });
    compareExponents(report.exponents, expected.exponents, EXPONENT_TOL, 'the linked gimballed rotor against the CLI');
    // The CSVs' provenance: the method, scheme and tolerance each used (the sweep, over
    // identical blades in hover with no scheme chosen, the constant matrix; the report the
    // single pass).
    await page.waitForFunction(() => /^100 speeds in/.test(document.getElementById('air-status').textContent), null, { timeout: 180_000 });
    await page.click('#air-out details.chart-data summary');
    for (const name of ['air-speed-sweep', 'hub-exponents']) {
      const csv = csvParts((await download(page, page.locator(`.table-block[data-name="${name}"] button:has-text("CSV")`))).bytes.toString('utf8'));
      const line = csv.comments.find((l) => /method:/.test(l)) ?? '';
      const said = name === 'air-speed-sweep'
        ? line.includes('method: none (the constant matrix') && line.includes('scheme: constant coefficients (multiblade coordinates)') && line.includes('exact to rounding')
        : line.includes(`method: ${report.method}`) && line.includes(`scheme: ${report.scheme}`) && line.includes(`tol = ${report.tol}`);
      check(said && !/library default/.test(line), `${name}'s provenance: ${line}`);
    }
    // Links made before the body's keys existed: those keys null, the same link back.
    const cat = await page.evaluate(async () => {
      const w = new Worker('js/worker.js', { type: 'module' });
      return new Promise((resolve) => { w.onmessage = (e) => { if (e.data.type === 'ready') { w.terminate(); resolve(e.data.catalogue); } }; });
    });
    const codec = await import(pathToFileURL(path.join(WWW, 'js', 'state.js')).href);
    const fields = codec.schema(cat);
    const bodyKeys = ['trans', 'roll', 'pitch', 'inflow', 'h', 'Ix', 'Iy', 'kphi', 'kth', 'cphi', 'cth', 'sigma', 'm0'].map((k) => `h.${k}`);
    for (const old of ['#v=1&view=hub&hp=two-blade-aniso&h.e=0.06&h.cx=3.5', '#v=1&view=hub&hp=hammond-4-one-out&ho=26&hme=dop853&ha=tol&ht=1e-9', '#v=1&view=hub&hp=flap-lag-aero-3&h.flap=true&h.c_lag=0.1']) {
      const d = codec.decode(fields, old);
      check(d.messages.length === 0 && codec.encode(fields, d.state) === old && bodyKeys.every((k) => d.state[k] === null), `${old}: ${d.messages} → ${codec.encode(fields, d.state)}`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'ground resonance: a share link round-trips; links made before its fields existed decode as before'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=hub&hp=two-blade-aniso' });
    check((await hubDone(page)).startsWith('Done'), 'the view did not compute');
    await setField(page, '#hf-h-e', '0.06');
    await page.locator('#hub-live-cx').fill('3.5');
    await page.locator('#hub-live-cx').dispatchEvent('change');
    await page.waitForFunction(() => location.hash.includes('h.e=0.06') && location.hash.includes('h.cx=3.5'), null, { timeout: 60_000 });
    await page.waitForFunction(() => JSON.parse(document.getElementById('hub-json').textContent).params.cx === 3.5 && /^Done/.test(document.getElementById('hub-status').textContent), null, { timeout: 60_000 });
    const [link, report] = [new URL(page.url()).hash, await hubReport(page)];
    const fresh = await openPage(browser, url, { hash: link });
    check((await hubDone(fresh.page)).startsWith('Done'), 'the shared link did not compute');
    const again = await hubReport(fresh.page);
    check(JSON.stringify(again.exponents) === JSON.stringify(report.exponents) && again.params.e === 0.06 && await fresh.page.inputValue('#hf-h-e') === '0.06', 'the shared link computes other numbers');
    check(new URL(fresh.page.url()).hash === link && await fresh.page.locator('#notices .notice').count() === 0, `the link came back as ${fresh.page.url()}`);
    // Older links: the new fields at their defaults, the same link and the same request.
    const cat = await page.evaluate(async () => {
      const w = new Worker('js/worker.js', { type: 'module' });
      return new Promise((resolve) => { w.onmessage = (e) => { if (e.data.type === 'ready') { w.terminate(); resolve(e.data.catalogue); } }; });
    });
    const codec = await import(pathToFileURL(path.join(WWW, 'js', 'state.js')).href);
    const fields = codec.schema(cat);
    const hubKeys = fields.filter((f) => /^(h\.|h[a-z]{1,3}$|lst$)/.test(f.key) && f.key !== 'hp');
    for (const old of ['#v=1', '#v=1&view=result&preset=hover&acc=tol&tol=1e-10', '#v=1&view=sweep&preset=hover&s1=th0&s1a=0.45&s1b=0.7&s1n=12&sv=map&lesson=2']) {
      const d = codec.decode(fields, old);
      check(d.messages.length === 0 && codec.encode(fields, d.state) === old, `${old}: ${d.messages} → ${codec.encode(fields, d.state)}`);
      for (const f of hubKeys) check(JSON.stringify(d.state[f.key]) === JSON.stringify(f.fallback(d.state)), `${old}: ${f.key} = ${JSON.stringify(d.state[f.key])}`);
      check(!('hp' in codec.request(d.state, cat)), `${old}: the rotor request carries a hub field`);
    }
    check(problems.length === 0 && fresh.problems.length === 0, [...problems, ...fresh.problems].join('\n'));
    await fresh.context.close();
    await context.close();
  },

  async 'the zoom near the unit circle: |Λ| = 0.990 (hover) below the line and 1.024 (θ0 = 0.5) above, values on focus; lesson 5\'s four lag multipliers four points'({ browser, url }) {
    const viewport = { width: 1280, height: 800 };
    // Each drawn point's centre against the line |Λ| = 1, in screen px (down is positive).
    const zoom = (page) => page.locator('#ring-zoom').evaluate((f) => {
      const line = f.querySelector('.unit-line').getBoundingClientRect();
      return [...f.querySelectorAll('.zoom-point')].map((g) => {
        const b = g.firstElementChild.getBoundingClientRect();
        return { modulus: Number(g.dataset.modulus), count: Number(g.dataset.count), x: b.left + b.width / 2, below: b.top + b.height / 2 - line.top, diamond: g.firstElementChild.tagName === 'polygon' };
      });
    });
    const cases = [['#v=1&view=result&preset=hover', 0.990, 'below'], ['#v=1&view=result&preset=hover&p.th0=0.5', 1.024, 'above']];
    for (const [hash, modulus, side] of cases) {
      const { page, context, problems } = await openPage(browser, url, { hash, viewport });
      check((await resultDone(page)).startsWith('Done'), `${hash} did not compute`);
      const lag = (await pageReport(page)).modes.find((m) => m.dof === 'lag');
      const r = Math.hypot(lag.multiplier.re, lag.multiplier.im);
      check(Math.abs(r - modulus) < 5e-4, `${hash}: the lag |Λ| is ${r}, not ${modulus}`);
      const points = await zoom(page);
      const p = points.find((q) => Math.abs(q.modulus - r) < 1e-12);
      check(p, `${hash}: the lag multiplier is not in the zoom: ${JSON.stringify(points)}`);
      // A visible distance from the line, on the side of the circle it is on.
      check(side === 'below' ? p.below > 20 && !p.diamond : p.below < -20 && p.diamond, `${hash}: |Λ| = ${r} drawn ${p.below} px below the unit line`);
      await page.locator('#ring-zoom .zoom-point').first().focus();
      const said = await page.locator('#zoom-readout').textContent();
      check(said.includes(`|Λ| = ${Number(r.toPrecision(6))}`), `${hash}: focus shows "${said}", not |Λ| = ${r}`);
      check(problems.length === 0, problems.join('\n'));
      await context.close();
    }
    // Lesson 5: four blades coupled by the wake split the lag multipliers (|Λ| 0.98974,
    // 0.98961, 0.98950, 0.98355): four points, no two within 6 px.
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=inflow-4-blade-hover&lesson=5', viewport });
    check((await resultDone(page)).startsWith('Done'), 'lesson 5 did not compute');
    const points = (await zoom(page)).filter((q) => q.modulus > 0.98 && q.modulus < 1);
    check(points.length === 4 && points.every((q) => q.count === 1), `lesson 5's lag multipliers drawn as ${points.length} points: ${JSON.stringify(points)}`);
    for (let i = 0; i < 4; i++) for (let j = i + 1; j < 4; j++) {
      const d = Math.hypot(points[i].x - points[j].x, points[i].below - points[j].below);
      check(d >= 6, `lesson 5: lag multipliers ${points[i].modulus} and ${points[j].modulus} drawn ${d.toFixed(1)} px apart`);
    }
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'the modes table at 1280 px: every column without sideways scrolling, the damping to the digits its ± supports, units in the headings, every digit in the exports'({ browser, url }) {
    for (const preset of ['hover', 'inflow-4-blade-hover']) {
      const { page, context, problems } = await openPage(browser, url, { hash: `#v=1&view=result&preset=${preset}`, viewport: { width: 1280, height: 800 } });
      check((await resultDone(page)).startsWith('Done'), `${preset} did not compute`);
      const box = await page.locator('#view-result .table-block[data-name="modes"] .table-scroll').evaluate((e) => ({ sw: e.scrollWidth, cw: e.clientWidth }));
      check(box.sw <= box.cw, `${preset}: the modes table is ${box.sw} px wide in a box of ${box.cw}`);
      const heads = await page.locator('#modes thead th').allTextContents();
      const col = (label) => heads.findIndex((h) => h.startsWith(label)) + 1;
      check(heads[col('damping Re η') - 1] === 'damping Re η (per rad of ψ)' && heads[col('± error') - 1] === '± error (per rad of ψ)' && heads[col('Im η') - 1] === 'Im η (/rev)',
        `${preset}: the headings without their units: ${heads.join(' | ')}`);
      const report = await pageReport(page);
      const cells = await page.locator(`#modes tbody tr td:nth-child(${col('damping Re η')})`).allTextContents();
      report.modes.forEach((m, i) => {
        // The last digit shown is in the place of the error's leading digit.
        const text = cells[i].replace('−', '-');
        const [mant, exp] = text.split('e');
        const decimals = (mant.split('.')[1] ?? '').length - Number(exp ?? 0);
        const want = -Math.floor(Math.log10(m.error));
        check(Math.abs(Number(text) - m.damping) <= 0.5 * 10 ** -decimals * 1.0001 && (decimals === want || mant.replace(/[-.]/g, '').replace(/^0+/, '').length === 2),
          `${preset} mode ${i + 1}: damping ${m.damping} ± ${m.error} shown "${cells[i]}" (${decimals} decimals, its ± wants ${want})`);
      });
      const csv = csvParts((await download(page, page.locator('#view-result .table-block[data-name="modes"] button:has-text("CSV")'))).bytes.toString('utf8'));
      const c = csv.rows[0].indexOf('damping');
      check(csv.rows.slice(1).every((row, i) => row[c] === String(report.modes[i].damping)), `${preset}: the CSV's dampings are not every digit of the report's`);
      check(csv.comments.some((l) => /column damping: damping Re η \[per rad of ψ\]/.test(l)), `${preset}: the CSV's damping unit: ${csv.comments.join(' / ')}`);
      check(problems.length === 0, problems.join('\n'));
      await context.close();
    }
  },

  async 'a case beyond the model\'s range says so without refusing it: hover at θ0 = 0.5 (C_T/σ = 0.419, as the CLI), none at θ0 = 0.2'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=hover&p.th0=0.5' });
    check((await resultDone(page)).startsWith('Done'), 'θ0 = 0.5 did not compute');
    const report = await pageReport(page);
    const cli = cliReport(['--preset', 'hover', '--th0', '0.5']);
    // The same warnings, their values to the last few bits (the browser's libm is not the CLI's).
    const same = report.plausibility.length === cli.plausibility.length && report.plausibility.every((w, i) => w.quantity === cli.plausibility[i].quantity &&
      w.message === cli.plausibility[i].message && w.limit === cli.plausibility[i].limit && Math.abs(w.value - cli.plausibility[i].value) <= 1e-12 * Math.abs(w.value));
    check(same, `the page's warnings ${JSON.stringify(report.plausibility)} against the CLI's ${JSON.stringify(cli.plausibility)}`);
    const items = await page.locator('#plausibility li').allTextContents();
    check(items.length === 2 && items[0].includes('C_T/σ = 0.419') && items[1].includes('pitch is 0.500 rad'), `the warning shown: ${JSON.stringify(items)}`);
    check(await page.locator('#plausibility').isVisible() && /^Unstable/.test(await page.locator('#verdict').textContent()), 'the warning or the verdict is not shown');
    const plain = await openPage(browser, url, { hash: '#v=1&view=result&preset=hover' });
    check((await resultDone(plain.page)).startsWith('Done'), 'θ0 = 0.2 did not compute');
    check((await pageReport(plain.page)).plausibility.length === 0 && await plain.page.locator('#plausibility li').count() === 0 && !(await plain.page.locator('#plausibility').isVisible()), 'a warning at the default θ0 = 0.2');
    check(plain.problems.length === 0, plain.problems.join('\n'));
    await plain.context.close();
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
  async 'time response of four blades: a picker draws one blade or the multiblade coordinates instead of eight curves, in the link, nothing computed again'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=paper-4-blade' });
    check((await resultDone(page)).startsWith('Done'), 'paper-4-blade did not compute');
    const r = await pageResponse(page);
    // The figure's own table: its headings and its rows as numbers.
    const table = async () => {
      const t = await chartData(page.locator('#response-out figure').first());
      const heads = await t.locator('thead th').allTextContents();
      const rows = await t.locator('tbody tr').evaluateAll((trs) => trs.slice(0, 40).map((tr) => [...tr.children].map((td) => Number(td.textContent.replace('−', '-')))));
      return { heads, rows };
    };
    const every = await table();
    check(every.heads.length === 11 && every.heads.includes('β4') && every.heads.includes('ζ4'), `every blade: ${every.heads}`);
    // Every status the response shows from now on: a computation would say "Computing".
    await page.evaluate(() => {
      window.responseStatuses = [];
      new MutationObserver(() => window.responseStatuses.push(document.getElementById('response-status').textContent)).observe(document.getElementById('response-status'), { childList: true, characterData: true, subtree: true });
    });
    await page.selectOption('#f-rs', '2');
    await page.waitForFunction(() => document.querySelector('#response-out figure .chart-data table thead')?.children[0].children.length === 5 || !document.querySelector('#response-out figure .chart-data table'), null, { timeout: 30_000 });
    const one = await table();
    check(JSON.stringify(one.heads.slice(1, 3)) === JSON.stringify(['β2', 'ζ2']) && one.heads.length === 5, `blade 2: ${one.heads}`);
    const st = (k, i) => r.states[k * r.n + i];
    one.rows.forEach((row, k) => check(Math.abs(row[1] - st(k, 4)) <= 1e-6 * Math.max(1, Math.abs(st(k, 4))), `blade 2's β at sample ${k}: ${row[1]} against ${st(k, 4)}`));
    check(/rb=2/.test(page.url()), `the link lacks the blade: ${page.url()}`);
    await page.selectOption('#f-rs', 'mb');
    await page.waitForFunction(() => /multiblade/.test(document.querySelector('#response-out figure')?.textContent ?? ''), null, { timeout: 30_000 });
    const mb = await table();
    check(JSON.stringify(mb.heads.slice(1, 9)) === JSON.stringify(['β0', 'β1c', 'β1s', 'βd', 'ζ0', 'ζ1c', 'ζ1s', 'ζd']), `multiblade: ${mb.heads}`);
    // Blade k at ψ + 2πk/4 (k = 0 to 3): β1c = (1/2) Σ β_k cos ψ_k, βd = (1/4) Σ (−1)^k β_k.
    mb.rows.forEach((row, s) => {
      const psi = (k) => 2 * Math.PI * r.revolutions[s] + (Math.PI * k) / 2;
      const b = [0, 1, 2, 3].map((k) => st(s, 4 * k));
      const c1 = 0.5 * b.reduce((a, v, k) => a + v * Math.cos(psi(k)), 0);
      const d = (b[0] - b[1] + b[2] - b[3]) / 4;
      check(Math.abs(row[2] - c1) <= 1e-6 && Math.abs(row[4] - d) <= 1e-6, `sample ${s}: β1c ${row[2]} against ${c1}, βd ${row[4]} against ${d}`);
    });
    check(/rc=multiblade/.test(page.url()), `the link lacks the multiblade choice: ${page.url()}`);
    const statuses = await page.evaluate(() => window.responseStatuses);
    check(statuses.every((t) => !/Computing/.test(t)) && /^Done/.test(await page.locator('#response-status').textContent()), `the picker computed again: ${statuses}`);
    // The link opens with the same curves.
    const again = await openPage(browser, url, { hash: new URL(page.url()).hash });
    await resultDone(again.page);
    await pageResponse(again.page);
    check(await again.page.locator('#f-rs').inputValue() === 'mb', 'the link did not open with the multiblade coordinates');
    check(problems.length === 0 && again.problems.length === 0, [...problems, ...again.problems].join('\n'));
    await again.context.close();
    await context.close();
  },
  async 'the rotor at ×1 keeps moving visibly: its amplitude held over the envelope, the flap mode still swinging at revolution 3'({ browser, url }) {
    // Hover's flap mode loses 86 % of its amplitude a revolution (|Λ| = 0.137).
    const { page, context, problems } = await openPage(browser, url, { hash: '#v=1&view=result&preset=hover&ri=mode&rn=2' });
    check((await resultDone(page)).startsWith('Done'), 'hover did not compute');
    await pageResponse(page);
    await page.locator('#rotor').scrollIntoViewIfNeeded();
    // The largest angle drawn over the fourth revolution, frame by frame.
    const swing = () => page.evaluate(() => {
      const scrub = document.getElementById('rotor-scrub');
      const canvas = document.querySelector('#rotor canvas');
      let big = 0;
      for (let t = 3; t <= 4.0001; t += 0.05) {
        scrub.value = t;
        scrub.dispatchEvent(new Event('input'));
        big = Math.max(big, Number(canvas.dataset.deflection));
      }
      return big;
    });
    const held = await swing();
    const ex = await page.locator('#rotor-ex').inputValue();
    check(await page.locator('#rotor-hold').isChecked() && ex === '1' && held >= 20, `at ×${ex} the flap mode swings ${held}° in revolution 3 to 4`);
    await page.locator('#rotor-hold').uncheck();
    const free = await swing();
    check(free < 1, `without the hold the flap mode still swings ${free}° after three revolutions (e^(6π Re η) = 0.0026 of its start)`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },
};

function withTimeout(promise, ms, what) {
  let timer;
  return Promise.race([
    promise,
    new Promise((_, reject) => { timer = setTimeout(() => reject(new Failure(`${what}: timed out after ${ms / 1000} s`)), ms); }),
  ]).finally(() => clearTimeout(timer));
}

async function main() {
  check(existsSync(path.join(WWW, 'pkg', 'floquet_lab.js')), 'www/pkg is missing: run ./build.sh wasm first');
  check(existsSync(CHROMIUM), `Chromium not found at ${CHROMIUM} (apt-get install chromium)`);
  const server = await startServer();
  console.log(`serving ${WWW} at ${server.url}`);
  let browser;
  let passed = 0;
  let failed = 0;
  try {
    browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
    // E2E_ONLY=text runs only the tests whose names contain it (for working on one).
    const only = process.env.E2E_ONLY;
    for (const [name, test] of Object.entries(tests).filter(([n]) => !only || n.includes(only))) {
      const t0 = Date.now();
      try {
        await withTimeout(test({ browser, url: server.url }), TEST_TIMEOUT_MS, name);
        passed++;
        console.log(`ok    ${name} (${Date.now() - t0} ms)`);
      } catch (e) {
        failed++;
        console.log(`FAIL  ${name} (${Date.now() - t0} ms)\n      ${String(e.message ?? e).replaceAll('\n', '\n      ')}`);
      }
    }
  } finally {
    if (browser) await browser.close();
    await server.stop();
  }
  console.log(`${passed} passed, ${failed} failed`);
  return failed === 0 ? 0 : 1;
}

main().then(
  (code) => process.exit(code),
  (e) => {
    console.error(`e2e: ${e.message ?? e}`);
    console.log('0 passed, 1 failed');
    process.exit(1);
  },
);
