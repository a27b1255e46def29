//! The trim's first-order bound on the exponent error (docs/trim.md) against exponent
//! changes measured by re-running the FTM with deliberately perturbed orbits and controls,
//! the accuracy-driven trim (`trim_figures`) against the tightest trim, for uncoupled
//! blades and for blades coupled by dynamic inflow (§5, also perturbing the inflow's thrust),
//! and harmonic balance (src/model/harmonic.rs, the orbit solver of the looser trims, §6)
//! against the tightest Newton-shooting orbit (DOP853 at 1e-13, residual 1e-12).

use floquet_lab::api::{self, ApiError, FtmConfig, FtmRequest};
use floquet_lab::bound::{self, ExponentBound};
use floquet_lab::floquet::{self, Scheme};
use floquet_lab::integrators::{Method, Options};
use floquet_lab::model::harmonic;
use floquet_lab::model::orbit::{Accuracy, FourierOrbit};
use floquet_lab::model::trim::{self, Trim, TrimMode};
use floquet_lab::model::inflow::{Coupling, InflowModel};
use floquet_lab::model::{AEval, Blade, EvalMode, Rotor, RotorParams, Variant};
use floquet_lab::floquet::spectrum::C64;

/// One blade of the paper-fitted rotor at μ = 0.3 under `mode`.
fn config(mode: TrimMode) -> FtmConfig {
    let mut c = FtmConfig::preset("paper-fitted").unwrap();
    c.blades = 1;
    c.trim = mode;
    c.params.mu = 0.3;
    c
}

fn tight_trim(cfg: &FtmConfig) -> Trim {
    trim::trim_to(&cfg.params, cfg.variant, cfg.trim, trim::TRIM_MAX_ITER, None, None, &Accuracy::TIGHT).unwrap()
}

/// Exponents of one blade about `orbit` at the controls of `p`, A(ψ) by dual numbers
/// (no series), DOP853 at 1e-12: an FTM independent of the bound's RK4 revolution.
fn exponents(p: &RotorParams, orbit: FourierOrbit) -> Vec<C64> {
    let mut rotor = Rotor::new_dual(Blade::new(p.clone(), Variant::Exact), orbit, 1, EvalMode::Sparse);
    let opts = Options { rtol: 1e-12, atol: 1e-12, ..Options::default() };
    let f = floquet::ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &opts).unwrap();
    api::spectrum(&f.phi, f.n).unwrap().0
}

fn nearest(list: &[C64], e: C64) -> usize {
    let d = |x: &C64| (x.re - e.re).hypot(x.im - e.im);
    (0..list.len()).min_by(|&a, &b| d(&list[a]).total_cmp(&d(&list[b]))).unwrap()
}

/// |Δη| for each of the bound's exponents: its nearest in `base`, and that one's nearest
/// in `moved`.
fn changes(bound: &ExponentBound, base: &[C64], moved: &[C64]) -> Vec<f64> {
    bound
        .exponents
        .iter()
        .map(|&e| {
            let b = base[nearest(base, e)];
            let m = moved[nearest(moved, b)];
            (m.re - b.re).hypot(m.im - b.im)
        })
        .collect()
}

/// Orbit errors of size δ = 1e-6 in one state component and one harmonic at a time (the
/// mean, cos ψ, sin ψ, sin 2ψ of β, ζ, β′, ζ′): every exponent of `b` moves by at most
/// S_orbit·δ (1 % slack for the second order); the largest fraction of it reached.
fn orbit_perturbations(b: &ExponentBound, base: &[C64], orbit0: &FourierOrbit, moved_of: impl Fn(FourierOrbit) -> Vec<C64>) -> f64 {
    let delta = 1e-6;
    let mut closest = 0.0f64;
    for c in 0..4 {
        for (k, sine) in [(0, false), (1, false), (1, true), (2, true)] {
            let mut orbit = orbit0.clone();
            if orbit.harmonics < k {
                // An orbit without that harmonic (hover) gets it, at zero.
                orbit.harmonics = k;
                for v in orbit.a.iter_mut().chain(orbit.b.iter_mut()) {
                    v.resize(k + 1, 0.0);
                }
            }
            if sine {
                orbit.b[c][k] += delta;
            } else {
                orbit.a[c][k] += delta;
            }
            let moved = moved_of(orbit);
            for (i, d) in changes(b, base, &moved).iter().enumerate() {
                let limit = b.orbit_coefficients[i] * delta;
                assert!(*d <= 1.01 * limit, "component {c}, harmonic {k} (sin {sine}): exponent {i} moved {d:.3e} > bound {limit:.3e}");
                closest = closest.max(d / limit);
            }
        }
    }
    closest
}

