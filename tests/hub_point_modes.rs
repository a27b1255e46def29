//! The modes of a sweep point (`api::hub::modes::point_modes`, what the Coleman diagram's
//! points carry): found from the FTM's eigenvectors at ψ = 0 without integrating again, they
//! must be the sampled modes' (`hub_modes`) wherever multiblade coordinates make A constant;
//! the sweep's points (`margins_with_modes`) name the coupled pair inside Coleman's band and
//! put the regressing lag at the quartic's root outside it. And the sampled modes' motion,
//! which the page animates, moves the hub with the blades.

use floquet_lab::api::hub::modes::{hub_modes, point_modes, HubMode};
use floquet_lab::api::hub::{margins_with_modes, HubRequest, PointMode};
use floquet_lab::floquet::{self, Scheme};
use floquet_lab::integrators::{Method, Options};
use floquet_lab::model::hub::{coleman_quartic, constant_route, ConstantRoute, Dimensional, HubParams, HubRotor};
use serde_json::Value;

fn cases() -> Vec<(String, HubParams)> {
    let v: Value = serde_json::from_str(include_str!("data/ground_resonance_cases.json")).unwrap();
    v["cases"].as_array().unwrap().iter().map(|c| (c["name"].as_str().unwrap().to_string(), serde_json::from_value(c["params"].clone()).unwrap())).collect()
}

/// Both sets of modes of one FTM (DOP853 single pass at 1e-12).
fn both(p: &HubParams) -> (Vec<HubMode>, Vec<HubMode>) {
    let mut rotor = HubRotor::new(p).unwrap();
    let opts = Options { rtol: 1e-12, atol: 1e-12, ..Options::default() };
    let f = floquet::ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &opts).unwrap();
    let (e, m) = floquet_lab::api::spectrum(&f.phi, f.n).unwrap();
    let t = std::time::Instant::now();
    let lean = point_modes(&mut rotor, &f.phi, &e, &m).unwrap();
    println!("  point_modes: {:.0} µs (N = {})", t.elapsed().as_secs_f64() * 1e6, f.n);
    (hub_modes(&mut rotor, &f.phi, &e, &m, None).unwrap(), lean)
}

/// Where multiblade coordinates make A constant every coordinate is one harmonic, so the
/// modes from ψ = 0 are the sampled ones: the same names, shares and fixed-frame
/// frequencies, on nine reference cases and rotors of 5, 6 and 8 blades.
#[test]
fn point_modes_are_the_sampled_modes_where_multiblade_coordinates_are_constant() {
    let base = HubParams::default();
    let mut list = cases();
    list.push(("6 lag blades".into(), HubParams { n: 6, e: 0.05, c_lag: vec![0.1], ..base.clone() }));
    list.push(("5 flap-lag blades, aerodynamics".into(), HubParams { n: 5, flap: true, aero: true, wz: 0.7, p: 1.1, ..base.clone() }));
    list.push(("8 flap-lag blades, anisotropic".into(), HubParams { n: 8, flap: true, aero: true, wz: 0.7, p: 1.1, ky: 1.5, my: 20.0, ..base }));
    let mut seen = 0;
    for (name, p) in list.into_iter().filter(|(_, p)| constant_route(p) == Some(ConstantRoute::Multiblade)) {
        seen += 1;
        println!("{name}");
        let (full, lean) = both(&p);
        assert_eq!(full.len(), lean.len(), "{name}");
        let mut worst = 0.0f64;
        for (a, b) in full.iter().zip(&lean) {
            assert_eq!(a.name, b.name, "{name}");
            assert!(a.motion.is_some() && b.motion.is_none(), "{name}");
            assert!(a.rotating_frequency.is_finite() && b.rotating_frequency.is_nan(), "{name}");
            // Its own among the modes of the same name and damping (a cyclic order's two
            // whirls may come in either order).
            let twin = lean.iter().filter(|m| m.name == a.name && (m.damping - a.damping).abs() <= 1e-9).min_by(|x, y| {
                (x.fixed_frame_frequency - a.fixed_frame_frequency).abs().total_cmp(&(y.fixed_frame_frequency - a.fixed_frame_frequency).abs())
            }).unwrap();
            worst = worst.max((a.fixed_frame_frequency - twin.fixed_frame_frequency).abs());
            for (g, s) in &a.shares {
                let other = twin.shares.iter().find(|(k, _)| k == g).map_or(f64::NAN, |x| x.1);
                assert!((s - other).abs() <= 1e-7, "{name} {}: {g} {s} against {other}", a.name);
            }
        }
        println!("  largest frequency difference {worst:.1e}");
        assert!(worst <= 1e-9, "{name}: {worst:e}");
    }
    assert_eq!(seen, 11);
}

