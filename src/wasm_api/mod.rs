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

use crate::api::{self, ApiError, FtmConfig, FtmRequest};
use crate::integrators::Method;
use crate::analysis::study::{self, sweep, tables};

#[cfg(feature = "bench")]
mod bench;
mod convert;
mod hub;

use convert::{js_err, to_js};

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
///
/// `trim_figures` (optional): the significant figures the exponents need, 1 to 12
/// ([`FtmConfig::trim_figures`]); omitted, the trim is solved as tightly as it can be.
#[wasm_bindgen]
pub fn compute_ftm(request: JsValue, trim_figures: Option<u32>) -> Result<JsValue, JsError> {
    let req: FtmRequest = serde_wasm_bindgen::from_value(request)
        .map_err(|e| JsError::new(&format!("invalid request: {e}")))?;
    let cfg = FtmConfig { trim_figures, ..FtmConfig::from_request(&req).map_err(js_err)? };
    report_js(api::run_ftm(&cfg).map_err(|e| JsError::new(&e.to_string()))?)
}

/// A report as an object, its FTM as a Float64Array.
fn report_js(mut report: api::FtmReport) -> Result<JsValue, JsError> {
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

// ---------------------------------------------------------------------------------------
// The study module (`crate::analysis::study`): reference values, calibration, the paper's tables,
// work-precision data and mode tracking. Each call is one unit of work that a worker of the
// page's pool runs; the page splits a table into such calls (a method, a blade count) so
// that it can show progress and cancel.

fn request_of(value: JsValue) -> Result<FtmRequest, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("invalid request: {e}")))
}

/// The configuration of a study: the study chooses its own tolerances and methods, so only
/// the model, the blades, the scheme and the evaluation mode of the request matter (as in
/// `floquet-lab study`).
fn study_config(value: JsValue) -> Result<FtmConfig, JsError> {
    let mut r = request_of(value)?;
    r.tol = None;
    r.steps = None;
    r.method = None;
    FtmConfig::from_request(&r).map_err(js_err)
}

fn methods_of(value: JsValue) -> Result<Vec<Method>, JsError> {
    let names: Vec<String> =
        serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("methods: expected a list of method names: {e}")))?;
    names.iter().map(|n| method_named("methods", n)).collect()
}

fn method_named(field: &'static str, name: &str) -> Result<Method, JsError> {
    Method::from_name(name).ok_or_else(|| js_err(ApiError::Choice { field, value: name.to_string(), allowed: Method::names() }))
}

fn check_figures(figures: u32) -> Result<(), JsError> {
    if !(1..=12).contains(&figures) {
        return Err(js_err(ApiError::Range { field: "figures", value: figures.to_string(), min: "1".into(), max: "12".into() }));
    }
    Ok(())
}

/// Reference exponents of the request's rotor (`study::reference`: a high-order method at
/// a tight tolerance, cross-checked by a second method).
#[wasm_bindgen]
pub fn reference(request: JsValue) -> Result<JsValue, JsError> {
    let cfg = study_config(request)?;
    let mut rotor = tables::rotor_of(&cfg).map_err(js_err)?;
    to_js(&study::reference(&mut rotor).map_err(js_err)?)
}

/// The largest tolerance (or fewest fixed steps) of the request's method, scheme and
/// evaluation mode that gives `figures` significant figures on every damping value
/// (`study::calibrate`), with the run, its timing and every setting tried.
#[wasm_bindgen]
pub fn calibrate(request: JsValue, figures: u32) -> Result<JsValue, JsError> {
    check_figures(figures)?;
    let mut r = request_of(request)?;
    r.tol = None;
    r.steps = None;
    let cfg = FtmConfig::from_request(&r).map_err(js_err)?;
    let mut rotor = tables::rotor_of(&cfg).map_err(js_err)?;
    let reference = study::reference(&mut rotor).map_err(js_err)?;
    to_js(&study::calibrate(&mut rotor, cfg.method, cfg.scheme, &reference, figures).map_err(js_err)?)
}

