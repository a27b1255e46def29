//! Adams-Bashforth-Moulton of order 4 in PECE form, started by classic RK4.
//!
//! F. R. Moulton, *New Methods in Exterior Ballistics* (1926); Lambert, *Computational
//! Methods in Ordinary Differential Equations* (1973) §3.11; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, III.1. The paper's "ABM" (Gaonkar et al. 1979) is this scheme:
//!
//! * P: y* = y_n + h/24 (55 f_n − 59 f_{n−1} + 37 f_{n−2} − 9 f_{n−3})  (AB4)
//! * E: f* = f(x_{n+1}, y*)
//! * C: y_{n+1} = y_n + h/24 (9 f* + 19 f_n − 5 f_{n−1} + f_{n−2})  (AM4, 3-step)
//! * E: f_{n+1} = f(x_{n+1}, y_{n+1})
//!
//! Two evaluations per PECE step; the first three steps are classic RK4 (with step control,
//! 10 evaluations each and f at the new point; at fixed steps 4), plus f₀.
//!
//! # Step control (ours; the 1970s ABM runs used fixed steps)
//! With `fixed_steps = Some(K)` (K ≥ 4; fewer steps are all RK4): K equal steps, no control.
//! Otherwise every step is error-controlled, the RK4 steps included:
//! * PECE steps: the local error of the corrector is estimated by Milne's device,
//!   est = (19/270)·‖y_{n+1} − y*‖, in the RMS norm with scale atol + rtol·max(|y_n|, |y_{n+1}|).
//! * RK4 steps (the three that start or restart the method, and those that finish the
//!   interval): step doubling, one step of h against two of h/2, est = ‖y_{h/2,h/2} − y_h‖/15
//!   in the same norm (Richardson: the two-half-step value's local error); the two-half-step
//!   value is kept. 10 evaluations per RK4 step (3 + 3 + 1 + 3), f at the new point
//!   aside.
//! * est > 1 → the step is rejected, h ← h·max(0.2, 0.9 est^(−1/5)) and the method restarts
//!   (three RK4 steps) from y_n.
//! * After at least 4 PECE steps with 0.9 est^(−1/5) ≥ 2 the step grows by that factor (at
//!   most 4) and the method restarts. The restart's RK4 steps are tested like any other, so
//!   a step that has grown past what RK4 can take (its stability limit, |hλ| ≈ 2.8, on a
//!   well-damped problem whose PECE estimate has gone quiet) is rejected there instead of
//!   being taken blind.
//! * The starting step is Hairer's heuristic (or `h_init`). When at most 4 steps of the
//!   current h remain, the rest is covered by tested RK4 steps of equal length no longer
//!   than h, so the end is exactly t1.
//!
//! Reads rtol, atol, h_init, h_min, h_max, fixed_steps, max_steps, max_rhs, deadline.

use crate::integrators::rk::{erk, rk4};
use crate::integrators::{all_finite, check_budget, initial_step, StartNorm, IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Run, Stats};

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "ABM4 stops when its step falls below h_min or to 4 ulps of t";

pub const INFO: MethodInfo = MethodInfo {
    name: "abm4",
    family: "Adams-Bashforth-Moulton predictor-corrector (PECE), RK4 start",
    order: "4",
    convergence_order: 4,
    adaptive: true,
    linear_only: false,
    source: "Moulton (1926); Lambert (1973) 3.11; Hairer, Norsett & Wanner, Solving ODEs I, III.1",
    reads: &[crate::integrators::Opt::Rtol, crate::integrators::Opt::Atol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMin, crate::integrators::Opt::HMax, crate::integrators::Opt::FixedSteps],
};

/// ABM4 PECE.
pub struct Abm4;

/// The classic RK4 step (the tableau of `rk4.rs` on the shared kernel) for the starts and
/// finishing steps of ABM4, DIFSUB and DE/STEP, with its work space.
pub(crate) struct Rk4Work {
    rk: erk::Work,
}

impl Rk4Work {
    pub(crate) fn new(n: usize) -> Self {
        Rk4Work { rk: erk::Work::new(&rk4::TABLEAU, n) }
    }

