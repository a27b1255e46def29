// Running work on the pool with progress: one place for the views to submit tasks.
import { track } from './progress.js';
import { markComputed } from './state.js';

/** Run tasks [{kind, payload}] as one tracked job; resolves to {cancelled, results, elapsed}. */
export async function runTasks(pool, label, tasks, opts = {}) {
  const job = pool.submit(tasks, label, opts);
  const out = await track(job);
  return { ...out, elapsed: job.elapsed, job };
}

/** One FtmRequest per task. */
export function ftmTasks(requests) {
  return requests.map((payload) => ({ kind: 'ftm', payload }));
}

/** One call of the study module per task: calls = [[fn, ...args], …]. */
export function studyTasks(calls) {
  return calls.map(([fn, ...args]) => ({ kind: 'study', payload: { fn, args } }));
}

/** A study Setting ({tol: x} or {steps: k}) as text. */
export function settingText(s) {
  if (!s) return '—';
  if (s.tol !== undefined) return `tol ${s.tol.toExponential(2)}`;
  return `${s.steps} steps`;
}

/** The least damped mode of a report: the largest damping. */
export function leastDamped(report) {
  return report.modes.reduce((a, m) => (m.damping > a.damping ? m : a), report.modes[0]);
}

export { linspace } from './mapgrid.js';

/**
 * When a view with a long computation of its own (Paper, Compare, Sweep) runs on being shown,
 * from what its output depends on (`keyOf(state)`), and which inputs its results on screen are
 * for:
 * - asked to (`opts.run`: an example, a lesson);
 * - opened from a link (`opts.fromLink`), or a pasted link (`opts.pasted`): unless it shows
 *   that link's inputs already;
 * - Back or Forward (`opts.reload`): only when it shows a result for other inputs, or when it
 *   was computed in that history entry (`opts.computed`, kept across a reload): a view never
 *   run there stays empty until Run, and changes that are not its inputs never rerun it;
 * - never beside its own running computation: a link applied meanwhile is applied when it
 *   ends (`again(opts)`).
 * `run(state, compute)` runs compute(), which resolves to true when it drew its results; a
 * cancelled or failed run leaves the results shown before, and their inputs, as they were.
 */
export function autoRun(name, keyOf, again) {
  let shown = null;
  let running = null;
  let missed = null;
  return {
    wants(opts, state) {
      if (running !== null) {
        if (opts.fromLink || opts.run) missed = opts;
        return false;
      }
      if (opts.run) return true;
      if (!opts.fromLink) return false;
      const key = keyOf(state);
      if (key === shown) return false;
      if (!opts.reload || opts.pasted) return true;
      return shown !== null || (opts.computed ?? []).includes(name);
    },
    get running() { return running !== null; },
    async run(state, compute) {
      if (running !== null) return;
      running = keyOf(state);
      markComputed(name);
      let ok = false;
      try {
        ok = await compute();
      } finally {
        if (ok) shown = running;
        running = null;
      }
      if (missed) { const o = missed; missed = null; again(o); }
    },
  };
}
