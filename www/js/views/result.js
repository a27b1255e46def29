// Result: exponents, modes, multipliers on the complex plane, the FTM, statistics, the
// Liouville and repeat checks and the time, for the configuration of the Model view.
import { duration, el, fill, fmt } from '../dom.js';
import { currentProvenance, dataTable, describeFigure, figureExports, usedBy, withProvenance } from '../export.js';
import { complexPlane, PLANE_MIN_SIZE } from '../plane.js';
import { ringPoints, ringZoom, RING } from '../ringzoom.js';
import { phasorDiagram, phasorSheet, shapeRows, shapeSummary } from '../phasors.js';
import { fittedSvg } from '../fit.js';
import { request } from '../state.js';
import { ftmTasks, settingText, studyTasks } from '../compute.js';
import { track } from '../progress.js';
import { mountResponse } from './response.js';
import { plainNote } from './model.js';
import { liveScheduler, mountLive } from './live.js';

/** The report as the CLI prints it with --json (typed arrays as plain lists). */
export function plainReport(report) {
  return { ...report, ftm: Array.from(report.ftm) };
}

const unstable = (v) => (v > 0 ? 'unstable' : '');

/** A table of quantities and their values. */
const kv = (rows, name, caption) => dataTable({ name, caption, columns: [{ key: 'quantity' }, { key: 'value', format: (v) => (typeof v === 'number' ? fmt(v) : v ?? '—') }], rows });

/** A mode's largest multiblade shares, compact: "lag 1c 0.50 · lag 1s 0.50" (at most 3, ≥ 0.05). */
export function topShares(multiblade) {
  const top = Object.entries(multiblade ?? {}).filter(([, v]) => v >= 0.05).sort((a, b) => b[1] - a[1]).slice(0, 3);
  return top.length ? top.map(([k, v]) => `${k} ${v.toFixed(2)}`).join(' · ') : '—';
}

/** A mode's sign as its error estimate allows: yes, no, or cannot tell (also when the estimate was asked for and failed). */
function stableWord(m, report) {
  if (m.error === null && report.config.error_estimate && !report.error_estimate) return 'cannot tell';
  const e = m.error ?? 0;
  if (m.damping + e < 0) return 'yes';
  if (m.damping - e > 0) return 'no';
  return 'cannot tell';
}

/**
 * `x` to the figures its error estimate `err` supports (down to the error's leading digit,
 * 2 to 10), 4 significant figures without an estimate; the exports keep every digit.
 */
export function supported(x, err) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return fmt(x);
  if (err === null || err === undefined || !Number.isFinite(err) || err <= 0) return fmt(x, 4);
  const digits = Math.floor(Math.log10(Math.max(Math.abs(x), err))) - Math.floor(Math.log10(err)) + 1;
  return fmt(x, Math.min(10, Math.max(2, digits)));
}

const errorColumn = {
  key: 'error', label: '± error', unit: 'per rad of ψ',
  title: "estimate of the exponent's error: its difference to the same FTM at a looser setting, plus the trim's error bound: an estimate of the actual error, not a guarantee",
  format: (v) => (v === null || v === undefined ? 'not estimated' : fmt(v, 2)),
};

