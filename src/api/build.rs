//! The rotor of a configuration: its trim (solved as tightly as the exponents' figures need
//! where the bound covers it, docs/trim.md), its blades, their A(ψ) series and the inflow
//! coupling, and the trim's bound on the exponent error.

use crate::bound::{self, ExponentBound};
use crate::floquet;
use crate::integrators::Options;
use crate::model::inflow::{Coupling, InflowKind, InflowModel};
use crate::model::orbit::{Accuracy, FourierOrbit};
use crate::model::trim;
use crate::model::{AEval, Blade, Rotor, Variant};

use super::error::ApiError;
use super::config::{budget_hint, FtmConfig};
use super::exponents::ftm_spectrum;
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
    let opts = Options { deadline, ..cfg.options() };
    build_rotor_bounded(cfg, &opts, start, false).map(|b| (b.rotor, b.tr, b.seconds))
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

/// A configuration's rotor and trim, the trim's seconds and bound and, where the trim was
/// solved only as tightly as `trim_figures` need, the FTM its figures were checked on.
pub struct Bounded {
    pub rotor: Rotor,
    pub tr: trim::Trim,
    /// The trim's, with the FTMs of the tries solved again but not the last one's.
    pub seconds: f64,
    pub bound: Option<ExponentBound>,
    pub ftm: Option<floquet::Ftm>,
}

impl Bounded {
    /// The FTM of the rotor in `cfg`'s method and scheme: the one its figures were checked
    /// on, or computed now.
    pub fn ftm(&mut self, cfg: &FtmConfig, opts: &Options) -> Result<floquet::Ftm, ApiError> {
        match self.ftm.take() {
            Some(f) => Ok(f),
            None => floquet::ftm(&mut self.rotor, cfg.method, cfg.scheme, opts).map_err(|e| budget_hint(e, cfg)),
        }
    }
}

/// [`build_rotor_from`] with the trim's bound on the exponent error. With `figures` below
/// 8 (uncoupled blades, or blades coupled by dynamic inflow under a thrust condition) the
/// trim is solved to 10^−(f+3) first (or to the target a sweep's neighbour suggests: its own
/// times half its margin to the need) and the rotor's FTM computed; when the bound leaves
/// fewer than f figures of that FTM's exponents with a safety factor of 10
/// ([`excess`]) it is solved again to a target smaller by the excess (times 2), and failing
/// that at the tightest. `report`: compute the bound also when no loosening needs it.
pub fn build_rotor_bounded(cfg: &FtmConfig, opts: &Options, start: Option<trim::TrimStart>, report: bool) -> Result<Bounded, ApiError> {
    let t0 = crate::base::clock::now_seconds();
    let mut out = match cfg.trim_figures.filter(|&f| f < 8 && bounded(cfg)) {
        None => {
            let (rotor, tr, bound) = trimmed_rotor(cfg, opts.deadline, start, &Accuracy::TIGHT, report)?;
            Bounded { rotor, tr, seconds: 0.0, bound, ftm: None }
        }
        Some(f) => loosened(cfg, opts, start, f)?,
    };
    out.seconds = crate::base::clock::now_seconds() - t0 - out.ftm.as_ref().map_or(0.0, |m| m.seconds);
    Ok(out)
}

/// The trim of [`build_rotor_bounded`] for `f` figures: the tries, each checked on its FTM.
fn loosened(cfg: &FtmConfig, opts: &Options, start: Option<trim::TrimStart>, f: u32) -> Result<Bounded, ApiError> {
    // A sweep's neighbour suggests the first try (below).
    let mut tau = start.and_then(|s| s.tolerance).unwrap_or_else(|| first_target(f));
    // A looser try whose orbit or trim fails is no answer: the tightest trim is.
    let tight = |start| trimmed_rotor(cfg, opts.deadline, start, &Accuracy::TIGHT, true);
    let first = match trimmed_rotor(cfg, opts.deadline, start, &Accuracy::at(tau), true) {
        Ok(o) => o,
        Err(e) if Accuracy::at(tau).is_tight() => return Err(e),
        Err(_) => tight(start)?,
    };
    let (mut out, mut x) = checked(cfg, opts, first, f)?;
    for _ in 0..2 {
        // At the tightest there is nothing tighter to try.
        if x <= 1.0 || out.tr.accuracy.is_tight() {
            break;
        }
        tau = if x.is_finite() { tau / (2.0 * x) } else { 0.0 };
        let warm = Some(trim::TrimStart::of(&out.tr));
        let next = match trimmed_rotor(cfg, opts.deadline, warm, &Accuracy::at(tau), true) {
            Ok(o) => o,
            Err(_) => tight(warm)?,
        };
        (out, x) = checked(cfg, opts, next, f)?;
    }
    if x > 1.0 && !out.tr.accuracy.is_tight() {
        // Two tighter tries still leave fewer figures than asked: the tightest trim.
        out = checked(cfg, opts, tight(Some(trim::TrimStart::of(&out.tr)))?, f)?.0;
    } else if x.is_finite() && x > 0.0 && !out.tr.accuracy.is_tight() {
        // The next point's first try: the target that leaves it a factor 2 below the need
        // (the bound is about proportional to τ), at most 10^−(f+3).
        out.tr.next_tolerance = aimed(tau, x, f, 0.5);
    }
    Ok(out)
}

/// A try of [`loosened`] with its FTM and the bound's excess over the need of `f` figures
/// of that FTM's exponents (∞ without a bound).
fn checked(cfg: &FtmConfig, opts: &Options, (mut rotor, tr, bound): (Rotor, trim::Trim, Option<ExponentBound>), f: u32) -> Result<(Bounded, f64), ApiError> {
    let ftm = floquet::ftm(&mut rotor, cfg.method, cfg.scheme, opts).map_err(|e| budget_hint(e, cfg))?;
    let exponents = ftm_spectrum(&ftm)?.0;
    let x = bound.as_ref().map_or(f64::INFINITY, |b| excess(b, f, &exponents));
    Ok((Bounded { rotor, tr, seconds: 0.0, bound, ftm: Some(ftm) }, x))
}
