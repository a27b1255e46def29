// Learn: short explanations with equations (static MathML in index.html's template) and
// guided examples that set a preset (and a sweep) and compute it.
import { el } from '../dom.js';
import { openCase } from './start.js';

/** Each example: the state it sets (every other field at its default) and the view. */
const EXAMPLES = [
  { id: 'hover', title: 'A stable rotor in hover', text: 'The hover preset: lag and flap modes, both damped; the multipliers inside the unit circle.',
    state: { preset: 'hover' }, view: 'result' },
  { id: 'table2', title: 'Table 2’s case (a fit)', text: 'paper-fitted: four parameters fitted to the paper’s reference exponents. Compare Re η with −0.003531 and −0.308186.',
    state: { preset: 'paper-fitted' }, view: 'result' },
  { id: 'lag-boundary', title: 'Where the lag mode loses stability', text: 'Hover, stiff in-plane lag: sweep the collective θ0 from 0 to 0.6 rad and find where the lag damping crosses zero.',
    state: { preset: 'hover', s1: 'th0', s1a: 0, s1b: 0.6, s1n: 25 }, view: 'sweep', run: true },
  { id: 'locking', title: 'Frequency locking in forward flight', text: 'paper-nearest (μ = 0.4): sweep θ0 from 0.45 to 0.7. Near 0.56 the lag frequency locks at 1.5/rev (Im η = ½) and its damping splits into two branches (shaded).',
    state: { preset: 'paper-nearest', s1: 'th0', s1a: 0.45, s1b: 0.7, s1n: 26, sv: 'line' }, view: 'sweep', run: true },
  { id: 'blades', title: 'Five blades, sparse', text: 'paper-5-blade: N = 20, the single-blade exponents repeated five times (see the repeat check), A(ψ) 50 nonzeros of 400.',
    state: { preset: 'paper-5-blade', eval: 'sparse' }, view: 'result' },
  { id: 'calibrate', title: 'Three significant figures, as the paper asked', text: 'Hamming’s method on paper-fitted, its tolerance calibrated to the largest that gives 3 figures on every damping value; compare the exponents with Table 2.',
    state: { preset: 'paper-fitted', method: 'hamming', acc: 'digits', digits: 3 }, view: 'result', needs: 'calibrate' },
  { id: 'passes', title: 'N-pass against single-pass', text: 'The Paper view times both schemes, full and sparse, for 1 to 5 blades, beside the paper’s Tables 3 and 4.',
    state: { preset: 'paper-fitted' }, view: 'paper', run: true },
];

export function mountLearn(section, ctx) {
  const { cat } = ctx;
  const content = document.getElementById('learn-content').content.cloneNode(true);
  section.append(el('div', { class: 'view-head' }, el('h2', { text: 'Learn' })), content);
  // Display equations scroll sideways on a phone: reachable from the keyboard.
  for (const m of section.querySelectorAll('math[display=block]')) m.setAttribute('tabindex', '0');
  const box = section.querySelector('#examples');
  const presets = new Set(cat.presets.map((p) => p.name));
  for (const ex of EXAMPLES) {
    if (!presets.has(ex.state.preset)) continue;
    if (ex.state.method && !cat.methods.some((m) => m.name === ex.state.method)) continue;
    if (ex.needs && !ctx.capabilities.includes(ex.needs)) continue;
    const button = el('button', { type: 'button', class: 'example', id: `example-${ex.id}`, onclick: () => openCase(ctx, ex) },
      el('strong', { text: ex.title }), el('span', { text: ex.text }));
    box.append(button);
  }
  return { activate() {} };
}
