//! The study: significant figures, references, calibration, the time model, sweeps.

use floquet_lab::api::{FtmConfig, FtmRequest};
use floquet_lab::floquet::Scheme;
use floquet_lab::integrators::Method;
use floquet_lab::analysis::study::run::{run, Setting};
use floquet_lab::analysis::study::sweep::{self, Axis};
use floquet_lab::analysis::study::{self, significant_figures, tables};

#[test]
fn significant_figures_follow_equation_14() {
    // |x − x*|/|x| ≤ ½·10^(1−r)
    assert_eq!(significant_figures(0.0034), 3); // Table 2: 0.0034 → 3 figures
    assert_eq!(significant_figures(0.00052), 3); // 0.00052 ≤ 0.0005? no: 3 figures
    assert_eq!(significant_figures(0.0005), 4);
    assert_eq!(significant_figures(0.005), 3);
    assert_eq!(significant_figures(0.0050001), 2);
    assert_eq!(significant_figures(0.05), 2);
    assert_eq!(significant_figures(4.9e-9), 9);
    assert_eq!(significant_figures(0.0), 17);
    assert_eq!(significant_figures(f64::NAN), 0);
}

fn fitted() -> FtmConfig {
    FtmConfig::preset("paper-fitted").unwrap()
}

#[test]
fn reference_is_cross_checked_and_matches_the_paper_fit() {
    let mut rotor = tables::rotor_of(&fitted()).unwrap();
    let r = study::reference(&mut rotor).unwrap();
    assert_ne!(r.method, r.check_method);
    assert!(r.agreement < 1e-9, "agreement {}", r.agreement);
    let lag = r.exponents[0];
    assert!((lag.re + 0.003531).abs() < 5e-7 && (lag.im - 0.389071).abs() < 5e-7, "{lag:?}");
}

#[test]
fn calibration_reaches_the_target_and_a_looser_setting_does_not() {
    let mut rotor = tables::rotor_of(&fitted()).unwrap();
    let r = study::reference(&mut rotor).unwrap();
    for (m, scheme) in [(Method::Dopri5, Scheme::SinglePass), (Method::Rk4, Scheme::NPass)] {
        for target in [3u32, 5] {
            let c = study::calibrate(&mut rotor, m, scheme, &r, target).unwrap();
            assert!(c.figures >= target, "{m}: {} figures at {:?}", c.figures, c.setting);
            // Independently: rerun at the setting and measure again.
            let again = run(&mut rotor, m, scheme, c.setting).unwrap();
            let acc = study::accuracy(&again.exponents, &again.multipliers, &again.phi, &r);
            assert!(acc.min_figures >= target);
            // A setting twice as loose (or with 30% fewer steps) misses the target: the
            // calibration found the edge, not just any passing setting.
            let looser = match c.setting {
                Setting::Tol(t) => Setting::Tol(t * 3.0),
                Setting::Steps(k) => Setting::Steps((k as f64 * 0.7) as u64),
            };
            let l = run(&mut rotor, m, scheme, looser).unwrap();
            let la = study::accuracy(&l.exponents, &l.multipliers, &l.phi, &r);
            assert!(la.min_figures < target, "{m} {target}: looser {looser:?} still gives {} figures", la.min_figures);
            // Robust as returned: every point of its own grid over the next two decades
            // (tol/10^(k/4) or K·2^(k/4), k = 1..8) reaches the target too.
            assert!(!c.at_bound, "{m} {target}: {:?} is not the loosest setting searched", c.setting);
            for k in 1..=8 {
                let tighter = match c.setting {
                    Setting::Tol(t) => Setting::Tol(t * 10f64.powf(-(k as f64) / 4.0)),
                    Setting::Steps(n) => Setting::Steps((n as f64 * 2f64.powf(k as f64 / 4.0)).round() as u64),
                };
                let tr = run(&mut rotor, m, scheme, tighter).unwrap();
                let ta = study::accuracy(&tr.exponents, &tr.multipliers, &tr.phi, &r);
                assert!(ta.min_figures >= target, "{m} {target}: {tighter:?}, tighter than {:?}, gives {} figures", c.setting, ta.min_figures);
            }
        }
    }
}

