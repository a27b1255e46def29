//! A sweep point by the constant route (`api::hub::route`): where a frame makes the
//! coefficients constant, the points' exponents, error estimates and named modes come from
//! the constant matrix with nothing integrated. Checked against the reference cases of both
//! data files (computed elsewhere) and against tight FTMs of the same points; refused where
//! it does not apply.

use floquet_lab::api::hub::{margins_with_modes, point_spectrum, run_hub, HubConfig, HubMargin, HubRequest};
use floquet_lab::model::hub::{constant_route, HubParams};
use serde_json::{Map, Value};

mod common;
use common::{complex_list, max_distance};

fn cases() -> Vec<Value> {
    let mut all = Vec::new();
    for text in [include_str!("data/ground_resonance_cases.json"), include_str!("data/air_resonance_cases.json")] {
        let v: Value = serde_json::from_str(text).unwrap();
        all.extend(v["cases"].as_array().unwrap().iter().cloned());
    }
    all
}

fn constant(params: Map<String, Value>) -> HubRequest {
    HubRequest { params, route: Some("constant".into()), ..HubRequest::default() }
}

/// Every reference case a frame makes constant, by the constant route: its exponents the
/// reference's (8 figures, as the FTM's are checked), each with an estimate, and the
/// estimate small (the route integrates nothing).
#[test]
fn the_constant_route_gives_every_constant_reference_case() {
    let mut seen = 0;
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let p: HubParams = serde_json::from_value(case["params"].clone()).unwrap();
        if constant_route(&p).is_none() {
            continue;
        }
        seen += 1;
        let x = point_spectrum(&HubConfig::from_request(&constant(case["params"].as_object().unwrap().clone())).unwrap()).unwrap();
        let reference = complex_list(&case["exponents"]);
        let scale = reference.iter().map(|e| e.re.hypot(e.im)).fold(1e-3, f64::max);
        let d = max_distance(&x.exponents, &reference);
        let errors = x.errors.clone().unwrap().unwrap();
        let worst = errors.iter().copied().fold(0.0, f64::max);
        println!("{name}: {d:.1e} from the reference, estimates up to {worst:.1e}");
        assert!(d <= 1e-8 * scale, "{name}: {d:e}");
        assert!(errors.iter().all(|e| e.is_finite() && *e > 0.0) && worst < 1e-9, "{name}: {errors:?}");
        // The multipliers are the exponents' (what the modes read).
        for (e, m) in x.exponents.iter().zip(&x.multipliers) {
            let back = floquet_lab::floquet::spectrum::exponent(*m).unwrap();
            assert!((back.re - e.re).abs() < 1e-12 && (back.im - e.im).abs() < 1e-12, "{name}");
        }
    }
    assert!(seen >= 12, "only {seen} constant cases");
}

fn sweep(route: Option<&str>, tol: Option<f64>) -> Vec<HubMargin> {
    let req = HubRequest { preset: Some("gimbal-hingeless-9".into()), route: route.map(Into::into), tol, method: tol.map(|_| "dop853".into()), ..HubRequest::default() };
    margins_with_modes(&req, &["speed".into()], &[0.7, 1.0, 1.3]).unwrap().into_iter().map(|p| p.unwrap()).collect()
}

/// The air sweep's points by either route: the same margins (within the two estimates),
/// the same modes by name, damping and fixed-frame frequency.
#[test]
fn a_sweeps_points_are_the_same_by_either_route() {
    let (c, f) = (sweep(Some("constant"), None), sweep(None, Some(1e-12)));
    for (a, b) in c.iter().zip(&f) {
        let (ea, eb) = (a.error.unwrap(), b.error.unwrap());
        assert!(ea < 1e-10 && (a.margin - b.margin).abs() <= ea + eb && (a.margin - b.margin).abs() < 1e-9, "{} {} ± {ea:e} {eb:e}", a.margin, b.margin);
        let (ma, mb) = (a.modes.as_ref().unwrap(), b.modes.as_ref().unwrap());
        assert_eq!(ma.len(), mb.len());
        for (x, y) in ma.iter().zip(mb) {
            assert_eq!(x.name, y.name);
            assert!((x.damping - y.damping).abs() < 1e-9 && (x.fixed_frame_frequency - y.fixed_frame_frequency).abs() < 1e-9, "{}: {x:?} {y:?}", x.name);
        }
    }
    assert!(c[1].margin > 0.0 && c[0].margin < 0.0, "speed 1 unstable, 0.7 stable: {} {}", c[1].margin, c[0].margin);
}

fn refusal(req: HubRequest) -> String {
    match HubConfig::from_request(&req) {
        Err(e) => e.to_string(),
        Ok(cfg) => run_hub(&cfg).err().map(|e| e.to_string()).unwrap_or_default(),
    }
}

