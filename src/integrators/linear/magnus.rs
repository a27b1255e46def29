//! Magnus integrators of order 4 and 6 for X' = A(t) X, fixed steps h = (t1 − t0)/K.
//!
//! On each step Φ(t+h, t) ≈ exp(Ω) with Ω built from A at Gauss-Legendre points
//! (Iserles, Munthe-Kaas, Nørsett & Zanna, Acta Numerica 9 (2000) 215-365; Blanes, Casas,
//! Oteo & Ros, "The Magnus expansion and some of its applications", Phys. Rep. 470 (2009)
//! 151-238, §5.2 and eq. (253) for the order-6 scheme):
//!
//! * order 4, two points c = ½ ∓ √3/6:
//!   Ω = (h/2)(A₁ + A₂) + (√3 h²/12) [A₂, A₁];
//! * order 6, three points c = ½ − √15/10, ½, ½ + √15/10, with
//!   α₁ = h A₂, α₂ = (√15 h/3)(A₃ − A₁), α₃ = (10 h/3)(A₃ − 2A₂ + A₁),
//!   C₁ = [α₁, α₂], C₂ = −(1/60)[α₁, 2α₃ + C₁],
//!   Ω = α₁ + α₃/12 + (1/240)[−20α₁ − α₃ + C₁, α₂ + C₂].
//!
//! The exponential is the allocation-free scaling-and-squaring Padé [9/9] of
//! `dense::Expm`. Since the commutators are traceless, tr Ω is the Gauss quadrature
//! of ∫ tr A, so det Φ = exp ∫ tr A (Liouville) holds to quadrature and rounding error.
//!
//! These methods need A itself: they are linear-only. [`Integrator::integrate`] on a general
//! [`OdeSystem`] returns [`IntegrationError::InvalidOption`]. Reads `fixed_steps` (K,
//! required), `max_steps`, `max_rhs`, `deadline`. `Stats::rhs_evaluations` counts A(t)
//! evaluations (one per Gauss point: 2K for order 4, 3K for order 6).
//!
//! The step driver `exponential_steps` is shared with Hsu's method ([`crate::integrators::linear::hsu`]).

use crate::integrators::linear::dense::{commutator, propagate, Expm};
use crate::integrators::{all_finite, check_budget, required_steps, IntegrationError, Integrator, LinearOde, MethodInfo, OdeSystem, Options, Stats};

pub const INFO4: MethodInfo = MethodInfo {
    name: "magnus4",
    family: "Magnus exponential integrator, fixed step (linear systems only)",
    order: "4",
    convergence_order: 4,
    adaptive: false,
    linear_only: true,
    source: "Iserles et al., Acta Numerica 9 (2000) 215-365; Blanes, Casas, Oteo & Ros, Phys. Rep. 470 (2009) 151-238",
    reads: &[crate::integrators::Opt::FixedSteps],
};

pub const INFO6: MethodInfo = MethodInfo {
    name: "magnus6",
    family: "Magnus exponential integrator, fixed step (linear systems only)",
    order: "6",
    convergence_order: 6,
    adaptive: false,
    linear_only: true,
    source: "Blanes, Casas, Oteo & Ros, Phys. Rep. 470 (2009) 151-238, eq. (253) (3 Gauss points)",
    reads: &[crate::integrators::Opt::FixedSteps],
};

/// The error every linear-only method returns from `integrate`.
pub(crate) fn linear_only_error(name: &str) -> IntegrationError {
    IntegrationError::InvalidOption(format!(
        "{name} needs the matrix A(t) itself: it integrates linear systems X' = A(t)X only \
         (use integrate_linear), not a general nonlinear OdeSystem"
    ))
}

/// The `integrate` of a linear-only method: refuses a general system.
macro_rules! linear_only_integrate {
    ($name:expr) => {
        fn integrate<S: OdeSystem + ?Sized>(
            &mut self,
            _sys: &mut S,
            _t0: f64,
            _t1: f64,
            _y: &mut [f64],
            _opts: &Options,
        ) -> Result<Stats, IntegrationError> {
            Err(crate::integrators::linear::magnus::linear_only_error($name))
        }
    };
}
pub(crate) use linear_only_integrate;

