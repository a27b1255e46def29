//! Shampine-Gordon DE/STEP: variable-order (1-12), variable-step Adams PECE with local
//! extrapolation, in modified divided differences.
//!
//! L. F. Shampine & M. K. Gordon, *Computer Solution of Ordinary Differential Equations:
//! The Initial Value Problem*, Freeman (1975), chapters 5-10; the code DE/STEP/INTRP
//! (netlib `ode/ode.f`), whose STEP logic is reproduced here (docs/numerics.md §8):
//!
//! * coefficients ψ_i, α_i, β_i, σ_i and the g_i by the v/w recurrences, recomputed only
//!   while the step has not been constant for more than k steps (ns ≤ k);
//! * predict with φ*_i = β_i φ_i, p = y + h Σ g_i φ*_i (order k), evaluate;
//! * error estimates at orders k−2, k−1, k from the differences, the step error
//!   err = |h|(g_k − g_{k+1})‖f^p − φ*₁‖, all in the **L2 norm** of (·)_l / wt_l;
//!   accepted if err ≤ eps;
//! * correct at order k+1 (local extrapolation), evaluate; update the differences;
//! * order: lower if max(erkm1, erkm2) ≤ erk (k > 2) or erkm1 ≤ erk/2 (k = 2); raise only
//!   if the step was constant for k+1 steps and erkp1 < erk (k > 1: and erkm1 > min(erk,
//!   erkp1)); k = 1: raise if erkp1 < erk/2;
//! * phase 1 (start): k = 1, h from ¼√(eps/‖f₀‖), the step doubled and the order raised
//!   after every step until a failure, an order drop or k = 12;
//! * step: double if ½eps ≥ erk·2^{k+1}, keep if ½eps ≥ erk, else
//!   h·max(½, min(0.9, (½eps/erk)^{1/(k+1)})); failures halve h, the third sets k = 1, later
//!   ones use √(½eps/erk).
//!
//! Weights as DE: eps = max(rtol, atol), wt_l = (rtol/eps)|y_l| + atol/eps, updated before
//! every step.
//!
//! # End point
//! DE integrates past tout and interpolates with INTRP. For an FTM the value at exactly t1
//! is wanted from the integration itself, so the step about to pass t1 is shortened to end
//! on it (STEP supports any change of h: ns restarts and the coefficients are recomputed;
//! the error test applies to the shortened step as to any other); a step that falls short of
//! t1 by less than 1 % is stretched to it. The final point is set to t1 itself, so it
//! carries no rounding from the accumulated x.
//!
//! # Fixed steps
//! `fixed_steps = Some(K)`: K equal steps at the fixed order k = `max_order` (default 4),
//! no error test, no order or step change. The back values for order k come from k classic
//! RK4 steps of the same h (k = 4: local error O(h⁵), like the method's), turned into the
//! constant-step differences φ_i = ∇^{i−1} f; from then on STEP runs with its coefficient
//! recurrences. The global order is k + 1 (PECE with local extrapolation): 5 by default.
//! K ≤ k: all steps are RK4.
//!
//! Not reproduced: the round-off-compensated summation (φ₁₅, φ₁₆) that STEP switches on when
//! eps is within 100× of the round-off level; the "stiff" warning; DE's 500-step limit per
//! call (`max_steps` applies instead). STEP's "crash" exits (h below 4u|x|, or eps below the
//! round-off level) return [`IntegrationError::StepTooSmall`].
//!
//! Reads rtol, atol, h_init, h_min, h_max, max_order, fixed_steps, max_steps, max_rhs,
//! deadline. `Stats::order_changes` counts changes of k between steps.

use crate::integrators::multistep::abm4::Rk4Work;
use crate::integrators::{all_finite, check_budget, IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Run, Stats};

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "DE/STEP stops (CRASH) when h falls below 4u·|x| or h_min, or the tolerance below its round-off level 2u·‖y/w‖";

pub const INFO: MethodInfo = MethodInfo {
    name: "shampine-gordon",
    family: "variable-order Adams PECE in divided differences (DE/STEP)",
    order: "1-12",
    convergence_order: 5,
    adaptive: true,
    linear_only: false,
    source: "Shampine & Gordon, Computer Solution of ODEs (Freeman 1975); netlib ode/ode.f (DE/STEP/INTRP)",
    reads: &[crate::integrators::Opt::Rtol, crate::integrators::Opt::Atol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMin, crate::integrators::Opt::HMax, crate::integrators::Opt::MaxOrder, crate::integrators::Opt::FixedSteps],
};

