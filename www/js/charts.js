// Line and scatter charts drawn by uPlot (www/vendor/uplot, MIT), with log axes, a tooltip
// that follows the cursor, thick lines and large type for print and projectors, vertical
// markers (a stability boundary), and exports: PNG from uPlot's own canvas, SVG redrawn
// from the same data and scales.
import uPlot from '../vendor/uplot/uPlot.esm.js';
import { el, fmt, svg } from './dom.js';
import { describeFigure, download, exportButtons, fileNames, parameterLine, svgBlob, withParameterLine, wrapText } from './export.js';
import { SCALE } from './display.js';

/** Okabe-Ito colours (distinct for colour-blind readers), with dashes for print. */
export const COLORS = ['#0072B2', '#D55E00', '#009E73', '#CC79A7', '#E69F00', '#56B4E9', '#000000', '#8C6D1F'];
const DASHES = [[], [10, 5], [3, 4], [12, 4, 3, 4], [6, 3], [2, 2], [14, 6], [8, 3, 2, 3]];
const TEXT_PX = Math.round(14 * SCALE);
const FONT = `${TEXT_PX}px system-ui, sans-serif`;
/** Point shapes, so that series differ in a third way besides colour and dash. */
const SHAPES = ['circle', 'square', 'triangle', 'diamond', 'down', 'star', 'hexagon', 'pentagon'];
/** A series' colour, dash and point shape: its own (spec.series[i].style = k picks the k-th), else by position. */
const styleOf = (spec, i) => {
  const k = spec.series[i].style ?? i;
  return { color: COLORS[k % COLORS.length], dash: DASHES[k % DASHES.length], shape: SHAPES[k % SHAPES.length] };
};

/** The vertices of a point shape of radius r at (x, y); null for a circle. */
export function shapeVertices(shape, x, y, r) {
  const poly = (k, rot, rr = () => r) => Array.from({ length: k }, (_, i) => {
    const a = rot + (2 * Math.PI * i) / k;
    return [x + rr(i) * Math.sin(a), y - rr(i) * Math.cos(a)];
  });
  switch (shape) {
    case 'square': return poly(4, Math.PI / 4).map(([px, py]) => [x + (px - x) * 0.9, y + (py - y) * 0.9]);
    case 'triangle': return poly(3, 0, () => 1.25 * r);
    case 'down': return poly(3, Math.PI, () => 1.25 * r);
    case 'diamond': return poly(4, 0, () => 1.3 * r);
    case 'star': return poly(10, 0, (i) => (i % 2 ? 0.55 : 1.45) * r);
    case 'hexagon': return poly(6, 0, () => 1.1 * r);
    case 'pentagon': return poly(5, 0, () => 1.15 * r);
    default: return null;
  }
}

/** Add a point shape to a canvas path (Path2D or a 2D context). */
function tracePoint(path, shape, x, y, r) {
  const v = shapeVertices(shape, x, y, r);
  if (!v) { path.moveTo(x + r, y); path.arc(x, y, r, 0, 2 * Math.PI); return; }
  path.moveTo(v[0][0], v[0][1]);
  for (const [px, py] of v.slice(1)) path.lineTo(px, py);
  path.closePath();
}

/** A point shape as an SVG element. */
function svgPoint(shape, x, y, r, fill) {
  const v = shapeVertices(shape, x, y, r);
  return v ? svg('polygon', { points: v.map(([a, b]) => `${a.toFixed(2)},${b.toFixed(2)}`).join(' '), fill })
    : svg('circle', { cx: x.toFixed(2), cy: y.toFixed(2), r, fill });
}

