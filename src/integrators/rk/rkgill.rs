//! Runge-Kutta-Gill with step doubling, as IBM SSP DRKGS (the rotor community's workhorse
//! of the 1970s).
//!
//! S. Gill, "A process for the step-by-step integration of differential equations in an
//! automatic digital computing machine", Proc. Cambridge Philos. Soc. 47 (1951) 96-108;
//! IBM System/360 Scientific Subroutine Package, subroutine DRKGS (H20-0205). Behaviour
//! restated in `docs/numerics.md` §3 and checked against a public transcription of the
//! Fortran.
//!
//! # The formula
//! Gill's fourth-order method, in Butcher form
//! ```text
//!  0   |
//!  1/2 | 1/2
//!  1/2 | (√2−1)/2   1−√2/2
//!  1   | 0          −√2/2     1+√2/2
//!  ----+-------------------------------------------
//!      | 1/6        (2−√2)/6  (2+√2)/6   1/6
//! ```
//! is evaluated in the SSP's storage-saving, round-off-compensating form: with an
//! accumulator q, for stage j = 1..4, r1 = h·f, r2 = A_j (r1 − B_j q), y ← y + r2,
//! q ← q + 3 r2 − C_j r1 (A = ½, 1−1/√2, 1+1/√2, 1/6; B = 2, 1, 1, 2; C = ½, 1−1/√2,
//! 1+1/√2, ½). q is carried from step to step (Gill's compensation of the rounding of y)
//! and restored with y when a step is redone.
//!
//! # The control (DRKGS)
//! * The tolerance ε is `Options::rtol` (PRMT(4)); `atol` is not read. The test is the
//!   **absolute weighted 1-norm** δ = Σ a_i |ŷ_i − y_i| / 15 with weights a_i from
//!   `Options::weights` (DERY on entry; the SSP documents "sum must be 1"), default 1/N.
//! * Each attempt takes one Gill step of the "big" step H (→ ŷ) and two of H/2 (→ y).
//!   Accept if δ ≤ ε, keeping the two half-step values (no Richardson extrapolation).
//!   Otherwise the first half step's value becomes the new ŷ, the sub-step is halved and the
//!   pair is redone (7 evaluations); after 10 bisections of the initial sub-step
//!   (IHLF = 11) the integration stops with [`IntegrationError::StepTooSmall`].
//! * The sub-step starts at h0 = `Options::h_init` (PRMT(3); our default, the package had
//!   none: (t1 − t0)/16) and never exceeds it. It doubles after an accepted pair when it is
//!   below h0, δ ≤ ε/50 and the current point lies on the grid of the doubled big step
//!   (SSP's even-ISTEP rule, here kept as a count of sub-steps from t0).
//! * The last big step is shortened to end exactly at t1 (SSP's IEND flag); a rejection
//!   clears the flag.
//! * Cost: 11 evaluations per accepted pair (3 for the big step, 3 + 1 + 3 for the halves,
//!   1 at the end). [`Stats::steps`] counts accepted half steps (two per pair, the points
//!   DRKGS hands to OUTP), [`Stats::rejected`] and [`Stats::halvings`] count redone pairs,
//!   [`Stats::doublings`] the doublings.
//!
//! With `Options::fixed_steps = Some(K)`: K Gill steps of (t1 − t0)/K, control off,
//! 4 evaluations per step.

use crate::integrators::{all_finite, IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Run, Stats};
use std::f64::consts::FRAC_1_SQRT_2;

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "DRKGS may halve its initial step h0 only ten times (IHLF = 11); a smaller h_init helps";

pub const INFO: MethodInfo = MethodInfo {
    name: "rkgill",
    family: "Runge-Kutta (one-step), step doubling",
    order: "4",
    convergence_order: 4,
    adaptive: true,
    linear_only: false,
    source: "S. Gill, Proc. Camb. Phil. Soc. 47 (1951) 96-108; IBM SSP DRKGS (H20-0205)",
    reads: &[crate::integrators::Opt::Rtol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMax, crate::integrators::Opt::FixedSteps, crate::integrators::Opt::Weights],
};

/// The SSP's stage constants A_j, B_j, C_j of the storage-saving form.
const GA: [f64; 4] = [0.5, 1.0 - FRAC_1_SQRT_2, 1.0 + FRAC_1_SQRT_2, 1.0 / 6.0];
const GB: [f64; 4] = [2.0, 1.0, 1.0, 2.0];
const GC: [f64; 4] = [0.5, 1.0 - FRAC_1_SQRT_2, 1.0 + FRAC_1_SQRT_2, 0.5];

/// Bisections of the initial sub-step after which DRKGS gives up (IHLF = 11).
const MAX_BISECTIONS: i32 = 10;

/// Runge-Kutta-Gill, DRKGS control.
pub struct RungeKuttaGill;