function modesTable(report) {
  // Two real negative multipliers of one degree of freedom: a pair locked at k + ½ per rev, Im η = ½ (Learn).
  const locked = (m) => !m.pair && m.multiplier.re < 0 && report.modes.filter((x) => !x.pair && x.multiplier.re < 0 && x.dof === m.dof).length >= 2;
  const modes = report.modes.map((m, i) => ({
    mode: i + 1, dof: m.dof, name: m.name, shares: topShares(m.multiblade), damping: m.damping, error: m.error, frequency: m.frequency, per_rev: m.per_rev,
    damping_ratio: m.damping_ratio, flap_share: m.flap_share, stable: stableWord(m, report), locked: locked(m),
  }));
  return dataTable({
    name: 'modes', caption: 'Modes (least damped first)', id: 'modes',
    columns: [
      { key: 'mode', label: '#' }, { key: 'dof', label: 'dof', format: (v, r) => (r.locked ? `${v}, locked at ${fmt(r.per_rev, 4)}/rev` : v) },
      { key: 'damping', label: 'damping Re η', unit: 'per rad of ψ', headUnit: true, title: 'per radian of azimuth; negative is stable; shown to the figures its ± supports', cls: unstable, format: (v, r) => supported(v, r.error) },
      { ...errorColumn, headUnit: true },
      { key: 'frequency', label: 'Im η', unit: '/rev', headUnit: true, title: 'frequency modulo 1/rev, in [0, ½]', format: (v, r) => supported(v, r.error) },
      { key: 'per_rev', label: 'frequency', unit: '/rev', headUnit: true, format: (v, r) => supported(v, r.error) },
      { key: 'damping_ratio', label: 'damping ratio', unit: '1', title: '−Re η / |η|, its ± that of Re η over |η|', format: (v, r) => supported(v, r.error === null ? null : r.error / Math.hypot(r.damping, r.per_rev)) },
      { key: 'flap_share', label: 'flap share', unit: '1', title: 'share of flap in the eigenvector (not estimated: 3 figures)', format: (v) => fmt(v, 3) }, { key: 'stable', label: 'stable' },
      { key: 'name', label: 'name', title: 'degree of freedom and multiblade component; a cyclic pair progressive or regressive with its fixed-frame frequency' },
      { key: 'shares', label: 'multiblade shares', title: 'the largest shares of the eigenvector at ψ = 0 in multiblade coordinates' },
    ],
    rows: modes,
  });
}

/**
 * The mode shapes beside the modes table: a phasor diagram per mode (figures described by a
 * sentence each, their numbers in the table below them) and the table of amplitudes and
 * phases of β and ζ of every blade.
 */
function modeShapes(report) {
  if (!report.modes.length || !report.modes[0].shape?.length) return null;
  const angle = (v) => (v === null ? '—' : `${fmt(v, 10)}`);
  const table = dataTable({
    name: 'mode-shapes', caption: 'Mode shapes: amplitude and phase of each blade’s flap β and lag ζ', id: 'mode-shapes',
    columns: [
      { key: 'mode', label: 'mode' }, { key: 'dof', label: 'dof' }, { key: 'blade', label: 'blade' },
      { key: 'flap_amplitude', label: '|β|', unit: '1' }, { key: 'flap_phase', label: 'arg β', unit: 'deg', format: angle },
      { key: 'lag_amplitude', label: '|ζ|', unit: '1' }, { key: 'lag_phase', label: 'arg ζ', unit: 'deg', format: angle },
    ],
    rows: shapeRows(report.modes),
  });
  const figures = report.modes.map((m, i) => {
    const figure = el('figure', { class: 'svg-figure phasor-figure', 'data-name': `shape-${i + 1}` }, phasorDiagram(m, i + 1));
    describeFigure(figure, shapeSummary(m, i + 1), { tableId: 'mode-shapes' });
    return figure;
  });
  return el('section', { class: 'mode-shapes', id: 'shapes', 'aria-labelledby': 'shapes-head' },
    el('h3', { id: 'shapes-head', text: 'Mode shapes' }),
    el('p', { class: 'note', text: 'Each blade’s flap β (solid, filled head) and lag ζ (dashed, open head) as a phasor: its length is the amplitude, ' +
      'the circle being the mode’s largest displacement, and its angle, counterclockwise from the right, the phase (the largest at 0°).' }),
    el('div', { class: 'phasor-grid' }, figures),
    figureExports('mode-shapes', 'the mode shapes', () => phasorSheet(report.modes)),
    table);
}

