//! The Floquet transition matrix Φ(2π) of x′ = A(ψ) x, by the paper's two schemes:
//!
//! * **N-pass**: N integrations of the N-vector from the unit vectors e_j; column j of Φ
//!   is x_j(2π). Each column has its own step control and its own right-hand sides, as a
//!   code written for x′ = f(t, x) has; A(ψ) is formed once per stage time of each column
//!   (stages at one ψ share it, `integrators::MatrixSystem`).
//! * **Single pass**: one integration of the N² "modified state", here the N×N matrix Φ
//!   with Φ′ = AΦ (row-major), so each stage time forms A(ψ) once for all columns. The
//!   N²×N² matrix I⊗A is never formed.
//! * **Block** (an addition, not in the paper): when A(ψ) is block-diagonal with b×b
//!   blocks ([`LinearOde::block_size`], e.g. uncoupled blades), Φ stays block-diagonal, and
//!   its diagonal blocks stacked as the N×b matrix X = [Φ₁₁; Φ₂₂; …] obey X′ = A X, because
//!   (A X)_k = A_kk Φ_kk. So one single-pass integration of N·b components (instead of N²)
//!   from the stacked identities gives every block; the off-diagonal zeros are never
//!   integrated. Every method runs it unchanged, those needing A itself included.
//!
//! * **Cyclic** and **cyclic N-pass** (an addition): for an isotropic rotor
//!   ([`LinearOde::passage`]) A(ψ + T) = S A(ψ) Sᵀ over one blade passage T = 2π/n, so
//!   Φ(2π) = (S⁻¹ Φ(T))ⁿ exactly (docs/numerics.md): Φ(T) by single pass or N-pass over
//!   [0, T] only, then R = S⁻¹ Φ(T) (a permutation of block rows) and its n-th power.
//!   A fixed step count is per revolution, as in the other schemes: ⌈K/n⌉ steps over T.
//!
//! Counts for each run: accepted and rejected steps, A(ψ) evaluations, right-hand side
//! evaluations (N-pass: summed over the columns) and wall time.

use crate::base::clock::now_seconds;
use crate::integrators::linear::dense::matmul;
use crate::integrators::{self, IntegrationError, LinearOde, Method, Options, Passage, Stats};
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
    /// Single pass over one blade passage 2π/n, Φ(2π) = (S⁻¹Φ(2π/n))ⁿ.
    Cyclic,
    /// N-pass over one blade passage.
    CyclicNPass,
}

impl crate::base::named::Named for Scheme {
    const ALL: &'static [(Scheme, &'static str)] =
        &[(Scheme::NPass, "n-pass"), (Scheme::SinglePass, "single-pass"), (Scheme::Block, "block"),
          (Scheme::Cyclic, "cyclic"), (Scheme::CyclicNPass, "cyclic-n-pass")];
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
    /// Cyclic schemes: R = S⁻¹Φ(2π/n), row-major N×N, with Rⁿ = Φ(2π).
    pub passage: Option<PassageMatrix>,
}

/// The transition matrix over one blade passage, shifted: R = S⁻¹ Φ(2π/n).
#[derive(Clone, Debug, Serialize)]
pub struct PassageMatrix {
    pub blades: usize,
    pub r: Vec<f64>,
}

impl Scheme {
    /// Whether the scheme integrates over one blade passage only.
    pub fn is_cyclic(self) -> bool {
        matches!(self, Scheme::Cyclic | Scheme::CyclicNPass)
    }
}

/// Φ(t1) from Φ(0) = I over [0, t1] by single pass (`columns` false) or N-pass.
fn transition(
    sys: &mut dyn LinearOde,
    method: Method,
    t1: f64,
    single: bool,
    opts: &Options,
) -> Result<(Vec<f64>, Stats), IntegrationError> {
    let n = sys.dim();
    let mut phi = vec![0.0; n * n];
    if single {
        for i in 0..n {
            phi[i * n + i] = 1.0;
        }
        let stats = integrators::integrate_linear(method, sys, 0.0, t1, &mut phi, n, opts)?;
        return Ok((phi, stats));
    }
    let mut stats = Stats::default();
    let mut x = vec![0.0; n];
    for j in 0..n {
        x.fill(0.0);
        x[j] = 1.0;
        let s = integrators::integrate_linear(method, sys, 0.0, t1, &mut x, 1, opts)?;
        stats.accumulate(&s);
        for i in 0..n {
            phi[i * n + j] = x[i];
        }
    }
    Ok((phi, stats))
}

