//! The rotor model against the reference values of docs/model.md §6 (an independent
//! implementation, DOP853 at rtol 1e-12) and against finite differences of its own nonlinear right-hand side.

use floquet_lab::model::blade::{Blade, Variant};
use floquet_lab::model::params::RotorParams;
use floquet_lab::model::trim::{self, TrimError, TrimMode};

/// |x − ref| ≤ ½·10^(1−6)·|ref|: at least six significant figures (the paper's eq. 14).
fn six_figures(x: f64, reference: f64, what: &str) {
    let rel = (x - reference).abs() / reference.abs();
    assert!(rel <= 5e-6, "{what}: {x} against {reference} (relative error {rel:.2e})");
}

fn close(x: f64, reference: f64, tol: f64, what: &str) {
    assert!((x - reference).abs() <= tol, "{what}: {x} against {reference} (difference {:.2e})", (x - reference).abs());
}

fn untrimmed(mu: f64) -> RotorParams {
    RotorParams { mu, th0: 0.2, lam: 0.05, wz: 1.4, ..RotorParams::default() }
}

/// A small deterministic generator, so the "random" states are the same on every run.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn check_jacobian(blade: &Blade, rng: &mut Lcg, what: &str) {
    for _ in 0..50 {
        let psi = rng.range(0.0, std::f64::consts::TAU);
        let y = [rng.range(-0.3, 0.3), rng.range(-0.1, 0.1), rng.range(-0.3, 0.3), rng.range(-0.1, 0.1)];
        let (f, j) = blade.rhs_and_jacobian(psi, &y);
        let f2 = blade.rhs(psi, &y);
        for c in 0..4 {
            assert!((f[c] - f2[c]).abs() <= 1e-14 * (1.0 + f2[c].abs()), "{what}: rhs_and_jacobian and rhs disagree: {f:?} vs {f2:?}");
        }
        for c in 0..4 {
            let h = 1e-6;
            let (mut yp, mut ym) = (y, y);
            yp[c] += h;
            ym[c] -= h;
            let (fp, fm) = (blade.rhs(psi, &yp), blade.rhs(psi, &ym));
            for r in 0..2 {
                let fd = (fp[2 + r] - fm[2 + r]) / (2.0 * h);
                let scale = 1.0 + j[r][c].abs();
                assert!(
                    (fd - j[r][c]).abs() <= 1e-7 * scale,
                    "{what}: ∂F{}/∂y{} = {} but finite differences give {fd} at ψ = {psi}, y = {y:?}",
                    r + 2,
                    c,
                    j[r][c]
                );
            }
        }
    }
}

#[test]
fn jacobian_matches_finite_differences_at_random_states() {
    let mut rng = Lcg(20261213);
    for variant in [Variant::Exact, Variant::Small] {
        for case in 0..6 {
            let p = RotorParams {
                mu: rng.range(0.0, 0.5),
                th0: rng.range(0.0, 0.3),
                thc: rng.range(-0.05, 0.05),
                ths: rng.range(-0.05, 0.05),
                thtw: rng.range(-0.2, 0.0),
                lam: rng.range(0.0, 0.08),
                kb: if case % 2 == 1 { rng.range(-0.5, 0.5) } else { 0.0 },
                kz: if case % 2 == 1 { rng.range(-0.5, 0.5) } else { 0.0 },
                bref: rng.range(-0.05, 0.05),
                rc: if case >= 3 { rng.range(0.1, 1.0) } else { 0.0 },
                cs: rng.range(0.0, 0.1),
                wz: rng.range(0.6, 1.5),
                p: rng.range(1.05, 1.3),
                ..RotorParams::default()
            };
            check_jacobian(&Blade::new(p, variant), &mut rng, &format!("{variant:?} case {case}"));
        }
    }
}

#[test]
fn elastic_coupling_at_r1_rotates_the_springs_with_pitch() {
    // docs/model.md §2: at R = 1 (no pitch coupling) the stiffness is the spring pair rotated
    // by the pitch angle, K_βζ = −(k_ζ − k_β) sin θ cos θ.
    let p = RotorParams { rc: 1.0, p: 1.15, wz: 1.4, th0: 0.3, mu: 0.0, kb: 0.0, kz: 0.0, ..RotorParams::default() };
    let (kb, kz) = (p.p * p.p - 1.0, p.wz * p.wz);
    let blade = Blade::new(p.clone(), Variant::Exact);
    let bare = Blade::new(RotorParams { rc: 0.0, ..p.clone() }, Variant::Exact);
    // The spring part of ∂β″/∂ζ is the difference between the coupled and uncoupled blades.
    let y = [0.0; 4];
    let (_, j1) = blade.rhs_and_jacobian(0.0, &y);
    let (_, j0) = bare.rhs_and_jacobian(0.0, &y);
    let th: f64 = 0.3;
    let k_bz = -(kz - kb) * th.sin() * th.cos();
    close(-(j1[0][1] - j0[0][1]), k_bz, 1e-12, "K_βζ at R = 1");
    let k_bb = kb * th.cos().powi(2) + kz * th.sin().powi(2);
    close(-(j1[0][0] - j0[0][0]) + kb, k_bb, 1e-12, "K_ββ at R = 1");
}

