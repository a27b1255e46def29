//! The benchmarks' bindings (www/bench.html, driven by `./build.sh bench`): the same code as
//! `floquet-lab bench`, in the module the bench page builds with the `bench` feature; the
//! page's own module has none of them.

use wasm_bindgen::prelude::*;

use super::convert::{js_err, to_js};
use crate::api::ApiError;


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

thread_local! {
    static COUPLED_ROTORS: std::cell::RefCell<Option<crate::bench::CoupledRotors>> = const { std::cell::RefCell::new(None) };
}

fn with_coupled_rotors<T>(f: impl FnOnce(&mut crate::bench::CoupledRotors) -> Result<T, ApiError>) -> Result<T, JsError> {
    COUPLED_ROTORS.with(|cell| {
        let mut slot = cell.borrow_mut();
        if slot.is_none() {
            *slot = Some(crate::bench::CoupledRotors::new().map_err(js_err)?);
        }
        f(slot.as_mut().expect("just set")).map_err(js_err)
    })
}

/// Time one case of the coupled rows (`{rotor, method, scheme, setting, figures, at_bound}`)
/// with evaluation `eval` ("sparse"/"full").
#[wasm_bindgen]
pub fn bench_coupled_case(case: JsValue, eval: &str) -> Result<JsValue, JsError> {
    let case: crate::bench::CoupledCase = from_js(case, "case")?;
    to_js(&with_coupled_rotors(|r| crate::bench::time_coupled_case(r, &case, eval))?)
}

/// Time one A(ψ) evaluation of a rotor of the coupled rows ("coupled-4" or "uncoupled-5").
#[wasm_bindgen]
pub fn bench_coupled_a_eval(rotor: &str) -> Result<JsValue, JsError> {
    to_js(&with_coupled_rotors(|r| crate::bench::time_coupled_a_eval(r, rotor))?)
}

/// The time of one trimmed sweep point (moment-propulsive, 3 figures) and its parts.
#[wasm_bindgen]
pub fn bench_trimmed_point(spec: JsValue) -> Result<JsValue, JsError> {
    let spec: crate::bench::SweepSpec = from_js(spec, "sweep spec")?;
    to_js(&crate::bench::trimmed_point(&spec).map_err(|e| JsError::new(&e.to_string()))?)
}

/// Newton shooting against harmonic balance at the trimmed sweep point: the orbit alone and
/// the whole point, cold and warm.
#[wasm_bindgen]
pub fn bench_solver_comparison(spec: JsValue) -> Result<JsValue, JsError> {
    let spec: crate::bench::SweepSpec = from_js(spec, "sweep spec")?;
    to_js(&crate::bench::solver_comparison(&spec).map_err(|e| JsError::new(&e.to_string()))?)
}


/// Time one calibrated case of the rotor on a moving hub (`bench::hub::HubCase`).
#[wasm_bindgen]
pub fn bench_hub_case(case: JsValue) -> Result<JsValue, JsError> {
    let case: crate::bench::hub::HubCase = from_js(case, "hub case")?;
    to_js(&crate::bench::hub::time_hub_case(&case).map_err(js_err)?)
}

/// Time the Coleman diagram's `points` rotor speeds at `case`'s method and setting.
#[wasm_bindgen]
pub fn bench_coleman(case: JsValue, points: usize) -> Result<JsValue, JsError> {
    let case: crate::bench::hub::HubCase = from_js(case, "hub case")?;
    to_js(&crate::bench::hub::time_coleman(&case, points).map_err(js_err)?)
}