    /// Step doubling: RK4 over h into `big`, two RK4 steps of h/2 over y in place (f(t, y)
    /// given, `fmid` receives f at the midpoint); returns the RMS norm of the local-error
    /// estimate (y − big)/15 with scale atol + rtol·max(|y_old|, |y_new|). Ten evaluations.
    #[allow(clippy::too_many_arguments)]
    fn doubled<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        y: &mut [f64],
        f: &[f64],
        big: &mut [f64],
        fmid: &mut [f64],
        old: &mut [f64],
        opts: &Options,
        stats: &mut Stats,
    ) -> f64 {
        let n = y.len();
        old.copy_from_slice(y);
        big.copy_from_slice(y);
        self.step(sys, t, h, big, f, stats);
        self.step(sys, t, 0.5 * h, y, f, stats);
        sys.rhs(t + 0.5 * h, y, fmid);
        stats.rhs_evaluations += 1;
        self.step(sys, t + 0.5 * h, 0.5 * h, y, fmid, stats);
        let mut est = 0.0;
        for i in 0..n {
            let sc = opts.atol + opts.rtol * old[i].abs().max(y[i].abs());
            let e = (y[i] - big[i]) / 15.0 / sc;
            est += e * e;
        }
        (est / n as f64).sqrt()
    }

    /// One classic RK4 step from (t, y) with f = f(t, y) given; y is advanced in place.
    /// Three evaluations.
    pub(crate) fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, h: f64, y: &mut [f64], f: &[f64], stats: &mut Stats) {
        self.rk.k0_mut().copy_from_slice(f);
        self.rk.stages(&rk4::TABLEAU, sys, t, h, t + h, y);
        y.copy_from_slice(self.rk.ynew());
        stats.rhs_evaluations += 3;
    }
}

impl Integrator for Abm4 {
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
        let fixed = crate::integrators::optional_steps(opts)?;
        if fixed.is_none() && !(opts.rtol > 0.0 || opts.atol > 0.0) {
            return Err(IntegrationError::InvalidOption("rtol or atol must be positive".into()));
        }
        let mut rk = Rk4Work::new(n);
        // f history: fh[j] = f_{n-j} (rotated by index)
        let mut fh = vec![0.0; 4 * n];
        let mut head = 0usize; // slot of f_n
        let slot = |head: usize, back: usize| ((head + 4 - back) % 4) * n;
        let (mut yp, mut fp, mut yc) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut t = t0;
        sys.rhs(t, y, &mut fh[0..n]);
        run.stats.rhs_evaluations += 1;
        let mut h = match (fixed, opts.h_init) {
            (Some(k), _) => (t1 - t0).abs() / k as f64,
            (None, Some(h)) if h > 0.0 => h.min(opts.h_max),
            _ => {
                let f0 = fh[0..n].to_vec();
                initial_step(sys, t, y, &f0, dir, StartNorm::Rms { order: 4 }, opts, &mut yp, &mut fp, &mut run.stats)
            }
        };
        if let Some(k) = fixed {
            return fixed_run(sys, t0, t1, y, k, &mut rk, &mut fh, &mut yp, &mut fp, &mut yc, opts, run.stats);
        }
        let mut valid = 1usize; // equally spaced f values in the history
        let mut since_change = 0u64;
        loop {
            run.budget(t)?;
            let remaining = (t1 - t) * dir;
            if remaining <= 0.0 {
                return Ok(run.stats);
            }
            if h < opts.h_min || h <= 4.0 * f64::EPSILON * t.abs() {
                return Err(IntegrationError::StepTooSmall { t, h, rule: RULE_TOO_SMALL });
            }
            let finishing = remaining <= 4.0 * h * (1.0 + 1e-12);
            if finishing || valid < 4 {
                // A tested RK4 step: (re)start, or equal steps no longer than h to t1.
                let (hs, last) = if finishing {
                    let m = (remaining / h * (1.0 - 1e-12)).ceil().max(1.0);
                    (remaining / m, m == 1.0)
                } else {
                    (h, false)
                };
                let s0 = slot(head, 0);
                let est = rk.doubled(sys, t, dir * hs, y, &fh[s0..s0 + n], &mut yc, &mut fp, &mut yp, opts, &mut run.stats);
                if est.is_nan() || !all_finite(y) {
                    return Err(IntegrationError::NonFinite { t: t + dir * hs, step: run.stats.steps + 1 });
                }
                if est > 1.0 {
                    // Rejected: back to y_n, smaller step, restart.
                    y.copy_from_slice(&yp);
                    run.stats.rejected += 1;
                    h = hs * (0.9 * est.powf(-0.2)).max(0.2);
                    valid = 1;
                    since_change = 0;
                    continue;
                }
                t = if last { t1 } else { t + dir * hs };
                run.stats.accepted(t, hs, y)?;
                if last {
                    return Ok(run.stats);
                }
                head = (head + 1) % 4;
                let s0 = slot(head, 0);
                sys.rhs(t, y, &mut fh[s0..s0 + n]);
                run.stats.rhs_evaluations += 1;
                if finishing {
                    // The finishing steps have length hs ≤ h; the history no longer matters.
                    h = hs;
                    valid = 1;
                } else {
                    valid += 1;
                }
                continue;
            }
            // PECE
            let hs = dir * h;
            let tn = t + hs;
            pece_predict(&fh, head, n, hs, y, &mut yp);
            sys.rhs(tn, &yp, &mut fp);
            pece_correct(&fh, head, n, hs, y, &fp, &mut yc);
            run.stats.rhs_evaluations += 1;
            if !all_finite(&yc) {
                return Err(IntegrationError::NonFinite { t: tn, step: run.stats.steps + 1 });
            }
            let mut est = 0.0;
            for i in 0..n {
                let sc = opts.atol + opts.rtol * y[i].abs().max(yc[i].abs());
                let e = 19.0 / 270.0 * (yc[i] - yp[i]) / sc;
                est += e * e;
            }
            est = (est / n as f64).sqrt();
            if est > 1.0 {
                run.stats.rejected += 1;
                h *= (0.9 * est.powf(-0.2)).max(0.2);
                h = h.min(opts.h_max);
                valid = 1;
                since_change = 0;
                continue;
            }
            y.copy_from_slice(&yc);
            head = (head + 1) % 4;
            let s0 = slot(head, 0);
            sys.rhs(tn, y, &mut fh[s0..s0 + n]);
            run.stats.rhs_evaluations += 1;
            since_change += 1;
            run.stats.last_step = h.abs();
            if since_change >= 4 {
                let grow = 0.9 * est.max(1e-300).powf(-0.2);
                if grow >= 2.0 && h < opts.h_max {
                    h = (h * grow.min(4.0)).min(opts.h_max);
                    valid = 1;
                    since_change = 0;
                }
            }
            t = tn;
            run.stats.steps += 1;
        }
    }
}

