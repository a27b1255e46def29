// The page's own performance marks, so that load time can be measured from outside
// (performance.getEntriesByName): `floquet-ready` when the views are mounted and the
// workers have the module, `floquet-first-result` at the first frame that shows a computed
// result. Each is set once, counted from the navigation's start.

const marked = new Set();

function markOnce(name) {
  if (marked.has(name)) return;
  marked.add(name);
  performance.mark(name);
}

export function markReady() { markOnce('floquet-ready'); }

/** After a job with at least one result: the mark at the next frame, once the view drew it. */
export function markFirstResult(out) {
  if (marked.has('floquet-first-result') || out.cancelled || !out.results?.some((r) => r.ok)) return;
  requestAnimationFrame(() => markOnce('floquet-first-result'));
}
