//! Dormand-Prince 5(4) with Hairer's DOPRI5 step control.
//!
//! J. R. Dormand & P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput.
//! Appl. Math. 6 (1980) 19-26; step control as in E. Hairer's DOPRI5 (HNW I, II.4-II.5):
//! error in the RMS norm of e_i / (atol + rtol·max(|y_i|, |y_new,i|)), Lund-stabilised
//! (PI) step factor with β = 0.04, safety 0.9, growth limited to [0.2, 10], no growth
//! right after a rejection. Seven stages, first-same-as-last: six new evaluations per
//! step. Starting step (unless `h_init`) by Hairer's HINIT with IORD = 5, h ∝ (0.01/‖·‖)^(1/5)
//! (the shared `initial_step`). The pair is a [`Tableau`] and a [`HairerControl`] driven by
//! the shared explicit Runge-Kutta driver ([`crate::integrators::rk::erk`]). Reads rtol, atol, h_init, h_min,
//! h_max, fixed_steps, max_steps, max_rhs, deadline. With `fixed_steps = Some(K)`: K steps
//! of the fifth-order formula through the shared fixed-step mode, 6 evaluations each (no
//! slope carried over between steps).

use crate::integrators::rk::erk::{self, Comb, ErrorEstimate, Hairer, HairerControl, Stage, Sum, Tableau};
use crate::integrators::{IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Stats};

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "DOPRI5 stops when h < h_min or 0.1·|h| ≤ u·|t| (Hairer's IDID = −3)";

pub const INFO: MethodInfo = MethodInfo {
    name: "dopri5",
    family: "Runge-Kutta embedded pair, adaptive",
    order: "5(4)",
    convergence_order: 5,
    adaptive: true,
    linear_only: false,
    source: "Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19-26; Hairer's DOPRI5 control (HNW I, II.4)",
    reads: &[crate::integrators::Opt::Rtol, crate::integrators::Opt::Atol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMin, crate::integrators::Opt::HMax, crate::integrators::Opt::FixedSteps],
};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// The Dormand-Prince 5(4) pair: six stages, the fifth-order weights propagated (the
/// seventh stage of the published tableau is the slope at the new point, FSAL), and the
/// error weights E on the six stages and that slope.
pub const TABLEAU: Tableau = Tableau {
    rows: &[
        Stage::real(C2, &[A21]),
        Stage::real(C3, &[A31, A32]),
        Stage::real(C4, &[A41, A42, A43]),
        Stage::real(C5, &[A51, A52, A53, A54]),
        Stage::real(1.0, &[A61, A62, A63, A64, A65]),
    ],
    b: Comb::real(&[A71, 0.0, A73, A74, A75, A76]),
    error: ErrorEstimate::Embedded { e: Sum::Seq(&[E1, 0.0, E3, E4, E5, E6, E7]), q: 1.0, new_slope: true },
    order: 5,
    end_stages_at_t1: true,
    fixed_end_at_tn: false,
};

/// DOPRI5's controller: Gustafsson's PI with β = 0.04, safety 0.9, step ratio in [0.2, 10].
pub const CONTROL: HairerControl = HairerControl { safe: 0.9, beta: 0.04, fac_min: 0.2, fac_max: 10.0, expo: 0.2 - 0.04 * 0.75 };

/// Dormand-Prince 5(4), adaptive.
pub struct Dopri5;

impl Integrator for Dopri5 {
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        erk::integrate(&TABLEAU, &mut Hairer::new(CONTROL, RULE_TOO_SMALL), sys, t0, t1, y, opts)
    }
}
