//! Mode names of the rotor on a moving hub from their eigenvectors (`api::hub::modes`),
//! against the constant-coefficient routes (whose eigenvalues carry the frequencies of their
//! frame, not modulo 1) and the physics of the reference cases of
//! tests/data/ground_resonance_cases.json.

use floquet_lab::api::hub::modes::{hub_modes, HubMode, COUPLED_BELOW};
use floquet_lab::floquet::{self, Scheme};
use floquet_lab::integrators::{Method, Options};
use floquet_lab::model::hub::{constant_route, constant_system, ConstantRoute, Dimensional, HubParams, HubRotor};
use serde_json::Value;

fn cases() -> Vec<Value> {
    let v: Value = serde_json::from_str(include_str!("data/ground_resonance_cases.json")).unwrap();
    v["cases"].as_array().unwrap().clone()
}

fn params(name: &str) -> HubParams {
    let c = cases().into_iter().find(|c| c["name"] == name).unwrap();
    serde_json::from_value(c["params"].clone()).unwrap()
}

fn names() -> Vec<String> {
    cases().iter().map(|c| c["name"].as_str().unwrap().to_string()).collect()
}

/// The FTM by DOP853 single pass at 1e-12, its spectrum as the reports order it, the modes.
fn modes_of(p: &HubParams) -> Vec<HubMode> {
    let mut rotor = HubRotor::new(p).unwrap();
    let opts = Options { rtol: 1e-12, atol: 1e-12, ..Options::default() };
    let f = floquet::ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &opts).unwrap();
    let (e, m) = floquet_lab::api::spectrum(&f.phi, f.n).unwrap();
    hub_modes(&mut rotor, &f.phi, &e, &m, None).unwrap()
}

fn share(m: &HubMode, group: &str) -> f64 {
    m.shares.iter().find(|(g, _)| g == group).map_or(0.0, |s| s.1)
}

fn leading(m: &HubMode) -> &str {
    &m.shares[0].0
}

fn print(name: &str, modes: &[HubMode]) {
    println!("{name}");
    for m in modes {
        let top: Vec<String> = m.shares.iter().take(3).map(|(g, s)| format!("{g} {s:.3}")).collect();
        println!("  Re η {:+.6}  fixed {:.9}  rotating {:.9}  {:44} {top:?}", m.damping, m.fixed_frame_frequency, m.rotating_frequency, m.name);
    }
}

/// The largest distance between each mode (Re η, fixed-frame or rotating frequency) and its
/// own eigenvalue (Re s, |Im s|) of `eig`, matched one to one (greedy by distance), the
/// eigenvalues with Im s < 0 left out (a pair's mode stands for both).
fn worst_match(modes: &[HubMode], eig: &[nalgebra::Complex<f64>], freq: impl Fn(&HubMode) -> f64) -> f64 {
    let pool: Vec<_> = eig.iter().filter(|s| s.im >= 0.0).collect();
    assert_eq!(pool.len(), modes.len(), "one mode per eigenvalue with Im ≥ 0");
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (i, m) in modes.iter().enumerate() {
        for (j, s) in pool.iter().enumerate() {
            cand.push(((m.damping - s.re).hypot(freq(m) - s.im.abs()), i, j));
        }
    }
    cand.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut used_m, mut used_s, mut worst) = (vec![false; modes.len()], vec![false; pool.len()], 0.0f64);
    for (d, i, j) in cand {
        if !used_m[i] && !used_s[j] {
            (used_m[i], used_s[j]) = (true, true);
            worst = worst.max(d);
        }
    }
    worst
}

/// Where multiblade coordinates make A constant, its eigenvalues are the fixed-frame
/// exponents themselves (not modulo 1): each mode's fixed-frame frequency, picked from the
/// eigenvector's harmonics, is one of them. The blades then move at the fixed-frame
/// frequency (collective, differential) or at it ± 1 (cyclic, and the body modes, which
/// reach the blades through the cyclic coordinates only).
#[test]
fn fixed_frame_frequencies_are_the_multiblade_eigenvalues() {
    let mut list: Vec<(String, HubParams)> = names().into_iter().map(|n| (n.clone(), params(&n))).collect();
    list.extend(more_blades());
    let mut seen = 0;
    for (name, p) in list {
        if constant_route(&p) != Some(ConstantRoute::Multiblade) {
            continue;
        }
        seen += 1;
        let modes = modes_of(&p);
        print(&name, &modes);
        let w = constant_system(&HubRotor::new(&p).unwrap(), ConstantRoute::Multiblade).unwrap();
        let d = worst_match(&modes, &w.eigenvalues, |m| m.fixed_frame_frequency);
        println!("  fixed-frame frequencies vs the multiblade eigenvalues: {d:.1e}");
        assert!(d <= 1e-8, "{name}: {d:e}");
        for m in &modes {
            let (f, r) = (m.fixed_frame_frequency, m.rotating_frequency);
            let lead = leading(m);
            // The cyclic order j the blades see the mode through (0: collective, differential).
            let j = match lead.split_once(" cyclic ") {
                Some((_, j)) => j.parse::<f64>().unwrap(),
                None if lead.ends_with("collective") || lead.ends_with("differential") => 0.0,
                None => 1.0,
            };
            let off = ((r - f).abs() - j).abs().min((r + f - j).abs());
            assert!(off <= 1e-8, "{name} {}: fixed {f}, rotating {r}", m.name);
        }
        if p.n >= 5 {
            assert!(modes.iter().any(|m| leading(m) == "lag cyclic 2"), "{name}");
        }
    }
    assert_eq!(seen, 11);
}

