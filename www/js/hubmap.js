// The lag-damper × body-damper stability map of the Ground resonance view: c_lag (every
// working blade; a blade switched out stays out) across, cx = cy up, each point one
// hub_margins point in the workers, coloured as the Sweep view's map (stabmap.js), with the
// Deutsch hyperbola c_lag · cx = 4 m κ² over it for isotropic rotors (exact at tuning) and
// the body damping the two-mode estimate needs at the current c_lag.
import { el, fmt, svg } from './dom.js';
import { dataTable, describeFigure, figureExports, withProvenance } from './export.js';
import { stateInput, syncInput } from './fields.js';
import { fittedSvg } from './fit.js';
import { linspace } from './mapgrid.js';
import { MAP_MIN_WIDTH, stabilityMap } from './stabmap.js';
import { bladeDampers, hubRequest } from './hubmodel.js';
import { pointKinds } from './colemanplan.js';

/** A round number at or above x. */
function roundUp(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  return [1, 1.5, 2, 3, 5, 7.5, 10].map((k) => k * p).find((t) => t >= x - 1e-12);
}

/** The grid, the names each point sets and the Deutsch constant 4 m κ² where there is one. */
export function mapPlan(s, report) {
  const p = report.params;
  const xs = linspace(s.hlf ?? 0, s.hlt ?? 0.5, s.hgn);
  const hyper = report.deutsch ? 4 * (p.Mx + p.n * p.m_star) * report.deutsch.kappa2 : null;
  const mid = (xs[0] + xs[xs.length - 1]) / 2;
  const top = roundUp(Math.max(1, hyper && mid > 0 ? (2 * hyper) / mid : 0, 1.5 * Math.max(p.cx, p.cy)));
  const ys = linspace(s.hbf ?? 0, s.hbt ?? top, s.hgn);
  const { out } = bladeDampers(p);
  const blades = out.some(Boolean) ? out.map((o, k) => (o ? null : `c_lag[${k}]`)).filter(Boolean) : ['c_lag'];
  const names = [...blades, 'cx', 'cy'];
  return { xs, ys, names, blades, hyper, req: hubRequest(s), c: bladeDampers(p).c.find((_, k) => !out[k]) ?? 0, cx: p.cx, required: report.deutsch?.required_cx ?? null };
}

/** What the map depends on: the rotor but its dampers, the blades switched out, the grid. */
export function mapKey(s, report) {
  const req = hubRequest(s);
  const params = { ...(req.params ?? {}) };
  for (const k of ['c_lag', 'cx', 'cy']) delete params[k];
  return JSON.stringify([{ ...req, params }, bladeDampers(report.params).out, s.hlf, s.hlt, s.hbf, s.hbt, s.hgn]);
}

/** One task a row of the grid. */
function tasksOf(plan) {
  return plan.ys.map((y) => ({ kind: 'hub-margins', payload: { request: plan.req, names: plan.names, values: plan.xs.flatMap((x) => [...plan.blades.map(() => x), y, y]) } }));
}

/** The hyperbola, the current rotor and the threshold at its c_lag, in the map's coordinates. */
function overlay(plan) {
  return (root, g) => {
    const [x0, x1, y0, y1] = [plan.xs[0], plan.xs[plan.xs.length - 1], plan.ys[0], plan.ys[plan.ys.length - 1]];
    if (plan.hyper) {
      const pts = linspace(x0, x1, 200).filter((c) => c > 0).map((c) => [c, plan.hyper / c]).filter(([, y]) => y >= y0 && y <= y1);
      if (pts.length > 1) root.append(svg('polyline', { class: 'deutsch-hyperbola', points: pts.map(([c, y]) => `${g.X(c).toFixed(1)},${g.Y(y).toFixed(1)}`).join(' '), fill: 'none', stroke: '#000', 'stroke-width': 2.2, 'stroke-dasharray': '7 4' }));
    }
    const inside = (c, y) => c >= x0 && c <= x1 && y >= y0 && y <= y1;
    if (inside(plan.c, plan.cx)) root.append(svg('circle', { class: 'map-current', cx: g.X(plan.c), cy: g.Y(plan.cx), r: 6, fill: 'none', stroke: '#000', 'stroke-width': 2 }));
    if (plan.required !== null && inside(plan.c, plan.required)) {
      const [x, y] = [g.X(plan.c), g.Y(plan.required)];
      root.append(svg('path', { class: 'deutsch-required', d: `M${x - 7} ${y}L${x + 7} ${y}M${x} ${y - 7}L${x} ${y + 7}`, stroke: '#000', 'stroke-width': 2.5 }),
        svg('text', { x: x + 9, y: y - 6, 'font-size': 12, fill: '#14212b', text: `cx = ${fmt(plan.required, 5)}` }));
    }
  };
}

