//! Stability-map chunks (`study::map::margins`, what the page's map workers run): each point's
//! least damped mode equals that of the same point computed alone from a cold trim, though
//! each trim starts from the previous point's; a point's failure is its own; bad calls are
//! refused with the field named.

use floquet_lab::api::{self, FtmConfig, FtmRequest};
use floquet_lab::bound::carry::{TrimCheck, CARRY_MARGIN};
use floquet_lab::analysis::study::map::{margins, margins_to, MAX_CHUNK};

fn request() -> FtmRequest {
    FtmRequest { preset: Some("paper-3-blade".into()), method: Some("dop853".into()), tol: Some(1e-10), ..Default::default() }
}

/// The least damped mode of one point, computed alone (cold trim): (damping, dof).
fn alone(mu: f64, th0: f64) -> (f64, &'static str) {
    let mut req = request();
    req.params.insert("mu".into(), mu);
    req.params.insert("th0".into(), th0);
    least_of(&api::run_ftm(&FtmConfig::from_request(&req).unwrap()).unwrap())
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

/// The least damped mode of a full report: (damping, dof), the first of the largest.
fn least_of(r: &api::FtmReport) -> (f64, &'static str) {
    let m = r.modes.iter().fold(&r.modes[0], |a, m| if m.damping > a.damping { m } else { a });
    (m.damping, m.dof)
}

#[test]
fn a_map_point_names_its_least_damped_mode_as_the_full_report_does() {
    // Pairs, a locked lag pair (two real negative multipliers, named by the plane they span),
    // the 2-state flap equation, identical blades (repeated multipliers), a cyclic scheme and
    // blades coupled by inflow (named among all modes by their inflow shares).
    let cases: [(&str, &[(&str, f64)], Option<&str>); 7] = [
        ("paper-nearest", &[], None),
        ("paper-nearest", &[("th0", 0.58)], None),
        ("classic-flap", &[], None),
        ("paper-5-blade", &[("mu", 0.35)], None),
        ("paper-4-blade", &[("th0", 0.58)], Some("cyclic")),
        ("inflow-3-blade-mu0.3", &[], None),
        ("inflow-4-blade-hover", &[], Some("cyclic")),
    ];
    let mut dofs = std::collections::BTreeSet::new();
    for (preset, params, scheme) in cases {
        let mut req = FtmRequest { preset: Some(preset.into()), method: Some("dop853".into()), tol: Some(1e-9), scheme: scheme.map(Into::into), ..Default::default() };
        for (k, v) in params {
            req.params.insert(k.to_string(), *v);
        }
        let full = least_of(&api::run_ftm(&FtmConfig::from_request(&req).unwrap()).unwrap());
        let out = margins(&req, &["mu".into()], &[req.params.get("mu").copied().unwrap_or_else(|| api::FtmConfig::from_request(&req).unwrap().params.mu)]).unwrap();
        let m = out[0].as_ref().unwrap();
        assert_eq!(m.dof, full.1, "{preset} {params:?}");
        assert!((m.damping - full.0).abs() <= 1e-12 * full.0.abs().max(1e-3), "{preset} {params:?}: {} against {}", m.damping, full.0);
        dofs.insert(m.dof);
    }
    // The cases name more than one degree of freedom (the check would pass on a constant).
    assert!(dofs.len() >= 2, "{dofs:?}");
}

#[test]
fn a_map_trimmed_to_three_figures_keeps_them() {
    let points = [(0.20, 0.20), (0.25, 0.20), (0.30, 0.24), (0.35, 0.24), (0.25, 0.28)];
    let values: Vec<f64> = points.iter().flat_map(|&(a, b)| [a, b]).collect();
    let names = ["mu".to_string(), "th0".to_string()];
    let mut req = request();
    req.preset = Some("paper-5-blade".into());
    req.trim = Some("moment-propulsive".into());
    let loose = margins_to(&req, &names, &values, Some(3)).unwrap();
    let tight = margins_to(&req, &names, &values, None).unwrap();
    let mut largest = 0.0f64;
    for ((p, l), t) in points.iter().zip(&loose).zip(&tight) {
        let (l, t) = (l.as_ref().unwrap(), t.as_ref().unwrap());
        assert_eq!(l.dof, t.dof, "{p:?}");
        // Three figures of the damping: within half a unit of the third.
        let change = (l.damping - t.damping).abs() / t.damping.abs();
        assert!(change <= 0.5e-3, "{p:?}: {} against {}", l.damping, t.damping);
        largest = largest.max(change);
    }
    // The looser trim does change the numbers (else the setting did nothing).
    assert!(largest > 1e-12, "{largest}");
    let e = margins_to(&req, &names, &values, Some(13)).unwrap_err().to_string();
    assert!(e.contains("trim_figures") && e.contains("12"), "{e}");
}

#[test]
fn a_real_least_damped_mode_is_named_by_the_plane_it_shares() {
    use floquet_lab::floquet::spectrum::{least_damped, modes, C64};
    use nalgebra::{DMatrix, DVector};
    // One 4-state blade [β, ζ, β′, ζ′] (flap states 0 and 2). Two negative real multipliers
    // whose eigenvectors v = u1 ± 2·u2 are each 64 % flap, while the plane they span, of
    // u1 = ζ and u2 = 0.894 β + 0.447 ζ′, is 40 % flap: the pair is named lag (as a locked
    // lag pair is), and so must be the least damped of them, −0.9.
    let (c, s) = (0.8f64.sqrt(), 0.2f64.sqrt());
    let u1 = DVector::from_column_slice(&[0.0, 1.0, 0.0, 0.0]);
    let u2 = DVector::from_column_slice(&[c, 0.0, 0.0, s]);
    let cols = [&u1 + &u2 * 2.0, &u1 - &u2 * 2.0, DVector::from_column_slice(&[0.0, 0.0, 1.0, 0.0]), DVector::from_column_slice(&[s, 0.0, 0.0, -c])];
    let v = DMatrix::from_columns(&cols);
    let lambdas = [-0.9, -0.5, 0.3, 0.2];
    let phi = &v * DMatrix::from_diagonal(&DVector::from_column_slice(&lambdas)) * v.clone().try_inverse().unwrap();
    let rows: Vec<f64> = (0..4).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| phi[(i, j)]).collect();
    let mults: Vec<C64> = lambdas.iter().map(|&re| C64 { re, im: 0.0 }).collect();
    let own = cols[0].iter().enumerate().filter(|(i, _)| i % 2 == 0).map(|(_, x)| x * x).sum::<f64>() / cols[0].norm_squared();
    assert!((own - 0.64).abs() < 1e-12, "{own}");
    let (damping, dof) = least_damped(&rows, 4, &mults, 4, 4).unwrap();
    assert!((damping - 0.9f64.ln() / std::f64::consts::TAU).abs() < 1e-15, "{damping}");
    assert_eq!(dof, "lag");
    let full = modes(&rows, 4, &mults, 4, 4, 1.1, 1.4, None);
    assert_eq!(full[0].dof, dof);
    assert!((full[0].damping - damping).abs() < 1e-15);
}

