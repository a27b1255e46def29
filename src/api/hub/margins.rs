//! Points of a sweep or a map of the rotor on a moving hub: its request changed in one or
//! more parameters (any name of docs/ground_resonance.md's table; `c_lag` sets every blade's
//! damper, `c_lag[k]` blade k's; `omega` the rotor speed of an SI rotor; `speed` the rotor
//! speed of a nondimensional rotor as a multiple of its own), each reduced to
//! its margin max Re η and the margin's error estimate, so that a point's sign is decided
//! only where |margin| exceeds it; for the Coleman diagram, with every mode's name,
//! fixed-frame frequency and damping ([`super::modes::point_modes`]: from the FTM already
//! computed, no second integration). Each point by its request's `route`
//! ([`super::route`]): the FTM, or the constant matrix where a frame makes the coefficients
//! constant.

use serde::Serialize;
use serde_json::Value;

use super::modes::point_modes;
use super::route::point_spectrum;
use super::request::{serialized, HubConfig, HubRequest};
use crate::api::error::ApiError;
use crate::floquet::estimate::margin_error;

/// Most points a call takes (one worker task of the page).
pub const MAX_POINTS: usize = 4096;

/// One point: max Re η over the modes (per radian of ψ), its error estimate (None without
/// one; infinite where none could be made) and the least damped exponent's Im η.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HubMargin {
    pub margin: f64,
    pub error: Option<f64>,
    pub frequency: f64,
    /// Every mode, least damped first, where they were asked for ([`margins_with_modes`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<PointMode>>,
}

/// One mode of a point: its name from its eigenvector (`super::modes`), its fixed-frame
/// frequency (per rev) and its damping Re η (per radian of ψ).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointMode {
    pub name: String,
    pub fixed_frame_frequency: f64,
    pub damping: f64,
}

/// `req` with the parameter `name` set to `v` (`c_lag[k]`: one of `req`'s dampers, as they
/// are at its rotor speed).
fn with_value(req: &HubRequest, name: &str, v: f64) -> Result<HubRequest, ApiError> {
    let mut r = req.clone();
    if name == "omega" {
        r.omega = Some(v);
        return Ok(r);
    }
    if name == "speed" {
        return at_speed(req, v);
    }
    if let Some(k) = name.strip_prefix("c_lag[").and_then(|s| s.strip_suffix(']')) {
        let hub = HubConfig::from_request(req)?.hub;
        let c_lag: Vec<f64> = (0..hub.n).map(|k| hub.lag_damper(k)).collect();
        let k: usize = k.parse().map_err(|_| ApiError::Conflict(format!("{name}: a blade's damper is c_lag[k], k = 0 … {}", c_lag.len() - 1)))?;
        if k >= c_lag.len() {
            return Err(ApiError::Conflict(format!("{name}: the blade index k = {k} is out of range: allowed 0 ≤ k ≤ {} (blades k = 0 … n − 1)", c_lag.len() - 1)));
        }
        let mut all = c_lag.to_vec();
        all[k] = v;
        r.params.insert("c_lag".into(), Value::from(all));
        return Ok(r);
    }
    let value = match name {
        // A blade count is a whole number; the switches are no axis.
        "n" if v.fract() == 0.0 && v >= 0.0 => Value::from(v as u64),
        "n" => return Err(ApiError::Conflict(format!("n = {v} is not a whole number of blades"))),
        "flap" | "aero" => return Err(ApiError::Conflict(format!("{name} is a switch (true or false), not an axis: set it in the request"))),
        _ => Value::from(v),
    };
    r.params.insert(name.into(), value);
    Ok(r)
}

/// Rotor speeds a nondimensional rotor is swept over, as multiples of its own.
pub const SPEED: (f64, f64) = (0.2, 5.0);

