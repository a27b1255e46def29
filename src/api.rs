//! One request → one report: the front door that the CLI and the wasm facade share.
//!
//! [`FtmRequest`] is what a user sends (every field optional; a preset fills the rest),
//! [`FtmConfig`] the validated configuration, [`run_ftm`] does trim → A(ψ) → FTM →
//! stability, and [`FtmReport`] is the JSON the CLI prints with `--json` and the page
//! receives.

use crate::floquet::{self, Scheme};
use crate::integrators::{IntegrationError, Method, Options, Stats};
use crate::model::inflow::{Coupling, InflowKind, InflowModel, InflowSettings, INFLOW_BLADES_MIN};
use crate::exponent_bound::{self, ExponentBound, Sensitivities, TrimErrors};
use crate::model::orbit::{Accuracy, FourierOrbit};
use crate::model::params::{self, ParamError, RotorParams};
use crate::model::presets;
use crate::model::trim::{self, TrimError, TrimMode};
use crate::model::{AEval, Blade, EvalMode, Rotor, Variant};
use crate::named::Named;
use crate::stability::{self, Mode, StabilityError, C64};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Tightest tolerance accepted: below it double precision cannot deliver and an adaptive
/// method would only grind.
pub const TOL_MIN: f64 = 1e-14;
pub const TOL_MAX: f64 = 1.0;
pub const STEPS_MIN: u64 = 1;
pub const STEPS_MAX: u64 = 10_000_000;
pub const BLADES_MIN: usize = 1;
pub const BLADES_MAX: usize = 32;
/// Defaults: an adaptive method, single pass, sparse.
pub const DEFAULT_METHOD: Method = Method::Dopri5;
pub const DEFAULT_TOL: f64 = 1e-8;
pub const DEFAULT_STEPS: u64 = 200;
pub const DEFAULT_PRESET: &str = "paper-nearest";
/// Bounded work per job: integrator steps (per integration), right-hand side evaluations
/// (per integration) and wall-clock seconds (trim and FTM together).
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000;
pub const MAX_STEPS_LIMIT: u64 = 100_000_000;
pub const DEFAULT_MAX_EVALUATIONS: u64 = 50_000_000;
pub const MAX_EVALUATIONS_LIMIT: u64 = 10_000_000_000;
pub const DEFAULT_BUDGET_SECONDS: f64 = 120.0;
pub const BUDGET_SECONDS_MIN: f64 = 0.001;
pub const BUDGET_SECONDS_MAX: f64 = 86_400.0;

