// What the Coleman diagram sweeps: an SI rotor's speed Ω (every parameter that depends on Ω
// moves with it, as HubParams::from_dimensional has them), or for a nondimensional rotor its
// body frequency ω_x (kx, and ky in proportion). Each point is one hub_margins point; the
// reference curves come from the parameters at that point.
import { linspace } from './mapgrid.js';
import { atSpeed, hubFrequencies, hubOverrides, hubRequest } from './hubmodel.js';

/** How each override of an SI rotor scales from Ω0 to Ω (r = Ω0/Ω): stiffnesses over I_bΩ²
 *  as r², dampers over I_bΩ as r, the body's roll and pitch ones alike (atSpeed). */
const stiffness = (v, r) => v * r * r;
const damper = (v, r) => v * r;
const SCALES = { wz: damper, p: (v, r) => Math.sqrt(1 + (v * v - 1) * r * r), kx: stiffness, ky: stiffness, kphi: stiffness, kth: stiffness, cx: damper, cy: damper, cphi: damper, cth: damper, c_lag: damper };

/** Points a task at most: a slider's computation (a priority job) waits for a worker's
 *  current task and the one sent after it (pool.js), so the tasks are kept short. A point
 *  of the constant route (nothing integrated) costs about a quarter of an FTM's, so its
 *  tasks are two per worker: each worker then holds its whole share (the task it runs and
 *  the one sent ahead) and never waits for the page between tasks. */
const TASK_POINTS = 6;

/** A plan's points (`names.length` values each in `values`) as hub-coleman tasks of at most
 *  TASK_POINTS whole points (for `route: 'constant'`, two tasks for each of `workers`, at
 *  least TASK_POINTS points each). */
export function planTasks(plan, workers = 2) {
  const w = plan.names.length;
  const n = plan.values.length / w;
  const most = plan.req.route === 'constant' ? Math.max(TASK_POINTS, Math.ceil(n / (2 * workers))) : TASK_POINTS;
  const parts = Math.max(1, Math.ceil(n / most));
  return Array.from({ length: parts }, (_, p) => {
    const [a, b] = [Math.floor((n * p) / parts), Math.floor((n * (p + 1)) / parts)];
    return { kind: 'hub-coleman', payload: { request: plan.req, names: plan.names, values: plan.values.slice(a * w, b * w) } };
  });
}

/** The usual range of the sweep when the state leaves it open. */
function usualRange(si, p) {
  if (si) return [10, 40];
  const reg = hubFrequencies(p).regressing;
  return reg > 0.1 ? [Math.max(0.05, 0.5 * reg), 1.5 * reg] : [0.1, 1.2];
}

/** An SI rotor's sweep in Ω over `xs` (rad/s): the overrides that depend on Ω go as names,
 *  scaled to each Ω (the rotor-speed sweep of air resonance uses it too). */
export function speedPlan(s, report, xs) {
  const omega0 = report.omega;
  const own = hubOverrides(s);
  const req = hubRequest(s);
  delete req.omega;
  const scaled = Object.keys(own).filter((k) => k in SCALES);
  const params = { ...(req.params ?? {}) };
  for (const k of scaled) delete params[k];
  req.params = params;
  // An overridden damper list goes blade by blade, so each scales as the blade's own.
  const names = ['omega'];
  const getters = [];
  for (const k of scaled) {
    const v = own[k];
    if (Array.isArray(v)) v.forEach((c, j) => { names.push(`c_lag[${j}]`); getters.push((r) => SCALES.c_lag(c, r)); });
    else { names.push(k); getters.push((r) => SCALES[k](v, r)); }
  }
  const values = xs.flatMap((w) => [w, ...getters.map((g) => g(omega0 / w))]);
  const at = (w) => atSpeed(report.params, omega0, w);
  return { axis: 'omega', req, names, values, at, xLabel: 'rotor speed Ω (rad/s)', current: omega0 };
}

/** A nondimensional rotor's sweep in the body frequency ω_x: kx = ω_x² (Mx + n m*), ky in proportion. */
function bodyPlan(s, report, xs) {
  const p = report.params;
  const mx = p.Mx + p.n * p.m_star;
  const my = p.My + p.n * p.m_star;
  // ky in proportion, as a ratio: an isotropic support (ky = kx) stays exactly isotropic.
  const ky = (x) => (p.kx > 0 ? x * x * mx * (p.ky / p.kx) : x * x * my);
  const values = xs.flatMap((x) => [x * x * mx, ky(x)]);
  const at = (x) => ({ ...p, kx: x * x * mx, ky: ky(x) });
  return { axis: 'kx', req: hubRequest(s), names: ['kx', 'ky'], values, at, xLabel: 'body frequency ω_x = √(kx/(Mx + n m*)) (/rev; ky in proportion)', current: hubFrequencies(p).wx };
}

/** The sweep of the state `s` whose last report is `report`; `si`: an SI preset. */
export function colemanPlan(s, report, si) {
  const [a, b] = usualRange(si, report.params);
  const xs = linspace(s.hcf ?? a, s.hct ?? b, s.hcn);
  const plan = si ? speedPlan(s, report, xs) : bodyPlan(s, report, xs);
  const refs = xs.map((x) => hubFrequencies(plan.at(x)));
  return { ...plan, xs, refs };
}

/** The points' kind from their margins: unstable, stable, undecided (|margin| ≤ error) or failed. */
export function pointKinds(margin, error, failed) {
  return Array.from(margin, (m, i) => {
    if (failed[i] !== null || !Number.isFinite(m)) return 'failed';
    const e = error[i];
    if (Number.isFinite(e) || e === Infinity) { if (Math.abs(m) <= e) return 'undecided'; }
    return m > 0 ? 'unstable' : 'stable';
  });
}

/** Runs of one kind as intervals of x (each point's cell reaches half way to its neighbours). */
export function bands(xs, kinds, kind) {
  const out = [];
  const edge = (i, side) => (side < 0 ? (i === 0 ? xs[0] : (xs[i - 1] + xs[i]) / 2) : (i === xs.length - 1 ? xs[i] : (xs[i] + xs[i + 1]) / 2));
  for (let i = 0; i < xs.length; i++) {
    if (kinds[i] !== kind) continue;
    let j = i;
    while (j + 1 < xs.length && kinds[j + 1] === kind) j++;
    out.push({ from: edge(i, -1), to: edge(j, 1), first: i, last: j });
    i = j;
  }
  return out;
}

/** The tasks' answers joined in point order: {margin, error, frequency, failed, modes}. */
export function joined(results) {
  const out = { margin: [], error: [], frequency: [], failed: [], modes: [] };
  for (const r of results) {
    if (!r.ok) throw new Error(r.error);
    for (const k of Object.keys(out)) out[k].push(...r.value[k]);
  }
  return out;
}
