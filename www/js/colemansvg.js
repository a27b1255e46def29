// The Coleman diagram as an SVG: fixed-frame frequencies (per rev) against the swept
// quantity, the reference curves 1 − ν, 1 + ν, ω_x, ω_y, every computed mode of every point
// as a mark coloured by its name (the leading group's colour, a coupled mode ringed in its
// second group's), the least damped one's filled dark, and bands shaded where the computed
// margins say unstable (red) or cannot tell (yellow); the rotor computed now as a vertical
// line, its named modes as marks on it.
import { fmt, svg } from './dom.js';
import { ticks } from './charts.js';
import { bands } from './colemanplan.js';

export const COLEMAN_MIN_WIDTH = 340;
const INK = '#14212b';
/** Okabe-Ito colours and dashes, one a reference curve. */
const CURVES = [
  ['regressing', '1 − ν (regressing lag)', '#0072B2', ''], ['progressing', '1 + ν (progressing lag)', '#56B4E9', '8 4'],
  ['wx', 'ω_x (body, x)', '#009E73', '3 3'], ['wy', 'ω_y (body, y)', '#CC79A7', '10 3 3 3'],
];
/** A mode name's groups: "lag regressing 0.44 / body y 0.32" → ['lag regressing', 'body y']. */
export function modeGroups(name) {
  return name.split(' / ').map((part) => part.replace(/ \d+(\.\d+)?$/, ''));
}
/** Each group's colour (Okabe-Ito; the reference curve's where one goes with it). */
const GROUP_COLORS = { 'lag regressing': '#0072B2', 'lag advancing': '#56B4E9', 'body x': '#009E73', 'body y': '#CC79A7', 'body whirl': '#009E73', 'lag collective': '#999999', 'lag differential': '#5a5a5a' };
const groupColor = (g) => GROUP_COLORS[g] ?? (g.startsWith('flap') ? '#E69F00' : '#7a4a00');
const SHADE = { unstable: 'rgba(213, 94, 0, 0.28)', undecided: 'rgba(230, 159, 0, 0.45)', failed: 'rgba(120, 120, 120, 0.3)' };

function geometry(W, xs, ymax) {
  const m = { l: 58, r: 16, t: 34, b: 170 };
  const pw = W - m.l - m.r;
  const ph = Math.max(200, Math.round(pw * 0.55));
  const [x0, x1] = [xs[0], xs[xs.length - 1]];
  return { W, H: ph + m.t + m.b, m, pw, ph, X: (v) => m.l + ((v - x0) / (x1 - x0)) * pw, Y: (v) => m.t + ph - (v / ymax) * ph, x0, x1, ymax };
}

function axes(root, g, xLabel) {
  const { m, pw, ph, X, Y } = g;
  for (const t of ticks(g.x0, g.x1, false).filter((_, i, a) => i % Math.max(1, Math.ceil((a.length * 50) / pw)) === 0)) {
    root.append(svg('line', { x1: X(t), x2: X(t), y1: m.t + ph, y2: m.t + ph + 5, stroke: INK }), svg('text', { x: X(t), y: m.t + ph + 19, 'text-anchor': 'middle', fill: INK, text: fmt(t, 4) }));
  }
  for (const t of ticks(0, g.ymax, false)) {
    root.append(svg('line', { x1: m.l - 5, x2: m.l + pw, y1: Y(t), y2: Y(t), stroke: '#dde3e8' }), svg('text', { x: m.l - 8, y: Y(t) + 4, 'text-anchor': 'end', fill: INK, text: fmt(t, 3) }));
  }
  root.append(svg('rect', { x: m.l, y: m.t, width: pw, height: ph, fill: 'none', stroke: INK }));
  root.append(svg('text', { x: m.l + pw / 2, y: m.t + ph + 40, 'text-anchor': 'middle', 'font-weight': 'bold', fill: INK, text: xLabel }));
  root.append(svg('text', { x: 16, y: m.t + ph / 2, 'text-anchor': 'middle', 'font-weight': 'bold', fill: INK, transform: `rotate(-90 16 ${m.t + ph / 2})`, text: 'fixed-frame frequency (/rev)' }));
}

/** The shaded bands, each with its interval in data attributes (a test reads them). */
function shade(root, g, xs, kinds) {
  for (const kind of ['unstable', 'undecided', 'failed']) {
    for (const b of bands(xs, kinds, kind)) {
      const r = svg('rect', { class: `coleman-band band-${kind}`, 'data-from': b.from, 'data-to': b.to, x: g.X(b.from), y: g.m.t, width: Math.max(1, g.X(b.to) - g.X(b.from)), height: g.ph, fill: SHADE[kind] });
      r.append(svg('title', { text: `${kind === 'undecided' ? 'cannot tell' : kind} from ${fmt(b.from, 5)} to ${fmt(b.to, 5)}` }));
      root.append(r);
    }
  }
}

