//! Verner's 6(5) pair as Hull, Enright & Jackson's DVERK (1976; IMSL DVERK).
//!
//! J. H. Verner, "Explicit Runge-Kutta methods with estimates of the local truncation
//! error", SIAM J. Numer. Anal. 15 (1978) 772-790; T. E. Hull, W. H. Enright &
//! K. R. Jackson, "User's guide for DVERK — a subroutine for solving non-stiff ODEs",
//! TR 100, Dept. of Computer Science, Univ. of Toronto (1976); netlib/ode/dverk.f.
//! Restated in `docs/numerics.md` §5.
//!
//! # The formula
//! Eight stages, c = (0, 1/6, 4/15, 2/3, 5/6, 1, 1/15, 1):
//! ```text
//!  a21 = 1/6
//!  a3  = 4/75, 16/75
//!  a4  = 5/6, −8/3, 5/2
//!  a5  = −165/64, 55/6, −425/64, 85/96
//!  a6  = 12/5, −8, 4015/612, −11/36, 88/255
//!  a7  = −8263/15000, 124/75, −643/680, −81/250, 2484/10625, 0
//!  a8  = 3501/1720, −300/43, 297275/52632, −319/2322, 24068/84065, 0, 3850/26703
//!  b (6th, propagated) = 3/40, 0, 875/2244, 23/72, 264/1955, 0, 125/11592, 43/616
//!  b̂ (5th)             = 13/160, 0, 2375/5984, 5/16, 12/85, 3/44, 0, 0
//! ```
//! written, as in the Fortran, as integers over the common divisor 1 398 169 080 000.
//!
//! # The control (DVERK defaults, options C(1..9) = 0)
//! * tol = `Options::rtol`; `atol` is not read. The norm is the max norm with DVERK's
//!   default weights 1/max(1, |y_k|) (absolute below 1, relative above).
//! * est = |h| · scale · ‖(b̂ − b)·K‖: the 5th-order formula's error per unit step, times h
//!   as the estimate for the propagated 6th-order value, scale = 1. **Error per unit
//!   step**: the global error is meant to be proportional to tol. Accept if est ≤ tol.
//! * Next step: after a success or a single failure h ← max(h/2, min(2h, 0.9 (tol/est)^(1/6) h));
//!   after two or more consecutive failures h ← h/2. hmax = `Options::h_max` if finite, else
//!   DVERK's 2/scale = 2; hstart = `Options::h_init` or hmax·tol^(1/6);
//!   hmin = 10·max(dwarf, rreb·max(‖y‖/tol, |x|)) with rreb = 2^-53 (IEEE double; the VAX
//!   code had 2^-56) and ‖y‖ = min(1, max |y_k|). A failure at hmin →
//!   [`IntegrationError::StepTooSmall`]; hmin > hmax → [`IntegrationError::InvalidOption`].
//! * Never steps more than half way to t1 unless it can reach it; hits t1 exactly.
//! * 8 evaluations per accepted step; after a rejection the initial slope is re-used
//!   (7 per rejected step).
//!
//! With `Options::fixed_steps = Some(K)`: K steps of (t1 − t0)/K of the sixth-order
//! formula, control off.

use crate::integrators::rk::erk::{self, Attempt, Comb, Control, ErrorEstimate, Frac, Stage, Sum, Tableau, Work};
use crate::integrators::{IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Stats};

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "DVERK stops when a step fails at its hmin = 10·max(dwarf, u·max(‖y‖/tol, |x|)) (or h_min)";

pub const INFO: MethodInfo = MethodInfo {
    name: "dverk",
    family: "Runge-Kutta embedded pair, adaptive",
    order: "6(5)",
    convergence_order: 6,
    adaptive: true,
    linear_only: false,
    source: "Verner, SIAM J. Numer. Anal. 15 (1978) 772-790; Hull, Enright & Jackson, DVERK, Toronto TR 100 (1976)",
    reads: &[crate::integrators::Opt::Rtol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMin, crate::integrators::Opt::HMax, crate::integrators::Opt::FixedSteps],
};