function exponentsTable(report) {
  const errs = report.error_estimate?.exponents;
  const exps = report.exponents.map((z, i) => ({ k: i + 1, re: z.re, im: z.im, error: errs ? errs[i] : null, mult_re: report.multipliers[i].re, mult_im: report.multipliers[i].im, modulus: Math.hypot(report.multipliers[i].re, report.multipliers[i].im) }));
  return dataTable({
    name: 'exponents', caption: 'Exponents η = ln Λ / 2π and multipliers Λ', id: 'exponents',
    columns: [
      { key: 'k', label: '#' }, { key: 're', label: 'Re η', unit: 'per rad of ψ', cls: unstable }, errorColumn, { key: 'im', label: 'Im η', unit: '/rev' },
      { key: 'mult_re', label: 'Re Λ', unit: '1' }, { key: 'mult_im', label: 'Im Λ', unit: '1' }, { key: 'modulus', label: '|Λ|', unit: '1', cls: (v) => (v > 1 ? 'unstable' : '') },
    ],
    rows: exps,
  });
}

/** Each multiplier's dof: the mode with the same multiplier (or its conjugate). */
function multiplierDofs(report) {
  const dofOf = (z) => {
    let best = null;
    let bd = Infinity;
    for (const m of report.modes) {
      const d = Math.min(Math.hypot(m.multiplier.re - z.re, m.multiplier.im - z.im), Math.hypot(m.multiplier.re - z.re, m.multiplier.im + z.im));
      if (d < bd) { bd = d; best = m.dof; }
    }
    return best;
  };
  return report.multipliers.map(dofOf);
}

function multiplierPlane(report) {
  const dofs = multiplierDofs(report);
  // On screen at the box's width; the downloads at the natural size.
  const makePlane = (size) => complexPlane(report.multipliers, dofs, { size });
  const figure = el('figure', { class: 'svg-figure', 'data-name': 'multipliers' },
    fittedSvg(makePlane, { min: PLANE_MIN_SIZE, max: 380, label: 'Figure: the multipliers on the complex plane' }), figureExports('multipliers', 'the complex plane', () => makePlane(380)));
  const rows = report.multipliers.map((z, i) => ({ k: i + 1, re: z.re, im: z.im, modulus: Math.hypot(z.re, z.im), dof: dofs[i] ?? '—' }));
  const outside = rows.filter((r) => r.modulus > 1).length;
  describeFigure(figure, `${rows.length} Floquet multipliers on the complex plane with the unit circle; largest |Λ| = ${fmt(Math.max(...rows.map((r) => r.modulus)), 6)}: ` +
    `${outside ? `${outside} outside the circle (unstable)` : 'all inside the circle (stable)'}.`, {
    name: 'multipliers', caption: 'The multipliers plotted',
    columns: [{ key: 'k', label: '#' }, { key: 're', label: 'Re Λ' }, { key: 'im', label: 'Im Λ' }, { key: 'modulus', label: '|Λ|', cls: (v) => (v > 1 ? 'unstable' : '') }, { key: 'dof', label: 'dof' }],
    rows,
  });
  return figure;
}

/**
 * The multipliers near the unit circle on |Λ| and arg Λ axes of their own (ringzoom.js), each
 * point's values in a line below it when hovered or focused.
 */