/** uPlot's points drawn as the series' shape. */
const shapedPoints = (shape) => (u, si, i0, i1) => {
  const fill = new Path2D();
  const r = 3.5 * SCALE * devicePixelRatio;
  const [xs, ys] = [u.data[0], u.data[si]];
  for (let i = i0; i <= i1; i++) {
    if (ys[i] === null || ys[i] === undefined || xs[i] === null) continue;
    tracePoint(fill, shape, u.valToPos(xs[i], 'x', true), u.valToPos(ys[i], u.series[si].scale, true), r);
  }
  return { stroke: null, fill, clip: null, flags: 0 };
};
const AXIS_FONT = `bold ${TEXT_PX}px system-ui, sans-serif`;
const MARKER_PX = Math.round(13 * SCALE);
/** A shaded interval: Okabe-Ito yellow, light enough that every curve shows through. */
const BAND_FILL = 'rgba(240, 228, 66, 0.35)';
/** The smallest canvas text (px), told to tests on the figure: the canvas is never scaled. */
const MIN_FONT_PX = Math.min(TEXT_PX, MARKER_PX);
/** The narrowest plot whose axes and labels still fit; a narrower box scrolls sideways. */
const MIN_WIDTH = 300;

function tooltipPlugin(spec) {
  let tip;
  return {
    hooks: {
      init: (u) => {
        tip = el('div', { class: 'chart-tip', hidden: true });
        u.over.append(tip);
        u.over.addEventListener('mouseleave', () => { tip.hidden = true; });
      },
      setCursor: (u) => {
        const i = u.cursor.idx;
        if (i === null || i === undefined) { tip.hidden = true; return; }
        const lines = [`${spec.x.label}: ${fmt(u.data[0][i], 6)}`];
        u.series.forEach((s, k) => {
          if (k === 0 || !s.show) return;
          const v = u.data[k][i];
          if (v !== null && v !== undefined) lines.push(`${s.label}: ${fmt(v, 6)}`);
        });
        if (lines.length === 1) { tip.hidden = true; return; }
        tip.replaceChildren(...lines.map((t) => el('div', { text: t })));
        tip.hidden = false;
        const left = u.cursor.left;
        const top = u.cursor.top;
        const flip = left > u.over.clientWidth * 0.6;
        tip.style.left = flip ? '' : `${left + 12}px`;
        tip.style.right = flip ? `${u.over.clientWidth - left + 12}px` : '';
        tip.style.top = `${Math.max(0, top - 10)}px`;
      },
    },
  };
}

/** Shaded intervals of x (spec.bands: [{from, to, label}]), under the series, labelled at the foot. */
function bandPlugin(spec) {
  return {
    hooks: {
      drawAxes: (u) => {
        const ctx = u.ctx;
        const r = devicePixelRatio;
        for (const b of spec.bands ?? []) {
          // Clipped to the plot: a band beyond the axis range is not drawn over the axes.
          const clamp = (x) => Math.min(Math.max(x, u.bbox.left), u.bbox.left + u.bbox.width);
          const [x0, x1] = [clamp(u.valToPos(b.from, 'x', true)), clamp(u.valToPos(b.to, 'x', true))];
          if (x1 - x0 <= 0 && (b.from > u.scales.x.max || b.to < u.scales.x.min)) continue;
          ctx.save();
          ctx.fillStyle = BAND_FILL;
          ctx.fillRect(Math.min(x0, x1), u.bbox.top, Math.max(Math.abs(x1 - x0), 2 * r), u.bbox.height);
          ctx.font = `${MARKER_PX * r}px system-ui, sans-serif`;
          const w = ctx.measureText(b.label).width;
          const right = u.bbox.left + u.bbox.width;
          const lx = Math.min(Math.max(u.bbox.left + 2 * r, (x0 + x1) / 2 - w / 2), right - w - 2 * r);
          const ly = u.bbox.top + u.bbox.height - 6 * r;
          ctx.fillStyle = 'rgba(255, 255, 255, 0.9)';
          ctx.fillRect(lx - 2 * r, ly - MARKER_PX * r, w + 4 * r, (MARKER_PX + 4) * r);
          ctx.fillStyle = '#5c4a00';
          ctx.fillText(b.label, lx, ly);
          ctx.restore();
        }
      },
    },
  };
}

