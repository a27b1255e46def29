// Floquet Lab page: fills the form from the library's catalogue and wires it to the
// compute worker and the views.
import { ComputeClient } from './compute-client.js';
import { FormError, readRequest } from './form.js';
import { fillSelect, hideReport, setStatus, showError, showParams, showPresetNote, showReport } from './view.js';

const form = document.getElementById('ftm-form');
const computeButton = document.getElementById('compute');
const stopButton = document.getElementById('stop');
const presetSelect = document.getElementById('preset');
let presets = [];

function fillForm(cat) {
  presets = cat.presets;
  fillSelect(presetSelect, cat.presets.map((p) => ({ value: p.name, title: p.title })));
  fillSelect(document.getElementById('variant'), cat.variants.map((v) => ({ value: v })));
  fillSelect(document.getElementById('trim'), cat.trims.map((v) => ({ value: v })));
  fillSelect(document.getElementById('scheme'), cat.schemes.map((v) => ({ value: v })));
  fillSelect(document.getElementById('eval'), cat.evals.map((v) => ({ value: v })));
  fillSelect(
    document.getElementById('method'),
    cat.methods.map((m) => ({ value: m.name, label: `${m.name} (order ${m.order})`, title: `${m.family}. ${m.source}` })),
  );
  document.getElementById('tol').placeholder = `default; ${cat.tol_min} to ${cat.tol_max}`;
  document.getElementById('blades').placeholder = `preset; 1 to ${cat.blades_max}`;
  showParams(cat.params);
  showPresetNote(presets[0]);
}

presetSelect.addEventListener('change', () => {
  showPresetNote(presets.find((p) => p.name === presetSelect.value));
});

const client = new ComputeClient(
  ({ version, catalogue }) => {
    fillForm(catalogue);
    document.getElementById('version').textContent = `floquet-lab ${version} (WebAssembly)`;
    computeButton.disabled = false;
    setStatus('Ready.');
  },
  (error) => {
    computeButton.disabled = true;
    setStatus('Unavailable.');
    showError(error);
  },
);

stopButton.addEventListener('click', () => client.restart());

form.addEventListener('submit', async (event) => {
  event.preventDefault();
  let request;
  try {
    request = readRequest(form);
  } catch (e) {
    if (!(e instanceof FormError)) throw e;
    hideReport();
    showError(e.message);
    setStatus('Not computed.');
    return;
  }
  showError('');
  computeButton.disabled = true;
  stopButton.hidden = false;
  setStatus('Computing…');
  const t0 = performance.now();
  const answer = await client.compute(request);
  const roundTrip = (performance.now() - t0) / 1000;
  computeButton.disabled = false;
  stopButton.hidden = true;
  if (answer.ok) {
    showReport(answer.report, roundTrip);
    setStatus(`Done in ${(roundTrip * 1e3).toFixed(1)} ms.`);
  } else if (answer.stopped) {
    setStatus('Stopped.');
  } else {
    hideReport();
    showError(answer.error);
    setStatus('Failed.');
  }
});
