// Running work on the pool with progress: one place for the views to submit tasks.
import { track } from './progress.js';

/** Run tasks [{kind, payload}] as one tracked job; resolves to {cancelled, results, elapsed}. */
export async function runTasks(pool, label, tasks) {
  const job = pool.submit(tasks, label);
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

/** Evenly spaced values from a to b, n of them (n ≥ 2), endpoints exact. */
export function linspace(a, b, n) {
  return Array.from({ length: n }, (_, i) => (i === n - 1 ? b : a + ((b - a) * i) / (n - 1)));
}

/**
 * When a view with a long computation of its own (Paper, Compare, Sweep) runs on being shown,
 * from what its output depends on (`keyOf(state)`):
 * - asked to (`opts.run`: an example, a rerun);
 * - opened from a link (`opts.fromLink`), once;
 * - on a pasted link (`opts.pasted`) when it does not show that link's inputs already;
 * - on Back or Forward (`opts.reload`) only when it shows a result for other inputs: a view
 *   never run stays empty until Run, and changes that are not its inputs never rerun it.
 * `ran(state)` records the inputs of a computation as it starts (every Run, too).
 */
export function autoRun(keyOf) {
  let shown = null;
  return {
    wants(opts, state) {
      if (opts.run) return true;
      if (!opts.fromLink) return false;
      const key = keyOf(state);
      if (!opts.reload || opts.pasted) return key !== shown;
      return shown !== null && key !== shown;
    },
    ran(state) { shown = keyOf(state); },
  };
}