/// Anything wrong with a request, naming the field, the value and what is allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ApiError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("{field} = '{value}' is not allowed; choose one of: {allowed}")]
    Choice { field: &'static str, value: String, allowed: String },
    #[error("{field} = {value} is out of range: allowed {min} ≤ {field} ≤ {max}")]
    Range { field: &'static str, value: String, min: String, max: String },
    #[error("{0}")]
    Conflict(String),
    #[error("{0}")]
    Budget(String),
    #[error(transparent)]
    Trim(#[from] TrimError),
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrationError),
    #[error(transparent)]
    Stability(#[from] StabilityError),
}

/// A request as a user writes it; unset fields come from the preset (default
/// `paper-nearest`) or the defaults above.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct FtmRequest {
    pub preset: Option<String>,
    pub blades: Option<usize>,
    pub variant: Option<String>,
    pub trim: Option<String>,
    pub method: Option<String>,
    pub scheme: Option<String>,
    pub eval: Option<String>,
    /// Inflow coupling: none (default), dynamic, quasi-steady (docs/inflow.md).
    pub inflow: Option<String>,
    /// impermeable-disc (default) or pitt-peters.
    pub inflow_mass: Option<String>,
    /// v (default) or ha-quang.
    pub inflow_massflow: Option<String>,
    pub tol: Option<f64>,
    pub steps: Option<u64>,
    /// Initial step of adaptive methods (DHPCG and DRKGS never step above it), in radians
    /// of azimuth; default: each method's own choice.
    pub h_init: Option<f64>,
    /// Most steps per integration (default [`DEFAULT_MAX_STEPS`]).
    pub max_steps: Option<u64>,
    /// Most right-hand side evaluations per integration (default [`DEFAULT_MAX_EVALUATIONS`]).
    pub max_evaluations: Option<u64>,
    /// Wall-clock budget of the whole job, seconds (default [`DEFAULT_BUDGET_SECONDS`]).
    pub budget_seconds: Option<f64>,
    /// Model parameters by short name (`mu`, `th0`, …).
    pub params: BTreeMap<String, f64>,
}

/// A validated configuration.
#[derive(Clone, Debug)]
pub struct FtmConfig {
    pub preset: Option<String>,
    pub blades: usize,
    pub variant: Variant,
    pub trim: TrimMode,
    pub method: Method,
    pub scheme: Scheme,
    pub eval: EvalMode,
    pub inflow: InflowSettings,
    /// Tolerance of adaptive methods (rtol = atol = tol).
    pub tol: Option<f64>,
    /// Step count of fixed-step methods (or of adaptive ones run at fixed steps).
    pub steps: Option<u64>,
    pub h_init: Option<f64>,
    pub max_steps: u64,
    pub max_evaluations: u64,
    pub budget_seconds: f64,
    /// Significant figures the exponents need (1 to 12): below 8 the orbit and the trim are
    /// solved only as tightly as that needs, with a safety factor of 10 on the bound of
    /// docs/trim.md; None, 8 and above: as tightly as double precision allows. (Not a field
    /// of [`FtmRequest`]: the CLI's `--trim-figures` and wasm `compute_ftm`'s second argument.)
    pub trim_figures: Option<u32>,
    pub params: RotorParams,
}

fn choice<T: Named>(field: &'static str, s: &str) -> Result<T, ApiError> {
    T::from_name(s).ok_or_else(|| ApiError::Choice { field, value: s.to_string(), allowed: T::names() })
}

/// Check a tolerance against [`TOL_MIN`], [`TOL_MAX`].
pub fn check_tol(field: &'static str, t: f64) -> Result<(), ApiError> {
    if !(t.is_finite() && (TOL_MIN..=TOL_MAX).contains(&t)) {
        return Err(ApiError::Range {
            field,
            value: format!("{t}"),
            min: format!("{TOL_MIN:e} (the limit of double precision)"),
            max: format!("{TOL_MAX}"),
        });
    }
    Ok(())
}

impl FtmConfig {
    /// The configuration of a preset with the default method settings.
    pub fn preset(name: &str) -> Result<FtmConfig, ApiError> {
        let p = presets::find(name).ok_or_else(|| ApiError::Choice {
            field: "preset",
            value: name.to_string(),
            allowed: presets::names(),
        })?;
        Ok(FtmConfig {
            preset: Some(p.name.to_string()),
            blades: p.blades,
            variant: p.variant,
            trim: p.trim,
            method: DEFAULT_METHOD,
            scheme: Scheme::SinglePass,
            eval: EvalMode::Sparse,
            inflow: p.inflow,
            tol: None,
            steps: None,
            h_init: None,
            max_steps: DEFAULT_MAX_STEPS,
            max_evaluations: DEFAULT_MAX_EVALUATIONS,
            budget_seconds: DEFAULT_BUDGET_SECONDS,
            trim_figures: None,
            params: p.params,
        })
    }

    /// Validate a request into a configuration.
    pub fn from_request(r: &FtmRequest) -> Result<FtmConfig, ApiError> {
        let mut c = FtmConfig::preset(r.preset.as_deref().unwrap_or(DEFAULT_PRESET))?;
        if let Some(b) = r.blades {
            c.blades = b;
        }
        if let Some(v) = &r.variant {
            c.variant = choice("variant", v)?;
        }
        if let Some(v) = &r.trim {
            c.trim = choice("trim", v)?;
        }
        if let Some(v) = &r.method {
            c.method = Method::from_name(v).ok_or_else(|| ApiError::Choice {
                field: "method",
                value: v.clone(),
                allowed: Method::names(),
            })?;
        }
        if let Some(v) = &r.scheme {
            c.scheme = choice("scheme", v)?;
        }
        if let Some(v) = &r.eval {
            c.eval = choice("eval", v)?;
        }
        if let Some(v) = &r.inflow {
            c.inflow.inflow = choice("inflow", v)?;
        }
        if let Some(v) = &r.inflow_mass {
            c.inflow.inflow_mass = choice("inflow_mass", v)?;
        }
        if let Some(v) = &r.inflow_massflow {
            c.inflow.inflow_massflow = choice("inflow_massflow", v)?;
        }
        c.tol = r.tol;
        c.steps = r.steps;
        c.h_init = r.h_init;
        if let Some(v) = r.max_steps {
            c.max_steps = v;
        }
        if let Some(v) = r.max_evaluations {
            c.max_evaluations = v;
        }
        if let Some(v) = r.budget_seconds {
            c.budget_seconds = v;
        }
        for (k, v) in &r.params {
            c.params.set(k, *v)?;
        }
        c.validate()?;
        Ok(c)
    }

    /// Check every field and their combinations.
    pub fn validate(&self) -> Result<(), ApiError> {
        if !(BLADES_MIN..=BLADES_MAX).contains(&self.blades) {
            return Err(ApiError::Range {
                field: "blades",
                value: self.blades.to_string(),
                min: BLADES_MIN.to_string(),
                max: BLADES_MAX.to_string(),
            });
        }
        if let Some(t) = self.tol {
            check_tol("tol", t)?;
        }
        if let Some(f) = self.trim_figures {
            if !(FIGURES_MIN..=FIGURES_MAX).contains(&f) {
                return Err(ApiError::Range { field: "trim_figures", value: f.to_string(), min: FIGURES_MIN.to_string(), max: FIGURES_MAX.to_string() });
            }
        }
        if let Some(k) = self.steps {
            if !(STEPS_MIN..=STEPS_MAX).contains(&k) {
                return Err(ApiError::Range {
                    field: "steps",
                    value: k.to_string(),
                    min: STEPS_MIN.to_string(),
                    max: STEPS_MAX.to_string(),
                });
            }
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h >= 1e-8 && h <= std::f64::consts::TAU) {
                return Err(ApiError::Range { field: "h_init", value: h.to_string(), min: "1e-8".into(), max: "2π (6.283…)".into() });
            }
        }
        if !(1..=MAX_STEPS_LIMIT).contains(&self.max_steps) {
            return Err(ApiError::Range {
                field: "max_steps",
                value: self.max_steps.to_string(),
                min: "1".into(),
                max: MAX_STEPS_LIMIT.to_string(),
            });
        }
        if !(1..=MAX_EVALUATIONS_LIMIT).contains(&self.max_evaluations) {
            return Err(ApiError::Range {
                field: "max_evaluations",
                value: self.max_evaluations.to_string(),
                min: "1".into(),
                max: MAX_EVALUATIONS_LIMIT.to_string(),
            });
        }
        if !(self.budget_seconds.is_finite() && (BUDGET_SECONDS_MIN..=BUDGET_SECONDS_MAX).contains(&self.budget_seconds)) {
            return Err(ApiError::Range {
                field: "budget_seconds",
                value: self.budget_seconds.to_string(),
                min: BUDGET_SECONDS_MIN.to_string(),
                max: BUDGET_SECONDS_MAX.to_string(),
            });
        }
        if self.h_init.is_some() && self.steps.is_some() {
            return Err(ApiError::Conflict(format!(
                "h_init is not read with steps: {} then takes {} equal steps with its step control off",
                self.method,
                self.steps.unwrap_or(DEFAULT_STEPS)
            )));
        }
        if self.h_init.is_some() && !self.method.info().reads.contains(&crate::integrators::Opt::HInit) {
            return Err(ApiError::Conflict(format!(
                "h_init is not read by {}: it takes fixed steps (set steps instead); h_init is for {}",
                self.method,
                Method::ALL.iter().filter(|m| m.info().reads.contains(&crate::integrators::Opt::HInit)).map(|m| m.name()).collect::<Vec<_>>().join(", ")
            )));
        }
        if !self.method.is_adaptive() && self.tol.is_some() {
            return Err(ApiError::Conflict(format!(
                "tol is for adaptive methods; {} takes a fixed step count: use steps (1 to {STEPS_MAX})",
                self.method
            )));
        }
        if self.tol.is_some() && self.steps.is_some() {
            return Err(ApiError::Conflict("give either tol (adaptive step control) or steps (fixed steps), not both".into()));
        }
        if self.variant == Variant::ClassicFlap && self.trim != TrimMode::Fixed {
            return Err(ApiError::Conflict("the classic-flap variant has no trim: use trim = fixed".into()));
        }
        self.validate_inflow()?;
        self.params.validate()?;
        Ok(())
    }

    /// The combinations the inflow coupling needs (docs/inflow.md).
    fn validate_inflow(&self) -> Result<(), ApiError> {
        let kind = self.inflow.inflow;
        if kind == InflowKind::None {
            return Ok(());
        }
        if self.blades < INFLOW_BLADES_MIN {
            return Err(ApiError::Conflict(format!(
                "blades = {} is out of range with inflow = {}: allowed {INFLOW_BLADES_MIN} ≤ blades ≤ {BLADES_MAX} (the three inflow states take the rotor's collective and first cyclic blade motions, which need at least three blades), or inflow = none",
                self.blades,
                kind.name()
            )));
        }
        if self.variant == Variant::ClassicFlap {
            return Err(ApiError::Conflict(format!(
                "inflow = {} needs the flap-lag equations: variant = exact or small (classic-flap has no trim and no thrust to couple)",
                kind.name()
            )));
        }
        if self.scheme == Scheme::Block {
            return Err(ApiError::Conflict(format!(
                "the block scheme integrates only the blades' diagonal blocks of A(ψ), which is exact only when the blades are uncoupled; with inflow = {} the wake couples every blade to every other, so Φ is not block-diagonal: use scheme = single-pass, n-pass, cyclic or cyclic-n-pass",
                kind.name()
            )));
        }
        Ok(())
    }

    /// Integrator options for this configuration (without a deadline; see
    /// [`FtmConfig::options_until`]).
    pub fn options(&self) -> Options {
        let base = Options { max_steps: self.max_steps, max_rhs: self.max_evaluations, h_init: self.h_init, ..Options::default() };
        if self.method.is_adaptive() {
            // The tolerance goes to the fields the method reads (Hamming: atol; DVERK,
            // DREBS, DRKGS: rtol; the others both); with steps there is none.
            match self.steps {
                Some(k) => Options { fixed_steps: Some(k), ..base },
                None => {
                    let t = Options::with_tol(self.method, self.tol.unwrap_or(DEFAULT_TOL));
                    Options { rtol: t.rtol, atol: t.atol, ..base }
                }
            }
        } else {
            Options { fixed_steps: Some(self.steps.unwrap_or(DEFAULT_STEPS)), ..base }
        }
    }

    /// Integrator options with the wall-clock deadline of a job that started at `start`.
    pub fn options_until(&self, start: f64) -> Options {
        Options { deadline: Some(start + self.budget_seconds), ..self.options() }
    }

    /// Echo of the configuration as it was run.
    pub fn summary(&self) -> ConfigSummary {
        let o = self.options();
        ConfigSummary {
            preset: self.preset.clone(),
            blades: self.blades,
            variant: self.variant.name(),
            trim: self.trim.name(),
            method: self.method.name(),
            scheme: self.scheme.name(),
            eval: self.eval.name(),
            inflow: self.inflow,
            tol: if self.method.is_adaptive() && o.fixed_steps.is_none() { Some(self.tol.unwrap_or(DEFAULT_TOL)) } else { None },
            steps: o.fixed_steps,
            params: self.params.to_map(),
        }
    }
}