/// A calibration whose loosest setting already passes says so: Magnus-4 on the hover rotor
/// (constant A, so one step is exact) is at the bound with one step, and a Table 2 with it
/// never names it the cheapest method.
#[test]
fn calibration_reports_the_edge_of_its_search() {
    let hover = FtmConfig::preset("hover").unwrap();
    let mut rotor = tables::rotor_of(&hover).unwrap();
    let r = study::reference(&mut rotor).unwrap();
    let c = study::calibrate(&mut rotor, Method::Magnus4, Scheme::SinglePass, &r, 3).unwrap();
    assert!(c.at_bound && c.setting == Setting::Steps(1), "{:?}, at_bound {}", c.setting, c.at_bound);
    assert!(c.figures >= 10, "one Magnus step of a constant A gives {} figures", c.figures);
    let d = study::calibrate(&mut rotor, Method::Dopri5, Scheme::SinglePass, &r, 3).unwrap();
    assert!(!d.at_bound, "{:?}", d.setting);
    let t = tables::table2(&hover, &[Method::Magnus4, Method::Dopri5], 3).unwrap();
    let cell = t.rows[0].single.as_ref().unwrap();
    assert!(cell.at_bound);
    let bound = t.findings.iter().find(|f| f.starts_with("At the bound")).expect("a finding names the at-bound cells");
    assert!(bound.contains("magnus4 single pass"), "{bound}");
    for f in t.findings.iter().filter(|f| f.starts_with("Cheapest") || f.starts_with("Fewest")) {
        assert!(!f.contains("magnus4"), "an at-bound setting presented as the cheapest: {f}");
    }
}

/// The time model's formulas against the paper's equations (12) and (13) written out for
/// n blades, and the count it rests on: at equal steps single pass evaluates A(ψ) N times
/// less often than N-pass. Times are injected, not measured (no test asserts on a clock).
#[test]
fn time_model_follows_equations_12_and_13() {
    use floquet_lab::analysis::study::timemodel::{general, hamming_npass, hamming_single, OpTimes};
    let ops = OpTimes { add: 1.3e-9, mul: 1.7e-9 };
    let (tau, sigma) = (2.9e-6, 37.0);
    for n in 1..=5usize {
        let big_n = 4 * n;
        let n2 = (n * n) as f64;
        // eq. (13): σ[2τ_s + 96n²(3a + μ)]
        let eq13 = sigma * (2.0 * tau + 96.0 * n2 * (3.0 * ops.add + ops.mul));
        let ours = hamming_single(sigma, big_n, tau, &ops);
        assert!((ours - eq13).abs() <= 1e-15 * eq13, "n = {n}: {ours} vs eq. 13 {eq13}");
        // eq. (12): σ[8nτ_N + 96n²(3a + μ)], σ steps per column; ours takes the column sum Nσ.
        let eq12 = sigma * (8.0 * n as f64 * tau + 96.0 * n2 * (3.0 * ops.add + ops.mul));
        let ours = hamming_npass(big_n as f64 * sigma, big_n, tau, &ops);
        assert!((ours - eq12).abs() <= 1e-15 * eq12, "n = {n}: {ours} vs eq. 12 {eq12}");
    }
    // T = F·(τ − τ_P) + E·τ_P + S·D·κ: 120 right-hand sides of 2 µs (0.5 µs of it the
    // product) and 20 steps over 16 components at 5 ns; A formed at each (the paper's
    // E·τ + S·D·κ) or at half of them.
    assert!((general(120, 120, 20, 16, 2e-6, 0.5e-6, 5e-9) - 2.416e-4).abs() < 1e-18);
    assert!((general(60, 120, 20, 16, 2e-6, 0.5e-6, 5e-9) - 1.516e-4).abs() < 1e-18);
    // The counts behind single/N-pass < 1: RK4 at 64 steps, N = 4.
    let mut rotor = tables::rotor_of(&fitted()).unwrap();
    let single = run(&mut rotor, Method::Rk4, Scheme::SinglePass, Setting::Steps(64)).unwrap();
    let npass = run(&mut rotor, Method::Rk4, Scheme::NPass, Setting::Steps(64)).unwrap();
    // Four right-hand sides a step, A at two new times of them (the midpoint twice, the end
    // shared with the next step) and at each integration's start.
    assert_eq!((single.stats.rhs_evaluations, single.stats.a_evaluations), (4 * 64, 2 * 64 + 1));
    assert_eq!((npass.stats.rhs_evaluations, npass.stats.a_evaluations), (4 * 4 * 64, 4 * (2 * 64 + 1)), "N-pass counts are summed over the N = 4 columns");
    assert_eq!(npass.stats.steps, 4 * single.stats.steps);
}

