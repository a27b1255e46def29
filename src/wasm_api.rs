//! The WebAssembly facade: the only module that knows JavaScript.
//!
//! It adapts [`crate::api`] and adds nothing to it: a request object in, the same
//! [`FtmReport`](crate::api::FtmReport) the CLI prints with `--json` out, and errors as
//! `JsError`s whose message is the [`ApiError`](crate::api::ApiError) text (which names the
//! field, the value and the allowed range).
//!
//! Values cross as plain JavaScript objects made by `serde-wasm-bindgen` with
//! [`Serializer::json_compatible`](serde_wasm_bindgen::Serializer::json_compatible): maps
//! become objects, `u64` numbers, `None` `null`, so `JSON.stringify` of a result has the
//! shape of the CLI's JSON. (Non-finite floats stay `NaN`/`Infinity` here, where serde_json
//! writes `null`.) Large numeric results are typed arrays: the report's `ftm` (N×N, row-major)
//! is a `Float64Array`, which a worker can transfer to the page without copying;
//! `Array.from(report.ftm)` gives the CLI's list.

use std::sync::Mutex;

use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::api::{self, FtmRequest};

fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("cannot convert the result to JavaScript: {e}")))
}

/// The message of the last panic. The wasm build aborts on panic, so JavaScript sees only a
/// `RuntimeError: unreachable`; the hook keeps the Rust message for [`last_panic`].
static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

#[wasm_bindgen(start)]
fn start() {
    std::panic::set_hook(Box::new(|info| {
        if let Ok(mut slot) = LAST_PANIC.lock() {
            *slot = Some(info.to_string());
        }
    }));
}

/// The message of the panic that aborted the last call, if one did.
#[wasm_bindgen]
pub fn last_panic() -> Option<String> {
    LAST_PANIC.lock().ok().and_then(|slot| slot.clone())
}

/// The crate's version, e.g. "0.1.0".
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Compute one FTM: `request` is an [`FtmRequest`] object (every field optional, e.g.
/// `{preset: "paper-nearest", tol: 1e-10}`); the result is the
/// [`FtmReport`](crate::api::FtmReport) as a plain object, its `ftm` a `Float64Array`.
///
/// # Errors
/// A `JsError` with the [`ApiError`](crate::api::ApiError) text for invalid input or a
/// failed computation, or naming the offending key when the object does not have the
/// request's shape (unknown field, wrong type).
#[wasm_bindgen]
pub fn compute_ftm(request: JsValue) -> Result<JsValue, JsError> {
    let req: FtmRequest = serde_wasm_bindgen::from_value(request)
        .map_err(|e| JsError::new(&format!("invalid request: {e}")))?;
    let mut report = api::run_request(&req).map_err(|e| JsError::new(&e.to_string()))?;
    let ftm = std::mem::take(&mut report.ftm);
    let object = to_js(&report)?;
    js_sys::Reflect::set(&object, &JsValue::from_str("ftm"), &js_sys::Float64Array::from(&ftm[..]))
        .map_err(|_| JsError::new("cannot set the report's ftm"))?;
    Ok(object)
}

/// Everything a form needs, defined once in the library: parameter definitions (names,
/// units, defaults, ranges), presets, methods, variants, trims, schemes, evaluation modes and
/// the limits of tol, steps and blades.
#[wasm_bindgen]
pub fn catalogue() -> Result<JsValue, JsError> {
    to_js(&api::catalogue())
}

/// The presets (name, title, note, blades, variant, trim, params).
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsError> {
    to_js(&api::catalogue().presets)
}

/// The integration methods (name, family, order, convergence order, adaptive, source).
#[wasm_bindgen]
pub fn methods() -> Result<JsValue, JsError> {
    to_js(&api::catalogue().methods)
}