/// The configuration as run.
#[derive(Clone, Debug, Serialize)]
pub struct ConfigSummary {
    pub preset: Option<String>,
    pub blades: usize,
    pub variant: &'static str,
    pub trim: &'static str,
    pub method: &'static str,
    pub scheme: &'static str,
    pub eval: &'static str,
    /// inflow, inflow_mass and inflow_massflow.
    #[serde(flatten)]
    pub inflow: InflowSettings,
    pub tol: Option<f64>,
    pub steps: Option<u64>,
    pub params: BTreeMap<String, f64>,
}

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
    pub bound: Option<crate::exponent_bound::ExponentBound>,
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
    /// Stable or not, the least damped mode and how fast a disturbance in it halves or doubles.
    pub verdict: Option<crate::verdict::Verdict>,
    /// The inflow operator (M, K and the mass flow they came from) with coupled blades.
    pub inflow: Option<InflowModel>,
}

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
fn trimmed_rotor(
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
        None => exponent_bound::bound(&rotor.blade, tr, series_error),
        Some(c) => exponent_bound::coupled_bound(&rotor.blade, tr, &c.model, rotor.blades, series_error, border_error),
    }
}

/// The error terms [`trim_bound`] would multiply by its coefficients, without computing
/// them ([`exponent_bound::trim_errors`]; None for a shooting orbit with a residual).
pub fn trim_errors(rotor: &Rotor, tr: &trim::Trim) -> Option<TrimErrors> {
    let (series_error, border_error) = series_errors(rotor);
    exponent_bound::trim_errors(&rotor.blade, tr, rotor.coupling().map(|c| &c.model), series_error, border_error)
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
fn bounded(cfg: &FtmConfig) -> bool {
    match cfg.inflow.inflow {
        InflowKind::None => cfg.variant != Variant::ClassicFlap,
        InflowKind::Dynamic => cfg.variant != Variant::ClassicFlap && cfg.trim != trim::TrimMode::Fixed,
        InflowKind::QuasiSteady => false,
    }
}

/// The first target tried for `figures` figures: 10^−(f+3) (docs/trim.md).
fn first_target(figures: u32) -> f64 {
    10f64.powi(-(figures as i32 + 3))
}

/// Half a unit of the `figures`-th figure, relative: ½·10^−f (the need of [`excess`]).
fn need(figures: u32) -> f64 {
    0.5 * 10f64.powi(-(figures as i32))
}

/// How much the bound must shrink to leave `figures` figures with a safety factor of 10
/// on every damping value (≤ 1 when it already does): max over the blade's exponents of
/// bound_i / (½·10^−f·|Re η_i|).
fn excess(b: &ExponentBound, figures: u32) -> f64 {
    let need = need(figures);
    // A bound that is not a number leaves no figure known.
    b.bounds.iter().zip(&b.exponents).map(|(&bi, e)| bi / (need * e.re.abs())).map(|v| if v.is_nan() { f64::INFINITY } else { v }).fold(0.0, f64::max)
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
    let t0 = crate::clock::now_seconds();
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
    let secs = crate::clock::now_seconds() - t0;
    Ok((rotor, tr, secs, bound))
}

/// Exponents and multipliers of an FTM, sorted as in the report.
pub fn spectrum(phi: &[f64], n: usize) -> Result<(Vec<C64>, Vec<C64>), ApiError> {
    let mults = stability::multipliers(phi, n)?;
    let mut pairs: Vec<(C64, C64)> = mults.iter().map(|&l| stability::exponent(l).map(|e| (e, l))).collect::<Result<_, _>>()?;
    stability::order(&mut pairs);
    Ok((pairs.iter().map(|p| p.0).collect(), pairs.iter().map(|p| p.1).collect()))
}

/// Exponents, multipliers and the passage eigenvalues μ (μⁿ = Λ) of a cyclic scheme's
/// R = S⁻¹Φ(2π/n), sorted as in the report.
pub fn passage_spectrum(r: &[f64], n: usize, blades: usize) -> Result<(Vec<C64>, Vec<C64>, Vec<C64>), ApiError> {
    let lm = stability::passage_multipliers(r, n, blades)?;
    let mut t: Vec<(C64, C64, C64)> = lm.iter().map(|&(l, m)| stability::exponent(l).map(|e| (e, l, m))).collect::<Result<_, _>>()?;
    stability::order_by(&mut t, |v| v.0);
    Ok((t.iter().map(|v| v.0).collect(), t.iter().map(|v| v.1).collect(), t.iter().map(|v| v.2).collect()))
}

/// Run one configuration end to end.
pub fn run_ftm(cfg: &FtmConfig) -> Result<FtmReport, ApiError> {
    run_ftm_from(cfg, None)
}

/// [`run_ftm`] with the trim started from `warm` (sweeps start each point from its
/// neighbour; the result is the same to the trim's and the orbit's tolerances).
pub fn run_ftm_from(cfg: &FtmConfig, warm: Option<trim::TrimStart>) -> Result<FtmReport, ApiError> {
    cfg.validate()?;
    let start = crate::clock::now_seconds();
    run_ftm_rotor(cfg, warm, start).map(|(report, _)| report)
}

/// [`run_ftm_from`] for a job that started at `start` (its budget runs from then), giving
/// the rotor as well, for a computation that goes on with it (the time response).
pub(crate) fn run_ftm_rotor(cfg: &FtmConfig, warm: Option<trim::TrimStart>, start: f64) -> Result<(FtmReport, Rotor), ApiError> {
    let opts = cfg.options_until(start);
    let (mut rotor, tr, trim_seconds, bound) = build_rotor_bounded(cfg, opts.deadline, warm, true)?;
    let ftm = floquet::ftm(&mut rotor, cfg.method, cfg.scheme, &opts).map_err(|e| budget_hint(e, cfg))?;
    let n = ftm.n;
    let (exponents, multipliers, mu) = ftm_spectrum(&ftm)?;
    let passage = ftm.passage.as_ref().map(|p| stability::PassageSpectrum { r: &p.r, mu: &mu, blades: p.blades });
    let modes = stability::modes(&ftm.phi, n, &multipliers, rotor.bs, rotor.blade_states(), cfg.params.p, cfg.params.wz, passage.as_ref());
    let (ti, ti_err) = floquet::trace_integral(|psi| rotor.trace(psi));
    let (liouville_error, det_ftm) = stability::liouville_error(&ftm.phi, n, ti);
    let repeat_error = if cfg.blades > 1 && rotor.coupling().is_none() { Some(stability::repeat_error(&ftm.phi, n, cfg.blades, &exponents)?) } else { None };
    let note = run_note(cfg);
    let ld = tr.loads;
    let verdict = crate::verdict::verdict(&modes);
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
        inflow: rotor.coupling().map(|c| c.model.clone()),
    };
    Ok((report, rotor))
}

