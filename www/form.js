// Reads the form into an FtmRequest (the object api::FtmRequest deserialises). Only the
// syntax of each field is checked here (is it a number, a whole number, name=value); the
// allowed ranges are the Rust side's, which names the field in its error.

export class FormError extends Error {}

const SELECTS = ['preset', 'variant', 'trim', 'method', 'scheme', 'eval'];

function number(name, text) {
  const v = Number(text);
  if (text === '' || !Number.isFinite(v)) {
    throw new FormError(`${name}: "${text}" is not a number`);
  }
  return v;
}

function wholeNumber(name, text) {
  const v = number(name, text);
  if (!Number.isSafeInteger(v)) {
    throw new FormError(`${name}: "${text}" is not a whole number`);
  }
  return v;
}

/** "mu=0.4, th0=0.2" → {mu: 0.4, th0: 0.2}; commas, semicolons or spaces separate. */
export function parseParams(text) {
  const params = {};
  for (const item of text.split(/[,;\s]+/).filter(Boolean)) {
    const m = /^([A-Za-z_][A-Za-z0-9_]*)=(.+)$/.exec(item);
    if (!m) throw new FormError(`params: "${item}" is not of the form name=value`);
    if (Object.hasOwn(params, m[1])) throw new FormError(`params: ${m[1]} is given twice`);
    params[m[1]] = number(`params.${m[1]}`, m[2]);
  }
  return params;
}

/** The request for the form's current values; fields left at "preset" are omitted. */
export function readRequest(form) {
  const f = form.elements;
  const req = {};
  for (const name of SELECTS) {
    if (f[name].value !== '') req[name] = f[name].value;
  }
  const blades = f.blades.value.trim();
  if (blades !== '') req.blades = wholeNumber('blades', blades);
  const tol = f.tol.value.trim();
  if (tol !== '') req.tol = number('tol', tol);
  const steps = f.steps.value.trim();
  if (steps !== '') req.steps = wholeNumber('steps', steps);
  const params = parseParams(f.params.value.trim());
  if (Object.keys(params).length > 0) req.params = params;
  return req;
}