/** The map, its sentence and its table. */
function draw(out, plan, m, prov) {
  const n = plan.xs.length;
  const z = plan.ys.map((_, j) => plan.xs.map((_, i) => m.margin[j * n + i]));
  z.err = plan.ys.map((_, j) => plan.xs.map((_, i) => m.error[j * n + i]));
  const kinds = pointKinds(m.margin, m.error, m.failed);
  const spec = { xs: plan.xs, ys: plan.ys, z, xLabel: 'c_lag (working blades)', yLabel: 'cx = cy', title: `Stability map: lag damper × body damper${plan.hyper ? ', Deutsch hyperbola c_lag · cx = 4 m κ² dashed' : ''}`, overlay: overlay(plan) };
  const count = (k) => kinds.filter((x) => x === k).length;
  const said = `${n} × ${plan.ys.length} points: ${count('unstable')} unstable, ${count('stable')} stable, ${count('undecided')} cannot tell, ${count('failed')} failed.${plan.hyper ? ` The dashed hyperbola is c_lag · cx = 4 m κ² = ${fmt(plan.hyper, 6)} (exact for a tuned rotor); the cross marks the two-mode threshold cx = ${fmt(plan.required, 6)} at the current c_lag.` : ' No Deutsch hyperbola: the rotor is not isotropic with identical lag-only blades.'}`;
  const rows = kinds.map((k, t) => ({ c_lag: plan.xs[t % n], cx: plan.ys[Math.floor(t / n)], margin: Number.isFinite(m.margin[t]) ? m.margin[t] : null, error: Number.isFinite(m.error[t]) ? m.error[t] : null, kind: k, failed: m.failed[t] ?? '' }));
  withProvenance(prov, () => {
    const fig = el('figure', { class: 'svg-figure', id: 'hubmap-figure', 'data-name': 'hub-map' },
      fittedSvg((w) => stabilityMap(spec, w), { min: MAP_MIN_WIDTH, max: 640, label: 'Figure: the damper stability map' }), figureExports('hub-map', 'the damper map', () => stabilityMap(spec, 640)));
    describeFigure(fig, said, { tableId: 'hubmap-table' });
    const table = dataTable({ name: 'hub-map', id: 'hubmap-table', caption: 'The damper map’s points', rows,
      columns: [{ key: 'c_lag' }, { key: 'cx', label: 'cx = cy' }, { key: 'margin', label: 'max Re η', unit: 'per rad of ψ' }, { key: 'error', label: '± error' }, { key: 'kind', label: 'verdict' }, { key: 'failed', label: 'error' }] });
    out.replaceChildren(fig, el('details', { class: 'chart-data' }, el('summary', { text: 'The map’s points as a table' }), table));
  });
  return said;
}

const NOT_DRAWN = 'Not drawn yet: press Draw map (about 400 FTMs on every core).';

/** The panel: grid entries, Draw map, status and figure; update(state, report, prov) after each computation. */
export function hubMapPanel(ctx) {
  const { store, pool } = ctx;
  const status = el('p', { class: 'status', id: 'hubmap-status', role: 'status', text: NOT_DRAWN });
  const out = el('div', { id: 'hubmap-out' });
  const inputs = [['hlf', 'c_lag from'], ['hlt', 'c_lag to'], ['hbf', 'cx = cy from'], ['hbt', 'cx = cy to'], ['hgn', 'points a side']].map(([key, label]) => {
    const error = el('small', { class: 'field-error', role: 'alert', hidden: true });
    const input = stateInput(store, key, label, { id: `hubmap-${key}`, error, empty: key === 'hgn' ? undefined : null, attrs: { inputmode: 'decimal', size: 7 } });
    return { key, input, box: el('div', { class: 'field' }, el('label', { for: input.id, text: label }), input, error) };
  });
  let latest = null;
  let shown = null;
  let running = false;
  const run = async () => {
    if (running || !latest) return;
    running = true;
    const { s, report, prov } = latest;
    const key = mapKey(s, report);
    const plan = mapPlan(s, report);
    status.textContent = `Computing ${plan.xs.length * plan.ys.length} points…`;
    const job = pool.submit(tasksOf(plan), 'Damper map', { units: plan.ys.map(() => plan.xs.length) });
    const { cancelled, results } = await job.promise;
    running = false;
    if (cancelled) { status.textContent = 'Cancelled.'; return; }
    const bad = results.find((r) => !r.ok);
    if (bad) { status.textContent = `The map could not be computed: ${bad.error}`; return; }
    const m = { margin: results.flatMap((r) => [...r.value.margin]), error: results.flatMap((r) => [...r.value.error]), failed: results.flatMap((r) => r.value.failed) };
    status.textContent = `${draw(out, plan, m, prov)} In ${fmt(job.elapsed, 3)} s.`;
    shown = key;
    // The rotor changed meanwhile: the map of the latest one.
    if (mapKey(latest.s, latest.report) !== shown && latest.s.hmap === 'on') run();
  };
  const button = el('button', { type: 'button', id: 'hubmap-run', text: 'Draw map', onclick: () => { store.set({ hmap: 'on' }); shown = null; run(); } });
  const node = el('section', { class: 'panel hub-map', 'aria-labelledby': 'hubmap-h' },
    el('h3', { id: 'hubmap-h', text: 'Lag damper × body damper' }),
    el('p', { class: 'note', text: 'Each point is the rotor with every working blade’s lag damper at c_lag and both body dampers at cx = cy. Blue stable, red unstable, yellow where the margin is within its error estimate (cannot tell). For an isotropic rotor the Deutsch hyperbola a b = κ² (a = c_lag/2, b = cx/(2m), m = Mx + n m*) is drawn dashed: exact at tuning, an estimate away from it.' }),
    el('div', { class: 'sweep-controls' }, ...inputs.map((i) => i.box)), el('div', { class: 'actions' }, button), status, out);
  return {
    node,
    render(s) { for (const i of inputs) syncInput(i.input, s[i.key]); },
    update(s, report, prov) {
      latest = { s, report, prov };
      if (s.hmap === 'on' && mapKey(s, report) !== shown) run();
      // A state without the map (another lesson step, a link) does not keep another rotor's.
      if (s.hmap !== 'on' && shown !== null && mapKey(s, report) !== shown) { shown = null; out.replaceChildren(); status.textContent = NOT_DRAWN; }
    },
  };
}
