// The rotor on a moving hub (docs/ground_resonance.md) as the page states it: its parameters
// with their units and ranges, the state fields of the Ground resonance view, and the
// request (api::hub::HubRequest) a state sends. The library checks the values (its message
// names the field); the link only keeps them finite, so a value the library refuses is shown
// with the library's own words, not a second set of rules.

/** The hub's parameters in the order of the docs' table: [name, label, unit, allowed]. */
export const HUB_PARAMS = [
  ['n', 'blades', '–', '2–8'],
  ['e', 'hinge offset e/R', '–', '0–0.15'],
  ['s_star', 'S* = S_b R / I_b', '–', '1–2'],
  ['m_star', 'm* = m_b R² / I_b', '–', '2–4'],
  ['wz', 'lag spring, K_ζ/(I_bΩ²) = wz²', '/rev', '0–1.5'],
  ['p', 'flap spring, K_β/(I_bΩ²) = p² − 1', '/rev', '1–1.3'],
  ['Mx', 'body mass x, M_x R²/I_b (blades excluded)', '–', '1–10⁴'],
  ['My', 'body mass y, M_y R²/I_b (blades excluded)', '–', '1–10⁴'],
  ['kx', 'support stiffness x, K_x R²/(I_bΩ²)', '–', '≥ 0'],
  ['ky', 'support stiffness y, K_y R²/(I_bΩ²)', '–', '≥ 0'],
  ['cx', 'support damping x, C_x R²/(I_bΩ)', '–', '≥ 0'],
  ['cy', 'support damping y, C_y R²/(I_bΩ)', '–', '≥ 0'],
  ['gamma', 'Lock number γ (with aero)', '–', 'the rigid blade’s range'],
  ['th0', 'collective θ0 (with aero)', 'rad', 'the rigid blade’s range'],
  ['lam', 'inflow ratio λ (with aero)', '–', 'the rigid blade’s range'],
  ['cd0', 'profile drag c_d0 (with aero)', '–', 'the rigid blade’s range'],
  ['a', 'lift slope a (with aero)', '/rad', 'the rigid blade’s range'],
  ['kd', 'profile-drag normal force switch (with aero)', '–', 'the rigid blade’s range'],
];
/** The body's roll and pitch (docs/air_resonance.md), shown where the body rolls or pitches. */
export const BODY_PARAMS = [
  ['h', 'hub height above the centre of gravity or gimbal, over R', '–', '−0.5–0.5'],
  ['Ix', 'body roll inertia over I_b (blades excluded)', '–', '1–10⁷'],
  ['Iy', 'body pitch inertia over I_b (blades excluded)', '–', '1–10⁷'],
  ['kphi', 'roll spring K_φ/(I_bΩ²)', '–', '≥ 0'],
  ['kth', 'pitch spring K_θ/(I_bΩ²)', '–', '≥ 0'],
  ['cphi', 'roll damper C_φ/(I_bΩ)', '–', '≥ 0'],
  ['cth', 'pitch damper C_θ/(I_bΩ)', '–', '≥ 0'],
  ['sigma', 'solidity σ (with inflow)', '–', '0.005–0.3'],
  ['m0', 'apparent mass of the uniform inflow (with inflow)', '–', '0.01–10'],
];
/** The translation's parameters, shown where the body translates. */
export const TRANS_PARAMS = ['Mx', 'My', 'kx', 'ky', 'cx', 'cy'];
/** The on/off switches: the blade's and the body's. */
export const HUB_SWITCHES = ['flap', 'aero', 'trans', 'roll', 'pitch', 'inflow'];
/** The real-valued ones (n is a whole number, the switches on/off, c_lag a list). */
export const HUB_NUMBERS = [...HUB_PARAMS, ...BODY_PARAMS].map(([name]) => name).filter((n) => n !== 'n');
export const HUB_SCHEMES = ['single-pass', 'n-pass', 'cyclic', 'cyclic-n-pass'];
/** What the link keeps of a number: finite and of a sane size; the library checks the rest. */
const WIDE = { min: -1e12, max: 1e12 };

/** Defaults of the view's own plots: the Coleman diagram's points and the map's grid. */
export const COLEMAN_POINTS = 61;
export const MAP_SIDE = 20;

/**
 * The view's state fields (state.js adds them to the schema). All added after v=1 links
 * existed: each defaults to null or its default, so an older link opens as it did.
 */
