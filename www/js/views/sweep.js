// Sweep: one parameter (each mode's damping and frequency against it, the stability
// boundary marked) and two parameters (a stability map). Each grid point is one FTM
// request with the parameter overridden, run on the worker pool.
import { el, fmt } from '../dom.js';
import { dataTable, figureExports } from '../export.js';
import { lineChart } from '../charts.js';
import { request } from '../state.js';
import { stateInput, syncInput } from '../fields.js';
import { ftmTasks, leastDamped, linspace, runTasks, studyTasks } from '../compute.js';
import { stabilityMap } from '../stabmap.js';

/**
 * The modes of a tracked sweep worth drawing: one of each conjugate pair (Im η ≥ 0 where the
 * mode starts) and one of each set that n blades repeat, named by the degree of freedom of
 * the report's mode it starts as, with its frequency per rev continued from there.
 */
export function distinctModes(tracked, reports) {
  const first = reports.findIndex(Boolean);
  if (first < 0) return [];
  const kept = [];
  for (const series of tracked.modes) {
    const e0 = series[first];
    if (!e0 || e0.im < -1e-12) continue;
    if (kept.some((k) => Math.abs(k.e0.re - e0.re) < 1e-8 && Math.abs(k.e0.im - e0.im) < 1e-8)) continue;
    // The report's mode it starts as: same damping, same frequency modulo 1.
    const dist = (m) => Math.abs(m.damping - e0.re) + Math.abs(((m.frequency - Math.abs(e0.im)) % 1 + 1.5) % 1 - 0.5);
    const mode = reports[first].modes.reduce((a, m) => (dist(m) < dist(a) ? m : a), reports[first].modes[0]);
    // per rev = k + Im η or k − Im η at the start; continue it with the unwrapped Im η.
    const sign = Math.abs((mode.per_rev - Math.round(mode.per_rev)) - mode.frequency) < 1e-9 ? 1 : -1;
    const perRev = series.map((e) => (e ? mode.per_rev + sign * (e.im - e0.im) : null));
    kept.push({ e0, dof: mode.dof, damping: series.map((e) => (e ? e.re : null)), perRev });
  }
  for (const k of kept) {
    const same = kept.filter((x) => x.dof === k.dof);
    k.name = same.length > 1 ? `${k.dof}${same.indexOf(k) + 1}` : k.dof;
  }
  return kept;
}

