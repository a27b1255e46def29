// The browser half of the benchmarks, and BENCHMARKS.md: `./build.sh bench` runs
// `floquet-lab bench` natively (its JSON is --native FILE), then this script, which serves
// www/, opens www/bench.html in headless Debian Chromium, times the same cases with the
// library compiled to WebAssembly (src/bench.rs through the exports of src/wasm_api/),
// runs the sweep through a pool of module workers (one per core), and writes the report.
//
//   node tests/e2e/bench.mjs --native target/bench/native.json --out BENCHMARKS.md
//
// Needs www/pkg and www/bench-pkg (./build.sh bench builds both) and Chromium at /usr/bin/chromium (or CHROMIUM).
import { execFileSync, spawn } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const WWW = path.join(ROOT, 'www');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const CHROMIUM_ARGS = [
  '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

function arg(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i >= 0 ? process.argv[i + 1] : fallback;
}

function startServer() {
  return new Promise((resolve, reject) => {
    // The request log (stderr) is dropped: an undrained pipe fills after some hundred requests
    // and the server blocks writing to it.
    const proc = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', WWW], {
      stdio: ['ignore', 'pipe', 'ignore'],
    });
    process.on('exit', () => proc.kill());
    for (const sig of ['SIGINT', 'SIGTERM', 'SIGHUP']) process.on(sig, () => process.exit(130));
    let out = '';
    const timer = setTimeout(() => { proc.kill(); reject(new Error(`static server did not start: ${out}`)); }, 10_000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = /port (\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({
          url: `http://127.0.0.1:${m[1]}`,
          stop: () => new Promise((done) => {
            if (proc.exitCode !== null || proc.signalCode !== null) return done();
            proc.once('exit', () => done());
            proc.kill('SIGTERM');
          }),
        });
      }
    });
  });
}

const sh = (cmd, args) => {
  try { return execFileSync(cmd, args, { cwd: ROOT, encoding: 'utf8' }).trim(); } catch { return ''; }
};

const key = (c) => `${c.method}|${c.scheme}|${c.blades}|${c.eval}|${c.a_eval}`;
const us = (s) => (s == null || !Number.isFinite(s) ? '–' : s >= 1e-3 ? `${(s * 1e3).toFixed(2)} ms` : `${(s * 1e6).toFixed(1)} µs`);
const ns = (s) => (s == null ? '–' : `${(s * 1e9).toFixed(0)} ns`);
const r2 = (x) => (x == null || !Number.isFinite(x) ? '–' : x.toFixed(2));
const setting = (s) => (s.tol !== undefined ? `tol ${s.tol.toExponential(2)}` : `${s.steps} steps`);
const median = (v) => { const w = v.filter(Number.isFinite).sort((a, b) => a - b); return w.length ? w[Math.floor(w.length / 2)] : NaN; };

async function main() {
  if (arg('only', null) === 'hub-slider') return onlyOne(hubSliderLatency);
  if (arg('only', null) === 'air-sweep') return onlyOne(airSweeps);
  const nativeFile = arg('native', path.join(ROOT, 'target/bench/native.json'));
  const outFile = arg('out', path.join(ROOT, 'BENCHMARKS.md'));
  const native = JSON.parse(readFileSync(nativeFile, 'utf8'));
  const load0 = os.loadavg();
  const server = await startServer();
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS, headless: true });
  const wasm = { cases: [], a_eval: [], errors: [] };
  try {
    const page = await browser.newPage();
    const problems = [];
    page.on('pageerror', (e) => problems.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
    await page.goto(`${server.url}/bench.html`);
    await page.waitForFunction(() => window.floquetBench !== undefined, null, { timeout: 60_000 });
    wasm.info = await page.evaluate(() => ({ version: floquetBench.version, cores: floquetBench.cores, userAgent: floquetBench.userAgent }));
    // Warm-up: a second of the most common code paths before anything is timed.
    await page.evaluate((cases) => {
      const t0 = performance.now();
      while (performance.now() - t0 < 1000) {
        for (const c of cases.slice(0, 4)) floquetBench.case(c, 'sparse', 'fourier');
      }
    }, native.plan.cases);
    const total = native.plan.cases.length;
    for (const [i, c] of native.plan.cases.entries()) {
      for (const [ev, ae] of [['sparse', 'fourier'], ['full', 'fourier'], ['sparse', 'dual']]) {
        try {
          // Twice, keeping the second: V8 runs a function first in its baseline compiler
          // (Liftoff) and tiers it up in the background; the second timing is the
          // optimised code, as a page that has been computing for a moment runs it.
          await page.evaluate(([cc, e, a]) => floquetBench.case(cc, e, a), [c, ev, ae]);
          wasm.cases.push(await page.evaluate(([cc, e, a]) => floquetBench.case(cc, e, a), [c, ev, ae]));
        } catch (e) {
          wasm.errors.push(`${c.method} ${c.scheme} ${c.blades} ${ev}/${ae}: ${e.message}`);
        }
      }
      if ((i + 1) % 20 === 0) console.error(`bench.mjs: timed ${i + 1}/${total} cases in Chromium`);
    }
    const blades = [...new Set(native.a_eval.map((a) => a.blades))];
    for (const b of blades) {
      for (const ae of ['dual', 'fourier']) {
        await page.evaluate(([bb, a]) => floquetBench.aEval(bb, a), [b, ae]);
        wasm.a_eval.push(await page.evaluate(([bb, a]) => floquetBench.aEval(bb, a), [b, ae]));
      }
    }
    await page.evaluate(() => floquetBench.sinCos());
    wasm.sin_cos_seconds = await page.evaluate(() => floquetBench.sinCos());
    if (native.sweep) {
      await page.evaluate((s) => floquetBench.point(s), native.sweep.spec);
      wasm.point = await page.evaluate((s) => floquetBench.point(s), native.sweep.spec);
      if (native.trimmed_point) {
        await page.evaluate((s) => floquetBench.trimmedPoint(s), native.sweep.spec);
        wasm.trimmed_point = await page.evaluate((s) => floquetBench.trimmedPoint(s), native.sweep.spec);
      }
      if (native.orbit_solvers) {
        await page.evaluate((s) => floquetBench.orbitSolvers(s), native.sweep.spec);
        wasm.orbit_solvers = await page.evaluate((s) => floquetBench.orbitSolvers(s), native.sweep.spec);
      }
      // A fresh pool of workers each time: the first sweep includes every worker's module
      // compilation and tier-up, the second what the browser has cached by then.
      wasm.sweep_first = await page.evaluate((s) => floquetBench.sweep(s), native.sweep.spec);
      wasm.sweep = await page.evaluate((s) => floquetBench.sweep(s), native.sweep.spec);
    }
    if (native.coupled) wasm.coupled = await coupledRows(page, native.coupled, wasm.errors);
    if (native.hub) wasm.hub = await hubRows(page, native.hub, wasm.errors);
    wasm.live = [];
    for (const preset of ['paper-1-blade', 'paper-5-blade']) wasm.live.push(await liveLatency(browser, server.url, preset));
    wasm.load = await onItsOwn(pageLoad);
    if (wasm.hub) wasm.hub.slider = await hubSliderLatency(browser, server.url);
    if (wasm.hub) wasm.hub.air = await airSweeps(browser, server.url);
    wasm.compute = [];
    for (const preset of ['paper-1-blade', 'paper-5-blade']) wasm.compute.push(await computeLatency(browser, server.url, preset));
    const h5 = native.cases.find((c) => c.method === 'hamming' && c.scheme === 'single-pass' && c.blades === 5 && c.eval === 'sparse' && c.a_eval === 'fourier');
    if (h5) wasm.map = await mapTime(browser, server.url, { preset: 'paper-5-blade', method: 'hamming', scheme: 'single-pass', setting: h5.setting });
    // The same map with every trim solved to what 3 figures need (mf=3).
    if (h5) wasm.map_figures = await mapTime(browser, server.url, { preset: 'paper-5-blade', method: 'hamming', scheme: 'single-pass', setting: h5.setting, figures: 3 });
    // And with the block scheme (uncoupled blades: Φ block-diagonal) at its own 3-figure setting.
    const b5 = native.cases.find((c) => c.method === 'hamming' && c.scheme === 'block' && c.blades === 5 && c.eval === 'sparse' && c.a_eval === 'fourier');
    if (b5) wasm.map_block = await mapTime(browser, server.url, { preset: 'paper-5-blade', method: 'hamming', scheme: 'block', setting: b5.setting, figures: 3 });
    const cp = native.coupled?.point_spec?.base;
    const cset = cp && (cp.tol != null ? { tol: cp.tol } : { steps: cp.steps });
    if (cp) wasm.map_coupled = await mapTime(browser, server.url, { preset: cp.preset, method: cp.method, scheme: cp.scheme, setting: cset });
    if (cp) wasm.map_coupled_figures = await mapTime(browser, server.url, { preset: cp.preset, method: cp.method, scheme: cp.scheme, setting: cset, figures: 3 });
    // The loosened maps' chunks once more, one after another on the bench page's thread:
    // what the points cost, against what the page and its workers add.
    for (const m of [wasm.map_figures, wasm.map_block, wasm.map_coupled_figures]) {
      try {
        if (m?.request) m.serial = await page.evaluate(([r, g, f]) => floquetBench.mapSerial(r, g, f), [m.request, m.grid, m.figures]);
      } catch (e) {
        wasm.errors.push(`map chunks one after another (${m.preset} ${m.method} ${m.scheme}): ${e.message}`);
      }
    }
    if (problems.length) wasm.errors.push(...problems);
  } finally {
    await browser.close();
    await server.stop();
  }
  const report = render(native, wasm, { load0, load1: os.loadavg() });
  writeFileSync(outFile, report);
  writeFileSync(path.join(path.dirname(nativeFile), 'wasm.json'), JSON.stringify(wasm));
  console.error(`bench.mjs: wrote ${path.relative(ROOT, outFile)}`);
  if (wasm.errors.length) {
    console.error(`bench.mjs: ${wasm.errors.length} errors:\n  ${wasm.errors.join('\n  ')}`);
    process.exitCode = 1;
  }
}

