// Benchmarks in the browser: the same library code as `floquet-lab bench` (src/bench/),
// compiled to WebAssembly. tests/e2e/bench.mjs drives this page headless through
// window.floquetBench; nothing here runs on its own except loading the module.
import init, { bench_a_eval, bench_case, bench_coupled_a_eval, bench_coupled_case, bench_hub_case, bench_coleman, bench_point, bench_sin_cos, bench_solver_comparison, bench_trimmed_point, map_margins, version } from './bench-pkg/floquet_lab.js';
import { coarseToFine, linspace, mapChunks } from './js/mapgrid.js';

const status = document.getElementById('status');

/** Run a sweep spec {base, axis} over a pool of `workers` module workers (default: one per
 *  core), each computing one contiguous stretch; resolves to {seconds, chunks, workers}. */
async function sweep(spec, workers = navigator.hardwareConcurrency || 1) {
  const n = spec.axis.points;
  const per = Math.ceil(n / workers);
  const pool = Array.from({ length: workers }, () => new Worker('bench-worker.js', { type: 'module' }));
  try {
    // Load the module in every worker before the clock starts.
    await Promise.all(pool.map((w) => call(w, { op: 'ready' })));
    const t0 = performance.now();
    const chunks = await Promise.all(pool.map((w, k) =>
      call(w, { op: 'sweep', spec, start: k * per, end: Math.min(n, (k + 1) * per) })));
    return { seconds: (performance.now() - t0) / 1000, chunks, workers };
  } finally {
    pool.forEach((w) => w.terminate());
  }
}

/** A stability map's chunks as the page computes them (js/mapgrid.js: coarse to fine, the
 *  same chunks and request), one after another on this thread: {seconds, chunks, points,
 *  failed}, for what the map's time in the page is made of. `grid`: {mx, mxa, mxb, mxn, my,
 *  mya, myb, myn}. */
function mapSerial(request, grid, figures) {
  const xs = linspace(grid.mxa, grid.mxb, grid.mxn);
  const ys = linspace(grid.mya, grid.myb, grid.myn);
  const { chunks } = mapChunks(xs, ys, coarseToFine(xs.length, ys.length));
  let failed = 0;
  const t0 = performance.now();
  for (const { values } of chunks) {
    const r = map_margins(request, [grid.mx, grid.my], Float64Array.from(values), figures ?? undefined);
    failed += r.error.filter((e) => e !== null).length;
  }
  return { seconds: (performance.now() - t0) / 1000, chunks: chunks.length, points: xs.length * ys.length, failed };
}

function call(worker, msg) {
  return new Promise((resolve, reject) => {
    worker.onmessage = (e) => (e.data.ok ? resolve(e.data.result) : reject(new Error(e.data.error)));
    worker.onerror = (e) => reject(new Error(e.message || 'worker error'));
    worker.postMessage(msg);
  });
}

init().then(() => {
  window.floquetBench = {
    version: version(),
    cores: navigator.hardwareConcurrency || 1,
    userAgent: navigator.userAgent,
    case: (c, evalMode, aEval) => bench_case(c, evalMode, aEval),
    aEval: (blades, aEval) => bench_a_eval(blades, aEval),
    sinCos: () => bench_sin_cos(),
    point: (spec) => bench_point(spec),
    coupledCase: (c, evalMode) => bench_coupled_case(c, evalMode),
    hubCase: (c) => bench_hub_case(c),
    coleman: (c, points) => bench_coleman(c, points),
    coupledAEval: (rotor) => bench_coupled_a_eval(rotor),
    trimmedPoint: (spec) => bench_trimmed_point(spec),
    orbitSolvers: (spec) => bench_solver_comparison(spec),
    sweep,
    mapSerial,
  };
  status.textContent = `ready (floquet-lab ${version()})`;
}, (e) => {
  status.textContent = `could not load the WebAssembly module: ${e}`;
});