/// One Gill step of size h from (t, y) in the SSP form. On entry `f` = f(t, y); on exit it
/// holds the last stage's derivative (as DERY does in DRKGS), not f at the new point.
/// Three evaluations.
#[inline]
pub(crate) fn gill_step<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t: f64,
    h: f64,
    y: &mut [f64],
    q: &mut [f64],
    f: &mut [f64],
    stats: &mut Stats,
) {
    let n = y.len();
    for j in 0..4 {
        let (aj, bj, cj) = (GA[j], GB[j], GC[j]);
        for i in 0..n {
            let r1 = h * f[i];
            let r2 = aj * (r1 - bj * q[i]);
            y[i] += r2;
            q[i] += 3.0 * r2 - cj * r1;
        }
        match j {
            0 | 1 => sys.rhs(t + 0.5 * h, y, f),
            2 => sys.rhs(t + h, y, f),
            _ => {}
        }
    }
    stats.rhs_evaluations += 3;
}

impl Integrator for RungeKuttaGill {
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let run = Run::new(t0, t1, opts, 4);
        if run.is_empty() {
            return Ok(run.stats);
        }
        let n = y.len();
        if let Some(k) = opts.fixed_steps {
            let (mut f, mut q) = (vec![0.0; n], vec![0.0; n]);
            return run.fixed_steps(k, y, |t, h, _tn, y| {
                sys.rhs(t, y, &mut f);
                let mut st = Stats::default();
                gill_step(sys, t, h, y, &mut q, &mut f, &mut st);
                1 + st.rhs_evaluations
            });
        }
        drkgs(run, sys, y)
    }
}