function ringFigure(report) {
  const dofs = multiplierDofs(report);
  const readout = el('p', { class: 'zoom-readout', id: 'zoom-readout', 'aria-live': 'polite', text: 'Hover over or focus (Tab) a point for its values.' });
  const show = (text) => { readout.textContent = text; };
  const make = (size) => ringZoom(report.multipliers, dofs, { size, show });
  const figure = el('figure', { class: 'svg-figure', 'data-name': 'ring-zoom', id: 'ring-zoom' },
    fittedSvg(make, { min: PLANE_MIN_SIZE, max: 380, label: 'Figure: the multipliers near the unit circle' }), readout,
    figureExports('ring-zoom', 'the multipliers near the unit circle', () => make(380)));
  const shown = ringPoints(report.multipliers);
  const rows = shown.map((p) => ({ k: p.i + 1, modulus: p.r, distance: p.r - 1, arg: p.arg, dof: dofs[p.i] ?? '—' }));
  const rest = report.multipliers.filter((z) => z.im >= 0).length - shown.length;
  describeFigure(figure, `${shown.length} multiplier${shown.length === 1 ? '' : 's'} of the upper half plane near the unit circle (|Λ| within ${RING} of 1, or the largest), ` +
    `|Λ| against arg Λ with the line |Λ| = 1: ${rows.map((r) => `Λ${r.k} |Λ| = ${fmt(r.modulus, 6)}`).join(', ')}` +
    `${rest > 0 ? `; ${rest} farther inside, on the full plane only` : ''}.`, {
    name: 'ring-zoom', caption: 'The multipliers near the unit circle',
    columns: [{ key: 'k', label: '#' }, { key: 'modulus', label: '|Λ|', unit: '1' }, { key: 'distance', label: '|Λ| − 1', unit: '1', cls: unstable }, { key: 'arg', label: 'arg Λ', unit: 'deg' }, { key: 'dof', label: 'dof' }],
    rows,
  });
  return figure;
}

function checksTable(report) {
  return kv([
    { quantity: 'Liouville error |det Φ − e^∫tr A| / e^∫tr A (a consistency check: it sees only Σ Re η)', value: report.liouville_error },
    { quantity: 'det Φ', value: report.det_ftm },
    { quantity: '∫₀^2π tr A dψ', value: report.trace_integral },
    { quantity: 'quadrature error bound of ∫ tr A', value: report.trace_integral_error },
    { quantity: 'Σ Re η (equals ∫tr A dψ / 2π by Liouville)', value: report.exponents.reduce((a, z) => a + z.re, 0) },
    { quantity: `repeat error (n blades: exponents against n copies of one blade's)`, value: report.repeat_error ?? 'single blade: no repeat' },
  ], 'checks', 'Checks');
}

function statsTable(report, wall) {
  const N = report.n;
  const s = report.stats;
  return kv([
    { quantity: 'N (states)', value: N },
    { quantity: 'nonzeros of A(ψ)', value: `${report.nonzeros} of ${N * N}` },
    { quantity: 'steps', value: s.steps }, { quantity: 'rejected steps', value: s.rejected },
    { quantity: 'A(ψ) evaluations', value: s.a_evaluations }, { quantity: 'RHS evaluations', value: s.rhs_evaluations },
    { quantity: 'last step h', value: s.last_step }, { quantity: 'last order', value: s.last_order },
    { quantity: 'FTM integration time', value: duration(s.seconds) },
    { quantity: 'trim time', value: duration(report.trim.seconds) },
    { quantity: 'page round trip', value: duration(wall) },
  ], 'statistics', 'Statistics and time');
}

/** How the orbit was found, with the numbers that say how well (a report from before
 * harmonic balance has no orbit_solver: shooting). */
function orbitRows(t) {
  if (t.orbit_solver === 'harmonic-balance') {
    return [{ quantity: 'periodic orbit by', value: 'harmonic balance' }, { quantity: 'harmonic-balance Newton iterations', value: t.shooting_iterations },
      { quantity: 'orbit error estimate (series and defect)', value: t.truncation_error }];
  }
  return [{ quantity: 'periodic orbit by', value: t.orbit_solver === null ? 'none (no orbit)' : 'Newton shooting (DOP853)' }, { quantity: 'shooting residual', value: t.shooting_residual },
    { quantity: 'Fourier truncation error', value: t.truncation_error }];
}

