//! One clock for native and wasm builds. `std::time::Instant` panics on
//! wasm32-unknown-unknown, so the browser build reads `performance.now()` from whatever
//! global scope it runs in (window or worker).

/// Seconds since an arbitrary fixed origin (monotonic).
#[cfg(not(target_arch = "wasm32"))]
pub fn now_seconds() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static ORIGIN: OnceLock<Instant> = OnceLock::new();
    ORIGIN.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// Seconds since an arbitrary fixed origin (monotonic).
#[cfg(target_arch = "wasm32")]
pub fn now_seconds() -> f64 {
    use wasm_bindgen::JsCast;
    let perf = js_sys::Reflect::get(&js_sys::global(), &wasm_bindgen::JsValue::from_str("performance"))
        .ok()
        .and_then(|p| p.dyn_into::<web_sys::Performance>().ok());
    match perf {
        Some(p) => p.now() * 1e-3,
        None => js_sys::Date::now() * 1e-3,
    }
}

/// Wall time of `f`, in seconds, with its result.
pub fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t0 = now_seconds();
    let r = f();
    (r, now_seconds() - t0)
}
