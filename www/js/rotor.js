// The rotor, animated: the blades of a computed time response (src/analysis/response.rs) seen from
// above and from the side, flapping and lagging as the response plays. Every frame is drawn
// from the response's samples (linear between them): nothing is computed per frame.
import { el, fmt } from './dom.js';
import { COLORS } from './charts.js';
import { SCALE } from './display.js';

const SPEEDS = [0.1, 0.25, 0.5, 1, 2];
const MIN_WIDTH = 300;

/** β and ζ of each blade at revolution t (linear between samples); flap-only blades have ζ = 0. */
export function stateAt(r, t) {
  const revs = r.revolutions;
  const last = revs.length - 1;
  const x = Math.min(Math.max(t, revs[0]), revs[last]);
  let k = Math.min(last - 1, Math.max(0, Math.floor(((x - revs[0]) / (revs[last] - revs[0] || 1)) * last)));
  while (k > 0 && revs[k] > x) k--;
  while (k < last - 1 && revs[k + 1] < x) k++;
  const f = last === 0 ? 0 : (x - revs[k]) / (revs[k + 1] - revs[k] || 1);
  const bs = r.blade_states / r.blades;
  const value = (i) => r.states[k * r.n + i] * (1 - f) + r.states[Math.min(last, k + 1) * r.n + i] * f;
  return Array.from({ length: r.blades }, (_, b) => ({ beta: value(b * bs), zeta: bs === 4 ? value(b * bs + 1) : 0 }));
}

/** The largest factor the amplitude is held by (beyond it a decayed response is rounding). */
const HOLD_MAX = 1e6;

/** With the amplitude held, the displacements at revolution t are divided by the envelope
 * e^(2π Re η t) of the response's mode (relative to t = 0), so that they keep their size. */
export function heldFactor(r, t, hold) {
  return hold ? Math.min(HOLD_MAX, Math.exp(-2 * Math.PI * r.envelope.damping * t)) : 1;
}

/** The exaggeration that makes the largest displacement of the response (as drawn) about 20°. */
export function autoExaggeration(r, hold = true) {
  const bs = r.blade_states / r.blades;
  let big = 0;
  for (let i = 0; i < r.states.length; i++) {
    if (i % r.n < r.blade_states && (i % r.n) % bs < bs / 2) big = Math.max(big, Math.abs(r.states[i]) * heldFactor(r, r.revolutions[Math.floor(i / r.n)], hold));
  }
  const ex = big > 0 ? (20 * Math.PI) / 180 / big : 1;
  return Math.max(1, Math.min(1000, Number(ex.toPrecision(1))));
}

/** One frame: top view (left or above) and side view, at revolution t. */
function draw(ctx, w, h, r, t, { ex: shown, fixed, hold }) {
  const blades = stateAt(r, t);
  const ex = shown * heldFactor(r, t, hold);
  const side = w >= 2 * MIN_WIDTH;
  const top = { cx: side ? w / 4 : w / 2, cy: side ? h / 2 : h * 0.36, R: Math.min(side ? w / 4 : w / 2, side ? h / 2 : h * 0.36) * 0.82 };
  const view2 = side ? { x0: w / 2 + 16, x1: w - 16, y: h / 2 } : { x0: 16, x1: w - 16, y: h * 0.84 };
  ctx.clearRect(0, 0, w, h);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
  ctx.font = `${13 * SCALE}px system-ui, sans-serif`;
  ctx.fillStyle = '#5a6b78';
  ctx.fillText(`top view (${fixed ? 'fixed frame, rotating anticlockwise' : 'hub frame, rotating with the rotor'})`, 8, 16 * SCALE);
  ctx.fillText('side view', side ? w / 2 + 16 : 8, side ? 16 * SCALE : h * 0.7);
  // The undisturbed tip circle, and the azimuth of the rotation.
  ctx.strokeStyle = '#cfd8df';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.arc(top.cx, top.cy, top.R, 0, 2 * Math.PI);
  ctx.stroke();
  const psi = fixed ? 2 * Math.PI * t : 0;
  const Rs = (view2.x1 - view2.x0) / 2;
  const cxs = (view2.x0 + view2.x1) / 2;
  ctx.strokeStyle = '#8a98a3';
  ctx.beginPath();
  ctx.moveTo(view2.x0, view2.y);
  ctx.lineTo(view2.x1, view2.y);
  ctx.stroke();
  blades.forEach(({ beta, zeta }, b) => {
    // Blade b at azimuth ψ + 2πb/n, lagging back (against the rotation) by ζ, flapping up by β.
    const az = psi + (2 * Math.PI * b) / r.blades - ex * zeta;
    const fl = ex * beta;
    const color = COLORS[b % COLORS.length];
    ctx.strokeStyle = color;
    ctx.lineWidth = 5 * SCALE;
    ctx.lineCap = 'round';
    ctx.beginPath();
    ctx.moveTo(top.cx, top.cy);
    ctx.lineTo(top.cx + top.R * Math.cos(fl) * Math.cos(az), top.cy - top.R * Math.cos(fl) * Math.sin(az));
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(cxs, view2.y);
    ctx.lineTo(cxs + Rs * Math.cos(fl) * Math.cos(az), view2.y - Rs * Math.sin(fl));
    ctx.stroke();
    ctx.fillStyle = color;
    ctx.fillText(String(b + 1), top.cx + (top.R + 10) * Math.cos(az) - 4, top.cy - (top.R + 10) * Math.sin(az) + 5);
  });
  ctx.fillStyle = '#14212b';
  ctx.beginPath();
  ctx.arc(top.cx, top.cy, 6 * SCALE, 0, 2 * Math.PI);
  ctx.fill();
  ctx.fillStyle = '#14212b';
  ctx.fillText(`revolution ${fmt(t, 3)} of ${r.revs}; displacements ×${fmt(shown, 3)}${hold ? `, held: ×${fmt(ex / shown, 3)} (over the envelope)` : ''}`, 8, h - 8);
  // The largest angle drawn, in degrees, for the tests.
  return (Math.max(...blades.map(({ beta, zeta }) => Math.max(Math.abs(beta), Math.abs(zeta)))) * ex * 180) / Math.PI;
}