/// Exponents, multipliers and (cyclic schemes) passage eigenvalues of an FTM, as reported.
fn ftm_spectrum(ftm: &floquet::Ftm) -> Result<(Vec<C64>, Vec<C64>, Vec<C64>), ApiError> {
    match &ftm.passage {
        Some(p) => passage_spectrum(&p.r, ftm.n, p.blades),
        None => {
            let (e, m) = spectrum(&ftm.phi, ftm.n)?;
            Ok((e, m, Vec::new()))
        }
    }
}

/// What a sweep point needs: the exponents (as [`run_ftm_from`] reports them) and the
/// trim to start the next point from, without the modes, the Liouville and repetition
/// checks or the trim's bound (unless `trim_figures` needs it).
pub fn run_exponents_from(cfg: &FtmConfig, warm: Option<trim::TrimStart>) -> Result<(Vec<C64>, trim::TrimStart), ApiError> {
    let (_, tr, ftm, _) = lean_ftm(cfg, warm)?;
    Ok((ftm_spectrum(&ftm)?.0, trim::TrimStart::of(&tr)))
}

/// The rotor, its trim (without the bound unless `trim_figures` needs it) and its FTM.
#[allow(clippy::type_complexity)]
fn lean_ftm(cfg: &FtmConfig, warm: Option<trim::TrimStart>) -> Result<(Rotor, trim::Trim, floquet::Ftm, Option<ExponentBound>), ApiError> {
    cfg.validate()?;
    let opts = cfg.options_until(crate::clock::now_seconds());
    let (mut rotor, tr, _, bound) = build_rotor_bounded(cfg, opts.deadline, warm, false)?;
    let ftm = floquet::ftm(&mut rotor, cfg.method, cfg.scheme, &opts).map_err(|e| budget_hint(e, cfg))?;
    Ok((rotor, tr, ftm, bound))
}