/// γ*_i (i = 0..12 here, gstr(1..13) in STEP).
const GSTR: [f64; 13] = [
    0.5, 0.0833, 0.0417, 0.0264, 0.0188, 0.0143, 0.0114, 0.00936, 0.00789, 0.00679, 0.00592, 0.00524, 0.00468,
];

/// Shampine-Gordon DE/STEP.
pub struct ShampineGordon;

/// STEP's state. Arrays are 1-based as in the Fortran (index 0 unused) to keep the
/// recurrences readable.
struct Step {
    n: usize,
    kmax: usize,
    phi: Vec<f64>, // columns 1..=14, phi[i*n + l]
    psi: [f64; 14],
    alpha: [f64; 14],
    beta: [f64; 14],
    sig: [f64; 15],
    v: [f64; 14],
    w: [f64; 14],
    g: [f64; 15],
    p: Vec<f64>,
    yp: Vec<f64>,
    wt: Vec<f64>,
    k: usize,
    kold: usize,
    ns: usize,
    h: f64,
    hold: f64,
    phase1: bool,
    x: f64,
}

enum Outcome {
    Done,
    Crash,
}

/// STEP's error estimates for one attempt (block 2), read by blocks 3 and 4.
struct Estimates {
    erkm1: f64,
    erk: f64,
    err: f64,
    knew: usize,
}

impl Step {
    fn new(n: usize, kmax: usize) -> Self {
        let mut g = [0.0; 15];
        g[1] = 1.0;
        g[2] = 0.5;
        let mut sig = [0.0; 15];
        sig[1] = 1.0;
        Step {
            n,
            kmax,
            phi: vec![0.0; 15 * n],
            psi: [0.0; 14],
            alpha: [0.0; 14],
            beta: [0.0; 14],
            sig,
            v: [0.0; 14],
            w: [0.0; 14],
            g,
            p: vec![0.0; n],
            yp: vec![0.0; n],
            wt: vec![0.0; n],
            k: 1,
            kold: 0,
            ns: 0,
            h: 0.0,
            hold: 0.0,
            phase1: true,
            x: 0.0,
        }
    }

    #[inline]
    fn ph(&self, i: usize, l: usize) -> f64 {
        self.phi[i * self.n + l]
    }

    /// STEP's start (block 0 with start = true): φ₁ = f₀, order 1, h from tout and ¼√(eps/‖f₀‖).
    fn start(&mut self, eps: f64, t0: f64, t1: f64, opts: &Options) {
        let n = self.n;
        let dir = (t1 - t0).signum();
        let mut sum = 0.0;
        for l in 0..n {
            self.phi[n + l] = self.yp[l];
            self.phi[2 * n + l] = 0.0;
            sum += (self.yp[l] / self.wt[l]).powi(2);
        }
        let sum = sum.sqrt();
        let mut absh = opts.h_init.unwrap_or((t1 - t0).abs()).abs().min(opts.h_max);
        if eps < 16.0 * sum * absh * absh {
            absh = 0.25 * (eps / sum).sqrt();
        }
        self.h = absh.max(4.0 * f64::EPSILON * t0.abs()) * dir;
        self.hold = 0.0;
        self.k = 1;
        self.kold = 0;
        self.phase1 = true;
    }

