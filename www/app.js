// Floquet Lab page: wires the form to the compute worker and the views.
import { ComputeClient } from './compute-client.js';
import { FormError, readRequest } from './form.js';
import { fillMethods, setStatus, showError, showReport } from './view.js';

const form = document.getElementById('ftm-form');
const button = document.getElementById('compute');

const client = new ComputeClient(
  ({ version, methods }) => {
    fillMethods(document.getElementById('method'), methods);
    document.getElementById('version').textContent = `floquet-lab ${version} (WebAssembly)`;
    button.disabled = false;
    setStatus('Ready.');
  },
  (error) => {
    button.disabled = true;
    setStatus('Unavailable.');
    showError(error);
  },
);

form.addEventListener('submit', async (event) => {
  event.preventDefault();
  let request;
  try {
    request = readRequest(form);
  } catch (e) {
    if (!(e instanceof FormError)) throw e;
    showError(e.message);
    return;
  }
  showError('');
  button.disabled = true;
  setStatus('Computing…');
  const t0 = performance.now();
  const answer = await client.compute(request);
  const roundTrip = (performance.now() - t0) / 1000;
  button.disabled = false;
  if (answer.ok) {
    showReport(answer.report, roundTrip);
    setStatus(`Done in ${(roundTrip * 1e3).toFixed(1)} ms.`);
  } else {
    showError(answer.error);
    setStatus('Failed.');
  }
});
