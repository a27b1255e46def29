//! The rotor on a moving hub (docs/ground_resonance.md) against the eleven reference cases of
//! tests/data/ground_resonance_cases.json (an independent implementation, DOP853 at 1e-12,
//! each case confirmed by a second method there),.

use floquet_lab::floquet::estimate::differences;
use floquet_lab::floquet::spectrum::{exponent, multipliers, C64};
use floquet_lab::floquet::{self, Scheme};
use floquet_lab::integrators::{LinearOde, Method, Options, Passage};
use floquet_lab::model::hub::{Dimensional, HubParams, HubRotor};
use serde_json::Value;
use std::f64::consts::TAU;

fn cases() -> Vec<Value> {
    let v: Value = serde_json::from_str(include_str!("data/ground_resonance_cases.json")).unwrap();
    v["cases"].as_array().unwrap().clone()
}

fn params(case: &Value) -> HubParams {
    serde_json::from_value(case["params"].clone()).unwrap()
}

fn complex_list(v: &Value) -> Vec<C64> {
    v.as_array().unwrap().iter().map(|p| C64 { re: p[0].as_f64().unwrap(), im: p[1].as_f64().unwrap() }).collect()
}

fn opts() -> Options {
    Options { rtol: 1e-11, atol: 1e-11, ..Options::default() }
}

/// The exponents of the FTM by DOP853 in `scheme`.
fn exponents(rotor: &mut HubRotor, scheme: Scheme) -> Vec<C64> {
    let f = floquet::ftm(rotor, Method::Dop853, scheme, &opts()).unwrap();
    multipliers(&f.phi, f.n).unwrap().into_iter().map(|l| exponent(l).unwrap()).collect()
}

/// The largest distance (Im modulo 1) between two lists matched one to one.
fn max_distance(a: &[C64], b: &[C64]) -> f64 {
    assert_eq!(a.len(), b.len());
    differences(a, b).into_iter().fold(0.0, f64::max)
}

fn dense_at(rotor: &mut HubRotor, psi: f64) -> Vec<f64> {
    let n = rotor.dim();
    let mut a = vec![0.0; n * n];
    rotor.eval_a(psi);
    rotor.dense_a(&mut a);
    a
}

#[test]
fn every_case_single_pass_matches_the_reference() {
    for case in cases() {
        let p = params(&case);
        let mut rotor = HubRotor::new(&p).unwrap();
        assert_eq!(rotor.dim(), case["N"].as_u64().unwrap() as usize);
        let ours = exponents(&mut rotor, Scheme::SinglePass);
        let d = max_distance(&ours, &complex_list(&case["exponents"]));
        println!("{:34} max |Δη| = {d:.2e}", case["name"].as_str().unwrap());
        assert!(d <= 1e-10, "{}: {d:e}", case["name"]);
    }
}

/// S A Sᵀ for the shift (S x)_k = x_{k+1} of the blade blocks, the hub's states fixed.
fn shifted(a: &[f64], n: usize, p: Passage) -> Vec<f64> {
    let map = |i: usize| if i < p.blades * p.block { ((i / p.block + 1) % p.blades) * p.block + i % p.block } else { i };
    let mut out = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = a[map(i) * n + map(j)];
        }
    }
    out
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn case(name: &str) -> Value {
    cases().into_iter().find(|c| c["name"] == name).unwrap()
}

#[test]
fn a_blade_passage_renumbers_identical_blades_only() {
    for name in ["hammond4_all_dampers_Omega20", "flap_lag_hover_aero3_aniso", "two_blade_iso", "aniso3_identical"] {
        let mut rotor = HubRotor::new(&params(&case(name))).unwrap();
        let (n, p) = (rotor.dim(), rotor.passage().unwrap());
        assert_eq!(p, Passage { blades: rotor.params().n, block: rotor.params().block(), fixed: 4 });
        for psi in [0.0, 0.7, 2.2] {
            let a = dense_at(&mut rotor, psi);
            let later = dense_at(&mut rotor, psi + TAU / p.blades as f64);
            let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let d = max_abs_diff(&later, &shifted(&a, n, p));
            assert!(d <= 1e-13 * scale, "{name} at ψ = {psi}: {d:e} of {scale}");
            // and A does change over the passage (the check is not about a constant matrix)
            assert!(max_abs_diff(&later, &a) > 1e-3 * scale, "{name}");
        }
    }
    // One damper out: no passage, and the blade that differs is named.
    let p = params(&case("hammond4_one_damper_out_Omega20"));
    let mut rotor = HubRotor::new(&p).unwrap();
    assert!(rotor.passage().is_none());
    let msg = p.blade_mismatch().unwrap().to_string();
    assert!(msg.contains("blade 3's c_lag 0 differs from blade 0's 0.187494"), "{msg}");
    let a = dense_at(&mut rotor, 0.4);
    let later = dense_at(&mut rotor, 0.4 + TAU / 4.0);
    let pass = Passage { blades: 4, block: 2, fixed: 4 };
    assert!(max_abs_diff(&later, &shifted(&a, rotor.dim(), pass)) > 1e-2);
    let e = floquet::ftm(&mut rotor, Method::Dop853, Scheme::Cyclic, &opts()).unwrap_err().to_string();
    assert!(e.contains("isotropic"), "{e}");
}