function trimTable(t) {
  return kv([
    { quantity: 'trim', value: t.mode }, { quantity: 'θ0 (rad)', value: t.th0 }, { quantity: 'θc (rad)', value: t.thc },
    { quantity: 'θs (rad)', value: t.ths }, { quantity: 'λ', value: t.lam }, { quantity: 'C_T/σ', value: t.ct_sigma },
    { quantity: 'C_H/σ', value: t.ch_sigma }, { quantity: 'β0', value: t.beta0 }, { quantity: 'β1c', value: t.beta1c },
    { quantity: 'β1s', value: t.beta1s }, { quantity: 'ζ0', value: t.zeta0 }, { quantity: 'trim iterations', value: t.iterations },
    { quantity: 'trim residual', value: t.residual }, ...orbitRows(t),
    { quantity: 'Fourier harmonics of y*(ψ)', value: t.harmonics },
    { quantity: 'orbit and trim solved to', value: t.tolerance },
    { quantity: 'exponent error from the trim ≤ (first order)', value: t.bound ? t.bound.bound : 'not bounded (quasi-steady inflow, coupled blades at fixed controls, no orbit, or a multiplier that is not simple)' },
  ], 'trim', 'Trim and periodic orbit');
}

function ftmTable(report) {
  const N = report.n;
  const ftmRows = [];
  for (let i = 0; i < N; i++) {
    const row = { row: i + 1 };
    for (let j = 0; j < N; j++) row[`c${j + 1}`] = report.ftm[i * N + j];
    ftmRows.push(row);
  }
  return dataTable({
    name: 'ftm', caption: `Floquet transition matrix Φ(2π), ${N}×${N}`, id: 'ftm',
    columns: [{ key: 'row', label: 'row' }, ...Array.from({ length: N }, (_, j) => ({ key: `c${j + 1}`, label: String(j + 1), format: (v) => fmt(v, 6) }))],
    rows: ftmRows,
  });
}

/** One line naming what was computed: preset, blades, N, model, method and setting. */
function configSummary(report) {
  const c = report.config;
  return `${c.preset ?? 'custom'}: ${c.blades} blade${c.blades === 1 ? '' : 's'}, N = ${report.n}, ${c.variant}, trim ${c.trim}; ` +
    `${c.method}, ${c.scheme}, ${c.eval}${c.tol != null ? `, tol ${c.tol}` : ''}${c.steps != null ? `, ${c.steps} steps` : ''}.`;
}

/** The verdict's colour: stable, unstable, or undecided (cannot tell, neutral). */
export function verdictClass(v) {
  return v.status === 'stable' ? 'stable' : v.status === 'unstable' ? 'unstable' : 'undecided';
}

/** How the ± errors were found, in one sentence, or why there are none. */
function estimateText(report) {
  const e = report.error_estimate;
  if (!e) return report.error_estimate_note ?? 'No error estimate was made.';
  const at = e.companions.map((c) => (c.tol !== undefined ? `tolerance ${c.tol}` : `${c.steps} steps`)).join(' and ');
  const trim = e.trim === null ? '' : `, plus the trim's error bound ${fmt(e.trim, 2)}`;
  return `± error: each exponent's difference to the same FTM at ${at}${trim} (an estimate of the actual error, not a guarantee: it covered every exponent in 98.7 % of 1020 runs measured, every method at four settings on every preset in single pass).`;
}

/** Where the case leaves the model's range of validity (the report's `plausibility`): computed all the same. */
function plausibilityNote(report) {
  const w = report.plausibility ?? [];
  if (!w.length) return el('div', { hidden: true, id: 'plausibility' });
  return el('div', { class: 'plausibility', id: 'plausibility', role: 'note' },
    el('p', { class: 'plausibility-head', text: 'Outside the model’s range of validity: computed all the same, but read it with care.' }),
    el('ul', {}, w.map((x) => el('li', { 'data-quantity': x.quantity, text: x.message }))));
}

/**
 * The report's blocks. `live` are those every Compute and slider drag draws at once: the
 * verdict, the modes, the multipliers and the statistics, on the first screen; the others
 * (shapes, tables, FTM, the JSON) are a few thousand elements below them, built right after
 * (deferBlocks).
 */
