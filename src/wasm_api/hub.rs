//! The page's bindings for the rotor on a moving hub (docs/ground_resonance.md).

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::convert::{js_err, to_js};
use crate::api::hub::{run_hub, HubConfig, HubRequest};
use crate::model::hub::presets::{hub_presets, PresetRotor};

/// One configuration of the rotor on a moving hub (`api::hub::HubRequest`: `preset`,
/// `params` (the names of docs/ground_resonance.md, `c_lag` a number or an array),
/// `dimensional` and `omega`, and the solver's `method`, `scheme`, `tol`, `steps`, …) as its
/// report (`api::hub::HubReport`).
///
/// # Errors
/// A `JsError` naming the field for invalid input, or the computation's failure.
#[wasm_bindgen]
pub fn compute_hub(request: JsValue) -> Result<JsValue, JsError> {
    let req: HubRequest = serde_wasm_bindgen::from_value(request).map_err(|e| JsError::new(&format!("invalid request: {e}")))?;
    let cfg = HubConfig::from_request(&req).map_err(js_err)?;
    to_js(&run_hub(&cfg).map_err(js_err)?)
}

/// A preset as the page lists it: its words, and its rotor speed where it is in SI units.
#[derive(Serialize)]
struct PresetEntry {
    name: &'static str,
    title: &'static str,
    note: &'static str,
    /// The rotor speed (rad/s) an SI preset opens at; null for a nondimensional one.
    omega: Option<f64>,
}

/// The presets of the rotor on a moving hub.
#[wasm_bindgen]
pub fn hub_preset_list() -> Result<JsValue, JsError> {
    // Every preset: the view shows a gimballed body's own parameters and its rotor-speed
    // sweep where the body does not translate.
    let list: Vec<PresetEntry> = hub_presets()
        .into_iter()
        .map(|p| PresetEntry { name: p.name, title: p.title, note: p.note, omega: match p.rotor { PresetRotor::Dimensional(_, w) => Some(w), PresetRotor::Params(_) => None } })
        .collect();
    to_js(&list)
}

/// The margins of points of the rotor on a moving hub (`api::hub::margins`: `values` holds
/// `names.len()` numbers a point; names as docs/ground_resonance.md's table, `c_lag[k]` one
/// blade's damper, `omega` an SI rotor's speed; the request's `route`, `ftm` or `constant`,
/// how each point is computed, `api::hub::route`). Returns `{margin, error, frequency:
/// Float64Array, failed: Array}`: max Re η, its error estimate (NaN without one), the least
/// damped exponent's Im η, and per point null or the message of its failure (then NaN).
#[wasm_bindgen]
pub fn hub_margins(request: JsValue, names: Vec<String>, values: Vec<f64>) -> Result<JsValue, JsError> {
    let req: HubRequest = serde_wasm_bindgen::from_value(request).map_err(|e| JsError::new(&format!("invalid request: {e}")))?;
    columns(&crate::api::hub::margins(&req, &names, &values).map_err(js_err)?)
}

/// The Coleman diagram's points: [`hub_margins`] and `modes`, per point an array of
/// `{name, fixed_frame_frequency, damping}` (`api::hub::PointMode`, least damped first;
/// null for a point that failed).
#[wasm_bindgen]
pub fn hub_coleman(request: JsValue, names: Vec<String>, values: Vec<f64>) -> Result<JsValue, JsError> {
    let req: HubRequest = serde_wasm_bindgen::from_value(request).map_err(|e| JsError::new(&format!("invalid request: {e}")))?;
    let points = crate::api::hub::margins_with_modes(&req, &names, &values).map_err(js_err)?;
    let out = columns(&points)?;
    let modes: Vec<Option<&Vec<crate::api::hub::PointMode>>> = points.iter().map(|p| p.as_ref().ok().and_then(|m| m.modes.as_ref())).collect();
    js_sys::Reflect::set(&out, &JsValue::from_str("modes"), &to_js(&modes)?).map_err(|_| JsError::new("cannot set the hub's modes"))?;
    Ok(out)
}

/// The points as columns: `{margin, error, frequency: Float64Array, failed: Array}`.
fn columns(points: &[Result<crate::api::hub::HubMargin, String>]) -> Result<JsValue, JsError> {
    let column = |f: &dyn Fn(&crate::api::hub::HubMargin) -> f64| -> JsValue { js_sys::Float64Array::from(&points.iter().map(|p| p.as_ref().map_or(f64::NAN, f)).collect::<Vec<_>>()[..]).into() };
    let failed = js_sys::Array::new();
    for p in points {
        failed.push(&p.as_ref().err().map_or(JsValue::NULL, |e| JsValue::from_str(e)));
    }
    let out = js_sys::Object::new();
    for (k, v) in [("margin", column(&|m| m.margin)), ("error", column(&|m| m.error.unwrap_or(f64::NAN))), ("frequency", column(&|m| m.frequency)), ("failed", failed.into())] {
        js_sys::Reflect::set(&out, &JsValue::from_str(k), &v).map_err(|_| JsError::new("cannot set the hub's margins"))?;
    }
    Ok(out.into())
}
