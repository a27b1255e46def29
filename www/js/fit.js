// Figures drawn for the width of their box. An SVG scaled to fit would shrink its text with
// it, so it is redrawn at the box's width instead (debounced on resize), between the widths
// its labels need and its natural size (both times SCALE with the projector setting); below
// that minimum the box scrolls sideways.
import { el } from './dom.js';
import { SCALE } from './display.js';

/** make(w) drawn for a box w px wide: with the projector setting, drawn narrower and shown
 * enlarged, so that its text and lines grow with it. */
function drawAt(make, w) {
  const node = make(Math.round(w / SCALE));
  if (SCALE !== 1 && node.tagName?.toLowerCase() === 'svg') {
    node.setAttribute('width', Math.round(Number(node.getAttribute('width')) * SCALE));
    node.setAttribute('height', Math.round(Number(node.getAttribute('height')) * SCALE));
  }
  return node;
}

const SETTLE_MS = 120;

/**
 * A scrolling box holding make(width), redrawn when the box's width changes. `width`: the
 * box width expected (a figure replacing one of the same place: the width it was fitted to),
 * drawn at first so that the first fit has nothing to redraw.
 */
export function fittedSvg(make, { min, max, label = 'Figure', width = null }) {
  // It scrolls on a narrow screen: reachable from the keyboard and named.
  const box = el('div', { class: 'figure-scroll', tabindex: '0', role: 'region', 'aria-label': label });
  // With the projector setting the widths grow by SCALE: drawn at its own size over SCALE, a
  // figure is never drawn narrower than its labels need.
  let drawn = Math.round(Math.max(min * SCALE, Math.min(max * SCALE, Number.isFinite(width) && width > 0 ? width : max * SCALE)));
  box.append(drawAt(make, drawn));
  let timer = null;
  const redraw = () => {
    timer = null;
    // A hidden view has no width: it keeps its drawing until shown.
    if (!box.isConnected || box.clientWidth === 0) return;
    const w = Math.round(Math.max(min * SCALE, Math.min(max * SCALE, box.clientWidth)));
    // The box width the drawing is for: a test waits until it is the box's own.
    box.dataset.fitFor = box.clientWidth;
    if (Math.abs(w - drawn) < 4) return;
    drawn = w;
    box.replaceChildren(drawAt(make, w));
  };
  let first = true;
  const ro = new ResizeObserver(() => {
    if (!box.isConnected) { ro.disconnect(); return; }
    // The first fit is at once, so that a figure is never seen at the wrong size.
    if (first) { first = false; redraw(); return; }
    clearTimeout(timer);
    timer = setTimeout(redraw, SETTLE_MS);
  });
  ro.observe(box);
  return box;
}
