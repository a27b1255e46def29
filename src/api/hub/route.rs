//! A sweep or map point's spectrum by the route its request names ([`PointRoute`]): the FTM
//! (the solver's method and scheme, a companion FTM for the error estimate), or where a
//! frame makes the coefficients constant (identical blades, n ≥ 3, in hover; any blades on
//! an isotropic support) the constant matrix W of that frame (docs/ground_resonance.md §4).
//!
//! **The constant route.** The exponents are W's eigenvalues, Im taken into (−½, ½] as the
//! FTM's are; the multipliers e^{2πλ}; Φ(2π) = L(0) e^{2πW} L(0)⁻¹, which the modes read as
//! they read an FTM. Each exponent's error estimate is its distance, modulo i, to the
//! matched exponent of that Φ's own spectrum (a second computation: the Schur form of
//! e^{2πW} rather than of W), plus W's largest change over the azimuths sampled (zero to
//! rounding where the frame is right) and the rounding allowance of the FTM route's
//! estimate. A mode damped so strongly that |e^{2πλ}| is within rounding of Φ's largest
//! entry (below 10³ ε N max|Φ|) has no meaningful exponent in Φ's spectrum: its estimate is
//! W's variation and the rounding allowance alone (W's Schur form is backward stable). Nothing is integrated: a point costs two N×N Schur forms
//! and one matrix exponential instead of two FTMs.

use super::report::hub_exponents;
use super::request::{HubConfig, PointRoute};
use crate::api::error::ApiError;
use crate::api::estimate::ROUNDING;
use crate::api::exponents::spectrum;
use crate::floquet::estimate::differences;
use crate::floquet::spectrum::{self as fspec, C64};
use crate::model::hub::{constant_route, constant_system, constant_transition, HubRotor};
use std::f64::consts::TAU;

/// What a point's route gives: the exponents and multipliers (least damped first), the
/// Φ(2π) the modes are read from, and each exponent's error estimate (None where none was
/// asked for; Some(None) where it was and could not be made).
pub struct PointSpectrum {
    pub rotor: HubRotor,
    pub phi: Vec<f64>,
    pub exponents: Vec<C64>,
    pub multipliers: Vec<C64>,
    pub errors: Option<Option<Vec<f64>>>,
}

/// The spectrum of `cfg`'s point by its route.
pub fn point_spectrum(cfg: &HubConfig) -> Result<PointSpectrum, ApiError> {
    match cfg.route {
        PointRoute::Ftm => {
            let x = hub_exponents(cfg)?;
            let errors = x.estimate.map(|e| e.ok().map(|e| e.exponents));
            Ok(PointSpectrum { rotor: x.rotor, phi: x.ftm.phi, exponents: x.exponents, multipliers: x.multipliers, errors })
        }
        PointRoute::Constant => constant_spectrum(cfg),
    }
}

/// λ as an exponent: Im λ taken into (−½, ½], as `floquet::spectrum::exponent` reads a
/// multiplier.
fn reduced(re: f64, im: f64) -> C64 {
    let mut f = im - im.round();
    if f <= -0.5 {
        f += 1.0;
    }
    C64 { re, im: f }
}

/// The constant route (module docs).
fn constant_spectrum(cfg: &HubConfig) -> Result<PointSpectrum, ApiError> {
    let rotor = HubRotor::new(&cfg.hub)?;
    let route = constant_route(&cfg.hub).ok_or_else(|| ApiError::Conflict("route = constant: no frame makes this rotor's coefficients constant".into()))?;
    let sys = constant_system(&rotor, route)?;
    let mut pairs: Vec<(C64, C64)> = sys
        .eigenvalues
        .iter()
        .map(|l| {
            let (s, c) = (TAU * l.im).sin_cos();
            let r = (TAU * l.re).exp();
            (reduced(l.re, l.im), C64 { re: r * c, im: r * s })
        })
        .collect();
    fspec::order(&mut pairs);
    let (exponents, multipliers): (Vec<C64>, Vec<C64>) = pairs.into_iter().unzip();
    let phi = constant_transition(&rotor, &sys)?;
    let errors = cfg.solver.error_estimate.then(|| {
        let (second, _) = spectrum(&phi, sys.dim).ok()?;
        let d = differences(&exponents, &second);
        let floor = 1e3 * f64::EPSILON * sys.dim as f64 * phi.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        let seen = |i: usize| multipliers[i].re.hypot(multipliers[i].im) > floor;
        Some(exponents.iter().zip(d).enumerate().map(|(i, (e, d))| if seen(i) { d } else { 0.0 } + sys.variation + ROUNDING * (1.0 + e.re.hypot(e.im))).collect())
    });
    Ok(PointSpectrum { rotor, phi, exponents, multipliers, errors })
}

#[cfg(test)]
mod tests {
    use super::reduced;

    #[test]
    fn an_eigenvalue_is_reduced_as_a_multiplier_is_read() {
        assert_eq!(reduced(-0.1, 0.715).im, 0.715 - 1.0);
        assert_eq!(reduced(-0.1, -1.5).im, 0.5);
        assert_eq!(reduced(-0.1, 0.5).im, 0.5);
        assert!((reduced(0.0, 2.25).im - 0.25).abs() < 1e-15);
    }
}
