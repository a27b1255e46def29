//! The rotor of a configuration: its trim (solved as tightly as the exponents' figures need
//! where the bound covers it, docs/trim.md), its blades, their A(ψ) series and the inflow
//! coupling, and the trim's bound on the exponent error.

use crate::model::inflow::{Coupling, InflowKind, InflowModel};
use crate::bound::{self, ExponentBound, TrimErrors};
use crate::model::orbit::{Accuracy, FourierOrbit};
use crate::model::trim;
use crate::model::{AEval, Blade, Rotor, Variant};

use super::error::ApiError;
use super::config::FtmConfig;
use crate::bound::need::{aimed, excess, first_target};

/// Trim the blade of a configuration and build its rotor.
pub fn build_rotor(cfg: &FtmConfig) -> Result<(Rotor, trim::Trim, f64), ApiError> {
    build_rotor_until(cfg, None)
}

/// [`build_rotor`] giving up at a wall-clock deadline.
pub fn build_rotor_until(cfg: &FtmConfig, deadline: Option<f64>) -> Result<(Rotor, trim::Trim, f64), ApiError> {
    build_rotor_from(cfg, deadline, None)
}

/// [`build_rotor_until`] with the trim started from `start` (a neighbouring solution).
pub fn build_rotor_from(
    cfg: &FtmConfig,
    deadline: Option<f64>,
    start: Option<trim::TrimStart>,
) -> Result<(Rotor, trim::Trim, f64), ApiError> {
    build_rotor_bounded(cfg, deadline, start, false).map(|(r, t, s, _)| (r, t, s))
}

/// The rotor of a configuration with its trim solved to `acc` (and, with inflow, its
/// blades coupled about the trim's uniform λ and thrust), and the trim's bound on the
/// exponent error.
pub(super) fn trimmed_rotor(
    cfg: &FtmConfig,
    deadline: Option<f64>,
    start: Option<trim::TrimStart>,
    acc: &Accuracy,
    want_bound: bool,
) -> Result<(Rotor, trim::Trim, Option<ExponentBound>), ApiError> {
    let tr = trim::trim_to(&cfg.params, cfg.variant, cfg.trim, trim::TRIM_MAX_ITER, deadline, start, acc)?;
    let blade = Blade::new(tr.params(&cfg.params), cfg.variant);
    let orbit: FourierOrbit = tr.orbit.clone();
    let mut rotor = Rotor::new_to(blade, orbit, cfg.blades, cfg.eval, acc.a_series_target);
    if cfg.inflow.inflow != InflowKind::None {
        // The inflow perturbation is about the trim's uniform λ and its thrust.
        let p = &cfg.params;
        let model = InflowModel::new(cfg.inflow, p.mu, tr.lam, p.sigma * tr.loads.ct_sigma, p.sigma).map_err(ApiError::Conflict)?;
        let mut coupling = Coupling::new(model, cfg.blades);
        coupling.fit_to(&rotor.blade, &rotor.orbit, acc.a_series_target);
        rotor = rotor.with_coupling(coupling);
    }
    let bound = if want_bound { trim_bound(&rotor, &tr) } else { None };
    Ok((rotor, tr, bound))
}

/// The trim's bound on the exponent error of `rotor` built about `tr` (docs/trim.md; §5
/// for blades coupled by dynamic inflow), with the series errors of the rotor's A(ψ).
pub fn trim_bound(rotor: &Rotor, tr: &trim::Trim) -> Option<ExponentBound> {
    let (series_error, border_error) = series_errors(rotor);
    match rotor.coupling() {
        None => bound::bound(&rotor.blade, tr, series_error),
        Some(c) => bound::coupled_bound(&rotor.blade, tr, &c.model, rotor.blades, series_error, border_error),
    }
}

/// The error terms [`trim_bound`] would multiply by its coefficients, without computing
/// them ([`bound::trim_errors`]; None for a shooting orbit with a residual).
pub fn trim_errors(rotor: &Rotor, tr: &trim::Trim) -> Option<TrimErrors> {
    let (series_error, border_error) = series_errors(rotor);
    bound::trim_errors(&rotor.blade, tr, rotor.coupling().map(|c| &c.model), series_error, border_error)
}