/**
 * The live sliders in the page itself (index.html, 2 workers): from a μ slider move to the
 * result, the multipliers, the response and the animation redrawn, one move after the
 * other drawn (the page measures it: Result's data-live-latency). 30 moves after 5 of warm-up.
 */
async function liveLatency(browser, base, preset) {
  const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  await page.goto(`${base}/index.html#v=1&view=result&preset=${preset}&rk=5`);
  await page.waitForFunction(() => /^Done/.test(document.getElementById('response-status')?.textContent ?? ''), null, { timeout: 120_000 });
  await page.click('#live summary');
  const ms = [];
  for (let i = 0; i < 35; i++) {
    const mu = 0.1 + 0.3 * ((i * 7) % 30) / 30;
    const n = await page.evaluate((v) => {
      const s = document.getElementById('live-mu');
      s.value = v;
      s.dispatchEvent(new Event('input', { bubbles: true }));
      return Number(document.getElementById('view-result').dataset.liveDrawn ?? 0);
    }, mu);
    await page.waitForFunction((k) => Number(document.getElementById('view-result').dataset.liveDrawn) > k, n, { timeout: 60_000 });
    if (i >= 5) ms.push(Number(await page.evaluate(() => document.getElementById('view-result').dataset.liveLatency)));
  }
  await page.close();
  ms.sort((a, b) => a - b);
  return { preset, moves: ms.length, median_ms: ms[Math.floor(ms.length / 2)], p90_ms: ms[Math.floor(ms.length * 0.9)], max_ms: ms[ms.length - 1] };
}

/**
 * Opening a link to the Result view (`#v=1&view=result`, the default rotor and method) with a
 * cold cache (a fresh browser context each time: no HTTP cache, no service worker), no
 * network or CPU throttling: the page's own marks (perf.js), `floquet-ready` (views mounted,
 * the workers have the module) and `floquet-first-result` (the first frame with a computed
 * result), from the navigation's start. 7 loads, the median of each.
 */
/** Run `measure(browser, url)` with a server and a browser of its own: a cold start that the
 *  benchmarks before it (their open pages, workers and connections) cannot slow. */
async function onItsOwn(measure) {
  const server = await startServer();
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS, headless: true });
  try {
    return await measure(browser, server.url);
  } finally {
    await browser.close();
    await server.stop();
  }
}

async function pageLoad(browser, base) {
  const loads = [];
  for (let i = 0; i < 7; i++) {
    const context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
    const page = await context.newPage();
    await page.goto(`${base}/index.html#v=1&view=result`, { timeout: 120_000 });
    await page.waitForFunction(() => performance.getEntriesByName('floquet-first-result').length === 1, null, { timeout: 120_000 });
    loads.push(await page.evaluate(() => ({ ready: performance.getEntriesByName('floquet-ready')[0].startTime, first: performance.getEntriesByName('floquet-first-result')[0].startTime })));
    await context.close();
  }
  return { loads: loads.length, ready_ms: median(loads.map((l) => l.ready)), first_result_ms: median(loads.map((l) => l.first)), slowest_ms: Math.max(...loads.map((l) => l.first)) };
}

/**
 * The Ground resonance view's damper slider in the page itself (index.html, its worker pool):
 * from a cx slider's input event to the result drawn for it and painted, as the page measures
 * it (the performance measure `hub-slider-redraw`); 20 moves after 5 of warm-up, each waited
 * for. The Coleman diagram (61 points) and its band follow in the workers and are not in it.
 */
async function hubSliderLatency(browser, base) {
  const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  await page.goto(`${base}/index.html#v=1&view=hub&hp=coleman-4-light`);
  await page.waitForFunction(() => /^Done/.test(document.getElementById('hub-status')?.textContent ?? ''), null, { timeout: 120_000 });
  const ms = [];
  for (let i = 0; i < 25; i++) {
    const n = await page.evaluate((v) => {
      const s = document.getElementById('hub-live-cx');
      const before = performance.getEntriesByName('hub-slider-redraw').length;
      s.value = v;
      s.dispatchEvent(new Event('input', { bubbles: true }));
      return before;
    }, 0.2 + 0.05 * ((i * 7) % 20));
    await page.waitForFunction((k) => performance.getEntriesByName('hub-slider-redraw').length > k, n, { timeout: 60_000 });
    if (i >= 5) ms.push(await page.evaluate(() => performance.getEntriesByName('hub-slider-redraw').at(-1).duration));
  }
  await page.evaluate(() => document.getElementById('hub-live-cx').dispatchEvent(new Event('change', { bubbles: true })));
  await page.close();
  ms.sort((a, b) => a - b);
  return { moves: ms.length, median_ms: ms[Math.floor(ms.length / 2)], p90_ms: ms[Math.floor(ms.length * 0.9)], max_ms: ms[ms.length - 1] };
}

/**
 * The air-resonance rotor-speed sweep in the page itself (index.html, its worker pool): 100
 * rotor speeds of gimbal-hingeless-9, each with its error estimate and named modes, from the
 * tasks' submission to the figure drawn (the performance measure `air-speed-sweep`), after
 * one page load of warm-up. Cold: each of 3 page loads' first sweep, while V8 still runs its
 * baseline code and compiles the optimised one. Warm: the sweeps after 3 edits of the roll
 * damper cphi in each of those pages (the rotor's FTM is computed first, each time). `extra`
 * is added to the link (`&hsc=cyclic`: the scheme chosen, an FTM at each speed); the route
 * and scheme are the ones the page says it ran.
 */
async function airSweepTime(browser, base, extra = '') {
  const [cold, warm, ran] = [[], [], new Set()];
  const last = (page) => page.evaluate(() => performance.getEntriesByName('air-speed-sweep').at(-1)?.duration ?? null);
  for (let i = 0; i < 4; i++) {
    const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
    await page.goto(`${base}/index.html#v=1&view=hub&hp=gimbal-hingeless-9${extra}`);
    await page.waitForFunction(() => performance.getEntriesByName('air-speed-sweep').length > 0, null, { timeout: 180_000 });
    if (i > 0) cold.push(await last(page));
    for (let k = 0; i > 0 && k < 3; k++) {
      const n = await page.evaluate(() => performance.getEntriesByName('air-speed-sweep').length);
      await page.fill('#hf-h-cphi', String(0.21 + 0.01 * (3 * i + k)));
      await page.locator('#hf-h-cphi').dispatchEvent('change');
      await page.waitForFunction((n) => performance.getEntriesByName('air-speed-sweep').length > n, n, { timeout: 180_000 });
      warm.push(await last(page));
    }
    ran.add(`${await page.getAttribute('#air-out', 'data-route')}/${await page.getAttribute('#air-out', 'data-scheme')}`);
    await page.close();
  }
  const mid = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
  return { loads: cold.length, cold_ms: mid(cold), cold_max_ms: Math.max(...cold), edits: warm.length, median_ms: mid(warm), max_ms: Math.max(...warm), ran: [...ran].join(', ') };
}

/** Both sweeps: the page's default (the constant route where it applies) and the cyclic FTM chosen. */
async function airSweeps(browser, base) {
  return { route: await airSweepTime(browser, base), ftm: await airSweepTime(browser, base, '&hsc=cyclic') };
}

/** What one sweep's points were, from the route and scheme the page said it ran. */
function airWhat(air) {
  const [route, scheme] = air.ran.split(', ')[0].split('/');
  const each = route === 'constant' ? 'the constant multiblade matrix\'s eigenvalues, Φ(2π) = L e^{2πW} L⁻¹ for the modes and a second spectrum for the estimate (route constant: nothing integrated)' : `an FTM (N = 16, the ${scheme} scheme) and its companion`;
  return `100 points, each ${each}, with named modes, in the page's workers (${route === 'constant' ? 'two tasks a worker, at least 6 points each' : 'tasks of 6 points'}), then the figure drawn (the page's measure air-speed-sweep)${air.ran.includes(', ') ? `; ran ${air.ran}` : ''}`;
}

/** The rotor-speed sweep's rows: the page's default, then the cyclic FTM chosen. */
function airRows(air) {
  if (!air?.route) return ['| rotor-speed sweep at 100 speeds in the page | – | – | ≤ 100 ms | – | not measured |', ''];
  const rows = [];
  for (const [a, how] of [[air.route, 'no scheme chosen'], [air.ftm, 'the cyclic scheme chosen']]) {
    rows.push(`| rotor-speed sweep at 100 speeds in the page, ${how}, after an edit (gimbal-hingeless-9, 0.65 to 1.64 of its speed; median of ${a.edits} sweeps, 3 edits of cphi in each of ${a.loads} pages; largest ${a.max_ms.toFixed(1)} ms) | – | ${a.median_ms.toFixed(1)} ms | ≤ 100 ms | ${a.median_ms <= 100 ? 'yes' : 'no'} | ${airWhat(a)} |`,
      `| the same, a page load's first sweep (V8 still running its baseline code and compiling the optimised one; median of ${a.loads} loads, largest ${a.cold_max_ms.toFixed(1)} ms) | – | ${a.cold_ms.toFixed(1)} ms | ≤ 100 ms | ${a.cold_ms <= 100 ? 'yes' : 'no'} | ${airWhat(a)} |`);
  }
  return [...rows, ''];
}

