//! Hamming's modified predictor-corrector method as implemented in IBM SSP HPCG / DHPCG.
//!
//! R. W. Hamming, "Stable predictor-corrector methods for ordinary differential equations",
//! J. ACM 6 (1959) 37-47; IBM System/360 Scientific Subroutine Package, Programmer's Manual
//! H20-0205, subroutine HPCG (double precision DHPCG); starting values by A. Ralston's
//! fourth-order Runge-Kutta method with minimum error bound, Math. Comp. 16 (1962) 431-437.
//! The control logic follows the SSP code as restated in `docs/numerics.md` §2 (checked
//! against a public transcription of DHPCG). The paper (Gaonkar et al. 1979) misprints the
//! modifier and corrector; the coefficients used here are the code's:
//!
//! * predictor (Milne) P = y_{n−3} + (4h/3)(2f_n − f_{n−1} + 2f_{n−2});
//! * modifier M = P − (112/121)·D, D = (P − C) of the previous step (0 on the first step);
//! * M' = f(x_{n+1}, M) (first evaluation);
//! * corrector C = ⅛[9y_n − y_{n−2} + 3h(M' + 2f_n − f_{n−1})];
//! * D = P − C, y_{n+1} = C + (9/121)·D, test δ = Σ a_i |D_i| (no 9/121);
//! * accept if δ < ε, then f_{n+1} = f(x_{n+1}, y_{n+1}) (second evaluation).
//!
//! # Order
//! Predictor and corrector are fourth order, but the final value C + (9/121)(P − C) removes
//! the principal h⁵ error term of the corrector (it is Milne's device used for local
//! extrapolation), so the local error is O(h⁶) and the global error O(h⁵): measured on the
//! tests' periodic 2×2 problem, the error ratio per halving of h is 31.4 (order 4.97) from
//! K = 128 on; at coarser grids (K = 16..64) the ratio is 38-64, pre-asymptotic.
//! `MethodInfo::convergence_order` is therefore 5. The Ralston start contributes O(h⁵).
//!
//! # Step control (exactly DHPCG's)
//! * Start: f₀; one Ralston step of h₀ → ŷ; then repeatedly halve h (IHLF += 1), take two
//!   Ralston steps of h from x₀ and accept h when δ = (1/15)Σ a_i|y(x₀+2h) − ŷ_i| ≤ ε, else
//!   the first half step becomes ŷ; 10 failed bisections → [`IntegrationError::StepTooSmall`].
//!   So the PC phase always starts with h ≤ h₀/2. A third Ralston step gives y₃; then y₁, y₂,
//!   y₃ are refined by Adams-Moulton-4, Simpson and Simpson-3/8 quadratures, each followed by
//!   a fresh f. Start cost: 12 + 7·b evaluations for b bisections (b ≥ 1, so ≥ 19).
//! * Halving on δ ≥ ε: IHLF += 1 (> 10 → `StepTooSmall`), h ← h/2, the two new back values
//!   y_{n−½}, y_{n−3/2} are interpolated from y_n..y_{n−3}, f_n..f_{n−2} (2 evaluations for
//!   their f), D is re-initialised from the Simpson-3/8 residual, and the step is redone.
//! * Doubling after an accepted step iff δ ≤ ε/50, IHLF > 0 (h < h₀), at least 7 equally
//!   spaced values, and ISTEP ≥ 4 and even (ISTEP counts steps since the last change of h,
//!   the current one included; it is 3 after the start). The history becomes every other
//!   value, D is re-initialised; no evaluations.
//! * h is never larger than h₀.
//!
//! Evaluations: start + 2 per accepted PC step + 3 per PC halving (the M' of the rejected
//! attempt and the two interpolated points). `Stats::halvings` counts every bisection
//! (start and PC), `Stats::rejected` the PC rejections, so
//! rhs_evaluations = 12 + 7·(halvings − rejected) + 2·(steps − 3) + 3·rejected.
//!
//! # Limits that come with the package (seen in our runs, not bugs)
//! * h stays in [h₀/2¹⁰, h₀]: a problem that needs a step outside that range fails with
//!   `StepTooSmall` (e.g. the Arenstorf orbit with the default h₀ = T/16 at ε ≤ 1e-3; the Van
//!   der Pol oscillator with μ = 10 at ε = 1e-7, where the weak stability of the Milne
//!   predictor forces repeated halvings). Choose `h_init` for the problem, as the paper did.
//! * The refined start values carry the quadrature error of Simpson-3/8 over 3h
//!   (≈ (3/80)h⁵|y⁽⁵⁾|), and halving keeps y_n, y_{n−1}: when ε is below that level the first
//!   PC steps fail however small h becomes (seen at ε = 1e-10 on the tests' time-scaled
//!   oscillator y' = (1 + ½ sin t)(y₂, −y₁)).
//!
//! # Options read
//! * `h_init` = h₀ (PRMT(3)); default (t1 − t0)/16, capped by `h_max`.
//! * ε (PRMT(4)) = `atol`: the SSP test is an **absolute** weighted 1-norm; relative control
//!   is the user's job through the weights. `rtol` is not read.
//! * `weights` = the a_i (DERY on entry; SSP documents "sum must be 1"); default 1/dim, i.e.
//!   the mean absolute value of P − C. For a single-pass matrix state dim = N·m.
//! * `fixed_steps = Some(K)`: h = (t1 − t0)/K, the start takes three Ralston steps of h
//!   (no bisection test) plus the refinement (16 evaluations), then K − 3 PC steps with no
//!   error test; K ≥ 3.
//!
//! # End point (an addition: DHPCG has none)
//! DHPCG stops on the first point at or past xend (or within 0.1|h| before it), so it can
//! overshoot by up to h. Here the integration continues until a point x_{n+1} ≥ t1 is
//! accepted; if x_{n+1} ≠ t1 (beyond a relative rounding allowance of 1e-9·h) the value at
//! t1 is the quintic Hermite interpolant through (y, f) at x_{n−1}, x_n, x_{n+1}. Why an
//! interpolant and not a shortened last step: the method changes h only by factors of 2
//! and a shortened step would need a restart or an interpolation of the back values, i.e.
//! a different method on the last step. The quintic's error is O(h⁶), above the method's
//! global O(h⁵), and it uses only values already computed (no extra evaluation). A cubic
//! Hermite, O(h⁴), set an error floor whatever ε: for y' = 4t³, which the steps integrate
//! exactly, to t1 = 1.0123 with h₀ = 0.05 and ε = 1e-12, it gave a relative error of 2.1e-7
//! at t1; the quintic gives 4e-16 (`tests/integrators_multistep.rs`). With `fixed_steps` or
//! whenever the grid hits t1 no interpolation happens.