/// AB4 predictor y* = y_n + h/24 (55 f_n − 59 f_{n−1} + 37 f_{n−2} − 9 f_{n−3}).
fn pece_predict(fh: &[f64], head: usize, n: usize, hs: f64, y: &[f64], yp: &mut [f64]) {
    let slot = |back: usize| ((head + 4 - back) % 4) * n;
    let (f0, f1, f2, f3) = (slot(0), slot(1), slot(2), slot(3));
    for i in 0..n {
        yp[i] = y[i] + hs / 24.0 * (55.0 * fh[f0 + i] - 59.0 * fh[f1 + i] + 37.0 * fh[f2 + i] - 9.0 * fh[f3 + i]);
    }
}

/// AM4 corrector y_{n+1} = y_n + h/24 (9 f* + 19 f_n − 5 f_{n−1} + f_{n−2}).
fn pece_correct(fh: &[f64], head: usize, n: usize, hs: f64, y: &[f64], fp: &[f64], yc: &mut [f64]) {
    let slot = |back: usize| ((head + 4 - back) % 4) * n;
    let (f0, f1, f2) = (slot(0), slot(1), slot(2));
    for i in 0..n {
        yc[i] = y[i] + hs / 24.0 * (9.0 * fp[i] + 19.0 * fh[f0 + i] - 5.0 * fh[f1 + i] + fh[f2 + i]);
    }
}

/// K equal steps without error control: three RK4 steps, then PECE (all RK4 when K < 4).
#[allow(clippy::too_many_arguments)]
fn fixed_run<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    k: u64,
    rk: &mut Rk4Work,
    fh: &mut [f64],
    yp: &mut [f64],
    fp: &mut [f64],
    yc: &mut [f64],
    opts: &Options,
    mut stats: Stats,
) -> Result<Stats, IntegrationError> {
    let n = y.len();
    let hs = (t1 - t0) / k as f64;
    let mut head = 0usize;
    let slot = |head: usize| head * n;
    let mut t = t0;
    for j in 0..k {
        check_budget(&stats, opts, t)?;
        let tn = if j + 1 == k { t1 } else { t0 + (j + 1) as f64 * hs };
        if j < 3 || k < 4 {
            let s0 = slot(head);
            rk.step(sys, t, hs, y, &fh[s0..s0 + n], &mut stats);
        } else {
            pece_predict(fh, head, n, hs, y, yp);
            sys.rhs(tn, yp, fp);
            pece_correct(fh, head, n, hs, y, fp, yc);
            stats.rhs_evaluations += 1;
            y.copy_from_slice(yc);
        }
        t = tn;
        stats.accepted(t, hs.abs(), y)?;
        // As the package's PECE loop does, every step but a final RK4-only one evaluates f.
        if j + 1 < k || k >= 4 {
            head = (head + 1) % 4;
            let s0 = slot(head);
            sys.rhs(t, y, &mut fh[s0..s0 + n]);
            stats.rhs_evaluations += 1;
        }
    }
    Ok(stats)
}
