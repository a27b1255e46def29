//! Runge-Kutta-Fehlberg 4(5) as Watts & Shampine's RKF45 (Sandia, 1976).
//!
//! E. Fehlberg, "Low-order classical Runge-Kutta formulas with stepsize control and their
//! application to some heat transfer problems", NASA TR R-315 (1969); H. A. Watts &
//! L. F. Shampine, RKF45 (netlib/ode/rkf45.f), as printed in Forsythe, Malcolm & Moler,
//! *Computer Methods for Mathematical Computations* (1977) ch. 6. Restated in
//! `docs/numerics.md` §4.
//!
//! # The formula
//! ```text
//!  0     |
//!  1/4   | 1/4
//!  3/8   | 3/32        9/32
//!  12/13 | 1932/2197   −7200/2197  7296/2197
//!  1     | 439/216     −8          3680/513    −845/4104
//!  1/2   | −8/27       2           −3544/2565  1859/4104    −11/40
//!  ------+-------------------------------------------------------------------
//!  5th   | 16/135      0           6656/12825  28561/56430  −9/50    2/55
//!  4th   | 25/216      0           1408/2565   2197/4104    −1/5     0
//! ```
//! The fifth-order value is propagated (local extrapolation). Stage combinations are
//! written with the integer numerators of the Fortran (common denominators 2197, 4104,
//! 20520, 7618050, 752400), so the arithmetic follows the package's.
//!
//! # The control (RKF45 / RKFS)
//! * relerr = `Options::rtol`, floored at 2u + 1e-12 (u = 2^-53, the unit round-off RKF45
//!   finds by halving); abserr =
//!   `Options::atol`.
//! * Error test: max_i |e_i| / (relerr·(|y_i| + |y_new,i|)/2 + abserr) ≤ 1 with
//!   e = h(k1/360 − 128 k3/4275 − 2197 k4/75240 + k5/50 + 2 k6/55): relative to the
//!   **average magnitude** at both ends of the step, in the max norm.
//! * Failure: h ← s·h with s = 0.9/est^(1/5), at least 0.1; no growth on the step that
//!   follows a failure. Success: s = 0.9/est^(1/5), at most 5 (est ≤ 1.889568e-4).
//!   h is never below hmin = 26u|t|; a failure at hmin stops with
//!   [`IntegrationError::StepTooSmall`].
//! * Starting step (unless `Options::h_init`): h = |t1 − t0|, reduced to
//!   (tol_i/|f_i|)^(1/5) for every component with |f_i| h^5 > tol_i = relerr|y_i| + abserr,
//!   and at least 26u·max(|t|, |t1 − t|).
//! * Output point t1: if the remaining distance is below 2h, the step is set to half of it
//!   (if it exceeds h) or to all of it, so the last step ends exactly at t1.
//! * Six evaluations per accepted step (f at the new point is evaluated after acceptance;
//!   FSAL is not exploited), five per rejected one. The package's per-call limit
//!   maxnfe = 3000 is replaced by `Options::max_rhs`.
//!
//! With `Options::fixed_steps = Some(K)`: K steps of (t1 − t0)/K of the fifth-order
//! formula, control off.

use crate::integrators::rk::erk::{self, Attempt, Comb, Control, ErrorEstimate, Frac, Stage, Sum, Tableau, Work};
use crate::integrators::{IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Stats};

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "RKF45 stops when a failed step would go below 26u·|t| (or h_min)";

pub const INFO: MethodInfo = MethodInfo {
    name: "rkf45",
    family: "Runge-Kutta embedded pair, adaptive",
    order: "4(5)",
    convergence_order: 5,
    adaptive: true,
    linear_only: false,
    source: "Fehlberg, NASA TR R-315 (1969); Watts & Shampine RKF45 (1976), Forsythe, Malcolm & Moler (1977) ch. 6",
    reads: &[crate::integrators::Opt::Rtol, crate::integrators::Opt::Atol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMin, crate::integrators::Opt::HMax, crate::integrators::Opt::FixedSteps],
};