use crate::integrators::rk::erk::{Comb, ErrorEstimate, Frac, Stage, Sum, Tableau, Work};
use crate::integrators::{all_finite, check_budget, IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Run, Stats};

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "DHPCG may halve its initial step h0 only ten times (IHLF = 11); a smaller h_init helps";

pub const INFO: MethodInfo = MethodInfo {
    name: "hamming",
    family: "predictor-modifier-corrector multistep, step halving/doubling (IBM SSP DHPCG)",
    order: "4 (5 with the final modifier)",
    convergence_order: 5,
    adaptive: true,
    linear_only: false,
    source: "R. W. Hamming, J. ACM 6 (1959) 37-47; IBM SSP HPCG/DHPCG (H20-0205); Ralston, Math. Comp. 16 (1962) 431-437",
    reads: &[crate::integrators::Opt::Atol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMax, crate::integrators::Opt::FixedSteps, crate::integrators::Opt::Weights],
};

/// Ralston's fourth-order Runge-Kutta with minimum error bound (the DHPCG starter), with
/// the digits DHPCG's DATA statements carry (more than f64 holds).
const RC2: f64 = 0.4;
#[allow(clippy::excessive_precision)]
const RC3: f64 = 0.455_737_254_218_789_43;
const RA21: f64 = 0.4;
#[allow(clippy::excessive_precision)]
const RA31: f64 = 0.296_977_609_247_753_60;
#[allow(clippy::excessive_precision)]
const RA32: f64 = 0.158_759_644_971_035_83;
#[allow(clippy::excessive_precision)]
const RA41: f64 = 0.218_100_388_225_920_47;
#[allow(clippy::excessive_precision)]
const RA42: f64 = -3.050_965_148_692_930_8;
#[allow(clippy::excessive_precision)]
const RA43: f64 = 3.832_864_760_467_010_3;
#[allow(clippy::excessive_precision)]
const RB1: f64 = 0.174_760_282_262_690_37;
#[allow(clippy::excessive_precision)]
const RB2: f64 = -0.551_480_662_878_732_94;
#[allow(clippy::excessive_precision)]
const RB3: f64 = 1.205_535_599_396_523_5;
#[allow(clippy::excessive_precision)]
const RB4: f64 = 0.171_184_781_219_519_03;