#[test]
fn sharded_sweep_merges_to_the_whole_sweep() {
    let base = FtmRequest { preset: Some("paper-nearest".into()), ..FtmRequest::default() };
    let axes = vec![Axis { param: "mu".into(), from: 0.0, to: 0.5, points: 7 }];
    let whole = sweep::sweep(&base, axes.clone()).unwrap();
    let mut pts = Vec::new();
    for i in 0..3 {
        for idx in sweep::shard_indices(7, i, 3) {
            pts.push(sweep::point(&base, &axes, idx));
        }
    }
    let merged = sweep::assemble(axes.clone(), pts.clone()).unwrap();
    // The whole sweep warm-starts each trim from its neighbours, the shards' points start
    // cold: the same orbits to the shooting tolerance, so the same exponents to rounding.
    for (a, b) in whole.points.iter().zip(&merged.points) {
        let (ea, eb) = (a.exponents.as_ref().unwrap(), b.exponents.as_ref().unwrap());
        assert_eq!(ea.len(), eb.len());
        for (x, y) in ea.iter().zip(eb) {
            assert!((x.re - y.re).abs() < 1e-11 && (x.im - y.im).abs() < 1e-11, "{ea:?} vs {eb:?}");
        }
    }
    pts.pop();
    assert!(sweep::assemble(axes, pts).is_err(), "a missing shard point must be an error");
}

#[test]
fn modes_are_followed_through_the_branch_cut() {
    // The lag frequency passes 0.5/rev (ωζ from 1.3 to 1.7): Im η wraps from +0.5 to −0.5 on
    // the principal branch, but a followed mode stays continuous.
    let base = FtmRequest { preset: Some("paper-nearest".into()), ..FtmRequest::default() };
    let axes = vec![Axis { param: "wz".into(), from: 1.3, to: 1.7, points: 21 }];
    let s = sweep::sweep(&base, axes).unwrap();
    let t = s.tracked.unwrap();
    assert_eq!(s.failed, 0);
    let mut wrapped = false;
    for m in &t.modes {
        for w in m.windows(2) {
            let (a, b) = (w[0].unwrap(), w[1].unwrap());
            assert!((a.im - b.im).abs() < 0.05 && (a.re - b.re).abs() < 0.01, "jump {a:?} → {b:?}");
            if a.im.abs() > 0.5 || b.im.abs() > 0.5 {
                wrapped = true;
            }
        }
    }
    assert!(wrapped, "the sweep should carry a mode past ±½");
}

#[test]
fn a_failed_sweep_point_is_marked_and_the_rest_complete() {
    // ωζ = 1 at μ = 0.4 puts the lag mode in 1/rev resonance: no periodic orbit.
    let base = FtmRequest { preset: Some("paper-nearest".into()), ..FtmRequest::default() };
    let axes = vec![Axis { param: "wz".into(), from: 0.9, to: 1.1, points: 3 }];
    let s = sweep::sweep(&base, axes).unwrap();
    assert_eq!(s.failed, 1);
    assert!(s.points[1].error.as_ref().unwrap().contains("orbit"));
    assert!(s.points[0].margin.is_some() && s.points[2].margin.is_some());
}