    /// One call of STEP: take one successful step (retrying on failures). `eps` may be
    /// changed on a crash. `fixed`: no error test, no order/step change. `final_x`: when
    /// Some, the step as given ends exactly there.
    #[allow(clippy::too_many_arguments)]
    fn step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        y: &mut [f64],
        eps: &mut f64,
        fixed: bool,
        final_x: Option<f64>,
        stats: &mut Stats,
        opts: &Options,
    ) -> Result<Outcome, IntegrationError> {
        let n = self.n;
        let u = f64::EPSILON;
        let (twou, fouru) = (2.0 * u, 4.0 * u);
        // block 0: step size and tolerance checks
        if self.h.abs() < fouru * self.x.abs() {
            self.h = fouru * self.x.abs() * self.h.signum();
            return Ok(Outcome::Crash);
        }
        let p5eps = 0.5 * *eps;
        let round: f64 = twou * (0..n).map(|l| (y[l] / self.wt[l]).powi(2)).sum::<f64>().sqrt();
        if !fixed && p5eps < round {
            *eps = 2.0 * round * (1.0 + fouru);
            return Ok(Outcome::Crash);
        }
        let k_at_entry = self.k;
        let mut ifail = 0u32;
        let mut final_x = final_x;
        loop {
            check_budget(stats, opts, self.x)?;
            self.coefficients();
            let xold = self.predict(sys, y, final_x, stats)?;
            let mut est = self.estimate();
            if fixed {
                est.knew = self.k;
            }
            if !fixed && est.err > *eps {
                // the retry, with a smaller h, no longer ends on final_x
                final_x = None;
                if self.reject(xold, &est, p5eps, &mut ifail, stats, opts) {
                    return Ok(Outcome::Crash);
                }
                continue;
            }
            self.correct(sys, y, stats)?;
            if fixed {
                return Ok(Outcome::Done);
            }
            self.next_order_and_step(&est, p5eps, opts);
            if self.k != k_at_entry {
                stats.order_changes += 1;
            }
            return Ok(Outcome::Done);
        }
    }

    /// Block 1 of STEP: ψ, α, β, σ and the g by the v/w recurrences, while ns ≤ k.
    fn coefficients(&mut self) {
        let k = self.k;
        let (kp1, kp2) = (k + 1, k + 2);
        if self.h != self.hold {
            self.ns = 0;
        }
        if self.ns <= self.kold {
            self.ns += 1;
        }
        let ns = self.ns;
        let nsp1 = ns + 1;
        if k >= ns {
            self.beta[ns] = 1.0;
            self.alpha[ns] = 1.0 / ns as f64;
            let mut temp1 = self.h * ns as f64;
            self.sig[nsp1] = 1.0;
            if k >= nsp1 {
                for i in nsp1..=k {
                    let im1 = i - 1;
                    let temp2 = self.psi[im1];
                    self.psi[im1] = temp1;
                    self.beta[i] = self.beta[im1] * self.psi[im1] / temp2;
                    temp1 = temp2 + self.h;
                    self.alpha[i] = self.h / temp1;
                    self.sig[i + 1] = i as f64 * self.alpha[i] * self.sig[i];
                }
            }
            self.psi[k] = temp1;
            if ns <= 1 {
                for iq in 1..=k {
                    self.v[iq] = 1.0 / (iq * (iq + 1)) as f64;
                    self.w[iq] = self.v[iq];
                }
            } else {
                if k > self.kold {
                    self.v[k] = 1.0 / (k * kp1) as f64;
                    if ns >= 3 {
                        for j in 1..=ns - 2 {
                            let i = k - j;
                            self.v[i] -= self.alpha[j + 1] * self.v[i + 1];
                        }
                    }
                }
                let limit1 = kp1 - ns;
                let temp5 = self.alpha[ns];
                for iq in 1..=limit1 {
                    self.v[iq] -= temp5 * self.v[iq + 1];
                    self.w[iq] = self.v[iq];
                }
                self.g[nsp1] = self.w[1];
            }
            let nsp2 = ns + 2;
            if kp1 >= nsp2 {
                for i in nsp2..=kp1 {
                    let limit2 = kp2 - i;
                    let temp6 = self.alpha[i - 1];
                    for iq in 1..=limit2 {
                        self.w[iq] -= temp6 * self.w[iq + 1];
                    }
                    self.g[i] = self.w[1];
                }
            }
        }
    }

    /// Block 2 of STEP, the prediction p = y + h Σ g_i φ*_i (φ*_i = β_i φ_i) and f^p; returns the old x.
    fn predict<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        y: &[f64],
        final_x: Option<f64>,
        stats: &mut Stats,
    ) -> Result<f64, IntegrationError> {
        let n = self.n;
        let k = self.k;
        let (kp1, kp2) = (k + 1, k + 2);
        let nsp1 = self.ns + 1;
        if k >= nsp1 {
            for i in nsp1..=k {
                let b = self.beta[i];
                for l in 0..n {
                    self.phi[i * n + l] *= b;
                }
            }
        }
        for l in 0..n {
            self.phi[kp2 * n + l] = self.ph(kp1, l);
            self.phi[kp1 * n + l] = 0.0;
            self.p[l] = 0.0;
        }
        for j in 1..=k {
            let i = kp1 - j;
            let gi = self.g[i];
            for l in 0..n {
                self.p[l] += gi * self.ph(i, l);
                self.phi[i * n + l] += self.ph(i + 1, l);
            }
        }
        for l in 0..n {
            self.p[l] = y[l] + self.h * self.p[l];
        }
        let xold = self.x;
        self.x = match final_x {
            Some(xf) => xf,
            None => xold + self.h,
        };
        sys.rhs(self.x, &self.p, &mut self.yp);
        stats.rhs_evaluations += 1;
        if !all_finite(&self.yp) || !all_finite(&self.p) {
            return Err(IntegrationError::NonFinite { t: self.x, step: stats.steps + 1 });
        }
        Ok(xold)
    }

    /// Block 2 of STEP, the estimates: errors at orders k−2, k−1, k, the step error, a lower order.
    fn estimate(&self) -> Estimates {
        let n = self.n;
        let k = self.k;
        let kp1 = k + 1;
        let absh = self.h.abs();
        let (mut erkm2, mut erkm1, mut erk) = (0.0f64, 0.0f64, 0.0f64);
        for l in 0..n {
            let temp3 = 1.0 / self.wt[l];
            let temp4 = self.yp[l] - self.ph(1, l);
            if k >= 3 {
                erkm2 += ((self.ph(k - 1, l) + temp4) * temp3).powi(2);
            }
            if k >= 2 {
                erkm1 += ((self.ph(k, l) + temp4) * temp3).powi(2);
            }
            erk += (temp4 * temp3).powi(2);
        }
        if k >= 3 {
            erkm2 = absh * self.sig[k - 1] * GSTR[k - 3] * erkm2.sqrt();
        }
        if k >= 2 {
            erkm1 = absh * self.sig[k] * GSTR[k - 2] * erkm1.sqrt();
        }
        let temp5 = absh * erk.sqrt();
        let err = temp5 * (self.g[k] - self.g[kp1]);
        erk = temp5 * self.sig[kp1] * GSTR[k - 1];
        let mut knew = k;
        if k >= 3 {
            if erkm1.max(erkm2) <= erk {
                knew = k - 1;
            }
        } else if k == 2 && erkm1 <= 0.5 * erk {
            knew = 1;
        }
        Estimates { erkm1, erk, err, knew }
    }

    /// Block 3 of STEP, an unsuccessful step: x, φ, ψ restored, h lowered (k = 1 from the third); true on a crash.
    fn reject(&mut self, xold: f64, est: &Estimates, p5eps: f64, ifail: &mut u32, stats: &mut Stats, opts: &Options) -> bool {
        let n = self.n;
        let k = self.k;
        let fouru = 4.0 * f64::EPSILON;
        let mut knew = est.knew;
        stats.rejected += 1;
        self.phase1 = false;
        self.x = xold;
        for i in 1..=k {
            let temp1 = 1.0 / self.beta[i];
            for l in 0..n {
                self.phi[i * n + l] = temp1 * (self.ph(i, l) - self.ph(i + 1, l));
            }
        }
        if k >= 2 {
            for i in 2..=k {
                self.psi[i - 1] = self.psi[i] - self.h;
            }
        }
        *ifail += 1;
        let mut temp2 = 0.5;
        if *ifail >= 3 {
            if *ifail > 3 && p5eps < 0.25 * est.erk {
                temp2 = (p5eps / est.erk).sqrt();
            }
            knew = 1;
        }
        self.h *= temp2;
        self.k = knew;
        self.h.abs() < fouru * self.x.abs() || self.h.abs() < opts.h_min
    }

    /// Block 4 of STEP: correct at order k+1 (local extrapolation), evaluate, update the differences.
    fn correct<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, y: &mut [f64], stats: &mut Stats) -> Result<(), IntegrationError> {
        let n = self.n;
        let k = self.k;
        let (kp1, kp2) = (k + 1, k + 2);
        self.kold = k;
        self.hold = self.h;
        let temp1 = self.h * self.g[kp1];
        for l in 0..n {
            y[l] = self.p[l] + temp1 * (self.yp[l] - self.ph(1, l));
        }
        sys.rhs(self.x, y, &mut self.yp);
        stats.rhs_evaluations += 1;
        if !all_finite(y) || !all_finite(&self.yp) {
            return Err(IntegrationError::NonFinite { t: self.x, step: stats.steps + 1 });
        }
        for l in 0..n {
            let d = self.yp[l] - self.ph(1, l);
            self.phi[kp1 * n + l] = d;
            self.phi[kp2 * n + l] = d - self.ph(kp2, l);
        }
        for i in 1..=k {
            for l in 0..n {
                self.phi[i * n + l] += self.ph(kp1, l);
            }
        }
        stats.steps += 1;
        stats.last_step = self.h.abs();
        stats.last_order = k as u32;
        Ok(())
    }

    /// Block 4 of STEP after the step: the order for the next step (raise, lower or keep) and its h.
    fn next_order_and_step(&mut self, est: &Estimates, p5eps: f64, opts: &Options) {
        let n = self.n;
        let k = self.k;
        let (kp1, kp2) = (k + 1, k + 2);
        let ns = self.ns;
        let absh = self.h.abs();
        let fouru = 4.0 * f64::EPSILON;
        let (knew, erkm1, mut erk) = (est.knew, est.erkm1, est.erk);
        let mut erkp1 = 0.0f64;
        if knew + 1 == k || k == self.kmax {
            self.phase1 = false;
        }
        // decide the order: raise (450), lower (455) or keep (460)
        #[derive(PartialEq)]
        enum Ord3 {
            Raise,
            Lower,
            Keep,
        }
        let decision = if self.phase1 {
            Ord3::Raise
        } else if knew + 1 == k {
            Ord3::Lower
        } else if kp1 > ns {
            Ord3::Keep
        } else {
            for l in 0..n {
                erkp1 += (self.ph(kp2, l) / self.wt[l]).powi(2);
            }
            erkp1 = absh * GSTR[kp1 - 1] * erkp1.sqrt();
            if k > 1 {
                if erkm1 <= erk.min(erkp1) {
                    Ord3::Lower
                } else if erkp1 >= erk || k == self.kmax {
                    Ord3::Keep
                } else {
                    Ord3::Raise
                }
            } else if erkp1 >= 0.5 * erk {
                Ord3::Keep
            } else {
                Ord3::Raise
            }
        };
        match decision {
            Ord3::Raise => {
                self.k = kp1;
                erk = erkp1;
            }
            Ord3::Lower => {
                self.k = k - 1;
                erk = erkm1;
            }
            Ord3::Keep => {}
        }
        // step size for the next step
        let mut hnew = self.h + self.h;
        if !(self.phase1 || p5eps >= erk * 2f64.powi(self.k as i32 + 1)) {
            hnew = self.h;
            if p5eps < erk {
                let r = (p5eps / erk).powf(1.0 / (self.k + 1) as f64);
                hnew = absh * 0.5f64.max(0.9f64.min(r));
                hnew = hnew.max(fouru * self.x.abs()) * self.h.signum();
            }
        }
        if hnew.abs() > opts.h_max {
            hnew = opts.h_max * hnew.signum();
        }
        self.h = hnew;
    }
}