/// One control event, passed to the observer of [`Hamming::observed`].
#[derive(Clone, Debug, PartialEq)]
pub enum HammingEvent {
    /// A start bisection: the two-half-step test with this h failed (`accepted = false`)
    /// or passed.
    StartTest { h: f64, delta: f64, accepted: bool },
    /// A start-grid point (after refinement): x and y.
    StartPoint { x: f64, y: Vec<f64> },
    /// An accepted PC step ending at x with step h and test value δ.
    Accept { x: f64, h: f64, delta: f64, y: Vec<f64> },
    /// A rejected PC step from x (δ ≥ ε); h_new = h/2.
    Halve { x: f64, h_new: f64, delta: f64 },
    /// A doubling at x; h_new = 2h.
    Double { x: f64, h_new: f64 },
}

/// Hamming's method (DHPCG). [`Hamming::default`] is the method; [`Hamming::observed`]
/// also hands every control event to an observer, for tests and studies (the events are
/// built only then: the ordinary path allocates nothing for them).
#[derive(Default)]
pub struct Hamming<'o> {
    observer: Option<&'o mut dyn FnMut(HammingEvent)>,
}

/// History of up to 7 equally spaced y and f values; slot(0) is the newest.
struct History {
    n: usize,
    head: usize,
    y: Vec<f64>,
    f: Vec<f64>,
}

impl History {
    #[inline]
    fn idx(&self, back: usize) -> usize {
        ((self.head + 7 - back) % 7) * self.n
    }
    #[inline]
    fn y(&self, back: usize) -> &[f64] {
        let i = self.idx(back);
        &self.y[i..i + self.n]
    }
    #[inline]
    fn f(&self, back: usize) -> &[f64] {
        let i = self.idx(back);
        &self.f[i..i + self.n]
    }
    #[inline]
    fn set(&mut self, back: usize, y: &[f64], f: &[f64]) {
        let i = self.idx(back);
        self.y[i..i + self.n].copy_from_slice(y);
        self.f[i..i + self.n].copy_from_slice(f);
    }
    #[inline]
    fn copy(&mut self, from_back: usize, to_back: usize) {
        let (s, d) = (self.idx(from_back), self.idx(to_back));
        self.y.copy_within(s..s + self.n, d);
        self.f.copy_within(s..s + self.n, d);
    }
    /// Make room for a new newest value (the oldest of 7 is dropped).
    fn advance(&mut self) {
        self.head = (self.head + 1) % 7;
    }
}

/// D re-initialised from the Simpson-3/8 residual over the last three steps.
fn reinit_d(hist: &History, h: f64, d: &mut [f64]) {
    let (y0, y3) = (hist.y(0), hist.y(3));
    let (f0, f1, f2, f3) = (hist.f(0), hist.f(1), hist.f(2), hist.f(3));
    for i in 0..d.len() {
        d[i] = 242.0 / 27.0 * (y0[i] - y3[i]) - 121.0 / 36.0 * h * (f0[i] + 3.0 * (f1[i] + f2[i]) + f3[i]);
    }
}

