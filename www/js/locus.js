// Root loci of a one-parameter sweep (own SVG): each followed mode's exponent traced in the
// plane of damping Re η and frequency, and its multipliers Λ = e^(2πη) traced against the
// unit circle, the parameter's value written at a few points and each stability crossing
// (Re η = 0, |Λ| = 1) marked where the damping changes sign between grid points.
import { fmt, svg } from './dom.js';
import { COLORS, shapeVertices, ticks } from './charts.js';

/** The smallest text drawn (px of the figure's own size). */
export const LOCUS_MIN_FONT = 13;
export const LOCUS_MIN_WIDTH = 320;

/** Where a trace's damping changes sign: the parameter and the point, linear between grid points. */
export function crossings(xs, damping, other) {
  const out = [];
  for (let i = 1; i < xs.length; i++) {
    const [a, b] = [damping[i - 1], damping[i]];
    if (a === null || b === null || (a < 0) === (b < 0)) continue;
    const f = a / (a - b);
    out.push({ x: xs[i - 1] + f * (xs[i] - xs[i - 1]), other: other[i - 1] + f * (other[i] - other[i - 1]) });
  }
  return out;
}

/** Indices of about `n` evenly spaced points of a trace that has values, ends included. */
function labelled(values, n = 4) {
  const idx = values.map((v, i) => (v === null ? -1 : i)).filter((i) => i >= 0);
  if (idx.length <= n) return idx;
  return [...new Set(Array.from({ length: n }, (_, k) => idx[Math.round((k * (idx.length - 1)) / (n - 1))]))];
}

function frame(width, height, title) {
  const root = svg('svg', { width, height, viewBox: `0 0 ${width} ${height}`, role: 'img', 'aria-label': title,
    'font-family': 'system-ui, sans-serif', 'font-size': LOCUS_MIN_FONT, class: 'locus', 'data-min-font': LOCUS_MIN_FONT });
  root.append(svg('rect', { x: 0, y: 0, width, height, fill: '#fff' }));
  root.append(svg('text', { x: 8, y: 18, 'font-weight': 'bold', 'font-size': 15, fill: '#14212b', text: title }));
  return root;
}

function trace(root, pts, k, dashed) {
  const ok = pts.filter(Boolean);
  if (ok.length > 1) {
    root.append(svg('polyline', { points: ok.map(([x, y]) => `${x.toFixed(2)},${y.toFixed(2)}`).join(' '), fill: 'none',
      stroke: COLORS[k % COLORS.length], 'stroke-width': 2.2, 'stroke-dasharray': dashed ? '5 3' : null }));
  }
  const start = ok[0];
  if (!start) return;
  // The start of the sweep drawn as the series' shape: the direction of travel is readable.
  const v = shapeVertices(['circle', 'square', 'triangle', 'diamond', 'down', 'star', 'hexagon', 'pentagon'][k % 8], start[0], start[1], 4.5);
  root.append(v ? svg('polygon', { points: v.map(([a, b]) => `${a.toFixed(2)},${b.toFixed(2)}`).join(' '), fill: COLORS[k % COLORS.length] })
    : svg('circle', { cx: start[0], cy: start[1], r: 4.5, fill: COLORS[k % COLORS.length] }));
}

/** The parameter written at points `idx` of a trace: toward the middle (`mid`), alternately above and below. */
function valueLabels(root, pts, xs, key, idx, mid) {
  let placed = [];
  idx.forEach((i, j) => {
    if (!pts[i]) return;
    const [x, y] = pts[i];
    // A label closer than 28 px to one already written would cover it.
    if (placed.some(([a, b]) => Math.hypot(a - x, b - y) < 28)) return;
    placed = [...placed, [x, y]];
    const right = x < mid;
    root.append(svg('circle', { cx: x.toFixed(2), cy: y.toFixed(2), r: 2.5, fill: '#14212b' }));
    root.append(svg('text', { x: right ? x + 6 : x - 6, y: j % 2 ? y + 16 : y - 7, 'text-anchor': right ? 'start' : 'end', fill: '#14212b', class: 'locus-value', text: `${key} ${fmt(xs[i], 3)}` }));
  });
}