#[test]
fn hover_orbit_and_loads_match_reference() {
    let tr = trim::trim(&untrimmed(0.0), Variant::Exact, TrimMode::Fixed).unwrap();
    let y0 = tr.shooting.y0;
    six_figures(y0[0], 6.283852203935e-02, "β*(0)");
    six_figures(y0[1], 3.146120133272e-03, "ζ*(0)");
    assert!(y0[2].abs() < 1e-12 && y0[3].abs() < 1e-12, "hover rates should vanish: {y0:?}");
    six_figures(tr.loads.beta0, 0.06283852, "β0");
    six_figures(tr.loads.zeta0, 0.00314612, "ζ0");
    six_figures(tr.loads.ct_sigma, 0.13000189, "C_T/σ");
}

#[test]
fn forward_flight_orbit_and_loads_match_reference() {
    let tr = trim::trim(&untrimmed(0.4), Variant::Exact, TrimMode::Fixed).unwrap();
    let reference = [-9.776610609158e-02, -5.861596893322e-03, 7.030740713116e-02, -2.939220650650e-02];
    for c in 0..4 {
        six_figures(tr.shooting.y0[c], reference[c], &format!("y*(0)[{c}]"));
    }
    let l = tr.loads;
    six_figures(l.beta0, 0.07862297, "β0");
    six_figures(l.beta1c, -0.16681133, "β1c");
    six_figures(l.beta1s, 0.04408956, "β1s");
    six_figures(l.zeta0, -0.00124337, "ζ0");
    six_figures(l.ct_sigma, 0.17249341, "C_T/σ");
    // Quoted to four figures only.
    close(l.ch_sigma, 3.380e-02, 5e-6, "C_H/σ");
    // The Fourier series reproduces the integrated orbit.
    assert!(tr.orbit.truncation_error < 1e-12, "truncation error {}", tr.orbit.truncation_error);
    assert!(tr.orbit.harmonics >= 4 && tr.orbit.harmonics < 40, "harmonics {}", tr.orbit.harmonics);
}

#[test]
fn small_variant_orbit_matches_reference() {
    let tr = trim::trim(&untrimmed(0.4), Variant::Small, TrimMode::Fixed).unwrap();
    let reference = [-9.681449140304e-02, -5.749447489029e-03, 7.149417889136e-02, -2.889715311030e-02];
    for c in 0..4 {
        six_figures(tr.shooting.y0[c], reference[c], &format!("small y*(0)[{c}]"));
    }
}

#[test]
fn moment_propulsive_trim_matches_reference() {
    let base = RotorParams { mu: 0.2, wz: 1.4, ..RotorParams::default() };
    let tr = trim::trim(&base, Variant::Exact, TrimMode::MomentPropulsive).unwrap();
    six_figures(tr.th0, 0.1380545612, "θ0");
    six_figures(tr.thc, 0.0125973975, "θc");
    six_figures(tr.ths, -0.0615855292, "θs");
    six_figures(tr.lam, 0.0212909176, "λ");
    let reference = [4.429285101742e-02, 2.092809803846e-03, 1.178373244831e-03, 4.476608029252e-04];
    for c in 0..4 {
        six_figures(tr.shooting.y0[c], reference[c], &format!("trimmed y*(0)[{c}]"));
    }
    // The conditions hold.
    close(tr.loads.ct_sigma, 0.1, 1e-10, "C_T/σ");
    close(tr.loads.beta1c, 0.0, 1e-10, "β1c");
    close(tr.loads.beta1s, 0.0, 1e-10, "β1s");
    // Hover: λ from momentum is exactly √(C_T/2).
    let hover = trim::trim(&RotorParams { mu: 0.0, ..base }, Variant::Exact, TrimMode::MomentPropulsive).unwrap();
    six_figures(hover.th0, 0.1709595302, "hover θ0");
    six_figures(hover.lam, 0.05, "hover λ");
}

#[test]
fn thrust_trim_meets_its_target_with_cyclic_unchanged() {
    let base = RotorParams { mu: 0.3, th0: 0.15, thc: 0.01, ths: -0.03, lam: 0.03, ct_sigma: 0.08, ..RotorParams::default() };
    let tr = trim::trim(&base, Variant::Exact, TrimMode::Thrust).unwrap();
    close(tr.loads.ct_sigma, 0.08, 1e-10, "C_T/σ");
    assert_eq!((tr.thc, tr.ths, tr.lam), (0.01, -0.03, 0.03));
    assert!(tr.iterations >= 1 && tr.th0 != 0.15);
}

#[test]
fn a_trim_that_does_not_converge_reports_residual_and_iterations() {
    let base = RotorParams { mu: 0.2, ..RotorParams::default() };
    match trim::trim_with_limit(&base, Variant::Exact, TrimMode::MomentPropulsive, 1, None) {
        Err(e @ TrimError::NotConverged { residual, iterations, limit }) => {
            assert_eq!((iterations, limit), (1, 1));
            assert!(residual > 1e-11 && residual.is_finite());
            let msg = e.to_string();
            assert!(msg.contains("residual") && msg.contains("1 iterations"), "{msg}");
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn a_trim_that_leaves_the_range_names_the_control() {
    // A tiny lift slope needs a collective far beyond 0.8 rad for C_T/σ = 0.2.
    let base = RotorParams { a: 0.1, ct_sigma: 0.2, mu: 0.0, ..RotorParams::default() };
    let err = trim::trim(&base, Variant::Exact, TrimMode::Thrust).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("th0") && msg.contains("0.8"), "{msg}");
}