/// The rows of subroutine FEHL: integer numerators over each row's divisor, summed as the
/// Fortran groups them (stages k1..k6 are k[0..6]).
pub const TABLEAU: Tableau = Tableau {
    rows: &[
        Stage { c: Frac { p: 1.0, q: 4.0 }, arg: Comb { h: Frac { p: 1.0, q: 4.0 }, sum: Sum::Stage(0) } },
        Stage {
            c: Frac { p: 3.0, q: 8.0 },
            arg: Comb { h: Frac { p: 3.0, q: 32.0 }, sum: Sum::Grouped { w: &[1.0, 3.0], eval: row3 } },
        },
        Stage {
            c: Frac { p: 12.0, q: 13.0 },
            arg: Comb { h: Frac { p: 1.0, q: 2197.0 }, sum: Sum::Grouped { w: &[1932.0, -7200.0, 7296.0], eval: row4 } },
        },
        Stage {
            c: Frac::ONE,
            arg: Comb {
                h: Frac { p: 1.0, q: 4104.0 },
                sum: Sum::Grouped { w: &[8341.0, -32832.0, 29440.0, -845.0], eval: row5 },
            },
        },
        Stage {
            c: Frac::real(0.5),
            arg: Comb {
                h: Frac { p: 1.0, q: 20520.0 },
                sum: Sum::Grouped { w: &[-6080.0, 41040.0, -28352.0, 9295.0, -5643.0], eval: row6 },
            },
        },
    ],
    b: Comb {
        h: Frac { p: 1.0, q: 7618050.0 },
        sum: Sum::Grouped { w: &[902880.0, 0.0, 3953664.0, 3855735.0, -1371249.0, 277020.0], eval: fifth },
    },
    error: ErrorEstimate::Embedded {
        e: Sum::Grouped { w: &[-2090.0, 0.0, 22528.0, 21970.0, -15048.0, -27360.0], eval: difference },
        q: 752400.0,
        new_slope: false,
    },
    order: 5,
    end_stages_at_t1: false,
    fixed_end_at_tn: false,
};

fn row3(k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let (k0, k1) = (&k[0][..n], &k[1][..n]);
    for i in 0..n {
        out[i] = k0[i] + 3.0 * k1[i];
    }
}

fn row4(k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let (k0, k1, k2) = (&k[0][..n], &k[1][..n], &k[2][..n]);
    for i in 0..n {
        out[i] = 1932.0 * k0[i] + (7296.0 * k2[i] - 7200.0 * k1[i]);
    }
}

fn row5(k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let (k0, k1, k2, k3) = (&k[0][..n], &k[1][..n], &k[2][..n], &k[3][..n]);
    for i in 0..n {
        out[i] = (8341.0 * k0[i] - 845.0 * k3[i]) + (29440.0 * k2[i] - 32832.0 * k1[i]);
    }
}

fn row6(k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let (k0, k1, k2, k3, k4) = (&k[0][..n], &k[1][..n], &k[2][..n], &k[3][..n], &k[4][..n]);
    for i in 0..n {
        out[i] = (-6080.0 * k0[i] + (9295.0 * k3[i] - 5643.0 * k4[i])) + (41040.0 * k1[i] - 28352.0 * k2[i]);
    }
}

fn fifth(k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let (k0, k2, k3, k4, k5) = (&k[0][..n], &k[2][..n], &k[3][..n], &k[4][..n], &k[5][..n]);
    for i in 0..n {
        out[i] = (902880.0 * k0[i] + (3855735.0 * k3[i] - 1371249.0 * k4[i])) + (3953664.0 * k2[i] + 277020.0 * k5[i]);
    }
}

/// 752400/h times the local error estimate (RKFS's EE).
fn difference(k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let (k0, k2, k3, k4, k5) = (&k[0][..n], &k[2][..n], &k[3][..n], &k[4][..n], &k[5][..n]);
    for i in 0..n {
        out[i] = (-2090.0 * k0[i] + (21970.0 * k3[i] - 15048.0 * k4[i])) + (22528.0 * k2[i] - 27360.0 * k5[i]);
    }
}

/// RKFS's step control (this module's documentation).
struct Rkfs {
    h: f64,
    dir: f64,
    t1: f64,
    relerr: f64,
    abserr: f64,
    hmin: f64,
    hmax: f64,
    hfaild: bool,
    output: bool,
}