/** `--only hub-slider` or `--only air-sweep`: that measurement alone, printed as JSON (no report written). */
async function onlyOne(measure) {
  console.log(JSON.stringify(await onItsOwn(measure)));
}

/**
 * One Compute in the Result view, from the click on Recompute to the report's first screen
 * and the response painted (the page's status says Done for both), and to the whole report
 * painted (the blocks below the first screen are built after it: `#result-body[data-complete]`),
 * each click on a settled page: 20 clicks after 3 of warm-up. With each click the page's own
 * round trip to the worker (its status line), the longest main-thread task (PerformanceObserver,
 * over 50 ms) and the elements drawn at once and in the whole report.
 */
async function computeLatency(browser, base, preset) {
  const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  await page.goto(`${base}/index.html#v=1&view=result&preset=${preset}&rk=5`);
  await page.waitForFunction(() => /^Done/.test(document.getElementById('response-status')?.textContent ?? '') && document.getElementById('result-body').dataset.complete === 'true' &&
    document.getElementById('response-out').dataset.complete === 'true', null, { timeout: 120_000 });
  const clicks = [];
  for (let i = 0; i < 23; i++) {
    const c = await page.evaluate(async () => {
      const status = document.getElementById('result-status');
      const resp = document.getElementById('response-status');
      const body = document.getElementById('result-body');
      const until = (ok) => new Promise((done) => { const poll = () => (ok() ? done() : setTimeout(poll, 0)); setTimeout(poll, 0); });
      // Seen as it happens: a MutationObserver's callback runs in the task that changed the
      // statuses (a poll by timer, clamped to 4 ms, can miss the frame that draws them and
      // add one).
      const seen = (ok) => new Promise((done) => {
        const mo = new MutationObserver(() => { if (ok()) { mo.disconnect(); done(); } });
        for (const e of [status, resp]) mo.observe(e, { childList: true, characterData: true, subtree: true });
      });
      // Painted: the first task after the next animation frame.
      const painted = () => new Promise((ok) => requestAnimationFrame(() => setTimeout(ok, 0)));
      let longest = 0;
      const po = new PerformanceObserver((l) => { for (const e of l.getEntries()) longest = Math.max(longest, e.duration); });
      po.observe({ type: 'longtask' });
      const both = seen(() => /^Done/.test(status.textContent) && /^Done/.test(resp.textContent));
      const t0 = performance.now();
      document.querySelector('#view-result .view-head button').click();
      await both;
      await painted();
      const drawn = performance.now() - t0;
      // Drawn for this click: not the previous report's blocks still waiting (busy).
      const first = body.querySelectorAll('*:not([aria-busy], [aria-busy] *)').length;
      await until(() => body.dataset.complete === 'true');
      await painted();
      const whole = performance.now() - t0;
      for (const e of po.takeRecords()) longest = Math.max(longest, e.duration);
      po.disconnect();
      // Settled for the next click: the response's JSON written too (when the page is idle).
      await until(() => document.getElementById('response-out').dataset.complete === 'true');
      const trip = Number(/Done in ([\d.]+) ms/.exec(status.textContent)?.[1] ?? NaN);
      return { drawn, whole, trip, first, elements: body.querySelectorAll('*').length, longest };
    });
    if (i >= 3) clicks.push(c);
  }
  await page.close();
  const ms = clicks.map((c) => c.drawn).sort((a, b) => a - b);
  return {
    preset, clicks: ms.length, median_ms: ms[Math.floor(ms.length / 2)], p90_ms: ms[Math.floor(ms.length * 0.9)],
    round_trip_ms: median(clicks.map((c) => c.trip)), after_round_trip_ms: median(clicks.map((c) => c.drawn - c.trip)),
    whole_ms: median(clicks.map((c) => c.whole)), longest_task_ms: Math.max(...clicks.map((c) => c.longest)),
    elements_first: median(clicks.map((c) => c.first)), elements: median(clicks.map((c) => c.elements)),
  };
}

/**
 * A 100 × 100 stability map (μ 0.2 to 0.4 × ωζ 0.8 to 1.6) of `preset` in the Sweep view,
 * `method` and `scheme` at `setting` (3 figures): from the click on Run map to the first
 * coarse picture and to the last point drawn, with the longest main-thread task seen.
 * The page computes the map once from the link first (module compilation and tier-up).
 */
async function mapTime(browser, base, { preset, method, scheme, setting, figures = null }) {
  const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  const acc = setting.tol != null ? `acc=tol&tol=${setting.tol}` : `acc=steps&steps=${setting.steps}`;
  const mf = figures === null ? '' : `&mf=${figures}`;
  const grid = { mx: 'mu', mxa: 0.2, mxb: 0.4, mxn: 100, my: 'wz', mya: 0.8, myb: 1.6, myn: 100 };
  const map = Object.entries(grid).map(([k, v]) => `${k}=${v}`).join('&');
  await page.goto(`${base}/index.html#v=1&view=sweep&preset=${preset}&method=${method}&scheme=${scheme}&${acc}&sv=map&${map}${mf}`);
  const finished = () => /^10000 points in/.test(document.getElementById('map-status')?.textContent ?? '');
  await page.waitForFunction(finished, null, { timeout: 600_000 });
  const out = await page.evaluate(async () => {
    let longest = 0;
    const po = new PerformanceObserver((l) => { for (const e of l.getEntries()) longest = Math.max(longest, e.duration); });
    po.observe({ type: 'longtask' });
    const status = document.getElementById('map-status');
    const t0 = performance.now();
    let first = null;
    const mo = new MutationObserver(() => {
      const f = document.querySelector('#map-out figure[data-name="stability-map"]');
      if (first === null && f && Number(f.dataset.partial) > 0) first = performance.now() - t0;
    });
    mo.observe(document.getElementById('map-out'), { subtree: true, childList: true, attributes: true });
    // The request the page sends its workers, for the same chunks timed one after another.
    let request = null;
    const post = Worker.prototype.postMessage;
    Worker.prototype.postMessage = function (msg, ...rest) {
      if (request === null && msg?.kind === 'margins') request = msg.payload.request;
      return post.call(this, msg, ...rest);
    };
    status.textContent = '';
    document.getElementById('map-run').click();
    await new Promise((ok) => { const poll = () => (/^10000 points in/.test(status.textContent) ? ok() : setTimeout(poll, 20)); poll(); });
    await new Promise((done) => requestAnimationFrame(() => setTimeout(done, 0)));
    const total = performance.now() - t0;
    mo.disconnect();
    po.disconnect();
    Worker.prototype.postMessage = post;
    return { first_ms: first, total_ms: total, longest_task_ms: longest, request };
  });
  await page.close();
  return { preset, method, scheme, setting, figures, grid, ...out };
}

/** The coupled rows in Chromium: every case sparse and full (second of two timings), the
 *  A(ψ) times of both rotors and the coupled sweep point. */
async function coupledRows(page, coupled, errors) {
  const out = { cases: [], a_eval: [], point: null };
  for (const c of coupled.plan.cases) {
    for (const ev of ['sparse', 'full']) {
      try {
        await page.evaluate(([cc, e]) => floquetBench.coupledCase(cc, e), [c, ev]);
        out.cases.push(await page.evaluate(([cc, e]) => floquetBench.coupledCase(cc, e), [c, ev]));
      } catch (e) {
        errors.push(`${c.rotor} ${c.method} ${c.scheme} ${ev}: ${e.message}`);
      }
    }
  }
  for (const r of ['coupled-4', 'uncoupled-5']) {
    await page.evaluate((rr) => floquetBench.coupledAEval(rr), r);
    out.a_eval.push(await page.evaluate((rr) => floquetBench.coupledAEval(rr), r));
  }
  if (coupled.point_spec) {
    await page.evaluate((s) => floquetBench.point(s), coupled.point_spec);
    out.point = await page.evaluate((s) => floquetBench.point(s), coupled.point_spec);
  }
  if (coupled.trimmed_spec) {
    await page.evaluate((s) => floquetBench.trimmedPoint(s), coupled.trimmed_spec);
    out.trimmed_point = await page.evaluate((s) => floquetBench.trimmedPoint(s), coupled.trimmed_spec);
  }
  return out;
}

/** What bounds one coupled cell: A(ψ) evaluations × their time, and the A·X products'
 *  multiply-adds at the rate the full evaluation implies (its extra multiply-adds over its
 *  extra time), the rest being the integrator's own vector work on Φ. */
function coupledBound(sparse, full, aEval) {
  const a = sparse.a_evaluations * aEval.seconds;
  const rate = full && full.seconds > sparse.seconds ? (full.product_flops - sparse.product_flops) / (full.seconds - sparse.seconds) : NaN;
  const prod = sparse.product_flops / rate;
  const share = (x) => (Number.isFinite(x) ? `${(100 * x / sparse.seconds).toFixed(0)} %` : '–');
  return `${sparse.steps} steps; A(ψ): ${sparse.a_evaluations} × ${ns(aEval.seconds)} = ${us(a)} (${share(a)}); A·X: ${sparse.product_flops.toExponential(2)} multiply-adds` +
    (Number.isFinite(rate) ? ` at ${(rate / 1e9).toFixed(2)} G/s (implied by the full run) = ${us(prod)} (${share(prod)})` : '') + `; the rest is the method's own work on the ${sparse.n}² components of Φ`;
}