/// `req` at `s` times its rotor speed, the rotor's dimensional springs, dampers and inertias
/// held: stiffnesses over I_bΩ² scale as 1/s² (the flap's p² − 1, the lag's wz², kx, ky,
/// kphi, kth), dampers over I_bΩ as 1/s (c_lag, cx, cy, cphi, cth); inertias, lengths and
/// the hover aerodynamics (θ0, λ, γ) stay. An SI rotor is swept by `omega` instead.
fn at_speed(req: &HubRequest, s: f64) -> Result<HubRequest, ApiError> {
    if !(s.is_finite() && (SPEED.0..=SPEED.1).contains(&s)) {
        return Err(ApiError::Range { field: "speed", value: s.to_string(), min: SPEED.0.to_string(), max: SPEED.1.to_string() });
    }
    let cfg = HubConfig::from_request(req)?;
    if cfg.omega.is_some() {
        return Err(ApiError::Conflict("speed: an SI rotor is swept by omega (rad/s), not by speed".into()));
    }
    let mut p = cfg.hub;
    let (s1, s2) = (1.0 / s, 1.0 / (s * s));
    p.wz *= s1;
    p.p = (1.0 + (p.p * p.p - 1.0) * s2).sqrt();
    for k in [&mut p.kx, &mut p.ky, &mut p.kphi, &mut p.kth] {
        *k *= s2;
    }
    for c in [&mut p.cx, &mut p.cy, &mut p.cphi, &mut p.cth] {
        *c *= s1;
    }
    p.c_lag.iter_mut().for_each(|c| *c *= s1);
    let mut r = req.clone();
    r.preset = None;
    r.params = serialized(&p)?;
    Ok(r)
}

/// The margins of the points `values` (`names.len()` values a point, in the order of
/// `names`) of the rotor `base`: one result a point, in order; a point's error is its own.
/// A ragged `values`, too many points or a base that is not valid is the call's error.
pub fn margins(base: &HubRequest, names: &[String], values: &[f64]) -> Result<Vec<Result<HubMargin, String>>, ApiError> {
    points(base, names, values, false)
}

/// [`margins`] with every point's modes (the Coleman diagram's points).
pub fn margins_with_modes(base: &HubRequest, names: &[String], values: &[f64]) -> Result<Vec<Result<HubMargin, String>>, ApiError> {
    points(base, names, values, true)
}

fn points(base: &HubRequest, names: &[String], values: &[f64], with_modes: bool) -> Result<Vec<Result<HubMargin, String>>, ApiError> {
    if names.is_empty() || values.len() % names.len() != 0 {
        return Err(ApiError::Conflict(format!("hub points: {} numbers are not whole points of {} values", values.len(), names.len())));
    }
    let count = values.len() / names.len();
    if count > MAX_POINTS {
        return Err(ApiError::Range { field: "hub points", value: count.to_string(), min: "1".into(), max: MAX_POINTS.to_string() });
    }
    HubConfig::from_request(base)?;
    let point = |p: &[f64]| -> Result<HubMargin, ApiError> {
        // An SI rotor's speed first: its dampers are those at the point's Ω. A nondimensional
        // rotor's speed last: the other values are those at its own speed, then scaled.
        let mut r = base.clone();
        for (name, &v) in names.iter().zip(p).filter(|(n, _)| *n == "omega") {
            r = with_value(&r, name, v)?;
        }
        for (name, &v) in names.iter().zip(p).filter(|(n, _)| *n != "omega" && *n != "speed") {
            r = with_value(&r, name, v)?;
        }
        for (name, &v) in names.iter().zip(p).filter(|(n, _)| *n == "speed") {
            r = with_value(&r, name, v)?;
        }
        let mut x = point_spectrum(&HubConfig::from_request(&r)?)?;
        let least = x.exponents.iter().copied().fold(None, |a: Option<crate::floquet::spectrum::C64>, e| if a.is_none_or(|a| e.re > a.re) { Some(e) } else { a });
        let least = least.ok_or_else(|| ApiError::Conflict("the point has no exponent".into()))?;
        let error = match &x.errors {
            Some(Some(e)) => Some(margin_error(&x.exponents, e)),
            // Asked for and failed: an unknown error, not none.
            Some(None) => Some(f64::INFINITY),
            None => None,
        };
        let modes = match with_modes {
            true => Some(point_modes(&mut x.rotor, &x.phi, &x.exponents, &x.multipliers)?.into_iter().map(|m| PointMode { name: m.name, fixed_frame_frequency: m.fixed_frame_frequency, damping: m.damping }).collect()),
            false => None,
        };
        Ok(HubMargin { margin: least.re, error, frequency: least.im, modes })
    };
    Ok(values.chunks(names.len()).map(|p| point(p).map_err(|e| e.to_string())).collect())
}