/// The A(ψ) series' entry errors of the blade rows and of the inflow border (0 where A
/// comes from dual numbers).
fn series_errors(rotor: &Rotor) -> (f64, f64) {
    if rotor.a_eval() != AEval::Fourier {
        return (0.0, 0.0);
    }
    let series = rotor.a_series().map_or(0.0, |s| s.truncation_error);
    (series, rotor.coupling().and_then(|c| c.series()).map_or(0.0, |s| s.truncation_error))
}

/// Whether `trim_figures` can loosen the trim of `cfg`: the bound covers uncoupled blades
/// with an orbit, and blades coupled by dynamic inflow under a trim with a thrust condition
/// (docs/trim.md §5).
pub(super) fn bounded(cfg: &FtmConfig) -> bool {
    match cfg.inflow.inflow {
        InflowKind::None => cfg.variant != Variant::ClassicFlap,
        InflowKind::Dynamic => cfg.variant != Variant::ClassicFlap && cfg.trim != trim::TrimMode::Fixed,
        InflowKind::QuasiSteady => false,
    }
}

/// [`build_rotor_from`] with the trim's bound on the exponent error. With `figures` below
/// 8 (uncoupled blades, or blades coupled by dynamic inflow under a thrust condition) the trim is solved to 10^−(f+3) first (or to the target a sweep's
/// neighbour suggests: its own times half its margin to the need); when its bound leaves
/// fewer than f figures with a safety factor of 10 it is solved again to a target smaller
/// by the excess (times 2), and failing that at the tightest. `report`: compute the bound
/// also when no loosening needs it.
pub fn build_rotor_bounded(
    cfg: &FtmConfig,
    deadline: Option<f64>,
    start: Option<trim::TrimStart>,
    report: bool,
) -> Result<(Rotor, trim::Trim, f64, Option<ExponentBound>), ApiError> {
    let t0 = crate::base::clock::now_seconds();
    let loose = cfg.trim_figures.filter(|&f| f < 8 && bounded(cfg));
    let (rotor, tr, bound) = match loose {
        None => trimmed_rotor(cfg, deadline, start, &Accuracy::TIGHT, report)?,
        Some(f) => {
            // A sweep's neighbour suggests the first try (below).
            let mut tau = start.and_then(|s| s.tolerance).unwrap_or_else(|| first_target(f));
            // A looser try that fails (its orbit or its trim) is no answer: the tightest trim is.
            let tight = |start| trimmed_rotor(cfg, deadline, start, &Accuracy::TIGHT, true);
            let mut out = match trimmed_rotor(cfg, deadline, start, &Accuracy::at(tau), true) {
                Ok(o) => o,
                Err(e) if Accuracy::at(tau).is_tight() => return Err(e),
                Err(_) => tight(start)?,
            };
            let mut x = out.2.as_ref().map_or(f64::INFINITY, |b| excess(b, f));
            for _ in 0..2 {
                // At the tightest there is nothing tighter to try.
                if x <= 1.0 || out.1.accuracy.is_tight() {
                    break;
                }
                tau = if x.is_finite() { tau / (2.0 * x) } else { 0.0 };
                let warm = Some(trim::TrimStart::of(&out.1));
                out = match trimmed_rotor(cfg, deadline, warm, &Accuracy::at(tau), true) {
                    Ok(o) => o,
                    Err(_) => tight(warm)?,
                };
                x = out.2.as_ref().map_or(f64::INFINITY, |b| excess(b, f));
            }
            if x > 1.0 && !out.1.accuracy.is_tight() {
                // Two tighter tries still leave fewer figures than asked: the tightest trim.
                out = trimmed_rotor(cfg, deadline, Some(trim::TrimStart::of(&out.1)), &Accuracy::TIGHT, true)?;
            } else if x.is_finite() && x > 0.0 && !out.1.accuracy.is_tight() {
                // The next point's first try: the target that leaves it a factor 2 below the
                // need (the bound is about proportional to τ), at most 10^−(f+3).
                out.1.next_tolerance = aimed(tau, x, f, 0.5);
            }
            out
        }
    };
    let secs = crate::base::clock::now_seconds() - t0;
    Ok((rotor, tr, secs, bound))
}