function renderCoupled(nat, wa) {
  const k = (c) => `${c.rotor}|${c.method}|${c.scheme}|${c.eval}`;
  const N = new Map(nat.cases.map((c) => [k(c), c]));
  const W = new Map(wa.cases.map((c) => [k(c), c]));
  const get = (m, rotor, method, scheme, ev = 'sparse') => m.get(k({ rotor, method, scheme, eval: ev }));
  const aOf = (list, rotor) => list.find((a) => a.rotor === rotor);
  const best = (rotor, scheme) => wa.cases.filter((c) => c.rotor === rotor && c.scheme === scheme && c.eval === 'sparse' && !c.at_bound).sort((a, b) => a.seconds - b.seconds)[0];
  const met = (v, t) => (Number.isFinite(v) ? (v <= t ? 'yes' : 'no') : '–');
  const L = ['## The coupled rotor and the cyclic scheme', ''];
  const ac = aOf(nat.a_eval, 'coupled-4'), au = aOf(nat.a_eval, 'uncoupled-5');
  L.push(`Rotors: \`coupled-4\` is \`inflow-4-blade-mu0.3\` (4 blades coupled by dynamic inflow, μ = 0.3, moment and propulsive trim; N = ${ac?.n}, A(ψ) has ${ac?.nonzeros} nonzeros of ${ac ? ac.n * ac.n : '?'}); \`uncoupled-5\` is the bench rotor with 5 blades (N = ${au?.n}, ${au?.nonzeros} nonzeros). Each case calibrated for ${nat.plan.figures} figures (sparse evaluation, \`bench::coupled_plan\`); "full" is the same setting with the dense A(ψ). Targets are Chromium's; the best method is the fastest there among the cases not at the bound of the calibration's search.`, '');
  L.push('| figure | native | Chromium (wasm) | target | met | what bounds it (Chromium, counts from the run) |');
  L.push('|---|---|---|---|---|---|');
  const bc = best('coupled-4', 'cyclic');
  if (bc) {
    const [nc, wf, nf] = [get(N, 'coupled-4', bc.method, 'cyclic'), get(W, 'coupled-4', bc.method, 'single-pass'), get(N, 'coupled-4', bc.method, 'single-pass')];
    const wa4 = aOf(wa.a_eval, 'coupled-4');
    L.push(`| coupled 4-blade FTM (N = 19), best method with the cyclic scheme: ${bc.method} (${setting(bc.setting)}) | ${us(nc?.seconds)} | ${us(bc.seconds)} | ≤ 40 µs | ${met(bc.seconds, 40e-6)} | ${coupledBound(bc, get(W, 'coupled-4', bc.method, 'cyclic', 'full'), wa4)} |`);
    if (wf) L.push(`| the same method over the full revolution (single pass) | ${us(nf?.seconds)} | ${us(wf.seconds)} | ≤ 120 µs | ${met(wf.seconds, 120e-6)} | ${coupledBound(wf, get(W, 'coupled-4', bc.method, 'single-pass', 'full'), wa4)} |`);
    if (wf) L.push(`| cyclic / full revolution time at n = 4 | ${r2(nc?.seconds / nf?.seconds)} | ${r2(bc.seconds / wf.seconds)} | ≤ 0.35 | ${met(bc.seconds / wf.seconds, 0.35)} | A(ψ) evaluations ${bc.a_evaluations} / ${wf.a_evaluations} = ${r2(bc.a_evaluations / wf.a_evaluations)}, multiply-adds ${r2(bc.product_flops / wf.product_flops)}, steps ${bc.steps} / ${wf.steps}: one passage is a quarter of the revolution, but the step control's start and the power (S⁻¹Φ(T))⁴ (dense N³ products) are paid once |`);
  }
  const bu = best('uncoupled-5', 'cyclic');
  if (bu) {
    L.push(`| uncoupled 5-blade FTM, cyclic scheme: ${bu.method} (${setting(bu.setting)}) | ${us(get(N, 'uncoupled-5', bu.method, 'cyclic')?.seconds)} | ${us(bu.seconds)} | ≤ 30 µs (block scheme over the revolution: 57 µs) | ${met(bu.seconds, 30e-6)} | ${coupledBound(bu, get(W, 'uncoupled-5', bu.method, 'cyclic', 'full'), aOf(wa.a_eval, 'uncoupled-5'))}: the cyclic scheme carries all ${bu.n}² = ${bu.n * bu.n} components of Φ, where the block scheme carries the blades' ${bu.n / 4} blocks of 16 (${4 * bu.n}) |`);
  }
  if (nat.point && wa.point) {
    const sp = nat.point_spec.base;
    L.push(`| coupled sweep point: trim + FTM + report (${sp.method} ${sp.scheme}, ${sp.tol != null ? `tol ${sp.tol.toExponential(2)}` : `${sp.steps} steps`}, μ = 0.3; the fastest cyclic case natively) | ${us(nat.point.total_seconds)} | ${us(wa.point.total_seconds)} | ≤ 3 ms | ${met(wa.point.total_seconds, 3e-3)} | trim ${us(wa.point.trim_seconds)} (${(100 * wa.point.trim_seconds / wa.point.total_seconds).toFixed(0)} %: ${nat.point_trim_iterations ?? '?'} Newton iterations of the moment and propulsive trim, ${wa.point.shooting_iterations} shooting iteration(s), the orbit's ${wa.point.orbit_harmonics} harmonics from ${wa.point.orbit_samples} samples), FTM ${us(wa.point.ftm_seconds)}, the rest (spectrum, modes, multiblade names, checks and, since the coupled rotor has one, the trim's bound of the report) ${us(wa.point.other_seconds)} |`);
  }
  L.push(...coupledTrimmedRow(nat, wa));
  L.push('');
  L.push('One A(ψ) from its series (`bench::time_coupled_a_eval`): per blade 8 entries of the blade rows × (H_A + 1) harmonics and, coupled, the inflow border\'s 27 entries (B, C, D) × (H_B + 1) with their own cos/sin recurrence, each a multiply-add pair; the A(ψ) time of the bounds above is this one.', '');
  L.push('| rotor | H_A / H_B | flops | sin_cos | one A(ψ) native | wasm |', '|---|---|---|---|---|---|');
  for (const a of nat.a_eval) L.push(`| ${a.rotor} (N = ${a.n}, ${a.nonzeros} nonzeros) | ${a.blade_harmonics ?? '–'} / ${a.border_harmonics ?? '–'} | ${a.flops ?? '–'} | ${a.sin_cos} | ${ns(a.seconds)} | ${ns(aOf(wa.a_eval, a.rotor)?.seconds)} |`);
  L.push('');
  L.push('| rotor | method | scheme | setting | steps | A(ψ) evals | A·X multiply-adds sparse | sparse native | full native | sparse wasm | full wasm | wasm/native (sparse) |');
  L.push('|---|---|---|---|---|---|---|---|---|---|---|---|');
  for (const c of nat.plan.cases) {
    const s = get(N, c.rotor, c.method, c.scheme), w = get(W, c.rotor, c.method, c.scheme);
    L.push(`| ${c.rotor} | ${c.method} | ${c.scheme} | ${setting(c.setting)}${c.at_bound ? ' (at bound)' : ''} | ${s?.steps ?? '–'} | ${s?.a_evaluations ?? '–'} | ${s ? s.product_flops.toExponential(2) : '–'} | ${us(s?.seconds)} | ${us(get(N, c.rotor, c.method, c.scheme, 'full')?.seconds)} | ${us(w?.seconds)} | ${us(get(W, c.rotor, c.method, c.scheme, 'full')?.seconds)} | ${r2(w?.seconds / s?.seconds)} |`);
  }
  for (const f of nat.plan.failures) L.push(`| not calibrated: ${f} | | | | | | | | | | | |`);
  L.push('');
  return L;
}

