// The Floquet multipliers on the complex plane with the unit circle (own SVG). A multiplier
// outside the circle is an unstable mode.
import { fmt, svg } from './dom.js';

const DOF_COLORS = { lag: '#D55E00', flap: '#0072B2' };
/** The edge of a multiplier outside the unit circle. */
const OUTSIDE = '#a4262c';

/** The points of a diamond of half-width r centred on (x, y). */
const diamond = (x, y, r) => [[x, y - r], [x + r, y], [x, y + r], [x - r, y]].map((p) => p.map((v) => v.toFixed(2)).join(',')).join(' ');
/** The smallest text drawn, in px of the figure's own size. */
export const PLANE_MIN_FONT = 13;
/** The narrowest plane whose legend still fits. */
export const PLANE_MIN_SIZE = 330;

/**
 * multipliers: [{re, im}]; dofs: the degree of freedom of each ('lag' | 'flap'), or null.
 */
export function complexPlane(multipliers, dofs, { title = 'Floquet multipliers Λ', size = 380 } = {}) {
  const extent = Math.max(1.15, ...multipliers.map((z) => Math.hypot(z.re, z.im) * 1.08));
  const pad = 46;
  const S = size;
  const scale = (S - 2 * pad) / (2 * extent);
  const X = (re) => S / 2 + re * scale;
  const Y = (im) => pad / 2 + 20 + (extent - im) * scale;
  const H = S + 40;
  const root = svg('svg', { width: S, height: H, viewBox: `0 0 ${S} ${H}`, role: 'img', 'aria-label': title,
    'font-family': 'system-ui, sans-serif', 'font-size': PLANE_MIN_FONT, class: 'plane', 'data-min-font': PLANE_MIN_FONT });
  root.append(svg('rect', { x: 0, y: 0, width: S, height: H, fill: '#fff' }));
  root.append(svg('text', { x: 8, y: 18, 'font-weight': 'bold', 'font-size': 15, fill: '#14212b', text: title }));
  const cx = X(0);
  const cy = Y(0);
  root.append(svg('line', { x1: X(-extent), x2: X(extent), y1: cy, y2: cy, stroke: '#8a98a3' }));
  root.append(svg('line', { x1: cx, x2: cx, y1: Y(extent), y2: Y(-extent), stroke: '#8a98a3' }));
  root.append(svg('circle', { cx, cy, r: scale, fill: '#eef5fb', stroke: '#14212b', 'stroke-width': 1.5 }));
  // The labels of ±1 and of the real axis sit just outside the circle, never across its line.
  for (const t of [-1, -0.5, 0.5, 1]) {
    const edge = Math.abs(t) === 1;
    root.append(svg('text', { x: X(t) + (edge ? 5 * t : 0), y: cy + 16, 'text-anchor': edge ? (t > 0 ? 'start' : 'end') : 'middle', fill: '#5a6b78', text: fmt(t) }));
    root.append(svg('text', { x: cx - 6, y: edge ? Y(t) + (t > 0 ? -6 : 16) : Y(t) + 4, 'text-anchor': 'end', fill: '#5a6b78', text: `${fmt(t)}i` }));
  }
  root.append(svg('text', { x: X(extent) + 2, y: cy - 6, 'text-anchor': 'start', fill: '#14212b', text: 'Re Λ', class: 'axis-name' }));
  root.append(svg('text', { x: cx + 6, y: Y(extent) + 12, fill: '#14212b', text: 'Im Λ' }));
  root.append(svg('text', { x: X(0.70710678) + 4, y: Y(0.70710678) - 4, fill: '#5a6b78', text: '|Λ| = 1' }));
  multipliers.forEach((z, i) => {
    const dof = dofs?.[i] ?? null;
    const outside = Math.hypot(z.re, z.im) > 1;
    // Outside the circle (unstable): a diamond with a thick dark-red edge, not only a colour.
    const mark = outside
      ? svg('polygon', { points: diamond(X(z.re), Y(z.im), 9), fill: DOF_COLORS[dof] ?? '#14212b', stroke: OUTSIDE, 'stroke-width': 3, class: 'multiplier outside' })
      : svg('circle', { cx: X(z.re).toFixed(2), cy: Y(z.im).toFixed(2), r: 6, fill: DOF_COLORS[dof] ?? '#14212b', stroke: '#fff', 'stroke-width': 1.5, class: 'multiplier inside' });
    mark.append(svg('title', { text: `Λ${i + 1} = ${fmt(z.re, 8)} ${z.im < 0 ? '−' : '+'} ${fmt(Math.abs(z.im), 8)}i, |Λ| = ${fmt(Math.hypot(z.re, z.im), 8)}${dof ? ` (${dof})` : ''}${outside ? ', outside the circle: unstable' : ''}` }));
    root.append(mark);
  });
  let lx = 10;
  for (const [dof, color] of Object.entries(DOF_COLORS)) {
    root.append(svg('circle', { cx: lx + 6, cy: H - 14, r: 6, fill: color }));
    root.append(svg('text', { x: lx + 16, y: H - 10, fill: '#14212b', text: `${dof} mode` }));
    lx += 92;
  }
  root.append(svg('polygon', { points: diamond(lx + 6, H - 14, 8), fill: '#fff', stroke: OUTSIDE, 'stroke-width': 3 }));
  root.append(svg('text', { x: lx + 18, y: H - 10, fill: '#5a6b78', text: '|Λ|>1 unstable' }));
  return root;
}
