// The rotor-speed sweep panel of a body that rolls or pitches (air resonance,
// docs/air_resonance.md): after each computation of the rotor, 100 rotor speeds (0.65 to
// 1.64 times its own, the dimensional springs and dampers held) run in the workers as
// hub-coleman tasks on the axis `speed` (an SI rotor: `omega` at the same multiples of its
// own Ω₀, its overrides scaled as the Coleman diagram's, colemanplan.js); drawn are the
// damping of the least damped mode led by the regressing lag, the body's roll and pitch
// frequencies beside it, and the band the computed margins give. With no scheme chosen, a
// rotor whose report has a constant check (identical blades in hover) is swept by the
// constant route (route = constant: each speed the constant matrix's eigenvalues, nothing
// integrated); otherwise each speed is an FTM. The performance measure `air-speed-sweep`
// spans the whole sweep, from its tasks' submission to the figure drawn.
import { el, fmt } from './dom.js';
import { dataTable, describeFigure, figureExports, withProvenance } from './export.js';
import { fittedSvg } from './fit.js';
import { STOPPED_FOR_SLIDER, followRotor } from './views/live.js';
import { bands, joined, planTasks, pointKinds, speedPlan } from './colemanplan.js';
import { modeGroups } from './colemansvg.js';
import { AIR_MIN_WIDTH, AIR_SERIES, airSweepSvg } from './airsweepsvg.js';
import { hubRequest } from './hubmodel.js';

/** The speeds, as exact hundredths (1.0, 1.1 … are grid points). */
export const AIR_SPEEDS = Array.from({ length: 100 }, (_, i) => (65 + i) / 100);
const DRAG_PAUSE_MS = 200;

/** What the sweep runs and how its axis reads. The library scales a nondimensional rotor by
 *  `speed`; an SI rotor (a report with `omega`) is converted at each Ω = s Ω₀ instead, so its
 *  axis is Ω in rad/s over the same multiples. */
function airPlan(s, report) {
  const held = 'stiffnesses and dampers held dimensionally';
  if (!Number.isFinite(report.omega)) {
    return { req: hubRequest(s), names: ['speed'], values: AIR_SPEEDS, xs: AIR_SPEEDS, what: 'Ω/Ω₀', column: { label: 'Ω/Ω₀' }, axis: `rotor speed Ω/Ω₀ (${held})` };
  }
  const w0 = report.omega;
  const xs = AIR_SPEEDS.map((_, i) => ((65 + i) * w0) / 100);
  return { ...speedPlan(s, report, xs), xs, what: 'Ω', column: { label: 'Ω', unit: 'rad/s' }, axis: `rotor speed Ω (rad/s; 0.65 to 1.64 × Ω₀ = ${fmt(w0, 4)} rad/s, ${held})` };
}

/** The solver fields a request may carry, which the constant route does not read. */
const SOLVER_KEYS = ['method', 'scheme', 'tol', 'steps', 'h_init', 'max_steps', 'max_evaluations', 'budget_seconds'];

/** With no scheme, method or accuracy chosen, where a frame makes the coefficients constant
 *  (the report has its constant check) each speed is the constant matrix's eigenvalues,
 *  exact to rounding and nothing integrated; else, with no scheme chosen, over identical
 *  blades the cyclic scheme: the same Φ(2π) from one blade passage. A chosen scheme runs as
 *  chosen. */
function routed(plan, s, report) {
  if (s.hsc !== null) return plan;
  if (report.constant && s.hme === null && s.ha === 'default') {
    const req = { ...plan.req, route: 'constant' };
    for (const k of SOLVER_KEYS) delete req[k];
    const frame = report.constant.route === 'multiblade' ? 'multiblade coordinates' : 'hub axes turning with the rotor';
    return { ...plan, req, route: 'constant', frame };
  }
  if (report.scheme !== 'single-pass' || report.identical_blades !== true) return plan;
  return { ...plan, req: { ...plan.req, scheme: 'cyclic' }, scheme: 'cyclic (one blade passage: the blades are identical)' };
}

/** The exports' provenance of the plan's points. */
function provenance(plan, prov) {
  if (plan.route === 'constant') {
    return { ...prov, method: 'none (the constant matrix, nothing integrated)', scheme: `constant coefficients (${plan.frame})`, accuracy: 'exact to rounding; each point\'s estimate from a second spectrum, of e^{2πW}' };
  }
  return plan.scheme ? { ...prov, scheme: plan.scheme } : prov;
}

/** How the summary says each point was computed. */
function pointWords(plan) {
  if (plan.route === 'constant') return `the eigenvalues of the constant matrix W in ${plan.frame} (the coefficients are constant there: exact to rounding, nothing integrated; choose a scheme, a method or an accuracy to run the FTM instead)`;
  return `one Floquet transition matrix${plan.scheme ? ', over one blade passage (the cyclic scheme: the blades are identical)' : ''}`;
}

/** The least damped mode whose largest share is `group` (null: none at this point). */
function leading(modes, group) {
  let best = null;
  for (const m of modes ?? []) if (modeGroups(m.name)[0] === group && (best === null || m.damping > best.damping)) best = m;
  return best;
}

/** A point's plotted values from its modes (null where it has no such mode). */
function rowOf(x, modes, margin, error, kind, failed) {
  const [lag, roll, pitch] = ['lag regressing', 'body roll', 'body pitch'].map((g) => leading(modes, g));
  const num = (v) => (Number.isFinite(v) ? v : null);
  return { speed: x, lagDamping: lag?.damping ?? null, lagFrequency: lag?.fixed_frame_frequency ?? null, rollFrequency: roll?.fixed_frame_frequency ?? null,
    pitchFrequency: pitch?.fixed_frame_frequency ?? null, margin: num(margin), error: num(error), kind, failed: failed ?? '' };
}