function reportParts(report, wall, calibration) {
  const v = report.verdict;
  return {
    live: {
      verdict: () => (v ? el('p', { id: 'verdict', class: `verdict ${verdictClass(v)}`, text: v.sentence }) : el('p', { hidden: true })),
      plausibility: () => plausibilityNote(report),
      estimate: () => el('p', { class: 'note', id: 'result-estimate', text: estimateText(report) }),
      config: () => el('p', { class: 'note', id: 'result-config', text: configSummary(report) }),
      calibration: () => (calibration ? el('p', { class: 'boundary', id: 'result-calibration', text: calibration }) : el('p', { hidden: true })),
      note: () => (report.note ? el('p', { class: 'note', id: 'result-note', text: plainNote(report.note) }) : el('p', { hidden: true })),
      modes: () => modesTable(report),
      plane: () => multiplierPlane(report),
      zoom: () => ringFigure(report),
      stats: () => statsTable(report, wall),
    },
    // In page order: the idle builds go down the page.
    idle: {
      shapes: () => modeShapes(report) ?? el('div', { hidden: true }),
      exponents: () => exponentsTable(report),
      checks: () => checksTable(report),
      trim: () => trimTable(report.trim),
      ftm: () => ftmTable(report),
      raw: () => el('details', {}, el('summary', { text: 'The report as JSON (the same as floquet-lab ftm --json)' }),
        el('pre', { id: 'raw-json', tabindex: '0', 'aria-label': 'The report as JSON', text: JSON.stringify(plainReport(report), null, 2) })),
    },
  };
}

const build = (makers) => Object.fromEntries(Object.entries(makers).map(([k, f]) => [k, f()]));

/**
 * The whole report: the live blocks built at once, the others in placeholders of the height
 * their CSS reserves until laid out (contain-intrinsic-size), built right after
 * (deferBlocks). `prov` is the provenance their exports carry.
 */
function renderReport(ui, report, wall, calibration, prov) {
  cancelDeferred(ui);
  const parts = reportParts(report, wall, calibration);
  const waiting = Object.fromEntries(Object.keys(parts.idle).map((k) => [k, el('div', { class: 'pending-block', 'data-part': k })]));
  const n = { ...build(parts.live), ...waiting };
  fill(ui.body, n.verdict, n.plausibility, n.estimate, n.config, n.calibration, n.note, n.modes,
    el('div', { class: 'result-grid' },
      el('div', { class: 'col' }, n.shapes, n.exponents, n.checks),
      el('div', { class: 'col' }, n.plane, n.zoom, n.stats)),
    ui.response.section,
    el('div', { class: 'result-grid' }, el('div', { class: 'col' }, n.trim), el('div', { class: 'col wide' }, n.ftm)),
    n.raw);
  ui.nodes = n;
  ui.shownN = report.n;
  ui.body.hidden = false;
  deferBlocks(ui, parts.idle, prov);
}

/** Stop building the blocks of the report drawn before. */
function cancelDeferred(ui) {
  ui.deferred?.cancel();
  ui.deferred = null;
}

/**
 * Build the blocks `makers` in place of `ui.nodes` (placeholders, or the blocks of the
 * report before, marked busy meanwhile): each as soon as it comes within a quarter of a
 * screen of the viewport, the others in document order when the page is idle (one an idle
 * period, so that each is laid out in a frame of its own), all at once before printing
 * (`ui.deferred.flush`).
 * `#result-body[data-complete]` is 'true' when the last is built.
 */