/// Common divisor of DVERK's coefficients.
const DEN: f64 = 1398169080000.0;
const C: [f64; 8] = [0.0, 1.0 / 6.0, 4.0 / 15.0, 2.0 / 3.0, 5.0 / 6.0, 1.0, 1.0 / 15.0, 1.0];
/// Rows 2..8 of the stage matrix, numerators over `DEN` (row i has i−1 entries).
const A: [[f64; 7]; 7] = [
    [233028180000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [74569017600.0, 298276070400.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1165140900000.0, -3728450880000.0, 3495422700000.0, 0.0, 0.0, 0.0, 0.0],
    [-3604654659375.0, 12816549900000.0, -9284716546875.0, 1237962206250.0, 0.0, 0.0, 0.0],
    [3355605792000.0, -11185352640000.0, 9172628850000.0, -427218330000.0, 482505408000.0, 0.0, 0.0],
    [-770204740536.0, 2311639545600.0, -1322092233000.0, -453006781920.0, 326875481856.0, 0.0, 0.0],
    [2845924389000.0, -9754668000000.0, 7897110375000.0, -192082660000.0, 400298976000.0, 0.0, 201586000000.0],
];
/// Sixth-order weights, numerators over `DEN`.
const B: [f64; 8] = [
    104862681000.0,
    0.0,
    545186250000.0,
    446637345000.0,
    188806464000.0,
    0.0,
    15076875000.0,
    97599465000.0,
];
/// b̂ − b (fifth minus sixth), numerators over `DEN`.
const E: [f64; 8] = [
    8738556750.0,
    0.0,
    9735468750.0,
    -9709507500.0,
    8582112000.0,
    95329710000.0,
    -15076875000.0,
    -97599465000.0,
];

/// Stage s + 1 (s = 1..7): time x + C[s]·h, argument y + (h/DEN)·Σ_j A[s−1][j]·k_j from zero
/// in stage order over every term, as DVERK's loops compute them.
const fn verner_row(s: usize) -> Stage {
    Stage { c: Frac::real(C[s]), arg: Comb { h: Frac { p: 1.0, q: DEN }, sum: Sum::All(A[s - 1].split_at(s).0) } }
}

/// Verner's 6(5) pair in DVERK's integer form.
pub const TABLEAU: Tableau = Tableau {
    rows: &[
        verner_row(1),
        verner_row(2),
        verner_row(3),
        verner_row(4),
        verner_row(5),
        verner_row(6),
        verner_row(7),
    ],
    b: Comb { h: Frac { p: 1.0, q: DEN }, sum: Sum::All(&B) },
    error: ErrorEstimate::Embedded { e: Sum::All(&E), q: DEN, new_slope: false },
    order: 6,
    end_stages_at_t1: false,
    fixed_end_at_tn: false,
};

/// DVERK's step control (this module's documentation).
struct Verk {
    tol: f64,
    hmax: f64,
    h_init: Option<f64>,
    dir: f64,
    t1: f64,
    hmag: f64,
    hmin: f64,
    est: f64,
    failures: u32,
    first: bool,
}

impl Control for Verk {
    const SLOPE_ON_ACCEPT: bool = false;

    fn check(&self, opts: &Options) -> Result<(), IntegrationError> {
        if opts.rtol.is_nan() || opts.rtol <= 0.0 {
            return Err(IntegrationError::InvalidOption(format!("dverk needs rtol > 0 (got {})", opts.rtol)));
        }
        Ok(())
    }

    fn start<S: OdeSystem + ?Sized>(
        &mut self,
        _tab: &Tableau,
        _sys: &mut S,
        t0: f64,
        t1: f64,
        _y: &[f64],
        _w: &mut Work,
        opts: &Options,
        _stats: &mut Stats,
    ) -> Result<(), IntegrationError> {
        self.tol = opts.rtol;
        // DVERK's hmax = 2/scale with scale = 1 unless h_max is set.
        self.hmax = if opts.h_max.is_finite() { opts.h_max } else { 2.0 };
        self.h_init = opts.h_init;
        self.dir = (t1 - t0).signum();
        self.t1 = t1;
        self.first = true;
        Ok(())
    }

    /// Stage 1 of DVERK: hmin, then the step (start, growth after a success or a single
    /// failure, halving after two or more), at most half way to t1 unless it reaches it.
    fn attempt(&mut self, x: f64, y: &[f64], _retry: bool, opts: &Options) -> Result<Attempt, IntegrationError> {
        let (tol, hmax) = (self.tol, self.hmax);
        let rreb = 2f64.powi(-53);
        let ynorm = y.iter().fold(0.0f64, |m, v| m.max(v.abs())).min(1.0);
        self.hmin = (10.0 * f64::MIN_POSITIVE.max(rreb * (ynorm / tol).max(x.abs()))).max(opts.h_min);
        if self.hmin > hmax {
            return Err(IntegrationError::InvalidOption(format!(
                "dverk: hmin {:e} exceeds hmax {hmax:e} (tolerance {tol:e} too small)",
                self.hmin
            )));
        }
        if self.first {
            self.hmag = match self.h_init {
                Some(h) if h > 0.0 => h,
                _ => hmax * tol.powf(1.0 / 6.0),
            };
            self.first = false;
        } else if self.failures <= 1 {
            let mut temp = 2.0 * self.hmag;
            if tol < (2.0f64 / 0.9).powi(6) * self.est {
                temp = 0.9 * (tol / self.est).powf(1.0 / 6.0) * self.hmag;
            }
            self.hmag = temp.max(0.5 * self.hmag);
        } else {
            self.hmag *= 0.5;
        }
        self.hmag = self.hmag.min(hmax).max(self.hmin);
        let rem = (self.t1 - x).abs();
        let xtrial = if self.hmag >= rem {
            self.hmag = rem;
            self.t1
        } else {
            self.hmag = self.hmag.min(0.5 * rem);
            x + self.dir * self.hmag
        };
        Ok(Attempt { hs: xtrial - x, tnew: xtrial, last: xtrial == self.t1 })
    }

    /// Stage 3: the fifth-order value's error per unit step in the weighted max norm,
    /// times |h| (scale = 1).
    fn error(&mut self, tab: &Tableau, w: &Work, y: &[f64], _at: &Attempt, _t: f64, _stats: &Stats) -> Result<f64, IntegrationError> {
        let ErrorEstimate::Embedded { q, .. } = tab.error else { unreachable!("DVERK's tableau has an embedded pair") };
        let mut temp: f64 = 0.0;
        for i in 0..y.len() {
            temp = temp.max((w.d[i] / q).abs() / y[i].abs().max(1.0));
        }
        self.est = temp * self.hmag;
        Ok(self.est)
    }

    fn passes(&self, est: f64) -> bool {
        est <= self.tol
    }

    fn accepted(&mut self, _est: f64) -> f64 {
        self.failures = 0;
        self.hmag
    }

    fn rejected(&mut self, _est: f64, x: f64, _opts: &Options) -> Result<(), IntegrationError> {
        self.failures += 1;
        if self.hmag <= self.hmin {
            return Err(IntegrationError::StepTooSmall { t: x, h: self.hmag, rule: RULE_TOO_SMALL });
        }
        Ok(())
    }
}

/// Verner 6(5), DVERK control.
pub struct Dverk;

impl Integrator for Dverk {
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let mut ctl =
            Verk { tol: 0.0, hmax: 0.0, h_init: None, dir: 1.0, t1, hmag: 0.0, hmin: 0.0, est: 0.0, failures: 0, first: true };
        erk::integrate(&TABLEAU, &mut ctl, sys, t0, t1, y, opts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The integer forms equal the rational tableau of this module's documentation, the rows sum
    /// to c, and the weights satisfy the quadrature conditions of their orders.
    #[test]
    fn tableau_conditions() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-14 * b.abs().max(1.0);
        assert!(close(A[6][6] / DEN, 3850.0 / 26703.0));
        assert!(close(A[4][2] / DEN, 4015.0 / 612.0));
        assert!(close(B[2] / DEN, 875.0 / 2244.0));
        assert!(close(B[6] / DEN, 125.0 / 11592.0));
        for s in 1..8 {
            let sum: f64 = A[s - 1].iter().sum::<f64>() / DEN;
            assert!(close(sum, C[s]), "row {s}: {sum} vs {}", C[s]);
        }
        for p in 0..6 {
            let q: f64 = (0..8).map(|i| B[i] / DEN * C[i].powi(p)).sum();
            assert!(close(q, 1.0 / (p as f64 + 1.0)), "b, power {p}: {q}");
            let bh: f64 = (0..8).map(|i| (B[i] + E[i]) / DEN * C[i].powi(p)).sum();
            if p < 5 {
                assert!(close(bh, 1.0 / (p as f64 + 1.0)), "b̂, power {p}: {bh}");
            }
        }
    }

    use crate::integrators::test_systems::Still;

    /// DVERK checks the work bound before a step's first evaluation: on y' = 0 over [0, 10]
    /// its 8 steps of 8 evaluations fit in max_rhs = 57 (56 made before the last step's
    /// check), not in 56.
    #[test]
    fn work_bound_is_checked_before_the_first_stage() {
        let mut y = [1.0];
        let opts = Options { rtol: 1e-6, max_rhs: 57, ..Options::default() };
        let st = Dverk.integrate(&mut Still, 0.0, 10.0, &mut y, &opts).unwrap();
        assert_eq!((st.steps, st.rhs_evaluations), (8, 64));
        let opts = Options { max_rhs: 56, ..opts };
        let err = Dverk.integrate(&mut Still, 0.0, 10.0, &mut y, &opts).unwrap_err();
        assert!(matches!(err, IntegrationError::MaxEvaluations { max: 56, .. }), "{err:?}");
    }

    /// With a zero error estimate the step sequence follows DVERK's rules alone:
    /// hstart = hmax·tol^(1/6) = 0.2, doubling, hmax = 2, never more than half way to xend
    /// unless it can be reached: 0.2, 0.4, 0.8, 1.6, 2, 2, 1.5, 1.5 over [0, 10].
    #[test]
    fn step_rules_on_a_zero_estimate() {
        let mut y = [1.0];
        let opts = Options { rtol: 1e-6, ..Options::default() };
        let st = Dverk.integrate(&mut Still, 0.0, 10.0, &mut y, &opts).unwrap();
        assert_eq!(st.steps, 8);
        assert_eq!(st.rejected, 0);
        assert_eq!(st.rhs_evaluations, 64);
        assert!((st.last_step - 1.5).abs() < 1e-15, "{}", st.last_step);
    }
}
