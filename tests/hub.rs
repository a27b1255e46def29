//! The rotor on a moving hub (docs/ground_resonance.md) against the eleven reference cases of
//! tests/data/ground_resonance_cases.json (an independent implementation, DOP853 at 1e-12,
//! each case confirmed by a second method there),.

use floquet_lab::floquet::estimate::distance;
use floquet_lab::floquet::spectrum::C64;
use floquet_lab::floquet::{self, Scheme};
use floquet_lab::integrators::{LinearOde, Method, Passage};
use floquet_lab::model::hub::{
    coleman_quartic, constant_route, constant_system, deutsch, ConstantRoute, Dimensional, HubParams, HubRotor,
};
use serde_json::Value;

mod common;
use common::{complex_list, dense_at, exponents, max_distance, opts};
use std::f64::consts::TAU;

fn cases() -> Vec<Value> {
    let v: Value = serde_json::from_str(include_str!("data/ground_resonance_cases.json")).unwrap();
    v["cases"].as_array().unwrap().clone()
}

fn boundaries() -> Value {
    let v: Value = serde_json::from_str(include_str!("data/ground_resonance_cases.json")).unwrap();
    v["boundaries"].clone()
}

fn params(case: &Value) -> HubParams {
    serde_json::from_value(case["params"].clone()).unwrap()
}

#[test]
fn every_case_single_pass_matches_the_reference() {
    for case in cases() {
        let p = params(&case);
        let mut rotor = HubRotor::new(&p).unwrap();
        assert_eq!(rotor.dim(), case["N"].as_u64().unwrap() as usize);
        let ours = exponents(&mut rotor, Scheme::SinglePass);
        let d = max_distance(&ours, &complex_list(&case["exponents"]));
        // Liouville: Σ Re η = the mean of tr A over a revolution.
        let cell = std::cell::RefCell::new(rotor.clone());
        let (integral, _) = floquet::trace_integral(|psi| {
            let a = dense_at(&mut cell.borrow_mut(), psi);
            (0..a.len().isqrt()).map(|i| a[i * a.len().isqrt() + i]).sum()
        });
        let liouville = ours.iter().map(|e| e.re).sum::<f64>() - integral / TAU;
        println!("{:34} max |Δη| = {d:.2e}, Liouville {liouville:.1e}", case["name"].as_str().unwrap());
        assert!(d <= 1e-10, "{}: {d:e}", case["name"]);
        assert!(liouville.abs() <= 1e-10, "{}: {liouville:e}", case["name"]);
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

fn c64(c: nalgebra::Complex<f64>) -> C64 {
    C64 { re: c.re, im: c.im }
}

/// The route each reference case's own `checks` confirmed it by, or None (periodic).
fn expected_route(case: &Value) -> Option<ConstantRoute> {
    let checks = &case["checks"];
    if checks.get("mbc_constant").is_some() {
        Some(ConstantRoute::Multiblade)
    } else if checks.get("rotating_hub_constant").is_some() {
        Some(ConstantRoute::RotatingHub)
    } else {
        None
    }
}

#[test]
fn the_constant_route_gives_the_exponents_where_it_applies() {
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let p = params(&case);
        let route = constant_route(&p);
        assert_eq!(route, expected_route(&case), "{name}");
        let mut rotor = HubRotor::new(&p).unwrap();
        let ftm = exponents(&mut rotor, Scheme::SinglePass);
        let mut routes = vec![];
        routes.extend(route);
        if p.isotropic() && route != Some(ConstantRoute::RotatingHub) {
            routes.push(ConstantRoute::RotatingHub);
        }
        for r in routes {
            let sys = constant_system(&rotor, r).unwrap();
            let eig: Vec<C64> = sys.eigenvalues.iter().map(|&c| c64(c)).collect();
            let d = max_distance(&eig, &ftm);
            let scale = sys.matrix.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            println!("{name:34} {r:?}: variation {:.1e} (of {scale:.3}), eigenvalues vs FTM {d:.2e}", sys.variation);
            assert!(sys.variation <= 1e-13 * scale, "{name} {r:?}: {:e}", sys.variation);
            assert!(d <= 1e-10, "{name} {r:?}: {d:e}");
            let d_ref = max_distance(&eig, &complex_list(&case["exponents"]));
            println!("{:34} eigenvalues vs the reference's exponents {d_ref:.2e}", "");
            assert!(d_ref <= 1e-11, "{name} {r:?}: {d_ref:e}");
            // The multiblade eigenvalues themselves (fixed-frame frequencies, not modulo i).
            if r == ConstantRoute::Multiblade {
                let want = complex_list(&case["mbc_eigenvalues"]);
                let exact = |a: &C64, b: &C64| (a.re - b.re).hypot(a.im - b.im);
                let worst = want.iter().map(|w| eig.iter().map(|e| exact(e, w)).fold(f64::INFINITY, f64::min)).fold(0.0, f64::max);
                println!("{:34} multiblade eigenvalues vs the reference's {worst:.2e}", "");
                assert!(worst <= 1e-11, "{name}: multiblade eigenvalues off by {worst:e}");
            }
        }
        if route.is_none() {
            assert!(constant_system(&rotor, ConstantRoute::Multiblade).is_err() && constant_system(&rotor, ConstantRoute::RotatingHub).is_err());
        }
    }
}

/// Two blades on an anisotropic support stay periodic in every frame here (§8.3): no route
/// applies and both are refused, while the same rotor on an isotropic support is constant in
/// rotating hub axes.
#[test]
fn two_blades_on_an_anisotropic_support_are_periodic() {
    let mut p = params(&case("two_blade_iso"));
    p.ky *= 1.4;
    assert_eq!(constant_route(&p), None);
    let mut iso = p.clone();
    iso.ky = p.kx;
    let rotor = HubRotor::new(&iso).unwrap();
    assert!(constant_system(&rotor, ConstantRoute::RotatingHub).unwrap().variation < 1e-12);
    let aniso = HubRotor::new(&p).unwrap();
    let e = constant_system(&aniso, ConstantRoute::Multiblade).unwrap_err().to_string();
    assert!(e.contains("n ≥ 3"), "{e}");
    let e = constant_system(&aniso, ConstantRoute::RotatingHub).unwrap_err().to_string();
    assert!(e.contains("isotropic support"), "{e}");
}

#[test]
fn coleman_quartic_roots_are_exponents_and_the_deutsch_estimate_is_the_reference() {
    let mut seen = 0;
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let p = params(&case);
        let Some(roots) = coleman_quartic(&p) else {
            assert!(case.get("coleman_approx").is_none(), "{name}");
            continue;
        };
        seen += 1;
        let ftm = exponents(&mut HubRotor::new(&p).unwrap(), Scheme::SinglePass);
        for s in roots.iter().flat_map(|&s| [s, s.conj()]) {
            let d = ftm.iter().map(|&e| distance(c64(s), e)).fold(f64::INFINITY, f64::min);
            assert!(d <= 1e-10, "{name}: root {s} is {d:e} from the FTM's exponents");
        }
        let ours = serde_json::to_value(deutsch(&p).unwrap()).unwrap();
        let want = &case["coleman_approx"];
        let pairs = [("nu", "nu"), ("omega_body", "omega_body"), ("omega_regressing_lag", "omega_reg_lag"), ("detuning", "detuning"),
            ("a", "a"), ("b", "b"), ("kappa2", "kappa2"), ("deutsch_margin", "deutsch_margin")];
        for (o, w) in pairs {
            let (x, y) = (ours[o].as_f64().unwrap(), want[w].as_f64().unwrap());
            assert!((x - y).abs() <= 1e-13 * y.abs().max(1e-3), "{name} {o}: {x} vs {y}");
        }
        assert_eq!(ours["approx_stable"], want["approx_stable"], "{name}");
    }
    assert_eq!(seen, 3);
    // Neither a flap dof, nor dissimilar blades, nor an anisotropic support.
    for name in ["flap_lag_hover_aero3_aniso", "iso3_one_damper_out", "aniso4_identical", "two_blade_iso"] {
        assert!(coleman_quartic(&params(&case(name))).is_none() && deutsch(&params(&case(name))).is_none(), "{name}");
    }
}

