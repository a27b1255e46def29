//! Floquet over one blade passage (`scheme = cyclic`, `cyclic-n-pass`; docs/numerics.md):
//! the symmetry A(ψ + T) = S A(ψ) Sᵀ it rests on, checked numerically before anything is
//! built on it; Φ(2π) = (S⁻¹Φ(T))ⁿ against the full revolution for every method; the work.

use floquet_lab::api::{self, FtmConfig, FtmReport};
use floquet_lab::floquet::Scheme;
use floquet_lab::integrators::{LinearOde, Method, Passage};
use floquet_lab::model::inflow::InflowKind;
use floquet_lab::base::named::Named;
use floquet_lab::floquet::spectrum::C64;
use std::f64::consts::TAU;

const UNCOUPLED: [&str; 3] = ["paper-3-blade", "paper-4-blade", "paper-5-blade"];
const COUPLED: [&str; 2] = ["inflow-3-blade-mu0.2", "inflow-4-blade-mu0.3"];

fn dense_at(rotor: &mut floquet_lab::model::Rotor, psi: f64) -> Vec<f64> {
    let n = rotor.dim();
    let mut a = vec![0.0; n * n];
    rotor.eval_a(psi);
    rotor.dense_a(&mut a);
    a
}

/// S A Sᵀ for the shift (S x)_k = x_{k+1}, or with `back` for Sᵀ A S, the inflow states
/// fixed; with `rotate` the cyclic inflow states (νs, νc) are also turned by `rotate` radians.
fn conjugated(a: &[f64], n: usize, p: Passage, back: bool, rotate: f64) -> Vec<f64> {
    let nb = p.blades * p.block;
    // S as a dense matrix: row i of S picks the state S x takes its i-th entry from.
    let mut s = vec![0.0; n * n];
    for k in 0..p.blades {
        let from = if back { (k + p.blades - 1) % p.blades } else { (k + 1) % p.blades };
        for i in 0..p.block {
            s[(k * p.block + i) * n + from * p.block + i] = 1.0;
        }
    }
    for i in nb..n {
        s[i * n + i] = 1.0;
    }
    if p.fixed == 3 && rotate != 0.0 {
        let (sn, cs) = rotate.sin_cos();
        let (i, j) = (nb + 1, nb + 2);
        s[i * n + i] = cs;
        s[i * n + j] = -sn;
        s[j * n + i] = sn;
        s[j * n + j] = cs;
    }
    let mut sa = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            sa[i * n + j] = (0..n).map(|l| s[i * n + l] * a[l * n + j]).sum();
        }
    }
    let mut out = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = (0..n).map(|l| sa[i * n + l] * s[j * n + l]).sum();
        }
    }
    out
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn rotor_of(preset: &str, inflow: Option<InflowKind>) -> floquet_lab::model::Rotor {
    let mut cfg = FtmConfig::preset(preset).unwrap();
    if let Some(k) = inflow {
        cfg.inflow.inflow = k;
    }
    api::build_rotor(&cfg).unwrap().0
}

