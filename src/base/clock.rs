//! One clock for native and wasm builds. `std::time::Instant` panics on
//! wasm32-unknown-unknown, so the browser build reads `performance.now()` from whatever
//! global scope it runs in (window or worker).

use std::cell::Cell;

thread_local! {
    /// A simulated clock for this thread: (current reading, advance per reading).
    static SIMULATED: Cell<Option<(f64, f64)>> = const { Cell::new(None) };
}

/// Replace this thread's clock by a simulated one that starts at 0 and advances by `tick`
/// seconds at every reading, until the guard is dropped. Budgets and deadlines can then be
/// tested by counting clock readings instead of measuring time.
pub fn simulate(tick: f64) -> SimulatedClock {
    SIMULATED.with(|c| c.set(Some((0.0, tick))));
    SimulatedClock(())
}

/// Restores the real clock when dropped (see [`simulate`]).
pub struct SimulatedClock(());

impl Drop for SimulatedClock {
    fn drop(&mut self) {
        SIMULATED.with(|c| c.set(None));
    }
}

/// Seconds since an arbitrary fixed origin (monotonic).
pub fn now_seconds() -> f64 {
    if let Some((t, tick)) = SIMULATED.with(|c| c.get()) {
        SIMULATED.with(|c| c.set(Some((t + tick, tick))));
        return t;
    }
    real_now()
}

#[cfg(not(target_arch = "wasm32"))]
fn real_now() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static ORIGIN: OnceLock<Instant> = OnceLock::new();
    ORIGIN.get_or_init(Instant::now).elapsed().as_secs_f64()
}

#[cfg(target_arch = "wasm32")]
fn real_now() -> f64 {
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