function deferBlocks(ui, makers, prov) {
  const pending = new Map(Object.entries(makers));
  const keyOf = new Map();
  const observer = new IntersectionObserver((entries) => {
    for (const e of entries) if (e.isIntersecting) make(keyOf.get(e.target));
  }, { rootMargin: '25% 0px' });
  let idle = 0;
  // Stopped (the report is whole, or another replaces it): an intersection already queued
  // builds nothing.
  const stop = () => { pending.clear(); observer.disconnect(); if (idle) cancelIdleCallback(idle); idle = 0; };
  function make(k) {
    const f = pending.get(k);
    if (!f) return;
    pending.delete(k);
    const node = withProvenance(prov, f);
    ui.nodes[k].replaceWith(node);
    ui.nodes[k] = node;
    if (pending.size) return;
    stop();
    ui.body.dataset.complete = 'true';
  }
  const step = () => {
    idle = 0;
    make(pending.keys().next().value);
    if (pending.size) idle = requestIdleCallback(step, { timeout: 1000 });
  };
  ui.body.dataset.complete = pending.size ? 'false' : 'true';
  for (const k of pending.keys()) {
    ui.nodes[k].setAttribute('aria-busy', 'true');
    keyOf.set(ui.nodes[k], k);
    observer.observe(ui.nodes[k]);
  }
  if (pending.size) idle = requestIdleCallback(step, { timeout: 1000 });
  ui.deferred = { cancel: stop, flush: () => { for (const k of [...pending.keys()]) make(k); } };
}

/**
 * A report of the size shown (a Compute again, a slider's redraw): the live blocks replaced
 * now, the others built after (deferBlocks), the previous ones shown meanwhile, marked busy;
 * removing the previous ones costs as much as building the new. A report of another size is
 * drawn whole. `prov` is the provenance the exports of the deferred blocks carry.
 */
function renderInPlace(ui, report, wall, calibration, prov) {
  if (!ui.nodes || ui.shownN !== report.n || ui.body.hidden) { renderReport(ui, report, wall, calibration, prov); return; }
  cancelDeferred(ui);
  const parts = reportParts(report, wall, calibration);
  for (const [k, make] of Object.entries(parts.live)) { const node = make(); ui.nodes[k].replaceWith(node); ui.nodes[k] = node; }
  deferBlocks(ui, parts.idle, prov);
}

/** An error in place of the report; `status` is the status line's text. */
function renderError(ui, text, status = 'Failed.') {
  cancelDeferred(ui);
  ui.body.hidden = true;
  ui.error.hidden = false;
  ui.error.textContent = text;
  ui.status.textContent = status;
}

function calibrationNote(c) {
  return c.at_bound
    ? `Calibrated to the bound of the search: ${settingText(c.setting)}, the loosest setting searched, already gives ${c.target_figures} significant figures ` +
      `on every damping value (reached ${c.figures}; ${c.tries.length} settings tried), so the cheapest setting lies beyond the search and this is not it.`
    : `Calibrated: ${settingText(c.setting)} is the largest setting that gives ${c.target_figures} significant figures on every damping value ` +
      `(reached ${c.figures}; ${c.tries.length} settings tried; against the library’s reference).`;
}

/**
 * Calibrate the request to r digits (study::calibrate), then run it at that setting.
 * `run.job` is the job in flight: one started later supersedes this one.
 */
async function calibrated(pool, run, req, digits) {
  const job = pool.submit(studyTasks([['calibrate', req, digits]]), `Calibration to ${digits} figures`, { priority: true });
  run.job = job;
  const out = await track(job);
  if (run.job !== job || out.cancelled) return { cancelled: true };
  const r = out.results[0];
  if (!r.ok) return { error: r.error };
  return { req: { ...req, ...r.value.setting }, note: calibrationNote(r.value) };
}

/**
 * Compute the state's request (calibrated first when asked) unless the same one is shown
 * already; `run` remembers what is shown (`key`) and what is running (`job`).
 */
