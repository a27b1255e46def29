// Compare: a work-precision diagram of chosen methods (log-log: error of the damping
// against A(ψ) evaluations and against time) and the table of the runs behind it.
// The reference is a tight-tolerance run of the highest-order adaptive method in the
// catalogue; the error of a run is the largest |Re η − Re η_ref| over its modes.
import { duration, el, fmt } from '../dom.js';
import { dataTable } from '../export.js';
import { align, lineChart } from '../charts.js';
import { request } from '../state.js';
import { stateInput, syncInput } from '../fields.js';
import { ftmTasks, logspace, modesByDof, runTasks, significantFigures, timedTasks } from '../compute.js';

/**
 * The reference method: adaptive, of the highest convergence order; among equals DOP853,
 * with which docs/model.md's reference numbers were computed.
 */
export function referenceMethod(cat) {
  const rank = (m) => m.convergence_order + (m.name === 'dop853' ? 0.5 : 0);
  return cat.methods.filter((m) => m.adaptive).sort((a, b) => rank(b) - rank(a))[0];
}

/** Largest damping error and fewest significant figures of `report` against `ref`, by dof. */
export function dampingError(report, ref) {
  const a = modesByDof(report);
  const b = modesByDof(ref);
  let err = 0;
  let digits = Infinity;
  for (const [dof, m] of b) {
    const x = a.get(dof);
    if (!x) return { err: NaN, digits: NaN };
    err = Math.max(err, Math.abs(x.damping - m.damping));
    digits = Math.min(digits, significantFigures(m.damping, x.damping));
  }
  return { err, digits };
}