/// DRKGS's adaptive run: pairs of Gill steps against one of twice the size, halving and
/// doubling (this module's documentation).
fn drkgs<S: OdeSystem + ?Sized>(mut run: Run, sys: &mut S, y: &mut [f64]) -> Result<Stats, IntegrationError> {
    let n = y.len();
    let (t0, t1, dir, opts) = (run.t0, run.t1, run.dir, run.opts);
    let (mut f, mut q) = (vec![0.0; n], vec![0.0; n]);
    let eps = opts.rtol;
    if eps.is_nan() || eps <= 0.0 {
        return Err(IntegrationError::InvalidOption(format!("rkgill needs rtol > 0 (got {eps})")));
    }
    // Weights a_i / 15 (DRKGS folds the 1/15 into the stored weights, AUX(8,·)).
    let mut wt = vec![1.0 / (15.0 * n as f64); n];
    if let Some(w) = &opts.weights {
        if w.len() != n {
            return Err(IntegrationError::InvalidOption(format!(
                "rkgill: {} weights given for {} components",
                w.len(),
                n
            )));
        }
        for i in 0..n {
            wt[i] = w[i] / 15.0;
        }
    }
    let h0 = opts.h_init.unwrap_or((t1 - t0).abs() / 16.0).abs().min(opts.h_max);
    if h0.is_nan() || h0 <= 0.0 {
        return Err(IntegrationError::InvalidOption(format!("rkgill needs h_init > 0 (got {h0})")));
    }

    // State at the start of the current pair: y, f(t, y), q (AUX(1..3,·)).
    let mut ys = y.to_vec();
    let mut fs = vec![0.0; n];
    let mut qs = vec![0.0; n];
    let mut yhat = vec![0.0; n];
    let mut ymid = vec![0.0; n];
    let mut t = t0;
    sys.rhs(t, &ys, &mut fs);
    run.stats.rhs_evaluations += 1;

    // Sub-step h (the accepted step) and IHLF = bisections of h0 it has undergone.
    let mut h = h0;
    let mut ihlf: i32 = 0;
    // Sub-steps of the current size from t0 to t (DRKGS's ISTEP, in sub-step units).
    let mut pos: u64 = 0;
    loop {
        // IEND: shorten the big step to end at t1 (DRKGS sets its H to xend − x, so the
        // sub-step itself shrinks and stays so if the pair is then redone).
        let mut iend = false;
        if run.reaches(t, 2.0 * h) {
            h = 0.5 * (t1 - t).abs();
            iend = true;
        }
        run.budget(t)?;
        // One Gill step over the big step gives ŷ.
        yhat.copy_from_slice(&ys);
        f.copy_from_slice(&fs);
        q.copy_from_slice(&qs);
        gill_step(sys, t, 2.0 * dir * h, &mut yhat, &mut q, &mut f, &mut run.stats);
        let delta = loop {
            // Two half steps from the start, f evaluated at the midpoint in between.
            y.copy_from_slice(&ys);
            f.copy_from_slice(&fs);
            q.copy_from_slice(&qs);
            gill_step(sys, t, dir * h, y, &mut q, &mut f, &mut run.stats);
            let tm = t + dir * h;
            sys.rhs(tm, y, &mut f);
            run.stats.rhs_evaluations += 1;
            ymid.copy_from_slice(y);
            let te = if iend { t1 } else { tm + dir * h };
            gill_step(sys, tm, te - tm, y, &mut q, &mut f, &mut run.stats);
            let mut delta = 0.0;
            for i in 0..n {
                delta += wt[i] * (yhat[i] - y[i]).abs();
            }
            if !delta.is_finite() {
                return Err(IntegrationError::NonFinite { t, step: run.stats.steps + 1 });
            }
            if delta <= eps {
                break delta;
            }
            // Reject: the first half step is the one-step value over the halved pair.
            if ihlf >= MAX_BISECTIONS {
                return Err(IntegrationError::StepTooSmall { t, h, rule: RULE_TOO_SMALL });
            }
            run.stats.rejected += 1;
            run.stats.halvings += 1;
            run.budget(t)?;
            std::mem::swap(&mut yhat, &mut ymid);
            ihlf += 1;
            pos *= 2;
            h *= 0.5;
            iend = false;
        };
        // Accept the pair (DRKGS hands the midpoint and the end to OUTP); f at the new
        // point starts the next pair.
        t = if iend { t1 } else { t + 2.0 * dir * h };
        sys.rhs(t, y, &mut f);
        run.stats.rhs_evaluations += 1;
        if !all_finite(y) || !all_finite(&f) {
            return Err(IntegrationError::NonFinite { t, step: run.stats.steps + 2 });
        }
        ys.copy_from_slice(y);
        fs.copy_from_slice(&f);
        qs.copy_from_slice(&q);
        run.stats.steps += 2;
        run.stats.last_step = h;
        if iend {
            return Ok(run.stats);
        }
        pos += 2;
        // Double when below h0, well inside the tolerance and on the coarser grid.
        if ihlf > 0 && delta <= 0.02 * eps && pos % 4 == 0 {
            ihlf -= 1;
            pos /= 2;
            h *= 2.0;
            run.stats.doublings += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Lin2;
    impl OdeSystem for Lin2 {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1] * (1.0 + 0.3 * t.sin());
            dy[1] = -y[0] + 0.1 * y[1] * y[1];
        }
    }

    /// The SSP form with q = 0 equals Gill's Butcher tableau to rounding.
    #[test]
    fn ssp_form_is_gills_tableau() {
        let s2 = std::f64::consts::SQRT_2;
        let a = [
            [0.0, 0.0, 0.0],
            [0.5, 0.0, 0.0],
            [(s2 - 1.0) / 2.0, 1.0 - s2 / 2.0, 0.0],
            [0.0, -s2 / 2.0, 1.0 + s2 / 2.0],
        ];
        let b = [1.0 / 6.0, (2.0 - s2) / 6.0, (2.0 + s2) / 6.0, 1.0 / 6.0];
        let c = [0.0, 0.5, 0.5, 1.0];
        let (t, h) = (0.3, 0.25);
        let y0 = [0.7, -0.4];
        let mut sys = Lin2;
        let mut k = [[0.0; 2]; 4];
        for s in 0..4 {
            let mut ys = y0;
            for j in 0..s {
                for i in 0..2 {
                    ys[i] += h * a[s][j] * k[j][i];
                }
            }
            let mut d = [0.0; 2];
            sys.rhs(t + c[s] * h, &ys, &mut d);
            k[s] = d;
        }
        let mut yb = y0;
        for s in 0..4 {
            for i in 0..2 {
                yb[i] += h * b[s] * k[s][i];
            }
        }
        let mut y = y0.to_vec();
        let mut q = vec![0.0; 2];
        let mut f = vec![0.0; 2];
        sys.rhs(t, &y, &mut f);
        let mut st = Stats::default();
        gill_step(&mut sys, t, h, &mut y, &mut q, &mut f, &mut st);
        for i in 0..2 {
            assert!((y[i] - yb[i]).abs() < 4e-16, "component {i}: {} vs {}", y[i], yb[i]);
        }
        assert_eq!(st.rhs_evaluations, 3);
    }

    /// 11 evaluations per accepted pair, plus the first; with a loose tolerance and
    /// h0 = T/4 the pair sequence is known exactly.
    #[test]
    fn evaluation_count_per_pair() {
        let mut y = vec![1.0, 0.0];
        let opts = Options { rtol: 1.0, h_init: Some(0.25), ..Options::default() };
        let st = RungeKuttaGill.integrate(&mut Lin2, 0.0, 1.0, &mut y, &opts).unwrap();
        assert_eq!(st.rejected, 0);
        assert_eq!(st.steps, 4);
        assert_eq!(st.rhs_evaluations, 1 + 2 * 11);
    }
}
