// Paper: Tables 2 to 5 and Figures 1 to 4 of the paper, computed live, with the paper's
// numbers beside ours, and what is known of the paper's case (docs/model.md §6).
import { duration, el, fmt } from '../dom.js';
import { dataTable } from '../export.js';
import { lineChart } from '../charts.js';
import { stateInput, syncInput } from '../fields.js';
import { ftmTasks, modesByDof, runTasks, significantFigures, timedTasks } from '../compute.js';
import { referenceMethod } from './compare.js';
import { BLADES, TABLE2, TABLE3, TABLE4, TABLE5 } from '../paper-data.js';

const FIT_PRESET = 'paper-fitted';

function knownNote(cat) {
  const fitted = cat.presets.find((p) => p.name === FIT_PRESET);
  const nearest = cat.presets.find((p) => p.name === 'paper-nearest');
  const list = el('ul', {},
    el('li', { text: 'The paper prints neither its equations nor its parameter values. No round parameter set reproduces Table 2 to table precision: thousands of trimmed and untrimmed cases were searched.' }),
    el('li', { text: 'Known from the numbers themselves: the flap pair (damping ≈ −γ/16) points to γ ≈ 5, p ≈ 1.15; 0.389 is read as a 1.389/rev stiff in-plane lag mode (ωζ ≈ 1.4), 0.107 as a 1.107/rev flap mode; Σ Re η = −0.6234 favours an untrimmed, high-μ, fairly high-pitch state.' }),
    el('li', {}, el('strong', { text: `“${FIT_PRESET}” is a fit, not the paper’s case: ` }),
      `four parameters (θ0, λ, μ, ωζ) fitted to the four numbers of Table 2's reference row${fitted ? ` (θ0 = ${fitted.params.th0}, λ = ${fitted.params.lam}, μ = ${fitted.params.mu}, ωζ = ${fitted.params.wz})` : ''}. It is the right case for comparing accuracy in significant figures, because its exponents are the paper's; it says nothing about the paper's rotor.`),
    el('li', { text: `The nearest round case is “paper-nearest”${nearest ? ` (μ = ${nearest.params.mu}, θ0 = ${nearest.params.th0}, λ = ${nearest.params.lam}, ωζ = ${nearest.params.wz}, untrimmed)` : ''}.` }),
    el('li', { text: 'Which small terms Peters (1975) kept, and which trim the paper used, are unknown.' }),
    el('li', { text: 'Times: the paper’s are CPU seconds on an IBM 360/44 (1979); ours are this browser’s, in WebAssembly. Compare ratios and trends, not seconds.' }));
  return el('aside', { class: 'known', id: 'paper-known', 'aria-labelledby': 'known-h' }, el('h3', { id: 'known-h', text: 'What is known of the paper’s case' }), list);
}

