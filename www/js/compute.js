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

/** Timed runs (repeated until minSeconds of wall time) for timing tables. */
export function timedTasks(requests, minSeconds = 0.05) {
  return requests.map((request) => ({ kind: 'timed', payload: { request, minSeconds } }));
}

/** The least damped mode of a report: the largest damping. */
export function leastDamped(report) {
  return report.modes.reduce((a, m) => (m.damping > a.damping ? m : a), report.modes[0]);
}

/**
 * Modes of a report grouped by degree of freedom, the least damped of each group: one
 * entry per distinct dof (lag, flap…), ordered by name. For n blades each mode repeats n
 * times; the group keeps one.
 */
export function modesByDof(report) {
  const out = new Map();
  for (const m of report.modes) {
    const cur = out.get(m.dof);
    if (!cur || m.damping > cur.damping) out.set(m.dof, m);
  }
  return new Map([...out.entries()].sort((a, b) => a[0].localeCompare(b[0])));
}

/** Evenly spaced values from a to b, n of them (n ≥ 2), endpoints exact. */
export function linspace(a, b, n) {
  return Array.from({ length: n }, (_, i) => (i === n - 1 ? b : a + ((b - a) * i) / (n - 1)));
}

/** Log-spaced values from a to b, n of them. */
export function logspace(a, b, n) {
  const la = Math.log10(a);
  const lb = Math.log10(b);
  return Array.from({ length: n }, (_, i) => (i === n - 1 ? b : 10 ** (la + ((lb - la) * i) / (n - 1))));
}

/** Significant figures of x* against the reference x by the paper's eq. (14):
 *  |x − x*| / |x| ≤ ½·10^(1−r), the largest such whole r (∞ when equal). */
export function significantFigures(x, xStar) {
  const rel = Math.abs(x - xStar) / Math.abs(x);
  if (rel === 0) return Infinity;
  return Math.floor(1 - Math.log10(2 * rel));
}
