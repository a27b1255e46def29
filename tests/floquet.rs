//! FTM engine: exponents against docs/model.md §6, the schemes and evaluation modes against
//! each other, hover against expm(2πA), the blade repetition and Liouville's identity.

use floquet_lab::api::{self, FtmConfig, FtmReport};
use floquet_lab::floquet::{self, Scheme};
use floquet_lab::integrators::{LinearOde, Method, Options};
use floquet_lab::model::{EvalMode, Variant};
use floquet_lab::floquet::spectrum::C64;
use nalgebra::DMatrix;

fn run(preset: &str, f: impl FnOnce(&mut FtmConfig)) -> FtmReport {
    let mut c = FtmConfig::preset(preset).unwrap();
    c.tol = Some(1e-12);
    f(&mut c);
    api::run_ftm(&c).unwrap()
}

/// The upper-sign exponents of the first two pairs (lag first, then flap).
fn pairs(r: &FtmReport) -> Vec<C64> {
    r.exponents.iter().copied().filter(|e| e.im > 0.0).collect()
}

/// Six significant figures in the sense of the paper's eq. (14), on real and imaginary
/// parts separately.
fn assert_exponent(got: C64, re: f64, im: f64, what: &str) {
    for (x, r, part) in [(got.re, re, "Re"), (got.im, im, "Im")] {
        let rel = (x - r).abs() / r.abs();
        assert!(rel <= 5e-6, "{what} {part}: {x} against {r} (relative {rel:.2e})");
    }
}

#[test]
fn paper_nearest_exponents_to_six_figures() {
    let r = run("paper-nearest", |_| {});
    let p = pairs(&r);
    assert_eq!(p.len(), 2);
    assert_exponent(p[0], -0.00377861, 0.40361663, "lag");
    assert_exponent(p[1], -0.30810225, 0.10462472, "flap");
    // Multipliers to ten digits as quoted.
    let m = &r.multipliers;
    assert!((m[0].re + 0.8028741142).abs() < 1e-9 && (m[0].im - 0.5558951997).abs() < 1e-9, "{m:?}");
    assert!((m[2].re - 0.1142272843).abs() < 1e-9 && (m[2].im - 0.0881731497).abs() < 1e-9, "{m:?}");
    // Σ Re η = ⟨tr A⟩.
    let sum: f64 = r.exponents.iter().map(|e| e.re).sum();
    assert!((sum + 0.62376172).abs() < 5e-9, "Σ Re η = {sum}");
    assert!((r.trace_integral / std::f64::consts::TAU + 0.62376172).abs() < 5e-9);
    assert!(r.liouville_error <= 1e-10, "Liouville {}", r.liouville_error);
    assert_eq!(r.modes[0].dof, "lag");
    assert_eq!(r.modes[1].dof, "flap");
    assert!((r.modes[0].per_rev - 1.40361663).abs() < 1e-6);
    assert!((r.modes[1].per_rev - 1.10462472).abs() < 1e-6);
}

#[test]
fn other_reference_cases_to_six_figures() {
    let h = run("hover", |_| {});
    let p = pairs(&h);
    assert_exponent(p[0], -0.00154867, 0.40009043, "hover lag");
    assert_exponent(p[1], -0.31598212, 0.10917902, "hover flap");
    let s = run("paper-nearest", |c| c.variant = Variant::Small);
    let p = pairs(&s);
    assert_exponent(p[0], -0.00353821, 0.38897765, "small lag");
    assert_exponent(p[1], -0.31170114, 0.11172299, "small flap");
    let t = run("propulsive-trim", |_| {});
    let p = pairs(&t);
    assert_exponent(p[0], -0.00092286, 0.40074267, "trimmed lag");
    assert_exponent(p[1], -0.31394391, 0.10554003, "trimmed flap");
    let t0 = run("propulsive-trim", |c| c.params.mu = 0.0);
    let p = pairs(&t0);
    assert_exponent(p[0], -0.00167947, 0.39957388, "trimmed hover lag");
    assert_exponent(p[1], -0.31549034, 0.10839566, "trimmed hover flap");
    // The fitted case is quoted to six decimals (docs/model.md §7).
    let f = run("paper-fitted", |_| {});
    let p = pairs(&f);
    for (got, want) in [(p[0], (-0.003531, 0.389071)), (p[1], (-0.308187, 0.107021))] {
        assert!((got.re - want.0).abs() < 5e-7 && (got.im - want.1).abs() < 5e-7, "fitted {got:?} vs {want:?}");
    }
}