impl Integrator for ShampineGordon {
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let mut run = Run::new(t0, t1, opts, 1);
        if run.is_empty() {
            return Ok(run.stats);
        }
        let (n, dir) = (y.len(), run.dir);
        let fixed = crate::integrators::optional_steps(opts)?;
        let kmax = opts.max_order.unwrap_or(if fixed.is_some() { 4 } else { 12 });
        if !(1..=12).contains(&kmax) {
            return Err(IntegrationError::InvalidOption(format!("max_order {kmax} outside 1..=12")));
        }
        let mut st = Step::new(n, kmax);
        st.x = t0;
        sys.rhs(t0, y, &mut st.yp);
        run.stats.rhs_evaluations += 1;

        if let Some(kf) = fixed {
            return fixed_run(&mut st, sys, t0, t1, y, kf, opts, run.stats);
        }

        if !(opts.rtol >= 0.0 && opts.atol >= 0.0 && opts.rtol.max(opts.atol) > 0.0) {
            return Err(IntegrationError::InvalidOption("rtol and atol must be non-negative, one positive".into()));
        }
        let mut eps = opts.rtol.max(opts.atol);
        let (releps, abseps) = (opts.rtol / eps, opts.atol / eps);
        let update_wt = |st: &mut Step, y: &[f64]| -> bool {
            for l in 0..n {
                st.wt[l] = releps * y[l].abs() + abseps;
                if st.wt[l] <= 0.0 {
                    return false;
                }
            }
            true
        };
        if !update_wt(&mut st, y) {
            return Err(IntegrationError::InvalidOption("a component is zero with atol = 0 (pure relative test)".into()));
        }
        st.start(eps, t0, t1, opts);
        loop {
            // shorten the step that would pass t1 (see the module docs)
            let rem = t1 - st.x;
            // (as DOPRI5 does, a step within 1 % of the remaining distance is stretched to
            // it, so no sliver of a step is left at the end)
            let final_x = if (1.01 * st.h - rem) * dir >= 0.0 {
                st.h = rem;
                Some(t1)
            } else {
                None
            };
            match st.step(sys, y, &mut eps, false, final_x, &mut run.stats, opts)? {
                Outcome::Crash => return Err(IntegrationError::StepTooSmall { t: st.x, h: st.h.abs(), rule: RULE_TOO_SMALL }),
                Outcome::Done => {}
            }
            if st.x == t1 {
                return Ok(run.stats);
            }
            if !update_wt(&mut st, y) {
                return Err(IntegrationError::InvalidOption("a component became zero with atol = 0".into()));
            }
        }
    }
}

