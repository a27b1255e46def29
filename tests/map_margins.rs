//! Stability-map chunks (`study::map::margins`, what the page's map workers run): each point's
//! least damped mode equals that of the same point computed alone from a cold trim, though
//! each trim starts from the previous point's; a point's failure is its own; bad calls are
//! refused with the field named.

use floquet_lab::api::{self, FtmConfig, FtmRequest};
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

#[test]
fn a_map_point_at_the_stability_boundary_decides_as_the_tightest_trim() {
    // The coupled rotor at the kb where DVERK's two steps a passage put its lag mode at zero
    // damping (cyclic, tol 0.0195): its own RK4 exponents are far from zero, so a need
    // measured on them let a 3-figure trim through whose damping had the other sign
    // (docs/trim.md §7). Measured on the FTM's exponents, no loosened trim leaves 3 figures
    // and the point is trimmed to the tightest, as the tight map computes it.
    let req = FtmRequest { preset: Some("inflow-4-blade-mu0.3".into()), method: Some("dverk".into()), scheme: Some("cyclic".into()), tol: Some(0.0195), ..Default::default() };
    let names = ["kb".to_string()];
    let values = [-1.3396387333, -1.3];
    let loose = margins_to(&req, &names, &values, Some(3)).unwrap();
    let tight = margins_to(&req, &names, &values, None).unwrap();
    let (l, t) = (loose[0].as_ref().unwrap(), tight[0].as_ref().unwrap());
    assert!(t.damping.abs() < 1e-12, "the tight damping {} is not at the boundary", t.damping);
    assert_eq!(l.tolerance, t.tolerance, "trimmed to {:e}", l.tolerance);
    assert!((l.damping - t.damping).abs() <= 1e-12, "{} against {}", l.damping, t.damping);
    // Away from the boundary the trim is still loosened, and keeps three figures.
    let (l, t) = (loose[1].as_ref().unwrap(), tight[1].as_ref().unwrap());
    assert!(l.tolerance > 1e-10, "kb −1.3: trimmed to {:e}", l.tolerance);
    assert!((l.damping - t.damping).abs() <= 0.5e-3 * t.damping.abs(), "kb −1.3: {} against {}", l.damping, t.damping);
}

#[test]
fn a_coupled_map_row_at_three_figures_keeps_them_at_every_point() {
    // 50 points of the page's coupled map row (μ 0.2 to 0.3 at the grid's spacing, ωζ 1.2,
    // DVERK cyclic tol 0.0195): each trimmed to what 3 figures of its own FTM's damping need.
    let req = FtmRequest { preset: Some("inflow-4-blade-mu0.3".into()), method: Some("dverk".into()), scheme: Some("cyclic".into()), tol: Some(0.0195), ..Default::default() };
    let names = ["mu".to_string(), "wz".to_string()];
    let values: Vec<f64> = (0..50).flat_map(|i| [0.2 + 0.2 * i as f64 / 99.0, 1.2]).collect();
    let loose = margins_to(&req, &names, &values, Some(3)).unwrap();
    let tight = margins_to(&req, &names, &values, None).unwrap();
    let mut loosened = 0;
    for (i, (l, t)) in loose.iter().zip(&tight).enumerate() {
        let (l, t) = (l.as_ref().unwrap(), t.as_ref().unwrap());
        assert_eq!(l.dof, t.dof, "point {i}");
        let change = (l.damping - t.damping).abs() / t.damping.abs();
        assert!(change <= 0.5e-3, "point {i}: {} against {}", l.damping, t.damping);
        loosened += (l.tolerance > 1e-12) as usize;
    }
    // Most trims are loosened (else the row tests nothing of the need).
    assert!(loosened >= 40, "{loosened} of 50 loosened");
}