/// What a map point needs: the damping and degree of freedom of the least damped mode (as
/// [`run_ftm_from`]'s modes give them, [`stability::least_damped`]), the target its trim was
/// solved to and the trim to start the next point from, without the other modes, the checks or the trim's bound (unless
/// `trim_figures` needs it).
///
/// With `trim_figures` and a start that carries a neighbour's bound coefficients (a map's
/// row of a coupled rotor in a cyclic scheme, docs/trim.md §7) and `carry`, the trim is
/// checked with those coefficients, its own error terms and its FTM's least damping and
/// closeness of eigenvalues (κ), within [`CARRY_MARGIN`] of the need, and its bound is
/// computed afresh only where that check fails or the coefficients have been carried
/// [`CARRY_POINTS`] points ([`study::map::margins_to`](crate::study::map::margins_to)
/// checks the points so carried against the next bound it computes). The next start
/// carries the coefficients (where the FTM gives the passage eigenvalues) and then a first
/// target aimed at a quarter of the need, otherwise at half, as a sweep's.
pub fn run_margin_from(cfg: &FtmConfig, warm: Option<trim::TrimStart>, carry: bool) -> Result<MarginPoint, ApiError> {
    let figures = cfg.trim_figures.filter(|&f| f < 8 && bounded(cfg));
    let mut warm = warm;
    let mut drift = None;
    if let (Some(f), Some(w)) = (figures, warm) {
        if let (Some(s), Some(tau)) = (w.sensitivities, w.tolerance) {
            match carried_margin(cfg, w, s, tau, f, carry && s.age < CARRY_POINTS)? {
                Ok(point) => return Ok(point),
                // The first try's own bound asks for a tighter trim: the usual tries from there.
                Err((tighter, d)) => {
                    warm = Some(trim::TrimStart { tolerance: Some(tighter), sensitivities: None, ..w });
                    drift = d;
                }
            }
        }
    }
    let (rotor, tr, ftm, bound) = lean_ftm(cfg, warm)?;
    let (exponents, multipliers, mu) = ftm_spectrum(&ftm)?;
    let margin = least_damped_of(&ftm, &rotor, &multipliers)?;
    let mut next = trim::TrimStart::of(&tr);
    if let (Some(f), Some(b)) = (figures, bound.as_ref()) {
        next.sensitivities = carried_from(b, &exponents, &mu, f);
        if next.tolerance.is_some() && next.sensitivities.is_some() {
            next.tolerance = aimed(tr.accuracy.shoot_tol, excess(b, f), f, 0.25);
        }
    }
    Ok(MarginPoint { margin, tolerance: tr.accuracy.shoot_tol, next, check: TrimCheck::Own { drift } })
}