function curves(root, g, d) {
  const clip = (v) => Math.min(v, g.ymax * 1.02);
  for (const [key, , color, dash] of CURVES) {
    const pts = d.xs.map((x, i) => `${g.X(x).toFixed(1)},${g.Y(clip(d.refs[i][key])).toFixed(1)}`).join(' ');
    root.append(svg('polyline', { class: `coleman-ref ref-${key}`, points: pts, fill: 'none', stroke: color, 'stroke-width': 2.2, 'stroke-dasharray': dash || null }));
  }
  marks(root, g, d);
  if (Number.isFinite(d.current) && d.current >= g.x0 && d.current <= g.x1) {
    root.append(svg('line', { class: 'coleman-current', x1: g.X(d.current), x2: g.X(d.current), y1: g.m.t, y2: g.m.t + g.ph, stroke: INK, 'stroke-dasharray': '2 3' }));
    for (const mode of d.modes ?? []) {
      if (!Number.isFinite(mode.fixed_frame_frequency) || mode.fixed_frame_frequency > g.ymax) continue;
      const y = g.Y(mode.fixed_frame_frequency);
      root.append(svg('rect', { class: 'coleman-mode', x: g.X(d.current) - 4, y: y - 4, width: 8, height: 8, fill: '#D55E00' }), svg('text', { x: g.X(d.current) + 7, y: y + 4, 'font-size': 12, fill: INK, text: mode.name }));
    }
  }
}

/** Every point's modes, coloured by name; the least damped of each point filled dark on top. */
function marks(root, g, d) {
  (d.points ?? []).forEach((modes, i) => {
    const cx = g.X(d.xs[i]).toFixed(1);
    (modes ?? []).forEach((m, k) => {
      const f = m.fixed_frame_frequency;
      if (!Number.isFinite(f) || f > g.ymax) return;
      const [lead, other] = modeGroups(m.name);
      const attrs = { cx, cy: g.Y(f).toFixed(1), 'data-i': i, 'data-name': m.name, 'data-f': f, 'data-damping': m.damping };
      if (k === 0) root.append(svg('circle', { ...attrs, class: 'coleman-point', r: 3.4, fill: INK, stroke: groupColor(lead), 'stroke-width': 1.5 }));
      else root.append(svg('circle', { ...attrs, class: 'coleman-mode-point', r: 2.4, fill: groupColor(lead), stroke: other ? groupColor(other) : 'none', 'stroke-width': 1.4 }));
    });
  });
}

function legend(root, g) {
  const y0 = g.m.t + g.ph + 58;
  CURVES.forEach(([, label, color, dash], k) => {
    const [x, y] = [g.m.l + (k % 2) * Math.min(230, g.pw / 2), y0 + Math.floor(k / 2) * 18];
    root.append(svg('line', { x1: x, x2: x + 26, y1: y - 4, y2: y - 4, stroke: color, 'stroke-width': 2.2, 'stroke-dasharray': dash || null }), svg('text', { x: x + 32, y, fill: INK, 'font-size': 12, text: label }));
  });
  const y = y0 + 36;
  root.append(svg('circle', { cx: g.m.l + 6, cy: y - 4, r: 3, fill: INK }), svg('text', { x: g.m.l + 16, y, fill: INK, 'font-size': 12, text: 'least damped mode (computed)' }));
  const groups = [['lag regressing'], ['lag advancing'], ['lag collective'], ['lag differential'], ['body x', 'body x or whirl'], ['body y'], ['flap', 'flap (any)']];
  groups.forEach(([name, label], k) => {
    const [x, yy] = [g.m.l + (k % 4) * Math.min(150, g.pw / 4), y + 18 + Math.floor(k / 4) * 16];
    root.append(svg('circle', { cx: x + 4, cy: yy - 4, r: 2.6, fill: groupColor(name) }), svg('text', { x: x + 12, y: yy, fill: INK, 'font-size': 11, text: label ?? name }));
  });
  root.append(svg('text', { x: g.m.l, y: y + 52, fill: INK, 'font-size': 11, text: 'each mode coloured by its largest share; a coupled mode ringed in its second' }));
  root.append(svg('rect', { x: g.m.l + 220, y: y - 11, width: 14, height: 10, fill: SHADE.unstable }), svg('text', { x: g.m.l + 238, y, fill: INK, 'font-size': 12, text: 'unstable' }));
  root.append(svg('rect', { x: g.m.l + 300, y: y - 11, width: 14, height: 10, fill: SHADE.undecided }), svg('text', { x: g.m.l + 318, y, fill: INK, 'font-size': 12, text: 'cannot tell' }));
}

/** d: {xs, refs, freq, kinds, xLabel, current, modes, title}; W the width to draw at. */
export function colemanSvg(d, W = 640) {
  const top = Math.max(1, ...d.refs.flatMap((r) => [r.regressing, r.progressing, Math.min(r.wx, 2.5), Math.min(r.wy, 2.5)]));
  const g = geometry(W, d.xs, Math.ceil(top * 1.1 * 5) / 5);
  const root = svg('svg', { width: W, height: g.H, viewBox: `0 0 ${W} ${g.H}`, role: 'img', 'aria-label': d.title, class: 'coleman', 'font-family': 'system-ui, sans-serif', 'font-size': 13 });
  root.append(svg('rect', { x: 0, y: 0, width: W, height: g.H, fill: '#fff' }), svg('text', { x: 8, y: 22, 'font-weight': 'bold', 'font-size': 15, fill: INK, text: d.title }));
  shade(root, g, d.xs, d.kinds);
  axes(root, g, d.xLabel);
  curves(root, g, d);
  legend(root, g);
  return root;
}
