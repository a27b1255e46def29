//! The time response to a disturbance over k revolutions, from the FTM and Φ(ψ) over one
//! revolution (Floquet's theorem):
//!
//! x(2πj + ψ) = Φ(ψ) Φ(2π)ʲ x(0),  0 ≤ ψ < 2π, j = 0 … k−1.
//!
//! The FTM Φ(2π) comes from [`crate::api::run_ftm`] (the configuration's method, scheme and
//! accuracy). Its powers give y_j = Φ(2π)ʲ x(0) for j = 0 … k−1, side by side as the N×k
//! matrix Y, and one second pass over one revolution integrates Y′ = A(ψ) Y with the same
//! method and accuracy, stopping at the M = [`SAMPLES_PER_REV`] azimuths ψ_s = 2πs/M: column
//! j of Y(ψ_s) is x(2πj + ψ_s). (A fixed step count K is spread over the M pieces, ⌈K/M⌉
//! steps each.) The last sample, x(2πk) = Φ(2π)ᵏ x(0), is the FTM's power; the end of the
//! pass, Y(2π) = Φ(2π) Y, is compared with the powers as a check (`closure_error`).
//!
//! The initial state ([`Initial`]) is a mode (the real part of its eigenvector, turned so
//! that its largest displacement is real, scaled so that it is 1), a unit flap or lag
//! displacement of one blade, or a vector. The envelope drawn over the response is
//! A₀ e^{Re η ψ} of a mode: the chosen mode; for a flap or lag displacement, the least
//! damped mode of that degree of freedom; for a vector, the least damped mode. A₀ is the
//! largest displacement |β| or |ζ| at ψ = 0 (for a mode start, 1). At whole revolutions a
//! mode start stays inside it: |x_i(2πj)| = |Re(Λʲ v_i)| ≤ |Λ|ʲ |v_i| ≤ e^{2πj Re η} A₀.

use crate::api::{budget_hint, run_ftm_rotor, ApiError, ConfigSummary, FtmConfig, FtmReport};
use crate::integrators::{integrate_linear, Stats};
use crate::model::{Rotor, Variant};
use crate::floquet::spectrum::{self, Mode};
use serde::Serialize;
use std::f64::consts::TAU;

pub const REVS_MIN: usize = 1;
pub const REVS_MAX: usize = 50;
/// Revolutions when none are asked for (the page's default too, `rk` in www/js/state.js).
pub const DEFAULT_REVS: usize = 20;
/// Samples per revolution of the response.
pub const SAMPLES_PER_REV: usize = 48;
/// Largest |component| of a user's initial vector.
pub const VECTOR_MAX: f64 = 1e6;

/// The disturbance at ψ = 0. Modes and blades count from 1 (mode 1 is the least damped,
/// as in the report's `modes`).
#[derive(Clone, Debug, PartialEq)]
pub enum Initial {
    Mode(usize),
    Flap(usize),
    Lag(usize),
    Vector(Vec<f64>),
}

const INIT_FORMS: &str = "mode:K (K from 1, least damped first), flap:B or lag:B (B = blade from 1), vec:x1,x2,…,xN";

fn init_error(value: &str, why: &str) -> ApiError {
    ApiError::Choice { field: "init", value: value.chars().take(80).collect(), allowed: format!("{INIT_FORMS} ({why})") }
}

impl Initial {
    /// Read `mode:K`, `flap:B`, `lag:B` or `vec:x1,…,xN`.
    pub fn parse(text: &str) -> Result<Initial, ApiError> {
        let (kind, rest) = text.split_once(':').ok_or_else(|| init_error(text, "no ':'"))?;
        let whole = |what: &str| -> Result<usize, ApiError> {
            rest.trim().parse::<usize>().map_err(|_| init_error(text, &format!("{what} must be a whole number")))
        };
        match kind.trim() {
            "mode" => Ok(Initial::Mode(whole("K")?)),
            "flap" => Ok(Initial::Flap(whole("B")?)),
            "lag" => Ok(Initial::Lag(whole("B")?)),
            "vec" => {
                let xs: Result<Vec<f64>, _> = rest.split(',').map(|t| t.trim().parse::<f64>()).collect();
                Ok(Initial::Vector(xs.map_err(|_| init_error(text, "vec takes numbers separated by commas"))?))
            }
            _ => Err(init_error(text, "unknown kind")),
        }
    }

