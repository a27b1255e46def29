//! The warnings of a case beyond the model's range of validity (attached flow, small angles),
//! with the blade loading they read checked against blade element theory.

use floquet_lab::api::plausibility::{check, TrimmedCase, ANGLE_LIMIT, CT_SIGMA_LIMIT};
use floquet_lab::api::{run_ftm, FtmConfig};
use floquet_lab::model::orbit::FourierOrbit;

fn hover(th0: f64) -> floquet_lab::api::FtmReport {
    let mut cfg = FtmConfig::preset("hover").unwrap();
    cfg.params.th0 = th0;
    run_ftm(&cfg).unwrap()
}

/// Blade element theory in hover for this model's blade (docs/model.md §2 with μ = 0, a
/// steady orbit, U_T = x cos β0, U_P = λ cos β0): C_T/σ = (a/2) cos³β0 (θ0/3 − (1 + κδ) λ/2),
/// δ = c_d0/a.
fn blade_element(a: f64, cd0: f64, kd: f64, th0: f64, lam: f64, beta0: f64) -> f64 {
    a / 2.0 * beta0.cos().powi(3) * (th0 / 3.0 - (1.0 + kd * cd0 / a) * lam / 2.0)
}

#[test]
fn hover_at_half_a_radian_carries_a_blade_loading_of_0_419_and_both_warnings() {
    let r = hover(0.5);
    let p = |k: &str| r.config.params[k];
    let ct = r.trim.ct_sigma;
    let theory = blade_element(p("a"), p("cd0"), p("kd"), 0.5, r.trim.lam, r.trim.beta0);
    assert!((ct - theory).abs() < 1e-9, "C_T/σ {ct} against blade element theory {theory}");
    assert_eq!((ct * 1000.0).round(), 419.0, "C_T/σ {ct}");
    // The textbook's small-angle figure, (a/6)(θ0 − 3λ/2) = 0.445, without the coning
    // (β0 = 0.2: cos³β0 = 0.94) and the profile drag.
    let textbook = p("a") / 6.0 * (0.5 - 1.5 * r.trim.lam);
    assert!((textbook - 0.4451).abs() < 1e-4 && (ct / textbook - 0.94).abs() < 0.01, "{textbook}, {ct}");
    let q: Vec<_> = r.plausibility.iter().map(|w| (w.quantity, w.value, w.limit)).collect();
    assert_eq!(q, vec![("ct_sigma", ct, CT_SIGMA_LIMIT), ("pitch", 0.5, ANGLE_LIMIT)]);
    assert!(r.plausibility[0].message.contains("C_T/σ = 0.419") && r.plausibility[0].message.contains("McHugh"), "{}", r.plausibility[0].message);
    // Computed all the same: the lag mode is unstable, |Λ| = 1.024.
    assert!(r.verdict.as_ref().unwrap().damping > 0.0);
}

#[test]
fn hover_at_its_default_pitch_is_within_every_limit() {
    let r = hover(0.2);
    assert!((r.trim.ct_sigma - 0.130).abs() < 5e-4, "{}", r.trim.ct_sigma);
    assert!(r.plausibility.is_empty(), "{:?}", r.plausibility);
}

#[test]
fn the_trims_flap_and_lag_angles_and_the_cyclic_pitch_are_read_over_the_revolution() {
    // β = 0.1 + 0.3 cos ψ (largest 0.4 at ψ = 0), ζ = 0.2 sin ψ.
    let orbit = FourierOrbit { harmonics: 1, a: [vec![0.1, 0.3], vec![0.0, 0.0], vec![0.0, 0.0], vec![0.0, 0.0]], b: [vec![0.0, 0.0], vec![0.0, 0.2], vec![0.0, 0.0], vec![0.0, 0.0]], ..FourierOrbit::zero() };
    // Pitch: θ0 at the root (the twist lowers the tip) plus the cyclic amplitude √(0.09² + 0.12²) = 0.15.
    let case = TrimmedCase { ct_sigma: 0.1, th0: 0.25, thc: 0.09, ths: 0.12, thtw: -0.1, orbit: &orbit };
    let w = check(&case);
    let q: Vec<_> = w.iter().map(|w| (w.quantity, (w.value * 1e9).round() / 1e9)).collect();
    assert_eq!(q, vec![("pitch", 0.4), ("flap", 0.4)], "{w:?}");
    assert!(w[1].message.contains("0.400 rad (23°)"), "{w:?}");
    // A lag of 0.2 rad passes; C_T/σ just past its limit does not, a pitch of 0.3 does.
    let heavy = TrimmedCase { ct_sigma: 0.1500001, th0: 0.3, thc: 0.0, ths: 0.0, thtw: 0.0, ..case };
    assert_eq!(check(&heavy).iter().map(|w| w.quantity).collect::<Vec<_>>(), vec!["ct_sigma", "flap"]);
}

#[test]
fn the_cli_says_it_in_text_and_in_json_and_computes_the_case() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_floquet-lab")).args(args).output().expect("runs");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let text = run(&["ftm", "--preset", "hover", "--th0", "0.5"]);
    assert!(text.contains("verdict: Unstable") && text.contains("warning: Blade loading C_T/σ = 0.419 is beyond 0.15"), "{text}");
    assert!(text.contains("warning: The largest blade pitch is 0.500 rad (29°)"), "{text}");
    let v: serde_json::Value = serde_json::from_str(&run(&["ftm", "--preset", "hover", "--th0", "0.5", "--json"])).unwrap();
    assert_eq!(v["plausibility"][0]["quantity"], "ct_sigma");
    assert_eq!(v["plausibility"][1]["limit"], ANGLE_LIMIT);
    let quiet = run(&["ftm", "--preset", "hover"]);
    assert!(!quiet.contains("warning:"), "{quiet}");
    let v: serde_json::Value = serde_json::from_str(&run(&["ftm", "--preset", "hover", "--json"])).unwrap();
    assert_eq!(v["plausibility"], serde_json::json!([]));
}
