// The multipliers near the unit circle, |Λ| against arg Λ on axes of their own: on the full
// plane |Λ| = 0.990 and 1.024 both sit on the circle's line and close multipliers draw as one
// dot; here the |Λ| axis spans just the points shown and the line |Λ| = 1, so which side of
// the circle each is on, and by how much, is seen. Conjugates mirror the upper half: only
// arg Λ in [0°, 180°] is drawn.
import { fmt, svg } from './dom.js';

const DOF_COLORS = { lag: '#D55E00', flap: '#0072B2' };
const OUTSIDE = '#a4262c';
/** The ring shown: multipliers within this distance of |Λ| = 1 (and always the largest). */
export const RING = 0.1;
/** Points closer than this many px draw as one, labelled with their count. */
const MERGE_PX = 3;
export const ZOOM_MIN_FONT = 13;

const modulus = (z) => Math.hypot(z.re, z.im);
const argDeg = (z) => (Math.atan2(z.im, z.re) * 180) / Math.PI;

/** The multipliers drawn: upper half, in the ring or the largest; with their index. */
export function ringPoints(multipliers) {
  const top = Math.max(...multipliers.map(modulus));
  return multipliers.map((z, i) => ({ z, i, r: modulus(z), arg: argDeg(z) }))
    .filter((p) => p.z.im >= 0 && (Math.abs(p.r - 1) <= RING || p.r === top));
}

/** An axis [lo, hi] over `values` (and `also`), at least `minSpan` wide, padded. */
function range(values, minSpan, also = []) {
  let lo = Math.min(...values, ...also);
  let hi = Math.max(...values, ...also);
  const grow = Math.max(0, minSpan - (hi - lo)) / 2;
  lo -= grow;
  hi += grow;
  const pad = 0.14 * (hi - lo);
  return [lo - pad, hi + pad];
}

/** Round ticks over [lo, hi], with the decimals their step needs. */
function ticks(lo, hi, count) {
  const raw = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw);
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  const out = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + 1e-12; t += step) out.push({ t, text: t.toFixed(decimals) });
  return out;
}

/** One sentence of a point's values, for its title, its label and the readout. */
export function pointText(p, dof) {
  const z = p.z;
  return `Λ${p.i + 1} = ${fmt(z.re, 6)} + ${fmt(z.im, 6)}i: |Λ| = ${fmt(p.r, 6)} (|Λ| − 1 = ${fmt(p.r - 1, 3)}), arg Λ = ${fmt(p.arg, 5)}°` +
    `${dof ? `, ${dof}` : ''}${p.r > 1 ? ', outside the circle: unstable' : ''}`;
}

/** Points within MERGE_PX of each other on screen, as groups. */
function groups(points, X, Y) {
  const out = [];
  for (const p of points) {
    const g = out.find((q) => Math.hypot(X(q[0].arg) - X(p.arg), Y(q[0].r) - Y(p.r)) < MERGE_PX);
    if (g) g.push(p); else out.push([p]);
  }
  return out;
}