/// Ralston's RK4 as a tableau of the explicit Runge-Kutta kernel ([`crate::integrators::rk::erk`]): the
/// stage arguments y + (h·a21)·f and y + h·(a_1 k_1 + a_2 k_2 + …) written out, as DHPCG's
/// lines.
pub(crate) const RALSTON: Tableau = Tableau {
    rows: &[
        Stage::real(RC2, &[RA21]),
        Stage { c: Frac::real(RC3), arg: Comb { h: Frac::ONE, sum: Sum::Terms(&[RA31, RA32]) } },
        Stage { c: Frac::ONE, arg: Comb { h: Frac::ONE, sum: Sum::Terms(&[RA41, RA42, RA43]) } },
    ],
    b: Comb { h: Frac::ONE, sum: Sum::Terms(&[RB1, RB2, RB3, RB4]) },
    error: ErrorEstimate::None,
    order: 4,
    end_stages_at_t1: false,
    fixed_end_at_tn: false,
};

/// One Ralston RK4 step: y_out = y(x + h) from y, f = f(x, y). Three evaluations.
#[allow(clippy::too_many_arguments)]
fn ralston<S: OdeSystem + ?Sized>(
    rk: &mut Work,
    sys: &mut S,
    x: f64,
    y: &[f64],
    f: &[f64],
    h: f64,
    y_out: &mut [f64],
    stats: &mut Stats,
) {
    rk.k0_mut().copy_from_slice(f);
    rk.stages(&RALSTON, sys, x, h, x + h, y);
    y_out.copy_from_slice(rk.ynew());
    stats.rhs_evaluations += 3;
}

/// Quintic Hermite interpolation at t from values and slopes at three points x[0..3]:
/// the degree-5 polynomial through (x_k, y_k, f_k), by Newton's divided differences on the
/// doubled nodes x0, x0, x1, x1, x2, x2. Its error is O(h⁶), one order above the method's
/// global O(h⁵), so landing on t1 costs no accuracy (a cubic Hermite, O(h⁴), would).
fn hermite5(x: [f64; 3], y: [&[f64]; 3], f: [&[f64]; 3], t: f64, out: &mut [f64]) {
    let z = [x[0], x[0], x[1], x[1], x[2], x[2]];
    for (i, o) in out.iter_mut().enumerate() {
        // q[j] holds the divided differences of the current column, computed in place.
        let mut q = [y[0][i], y[0][i], y[1][i], y[1][i], y[2][i], y[2][i]];
        let mut coef = [0.0; 6];
        coef[0] = q[0];
        for j in 1..6 {
            for k in (j..6).rev() {
                q[k] = if j == 1 && k % 2 == 1 { f[k / 2][i] } else { (q[k] - q[k - 1]) / (z[k] - z[k - j]) };
            }
            coef[j] = q[j];
        }
        let mut p = coef[5];
        for j in (0..5).rev() {
            p = p * (t - z[j]) + coef[j];
        }
        *o = p;
    }
}