/// Orbit errors of size δ, one state component and one harmonic at a time: every change is
/// within S_orbit·δ (first order, 1 % slack for the second-order part), and the worst of
/// them reaches at least a thirtieth of it (the bound is not vacuous).
#[test]
fn orbit_errors_stay_within_the_bound_and_approach_it() {
    let cfg = config(TrimMode::Fixed);
    let tr = tight_trim(&cfg);
    let p = tr.params(&cfg.params);
    let blade = Blade::new(p.clone(), Variant::Exact);
    let b = bound::bound(&blade, &tr, 0.0).unwrap();
    let base = exponents(&p, tr.orbit.clone());
    let closest = orbit_perturbations(&b, &base, &tr.orbit, |o| exponents(&p, o));
    println!("orbit perturbations of 1e-6: the worst reaches {closest:.3} of the bound");
    assert!(closest >= 1.0 / 30.0, "the worst perturbation reaches only {closest:.3e} of the bound");
}

/// The same with 3 blades (33 RK4 steps, 11 a blade passage) and 5 (where the blade
/// multipliers of the shift classes ±2, which the 3-state inflow does not reach, repeat in
/// Φ(2π) in hover and nearly repeat at μ = 0.3: the bound takes the passage operator's eigenpairs, whose eigenvalues stay simple).
#[test]
fn coupled_orbit_errors_stay_within_the_bound_for_3_and_5_blades() {
    for (preset, blades) in [(PRESET, 3), (PRESET, 5), ("inflow-4-blade-hover", 5)] {
        let c = coupled_case_of(FtmConfig { blades, ..FtmConfig::preset(preset).unwrap() });
        let closest = orbit_perturbations(&c.bound, &c.base, &c.tr.orbit, |o| coupled_exponents(&c.cfg, &c.p, o, c.model.clone()));
        println!("{preset}, {blades} blades: coupled orbit perturbations of 1e-6 reach {closest:.3} of the bound");
        assert!(closest >= 1.0 / 30.0, "{preset}, {blades} blades: the worst perturbation reaches only {closest:.3e} of the bound");
    }
}

/// Control errors of size δ, one unknown at a time (the orbit solved again at the moved
/// controls): the change matches |∂η/∂x_u|·δ from the trim's derivatives to 20 %, for the
/// exponents it moves by more than 1e-3·δ.
#[test]
fn control_errors_match_the_trim_derivatives() {
    let cfg = config(TrimMode::MomentPropulsive);
    let tr = tight_trim(&cfg);
    assert!(tr.iterations > 0, "the trim iterated, so it has derivatives");
    let p = tr.params(&cfg.params);
    let blade = Blade::new(p.clone(), Variant::Exact);
    let b = bound::bound(&blade, &tr, 0.0).unwrap();
    let fixed = |q: &RotorParams| trim::trim_to(q, Variant::Exact, TrimMode::Fixed, 1, None, None, &Accuracy::TIGHT).unwrap();
    let base = exponents(&p, fixed(&p).orbit);
    let delta = 1e-6;
    let mut checked = 0;
    for (u, name) in TrimMode::MomentPropulsive.unknowns().iter().enumerate() {
        let mut q = p.clone();
        q.set(name, q.get(name).unwrap() + delta).unwrap();
        let moved = exponents(&q, fixed(&q).orbit);
        for (i, d) in changes(&b, &base, &moved).iter().enumerate() {
            let predicted = b.control_coefficients[i][u] * delta;
            if predicted > 1e-3 * delta {
                let ratio = d / predicted;
                assert!((0.8..=1.2).contains(&ratio), "{name}: exponent {i} moved {d:.3e}, predicted {predicted:.3e}");
                checked += 1;
            }
        }
    }
    assert!(checked >= 8, "only {checked} exponent-control pairs were large enough to check");
}