function frame(root, geo, W, H, title) {
  root.append(svg('rect', { x: 0, y: 0, width: W, height: H, fill: '#fff' }));
  root.append(svg('text', { x: 8, y: 18, 'font-weight': 'bold', 'font-size': 15, fill: '#14212b', text: title }));
  const { X, Y, x0, x1, y0, y1, xr, yr } = geo;
  const unitY = Y(1);
  root.append(svg('rect', { x: x0, y: y0, width: x1 - x0, height: Math.max(0, Math.min(y1, unitY) - y0), fill: '#fbeaea' }));
  root.append(svg('rect', { x: x0, y: Math.max(y0, unitY), width: x1 - x0, height: Math.max(0, y1 - Math.max(y0, unitY)), fill: '#eef5fb' }));
  root.append(svg('rect', { x: x0, y: y0, width: x1 - x0, height: y1 - y0, fill: 'none', stroke: '#8a98a3' }));
  for (const { t, text } of ticks(...yr, 5)) {
    root.append(svg('line', { x1: x0 - 4, x2: x0, y1: Y(t), y2: Y(t), stroke: '#8a98a3' }));
    root.append(svg('text', { x: x0 - 6, y: Y(t) + 4, 'text-anchor': 'end', fill: '#5a6b78', text }));
  }
  for (const { t, text } of ticks(...xr, 4)) {
    root.append(svg('line', { x1: X(t), x2: X(t), y1: y1, y2: y1 + 4, stroke: '#8a98a3' }));
    root.append(svg('text', { x: X(t), y: y1 + 17, 'text-anchor': 'middle', fill: '#5a6b78', text }));
  }
  root.append(svg('line', { x1: x0, x2: x1, y1: unitY, y2: unitY, stroke: '#14212b', 'stroke-width': 1.5, 'stroke-dasharray': '6 3', class: 'unit-line' }));
  root.append(svg('text', { x: x1 - 4, y: unitY - 5, 'text-anchor': 'end', fill: '#14212b', text: '|Λ| = 1: the unit circle' }));
  root.append(svg('text', { x: (x0 + x1) / 2, y: y1 + 34, 'text-anchor': 'middle', fill: '#14212b', text: 'arg Λ (°)' }));
  root.append(svg('text', { x: 12, y: (y0 + y1) / 2, transform: `rotate(-90 12 ${(y0 + y1) / 2})`, 'text-anchor': 'middle', fill: '#14212b', text: '|Λ|' }));
}

/** A point (or a group of coinciding ones): a circle inside, a diamond outside. */
function mark(group, geo, dofs, show) {
  const p = group[0];
  const dof = dofs?.[p.i] ?? null;
  const x = geo.X(p.arg);
  const y = geo.Y(p.r);
  const fillColor = DOF_COLORS[dof] ?? '#14212b';
  const text = group.map((q) => pointText(q, dofs?.[q.i])).join('; ');
  const g = svg('g', { class: 'zoom-point', tabindex: 0, role: 'img', 'aria-label': text, 'data-modulus': p.r, 'data-count': group.length });
  g.append(p.r > 1
    ? svg('polygon', { points: [[x, y - 9], [x + 9, y], [x, y + 9], [x - 9, y]].map((q) => q.map((v) => v.toFixed(2)).join(',')).join(' '), fill: fillColor, stroke: OUTSIDE, 'stroke-width': 3 })
    : svg('circle', { cx: x.toFixed(2), cy: y.toFixed(2), r: 6, fill: fillColor, stroke: '#fff', 'stroke-width': 1.5 }));
  if (group.length > 1) g.append(svg('text', { x: x + 10, y: y - 8, fill: '#14212b', text: `×${group.length}` }));
  g.append(svg('title', { text }));
  for (const ev of ['focus', 'mouseenter']) g.addEventListener(ev, () => show(text));
  return g;
}

/**
 * multipliers: [{re, im}]; dofs: each one's degree of freedom or null; show(text): called
 * with a point's values when it is hovered or focused.
 */
export function ringZoom(multipliers, dofs, { size = 380, show = () => {}, title = 'Near the unit circle: |Λ| against arg Λ' } = {}) {
  const points = ringPoints(multipliers);
  const W = size;
  const H = Math.round(size * 0.78);
  const x0 = 70;
  const x1 = W - 14;
  const y0 = 30;
  const y1 = H - 44;
  const yr = range(points.map((p) => p.r), 0.002, [1]);
  const xr = range(points.map((p) => p.arg), 2);
  const X = (a) => x0 + ((a - xr[0]) / (xr[1] - xr[0])) * (x1 - x0);
  const Y = (r) => y1 - ((r - yr[0]) / (yr[1] - yr[0])) * (y1 - y0);
  const geo = { X, Y, x0, x1, y0, y1, xr, yr };
  const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}`, role: 'group', 'aria-label': title,
    'font-family': 'system-ui, sans-serif', 'font-size': ZOOM_MIN_FONT, class: 'ring-zoom', 'data-min-font': ZOOM_MIN_FONT });
  frame(root, geo, W, H, title);
  for (const g of groups(points, X, Y)) root.append(mark(g, geo, dofs, show));
  return root;
}