function crossMark(root, x, y, text, mid) {
  const right = x < mid;
  root.append(svg('path', { d: `M${x - 6},${y - 6}L${x + 6},${y + 6}M${x - 6},${y + 6}L${x + 6},${y - 6}`, stroke: '#a4262c', 'stroke-width': 3, class: 'locus-crossing' }));
  root.append(svg('text', { x: right ? x + 9 : x - 9, y: y + 18, 'text-anchor': right ? 'start' : 'end', fill: '#a4262c', 'font-weight': 'bold', class: 'locus-crossing-label', text }));
}

function legend(root, modes, y) {
  let lx = 10;
  modes.forEach((m, k) => {
    root.append(svg('line', { x1: lx, x2: lx + 24, y1: y - 4, y2: y - 4, stroke: COLORS[k % COLORS.length], 'stroke-width': 2.5 }));
    root.append(svg('text', { x: lx + 30, y, fill: '#14212b', text: `${m.name} mode` }));
    lx += 40 + 8 * `${m.name} mode`.length;
  });
  root.append(svg('text', { x: lx, y, fill: '#a4262c', text: '✕ stability crossing' }));
}

/** The range [lo, hi] of values with a margin, widened to take in `zero` when it lies near. */
function span(values, zero = null) {
  let [lo, hi] = [Math.min(...values), Math.max(...values)];
  const w = hi - lo || Math.abs(hi) * 0.1 || 0.1;
  if (zero !== null && zero > hi && zero - hi < w) hi = zero;
  if (zero !== null && zero < lo && lo - zero < w) lo = zero;
  const pad = (hi - lo || w) * 0.08;
  return [lo - pad, hi + pad];
}

/**
 * The exponents' locus: for each mode of the Sweep view ({name, damping, perRev, locks}) a
 * panel of damping Re η across and frequency (/rev) up, on the mode's own scales (a lag
 * damping is a hundredth of the flap's), with the second branch of a locked interval dashed
 * and Re η = 0 drawn where it is in range.
 */
export function exponentLocus({ xs, key, modes }, width = 560) {
  const P = 190;
  const m = { l: 70, r: 16, t: 46, b: 40 };
  const H = m.t + modes.length * (P + m.b) + 26;
  const root = frame(width, H, `Exponents along ${key}`);
  const pw = width - m.l - m.r;
  modes.forEach((md, k) => {
    const top = m.t + k * (P + m.b);
    const ds = [...md.damping, ...md.locks.flatMap((l) => l.damping)].filter((v) => v !== null);
    const fs = md.perRev.filter((v) => v !== null);
    if (!ds.length || !fs.length) return;
    const [x0, x1] = span(ds, 0);
    const [y0, y1] = span(fs);
    const X = (v) => m.l + ((v - x0) / (x1 - x0)) * pw;
    const Y = (v) => top + (1 - (v - y0) / (y1 - y0)) * P;
    root.append(svg('text', { x: m.l, y: top - 6, 'font-weight': 'bold', fill: COLORS[k % COLORS.length], text: `${md.name} mode` }));
    root.append(svg('rect', { x: m.l, y: top, width: pw, height: P, fill: 'none', stroke: '#14212b' }));
    if (x1 > 0) {
      // The unstable half-plane, lightly tinted; its edge Re η = 0.
      const z = Math.max(m.l, X(0));
      root.append(svg('rect', { x: z, y: top, width: m.l + pw - z, height: P, fill: '#fbeaea' }));
      if (x0 < 0) root.append(svg('line', { x1: X(0), x2: X(0), y1: top, y2: top + P, stroke: '#a4262c', 'stroke-width': 1.5 }));
    }
    for (const t of ticks(x0, x1, false)) root.append(svg('text', { x: X(t), y: top + P + 16, 'text-anchor': 'middle', fill: '#5a6b78', text: fmt(t, 3) }));
    for (const t of ticks(y0, y1, false)) root.append(svg('text', { x: m.l - 6, y: Y(t) + 4, 'text-anchor': 'end', fill: '#5a6b78', text: fmt(t, 4) }));
    const pts = md.damping.map((d, i) => (d === null || md.perRev[i] === null ? null : [X(d), Y(md.perRev[i])]));
    trace(root, pts, k, false);
    for (const l of md.locks) trace(root, l.damping.map((d, i) => (d === null || md.perRev[i] === null ? null : [X(d), Y(md.perRev[i])])), k, true);
    valueLabels(root, pts, xs, key, labelled(md.damping, 3), m.l + pw / 2);
    for (const c of crossings(xs, md.damping, md.perRev)) crossMark(root, X(0), Y(c.other), `${key} ≈ ${fmt(c.x, 4)}`, m.l + pw / 2);
  });
  root.append(svg('text', { x: m.l + pw / 2, y: H - 30, 'text-anchor': 'middle', 'font-weight': 'bold', fill: '#14212b', text: 'damping Re η (per rad) across, frequency (/rev) up' }));
  legend(root, modes, H - 8);
  return root;
}