#[test]
fn the_constant_route_is_refused_where_it_does_not_apply_or_reads_nothing() {
    let periodic = refusal(HubRequest { preset: Some("hammond-4-one-out".into()), route: Some("constant".into()), ..HubRequest::default() });
    assert!(periodic.contains("route = constant") && periodic.contains("periodic"), "{periodic}");
    let tuned = HubRequest { preset: Some("coleman-4-light".into()), route: Some("constant".into()), ..HubRequest::default() };
    let with_tol = refusal(HubRequest { tol: Some(1e-6), method: Some("dop853".into()), ..tuned.clone() });
    assert!(with_tol.contains("method, tol"), "{with_tol}");
    let unknown = refusal(HubRequest { route: Some("hill".into()), ..tuned.clone() });
    assert!(unknown.contains("route") && unknown.contains("ftm, constant"), "{unknown}");
    let report = refusal(tuned.clone());
    assert!(report.contains("a report computes the FTM"), "{report}");
    // The points' call takes it.
    let p = floquet_lab::api::hub::margins(&tuned, &["cx".into()], &[0.5]).unwrap();
    assert!(p[0].is_ok(), "{p:?}");
}

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_floquet-lab")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// The CLI's `--route`: a constant-route sweep is a tight FTM sweep's within both estimates;
/// a report, a periodic rotor and a solver setting refuse it by name.
#[test]
fn the_cli_sweeps_by_the_constant_route_and_refuses_it_where_it_does_not_apply() {
    let sweep = |extra: &[&str]| -> Vec<Value> {
        let mut args = vec!["study", "sweep", "--preset", "coleman-4-light", "--param", "cx", "--from", "0", "--to", "1", "--points", "5", "--json"];
        args.extend_from_slice(extra);
        let (code, out, err) = cli(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<Value>(&out).unwrap()["points"].as_array().unwrap().clone()
    };
    let (c, f) = (sweep(&["--route", "constant"]), sweep(&["--method", "dop853", "--tol", "1e-12"]));
    for (a, b) in c.iter().zip(&f) {
        let (ma, mb) = (a["margin"].as_f64().unwrap(), b["margin"].as_f64().unwrap());
        let (ea, eb) = (a["error"].as_f64().unwrap(), b["error"].as_f64().unwrap());
        assert!((ma - mb).abs() <= ea + eb && ea < 1e-10, "{ma} ± {ea}, {mb} ± {eb}");
    }
    for (args, words) in [
        (&["ftm", "--preset", "coleman-4-light", "--route", "constant"][..], "a report computes the FTM"),
        (&["study", "sweep", "--preset", "hammond-4-one-out", "--param", "omega", "--from", "20", "--to", "26", "--points", "2", "--route", "constant"][..], "route = constant"),
        (&["study", "sweep", "--preset", "coleman-4-light", "--param", "cx", "--from", "0", "--to", "1", "--points", "2", "--route", "constant", "--tol", "1e-6"][..], "reads no tol"),
        (&["study", "sweep", "--preset", "coleman-4-light", "--param", "cx", "--from", "0", "--to", "1", "--points", "2", "--route", "exact"][..], "ftm, constant"),
        (&["study", "sweep", "--param", "mu", "--from", "0", "--to", "0.1", "--points", "2", "--route", "constant"][..], "--route constant is read only for the rotor on a moving hub"),
    ] {
        let (code, _, err) = cli(args);
        assert!(code == 2 && err.contains(words), "{args:?}: {code} {err}");
    }
}

/// A body mode damped far beyond the others (cx = 2e4 on a body of 400: Re λ ≈ −49,
/// |Λ| ≈ 1e-134) leaves the point decided, its estimate finite whether or not Φ's spectrum
/// resolves that multiplier (route.rs counts it by W alone below rounding of Φ's entries);
/// the least damped mode's margin is a tight FTM's.
#[test]
fn a_heavily_damped_mode_leaves_the_point_decided() {
    let req = |route: Option<&str>, tol: Option<f64>| HubRequest { preset: Some("coleman-4-light".into()), route: route.map(Into::into), tol, method: tol.map(|_| "dop853".into()), ..HubRequest::default() };
    let c = floquet_lab::api::hub::margins(&req(Some("constant"), None), &["cx".into()], &[2e4]).unwrap().remove(0).unwrap();
    let f = floquet_lab::api::hub::margins(&req(None, Some(1e-12)), &["cx".into()], &[2e4]).unwrap().remove(0).unwrap();
    let x = point_spectrum(&HubConfig::from_request(&HubRequest { params: serde_json::from_str(r#"{"cx": 2e4}"#).unwrap(), ..req(Some("constant"), None) }).unwrap()).unwrap();
    assert!(x.exponents.iter().any(|e| e.re < -5.0), "no heavily damped mode: {:?}", x.exponents);
    let (e, ef) = (c.error.unwrap(), f.error.unwrap());
    assert!(e.is_finite() && e < 1e-10 && (c.margin - f.margin).abs() <= e + ef, "{} ± {e:e} against {} ± {ef:e}", c.margin, f.margin);
}