/// A row of the page's coupled map (docs/trim.md §7) and of the 5-blade one: μ from 0.2 to
/// 0.4 at the grid's spacing (100 points), at one ωζ.
fn row_request(rotor: &str) -> FtmRequest {
    let five = |trim: Option<&str>| FtmRequest { preset: Some("paper-5-blade".into()), method: Some("hamming".into()), tol: Some(1.07e-4), trim: trim.map(Into::into), ..Default::default() };
    match rotor {
        "coupled" => FtmRequest { preset: Some("inflow-4-blade-mu0.3".into()), method: Some("dverk".into()), scheme: Some("cyclic".into()), tol: Some(0.0195), ..Default::default() },
        "5-blade moment-propulsive" => FtmRequest { scheme: Some("cyclic".into()), ..five(Some("moment-propulsive")) },
        _ => FtmRequest { scheme: Some("cyclic".into()), ..five(None) },
    }
}

fn row_point(req: &FtmRequest, mu: f64, wz: f64) -> FtmConfig {
    let mut req = req.clone();
    req.params.insert("mu".into(), mu);
    req.params.insert("wz".into(), wz);
    FtmConfig { trim_figures: Some(3), ..FtmConfig::from_request(&req).unwrap() }
}

#[test]
fn a_trim_passed_with_carried_coefficients_passes_its_own_bound() {
    let row = |wz: f64, points: usize, step: usize| (0..points).map(|i| (0.2 + 0.2 * (step * i) as f64 / 99.0, wz)).collect::<Vec<_>>();
    // Across the ½-rev lag resonance (ωζ = 0.5): where two eigenvalues come close, the
    // coefficients grow (docs/trim.md §7).
    let column: Vec<(f64, f64)> = (0..48).map(|i| (0.35, 0.49 + 0.02 * i as f64 / 47.0)).collect();
    // (rotor, points, the drift must stay inside the margin's factor, eigenvalues come closer).
    let cases = [
        ("coupled", row(1.0, 60, 1), true, false),
        ("coupled", row(1.6, 40, 1), true, false),
        // The first pictures' spacing: every 16th point of the page's 100-point row.
        ("coupled", row(1.0, 7, 16), false, false),
        ("coupled", column, false, true),
        // Uncoupled rotors keep their own bound at every point, also in a cyclic scheme (which
        // gives the passage eigenvalues): across the ½-rev lag resonance, where a check
        // without κ passed trims whose own bound exceeded the need, and at fixed controls on
        // the row at ωζ = 1.2, which crosses the stability boundary at μ ≈ 0.215.
        ("5-blade moment-propulsive", (0..24).map(|i| (0.35, 0.495 + 0.01 * i as f64 / 23.0)).collect(), true, false),
        ("5-blade cyclic", row(1.2, 20, 1), true, false),
    ];
    for (rotor, points, steady, closing) in cases {
        let req = row_request(rotor);
        let (mut start, mut carried, mut worst_drift, mut worst_own, mut closest) = (None, 0, 0.0f64, 0.0f64, 1.0f64);
        for (i, &(mu, wz)) in points.iter().enumerate() {
            let cfg = row_point(&req, mu, wz);
            let p = api::run_margin_from(&cfg, start, true).unwrap();
            if let TrimCheck::Carried { estimate: x, closer } = p.check {
                assert!(x <= CARRY_MARGIN && closer >= 1.0, "{x} {closer}");
                // The same start without carrying: its own bound at the same trim first (over
                // the estimate: the drift), then the same damping.
                let own = api::run_margin_from(&cfg, start, false).unwrap();
                let TrimCheck::Own { drift: Some(d) } = own.check else { panic!("point {i}: {:?}", own.check) };
                let x_own = x * d;
                assert!(x_own <= 1.0, "{rotor}, μ {mu}, ωζ {wz}: the own bound is {x_own:.3} of the need, the carried estimate {x:.3}");
                assert_eq!(own.margin, p.margin, "{rotor}, point {i}: another trim");
                (carried, worst_drift, worst_own, closest) = (carried + 1, worst_drift.max(d), worst_own.max(x_own), closest.max(closer));
            }
            start = Some(p.next);
        }
        if rotor.starts_with("5-blade") {
            assert_eq!(carried, 0, "{rotor}");
            continue;
        }
        // Most points carry (else nothing was tested); on the rows the drift over up to
        // CARRY_POINTS points stays inside the margin's factor; across the resonance the
        // estimate grew where the eigenvalues came closer.
        assert!(carried >= points.len() / 2, "{rotor}: {carried} of {} carried", points.len());
        assert!(!steady || worst_drift < 1.0 / CARRY_MARGIN, "{rotor}: drift {worst_drift:.3}");
        assert!(!closing || closest > 1.05, "{rotor}: the eigenvalues came closer by {closest:.3} at most");
        assert!(worst_own > 0.05, "{rotor}: own bounds {worst_own:.3} of the need at most");
    }
}