/// `cfg` at trim_figures = 3 against its tightest trim (same FTM): solved looser than
/// 1e-7, the bound leaves 3 figures with a factor of 10 on every exponent, and every
/// exponent is within the reported bound of the tightest trim's; (tolerance, bound, the
/// largest change).
fn three_figures_within_the_bound(cfg: &FtmConfig) -> (f64, f64, f64) {
    let tight = api::run_ftm(cfg).unwrap();
    let loose = api::run_ftm(&FtmConfig { trim_figures: Some(3), ..cfg.clone() }).unwrap();
    let b = loose.trim.bound.as_ref().unwrap();
    assert!(loose.trim.tolerance >= 1e-7, "solved to {:e}", loose.trim.tolerance);
    assert_eq!(b.exponents.len(), if cfg.inflow.inflow == floquet_lab::model::inflow::InflowKind::None { 4 } else { tight.exponents.len() });
    for (e, bi) in b.exponents.iter().zip(&b.bounds) {
        assert!(*bi <= 0.5e-3 * e.re.abs(), "bound {bi:.2e} leaves fewer than 3 figures with a factor 10 on Re η = {:.3e}", e.re);
    }
    let mut worst = 0.0f64;
    for e in &loose.exponents {
        let t = tight.exponents[nearest(&tight.exponents, *e)];
        let d = (e.re - t.re).hypot(e.im - t.im);
        worst = worst.max(d);
        assert!(d <= b.bound, "exponent {e:?} is {d:.2e} from the tight trim's, bound {:.2e}", b.bound);
    }
    (loose.trim.tolerance, b.bound, worst)
}

/// A 5-blade moment-propulsive point at 3 figures: its exponents are within the reported
/// bound of the tightest trim's (same FTM), the bound leaves 3 figures with a factor of 10,
/// and the trim was solved looser than the tightest (it did something).
#[test]
fn three_figures_stay_within_the_reported_bound() {
    let mut cfg = config(TrimMode::MomentPropulsive);
    cfg.blades = 5;
    cfg.method = Method::Hamming;
    cfg.tol = Some(1e-6);
    let (tol, bound, worst) = three_figures_within_the_bound(&cfg);
    println!("3 figures: solved to {tol:e}, bound {bound:.2e}, largest change from the tightest trim {worst:.2e}");
}

/// The warm-started sweep of `base` along `axis` at trim_figures = 3 against the same
/// sweep at the tightest trim: every damping value within ½·10⁻³ relative (3 figures with a
/// factor of 10 to spare); the largest relative change.
fn three_figure_sweep_change(base: &FtmRequest, axis: floquet_lab::analysis::study::sweep::Axis) -> f64 {
    use floquet_lab::analysis::study::sweep;
    let k = axis.points;
    let axis = [axis];
    let tight = sweep::points_warm(base, &axis, 0..k);
    let loose = sweep::points_warm_to(base, &axis, 0..k, Some(3));
    let mut worst = 0.0f64;
    for (a, t) in loose.iter().zip(&tight) {
        let (ea, et) = (a.exponents.as_ref().unwrap(), t.exponents.as_ref().unwrap());
        for e in ea {
            let r = et[nearest(et, *e)];
            let rel = (e.re - r.re).abs() / r.re.abs();
            worst = worst.max(rel);
            assert!(rel <= 0.5e-3, "μ = {}: Re η {} against {} (relative {rel:.2e})", a.values[0], e.re, r.re);
        }
    }
    worst
}

/// A warm-started 5-blade moment-propulsive sweep at trim_figures = 3 (Broyden-carried
/// trim Jacobians) gives every damping value of the tightest sweep to 3 figures with a
/// factor of 10 to spare: |Δ Re η| ≤ ½·10⁻³ |Re η|.
#[test]
fn a_three_figure_sweep_keeps_three_figures_of_the_tightest_sweep() {
    use floquet_lab::analysis::study::sweep::Axis;
    let base = FtmRequest {
        preset: Some("paper-fitted".into()),
        blades: Some(5),
        trim: Some("moment-propulsive".into()),
        method: Some("hamming".into()),
        tol: Some(1e-6),
        ..FtmRequest::default()
    };
    let worst = three_figure_sweep_change(&base, Axis { param: "mu".into(), from: 0.2, to: 0.4, points: 9 });
    println!("3-figure sweep: largest relative damping change from the tightest sweep {worst:.2e}");
}

/// trim_figures at 8 and more is the tightest trim to the bit; out of range it is refused
/// by name.
#[test]
fn eight_figures_change_nothing_and_bad_figures_are_refused() {
    let req = FtmRequest { preset: Some("propulsive-trim".into()), tol: Some(1e-8), ..FtmRequest::default() };
    let a = api::run_request(&req).unwrap();
    let cfg = FtmConfig::from_request(&req).unwrap();
    for f in [8, 12] {
        let b = api::run_ftm(&FtmConfig { trim_figures: Some(f), ..cfg.clone() }).unwrap();
        assert_eq!(a.ftm, b.ftm, "trim_figures = {f}");
        assert_eq!(b.trim.tolerance, 1e-12);
    }
    for f in [0, 13] {
        match api::run_ftm(&FtmConfig { trim_figures: Some(f), ..cfg.clone() }) {
            Err(ApiError::Range { field, .. }) => assert_eq!(field, "trim_figures"),
            other => panic!("trim_figures = {f}: {other:?}"),
        }
    }
}