/// Rotors beyond the reference cases: five, six and eight blades (cyclic orders 2 and 3,
/// which do not reach the hub), with flap and aerodynamics, isotropic and not.
fn more_blades() -> Vec<(String, HubParams)> {
    let base = HubParams::default();
    vec![
        ("5 flap-lag blades, aerodynamics".into(), HubParams { n: 5, flap: true, aero: true, wz: 0.7, p: 1.1, ..base.clone() }),
        ("6 lag blades".into(), HubParams { n: 6, e: 0.05, c_lag: vec![0.1], ..base.clone() }),
        ("8 flap-lag blades, anisotropic".into(), HubParams { n: 8, flap: true, aero: true, wz: 0.7, p: 1.1, ky: 1.5, my: 20.0, ..base }),
    ]
}

/// Rotors at the edges: the blades' lag free (e = 0, wz = 0, no damper: η = 0, nothing
/// moving in the lag collective, a real multiplier 1), the hub free (kx = ky = 0),
/// everything overdamped (real multipliers), two blades on an anisotropic support and dissimilar blades on one (periodic in
/// every frame). Every mode has finite shares summing to one, a name and a small defect.
#[test]
fn edge_rotors_get_finite_shares_and_names() {
    let base = HubParams::default();
    let list = [
        ("rigid lag", HubParams { n: 3, ..base.clone() }, Some(true)),
        ("free hub", HubParams { e: 0.05, kx: 0.0, ky: 0.0, c_lag: vec![0.1], ..base.clone() }, None),
        ("overdamped", HubParams { e: 0.05, c_lag: vec![1.0], cx: 30.0, cy: 30.0, ..base.clone() }, Some(true)),
        ("two blades, anisotropic", HubParams { n: 2, e: 0.05, ky: 1.4, cy: 0.5, c_lag: vec![0.05], ..base.clone() }, Some(false)),
        ("dissimilar, anisotropic", HubParams { n: 3, e: 0.05, ky: 1.4, c_lag: vec![0.1, 0.1, 0.0], ..base }, Some(false)),
    ];
    for (name, p, real) in list {
        let modes = modes_of(&p);
        print(name, &modes);
        for m in &modes {
            let sum: f64 = m.shares.iter().map(|s| s.1).sum();
            assert!(m.shares.iter().all(|s| s.1.is_finite() && s.1 >= 0.0) && (sum - 1.0).abs() <= 1e-12, "{name}: {:?}", m.shares);
            assert!(!m.name.is_empty() && m.defect <= 1e-9 && m.fixed_frame_frequency.is_finite(), "{name}: {m:?}");
        }
        // A free hub's double multiplier 1 (a Jordan block) splits by rounding either way.
        if let Some(real) = real {
            assert_eq!(modes.iter().any(|m| !m.pair), real, "{name}: real multipliers");
        }
    }
}

/// On an isotropic support, axes turning with the rotor make A constant with the blades in
/// their own axes: its eigenvalues carry the blades' own frequencies, which the rotating
/// frequency must be (dissimilar blades and two blades included).
#[test]
fn rotating_frequencies_are_the_rotating_hub_eigenvalues() {
    let mut seen = 0;
    for name in names() {
        let p = params(&name);
        if !p.isotropic() {
            continue;
        }
        seen += 1;
        let modes = modes_of(&p);
        let w = constant_system(&HubRotor::new(&p).unwrap(), ConstantRoute::RotatingHub).unwrap();
        let d = worst_match(&modes, &w.eigenvalues, |m| m.rotating_frequency);
        println!("{name:34} rotating frequencies vs the rotating-hub eigenvalues: {d:.1e}");
        assert!(d <= 1e-8, "{name}: {d:e}");
    }
    assert_eq!(seen, 5);
}