function control(label, input) {
  return el('label', { class: 'check rotor-control' }, `${label} `, input);
}

const label = (r) => `The ${r.blades} blades of the rotor seen from above and from the side, moving as the response above (its numbers are the response's table)`;

/** The controls above the canvas, and the box the canvas fills; returns the elements. */
function rotorSkeleton(container, r, state) {
  const canvas = el('canvas', { class: 'rotor-canvas', role: 'img', 'aria-label': label(r) });
  const play = el('button', { type: 'button', id: 'rotor-play', text: 'Play' });
  const scrub = el('input', { type: 'range', id: 'rotor-scrub', min: 0, max: r.revs, step: 1 / r.samples_per_rev, value: 0, 'aria-label': 'Revolution' });
  const speed = el('select', { id: 'rotor-speed' }, SPEEDS.map((v) => el('option', { value: v, text: `${v} rev/s`, selected: v === state.speed })));
  const ex = el('input', { type: 'number', id: 'rotor-ex', min: 1, max: 1000, step: 'any', value: state.ex, size: 5, inputmode: 'decimal' });
  const fixed = el('input', { type: 'checkbox', id: 'rotor-fixed' });
  const hold = el('input', { type: 'checkbox', id: 'rotor-hold', checked: state.hold, title: 'displacements divided by the envelope e^(2π Re η t), so that a decaying or growing mode keeps its size' });
  const box = el('div', { class: 'rotor-box' }, canvas);
  container.append(el('div', { class: 'rotor-controls' }, play, control('revolution', scrub), control('speed', speed),
    control('exaggeration ×', ex), control('fixed frame (the rotor turns)', fixed),
    control('hold the amplitude (÷ envelope)', hold)), box);
  return { canvas, play, scrub, speed, ex, fixed, hold, box };
}

/**
 * The canvas's frames at the box's width: `frame` draws now (the user's own moves); `redraw`
 * (a new response or a new width) draws at once on screen (within 200 px of it), else when
 * the box comes back on screen or before printing (`stale`). Returns {frame, redraw, stop}.
 */