// ---- blades coupled by dynamic inflow (docs/trim.md §5) ----------------------------------

const PRESET: &str = "inflow-4-blade-mu0.3";

fn coupled_config() -> FtmConfig {
    FtmConfig::preset(PRESET).unwrap()
}

fn model(cfg: &FtmConfig, lam: f64, ct: f64) -> InflowModel {
    InflowModel::new(cfg.inflow, cfg.params.mu, lam, ct, cfg.params.sigma).unwrap()
}

/// Exponents of the coupled rotor about `orbit` at the controls of `p` with the inflow
/// operator `m`, A(ψ) and the border by dual numbers (no series), DOP853 at 1e-12 single
/// pass: an FTM independent of the bound's RK4 revolution.
fn coupled_exponents(cfg: &FtmConfig, p: &RotorParams, orbit: FourierOrbit, m: InflowModel) -> Vec<C64> {
    let mut rotor = Rotor::new_dual(Blade::new(p.clone(), Variant::Exact), orbit, cfg.blades, EvalMode::Sparse).with_coupling(Coupling::new(m, cfg.blades));
    rotor.set_a_eval(AEval::Dual);
    assert_eq!(rotor.a_eval(), AEval::Dual);
    let opts = Options { rtol: 1e-12, atol: 1e-12, ..Options::default() };
    let f = floquet::ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &opts).unwrap();
    api::spectrum(&f.phi, f.n).unwrap().0
}

struct Case {
    cfg: FtmConfig,
    tr: Trim,
    p: RotorParams,
    model: InflowModel,
    bound: ExponentBound,
    base: Vec<C64>,
}

fn coupled_case() -> Case {
    coupled_case_of(coupled_config())
}

fn coupled_case_of(cfg: FtmConfig) -> Case {
    assert_eq!(cfg.trim, TrimMode::MomentPropulsive);
    let tr = tight_trim(&cfg);
    assert!(tr.iterations > 0, "the trim iterated, so it has derivatives");
    let p = tr.params(&cfg.params);
    let model = model(&cfg, tr.lam, cfg.params.sigma * tr.loads.ct_sigma);
    let blade = Blade::new(p.clone(), Variant::Exact);
    let bound = bound::coupled_bound(&blade, &tr, &model, cfg.blades, 0.0, 0.0).unwrap();
    assert_eq!(bound.exponents.len(), 4 * cfg.blades + 3);
    let base = coupled_exponents(&cfg, &p, tr.orbit.clone(), model.clone());
    // The bound's RK4 exponents are the FTM's to a few digits (the same system).
    for e in &bound.exponents {
        let b = base[nearest(&base, *e)];
        assert!((e.re - b.re).hypot(e.im - b.im) <= 1e-3 * b.re.hypot(b.im).max(1e-2), "bound's exponent {e:?} against the FTM's {b:?}");
    }
    Case { cfg, tr, p, model, bound, base }
}

/// Orbit errors of size δ, one state component and one harmonic at a time, in every
/// blade's rows and the inflow border at once: every change is within S_orbit·δ (1 %
/// slack for the second order), and the worst reaches at least a thirtieth of it.
#[test]
fn coupled_orbit_errors_stay_within_the_bound_and_approach_it() {
    let c = coupled_case();
    let closest = orbit_perturbations(&c.bound, &c.base, &c.tr.orbit, |o| coupled_exponents(&c.cfg, &c.p, o, c.model.clone()));
    println!("coupled orbit perturbations of 1e-6: the worst reaches {closest:.3} of the bound");
    assert!(closest >= 1.0 / 30.0, "the worst perturbation reaches only {closest:.3e} of the bound");
}