/// Shares sum to one and come largest first; a mode whose largest share is below the
/// threshold carries its two largest in its name, any other the largest alone; least damped
/// first; the given FTM and this rotor belong together (periodicity defect).
#[test]
fn shares_sum_to_one_and_coupled_names_carry_both() {
    let mut coupled = 0;
    for name in names() {
        let modes = modes_of(&params(&name));
        for m in &modes {
            let sum: f64 = m.shares.iter().map(|s| s.1).sum();
            assert!((sum - 1.0).abs() <= 1e-12, "{name} {}: {sum}", m.name);
            assert!(m.shares.windows(2).all(|w| w[0].1 >= w[1].1), "{name}: {:?}", m.shares);
            let ((a, s), (b, t)) = (&m.shares[0], &m.shares[1]);
            if *s < COUPLED_BELOW {
                coupled += 1;
                assert_eq!(m.name, format!("{a} {s:.2} / {b} {t:.2}"), "{name}");
            } else {
                assert_eq!(&m.name, a, "{name}");
            }
            assert!(m.fixed_frame_frequency >= 0.0 && m.rotating_frequency >= 0.0);
            assert!(m.defect <= 1e-9, "{name} {}: defect {:e}", m.name, m.defect);
            let ratio = -m.damping / m.damping.hypot(m.fixed_frame_frequency);
            assert!((m.damping_ratio - ratio).abs() <= 1e-15);
        }
        assert!(modes.windows(2).all(|w| w[0].damping >= w[1].damping - 1e-9), "{name}");
        assert_eq!(modes.len(), HubRotor::new(&params(&name)).unwrap().params().n * params(&name).block() / 2 + 2, "{name}");
    }
    assert!(coupled >= 10, "{coupled} coupled modes");
}

/// Coleman's rotor at tuning, light damping: the unstable mode is the regressing lag
/// coalesced with the body's forward whirl (both in the name, at 1 − ν in the fixed frame and
/// ν on the blades), the advancing lag sits near 1 + ν, the body's backward whirl alone at
/// ω_b (ν + 1 … on the blades: 1 + ω_b), and collective and differential lag, which do not
/// reach the hub, are pure, at the damped lag frequency √(ν² − c²/4) in both frames.
#[test]
fn coleman_rotor_names_the_regressing_lag_and_body_whirl_coalescence() {
    let p = params("coleman4_iso_tuned_light_damping");
    let modes = modes_of(&p);
    print("coleman4_iso_tuned_light_damping", &modes);
    let nu = (p.wz * p.wz + p.e * p.s_star).sqrt();
    let top = &modes[0];
    assert!(top.damping > 0.05, "{}", top.damping);
    assert!(top.shares[0].1 < COUPLED_BELOW, "{}", top.name);
    assert!(top.name.contains("lag regressing") && top.name.contains("body whirl"), "{}", top.name);
    assert!((top.fixed_frame_frequency - (1.0 - nu)).abs() < 0.02 && (top.rotating_frequency - nu).abs() < 0.02, "{top:?}");
    let advancing: Vec<&HubMode> = modes.iter().filter(|m| leading(m) == "lag advancing").collect();
    assert_eq!(advancing.len(), 1);
    assert!((advancing[0].fixed_frame_frequency - (1.0 + nu)).abs() < 0.05, "{:?}", advancing[0]);
    let damped = (nu * nu - p.c_lag[0] * p.c_lag[0] / 4.0).sqrt();
    for group in ["lag collective", "lag differential"] {
        let m: Vec<&HubMode> = modes.iter().filter(|m| m.name == group).collect();
        assert_eq!(m.len(), 1, "{group}");
        assert!(share(m[0], group) > 1.0 - 1e-9, "{group}: {:?}", m[0].shares);
        assert!((m[0].fixed_frame_frequency - damped).abs() <= 1e-9 && (m[0].rotating_frequency - damped).abs() <= 1e-9, "{:?}", m[0]);
    }
    let omega_b = (p.kx / (p.mx + p.n as f64 * p.m_star)).sqrt();
    let backward: Vec<&HubMode> = modes.iter().filter(|m| m.name == "body whirl").collect();
    assert_eq!(backward.len(), 1);
    let b = backward[0];
    assert!((b.fixed_frame_frequency - omega_b).abs() < 0.01 && (b.rotating_frequency - (1.0 + b.fixed_frame_frequency)).abs() < 1e-9, "{b:?}");
}