/**
 * The multipliers' locus: Λ = e^(2πη) of every followed exponent (conjugates too) against
 * the unit circle, from the tracked sweep (study::sweep::track's `modes`).
 */
export function multiplierLocus({ xs, key, modes, tracked }, width = 420) {
  const S = Math.min(width, 520);
  const H = S + 50;
  const lam = (e) => (e ? [Math.exp(2 * Math.PI * e.re) * Math.cos(2 * Math.PI * e.im), Math.exp(2 * Math.PI * e.re) * Math.sin(2 * Math.PI * e.im)] : null);
  const traces = tracked.modes.map((series) => series.map(lam));
  const extent = Math.max(1.15, ...traces.flat().filter(Boolean).map(([a, b]) => Math.hypot(a, b) * 1.08));
  const pad = 30;
  const scale = (S - 2 * pad) / (2 * extent);
  const X = (re) => S / 2 + re * scale;
  const Y = (im) => 30 + pad + (extent - im) * scale - pad;
  const root = frame(S, H, `Multipliers along ${key}`);
  const [cx, cy] = [X(0), Y(0)];
  root.append(svg('line', { x1: X(-extent), x2: X(extent), y1: cy, y2: cy, stroke: '#8a98a3' }));
  root.append(svg('line', { x1: cx, x2: cx, y1: Y(extent), y2: Y(-extent), stroke: '#8a98a3' }));
  root.append(svg('circle', { cx, cy, r: scale, fill: '#eef5fb', stroke: '#14212b', 'stroke-width': 1.5 }));
  root.append(svg('text', { x: X(0.7071) + 4, y: Y(0.7071) - 4, fill: '#5a6b78', text: '|Λ| = 1' }));
  for (const t of [-1, 1]) root.append(svg('text', { x: X(t), y: cy + 16, 'text-anchor': 'middle', fill: '#5a6b78', text: fmt(t) }));
  // Each trace coloured as the Sweep view's mode it belongs to (its own or its conjugate's).
  const colourOf = (i) => {
    const k = modes.findIndex((md) => md.index === i || md.locks.some((l) => l.modes.includes(i)));
    if (k >= 0) return k;
    const e0 = tracked.modes[i].find(Boolean);
    return Math.max(0, modes.findIndex((md) => Math.abs(md.e0.re - e0.re) < 1e-8 && Math.abs(md.e0.im + e0.im) < 1e-8));
  };
  traces.forEach((tr, i) => {
    const k = colourOf(i);
    const pts = tr.map((p) => (p ? [X(p[0]), Y(p[1])] : null));
    trace(root, pts, k, false);
    // Values written on the upper traces only (the lower ones mirror them).
    const e0 = tracked.modes[i].find(Boolean);
    if (e0 && Math.sin(2 * Math.PI * e0.im) >= -1e-12) valueLabels(root, pts, xs, key, labelled(tr.map((p) => p && 1), 2), cx);
    const d = tracked.modes[i].map((e) => (e ? e.re : null));
    for (const c of crossings(xs, d, tracked.modes[i].map((e) => (e ? e.im : null)))) {
      crossMark(root, X(Math.cos(2 * Math.PI * c.other)), Y(Math.sin(2 * Math.PI * c.other)), `${key} ≈ ${fmt(c.x, 4)}`, cx);
    }
  });
  legend(root, modes, H - 10);
  return root;
}