async function compute(ctx, ui, run, force) {
  const { store, cat, pool } = ctx;
  let req = request(store.state, cat);
  const digits = store.state.acc === 'digits' ? store.state.digits : null;
  if (digits !== null && !ctx.capabilities.includes('calibrate')) {
    renderError(ui, 'Accuracy “calibrate to r digits” is not available in this version of the page. Choose a tolerance or fixed steps in Model and method.', 'Not computed.');
    return;
  }
  const key = JSON.stringify([req, digits]);
  if (!force && key === run.key) return;
  const prov = currentProvenance();
  if (run.job) run.job.cancel();
  run.key = key;
  ui.error.hidden = true;
  const t0 = performance.now();
  let note = null;
  if (digits !== null) {
    ui.status.textContent = `Calibrating to ${digits} figures…`;
    const c = await calibrated(pool, run, req, digits);
    if (c.cancelled) { if (run.key === key) { ui.status.textContent = 'Cancelled.'; run.key = null; } return; }
    if (c.error) { renderError(ui, c.error); return; }
    req = c.req;
    note = c.note;
  }
  ui.status.textContent = 'Computing…';
  // The report and the time response from one trim and one FTM, ahead of a running sweep's
  // or map's queued points; the response view computes on its own only when it shows a
  // message instead.
  const task = ui.response.view.taskFor(req);
  const job = pool.submit(task ? [{ kind: 'ftm-response', payload: task }] : ftmTasks([req]), 'FTM', { priority: true });
  run.job = job;
  const response = task ? null : ui.response.view.activate({ request: req, prov, n: ui.n, force });
  const out = await track(job);
  if (run.job !== job) return;
  run.job = null;
  const wall = (performance.now() - t0) / 1e3;
  if (out.cancelled) {
    ui.status.textContent = 'Cancelled.';
    run.key = null;
    return;
  }
  const r = out.results[0];
  const shown = { request: req, prov, n: ui.n };
  if (!r.ok) {
    renderError(ui, r.error);
    if (task) ui.response.view.show(shown, task, null, r.error);
    return;
  }
  const report = task ? r.value.report : r.value;
  ui.n = report.n;
  // The exports name the settings the report was computed with (a calibrated tolerance too).
  const used = usedBy(prov, report.config);
  withProvenance(used, () => renderInPlace(ui, report, wall, note, used));
  ui.status.textContent = `Done in ${duration(wall)} (page round trip).`;
  if (task) ui.response.view.show({ ...shown, prov: used, n: report.n }, task, r.value.response, r.value.response_error);
  await response;
}

export function mountResult(section, ctx) {
  const ui = {
    status: el('p', { class: 'status', id: 'result-status', role: 'status', 'aria-live': 'polite', text: 'Not computed yet.' }),
    error: el('p', { class: 'error', id: 'result-error', role: 'alert', hidden: true }),
    body: el('div', { id: 'result-body', hidden: true }),
    response: { section: el('section', { class: 'response', id: 'response', 'aria-labelledby': 'response-head' }) },
  };
  ui.response.view = mountResponse(ui.response.section, ctx);
  // A printed report is whole.
  addEventListener('beforeprint', () => ui.deferred?.flush());
  const run = { key: null, job: null };
  // Live sliders: one computation at a time, then the latest value; latencies kept in order.
  const latencies = [];
  const live = liveScheduler(() => compute(ctx, ui, run, false), (ms) => { latencies.push(ms); section.dataset.liveDrawn = latencies.length; section.dataset.liveLatency = ms.toFixed(1); });
  const recompute = el('button', { type: 'button', text: 'Recompute', onclick: () => compute(ctx, ui, run, true) });
  section.append(
    el('div', { class: 'view-head' }, el('h2', { text: 'Result' }),
      el('div', { class: 'actions' }, recompute, el('button', { type: 'button', class: 'secondary', text: 'Copy link', onclick: () => ctx.copyLink() }))),
    mountLive(ctx, (t0) => live.request(t0)), ui.status, ui.error, ui.body);
  return {
    activate(opts = {}) { compute(ctx, ui, run, opts.force === true); },
  };
}
