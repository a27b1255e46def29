//! Hsu's method: A(t) held constant on each of K equal intervals, Φ(T) as the product of
//! matrix exponentials.
//!
//! C. S. Hsu, "On approximating a general linear periodic system", J. Math. Anal. Appl. 45
//! (1974) 234-251; as used for rotor FTMs by Friedmann & Silverthorn (1974) and Friedmann,
//! Hammond & Woo, IJNME 11 (1977) 1117-1136 (the "trapezoidal constant parameter
//! approximation"): on [t_k, t_{k+1}] A is replaced by C_k = ½(A(t_k) + A(t_{k+1})) and
//! Φ ≈ Π_k exp(h C_k). Global error O(h²): it is the order-2 member of the Magnus family
//! (Ω truncated after its first term, with trapezoidal quadrature).
//!
//! Differences from the 1970s codes: they summed a truncated Taylor series with a fixed
//! number of terms N_j for each exponential; here the exponential is the scaling-and-squaring
//! Padé [9/9] of `dense::Expm`, accurate to rounding for any h‖C‖, so the only
//! error left is the O(h²) of the constant-parameter approximation.
//!
//! Linear-only (see [`crate::integrators::linear::magnus`]). Reads `fixed_steps` (K, required). K + 1 A(t)
//! evaluations: the end value of one interval is the start value of the next.

use crate::integrators::linear::magnus::{exponential_steps, linear_only_integrate};
use crate::integrators::{IntegrationError, Integrator, LinearOde, MethodInfo, OdeSystem, Options, Stats};

pub const INFO: MethodInfo = MethodInfo {
    name: "hsu",
    family: "piecewise-constant A, product of exponentials, fixed step (linear systems only)",
    order: "2",
    convergence_order: 2,
    adaptive: false,
    linear_only: true,
    source: "C. S. Hsu, J. Math. Anal. Appl. 45 (1974) 234-251; Friedmann, Hammond & Woo, IJNME 11 (1977) 1117-1136",
    reads: &[crate::integrators::Opt::FixedSteps],
};

/// Hsu's method with the trapezoidal average of the end values of A.
pub struct Hsu;

impl Integrator for Hsu {
    linear_only_integrate!("hsu");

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
        let mut a_left = vec![0.0; n * n];
        let mut a_right = vec![0.0; n * n];
        let mut have_left = false;
        exponential_steps("hsu", 2, sys, t0, t1, x, m, opts, |sys, t, h, om| {
            let mut evals = 1;
            if !have_left {
                sys.eval_a(t);
                sys.dense_a(&mut a_left);
                have_left = true;
                evals += 1;
            }
            sys.eval_a(t + h);
            sys.dense_a(&mut a_right);
            for k in 0..n * n {
                om[k] = 0.5 * h * (a_left[k] + a_right[k]);
            }
            std::mem::swap(&mut a_left, &mut a_right);
            evals
        })
    }
}