#[test]
fn apply_is_the_dense_matrix() {
    for name in ["flap_lag_hover_aero3_aniso", "hammond4_one_damper_out_Omega20", "two_blade_iso"] {
        let mut rotor = HubRotor::new(&params(&case(name))).unwrap();
        let n = rotor.dim();
        let m = 3;
        let x: Vec<f64> = (0..n * m).map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0).collect();
        let a = dense_at(&mut rotor, 1.3);
        let mut y = vec![f64::NAN; n * m];
        rotor.apply(&x, &mut y, m);
        for i in 0..n {
            for c in 0..m {
                let want: f64 = (0..n).map(|l| a[i * n + l] * x[l * m + c]).sum();
                assert!((y[i * m + c] - want).abs() <= 1e-12 * (1.0 + want.abs()), "{name} row {i}: {} vs {want}", y[i * m + c]);
            }
        }
    }
}

#[test]
fn the_cyclic_scheme_agrees_with_the_full_revolution() {
    let mut periodic = params(&case("two_blade_iso"));
    periodic.ky *= 1.4;
    periodic.cy = 0.5;
    let mut list: Vec<(String, HubParams)> =
        cases().iter().map(|c| (c["name"].as_str().unwrap().to_string(), params(c))).filter(|(_, p)| p.identical_blades()).collect();
    list.push(("two blades, anisotropic (periodic)".into(), periodic));
    assert_eq!(list.len(), 10);
    for (name, p) in list {
        let mut rotor = HubRotor::new(&p).unwrap();
        let full = exponents(&mut rotor, Scheme::SinglePass);
        let cyc = exponents(&mut rotor, Scheme::Cyclic);
        let d = max_distance(&cyc, &full);
        println!("{name:34} cyclic vs single pass {d:.2e}");
        assert!(d <= 1e-10, "{name}: {d:e}");
    }
}

#[test]
fn the_aerodynamic_case_hovers_at_the_reference_equilibrium() {
    let c = case("flap_lag_hover_aero3_aniso");
    let rotor = HubRotor::new(&params(&c)).unwrap();
    let want = &c["equilibrium_beta0_zeta0"];
    let (b, z) = (rotor.local().beta0, rotor.local().zeta0);
    assert!((b - want[0].as_f64().unwrap()).abs() <= 1e-14, "β0 = {b}");
    assert!((z - want[1].as_f64().unwrap()).abs() <= 1e-14, "ζ0 = {z}");
}

/// The mass matrix is symmetric (docs/ground_resonance.md §3): the blade rows' coefficient on
/// the hub's acceleration is the hub rows' coefficient on the blade's.
#[test]
fn the_local_mass_coupling_is_symmetric() {
    let rotor = HubRotor::new(&params(&case("flap_lag_hover_aero3_aniso"))).unwrap();
    let l = rotor.local();
    for i in 0..2 {
        for r in 0..2 {
            assert!((l.hub_acc[i][r] - l.h_acc[r][i]).abs() <= 1e-15, "{:?} {:?}", l.hub_acc, l.h_acc);
        }
    }
    // −S* sin β0 on (β, e_r) and −S* cos β0 on (ζ, e_t), nothing across.
    let s = rotor.params().s_star;
    assert!((l.hub_acc[0][0] + s * l.beta0.sin()).abs() <= 1e-15 && (l.hub_acc[1][1] + s * l.beta0.cos()).abs() <= 1e-15);
    assert!(l.hub_acc[0][1] == 0.0 && l.hub_acc[1][0] == 0.0);
}