/// At exact tuning a b = κ² is the exact threshold (docs/ground_resonance.md §5): the body
/// damping it asks for puts the FTM's least-damped exponent on the axis. Undamped, the edges
/// of Coleman's region are where the quartic's roots leave the axis.
#[test]
fn the_stability_boundaries_are_where_the_reference_puts_them() {
    let b = boundaries();
    let t = &b["tuned_required_body_damping"];
    let mut p = params(&case("coleman4_iso_tuned_deutsch_ok"));
    p.c_lag = vec![t["c_lag"].as_f64().unwrap()];
    let cx = deutsch(&p).unwrap().required_cx;
    println!("required cx {cx:.14}");
    assert!((cx - t["cx_two_mode_deutsch"].as_f64().unwrap()).abs() <= 1e-10, "{cx}");
    assert!((cx - t["cx_exact"].as_f64().unwrap()).abs() <= 1e-8, "{cx}");
    p.cx = cx;
    p.cy = cx;
    let top = exponents(&mut HubRotor::new(&p).unwrap(), Scheme::SinglePass).iter().map(|e| e.re).fold(f64::MIN, f64::max);
    assert!(top.abs() <= 1e-10, "max Re η = {top:e} at the threshold");
    let max_re = |wb: f64| {
        let mut q = params(&case("coleman4_iso_tuned_light_damping"));
        (q.c_lag, q.cx, q.cy) = (vec![0.0], 0.0, 0.0);
        q.kx = wb * wb * (q.mx + q.n as f64 * q.m_star);
        q.ky = q.kx;
        coleman_quartic(&q).unwrap().iter().map(|s| s.re).fold(f64::MIN, f64::max)
    };
    let u = &b["undamped_region_body_frequency"];
    for (edge, inside) in [(u["exact_lower"].as_f64().unwrap(), 1.0), (u["exact_upper"].as_f64().unwrap(), -1.0)] {
        assert!(max_re(edge * (1.0 - inside * 1e-6)) < 1e-9, "just outside {edge}");
        assert!(max_re(edge * (1.0 + inside * 1e-6)) > 1e-5, "just inside {edge}");
    }
}

/// Without aerodynamics the rotor hovers at β0 = 0, where flap neither moves the hub nor the
/// lag: the flap-lag rotor's exponents are the lag-only rotor's and n undamped flap pairs at
/// ±i√(p² + e S*) (modulo i).
#[test]
fn flap_without_aerodynamics_is_its_own_frequency_beside_the_lag_only_rotor() {
    let lag_only = params(&case("hammond4_one_damper_out_Omega20"));
    let with_flap = HubParams { flap: true, p: 1.1, ..lag_only.clone() };
    let mut want = exponents(&mut HubRotor::new(&lag_only).unwrap(), Scheme::SinglePass);
    let nu_beta = (with_flap.p * with_flap.p + with_flap.e * with_flap.s_star).sqrt();
    for _ in 0..with_flap.n {
        want.push(C64 { re: 0.0, im: nu_beta });
        want.push(C64 { re: 0.0, im: -nu_beta });
    }
    let ours = exponents(&mut HubRotor::new(&with_flap).unwrap(), Scheme::SinglePass);
    let d = max_distance(&ours, &want);
    assert!(d <= 1e-10, "{d:e}");
}