    /// The canonical text (what [`Initial::parse`] reads).
    pub fn name(&self) -> String {
        match self {
            Initial::Mode(k) => format!("mode:{k}"),
            Initial::Flap(b) => format!("flap:{b}"),
            Initial::Lag(b) => format!("lag:{b}"),
            Initial::Vector(x) => format!("vec:{}", x.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(",")),
        }
    }

    /// Check the blade, the degree of freedom and the vector against the configuration
    /// (the mode number is checked once the modes are known).
    fn check(&self, cfg: &FtmConfig) -> Result<(), ApiError> {
        // Dynamic inflow adds its three states after the blades'.
        let extra = if cfg.inflow.inflow == crate::model::inflow::InflowKind::Dynamic { 3 } else { 0 };
        let n = cfg.variant.states() * cfg.blades + extra;
        let blade = |b: usize| -> Result<(), ApiError> {
            if (1..=cfg.blades).contains(&b) {
                return Ok(());
            }
            Err(ApiError::Range { field: "init blade", value: b.to_string(), min: "1".into(), max: cfg.blades.to_string() })
        };
        match self {
            Initial::Mode(_) => Ok(()),
            Initial::Flap(b) => blade(*b),
            Initial::Lag(b) => {
                if cfg.variant == Variant::ClassicFlap {
                    return Err(ApiError::Conflict("init = lag:B needs a lag degree of freedom; the classic-flap variant has none (use flap:B)".into()));
                }
                blade(*b)
            }
            Initial::Vector(x) => {
                if x.len() != n {
                    return Err(ApiError::Conflict(format!(
                        "init vector has {} components; this rotor has N = {n} states ({} per blade × {} blades{})",
                        x.len(),
                        cfg.variant.states(),
                        cfg.blades,
                        if extra > 0 { " + 3 inflow states" } else { "" }
                    )));
                }
                if let Some(v) = x.iter().find(|v| !(v.is_finite() && v.abs() <= VECTOR_MAX)) {
                    return Err(ApiError::Range { field: "init vector component", value: format!("{v:e}"), min: format!("-{VECTOR_MAX:e}"), max: format!("{VECTOR_MAX:e}") });
                }
                if x.iter().all(|v| *v == 0.0) {
                    return Err(ApiError::Conflict("init vector is zero: its response is zero; give a nonzero component".into()));
                }
                Ok(())
            }
        }
    }
}

/// Check k against [`REVS_MIN`], [`REVS_MAX`].
pub fn check_revs(revs: usize) -> Result<(), ApiError> {
    if (REVS_MIN..=REVS_MAX).contains(&revs) {
        return Ok(());
    }
    Err(ApiError::Range { field: "revs", value: revs.to_string(), min: REVS_MIN.to_string(), max: REVS_MAX.to_string() })
}

/// The mode whose envelope is drawn: A₀ e^{Re η ψ}.
#[derive(Clone, Debug, Serialize)]
pub struct Envelope {
    /// Numbered from 1 as in `modes`.
    pub mode: usize,
    pub dof: &'static str,
    /// Re η, per radian of azimuth.
    pub damping: f64,
    /// A₀: the largest displacement at ψ = 0 (or, when every displacement starts at zero,
    /// the largest in the first revolution).
    pub amplitude: f64,
}

/// The response: S = k·M + 1 samples of the N states.
#[derive(Clone, Debug, Serialize)]
pub struct ResponseReport {
    pub config: ConfigSummary,
    pub n: usize,
    pub blades: usize,
    /// States of the blades (β, ζ, β′, ζ′ each); with dynamic inflow ν0, νs, νc follow.
    pub blade_states: usize,
    pub revs: usize,
    pub samples_per_rev: usize,
    /// The initial state as asked (canonical text) and as used.
    pub init: String,
    pub x0: Vec<f64>,
    /// The name of each state: β1, ζ1, β1′, ζ1′, β2, … (β1, β1′ … for the classic flap).
    pub labels: Vec<String>,
    /// ψ / 2π of each sample.
    pub revolutions: Vec<f64>,
    /// The states at the samples, row-major S × N.
    pub states: Vec<f64>,
    pub envelope: Envelope,
    /// The modes of the FTM, least damped first (as in the FTM report).
    pub modes: Vec<Mode>,
    /// max_j |Y(2π) column j − Φ(2π)^{j+1} x(0)| / max |x|: the second pass against the FTM.
    pub closure_error: f64,
    /// Counts of the second pass (the FTM's are in its own report).
    pub stats: Stats,
}

