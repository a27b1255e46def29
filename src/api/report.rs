//! One configuration end to end, trim → A(ψ) → FTM → spectrum → modes and checks, and the
//! report the CLI prints with `--json` and the page receives ([`FtmReport`]).

use crate::floquet;
use crate::integrators::Stats;
use crate::model::inflow::InflowModel;
use crate::model::params::{self};
use crate::model::presets;
use crate::model::trim;
use crate::model::Rotor;
use crate::base::named::Named;
use crate::floquet::spectrum::{self, Mode, C64};
use serde::Serialize;

use crate::bound::ExponentBound;
use super::error::ApiError;
use super::config::{ConfigSummary, FtmConfig, FtmRequest};
use super::build::{build_rotor_bounded, Bounded};
use super::estimate::{self, ErrorEstimate};
use super::exponents::ftm_spectrum;
use super::plausibility::{self as plausible, Plausibility, TrimmedCase};

/// Counts and time of one FTM: the integrator's [`Stats`] (flattened into the same JSON
/// object) and the integration's wall time.
#[derive(Clone, Debug, Serialize)]
pub struct RunStats {
    #[serde(flatten)]
    pub counts: Stats,
    pub seconds: f64,
}

/// The trim as found.
#[derive(Clone, Debug, Serialize)]
pub struct TrimReport {
    pub mode: &'static str,
    pub th0: f64,
    pub thc: f64,
    pub ths: f64,
    pub lam: f64,
    pub iterations: usize,
    pub residual: f64,
    pub ct_sigma: f64,
    pub ch_sigma: f64,
    pub beta0: f64,
    pub beta1c: f64,
    pub beta1s: f64,
    pub zeta0: f64,
    /// y*(0) = [β, ζ, β′, ζ′].
    pub y0: [f64; 4],
    /// How the orbit was found: "shooting" (Newton shooting, DOP853), "harmonic-balance"
    /// (the looser trims, docs/trim.md §6: its Newton iterations are `shooting_iterations`,
    /// its error estimate `truncation_error`, `shooting_residual` 0), null without an orbit.
    pub orbit_solver: Option<crate::model::orbit::OrbitSolver>,
    pub shooting_iterations: usize,
    pub shooting_residual: f64,
    /// Fourier harmonics kept for y*(ψ).
    pub harmonics: usize,
    pub samples: usize,
    /// Largest deviation of the Fourier series from the integrated orbit.
    pub truncation_error: f64,
    /// The target the orbit, the trim and the series were solved to (1e-12: the tightest).
    pub tolerance: f64,
    /// First-order bound on the exponents' error from the trim (docs/trim.md); None for
    /// coupled blades and the classic flap equation.
    pub bound: Option<crate::bound::ExponentBound>,
    pub seconds: f64,
}

/// Everything one FTM run gives.
#[derive(Clone, Debug, Serialize)]
pub struct FtmReport {
    pub config: ConfigSummary,
    /// N = states per blade × blades (+ 3 inflow states with dynamic inflow).
    pub n: usize,
    /// η = ln Λ / 2π, least damped first, conjugates as (+, −).
    pub exponents: Vec<C64>,
    /// Λ in the same order.
    pub multipliers: Vec<C64>,
    pub modes: Vec<Mode>,
    /// Φ(2π), row-major N×N.
    pub ftm: Vec<f64>,
    pub stats: RunStats,
    /// |det Φ − e^{∫tr A}| / e^{∫tr A}.
    pub liouville_error: f64,
    pub det_ftm: f64,
    /// ∫₀^{2π} tr A dψ and its quadrature error bound.
    pub trace_integral: f64,
    pub trace_integral_error: f64,
    /// n > 1: largest distance of the N exponents from n copies of the single-blade set.
    pub repeat_error: Option<f64>,
    pub trim: TrimReport,
    /// Nonzeros of A(ψ) and N².
    pub nonzeros: usize,
    /// What the preset is and how it relates to the paper.
    pub note: Option<String>,
    /// Stable, unstable or cannot tell (a damping within its error estimate of zero), the
    /// mode it is about and how fast a disturbance in it halves or doubles.
    pub verdict: Option<crate::floquet::verdict::Verdict>,
    /// Each exponent's estimated error and how it was found (a companion FTM); null when
    /// none was made, with the reason in `error_estimate_note`.
    pub error_estimate: Option<ErrorEstimate>,
    pub error_estimate_note: Option<String>,
    /// The inflow operator (M, K and the mass flow they came from) with coupled blades.
    pub inflow: Option<InflowModel>,
    /// The limits of the model's range of validity the case passes (attached flow, small
    /// angles); empty within them. The case is computed either way.
    pub plausibility: Vec<Plausibility>,
}

/// Run one configuration end to end.
pub fn run_ftm(cfg: &FtmConfig) -> Result<FtmReport, ApiError> {
    run_ftm_from(cfg, None)
}

