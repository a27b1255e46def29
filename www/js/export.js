// Exports: tables as CSV and JSON, charts as PNG and SVG, all as downloads made in the page.
import { el, fmt } from './dom.js';

export function download(filename, blob) {
  const url = URL.createObjectURL(blob);
  const a = el('a', { href: url, download: filename, hidden: true });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

// Where exported numbers come from (the app's version, the share link, the preset and what
// differs from it, the method's settings): set by the page once it has started. A view draws
// its results with the provenance taken when their computation started (withProvenance).
let provenanceOfState = () => null;
let fixed = null;
const provenanceNow = () => fixed ?? provenanceOfState();
export function describeExports(fn) { provenanceOfState = fn; }

/** The provenance of the state now: a computation takes it when it starts. */
export function currentProvenance() { return provenanceOfState(); }

/** Draw with `prov` (the state a computation started from, or a view's own settings) as the
 * provenance of every table and figure `draw` makes. */
export function withProvenance(prov, draw) {
  fixed = prov;
  try { return draw(); } finally { fixed = null; }
}

/**
 * `prov` with the method, scheme, evaluation and accuracy a report's `config` says its
 * computation used (a calibrated tolerance is known only there). A value the config confirms
 * keeps its text, and with it its "(default)" mark.
 */
export function usedBy(prov, config) {
  if (!prov || !config) return prov;
  const keep = (was, v) => (v === null || v === undefined || String(was).split(' (')[0] === String(v) ? was : String(v));
  const has = (v) => v !== null && v !== undefined;
  const setting = has(config.tol) ? `tol = ${config.tol}` : has(config.steps) ? `steps = ${config.steps}` : null;
  let accuracy = prov.accuracy;
  if (setting && String(accuracy).split(' (')[0] !== setting) accuracy = /^calibrated/.test(accuracy) ? `${setting}, ${accuracy}` : setting;
  return { ...prov, method: keep(prov.method, config.method), scheme: keep(prov.scheme, config.scheme), eval: keep(prov.eval, config.eval), accuracy };
}

/** The case for a file name: the preset (or "custom"), with up to three parameters changed from it. */
function caseName(p) {
  if (!p?.preset) return 'custom';
  const changed = Object.entries(p.parameters_changed ?? {});
  if (changed.length > 3) return `${p.preset}-custom`;
  return [p.preset, ...changed.map(([k, v]) => `${k}=${v.value}`)].join('-');
}

/** The method for a file name when the state sets one (not a default), else null. */
function methodName(p) {
  const m = p?.method;
  return m && !/\(default\)$/.test(m) && m !== 'library default' ? String(m) : null;
}

/**
 * An ISO time as YYYY-MM-DDTHHMMSS in local time (no colons: not every file system takes
 * them); to the second, so that two exports within a minute do not overwrite each other.
 */
function fileStamp(iso) {
  const t = new Date(iso);
  const two = (n) => String(n).padStart(2, '0');
  return `${t.getFullYear()}-${two(t.getMonth() + 1)}-${two(t.getDate())}T${two(t.getHours())}${two(t.getMinutes())}${two(t.getSeconds())}`;
}

/**
 * The names of the files exported of `name` drawn with the provenance now:
 * `<case>_<method>_<name>_<when computed>.<ext>`, the method only when the state sets one
 * (e.g. `hover-mu=0.2_rk4_modes_2026-12-25T014005.csv`), so that exports of two cases or
 * two methods do not overwrite each other. Letters, digits and `._=-` only.
 */
export function fileNames(name, p = provenanceNow()) {
  const stem = [caseName(p), methodName(p), name, p?.drawn ? fileStamp(p.drawn) : null].filter(Boolean).join('_');
  const safe = stem.replace(/[^A-Za-z0-9._=-]+/g, '-').slice(0, 160);
  return (ext) => `${safe}.${ext}`;
}

/** The state's provenance as one line for a figure: preset, changes, method, app. */
export function parameterLine() {
  const p = provenanceNow();
  if (!p) return '';
  const changed = Object.entries(p.parameters_changed).map(([k, v]) => `${k} = ${v.value}`);
  const rotor = ['blades', 'variant', 'trim'].filter((k) => p[k] !== 'as the preset').map((k) => `${k} ${p[k]}`);
  // Short under a figure: the values without their "(default)" marks (the tables have them).
  const bare = (v) => String(v).replace(/ \(default\)$/, '');
  return [`preset ${p.preset}`, ...rotor, ...changed, `method ${bare(p.method)}`, `scheme ${bare(p.scheme)}`, bare(p.accuracy), p.app].join(' · ');
}

/** An SVG figure with a parameter line added below it (exports say what they show). */
/** Words of `text` in lines of at most `chars` characters. */
export function wrapText(text, chars) {
  const lines = [];
  let cur = '';
  for (const w of text.split(' ')) {
    if (cur && cur.length + 1 + w.length > chars) { lines.push(cur); cur = w; } else cur = cur ? `${cur} ${w}` : w;
  }
  if (cur) lines.push(cur);
  return lines;
}

export function withParameterLine(node, line) {
  if (!line) return node;
  const NS = 'http://www.w3.org/2000/svg';
  const w = Number(node.getAttribute('width')) || node.viewBox.baseVal.width;
  const h = Number(node.getAttribute('height')) || node.viewBox.baseVal.height;
  // About 6.6 px a character at 12 px: wrapped to the figure's width.
  const lines = wrapText(line, Math.max(20, Math.floor((w - 16) / 6.6)));
  const extra = 8 + 16 * lines.length;
  const outer = document.createElementNS(NS, 'svg');
  for (const [k, v] of Object.entries({ width: w, height: h + extra, viewBox: `0 0 ${w} ${h + extra}`, 'font-family': 'system-ui, sans-serif' })) outer.setAttribute(k, v);
  const rect = document.createElementNS(NS, 'rect');
  for (const [k, v] of Object.entries({ x: 0, y: 0, width: w, height: h + extra, fill: '#fff' })) rect.setAttribute(k, v);
  outer.append(rect, node);
  lines.forEach((l, k) => {
    const text = document.createElementNS(NS, 'text');
    for (const [a, v] of Object.entries({ x: 8, y: h + 16 + 16 * k, 'font-size': 12, fill: '#44515c', class: 'parameter-line' })) text.setAttribute(a, v);
    text.textContent = l;
    outer.append(text);
  });
  return outer;
}

function csvCell(v) {
  if (v === null || v === undefined) return '';
  const s = typeof v === 'number' ? String(v) : String(v);
  return /[",\n\r]/.test(s) ? `"${s.replaceAll('"', '""')}"` : s;
}

/** The provenance as `# ` comment lines: one per fact, then one per column (key: label). */
function csvComments(meta, columns) {
  if (!meta) return [];
  const changed = Object.entries(meta.parameters_changed);
  return [
    `# ${meta.app}; table drawn ${meta.drawn}`,
    `# link: ${meta.link}`,
    `# preset: ${meta.preset}; blades: ${meta.blades}; variant: ${meta.variant}; trim: ${meta.trim}`,
    `# parameters changed from the preset: ${changed.length ? changed.map(([k, p]) => `${k} = ${p.value}${p.unit ? ` ${p.unit}` : ''} (preset ${p.preset})`).join(', ') : 'none'}`,
    `# method: ${meta.method}; scheme: ${meta.scheme}; evaluation: ${meta.eval}; accuracy: ${meta.accuracy}`,
    ...columns.map((c) => `# column ${c.key}: ${c.label ?? c.key}${c.unit ? ` [${c.unit}]` : ''}`),
  ];
}

/**
 * RFC 4180 CSV after `# ` comment lines giving its provenance and columns: a header of the
 * column keys, then one line per row, full precision.
 */
export function toCsv(columns, rows, provenance = null) {
  const lines = [...csvComments(provenance, columns), columns.map((c) => csvCell(c.key)).join(',')];
  for (const r of rows) lines.push(columns.map((c) => csvCell(r[c.key])).join(','));
  return `${lines.join('\r\n')}\r\n`;
}

/** JSON: {meta: the provenance and the columns, the table's own facts, rows}. */
export function toJson(columns, rows, meta, provenance = null) {
  const data = rows.map((r) => Object.fromEntries(columns.map((c) => [c.key, r[c.key] ?? null])));
  const about = { ...(provenance ?? {}), columns: columns.map((c) => ({ key: c.key, label: c.label ?? c.key, unit: c.unit ?? null })) };
  return JSON.stringify({ meta: about, ...(meta ?? {}), rows: data }, null, 2);
}

/** A row of export buttons. items: [[label, () => void], …] */
export function exportButtons(what, items) {
  return el('div', { class: 'exports', role: 'group', 'aria-label': `Export ${what}` },
    items.map(([label, fn]) => el('button', { type: 'button', class: 'small', text: label, title: `Download ${what} as ${label}`, onclick: fn })));
}

/**
 * A table with CSV and JSON export. columns: [{key, label, title?, format?(v, row), cls?(v, row)}];
 * rows: objects with the raw values (exports carry them unformatted).
 */
export function dataTable({ name, caption, columns, rows, meta, id, shown = Infinity }) {
  // A very long table shows its first `shown` rows on screen; the exports carry every row.
  const cut = rows.length > shown;
  // A column marked `screen: false` (one with nothing to show, say) is in the exports only.
  const onScreen = columns.filter((c) => c.screen !== false);
  const table = el('table', { id, class: 'data', 'data-rows': rows.length },
    caption ? el('caption', { text: cut ? `${caption} (the first ${shown} of ${rows.length} rows; the CSV and JSON have all)` : caption }) : null,
    // `headUnit`: the column's unit shown in its heading too.
    el('thead', {}, el('tr', {}, onScreen.map((c) => el('th', { scope: 'col', title: c.title }, c.label ?? c.key, c.headUnit && c.unit ? el('span', { class: 'unit', text: ` (${c.unit})` }) : null)))),
    el('tbody', {}, (cut ? rows.slice(0, shown) : rows).map((r) => el('tr', {}, onScreen.map((c) => {
      const v = r[c.key];
      const text = c.format ? c.format(v, r) : typeof v === 'number' ? fmt(v) : v ?? '—';
      return el('td', { class: [typeof v === 'number' ? '' : 'text', c.cls ? c.cls(v, r) : ''].join(' ').trim() || null, text });
    })))),
  );
  const provenance = provenanceNow();
  const file = fileNames(name, provenance);
  const buttons = exportButtons(caption ?? name, [
    ['CSV', () => download(file('csv'), new Blob([toCsv(columns, rows, provenance)], { type: 'text/csv' }))],
    ['JSON', () => download(file('json'), new Blob([toJson(columns, rows, meta, provenance)], { type: 'application/json' }))],
  ]);
  // A wide table scrolls inside its block: the block is a named region in the tab order, so
  // that keyboard users can scroll it too.
  const scroll = el('div', { class: 'table-scroll', role: 'region', 'aria-label': caption ?? name, tabindex: '0' }, table);
  return el('div', { class: 'table-block', 'data-name': name }, scroll, buttons);
}

let described = 0;

/**
 * A figure's text alternative: `summary`, a sentence shown below it and referenced as its
 * description, and the numbers it plots, as a table in a closed <details>, or, when
 * `tableId` names a table the page shows already, referenced by aria-details. Returns
 * update(summary, rows), which describes a redrawn figure in place.
 */
export function describeFigure(figure, summary, { name, caption, columns, rows, tableId } = {}) {
  const id = `figure-summary-${++described}`;
  figure.setAttribute('aria-describedby', id);
  const sentence = el('p', { class: 'chart-summary', id, text: summary });
  figure.append(sentence);
  if (tableId) {
    figure.setAttribute('aria-details', tableId);
    return (text) => { sentence.textContent = text; };
  }
  // The table is built when it is opened: a live redraw or a long response would otherwise
  // build thousands of hidden cells each time.
  // Built later, the table keeps the provenance of the numbers it shows (the computation's,
  // not the state's when it is opened); `next` of an update may be a function giving the rows.
  let shown = rows;
  let prov = provenanceNow();
  const details = el('details', { class: 'chart-data' }, el('summary', { text: 'The numbers of this figure as a table' }));
  const table = () => {
    if (typeof shown === 'function') shown = shown();
    details.append(withProvenance(prov, () => dataTable({ name: `${name}-data`, caption, columns, rows: shown })));
  };
  details.addEventListener('toggle', () => { if (details.open && !details.querySelector('.table-block')) table(); });
  figure.append(details);
  return (text, next) => {
    sentence.textContent = text;
    shown = next;
    prov = provenanceNow();
    details.querySelector('.table-block')?.remove();
    if (details.open) table();
  };
}

/** An SVG element as a standalone SVG file. */
export function svgBlob(svgNode) {
  const copy = svgNode.cloneNode(true);
  copy.setAttribute('xmlns', 'http://www.w3.org/2000/svg');
  const text = `<?xml version="1.0" encoding="UTF-8"?>\n${new XMLSerializer().serializeToString(copy)}`;
  return new Blob([text], { type: 'image/svg+xml' });
}

/** Rasterise an SVG element to a PNG blob at `scale` times its size (white background). */
export async function svgToPng(svgNode, scale = 2) {
  const w = Number(svgNode.getAttribute('width')) || svgNode.viewBox.baseVal.width;
  const h = Number(svgNode.getAttribute('height')) || svgNode.viewBox.baseVal.height;
  const url = URL.createObjectURL(svgBlob(svgNode));
  try {
    const img = new Image();
    img.width = w;
    img.height = h;
    await new Promise((resolve, reject) => {
      img.onload = resolve;
      img.onerror = () => reject(new Error('the SVG could not be rasterised'));
      img.src = url;
    });
    const canvas = el('canvas', { width: Math.round(w * scale), height: Math.round(h * scale) });
    const ctx = canvas.getContext('2d');
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
    return await new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
  } finally {
    URL.revokeObjectURL(url);
  }
}

/** PNG and SVG buttons for a figure that can make its SVG; both carry the parameter line. */
export function figureExports(name, what, makeSvg) {
  const line = parameterLine();
  const file = fileNames(name);
  const make = () => withParameterLine(makeSvg(), line);
  return exportButtons(what, [
    ['PNG', async () => download(file('png'), await svgToPng(make()))],
    ['SVG', () => download(file('svg'), svgBlob(make()))],
  ]);
}