/// R = S⁻¹ Ψ: block row k of R is block row k − 1 (mod n) of Ψ, the fixed states' rows stay.
pub fn shift_rows(psi: &[f64], n: usize, p: Passage) -> Vec<f64> {
    let mut r = psi.to_vec();
    let nb = p.blades;
    for k in 0..nb {
        let from = (k + nb - 1) % nb;
        for i in 0..p.block {
            let (dst, src) = ((k * p.block + i) * n, (from * p.block + i) * n);
            r[dst..dst + n].copy_from_slice(&psi[src..src + n]);
        }
    }
    r
}

/// Row-major N×N power Rᵐ (m ≥ 1) by repeated squaring: ⌊log₂ m⌋ + popcount(m) − 1
/// products (2 for four blades, not 3).
pub fn matrix_power(r: &[f64], n: usize, m: usize) -> Vec<f64> {
    let mut base = r.to_vec();
    let mut out: Option<Vec<f64>> = None;
    let mut tmp = vec![0.0; n * n];
    let mut e = m.max(1);
    loop {
        if e & 1 == 1 {
            out = Some(match out {
                None => base.clone(),
                Some(o) => {
                    matmul(&o, &base, &mut tmp, n, n);
                    std::mem::replace(&mut tmp, o)
                }
            });
        }
        e >>= 1;
        if e == 0 {
            return out.unwrap_or(base);
        }
        matmul(&base, &base, &mut tmp, n, n);
        std::mem::swap(&mut base, &mut tmp);
    }
}

/// Φ(2π) over one blade passage (module docs).
fn cyclic(sys: &mut dyn LinearOde, method: Method, single: bool, opts: &Options) -> Result<(Vec<f64>, Stats, PassageMatrix), IntegrationError> {
    let n = sys.dim();
    let p = sys.passage().filter(|p| p.blades >= 1 && p.blades * p.block + p.fixed == n).ok_or_else(|| {
        IntegrationError::InvalidOption("the cyclic schemes need an isotropic rotor (equal, equally spaced blades)".into())
    })?;
    // Steps per revolution, as the other schemes count them.
    let o = Options { fixed_steps: opts.fixed_steps.map(|k| k.div_ceil(p.blades as u64)), ..opts.clone() };
    let (psi, stats) = transition(sys, method, TAU / p.blades as f64, single, &o)?;
    let r = shift_rows(&psi, n, p);
    let phi = matrix_power(&r, n, p.blades);
    Ok((phi, stats, PassageMatrix { blades: p.blades, r }))
}

/// Compute Φ(2π) of `sys` with `method` in `scheme`.
///
/// # Errors
/// The integrator's error (step or evaluation budget, deadline, non-finite values), with
/// the column for N-pass runs left to the message of the caller.
///
/// The system is taken as a trait object: the integrators are then compiled once, not once
/// per rotor type (the page's module carries every method), at the cost of one indirect
/// call per A(ψ) evaluation and product, each of which is hundreds of multiply-adds.
pub fn ftm(
    sys: &mut dyn LinearOde,
    method: Method,
    scheme: Scheme,
    opts: &Options,
) -> Result<Ftm, IntegrationError> {
    let n = sys.dim();
    let a0 = sys.a_evaluations();
    let t0 = now_seconds();
    let mut passage = None;
    let (phi, mut stats) = match scheme {
        Scheme::SinglePass => transition(sys, method, TAU, true, opts)?,
        Scheme::NPass => transition(sys, method, TAU, false, opts)?,
        Scheme::Cyclic | Scheme::CyclicNPass => {
            let (phi, stats, r) = cyclic(sys, method, scheme == Scheme::Cyclic, opts)?;
            passage = Some(r);
            (phi, stats)
        }
        Scheme::Block => {
            let b = sys.block_size().filter(|&b| b > 0 && n % b == 0).ok_or_else(|| {
                IntegrationError::InvalidOption("the block scheme needs a block-diagonal A(ψ) (uncoupled blades)".into())
            })?;
            let mut x = vec![0.0; n * b];
            for i in 0..n {
                x[i * b + i % b] = 1.0;
            }
            let stats = integrators::integrate_linear(method, sys, 0.0, TAU, &mut x, b, opts)?;
            let mut phi = vec![0.0; n * n];
            for i in 0..n {
                let o = (i / b) * b;
                phi[i * n + o..i * n + o + b].copy_from_slice(&x[i * b..(i + 1) * b]);
            }
            (phi, stats)
        }
    };
    stats.a_evaluations = sys.a_evaluations() - a0;
    Ok(Ftm { n, phi, stats, seconds: now_seconds() - t0, passage })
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