/// The damping and degree of freedom of the FTM's least damped mode.
fn least_damped_of(ftm: &floquet::Ftm, rotor: &Rotor, multipliers: &[C64]) -> Result<(f64, &'static str), ApiError> {
    stability::least_damped(&ftm.phi, ftm.n, multipliers, rotor.bs, rotor.blade_states()).ok_or_else(|| ApiError::Conflict("the FTM has no mode".into()))
}

/// A map point: the damping and degree of freedom of its least damped mode, the target its
/// trim was solved to, the start of the next point and how its trim was checked.
#[derive(Clone, Debug, PartialEq)]
pub struct MarginPoint {
    pub margin: (f64, &'static str),
    pub tolerance: f64,
    pub next: trim::TrimStart,
    pub check: TrimCheck,
}

/// How a map point's trim was checked (docs/trim.md §7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrimCheck {
    /// With a neighbour's coefficients and its own error terms: their estimate of the
    /// bound over the need (at most [`CARRY_MARGIN`]), and the factor it includes for
    /// eigenvalues that have come closer (at least 1).
    Carried { estimate: f64, closer: f64 },
    /// With its own bound (or none needed: the tightest trim). `drift`: where the start
    /// carried a neighbour's coefficients, the point's own bound over their estimate at
    /// the same trim (over the need both).
    Own { drift: Option<f64> },
}

/// Points a map carries a bound's coefficients along its row before computing them again.
pub const CARRY_POINTS: u32 = 8;
/// The share of the need a carried check may use: the rest covers how the coefficients
/// change along the row (docs/trim.md §7 measures it).
pub const CARRY_MARGIN: f64 = 0.5;

