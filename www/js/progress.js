// Progress of running jobs: a bar with the percentage, the count and an estimate of the time
// left, and a Cancel button, for every job still running after SHOW_AFTER seconds. Jobs
// shorter than that never flash a bar. The area stays on screen (sticky, style.css) wherever
// the page is scrolled to, so that a job started far down a long view shows there.
import { duration, el } from './dom.js';
import { markFirstResult } from './perf.js';

const SHOW_AFTER_MS = 200;
let area;

export function mountProgress(container) {
  area = container;
}

/** Show job's progress in the shared area; resolves like job.promise. */
export function track(job) {
  let row = null;
  let bar;
  let text;
  // Four times a second, not with every task: a map's tasks come tens a second, and each
  // change of the bar is a frame to paint on a machine whose cores are computing the map.
  const update = () => {
    if (!row) return;
    bar.max = job.unitsTotal;
    bar.value = job.unitsDone;
    const left = job.remaining();
    const elapsed = (performance.now() - job.started) / 1e3;
    const failed = job.unitsFailed ? ` · ${job.unitsFailed} failed` : '';
    const pct = job.unitsTotal ? Math.floor((100 * job.unitsDone) / job.unitsTotal) : 0;
    const now = `${pct} % · ${job.unitsDone} of ${job.unitsTotal}${failed} · ${duration(elapsed)} so far · ` +
      (left === null ? 'estimating the time left…' : `about ${duration(left)} left`);
    if (text.textContent !== now) text.textContent = now;
  };
  const show = () => {
    if (job.finished) return;
    bar = el('progress', { max: job.unitsTotal, value: job.unitsDone, 'aria-label': `${job.label}: progress` });
    text = el('span', { class: 'progress-text' });
    const cancel = el('button', { type: 'button', class: 'secondary cancel', text: 'Cancel', onclick: () => job.cancel() });
    row = el('div', { class: 'job', role: 'status', 'data-job': job.label }, el('strong', { text: job.label }), bar, text, cancel);
    area.append(row);
    update();
  };
  const timer = setTimeout(show, SHOW_AFTER_MS);
  const ticker = setInterval(update, 250);
  job.promise.then(markFirstResult);
  return job.promise.finally(() => {
    clearTimeout(timer);
    clearInterval(ticker);
    if (row) row.remove();
  });
}