impl<'o> Hamming<'o> {
    /// DHPCG's start from (x0, y): f₀; unless `fixed_h`, one Ralston step of h₀ against two
    /// of h₀/2, halving until they agree (δ/15 ≤ ε, ten halvings at most); a third Ralston
    /// step; the Adams-Moulton, Simpson and Simpson-3/8 refinements, each followed by a
    /// fresh f. Leaves y₀..y₃ and f₀..f₃ in `hist` (slots 3..0); returns (h, IHLF).
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn start<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        x0: f64,
        y: &[f64],
        h0: f64,
        fixed_h: Option<f64>,
        eps: f64,
        weights: &[f64],
        hist: &mut History,
        stats: &mut Stats,
        opts: &Options,
    ) -> Result<(f64, u32), IntegrationError> {
        let n = y.len();
        let z = || vec![0.0; n];
        let mut f0 = z();
        let mut rk = Work::new(&RALSTON, n);
        let (mut yhat, mut y1, mut f1, mut y2) = (z(), z(), z(), z());
        let (mut ta, mut fa, mut fb) = (z(), z(), z());
        sys.rhs(x0, y, &mut f0);
        stats.rhs_evaluations += 1;
        let mut ihlf: u32 = 0;
        let mut h;
        match fixed_h {
            Some(hf) => {
                h = hf;
                ralston(&mut rk, sys, x0, y, &f0, h, &mut y1, stats);
                sys.rhs(x0 + h, &y1, &mut f1);
                stats.rhs_evaluations += 1;
                ralston(&mut rk, sys, x0 + h, &y1, &f1, h, &mut y2, stats);
            }
            None => {
                h = h0;
                ralston(&mut rk, sys, x0, y, &f0, h, &mut yhat, stats);
                loop {
                    check_budget(stats, opts, x0)?;
                    ihlf += 1;
                    stats.halvings += 1;
                    h *= 0.5;
                    ralston(&mut rk, sys, x0, y, &f0, h, &mut y1, stats);
                    sys.rhs(x0 + h, &y1, &mut f1);
                    stats.rhs_evaluations += 1;
                    ralston(&mut rk, sys, x0 + h, &y1, &f1, h, &mut y2, stats);
                    let delta: f64 = (0..n).map(|i| weights[i] * (y2[i] - yhat[i]).abs()).sum::<f64>() / 15.0;
                    if !delta.is_finite() {
                        return Err(IntegrationError::NonFinite { t: x0 + 2.0 * h, step: 0 });
                    }
                    let ok = delta <= eps;
                    self.log(|| HammingEvent::StartTest { h, delta, accepted: ok });
                    if ok {
                        break;
                    }
                    if ihlf >= 10 {
                        return Err(IntegrationError::StepTooSmall { t: x0, h, rule: RULE_TOO_SMALL });
                    }
                    yhat.copy_from_slice(&y1);
                }
            }
        }
        // y1 (f1) at x0+h, y2 at x0+2h: f2, then y3 by a third Ralston step, f3.
        let (x1, x2, x3) = (x0 + h, x0 + 2.0 * h, x0 + 3.0 * h);
        // slots: back 3 = x0, 2 = x1, 1 = x2, 0 = x3
        hist.head = 3;
        hist.set(3, y, &f0);
        hist.set(2, &y1, &f1);
        sys.rhs(x2, &y2, &mut fa);
        stats.rhs_evaluations += 1;
        hist.set(1, &y2, &fa);
        ralston(&mut rk, sys, x2, &y2, &fa, h, &mut ta, stats);
        sys.rhs(x3, &ta, &mut fb);
        stats.rhs_evaluations += 1;
        hist.set(0, &ta, &fb);
        // refinement (each followed by a fresh f)
        {
            let (hy3, hf3, hf2, hf1, hf0) = (hist.y(3), hist.f(3), hist.f(2), hist.f(1), hist.f(0));
            for i in 0..n {
                let (f0i, f1i, f2i, f3i) = (hf3[i], hf2[i], hf1[i], hf0[i]);
                y1[i] = hy3[i] + h / 24.0 * (9.0 * f0i + 19.0 * f1i - 5.0 * f2i + f3i);
            }
        }
        sys.rhs(x1, &y1, &mut f1);
        hist.set(2, &y1, &f1);
        {
            let (hy3, hf3, hf2, hf1) = (hist.y(3), hist.f(3), hist.f(2), hist.f(1));
            for i in 0..n {
                y2[i] = hy3[i] + h / 3.0 * (hf3[i] + 4.0 * hf2[i] + hf1[i]);
            }
        }
        sys.rhs(x2, &y2, &mut fa);
        hist.set(1, &y2, &fa);
        {
            let (hy3, hf3, hf2, hf1, hf0) = (hist.y(3), hist.f(3), hist.f(2), hist.f(1), hist.f(0));
            for i in 0..n {
                ta[i] = hy3[i] + 0.375 * h * (hf3[i] + 3.0 * (hf2[i] + hf1[i]) + hf0[i]);
            }
        }
        sys.rhs(x3, &ta, &mut fb);
        hist.set(0, &ta, &fb);
        stats.rhs_evaluations += 3;
        stats.steps = 3;
        stats.last_step = h.abs();
        for (j, xj) in [x1, x2, x3].into_iter().enumerate() {
            if !all_finite(hist.y(2 - j)) {
                return Err(IntegrationError::NonFinite { t: xj, step: j as u64 + 1 });
            }
            self.log(|| HammingEvent::StartPoint { x: xj, y: hist.y(2 - j).to_vec() });
        }
        Ok((h, ihlf))
    }
    /// The method with `observer` called on every control event.
    pub fn observed(observer: &'o mut dyn FnMut(HammingEvent)) -> Self {
        Hamming { observer: Some(observer) }
    }

    fn log(&mut self, e: impl FnOnce() -> HammingEvent) {
        if let Some(o) = self.observer.as_mut() {
            o(e());
        }
    }
}

