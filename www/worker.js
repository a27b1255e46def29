// Module Web Worker: loads the WebAssembly module once and runs computations off the main
// thread, so the page stays responsive while an FTM is integrated.
//
// Messages in:  {id, request}            request: an FtmRequest object (src/api.rs)
// Messages out: {type: 'ready', version, catalogue}
//               {type: 'init-error', error}
//               {type: 'result', id, ok: true, report}
//               {type: 'result', id, ok: false, error, fatal}
// fatal: the module trapped (a Rust panic aborts), so this worker must not be used again.
import init, { catalogue, compute_ftm, last_panic, version } from './pkg/floquet_lab.js';

const message = (e) => (e && typeof e.message === 'string' ? e.message : String(e));

const ready = init().then(
  () => {
    self.postMessage({ type: 'ready', version: version(), catalogue: catalogue() });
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
    self.postMessage({ type: 'result', id, ok: false, error: 'the WebAssembly module failed to load', fatal: true });
    return;
  }
  try {
    self.postMessage({ type: 'result', id, ok: true, report: compute_ftm(request) });
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      const why = last_panic() ?? message(e);
      self.postMessage({ type: 'result', id, ok: false, fatal: true, error: `internal error in the WebAssembly module: ${why}` });
      self.close();
    } else {
      self.postMessage({ type: 'result', id, ok: false, error: message(e) });
    }
  }
});
