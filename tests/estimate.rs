//! Every exponent's error estimate (a companion FTM at a looser setting, docs/numerics.md
//! §11) against the actual error, measured from a tight reference by another method; the
//! verdict that weighs it.

use floquet_lab::api::{self, FtmConfig, FtmReport};
use floquet_lab::floquet::estimate::{differences, Companion};
use floquet_lab::floquet::Scheme;
use floquet_lab::integrators::Method;

fn config(preset: &str, method: Method, tol: Option<f64>, steps: Option<u64>) -> FtmConfig {
    FtmConfig { method, tol, steps, ..FtmConfig::preset(preset).unwrap() }
}

/// The reference: DOP853 at tol 1e-13 (two such references by other methods agree to
/// 2e-13, docs/numerics.md §11), without an estimate of its own.
fn reference(preset: &str) -> FtmReport {
    api::run_ftm(&FtmConfig { error_estimate: false, ..config(preset, Method::Dop853, Some(1e-13), None) }).unwrap()
}

/// The worst actual error ÷ estimate over the exponents of one run.
fn shortfall(run: &FtmReport, reference: &FtmReport) -> f64 {
    let actual = differences(&run.exponents, &reference.exponents);
    let e = run.error_estimate.as_ref().expect("an estimate");
    actual.iter().zip(&e.exponents).map(|(a, e)| a / e).fold(0.0, f64::max)
}

/// The coverage the docs state, on a fixed subset: four presets (one blade, hover, three
/// uncoupled blades, three coupled by inflow) × seven methods (fixed-step, the SSP ports,
/// Runge-Kutta pairs, BDF) × four settings. At least 95 % of the runs have every exponent
/// within its estimate, and none falls short by more than 10×.
#[test]
fn the_estimate_covers_the_actual_error() {
    let presets = ["paper-nearest", "hover", "paper-3-blade", "inflow-3-blade-mu0.2"];
    let methods = [Method::Rk4, Method::Hamming, Method::RungeKuttaGill, Method::Dverk, Method::Dopri5, Method::GearBdf, Method::Magnus4];
    let mut ratios = Vec::new();
    for p in presets {
        let r = reference(p);
        for m in methods {
            for k in 0..4 {
                let cfg = if m.info().adaptive { config(p, m, Some(10f64.powi(-2 - 2 * k)), None) } else { config(p, m, None, Some(16 << (2 * k))) };
                let run = api::run_ftm(&cfg).unwrap();
                ratios.push((shortfall(&run, &r), format!("{p} {} {:?}", m.name(), cfg.tol.or(cfg.steps.map(|s| s as f64)))));
            }
        }
    }
    let covered = ratios.iter().filter(|r| r.0 <= 1.0).count() as f64 / ratios.len() as f64;
    let worst = ratios.iter().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
    println!("coverage {:.1} % of {} runs; worst actual/estimate {:.2} ({})", 100.0 * covered, ratios.len(), worst.0, worst.1);
    assert!(covered >= 0.95, "coverage {covered}");
    assert!(worst.0 <= 10.0, "worst {worst:?}");
}

/// `ftm --preset paper-nearest --tol 1e-2` said Unstable for a stable rotor (damping −0.0038).
/// It cannot tell now, names the tolerance that would, and that tolerance tells, as the
/// tight computation does.
#[test]
fn a_loose_run_cannot_tell_and_says_what_would() {
    let tight = reference("paper-nearest");
    let tv = tight.verdict.as_ref().unwrap();
    assert!(tv.status == "stable" && (tv.damping + 0.0037786).abs() < 1e-6, "{tv:?}");
    let loose = api::run_ftm(&config("paper-nearest", Method::Dopri5, Some(1e-2), None)).unwrap();
    let v = loose.verdict.as_ref().unwrap();
    assert_eq!(v.status, "cannot-tell", "{}", v.sentence);
    assert!(!v.stable && v.damping > 0.0 && v.damping_error.unwrap() > v.damping, "{v:?}");
    assert!(v.sentence.starts_with("Cannot tell at this accuracy"), "{}", v.sentence);
    let advice = v.would_tell.as_deref().unwrap();
    let tol: f64 = advice.strip_prefix("A tolerance of ").and_then(|s| s.split(' ').next()).and_then(|t| t.parse().ok()).unwrap_or_else(|| panic!("{advice}"));
    assert!((1e-6..1e-2).contains(&tol), "{advice}");
    let told = api::run_ftm(&config("paper-nearest", Method::Dopri5, Some(tol), None)).unwrap();
    let v = told.verdict.as_ref().unwrap();
    assert_eq!(v.status, "stable", "{}", v.sentence);
    assert!((v.damping - tv.damping).abs() <= v.damping_error.unwrap(), "{v:?}");
}