/// A(ψ + T) = S A(ψ) Sᵀ with (S x)_k = x_{k+1} and the inflow states fixed, at random ψ, for
/// uncoupled, dynamic-inflow and quasi-steady rotors; the shift the other way, and the
/// inflow's cyclic states turned with the passage, do not hold (in forward flight).
#[test]
fn a_after_one_passage_is_the_blades_shifted_with_the_inflow_states_fixed() {
    let mut seed = 12345u64;
    let mut rand = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let cases = [
        ("paper-3-blade", None),
        ("paper-4-blade", None),
        ("paper-5-blade", None),
        ("inflow-3-blade-mu0.2", None),
        ("inflow-4-blade-mu0.3", None),
        ("inflow-3-blade-mu0.3-haquang", None),
        ("inflow-4-blade-mu0.3", Some(InflowKind::QuasiSteady)),
    ];
    for (preset, inflow) in cases {
        let mut rotor = rotor_of(preset, inflow);
        let n = rotor.dim();
        let p = rotor.passage().unwrap();
        assert_eq!(p.blades * p.block + p.fixed, n);
        let t = TAU / p.blades as f64;
        for _ in 0..5 {
            let psi = TAU * rand();
            let a0 = dense_at(&mut rotor, psi);
            let a1 = dense_at(&mut rotor, psi + t);
            let scale = a0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let fwd = max_diff(&a1, &conjugated(&a0, n, p, false, 0.0)) / scale;
            assert!(fwd < 1e-12, "{preset}: |A(ψ+T) − S A Sᵀ| = {fwd:e} at ψ = {psi}");
            let back = max_diff(&a1, &conjugated(&a0, n, p, true, 0.0)) / scale;
            if p.blades > 2 {
                assert!(back > 1e-6, "{preset}: the reverse shift holds too ({back:e})");
            }
            if p.fixed == 3 {
                for rot in [t, -t] {
                    let turned = max_diff(&a1, &conjugated(&a0, n, p, false, rot)) / scale;
                    assert!(turned > 1e-6, "{preset}: turning νs, νc by {rot} holds too ({turned:e})");
                }
            }
        }
    }
}

fn try_run(preset: &str, f: impl Fn(&mut FtmConfig)) -> Result<FtmReport, String> {
    let mut cfg = FtmConfig::preset(preset).unwrap();
    f(&mut cfg);
    api::run_ftm(&cfg).map_err(|e| format!("{preset} {} {}: {e}", cfg.method, cfg.scheme.name()))
}

fn run(preset: &str, f: impl Fn(&mut FtmConfig)) -> FtmReport {
    try_run(preset, f).unwrap()
}

/// Largest distance between two multiplier sets, paired greedily by increasing distance.
fn distance(a: &[C64], b: &[C64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            cand.push(((x.c() - y.c()).norm(), i, j));
        }
    }
    cand.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (mut ua, mut ub, mut worst) = (vec![false; a.len()], vec![false; b.len()], 0.0f64);
    for (d, i, j) in cand {
        if !ua[i] && !ub[j] {
            ua[i] = true;
            ub[j] = true;
            worst = worst.max(d);
        }
    }
    worst
}

/// The tight setting of a method: rtol = atol = 1e-12 when adaptive (DRKGS, whose
/// step-doubling estimate is loose, 1e-14), else 3000 steps per revolution (a multiple of 3,
/// 4 and 5, so that the cyclic run takes the same steps). Two adaptive packages run at those
/// fixed steps, their control off: DREBS4 at 1e-12 exhausted a million steps over the full
/// revolution while its error scale started at |y₀| (with max(|y₀|, 1) it finishes, 36 117
/// steps on `paper-fitted`; the fixed steps are kept), and Gear's variable order at 1e-12 delivers
/// about 1e-9 on Φ, so the two runs could not agree to 1e-10.
fn tight(cfg: &mut FtmConfig, m: Method) {
    cfg.method = m;
    match m.name() {
        "drebs4" | "gear" => cfg.steps = Some(3000),
        "rkgill" => cfg.tol = Some(1e-14),
        _ if m.is_adaptive() => cfg.tol = Some(1e-12),
        _ => cfg.steps = Some(3000),
    }
}