/// Control errors of size δ, one unknown at a time (the orbit solved again at the moved
/// controls; a moved λ moves the inflow operator too, at the same thrust): the change
/// matches |∂η/∂x_u|·δ to 5 % for the exponents it moves by more than 1e-3·δ. And the
/// inflow operator's thrust moved by δ: the change matches |∂η/∂C_T|·δ to 5 %.
#[test]
fn coupled_control_and_thrust_errors_match_the_derivatives() {
    let c = coupled_case();
    let fixed = |q: &RotorParams| trim::trim_to(q, Variant::Exact, TrimMode::Fixed, 1, None, None, &Accuracy::TIGHT).unwrap();
    let delta = 1e-6;
    let mut checked = 0;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (u, name) in TrimMode::MomentPropulsive.unknowns().iter().enumerate() {
        let mut q = c.p.clone();
        q.set(name, q.get(name).unwrap() + delta).unwrap();
        let m = if *name == "lam" { model(&c.cfg, c.tr.lam + delta, c.model.ct) } else { c.model.clone() };
        let moved = coupled_exponents(&c.cfg, &q, fixed(&q).orbit, m);
        for (i, d) in changes(&c.bound, &c.base, &moved).iter().enumerate() {
            let predicted = c.bound.control_coefficients[i][u] * delta;
            if predicted > 1e-3 * delta {
                let ratio = d / predicted;
                assert!((0.95..=1.05).contains(&ratio), "{name}: exponent {i} moved {d:.3e}, predicted {predicted:.3e}");
                (lo, hi) = (lo.min(ratio), hi.max(ratio));
                checked += 1;
            }
        }
    }
    assert!(checked >= 30, "only {checked} exponent-control pairs were large enough to check");
    let dct = 1e-6 * c.model.ct;
    let moved = coupled_exponents(&c.cfg, &c.p, c.tr.orbit.clone(), model(&c.cfg, c.tr.lam, c.model.ct + dct));
    let mut thrust_checked = 0;
    for (i, d) in changes(&c.bound, &c.base, &moved).iter().enumerate() {
        let predicted = c.bound.thrust_coefficients[i] * dct;
        if predicted > 1e-3 * dct {
            let ratio = d / predicted;
            assert!((0.95..=1.05).contains(&ratio), "C_T: exponent {i} moved {d:.3e}, predicted {predicted:.3e}");
            (lo, hi) = (lo.min(ratio), hi.max(ratio));
            thrust_checked += 1;
        }
    }
    assert!(thrust_checked >= 3, "only {thrust_checked} exponents move with the inflow's thrust");
    println!("coupled controls: {checked} pairs, thrust: {thrust_checked} exponents; measured/predicted {lo:.5} to {hi:.5}");
}

/// The coupled 4-blade point at 3 figures: its exponents are within the reported bound of
/// the tightest trim's (same FTM, tight enough to leave the trim's part), the bound leaves 3
/// figures with a factor of 10, and the trim was solved looser than the tightest.
#[test]
fn coupled_three_figures_stay_within_the_reported_bound() {
    let mut cfg = coupled_config();
    cfg.method = Method::Dop853;
    cfg.tol = Some(1e-11);
    let (tol, bound, worst) = three_figures_within_the_bound(&cfg);
    println!("coupled, 3 figures: solved to {tol:e}, bound {bound:.2e}, largest change from the tightest trim {worst:.2e}");
}

/// A warm-started coupled sweep at trim_figures = 3 (Broyden-carried trim Jacobians) gives
/// every damping value of the tightest sweep to 3 figures with a factor of 10 to spare.
#[test]
fn a_coupled_three_figure_sweep_keeps_three_figures_of_the_tightest_sweep() {
    use floquet_lab::analysis::study::sweep::Axis;
    let base = FtmRequest { preset: Some(PRESET.into()), method: Some("dop853".into()), tol: Some(1e-10), ..FtmRequest::default() };
    let worst = three_figure_sweep_change(&base, Axis { param: "mu".into(), from: 0.25, to: 0.35, points: 6 });
    println!("coupled 3-figure sweep: largest relative damping change from the tightest sweep {worst:.2e}");
}

/// Where the bound does not reach, `trim_figures` changes nothing: quasi-steady inflow and
/// fixed controls keep the tightest trim to the bit.
#[test]
fn coupled_cases_without_a_bound_keep_the_tightest_trim() {
    for (inflow, trim_mode) in [("quasi-steady", "moment-propulsive"), ("dynamic", "fixed")] {
        let req = FtmRequest { preset: Some(PRESET.into()), inflow: Some(inflow.into()), trim: Some(trim_mode.into()), tol: Some(1e-8), ..FtmRequest::default() };
        let cfg = FtmConfig::from_request(&req).unwrap();
        let a = api::run_ftm(&cfg).unwrap();
        let b = api::run_ftm(&FtmConfig { trim_figures: Some(3), ..cfg.clone() }).unwrap();
        assert_eq!(a.ftm, b.ftm, "{inflow} {trim_mode}");
        assert_eq!(b.trim.tolerance, 1e-12);
        assert!(b.trim.bound.is_none(), "{inflow} {trim_mode}: a bound where none is derived");
    }
}

/// The tight moment-propulsive trim of one blade at `mu`, and its trimmed parameters.
fn tight_trim_at(mu: f64) -> (RotorParams, Trim) {
    let mut cfg = config(TrimMode::MomentPropulsive);
    cfg.params.mu = mu;
    let tr = tight_trim(&cfg);
    (tr.params(&cfg.params), tr)
}