function markerPlugin(spec) {
  return {
    hooks: {
      draw: (u) => {
        const ctx = u.ctx;
        for (const m of spec.markers ?? []) {
          const x = u.valToPos(m.x, 'x', true);
          ctx.save();
          ctx.strokeStyle = m.color ?? '#a4262c';
          ctx.lineWidth = 2 * devicePixelRatio;
          ctx.setLineDash([6 * devicePixelRatio, 4 * devicePixelRatio]);
          ctx.beginPath();
          ctx.moveTo(x, u.bbox.top);
          ctx.lineTo(x, u.bbox.top + u.bbox.height);
          ctx.stroke();
          ctx.setLineDash([]);
          ctx.font = `${MARKER_PX * devicePixelRatio}px system-ui, sans-serif`;
          // Beside its line, on the side with room, on white so that no curve runs through it.
          const r = devicePixelRatio;
          const w = ctx.measureText(m.label).width;
          const lx = x + 4 * r + w <= u.bbox.left + u.bbox.width ? x + 4 * r : x - 4 * r - w;
          const ly = u.bbox.top + 14 * r;
          ctx.fillStyle = 'rgba(255, 255, 255, 0.9)';
          ctx.fillRect(lx - 2 * r, ly - MARKER_PX * r, w + 4 * r, (MARKER_PX + 4) * r);
          ctx.fillStyle = m.color ?? '#a4262c';
          ctx.fillText(m.label, lx, ly);
          ctx.restore();
        }
        for (const h of spec.hlines ?? []) {
          const y = u.valToPos(h.y, 'y', true);
          if (y < u.bbox.top || y > u.bbox.top + u.bbox.height) continue; // out of the plotted range
          ctx.save();
          ctx.strokeStyle = h.color ?? '#444';
          ctx.lineWidth = 1.5 * devicePixelRatio;
          ctx.beginPath();
          ctx.moveTo(u.bbox.left, y);
          ctx.lineTo(u.bbox.left + u.bbox.width, y);
          ctx.stroke();
          ctx.restore();
        }
      },
    },
  };
}

/** Whole decades in [min, max]. */
function decadesIn(min, max) {
  const out = [];
  if (!(min > 0 && max >= min && Number.isFinite(max))) return out;
  for (let k = Math.ceil(Math.log10(min) - 1e-9); k <= Math.floor(Math.log10(max) + 1e-9); k++) out.push(10 ** k);
  return out;
}

/**
 * Log axes: ticks, grid lines and labels at every whole decade (uPlot's minor ones, 2…9 per
 * decade, crowd into grey bands). The chart is made tall enough for a label at each (see
 * logHeight); the labels drawn are told to tests on the figure.
 */
const decades = (figure) => (u, axisIdx, min, max) => {
  const out = decadesIn(min, max);
  figure.dataset[axisIdx === 0 ? 'xDecades' : 'yDecades'] = JSON.stringify({ min, max, labels: out.map((v) => fmt(v, 2)) });
  return out;
};

/** Plot height (px) with at least 20 px between decade labels on a log y axis. */
function logHeight(spec) {
  const h = (spec.height ?? 320) * SCALE;
  if (!spec.y.log) return h;
  const ys = spec.data.slice(1).flat().filter((v) => v > 0 && Number.isFinite(v));
  if (!ys.length) return h;
  // The axis spans whole decades around the data: count those.
  const n = Math.ceil(Math.log10(Math.max(...ys))) - Math.floor(Math.log10(Math.min(...ys))) + 1;
  return Math.max(h, Math.ceil((44 + 24 + 20 * (n + 1)) * SCALE));
}

function axisValues(log) {
  return (u, splits) => splits.map((v) => (v === null ? '' : log ? fmt(v, 2) : fmt(v, 4)));
}