/// Hamming's predictor p = y₋₃ + (4h/3)(2f₀ − f₋₁ + 2f₋₂) and the modified value
/// p − (112/121)·D. Its own function over slices of one length: inside the long driver the
/// loop's pointers and bounds spill to the stack.
#[inline(never)]
fn predict(hist: &History, h: f64, d: &[f64], p: &mut [f64], ynew: &mut [f64]) {
    let n = hist.n;
    let (y3, f0, f1, f2) = (hist.y(3), hist.f(0), hist.f(1), hist.f(2));
    let (d, p, ynew) = (&d[..n], &mut p[..n], &mut ynew[..n]);
    for i in 0..n {
        p[i] = y3[i] + 4.0 * h / 3.0 * (2.0 * f0[i] - f1[i] + 2.0 * f2[i]);
        ynew[i] = p[i] - 112.0 / 121.0 * d[i];
    }
}

/// Hamming's corrector c = (9y₀ − y₋₂ + 3h(f_m + 2f₀ − f₋₁))/8 with f_m the slope at the
/// modified value, the new D = p − c (into `p`), the final value c + (9/121)·D (into
/// `ynew`), and the test value δ = Σ w_i|D_i| it returns.
#[inline(never)]
fn correct(hist: &History, h: f64, fm: &[f64], weights: &[f64], p: &mut [f64], ynew: &mut [f64]) -> f64 {
    let n = hist.n;
    let (y0, y2, f0, f1) = (hist.y(0), hist.y(2), hist.f(0), hist.f(1));
    let (fm, weights, p, ynew) = (&fm[..n], &weights[..n], &mut p[..n], &mut ynew[..n]);
    let mut delta = 0.0;
    for i in 0..n {
        let c = 0.125 * (9.0 * y0[i] - y2[i] + 3.0 * h * (fm[i] + 2.0 * f0[i] - f1[i]));
        let di = p[i] - c;
        ynew[i] = c + 9.0 / 121.0 * di;
        p[i] = di;
        delta += weights[i] * di.abs();
    }
    delta
}

/// What DHPCG reads from the options: the step count (at least 3, for the start), the
/// error bound ε = atol, the weights (1/N each by default) and the first step.
struct Settings {
    fixed: Option<u64>,
    eps: f64,
    weights: Vec<f64>,
    h0: f64,
}

impl Settings {
    fn of(opts: &Options, n: usize, t0: f64, t1: f64) -> Result<Settings, IntegrationError> {
        let fixed = match opts.fixed_steps {
            Some(k) if k < 3 => {
                return Err(IntegrationError::InvalidOption("hamming needs at least 3 steps (its start uses 3)".into()))
            }
            other => other,
        };
        let eps = opts.atol;
        if fixed.is_none() && !(eps > 0.0) {
            return Err(IntegrationError::InvalidOption("hamming reads its error bound from atol, which must be positive".into()));
        }
        let weights: Vec<f64> = match &opts.weights {
            Some(w) if w.len() == n => w.clone(),
            Some(w) => {
                return Err(IntegrationError::InvalidOption(format!("{} weights given for {} components", w.len(), n)))
            }
            None => vec![1.0 / n as f64; n],
        };
        let h0 = match opts.h_init {
            Some(h) if h > 0.0 => h.min(opts.h_max),
            Some(h) => return Err(IntegrationError::InvalidOption(format!("initial step {h} must be positive"))),
            None => ((t1 - t0).abs() / 16.0).min(opts.h_max),
        } * (t1 - t0).signum();
        Ok(Settings { fixed, eps, weights, h0 })
    }
}