/// Largest |a(ψ) − b(ψ)| over the four states at 997 azimuths (not the collocation grid).
fn deviation(a: &FourierOrbit, b: &FourierOrbit) -> f64 {
    let mut d = 0.0f64;
    for i in 0..997 {
        let psi = std::f64::consts::TAU * (i as f64 + 0.31) / 997.0;
        let (ya, yb) = (a.eval(psi), b.eval(psi));
        for c in 0..4 {
            d = d.max((ya[c] - yb[c]).abs());
        }
    }
    d
}

/// At the targets of 3 and 6 figures (τ = 1e-6, 1e-9), cold and warm: the orbit is within
/// τ of the tight shooting orbit, and within its own error estimate; the loads within 10 τ.
#[test]
fn orbit_and_loads_match_tight_shooting() {
    for mu in [0.1, 0.3, 0.45] {
        let (p, tr) = tight_trim_at(mu);
        let blade = Blade::new(p.clone(), Variant::Exact);
        for tau in [1e-6, 1e-9] {
            let acc = Accuracy::at(tau);
            let (q, neighbour) = tight_trim_at(mu - 0.01);
            // The neighbour solved by harmonic balance names the grid to start on.
            let solved = harmonic::solve(&Blade::new(q, Variant::Exact), None, &acc, None).unwrap();
            for start in [None, Some(&neighbour.orbit), Some(&solved.orbit)] {
                let hb = harmonic::solve(&blade, start, &acc, None).unwrap();
                if start.is_some_and(|s| s.start_points > 0) {
                    // Started on the predicted grid, and it met τ there: no grid was refined.
                    assert_eq!(hb.points, solved.orbit.start_points, "μ {mu}, τ {tau:e}: the solve did not end on the grid the neighbour named");
                }
                let d = deviation(&hb.orbit, &tr.orbit);
                println!(
                    "μ {mu}, τ {tau:e}, start {}: M {} H {} iterations {} deviation {d:.2e} estimate {:.2e} (defect {:.2e}, ‖L⁻¹‖ {:.2} {:.2})",
                    start.map_or("rest", |s| if s.start_points > 0 { "harmonic balance" } else { "shot" }),
                    hb.points,
                    hb.orbit.harmonics,
                    hb.iterations,
                    hb.orbit.truncation_error,
                    hb.defect,
                    hb.inverse_norm[0],
                    hb.inverse_norm[1]
                );
                assert!(d <= tau, "μ {mu}, τ {tau:e}: the orbit is {d:.2e} from the tight one");
                assert!(d <= hb.orbit.truncation_error, "μ {mu}, τ {tau:e}: deviation {d:.2e} above the estimate {:.2e}", hb.orbit.truncation_error);
                let (l, t) = (hb.loads, tr.loads);
                for (name, a, b) in [
                    ("ct_sigma", l.ct_sigma, t.ct_sigma),
                    ("ch_sigma", l.ch_sigma, t.ch_sigma),
                    ("cy_sigma", l.cy_sigma, t.cy_sigma),
                    ("beta0", l.beta0, t.beta0),
                    ("beta1c", l.beta1c, t.beta1c),
                    ("beta1s", l.beta1s, t.beta1s),
                    ("zeta0", l.zeta0, t.zeta0),
                ] {
                    assert!((a - b).abs() <= 10.0 * tau, "μ {mu}, τ {tau:e}: {name} {a} against {b}");
                }
            }
        }
    }
}

/// The exponents of a blade about the harmonic-balance orbit at the tight controls are within
/// the first-order bound of docs/trim.md (orbit error = the harmonic-balance estimate) of the
/// tight orbit's, and that bound leaves 3 (resp. 6) figures with a factor of 10.
#[test]
fn exponents_stay_within_the_bound() {
    let (p, tr) = tight_trim_at(0.3);
    let blade = Blade::new(p.clone(), Variant::Exact);
    let base = exponents(&p, tr.orbit.clone());
    for (figures, tau) in [(3, 1e-6), (6, 1e-9)] {
        let hb = harmonic::solve(&blade, None, &Accuracy::at(tau), None).unwrap();
        // The trim with its orbit replaced: no shooting residual, no control error.
        let mut t = tr.clone();
        t.orbit = hb.orbit.clone();
        t.shooting.residual = 0.0;
        t.residual = 0.0;
        t.accuracy = Accuracy::at(tau);
        let b = bound::bound(&blade, &t, 0.0).unwrap();
        let moved = exponents(&p, hb.orbit.clone());
        let need = 0.5 * 10f64.powi(-figures);
        let mut worst = 0.0f64;
        for (e, bi) in b.exponents.iter().zip(&b.bounds) {
            assert!(*bi <= need * e.re.abs(), "{figures} figures: bound {bi:.2e} on Re η = {:.3e}", e.re);
            let (x, y) = (base[nearest(&base, *e)], moved[nearest(&moved, *e)]);
            let d = (x.re - y.re).hypot(x.im - y.im);
            worst = worst.max(d / bi);
            assert!(d <= *bi, "{figures} figures: exponent {x:?} moved {d:.2e} > bound {bi:.2e}");
        }
        println!("{figures} figures: bound {:.2e}, largest change / bound {worst:.3}", b.bound);
    }
}