export function mountCompare(section, ctx) {
  const { store, cat, pool } = ctx;
  const refMethod = referenceMethod(cat);
  const refTol = Math.max(cat.tol_min, 1e-13);
  const boxes = el('fieldset', { class: 'methods' }, el('legend', { text: 'Methods' }));
  for (const m of cat.methods) {
    const b = el('input', { type: 'checkbox', id: `cm-${m.name}`, value: m.name });
    b.addEventListener('change', () => {
      const chosen = cat.methods.map((x) => x.name).filter((n) => section.querySelector(`#cm-${n}`).checked);
      store.set({ cm: chosen });
    });
    boxes.append(el('label', { class: 'check', for: b.id, title: `${m.family}. ${m.source}` }, b, ` ${m.name} (order ${m.order}${m.adaptive ? ', adaptive' : ''})`));
  }
  const fields = [['ctola', 'loosest tolerance'], ['ctolb', 'tightest tolerance'], ['csa', 'fewest steps'], ['csb', 'most steps'], ['cn', 'points per method']];
  const inputs = {};
  const ferr = el('small', { class: 'field-error', role: 'alert', hidden: true });
  const range = el('div', { class: 'sweep-controls' });
  for (const [key, text] of fields) {
    const i = stateInput(store, key, text, { id: `c-${key}`, error: ferr, attrs: { inputmode: 'decimal', size: 8 } });
    inputs[key] = i;
    range.append(el('div', { class: 'field' }, el('label', { for: i.id, text }), i));
  }
  range.append(ferr);
  const run = el('button', { type: 'button', id: 'compare-run', text: 'Run comparison', onclick: () => compare() });
  const status = el('p', { class: 'status', id: 'compare-status', role: 'status' });
  const out = el('div', { id: 'compare-out' });
  const calibrated = el('div', { id: 'calibrated' });
  section.append(
    el('div', { class: 'view-head' }, el('h2', { text: 'Compare methods' }),
      el('div', { class: 'actions' }, el('button', { type: 'button', class: 'secondary', text: 'Copy link', onclick: () => ctx.copyLink() }))),
    el('p', { class: 'note', text: `The configuration of Model and method, run by each chosen method over a range of tolerances (adaptive methods, log-spaced) or step counts (fixed-step methods). Error: the largest |Re η − Re η_ref| over the modes, against ${refMethod ? `${refMethod.name} at tol ${refTol}` : 'no adaptive method'}. Time: the mean of repeated runs (at least 30 ms each, browser clocks being coarse).` }),
    el('div', { class: 'compare-controls' }, boxes, range, el('div', { class: 'actions' }, run)),
    status, out,
    el('h3', { text: 'Calibrated runs' }), calibrated);

  const render = () => {
    for (const m of cat.methods) section.querySelector(`#cm-${m.name}`).checked = store.state.cm.includes(m.name);
    for (const [key] of fields) syncInput(inputs[key], store.state[key]);
    calibrated.replaceChildren(ctx.capabilities.includes('calibrate')
      ? el('p', { class: 'note', text: 'The library offers calibration; this page does not call it yet.' })
      : el('p', { class: 'waiting', text: 'Calibrated runs (the largest tolerance that gives r significant figures of the damping, as the paper chose its tolerances) wait for the library’s study module (floquet_lab::study::calibrate), which is not in this build. The runs above are computed, not calibrated.' }));
  };
  store.subscribe(render);
  render();
  let charts = [];

  async function compare() {
    const s = store.state;
    const chosen = cat.methods.filter((m) => s.cm.includes(m.name));
    if (chosen.length === 0) { status.textContent = 'Choose at least one method.'; return; }
    if (!refMethod) { status.textContent = 'The catalogue has no adaptive method for a reference run.'; return; }
    const base = request(s, cat);
    delete base.tol;
    delete base.steps;
    const runs = [];
    for (const m of chosen) {
      const settings = m.adaptive
        ? logspace(Math.max(s.ctola, s.ctolb), Math.min(s.ctola, s.ctolb), s.cn).map((tol) => ({ tol }))
        : [...new Set(logspace(Math.min(s.csa, s.csb), Math.max(s.csa, s.csb), s.cn).map(Math.round))].map((steps) => ({ steps }));
      for (const set of settings) runs.push({ method: m.name, ...set, req: { ...base, method: m.name, ...set } });
    }
    run.disabled = true;
    status.textContent = `Computing the reference and ${runs.length} runs…`;
    const refReq = { ...base, method: refMethod.name, tol: refTol };
    const { cancelled, results, elapsed } = await runTasks(pool, 'Work-precision', [...ftmTasks([refReq]), ...timedTasks(runs.map((r) => r.req), 0.03)]);
    run.disabled = false;
    if (cancelled) { status.textContent = 'Cancelled.'; return; }
    if (!results[0].ok) { status.textContent = `The reference run failed: ${results[0].error}`; return; }
    const ref = results[0].value;
    const rows = runs.map((r, i) => {
      const res = results[i + 1];
      if (!res.ok) return { method: r.method, setting: r.tol ?? r.steps, error: null, note: res.error };
      const rep = res.value.report;
      const { err, digits } = dampingError(rep, ref);
      const dofs = modesByDof(rep);
      return {
        method: r.method, setting: r.tol !== undefined ? `tol ${r.tol.toExponential(2)}` : `${r.steps} steps`,
        tol: r.tol ?? null, steps_given: r.steps ?? null,
        steps: rep.stats.steps, a_evaluations: rep.stats.a_evaluations, seconds: res.value.timing.ftm_seconds, runs: res.value.timing.runs,
        lag_damping: dofs.get('lag')?.damping ?? null, flap_damping: dofs.get('flap')?.damping ?? null,
        error: err, digits: Number.isFinite(digits) ? digits : null, note: '',
      };
    });
    for (const c of charts) c.destroy();
    out.replaceChildren();
    const curves = (xKey) => chosen.map((m) => {
      const pts = rows.filter((r) => r.method === m.name && r.error > 0 && r[xKey] > 0).sort((a, b) => a[xKey] - b[xKey]);
      return { xs: pts.map((p) => p[xKey]), ys: pts.map((p) => p.error) };
    });
    const chart = (xKey, xLabel, name, title) => {
      const cs = curves(xKey);
      const keep = chosen.filter((_, i) => cs[i].xs.length > 0);
      const data = align(cs.filter((c) => c.xs.length > 0));
      if (keep.length === 0) return null;
      return lineChart(out, { name, title, x: { label: xLabel, log: true }, y: { label: '|Re η − Re η_ref|', log: true },
        series: keep.map((m) => ({ label: m.name })), data, height: 300 });
    };
    charts = [
      chart('a_evaluations', 'A(ψ) evaluations', 'work-precision-evaluations', 'Work-precision: damping error against A(ψ) evaluations'),
      chart('seconds', 'time per FTM (s)', 'work-precision-time', 'Work-precision: damping error against time'),
    ].filter(Boolean);
    const exact = rows.filter((r) => r.error === 0).length;
    out.append(dataTable({
      name: 'work-precision', caption: 'Runs of the work-precision diagram', id: 'compare-table',
      meta: { reference: { method: refMethod.name, tol: refTol, modes: ref.modes.map((m) => ({ dof: m.dof, damping: m.damping, per_rev: m.per_rev })) } },
      columns: [
        { key: 'method' }, { key: 'setting' }, { key: 'steps' }, { key: 'a_evaluations', label: 'A evaluations' },
        { key: 'seconds', label: 'time per FTM', format: (v) => duration(v) }, { key: 'lag_damping', label: 'lag Re η' },
        { key: 'flap_damping', label: 'flap Re η' }, { key: 'error', label: 'max |ΔRe η|' },
        { key: 'digits', label: 'significant figures (14)' }, { key: 'note', label: 'note' },
      ],
      rows,
    }));
    status.textContent = `Reference ${refMethod.name} tol ${refTol}: lag ${fmt(modesByDof(ref).get('lag')?.damping)}, flap ${fmt(modesByDof(ref).get('flap')?.damping)}. ` +
      `${rows.length} runs in ${fmt(elapsed, 3)} s${exact ? `; ${exact} equal to the reference (not plotted on log axes)` : ''}.`;
  }

  let autoRan = false;
  return {
    activate(opts = {}) { if (opts.run || (opts.fromLink && !autoRan)) { autoRan = true; compare(); } },
  };
}