/// Table 2 for `methods` (names), each calibrated to `figures` in both schemes.
#[wasm_bindgen]
pub fn table2(request: JsValue, methods: JsValue, figures: u32) -> Result<JsValue, JsError> {
    check_figures(figures)?;
    let cfg = study_config(request)?;
    to_js(&tables::table2(&cfg, &methods_of(methods)?, figures).map_err(js_err)?)
}

/// Tables 3 to 5 and Figures 1 to 4 for `method` over the blade counts `blades`.
#[wasm_bindgen]
pub fn blade_study(request: JsValue, method: String, blades: Vec<u32>, figures: u32) -> Result<JsValue, JsError> {
    check_figures(figures)?;
    let cfg = study_config(request)?;
    let m = method_named("method", &method)?;
    let blades: Vec<usize> = blades.into_iter().map(|b| b as usize).collect();
    for &b in &blades {
        if !(api::BLADES_MIN..=api::BLADES_MAX).contains(&b) {
            return Err(js_err(ApiError::Range {
                field: "blades",
                value: b.to_string(),
                min: api::BLADES_MIN.to_string(),
                max: api::BLADES_MAX.to_string(),
            }));
        }
    }
    to_js(&tables::blade_study(&cfg, m, &blades, figures).map_err(js_err)?)
}

/// Beyond the paper (`study::coupled`): `methods` calibrated to `figures` in N-pass, single
/// pass, cyclic and cyclic N-pass on the request's rotor coupled by inflow, each timed with
/// the sparse and the full evaluation, with the nonzeros of A(ψ) counted.
#[wasm_bindgen]
pub fn coupled_study(request: JsValue, methods: JsValue, figures: u32) -> Result<JsValue, JsError> {
    check_figures(figures)?;
    let cfg = study_config(request)?;
    to_js(&study::coupled::coupled_study(&cfg, &methods_of(methods)?, figures).map_err(js_err)?)
}

/// Work-precision series of `methods` in the request's scheme: `{reference, series}`.
#[wasm_bindgen]
pub fn work_precision(request: JsValue, methods: JsValue) -> Result<JsValue, JsError> {
    let cfg = study_config(request)?;
    let (reference, series) = tables::work_precision(&cfg, &methods_of(methods)?, cfg.scheme).map_err(js_err)?;
    #[derive(Serialize)]
    struct Out<'a> {
        reference: &'a study::Reference,
        series: &'a [tables::WorkPrecision],
    }
    to_js(&Out { reference: &reference, series: &series })
}

/// Follow the modes of a one-parameter sweep continuously (`study::sweep::track`): `points`
/// are `{index, values: [x], exponents, margin, error}` sorted along the axis.
#[wasm_bindgen]
pub fn track_modes(points: JsValue) -> Result<JsValue, JsError> {
    let points: Vec<sweep::Point> =
        serde_wasm_bindgen::from_value(points).map_err(|e| JsError::new(&format!("points: {e}")))?;
    to_js(&sweep::track(&points))
}

/// The paper's printed Tables 2 to 5 (`study::paper`), for showing beside ours.
#[wasm_bindgen]
pub fn paper_data() -> Result<JsValue, JsError> {
    use crate::analysis::study::paper;
    #[derive(Serialize)]
    struct Out {
        table2: &'static [paper::Table2Row],
        table3: &'static [paper::TimeRow],
        table4: &'static [(usize, f64, f64, f64, f64)],
        table5: &'static [paper::TimeRow],
    }
    to_js(&Out { table2: paper::TABLE2, table3: paper::TABLE3, table4: paper::TABLE4, table5: paper::TABLE5 })
}

// ---- the time response (`crate::analysis::response`) -----------------------------------------------

/// The response of the request's rotor to the disturbance `init` (`mode:K`, `flap:B`,
/// `lag:B`, `vec:x1,…,xN`) over `revs` revolutions: the
/// [`ResponseReport`](crate::analysis::response::ResponseReport) as `floquet-lab response --json`
/// prints it, its `states` (samples × N, row-major) and `revolutions` as `Float64Array`s.
#[wasm_bindgen]
pub fn compute_response(request: JsValue, revs: u32, init: String) -> Result<JsValue, JsError> {
    let req = request_of(request)?;
    response_js(crate::analysis::response::run_response_request(&req, revs as usize, &init).map_err(js_err)?)
}

