//! One configuration of the rotor on a moving hub end to end: its FTM in the method and
//! scheme asked for, the exponents and their error estimates, Liouville's trace check and,
//! where the coefficients are constant in some frame, the second route beside the FTM: the
//! eigenvalues of the constant matrix (and for isotropic identical blades Coleman's quartic
//! and the Deutsch margin), with how far they are from the FTM's exponents modulo i.

use crate::base::named::Named;
use crate::floquet;
use crate::floquet::estimate::distance;
use crate::floquet::spectrum::{self, C64};
use crate::integrators::{LinearOde, Stats};
use crate::model::hub::{coleman_quartic, constant_route, constant_system, deutsch, ColemanEstimate, ConstantRoute, HubParams, HubRotor};
use serde::Serialize;

use super::modes::{hub_modes, HubMode};
use super::request::{HubConfig, PointRoute};
use crate::api::config::FtmConfig;
use crate::floquet::spectrum::Mode;
use crate::floquet::verdict::{verdict, ModeError, Verdict};
use crate::api::config::budget_hint;
use crate::api::error::ApiError;
use crate::api::estimate::{self, ErrorEstimate};
use crate::api::exponents::ftm_spectrum;

/// What a hub configuration gives.
#[derive(Clone, Debug, Serialize)]
pub struct HubReport {
    pub params: HubParams,
    /// The rotor speed (rad/s) a dimensional rotor was converted at.
    pub omega: Option<f64>,
    /// That SI rotor (before the request's `params` changed any of the converted values):
    /// its I_b and R, with Ω, turn every parameter and frequency back into SI units.
    pub dimensional: Option<crate::model::hub::Dimensional>,
    pub method: &'static str,
    pub scheme: &'static str,
    pub tol: Option<f64>,
    pub steps: Option<u64>,
    /// States: the blades' (2 or 4 each) then the hub's x, y, x′, y′.
    pub n: usize,
    /// η = ln Λ / 2π, Im η in (−½, ½], least damped first, and their multipliers.
    pub exponents: Vec<C64>,
    pub multipliers: Vec<C64>,
    /// The modes named from their eigenvectors (`super::modes`), least damped first, each
    /// with its error estimate where one was made.
    pub modes: Vec<HubModeReport>,
    /// Stable, unstable or cannot tell, weighing each mode's damping against its estimate.
    pub verdict: Option<Verdict>,
    /// Each exponent's error estimate (docs/numerics.md §11), null without one.
    pub error_estimate: Option<ErrorEstimate>,
    pub error_estimate_note: Option<String>,
    /// Whether the coefficients are periodic in every frame the model has (dissimilar blades
    /// on an anisotropic support, two blades on one): then Floquet theory is the only exact
    /// route, and no constant matrix is shown beside it.
    pub periodic: bool,
    /// Whether the blades are identical (`HubParams::identical_blades`): the cyclic schemes,
    /// one blade passage and (S⁻¹Φ(2π/n))ⁿ, apply.
    pub identical_blades: bool,
    pub constant: Option<ConstantCheck>,
    /// Isotropic identical blades, lag only: the roots of Coleman's quartic (fixed frame,
    /// per rev) and how far the nearest FTM exponent (or its conjugate) is from each, modulo i.
    pub coleman: Option<ColemanCheck>,
    /// Coleman's two-mode estimate and the Deutsch margin a b / κ² (the same rotors).
    pub deutsch: Option<ColemanEstimate>,
    /// |det Φ − e^∫trA| / e^∫trA: a necessary check of the FTM, which a wrong answer can pass.
    pub liouville_error: f64,
    pub stats: Stats,
    pub seconds: f64,
    /// What the route and scheme mean for this rotor, in words.
    pub note: String,
}

/// A named mode and its error estimate.
#[derive(Clone, Debug, Serialize)]
pub struct HubModeReport {
    #[serde(flatten)]
    pub mode: HubMode,
    /// The estimate of its exponent's error (modulo i), null where none was made.
    pub error: Option<f64>,
}

/// The constant matrix's eigenvalues beside the FTM's exponents.
#[derive(Clone, Debug, Serialize)]
pub struct ConstantCheck {
    pub route: ConstantRoute,
    pub eigenvalues: Vec<C64>,
    /// The largest distance, modulo i, from an FTM exponent to the nearest eigenvalue and
    /// from an eigenvalue to the nearest exponent.
    pub max_difference: f64,
    /// max |W(ψ) − W(0)| over the azimuths sampled: how constant the frame's matrix is.
    pub variation: f64,
}

