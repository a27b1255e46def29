// Renders a report into the page. DOM is built with createElement/textContent only.

/** Numbers to 10 significant figures without trailing zeros (exponent form when tiny or huge). */
export function fmt(x) {
  if (x === null || x === undefined) return '—';
  if (typeof x !== 'number' || !Number.isFinite(x)) return String(x);
  return String(Number(x.toPrecision(10)));
}

/** A duration in seconds as milliseconds to 3 figures (browser clocks are coarse). */
function ms(seconds) {
  return `${(seconds * 1e3).toPrecision(3)} ms`;
}

function cell(tag, text, className) {
  const c = document.createElement(tag);
  c.textContent = text;
  if (className) c.className = className;
  return c;
}

function fillRows(tbody, rows) {
  tbody.replaceChildren(
    ...rows.map((cells) => {
      const tr = document.createElement('tr');
      tr.append(...cells);
      return tr;
    }),
  );
}

export function showReport(report, roundTripSeconds) {
  const exps = report.exponents ?? [];
  fillRows(
    document.querySelector('#exponents tbody'),
    exps.map((z, i) => [
      cell('td', String(i + 1)),
      cell('td', fmt(z.re), z.re > 0 ? 'unstable' : ''),
      cell('td', fmt(z.im)),
    ]),
  );
  fillRows(
    document.querySelector('#multipliers tbody'),
    (report.multipliers ?? []).map((z, i) => {
      const mod = Math.hypot(z.re, z.im);
      return [
        cell('td', String(i + 1)),
        cell('td', fmt(z.re)),
        cell('td', fmt(z.im)),
        cell('td', fmt(mod), mod > 1 ? 'unstable' : ''),
      ];
    }),
  );

  fillRows(
    document.querySelector('#modes tbody'),
    (report.modes ?? []).map((m, i) => [
      cell('td', String(i + 1)),
      cell('td', m.dof, 'text'),
      cell('td', fmt(m.damping), m.damping > 0 ? 'unstable' : ''),
      cell('td', fmt(m.per_rev)),
      cell('td', fmt(m.damping_ratio)),
    ]),
  );
  const c = report.config ?? {};
  document.getElementById('result-note').textContent =
    `${c.preset ?? 'custom'}: ${c.blades} blade${c.blades === 1 ? '' : 's'}, N = ${report.n}, ${c.variant}, trim ${c.trim}, ` +
    `${c.method}, ${c.scheme}, ${c.eval}${c.tol != null ? `, tol ${c.tol}` : ''}${c.steps != null ? `, ${c.steps} steps` : ''}.`;

  const s = report.stats ?? {};
  const items = [
    ['steps', s.steps],
    ['rejected steps', s.rejected],
    ['A(ψ) evaluations', s.a_evaluations],
    ['RHS evaluations', s.rhs_evaluations],
    ['integration time', s.seconds === undefined ? undefined : ms(s.seconds)],
    ['round trip (page)', ms(roundTripSeconds)],
    ['Liouville error', report.liouville_error],
    ['repeat error', report.repeat_error],
  ];
  const dl = document.getElementById('stats');
  dl.replaceChildren();
  for (const [k, v] of items) {
    dl.append(cell('dt', k), cell('dd', typeof v === 'string' ? v : fmt(v)));
  }

  const n = report.n ?? 0;
  const ftm = report.ftm ?? [];
  const rows = [];
  for (let i = 0; i < n; i++) {
    rows.push(ftm.slice(i * n, (i + 1) * n).map((v) => cell('td', fmt(v))));
  }
  fillRows(document.querySelector('#ftm tbody'), rows);

  document.getElementById('raw-json').textContent = JSON.stringify(report, null, 2);
  document.getElementById('results').hidden = false;
}

export function hideReport() {
  document.getElementById('results').hidden = true;
}

export function showError(text) {
  const el = document.getElementById('error');
  el.textContent = text;
  el.hidden = text === '';
}

export function setStatus(text) {
  document.getElementById('status').textContent = text;
}

/** Replace a select's options (keeping its "default" entry, value ""). */
export function fillSelect(select, items) {
  const keep = select.querySelector('option[value=""]');
  select.replaceChildren(...(keep ? [keep] : []));
  for (const { value, label, title } of items) {
    const o = document.createElement('option');
    o.value = value;
    o.textContent = label ?? value;
    if (title) o.title = title;
    select.append(o);
  }
}

/** The parameter reference table, from the library's own definitions. */
export function showParams(params) {
  fillRows(
    document.querySelector('#param-table tbody'),
    params.map((p) => [
      cell('td', p.name, 'text'),
      cell('td', p.symbol, 'text'),
      cell('td', p.unit ? `${p.meaning} [${p.unit}]` : p.meaning),
      cell('td', fmt(p.default)),
      cell('td', fmt(p.min)),
      cell('td', fmt(p.max)),
    ]),
  );
}

export function showPresetNote(preset) {
  document.getElementById('preset-note').textContent =
    preset ? `${preset.title}. ${preset.blades} blade${preset.blades === 1 ? '' : 's'}, ${preset.variant}, trim ${preset.trim}. ${preset.note}` : '';
}
