//! A request for the rotor on a moving hub (docs/ground_resonance.md) and its validation:
//! the model's parameters as a JSON object with the names of docs/ground_resonance.md §2
//! (a case's `params` in tests/data/ground_resonance_cases.json runs as it is), or a rotor
//! in SI units with the rotor speed to convert it at, and the solver settings an FTM takes.

use crate::base::named::Named;
use crate::floquet::Scheme;
use crate::model::hub::presets::{find_hub_preset, hub_presets, PresetRotor};
use crate::model::hub::{Dimensional, HubParams};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::api::config::{FtmConfig, FtmRequest};
use crate::api::error::ApiError;

/// A request as a user writes it (the CLI's `--params FILE.json`, the page's hub model).
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct HubRequest {
    /// A named rotor (`model::hub::presets`) the other fields change.
    pub preset: Option<String>,
    /// The nondimensional parameters by their names (`n`, `e`, `s_star`, `c_lag`, `Mx`, …);
    /// `c_lag` one number (every blade) or one per blade. Unset ones take their defaults.
    pub params: Map<String, Value>,
    /// A rotor in SI units, converted at `omega` (then `params` change the converted values).
    pub dimensional: Option<Dimensional>,
    /// The rotor speed Ω, rad/s, at which `dimensional` (or a dimensional preset) is
    /// converted; only with one of them.
    pub omega: Option<f64>,
    pub method: Option<String>,
    pub scheme: Option<String>,
    pub tol: Option<f64>,
    pub steps: Option<u64>,
    pub h_init: Option<f64>,
    pub max_steps: Option<u64>,
    pub max_evaluations: Option<u64>,
    pub budget_seconds: Option<f64>,
    pub error_estimate: Option<bool>,
    /// How a sweep or map point is computed: `ftm` (the default) or `constant` (the
    /// constant matrix's eigenvalues, only where a frame makes the coefficients constant);
    /// [`PointRoute`].
    pub route: Option<String>,
}

/// A validated request: the model's parameters and the solver's settings (as an FTM
/// configuration of a rotor of the same blade count, whose rotor fields are not read).
#[derive(Clone, Debug)]
pub struct HubConfig {
    pub hub: HubParams,
    /// The rotor speed the parameters were converted at (dimensional input only).
    pub omega: Option<f64>,
    /// The SI rotor they were converted from (before the request's `params` changed any).
    pub dimensional: Option<Dimensional>,
    pub solver: FtmConfig,
    pub route: PointRoute,
}

/// How a point of a sweep or a map is computed (`crate::api::hub::route`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointRoute {
    /// The FTM in the solver's method and scheme, its error estimate from a companion FTM.
    Ftm,
    /// Where a frame makes the coefficients constant (`model::hub::constant_route`): the
    /// eigenvalues of the constant matrix W, Φ(2π) = L e^{2πW} L⁻¹ for the modes, and each
    /// exponent's error estimate from the spectrum of that Φ. Nothing is integrated.
    Constant,
}

/// The names `route` takes.
pub const ROUTES: &str = "ftm, constant";

/// The solver fields a request gives (set, not defaulted), by name.
fn solver_fields(r: &HubRequest) -> Vec<&'static str> {
    let set = [
        ("method", r.method.is_some()),
        ("scheme", r.scheme.is_some()),
        ("tol", r.tol.is_some()),
        ("steps", r.steps.is_some()),
        ("h_init", r.h_init.is_some()),
        ("max_steps", r.max_steps.is_some()),
        ("max_evaluations", r.max_evaluations.is_some()),
        ("budget_seconds", r.budget_seconds.is_some()),
    ];
    set.into_iter().filter(|(_, s)| *s).map(|(name, _)| name).collect()
}

/// The request's route, checked against its rotor: the constant route only where the
/// coefficients are constant in some frame, and with no solver setting (it reads none).
fn route_of(r: &HubRequest, hub: &HubParams) -> Result<PointRoute, ApiError> {
    match r.route.as_deref() {
        None | Some("ftm") => Ok(PointRoute::Ftm),
        Some("constant") => {
            if crate::model::hub::constant_route(hub).is_none() {
                return Err(ApiError::Conflict(
                    "route = constant: the coefficients are periodic in every frame for this rotor (dissimilar blades, or two blades, on an anisotropic support or on a body that rolls or pitches): use route = ftm".into(),
                ));
            }
            match solver_fields(r)[..] {
                [] => Ok(PointRoute::Constant),
                ref given => Err(ApiError::Conflict(format!("route = constant integrates nothing, so it reads no {}: leave them out, or use route = ftm", given.join(", ")))),
            }
        }
        Some(other) => Err(ApiError::Choice { field: "route", value: other.into(), allowed: ROUTES.into() }),
    }
}

