// Mode shapes as phasors (own SVG). For each mode a circle of radius 1 and, per blade, one
// arrow for its flap β and one for its lag ζ: the length is the amplitude and the angle
// (counterclockwise from the right) the phase of that component of the mode's shape, which
// the library normalises so that its largest displacement is 1 at 0° (Mode::shape in
// src/floquet/spectrum.rs). Flap and lag differ in colour (Okabe-Ito, as on the complex plane), in
// line (solid, dashed) and in arrow head (filled, open), and every arrow is labelled βb / ζb.
import { fmt, svg } from './dom.js';
import { SCALE } from './display.js';

/** The smallest text drawn (px of the figure's own size). */
export const PHASOR_MIN_FONT = 13;
/** Components under this amplitude are not drawn (too short to see; they are in the table). */
export const PHASOR_MIN_DRAWN = 0.01;
const SIZE = 184;
const DOFS = {
  flap: { key: 'flap', sym: 'β', color: '#0072B2', dash: null, open: false },
  lag: { key: 'lag', sym: 'ζ', color: '#D55E00', dash: '6 3', open: true },
};

export const amplitude = (z) => Math.hypot(z.re, z.im);
/** The phase in degrees, (−180, 180]; null for a component that is zero. */
export const phaseDeg = (z) => (amplitude(z) > 0 ? (Math.atan2(z.im, z.re) * 180) / Math.PI : null);

/** The components of a shape, largest first: [{sym, blade, z, amp}]. */
function components(shape) {
  const out = [];
  shape.forEach((b, i) => {
    for (const d of Object.values(DOFS)) if (b[d.key]) out.push({ ...d, blade: i + 1, z: b[d.key], amp: amplitude(b[d.key]) });
  });
  return out.sort((a, b) => b.amp - a.amp);
}

/** An arrow from (cx, cy) to the component's tip, its head, and its label beyond the tip. */
function arrow(cx, cy, R, c) {
  const a = Math.atan2(c.z.im, c.z.re);
  const [ux, uy] = [Math.cos(a), -Math.sin(a)];
  const len = c.amp * R;
  const [tx, ty] = [cx + ux * len, cy + uy * len];
  const head = Math.min(10, 0.7 * len);
  const [bx, by] = [tx - ux * head, ty - uy * head];
  const w = head * 0.5;
  const pts = [[tx, ty], [bx - uy * w, by + ux * w], [bx + uy * w, by - ux * w]].map((p) => p.map((v) => v.toFixed(2)).join(',')).join(' ');
  const g = svg('g', { class: `phasor-arrow ${c.key}`, 'data-blade': c.blade });
  g.append(svg('line', { x1: cx, y1: cy, x2: bx.toFixed(2), y2: by.toFixed(2), stroke: c.color, 'stroke-width': 2.5 * SCALE, 'stroke-dasharray': c.dash }));
  g.append(svg('polygon', { points: pts, fill: c.open ? '#fff' : c.color, stroke: c.color, 'stroke-width': 1.8 * SCALE }));
  const anchor = ux > 0.35 ? 'start' : ux < -0.35 ? 'end' : 'middle';
  g.append(svg('text', { x: (tx + ux * 6).toFixed(2), y: (ty + uy * 8 + 4.5).toFixed(2), 'text-anchor': anchor, fill: '#14212b', class: 'phasor-label', text: `${c.sym}${c.blade}` }));
  g.append(svg('title', { text: `${c.sym}${c.blade}: amplitude ${fmt(c.amp, 6)}, phase ${fmt(phaseDeg(c.z), 5)}°` }));
  return g;
}

