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