/// [`run_ftm`] with the trim started from `warm` (sweeps start each point from its
/// neighbour; the result is the same to the trim's and the orbit's tolerances).
pub fn run_ftm_from(cfg: &FtmConfig, warm: Option<trim::TrimStart>) -> Result<FtmReport, ApiError> {
    cfg.validate()?;
    let start = crate::base::clock::now_seconds();
    run_ftm_rotor(cfg, warm, start).map(|(report, _)| report)
}

/// [`run_ftm_from`] for a job that started at `start` (its budget runs from then), giving
/// the rotor as well, for a computation that goes on with it (the time response).
pub(crate) fn run_ftm_rotor(cfg: &FtmConfig, warm: Option<trim::TrimStart>, start: f64) -> Result<(FtmReport, Rotor), ApiError> {
    let opts = cfg.options_until(start);
    let mut built = build_rotor_bounded(cfg, &opts, warm, true)?;
    let ftm = built.ftm(cfg, &opts)?;
    let Bounded { mut rotor, tr, seconds: trim_seconds, bound, .. } = built;
    let n = ftm.n;
    let (exponents, multipliers, mu) = ftm_spectrum(&ftm)?;
    let passage = ftm.passage.as_ref().map(|p| spectrum::PassageSpectrum { r: &p.r, mu: &mu, blades: p.blades });
    let mut modes = spectrum::modes(&ftm.phi, n, &multipliers, rotor.bs, rotor.blade_states(), cfg.params.p, cfg.params.wz, passage.as_ref());
    let (error_estimate, error_estimate_note) = estimated(cfg, &mut rotor, &ftm, &exponents, bound.as_ref(), &opts);
    let verdict = judged(cfg, &ftm, &mut modes, &multipliers, error_estimate.as_ref());
    let (ti, ti_err) = floquet::trace_integral(|psi| rotor.trace(psi));
    let (liouville_error, det_ftm) = spectrum::liouville_error(&ftm.phi, n, ti);
    let repeat_error = if cfg.blades > 1 && rotor.coupling().is_none() { Some(spectrum::repeat_error(&ftm.phi, n, cfg.blades, &exponents)?) } else { None };
    let note = run_note(cfg);
    let ld = tr.loads;
    let plausibility = plausible::check(&TrimmedCase { ct_sigma: ld.ct_sigma, th0: tr.th0, thc: tr.thc, ths: tr.ths, thtw: cfg.params.thtw, orbit: &tr.orbit });
    let report = FtmReport {
        config: cfg.summary(),
        n,
        exponents,
        multipliers,
        modes,
        stats: RunStats { counts: ftm.stats.clone(), seconds: ftm.seconds },
        ftm: ftm.phi,
        liouville_error,
        det_ftm,
        trace_integral: ti,
        trace_integral_error: ti_err,
        repeat_error,
        trim: TrimReport {
            mode: tr.mode.name(),
            th0: tr.th0,
            thc: tr.thc,
            ths: tr.ths,
            lam: tr.lam,
            iterations: tr.iterations,
            residual: tr.residual,
            ct_sigma: ld.ct_sigma,
            ch_sigma: ld.ch_sigma,
            beta0: ld.beta0,
            beta1c: ld.beta1c,
            beta1s: ld.beta1s,
            zeta0: ld.zeta0,
            y0: tr.shooting.y0,
            orbit_solver: tr.orbit_solver(),
            shooting_iterations: tr.shooting.iterations,
            shooting_residual: tr.shooting.residual,
            harmonics: tr.orbit.harmonics,
            samples: tr.orbit.samples,
            truncation_error: tr.orbit.truncation_error,
            tolerance: tr.accuracy.shoot_tol,
            bound,
            seconds: trim_seconds,
        },
        nonzeros: rotor.nonzeros(),
        note,
        verdict,
        error_estimate,
        error_estimate_note,
        inflow: rotor.coupling().map(|c| c.model.clone()),
        plausibility,
    };
    Ok((report, rotor))
}

/// The error estimate of `cfg`'s exponents, or why there is none.
fn estimated(cfg: &FtmConfig, rotor: &mut Rotor, ftm: &floquet::Ftm, exponents: &[C64], bound: Option<&ExponentBound>, opts: &crate::integrators::Options) -> (Option<ErrorEstimate>, Option<String>) {
    if !cfg.error_estimate {
        return (None, Some("No error estimate was made (error_estimate = false).".into()));
    }
    match estimate::estimate(cfg, rotor, ftm, exponents, bound, opts) {
        Ok(e) => (Some(e), None),
        Err(why) => (None, Some(format!("No error estimate: {why}."))),
    }
}