/// The coefficients a map carries from a point's own bound, with the closeness of its
/// FTM's passage eigenvalues ([`closeness`]); None without them. Only a cyclic scheme's FTM
/// gives the passage eigenvalues the bound's own exponents come from (R's, distinct in
/// general), and only blades coupled by inflow carry: an uncoupled rotor's bound is one
/// blade's 4 × 4 and cheap, and a carried check without κ was not safe for it
/// (docs/trim.md §7). The coefficients are normalised by the bound's own least |Re η|
/// (RK4) and the check divides by the FTM's: they are grown so that at this point the
/// estimate with the FTM's is at least the bound's own excess.
fn carried_from(b: &ExponentBound, exponents: &[C64], mu: &[C64], figures: u32) -> Option<Sensitivities> {
    if b.border_error.is_none() {
        return None;
    }
    let closeness = closeness(exponents, mu).filter(|c| c.is_finite())?;
    let s = b.sensitivities()?;
    let least = exponent_bound::least_damping(exponents);
    let need = need(figures);
    let (own, estimate) = (excess(b, figures), s.relative(&b.errors(), least) / need);
    let grow = if estimate > 0.0 { (own / estimate).max(1.0) } else { 1.0 };
    grow.is_finite().then(|| Sensitivities { closeness, ..s.scaled(grow) })
}

/// max_i (m/|Re η_i|)/d_i over the passage eigenvalues μ_i (their exponents η_i in the same
/// order, m the least |Re η|, d_i the distance from μ_i to the nearest other μ): a bound's
/// coefficient of mode i grows like 1/d_i where two eigenvalues meet, and enters the
/// carried coefficients weighted by m/|Re η_i|. None for fewer than two; ∞ where two
/// coincide or a damping is 0.
fn closeness(exponents: &[C64], mu: &[C64]) -> Option<f64> {
    if mu.len() < 2 || mu.len() != exponents.len() {
        return None;
    }
    let m = exponent_bound::least_damping(exponents);
    let mut most = 0.0f64;
    for (i, a) in mu.iter().enumerate() {
        let d = mu.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, b)| (a.re - b.re).hypot(a.im - b.im)).fold(f64::INFINITY, f64::min);
        let k = m / exponents[i].re.abs() / d;
        most = most.max(if k.is_nan() { f64::INFINITY } else { k });
    }
    Some(most)
}

/// The next point's first target: the one that leaves its excess x at `share` of the need
/// (the bound is about proportional to τ), at most 10^−(f+3); None for an excess that is
/// not a positive number.
fn aimed(tau: f64, x: f64, figures: u32, share: f64) -> Option<f64> {
    (x.is_finite() && x > 0.0).then(|| (tau * share / x).min(first_target(figures)))
}

/// A map point trimmed to the neighbour's suggested target `tau` and, with `carry`, checked
/// with the neighbour's coefficients `s`; where that check fails or is not asked for, with
/// this trim's own bound. Err: the target the usual tries start from (the tighter one this
/// trim's bound asks for; 0, the tightest, where the trim failed or has no bound) and the
/// drift, as in [`TrimCheck`].
#[allow(clippy::type_complexity)]
fn carried_margin(cfg: &FtmConfig, warm: trim::TrimStart, s: Sensitivities, tau: f64, f: u32, carry: bool) -> Result<Result<MarginPoint, (f64, Option<f64>)>, ApiError> {
    cfg.validate()?;
    let opts = cfg.options_until(crate::clock::now_seconds());
    let Ok((mut rotor, tr, _)) = trimmed_rotor(cfg, opts.deadline, Some(warm), &Accuracy::at(tau), false) else {
        return Ok(Err((0.0, None)));
    };
    let ftm = floquet::ftm(&mut rotor, cfg.method, cfg.scheme, &opts).map_err(|e| budget_hint(e, cfg))?;
    let (exponents, multipliers, mu) = ftm_spectrum(&ftm)?;
    let least = exponent_bound::least_damping(&exponents);
    let need = need(f);
    // Where the eigenvalues have come closer than where the coefficients were computed, the
    // coefficients grow by the ratio (docs/trim.md §7); none that is a number: no estimate.
    let closer = closeness(&exponents, &mu).map(|c| c / s.closeness).filter(|r| r.is_finite()).map(|r| r.max(1.0));
    let estimate = trim_errors(&rotor, &tr).zip(closer).map(|(e, c)| (c * s.relative(&e, least) / need, c)).filter(|(x, _)| !x.is_nan());
    let (x, sensitivities, check) = match estimate {
        Some((x, closer)) if carry && x <= CARRY_MARGIN => (x, Some(Sensitivities { age: s.age + 1, ..s }), TrimCheck::Carried { estimate: x, closer }),
        _ => {
            // No bound (or no trim, above): what the usual tries would come to, the tightest.
            let Some(b) = trim_bound(&rotor, &tr) else { return Ok(Err((0.0, None))) };
            let x = excess(&b, f);
            let drift = estimate.map(|(e, _)| x / e);
            if x.is_nan() || x > 1.0 {
                return Ok(Err((if x.is_finite() { tau / (2.0 * x) } else { 0.0 }, drift)));
            }
            (x, carried_from(&b, &exponents, &mu, f), TrimCheck::Own { drift })
        }
    };
    let margin = least_damped_of(&ftm, &rotor, &multipliers)?;
    // The first target of the next point: a quarter of the need where it will carry, half
    // otherwise (as `build_rotor_bounded` aims).
    let tolerance = aimed(tau, x, f, if sensitivities.is_some() { 0.25 } else { 0.5 });
    let next = trim::TrimStart { tolerance, sensitivities, ..trim::TrimStart::of(&tr) };
    Ok(Ok(MarginPoint { margin, tolerance: tr.accuracy.shoot_tol, next, check }))
}