/** uPlot's options for a chart: scales, axes (log ones with decade ticks), styled series. */
function chartOptions(spec, figure, width) {
  return {
    width,
    height: logHeight(spec),
    pxAlign: 0,
    scales: {
      x: spec.x.log ? { distr: 3, log: 10 } : { time: false },
      y: spec.y.log ? { distr: 3, log: 10 } : {},
    },
    axes: [
      { label: spec.x.label, labelFont: AXIS_FONT, font: FONT, size: 44 * SCALE, values: axisValues(spec.x.log), stroke: '#14212b', grid: { stroke: '#e2e7eb' },
        ...(spec.x.ticks ? { splits: () => spec.x.ticks } : {}), ...(spec.x.log ? { splits: decades(figure), space: 10 } : {}) },
      { label: spec.y.label, labelFont: AXIS_FONT, font: FONT, size: 76 * SCALE, values: axisValues(spec.y.log), stroke: '#14212b', grid: { stroke: '#e2e7eb' },
        ...(spec.y.log ? { splits: decades(figure), space: 10 } : {}) },
    ],
    series: [
      { label: spec.x.label, value: (u, v) => fmt(v, 6) },
      ...spec.series.map((s, i) => ({
        label: s.label,
        stroke: styleOf(spec, i).color,
        width: 2.5 * SCALE,
        dash: styleOf(spec, i).dash.map((d) => d * SCALE),
        spanGaps: true,
        points: { show: s.points ?? true, size: 7 * SCALE, fill: styleOf(spec, i).color, paths: shapedPoints(styleOf(spec, i).shape) },
        paths: s.line === false ? () => null : undefined,
        value: (u, v) => fmt(v, 6),
      })),
    ],
    legend: { show: true },
    cursor: { points: { size: 9 } },
    plugins: [tooltipPlugin(spec), bandPlugin(spec), markerPlugin(spec)],
  };
}

/** Resize the plot with its figure; returns the observer. */
function fitToFigure(figure, u, avail) {
  const fit = () => {
    if (!figure.isConnected || figure.clientWidth === 0) return;
    const w = avail();
    if (Math.abs(w - u.width) > 4) u.setSize({ width: w, height: u.height });
    // The figure width the plot is for: a test waits until it is the figure's own.
    figure.dataset.fitFor = figure.clientWidth;
  };
  const ro = new ResizeObserver(fit);
  ro.observe(figure);
  return ro;
}

/**
 * New data (update) for a chart more than half a screen away is drawn when it comes nearer,
 * before an export or before printing (`owed`): a canvas off screen is not painted.
 * Returns {draw(data), pay() (draw what is owed now), stop()}.
 */
function drawWhenNear(figure, u) {
  let near = true;
  let owed = null;
  const pay = () => { removeEventListener('beforeprint', pay); if (owed) { const d = owed; owed = null; u.setData(d); } };
  const io = new IntersectionObserver((entries) => { near = entries[entries.length - 1].isIntersecting; if (near) pay(); }, { rootMargin: '50% 0px' });
  io.observe(figure);
  return {
    pay,
    draw(data) {
      if (near) { owed = null; u.setData(data); } else { owed = data; addEventListener('beforeprint', pay); }
    },
    stop() { io.disconnect(); removeEventListener('beforeprint', pay); },
  };
}

/** What a chart's look depends on besides its data: an update that changes it needs a new chart. */
function chartShape(spec) {
  const labels = JSON.stringify(spec.series.map((x) => [x.label, x.style ?? null, x.points ?? null, x.line ?? null]));
  return JSON.stringify([labels, spec.x, spec.y, spec.markers ?? [], spec.bands ?? [], spec.hlines ?? []]);
}

/**
 * A chart in `container`.
 * spec: {name, title, x: {label, log}, y: {label, log}, series: [{label, points?, line?}],
 *        data: [xs, ys…] (aligned, null for gaps), markers: [{x, label}], bands: [{from, to, label}],
 *        hlines: [{y}], height}
 */
