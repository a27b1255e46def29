// The page's side of worker.js: one worker, requests answered by promises in order.

export class ComputeClient {
  /**
   * @param {(info: {version: string, methods: object[]}) => void} onReady
   * @param {(error: string) => void} onFatal  the worker could not start or load the wasm
   */
  constructor(onReady, onFatal) {
    this.pending = new Map();
    this.nextId = 1;
    this.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.worker.addEventListener('message', (event) => {
      const msg = event.data;
      if (msg.type === 'ready') {
        onReady(msg);
      } else if (msg.type === 'init-error') {
        onFatal(msg.error);
      } else if (msg.type === 'result') {
        const p = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        if (p) p(msg);
      }
    });
    this.worker.addEventListener('error', (event) => {
      onFatal(`the compute worker failed: ${event.message || 'could not load worker.js'}`);
    });
  }

  /** Resolves to {ok: true, report, seconds} or {ok: false, error}. */
  compute(request) {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.pending.set(id, resolve);
      this.worker.postMessage({ id, request });
    });
  }
}
