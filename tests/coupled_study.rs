//! The study beyond the paper (src/analysis/study/coupled.rs) on the four-blade rotor coupled by
//! dynamic inflow: every calibrated setting reaches its figures against the reference case
//! of tests/data/inflow_cases.json (an independent implementation, to 12 digits, tighter
//! than three figures by nine orders); the cyclic multipliers equal the full revolution's;
//! the nonzeros are the arrowhead's and the block diagonal's.

use floquet_lab::api::FtmConfig;
use floquet_lab::integrators::Method;
use floquet_lab::model::inflow::InflowKind;
use floquet_lab::floquet::spectrum::C64;
use floquet_lab::analysis::study::coupled::{self, coupled_study, SCHEMES};
use serde_json::Value;

/// The reference exponents of the case `mu0.3_n4` (the preset's rotor).
fn reference_case() -> Vec<C64> {
    let v: Value = serde_json::from_str(include_str!("data/inflow_cases.json")).unwrap();
    let case = v["cases"].as_array().unwrap().iter().find(|c| c["name"] == "mu0.3_n4").unwrap().clone();
    case["exponents"].as_array().unwrap().iter().map(|p| C64 { re: p[0].as_f64().unwrap(), im: p[1].as_f64().unwrap() }).collect()
}

/// The largest relative damping error of `got` against `want`, the sets paired greedily by
/// increasing distance (imaginary parts modulo 1).
fn worst_damping_error(got: &[C64], want: &[C64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let d = |x: &C64, y: &C64| {
        let di = x.im - y.im;
        (x.re - y.re).hypot(di - di.round())
    };
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (i, x) in got.iter().enumerate() {
        for (j, y) in want.iter().enumerate() {
            cand.push((d(x, y), i, j));
        }
    }
    cand.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut ug, mut uw, mut worst) = (vec![false; got.len()], vec![false; want.len()], 0.0f64);
    for (_, i, j) in cand {
        if !ug[i] && !uw[j] {
            ug[i] = true;
            uw[j] = true;
            worst = worst.max((got[i].re - want[j].re).abs() / want[j].re.abs());
        }
    }
    worst
}

#[test]
fn calibrated_settings_reach_three_figures_and_cyclic_equals_the_full_revolution() {
    let methods = [Method::Dopri5, Method::Dop853, Method::Hamming, Method::Rk4];
    let s = coupled_study(&coupled::config(), &methods, 3).unwrap();
    assert_eq!((s.blades, s.n), (4, 19));
    let want = reference_case();
    // Three figures (eq. 14): |x − x*|/|x*| ≤ ½·10^(1−3).
    let bound = 0.5e-2;
    let mut cells = 0;
    for r in &s.rows {
        assert!(r.errors.is_empty(), "{}: {:?}", r.method, r.errors);
        assert_eq!(r.cells.len(), SCHEMES.len(), "{}: a scheme is missing", r.method);
        for c in &r.cells {
            let e = worst_damping_error(&c.exponents, &want);
            println!("{} {}: {} ({} figures) damping error {e:.2e} against the reference case, the study's {:.2e}", r.method, c.scheme, c.setting.describe(), c.figures, c.max_damping_rel_error);
            assert!(c.figures >= 3, "{} {}: {} figures", r.method, c.scheme, c.figures);
            assert!(e <= bound, "{} {}: damping error {e:e} against the reference case", r.method, c.scheme);
            // The study's own error (against its DOP853 reference) is the same to far below it.
            assert!((e - c.max_damping_rel_error).abs() < 1e-7, "{} {}: {e:e} against the study's {:e}", r.method, c.scheme, c.max_damping_rel_error);
            cells += 1;
        }
    }
    assert_eq!(cells, 16);
    assert!(s.cyclic_multiplier_difference < 1e-10, "cyclic against full: {:e}", s.cyclic_multiplier_difference);
    // Over one passage a fixed-step method takes a quarter of the revolution's steps (rounded up).
    let rk4 = s.rows.iter().find(|r| r.method == "rk4").unwrap();
    let steps = |scheme: &str| rk4.cells.iter().find(|c| c.scheme == scheme).unwrap().stats.clone();
    let (full, cyc) = (steps("single-pass"), steps("cyclic"));
    assert_eq!(cyc.steps, full.steps.div_ceil(4), "rk4: {} steps over the revolution, {} over a passage", full.steps, cyc.steps);
    // RK4's stages 2 and 3 share the midpoint and a step's first stage the last one's end:
    // A at two new times a step, and once at the start.
    assert_eq!((full.a_evaluations, cyc.a_evaluations), (2 * full.steps + 1, 2 * cyc.steps + 1), "RK4 evaluates A twice a step");
}

#[test]
fn sparseness_is_counted_and_an_uncoupled_rotor_is_refused() {
    let s = coupled_study(&coupled::config(), &[Method::Rk4], 2).unwrap();
    // The arrowhead: 28n + 9 nonzeros (docs/inflow.md); the block diagonal: 10 per blade.
    assert_eq!((s.sparseness.n, s.sparseness.nonzeros), (19, 28 * 4 + 9));
    assert_eq!((s.sparseness.uncoupled_n, s.sparseness.uncoupled_nonzeros), (16, 40));
    for c in &s.rows[0].cells {
        let cols = if c.scheme == "single-pass" || c.scheme == "cyclic" { 19 } else { 1 };
        assert_eq!(c.product_flops_sparse, c.stats.rhs_evaluations * 121 * cols);
        assert_eq!(c.product_flops_full, c.stats.rhs_evaluations * 361 * cols);
    }
    assert!(s.findings.iter().any(|f| f.contains("121 nonzeros of 361 (33.5 %)") && f.contains("40 of 256 (15.6 %)")), "{:?}", s.findings);
    let mut plain = coupled::config();
    plain.inflow.inflow = InflowKind::None;
    let e = coupled_study(&plain, &[Method::Rk4], 3).unwrap_err().to_string();
    assert!(e.contains("inflow"), "{e}");
    let paper = FtmConfig::preset("paper-4-blade").unwrap();
    assert!(coupled_study(&paper, &[Method::Rk4], 3).is_err());
}