function render(native, wasm, { load0, load1 }) {
  const nat = new Map(native.cases.map((c) => [key(c), c]));
  const wa = new Map(wasm.cases.map((c) => [key(c), c]));
  const get = (m, method, scheme, blades, ev = 'sparse', ae = 'fourier') => m.get(key({ method, scheme, blades, eval: ev, a_eval: ae }));
  const cpu = os.cpus();
  const commit = sh('git', ['rev-parse', '--short', 'HEAD']);
  const dirty = sh('git', ['status', '--porcelain']) ? ' (with uncommitted changes)' : '';
  const rustc = sh('rustc', ['--version']);
  const chromiumVersion = (wasm.info?.userAgent.match(/Chrome\/([\d.]+)/) || [])[1] || '?';
  const L = [];
  L.push('# Benchmarks', '');
  L.push('Generated by `./build.sh bench` (native: `floquet-lab bench`; browser: `tests/e2e/bench.mjs` driving');
  L.push('`www/bench.html` in headless Chromium). Do not edit by hand: run the command again.', '');
  L.push(`* date: ${new Date().toISOString().replace(/\.\d+Z$/, 'Z')}`);
  L.push(`* commit: ${commit}${dirty}`);
  L.push(`* machine: ${cpu[0]?.model ?? '?'}, ${cpu.length} cores (${os.platform()} ${os.release()}); load average ${load0.map((x) => x.toFixed(2)).join(' ')} at the start of the browser half, ${load1.map((x) => x.toFixed(2)).join(' ')} at its end`);
  L.push(`* toolchains: ${rustc}; Chromium ${chromiumVersion} (${wasm.info?.cores ?? '?'} hardware threads seen by the page)`);
  L.push(`* rotor: preset \`${native.plan.preset}\` (the paper's Table 2 rotor) with n blades; every setting calibrated for ${native.plan.figures} significant figures on every damping value (\`study::calibrate\` against \`study::reference\`) per method, scheme and blade count, on sparse evaluation; full evaluation takes the same setting`);
  L.push('* times: median of repetitions (at least 50 ms in all, batches of at least 4 ms), one thread; FTM time only (the trim is done once per rotor); in Chromium each cell is timed twice and the second kept (V8 tiers wasm up from its baseline compiler in the background)', '');
  L.push('* wasm: built with `-C target-feature=+simd128` and optimised by `wasm-opt -O3` (npm binaryen, tools/binaryen) unless build.sh said otherwise', '');
  L.push('Absolute times vary between machines; the ratios below are measured in one run on one machine.', '');

  // ---- headline ----
  const h5n = get(nat, 'hamming', 'single-pass', 5), h5w = get(wa, 'hamming', 'single-pass', 5);
  const h1n = get(nat, 'hamming', 'single-pass', 1), h1w = get(wa, 'hamming', 'single-pass', 1);
  const h5dn = get(nat, 'hamming', 'single-pass', 5, 'sparse', 'dual'), h5dw = get(wa, 'hamming', 'single-pass', 5, 'sparse', 'dual');
  L.push('## Headline', '');
  L.push('| figure | native | Chromium (wasm) | wasm/native | target |');
  L.push('|---|---|---|---|---|');
  if (h5n && h5w) L.push(`| 5-blade Hamming single-pass sparse FTM, 3 figures (${setting(h5n.setting)}, ${h5n.steps} steps) | ${us(h5n.seconds)} | ${us(h5w.seconds)} | ${r2(h5w.seconds / h5n.seconds)} | ≤ 0.5 ms in Chromium (paper: 99 s); wasm/native ≤ 1.6 |`);
  if (h1n && h1w) L.push(`| 1-blade Hamming single-pass sparse FTM, 3 figures (${setting(h1n.setting)}) | ${us(h1n.seconds)} | ${us(h1w.seconds)} | ${r2(h1w.seconds / h1n.seconds)} | ≤ 50 µs in Chromium |`);
  const b5n = get(nat, 'hamming', 'block', 5), b5w = get(wa, 'hamming', 'block', 5);
  if (b5n && b5w) L.push(`| 5-blade Hamming **block** single pass (diagonal blocks only, not in the paper), sparse, 3 figures (${setting(b5n.setting)}, ${b5n.steps} steps) | ${us(b5n.seconds)} | ${us(b5w.seconds)} | ${r2(b5w.seconds / b5n.seconds)} | |`);
  if (h5dn && h5dw) L.push(`| the 5-blade FTM with A(ψ) by dual numbers (before the A(ψ) series) | ${us(h5dn.seconds)} | ${us(h5dw.seconds)} | ${r2(h5dw.seconds / h5dn.seconds)} | |`);
  if (native.sweep && wasm.sweep) {
    const p = native.sweep.points;
    L.push(`| ${p}-point sweep of the 5-blade rotor (μ ${native.sweep.spec.axis.from} to ${native.sweep.spec.axis.to}, trim + Hamming FTM + report per point, trims warm-started from the neighbours) | ${native.sweep.seconds.toFixed(2)} s on ${native.sweep.threads} threads (${native.sweep.ftms_per_second.toFixed(0)} FTM/s) | ${wasm.sweep.seconds.toFixed(2)} s on ${wasm.sweep.workers} module workers (${(p / wasm.sweep.seconds).toFixed(0)} FTM/s); the first pool of the page: ${wasm.sweep_first.seconds.toFixed(2)} s | ${r2(wasm.sweep.seconds / native.sweep.seconds)} | ≤ 2 s in the page on 2 cores |`);
  }
  const allRatios = native.cases.map((c) => { const w = wa.get(key(c)); return w ? w.seconds / c.seconds : NaN; });
  L.push(`| median wasm/native over all ${allRatios.filter(Number.isFinite).length} timed cells | | | ${r2(median(allRatios))} | |`);
  L.push('');

  // ---- ratios ----
  L.push('## Ratios (Hamming, the paper\'s method)', '');
  L.push('| blades | N | single-pass/N-pass native | wasm | sparse/full single-pass native | wasm | sparse/full N-pass native | wasm | Fourier/dual A(ψ), single-pass sparse native | wasm | block/single-pass (sparse) native | wasm |');
  L.push('|---|---|---|---|---|---|---|---|---|---|---|---|');
  const bl = [...new Set(native.plan.cases.map((c) => c.blades))].sort((a, b) => a - b);
  for (const b of bl) {
    const q = (m, s, e = 'sparse', a = 'fourier') => get(m, 'hamming', s, b, e, a)?.seconds;
    const ratio = (x, y) => (x && y ? x / y : NaN);
    L.push(`| ${b} | ${4 * b} | ${r2(ratio(q(nat, 'single-pass'), q(nat, 'n-pass')))} | ${r2(ratio(q(wa, 'single-pass'), q(wa, 'n-pass')))} | ${r2(ratio(q(nat, 'single-pass'), q(nat, 'single-pass', 'full')))} | ${r2(ratio(q(wa, 'single-pass'), q(wa, 'single-pass', 'full')))} | ${r2(ratio(q(nat, 'n-pass'), q(nat, 'n-pass', 'full')))} | ${r2(ratio(q(wa, 'n-pass'), q(wa, 'n-pass', 'full')))} | ${r2(ratio(q(nat, 'single-pass'), q(nat, 'single-pass', 'sparse', 'dual')))} | ${r2(ratio(q(wa, 'single-pass'), q(wa, 'single-pass', 'sparse', 'dual')))} | ${r2(ratio(q(nat, 'block'), q(nat, 'single-pass')))} | ${r2(ratio(q(wa, 'block'), q(wa, 'single-pass')))} |`);
  }
  L.push('');

  // ---- A(ψ) ----
  const oc = native.op_counts;
  const sc = native.sin_cos_seconds;
  const ae = (list, b, a) => list.find((x) => x.blades === b && x.a_eval === a);
  L.push('## One A(ψ) evaluation', '');
  L.push('`eval_a` of the sparse rotor (every blade\'s two dense rows), median over azimuths spread round the revolution.', '');
  L.push('| blades | dual numbers native | wasm | Fourier series native | wasm | dual/Fourier native | wasm |');
  L.push('|---|---|---|---|---|---|---|');
  for (const b of [...new Set(native.a_eval.map((a) => a.blades))]) {
    const dn = ae(native.a_eval, b, 'dual'), fn = ae(native.a_eval, b, 'fourier'), dw = ae(wasm.a_eval, b, 'dual'), fw = ae(wasm.a_eval, b, 'fourier');
    L.push(`| ${b} | ${ns(dn?.seconds)} | ${ns(dw?.seconds)} | ${ns(fn?.seconds)} | ${ns(fw?.seconds)} | ${r2(dn?.seconds / fn?.seconds)} | ${r2(dw?.seconds / fw?.seconds)} |`);
  }
  L.push('');
  L.push('### Operation count', '');
  const t = oc.scalar_ops;
  L.push(`Counted by running the blade equations (\`Blade::accelerations\`) on a counting scalar type (\`bench::op_counts\`; the values agree with the dual-number run: ${native.tally_matches_dual}):`);
  L.push(`${t.add} scalar ±, ${t.mul} ×, ${t.div} ÷, ${t.add_c} ± constant, ${t.mul_c} × constant, ${t.div_c} ÷ constant, ${t.neg} negations, ${t.trig} single sin or cos and ${t.sin_cos} sin_cos per block.`, '');
  L.push(`* **dual numbers** (4 derivative slots): ${oc.dual_flops} flops (a dual add is 5 flops, a multiply 13, a divide 14, × constant 5, sin_cos 8 plus the call) and ${oc.dual_sin_cos} \`sin_cos\` calls, plus y*(ψ) from the orbit's ${oc.orbit_harmonics} harmonics: ${oc.orbit_flops} flops and 1 \`sin_cos\` — ${oc.dual_flops + oc.orbit_flops} flops and ${oc.dual_sin_cos + 1} \`sin_cos\` per blade.`);
  L.push(`* **Fourier series of A** (${oc.a_series_harmonics} harmonics, truncation error ${oc.a_series_truncation_error.toExponential(1)} against the dual-number rows between the fitting samples): ${oc.a_series_flops_per_blade} flops per blade (8 entries × (H+1) × 2 multiply-adds) plus the cos/sin table, ${oc.a_series_table_flops} flops and 1 \`sin_cos\` per evaluation, shared by the blades.`, '');
  const dualBlade = (list) => ae(list, 1, 'dual')?.seconds;
  const four = (list, b) => ae(list, b, 'fourier')?.seconds;
  const rows = [['native', native.a_eval, sc], ['wasm', wasm.a_eval, wasm.sin_cos_seconds]];
  L.push('One `sin_cos` costs ' + rows.map(([n, , s]) => `${ns(s)} (${n})`).join(', ') + '. Time = flops / rate + calls × t(sin_cos); the rate each measurement implies:', '');
  L.push('| | flops | sin_cos | measured native | implied rate native | measured wasm | implied rate wasm |');
  L.push('|---|---|---|---|---|---|---|');
  const rate = (fl, calls, tm, s) => (tm ? `${(fl / (tm - calls * s) / 1e9).toFixed(2)} Gflop/s` : '–');
  const fd = oc.dual_flops + oc.orbit_flops, cd = oc.dual_sin_cos + 1;
  L.push(`| 1 blade, dual | ${fd} | ${cd} | ${ns(dualBlade(native.a_eval))} | ${rate(fd, cd, dualBlade(native.a_eval), sc)} | ${ns(dualBlade(wasm.a_eval))} | ${rate(fd, cd, dualBlade(wasm.a_eval), wasm.sin_cos_seconds)} |`);
  for (const b of [1, 5]) {
    const ff = b * oc.a_series_flops_per_blade + oc.a_series_table_flops;
    L.push(`| ${b} blade${b > 1 ? 's' : ''}, Fourier | ${ff} | 1 | ${ns(four(native.a_eval, b))} | ${rate(ff, 1, four(native.a_eval, b), sc)} | ${ns(four(wasm.a_eval, b))} | ${rate(ff, 1, four(wasm.a_eval, b), wasm.sin_cos_seconds)} |`);
  }
  L.push('');

  // ---- sweep ----
  if (native.point && wasm.point) {
    L.push('## One sweep point', '');
    L.push('`api::run_ftm` of the 5-blade rotor at the middle of the sweep, and its parts (each the median of its own repetitions).', '');
    L.push('| part | native | wasm |');
    L.push('|---|---|---|');
    for (const [k, name] of [['total_seconds', 'whole point'], ['trim_seconds', 'trim: Newton shooting, loads, orbit Fourier fit, A(ψ) series'], ['ftm_seconds', 'FTM'], ['other_seconds', 'the rest (spectrum, modes, the error estimate’s companion FTM, Liouville, repetition, report)']]) {
      L.push(`| ${name} | ${us(native.point[k])} | ${us(wasm.point[k])} |`);
    }
    L.push(`| shooting iterations / orbit harmonics / samples | ${native.point.shooting_iterations} / ${native.point.orbit_harmonics} / ${native.point.orbit_samples} | |`);
    L.push('');
  }

  L.push(...trimmedPointSection(native, wasm));
  L.push(...orbitSolversSection(native, wasm));

  // ---- live sliders ----
  if (wasm.live?.length) {
    L.push('## Live sliders in the page', '');
    L.push('From a μ slider move in the Result view to the verdict, the modes, the multipliers, the time response (5 revolutions) and the animation redrawn (the chart and the animation only where on screen; off screen they are drawn when scrolled to) and painted (to the first task after the next animation frame), measured by the page (`index.html` with its worker pool, headless Chromium); 30 moves after 5 of warm-up, each waited for. The report and the response come from one trim and one FTM in one worker task; the tables below them (mode shapes, exponents, checks, trim, FTM) are redrawn when the page is next idle. Target: 50 ms.', '');
    L.push('| preset | median | 90th percentile | slowest | target met (median) |');
    L.push('|---|---|---|---|---|');
    for (const l of wasm.live) L.push(`| ${l.preset} | ${l.median_ms.toFixed(1)} ms | ${l.p90_ms.toFixed(1)} ms | ${l.max_ms.toFixed(1)} ms | ${l.median_ms <= 50 ? 'yes' : 'no'} |`);
    L.push('');
  }
  if (wasm.load) {
    const ld = wasm.load;
    L.push('## Loading the page', '');
    L.push(`A link to the Result view opened ${ld.loads} times, each in a fresh browser context (cold cache, no service worker), no throttling, served from localhost: the page's own performance marks from the navigation's start, the median of each. Target: 1 s.`, '');
    L.push('| figure | median | slowest | target | met |');
    L.push('|---|---|---|---|---|');
    L.push(`| page load to ready (views mounted, the workers' module compiled: \`floquet-ready\`) | ${ld.ready_ms.toFixed(0)} ms | – | – | – |`);
    L.push(`| page load to first result (cold cache, no throttling: \`floquet-first-result\`) | ${ld.first_result_ms.toFixed(0)} ms | ${ld.slowest_ms.toFixed(0)} ms | ≤ 1 s | ${ld.first_result_ms <= 1000 ? 'yes' : 'no'} |`, '');
  }
  if (wasm.compute?.length) {
    L.push('## One Compute in the page', '');
    L.push('From a click on Recompute in the Result view to the report\'s first screen (verdict, modes, multipliers, statistics) and its time response (5 revolutions) painted, the page\'s status saying Done for both (seen in the task that sets them, by a MutationObserver; the page\'s default method, DOPRI5 at tol 1e-8, from a cold trim); 20 clicks after 3 of warm-up, each on a settled page. Target: 30 ms. ' +
      'The blocks below the first screen (mode shapes, exponents, checks, trim, FTM, JSON) are built after it, each when scrolled to or one an idle period: "whole report" is the click to the last of them painted. Long tasks are those the browser reports (over 50 ms), from the click to the whole report.', '');
    L.push('| preset | median | 90th percentile | target met (median) | worker round trip (median) | after the round trip (median) | whole report (median) | longest main-thread task | elements drawn at once / whole |');
    L.push('|---|---|---|---|---|---|---|---|---|');
    const ms = (x) => (Number.isFinite(x) ? `${x.toFixed(1)} ms` : '—');
    for (const c of wasm.compute) {
      L.push(`| ${c.preset} | ${ms(c.median_ms)} | ${ms(c.p90_ms)} | ${c.median_ms <= 30 ? 'yes' : 'no'} | ${ms(c.round_trip_ms)} | ${ms(c.after_round_trip_ms)} | ${ms(c.whole_ms)} | ${c.longest_task_ms > 0 ? ms(c.longest_task_ms) : 'none over 50 ms'} | ${c.elements_first} / ${c.elements} |`);
    }
    L.push('', 'What bounds it: the worker\'s round trip (trim, FTM, report and response), then the page drawing the first screen: its script, and the next frame\'s style, layout and paint (the wait for that frame included), which grow with the elements drawn at once.');
    L.push('');
  }
  const maps = [wasm.map, wasm.map_figures, wasm.map_block, wasm.map_coupled, wasm.map_coupled_figures].filter(Boolean);
  if (maps.length) {
    L.push('## A 100 × 100 stability map in the page', '');
    L.push(`μ 0.2 to 0.4 × ωζ 0.8 to 1.6, sparse evaluation at the 3-figure setting, ${wasm.info?.cores ?? '?'} workers: from the click on Run map to the first coarse picture and to the last of the 10 000 points drawn (each worker task at most 24 points for the first pictures, then at most 48 points of one grid row, www/js/mapgrid.js; each trim started from the previous point's). Targets: 0.5 s and 4 s.`, '');
    L.push('Long tasks are those the browser reports (PerformanceObserver, type longtask: over 50 ms).', '');
    L.push('The trim: the tightest (the default), or solved to what 3 figures of the damping need (the map\'s "Trim each point to" setting, `mf=3`; docs/trim.md).', '');
    L.push('| rotor | method | trim | first picture | whole map | points per second | longest main-thread task | targets met |');
    L.push('|---|---|---|---|---|---|---|---|');
    for (const m of maps) {
      L.push(`| ${m.preset} | ${m.method} ${m.scheme}, ${setting(m.setting)} | ${m.figures === null ? 'tightest' : `${m.figures} figures`} | ${m.first_ms === null ? '—' : `${(m.first_ms / 1e3).toFixed(2)} s`} | ${(m.total_ms / 1e3).toFixed(2)} s | ${(1e7 / m.total_ms).toFixed(0)} | ${m.longest_task_ms > 0 ? `${m.longest_task_ms.toFixed(0)} ms` : 'none over 50 ms'} | ${m.first_ms !== null && m.first_ms <= 500 ? 'yes' : 'no'} / ${m.total_ms <= 4000 ? 'yes' : 'no'} |`);
    }
    if (native.point && wasm.point && wasm.map) {
      L.push('', `What bounds the 5-blade map at the tightest trim: 10 000 points × one sweep point (${us(wasm.point.total_seconds)} in wasm, cold trim) / 2 workers = ${(1e4 * wasm.point.total_seconds / 2).toFixed(1)} s; warm-started trims take fewer shooting iterations.`);
    }
    const ct = wasm.coupled?.trimmed_point;
    const cm = wasm.map_coupled_figures;
    if (ct && cm) {
      const per = (1e4 * ct.point_seconds) / (wasm.info?.cores ?? 2);
      const own = cm.serial ? ` A map point costs less: it computes only its least damped mode and starts from points of its chunk (each with its own bound, on its own FTM's exponents, docs/trim.md §7); the same chunks one after another take ${us(cm.serial.seconds / cm.serial.points)} a point (the next table), ${(cm.serial.seconds / (wasm.info?.cores ?? 2)).toFixed(1)} s on ${wasm.info?.cores ?? 2} workers.` : '';
      L.push('', `What bounds the coupled map at 3 figures: the points. 10 000 points × the coupled sweep point at 3 figures (${us(ct.point_seconds)} in wasm, warm-started, of which the trim's bound ${us(ct.bound_seconds)}: its operation counts are in "The coupled rotor and the cyclic scheme" below) / ${wasm.info?.cores ?? 2} workers would be ${per.toFixed(1)} s against the ${(cm.total_ms / 1e3).toFixed(1)} s measured.${own} Its first picture is the first chunk's (at most 24 points): ${cm.first_ms === null ? '—' : `${(cm.first_ms / 1e3).toFixed(2)} s`}.`);
    }
    const serial = maps.filter((m) => m.serial);
    if (serial.length) {
      L.push('', `Where a loosened map's time goes: the same chunks (coarse to fine, as the page makes them, each chunk's first trim from rest, the request the page sent; their number under chunks) computed one after another in one wasm instance on the bench page's thread, against the page's time on ${wasm.info?.cores ?? '?'} workers. The time one instance needs divided by the workers is what the points themselves cost the page; the page's time beyond that is the pool, the page and the browser sharing the cores.`, '');
      L.push('| rotor | method | chunks | points one after another | per point | ÷ workers | the page | the page beyond it |');
      L.push('|---|---|---|---|---|---|---|---|');
      const cores = wasm.info?.cores ?? 2;
      for (const m of serial) {
        const w = m.serial.seconds / cores;
        L.push(`| ${m.preset} | ${m.method} ${m.scheme}, ${m.figures} figures | ${m.serial.chunks} | ${m.serial.seconds.toFixed(2)} s${m.serial.failed ? ` (${m.serial.failed} failed)` : ''} | ${us(m.serial.seconds / m.serial.points)} | ${w.toFixed(2)} s | ${(m.total_ms / 1e3).toFixed(2)} s | ${(m.total_ms / 1e3 - w).toFixed(2)} s |`);
      }
    }
    L.push('');
  }

  // ---- what bounds them ----
  const a5 = (list) => ae(list, 5, 'fourier')?.seconds;
  if (native.estimate?.length) L.push(...renderEstimate(native.estimate));
  if (native.hub && wasm.hub) L.push(...renderHub(native.hub, wasm.hub));
  L.push('## What bounds the figures', '');
  if (h5n && h5w) {
    const share = (t, list) => (h5n.a_evaluations * a5(list)) / t.seconds;
    L.push(`* 5-blade single pass: ${h5n.a_evaluations} A(ψ) evaluations × ${ns(a5(native.a_eval))} = ${(100 * share(h5n, native.a_eval)).toFixed(0)} % of the FTM natively (${(100 * share(h5w, wasm.a_eval)).toFixed(0)} % in wasm); the rest is Hamming's own work on the N² = 400 components of Φ (predictor, modifier, corrector, start and halvings) and the sparse products A·Φ. The block scheme (Φ stays block-diagonal for uncoupled blades) cuts that state to n·16 = 80 components: see its row in the headline and the block/single-pass column.`);
  }
  if (native.point && wasm.point) {
    L.push(`* sweep point: the trim is ${(100 * native.point.trim_seconds / native.point.total_seconds).toFixed(0)} % of it natively (${(100 * wasm.point.trim_seconds / wasm.point.total_seconds).toFixed(0)} % in wasm). A warm-started point takes two tight (1e-13) DOP853 revolutions of the 27-state variational system (the Newton step and its confirmation, loads riding along) and the orbit's sampling (2·64 points, one DOP853 call per interval); the cold point of the table above takes ${native.point.shooting_iterations} shooting iterations.`);
  }
  L.push('* wasm/native: Chromium runs the same code 1.1-1.4× slower in most cells (median above); one `sin_cos` is 1.7× slower in wasm (libm compiled to wasm against glibc\'s), which weighs on the dual-number path (4 calls per blade) more than on the series (1 per evaluation).');
  L.push('* Fourier vs dual A(ψ): the series costs 8·(H+1) multiply-add pairs per blade and one shared table; at one blade the table\'s recurrence (a serial chain of H steps) dominates, hence the lower implied rate there.', '');

  if (native.coupled && wasm.coupled) L.push(...renderCoupled(native.coupled, wasm.coupled));

  // ---- all cases ----
  L.push('## Every method × scheme × evaluation × blades', '');
  L.push('FTM time at the calibrated setting; "dual" is sparse evaluation with A(ψ) from dual numbers instead of its Fourier series.', '');
  L.push('| method | scheme | blades | setting | steps | A(ψ) evals | sparse native | full native | dual native | sparse wasm | full wasm | dual wasm | wasm/native (sparse) |');
  L.push('|---|---|---|---|---|---|---|---|---|---|---|---|---|');
  for (const c of native.plan.cases) {
    const n = (e, a) => get(nat, c.method, c.scheme, c.blades, e, a);
    const w = (e, a) => get(wa, c.method, c.scheme, c.blades, e, a);
    const s = n('sparse', 'fourier');
    L.push(`| ${c.method} | ${c.scheme} | ${c.blades} | ${setting(c.setting)} | ${s?.steps ?? '–'} | ${s?.a_evaluations ?? '–'} | ${us(s?.seconds)} | ${us(n('full', 'fourier')?.seconds)} | ${us(n('sparse', 'dual')?.seconds)} | ${us(w('sparse', 'fourier')?.seconds)} | ${us(w('full', 'fourier')?.seconds)} | ${us(w('sparse', 'dual')?.seconds)} | ${r2(w('sparse', 'fourier')?.seconds / s?.seconds)} |`);
  }
  L.push('');
  if (native.plan.failures.length) {
    L.push('## Not calibrated', '');
    for (const f of native.plan.failures) L.push(`* ${f.method} ${f.scheme}, ${f.blades} blades: ${f.error}`);
    L.push('');
  }
  if (wasm.errors.length) {
    L.push('## Errors in the browser run', '');
    for (const e of wasm.errors) L.push(`* ${e}`);
    L.push('');
  }
  L.push(`Calibration took ${native.plan.seconds.toFixed(1)} s natively.`, '');
  return L.join('\n');
}