/// The modes' errors from the estimate (each mode's multiplier is one of `multipliers`,
/// whose order the estimate's follows) and the verdict that weighs them.
fn judged(cfg: &FtmConfig, ftm: &floquet::Ftm, modes: &mut [Mode], multipliers: &[C64], e: Option<&ErrorEstimate>) -> Option<crate::floquet::verdict::Verdict> {
    use crate::floquet::verdict::{verdict, ModeError};
    let Some(e) = e else {
        // Asked for and failed: nothing decides the sign; not asked for: the sign does.
        return if cfg.error_estimate { verdict(modes, Some((&vec![ModeError { integration: f64::INFINITY, fixed: 0.0 }; modes.len()], estimate::setting(cfg, ftm)))) } else { verdict(modes, None) };
    };
    let parts: Vec<ModeError> = modes
        .iter_mut()
        .map(|m| {
            let i = multipliers.iter().position(|&l| l == m.multiplier);
            let part = i.map_or(ModeError { integration: f64::INFINITY, fixed: 0.0 }, |i| e.part(i));
            m.error = Some(part.total());
            part
        })
        .collect();
    verdict(modes, Some((&parts, estimate::setting(cfg, ftm))))
}

/// A sweep's or a map's FTM: the rotor, its trim (without the bound unless `trim_figures`
/// needs it), its FTM and the options it ran with (the job's deadline).
pub(super) struct Lean {
    pub rotor: Rotor,
    pub tr: trim::Trim,
    pub ftm: floquet::Ftm,
    pub bound: Option<ExponentBound>,
    pub opts: crate::integrators::Options,
}

impl Lean {
    /// Each of `exponents`' error estimate (`cfg.error_estimate`): None where none was asked
    /// for, infinite where it could not be made.
    pub fn errors(&mut self, cfg: &FtmConfig, exponents: &[C64]) -> Option<Vec<f64>> {
        if !cfg.error_estimate {
            return None;
        }
        // A failed estimate is an unknown error, not none: the sign then decides nothing.
        Some(estimate::estimate(cfg, &mut self.rotor, &self.ftm, exponents, self.bound.as_ref(), &self.opts).map_or_else(|_| vec![f64::INFINITY; exponents.len()], |e| e.exponents))
    }
}

/// The [`Lean`] FTM of `cfg`.
pub(super) fn lean_ftm(cfg: &FtmConfig, warm: Option<trim::TrimStart>) -> Result<Lean, ApiError> {
    cfg.validate()?;
    let opts = cfg.options_until(crate::base::clock::now_seconds());
    let mut built = build_rotor_bounded(cfg, &opts, warm, false)?;
    let ftm = built.ftm(cfg, &opts)?;
    let Bounded { rotor, tr, bound, .. } = built;
    Ok(Lean { rotor, tr, ftm, bound, opts })
}

/// What a sweep point needs: the exponents (as [`run_ftm_from`] reports them), their error
/// estimates (None without), and the trim to start the next point from, without the modes,
/// the Liouville and repetition checks or the trim's bound (unless `trim_figures` needs it).
#[allow(clippy::type_complexity)]
pub fn run_exponents_from(cfg: &FtmConfig, warm: Option<trim::TrimStart>) -> Result<(Vec<C64>, Option<Vec<f64>>, trim::TrimStart), ApiError> {
    let mut lean = lean_ftm(cfg, warm)?;
    let exponents = ftm_spectrum(&lean.ftm)?.0;
    let errors = lean.errors(cfg, &exponents);
    Ok((exponents, errors, trim::TrimStart::of(&lean.tr)))
}

/// The preset's note, prefixed by what this run changed from the preset, so that a note
/// never describes a configuration other than the one computed.
fn run_note(cfg: &FtmConfig) -> Option<String> {
    let p = presets::find(cfg.preset.as_deref()?)?;
    let mut changed = Vec::new();
    if cfg.blades != p.blades {
        changed.push(format!("blades = {}", cfg.blades));
    }
    if cfg.variant != p.variant {
        changed.push(format!("variant = {}", cfg.variant.name()));
    }
    if cfg.trim != p.trim {
        changed.push(format!("trim = {}", cfg.trim.name()));
    }
    let (a, b) = (cfg.inflow, p.inflow);
    for (name, differs, value) in [
        ("inflow", a.inflow != b.inflow, a.inflow.name()),
        ("inflow_mass", a.inflow_mass != b.inflow_mass, a.inflow_mass.name()),
        ("inflow_massflow", a.inflow_massflow != b.inflow_massflow, a.inflow_massflow.name()),
    ] {
        if differs {
            changed.push(format!("{name} = {value}"));
        }
    }
    for d in params::PARAMS {
        let (a, b) = (cfg.params.get(d.name).unwrap(), p.params.get(d.name).unwrap());
        if a != b {
            changed.push(format!("{} = {a}", d.name));
        }
    }
    if changed.is_empty() {
        Some(p.note.to_string())
    } else {
        Some(format!("Preset {} with {} changed. The preset itself: {}", p.name, changed.join(", "), p.note))
    }
}

/// Validate and run a request.
pub fn run_request(req: &FtmRequest) -> Result<FtmReport, ApiError> {
    run_ftm(&FtmConfig::from_request(req)?)
}
