// The stability map of a two-parameter sweep (own SVG): each grid cell coloured by the
// damping of the least damped mode (blue stable, red unstable, yellow where its error
// estimate leaves the sign open), the boundary Re η = 0
// drawn by marching squares on the grid values.
import { fmt, svg } from './dom.js';
import { ticks } from './charts.js';

/**
 * Diverging colour for damping d: blue for stable, saturating at −neg, red for unstable,
 * saturating at +pos. The two sides have their own scales, so that a weak instability
 * beside strong damping is still seen.
 */
function rgb(d, neg, pos) {
  if (!Number.isFinite(d)) return [187, 187, 187];
  const t = d < 0 ? Math.max(-1, d / neg) : Math.min(1, d / pos);
  const mix = (a, b, f) => Math.round(a + (b - a) * f);
  if (t <= 0) { const f = -t; return [mix(247, 33, f), mix(247, 102, f), mix(247, 172, f)]; }
  return [mix(247, 178, t), mix(247, 24, t), mix(247, 43, t)];
}
function color(d, neg, pos) {
  const [r, g, b] = rgb(d, neg, pos);
  return Number.isFinite(d) ? `rgb(${r},${g},${b})` : '#bbb';
}

/** The colour of a point whose damping lies within its error estimate of zero (sign unknown). */
const UNDECIDED = [204, 187, 68];

/** Whether node (i, j) of `z` is undecided: `z.err` holds each node's error estimate (NaN: none; Infinity: it failed). */
const undecidedAt = (z, j, i) => z.err !== undefined && !Number.isNaN(z.err[j][i]) && Math.abs(z[j][i]) <= z.err[j][i];

/** A node's colour: the diverging scale, or the undecided colour. */
function nodeRgb(z, j, i, neg, pos) {
  return undecidedAt(z, j, i) ? UNDECIDED : rgb(z[j][i], neg, pos);
}

/** Above this many cells the map draws them as one image, not one rectangle each. */
export const RECT_CELLS = 2500;

let canvasOf = null;
const imageOf = new WeakMap();

/**
 * The cells as one image of half-cells (an interior cell is 2 × 2 pixels, an edge cell 1
 * wide: cells are centred on the grid nodes), drawn without smoothing.
 */
function cellImage(xs, ys, z, neg, pos) {
  // A figure drawn again at another width (or for its download) has the same cells.
  const memo = imageOf.get(z);
  if (memo && memo.neg === neg && memo.pos === pos && memo.nx === xs.length) return memo.url;
  const [w, h] = [2 * (xs.length - 1), 2 * (ys.length - 1)];
  // One canvas for every picture (a map in progress draws one every 400 ms).
  canvasOf ??= document.createElement('canvas');
  const canvas = canvasOf;
  canvas.width = w;
  canvas.height = h;
  const ctx = canvas.getContext('2d');
  const img = ctx.createImageData(w, h);
  // One colour a node (a node covers up to 2 × 2 pixels).
  const node = new Uint8ClampedArray(xs.length * ys.length * 3);
  for (let j = 0; j < ys.length; j++) {
    for (let i = 0; i < xs.length; i++) node.set(nodeRgb(z, j, i, neg, pos), 3 * (j * xs.length + i));
  }
  for (let py = 0; py < h; py++) {
    // Pixel p (from the low end) lies in the cell of node ⌊(p + 1)/2⌋; pixel rows run
    // downwards, y upwards.
    const j = Math.floor((h - py) / 2);
    for (let px = 0; px < w; px++) {
      const c = 3 * (j * xs.length + Math.floor((px + 1) / 2));
      const k = 4 * (py * w + px);
      img.data[k] = node[c]; img.data[k + 1] = node[c + 1]; img.data[k + 2] = node[c + 2]; img.data[k + 3] = 255;
    }
  }
  ctx.putImageData(img, 0, 0);
  const url = canvas.toDataURL('image/png');
  imageOf.set(z, { neg, pos, nx: xs.length, url });
  return url;
}

