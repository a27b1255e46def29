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
//! writes `null`.)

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
/// [`FtmReport`](crate::api::FtmReport) as a plain object.
///
/// # Errors
/// A `JsError` with the [`ApiError`](crate::api::ApiError) text for invalid input or a
/// failed computation, or naming the offending key when the object does not have the
/// request's shape (unknown field, wrong type).
#[wasm_bindgen]
pub fn compute_ftm(request: JsValue) -> Result<JsValue, JsError> {
    let req: FtmRequest = serde_wasm_bindgen::from_value(request)
        .map_err(|e| JsError::new(&format!("invalid request: {e}")))?;
    let report = api::run_request(&req).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&report)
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

// ---- benchmarks (www/bench.html; the same code as `floquet-lab bench`) -------------------

thread_local! {
    static BENCH_ROTORS: std::cell::RefCell<Option<crate::bench::Rotors>> = const { std::cell::RefCell::new(None) };
}

fn with_rotors<T>(f: impl FnOnce(&mut crate::bench::Rotors) -> Result<T, JsError>) -> Result<T, JsError> {
    BENCH_ROTORS.with(|cell| {
        let mut slot = cell.borrow_mut();
        if slot.is_none() {
            *slot = Some(crate::bench::Rotors::new().map_err(|e| JsError::new(&e.to_string()))?);
        }
        f(slot.as_mut().expect("just set"))
    })
}

fn from_js<T: serde::de::DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(v).map_err(|e| JsError::new(&format!("invalid {what}: {e}")))
}

/// Time one benchmark case (`{method, scheme, blades, setting, figures}`) with evaluation
/// `eval` ("sparse"/"full") and A(ψ) by `a_eval` ("fourier"/"dual").
#[wasm_bindgen]
pub fn bench_case(case: JsValue, eval: &str, a_eval: &str) -> Result<JsValue, JsError> {
    let case: crate::bench::Case = from_js(case, "case")?;
    let t = with_rotors(|r| crate::bench::time_case(r, &case, eval, a_eval).map_err(|e| JsError::new(&e.to_string())))?;
    to_js(&t)
}

/// Time one A(ψ) evaluation of the bench rotor with `blades` blades.
#[wasm_bindgen]
pub fn bench_a_eval(blades: usize, a_eval: &str) -> Result<JsValue, JsError> {
    let t = with_rotors(|r| crate::bench::time_a_eval(r, blades, a_eval).map_err(|e| JsError::new(&e.to_string())))?;
    to_js(&t)
}

/// Median time of one `sin_cos`, seconds.
#[wasm_bindgen]
pub fn bench_sin_cos() -> f64 {
    crate::bench::time_sin_cos()
}

/// Points `start..end` of the sweep `spec` (`{base, axis}`).
#[wasm_bindgen]
pub fn bench_sweep_chunk(spec: JsValue, start: usize, end: usize) -> Result<JsValue, JsError> {
    let spec: crate::bench::SweepSpec = from_js(spec, "sweep spec")?;
    to_js(&crate::bench::sweep_chunk(&spec, start, end))
}

/// The time of one sweep point and its parts.
#[wasm_bindgen]
pub fn bench_point(spec: JsValue) -> Result<JsValue, JsError> {
    let spec: crate::bench::SweepSpec = from_js(spec, "sweep spec")?;
    to_js(&crate::bench::point_breakdown(&spec).map_err(|e| JsError::new(&e.to_string()))?)
}
