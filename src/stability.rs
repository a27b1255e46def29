//! Characteristic multipliers Λ (eigenvalues of the FTM), exponents η = ln Λ / 2π, modes,
//! and the checks that come with every FTM: Liouville's identity and, for n blades, the
//! n-fold repetition of the single-blade exponents.
//!
//! Eigenvalues come from nalgebra's real Schur decomposition with an iteration bound
//! (`Schur::try_new`), never from an unbounded iteration.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;
use std::f64::consts::TAU;

/// A complex number as it appears in reports.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct C64 {
    pub re: f64,
    pub im: f64,
}

impl From<Complex<f64>> for C64 {
    fn from(c: Complex<f64>) -> C64 {
        C64 { re: c.re, im: c.im }
    }
}

impl C64 {
    pub fn c(self) -> Complex<f64> {
        Complex::new(self.re, self.im)
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StabilityError {
    #[error("the eigenvalue iteration did not converge within {0} sweeps (matrix has non-finite or extreme entries)")]
    NoConvergence(usize),
    #[error("the FTM has a zero or non-finite multiplier; its logarithm is undefined")]
    Singular,
}

const MAX_SCHUR_ITER: usize = 10_000;

/// Eigenvalues of the row-major n×n matrix `phi`.
pub fn multipliers(phi: &[f64], n: usize) -> Result<Vec<C64>, StabilityError> {
    if !phi.iter().all(|v| v.is_finite()) {
        return Err(StabilityError::Singular);
    }
    let m = DMatrix::from_row_slice(n, n, phi);
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, MAX_SCHUR_ITER)
        .ok_or(StabilityError::NoConvergence(MAX_SCHUR_ITER))?;
    Ok(schur.complex_eigenvalues().iter().map(|&c| C64::from(c)).collect())
}

/// η = ln Λ / 2π on the principal branch: Re η = ln|Λ|/2π, Im η = arg Λ / 2π ∈ (−½, ½].
pub fn exponent(l: C64) -> Result<C64, StabilityError> {
    let r = l.re.hypot(l.im);
    if r.is_nan() || r <= 0.0 || r.is_infinite() {
        return Err(StabilityError::Singular);
    }
    let mut arg = l.im.atan2(l.re);
    if arg <= -std::f64::consts::PI {
        arg = std::f64::consts::PI;
    }
    Ok(C64 { re: r.ln() / TAU, im: arg / TAU })
}

/// Sort the exponents least damped first, each conjugate pair as (+, −), so that the
/// order does not depend on the eigen-solver's. Real parts closer than 1e-9 count as
/// equal, which keeps the n copies of a mode of an n-blade rotor together.
pub fn order(pairs: &mut [(C64, C64)]) {
    pairs.sort_by(|a, b| {
        let (x, y) = (a.0, b.0);
        if (x.re - y.re).abs() > 1e-9 * x.re.abs().max(y.re.abs()).max(1e-3) {
            y.re.partial_cmp(&x.re).unwrap()
        } else {
            y.im.abs()
                .partial_cmp(&x.im.abs())
                .unwrap()
                .then(y.im.partial_cmp(&x.im).unwrap())
        }
    });
}

/// One mode (an exponent with Im η ≥ 0; its conjugate is implied for pairs).
#[derive(Clone, Debug, Serialize)]
pub struct Mode {
    /// Damping Re η, per radian of azimuth (negative is stable).
    pub damping: f64,
    /// Im η ∈ [0, ½]: the frequency modulo 1/rev.
    pub frequency: f64,
    /// The per-rev frequency it stands for, chosen as k ± frequency nearest the blade's
    /// rotating natural frequency of the dominant degree of freedom (p or ωζ).
    pub per_rev: f64,
    /// −Re η / |η| with the per-rev frequency.
    pub damping_ratio: f64,
    /// "flap" or "lag": the larger share of the eigenvector.
    pub dof: &'static str,
    /// Share of the eigenvector's squared magnitude in flap states.
    pub flap_share: f64,
    /// Share in the inflow states (0 without dynamic inflow).
    pub inflow_share: f64,
    /// True for a complex-conjugate pair, false for a real multiplier.
    pub pair: bool,
    pub multiplier: C64,
}

/// Eigenvector of `phi` for the eigenvalue `l`, by two steps of inverse iteration with a
/// slightly shifted eigenvalue (bounded work).
fn eigenvector(phi: &DMatrix<f64>, l: Complex<f64>) -> Option<DVector<Complex<f64>>> {
    let n = phi.nrows();
    let shift = l + Complex::new(1e-10 * l.norm().max(1e-300), 1e-10 * l.norm().max(1e-300));
    let m = DMatrix::from_fn(n, n, |i, j| Complex::new(phi[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) });
    let lu = m.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..2 {
        v = lu.solve(&v)?;
        let nv = v.norm();
        if !(nv.is_finite() && nv > 0.0) {
            return None;
        }
        v /= Complex::new(nv, 0.0);
    }
    Some(v)
}

/// Modes of an FTM for blades with `bs` states each ([β, ζ, β′, ζ′] or [β, β′]), the
/// states from `blade_states` on being inflow states, and nominal frequencies p (flap) and
/// ωζ (lag).
pub fn modes(phi: &[f64], n: usize, mults: &[C64], bs: usize, blade_states: usize, p: f64, wz: f64) -> Vec<Mode> {
    let m = DMatrix::from_row_slice(n, n, phi);
    let mut out = Vec::new();
    for &l in mults {
        if l.im < 0.0 {
            continue;
        }
        let Ok(eta) = exponent(l) else { continue };
        let (flap_share, inflow_share) = if bs == 2 {
            (1.0, 0.0)
        } else {
            match eigenvector(&m, l.c()) {
                Some(v) => {
                    let (mut f, mut t, mut nu) = (0.0, 0.0, 0.0);
                    for i in 0..n {
                        let w = v[i].norm_sqr();
                        t += w;
                        if i >= blade_states {
                            nu += w;
                        } else if i % 4 == 0 || i % 4 == 2 {
                            f += w;
                        }
                    }
                    if t > 0.0 { (f / t, nu / t) } else { (0.5, 0.0) }
                }
                None => (0.5, 0.0),
            }
        };
        let dof = if inflow_share > 0.5 {
            "inflow"
        } else if flap_share >= 0.5 - inflow_share / 2.0 {
            "flap"
        } else {
            "lag"
        };
        // An inflow mode has no rotating natural frequency: its principal frequency stands.
        let nominal = match dof {
            "flap" => p,
            "lag" => wz,
            _ => eta.im.abs(),
        };
        let b = eta.im.abs();
        let mut best = b;
        for k in 0..=8 {
            for c in [k as f64 + b, k as f64 - b] {
                if c >= 0.0 && (c - nominal).abs() < (best - nominal).abs() {
                    best = c;
                }
            }
        }
        let mag = eta.re.hypot(best);
        out.push(Mode {
            damping: eta.re,
            frequency: b,
            per_rev: best,
            damping_ratio: if mag > 0.0 { -eta.re / mag } else { 0.0 },
            dof,
            flap_share,
            inflow_share,
            pair: l.im > 0.0,
            multiplier: l,
        });
    }
    out.sort_by(|a, b| b.damping.partial_cmp(&a.damping).unwrap_or(std::cmp::Ordering::Equal));
    out
}

/// |det Φ − e^{∫tr A}| / e^{∫tr A}: Liouville's identity as an accuracy certificate.
pub fn liouville_error(phi: &[f64], n: usize, trace_integral: f64) -> (f64, f64) {
    let det = DMatrix::from_row_slice(n, n, phi).lu().determinant();
    let e = trace_integral.exp();
    ((det - e).abs() / e, det)
}

/// For an n-blade rotor without coupling: the largest distance between each of the
/// N exponents and its partner among the single-blade exponents, each single-blade
/// exponent taking exactly n partners. The single-blade set is the spectrum of blade 0's
/// own diagonal block of Φ (its transition matrix over one revolution).
pub fn repeat_error(phi: &[f64], n: usize, blades: usize, exps: &[C64]) -> Result<f64, StabilityError> {
    let bs = n / blades;
    let block: Vec<f64> = (0..bs).flat_map(|i| (0..bs).map(move |j| (i, j))).map(|(i, j)| phi[i * n + j]).collect();
    let reference: Vec<C64> = multipliers(&block, bs)?.into_iter().map(exponent).collect::<Result<_, _>>()?;
    // Greedy assignment by increasing distance, capacity `blades` per reference exponent.
    let mut cand: Vec<(f64, usize, usize)> = Vec::with_capacity(exps.len() * bs);
    for (i, e) in exps.iter().enumerate() {
        for (j, r) in reference.iter().enumerate() {
            cand.push(((e.c() - r.c()).norm(), i, j));
        }
    }
    cand.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    let mut used = vec![false; exps.len()];
    let mut cap = vec![blades; bs];
    let mut worst = 0.0f64;
    for (d, i, j) in cand {
        if !used[i] && cap[j] > 0 {
            used[i] = true;
            cap[j] -= 1;
            worst = worst.max(d);
        }
    }
    Ok(worst)
}