/// DRKGS and DHPCG never step above h0: at tol 1 and 1e-2 they take the same steps, so the
/// advice is steps or a smaller h0, not a tolerance, and each of the two it names tells.
#[test]
fn a_capped_method_asks_for_steps_or_a_smaller_initial_step() {
    for (method, tol) in [(Method::RungeKuttaGill, 1.0), (Method::Hamming, 1.0)] {
        let r = api::run_ftm(&config("paper-nearest", method, Some(tol), None)).unwrap();
        let v = r.verdict.as_ref().unwrap();
        assert_eq!(v.status, "cannot-tell", "{method:?}: {}", v.sentence);
        let advice = v.would_tell.as_deref().unwrap();
        let steps: u64 = advice.split(' ').next().and_then(|k| k.parse().ok()).unwrap_or_else(|| panic!("{advice}"));
        let h: f64 = advice.split("(h_init) of ").nth(1).and_then(|s| s.split(' ').next()).and_then(|t| t.parse().ok()).unwrap_or_else(|| panic!("{advice}"));
        assert!(steps > r.stats.counts.steps && h < std::f64::consts::TAU / r.stats.counts.steps as f64, "{method:?}: {advice} after {} steps", r.stats.counts.steps);
        let by_steps = api::run_ftm(&config("paper-nearest", method, None, Some(steps))).unwrap();
        let by_h = api::run_ftm(&FtmConfig { h_init: Some(h), ..config("paper-nearest", method, Some(tol), None) }).unwrap();
        for told in [by_steps, by_h] {
            let v = told.verdict.as_ref().unwrap();
            assert_eq!(v.status, "stable", "{method:?}: {}", v.sentence);
            assert!((v.damping + 0.0037786).abs() <= v.damping_error.unwrap(), "{v:?}");
        }
    }
}

/// A fixed-step run that cannot tell asks for more steps; RK4 at 16 steps is 12.6 % off in
/// the lag damping (the run Liouville's identity passes).
#[test]
fn a_fixed_step_run_asks_for_more_steps() {
    let r = api::run_ftm(&config("paper-nearest", Method::Rk4, None, Some(16))).unwrap();
    let e = r.error_estimate.as_ref().unwrap();
    assert_eq!(e.companions, vec![Companion::Steps(8)]);
    let v = r.verdict.as_ref().unwrap();
    let actual = (v.damping + 0.0037786).abs();
    assert!(actual > 4e-4 && v.damping_error.unwrap() >= actual, "{v:?}");
    if v.status == "cannot-tell" {
        assert!(v.would_tell.as_deref().unwrap().contains("steps per revolution"), "{v:?}");
    } else {
        assert_eq!(v.status, "stable", "{v:?}");
    }
}

/// The companion of the default method costs less than the run itself (counts, not time):
/// the two together under 2× the run alone. In the cyclic schemes too.
#[test]
fn the_companion_costs_less_than_the_run() {
    for (p, scheme) in [("paper-nearest", Scheme::SinglePass), ("paper-5-blade", Scheme::Cyclic), ("inflow-4-blade-mu0.3", Scheme::Cyclic), ("hover", Scheme::NPass)] {
        for tol in [1e-4, 1e-8, 1e-12] {
            let r = api::run_ftm(&FtmConfig { scheme, ..config(p, Method::Dopri5, Some(tol), None) }).unwrap();
            let e = r.error_estimate.as_ref().unwrap();
            assert_eq!(e.companions, vec![Companion::Tol(tol * 10.0)]);
            let (run, comp) = (r.stats.counts.rhs_evaluations, e.stats.rhs_evaluations);
            assert!(comp < run, "{p} {scheme:?} {tol}: companion {comp} against {run}");
        }
    }
}

/// Without the estimate the report says so, the modes carry none and the verdict goes by
/// the sign, saying that no estimate was made.
#[test]
fn without_an_estimate_the_output_says_so() {
    let r = api::run_ftm(&FtmConfig { error_estimate: false, ..config("paper-nearest", Method::Dopri5, Some(1e-2), None) }).unwrap();
    assert!(r.error_estimate.is_none() && r.modes.iter().all(|m| m.error.is_none()));
    assert!(r.error_estimate_note.as_deref().unwrap().contains("No error estimate was made"));
    let v = r.verdict.as_ref().unwrap();
    assert!(v.status == "unstable" && !v.estimated && v.damping_error.is_none(), "{v:?}");
    assert!(v.sentence.contains("No error estimate was made"), "{}", v.sentence);
}

/// One to three RK4 steps a revolution: the run and its companion do not locate the
/// exponents (they differ by more than a quarter per rev), so no sign is claimed (one step
/// gave "Unstable, 0.878 ± 0.508" for this stable rotor).
#[test]
fn a_run_too_coarse_to_locate_its_exponents_claims_no_sign() {
    for k in 1..=3 {
        let r = api::run_ftm(&config("paper-nearest", Method::Rk4, None, Some(k))).unwrap();
        let v = r.verdict.as_ref().unwrap();
        assert_eq!(v.status, "cannot-tell", "{k} steps: {}", v.sentence);
    }
}