/// Coleman's quartic beside the FTM.
#[derive(Clone, Debug, Serialize)]
pub struct ColemanCheck {
    pub roots: Vec<C64>,
    pub max_difference: f64,
}

/// A hub configuration's FTM, exponents and their error estimate (None where none was
/// asked for; Err(why) where it failed), without the modes or the checks: what a sweep or
/// map point needs.
pub fn hub_exponents(cfg: &HubConfig) -> Result<Exponents, ApiError> {
    let s = &cfg.solver;
    let opts = s.options_until(crate::base::clock::now_seconds());
    let mut rotor = HubRotor::new(&cfg.hub)?;
    let ftm = floquet::ftm(&mut rotor, s.method, s.scheme, &opts).map_err(|e| budget_hint(e, s))?;
    let (exponents, multipliers, _) = ftm_spectrum(&ftm)?;
    let estimate = s.error_estimate.then(|| estimate::estimate(s, &mut rotor, &ftm, &exponents, None, &opts));
    Ok(Exponents { rotor, ftm, exponents, multipliers, estimate })
}

/// What [`hub_exponents`] gives.
pub struct Exponents {
    pub rotor: HubRotor,
    pub ftm: floquet::Ftm,
    pub exponents: Vec<C64>,
    pub multipliers: Vec<C64>,
    pub estimate: Option<Result<ErrorEstimate, String>>,
}

/// Run one hub configuration.
pub fn run_hub(cfg: &HubConfig) -> Result<HubReport, ApiError> {
    if cfg.route == PointRoute::Constant {
        return Err(ApiError::Conflict("route = constant is a sweep's or a map's (their points); a report computes the FTM and shows the constant matrix's eigenvalues beside it (its constant check): leave route out".into()));
    }
    let start = crate::base::clock::now_seconds();
    let s = &cfg.solver;
    let Exponents { mut rotor, ftm, exponents, multipliers, estimate } = hub_exponents(cfg)?;
    let (error_estimate, error_estimate_note) = match estimate {
        Some(Ok(e)) => (Some(e), None),
        Some(Err(why)) => (None, Some(format!("No error estimate: {why}"))),
        None => (None, Some("No error estimate was made (error_estimate = false).".into())),
    };
    let named = hub_modes(&mut rotor, &ftm.phi, &exponents, &multipliers, s.options_until(start).deadline)?;
    let (modes, verdict) = judged(s, &ftm, named, &exponents, error_estimate.as_ref());
    let traced = std::cell::RefCell::new(HubRotor::new(&cfg.hub)?);
    let (ti, _) = floquet::trace_integral(|psi| trace(&mut traced.borrow_mut(), psi));
    let (liouville_error, _) = spectrum::liouville_error(&ftm.phi, ftm.n, ti);
    let constant = constant_check(&rotor, &exponents)?;
    let coleman = coleman_quartic(&cfg.hub).map(|roots| {
        let roots: Vec<C64> = roots.iter().map(|&r| C64::from(r)).collect();
        let max_difference = roots.iter().map(|&r| nearest(&exponents, r).min(nearest(&exponents, C64 { re: r.re, im: -r.im }))).fold(0.0, f64::max);
        ColemanCheck { roots, max_difference }
    });
    let periodic = constant.is_none();
    Ok(HubReport {
        note: note(&cfg.hub, s.scheme, periodic),
        params: cfg.hub.clone(),
        omega: cfg.omega,
        dimensional: cfg.dimensional.clone(),
        method: s.method.name(),
        scheme: s.scheme.name(),
        // The setting that ran: the default tolerance or step count where none was given.
        tol: s.options().fixed_steps.is_none().then(|| s.tol.unwrap_or(crate::api::DEFAULT_TOL)),
        steps: s.options().fixed_steps.or((!s.method.is_adaptive()).then_some(crate::api::DEFAULT_STEPS)),
        n: ftm.n,
        exponents,
        multipliers,
        modes,
        verdict,
        error_estimate,
        error_estimate_note,
        periodic,
        identical_blades: cfg.hub.identical_blades(),
        constant,
        coleman,
        deutsch: deutsch(&cfg.hub),
        liouville_error,
        stats: ftm.stats,
        seconds: crate::base::clock::now_seconds() - start,
    })
}

