// One worker of the benchmark sweep pool (www/bench.js): loads the WebAssembly module and
// computes a contiguous stretch of a sweep with the library's own sweep code.
// In: {op: 'ready'} or {op: 'sweep', spec, start, end}. Out: {ok, result} or {ok: false, error}.
import init, { bench_sweep_chunk } from './bench-pkg/floquet_lab.js';

const ready = init();

self.onmessage = async (e) => {
  try {
    await ready;
    const m = e.data;
    const result = m.op === 'sweep' ? bench_sweep_chunk(m.spec, m.start, m.end) : true;
    self.postMessage({ ok: true, result });
  } catch (err) {
    self.postMessage({ ok: false, error: String(err && err.message ? err.message : err) });
  }
};
