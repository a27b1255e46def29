//! Multiblade coordinates and mode names (src/floquet/multiblade.rs, docs/model.md): whirls built by
//! hand and named against the motion they make in the fixed frame, the eigenspaces of
//! identical uncoupled blades split into their multiblade patterns, and the shares' sums.
//! The coupled hover names against the constant-coefficient multiblade eigenvalues are in
//! tests/inflow.rs (`hover_exponents_are_the_multiblade_eigenvalues`).

use floquet_lab::api::{self, FtmConfig};
use floquet_lab::floquet::multiblade;
use nalgebra::{Complex, DVector};
use std::f64::consts::{PI, TAU};

/// A pure lag whirl of n blades: blade k moves as Re u e^{i(Ωψ + 2πmk/n)}. Returns the
/// eigenvector at ψ = 0 and Im η of its multiplier e^{2πiΩ}, both for the member with
/// Im ≥ 0 of the conjugate pair (as `spectrum::modes` sees them).
fn whirl(n: usize, omega: f64, m: i32) -> (DVector<Complex<f64>>, f64) {
    let mut v = DVector::from_element(4 * n, Complex::new(0.0, 0.0));
    for k in 0..n {
        let p = Complex::from_polar(1.0, TAU * (m as f64) * k as f64 / n as f64);
        v[4 * k + 1] = p;
        v[4 * k + 3] = p * Complex::new(0.0, omega);
    }
    let l = Complex::from_polar(1.0, TAU * omega);
    if l.im < 0.0 { (v.map(|x| x.conj()), -l.arg() / TAU) } else { (v, l.arg() / TAU) }
}

/// The fixed-frame frequency of the j-th cyclic pair of the real motion
/// ζ_k(ψ) = Re e^{i(Ωψ + 2πmk/n)}: the rate of the phase jφ at which ζ_jc cos jφ + ζ_js sin jφ
/// is largest (φ is the azimuth of the crest), followed over a quarter revolution.
fn tilt_rate(n: usize, omega: f64, m: i32, j: usize) -> f64 {
    let angle = |psi: f64| {
        let (mut c, mut s) = (0.0, 0.0);
        for k in 0..n {
            let pk = psi + TAU * k as f64 / n as f64;
            let z = (omega * psi + TAU * m as f64 * k as f64 / n as f64).cos();
            c += 2.0 / n as f64 * z * (j as f64 * pk).cos();
            s += 2.0 / n as f64 * z * (j as f64 * pk).sin();
        }
        s.atan2(c)
    };
    let (steps, h) = (400, 0.25 * PI / 400.0);
    let mut total = 0.0;
    for i in 0..steps {
        let mut d = angle((i + 1) as f64 * h) - angle(i as f64 * h);
        d -= TAU * (d / TAU).round();
        total += d;
    }
    total / (steps as f64 * h)
}

#[test]
fn whirls_built_by_hand_are_named_by_their_fixed_frame_motion() {
    let mut seen = (0, 0);
    for n in [3usize, 4, 5, 6] {
        for omega in [0.4, -0.4, 0.7, 1.15, -1.15, 1.4] {
            for j in 1..=(n - 1) / 2 {
                for m in [j as i32, -(j as i32)] {
                    let (v, f) = whirl(n, omega, m);
                    // The per-rev frequency a mode of rotating frequency |Ω| is given.
                    let per_rev = omega.abs();
                    let d = multiblade::describe(Some(&v), n, 4, "lag", true, f, per_rev);
                    let rate = tilt_rate(n, omega, m, j);
                    // Progressive: the crest φ runs ahead of the blades (rate / j − 1 > 0).
                    let progressive = rate - j as f64 > 0.0;
                    let sense = if progressive { "progressive" } else { "regressive" };
                    let want = format!("lag {sense} ({j}c/{j}s), {:.2}/rev in the fixed frame", rate.abs());
                    assert_eq!(d.name, want, "n {n}, Ω {omega}, m {m}: tilt rate {rate}");
                    let ff = d.fixed_frame_frequency.unwrap();
                    assert!((ff - rate.abs()).abs() < 1e-9, "n {n}, Ω {omega}, m {m}: {ff} against {rate}");
                    let expected = if progressive { per_rev + j as f64 } else { (per_rev - j as f64).abs() };
                    assert!((ff - expected).abs() < 1e-12);
                    let cyc = d.shares[&format!("lag {j}c")] + d.shares[&format!("lag {j}s")];
                    assert!((cyc - 1.0).abs() < 1e-12, "n {n}: cyclic share {cyc}");
                    if progressive { seen.0 += 1 } else { seen.1 += 1 }
                }
            }
        }
    }
    assert!(seen.0 > 10 && seen.1 > 10, "both senses built: {seen:?}");
}