/** Points of the zero contour between grid nodes (linear interpolation on each cell edge). */
export function zeroContour(xs, ys, z) {
  const segs = [];
  const at = (i, j) => z[j][i];
  const cross = (x0, y0, v0, x1, y1, v1) => { const f = v0 / (v0 - v1); return [x0 + f * (x1 - x0), y0 + f * (y1 - y0)]; };
  for (let j = 0; j + 1 < ys.length; j++) {
    const [lo, hi] = [z[j], z[j + 1]];
    for (let i = 0; i + 1 < xs.length; i++) {
      // Most cells have one sign at all four corners (or a failed one): no segment, nothing built.
      const s = (lo[i] > 0) + (lo[i + 1] > 0) + (hi[i + 1] > 0) + (hi[i] > 0);
      if (s === 0 || s === 4 || !(Number.isFinite(lo[i]) && Number.isFinite(lo[i + 1]) && Number.isFinite(hi[i + 1]) && Number.isFinite(hi[i]))) continue;
      const c = [[xs[i], ys[j], at(i, j)], [xs[i + 1], ys[j], at(i + 1, j)], [xs[i + 1], ys[j + 1], at(i + 1, j + 1)], [xs[i], ys[j + 1], at(i, j + 1)]];
      if (c.some((p) => !Number.isFinite(p[2]))) continue;
      const pts = [];
      for (let k = 0; k < 4; k++) {
        const a = c[k];
        const b = c[(k + 1) % 4];
        if ((a[2] > 0) !== (b[2] > 0)) pts.push(cross(a[0], a[1], a[2], b[0], b[1], b[2]));
      }
      if (pts.length === 2) segs.push(pts);
      else if (pts.length === 4) segs.push([pts[0], pts[1]], [pts[2], pts[3]]);
    }
  }
  return segs;
}

/** The smallest text the map draws, in px of its own size (it is never drawn scaled down). */
export const MAP_MIN_FONT = 12;
/** The narrowest map whose labels still fit. */
export const MAP_MIN_WIDTH = 320;

/** Words of `text` in lines of at most `chars` characters. */
function wrap(text, chars) {
  const lines = [''];
  for (const w of text.split(' ')) {
    const last = lines[lines.length - 1];
    if (last && last.length + 1 + w.length > chars) lines.push(w); else lines[lines.length - 1] = last ? `${last} ${w}` : w;
  }
  return lines;
}

/** Ticks no closer than `gap` px on an axis `len` px long. */
const spaced = (ts, len, gap) => ts.filter((_, i) => i % Math.max(1, Math.ceil((ts.length * gap) / len)) === 0);

/** The second boundary's look: the uncoupled rotor's, over the coupled map. */
const BESIDE = { stroke: '#E69F00', dash: '9 5' };

/** The map's size, margins (the title's lines above) and the maps from grid values to pixels. */
function mapGeometry(W, titleLines, xs, ys, zu) {
  // Room under the title for the colour bar's heading, above its top value.
  const m = { l: 86, r: 120, t: 36 + 18 * titleLines.length, b: zu ? 84 : 60 };
  const pw = W - m.l - m.r;
  // Tall enough for the rotated y label when the map is narrow.
  const ph = Math.max(180, Math.round((pw * 370) / 434));
  const H = ph + m.t + m.b;
  const x0 = xs[0];
  const x1 = xs[xs.length - 1];
  const y0 = ys[0];
  const y1 = ys[ys.length - 1];
  const X = (v) => m.l + ((v - x0) / (x1 - x0)) * pw;
  const Y = (v) => m.t + ph - ((v - y0) / (y1 - y0)) * ph;
  return { W, H, m, pw, ph, x0, x1, y0, y1, X, Y };
}

/** The coloured cells: one rect each with its value as a tooltip, or one image for a large grid. */
function mapCells(g, { xs, ys, z, xLabel, yLabel }, neg, pos) {
  const { m, pw, ph, X, Y } = g;
  // Cells centred on grid nodes.
  const edges = (v) => v.map((_, i) => [i === 0 ? v[0] : (v[i - 1] + v[i]) / 2, i === v.length - 1 ? v[i] : (v[i] + v[i + 1]) / 2]);
  const ex = edges(xs);
  const ey = edges(ys);
  const cells = svg('g', {});
  if (xs.length * ys.length > RECT_CELLS) {
    cells.append(svg('image', { href: cellImage(xs, ys, z, neg, pos), x: m.l, y: m.t, width: pw, height: ph, preserveAspectRatio: 'none', 'image-rendering': 'optimizeSpeed', class: 'map-cells' }));
  } else ys.forEach((yv, j) => xs.forEach((xv, i) => {
    const r = svg('rect', {
      x: X(ex[i][0]).toFixed(2), y: Y(ey[j][1]).toFixed(2),
      width: (X(ex[i][1]) - X(ex[i][0]) + 0.5).toFixed(2), height: (Y(ey[j][0]) - Y(ey[j][1]) + 0.5).toFixed(2),
      fill: undecidedAt(z, j, i) ? `rgb(${UNDECIDED.join(',')})` : color(z[j][i], neg, pos),
    });
    const err = Number.isFinite(z.err?.[j][i]) ? ` ± ${fmt(z.err[j][i], 2)}${undecidedAt(z, j, i) ? ' (cannot tell)' : ''}` : '';
    r.append(svg('title', { text: `${xLabel} = ${fmt(xv, 6)}, ${yLabel} = ${fmt(yv, 6)}: damping ${fmt(z[j][i], 6)}${err}` }));
    cells.append(r);
  }));
  return cells;
}