export function mountPaper(section, ctx) {
  const { store, cat, pool } = ctx;
  const refMethod = referenceMethod(cat);
  const refTol = Math.max(cat.tol_min, 1e-13);
  const methodSel = el('select', { id: 'p-method' }, el('option', { value: '', text: 'library default' }),
    cat.methods.map((m) => el('option', { value: m.name, text: `${m.name} (order ${m.order})` })));
  methodSel.addEventListener('change', () => store.set({ pm: methodSel.value === '' ? null : methodSel.value }));
  const perr = el('small', { class: 'field-error', role: 'alert', hidden: true });
  const numInput = (key, text) => stateInput(store, key, text, { id: `p-${key}`, error: perr, attrs: { inputmode: 'decimal', size: 8 } });
  const tolIn = numInput('ptol', 'tolerance');
  const stepsIn = numInput('psteps', 'steps');
  const run = el('button', { type: 'button', id: 'paper-run', text: 'Compute the tables', onclick: () => compute() });
  const status = el('p', { class: 'status', id: 'paper-status', role: 'status' });
  const t2 = el('div', { id: 'table2' });
  const t345 = el('div', { id: 'tables345' });
  const figs = el('div', { id: 'figures', class: 'figures' });
  section.append(
    el('div', { class: 'view-head' }, el('h2', { text: 'The paper: Tables 2 to 5, Figures 1 to 4' }),
      el('div', { class: 'actions' }, el('button', { type: 'button', class: 'secondary', text: 'Copy link', onclick: () => ctx.copyLink() }))),
    knownNote(cat),
    el('div', { class: 'sweep-controls' },
      el('div', { class: 'field' }, el('label', { for: 'p-method', text: 'Method of Tables 3–5 (the paper: Hamming)' }), methodSel),
      el('div', { class: 'field' }, el('label', { for: 'p-ptol', text: 'tolerance (adaptive)' }), tolIn),
      el('div', { class: 'field' }, el('label', { for: 'p-psteps', text: 'steps (fixed-step)' }), stepsIn), perr,
      el('div', { class: 'actions' }, run)),
    el('p', { class: 'waiting', id: 'paper-calibration', text: ctx.capabilities.includes('calibrate')
      ? ''
      : 'The paper chose each tolerance for three significant figures of the damping. That calibration comes with the library’s study module (floquet_lab::study), not in this build: our rows use the tolerance or step count above, and say so.' }),
    status, t2, t345, figs);
  const render = () => {
    methodSel.value = store.state.pm ?? '';
    syncInput(tolIn, store.state.ptol);
    syncInput(stepsIn, store.state.psteps);
  };
  store.subscribe(render);
  render();
  let charts = [];

  const accuracy = (m) => (m.adaptive ? { tol: store.state.ptol } : { steps: store.state.psteps });
  const accText = (m) => (m.adaptive ? `tol ${store.state.ptol}` : `${store.state.psteps} steps`);

  async function compute() {
    if (!refMethod) { status.textContent = 'The catalogue has no adaptive method for the reference.'; return; }
    const s = store.state;
    const method = cat.methods.find((m) => m.name === s.pm) ?? cat.methods.find((m) => m.name === 'dopri5') ?? cat.methods[0];
    // Table 2: every method, N-pass and single-pass, on the fitted single-blade case.
    const t2runs = [];
    for (const m of cat.methods) {
      for (const scheme of ['n-pass', 'single-pass']) {
        t2runs.push({ m, scheme, req: { preset: FIT_PRESET, method: m.name, scheme, eval: 'sparse', ...accuracy(m) } });
      }
    }
    // Tables 3 and 4: blades × scheme × evaluation, with the chosen method.
    const t3runs = [];
    for (const blades of BLADES) {
      for (const scheme of ['n-pass', 'single-pass']) {
        for (const ev of ['full', 'sparse']) {
          t3runs.push({ blades, scheme, ev, req: { preset: FIT_PRESET, blades, method: method.name, scheme, eval: ev, ...accuracy(method) } });
        }
      }
    }
    const refReq = { preset: FIT_PRESET, method: refMethod.name, tol: refTol };
    run.disabled = true;
    status.textContent = 'Computing…';
    const tasks = [...ftmTasks([refReq]), ...timedTasks(t2runs.map((r) => r.req), 0.05), ...timedTasks(t3runs.map((r) => r.req), 0.05)];
    const { cancelled, results, elapsed } = await runTasks(pool, 'Paper tables', tasks);
    run.disabled = false;
    if (cancelled) { status.textContent = 'Cancelled.'; return; }
    if (!results[0].ok) { status.textContent = `The reference run failed: ${results[0].error}`; return; }
    const ref = results[0].value;
    const r2 = results.slice(1, 1 + t2runs.length);
    const r3 = results.slice(1 + t2runs.length);
    showTable2(ref, t2runs, r2);
    showTables345(method, t3runs, r3);
    status.textContent = `Computed in ${fmt(elapsed, 3)} s on ${pool.size} workers (times: mean of runs repeated for at least 50 ms).`;
  }

  function showTable2(ref, runs, results) {
    const rm = modesByDof(ref);
    const refLag = rm.get('lag');
    const refFlap = rm.get('flap');
    const eta = (m) => (m ? `${fmt(m.damping, 6)} ± ${fmt(m.frequency, 6)}i` : '—');
    const paperRows = TABLE2.map((p) => ({
      source: 'paper', method: p.method, lag: `${p.lag[0]} ± ${p.lag[1]}i`, flap: `${p.flap[0]} ± ${p.flap[1]}i`,
      lag_damping: p.lag[0], flap_damping: p.flap[0], rel_lag: p.rel[0], rel_flap: p.rel[1],
      digits_lag: p.digits[0], digits_flap: p.digits[1], modulus_lag: p.modulus[0], modulus_flap: p.modulus[1],
      npass: p.npass, single: p.single, setting: p.rel[0] === null ? 'reference, start step 2π/100' : 'three significant figures',
      in_library: cat.methods.some((m) => p.match.includes(m.name)) ? 'yes' : 'not yet',
    }));
    const byMethod = new Map();
    runs.forEach((r, i) => {
      const e = byMethod.get(r.m.name) ?? { m: r.m };
      e[r.scheme] = results[i];
      byMethod.set(r.m.name, e);
    });
    const modErr = (m, mr) => Math.abs(Math.hypot(m.multiplier.re, m.multiplier.im) - Math.hypot(mr.multiplier.re, mr.multiplier.im)) / Math.hypot(mr.multiplier.re, mr.multiplier.im);
    const ours = [{
      source: 'ours', method: `${refMethod.name} (reference)`, setting: `tol ${refTol}`, lag: eta(refLag), flap: eta(refFlap),
      lag_damping: refLag?.damping, flap_damping: refFlap?.damping, npass: null, single: null,
    }];
    for (const { m, 'n-pass': np, 'single-pass': sp } of byMethod.values()) {
      const rep = sp.ok ? sp.value.report : np.ok ? np.value.report : null;
      if (!rep) { ours.push({ source: 'ours', method: m.name, setting: accText(m), lag: sp.error ?? np.error }); continue; }
      const md = modesByDof(rep);
      const lag = md.get('lag');
      const flap = md.get('flap');
      const rel = (x, xr) => (x && xr ? Math.abs(x.damping - xr.damping) / Math.abs(xr.damping) : null);
      ours.push({
        source: 'ours', method: m.name, setting: accText(m), lag: eta(lag), flap: eta(flap),
        lag_damping: lag?.damping, flap_damping: flap?.damping,
        rel_lag: rel(lag, refLag), rel_flap: rel(flap, refFlap),
        digits_lag: lag ? significantFigures(refLag.damping, lag.damping) : null,
        digits_flap: flap ? significantFigures(refFlap.damping, flap.damping) : null,
        modulus_lag: lag ? modErr(lag, refLag) : null, modulus_flap: flap ? modErr(flap, refFlap) : null,
        npass: np.ok ? np.value.timing.ftm_seconds : null, single: sp.ok ? sp.value.timing.ftm_seconds : null,
      });
    }
    const num = (d) => (v) => (v === null || v === undefined ? '—' : Number.isFinite(v) ? fmt(v, d) : '∞');
    const time = (v, r) => (v === null || v === undefined ? '—' : r.source === 'paper' ? `${v} s` : duration(v));
    const cols = [
      { key: 'source' }, { key: 'method' }, { key: 'setting' }, { key: 'lag', label: 'lag η' }, { key: 'flap', label: 'flap η' },
      { key: 'rel_lag', label: '|x−x*|/|x| lag', format: num(2) }, { key: 'rel_flap', label: '|x−x*|/|x| flap', format: num(2) },
      { key: 'digits_lag', label: 'sig. fig. lag', format: num(3) }, { key: 'digits_flap', label: 'sig. fig. flap', format: num(3) },
      { key: 'modulus_lag', label: 'modulus err. lag', format: num(2) }, { key: 'modulus_flap', label: 'modulus err. flap', format: num(2) },
      { key: 'npass', label: 'time N-pass', format: time }, { key: 'single', label: 'time single-pass', format: time },
      { key: 'in_library', label: 'in our library' },
    ];
    const dRef = refLag && refFlap
      ? `Our reference against the paper's Bulirsch-Stoer row: lag damping ${fmt(refLag.damping, 7)} vs −0.003531, frequency ${fmt(refLag.frequency, 7)} vs 0.389068; flap ${fmt(refFlap.damping, 7)} vs −0.308186, ${fmt(refFlap.frequency, 7)} vs 0.107021 (the fit was made to these).`
      : '';
    t2.replaceChildren(
      el('h3', { text: `Table 2: methods on the single-blade model (our case: ${FIT_PRESET}, a fit — see above)` }),
      el('p', { class: 'note', text: `${dRef} Relative errors and significant figures (eq. 14) are of the damping, against our reference ${refMethod.name} at tol ${refTol}. Modulus error: here | |Λ*| − |Λ| | / |Λ| (the paper does not define its own). Our methods come from the library's catalogue; the paper's methods that it does not have yet are marked.` }),
      dataTable({ name: 'table2', caption: 'Table 2 (paper rows, then ours)', id: 'table2-data', columns: cols, rows: [...paperRows, ...ours] }));
  }

  function showTables345(method, runs, results) {
    const get = (blades, scheme, ev) => {
      const i = runs.findIndex((r) => r.blades === blades && r.scheme === scheme && r.ev === ev);
      return results[i];
    };
    const t3 = [];
    const t4 = [];
    for (const blades of BLADES) {
      const v = (scheme, ev) => { const r = get(blades, scheme, ev); return r.ok ? r.value : null; };
      const sec = (x) => x?.timing.ftm_seconds ?? null;
      const tau = (x) => (x ? x.timing.ftm_seconds / x.report.stats.rhs_evaluations : null);
      const npf = v('n-pass', 'full');
      const nps = v('n-pass', 'sparse');
      const spf = v('single-pass', 'full');
      const sps = v('single-pass', 'sparse');
      const paper3 = TABLE3.find((r) => r.blades === blades);
      const paper4 = TABLE4.find((r) => r.blades === blades);
      t3.push({ blades, N: 4 * blades, npFull: sec(npf), npSparse: sec(nps), spFull: sec(spf), spSparse: sec(sps),
        rFull: sec(spf) / sec(npf), rSparse: sec(sps) / sec(nps), steps: spf?.report.stats.steps ?? null,
        paper_npFull: paper3.npFull, paper_npSparse: paper3.npSparse, paper_spFull: paper3.spFull, paper_spSparse: paper3.spSparse, paper_rFull: paper3.rFull, paper_rSparse: paper3.rSparse });
      t4.push({ blades, npFull: tau(npf), npSparse: tau(nps), spFull: tau(spf), spSparse: tau(sps),
        paper_npFull: paper4.npFull, paper_npSparse: paper4.npSparse, paper_spFull: paper4.spFull, paper_spSparse: paper4.spSparse });
    }
    const d = (v) => (v === null || v === undefined ? '—' : duration(v));
    const p = (v) => (v === null || v === undefined ? '*' : String(v));
    const r = (v) => (Number.isFinite(v) ? fmt(v, 3) : '—');
    const c3 = [
      { key: 'blades' }, { key: 'N' },
      { key: 'npFull', label: 'N-pass full', format: d }, { key: 'npSparse', label: 'N-pass sparse', format: d },
      { key: 'spFull', label: 'single full', format: d }, { key: 'spSparse', label: 'single sparse', format: d },
      { key: 'rFull', label: 'single/N full', format: r }, { key: 'rSparse', label: 'single/N sparse', format: r },
      { key: 'paper_npFull', label: 'paper N full (s)', format: p }, { key: 'paper_npSparse', label: 'paper N sparse', format: p },
      { key: 'paper_spFull', label: 'paper single full', format: p }, { key: 'paper_spSparse', label: 'paper single sparse', format: p },
      { key: 'paper_rFull', label: 'paper ratio full', format: p }, { key: 'paper_rSparse', label: 'paper ratio sparse', format: p },
    ];
    const c4 = [
      { key: 'blades' },
      { key: 'npFull', label: 'N-pass full', format: d }, { key: 'npSparse', label: 'N-pass sparse', format: d },
      { key: 'spFull', label: 'single full', format: d }, { key: 'spSparse', label: 'single sparse', format: d },
      { key: 'paper_npFull', label: 'paper N full (s)', format: p }, { key: 'paper_npSparse', label: 'paper N sparse', format: p },
      { key: 'paper_spFull', label: 'paper single full', format: p }, { key: 'paper_spSparse', label: 'paper single sparse', format: p },
    ];
    const c5 = [
      { key: 'blades' }, { key: 'npFull', label: 'paper N-pass full (s)', format: p }, { key: 'npSparse', label: 'N-pass sparse', format: p },
      { key: 'spFull', label: 'single full', format: p }, { key: 'spSparse', label: 'single sparse', format: p },
      { key: 'rFull', label: 'ratio full', format: p }, { key: 'rSparse', label: 'ratio sparse', format: p },
    ];
    const how = `${method.name}, ${accText(method)}, on ${FIT_PRESET} with 1, 3, 4, 5 blades`;
    t345.replaceChildren(
      el('h3', { text: `Table 3: FTM time, N-pass against single-pass, full against sparse (ours: ${how}; the paper: Hamming)` }),
      dataTable({ name: 'table3', caption: 'Table 3', id: 'table3-data', columns: c3, rows: t3 }),
      el('h3', { text: 'Table 4: time of one function evaluation' }),
      el('p', { class: 'note', text: 'Ours: FTM integration time ÷ RHS evaluations, so it includes the integrator’s own work per evaluation. The paper’s 0.128 for one blade, N-pass full, is as printed (ten times its sparse value; probably 0.0128).' }),
      dataTable({ name: 'table4', caption: 'Table 4', id: 'table4-data', columns: c4, rows: t4 }),
      el('h3', { text: 'Table 5: time from the analysis, eqs. (12) and (13)' }),
      el('p', { class: 'waiting', id: 'table5-waiting', text: 'Our Table 5 needs the timing model of eqs. (12)–(13) (σ steps, τ per evaluation, the times a and μ of one addition and one multiplication), which comes with the library’s study module (floquet_lab::study), not in this build. The paper’s values:' }),
      dataTable({ name: 'table5-paper', caption: 'Table 5 (the paper’s)', id: 'table5-data', columns: c5, rows: TABLE5 }),
    );
    for (const c of charts) c.destroy();
    figs.replaceChildren(el('h3', { text: 'Figures 1 to 4 (ours computed; the analysis curves of ours wait for the timing model)' }));
    const xs = BLADES;
    const col = (rows, k) => rows.map((x) => (Number.isFinite(x[k]) && x[k] > 0 ? x[k] : null));
    const fig = (n, sparse) => {
      const f = sparse ? 'Sparse' : 'Full';
      return lineChart(figs, {
        name: `figure${n}`, title: `Fig. ${n}: CPU time for the FTM (sparseness ${sparse ? '' : 'not '}exploited)`,
        x: { label: 'blades', ticks: BLADES }, y: { label: 'time (s)', log: true }, height: 300,
        series: [{ label: 'paper N-pass (computer)' }, { label: 'paper single-pass (computer)' }, { label: 'paper N-pass (analysis)' }, { label: 'paper single-pass (analysis)' }, { label: 'ours N-pass' }, { label: 'ours single-pass' }],
        data: [xs, col(TABLE3, `np${f}`), col(TABLE3, `sp${f}`), col(TABLE5, `np${f}`), col(TABLE5, `sp${f}`), col(t3, `np${f}`), col(t3, `sp${f}`)],
      });
    };
    const ratio = (n, sparse) => {
      const f = sparse ? 'Sparse' : 'Full';
      return lineChart(figs, {
        name: `figure${n}`, title: `Fig. ${n}: ratio of times single-pass / N-pass (sparseness ${sparse ? '' : 'not '}exploited)`,
        x: { label: 'blades', ticks: BLADES }, y: { label: 'single-pass / N-pass' }, height: 260,
        series: [{ label: 'paper (computer)' }, { label: 'paper (analysis)' }, { label: 'ours' }],
        data: [xs, col(TABLE3, `r${f}`), col(TABLE5, `r${f}`), col(t3, `r${f}`)],
      });
    };
    charts = [fig(1, false), ratio(2, false), fig(3, true), ratio(4, true)];
  }

  let autoRan = false;
  return { activate(opts = {}) { if (opts.run || (opts.fromLink && !autoRan)) { autoRan = true; compute(); } } };
}