/// Say which limit was reached and how to raise it.
pub(crate) fn budget_hint(e: IntegrationError, cfg: &FtmConfig) -> ApiError {
    let hint = match &e {
        IntegrationError::MaxSteps { .. } => format!(" (max_steps = {}; raise it or loosen the tolerance)", cfg.max_steps),
        IntegrationError::MaxEvaluations { .. } => format!(" (max_evaluations = {}; raise it or loosen the tolerance)", cfg.max_evaluations),
        IntegrationError::Deadline { .. } => format!(" (budget_seconds = {}; raise it or loosen the tolerance)", cfg.budget_seconds),
        _ => String::new(),
    };
    if hint.is_empty() {
        ApiError::Integration(e)
    } else {
        ApiError::Budget(format!("integration stopped: {e}{hint}"))
    }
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

/// Parameter definitions, presets and methods, for forms and listings.
#[derive(Clone, Debug, Serialize)]
pub struct Catalogue {
    pub params: Vec<params::ParamDef>,
    /// The parameters chosen by name (inflow, inflow_mass, inflow_massflow).
    pub choices: Vec<params::ChoiceDef>,
    pub presets: Vec<presets::Preset>,
    pub methods: Vec<crate::integrators::MethodInfo>,
    pub variants: Vec<&'static str>,
    pub trims: Vec<&'static str>,
    pub schemes: Vec<&'static str>,
    pub evals: Vec<&'static str>,
    pub tol_min: f64,
    pub tol_max: f64,
    pub steps_max: u64,
    pub blades_max: usize,
    /// What an unset field of a request becomes.
    pub defaults: Defaults,
    /// Significant figures a calibration may target.
    pub figures_min: u32,
    pub figures_max: u32,
    /// Bounded-work limits: (min, max, default) of max_steps, max_evaluations, budget_seconds.
    pub max_steps: (u64, u64, u64),
    pub max_evaluations: (u64, u64, u64),
    pub budget_seconds: (f64, f64, f64),
    /// The controls each trim mode finds (the others are taken as given).
    pub trim_unknowns: Vec<(&'static str, Vec<&'static str>)>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Defaults {
    pub preset: &'static str,
    pub method: &'static str,
    pub scheme: &'static str,
    pub eval: &'static str,
    pub tol: f64,
    pub steps: u64,
}

/// Target figures of calibrations: 1 to 12.
pub const FIGURES_MIN: u32 = 1;
pub const FIGURES_MAX: u32 = 12;

pub fn catalogue() -> Catalogue {
    Catalogue {
        params: params::PARAMS.to_vec(),
        choices: params::choices(),
        presets: presets::all(),
        methods: Method::ALL.iter().map(|m| m.info()).collect(),
        variants: Variant::ALL.iter().map(|v| v.1).collect(),
        trims: TrimMode::ALL.iter().map(|v| v.1).collect(),
        schemes: Scheme::ALL.iter().map(|v| v.1).collect(),
        evals: EvalMode::ALL.iter().map(|v| v.1).collect(),
        tol_min: TOL_MIN,
        tol_max: TOL_MAX,
        steps_max: STEPS_MAX,
        blades_max: BLADES_MAX,
        defaults: Defaults {
            preset: DEFAULT_PRESET,
            method: DEFAULT_METHOD.name(),
            scheme: Scheme::SinglePass.name(),
            eval: EvalMode::Sparse.name(),
            tol: DEFAULT_TOL,
            steps: DEFAULT_STEPS,
        },
        figures_min: FIGURES_MIN,
        figures_max: FIGURES_MAX,
        max_steps: (1, MAX_STEPS_LIMIT, DEFAULT_MAX_STEPS),
        max_evaluations: (1, MAX_EVALUATIONS_LIMIT, DEFAULT_MAX_EVALUATIONS),
        budget_seconds: (BUDGET_SECONDS_MIN, BUDGET_SECONDS_MAX, DEFAULT_BUDGET_SECONDS),
        trim_unknowns: TrimMode::ALL.iter().map(|(m, n)| (*n, m.unknowns().to_vec())).collect(),
    }
}