fn labels(bs: usize, blades: usize, n: usize) -> Vec<String> {
    let mut out: Vec<String> = (1..=blades)
        .flat_map(|b| if bs == 2 { vec![format!("β{b}"), format!("β{b}′")] } else { vec![format!("β{b}"), format!("ζ{b}"), format!("β{b}′"), format!("ζ{b}′")] })
        .collect();
    // The dynamic-inflow states follow the blades' (docs/inflow.md).
    out.extend(["ν0", "νs", "νc"].iter().take(n - out.len()).map(|s| s.to_string()));
    out
}

/// Displacement states (β, ζ): the first half of each blade's block (not the inflow states
/// that follow the blades').
fn is_displacement(i: usize, bs: usize, blade_states: usize) -> bool {
    i < blade_states && i % bs < bs / 2
}

/// The real part of the mode's eigenvector (the one its shape is taken from, see
/// [`Mode::shape`]), turned so that its largest displacement component is real and positive,
/// and scaled so that it is 1.
fn mode_shape(bs: usize, blade_states: usize, mode: &Mode) -> Result<Vec<f64>, ApiError> {
    let v = mode.vector.as_ref().ok_or_else(|| ApiError::Conflict("the mode's eigenvector could not be computed (singular shift)".into()))?;
    let w = spectrum::displacement_normalised(v, bs, blade_states).ok_or_else(|| ApiError::Conflict("the mode has no displacement component".into()))?;
    Ok(w.iter().map(|z| z.re).collect())
}

fn initial_state(init: &Initial, n: usize, bs: usize, blade_states: usize, modes: &[Mode]) -> Result<Vec<f64>, ApiError> {
    let mut x = vec![0.0; n];
    match init {
        Initial::Mode(k) => {
            if !(1..=modes.len()).contains(k) {
                return Err(ApiError::Range { field: "init mode", value: k.to_string(), min: "1".into(), max: modes.len().to_string() });
            }
            return mode_shape(bs, blade_states, &modes[k - 1]);
        }
        Initial::Flap(b) => x[(b - 1) * bs] = 1.0,
        Initial::Lag(b) => x[(b - 1) * bs + 1] = 1.0,
        Initial::Vector(v) => x.copy_from_slice(v),
    }
    Ok(x)
}

/// The mode of the envelope, numbered from 1.
fn envelope_mode(init: &Initial, modes: &[Mode]) -> usize {
    let least = |dof: Option<&str>| modes.iter().position(|m| dof.is_none_or(|d| m.dof == d)).or_else(|| (!modes.is_empty()).then_some(0));
    match init {
        Initial::Mode(k) => *k,
        Initial::Flap(_) => least(Some("flap")).map_or(1, |i| i + 1),
        Initial::Lag(_) => least(Some("lag")).map_or(1, |i| i + 1),
        Initial::Vector(_) => least(None).map_or(1, |i| i + 1),
    }
}

/// The response of the configuration's rotor to `init` over `revs` revolutions.
pub fn run_response(cfg: &FtmConfig, revs: usize, init: &Initial) -> Result<ResponseReport, ApiError> {
    check_revs(revs)?;
    cfg.validate()?;
    init.check(cfg)?;
    let start = crate::base::clock::now_seconds();
    let (report, rotor) = run_ftm_rotor(cfg, None, start)?;
    respond(cfg, &report, rotor, revs, init, start)
}

/// The FTM report and the response from one trim and one FTM (what the page shows
/// together). The response's own error (a start this rotor does not have, k out of range)
/// comes beside a report that stands; an error of the FTM is the call's.
pub fn run_report_and_response(cfg: &FtmConfig, revs: usize, init: &Initial) -> Result<(FtmReport, Result<ResponseReport, ApiError>), ApiError> {
    cfg.validate()?;
    let checked = check_revs(revs).and_then(|_| init.check(cfg));
    let start = crate::base::clock::now_seconds();
    let (report, rotor) = run_ftm_rotor(cfg, None, start)?;
    let response = checked.and_then(|_| respond(cfg, &report, rotor, revs, init, start));
    Ok((report, response))
}