#[test]
fn two_parameter_map_finds_the_flap_lag_instability() {
    // In hover the flap-lag coupling destabilises the lag mode when ωζ nears p = 1.15.
    let base = FtmRequest { preset: Some("hover".into()), ..FtmRequest::default() };
    let axes = vec![
        Axis { param: "mu".into(), from: 0.0, to: 0.1, points: 2 },
        Axis { param: "wz".into(), from: 0.9, to: 1.5, points: 13 },
    ];
    let s = sweep::sweep(&base, axes).unwrap();
    let map = s.map.unwrap();
    let row = &map[0];
    assert!(row.iter().any(|m| m.unwrap() > 0.0), "no unstable point: {row:?}");
    assert!(row.first().unwrap().unwrap() < 0.0 && row.last().unwrap().unwrap() < 0.0);
}

/// The paper-nearest rotor at θ0 = `th0`, otherwise its preset.
fn nearest_at(th0: f64) -> FtmRequest {
    let mut r = FtmRequest { preset: Some("paper-nearest".into()), ..FtmRequest::default() };
    r.params.insert("th0".into(), th0);
    r
}

#[test]
fn the_lag_frequency_locks_at_half_per_rev_and_both_branches_are_followed() {
    // θ0 from 0.50 to 0.65: the lag frequency reaches ½/rev near 0.555 and leaves it near
    // 0.585; in between its multipliers are real and negative with two dampings.
    let axes = vec![Axis { param: "th0".into(), from: 0.50, to: 0.65, points: 16 }];
    let s = sweep::sweep(&nearest_at(0.5), axes).unwrap();
    let t = s.tracked.unwrap();
    assert_eq!(t.locked.len(), 1, "{:?}", t.locked);
    let l = &t.locked[0];
    assert_eq!((l.first, l.last, l.at), (6, 8, 0.5), "{l:?}");
    assert!((l.from - 0.56).abs() < 1e-12 && (l.to - 0.58).abs() < 1e-12);
    let [a, b] = l.modes;
    for i in 0..16 {
        let (ea, eb) = (t.modes[a][i].unwrap(), t.modes[b][i].unwrap());
        // Each point's multipliers, independently of the tracking: inside, two real negative
        // ones of different magnitude; outside, none.
        let mults = &s.points[i].exponents.as_ref().unwrap();
        let halves = mults.iter().filter(|e| (e.im.abs() - 0.5).abs() < 1e-12).count();
        if (6..=8).contains(&i) {
            assert_eq!(halves, 2, "point {i}: {mults:?}");
            assert!(ea.re > eb.re + 1e-3, "point {i}: branches {ea:?} {eb:?} not apart");
        } else {
            assert_eq!(halves, 0, "point {i}: {mults:?}");
            assert!((ea.re - eb.re).abs() < 1e-9 && (ea.im + eb.im).abs() < 1e-9, "point {i}: not a pair");
        }
    }
}

#[test]
fn no_locking_is_reported_where_no_pair_turns_real() {
    let axes = vec![Axis { param: "th0".into(), from: 0.40, to: 0.50, points: 6 }];
    let t = sweep::sweep(&nearest_at(0.4), axes).unwrap().tracked.unwrap();
    assert!(t.locked.is_empty(), "{:?}", t.locked);
}

#[test]
fn a_locked_pair_is_named_by_the_subspace_it_spans() {
    // θ0 = 0.58: the lag pair is locked (two real negative multipliers). One eigenvector
    // alone has more than half its magnitude in flap states, but together the two span the
    // lag subspace: an orthonormal basis of their span has most of its weight in lag states.
    let cfg = FtmConfig::from_request(&nearest_at(0.58)).unwrap();
    let r = floquet_lab::api::run_ftm(&cfg).unwrap();
    let reals: Vec<_> = r.modes.iter().filter(|m| !m.pair).collect();
    assert_eq!(reals.len(), 2);
    assert!(reals.iter().all(|m| m.dof == "lag" && m.multiplier.re < 0.0), "{reals:?}");
    assert!(reals.iter().any(|m| m.flap_share > 0.5), "the case this test is for: {reals:?}");
    let phi = nalgebra::DMatrix::from_row_slice(4, 4, &r.ftm);
    let mut basis = Vec::new();
    for m in &reals {
        // The null space of Φ − ρI by SVD: the right singular vector of the smallest value.
        let svd = (&phi - nalgebra::DMatrix::identity(4, 4) * m.multiplier.re).svd(true, true);
        let k = svd.singular_values.imin();
        assert!(svd.singular_values[k] < 1e-10);
        basis.push(svd.v_t.unwrap().row(k).transpose());
    }
    let q = nalgebra::DMatrix::from_columns(&basis).qr().q();
    let flap: f64 = [0, 2].iter().map(|&i| q.row(i).norm_squared()).sum::<f64>() / 2.0;
    assert!(flap < 0.5, "subspace flap share {flap}");
}

