//! The paper's analytical time model (its §3, equations 9-13) and its generalisation.
//!
//! Hamming, per step: 2τ + N(18a + 6μ), with τ the time of one function evaluation and a,
//! μ the times of one floating add and multiply. For n blades (N = 4n):
//! * N-pass (eq. 12): σ[8nτ_N + 96n²(3a + μ)], σ steps per column;
//! * single pass (eq. 13): σ[2τ_s + 96n²(3a + μ)].
//!
//! Generalised to any method: T ≈ F·(τ − τ_P) + E·τ_P + S·D·κ, with F the A(ψ) formations
//! (once per stage time), E the right-hand side evaluations (τ_P the product alone), S
//! the attempted steps, D the dimension integrated (N, or N² in single pass) and κ the
//! method's own vector work per step and component, measured by running the method on a
//! system whose right-hand side costs almost nothing.

use super::run::time_repeated;
use crate::integrators::{self, LinearOde, MatrixSystem, Method, OdeSystem, Options, Stats};
use crate::model::Rotor;
use serde::Serialize;
use std::hint::black_box;

/// Times of elementary operations, seconds.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct OpTimes {
    /// One floating-point addition (a), in a vectorisable loop over 1024 doubles.
    pub add: f64,
    /// One floating-point multiplication (μ), likewise.
    pub mul: f64,
}

/// Measure a and μ: each element of x takes one add (or multiply) per pass.
pub fn op_times() -> OpTimes {
    const L: usize = 1024;
    let mut x = vec![1.0f64; L];
    let y = vec![1e-9f64; L];
    let z = vec![1.0 + 1e-12f64; L];
    let mut per = |mul: bool| {
        let t = time_repeated::<()>(|| {
            for _ in 0..64 {
                let xs = black_box(&mut x[..]);
                if mul {
                    for (a, b) in xs.iter_mut().zip(&z) {
                        *a *= *b;
                    }
                } else {
                    for (a, b) in xs.iter_mut().zip(&y) {
                        *a += *b;
                    }
                }
            }
            Ok(())
        })
        .unwrap();
        t.median_seconds / (64 * L) as f64
    };
    let add = per(false);
    let mul = per(true);
    OpTimes { add, mul }
}

/// The median time of `sys`'s right-hand side, at a new ψ each call (`moving`: A(ψ) formed
/// and applied) or at one ψ (A formed once, then only applied: the product alone).
fn rhs_time(sys: &mut dyn OdeSystem, x: &[f64], y: &mut [f64], moving: bool) -> f64 {
    let mut psi = 0.0;
    time_repeated::<()>(|| {
        if moving {
            psi += 0.001;
        }
        sys.rhs(psi, x, y);
        black_box(&y);
        Ok(())
    })
    .unwrap()
    .median_seconds
}

/// One right-hand side's times for the rotor, N-pass (A(ψ) and A·x) and single pass (A(ψ)
/// and A·Φ), seconds.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct FunctionTimes {
    /// τ: A(ψ) formed at a new ψ and applied.
    pub tau_npass: f64,
    pub tau_single: f64,
    /// The product alone, A already formed (a right-hand side at the ψ of the last).
    pub product_npass: f64,
    pub product_single: f64,
}

/// [`FunctionTimes`] of `rotor`.
pub fn function_times(rotor: &mut Rotor) -> FunctionTimes {
    let n = rotor.dim();
    let x = vec![0.5; n * n];
    let mut y = vec![0.0; n * n];
    let (tau_npass, product_npass) = {
        let mut sys = MatrixSystem::new(&mut *rotor, 1);
        (rhs_time(&mut sys, &x[..n], &mut y[..n], true), rhs_time(&mut sys, &x[..n], &mut y[..n], false))
    };
    let (tau_single, product_single) = {
        let mut sys = MatrixSystem::new(&mut *rotor, n);
        (rhs_time(&mut sys, &x, &mut y, true), rhs_time(&mut sys, &x, &mut y, false))
    };
    FunctionTimes { tau_npass, tau_single, product_npass, product_single }
}

/// A linear system with a constant A = −I (one multiply per entry per product), for the
/// methods that need A itself (Magnus, Hsu, Gauss collocation).
struct CheapLinear {
    n: usize,
    evals: u64,
}
impl LinearOde for CheapLinear {
    fn dim(&self) -> usize {
        self.n
    }
    fn eval_a(&mut self, _t: f64) {
        self.evals += 1;
    }
    fn apply(&self, x: &[f64], y: &mut [f64], _m: usize) {
        for (d, v) in y.iter_mut().zip(x) {
            *d = -*v;
        }
    }
    fn dense_a(&self, out: &mut [f64]) {
        out[..self.n * self.n].fill(0.0);
        for i in 0..self.n {
            out[i * self.n + i] = -1.0;
        }
    }
    fn a_evaluations(&self) -> u64 {
        self.evals
    }
}

/// κ: the method's own work per attempted step and state component, seconds, for an
/// N×m state (m = N in single pass, 1 per N-pass column), measured through the same entry
/// point the FTM uses ([`integrators::integrate_linear`]) on a system whose A costs
/// almost nothing; the cheap products (one multiply per entry) are taken off. Per-step
/// matrix functions (Magnus exponentials, Gauss and BDF solves) are included.
///
/// # Errors
/// The integrator's error on the cheap system (say a method that refuses its step count).
pub fn vector_work(method: Method, n: usize, m: usize, ops: &OpTimes) -> Result<f64, crate::integrators::IntegrationError> {
    let d = n * m;
    let steps = 64u64;
    let opts = Options { fixed_steps: Some(steps), ..Options::default() };
    let mut x = vec![0.0; d];
    let mut stats = Stats::default();
    let mut sys = CheapLinear { n, evals: 0 };
    let t = time_repeated(|| {
        x.fill(0.0);
        for i in 0..m.min(n) {
            x[i * m + i] = 1.0;
        }
        stats = integrators::integrate_linear(method, &mut sys, 0.0, 1.0, &mut x, m, &opts)?;
        Ok(())
    })?;
    let attempted = (stats.steps + stats.rejected).max(1) as f64;
    let rhs_cost = stats.rhs_evaluations as f64 * d as f64 * ops.mul;
    // Not clamped: a κ at or below zero says the cheap products' estimated cost is the
    // whole of the measured time, and is reported as measured.
    Ok((t.median_seconds - rhs_cost) / (attempted * d as f64))
}

/// The paper's eq. (12): N-pass Hamming time for `column_steps` summed over the columns.
pub fn hamming_npass(column_steps: f64, n_states: usize, tau_n: f64, ops: &OpTimes) -> f64 {
    column_steps * (2.0 * tau_n + n_states as f64 * (18.0 * ops.add + 6.0 * ops.mul))
}

/// The paper's eq. (13): single-pass Hamming time for `steps`.
pub fn hamming_single(steps: f64, n_states: usize, tau_s: f64, ops: &OpTimes) -> f64 {
    steps * (2.0 * tau_s + (n_states * n_states) as f64 * (18.0 * ops.add + 6.0 * ops.mul))
}

/// The generalised model T ≈ F·(τ − τ_P) + E·τ_P + S·D·κ: F formations of A(ψ) (once per
/// stage time), E right-hand sides (each one product, τ_P), S attempted steps of the
/// method's own work on D components. With F = E it is the paper's E·τ + S·D·κ.
pub fn general(formed: u64, evaluations: u64, attempted_steps: u64, dim: usize, tau: f64, product: f64, kappa: f64) -> f64 {
    formed as f64 * (tau - product).max(0.0) + evaluations as f64 * product + attempted_steps as f64 * dim as f64 * kappa
}
