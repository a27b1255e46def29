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
    let list: Vec<PresetEntry> = hub_presets()
        .into_iter()
        .map(|p| PresetEntry { name: p.name, title: p.title, note: p.note, omega: match p.rotor { PresetRotor::Dimensional(_, w) => Some(w), PresetRotor::Params(_) => None } })
        .collect();
    to_js(&list)
}