/// RKF45 computes eps by halving until 1 + eps = 1: the unit round-off 2^-53.
const U26: f64 = 26.0 * 0.5 * f64::EPSILON;

impl Control for Rkfs {
    fn start<S: OdeSystem + ?Sized>(
        &mut self,
        _tab: &Tableau,
        _sys: &mut S,
        t0: f64,
        t1: f64,
        y: &[f64],
        w: &mut Work,
        opts: &Options,
        _stats: &mut Stats,
    ) -> Result<(), IntegrationError> {
        let rer = 2.0 * (0.5 * f64::EPSILON) + 1e-12;
        self.relerr = opts.rtol.max(rer);
        self.abserr = opts.atol;
        if self.abserr.is_nan() || self.abserr < 0.0 {
            return Err(IntegrationError::InvalidOption(format!("rkf45 needs atol >= 0 (got {})", self.abserr)));
        }
        self.dir = (t1 - t0).signum();
        self.t1 = t1;
        self.hmax = opts.h_max;
        self.h = match opts.h_init {
            Some(h) if h > 0.0 => h.min(opts.h_max),
            _ => {
                let k1 = &w.k0_mut()[..];
                let dt = (t1 - t0).abs();
                let mut h = dt;
                let mut toln = 0.0;
                for i in 0..y.len() {
                    let tol = self.relerr * y[i].abs() + self.abserr;
                    if tol > 0.0 {
                        toln = tol;
                        let ypk = k1[i].abs();
                        if ypk * h.powi(5) > tol {
                            h = (tol / ypk).powf(0.2);
                        }
                    }
                }
                if toln <= 0.0 {
                    h = 0.0;
                }
                h.max(U26 * t0.abs().max(dt)).min(opts.h_max)
            }
        };
        Ok(())
    }

    fn attempt(&mut self, t: f64, _y: &[f64], retry: bool, _opts: &Options) -> Result<Attempt, IntegrationError> {
        if !retry {
            self.hfaild = false;
            self.hmin = U26 * t.abs();
            // Hit t1: take half the remaining distance if it is below 2h, all of it if below h.
            let dt = (self.t1 - t).abs();
            self.output = false;
            if dt < 2.0 * self.h {
                if dt > self.h {
                    self.h = 0.5 * dt;
                } else {
                    self.output = true;
                    self.h = dt;
                }
            }
        }
        let hs = self.dir * self.h;
        Ok(Attempt { hs, tnew: if self.output { self.t1 } else { t + hs }, last: self.output })
    }

    /// max_i |EE_i| / (|y_i| + |y_new,i| + 2·abserr/relerr), times h·(2/relerr)/752400.
    fn error(&mut self, tab: &Tableau, w: &Work, y: &[f64], _at: &Attempt, t: f64, stats: &Stats) -> Result<f64, IntegrationError> {
        let ErrorEstimate::Embedded { q, .. } = tab.error else { unreachable!("RKF45's tableau has an embedded pair") };
        let scale = 2.0 / self.relerr;
        let ae = scale * self.abserr;
        let mut eeoet: f64 = 0.0;
        for i in 0..y.len() {
            let et = y[i].abs() + w.ynew()[i].abs() + ae;
            if et.is_nan() {
                return Err(IntegrationError::NonFinite { t, step: stats.steps + 1 });
            }
            if et <= 0.0 {
                return Err(IntegrationError::InvalidOption(
                    "rkf45: pure relative error test impossible (a component vanished with atol = 0)".into(),
                ));
            }
            eeoet = eeoet.max(w.d[i].abs() / et);
        }
        Ok(self.h * eeoet * scale / q)
    }

    /// Next step: at most 5 times larger, and no larger right after a failure.
    fn accepted(&mut self, esttol: f64) -> f64 {
        let h = self.h;
        let mut s = if esttol > 1.889568e-4 { 0.9 / esttol.powf(0.2) } else { 5.0 };
        if self.hfaild {
            s = s.min(1.0);
        }
        self.h = (s * h).max(self.hmin).min(self.hmax);
        h
    }