/// Shared loop of the exponential integrators: K equal steps, the last one ending at `t1`
/// itself. `omega(sys, t, h, out)` writes the N×N exponent of step [t, t+h] and returns the
/// number of A evaluations it made. All buffers are allocated here, once.
#[allow(clippy::too_many_arguments)]
pub(crate) fn exponential_steps<L, F>(
    name: &str,
    order: u32,
    sys: &mut L,
    t0: f64,
    t1: f64,
    x: &mut [f64],
    m: usize,
    opts: &Options,
    mut omega: F,
) -> Result<Stats, IntegrationError>
where
    L: LinearOde + ?Sized,
    F: FnMut(&mut L, f64, f64, &mut [f64]) -> u64,
{
    let k = required_steps(opts, name)?;
    let n = sys.dim();
    if x.len() != n * m {
        return Err(IntegrationError::InvalidOption(format!("state has {} entries, expected {}×{}", x.len(), n, m)));
    }
    let mut stats = Stats { last_order: order, ..Stats::default() };
    let mut om = vec![0.0; n * n];
    let mut ex = vec![0.0; n * n];
    let mut w = vec![0.0; n * m];
    let mut expm = Expm::new(n);
    let h = (t1 - t0) / k as f64;
    for j in 0..k {
        let t = t0 + j as f64 * h;
        check_budget(&stats, opts, t)?;
        let tn = if j + 1 == k { t1 } else { t0 + (j + 1) as f64 * h };
        let hh = tn - t;
        stats.rhs_evaluations += omega(sys, t, hh, &mut om);
        if !all_finite(&om) || !expm.exp(&om, &mut ex) {
            return Err(IntegrationError::NonFinite { t: tn, step: stats.steps + 1 });
        }
        propagate(&ex, x, &mut w, n, m);
        stats.accepted(tn, hh, x)?;
    }
    Ok(stats)
}

/// Fourth-order Magnus integrator (two Gauss points, one commutator).
pub struct Magnus4;

/// Sixth-order Magnus integrator (three Gauss points, nested commutators).
pub struct Magnus6;

impl Integrator for Magnus4 {
    linear_only_integrate!("magnus4");

    fn integrate_linear<L: LinearOde + ?Sized>(
        &mut self,
        sys: &mut L,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        m: usize,
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let n = sys.dim();
        let (mut a1, mut a2, mut cm, mut w) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        let d = 3f64.sqrt() / 6.0;
        exponential_steps("magnus4", 4, sys, t0, t1, x, m, opts, |sys, t, h, om| {
            sys.eval_a(t + (0.5 - d) * h);
            sys.dense_a(&mut a1);
            sys.eval_a(t + (0.5 + d) * h);
            sys.dense_a(&mut a2);
            commutator(&a2, &a1, &mut cm, &mut w, n);
            let c = 3f64.sqrt() * h * h / 12.0;
            for k in 0..n * n {
                om[k] = 0.5 * h * (a1[k] + a2[k]) + c * cm[k];
            }
            2
        })
    }
}

impl Integrator for Magnus6 {
    linear_only_integrate!("magnus6");

    fn integrate_linear<L: LinearOde + ?Sized>(
        &mut self,
        sys: &mut L,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        m: usize,
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let n = sys.dim();
        let nn = n * n;
        let z = || vec![0.0; nn];
        let (mut a1, mut a2, mut a3) = (z(), z(), z());
        let (mut al1, mut al2, mut al3) = (z(), z(), z());
        let (mut c1, mut c2, mut p, mut q, mut w) = (z(), z(), z(), z(), z());
        let d = 15f64.sqrt() / 10.0;
        exponential_steps("magnus6", 6, sys, t0, t1, x, m, opts, |sys, t, h, om| {
            sys.eval_a(t + (0.5 - d) * h);
            sys.dense_a(&mut a1);
            sys.eval_a(t + 0.5 * h);
            sys.dense_a(&mut a2);
            sys.eval_a(t + (0.5 + d) * h);
            sys.dense_a(&mut a3);
            let s15 = 15f64.sqrt() * h / 3.0;
            let s10 = 10.0 * h / 3.0;
            for k in 0..nn {
                al1[k] = h * a2[k];
                al2[k] = s15 * (a3[k] - a1[k]);
                al3[k] = s10 * (a3[k] - 2.0 * a2[k] + a1[k]);
            }
            commutator(&al1, &al2, &mut c1, &mut w, n);
            for k in 0..nn {
                p[k] = 2.0 * al3[k] + c1[k];
            }
            commutator(&al1, &p, &mut c2, &mut w, n);
            for k in 0..nn {
                c2[k] *= -1.0 / 60.0;
                p[k] = -20.0 * al1[k] - al3[k] + c1[k];
                q[k] = al2[k] + c2[k];
            }
            commutator(&p, &q, &mut c1, &mut w, n);
            for k in 0..nn {
                om[k] = al1[k] + al3[k] / 12.0 + c1[k] / 240.0;
            }
            3
        })
    }
}