#[test]
fn a_coupled_map_row_with_carried_coefficients_keeps_three_figures() {
    let req = row_request("coupled");
    let names = ["mu".to_string(), "wz".to_string()];
    let values: Vec<f64> = (0..50).flat_map(|i| [0.2 + 0.2 * i as f64 / 99.0, 1.2]).collect();
    let loose = margins_to(&req, &names, &values, Some(3)).unwrap();
    let tight = margins_to(&req, &names, &values, None).unwrap();
    let mut carried = 0;
    for (i, (l, t)) in loose.iter().zip(&tight).enumerate() {
        let (l, t) = (l.as_ref().unwrap(), t.as_ref().unwrap());
        assert_eq!(l.dof, t.dof, "point {i}");
        let change = (l.damping - t.damping).abs() / t.damping.abs();
        assert!(change <= 0.5e-3, "point {i}: {} against {}", l.damping, t.damping);
        carried += matches!(l.check, TrimCheck::Carried { .. }) as usize;
        assert!(matches!(t.check, TrimCheck::Own { drift: None }), "point {i}: {:?}", t.check);
    }
    // The last point of the row checks with its own bound.
    assert!(matches!(loose[49].as_ref().unwrap().check, TrimCheck::Own { .. }));
    assert!(carried >= 30, "{carried} of 50 carried");
}