#[test]
fn identical_blades_lock_together_one_interval_with_a_copy_per_blade() {
    for (preset, n) in [("paper-3-blade", 3), ("paper-5-blade", 5)] {
        let mut base = FtmRequest { preset: Some(preset.into()), ..FtmRequest::default() };
        base.params.insert("th0".into(), 0.5);
        let axes = vec![Axis { param: "th0".into(), from: 0.5, to: 0.65, points: 16 }];
        let t = sweep::sweep(&base, axes).unwrap().tracked.unwrap();
        assert_eq!(t.locked.len(), 1, "{preset}: {:?}", t.locked);
        let l = &t.locked[0];
        assert_eq!(l.copies.len(), n, "{preset}: {l:?}");
        // Each copy pairs the two branches: the first less damped, the two apart.
        let mid = (l.first + l.last) / 2;
        let re = |m: usize| t.modes[m][mid].unwrap().re;
        for [a, b] in &l.copies {
            assert!(re(*a) > re(*b) + 1e-3 && (re(*a) - re(l.modes[0])).abs() < 1e-7 && (re(*b) - re(l.modes[1])).abs() < 1e-7, "{preset}: {l:?} {} {}", re(*a) - re(l.modes[0]), re(*b) - re(l.modes[1]));
        }
        let all: std::collections::HashSet<usize> = l.copies.iter().flatten().copied().collect();
        assert_eq!(all.len(), 2 * n, "{preset}: a mode in two copies: {l:?}");
    }
}

#[test]
fn a_sweep_starting_or_lying_inside_the_locked_interval() {
    // From inside: the interval starts at the first point; over the whole range: open.
    let from_inside = vec![Axis { param: "th0".into(), from: 0.565, to: 0.65, points: 10 }];
    let t = sweep::sweep(&nearest_at(0.565), from_inside).unwrap().tracked.unwrap();
    assert_eq!(t.locked.len(), 1, "{:?}", t.locked);
    assert!(t.locked[0].first == 0 && !t.locked[0].open && t.locked[0].last >= 1);
    let inside = vec![Axis { param: "th0".into(), from: 0.561, to: 0.579, points: 4 }];
    let t = sweep::sweep(&nearest_at(0.561), inside).unwrap().tracked.unwrap();
    assert_eq!(t.locked.len(), 1, "{:?}", t.locked);
    assert!(t.locked[0].open && t.locked[0].first == 0 && t.locked[0].last == 3 && t.locked[0].at == 0.5);
}

#[test]
fn an_overdamped_pair_in_hover_is_real_and_positive_not_locked_at_a_half() {
    // Hover has constant coefficients: a soft lag (ωζ = 0.6) with enough lag damping (cs)
    // turns aperiodic, positive real multipliers: reported with at = 0, never at ½.
    let mut base = FtmRequest { preset: Some("hover".into()), ..FtmRequest::default() };
    base.params.insert("wz".into(), 0.6);
    let axes = vec![Axis { param: "cs".into(), from: 0.0, to: 2.0, points: 11 }];
    let s = sweep::sweep(&base, axes).unwrap();
    let t = s.tracked.unwrap();
    assert_eq!(t.locked.len(), 1, "{:?}", t.locked);
    assert_eq!(t.locked[0].at, 0.0);
    let last = s.points.last().unwrap().exponents.as_ref().unwrap();
    assert!(last.iter().filter(|e| e.im.abs() < 1e-12).count() >= 2, "{last:?}");
}