/// The periodic rotors (no constant frame or only the rotating hub's): the modes from ψ = 0
/// are an approximation; what holds is that each has a name, finite shares summing to one
/// and a fixed-frame frequency |Im η + h|.
#[test]
fn point_modes_of_periodic_rotors_are_named_and_consistent() {
    let mut d = Dimensional::hammond();
    d.lag_damping = vec![4067.5, 4067.5, 4067.5, 0.0];
    let mut list: Vec<(String, HubParams)> = cases().into_iter().filter(|(_, p)| constant_route(p) != Some(ConstantRoute::Multiblade)).collect();
    list.push(("hammond one damper out, 26 rad/s".into(), HubParams::from_dimensional(&d, 26.0).unwrap()));
    assert!(list.len() >= 3);
    for (name, p) in list {
        let (full, lean) = both(&p);
        println!("{name}");
        for (a, b) in full.iter().zip(&lean) {
            println!("  {:+.6} sampled {:.6} {:40} from ψ = 0 {:.6} {}", a.damping, a.fixed_frame_frequency, a.name, b.fixed_frame_frequency, b.name);
        }
        for m in &lean {
            let total: f64 = m.shares.iter().map(|s| s.1).sum();
            let off = |h: f64| (h - h.round()).abs();
            let whole = off(m.fixed_frame_frequency - m.exponent.im).min(off(m.fixed_frame_frequency + m.exponent.im));
            assert!(!m.name.is_empty() && (total - 1.0).abs() <= 1e-9 && whole <= 1e-9, "{name}: {m:?}");
        }
    }
}

fn coleman_request() -> HubRequest {
    HubRequest { preset: Some("coleman-4-light".into()), method: Some("dop853".into()), tol: Some(1e-10), ..HubRequest::default() }
}

