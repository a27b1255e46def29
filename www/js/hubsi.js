// An SI rotor (a report with `dimensional` and `omega`) in SI units: each nondimensional
// parameter in effect turned back with the rotor's I_b, R and the rotor speed Ω, as
// HubParams::from_dimensional converts them the other way (docs/ground_resonance.md), and
// frequencies per rev as rad/s and Hz. The state and links keep the nondimensional values.
import { fmt } from './dom.js';

/** I_b (kg·m²), R (m) and Ω (rad/s) of a report's SI rotor; null for a nondimensional one. */
export function siScales(report) {
  const d = report?.dimensional;
  if (!d || !Number.isFinite(report.omega)) return null;
  return { I: d.inertia, R: d.radius, W: report.omega };
}

/** Each parameter's SI quantity: [symbol, value from (v, scales), unit]. */
const SI = {
  e: ['hinge offset', (v, s) => v * s.R, 'm'],
  s_star: ['S_b', (v, s) => (v * s.I) / s.R, 'kg·m'],
  m_star: ['m_b', (v, s) => (v * s.I) / s.R ** 2, 'kg'],
  wz: ['K_ζ', (v, s) => v * v * s.I * s.W ** 2, 'N·m/rad'],
  p: ['K_β', (v, s) => (v * v - 1) * s.I * s.W ** 2, 'N·m/rad'],
  Mx: ['M_x', (v, s) => (v * s.I) / s.R ** 2, 'kg'],
  My: ['M_y', (v, s) => (v * s.I) / s.R ** 2, 'kg'],
  kx: ['K_x', (v, s) => (v * s.I * s.W ** 2) / s.R ** 2, 'N/m'],
  ky: ['K_y', (v, s) => (v * s.I * s.W ** 2) / s.R ** 2, 'N/m'],
  cx: ['C_x', (v, s) => (v * s.I * s.W) / s.R ** 2, 'N·s/m'],
  cy: ['C_y', (v, s) => (v * s.I * s.W) / s.R ** 2, 'N·s/m'],
  c_lag: ['C_ζ', (v, s) => v * s.I * s.W, 'N·m·s/rad'],
};

/** The SI value of parameter `name` at nondimensional `v` ("K_x = 1.2405e+6 N/m"), or null. */
export function siText(name, v, scales) {
  const q = SI[name];
  if (!q || !scales || !Number.isFinite(v)) return null;
  return `${q[0]} = ${fmt(q[1](v, scales), 6)} ${q[2]}`;
}

/** A frequency per rev in rad/s and Hz at the rotor speed ("14.3 rad/s = 2.28 Hz"), or null. */
export function siFrequency(perRev, scales) {
  if (!scales || !Number.isFinite(perRev)) return null;
  const w = perRev * scales.W;
  return `${fmt(w, 6)} rad/s = ${fmt(w / (2 * Math.PI), 5)} Hz`;
}

/** The rotor's scales in words, for a note. */
export function siNote(scales) {
  if (!scales) return '';
  return ` SI rotor: I_b = ${fmt(scales.I, 6)} kg·m², R = ${fmt(scales.R, 5)} m, Ω = ${fmt(scales.W, 6)} rad/s = ${fmt(scales.W / (2 * Math.PI), 5)} Hz (1/rev); per-rev frequencies × Ω are rad/s.`;
}