#[test]
fn collective_and_differential_patterns_are_named() {
    for (n, m, want) in [(4usize, 0i32, "lag collective"), (4, 2, "lag differential"), (6, 3, "lag differential"), (3, 0, "lag collective")] {
        let (v, f) = whirl(n, 0.4, m);
        let d = multiblade::describe(Some(&v), n, 4, "lag", true, f, 0.4);
        assert_eq!(d.name, want);
        assert!(d.fixed_frame_frequency.is_none());
        let key = want.to_string();
        assert!((d.shares[&key] - 1.0).abs() < 1e-12, "{n}: {:?}", d.shares);
    }
}

/// Identical uncoupled blades in hover: each single-blade mode is n-fold, and its eigenspace
/// splits exactly into the multiblade patterns: one collective, one progressive, one
/// regressive (and a differential for even n) each, pure, with fixed-frame ω ± 1.
#[test]
fn uncoupled_hover_modes_split_into_the_multiblade_patterns() {
    for n in [3usize, 4] {
        let mut cfg = FtmConfig::preset("hover").unwrap();
        cfg.blades = n;
        let r = api::run_ftm(&cfg).unwrap();
        for dof in ["flap", "lag"] {
            let ms: Vec<_> = r.modes.iter().filter(|m| m.dof == dof && m.pair).collect();
            assert_eq!(ms.len(), n, "{n} blades, {dof}");
            let mut names: Vec<&str> = ms.iter().map(|m| m.name.split(" (").next().unwrap()).collect();
            names.sort();
            let mut want = vec![format!("{dof} collective"), format!("{dof} progressive"), format!("{dof} regressive")];
            if n == 4 {
                want.push(format!("{dof} differential"));
            }
            want.sort();
            assert_eq!(names, want, "{n} blades");
            for m in &ms {
                // The whole vector (flap and lag alike) in the named pattern.
                let pattern = if m.name.contains("collective") { ["collective", "collective"] } else if m.name.contains("differential") { ["differential", "differential"] } else { [" 1c", " 1s"] };
                let share: f64 = m.multiblade.iter().filter(|(k, _)| pattern.iter().any(|p| k.ends_with(p))).map(|(_, v)| v).sum();
                assert!(share > 1.0 - 1e-9, "{n} blades: {} {:?}", m.name, m.multiblade);
                if let Some(ff) = m.fixed_frame_frequency {
                    let want = if m.name.contains("progressive") { m.per_rev + 1.0 } else { (m.per_rev - 1.0).abs() };
                    assert!((ff - want).abs() < 1e-12);
                }
            }
        }
    }
}

/// The shares are the eigenvector's squared norm split up (Parseval): they sum to one, the
/// flap components to the flap share and the inflow components to the inflow share.
#[test]
fn shares_add_up_to_the_eigenvector() {
    for preset in ["inflow-4-blade-mu0.3", "inflow-3-blade-mu0.2", "paper-5-blade"] {
        let r = api::run_ftm(&FtmConfig::preset(preset).unwrap()).unwrap();
        for m in &r.modes {
            let sum: f64 = m.multiblade.values().sum();
            let flap: f64 = m.multiblade.iter().filter(|(k, _)| k.starts_with("flap")).map(|(_, v)| v).sum();
            let inflow: f64 = m.multiblade.iter().filter(|(k, _)| k.starts_with("inflow")).map(|(_, v)| v).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{preset} {}: {sum}", m.name);
            if r.repeat_error.is_none() {
                assert!((flap - m.flap_share).abs() < 1e-9, "{preset} {}: {flap} against {}", m.name, m.flap_share);
                assert!((inflow - m.inflow_share).abs() < 1e-9, "{preset} {}: {inflow}", m.name);
            }
            assert!(!m.name.is_empty());
        }
        let inflow_modes: usize = r.modes.iter().filter(|m| m.name.starts_with("inflow")).map(|m| if m.pair { 2 } else { 1 }).sum();
        assert_eq!(inflow_modes, if preset.starts_with("inflow") { 3 } else { 0 }, "{preset}");
    }
}

#[test]
fn a_single_blade_is_flap_or_lag() {
    let r = api::run_ftm(&FtmConfig::preset("paper-1-blade").unwrap()).unwrap();
    for m in &r.modes {
        assert_eq!(m.name, m.dof);
        assert!(m.multiblade.is_empty());
    }
}
