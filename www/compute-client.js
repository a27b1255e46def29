// The page's side of worker.js: one worker at a time, each request answered by a promise.
// A worker whose module trapped, or one running a computation the user stops, is
// terminated and replaced by a fresh one.

export class ComputeClient {
  /**
   * @param {(info: {version: string, catalogue: object}) => void} onReady  called once
   * @param {(error: string) => void} onFatal  the worker could not start or load the wasm
   */
  constructor(onReady, onFatal) {
    this.onReady = onReady;
    this.onFatal = onFatal;
    this.readyOnce = false;
    this.pending = new Map();
    this.nextId = 1;
    this.start();
  }

  start() {
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.worker.addEventListener('message', (event) => {
      const msg = event.data;
      if (msg.type === 'ready') {
        if (!this.readyOnce) this.onReady(msg);
        this.readyOnce = true;
      } else if (msg.type === 'init-error') {
        this.onFatal(msg.error);
      } else if (msg.type === 'result') {
        const resolve = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        if (msg.fatal) this.restart();
        if (resolve) resolve(msg);
      }
    });
    this.worker.addEventListener('error', (event) => {
      this.onFatal(`the compute worker failed: ${event.message || 'could not load worker.js'}`);
    });
  }

  /** Terminate the worker; every pending request resolves with {ok: false, error: why}. */
  restart(why = 'the computation was stopped') {
    this.worker.terminate();
    for (const resolve of this.pending.values()) resolve({ ok: false, error: why, stopped: true });
    this.pending.clear();
    this.start();
  }

  /** Resolves to {ok: true, report} or {ok: false, error}. */
  compute(request) {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.pending.set(id, resolve);
      this.worker.postMessage({ id, request });
    });
  }
}
