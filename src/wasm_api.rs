//! The WebAssembly facade: the only module that knows JavaScript.
//!
//! TEMPORARY (until `api.rs` lands): `compute_ftm` integrates the Mathieu equation
//! x'' + (a + 2q cos 2t) x = 0 over one period so that the build, worker and page can be
//! developed end to end. It is replaced by a call to `api::run_request` at the merge.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::integrators::{self, LinearOde, Method, Options};

/// Serialise with plain objects for maps and numbers for u64, so the JavaScript value has
/// the shape of the CLI's `--json` output.
fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("cannot convert the result to JavaScript: {e}")))
}

/// The crate's version, e.g. "0.1.0".
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Every integration method with its facts (name, family, order, adaptive, source).
#[wasm_bindgen]
pub fn methods() -> Result<JsValue, JsError> {
    let infos: Vec<_> = Method::ALL.iter().map(|m| m.info()).collect();
    to_js(&infos)
}

#[derive(serde::Deserialize, Default)]
#[serde(default)]
struct TmpRequest {
    method: Option<String>,
    tol: Option<f64>,
    steps: Option<u64>,
}

struct Mathieu {
    a: f64,
    q: f64,
    t: f64,
    evals: u64,
}

impl LinearOde for Mathieu {
    fn dim(&self) -> usize {
        2
    }
    fn eval_a(&mut self, t: f64) {
        self.t = t;
        self.evals += 1;
    }
    fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
        let k = self.a + 2.0 * self.q * (2.0 * self.t).cos();
        for j in 0..m {
            y[j] = x[m + j];
            y[m + j] = -k * x[j];
        }
    }
    fn dense_a(&self, out: &mut [f64]) {
        let k = self.a + 2.0 * self.q * (2.0 * self.t).cos();
        out.copy_from_slice(&[0.0, 1.0, -k, 0.0]);
    }
    fn a_evaluations(&self) -> u64 {
        self.evals
    }
}

/// TEMPORARY: see the module docs.
#[wasm_bindgen]
pub fn compute_ftm(request: JsValue) -> Result<JsValue, JsError> {
    let req: TmpRequest = serde_wasm_bindgen::from_value(request)
        .map_err(|e| JsError::new(&format!("invalid request: {e}")))?;
    let method_name = req.method.as_deref().unwrap_or("dopri5");
    let method = Method::from_name(method_name).ok_or_else(|| {
        JsError::new(&format!("method = {method_name:?} is unknown: one of {}", Method::names()))
    })?;
    let tol = req.tol.unwrap_or(1e-8);
    if !(tol > 0.0 && tol < 1.0) {
        return Err(JsError::new(&format!("tol = {tol} is out of range: 0 < tol < 1")));
    }
    let opts = Options { rtol: tol, atol: tol, fixed_steps: req.steps, ..Options::default() };
    let mut sys = Mathieu { a: 1.0, q: 0.2, t: 0.0, evals: 0 };
    let mut x = vec![1.0, 0.0, 0.0, 1.0];
    let period = std::f64::consts::PI;
    let t0 = crate::clock::now_seconds();
    let stats = integrators::integrate_linear(method, &mut sys, 0.0, period, &mut x, 2, &opts)
        .map_err(|e| JsError::new(&e.to_string()))?;
    let seconds = crate::clock::now_seconds() - t0;
    let (tr, det) = (x[0] + x[3], x[0] * x[3] - x[1] * x[2]);
    let disc = tr * tr / 4.0 - det;
    let mult: Vec<(f64, f64)> = if disc >= 0.0 {
        vec![(tr / 2.0 + disc.sqrt(), 0.0), (tr / 2.0 - disc.sqrt(), 0.0)]
    } else {
        vec![(tr / 2.0, (-disc).sqrt()), (tr / 2.0, -(-disc).sqrt())]
    };
    #[derive(Serialize)]
    struct C {
        re: f64,
        im: f64,
    }
    let exponents: Vec<C> = mult
        .iter()
        .map(|&(re, im)| C { re: (re * re + im * im).sqrt().ln() / period, im: im.atan2(re) / period })
        .collect();
    let multipliers: Vec<C> = mult.iter().map(|&(re, im)| C { re, im }).collect();
    #[derive(Serialize)]
    struct Report {
        exponents: Vec<C>,
        multipliers: Vec<C>,
        ftm: Vec<f64>,
        n: usize,
        stats: serde_json::Value,
        liouville_error: f64,
        repeat_error: Option<f64>,
    }
    let report = Report {
        exponents,
        multipliers,
        ftm: x,
        n: 2,
        stats: serde_json::json!({
            "steps": stats.steps, "rejected": stats.rejected,
            "a_evaluations": sys.evals, "rhs_evaluations": stats.rhs_evaluations,
            "seconds": seconds,
        }),
        liouville_error: (det - 1.0).abs(),
        repeat_error: None,
    };
    to_js(&report)
}