impl HubConfig {
    /// Validate a request: every field named in its error, the schemes the model allows.
    pub fn from_request(r: &HubRequest) -> Result<HubConfig, ApiError> {
        let preset = match &r.preset {
            Some(name) => Some(find_hub_preset(name).ok_or_else(|| ApiError::Choice { field: "preset", value: name.clone(), allowed: hub_presets().iter().map(|p| p.name).collect::<Vec<_>>().join(", ") })?.rotor),
            None => None,
        };
        // The rotor in SI units and its speed, where there is one.
        let si = match (preset, &r.dimensional) {
            (Some(_), Some(_)) => return Err(ApiError::Conflict("give a preset or a dimensional rotor, not both".into())),
            (Some(PresetRotor::Dimensional(d, w)), None) => Some((d, r.omega.unwrap_or(w))),
            (None, Some(d)) => Some((d.clone(), r.omega.ok_or_else(|| ApiError::Conflict("dimensional needs omega, the rotor speed in rad/s it is converted at".into()))?)),
            (Some(PresetRotor::Params(p)), None) => return Self::with_params(r, serialized(&p)?, None, None),
            (None, None) => None,
        };
        match si {
            // Converted unchecked: the request's params may change what the conversion gives
            // before the whole is checked once.
            Some((d, w)) => Self::with_params(r, serialized(&HubParams::convert(&d, w)?)?, Some(w), Some(d)),
            None => Self::with_params(r, Map::new(), None, None),
        }
    }

    /// The configuration of `base` changed by the request's `params`.
    fn with_params(r: &HubRequest, mut base: Map<String, Value>, omega: Option<f64>, dimensional: Option<Dimensional>) -> Result<HubConfig, ApiError> {
        if r.omega.is_some() && omega.is_none() {
            return Err(ApiError::Conflict("omega is read only with dimensional (SI) input or a dimensional preset; params are nondimensional already".into()));
        }
        base.extend(r.params.clone());
        let hub = params_of(&base)?;
        let solver = solver_of(r, &hub)?;
        let route = route_of(r, &hub)?;
        Ok(HubConfig { hub, omega, dimensional, solver, route })
    }
}

/// `p` as the JSON object of its parameters.
pub fn serialized(p: &HubParams) -> Result<Map<String, Value>, ApiError> {
    match serde_json::to_value(p) {
        Ok(Value::Object(m)) => Ok(m),
        _ => Err(ApiError::Conflict("the hub's parameters do not serialize to an object".into())),
    }
}

/// The model's parameters from their JSON object: `c_lag` a number or an array, forward
/// flight refused (the model is hover only), every other key one of §2's.
pub fn params_of(params: &Map<String, Value>) -> Result<HubParams, ApiError> {
    let mut m = params.clone();
    if let Some(mu) = m.remove("mu") {
        if mu.as_f64() != Some(0.0) {
            return Err(ApiError::Conflict(format!(
                "mu = {mu} is out of range: allowed mu = 0 (the rotor on a moving hub is modelled in hover only; forward flight with a moving hub is neither specified nor verified)"
            )));
        }
    }
    if let Some(c) = m.get_mut("c_lag") {
        if c.is_number() {
            *c = Value::Array(vec![c.clone()]);
        }
    }
    let p: HubParams = serde_json::from_value(Value::Object(m.clone())).map_err(|e| named_type_error(&m, e))?;
    p.validate()?;
    Ok(p)
}

/// A type error of the parameters' object with the key that has it: each key alone is read
/// into the defaults, and the first that fails is named with its value.
fn named_type_error(m: &Map<String, Value>, e: serde_json::Error) -> ApiError {
    let bad = m.iter().find(|(k, v)| serde_json::from_value::<HubParams>(Value::Object(Map::from_iter([((*k).clone(), (*v).clone())]))).is_err());
    match bad {
        Some((k, v)) if v.is_null() => ApiError::Conflict(format!("params: {k} has no value (null; a NaN becomes null in JSON): give a number")),
        Some((k, v)) => ApiError::Conflict(format!("params: {k} = {v} is not allowed: {e}")),
        None => ApiError::Conflict(format!("params: {e}")),
    }
}

/// The solver settings of `r`, validated as an FTM request's, with the schemes the model
/// allows: no block scheme (the blade rows are coupled through the hub), the blade-passage
/// schemes only for identical blades.
fn solver_of(r: &HubRequest, hub: &HubParams) -> Result<FtmConfig, ApiError> {
    let req = FtmRequest {
        method: r.method.clone(),
        scheme: r.scheme.clone(),
        tol: r.tol,
        steps: r.steps,
        h_init: r.h_init,
        max_steps: r.max_steps,
        max_evaluations: r.max_evaluations,
        budget_seconds: r.budget_seconds,
        error_estimate: r.error_estimate,
        ..FtmRequest::default()
    };
    let solver = FtmConfig { blades: hub.n, ..FtmConfig::from_request(&req)? };
    match solver.scheme {
        Scheme::Block => Err(ApiError::Conflict(
            "scheme = block is not allowed with a moving hub: every blade row of A(ψ) is coupled to every other through the hub, so Φ is not block-diagonal; use single-pass, n-pass, cyclic or cyclic-n-pass".into(),
        )),
        s if s.is_cyclic() => match hub.blade_mismatch() {
            Some(m) => Err(ApiError::Conflict(format!("scheme = {}: {m}; use single-pass or n-pass (the equations are periodic over the full revolution only)", s.name()))),
            None => Ok(solver),
        },
        _ => Ok(solver),
    }
}