function rotorPainter(canvas, box, state) {
  // The box's width as the ResizeObserver last saw it: a frame never forces a layout.
  let boxWidth = 0;
  // On screen (IntersectionObserver below), and a frame owed to the box when it comes back.
  let onScreen = true;
  let stale = false;
  const frame = () => {
    const w = Math.max(MIN_WIDTH, boxWidth || 640);
    const h = Math.round((w >= 2 * MIN_WIDTH ? w / 2 : w * 1.25) * 0.9);
    const dpr = devicePixelRatio || 1;
    if (canvas.width !== Math.round(w * dpr)) { canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr); canvas.style.width = `${w}px`; canvas.style.height = `${h}px`; }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    canvas.dataset.deflection = draw(ctx, w, h, state.r, state.t, state).toFixed(2);
    stale = false;
    state.frames += 1;
    canvas.dataset.frames = state.frames;
    canvas.dataset.t = state.t;
  };
  const owed = () => { removeEventListener('beforeprint', owed); if (stale) frame(); };
  const redraw = () => { if (onScreen) frame(); else { stale = true; addEventListener('beforeprint', owed); } };
  const io = new IntersectionObserver((entries) => {
    onScreen = entries[entries.length - 1].isIntersecting;
    if (onScreen) owed();
  }, { rootMargin: '200px 0px' });
  io.observe(box);
  // The first frame is drawn when the box is first laid out (before it is painted).
  const ro = new ResizeObserver((entries) => {
    boxWidth = entries[entries.length - 1].contentRect.width;
    if (boxWidth > 0) redraw();
  });
  ro.observe(box);
  return { frame, redraw, stop: () => { ro.disconnect(); io.disconnect(); removeEventListener('beforeprint', owed); } };
}

/** Play and Pause: the revolution advances in real time at the chosen speed, up to the end. */
function wirePlay({ play, scrub }, state, frame) {
  const tick = (now) => {
    if (!state.playing) return;
    if (state.last !== null) state.t += ((now - state.last) / 1000) * state.speed;
    state.last = now;
    if (state.t >= state.r.revs) { state.t = state.r.revs; state.playing = false; play.textContent = 'Play'; }
    scrub.value = state.t;
    frame();
    if (state.playing) state.raf = requestAnimationFrame(tick);
  };
  play.addEventListener('click', () => {
    state.playing = !state.playing;
    play.textContent = state.playing ? 'Pause' : 'Play';
    if (state.playing) { if (state.t >= state.r.revs) state.t = 0; state.last = null; state.raf = requestAnimationFrame(tick); }
  });
}

/** The revolution, speed, exaggeration and frame controls, each applied at once. */
function wireControls({ scrub, speed, ex, fixed, hold }, state, frame) {
  scrub.addEventListener('input', () => { state.t = Number(scrub.value); frame(); });
  speed.addEventListener('change', () => { state.speed = Number(speed.value); });
  ex.addEventListener('change', () => {
    const v = Number(ex.value);
    // Out of range or not a number: the field is reset to the value in use, and says why.
    if (!(v >= 1 && v <= 1000)) { ex.value = state.ex; ex.setCustomValidity('exaggeration: a number from 1 to 1000'); ex.reportValidity(); return; }
    ex.setCustomValidity('');
    state.ex = v;
    frame();
  });
  fixed.addEventListener('change', () => { state.fixed = fixed.checked; frame(); });
  // The exaggeration follows when it was the automatic one.
  hold.addEventListener('change', () => {
    if (state.ex === autoExaggeration(state.r, state.hold)) { state.ex = autoExaggeration(state.r, hold.checked); ex.value = state.ex; }
    state.hold = hold.checked;
    frame();
  });
}

/**
 * The animation of response `r` in `container`: play/pause, speed, exaggeration, scrub by
 * revolution, hub frame rotating or fixed. Returns {destroy, update(r)}. The canvas counts its frames
 * (`data-frames`) for the tests.
 */
export function mountRotor(container, r) {
  // state.r is the response shown: update replaces it.
  const state = { r, t: 0, playing: false, speed: 0.5, ex: autoExaggeration(r, true), fixed: false, hold: true, raf: 0, last: null, frames: 0 };
  const ui = rotorSkeleton(container, r, state);
  const painter = rotorPainter(ui.canvas, ui.box, state);
  wirePlay(ui, state, painter.frame);
  wireControls(ui, state, painter.frame);
  return {
    destroy: () => { state.playing = false; cancelAnimationFrame(state.raf); painter.stop(); },
    /** Another response of the same rotor (a live redraw): played from the same revolution. */
    update(next) {
      const auto = state.ex === autoExaggeration(state.r, state.hold);
      state.r = next;
      if (auto) { state.ex = autoExaggeration(next, state.hold); ui.ex.value = state.ex; }
      ui.scrub.max = next.revs;
      ui.scrub.step = 1 / next.samples_per_rev;
      state.t = Math.min(state.t, next.revs);
      ui.scrub.value = state.t;
      ui.canvas.setAttribute('aria-label', label(next));
      painter.redraw();
    },
  };
}