export function lineChart(container, spec) {
  const figure = el('figure', { class: 'chart', 'data-name': spec.name, 'data-min-font': MIN_FONT_PX });
  const title = el('figcaption', { text: spec.title });
  // It scrolls on a narrow screen: reachable from the keyboard and named.
  const plot = el('div', { class: 'chart-plot', tabindex: '0', role: 'region', 'aria-label': `Chart: ${spec.title}` });
  figure.append(title, plot);
  container.append(figure);
  // The figure's own width (it may sit in a grid cell narrower than the container).
  const avail = () => Math.max(MIN_WIDTH, Math.min((figure.clientWidth || container.clientWidth || 640) - 18, 900));
  const u = new uPlot(chartOptions(spec, figure, avail()), spec.data, plot);
  legendShapes(u, spec);
  const ro = fitToFigure(figure, u, avail);
  const drawer = drawWhenNear(figure, u);
  let line = parameterLine();
  let file = fileNames(spec.name);
  const exports = exportButtons(spec.title, [
    ['PNG', async () => { drawer.pay(); download(file('png'), await chartPng(u, spec, line)); }],
    ['SVG', () => { drawer.pay(); download(file('svg'), svgBlob(withParameterLine(chartSvg(u, spec), line))); }],
  ]);
  figure.append(exports);
  const describe = describeFigure(figure, chartSummary(spec), { name: spec.name, caption: `The numbers of “${spec.title}”`, ...chartRows(spec) });
  const shape = chartShape(spec);
  return {
    u, figure,
    destroy: () => { ro.disconnect(); drawer.stop(); u.destroy(); figure.remove(); },
    /**
     * The same chart with new data (a live redraw): true when drawn in place, false when
     * `next` has other series, axes or marks and needs a chart of its own.
     */
    update(next) {
      if (chartShape(next) !== shape || next.height !== spec.height) return false;
      spec = next;
      line = parameterLine();
      file = fileNames(next.name);
      title.textContent = next.title;
      exports.setAttribute('aria-label', `Export ${next.title}`);
      for (const b of exports.querySelectorAll('button')) b.title = `Download ${next.title} as ${b.textContent}`;
      plot.setAttribute('aria-label', `Chart: ${next.title}`);
      drawer.draw(next.data);
      describe(chartSummary(next), () => chartRows(next).rows);
      return true;
    },
  };
}

const range = (vs) => {
  const f = vs.filter((v) => v !== null && v !== undefined && Number.isFinite(v));
  return f.length ? `${fmt(Math.min(...f), 4)} to ${fmt(Math.max(...f), 4)}` : 'no values';
};

/** The chart in one sentence: what is plotted against what, over which ranges, and the marks. */
export function chartSummary(spec) {
  const [xs, ...ys] = spec.data;
  const log = [spec.x.log ? 'x' : null, spec.y.log ? 'y' : null].filter(Boolean);
  const curves = spec.series.map((s, i) => `${s.label}: ${range(ys[i])}`).join('; ');
  const marks = [...(spec.markers ?? []).map((m) => `a vertical line marks ${spec.x.label} = ${m.label}`),
    ...(spec.bands ?? []).map((b) => `a shaded band from ${fmt(b.from, 4)} to ${fmt(b.to, 4)}: ${b.label}`)];
  return `${spec.series.length === 1 ? 'One curve' : `${spec.series.length} curves`} of ${spec.y.label} against ${spec.x.label} ` +
    `(${range(xs)}, ${xs.length} points${log.length === 2 ? '; logarithmic axes' : log.length ? `; logarithmic ${log[0]} axis` : ''}). ${curves}.` +
    `${marks.length ? ` ${marks.join('; ')}.` : ''}`;
}

/** The chart's data as table columns and rows: x, then one column per series. */
function chartRows(spec) {
  const keys = [spec.x.label];
  for (const s of spec.series) keys.push(keys.includes(s.label) ? `${s.label} (${keys.length})` : s.label);
  const columns = keys.map((key) => ({ key, format: (v) => fmt(v, 6) }));
  const rows = spec.data[0].map((_, i) => Object.fromEntries(keys.map((k, j) => [k, spec.data[j][i] ?? null])));
  return { columns, rows };
}