/// The RK4 monodromy matrix about a harmonic-balance orbit (what the looser trims difference
/// for ∂M/∂x_u) against the tightest shooting's DOP853 monodromy matrix, and its differences
/// in θ0 against the shooting's: both within 0.2 % of the largest entry.
#[test]
fn harmonic_balance_monodromy_matches_shooting() {
    let (p, tr) = tight_trim_at(0.3);
    let acc = Accuracy::at(1e-6);
    let solve = |q: &RotorParams| {
        let blade = Blade::new(q.clone(), Variant::Exact);
        let hb = harmonic::solve(&blade, None, &acc, None).unwrap();
        let sh = floquet_lab::model::orbit::shoot(&blade, tr.shooting.y0, None).unwrap();
        (harmonic::monodromy(&blade, &hb.orbit).unwrap(), sh.monodromy)
    };
    let (m_hb, m_sh) = solve(&p);
    let step = 1e-4;
    let mut q = p.clone();
    q.th0 += step;
    let (d_hb, d_sh) = solve(&q);
    let scale = m_sh.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let dm: Vec<(f64, f64)> = (0..16).map(|i| ((d_hb[i] - m_hb[i]) / step, (d_sh[i] - m_sh[i]) / step)).collect();
    let dscale = dm.iter().fold(0.0f64, |a, v| a.max(v.1.abs()));
    let err = (0..16).fold(0.0f64, |a, i| a.max((m_hb[i] - m_sh[i]).abs())) / scale;
    let derr = dm.iter().fold(0.0f64, |a, v| a.max((v.0 - v.1).abs())) / dscale;
    println!("monodromy: relative error {err:.2e}, of ∂M/∂θ0 {derr:.2e}");
    assert!(err <= 2e-3 && derr <= 2e-3, "monodromy {err:.2e}, derivative {derr:.2e}");
}

/// At the 1/rev lag resonance (ωζ = 1, where shooting finds no orbit, tests/study.rs)
/// harmonic balance fails with an orbit error, and so does the 3-figure trim (which then
/// tries shooting), not a panic or NaN.
#[test]
fn harmonic_balance_reports_a_resonance() {
    let mut cfg = FtmConfig::preset("paper-nearest").unwrap();
    cfg.params.wz = 1.0;
    let blade = Blade::new(cfg.params.clone(), cfg.variant);
    assert!(harmonic::solve(&blade, None, &Accuracy::at(1e-6), None).is_err());
    match api::run_ftm(&FtmConfig { trim_figures: Some(3), ..cfg.clone() }) {
        Err(e) => assert!(e.to_string().contains("orbit"), "{e}"),
        Ok(r) => panic!("a 3-figure trim at the 1/rev resonance gave exponents {:?}", &r.exponents[..2]),
    }
}

/// Near the resonance (ωζ = 1.01) harmonic balance from rest diverges and shooting does not:
/// the 3-figure trim falls back to shooting, and its exponents are within its reported bound
/// of the tightest trim's.
#[test]
fn a_trim_where_harmonic_balance_fails_falls_back_to_shooting() {
    let mut cfg = FtmConfig::preset("paper-nearest").unwrap();
    cfg.params.wz = 1.01;
    let blade = Blade::new(cfg.params.clone(), cfg.variant);
    match harmonic::solve(&blade, None, &Accuracy::at(1e-6), None) {
        Err(e) => assert!(e.to_string().contains("harmonic balance"), "{e}"),
        Ok(h) => panic!("harmonic balance converged ({} points)", h.points),
    }
    let tight = api::run_ftm(&cfg).unwrap();
    let loose = api::run_ftm(&FtmConfig { trim_figures: Some(3), ..cfg.clone() }).unwrap();
    let b = loose.trim.bound.as_ref().unwrap();
    assert!(loose.trim.tolerance > 1e-12, "solved to {:e}", loose.trim.tolerance);
    for e in &loose.exponents {
        let t = tight.exponents[nearest(&tight.exponents, *e)];
        let d = (e.re - t.re).hypot(e.im - t.im);
        assert!(d <= b.bound, "exponent {e:?} is {d:.2e} from the tight trim's, bound {:.2e}", b.bound);
    }
}