/** The boundary Re η = 0, and with zu the second rotor's dashed over it and a legend for both. */
function mapBoundaries(root, g, { xs, ys, z, zu }) {
  const { H, m, X, Y } = g;
  // Each boundary as one path of segments (a large map has thousands).
  const boundary = (zz) => zeroContour(xs, ys, zz).map(([a, b]) => `M${X(a[0]).toFixed(2)} ${Y(a[1]).toFixed(2)}L${X(b[0]).toFixed(2)} ${Y(b[1]).toFixed(2)}`).join('');
  const d = boundary(z);
  if (d) root.append(svg('path', { class: 'map-boundary', d, stroke: '#14212b', 'stroke-width': 2.5, fill: 'none' }));
  if (!zu) return;
  const du = boundary(zu);
  if (du) root.append(svg('path', { class: 'map-boundary-uncoupled', d: du, stroke: BESIDE.stroke, 'stroke-width': 2.5, 'stroke-dasharray': BESIDE.dash, fill: 'none' }));
  // The legend: the two boundaries, under the x label.
  const ly = H - 12;
  root.append(svg('line', { x1: m.l, x2: m.l + 28, y1: ly - 4, y2: ly - 4, stroke: '#14212b', 'stroke-width': 2.5 }));
  root.append(svg('text', { x: m.l + 34, y: ly, fill: '#14212b', text: 'boundary' }));
  root.append(svg('line', { x1: m.l + 120, x2: m.l + 148, y1: ly - 4, y2: ly - 4, stroke: BESIDE.stroke, 'stroke-width': 2.5, 'stroke-dasharray': BESIDE.dash }));
  root.append(svg('text', { x: m.l + 154, y: ly, fill: '#14212b', text: 'uncoupled (inflow none)' }));
}

/** The plot's frame, the ticks no closer than a label needs, and the axis labels. */
function mapAxes(root, g, xLabel, yLabel) {
  const { m, pw, ph, x0, x1, y0, y1, X, Y } = g;
  root.append(svg('rect', { x: m.l, y: m.t, width: pw, height: ph, fill: 'none', stroke: '#14212b' }));
  for (const t of spaced(ticks(x0, x1, false), pw, 44)) {
    root.append(svg('line', { x1: X(t), x2: X(t), y1: m.t + ph, y2: m.t + ph + 5, stroke: '#14212b' }));
    root.append(svg('text', { x: X(t), y: m.t + ph + 20, 'text-anchor': 'middle', fill: '#14212b', text: fmt(t, 4) }));
  }
  for (const t of spaced(ticks(y0, y1, false), ph, 24)) {
    root.append(svg('line', { x1: m.l - 5, x2: m.l, y1: Y(t), y2: Y(t), stroke: '#14212b' }));
    root.append(svg('text', { x: m.l - 8, y: Y(t) + 4, 'text-anchor': 'end', fill: '#14212b', text: fmt(t, 4) }));
  }
  root.append(svg('text', { x: m.l + pw / 2, y: m.t + ph + 44, 'text-anchor': 'middle', 'font-weight': 'bold', fill: '#14212b', text: xLabel }));
  root.append(svg('text', { x: 18, y: m.t + ph / 2, 'text-anchor': 'middle', 'font-weight': 'bold', fill: '#14212b', transform: `rotate(-90 18 ${m.t + ph / 2})`, text: yLabel }));
}

