// Browser tests of the Floquet Lab page: headless Debian Chromium driven by playwright-core.
//
// Starts its own static server (python3 -m http.server on a free localhost port) over www/,
// runs every test in a fresh page, stops the server, prints "N passed, M failed" and exits
// non-zero when any test failed.
//
// Needs: www/pkg built (./build.sh wasm), the native CLI (target/release/floquet-lab, or
// FLOQUET_CLI), Chromium at /usr/bin/chromium (or CHROMIUM).
import { execFileSync, spawn } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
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
const TEST_TIMEOUT_MS = 120_000;
const EXPONENT_TOL = 1e-9;

class Failure extends Error {}
function check(cond, what) {
  if (!cond) throw new Failure(what);
}

/** python3 -m http.server on port 0; resolves to {url, stop} once it says which port it took. */
function startServer() {
  return new Promise((resolve, reject) => {
    const proc = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', WWW], {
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
async function openPage(browser, url) {
  const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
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
    if (!r.url().startsWith(url) && !r.url().startsWith('data:')) problems.push(`request to another origin: ${r.url()}`);
  });
  await page.goto(url);
  // Ready: the worker has loaded the wasm and the Compute button is enabled.
  await page.waitForFunction(
    () => document.getElementById('status').textContent === 'Ready.' || !document.getElementById('error').hidden,
    null,
    { timeout: 30_000 },
  );
  const error = await page.locator('#error').textContent();
  check(await page.locator('#error').isHidden(), `the page reported an error while loading: ${error}`);
  return { page, context, problems };
}

/** Fill the form, press Compute and wait for the result or the error. */
async function compute(page, fields) {
  for (const [name, value] of Object.entries(fields)) {
    const el = page.locator(`#${name}`);
    if ((await el.evaluate((e) => e.tagName)) === 'SELECT') await el.selectOption(value);
    else await el.fill(value);
  }
  await page.click('#compute');
  await page.waitForFunction(
    () => /^(Done|Failed|Not computed)/.test(document.getElementById('status').textContent),
    null,
    { timeout: 90_000 },
  );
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
  const out = execFileSync(CLI, ['ftm', ...args, '--json'], { encoding: 'utf8', timeout: 120_000 });
  return JSON.parse(out);
}

const tests = {
  async 'page loads with no console errors'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    const version = await page.locator('#version').textContent();
    check(/^floquet-lab \d+\.\d+\.\d+/.test(version), `version line is "${version}"`);
    const methods = await page.locator('#method option').count();
    check(methods > 1, `the method list has ${methods} entries: the wasm listing did not arrive`);
    const presets = await page.locator('#preset option').allTextContents();
    check(presets.includes('paper-nearest'), `the preset list is [${presets}]`);
    check(await page.locator('#preset').inputValue() === 'paper-nearest', 'paper-nearest is not the first preset');
    check(await page.locator('#compute').isEnabled(), 'Compute stays disabled');
    await page.waitForTimeout(300); // late console errors (favicon and the like)
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'the content security policy is in force (inline script is blocked)'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    const result = await page.evaluate(() => new Promise((resolve) => {
      document.addEventListener('securitypolicyviolation', (e) => resolve({ blocked: e.violatedDirective }));
      const s = document.createElement('script');
      s.textContent = 'window.__inlineRan = true';
      document.head.append(s);
      setTimeout(() => resolve({ blocked: null }), 1000);
    }));
    check(result.blocked === 'script-src-elem', `an injected inline script was not blocked (${JSON.stringify(result)})`);
    check(!(await page.evaluate(() => window.__inlineRan)), 'the injected inline script ran');
    await context.close();
  },

  async 'paper-nearest (tol 1e-10) in the page equals the CLI to 1e-9'({ browser, url }) {
    const expected = cliReport(['--preset', 'paper-nearest', '--tol', '1e-10']);
    const { page, context, problems } = await openPage(browser, url);
    await compute(page, { preset: 'paper-nearest', tol: '1e-10' });
    const error = await page.locator('#error').textContent();
    check(await page.locator('#error').isHidden(), `the page shows an error: ${error}`);
    const got = JSON.parse(await page.locator('#raw-json').textContent());
    check(Array.isArray(got.exponents) && got.exponents.length > 0, 'the page report has no exponents');
    check(
      got.exponents.length === expected.exponents.length,
      `page has ${got.exponents.length} exponents, CLI ${expected.exponents.length}`,
    );
    let largest = 0;
    got.exponents.forEach((z, i) => {
      const e = expected.exponents[i];
      const d = Math.max(Math.abs(z.re - e.re), Math.abs(z.im - e.im));
      largest = Math.max(largest, d);
      check(d <= EXPONENT_TOL, `exponent ${i}: page ${z.re}${z.im >= 0 ? '+' : ''}${z.im}i, CLI ${e.re}${e.im >= 0 ? '+' : ''}${e.im}i (differ by ${d})`);
    });
    console.log(`      ${got.exponents.length} exponents, largest |page - CLI| = ${largest.toExponential(2)}`);
    check(got.n === expected.n, `n: page ${got.n}, CLI ${expected.n}`);
    const [gotShape, cliShape] = [JSON.stringify(shape(got)), JSON.stringify(shape(expected))];
    check(gotShape === cliShape, `the page's report differs in shape from the CLI's:\npage ${gotShape}\nCLI  ${cliShape}`);
    const rows = await page.locator('#exponents tbody tr').count();
    check(rows === expected.exponents.length, `the exponent table has ${rows} rows`);
    mkdirSync(SHOTS, { recursive: true });
    await page.screenshot({ path: path.join(SHOTS, 'paper-nearest.png'), fullPage: true });
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'tol = -1 shows an error naming the field'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    await compute(page, { tol: '-1' });
    check(await page.locator('#error').isVisible(), 'no error is shown');
    const text = await page.locator('#error').textContent();
    check(/\btol\b/.test(text), `the error does not name the field tol: "${text}"`);
    check(text.includes('-1'), `the error does not give the value -1: "${text}"`);
    check(await page.locator('#results').isHidden(), 'results are shown for a rejected request');
    mkdirSync(SHOTS, { recursive: true });
    await page.screenshot({ path: path.join(SHOTS, 'error-tol.png'), fullPage: true });
    await context.close();
  },

  async 'a long computation runs off the main thread and can be stopped'({ browser, url }) {
    const { page, context, problems } = await openPage(browser, url);
    await page.selectOption('#preset', 'paper-5-blade');
    await page.selectOption('#method', 'rk4');
    await page.selectOption('#scheme', 'n-pass');
    await page.selectOption('#eval', 'full');
    await page.fill('#steps', '900000');
    await page.click('#compute');
    await page.waitForTimeout(500);
    check((await page.locator('#status').textContent()) === 'Computing…', 'the slow request finished too soon to test');
    // The main thread answers while the worker integrates.
    const t0 = Date.now();
    await page.evaluate(() => 1 + 1);
    const lag = Date.now() - t0;
    check(lag < 1000, `the page took ${lag} ms to answer during a computation`);
    check(await page.locator('#stop').isVisible(), 'no Stop button while computing');
    await page.click('#stop');
    await page.waitForFunction(() => document.getElementById('status').textContent === 'Stopped.', null, { timeout: 5_000 });
    check(await page.locator('#compute').isEnabled(), 'Compute stays disabled after Stop');
    // The replacement worker computes.
    await page.selectOption('#preset', 'paper-nearest');
    await page.selectOption('#method', '');
    await page.selectOption('#scheme', '');
    await page.selectOption('#eval', '');
    await page.fill('#steps', '');
    await compute(page, {});
    const status = await page.locator('#status').textContent();
    check(status.startsWith('Done'), `after Stop, a new computation ended with "${status}": ${await page.locator('#error').textContent()}`);
    check(problems.length === 0, problems.join('\n'));
    await context.close();
  },

  async 'a tolerance that is not a number is refused in the page'({ browser, url }) {
    const { page, context } = await openPage(browser, url);
    await compute(page, { tol: 'abc' });
    const text = await page.locator('#error').textContent();
    check(text.startsWith('tol:') && text.includes('abc'), `error is "${text}"`);
    const status = await page.locator('#status').textContent();
    check(status === 'Not computed.', `status is "${status}"`);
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
    for (const [name, test] of Object.entries(tests)) {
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