main().catch((e) => { console.error(`bench.mjs: ${e.stack || e}`); process.exit(1); });

/** The coupled sweep point as a sweep at 3 figures computes it (src/bench.rs
 *  `coupled_trimmed_spec`, `trimmed_point`): its row, and what bounds it with the bound's
 *  operation counts (docs/trim.md §5). */
function coupledTrimmedRow(nat, wa) {
  const nnz = nat.a_eval?.find((a) => a.rotor === 'coupled-4')?.nonzeros;
  const n = nat.trimmed_point;
  const w = wa.trimmed_point;
  if (!n || !w) return [];
  const sp = nat.trimmed_spec.base;
  const ax = nat.trimmed_spec.axis;
  const step = (ax.to - ax.from) / (ax.points - 1);
  const mu = ax.from + step * Math.floor(ax.points / 2);
  const blades = 4;
  const S = Math.ceil(32 / blades) * blades;
  const N = 4 * blades + 3;
  const jac = (6 + n.unknowns) * S;
  const pct = (x) => `${(100 * x / w.point_seconds).toFixed(0)} %`;
  const met = w.point_seconds <= 3e-3 ? 'yes' : 'no';
  return [`| coupled sweep point at 3 figures, as a sweep computes it: trim warm-started from μ = ${(mu - step).toFixed(2)} and ${(mu - 2 * step).toFixed(2)} (\`trim_figures\` = 3), FTM, exponents (${sp.method} ${sp.scheme}, ${sp.tol != null ? `tol ${sp.tol.toExponential(2)}` : `${sp.steps} steps`}, μ = ${mu.toFixed(2)}) | ${us(n.point_seconds)} | ${us(w.point_seconds)} | ≤ 3 ms | ${met} | ` +
    `trim ${us(w.trim_seconds)} (${pct(w.trim_seconds)}; ${n.trim_iterations} Newton iteration(s), ${n.orbit_solves} orbit(s) solved, ${n.orbit_steps} DOP853 steps of the 27-state variational system, solved to ${n.tolerance.toExponential(0)}, bound ${n.bound.toExponential(1)}, the orbit's ${n.harmonics} harmonics from ${n.samples} samples), ` +
    `of it the bound ${us(w.bound_seconds)} (${pct(w.bound_seconds)}: ${jac} dual-number evaluations of the blade's coupled Jacobian (2S half steps, 4S for ∂/∂y, ${n.unknowns}S for the controls, S = ${S}); Φ over the first of the ${blades} blade passages only (the revolution repeats it with the blades renamed): ${4 * S / blades} RK4 stage products of A's ${nnz ?? '?'} nonzeros by the ${N} columns of Φ, as many backwards by the left vectors' real and imaginary columns, the dense products Φ_j v at the ${S / blades} step points; one inverse iteration per eigenvalue of the passage operator up to conjugates, the inverse of the eigenvector matrix; the integrands at ${S / blades} step points × ${blades} blades); ` +
    `FTM ${us(w.ftm_seconds)}, exponents ${us(w.spectrum_seconds)}; at the tightest trim with the full report ${us(w.tight_point_seconds)} |`];
}