/// The report names the orbit's solver: harmonic balance at 3 figures, Newton shooting at
/// the tightest trim and where harmonic balance fails (ωζ = 1.01 from rest, as above), none
/// for the classic flap equation.
#[test]
fn the_report_names_the_orbit_solver() {
    use floquet_lab::model::orbit::OrbitSolver;
    let solver = |preset: &str, wz: Option<f64>, figures: Option<u32>| {
        let mut req = FtmRequest { preset: Some(preset.into()), tol: Some(1e-8), ..FtmRequest::default() };
        if let Some(w) = wz {
            req.params.insert("wz".into(), w);
        }
        let r = api::run_ftm(&FtmConfig { trim_figures: figures, ..FtmConfig::from_request(&req).unwrap() }).unwrap();
        (r.trim.orbit_solver, r.trim.shooting_residual)
    };
    let (hb, hb_res) = solver("paper-fitted", None, Some(3));
    assert_eq!(hb, Some(OrbitSolver::HarmonicBalance));
    assert_eq!(hb_res, 0.0);
    let (tight, tight_res) = solver("paper-fitted", None, None);
    assert_eq!(tight, Some(OrbitSolver::Shooting));
    assert!(tight_res > 0.0 && tight_res < 1e-12, "{tight_res}");
    // From rest at ωζ = 1.01 harmonic balance fails (above) and the trim's orbit is shot.
    let mut cfg = FtmConfig::preset("paper-nearest").unwrap();
    cfg.params.wz = 1.01;
    let tr = trim::trim_to(&cfg.params, cfg.variant, TrimMode::Fixed, 40, None, None, &Accuracy::at(1e-6)).unwrap();
    assert_eq!(tr.orbit_solver(), Some(OrbitSolver::Shooting));
    cfg.params.wz = 1.4;
    let tr = trim::trim_to(&cfg.params, cfg.variant, TrimMode::Fixed, 40, None, None, &Accuracy::at(1e-6)).unwrap();
    assert_eq!(tr.orbit_solver(), Some(OrbitSolver::HarmonicBalance));
    assert_eq!(solver("classic-flap", None, Some(3)).0, None);
}

/// Shooting without the variational equations (the chord method, measured in the bench's
/// "Orbit solvers"): from the neighbouring point's monodromy it reaches the tight orbit's
/// y*(0) to the target, in at least 2 revolutions (the neighbour's start is not the orbit); a chord matrix that does not
/// contract (3·I: each step moves y(0) the wrong way) is an error, not an orbit.
#[test]
fn chord_shooting_converges_from_a_neighbour_and_refuses_a_bad_chord() {
    use floquet_lab::model::orbit::shoot_chord;
    for mu in [0.1, 0.3, 0.45] {
        let (p, tr) = tight_trim_at(mu);
        let (_, neighbour) = tight_trim_at(mu - 0.01);
        let blade = Blade::new(p, Variant::Exact);
        for tau in [1e-6, 1e-9] {
            let acc = Accuracy::at(tau);
            let (c, loads) = shoot_chord(&blade, neighbour.shooting.y0, &neighbour.shooting.monodromy, &acc, None).unwrap();
            let d = c.y0.iter().zip(&tr.shooting.y0).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            println!("μ {mu}, τ {tau:e}: {} revolutions, {} steps, residual {:.1e}, |y0 − y*0| {d:.1e}", c.iterations, c.steps, c.residual);
            assert!(c.residual < acc.shoot_tol, "μ {mu}: residual {:.1e}", c.residual);
            // The fixed point's error is the residual amplified by (M − I)⁻¹ (‖·‖ of a few here).
            assert!(d < 10.0 * tau, "μ {mu}, τ {tau:e}: y0 is {d:.1e} from the tight orbit's");
            assert!((loads.ct_sigma - tr.loads.ct_sigma).abs() < 10.0 * tau, "μ {mu}: C_T/σ {} against {}", loads.ct_sigma, tr.loads.ct_sigma);
            assert!(c.iterations >= 2, "μ {mu}: a neighbour's start is not the orbit");
        }
        let mut bad = [0.0; 16];
        for i in 0..4 {
            bad[5 * i] = 3.0;
        }
        assert!(shoot_chord(&blade, neighbour.shooting.y0, &bad, &Accuracy::at(1e-9), None).is_err(), "μ {mu}: a chord 3·I gave an orbit");
    }
}