/** uPlot's legend markers replaced by each series' dash and point shape, as in the exports. */
function legendShapes(u, spec) {
  u.root.querySelectorAll('.u-legend .u-series').forEach((row, i) => {
    const mark = row.querySelector('.u-marker');
    if (i === 0 || !mark) return;
    const { color, dash, shape } = styleOf(spec, i - 1);
    const icon = svg('svg', { width: 30, height: 12, viewBox: '0 0 30 12', 'aria-hidden': 'true', class: 'legend-icon' });
    if (spec.series[i - 1].line !== false) icon.append(svg('line', { x1: 1, x2: 29, y1: 6, y2: 6, stroke: color, 'stroke-width': 2.5, 'stroke-dasharray': dash.join(' ') || null }));
    if (spec.series[i - 1].points ?? true) icon.append(svgPoint(shape, 15, 6, 3.5, color));
    mark.replaceWith(icon);
  });
}

function legendEntries(spec) {
  return spec.series.map((s, i) => ({ label: s.label, ...styleOf(spec, i) }));
}

/** uPlot's canvas (axes, grid, series) with the title above, the legend and the parameter
 * line below. */
export async function chartPng(u, spec, line = '') {
  const src = u.ctx.canvas;
  const r = src.width / u.width;
  const head = Math.round(30 * r);
  const entries = legendEntries(spec);
  // The parameter line wrapped to the image's width (about 6.6 px a character at 12 px).
  const lines = line ? wrapText(line, Math.max(20, Math.floor((u.width - 20) / 6.6))) : [];
  const lineH = lines.length ? 8 + 16 * lines.length : 0;
  const foot = Math.round((12 + 22 * Math.ceil(entries.length / 3) + lineH) * r);
  const canvas = el('canvas', { width: src.width, height: src.height + head + foot });
  const ctx = canvas.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = '#14212b';
  ctx.font = `bold ${16 * r}px system-ui, sans-serif`;
  ctx.fillText(spec.title, 10 * r, 21 * r);
  ctx.drawImage(src, 0, head);
  ctx.font = `${14 * r}px system-ui, sans-serif`;
  const colW = canvas.width / 3;
  entries.forEach((e, i) => {
    const x = (i % 3) * colW + 10 * r;
    const y = src.height + head + (18 + 22 * Math.floor(i / 3)) * r;
    ctx.strokeStyle = e.color;
    ctx.lineWidth = 2.5 * r;
    ctx.setLineDash(e.dash.map((d) => d * r));
    ctx.beginPath();
    ctx.moveTo(x, y - 5 * r);
    ctx.lineTo(x + 28 * r, y - 5 * r);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = e.color;
    ctx.beginPath();
    tracePoint(ctx, e.shape, x + 14 * r, y - 5 * r, 3.5 * r);
    ctx.fill();
    ctx.fillStyle = '#14212b';
    ctx.fillText(e.label, x + 36 * r, y);
  });
  ctx.fillStyle = '#44515c';
  ctx.font = `${12 * r}px system-ui, sans-serif`;
  lines.forEach((l, k) => ctx.fillText(l, 10 * r, canvas.height - (8 + 16 * (lines.length - 1 - k)) * r));
  return new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
}