export function hubFields(cat) {
  const presets = (cat.hub_presets ?? []).map((p) => p.name);
  const num = (key, fallback = () => null, range = WIDE) => ({ key, kind: 'num', ...range, fallback });
  return [
    { key: 'hp', kind: 'enum', values: presets, fallback: () => presets[0] ?? null },
    { key: 'h.n', kind: 'int', min: 2, max: 8, fallback: () => null },
    ...HUB_SWITCHES.map((name) => ({ key: `h.${name}`, kind: 'enum', values: ['true', 'false'], fallback: () => null })),
    // One value (every blade) or one per blade; empty: the preset's.
    { key: 'h.c_lag', kind: 'nums', max: 8, fallback: () => [] },
    ...HUB_NUMBERS.map((name) => num(`h.${name}`)),
    num('ho', () => null, { min: 0, max: 1e6 }),
    { key: 'hme', kind: 'enum', values: cat.methods.map((m) => m.name), fallback: () => null },
    { key: 'hsc', kind: 'enum', values: HUB_SCHEMES, fallback: () => null },
    { key: 'ha', kind: 'enum', values: ['default', 'tol', 'steps'], fallback: () => 'default' },
    num('ht', () => 1e-10, { min: cat.tol_min, max: cat.tol_max }),
    { key: 'hk', kind: 'int', min: 1, max: cat.steps_max, fallback: () => 400 },
    // The Coleman diagram's range (null: the preset's usual one) and points.
    num('hcf'), num('hct'),
    { key: 'hcn', kind: 'int', min: 3, max: 201, fallback: () => COLEMAN_POINTS },
    // The damper map: c_lag and cx = cy ranges (null: the usual ones), points a side, drawn.
    num('hlf'), num('hlt'), num('hbf'), num('hbt'),
    { key: 'hgn', kind: 'int', min: 2, max: 41, fallback: () => MAP_SIDE },
    { key: 'hmap', kind: 'enum', values: ['off', 'on'], fallback: () => 'off' },
  ];
}

/** The hub preset entry of a state (null before the library listed any). */
export function hubPresetOf(s, cat) {
  return (cat.hub_presets ?? []).find((p) => p.name === s.hp) ?? null;
}

/** The parameters a state sets away from its preset, as the request's `params`. */
export function hubOverrides(s) {
  const params = {};
  if (s['h.n'] !== null) params.n = s['h.n'];
  for (const k of HUB_SWITCHES) if (s[`h.${k}`] !== null) params[k] = s[`h.${k}`] === 'true';
  const c = s['h.c_lag'];
  if (c.length > 0) params.c_lag = c.length === 1 ? c[0] : c.slice();
  for (const name of HUB_NUMBERS) if (s[`h.${name}`] !== null) params[name] = s[`h.${name}`];
  return params;
}

/** The request (api::hub::HubRequest) of a state. */
export function hubRequest(s) {
  const req = { preset: s.hp ?? undefined };
  const params = hubOverrides(s);
  if (Object.keys(params).length > 0) req.params = params;
  if (s.ho !== null) req.omega = s.ho;
  if (s.hme !== null) req.method = s.hme;
  if (s.hsc !== null) req.scheme = s.hsc;
  if (s.ha === 'tol') req.tol = s.ht;
  if (s.ha === 'steps') req.steps = s.hk;
  return req;
}

/** The state fields of the view, cleared: a new preset starts from its own values. */
export function hubCleared() {
  const clear = { 'h.n': null, 'h.c_lag': [], ho: null, hcf: null, hct: null, hlf: null, hlt: null, hbf: null, hbt: null };
  for (const name of [...HUB_NUMBERS, ...HUB_SWITCHES]) clear[`h.${name}`] = null;
  return clear;
}

/**
 * Each blade's damper in a report's parameters, and which are out: a blade whose damper is 0
 * while another blade's is not (with every damper at 0, none is singled out).
 */
export function bladeDampers(params) {
  const c = Array.from({ length: params.n }, (_, k) => (params.c_lag.length === 1 ? params.c_lag[0] : params.c_lag[k]));
  const any = c.some((v) => v > 0);
  return { c, out: c.map((v) => any && v === 0) };
}

/**
 * The derived frequencies (per rev) of a rotor's parameters: ν = √(wz² + e S*), the
 * regressing lag |1 − ν|, the progressing lag 1 + ν and the body's ω_x, ω_y.
 */
export function hubFrequencies(p) {
  const nu = Math.sqrt(p.wz * p.wz + p.e * p.s_star);
  const blades = p.n * p.m_star;
  return { nu, regressing: Math.abs(1 - nu), progressing: 1 + nu, wx: Math.sqrt(p.kx / (p.Mx + blades)), wy: Math.sqrt(p.ky / (p.My + blades)) };
}

/**
 * The parameters of an SI rotor at speed `omega`, from those at `omega0`
 * (HubParams::from_dimensional): stiffnesses fall as 1/Ω², dampers as 1/Ω, wz as 1/Ω,
 * p² − 1 as 1/Ω²; masses, lengths and moments do not change.
 */
export function atSpeed(p, omega0, omega) {
  const r = omega0 / omega;
  return {
    ...p, wz: p.wz * r, p: Math.sqrt(1 + (p.p * p.p - 1) * r * r),
    c_lag: p.c_lag.map((c) => c * r), kx: p.kx * r * r, ky: p.ky * r * r, cx: p.cx * r, cy: p.cy * r,
    kphi: p.kphi * r * r, kth: p.kth * r * r, cphi: p.cphi * r, cth: p.cth * r,
  };
}

/** The field a library message is about: its first word when that names a field ("e = 0.2
 * is out of range…", "c_lag[2] = 2 …", "scheme = cyclic: …"), else null. */
export function errorField(text) {
  const m = /^(?:params: )?([A-Za-z_]+(?:\[\d+\])?)(?= |$|:)/.exec(text);
  return m ? m[1] : null;
}