/// t1 inside the start grid x0..x3 (slot 3 − k holds x_k): y(t1) from the grid point on it
/// or the quintic Hermite through three consecutive points around it; false when t1 lies
/// beyond x3.
fn land_in_start(hist: &History, xs: [f64; 4], t1: f64, dir: f64, h: f64, y: &mut [f64], scratch: &mut [f64]) -> bool {
    let close = |x: f64| ((x - t1) * dir).abs() <= 1e-9 * h.abs();
    for j in 1..4 {
        if close(xs[j]) || (xs[j] - t1) * dir > 0.0 {
            if close(xs[j]) {
                y.copy_from_slice(hist.y(3 - j));
            } else {
                let k0 = if j >= 2 { j - 2 } else { 0 };
                let sl = [3 - k0, 2 - k0, 1 - k0];
                let (ys, fs) = ([hist.y(sl[0]), hist.y(sl[1]), hist.y(sl[2])], [hist.f(sl[0]), hist.f(sl[1]), hist.f(sl[2])]);
                hermite5([xs[k0], xs[k0 + 1], xs[k0 + 2]], ys, fs, t1, scratch);
                y.copy_from_slice(scratch);
            }
            return true;
        }
    }
    false
}

impl History {
    /// DHPCG's halving at x with the new step h: two back values at x − h and x − 3h by
    /// its interpolation formulas, with their slopes (two evaluations); the history then
    /// holds x, x − h, x − 2h, x − 3h. `t` is scratch: ta, tb, fa, fb.
    fn halve<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, x: f64, h: f64, t: [&mut Vec<f64>; 4], stats: &mut Stats) {
        let [ta, tb, fa, fb] = t;
        let (hy0, hy1, hy2, hy3) = (self.y(0), self.y(1), self.y(2), self.y(3));
        let (hf0, hf1, hf2) = (self.f(0), self.f(1), self.f(2));
        for i in 0..self.n {
            let (y0i, y1i, y2i, y3i) = (hy0[i], hy1[i], hy2[i], hy3[i]);
            let (f0i, f1i, f2i) = (hf0[i], hf1[i], hf2[i]);
            ta[i] = (80.0 * y0i + 135.0 * y1i + 40.0 * y2i + y3i) / 256.0 - 15.0 / 128.0 * h * (f0i - 6.0 * f1i - f2i);
            tb[i] = (12.0 * y0i + 135.0 * y1i + 108.0 * y2i + y3i) / 256.0 - 3.0 / 128.0 * h * (f0i + 18.0 * f1i - 9.0 * f2i);
        }
        sys.rhs(x - h, ta, fa);
        sys.rhs(x - 3.0 * h, tb, fb);
        stats.rhs_evaluations += 2;
        self.copy(1, 2);
        self.set(1, ta, fa);
        self.set(3, tb, fb);
    }
}