/// Fixed-step, fixed-order run (see the module docs).
#[allow(clippy::too_many_arguments)]
fn fixed_run<S: OdeSystem + ?Sized>(
    st: &mut Step,
    sys: &mut S,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    kf: u64,
    opts: &Options,
    mut stats: Stats,
) -> Result<Stats, IntegrationError> {
    let n = st.n;
    let k = st.kmax;
    let h = (t1 - t0) / kf as f64;
    let mut rk = Rk4Work::new(n);
    // f history for the differences: fb[j] = f at x_j, j = 0..=k
    let mut fb = vec![0.0; (k + 1) * n];
    fb[..n].copy_from_slice(&st.yp);
    let nrk = (k as u64).min(kf);
    for j in 0..nrk {
        check_budget(&stats, opts, t0 + j as f64 * h)?;
        let t = t0 + j as f64 * h;
        let tn = if j + 1 == kf { t1 } else { t0 + (j + 1) as f64 * h };
        let (prev, rest) = fb.split_at_mut((j as usize + 1) * n);
        rk.step(sys, t, tn - t, y, &prev[j as usize * n..], &mut stats);
        stats.steps += 1;
        stats.last_step = h.abs();
        stats.last_order = 4;
        if !all_finite(y) {
            return Err(IntegrationError::NonFinite { t: tn, step: stats.steps });
        }
        if j + 1 < kf {
            sys.rhs(tn, y, &mut rest[..n]);
            stats.rhs_evaluations += 1;
        }
    }
    if kf <= k as u64 {
        return Ok(stats);
    }
    // backward differences of f at x_k: φ_i = ∇^{i−1} f_k, i = 1..=k+1
    for i in 1..=k + 1 {
        // ∇^{i-1} f_k = Σ_j (−1)^j C(i−1, j) f_{k−j}
        let mut c = 1.0f64;
        for l in 0..n {
            st.phi[i * n + l] = 0.0;
        }
        for j in 0..i {
            let sgn = if j % 2 == 0 { 1.0 } else { -1.0 };
            for l in 0..n {
                st.phi[i * n + l] += sgn * c * fb[(k - j) * n + l];
            }
            c = c * (i - 1 - j) as f64 / (j + 1) as f64;
        }
    }
    for (i, psi) in st.psi.iter_mut().enumerate() {
        *psi = i as f64 * h;
    }
    st.k = k;
    st.kold = k;
    st.hold = 0.0; // forces ns = 1: coefficients computed from the constant-step ψ
    st.ns = 0;
    st.h = h;
    st.phase1 = false;
    st.x = t0 + k as f64 * h;
    st.wt.iter_mut().for_each(|w| *w = 1.0);
    let mut eps = f64::INFINITY;
    for j in k as u64..kf {
        let final_x = if j + 1 == kf { Some(t1) } else { Some(t0 + (j + 1) as f64 * h) };
        match st.step(sys, y, &mut eps, true, final_x, &mut stats, opts)? {
            Outcome::Crash => return Err(IntegrationError::StepTooSmall { t: st.x, h: h.abs(), rule: RULE_TOO_SMALL }),
            Outcome::Done => {}
        }
    }
    Ok(stats)
}
