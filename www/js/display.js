// The projector setting: larger text and thicker lines for a lecture room. It is a setting of
// this browser (kept in localStorage), not of the state a link shares; the page reloads to
// apply it, so every figure is drawn once at its size.

const KEY = 'floquet-lab-projector';

/** True when the projector setting is on. */
export const PROJECTOR = (() => { try { return localStorage.getItem(KEY) === '1'; } catch { return false; } })();

/** How much larger text and lines are drawn: 1, or 1.4 with the projector setting. */
export const SCALE = PROJECTOR ? 1.4 : 1;

/** Turn the setting on or off, then reload (the link keeps the state). */
export function setProjector(on) {
  try { localStorage.setItem(KEY, on ? '1' : '0'); } catch { /* private mode: nothing kept */ }
  location.reload();
}