#[test]
fn validation_names_the_field_and_its_range() {
    let base = HubParams::default();
    let bad: Vec<(HubParams, &str)> = vec![
        (HubParams { n: 9, ..base.clone() }, "n = 9 is out of range: allowed 2 ≤ n ≤ 8"),
        (HubParams { n: 1, ..base.clone() }, "allowed 2 ≤ n ≤ 8"),
        (HubParams { e: 0.2, ..base.clone() }, "e = 0.2 is out of range: allowed 0 ≤ e ≤ 0.15"),
        (HubParams { kx: f64::NAN, ..base.clone() }, "kx must be a finite number"),
        (HubParams { cy: -1.0, ..base.clone() }, "cy = -1 is out of range: allowed cy ≥ 0"),
        (HubParams { mx: 0.5, ..base.clone() }, "Mx = 0.5 is out of range: allowed 1 ≤ Mx ≤ 10000"),
        (HubParams { p: 1.5, ..base.clone() }, "allowed 1 ≤ p ≤ 1.3"),
        (HubParams { c_lag: vec![0.1; 3], ..base.clone() }, "c_lag has 3 values: give one (every blade) or n = 4"),
        (HubParams { c_lag: vec![0.1, 0.1, 2.0, 0.1], ..base.clone() }, "c_lag[2] = 2 is out of range: allowed 0 ≤ c_lag[2] ≤ 1"),
        (HubParams { c_lag: vec![f64::NAN], ..base.clone() }, "c_lag must be a finite number"),
        (HubParams { aero: true, ..base.clone() }, "aero = true needs flap = true"),
        (HubParams { aero: true, flap: true, e: 0.05, wz: 0.7, ..base.clone() }, "aero = true needs e = 0"),
        (HubParams { aero: true, flap: true, ..base.clone() }, "aero = true needs wz > 0"),
        (HubParams { aero: true, flap: true, wz: 0.7, gamma: 30.0, ..base.clone() }, "gamma = 30 is out of range: allowed 0 ≤ gamma ≤ 20"),
    ];
    for (p, want) in bad {
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains(want), "{e:?} should say {want:?}");
        assert_eq!(HubRotor::new(&p).unwrap_err().to_string(), e);
    }
    base.validate().unwrap();
    // The aerodynamic values are not read without aero.
    HubParams { gamma: 30.0, ..base }.validate().unwrap();
}

#[test]
fn hammond_in_si_units_converts_to_the_reference_parameters() {
    let mut one_out = Dimensional::hammond();
    one_out.lag_damping = vec![4067.5, 4067.5, 4067.5, 0.0];
    let runs = [
        ("hammond4_all_dampers_Omega20", Dimensional::hammond(), 20.0),
        ("hammond4_one_damper_out_Omega20", one_out, 20.0),
        ("hammond4_all_dampers_Omega26", Dimensional::hammond(), 26.0),
    ];
    for (name, d, omega) in runs {
        let ours = serde_json::to_value(HubParams::from_dimensional(&d, omega).unwrap()).unwrap();
        let want = &case(name)["params"];
        for (key, w) in want.as_object().unwrap() {
            let o = &ours[key.as_str()];
            let (ov, wv): (Vec<f64>, Vec<f64>) = match (o.as_array(), w.as_array()) {
                (Some(oa), Some(wa)) => {
                    // one value for all blades, or one per blade
                    let ov: Vec<f64> = oa.iter().map(|x| x.as_f64().unwrap()).collect();
                    let ov = if ov.len() == 1 { vec![ov[0]; wa.len()] } else { ov };
                    (ov, wa.iter().map(|x| x.as_f64().unwrap()).collect())
                }
                _ if w.is_boolean() => {
                    assert_eq!(o, w, "{name} {key}");
                    continue;
                }
                _ => (vec![o.as_f64().unwrap()], vec![w.as_f64().unwrap()]),
            };
            for (a, b) in ov.iter().zip(&wv) {
                assert!((a - b).abs() <= 1e-13 * b.abs().max(1.0), "{name} {key}: {a} vs {b}");
            }
        }
    }
    // A sweep in Ω moves the stiffnesses as 1/Ω² and the dampers as 1/Ω.
    let (a, b) = (HubParams::from_dimensional(&Dimensional::hammond(), 20.0).unwrap(), HubParams::from_dimensional(&Dimensional::hammond(), 40.0).unwrap());
    assert!((a.kx / b.kx - 4.0).abs() < 1e-13 && (a.c_lag[0] / b.c_lag[0] - 2.0).abs() < 1e-13 && a.mx == b.mx);
    let e = HubParams::from_dimensional(&Dimensional::hammond(), 0.0).unwrap_err().to_string();
    assert!(e.contains("omega"), "{e}");
}
