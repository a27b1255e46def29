//! What the tests of the rotor on a moving hub share: reading a reference case's complex
//! lists, the FTM's exponents by DOP853 and their distance to a reference.

#![allow(dead_code)]

use floquet_lab::floquet::estimate::differences;
use floquet_lab::floquet::spectrum::{exponent, multipliers, C64};
use floquet_lab::floquet::{self, Scheme};
use floquet_lab::integrators::{LinearOde, Method, Options};
use floquet_lab::model::hub::HubRotor;
use serde_json::Value;

pub fn complex_list(v: &Value) -> Vec<C64> {
    v.as_array().unwrap().iter().map(|p| C64 { re: p[0].as_f64().unwrap(), im: p[1].as_f64().unwrap() }).collect()
}

pub fn opts() -> Options {
    Options { rtol: 1e-11, atol: 1e-11, ..Options::default() }
}

/// The exponents of the FTM by DOP853 in `scheme`.
pub fn exponents(rotor: &mut HubRotor, scheme: Scheme) -> Vec<C64> {
    let f = floquet::ftm(rotor, Method::Dop853, scheme, &opts()).unwrap();
    multipliers(&f.phi, f.n).unwrap().into_iter().map(|l| exponent(l).unwrap()).collect()
}

/// The largest distance (Im modulo 1) between two lists matched one to one.
pub fn max_distance(a: &[C64], b: &[C64]) -> f64 {
    assert_eq!(a.len(), b.len());
    differences(a, b).into_iter().fold(0.0, f64::max)
}

/// A(ψ), dense and row-major.
pub fn dense_at(rotor: &mut HubRotor, psi: f64) -> Vec<f64> {
    let n = rotor.dim();
    let mut a = vec![0.0; n * n];
    rotor.eval_a(psi);
    rotor.dense_a(&mut a);
    a
}