/** The trimmed sweep point (src/bench.rs `trimmed_point`): its parts, the target and, where
 *  it is missed, the work that bounds it. */
function trimmedPointSection(native, wasm) {
  const n = native.trimmed_point;
  const w = wasm.trimmed_point;
  if (!n || !w) return [];
  const L = ['## One trimmed sweep point', ''];
  const ax = native.sweep.spec.axis;
  const mu = ax.from + ((ax.to - ax.from) * Math.floor(ax.points / 2)) / (ax.points - 1);
  L.push(`The 5-blade rotor at μ = ${mu.toFixed(3)} under moment-propulsive trim, Hamming single pass at the sweep's 3-figure setting, the trim solved to what 3 figures need (\`trim_figures\` = 3, docs/trim.md) and warm-started from the two previous points, only the exponents computed (as \`study sweep\` computes a point). Each part is the median of its own repetitions.`, '');
  L.push('| part | native | wasm |');
  L.push('|---|---|---|');
  for (const [k, name] of [['point_seconds', '**whole point** (target ≤ 0.4 ms in Chromium)'], ['trim_seconds', 'trim: orbit, loads, orbit and A(ψ) series, bound'], ['ftm_seconds', 'FTM'], ['spectrum_seconds', 'exponents (the sweep report)'], ['bound_seconds', 'of the trim, the bound'], ['tight_point_seconds', 'the same point at the tightest trim with the full report']]) {
    L.push(`| ${name} | ${us(n[k])} | ${us(w[k])} |`);
  }
  L.push(`| trim iterations / orbits solved / DOP853 steps of their revolutions | ${n.trim_iterations} / ${n.orbit_solves} / ${n.orbit_steps} | |`);
  L.push(`| solved to / bound on the exponent error / orbit harmonics / samples | ${n.tolerance.toExponential(0)} / ${n.bound.toExponential(1)} / ${n.harmonics} / ${n.samples} | |`);
  L.push('');
  const met = w.point_seconds <= 0.4e-3;
  L.push(`Target ≤ 0.4 ms in Chromium: ${met ? 'met' : 'missed'} (${us(w.point_seconds)}).`);
  if (!met) {
    const perStep = n.trim_seconds / Math.max(1, n.orbit_steps);
    const solves = `${n.orbit_solves} orbits (the start, then per Newton iteration either one step with the carried Broyden Jacobian or ${n.unknowns} difference columns and a step)`;
    const how = n.orbit_steps > 0
      ? `${n.orbit_steps} DOP853 steps of the 27-state variational system in all (12 stages each: ${12 * n.orbit_steps} evaluations of the blade equations and their dual-number Jacobian), ${us(perStep)} per step including the Fourier fits`
      : `by harmonic balance (${n.shooting_iterations} Newton iteration(s) of the last on ${n.samples} collocation points; see the next section)`;
    L.push(`What bounds it: the trim, ${(100 * n.trim_seconds / n.point_seconds).toFixed(0)} % of the point natively. It solved ${solves}, ${how}; the FTM took ${n.ftm_a_evaluations} A(ψ) evaluations.`);
  }
  L.push('');
  return L;
}