/** Colour bar: the upper half for unstable values (0 to +pos), the lower for stable (−neg to 0). */
function colourBar(root, g, neg, pos, anyUnstable) {
  const { W, m, ph } = g;
  const bx = W - m.r + 30;
  const steps = 40;
  for (let k = 0; k < steps; k++) {
    const f = 1 - (2 * (k + 0.5)) / steps;
    const d = f > 0 ? f * pos : f * neg;
    root.append(svg('rect', { x: bx, y: m.t + (k * ph) / steps, width: 18, height: ph / steps + 0.5, fill: color(d, neg, pos) }));
  }
  root.append(svg('rect', { x: bx, y: m.t, width: 18, height: ph, fill: 'none', stroke: '#14212b' }));
  for (const [y, label] of [[m.t, anyUnstable ? `+${fmt(pos, 3)}` : '+'], [m.t + ph / 2, '0'], [m.t + ph, `−${fmt(neg, 3)}`]]) {
    root.append(svg('text', { x: bx + 24, y: y + 4, fill: '#14212b', text: label }));
  }
  root.append(svg('text', { x: bx - 6, y: m.t - 14, fill: '#14212b', text: 'max Re η' }));
  // The words sit mid-way in each half, clear of the tick values at the ends and at 0.
  root.append(svg('text', { x: bx + 24, y: m.t + ph / 4 + 4, fill: '#a4262c', 'font-size': MAP_MIN_FONT, text: 'unstable' }));
  root.append(svg('text', { x: bx + 24, y: m.t + (3 * ph) / 4 + 4, fill: '#2166ac', 'font-size': MAP_MIN_FONT, text: 'stable' }));
}

/** The undecided colour's legend, under the colour bar. */
function undecidedLegend(root, g) {
  const { W, m, ph } = g;
  const bx = W - m.r + 30;
  const y = m.t + ph + 14;
  root.append(svg('rect', { x: bx, y, width: 18, height: 12, fill: `rgb(${UNDECIDED.join(',')})`, stroke: '#14212b', class: 'map-undecided-key' }));
  root.append(svg('text', { x: bx + 22, y: y + 11, fill: '#14212b', 'font-size': MAP_MIN_FONT, text: 'cannot tell' }));
}

/**
 * xs, ys: grid values; z[j][i]: damping at (xs[i], ys[j]) (NaN where the run failed; z.err,
 * when given, each node's error estimate: a node within it of zero is drawn undecided); zu,
 * when given, the same grid's damping of a second rotor (the uncoupled one), whose boundary
 * is drawn dashed over the map with a legend under it.
 * W: the width to draw at (640 is the natural size; the plot keeps its aspect).
 * overlay(root, {X, Y, m, pw, ph}), when given, draws over the cells in the map's coordinates.
 */
export function stabilityMap({ xs, ys, z, zu = null, xLabel, yLabel, title, overlay = null }, W = 640) {
  const grid = { xs, ys, z, zu, xLabel, yLabel };
  // About 9.5 px a character of the bold 15 px title.
  const titleLines = wrap(title, Math.floor((W - 16) / 9.5));
  const g = mapGeometry(W, titleLines, xs, ys, zu);
  const finite = z.flat().filter(Number.isFinite);
  const neg = finite.reduce((a, d) => Math.max(a, -d), 1e-9);
  const pos = finite.reduce((a, d) => Math.max(a, d), 1e-9);
  const root = svg('svg', { width: W, height: g.H, viewBox: `0 0 ${W} ${g.H}`, role: 'img', 'aria-label': title,
    'font-family': 'system-ui, sans-serif', 'font-size': 13, class: 'stabmap', 'data-min-font': MAP_MIN_FONT });
  root.append(svg('rect', { x: 0, y: 0, width: W, height: g.H, fill: '#fff' }));
  titleLines.forEach((t, k) => root.append(svg('text', { x: 8, y: 22 + 18 * k, 'font-weight': 'bold', 'font-size': 15, fill: '#14212b', text: t })));
  root.append(mapCells(g, grid, neg, pos));
  mapBoundaries(root, g, grid);
  if (overlay) overlay(root, g);
  mapAxes(root, g, xLabel, yLabel);
  colourBar(root, g, neg, pos, finite.some((d) => d > 0));
  if (z.some((row, j) => row.some((_, i) => undecidedAt(z, j, i)))) undecidedLegend(root, g);
  return root;
}
