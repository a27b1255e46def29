//! The Floquet transition matrix Φ(2π) of x′ = A(ψ) x, by the paper's two schemes:
//!
//! * **N-pass**: N integrations of the N-vector from the unit vectors e_j; column j of Φ
//!   is x_j(2π). Each column has its own step control and every right-hand side evaluates
//!   A(ψ) afresh, as a code written for x′ = f(t, x) must.
//! * **Single pass**: one integration of the N² "modified state", here the N×N matrix Φ
//!   with Φ′ = AΦ (row-major), so each stage evaluates A(ψ) once for all columns. The
//!   N²×N² matrix I⊗A is never formed.
//! * **Block** (an addition, not in the paper): when A(ψ) is block-diagonal with b×b
//!   blocks ([`LinearOde::block_size`], e.g. uncoupled blades), Φ stays block-diagonal, and
//!   its diagonal blocks stacked as the N×b matrix X = [Φ₁₁; Φ₂₂; …] obey X′ = A X, because
//!   (A X)_k = A_kk Φ_kk. So one single-pass integration of N·b components (instead of N²)
//!   from the stacked identities gives every block; the off-diagonal zeros are never
//!   integrated. Every method runs it unchanged, those needing A itself included.
//!
//! Counts for each run: accepted and rejected steps, A(ψ) evaluations, right-hand side
//! evaluations (N-pass: summed over the columns) and wall time.

use crate::clock::now_seconds;
use crate::integrators::{self, IntegrationError, LinearOde, Method, Options, Stats};
use serde::Serialize;
use std::f64::consts::TAU;

/// N-pass or single pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    NPass,
    SinglePass,
    /// Single pass over the diagonal blocks only (block-diagonal A).
    Block,
}

impl crate::named::Named for Scheme {
    const ALL: &'static [(Scheme, &'static str)] =
        &[(Scheme::NPass, "n-pass"), (Scheme::SinglePass, "single-pass"), (Scheme::Block, "block")];
}

/// An FTM with what it cost.
#[derive(Clone, Debug, Serialize)]
pub struct Ftm {
    /// N.
    pub n: usize,
    /// Φ(2π), row-major N×N.
    pub phi: Vec<f64>,
    pub stats: Stats,
    /// Wall time of the integration(s), seconds.
    pub seconds: f64,
}

/// Compute Φ(2π) of `sys` with `method` in `scheme`.
///
/// # Errors
/// The integrator's error (step or evaluation budget, deadline, non-finite values), with
/// the column for N-pass runs left to the message of the caller.
pub fn ftm<L: LinearOde + ?Sized>(
    sys: &mut L,
    method: Method,
    scheme: Scheme,
    opts: &Options,
) -> Result<Ftm, IntegrationError> {
    let n = sys.dim();
    let a0 = sys.a_evaluations();
    let t0 = now_seconds();
    let mut phi = vec![0.0; n * n];
    let mut stats = Stats::default();
    match scheme {
        Scheme::SinglePass => {
            for i in 0..n {
                phi[i * n + i] = 1.0;
            }
            stats = integrators::integrate_linear(method, sys, 0.0, TAU, &mut phi, n, opts)?;
        }
        Scheme::Block => {
            let b = sys.block_size().filter(|&b| b > 0 && n % b == 0).ok_or_else(|| {
                IntegrationError::InvalidOption("the block scheme needs a block-diagonal A(ψ) (uncoupled blades)".into())
            })?;
            let mut x = vec![0.0; n * b];
            for i in 0..n {
                x[i * b + i % b] = 1.0;
            }
            stats = integrators::integrate_linear(method, sys, 0.0, TAU, &mut x, b, opts)?;
            for i in 0..n {
                let o = (i / b) * b;
                phi[i * n + o..i * n + o + b].copy_from_slice(&x[i * b..(i + 1) * b]);
            }
        }
        Scheme::NPass => {
            let mut x = vec![0.0; n];
            for j in 0..n {
                x.fill(0.0);
                x[j] = 1.0;
                let s = integrators::integrate_linear(method, sys, 0.0, TAU, &mut x, 1, opts)?;
                stats.accumulate(&s);
                for i in 0..n {
                    phi[i * n + j] = x[i];
                }
            }
        }
    }
    stats.a_evaluations = sys.a_evaluations() - a0;
    Ok(Ftm { n, phi, stats, seconds: now_seconds() - t0 })
}

/// ∫₀^{2π} tr A(ψ) dψ by the trapezoidal rule, which converges geometrically for a
/// smooth periodic integrand; M is doubled from 64 until two results agree to 1e-14
/// (relative). Returns the integral and the last difference (its error bound).
pub fn trace_integral(trace: impl Fn(f64) -> f64) -> (f64, f64) {
    let rule = |m: usize| -> f64 { (0..m).map(|j| trace(TAU * j as f64 / m as f64)).sum::<f64>() * TAU / m as f64 };
    let mut m = 64;
    let mut prev = rule(m);
    loop {
        m *= 2;
        let cur = rule(m);
        let diff = (cur - prev).abs();
        if diff <= 1e-14 * cur.abs().max(1.0) || m >= 8192 {
            return (cur, diff);
        }
        prev = cur;
    }
}
