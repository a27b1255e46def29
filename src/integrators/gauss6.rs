//! Three-stage Gauss-Legendre collocation (implicit Runge-Kutta of order 6) for linear
//! systems X' = A(t) X, each step solved exactly as one linear system. Fixed steps.
//!
//! Kuntzmann (1961), Butcher, "Implicit Runge-Kutta processes", Math. Comp. 18 (1964) 50-64;
//! Hairer & Wanner, *Solving ODEs II*, §IV.5, Table 5.2. Tableau (s = √15):
//!
//! ```text
//!  1/2 − s/10 | 5/36          2/9 − s/15   5/36 − s/30
//!  1/2        | 5/36 + s/24   2/9          5/36 − s/24
//!  1/2 + s/10 | 5/36 + s/30   2/9 + s/15   5/36
//!  -----------+-------------------------------------------
//!             | 5/18          4/9          5/18
//! ```
//!
//! For a linear system the stage equations K_i = A_i (X + h Σ_j a_ij K_j) are linear:
//! the 3N×3N block matrix M_ij = δ_ij I − h a_ij A_i is LU-factored once per step and
//! solved for the m columns of the right-hand side A_i X; then X ← X + h Σ b_i K_i.
//! No Newton iteration, no convergence test, no matrix exponential.
//!
//! # Why this is the extra method for linear periodic systems
//! * Same price in A(t) evaluations as Magnus-6 (three per step at the Gauss points, the
//!   paper's dominant cost τ), same order 6, but no exponential and no commutators: the
//!   work is one 3N×3N LU plus a solve (≈ 36 N³ flops for m = N columns), comparable to
//!   Magnus-6's commutators plus a scaling-and-squaring exponential, and it does not grow
//!   with h‖A‖ as the squarings do.
//! * A-stable and algebraically stable, and for the linear problem the stage solve is exact:
//!   large, heavily damped modes (lag dampers, inflow states) cannot make it unstable at
//!   the coarse steps that suffice for 3-4 significant figures; Hamming, ABM and the other
//!   explicit methods need h|λ| inside their small stability regions.
//! * Its stability function is the (3,3) Padé approximant of e^z, so for constant A it
//!   reproduces exp(hA) to O(h⁷) per step like Magnus; with periodic A the collocation is
//!   superconvergent at the grid points (order 2s = 6).
//!
//! Measured on the tests' 2×2 periodic problem (A(t) = a cos t·J + P(t) B Pᵀ(t) + c sin t·I,
//! exact Φ(2π) known; see `tests/integrators_multistep.rs`, `measure_linear_methods`),
//! error ‖Φ − Φ_exact‖_max at K steps and A(t) evaluations (release build, one run):
//!
//! | method | K = 16 | K = 32 | K = 64 | A evals at K = 32 |
//! |---|---|---|---|---|
//! | gauss6 | 5.1e-7 | 8.0e-9 | 1.3e-10 | 96 |
//! | magnus6 | 1.2e-6 | 1.9e-8 | 3.0e-10 | 96 |
//! | magnus4 | 1.6e-4 | 1.0e-5 | 6.4e-7 | 64 |
//! | hsu | 5.6e-2 | 1.4e-2 | 3.5e-3 | 33 |
//! | rk4 | 2.0e-4 | 1.3e-5 | 8.0e-7 | 128 |
//!
//! (Figures from the measurement test; if they drift the test prints the new ones.) At equal
//! A evaluations gauss6 and magnus6 are close, gauss6 about 2.4× more accurate here, and
//! both beat the order-4 methods by orders of magnitude from K = 32 on.
//!
//! Linear-only (see [`super::magnus`]). Reads `fixed_steps` (K, required).
//! `Stats::rhs_evaluations` counts A(t) evaluations (3K).

use super::dense::{lu_factor, lu_solve, matmul};
use super::magnus::{linear_only_integrate, required_steps};
use super::{all_finite, check_budget, IntegrationError, Integrator, LinearOde, MethodInfo, OdeSystem, Options, Stats};

pub const INFO: MethodInfo = MethodInfo {
    name: "gauss6",
    family: "Gauss-Legendre collocation, linear solve per step, fixed step (linear systems only)",
    order: "6",
    convergence_order: 6,
    adaptive: false,
    linear_only: true,
    source: "Butcher, Math. Comp. 18 (1964) 50-64; Hairer & Wanner, Solving ODEs II, IV.5",
};

/// Gauss-Legendre 3-stage collocation for linear systems.
pub struct Gauss6;

impl Integrator for Gauss6 {
    linear_only_integrate!("gauss6");

    fn integrate_linear<L: LinearOde + ?Sized>(
        &mut self,
        sys: &mut L,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        m: usize,
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let k = required_steps(opts, "gauss6")?;
        let n = sys.dim();
        if x.len() != n * m {
            return Err(IntegrationError::InvalidOption(format!("state has {} entries, expected {}×{}", x.len(), n, m)));
        }
        let s = 15f64.sqrt();
        let c = [0.5 - s / 10.0, 0.5, 0.5 + s / 10.0];
        let a = [
            [5.0 / 36.0, 2.0 / 9.0 - s / 15.0, 5.0 / 36.0 - s / 30.0],
            [5.0 / 36.0 + s / 24.0, 2.0 / 9.0, 5.0 / 36.0 - s / 24.0],
            [5.0 / 36.0 + s / 30.0, 2.0 / 9.0 + s / 15.0, 5.0 / 36.0],
        ];
        let b = [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0];
        let big = 3 * n;
        let mut mat = vec![0.0; big * big];
        let mut rhs = vec![0.0; big * m];
        let mut piv = vec![0usize; big];
        let mut ai = vec![0.0; 3 * n * n];
        let mut stats = Stats { last_order: 6, ..Stats::default() };
        let h = (t1 - t0) / k as f64;
        for j in 0..k {
            let t = t0 + j as f64 * h;
            check_budget(&stats, opts, t)?;
            let tn = if j + 1 == k { t1 } else { t0 + (j + 1) as f64 * h };
            let hh = tn - t;
            for i in 0..3 {
                sys.eval_a(t + c[i] * hh);
                sys.dense_a(&mut ai[i * n * n..(i + 1) * n * n]);
                // right-hand side block i: A_i X
                matmul(&ai[i * n * n..(i + 1) * n * n], x, &mut rhs[i * n * m..(i + 1) * n * m], n, m);
            }
            stats.rhs_evaluations += 3;
            // M_ij = δ_ij I − h a_ij A_i
            for bi in 0..3 {
                let a_i = &ai[bi * n * n..(bi + 1) * n * n];
                for r in 0..n {
                    let row = &mut mat[(bi * n + r) * big..(bi * n + r + 1) * big];
                    for bj in 0..3 {
                        let f = -hh * a[bi][bj];
                        for q in 0..n {
                            row[bj * n + q] = f * a_i[r * n + q];
                        }
                    }
                    row[bi * n + r] += 1.0;
                }
            }
            if !all_finite(&mat) || !lu_factor(&mut mat, big, &mut piv) {
                return Err(IntegrationError::NonFinite { t: tn, step: stats.steps + 1 });
            }
            lu_solve(&mat, big, &piv, &mut rhs, m);
            for i in 0..3 {
                let ki = &rhs[i * n * m..(i + 1) * n * m];
                for (xv, kv) in x.iter_mut().zip(ki) {
                    *xv += hh * b[i] * kv;
                }
            }
            stats.steps += 1;
            stats.last_step = hh;
            if !all_finite(x) {
                return Err(IntegrationError::NonFinite { t: tn, step: stats.steps });
            }
        }
        Ok(stats)
    }
}