/// The response of `report`'s rotor (its FTM and modes) over `revs` revolutions from `init`.
fn respond(cfg: &FtmConfig, report: &FtmReport, mut rotor: Rotor, revs: usize, init: &Initial, start: f64) -> Result<ResponseReport, ApiError> {
    let (n, bs, k, m) = (report.n, rotor.bs, revs, SAMPLES_PER_REV);
    let phi = &report.ftm;
    let blade_states = rotor.blade_states();
    let x0 = initial_state(init, n, bs, blade_states, &report.modes)?;
    // Y = [x0, Φx0, …, Φ^{k−1}x0] (N×k, row-major), and Φᵏx0 for the last sample.
    let mut y = vec![0.0; n * k];
    let mut col = x0.clone();
    let mut next = vec![0.0; n];
    for j in 0..=k {
        if j < k {
            for i in 0..n {
                y[i * k + j] = col[i];
            }
        }
        if j == k {
            break;
        }
        crate::integrators::linear::dense::matmul(phi, &col, &mut next, n, 1);
        std::mem::swap(&mut col, &mut next);
    }
    let last = col;
    let samples = k * m + 1;
    let mut states = vec![0.0; samples * n];
    let mut opts = cfg.options_until(start);
    if let Some(steps) = opts.fixed_steps {
        opts.fixed_steps = Some(steps.div_ceil(m as u64).max(1));
    }
    let mut stats = Stats::default();
    for s in 0..m {
        for j in 0..k {
            let row = &mut states[(j * m + s) * n..(j * m + s + 1) * n];
            for (i, r) in row.iter_mut().enumerate() {
                *r = y[i * k + j];
            }
        }
        let (a, b) = (TAU * s as f64 / m as f64, TAU * (s + 1) as f64 / m as f64);
        let st = integrate_linear(cfg.method, &mut rotor, a, b, &mut y, k, &opts).map_err(|e| budget_hint(e, cfg))?;
        stats.accumulate(&st);
    }
    states[(samples - 1) * n..].copy_from_slice(&last);
    let scale = states.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if !scale.is_finite() {
        return Err(ApiError::Conflict(format!("the response overflows within {revs} revolutions: choose fewer revolutions")));
    }
    // Y(2π) column j against Φ^{j+1} x0 (sample j+1 revolutions in).
    let mut closure = 0.0f64;
    for j in 0..k {
        let at = &states[(j + 1) * m * n..((j + 1) * m + 1) * n];
        for i in 0..n {
            closure = closure.max((y[i * k + j] - at[i]).abs());
        }
    }
    let revolutions = (0..samples).map(|i| if i % m == 0 { (i / m) as f64 } else { i as f64 / m as f64 }).collect();
    let disp_max = |row: &[f64]| row.iter().enumerate().filter(|(i, _)| is_displacement(*i, bs, blade_states)).fold(0.0f64, |a, (_, v)| a.max(v.abs()));
    let mut amplitude = disp_max(&x0);
    if amplitude == 0.0 {
        amplitude = (0..=m).map(|s| disp_max(&states[s * n..(s + 1) * n])).fold(0.0, f64::max);
    }
    let em = envelope_mode(init, &report.modes);
    let mode = &report.modes[em - 1];
    Ok(ResponseReport {
        config: report.config.clone(),
        n,
        blades: cfg.blades,
        revs,
        samples_per_rev: m,
        init: init.name(),
        x0,
        labels: labels(bs, cfg.blades, n),
        blade_states,
        revolutions,
        states,
        envelope: Envelope { mode: em, dof: mode.dof, damping: mode.damping, amplitude },
        modes: report.modes.clone(),
        closure_error: closure / scale.max(f64::MIN_POSITIVE),
        stats,
    })
}

/// Validate a request and run its response: `init` as [`Initial::parse`] reads it.
pub fn run_response_request(req: &crate::api::FtmRequest, revs: usize, init: &str) -> Result<ResponseReport, ApiError> {
    check_revs(revs)?;
    let init = Initial::parse(init)?;
    run_response(&FtmConfig::from_request(req)?, revs, &init)
}

/// [`run_report_and_response`] of a request: `init` as [`Initial::parse`] reads it (a start
/// that does not parse is the response's error, beside the report).
pub fn run_report_and_response_request(req: &crate::api::FtmRequest, revs: usize, init: &str) -> Result<(FtmReport, Result<ResponseReport, ApiError>), ApiError> {
    let cfg = FtmConfig::from_request(req)?;
    match Initial::parse(init) {
        Ok(init) => run_report_and_response(&cfg, revs, &init),
        Err(e) => Ok((crate::api::run_ftm(&cfg)?, Err(e))),
    }
}
