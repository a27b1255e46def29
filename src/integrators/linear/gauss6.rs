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
//! The paper's cost model counts A(ψ) evaluations (its τ: lengthy periodic functions), and
//! the FTM needs 3-4 significant figures of Φ(T) on a grid that can be aligned with T.
//! Among fixed-step methods, Gauss-Legendre collocation is the one with the highest order
//! per A evaluation (order 2s from s evaluations, like Gauss-point Magnus) and, as measured
//! below, the smallest error constant of the order-6 candidates; in addition
//! * it is A-stable and algebraically stable, and for the linear problem the stage system
//!   is solved exactly (no Newton iteration, no convergence test): stiff, heavily damped
//!   modes (lag dampers, inflow states) cannot destabilise it at the coarse steps that suffice
//!   for 3-4 figures, whereas Hamming, ABM and the explicit RK methods need h|λ| inside small
//!   stability regions;
//! * it needs no matrix exponential and no commutators, so its accuracy does not depend on
//!   the exponential's scaling for large h‖A‖, and nothing but a dense LU is needed (no
//!   Padé tables, easy to port to wasm);
//! * its stability function is the (3,3) Padé approximant of e^z, so for constant A it is
//!   exp(hA) to O(h⁷) per step.
//!
//! The price is linear algebra: one 3N×3N LU and a solve with m right-hand sides per step
//! (≈ 36 N³ flops for m = N), about twice Magnus-6's commutators plus exponential at
//! N = 4..20. So when A(t) is cheap (e.g. a cached Fourier form, numerics §12.2) Magnus-6 is
//! the faster of the two in wall time; when A(t) dominates, Gauss-6 needs the fewest A
//! evaluations per digit.
//!
//! Measured (release build, `tests/integrators_multistep.rs`, test `measure_linear_methods`;
//! this machine is shared, so times are ±30 %):
//!
//! Periodic 2×2 problem with known Φ (A(t) = a cos t·J + P(t) B P(t)ᵀ + c sin t·I),
//! max-norm error of Φ(2π) and A(t) evaluations:
//!
//! | method | K = 16 | K = 32 | K = 64 |
//! |---|---|---|---|
//! | gauss6 | 4.0e-6 (48 A) | 6.3e-8 (96 A) | 9.9e-10 (192 A) |
//! | magnus6 | 7.4e-6 (48 A) | 1.2e-7 (96 A) | 2.0e-9 (192 A) |
//! | magnus4 | 1.2e-4 (32 A) | 7.4e-6 (64 A) | 4.7e-7 (128 A) |
//! | hsu | 6.8e-3 (17 A) | 1.8e-3 (33 A) | 4.5e-4 (65 A) |
//! | rk4 | 4.8e-3 (64 A) | 3.5e-4 (128 A) | 2.3e-5 (256 A) |
//!
//! The adaptive multistep codes on the same problem (single pass, rtol = atol = 1e-6):
//! Shampine-Gordon 3.5e-7 with 141 evaluations, Gear (Adams) 4.2e-7 with 143, Hamming
//! (DHPCG, h₀ = T/16) 9.0e-7 with 451; gauss6 reaches 6.3e-8 with 96.
//!
//! 20×20 A(t) = A₀ + A₁ cos t + A₂ sin t (random entries, cheap to evaluate), relative error
//! against Magnus-6 with K = 1024, and time per FTM:
//!
//! | method | K = 32 | K = 64 | K = 128 |
//! |---|---|---|---|
//! | gauss6 | 8.2e-7, 5.8 ms | 1.3e-8, 11.6 ms | 2.0e-10, 23.7 ms |
//! | magnus6 | 2.3e-6, 3.3 ms | 3.6e-8, 6.1 ms | 5.7e-10, 12.0 ms |
//! | magnus4 | 1.7e-4, 2.4 ms | 1.0e-5, 4.1 ms | 6.5e-7, 9.0 ms |
//! | rk4 | 3.0e-3, 1.6 ms | 2.1e-4, 3.2 ms | 1.4e-5, 6.7 ms |
//!
//! At N = 4 the times are 0.1-0.4 ms for gauss6 and 0.06-0.4 ms for magnus6 at K = 32-128
//! (too short to rank reliably here). Error ratio gauss6 : magnus6 at equal K is 0.35-0.45
//! on both problems, i.e. gauss6 needs about 15 % fewer steps (and A evaluations) for the
//! same accuracy.
//!
//! Linear-only (see [`crate::integrators::linear::magnus`]). Reads `fixed_steps` (K, required).
//! `Stats::rhs_evaluations` counts A(t) evaluations (3K).

use crate::integrators::linear::dense::{lu_factor, lu_solve, matmul};
use crate::integrators::linear::magnus::linear_only_integrate;
use crate::integrators::required_steps;
use crate::integrators::{all_finite, check_budget, IntegrationError, Integrator, LinearOde, MethodInfo, OdeSystem, Options, Stats};

pub const INFO: MethodInfo = MethodInfo {
    name: "gauss6",
    family: "Gauss-Legendre collocation, linear solve per step, fixed step (linear systems only)",
    order: "6",
    convergence_order: 6,
    adaptive: false,
    linear_only: true,
    source: "Butcher, Math. Comp. 18 (1964) 50-64; Hairer & Wanner, Solving ODEs II, IV.5",
    reads: &[crate::integrators::Opt::FixedSteps],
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
            stats.accepted(tn, hh, x)?;
        }
        Ok(stats)
    }
}
