//! Accuracy as the paper measures it, and reference values to measure it against.
//!
//! Significant figures follow the paper's eq. (14) (Conte & de Boor): x* agrees with x to
//! r figures when |x − x*|/|x| ≤ ½·10^(1−r).

use crate::base::sort::sort_by;
use crate::api::{self, ApiError};
use crate::floquet::{self, Scheme};
use crate::integrators::{LinearOde, Method, Options};
use crate::floquet::spectrum::C64;
use serde::Serialize;

/// The largest r with rel ≤ ½·10^(1−r), capped at 17 (exact agreement).
pub fn significant_figures(rel: f64) -> u32 {
    if !rel.is_finite() {
        return 0;
    }
    if rel <= 0.0 {
        return 17;
    }
    let r = (1.0 - (2.0 * rel).log10()).floor();
    r.clamp(0.0, 17.0) as u32
}

/// Pair each computed exponent with a distinct reference exponent, nearest first.
/// Returns, for each reference index, the index of its partner in `got`.
pub fn match_exponents(got: &[C64], reference: &[C64]) -> Vec<usize> {
    let mut cand: Vec<(f64, usize, usize)> = Vec::with_capacity(got.len() * reference.len());
    for (i, g) in got.iter().enumerate() {
        for (j, r) in reference.iter().enumerate() {
            cand.push(((g.re - r.re).hypot(g.im - r.im), i, j));
        }
    }
    sort_by(&mut cand, |a, b| a.0.total_cmp(&b.0));
    let mut partner = vec![usize::MAX; reference.len()];
    let mut used = vec![false; got.len()];
    for (_, i, j) in cand {
        if !used[i] && partner[j] == usize::MAX {
            used[i] = true;
            partner[j] = i;
        }
    }
    partner
}

/// Errors of one run against a reference, per exponent (in the reference's order).
#[derive(Clone, Debug, Serialize)]
pub struct Accuracy {
    /// |Re η − Re η*| / |Re η*| per exponent.
    pub damping_rel_error: Vec<f64>,
    /// Significant figures of each damping value (eq. 14).
    pub damping_figures: Vec<u32>,
    /// The fewest figures over all damping values: the run's accuracy in the paper's sense.
    pub min_figures: u32,
    /// The largest damping relative error.
    pub max_damping_rel_error: f64,
    /// ||Λ| − |Λ*|| / |Λ*| per multiplier.
    pub modulus_rel_error: Vec<f64>,
    /// |Im η − Im η*| / |Im η*| per exponent (absolute for real multipliers).
    pub frequency_rel_error: Vec<f64>,
    /// max |Φ − Φ*| / max |Φ*|.
    pub ftm_rel_error: f64,
}

/// Compare a run's spectrum and FTM with a reference.
pub fn accuracy(exps: &[C64], mults: &[C64], phi: &[f64], r: &Reference) -> Accuracy {
    let partner = match_exponents(exps, &r.exponents);
    let mut dre = Vec::new();
    let mut figs = Vec::new();
    let mut mod_err = Vec::new();
    let mut freq = Vec::new();
    for (j, &i) in partner.iter().enumerate() {
        let (e, x) = (exps[i], r.exponents[j]);
        let rel = (e.re - x.re).abs() / x.re.abs();
        dre.push(rel);
        figs.push(significant_figures(rel));
        let (m, mx) = (mults[i], r.multipliers[j]);
        let (a, b) = (m.re.hypot(m.im), mx.re.hypot(mx.im));
        mod_err.push((a - b).abs() / b);
        freq.push(if x.im.abs() > 1e-12 { (e.im - x.im).abs() / x.im.abs() } else { (e.im - x.im).abs() });
    }
    let scale = r.ftm.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let ftm_err = phi.iter().zip(&r.ftm).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale;
    Accuracy {
        min_figures: figs.iter().copied().min().unwrap_or(0),
        max_damping_rel_error: dre.iter().copied().fold(0.0, f64::max),
        damping_rel_error: dre,
        damping_figures: figs,
        modulus_rel_error: mod_err,
        frequency_rel_error: freq,
        ftm_rel_error: ftm_err,
    }
}

/// Reference exponents of a configuration: a high-order method at tight tolerance,
/// cross-checked by a second, different method.
#[derive(Clone, Debug, Serialize)]
pub struct Reference {
    pub method: &'static str,
    pub tol: f64,
    pub exponents: Vec<C64>,
    pub multipliers: Vec<C64>,
    pub ftm: Vec<f64>,
    pub check_method: &'static str,
    pub check_setting: String,
    /// Largest |η − η_check| over the exponents.
    pub agreement: f64,
    /// Largest relative damping difference between the two.
    pub damping_agreement: f64,
}

/// The primary reference method and tolerance, and the check.
fn reference_methods() -> (Method, f64, Method, Options) {
    let primary = Method::from_name("dop853").unwrap_or(Method::Dopri5);
    let (check, opts) = if primary == Method::Dopri5 {
        (Method::Rk4, Options { fixed_steps: Some(4096), ..Options::default() })
    } else {
        (Method::Dopri5, Options::with_tol(Method::Dopri5, 1e-13))
    };
    (primary, 1e-13, check, opts)
}

/// Compute the reference for a built rotor (single pass, its evaluation mode).
pub fn reference(rotor: &mut dyn LinearOde) -> Result<Reference, ApiError> {
    let (m1, tol, m2, o2) = reference_methods();
    let o1 = Options::with_tol(m1, tol);
    let f1 = floquet::ftm(rotor, m1, Scheme::SinglePass, &o1)?;
    let (e1, l1) = api::spectrum(&f1.phi, f1.n)?;
    let f2 = floquet::ftm(rotor, m2, Scheme::SinglePass, &o2)?;
    let (e2, _) = api::spectrum(&f2.phi, f2.n)?;
    let partner = match_exponents(&e2, &e1);
    let mut agreement = 0.0f64;
    let mut dagr = 0.0f64;
    for (j, &i) in partner.iter().enumerate() {
        agreement = agreement.max((e2[i].re - e1[j].re).hypot(e2[i].im - e1[j].im));
        dagr = dagr.max((e2[i].re - e1[j].re).abs() / e1[j].re.abs());
    }
    let check_setting = match o2.fixed_steps {
        Some(k) => format!("{k} steps"),
        None => format!("tol {:e}", o2.rtol),
    };
    Ok(Reference {
        method: m1.name(),
        tol,
        exponents: e1,
        multipliers: l1,
        ftm: f1.phi,
        check_method: m2.name(),
        check_setting,
        agreement,
        damping_agreement: dagr,
    })
}