/** Ticks: powers of ten on a log scale, 1-2-5 steps on a linear one. */
export function ticks(min, max, log) {
  if (!(max > min)) return [min];
  if (log) {
    const out = [];
    if (!(min > 0)) return out;
    const a = Math.ceil(Math.log10(min) - 1e-9);
    const b = Math.floor(Math.log10(max) + 1e-9);
    for (let k = a; k <= b; k++) out.push(10 ** k);
    return out;
  }
  const raw = (max - min) / 6;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? 10 * mag;
  const out = [];
  for (let v = Math.ceil(min / step - 1e-9) * step; v <= max + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

/**
 * The SVG export's geometry: size, margins (the legend's rows below), plot area and the maps
 * from data to pixels on uPlot's current scales.
 */
function svgGeometry(u, spec, entries) {
  const W = 760;
  const H = 440;
  const legendH = 22 * Math.ceil(entries.length / 3) + 10;
  const m = { l: 92, r: 20, t: 44, b: 62 + legendH };
  const pw = W - m.l - m.r;
  const ph = H - m.t - m.b;
  const sx = u.scales.x;
  const sy = u.scales.y;
  const map = (v, s, len, flip) => {
    const f = spec[s === sx ? 'x' : 'y'].log
      ? (Math.log10(v) - Math.log10(s.min)) / (Math.log10(s.max) - Math.log10(s.min))
      : (v - s.min) / (s.max - s.min);
    return flip ? len * (1 - f) : len * f;
  };
  const X = (v) => m.l + map(v, sx, pw, false);
  const Y = (v) => m.t + map(v, sy, ph, true);
  return { W, H, legendH, m, pw, ph, sx, sy, X, Y };
}

/** Grid lines, tick labels, the plot's frame and the two axis labels. */
function svgAxes(root, spec, g) {
  const { m, pw, ph, sx, sy, X, Y } = g;
  const grid = svg('g', { stroke: '#e2e7eb' });
  const labels = svg('g', { fill: '#14212b' });
  for (const t of spec.x.ticks ?? ticks(sx.min, sx.max, spec.x.log)) {
    const x = X(t);
    grid.append(svg('line', { x1: x, x2: x, y1: m.t, y2: m.t + ph }));
    labels.append(svg('text', { x, y: m.t + ph + 20, 'text-anchor': 'middle', text: fmt(t, spec.x.log ? 2 : 4) }));
  }
  for (const t of ticks(sy.min, sy.max, spec.y.log)) {
    const y = Y(t);
    grid.append(svg('line', { x1: m.l, x2: m.l + pw, y1: y, y2: y }));
    labels.append(svg('text', { x: m.l - 8, y: y + 5, 'text-anchor': 'end', text: fmt(t, spec.y.log ? 2 : 4) }));
  }
  root.append(grid, labels);
  root.append(svg('rect', { x: m.l, y: m.t, width: pw, height: ph, fill: 'none', stroke: '#14212b' }));
  root.append(svg('text', { x: m.l + pw / 2, y: m.t + ph + 44, 'text-anchor': 'middle', 'font-weight': 'bold', text: spec.x.label }));
  root.append(svg('text', { x: 18, y: m.t + ph / 2, 'text-anchor': 'middle', 'font-weight': 'bold', transform: `rotate(-90 18 ${m.t + ph / 2})`, text: spec.y.label }));
}

/** Shaded bands, each labelled at the bottom of the plot inside it where it fits. */
function svgBands(body, spec, g) {
  const { m, pw, ph, X } = g;
  for (const b of spec.bands ?? []) {
    const [x0, x1] = [X(b.from), X(b.to)];
    body.append(svg('rect', { x: Math.min(x0, x1), y: m.t, width: Math.max(Math.abs(x1 - x0), 2), height: ph, fill: BAND_FILL }));
    const w = 7 * String(b.label).length;
    const lx = Math.min(Math.max(m.l + 2, (x0 + x1) / 2 - w / 2), m.l + pw - w - 2);
    body.append(svg('rect', { x: lx - 2, y: m.t + ph - 20, width: w + 4, height: 16, fill: '#fff', 'fill-opacity': 0.9 }));
    body.append(svg('text', { x: lx, y: m.t + ph - 8, fill: '#5c4a00', 'font-size': 13, text: b.label }));
  }
}

/** Each series as a polyline and its point shapes; gaps and values a log axis cannot show are skipped. */
function svgSeries(body, u, spec, g) {
  const { X, Y } = g;
  const xs = u.data[0];
  spec.series.forEach((s, k) => {
    const ys = u.data[k + 1];
    const { color, dash } = styleOf(spec, k);
    const pts = [];
    for (let i = 0; i < xs.length; i++) {
      if (ys[i] === null || ys[i] === undefined || xs[i] === null) continue;
      if ((spec.y.log && ys[i] <= 0) || (spec.x.log && xs[i] <= 0)) continue;
      pts.push([X(xs[i]), Y(ys[i])]);
    }
    if (s.line !== false && pts.length > 1) {
      body.append(svg('polyline', {
        points: pts.map((p) => `${p[0].toFixed(2)},${p[1].toFixed(2)}`).join(' '),
        fill: 'none', stroke: color, 'stroke-width': 2.5, 'stroke-dasharray': dash.join(' ') || null,
      }));
    }
    if (s.points ?? true) for (const p of pts) body.append(svgPoint(styleOf(spec, k).shape, p[0], p[1], 3.5, color));
  });
}

/** Vertical markers with their labels, and horizontal lines inside the plot. */
function svgMarks(body, spec, g) {
  const { m, pw, ph, X, Y } = g;
  for (const mk of spec.markers ?? []) {
    const x = X(mk.x);
    body.append(svg('line', { x1: x, x2: x, y1: m.t, y2: m.t + ph, stroke: '#a4262c', 'stroke-width': 2, 'stroke-dasharray': '6 4' }));
    // Beside its line on the side with room (about 7.5 px a character), on white.
    const w = 7.5 * String(mk.label).length;
    const lx = x + 4 + w <= m.l + pw ? x + 4 : x - 4 - w;
    body.append(svg('rect', { x: lx - 2, y: m.t + 2, width: w + 4, height: 16, fill: '#fff', 'fill-opacity': 0.9 }));
    body.append(svg('text', { x: lx, y: m.t + 14, fill: '#a4262c', 'font-size': 13, text: mk.label }));
  }
  for (const h of spec.hlines ?? []) {
    const y = Y(h.y);
    if (y < m.t || y > m.t + ph) continue;
    body.append(svg('line', { x1: m.l, x2: m.l + pw, y1: y, y2: y, stroke: '#444', 'stroke-width': 1.5 }));
  }
}

/** The legend below the plot, three entries a row, each with its dash and point shape. */
function svgLegend(root, entries, g) {
  const { W, H, legendH } = g;
  entries.forEach((e, i) => {
    const x = 10 + (i % 3) * (W / 3);
    const y = H - legendH + 16 + 22 * Math.floor(i / 3);
    root.append(svg('line', { x1: x, x2: x + 28, y1: y - 5, y2: y - 5, stroke: e.color, 'stroke-width': 2.5, 'stroke-dasharray': e.dash.join(' ') || null }));
    root.append(svgPoint(e.shape, x + 14, y - 5, 3.5, e.color));
    root.append(svg('text', { x: x + 36, y, fill: '#14212b', text: e.label }));
  });
}

/** The chart redrawn as SVG from its data and uPlot's current scales. */
export function chartSvg(u, spec) {
  const entries = legendEntries(spec);
  const g = svgGeometry(u, spec, entries);
  const { W, H, m, pw, ph } = g;
  const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}`, 'font-family': 'system-ui, sans-serif', 'font-size': 14 });
  root.append(svg('rect', { x: 0, y: 0, width: W, height: H, fill: '#fff' }));
  root.append(svg('text', { x: 10, y: 24, 'font-size': 16, 'font-weight': 'bold', fill: '#14212b', text: spec.title }));
  svgAxes(root, spec, g);
  // Bands, curves and marks are clipped to the plot area.
  const clip = svg('clipPath', { id: 'plot-area' }, svg('rect', { x: m.l, y: m.t, width: pw, height: ph }));
  root.append(svg('defs', {}, clip));
  const body = svg('g', { 'clip-path': 'url(#plot-area)' });
  svgBands(body, spec, g);
  svgSeries(body, u, spec, g);
  svgMarks(body, spec, g);
  root.append(body);
  svgLegend(root, entries, g);
  return root;
}

/**
 * Align series with different x values on one x axis (uPlot's join), for e.g. one
 * work-precision curve per method: curves = [{xs, ys}], sorted by x inside each.
 */
export function align(curves) {
  return uPlot.join(curves.map((c) => [c.xs, c.ys]));
}
