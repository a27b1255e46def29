// Form inputs bound to state fields: the text is checked by the URL codec's own rules
// (state.parseField), so the form and the link accept exactly the same values; a refused
// value is named with its field and range and leaves the state alone.
import { el } from './dom.js';
import { FieldError, parseField } from './state.js';

/**
 * A text input for state field `key`. `error` is the element that shows its message;
 * `empty` (when given) is the value an empty input stands for.
 */
export function stateInput(store, key, label, { id, error, empty, attrs = {} } = {}) {
  const input = el('input', { id: id ?? `f-${key}`, type: 'text', autocomplete: 'off', spellcheck: 'false', ...attrs });
  input.addEventListener('change', () => {
    const text = decimalPoint(input.value.trim(), store.byKey.get(key).kind);
    try {
      const value = text === '' && empty !== undefined ? empty : parseField(store.byKey.get(key), text, store.state);
      showError(input, error, '');
      store.set({ [key]: value });
    } catch (e) {
      if (!(e instanceof FieldError)) throw e;
      showError(input, error, `${label}: ${e.message}`);
    }
  });
  return input;
}

export function showError(input, error, text) {
  error.textContent = text;
  error.hidden = text === '';
  input.setAttribute('aria-invalid', text === '' ? 'false' : 'true');
  input.dataset.refusal = text;
}

/**
 * A decimal comma ("0,3") read as the decimal point it stands for, in a real-valued field;
 * whole-number fields and thousands groups ("1,000") are left to be refused as not numbers.
 */
export function decimalPoint(text, kind = 'num') {
  if (kind !== 'num' || /^[+-]?\d{1,3}(,\d{3})+$/.test(text)) return text;
  return /^[+-]?\d*,\d+([eE][+-]?\d+)?$/.test(text) ? text.replace(',', '.') : text;
}

/** Show `text` as the message of an input in a `.field` with its own `.field-error`. */
export function fieldError(input, text) {
  const error = input.closest('.field')?.querySelector('.field-error');
  if (error) showError(input, error, text);
  else { input.setAttribute('aria-invalid', text === '' ? 'false' : 'true'); input.dataset.refusal = text; }
}

/** Forget every refused entry below `root` (a link applied replaces what was typed). */
export function clearRefusals(root) {
  for (const i of root.querySelectorAll('[aria-invalid="true"]')) fieldError(i, '');
}

/**
 * Refuse a run while fields in `containers` hold refused entries (the state keeps their last
 * valid values, so running would show numbers for values nobody typed): one notice names
 * every such field with its reason. True when refused.
 */
export function refuseRun(notice, containers, what) {
  // A disabled field is not used by the run (a tolerance while fixed steps are chosen).
  const bad = [containers].flat().flatMap((c) => [...c.querySelectorAll('[aria-invalid="true"]:not(:disabled)')]).map((i) => i.dataset.refusal || i.id);
  if (bad.length === 0) return false;
  notice(`${what}: ${bad.length === 1 ? 'a field holds a refused value' : `${bad.length} fields hold refused values`}: ${bad.join('; ')}. Correct ${bad.length === 1 ? 'it' : 'them'} first.`);
  return true;
}

/** Show a state value in an input, unless the input holds a refused value being corrected. */
export function syncInput(input, value) {
  if (input.getAttribute('aria-invalid') !== 'true') input.value = value === null || value === undefined ? '' : String(value);
}