/// Coleman's tuned light rotor swept in its body frequency ω_b (kx = ky = ω_b² (M + n m*)):
/// inside the band the least damped mode is the regressing lag and the body whirl together,
/// and the point's margin is that mode's damping; outside it the regressing lag stands at
/// the root of Coleman's quartic (the second route, exact for this rotor) within the point's
/// error estimate, near |1 − ν|, and is named alone.
#[test]
fn coleman_points_name_the_coupled_pair_inside_the_band() {
    let req = coleman_request();
    let p: HubParams = floquet_lab::api::hub::HubConfig::from_request(&req).unwrap().hub;
    let m = p.mx + p.n as f64 * p.m_star;
    let nu = (p.wz * p.wz + p.e * p.s_star).sqrt();
    let speeds = [1.0 - nu, 0.45, 1.1];
    let values: Vec<f64> = speeds.iter().flat_map(|w| [w * w * m, w * w * m]).collect();
    let out = margins_with_modes(&req, &["kx".into(), "ky".into()], &values).unwrap();
    let points: Vec<_> = out.iter().map(|r| r.as_ref().unwrap()).collect();
    let modes = |i: usize| -> &Vec<PointMode> { points[i].modes.as_ref().unwrap() };
    for (i, w) in speeds.iter().enumerate() {
        println!("ω_b = {w:.4}: margin {:+.6} ± {:.1e}", points[i].margin, points[i].error.unwrap());
        for m in modes(i) {
            println!("  {:+.6} {:.6} {}", m.damping, m.fixed_frame_frequency, m.name);
        }
    }
    // Inside: unstable, the least damped mode coupled and its margin the point's.
    let inside = &modes(0)[0];
    assert!(points[0].margin > points[0].error.unwrap(), "{:?}", points[0]);
    assert!(inside.name.contains("lag regressing") && inside.name.contains("body whirl"), "{}", inside.name);
    assert!((inside.damping - points[0].margin).abs() <= 1e-15, "{inside:?}");
    let partner = modes(0).iter().skip(1).filter(|m| m.name.contains("lag regressing") && m.name.contains("body whirl")).count();
    assert_eq!(partner, 1, "the coalesced pair's other member");
    // Outside: the regressing lag alone, at the quartic's root.
    for i in [1, 2] {
        let mut q = p.clone();
        (q.kx, q.ky) = (values[2 * i], values[2 * i + 1]);
        let roots = coleman_quartic(&q).unwrap();
        let reg: Vec<&PointMode> = modes(i).iter().filter(|m| m.name == "lag regressing").collect();
        assert_eq!(reg.len(), 1, "ω_b = {}", speeds[i]);
        let f = reg[0].fixed_frame_frequency;
        let root = roots.iter().map(|r| (r.im.abs() - f).abs().hypot(r.re - reg[0].damping)).fold(f64::INFINITY, f64::min);
        let err = points[i].error.unwrap();
        assert!(root <= err.max(1e-9), "ω_b = {}: {f} is {root:e} from the quartic's nearest root (error {err:e})", speeds[i]);
        assert!((f - (1.0 - nu)).abs() < 0.02, "ω_b = {}: {f} against 1 − ν = {}", speeds[i], 1.0 - nu);
        assert!(points[i].margin < -points[i].error.unwrap(), "{:?}", points[i]);
    }
}

/// The sampled modes' motion (the page's animation): on the tuned rotor the coupled mode moves
/// the hub as a circular whirl (|x| = |y|, a quarter period apart) with the blades, the lag
/// collective mode leaves it still, and every blade's lag moves alike in size.
#[test]
fn the_coupled_modes_motion_moves_the_hub_with_the_blades() {
    let p = cases().into_iter().find(|(n, _)| n == "coleman4_iso_tuned_light_damping").unwrap().1;
    let (full, _) = both(&p);
    let at = |m: &HubMode, j: usize, i: usize| {
        let v = &m.motion.as_ref().unwrap().values;
        let count = m.motion.as_ref().unwrap().blades + 2;
        nalgebra::Complex::new(v[2 * (j * count + i)], v[2 * (j * count + i) + 1])
    };
    let coupled = &full[0];
    let mo = coupled.motion.as_ref().unwrap();
    assert!(!mo.flap && mo.blades == 4 && mo.values.len() == 2 * mo.samples * 6);
    let biggest = (0..mo.samples).flat_map(|j| (0..6).map(move |i| (j, i))).map(|(j, i)| at(coupled, j, i).norm()).fold(0.0, f64::max);
    assert!((biggest - 1.0).abs() < 1e-12);
    for j in 0..mo.samples {
        let (x, y) = (at(coupled, j, 4), at(coupled, j, 5));
        assert!(x.norm() > 0.01 && (x.norm() - y.norm()).abs() <= 1e-6 * x.norm(), "sample {j}: {x} {y}");
        assert!(((y / x).arg().abs() - std::f64::consts::FRAC_PI_2).abs() <= 1e-6, "sample {j}: {x} {y}");
        let lag0 = at(coupled, j, 0).norm();
        assert!((1..4).all(|k| (at(coupled, j, k).norm() - lag0).abs() <= 1e-6), "sample {j}");
    }
    let collective = full.iter().find(|m| m.name == "lag collective").unwrap();
    let hub = (0..mo.samples).map(|j| at(collective, j, 4).norm().max(at(collective, j, 5).norm())).fold(0.0, f64::max);
    assert!(hub <= 1e-9, "{hub:e}");
}