#[test]
fn cyclic_multipliers_equal_the_full_revolution_for_every_method() {
    let mut failures = Vec::new();
    for preset in UNCOUPLED.iter().chain(&COUPLED) {
        for &m in Method::ALL {
            let full = match try_run(preset, |c| tight(c, m)) {
                Ok(r) => r,
                Err(e) => {
                    failures.push(e);
                    continue;
                }
            };
            for scheme in [Scheme::Cyclic, Scheme::CyclicNPass] {
                if scheme == Scheme::CyclicNPass && m != Method::Dopri5 && m != Method::Dop853 {
                    continue;
                }
                let cyc = match try_run(preset, |c| {
                    tight(c, m);
                    c.scheme = scheme;
                }) {
                    Ok(r) => r,
                    Err(e) => {
                        failures.push(e);
                        continue;
                    }
                };
                let d = distance(&full.multipliers, &cyc.multipliers);
                let dm = max_diff(&full.ftm, &cyc.ftm);
                println!("{preset} {m} {}: multipliers {d:.1e}, FTM {dm:.1e}", scheme.name());
                if !(d < 1e-10 && dm < 1e-9) {
                    failures.push(format!("{preset} {m} {}: multipliers differ by {d:e}, FTM by {dm:e}", scheme.name()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The cyclic run evaluates A(ψ) n times less often: exactly at fixed steps (steps count per
/// revolution), within 30 % adaptively; single and N-pass alike.
#[test]
fn one_passage_takes_n_times_fewer_steps() {
    let rk4 = Method::from_name("rk4").unwrap();
    for preset in UNCOUPLED.iter().chain(&COUPLED) {
        let full = run(preset, |c| (c.method, c.steps) = (rk4, Some(600)));
        let n = full.config.blades as u64;
        for (scheme, base) in [(Scheme::Cyclic, &full), (Scheme::CyclicNPass, &run(preset, |c| (c.method, c.steps, c.scheme) = (rk4, Some(600), Scheme::NPass)))] {
            let cyc = run(preset, |c| (c.method, c.steps, c.scheme) = (rk4, Some(600), scheme));
            // RK4 evaluates A at two new times a step and once at each integration's start
            // (one, or one per column in N-pass).
            let passes = if scheme == Scheme::Cyclic { 1 } else { (full.ftm.len() as f64).sqrt().round() as u64 };
            for r in [&cyc, base] {
                assert_eq!(r.stats.counts.a_evaluations, 2 * r.stats.counts.steps + passes, "{preset} {}", scheme.name());
            }
            assert_eq!(cyc.stats.counts.steps * n, base.stats.counts.steps, "{preset} {}", scheme.name());
        }
        let full = run(preset, |c| c.tol = Some(1e-10));
        let cyc = run(preset, |c| (c.tol, c.scheme) = (Some(1e-10), Scheme::Cyclic));
        let ratio = full.stats.counts.a_evaluations as f64 / cyc.stats.counts.a_evaluations as f64;
        println!("{preset}: DOPRI5 1e-10 A evaluations {} full, {} cyclic: {ratio:.2}", full.stats.counts.a_evaluations, cyc.stats.counts.a_evaluations);
        assert!((0.7 * n as f64..1.3 * n as f64).contains(&ratio), "{preset}: ratio {ratio}");
    }
}

/// One blade: the passage is the revolution, S = I, and the cyclic FTM is the single-pass
/// one bit for bit.
#[test]
fn one_blade_cyclic_is_the_full_revolution() {
    for m in ["dopri5", "rk4", "gear"] {
        let m = Method::from_name(m).unwrap();
        let full = run("paper-1-blade", |c| c.method = m);
        let cyc = run("paper-1-blade", |c| (c.method, c.scheme) = (m, Scheme::Cyclic));
        assert_eq!(full.ftm, cyc.ftm, "{m}");
        assert_eq!(full.stats.counts.a_evaluations, cyc.stats.counts.a_evaluations);
        assert!(distance(&full.multipliers, &cyc.multipliers) < 1e-15);
    }
}

/// The report of a cyclic run: exponents from the passage eigenvalues μ (Λ = μⁿ), each mode
/// with its μ and passage frequency n·arg μ/2π, equal to its frequency modulo 1; an
/// uncoupled rotor's n copies of a blade mode are n distinct μ (the n-th roots of Λ).
#[test]
fn cyclic_modes_carry_the_passage_frequency_modulo_n() {
    for preset in ["paper-4-blade", "inflow-4-blade-mu0.3"] {
        let r = run(preset, |c| (c.tol, c.scheme) = (Some(1e-10), Scheme::Cyclic));
        let n = r.config.blades as f64;
        for m in &r.modes {
            let mu = m.passage_multiplier.unwrap();
            let f = m.passage_frequency.unwrap();
            assert!(f > -n / 2.0 - 1e-12 && f <= n / 2.0 + 1e-12, "{preset}: {f}");
            let d = f - m.frequency;
            assert!((d - d.round()).abs() < 1e-9, "{preset}: passage {f} against frequency {}", m.frequency);
            assert!((mu.c().powi(r.config.blades as i32) - m.multiplier.c()).norm() < 1e-12);
        }
        if preset == "paper-4-blade" {
            // Each blade mode four times, at four passage frequencies one apart.
            let flap: Vec<f64> = r.modes.iter().filter(|m| m.pair && (m.frequency - r.modes[0].frequency).abs() < 1e-9).map(|m| m.passage_frequency.unwrap()).collect();
            assert_eq!(flap.len(), 4, "{:?}", r.modes);
            let mut f = flap.clone();
            f.sort_by(f64::total_cmp);
            for w in f.windows(2) {
                assert!((w[1] - w[0] - 1.0).abs() < 1e-9, "{f:?}");
            }
        }
        let full = run(preset, |c| c.tol = Some(1e-10));
        assert!(full.modes.iter().all(|m| m.passage_frequency.is_none()));
    }
}

/// A linear system without the passage symmetry: the cyclic schemes refuse it by name.
#[test]
fn a_system_without_the_symmetry_is_refused() {
    struct Plain(u64);
    impl LinearOde for Plain {
        fn dim(&self) -> usize {
            2
        }
        fn eval_a(&mut self, _t: f64) {
            self.0 += 1;
        }
        fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
            for j in 0..m {
                y[j] = x[m + j];
                y[m + j] = -x[j];
            }
        }
        fn dense_a(&self, out: &mut [f64]) {
            out[..4].copy_from_slice(&[0.0, 1.0, -1.0, 0.0]);
        }
        fn a_evaluations(&self) -> u64 {
            self.0
        }
    }
    let opts = floquet_lab::integrators::Options::with_tol(Method::Dopri5, 1e-8);
    for s in [Scheme::Cyclic, Scheme::CyclicNPass] {
        let e = floquet_lab::floquet::ftm(&mut Plain(0), Method::Dopri5, s, &opts).unwrap_err().to_string();
        assert!(e.contains("isotropic rotor"), "{e}");
    }
    assert!(floquet_lab::floquet::ftm(&mut Plain(0), Method::Dopri5, Scheme::SinglePass, &opts).is_ok());
}

#[test]
fn cyclic_names_and_shapes_are_the_full_revolutions_also_where_multipliers_lock() {
    // Four blades at θ0 = 0.58: the lag pair is locked (real multipliers, four copies each),
    // where R's eigenvalues μ are complex; names and shapes come from Φ(2π) either way.
    let run = |scheme: Scheme| {
        let mut cfg = floquet_lab::api::FtmConfig::preset("paper-nearest").unwrap();
        cfg.blades = 4;
        cfg.params.th0 = 0.58;
        cfg.scheme = scheme;
        cfg.tol = Some(1e-11);
        floquet_lab::api::run_ftm(&cfg).unwrap()
    };
    let (full, cyc) = (run(Scheme::SinglePass), run(Scheme::Cyclic));
    let names = |r: &floquet_lab::api::FtmReport| {
        let mut v: Vec<String> = r.modes.iter().map(|m| m.name.clone()).collect();
        v.sort();
        v
    };
    assert_eq!(names(&full), names(&cyc));
    assert!(full.modes.iter().filter(|m| !m.pair).count() >= 8, "θ0 = 0.58 no longer locks");
    for m in &cyc.modes {
        let f = full.modes.iter().find(|x| x.name == m.name && (x.damping - m.damping).abs() < 1e-8).expect("the same mode in single pass");
        let amp = |s: &[floquet_lab::floquet::spectrum::BladeShape]| s.iter().map(|b| b.flap.c().norm()).collect::<Vec<_>>();
        for (a, b) in amp(&m.shape).iter().zip(amp(&f.shape)) {
            assert!((a - b).abs() < 1e-6, "{}: flap amplitudes {:?} against {:?}", m.name, amp(&m.shape), amp(&f.shape));
        }
    }
}