/** Newton shooting against harmonic balance (src/bench.rs `solver_comparison`): the orbit
 *  alone and the whole trimmed point, cold and warm. */
function orbitSolversSection(native, wasm) {
  const n = native.orbit_solvers;
  const w = wasm.orbit_solvers;
  if (!n || !w) return [];
  const L = ['## Orbit solvers: Newton shooting against harmonic balance', ''];
  L.push(`The trimmed point above with its orbit found by Newton shooting (DOP853 and the variational equations, then the Fourier fit), by shooting without the variational equations (shooting-chord, warm only: the orbit and its loads alone, 11 states, each Newton step with the previous sweep point's monodromy, then the same fit) or by harmonic balance (Newton on the Fourier series at 2H + 1 collocation points, src/model/harmonic.rs; the solver of every trim looser than the tightest), at the target the 3-figure trim used (${n.orbit.tolerance.toExponential(1)}). Cold: from rest (the trim from its default controls); warm: from the two previous sweep points, extrapolated. Deviation: largest |series − tightest shooting orbit| over ψ. Each time the median of its own repetitions.`, '');
  const chord = n.orbit.rows.find((r) => r.solver === 'shooting-chord');
  if (chord?.iterations === 1) L.push('At this point the warm start (extrapolated) already meets the target: the warm shooting rows integrate one revolution each (27 states with the variational equations, 11 without) and then fit the orbit; from a neighbour\'s y*(0) the chord takes 2 to 5 revolutions (tests/trim_bound.rs).', '');
  L.push('| orbit alone | start | native | wasm | Newton iterations | DOP853 steps / dual + f64 evaluations | harmonics / samples | deviation |');
  L.push('|---|---|---|---|---|---|---|---|');
  n.orbit.rows.forEach((r, i) => {
    const work = r.solver.startsWith('shooting') ? `${r.steps} steps` : `${r.jacobian_evaluations} + ${r.evaluations}`;
    L.push(`| ${r.solver} | ${r.start} | ${us(r.seconds)} | ${us(w.orbit.rows[i]?.seconds)} | ${r.iterations} | ${work} | ${r.harmonics} / ${r.samples} | ${r.deviation.toExponential(1)} |`);
  });
  L.push('');
  L.push('| whole trimmed point | start | native | wasm | trim iterations / orbits solved | harmonics | bound |');
  L.push('|---|---|---|---|---|---|---|');
  n.point.forEach((r, i) => {
    L.push(`| ${r.solver} | ${r.start} | ${us(r.seconds)} | ${us(w.point[i]?.seconds)} | ${r.trim_iterations} / ${r.orbit_solves} | ${r.harmonics} | ${r.bound.toExponential(1)} |`);
  });
  L.push('');
  return L;
}

/** The rotor on a moving hub in Chromium: every case natively calibrated, timed (a warm-up
 *  run first), and the Coleman diagram's 200 points at the native fastest setting. */
async function hubRows(page, hub, errors) {
  const out = { cases: [], coleman: null };
  for (const t of hub.cases) {
    try {
      await page.evaluate((c) => floquetBench.hubCase(c), t.case);
      out.cases.push(await page.evaluate((c) => floquetBench.hubCase(c), t.case));
    } catch (e) {
      errors.push(`hub ${t.case.rotor} ${t.case.method} ${t.case.scheme}: ${e.message}`);
    }
  }
  const best = (rotor, list) => list.filter((t) => t.case.rotor === rotor).sort((a, b) => a.seconds - b.seconds)[0];
  const fastest = best('hammond-4-one-out at 26 rad/s', out.cases);
  try {
    if (fastest) out.coleman = await page.evaluate(([c, n]) => floquetBench.coleman(c, n), [fastest.case, 200]);
  } catch (e) {
    errors.push(`hub Coleman diagram: ${e.message}`);
  }
  return out;
}

/** A hub case's counts. A cyclic scheme integrates one blade passage, ⌈K/n⌉ steps of a
 *  setting's K per revolution (floquet/schemes.rs), so its counts are the passage's: 25 steps
 *  on 4 blades are 7 steps, 28 RK4 products and 15 A(ψ) (one per stage time), not another
 *  case's. */
function hubCounts(w, blades) {
  const k = w.case.setting.steps;
  const passage = w.case.scheme.startsWith('cyclic') ? ` over one blade passage, 2π/${blades}${k === undefined ? '' : `: ⌈${k}/${blades}⌉ of the ${k} per revolution`}` : '';
  return `${w.a_evaluations} A(ψ) evaluations (one per stage time) and ${w.rhs_evaluations} A·X products (${w.steps} steps${passage})`;
}

/** The hub's rows: the fastest method of each rotor in Chromium against its target, the
 *  Coleman diagram's points; what bounds each. */
function renderHub(nat, wa) {
  const fastest = (rotor, list) => list.filter((t) => t.case.rotor === rotor).sort((a, b) => a.seconds - b.seconds)[0];
  const L = ['## The rotor on a moving hub', '',
    'Every method calibrated natively to 3 figures of every damping value against DOP853 at 1e-13 (docs/ground_resonance.md; `floquet-lab study hub` compares them all), each timed natively and in Chromium; the fastest in Chromium per rotor (the native time of the same case beside it).', '',
    '| figure | native | Chromium | target | met | what bounds it |', '|---|---|---|---|---|---|'];
  const plane = "the hub's 2×2 solve and the dense blade rows";
  const body = "one sin_cos, M, C, K assembled (each blade's couplings turned from its own axes) and M⁻¹ by the Schur complement on the body's rows per A(ψ), then a dense A·X";
  for (const [rotor, target, what, bound] of [['hammond-4-one-out at 26 rad/s', 15e-6, 'hammond-4 with one damper out (N = 12, full revolution), 3 figures', plane], ['flap-lag-aero-3 with 4 blades', 60e-6, '4-blade flap-lag rotor with hub (N = 20), 3 figures', plane], ['gimbal-hingeless-9 with 4 blades', 60e-6, '4-blade flap-lag rotor with roll and pitch (N = 20; gimbal-hingeless-9 with 4 blades), 3 figures', body]]) {
    // Each of these rotors has 4 blades.
    const w = fastest(rotor, wa.cases);
    if (!w) continue;
    const n = nat.cases.find((t) => t.case.rotor === rotor && t.case.method === w.case.method && t.case.scheme === w.case.scheme);
    const perProduct = w.seconds / w.rhs_evaluations;
    L.push(`| ${what}: ${w.case.method} ${w.case.scheme}, ${setting(w.case.setting)} | ${us(n?.seconds)} | ${us(w.seconds)} | ≤ ${us(target)} | ${w.seconds <= target ? 'yes' : 'no'} | ${hubCounts(w, 4)}, ${us(perProduct)} a product, its share of A(ψ) and of the method's work included: ${bound}, N = ${w.n} |`);
  }
  const c = wa.coleman;
  if (c) {
    const nc = nat.coleman;
    L.push(`| the Coleman diagram's 200 rotor speeds (hammond-4-one-out, 10 to 40 rad/s, ${c.method} ${setting(c.setting)}, each with its error estimate), one worker | ${us(nc?.seconds)} | ${us(c.seconds)} | ≤ 150 ms | ${c.seconds <= 0.15 ? 'yes' : 'no'} | 200 FTMs and their companions; ${c.unstable} of the 200 speeds unstable beyond their estimate |`);
  }
  const sl = wa.slider;
  if (sl) L.push(`| slider to redraw in the page (coleman-4-light, cx slider, median of ${sl.moves} moves; 90th percentile ${sl.p90_ms.toFixed(1)} ms, largest ${sl.max_ms.toFixed(1)} ms) | – | ${sl.median_ms.toFixed(1)} ms | ≤ 50 ms median | ${sl.median_ms <= 50 ? 'yes' : 'no'} | one FTM, its error estimate and the named modes in a worker, then the result redrawn and painted (the page's measure hub-slider-redraw); the Coleman diagram follows |`);
  else L.push('| slider to redraw in the page | – | – | ≤ 50 ms median | – | not measured |');
  L.push(...airRows(wa.air));
  if (nat.failures?.length) L.push(`Not calibrated (left out): ${nat.failures.join('; ')}.`, '');
  return L;
}

/** The error estimate's cost: the companion FTM(s) beside the FTM, natively. */
function renderEstimate(rows) {
  const L = ['## The error estimate', '',
    'Each exponent\'s error estimate is the same FTM once more at a looser setting (docs/numerics.md §11). Native, median of 15 reports each; the companion\'s time over the FTM\'s (the target: the two together at most 2× the FTM alone, so at most 1).', '',
    '| rotor | method, scheme, tol | FTM | companion(s) | companion / FTM (time) | companion / FTM (right-hand sides) |', '|---|---|---|---|---|---|'];
  for (const r of rows) {
    L.push(`| \`${r.preset}\` | ${r.method}, ${r.scheme}, ${r.tol} | ${(1e6 * r.ftm_seconds).toFixed(1)} µs | ${(1e6 * r.companion_seconds).toFixed(1)} µs | ${(r.companion_seconds / r.ftm_seconds).toFixed(2)} | ${(r.companion_rhs / r.ftm_rhs).toFixed(2)} |`);
  }
  L.push('');
  return L;
}
