// Module Web Worker: loads the WebAssembly module once and runs computations off the main
// thread, so the page stays responsive while an FTM is integrated.
//
// Messages in:  {id, request}            request: the FtmRequest object (see api.rs)
// Messages out: {type: 'ready', version, methods}
//               {type: 'init-error', error}
//               {type: 'result', id, ok: true, report, seconds}
//               {type: 'result', id, ok: false, error}
import init, { compute_ftm, methods, version } from './pkg/floquet_lab.js';

const message = (e) => (e && typeof e.message === 'string' ? e.message : String(e));

const ready = init().then(
  () => {
    self.postMessage({ type: 'ready', version: version(), methods: methods() });
    return true;
  },
  (e) => {
    self.postMessage({ type: 'init-error', error: `could not load the WebAssembly module: ${message(e)}` });
    return false;
  },
);

self.addEventListener('message', async (event) => {
  const { id, request } = event.data;
  if (!(await ready)) {
    self.postMessage({ type: 'result', id, ok: false, error: 'the WebAssembly module failed to load' });
    return;
  }
  const t0 = performance.now();
  try {
    const report = compute_ftm(request);
    self.postMessage({ type: 'result', id, ok: true, report, seconds: (performance.now() - t0) / 1000 });
  } catch (e) {
    self.postMessage({ type: 'result', id, ok: false, error: message(e) });
  }
});