impl Integrator for Hamming<'_> {
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let mut run = Run::new(t0, t1, opts, 4);
        if run.is_empty() {
            return Ok(run.stats);
        }
        let (n, dir) = (y.len(), run.dir);
        let Settings { fixed, eps, weights, h0 } = Settings::of(opts, n, t0, t1)?;
        let mut hist = History { n, head: 0, y: vec![0.0; 7 * n], f: vec![0.0; 7 * n] };
        let z = || vec![0.0; n];
        let (mut p, mut fm, mut d, mut ynew) = (z(), z(), z(), z());
        let (mut ta, mut tb, mut fa, mut fb) = (z(), z(), z(), z());

        // ---- start -------------------------------------------------------------------
        let x0 = t0;
        let fixed_h = fixed.map(|k| (t1 - t0) / k as f64);
        let (mut h, mut ihlf) = self.start(sys, x0, y, h0, fixed_h, eps, &weights, &mut hist, &mut run.stats, opts)?;
        let (x1, x2, x3) = (x0 + h, x0 + 2.0 * h, x0 + 3.0 * h);
        let close = |x: f64, h: f64| ((x - t1) * dir).abs() <= 1e-9 * h.abs();
        if land_in_start(&hist, [x0, x1, x2, x3], t1, dir, h, y, &mut ynew) {
            return Ok(run.stats);
        }

        // ---- predictor-modifier-corrector phase ----------------------------------------
        let mut x = x3;
        let mut istep: u32 = 3;
        let mut nvals: u32 = 4;
        d.iter_mut().for_each(|v| *v = 0.0);
        let mut pc_steps: u64 = 0;
        loop {
            run.budget(x)?;
            istep += 1;
            let xn1 = match fixed {
                Some(k) => {
                    let j = 3 + pc_steps + 1;
                    if j == k { t1 } else { t0 + j as f64 * h }
                }
                None => x + h,
            };
            let hh = h;
            predict(&hist, hh, &d, &mut p, &mut ynew);
            sys.rhs(xn1, &ynew, &mut fm);
            run.stats.rhs_evaluations += 1;
            let delta = correct(&hist, hh, &fm, &weights, &mut p, &mut ynew);
            if !delta.is_finite() || !all_finite(&ynew) {
                return Err(IntegrationError::NonFinite { t: xn1, step: run.stats.steps + 1 });
            }
            if fixed.is_none() && delta >= eps {
                // ---- halve: interpolate two new back values, redo the step -------------
                run.stats.rejected += 1;
                ihlf += 1;
                if ihlf > 10 {
                    return Err(IntegrationError::StepTooSmall { t: x, h: h.abs(), rule: RULE_TOO_SMALL });
                }
                run.stats.halvings += 1;
                h *= 0.5;
                self.log(|| HammingEvent::Halve { x, h_new: h.abs(), delta });
                hist.halve(sys, x, h, [&mut ta, &mut tb, &mut fa, &mut fb], &mut run.stats);
                reinit_d(&hist, h, &mut d);
                istep = 0;
                nvals = 4;
                continue;
            }
            // ---- accept ------------------------------------------------------------------
            std::mem::swap(&mut d, &mut p);
            sys.rhs(xn1, &ynew, &mut fm);
            run.stats.rhs_evaluations += 1;
            if !all_finite(&fm) {
                return Err(IntegrationError::NonFinite { t: xn1, step: run.stats.steps + 1 });
            }
            hist.advance();
            hist.set(0, &ynew, &fm);
            nvals = (nvals + 1).min(7);
            pc_steps += 1;
            run.stats.steps += 1;
            run.stats.last_step = h.abs();
            self.log(|| HammingEvent::Accept { x: xn1, h: h.abs(), delta, y: ynew.clone() });
            let xold = x;
            x = xn1;
            if close(x, h) || (x - t1) * dir > 0.0 {
                if close(x, h) {
                    y.copy_from_slice(hist.y(0));
                } else {
                    // The history is equally spaced at h: x − 2h, x − h (= xold), x.
                    let (ys, fs) = ([hist.y(2), hist.y(1), hist.y(0)], [hist.f(2), hist.f(1), hist.f(0)]);
                    hermite5([xold - h, xold, x], ys, fs, t1, &mut ynew);
                    y.copy_from_slice(&ynew);
                }
                return Ok(run.stats);
            }
            if fixed.is_none() && delta <= 0.02 * eps && ihlf > 0 && nvals >= 7 && istep >= 4 && istep % 2 == 0 {
                // ---- double: every other value, no evaluations ----------------------------
                h *= 2.0;
                ihlf -= 1;
                run.stats.doublings += 1;
                istep = 0;
                hist.copy(2, 1);
                hist.copy(4, 2);
                hist.copy(6, 3);
                reinit_d(&hist, h, &mut d);
                nvals = 4;
                self.log(|| HammingEvent::Double { x, h_new: h.abs() });
            }
        }
    }
}