/// A response as an object, its samples as Float64Arrays.
fn response_js(mut r: crate::analysis::response::ResponseReport) -> Result<JsValue, JsError> {
    let states = std::mem::take(&mut r.states);
    let revolutions = std::mem::take(&mut r.revolutions);
    let object = to_js(&r)?;
    for (key, values) in [("states", states), ("revolutions", revolutions)] {
        js_sys::Reflect::set(&object, &JsValue::from_str(key), &js_sys::Float64Array::from(&values[..]))
            .map_err(|_| JsError::new("cannot set the response's arrays"))?;
    }
    Ok(object)
}

/// The least damped mode of each point of a stability-map chunk (`study::map::margins`):
/// `values` holds `names.len()` numbers a point, each trim solved to what `trim_figures`
/// need (None: the tightest). Returns `{damping: Float64Array, damping_error: Float64Array
/// (its error estimate, NaN without one: the sign is decided where |damping| exceeds it),
/// tolerance: Float64Array (the
/// target each trim was solved to), dof, error}`, a point that failed with NaN damping and
/// tolerance, an empty dof and its message.
#[wasm_bindgen]
pub fn map_margins(request: JsValue, names: Vec<String>, values: Vec<f64>, trim_figures: Option<u32>) -> Result<JsValue, JsError> {
    let req = request_of(request)?;
    let points = crate::analysis::study::map::margins_to(&req, &names, &values, trim_figures).map_err(js_err)?;
    let damping: Vec<f64> = points.iter().map(|p| p.as_ref().map_or(f64::NAN, |m| m.damping)).collect();
    let tolerance: Vec<f64> = points.iter().map(|p| p.as_ref().map_or(f64::NAN, |m| m.tolerance)).collect();
    let damping_error: Vec<f64> = points.iter().map(|p| p.as_ref().ok().and_then(|m| m.error).unwrap_or(f64::NAN)).collect();
    let dof = js_sys::Array::new();
    let error = js_sys::Array::new();
    for p in &points {
        dof.push(&JsValue::from_str(p.as_ref().map_or("", |m| m.dof)));
        error.push(&p.as_ref().err().map_or(JsValue::NULL, |e| JsValue::from_str(e)));
    }
    let out = js_sys::Object::new();
    for (k, v) in [
        ("damping", js_sys::Float64Array::from(&damping[..]).into()),
        ("damping_error", js_sys::Float64Array::from(&damping_error[..]).into()),
        ("tolerance", js_sys::Float64Array::from(&tolerance[..]).into()),
        ("dof", dof.into()),
        ("error", error.into()),
    ] {
        js_sys::Reflect::set(&out, &JsValue::from_str(k), &v).map_err(|_| JsError::new("cannot set the map's margins"))?;
    }
    Ok(out.into())
}

/// The report of [`compute_ftm`] and the response of [`compute_response`] from one trim and
/// one FTM: `{report, response}`, or `{report, response_error}` when only the response
/// fails (its start or k); an error of the FTM is thrown.
#[wasm_bindgen]
pub fn compute_ftm_response(request: JsValue, revs: u32, init: String) -> Result<JsValue, JsError> {
    let req = request_of(request)?;
    let (report, response) = crate::analysis::response::run_report_and_response_request(&req, revs as usize, &init).map_err(js_err)?;
    let out = js_sys::Object::new();
    let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&out, &JsValue::from_str(k), v).map(|_| ()).map_err(|_| JsError::new("cannot set the result"));
    set("report", &report_js(report)?)?;
    match response {
        Ok(r) => set("response", &response_js(r)?)?,
        Err(e) => set("response_error", &JsValue::from_str(&e.to_string()))?,
    }
    Ok(out.into())
}