    /// Failed step: reduce, never by more than a factor 10.
    fn rejected(&mut self, esttol: f64, t: f64, opts: &Options) -> Result<(), IntegrationError> {
        self.hfaild = true;
        self.output = false;
        let s = if esttol < 59049.0 { 0.9 / esttol.powf(0.2) } else { 0.1 };
        self.h *= s;
        if self.h <= self.hmin || self.h < opts.h_min {
            return Err(IntegrationError::StepTooSmall { t, h: self.h, rule: RULE_TOO_SMALL });
        }
        Ok(())
    }
}

/// Runge-Kutta-Fehlberg 4(5), RKF45 control.
pub struct Rkf45;

impl Integrator for Rkf45 {
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let mut ctl = Rkfs { h: 0.0, dir: 1.0, t1, relerr: 0.0, abserr: 0.0, hmin: 0.0, hmax: 0.0, hfaild: false, output: false };
        erk::integrate(&TABLEAU, &mut ctl, sys, t0, t1, y, opts)
    }
}

#[cfg(test)]
mod tests {
    /// The integer forms used in FEHL equal the rational tableau.
    #[test]
    fn integer_forms_match_tableau() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-15 * b.abs().max(1.0);
        assert!(close(8341.0 / 4104.0, 439.0 / 216.0));
        assert!(close(29440.0 / 4104.0, 3680.0 / 513.0));
        assert!(close(-6080.0 / 20520.0, -8.0 / 27.0));
        assert!(close(-28352.0 / 20520.0, -3544.0 / 2565.0));
        assert!(close(9295.0 / 20520.0, 1859.0 / 4104.0));
        assert!(close(902880.0 / 7618050.0, 16.0 / 135.0));
        assert!(close(3953664.0 / 7618050.0, 6656.0 / 12825.0));
        assert!(close(3855735.0 / 7618050.0, 28561.0 / 56430.0));
        assert!(close(277020.0 / 7618050.0, 2.0 / 55.0));
        // Error weights: b5 − b4 = (1/360, 0, −128/4275, −2197/75240, 1/50, 2/55).
        assert!(close(2090.0 / 752400.0, 1.0 / 360.0));
        assert!(close(22528.0 / 752400.0, 128.0 / 4275.0));
        assert!(close(21970.0 / 752400.0, 2197.0 / 75240.0));
        assert!(close(27360.0 / 752400.0, 2.0 / 55.0));
        // Both weight sets sum to one; the difference integrates 1, t, t², t³ to zero and
        // t⁴ to 1/2080 (the fourth-order set's quadrature error).
        let c: [f64; 6] = [0.0, 0.25, 0.375, 12.0 / 13.0, 1.0, 0.5];
        let d = [1.0 / 360.0, 0.0, -128.0 / 4275.0, -2197.0 / 75240.0, 1.0 / 50.0, 2.0 / 55.0];
        for p in 0..4 {
            let s: f64 = (0..6).map(|i| d[i] * c[i].powi(p)).sum();
            assert!(s.abs() < 1e-15, "power {p}: {s}");
        }
        let s: f64 = (0..6).map(|i| d[i] * c[i].powi(4)).sum();
        assert!(close(s, 1.0 / 2080.0), "fourth power: {s}");
    }

    use super::*;

    use crate::integrators::test_systems::Still;

    /// Output-point rule: from h = 6 with 10 to go (less than 2h, more than h) RKF45 takes
    /// half the distance, then, growth being limited to 5×, the rest in one step.
    #[test]
    fn output_point_rule() {
        let mut y = [1.0];
        let opts = Options { h_init: Some(6.0), ..Options::default() };
        let st = Rkf45.integrate(&mut Still, 0.0, 10.0, &mut y, &opts).unwrap();
        assert_eq!(st.steps, 2);
        assert_eq!(st.last_step, 5.0);
        assert_eq!(st.rhs_evaluations, 1 + 2 * 6);
        // The default start on a still system is the whole interval (no component limits
        // it): one step.
        let st = Rkf45.integrate(&mut Still, 0.0, 10.0, &mut y, &Options::default()).unwrap();
        assert_eq!((st.steps, st.last_step), (1, 10.0));
    }
}
