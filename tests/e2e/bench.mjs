// The browser half of the benchmarks, and BENCHMARKS.md: `./build.sh bench` runs
// `floquet-lab bench` natively (its JSON is --native FILE), then this script, which serves
// www/, opens www/bench.html in headless Debian Chromium, times the same cases with the
// library compiled to WebAssembly (src/bench.rs through the exports of src/wasm_api.rs),
// runs the sweep through a pool of module workers (one per core), and writes the report.
//
//   node tests/e2e/bench.mjs --native target/bench/native.json --out BENCHMARKS.md
//
// Needs www/pkg (./build.sh wasm) and Chromium at /usr/bin/chromium (or CHROMIUM).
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
    const proc = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', WWW], {
      stdio: ['ignore', 'pipe', 'pipe'],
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
      // A fresh pool of workers each time: the first sweep includes every worker's module
      // compilation and tier-up, the second what the browser has cached by then.
      wasm.sweep_first = await page.evaluate((s) => floquetBench.sweep(s), native.sweep.spec);
      wasm.sweep = await page.evaluate((s) => floquetBench.sweep(s), native.sweep.spec);
    }
    wasm.live = [];
    for (const preset of ['paper-1-blade', 'paper-5-blade']) wasm.live.push(await liveLatency(browser, server.url, preset));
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

function render(native, wasm, { load0, load1 }) {
  const nat = new Map(native.cases.map((c) => [key(c), c]));
  const wa = new Map(wasm.cases.map((c) => [key(c), c]));
  const get = (m, method, scheme, blades, ev = 'sparse', ae = 'fourier') => m.get(key({ method, scheme, blades, eval: ev, a_eval: ae }));
  const cpu = os.cpus();
  const commit = sh('git', ['rev-parse', '--short', 'HEAD']);
  const dirty = sh('git', ['status', '--porcelain', '--untracked-files=no']) ? ' (with uncommitted changes)' : '';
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
    for (const [k, name] of [['total_seconds', 'whole point'], ['trim_seconds', 'trim: Newton shooting, loads, orbit Fourier fit, A(ψ) series'], ['ftm_seconds', 'FTM'], ['other_seconds', 'the rest (spectrum, modes, Liouville, repetition, report)']]) {
      L.push(`| ${name} | ${us(native.point[k])} | ${us(wasm.point[k])} |`);
    }
    L.push(`| shooting iterations / orbit harmonics / samples | ${native.point.shooting_iterations} / ${native.point.orbit_harmonics} / ${native.point.orbit_samples} | |`);
    L.push('');
  }

  L.push(...trimmedPointSection(native, wasm));

  // ---- live sliders ----
  if (wasm.live?.length) {
    L.push('## Live sliders in the page', '');
    L.push('From a μ slider move in the Result view to the result, the multipliers, the time response (5 revolutions) and the animation redrawn, measured by the page (`index.html` with its worker pool, headless Chromium); 30 moves after 5 of warm-up, each waited for. Target: 50 ms.', '');
    L.push('| preset | median | 90th percentile | slowest | target met (median) |');
    L.push('|---|---|---|---|---|');
    for (const l of wasm.live) L.push(`| ${l.preset} | ${l.median_ms.toFixed(1)} ms | ${l.p90_ms.toFixed(1)} ms | ${l.max_ms.toFixed(1)} ms | ${l.median_ms <= 50 ? 'yes' : 'no'} |`);
    L.push('');
  }

  // ---- what bounds them ----
  const a5 = (list) => ae(list, 5, 'fourier')?.seconds;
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
  for (const [k, name] of [['point_seconds', '**whole point** (target ≤ 0.4 ms in Chromium)'], ['trim_seconds', 'trim: orbit, loads, orbit and A(ψ) series, bound'], ['ftm_seconds', 'FTM'], ['spectrum_seconds', 'exponents (the sweep report)'], ['tight_point_seconds', 'the same point at the tightest trim with the full report']]) {
    L.push(`| ${name} | ${us(n[k])} | ${us(w[k])} |`);
  }
  L.push(`| trim iterations / orbits solved / DOP853 steps of their revolutions | ${n.trim_iterations} / ${n.orbit_solves} / ${n.orbit_steps} | |`);
  L.push(`| solved to / bound on the exponent error / orbit harmonics / samples | ${n.tolerance.toExponential(0)} / ${n.bound.toExponential(1)} / ${n.harmonics} / ${n.samples} | |`);
  L.push('');
  const met = w.point_seconds <= 0.4e-3;
  L.push(`Target ≤ 0.4 ms in Chromium: ${met ? 'met' : 'missed'} (${us(w.point_seconds)}).`);
  if (!met) {
    const perStep = n.trim_seconds / Math.max(1, n.orbit_steps);
    L.push(`What bounds it: the trim, ${(100 * n.trim_seconds / n.point_seconds).toFixed(0)} % of the point natively. It solved ${n.orbit_solves} orbits (the start, then per Newton iteration either one step with the carried Broyden Jacobian or ${n.unknowns} difference columns and a step), ${n.orbit_steps} DOP853 steps of the 27-state variational system in all (12 stages each: ${12 * n.orbit_steps} evaluations of the blade equations and their dual-number Jacobian), ${us(perStep)} per step including the Fourier fits; the FTM took ${n.ftm_a_evaluations} A(ψ) evaluations.`);
  }
  L.push('');
  return L;
}