/** The phasor diagram of mode number k (from 1) of a report's `modes`. */
export function phasorDiagram(mode, k) {
  const S = SIZE;
  const R = 60;
  const [cx, cy] = [S / 2, 30 + 26 + R];
  const H = cy + R + 26 + 26;
  const title = `Mode ${k} · ${mode.dof}`;
  const root = svg('svg', { width: Math.round(S * SCALE), height: Math.round(H * SCALE), viewBox: `0 0 ${S} ${H}`, role: 'img', 'aria-label': `Phasors of mode ${k}`,
    'font-family': 'system-ui, sans-serif', 'font-size': PHASOR_MIN_FONT, class: 'phasors', 'data-min-font': PHASOR_MIN_FONT });
  root.append(svg('rect', { x: 0, y: 0, width: S, height: H, fill: '#fff' }));
  root.append(svg('text', { x: 8, y: 19, 'font-weight': 'bold', 'font-size': 15, fill: '#14212b', text: title }));
  root.append(svg('circle', { cx, cy, r: R, fill: '#eef5fb', stroke: '#14212b', 'stroke-width': 1.2 }));
  root.append(svg('line', { x1: cx - R, x2: cx + R, y1: cy, y2: cy, stroke: '#8a98a3' }));
  root.append(svg('line', { x1: cx, x2: cx, y1: cy - R, y2: cy + R, stroke: '#8a98a3' }));
  // The smallest drawn last, on top of the larger.
  for (const c of components(mode.shape).filter((x) => x.amp >= PHASOR_MIN_DRAWN)) root.append(arrow(cx, cy, R, c));
  const dofs = mode.shape[0]?.lag ? [DOFS.flap, DOFS.lag] : [DOFS.flap];
  dofs.forEach((d, i) => {
    const x = 10 + i * 88;
    const y = H - 12;
    root.append(svg('line', { x1: x, x2: x + 22, y1: y - 4, y2: y - 4, stroke: d.color, 'stroke-width': 2.5, 'stroke-dasharray': d.dash }));
    root.append(svg('polygon', { points: `${x + 30},${y - 4} ${x + 21},${y - 8.5} ${x + 21},${y + 0.5}`, fill: d.open ? '#fff' : d.color, stroke: d.color, 'stroke-width': 1.5 }));
    root.append(svg('text', { x: x + 35, y, fill: '#14212b', text: `${d.sym} ${d.key}` }));
  });
  return root;
}

/** Every mode's diagram side by side in one SVG, `columns` a row (for the downloads). */
export function phasorSheet(modes, columns = 4) {
  const cells = modes.map((m, i) => phasorDiagram(m, i + 1));
  const w = Number(cells[0].getAttribute('width'));
  const h = Number(cells[0].getAttribute('height'));
  const cols = Math.min(columns, cells.length);
  const W = cols * w;
  const H = Math.ceil(cells.length / cols) * h;
  const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}`, 'font-family': 'system-ui, sans-serif' });
  cells.forEach((c, i) => {
    c.setAttribute('x', (i % cols) * w);
    c.setAttribute('y', Math.floor(i / cols) * h);
    root.append(c);
  });
  return root;
}

/** One sentence on mode k's shape: its components largest first, and the blades that stay still. */
export function shapeSummary(mode, k) {
  const cs = components(mode.shape).filter((c) => c.amp > 0);
  const shown = cs.slice(0, 8).map((c) => `${c.sym}${c.blade} ${fmt(c.amp, 3)} at ${fmt(phaseDeg(c.z), 3)}°`);
  const more = cs.length > 8 ? `, and ${cs.length - 8} smaller` : '';
  const still = mode.shape.map((b, i) => (amplitude(b.flap) === 0 && (!b.lag || amplitude(b.lag) === 0) ? i + 1 : null)).filter(Boolean);
  const hidden = cs.filter((c) => c.amp < PHASOR_MIN_DRAWN).length;
  return `Mode ${k} (${mode.dof}), amplitude and phase: ${shown.join(', ')}${more}` +
    `${still.length ? `; blade${still.length > 1 ? 's' : ''} ${still.join(', ')} still` : ''}` +
    `${hidden ? `; ${hidden} component${hidden > 1 ? 's' : ''} under ${PHASOR_MIN_DRAWN} not drawn` : ''}.`;
}

/** The shapes as rows: per mode and blade, amplitude and phase (degrees) of β and ζ. */
export function shapeRows(modes) {
  return modes.flatMap((m, i) => m.shape.map((b, j) => ({
    mode: i + 1, dof: m.dof, blade: j + 1,
    flap_amplitude: amplitude(b.flap), flap_phase: phaseDeg(b.flap),
    lag_amplitude: b.lag ? amplitude(b.lag) : null, lag_phase: b.lag ? phaseDeg(b.lag) : null,
  })));
}
