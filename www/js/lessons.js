// Guided lessons for a class: each sets a case (the rest at the preset's defaults), opens the
// view that shows it, computes it and says what to notice there. The numbers quoted are the
// page's own for that case (a browser test checks them against the CLI).

/** The steps of the ground-resonance lesson: each sets a rotor of the Ground resonance view. */
const GROUND_RESONANCE = [
  { title: 'the Coleman band', state: { hp: 'coleman-4-light' },
    notice: 'Coleman’s four blades on a support tuned to the regressing lag (ω_x = ω_y = 1 − ν = 0.7261 per rev), with light dampers (c_lag 0.01, cx 0.5): '
      + 'unstable, max Re η = +0.05583 (|Λ| ≈ 1.42 a revolution). In the Coleman diagram the body line ω_x crosses 1 − ν, and the band shaded red (from the computed margins) '
      + 'brackets the crossing: there the regressing lag and the body whirl exchange energy. Drag the sliders: more damping narrows the band.' },
  { title: 'Deutsch’s product', state: { hp: 'coleman-4-deutsch', hmap: 'on' },
    notice: 'The same tuned rotor with c_lag 0.2 and cx 40: stable, max Re η = −0.00702. Deutsch’s criterion needs a b ≥ κ² (a = c_lag/2, b = cx/(2m)): the margin is 1.27. '
      + 'On the map the dashed hyperbola c_lag · cx = 4 m κ² separates blue from red, exactly at tuning: at c_lag 0.2 the threshold is cx = 31.4565 (the cross). Drag cx below it and the rotor turns unstable.' },
  { title: 'one damper out', state: { hp: 'hammond-4-one-out', ho: 26 },
    notice: 'Hammond’s rotor in SI units with blade 3’s damper out, at Ω = 26 rad/s: unstable, max Re η = +0.01225. Its blades differ and its support is anisotropic, so the equations are periodic in every frame: '
      + 'no constant matrix exists, and only Floquet theory answers. The Coleman diagram against Ω shades the unstable band around 22 to 32 rad/s; set Ω to 20 and it is stable (−0.00651).' },
  { title: 'air resonance', state: { hp: 'gimbal-hingeless-9' },
    notice: 'A hingeless model rotor on a gimbal at θ0 = 9° (representative values, not a test article’s): the body no longer translates, it rolls and pitches. Unstable, max Re η = +0.002548, '
      + 'the regressing lag at 0.353/rev beside a mode shared by the body’s roll and the lag at 0.352/rev. Roll and pitch are coupled gyroscopically: each blade’s angular momentum about the shaft, H0, '
      + 'gives the term H0 θ φ′, so a roll rate drives the pitch and a pitch rate the roll. The rotor-speed sweep below is the plot the experiments report: the lag-regressing damping crosses zero where '
      + 'the regressing lag (1 − ν_ζ per rev, rising with speed) meets the body roll near Ω/Ω₀ = 1.0, and again where it meets the body pitch near 1.1 to 1.18; the bands come from the computed margins.' },
  { title: 'roll damping and body inertia', state: { hp: 'gimbal-hingeless-9', 'h.cphi': 2 },
    notice: 'The same rotor with the gimbal’s roll damper at cphi 2 instead of 0.2: stable, max Re η = −0.00127. The roll is what drives it: with roll off (roll: off) it is stable (−0.00301), '
      + 'with pitch off still unstable (+0.00245). A heavier body does it too: Ix = 60 instead of 18 (cphi back at 0.2) lowers the body roll to 0.194/rev, away from the regressing lag at 0.347/rev, '
      + 'and the rotor is stable (−0.00287). Drag the cphi slider and the sweep follows.' },
];

/** [{id, title, blurb, state, view, run, notice, steps?}]; `state.lesson` is its number, from 1,
 * `state.lst` the step of a lesson with steps (its state and notice are the first step's). */
export const LESSONS = [
  {
    id: 'multiplier', title: 'What a Floquet multiplier is',
    blurb: 'A rotor in hover: two modes, each a point in the complex plane, and how fast a disturbance dies out.',
    state: { preset: 'hover' }, view: 'result',
    notice: 'Each mode is a multiplier Λ: after one revolution a disturbance in that mode is Λ times what it was. '
      + 'Inside the unit circle it shrinks: |Λ| = e^(2π Re η). The lag mode sits just inside (|Λ| ≈ 0.990: about 1 % lost per revolution, '
      + 'lightly damped); the flap mode lies near the centre (|Λ| ≈ 0.137: the air damps flapping within a revolution).',
  },
  {
    id: 'forward-flight', title: 'Forward flight and the lag mode',
    blurb: 'A trimmed rotor at constant thrust (C_T/σ = 0.2), from hover to μ = 0.4: the lag damping dips towards zero.',
    state: { preset: 'propulsive-trim', 'p.CT_sigma': 0.2, s1: 'mu', s1a: 0, s1b: 0.4, s1n: 21, sv: 'line' }, view: 'sweep', run: true,
    notice: 'At constant thrust the lag damping falls from about −0.0020 in hover to about −0.00007 at μ = 0.2: thirty times less, '
      + 'its multiplier almost on the unit circle (the multipliers’ locus below the charts), and recovers at higher speed. '
      + 'The flap mode stays heavily damped throughout. In Result, drag μ and watch the lag multiplier approach the circle.',
  },
  {
    id: 'passes', title: 'N-pass against single pass',
    blurb: 'The paper’s timing study: N-pass integrates the N columns of Φ one by one, single pass all at once.',
    state: { preset: 'paper-fitted' }, view: 'paper', run: true,
    notice: 'Figures 2 and 4: the time of single pass over N-pass falls below 1 and keeps falling as blades are added, in the paper’s '
      + 'measurements and in ours, because single pass evaluates A(ψ) once per stage instead of N times.',
  },
  {
    id: 'paper', title: 'What the paper found',
    blurb: 'Which method computes the FTM to three significant figures fastest? The paper’s question, answered on this machine.',
    state: { preset: 'paper-nearest', cd: 3 }, view: 'compare', run: true,
    notice: 'The calibrated table answers it, fastest first. The paper (1979) found Hamming’s predictor-corrector in single pass the most viable '
      + 'at three figures; see where it ranks here, and how the error falls with the work in the two charts below.',
  },
  {
    id: 'wake', title: 'The wake couples the blades',
    blurb: 'Four blades in hover, tied together by their dynamic inflow: the modes that each blade had alone split apart.',
    state: { preset: 'inflow-4-blade-hover' }, view: 'result',
    notice: 'Without the wake (inflow none in Model) the four blades are alike and every mode comes four times: lag −0.001679, flap −0.3155. '
      + 'With it the copies split: the lag dampings spread from −0.00164 to −0.00264 and one flap mode keeps only −0.190 of its −0.3155 (60 %), because the wake '
      + 'answers the blades’ collective and cyclic motions. One lag and one flap mode keep the lone blade’s values exactly: the reactionless ones, whose '
      + 'loads cancel at the hub, which the wake does not feel.',
  },
  {
    id: 'ground-resonance', title: 'Ground resonance',
    blurb: 'A rotor on a moving hub: the Coleman band, Deutsch’s damping product, a rotor with one lag damper out that only Floquet theory can answer, and air resonance of a body that rolls and pitches.',
    view: 'hub', steps: GROUND_RESONANCE, state: GROUND_RESONANCE[0].state, notice: GROUND_RESONANCE[0].notice,
  },
];