/// Anisotropic support: body x and body y are separate modes, no "body whirl"; the unstable
/// mode is y's (tuned to 1 − ν) with the regressing lag, and x (detuned) stands near
/// ω_x = √(kx/(Mx + n m*)).
#[test]
fn an_anisotropic_support_has_body_x_and_body_y() {
    for name in ["aniso4_identical", "aniso3_identical"] {
        let p = params(name);
        let modes = modes_of(&p);
        print(name, &modes);
        assert!(modes.iter().all(|m| m.shares.iter().all(|(g, _)| g != "body whirl")));
        let top = &modes[0];
        assert!(top.damping > 0.0 && top.name.contains("body y") && top.name.contains("lag regressing"), "{}", top.name);
        let x: Vec<&HubMode> = modes.iter().filter(|m| m.name == "body x").collect();
        assert_eq!(x.len(), 1, "{name}");
        let omega_x = (p.kx / (p.mx + p.n as f64 * p.m_star)).sqrt();
        assert!(share(x[0], "body x") > 0.95 && (x[0].fixed_frame_frequency - omega_x).abs() < 0.01, "{:?}", x[0]);
    }
}

/// Hammond's rotor with one damper out (periodic, period 2π, no constant frame). At 26 rad/s
/// (past the crossing of the regressing lag and the y body mode near 25.7 rad/s) the unstable
/// mode is the regressing lag with body y. At 20 rad/s it is stable and its least damped mode
/// is mostly the regressing lag, spread over collective and differential as one undamped
/// blade's motion is (a single blade: 1/4 collective, 1/4 differential, 1/2 cyclic).
/// Blades 0 and 2 moving alike and 1 and 3 still reach neither the hub nor the undamped
/// blade: a mode at exactly −c/2, half collective and half differential.
#[test]
fn hammond_with_one_damper_out_names_the_regressing_lag_with_body_y() {
    let mut d = Dimensional::hammond();
    d.lag_damping = vec![4067.5, 4067.5, 4067.5, 0.0];
    let at26 = modes_of(&HubParams::from_dimensional(&d, 26.0).unwrap());
    print("hammond one damper out, 26 rad/s", &at26);
    let top = &at26[0];
    assert!(top.damping > 0.0, "{}", top.damping);
    assert!(top.name.starts_with("lag regressing") && top.name.contains("/ body y"), "{}", top.name);
    let p = params("hammond4_one_damper_out_Omega20");
    let at20 = modes_of(&p);
    print("hammond4_one_damper_out_Omega20", &at20);
    let top = &at20[0];
    assert!(top.damping < 0.0 && leading(top) == "lag regressing" && top.shares[0].1 < COUPLED_BELOW, "{}", top.name);
    assert!(share(top, "lag collective") > 0.15 && share(top, "lag differential") > 0.15 && share(top, "body y") > share(top, "body x"), "{:?}", top.shares);
    let half = -p.c_lag[0] / 2.0;
    let pair: Vec<&HubMode> = at20.iter().filter(|m| (m.damping - half).abs() <= 1e-9).collect();
    assert_eq!(pair.len(), 1, "{half}");
    for g in ["lag collective", "lag differential"] {
        assert!((share(pair[0], g) - 0.5).abs() <= 1e-6, "{:?}", pair[0].shares);
    }
}

/// Two blades: only collective and differential exist (no 1c/1s, so no regressing or
/// advancing); the isotropic support is one "body whirl".
#[test]
fn two_blades_are_named_without_cyclic_coordinates() {
    let modes = modes_of(&params("two_blade_iso"));
    print("two_blade_iso", &modes);
    for m in &modes {
        let groups: Vec<&str> = m.shares.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(groups.len(), 3, "{groups:?}");
        assert!(["lag collective", "lag differential", "body whirl"].iter().all(|g| groups.contains(g)), "{groups:?}");
    }
    let leads: Vec<&str> = modes.iter().map(leading).collect();
    assert!(leads.contains(&"lag collective") && leads.contains(&"body whirl"), "{leads:?}");
    assert!(modes.iter().any(|m| m.name.contains("lag differential")), "{leads:?}");
}

/// Flap-lag blades with aerodynamics: the flap modes named collective, regressing (backward
/// whirl at |1 − ν_β| in the fixed frame) and advancing (1 + ν_β), each seen by the blades at
/// about ν_β.
#[test]
fn flap_modes_are_named_too() {
    let p = params("flap_lag_hover_aero3_aniso");
    let modes = modes_of(&p);
    print("flap_lag_hover_aero3_aniso", &modes);
    let rules: [(&str, fn(f64) -> f64); 3] = [("flap collective", |r| r), ("flap regressing", |r| (r - 1.0).abs()), ("flap progressing", |r| r + 1.0)];
    for (group, fixed) in rules {
        let m: Vec<&HubMode> = modes.iter().filter(|m| m.name == group).collect();
        assert_eq!(m.len(), 1, "{group}");
        let r = m[0].rotating_frequency;
        assert!((r - p.p).abs() < 0.1, "{group}: rotating {r}");
        assert!((m[0].fixed_frame_frequency - fixed(r)).abs() <= 1e-8, "{group}: {:?}", m[0]);
    }
    assert!(modes[0].damping > 0.0 && modes[0].name.starts_with("lag regressing"), "{}", modes[0].name);
}