export function mountSweep(section, ctx) {
  const { store, cat, pool } = ctx;
  const params = new Map(cat.params.map((p) => [p.name, p]));
  const label = (name) => { const p = params.get(name); return `${p.symbol} (${p.name}${p.unit && p.unit !== '-' ? `, ${p.unit}` : ''})`; };

  // A small form bound to state keys: a parameter select and range/count inputs.
  const controls = (keys, idPrefix) => {
    const wrap = el('div', { class: 'sweep-controls' });
    const msg = el('small', { class: 'field-error', role: 'alert', hidden: true });
    const inputs = {};
    for (const [key, text, kind] of keys) {
      const id = `${idPrefix}-${key}`;
      let input;
      if (kind === 'param') {
        input = el('select', { id });
        for (const p of cat.params) input.append(el('option', { value: p.name, text: `${p.symbol}  ${p.name}` }));
        input.addEventListener('change', () => {
          // A new parameter brings its own default range.
          const [a, b] = [`${key}a`, `${key}b`];
          const next = { ...store.state, [key]: input.value };
          store.set({ [key]: input.value, [a]: store.byKey.get(a).fallback(next), [b]: store.byKey.get(b).fallback(next) });
        });
      } else {
        input = stateInput(store, key, text, { id, error: msg, attrs: { inputmode: 'decimal', size: 8 } });
      }
      inputs[key] = input;
      wrap.append(el('div', { class: 'field' }, el('label', { for: id, text }), input));
    }
    wrap.append(msg);
    const render = () => { for (const [key] of keys) syncInput(inputs[key], store.state[key]); };
    return { wrap, render };
  };

  const c1 = controls([['s1', 'Parameter', 'param'], ['s1a', 'from'], ['s1b', 'to'], ['s1n', 'points']], 'sw');
  const c2 = controls([['mx', 'x parameter', 'param'], ['mxa', 'x from'], ['mxb', 'x to'], ['mxn', 'x points'],
    ['my', 'y parameter', 'param'], ['mya', 'y from'], ['myb', 'y to'], ['myn', 'y points']], 'map');
  const run1 = el('button', { type: 'button', id: 'sweep-run', text: 'Run sweep', onclick: () => { store.set({ sv: 'line' }); sweep1(); } });
  const run2 = el('button', { type: 'button', id: 'map-run', text: 'Run map', onclick: () => { store.set({ sv: 'map' }); sweep2(); } });
  const out1 = el('div', { id: 'sweep-out' });
  const out2 = el('div', { id: 'map-out' });
  const st1 = el('p', { class: 'status', id: 'sweep-status', role: 'status' });
  const st2 = el('p', { class: 'status', id: 'map-status', role: 'status' });
  section.append(
    el('div', { class: 'view-head' }, el('h2', { text: 'Sweep' }),
      el('div', { class: 'actions' }, el('button', { type: 'button', class: 'secondary', text: 'Copy link', onclick: () => ctx.copyLink() }))),
    el('p', { class: 'note', text: 'Every point is one FTM of the configuration in Model and method with the swept parameter(s) changed, computed on all cores. The library follows each mode continuously along a one-parameter sweep (study::sweep::track); a mode is named by the degree of freedom it starts as, and n blades’ repeated copies are shown once. The map colours each point by its least damped mode.' }),
    el('div', { class: 'sweep-panels' },
      el('section', { class: 'panel', 'aria-labelledby': 'sweep1-h' }, el('h3', { id: 'sweep1-h', text: 'One parameter' }), c1.wrap, el('div', { class: 'actions' }, run1), st1, out1),
      el('section', { class: 'panel', 'aria-labelledby': 'sweep2-h' }, el('h3', { id: 'sweep2-h', text: 'Two parameters: stability map' }), c2.wrap, el('div', { class: 'actions' }, run2), st2, out2)),
  );
  store.subscribe(() => { c1.render(); c2.render(); });
  c1.render();
  c2.render();

  const base = () => request(store.state, cat);
  const withParams = (req, extra) => ({ ...req, params: { ...(req.params ?? {}), ...extra } });
  let charts = [];

  async function sweep1() {
    const s = store.state;
    if (s.acc === 'digits') { st1.textContent = 'A sweep runs every point at one setting: choose a tolerance or fixed steps in Model and method (calibrate once in Result to find one).'; return; }
    const xs = linspace(s.s1a, s.s1b, s.s1n);
    const req = base();
    run1.disabled = true;
    st1.textContent = `Computing ${xs.length} points…`;
    const { cancelled, results, elapsed } = await runTasks(pool, `Sweep of ${s.s1}`, ftmTasks(xs.map((x) => withParams(req, { [s.s1]: x }))));
    if (cancelled) { run1.disabled = false; st1.textContent = 'Cancelled.'; return; }
    const reports = results.map((r) => (r.ok ? r.value : null));
    const failures = results.map((r, i) => (r.ok ? null : `${s.s1} = ${fmt(xs[i])}: ${r.error}`)).filter(Boolean);
    // The library follows the modes continuously across the sweep (study::sweep::track).
    const points = xs.map((x, i) => ({
      index: i, values: [x], exponents: reports[i]?.exponents ?? null,
      margin: reports[i] ? leastDamped(reports[i]).damping : null, error: results[i].ok ? null : results[i].error,
    }));
    const tr = await runTasks(pool, 'Following the modes', studyTasks([['track_modes', points]]));
    run1.disabled = false;
    if (tr.cancelled) { st1.textContent = 'Cancelled.'; return; }
    if (!tr.results[0].ok) { st1.textContent = `Following the modes failed: ${tr.results[0].error}`; return; }
    const tracked = tr.results[0].value;
    const modes = distinctModes(tracked, reports);
    const margin = tracked.margin.map((m) => (m === null ? NaN : m));
    const bounds = tracked.boundaries.map((b) => {
      const i = xs.findIndex((x, k) => k > 0 && (xs[k - 1] - b) * (x - b) <= 0);
      return { x: b, dir: i > 0 && margin[i - 1] < 0 ? 'stable → unstable' : 'unstable → stable' };
    });
    for (const c of charts) c.destroy();
    out1.replaceChildren();
    const markers = bounds.map((b) => ({ x: b.x, label: `${fmt(b.x, 4)}` }));
    const xl = label(s.s1);
    // One damping chart per mode, each on its own scale (the lag damping is a hundredth of
    // the flap's), then the frequencies together.
    charts = [
      ...modes.map((m, k) => lineChart(out1, { name: `sweep-${s.s1}-${m.name}-damping`, title: `${m.name} mode: damping Re η against ${s.s1}`,
        x: { label: xl }, y: { label: 'Re η (per rad)' }, series: [{ label: `${m.name} mode`, style: k }], data: [xs, m.damping], markers, hlines: [{ y: 0 }], height: 220 })),
      lineChart(out1, { name: `sweep-${s.s1}-frequency`, title: `Frequency against ${s.s1}`, x: { label: xl }, y: { label: 'frequency (/rev)' },
        series: modes.map((m, k) => ({ label: `${m.name} mode`, style: k })), data: [xs, ...modes.map((m) => m.perRev)], markers, height: 220 }),
    ];
    const text = bounds.length === 0
      ? `No stability boundary between ${fmt(xs[0])} and ${fmt(xs[xs.length - 1])}: every point is ${margin.every((d) => !(d > 0)) ? 'stable' : margin.every((d) => d > 0) ? 'unstable' : 'as computed'}.`
      : `Stability boundary (max Re η = 0, linear between grid points): ${bounds.map((b) => `${s.s1} ≈ ${fmt(b.x, 5)} (${b.dir})`).join('; ')}.`;
    out1.prepend(el('p', { class: 'boundary', id: 'sweep-boundary', text }));
    const rows = xs.map((x, i) => {
      const row = { [s.s1]: x };
      for (const m of modes) { row[`${m.name}_damping`] = m.damping[i]; row[`${m.name}_per_rev`] = m.perRev[i]; }
      row.max_damping = Number.isFinite(margin[i]) ? margin[i] : null;
      row.error = results[i].ok ? '' : results[i].error;
      return row;
    });
    out1.append(dataTable({
      name: `sweep-${s.s1}`, caption: `Sweep of ${s.s1}`, id: 'sweep-table', meta: { boundaries: tracked.boundaries },
      columns: [{ key: s.s1, label: xl }, ...modes.flatMap((m) => [{ key: `${m.name}_damping`, label: `${m.name} Re η`, cls: (v) => (v > 0 ? 'unstable' : '') }, { key: `${m.name}_per_rev`, label: `${m.name} /rev` }]),
        { key: 'max_damping', label: 'max Re η' }, { key: 'error', label: 'error' }],
      rows,
    }));
    st1.textContent = `${xs.length} points in ${fmt(elapsed, 3)} s on ${pool.size} workers${failures.length ? `; ${failures.length} failed (first: ${failures[0]})` : ''}.`;
  }

  async function sweep2() {
    const s = store.state;
    if (s.acc === 'digits') { st2.textContent = 'A map runs every point at one setting: choose a tolerance or fixed steps in Model and method (calibrate once in Result to find one).'; return; }
    if (s.mx === s.my) { st2.textContent = 'Choose two different parameters.'; return; }
    const xs = linspace(s.mxa, s.mxb, s.mxn);
    const ys = linspace(s.mya, s.myb, s.myn);
    const req = base();
    const reqs = [];
    for (const y of ys) for (const x of xs) reqs.push(withParams(req, { [s.mx]: x, [s.my]: y }));
    run2.disabled = true;
    st2.textContent = `Computing ${reqs.length} points…`;
    const { cancelled, results, elapsed } = await runTasks(pool, `Map of ${s.mx} × ${s.my}`, ftmTasks(reqs));
    run2.disabled = false;
    if (cancelled) { st2.textContent = 'Cancelled.'; return; }
    const z = ys.map((_, j) => xs.map((_, i) => { const r = results[j * xs.length + i]; return r.ok ? leastDamped(r.value).damping : NaN; }));
    const dof = ys.map((_, j) => xs.map((_, i) => { const r = results[j * xs.length + i]; return r.ok ? leastDamped(r.value).dof : ''; }));
    const spec = { xs, ys, z, xLabel: label(s.mx), yLabel: label(s.my), title: `Stability map: least damped mode over ${s.mx} and ${s.my}` };
    const make = () => stabilityMap(spec);
    const failed = results.filter((r) => !r.ok).length;
    const unstable = z.flat().filter((d) => d > 0).length;
    const rows = [];
    ys.forEach((y, j) => xs.forEach((x, i) => rows.push({ [s.mx]: x, [s.my]: y, max_damping: Number.isFinite(z[j][i]) ? z[j][i] : null, dof: dof[j][i], error: results[j * xs.length + i].ok ? '' : results[j * xs.length + i].error })));
    out2.replaceChildren(
      el('p', { class: 'boundary', id: 'map-summary', text: `${unstable} of ${reqs.length} points unstable; the black line is the boundary max Re η = 0 (linear between grid points)${failed ? `; ${failed} failed (grey)` : ''}.` }),
      el('figure', { class: 'svg-figure', 'data-name': 'stability-map' }, make(), figureExports(`map-${s.mx}-${s.my}`, 'the stability map', make)),
      dataTable({ name: `map-${s.mx}-${s.my}`, caption: 'Stability map points', id: 'map-table',
        columns: [{ key: s.mx, label: label(s.mx) }, { key: s.my, label: label(s.my) }, { key: 'max_damping', label: 'max Re η', cls: (v) => (v > 0 ? 'unstable' : '') }, { key: 'dof', label: 'least damped' }, { key: 'error' }], rows }),
    );
    st2.textContent = `${reqs.length} points in ${fmt(elapsed, 3)} s on ${pool.size} workers.`;
  }

  let autoRan = false;
  return {
    activate(opts = {}) {
      // A shared link to this view shows its numbers: run the one-parameter sweep once.
      if (opts.run || (opts.fromLink && !autoRan)) { autoRan = true; if (store.state.sv === 'map') sweep2(); else sweep1(); }
    },
  };
}