#[test]
fn classic_flap_equation_exponents() {
    for (mu, im) in [(0.0, 0.106727), (0.4, 0.094564)] {
        let r = run("classic-flap", |c| c.params.mu = mu);
        assert_eq!(r.n, 2);
        assert_exponent(pairs(&r)[0], -0.3125, im, &format!("classic μ = {mu}"));
    }
    let r = run("classic-flap", |c| c.params.mu = 1.0);
    let mut re: Vec<f64> = r.exponents.iter().map(|e| e.re).collect();
    re.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert!(r.exponents.iter().all(|e| e.im.abs() < 1e-12 || (e.im.abs() - 0.5).abs() < 1e-12));
    assert!((re[0] + 0.465373).abs() < 5e-7 && (re[1] + 0.159627).abs() < 5e-7, "{re:?}");
}

#[test]
fn hover_ftm_equals_expm_of_2pi_a() {
    let cfg = FtmConfig { tol: Some(1e-12), ..FtmConfig::preset("hover").unwrap() };
    let (mut rotor, _, _) = api::build_rotor(&cfg).unwrap();
    let r = api::run_ftm(&cfg).unwrap();
    rotor.eval_a(0.0);
    let mut a = vec![0.0; 16];
    rotor.dense_a(&mut a);
    // A is constant in hover: check it really is.
    rotor.eval_a(1.234);
    let mut a2 = vec![0.0; 16];
    rotor.dense_a(&mut a2);
    for i in 0..16 {
        assert!((a[i] - a2[i]).abs() < 1e-12, "A varies in hover: {} vs {}", a[i], a2[i]);
    }
    let e = (DMatrix::from_row_slice(4, 4, &a) * std::f64::consts::TAU).exp();
    for i in 0..4 {
        for j in 0..4 {
            let d = (r.ftm[i * 4 + j] - e[(i, j)]).abs();
            assert!(d < 1e-10, "Φ[{i},{j}] = {} but expm gives {} (difference {d:.2e})", r.ftm[i * 4 + j], e[(i, j)]);
        }
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn single_pass_equals_n_pass_and_full_equals_sparse() {
    for blades in [1usize, 3] {
        let mut base = FtmConfig::preset("paper-nearest").unwrap();
        base.blades = blades;
        base.tol = Some(1e-12);
        let mut results = Vec::new();
        for scheme in [Scheme::SinglePass, Scheme::NPass] {
            for eval in [EvalMode::Sparse, EvalMode::Full] {
                let c = FtmConfig { scheme, eval, ..base.clone() };
                results.push((scheme, eval, api::run_ftm(&c).unwrap()));
            }
        }
        let sp = &results[0].2.ftm;
        // Full and sparse differ only in the order of floating additions.
        assert!(max_diff(sp, &results[1].2.ftm) < 1e-12, "single pass: full vs sparse");
        assert!(max_diff(&results[2].2.ftm, &results[3].2.ftm) < 1e-12, "n-pass: full vs sparse");
        // The schemes take different steps (one control for all columns, or one per
        // column); at rtol 1e-12 they agree to the integration error.
        let d = max_diff(sp, &results[2].2.ftm);
        assert!(d < 1e-10, "{blades} blades: single pass vs N-pass differ by {d:.2e}");
        // A is evaluated at most once a right-hand side (stages at one time share it), in
        // every column of N-pass.
        let (s1, sn) = (&results[0].2.stats.counts, &results[2].2.stats.counts);
        assert!(s1.a_evaluations <= s1.rhs_evaluations && 2 * s1.a_evaluations > s1.rhs_evaluations, "{s1:?}");
        assert!(sn.a_evaluations <= sn.rhs_evaluations && 2 * sn.a_evaluations > sn.rhs_evaluations, "{sn:?}");
        assert!(sn.a_evaluations > (4 * blades as u64 - 1) * s1.a_evaluations / 2, "N-pass should cost ~N times the A evaluations");
    }
}

#[test]
fn three_four_five_blades_repeat_the_single_blade_set() {
    let single = run("paper-nearest", |c| c.tol = Some(1e-13));
    let one = pairs(&single);
    for n in [3usize, 4, 5] {
        let r = run("paper-nearest", |c| {
            c.blades = n;
            c.tol = Some(1e-13);
        });
        assert_eq!(r.n, 4 * n);
        assert_eq!(r.exponents.len(), 4 * n);
        let rep = r.repeat_error.unwrap();
        assert!(rep < 1e-10, "{n} blades: repeat error {rep:.2e}");
        // Each exponent is one of the single-blade set, to the integration error.
        for e in &r.exponents {
            let d = one.iter().map(|o| (o.re - e.re).hypot(o.im - e.im.abs())).fold(f64::INFINITY, f64::min);
            assert!(d < 1e-9, "{n} blades: exponent {e:?} is {d:.2e} from the single-blade set");
        }
        assert_eq!(r.nonzeros, 10 * n);
        assert!(r.liouville_error <= 1e-10, "{n} blades: Liouville {:.2e}", r.liouville_error);
    }
}

#[test]
fn repeat_check_sees_a_broken_blade() {
    // Perturb one diagonal block of a correct 3-blade FTM: the check must notice.
    let r = run("paper-nearest", |c| c.blades = 3);
    let mut phi = r.ftm.clone();
    let n = r.n;
    phi[5 * n + 5] += 1e-3;
    let (exps, _) = api::spectrum(&phi, n).unwrap();
    let rep = floquet_lab::floquet::spectrum::repeat_error(&phi, n, 3, &exps).unwrap();
    assert!(rep > 1e-5, "repeat error {rep:.2e} missed a perturbed block");
}

#[test]
fn liouville_certificate_at_tight_tolerance_and_loose() {
    let tight = run("paper-fitted", |_| {});
    assert!(tight.liouville_error <= 1e-10, "{}", tight.liouville_error);
    assert!(tight.trace_integral_error < 1e-13);
    // A loose RK4 run violates it measurably: the certificate can fail.
    let loose = run("paper-fitted", |c| {
        c.method = Method::Rk4;
        c.tol = None;
        c.steps = Some(16);
    });
    assert!(loose.liouville_error > 1e-5, "{}", loose.liouville_error);
}

#[test]
fn fourier_orbit_ftm_matches_the_shooting_monodromy() {
    // Cross-check: the linear FTM with A from the Fourier orbit against the
    // variational equation integrated together with the nonlinear orbit.
    let cfg = FtmConfig { tol: Some(1e-12), ..FtmConfig::preset("paper-nearest").unwrap() };
    let (mut rotor, tr, _) = api::build_rotor(&cfg).unwrap();
    let opts = Options::with_tol(Method::Dopri5, 1e-12);
    let f = floquet::ftm(&mut rotor, Method::Dopri5, Scheme::SinglePass, &opts).unwrap();
    let d = max_diff(&f.phi, &tr.shooting.monodromy);
    assert!(d < 1e-9, "Fourier FTM vs shooting monodromy: {d:.2e}");
}

#[test]
fn rk4_converges_at_fourth_order_on_the_ftm() {
    let reference = run("paper-nearest", |c| c.tol = Some(1e-13));
    let err = |k: u64| {
        let r = run("paper-nearest", |c| {
            c.method = Method::Rk4;
            c.tol = None;
            c.steps = Some(k);
        });
        max_diff(&r.ftm, &reference.ftm)
    };
    let (e1, e2) = (err(64), err(128));
    let order = (e1 / e2).log2();
    assert!((order - 4.0).abs() < 0.3, "observed order {order:.2} ({e1:.2e} → {e2:.2e})");
}

#[test]
fn counts_are_consistent() {
    let r = run("paper-nearest", |c| c.tol = Some(1e-8));
    let s = &r.stats.counts;
    // Dormand-Prince: 6 evaluations per attempted step, plus the first and the start-step probe.
    assert_eq!(s.rhs_evaluations, 6 * (s.steps + s.rejected) + 2);
    let k = run("paper-nearest", |c| {
        c.method = Method::Rk4;
        c.tol = None;
        c.steps = Some(100);
        c.scheme = Scheme::NPass;
    });
    assert_eq!(k.stats.counts.steps, 400);
    assert_eq!(k.stats.counts.rhs_evaluations, 1600);
    // Two new times a step (RK4's midpoint serves stages 2 and 3, a step's end the next
    // step's first stage) and each column's start.
    assert_eq!(k.stats.counts.a_evaluations, 2 * 400 + 4);
}

#[test]
fn block_scheme_gives_the_single_pass_ftm() {
    // Uncoupled blades: Φ is block-diagonal, and integrating only the diagonal blocks
    // (N·4 components) gives the single-pass FTM, for a general method and for one that
    // uses A itself (Magnus), in both evaluation modes.
    for (method, tol, steps) in [(Method::Dopri5, Some(1e-12), None), (Method::Magnus6, None, Some(400))] {
        let mut base = FtmConfig::preset("paper-nearest").unwrap();
        base.blades = 3;
        base.method = method;
        base.tol = tol;
        base.steps = steps;
        let single = api::run_ftm(&base).unwrap();
        for eval in [EvalMode::Sparse, EvalMode::Full] {
            let block = api::run_ftm(&FtmConfig { scheme: Scheme::Block, eval, ..base.clone() }).unwrap();
            let d = max_diff(&single.ftm, &block.ftm);
            assert!(d < 1e-10, "{method} {eval:?}: block vs single pass differ by {d:.2e}");
            // The off-diagonal blocks are exact zeros.
            let n = block.n;
            for i in 0..n {
                for j in 0..n {
                    if i / 4 != j / 4 {
                        assert_eq!(block.ftm[i * n + j], 0.0);
                    }
                }
            }
            assert!(block.liouville_error < 1e-9, "{method}: Liouville {}", block.liouville_error);
        }
    }
}

#[test]
fn liouville_is_met_by_an_ftm_whose_damping_is_wrong() {
    // RK4 with 16 steps a revolution: det Φ within 1e-2 of e^{∫tr A} (Σ Re η nearly right),
    // while the least damped mode's damping is more than 10 % off DOP853 at 1e-12. The check is
    // necessary, not a certificate of accuracy (README, the Learn view).
    let coarse = run("paper-nearest", |c| {
        c.method = Method::Rk4;
        c.steps = Some(16);
        c.tol = None;
    });
    let tight = run("paper-nearest", |c| {
        c.method = Method::Dop853;
        c.tol = Some(1e-12);
    });
    let least = |r: &FtmReport| r.exponents.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    let (d, d_ref) = (least(&coarse), least(&tight));
    assert!(coarse.liouville_error < 1e-2, "Liouville error {}", coarse.liouville_error);
    assert!(tight.liouville_error < 1e-10, "{}", tight.liouville_error);
    assert!(((d - d_ref) / d_ref).abs() > 0.10, "damping {d} against {d_ref}");
    let sum = |r: &FtmReport| r.exponents.iter().map(|e| e.re).sum::<f64>();
    assert!(((sum(&coarse) - sum(&tight)) / sum(&tight)).abs() < 2e-3, "Σ Re η {} against {}", sum(&coarse), sum(&tight));
}
