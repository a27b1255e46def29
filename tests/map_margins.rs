//! Stability-map chunks (`study::map::margins`, what the page's map workers run): each point's
//! least damped mode equals that of the same point computed alone from a cold trim, though
//! each trim starts from the previous point's; a point's failure is its own; bad calls are
//! refused with the field named.

use floquet_lab::api::{self, FtmConfig, FtmRequest};
use floquet_lab::study::map::{margins, MAX_CHUNK};

fn request() -> FtmRequest {
    FtmRequest { preset: Some("paper-3-blade".into()), method: Some("dop853".into()), tol: Some(1e-10), ..Default::default() }
}

/// The least damped mode of one point, computed alone (cold trim): (damping, dof).
fn alone(mu: f64, th0: f64) -> (f64, &'static str) {
    let mut req = request();
    req.params.insert("mu".into(), mu);
    req.params.insert("th0".into(), th0);
    let r = api::run_ftm(&FtmConfig::from_request(&req).unwrap()).unwrap();
    let m = r.modes.iter().fold(&r.modes[0], |a, m| if m.damping > a.damping { m } else { a });
    (m.damping, m.dof)
}

#[test]
fn a_warm_started_chunk_equals_each_point_computed_alone() {
    // A row of the map, then a jump to another row (as the coarse-to-fine order has them).
    let points = [(0.20, 0.20), (0.25, 0.20), (0.30, 0.20), (0.35, 0.20), (0.20, 0.28), (0.25, 0.28)];
    let values: Vec<f64> = points.iter().flat_map(|&(a, b)| [a, b]).collect();
    let out = margins(&request(), &["mu".into(), "th0".into()], &values).unwrap();
    assert_eq!(out.len(), points.len());
    for (&(mu, th0), m) in points.iter().zip(&out) {
        let m = m.as_ref().unwrap();
        let (d, dof) = alone(mu, th0);
        assert!((m.damping - d).abs() <= 1e-9 * d.abs().max(1e-3), "μ = {mu}, θ0 = {th0}: {} against {d}", m.damping);
        assert_eq!(m.dof, dof, "μ = {mu}, θ0 = {th0}");
    }
    // The margins are not all alike (the check would pass on a constant otherwise).
    let spread = out.iter().map(|m| m.as_ref().unwrap().damping).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| (lo.min(d), hi.max(d)));
    assert!(spread.1 - spread.0 > 1e-4, "{spread:?}");
}

#[test]
fn a_failing_point_is_its_own_and_bad_calls_name_the_field() {
    // θ0 = 5 rad is outside the parameter's range: that point fails, its neighbours do not.
    let values = [0.2, 0.2, 0.2, 5.0, 0.25, 0.2];
    let out = margins(&request(), &["mu".into(), "th0".into()], &values).unwrap();
    assert!(out[0].is_ok() && out[2].is_ok(), "{out:?}");
    let e = out[1].as_ref().unwrap_err();
    assert!(e.contains("th0"), "{e}");
    let (d, _) = alone(0.25, 0.2);
    assert!((out[2].as_ref().unwrap().damping - d).abs() <= 1e-9 * d.abs().max(1e-3));
    let e = margins(&request(), &["wobble".into()], &[1.0]).unwrap_err().to_string();
    assert!(e.contains("wobble"), "{e}");
    let e = margins(&request(), &["mu".into(), "th0".into()], &[0.2, 0.2, 0.3]).unwrap_err().to_string();
    assert!(e.contains("3 numbers"), "{e}");
    let e = margins(&request(), &["mu".into()], &vec![0.2; MAX_CHUNK + 1]).unwrap_err().to_string();
    assert!(e.contains("map chunk points") && e.contains(&MAX_CHUNK.to_string()), "{e}");
}