function summary(plan, kinds) {
  const say = (kind) => bands(plan.xs, kinds, kind).map((b) => `${fmt(b.from, 3)} to ${fmt(b.to, 3)}`).join(', ');
  const [u, q] = [say('unstable'), say('undecided')];
  return `Rotor-speed sweep over ${plan.xs.length} speeds: ${u ? `unstable (margin above its error) for ${plan.what} from ${u}` : 'no speed unstable'}${q ? `; cannot tell from ${q}` : ''}. Above, the damping Re η of the least damped mode led by the regressing lag; below, its fixed-frame frequency and the body's roll and pitch modes'. Each point is ${pointWords(plan)}; the band comes from its max Re η and error estimate.`;
}

function draw(out, plan, m, prov) {
  const { xs } = plan;
  const kinds = pointKinds(m.margin, m.error, m.failed);
  const rows = xs.map((x, i) => rowOf(x, m.modes[i], m.margin[i], m.error[i], kinds[i], m.failed[i]));
  const d = { xs, rows, kinds, axis: plan.axis, title: 'Air resonance: lag-regressing damping and body frequencies against rotor speed' };
  withProvenance(provenance(plan, prov), () => {
    const fig = el('figure', { class: 'svg-figure', id: 'air-figure', 'data-name': 'air-speed-sweep' },
      fittedSvg((w) => airSweepSvg(d, w), { min: AIR_MIN_WIDTH, max: 760, label: 'Figure: the rotor-speed sweep' }), figureExports('air-speed-sweep', 'the rotor-speed sweep', () => airSweepSvg(d, 760)));
    describeFigure(fig, summary(plan, kinds), { tableId: 'air-table' });
    const cols = [{ key: 'speed', ...plan.column }, ...AIR_SERIES.map(([key, label, , , panel]) => ({ key, label: panel === 'damping' ? label : `${label} frequency`, unit: panel === 'damping' ? 'per rad of ψ' : '/rev' })),
      { key: 'margin', label: 'max Re η', unit: 'per rad of ψ' }, { key: 'error', label: '± error' }, { key: 'kind', label: 'verdict' }, { key: 'failed', label: 'error' }];
    const table = dataTable({ name: 'air-speed-sweep', id: 'air-table', caption: 'The rotor-speed sweep’s points', columns: cols, rows });
    out.replaceChildren(fig, el('details', { class: 'chart-data' }, el('summary', { text: 'The sweep’s points as a table' }), table));
  });
  out.dataset.kinds = kinds.join(',');
  out.dataset.lagDamping = JSON.stringify(rows.map((r) => r.lagDamping));
  out.dataset.margin = JSON.stringify(rows.map((r) => r.margin));
  out.dataset.route = plan.route ?? 'ftm';
  out.dataset.scheme = plan.route === 'constant' ? 'none' : plan.req.scheme ?? 'single-pass';
  return kinds;
}

/** The panel: update(state, report, prov) after each computation of a rolling or pitching body. */
export function airSweepPanel(ctx) {
  const { pool } = ctx;
  const status = el('p', { class: 'status', id: 'air-status', role: 'status', text: 'Drawn after the rotor is computed.' });
  const out = el('div', { id: 'air-out' });
  let latest = null;
  const run = async (own) => {
    const { s, report, prov } = latest;
    status.textContent = `Computing ${AIR_SPEEDS.length} rotor speeds…`;
    const t0 = performance.now();
    const plan = routed(airPlan(s, report), s, report);
    const job = own(pool.submit(planTasks(plan, pool.size), 'Rotor-speed sweep'));
    const { cancelled, results } = await job.promise;
    if (cancelled) { status.textContent = STOPPED_FOR_SLIDER; return; }
    try {
      const kinds = draw(out, plan, joined(results), prov);
      performance.measure('air-speed-sweep', { start: t0, end: performance.now() });
      status.textContent = `${AIR_SPEEDS.length} speeds in ${fmt(job.elapsed, 3)} s: ${kinds.filter((k) => k === 'unstable').length} unstable, ${kinds.filter((k) => k === 'undecided').length} cannot tell, ${kinds.filter((k) => k === 'failed').length} refused.`;
    } catch (e) {
      status.textContent = `The sweep could not be computed: ${e.message}`;
    }
  };
  const follow = followRotor(run, DRAG_PAUSE_MS);
  const node = el('section', { class: 'panel hub-air', id: 'air-panel', 'aria-labelledby': 'air-h' },
    el('h3', { id: 'air-h', text: 'Rotor-speed sweep (air resonance)' }),
    el('p', { class: 'note', text: 'The rotor speed as a multiple of its own, Ω/Ω₀ = 0.65 to 1.64 (an SI rotor against Ω in rad/s, converted at each speed): every stiffness over I_bΩ² falls as 1/Ω², every damper over I_bΩ as 1/Ω, the inertias and the hover aerodynamics stay. The shading is where the computed margin max Re η (over every mode) is above its error (unstable) or within it (cannot tell); grey where the library refused a speed (a parameter scaled out of its range: the table says which).' }),
    status, out);
  return {
    node,
    update(s, report, prov, { drag = false } = {}) {
      latest = { s, report, prov };
      follow.request(drag);
    },
    /** A slider moved: the sweep running is for a rotor no longer shown. */
    interrupt: follow.interrupt,
  };
}