/// Each mode with its error estimate, and the verdict they give (by the sign alone without
/// estimates; every error unknown where the estimate was asked for and failed).
fn judged(s: &FtmConfig, ftm: &floquet::Ftm, named: Vec<HubMode>, exponents: &[C64], e: Option<&ErrorEstimate>) -> (Vec<HubModeReport>, Option<Verdict>) {
    let unknown = ModeError { integration: f64::INFINITY, fixed: 0.0 };
    let parts: Vec<ModeError> = named.iter().map(|m| match e {
        Some(e) => exponents.iter().position(|x| *x == m.exponent).map_or(unknown, |i| e.part(i)),
        None => unknown,
    }).collect();
    let as_modes: Vec<Mode> = named.iter().zip(&parts).map(|(m, p)| verdict_mode(m, s.error_estimate.then(|| p.total()))).collect();
    let verdict = if s.error_estimate { verdict(&as_modes, Some((&parts, estimate::setting(s, ftm)))) } else { verdict(&as_modes, None) };
    let modes = named.into_iter().zip(&parts).map(|(mode, p)| HubModeReport { mode, error: s.error_estimate.then(|| p.total()) }).collect();
    (modes, verdict)
}

/// A hub mode as the verdict reads one: its degree of freedom (the leading share's: lag,
/// flap or body) and its fixed-frame frequency.
fn verdict_mode(m: &HubMode, error: Option<f64>) -> Mode {
    let lead = m.shares.first().map_or("", |(g, _)| g.as_str());
    let dof = ["lag", "flap", "body", "inflow"].into_iter().find(|d| lead.starts_with(d)).unwrap_or("body");
    Mode {
        damping: m.damping,
        error,
        frequency: m.exponent.im,
        per_rev: m.fixed_frame_frequency,
        damping_ratio: m.damping_ratio,
        dof,
        flap_share: 0.0,
        inflow_share: 0.0,
        pair: m.pair,
        multiplier: m.multiplier,
        shape: Vec::new(),
        vector: None,
        name: m.name.clone(),
        multiblade: Default::default(),
        fixed_frame_frequency: Some(m.fixed_frame_frequency),
        passage_multiplier: None,
        passage_frequency: None,
    }
}

/// tr A(ψ) of the rotor.
fn trace(rotor: &mut HubRotor, psi: f64) -> f64 {
    let n = rotor.dim();
    let mut a = vec![0.0; n * n];
    rotor.eval_a(psi);
    rotor.dense_a(&mut a);
    (0..n).map(|i| a[i * n + i]).sum()
}

/// The distance modulo i from `z` to the nearest of `exponents` (∞ for none).
fn nearest(exponents: &[C64], z: C64) -> f64 {
    exponents.iter().map(|&e| distance(e, z)).fold(f64::INFINITY, f64::min)
}

/// The constant route's eigenvalues against the FTM's exponents, where a route applies.
fn constant_check(rotor: &HubRotor, exponents: &[C64]) -> Result<Option<ConstantCheck>, ApiError> {
    let Some(route) = constant_route(rotor.params()) else { return Ok(None) };
    let w = constant_system(rotor, route)?;
    let eigenvalues: Vec<C64> = w.eigenvalues.iter().map(|&l| C64::from(l)).collect();
    let one = exponents.iter().map(|&e| nearest(&eigenvalues, e)).fold(0.0, f64::max);
    let other = eigenvalues.iter().map(|&l| nearest(exponents, l)).fold(0.0, f64::max);
    Ok(Some(ConstantCheck { route, eigenvalues, max_difference: one.max(other), variation: w.variation }))
}

/// The report's words on the frame and the scheme.
fn note(p: &HubParams, scheme: floquet::Scheme, periodic: bool) -> String {
    let frame = match constant_route(p) {
        Some(ConstantRoute::Multiblade) => "identical blades in hover: constant in multiblade coordinates, so the constant matrix's eigenvalues are shown beside the FTM's exponents as a check",
        Some(ConstantRoute::RotatingHub) => "an isotropic support: constant with the hub in axes turning with the rotor, so the constant matrix's eigenvalues are shown beside the FTM's exponents as a check",
        None => "periodic in every frame (dissimilar blades, two blades on an anisotropic support, or two blades on a body that rolls or pitches): Floquet theory is the only exact route",
    };
    let passage = if scheme.is_cyclic() {
        "; the FTM over one blade passage (identical blades)"
    } else if periodic && !p.identical_blades() {
        "; the FTM over the full revolution (the blade-passage scheme does not apply to dissimilar blades)"
    } else {
        ""
    };
    format!("Rotor on a moving hub, {} blades: {frame}{passage}.", p.n)
}
