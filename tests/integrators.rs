//! One generic harness over every method in `Method::ALL` and a zoo of problems with
//! exact solutions (tests/zoo). Methods added to the enum later are covered automatically;
//! an adaptive method without a stated tolerance factor fails `tolerance_proportionality`
//! until one is written down in [`tolerance_factor`].
//!
//! Run `cargo test --release --test integrators -- --nocapture` to see the measured
//! figures (observed orders, error/tolerance ratios).

mod zoo;

use floquet_lab::integrators::{integrate, integrate_linear, LinearOde, Method, Options, Stats};
use zoo::{mixed_error, LinearProblem, Problem};

/// Identity N×N, row-major.
fn identity(n: usize) -> Vec<f64> {
    let mut x = vec![0.0; n * n];
    for i in 0..n {
        x[i * n + i] = 1.0;
    }
    x
}

/// Integrate a zoo problem; returns (mixed end-point error, stats).
fn run(method: Method, p: &Problem, opts: &Options) -> (f64, Stats) {
    let mut y = p.y0();
    let mut sys = p.system();
    let st = integrate(method, &mut sys, p.t0, p.t1, &mut y, opts)
        .unwrap_or_else(|e| panic!("{method} on {}: {e}", p.name));
    assert_eq!(sys.evaluations, st.rhs_evaluations, "{method} on {}: evaluation count", p.name);
    (mixed_error(&y, &p.exact(p.t1)), st)
}

/// Integrate Φ of a linear problem in single pass; returns (mixed error of Φ(t1), stats).
fn run_linear(method: Method, lp: &mut LinearProblem, opts: &Options) -> (f64, Stats, Vec<f64>) {
    let n = lp.n;
    let mut x = identity(n);
    lp.reset_count();
    let t1 = lp.t1;
    let st = integrate_linear(method, lp, 0.0, t1, &mut x, n, opts)
        .unwrap_or_else(|e| panic!("{method} on {}: {e}", lp.name));
    (mixed_error(&x, &lp.phi(lp.t1)), st, x)
}

#[test]
fn zoo_self_check() {
    // Every exact solution satisfies its ODE (five-point differences, h = 1e-4: truncation
    // ~3e-18·|y⁽⁵⁾| (≲1e-9 at the e = 0.9 pericentre), rounding ~1e-12).
    for p in zoo::problems() {
        let mut sys = p.system();
        let n = p.y0().len();
        let mut f = vec![0.0; n];
        for k in 0..=20 {
            let t = p.t0 + (p.t1 - p.t0) * k as f64 / 20.0;
            let h = 1e-4;
            let (y2, y1, ym1, ym2) = (p.exact(t + 2.0 * h), p.exact(t + h), p.exact(t - h), p.exact(t - 2.0 * h));
            floquet_lab::integrators::OdeSystem::rhs(&mut sys, t, &p.exact(t), &mut f);
            for i in 0..n {
                let d = (8.0 * (y1[i] - ym1[i]) - (y2[i] - ym2[i])) / (12.0 * h);
                assert!((d - f[i]).abs() < 1e-7 * (1.0 + f[i].abs()), "{} at t = {t}, component {i}: {d} vs {}", p.name, f[i]);
            }
        }
    }
    for mut lp in [zoo::markus_yamabe(), zoo::block4(), zoo::metzler()] {
        let n = lp.n;
        for k in 0..=10 {
            let t = lp.t1 * k as f64 / 10.0;
            let h = 1e-4;
            let (pp, pm, p0) = (lp.phi(t + h), lp.phi(t - h), lp.phi(t));
            lp.eval_a(t);
            let mut ap = vec![0.0; n * n];
            lp.apply(&p0, &mut ap, n);
            for i in 0..n * n {
                let d = (pp[i] - pm[i]) / (2.0 * h);
                assert!((d - ap[i]).abs() < 1e-6 * (1.0 + d.abs()), "{} at t = {t}, entry {i}", lp.name);
            }
        }
        // Liouville: det Φ = exp ∫ tr A (tr A = −1/2 for Markus-Yamabe, −0.2 for the rotation).
        let p = lp.phi(lp.t1);
        if lp.name == "markus-yamabe" {
            let det = p[0] * p[3] - p[1] * p[2];
            assert!((det - (-0.5 * lp.t1).exp()).abs() < 1e-14);
        }
    }
}

/// The DETEST subset (tests/zoo/detest.rs): every closed form satisfies its equation, and
/// the DOP853 reference at 1e-14 used for the problems without one reproduces every closed
/// form at t = 20 to 5e-12 (mixed measure; measured worst 8.2e-13), far below the errors it
/// is compared with (tol ≥ 1e-10).
#[test]
fn detest_references() {
    let worst = zoo::detest::check(5e-12);
    println!("DETEST: DOP853 at 1e-14 against the closed forms, worst error {worst:.2e}");
}

/// Observed order at fixed steps: errors at K = 4, 8, …, 4096; a pair (K, 2K) counts when
/// err(K) ≤ 1e-3 (asymptotic) and err(2K) ≥ 1e-12 (rounding, ~1e-14, below 1 %); the
/// sweep stops at the first error below 1e-12 (rational extrapolation turns noisy there).
/// Returns the orders of the counted pairs with their K.
fn observed_orders(mut err_at: impl FnMut(u64) -> f64) -> Vec<(u64, f64)> {
    let mut out = vec![];
    let mut prev: Option<(u64, f64)> = None;
    for p in 2..=12 {
        let k = 1u64 << p;
        let e = err_at(k);
        if let Some((k0, e0)) = prev {
            if e0 <= 1e-3 && e >= 1e-12 {
                out.push((k0, (e0 / e).log2()));
            }
        }
        if e < 1e-12 {
            break;
        }
        prev = Some((k, e));
    }
    out
}

/// A problem on which an order is measured.
enum OrderCase {
    /// Φ of a linear system in single pass ([`integrate_linear`], so linear-only methods too).
    Linear(fn() -> LinearProblem),
    /// A general zoo problem on [t0, t1].
    General(&'static str, f64),
}

/// Where each method's order is measured: problems whose leading error term dominates over
/// a range of K above rounding (measured; see the printout). Defaults: the Metzler system's
/// Φ (linear, periodic, positive entries) and Kepler e = 0.5 on [0, 7]. Exceptions, and why:
/// * DOP853, DVERK and RKF45 are super-convergent on the eccentric orbits over the
///   reachable range (apparent orders 9-11) but clean on the circular one.
/// * DOPRI5's error on the circular orbit changes sign near K = 64 (apparent orders
///   4.4-7.8): measured on the logistic equation.
/// * DREBS with JM = 3 (rational extrapolation over 4 rows) has irregular fixed-step errors
///   on problems whose components pass near zero or whose tableau is near-degenerate (the
///   Metzler Φ gives pair orders 6.1, 7.8, 6.5, 5.9); it is measured on the Markus-Yamabe
///   column and two nonlinear problems. Its single-pass path is the same code on the
///   `MatrixSystem` adapter, checked by `single_pass_equals_n_pass`.
fn order_cases(m: Method) -> Vec<OrderCase> {
    use OrderCase::*;
    match m.name() {
        "dop853" | "dverk" | "rkf45" => vec![Linear(zoo::metzler), General("kepler-e0", 7.0)],
        "dopri5" => vec![Linear(zoo::metzler), General("logistic", 8.0)],
        "drebs8" => vec![General("markus-yamabe", 5.5), General("kepler-e0.5", 7.0), General("cubic-rotation", 6.25)],
        // Hamming's final modifier removes the leading error term (order 5, not 4); on the
        // Metzler Φ the next term still competes up to K = 512 (pair orders 3.9-4.7).
        "hamming" => vec![Linear(zoo::block4), General("kepler-e0.5", 7.0)],
        // The Metzler A(t) commutes with itself at all times, so Magnus and Hsu are exact up
        // to quadrature there and show no order: measured on non-commuting systems.
        _ if m.info().linear_only => vec![Linear(zoo::markus_yamabe), Linear(zoo::block4)],
        _ => vec![Linear(zoo::metzler), General("kepler-e0.5", 7.0)],
    }
}

/// Every method, at fixed steps, converges with its stated order: the slope over the
/// finest three counted step counts (the mean of the last two pair orders) is within ±0.3
/// of `MethodInfo::convergence_order`, on every case of [`order_cases`].
#[test]
fn convergence_order_at_fixed_steps() {
    let mut failures = vec![];
    for &m in Method::ALL {
        let info = m.info();
        let expected = info.convergence_order as f64;
        for case in order_cases(m) {
            let fixed = |k| Options { fixed_steps: Some(k), ..Options::default() };
            let (name, orders) = match case {
                OrderCase::Linear(make) => {
                    let mut lp = make();
                    (format!("{} Φ (single pass)", lp.name), observed_orders(|k| run_linear(m, &mut lp, &fixed(k)).0))
                }
                OrderCase::General(pname, t1) => {
                    if info.linear_only {
                        continue;
                    }
                    let mut p = zoo::problem(pname);
                    p.t1 = t1;
                    (format!("{pname} on [0, {t1}]"), observed_orders(|k| run(m, &p, &fixed(k)).0))
                }
            };
            println!(
                "order {:<8} {:<28} expected {expected}: {}",
                info.name,
                name,
                orders.iter().map(|(k, q)| format!("K={k}: {q:.2}  ")).collect::<String>()
            );
            if orders.len() < 2 {
                failures.push(format!("{} on {name}: fewer than two usable step-count pairs", info.name));
                continue;
            }
            let q = (orders[orders.len() - 1].1 + orders[orders.len() - 2].1) / 2.0;
            if (q - expected).abs() > 0.3 {
                failures.push(format!("{} on {name}: order {q:.2} over the finest pairs, expected {expected}", info.name));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// DREBS's rational extrapolation loses accuracy on a step whose end value is (nearly)
/// zero: its first column divides by the value itself. Φ of Markus-Yamabe has entries
/// e^(t/2) sin t and e^(−t) sin t that vanish at t = π and 2π, grid points for every even
/// K on [0, 2π]: there the JM = 1 setting converges with order 3, not 4, while on [0, 5.5]
/// (no grid zeros) it shows 4. A property of the package, kept; worth knowing for FTMs,
/// whose off-diagonal entries start at zero.
#[test]
fn drebs_rational_extrapolation_at_grid_zeros() {
    let mut lp = zoo::markus_yamabe();
    let aligned = observed_orders(|k| run_linear(Method::Drebs4, &mut lp, &Options { fixed_steps: Some(k), ..Options::default() }).0);
    println!("drebs4 on [0, 2π]: {aligned:?}");
    let (_, q) = *aligned.last().expect("usable pairs");
    assert!((q - 3.0).abs() < 0.1, "order at grid zeros {q}");
    lp.t1 = 5.5;
    let off = observed_orders(|k| run_linear(Method::Drebs4, &mut lp, &Options { fixed_steps: Some(k), ..Options::default() }).0);
    let (_, q) = *off.last().expect("usable pairs");
    assert!((q - 4.0).abs() < 0.1, "order off grid zeros {q}");
}

/// Tolerances of the proportionality test.
const TOLS: [f64; 8] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];

/// The factor F with end-point error ≤ F·tol (rtol = atol = tol, mixed error measure) for
/// every tol in [`TOLS`], per method and problem: (F on the zoo except Kepler e = 0.9,
/// F on Kepler e = 0.9). Set at about twice the worst ratio measured (printed by the test).
fn tolerance_factor(m: Method) -> Option<(f64, f64)> {
    Some(match m.name() {
        // Hairer-style local control per step (RMS of e/(atol + rtol|y|)): the global error
        // sums ~K local errors and the orbit problems amplify them (phase drift grows
        // linearly in time): worst 289× (circular orbit at 1e-3), 165× on e = 0.9.
        "dopri5" => (600.0, 350.0),
        // Per step, relative to the mean |y| over the step, max norm: worst 312× (e = 0.9,
        // 1e-3) and 245× (circular orbit).
        "rkf45" => (500.0, 650.0),
        // DOP853's combined estimate is conservative: worst 17× and 32×.
        "dop853" => (50.0, 70.0),
        // Error per unit step, weights 1/max(1, |y|): global ∝ tol·(t1 − t0) in theory, but
        // on the eccentric orbits err/tol grows as tol shrinks (×1.3 per decade: the
        // propagated 6th-order error is not yet in its asymptotic ratio to the 5th-order
        // estimate): worst 336× (e = 0.5) and 2860× (e = 0.9, 1e-10).
        "dverk" => (700.0, 6000.0),
        // Absolute weighted 1-norm with weights 1/N (an average over components), h only
        // halves or doubles and never exceeds h0 = T/16: worst 385× (harmonic, 1e-10) and
        // 1010× (e = 0.9).
        "rkgill" => (800.0, 2100.0),
        // Convergence of successive extrapolates relative to max(1, |y| so far); the accepted
        // value is the newest extrapolate, usually far better than the difference tested:
        // worst 1.2× / 1.0× over the zoo, 25× / 17× on e = 0.9 (at tol 1e-4 / 1e-6), and 3.4×
        // on the block4 Φ in N-pass for drebs4 (tol 1e-9, `single_pass_equals_n_pass`).
        "drebs4" => (7.0, 50.0),
        "drebs8" => (2.0, 40.0),
        // Absolute weighted 1-norm, h halves and doubles below h0 only: worst 2.9× over the
        // zoo with h0 = (t1 − t0)/256 (the eccentric orbits are outside its step range, see
        // the loop below); 25× on the block4 Φ with the default h0 = (t1 − t0)/16.
        "hamming" => (30.0, 30.0),
        // RMS control per unit step (Milne's estimate on PECE steps, step doubling on the
        // RK4 steps, each over |h|): worst 128× (circular orbit, 1e-4) and 16× on e = 0.9
        // (1e-10). Per step, as before, the global error summed ~K local errors of tol:
        // 1250× and 1240× (27963× on e = 0.9 before the RK4 restart steps were tested).
        "abm4" => (260.0, 32.0),
        // DIFSUB: sum of squares relative to the running max |y|, per step: worst 187× and
        // 741× (Hindmarsh's GEAR rules, used before: 156× and 821×).
        "gear" => (380.0, 1500.0),
        // BDF on non-stiff problems: worst 385× and 915×.
        "gear-bdf" => (800.0, 1850.0),
        // L2 norm of weighted local errors per step: worst 66× and 95×.
        "shampine-gordon" => (140.0, 200.0),
        _ => return None,
    })
}

/// Adaptive methods deliver end-point errors within a stated factor of the tolerance over
/// the zoo for tol = 1e-3 … 1e-10.
#[test]
fn tolerance_proportionality() {
    let mut failures = vec![];
    for &m in Method::ALL.iter().filter(|m| m.is_adaptive() && !m.info().linear_only) {
        let Some((f_zoo, f_e09)) = tolerance_factor(m) else {
            failures.push(format!("{m}: adaptive method without a stated tolerance factor"));
            continue;
        };
        let (mut worst, mut worst09): (f64, f64) = (0.0, 0.0);
        for p in zoo::problems() {
            // DHPCG's step lies in [h0/1024, h0]; the eccentric orbits need a wider range at
            // tight tolerances, where it stops with StepTooSmall as the package did.
            if m.name() == "hamming" && (p.name == "kepler-e0.5" || p.name == "kepler-e0.9") {
                continue;
            }
            let f = if p.name == "kepler-e0.9" { f_e09 } else { f_zoo };
            let mut row = vec![];
            for &tol in &TOLS {
                // DHPCG never steps above h0 and halves at most 10 times: start it small enough
                // that h0/1024 resolves every problem of the zoo (its documented limitation).
                let h_init = if m.name() == "hamming" { Some((p.t1 - p.t0) / 256.0) } else { None };
                let opts = Options { h_init, max_steps: 10_000_000, max_rhs: 200_000_000, ..Options::with_tol(m, tol) };
                let (err, _) = run(m, &p, &opts);
                let ratio = err / tol;
                if p.name == "kepler-e0.9" {
                    worst09 = worst09.max(ratio);
                } else {
                    worst = worst.max(ratio);
                }
                row.push(ratio);
                if ratio.is_nan() || ratio > f {
                    failures.push(format!("{m} on {}: error {err:.2e} at tol {tol:e} = {ratio:.1}× (allowed {f}×)", p.name));
                }
            }
            println!("tol {:<8} {:<16} err/tol: {}", m.name(), p.name, row.iter().map(|r| format!("{r:9.3}")).collect::<String>());
        }
        println!("tol {:<8} worst err/tol = {worst:.1} (allowed {f_zoo}), Kepler e = 0.9: {worst09:.1} (allowed {f_e09})", m.name());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Single pass (one integration of the N×N state through `MatrixSystem`) equals N-pass
/// (N integrations of one column each) for the block-diagonal N = 4 system:
/// * at fixed steps, to rounding (the same arithmetic per column);
/// * adaptively, both are within the method's tolerance factor of the exact Φ, their
///   difference within twice that (one step sequence for all columns versus one per
///   column), and single pass makes fewer A(t) evaluations than N-pass.
#[test]
fn single_pass_equals_n_pass() {
    let mut failures = vec![];
    for &m in Method::ALL {
        let mut lp = zoo::block4();
        let n = lp.n;
        let t1 = lp.t1;
        let exact = lp.phi(t1);
        let mut settings: Vec<(String, Options, Option<f64>)> =
            vec![("fixed K = 40".into(), Options { fixed_steps: Some(40), ..Options::default() }, None)];
        if m.is_adaptive() {
            let (f, _) = tolerance_factor(m).unwrap_or((1e3, 1e3));
            for tol in [1e-6, 1e-9] {
                settings.push((format!("tol {tol:e}"), Options::with_tol(m, tol), Some(f * tol)));
            }
        }
        for (label, opts, bound) in settings {
            let (err_single, st_single, single) = run_linear(m, &mut lp, &opts);
            let a_single = lp.a_evaluations();
            // N-pass: column j integrated alone from e_j (m = 1 through the same entry point).
            let mut npass = vec![0.0; n * n];
            let mut a_npass = 0;
            for j in 0..n {
                let mut col = vec![0.0; n];
                col[j] = 1.0;
                lp.reset_count();
                integrate_linear(m, &mut lp, 0.0, t1, &mut col, 1, &opts).unwrap();
                a_npass += lp.a_evaluations();
                for i in 0..n {
                    npass[i * n + j] = col[i];
                }
            }
            let err_npass = mixed_error(&npass, &exact);
            let diff = mixed_error(&single, &npass);
            println!(
                "pass {:<8} {:<12} err single {err_single:.2e} n-pass {err_npass:.2e} |single − n-pass| {diff:.2e}  A evals {a_single} vs {a_npass}",
                m.name(),
                label
            );
            assert!(a_single <= st_single.rhs_evaluations && a_single > 0, "{m}: at most one A(t) per right-hand side in single pass");
            if m == Method::Rk4 && opts.fixed_steps == Some(40) {
                assert_eq!(a_single, 2 * 40 + 1, "rk4: A at the start and at two new times a step");
            }
            match bound {
                None => {
                    if diff > 1e-14 {
                        failures.push(format!("{m} {label}: single and N-pass differ by {diff:e} at fixed steps"));
                    }
                    if a_single * n as u64 != a_npass {
                        failures.push(format!("{m} {label}: A evaluations {a_single}·{n} ≠ {a_npass}"));
                    }
                }
                Some(b) => {
                    if !(err_single <= b && err_npass <= b && diff <= 2.0 * b) {
                        failures.push(format!(
                            "{m} {label}: errors {err_single:.2e} / {err_npass:.2e}, difference {diff:.2e}, bound {b:.2e}"
                        ));
                    }
                    if a_single >= a_npass {
                        failures.push(format!("{m} {label}: single pass used {a_single} A evaluations, N-pass {a_npass}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Cost snapshot: steps, rejections and evaluations of every method on a few zoo problems
/// (adaptive: at two tolerances; fixed-step: K = 64), compared with the checked-in
/// tests/snapshots/integrator_stats.txt. Regenerate after an intended change with
/// `UPDATE_SNAPSHOTS=1 cargo test --release --test integrators statistics_snapshot`.
#[test]
fn statistics_snapshot() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/integrator_stats.txt");
    let mut out = String::from(
        "# method problem setting: steps rejected rhs_evaluations halvings doublings\n\
         # Generated by tests/integrators.rs::statistics_snapshot; regenerate with\n\
         # UPDATE_SNAPSHOTS=1 cargo test --release --test integrators statistics_snapshot\n",
    );
    let problems = ["kepler-e0.5", "markus-yamabe", "logistic"];
    for &m in Method::ALL {
        let settings: Vec<(String, Options)> = if m.is_adaptive() {
            [1e-4, 1e-8]
                .iter()
                .map(|&tol| (format!("tol={tol:e}"), Options::with_tol(m, tol)))
                .collect()
        } else {
            vec![("steps=64".into(), Options { fixed_steps: Some(64), ..Options::default() })]
        };
        for name in problems {
            let p = zoo::problem(name);
            if m.info().linear_only && p.nonlinear {
                continue;
            }
            for (label, opts) in &settings {
                let st = if m.info().linear_only {
                    // Linear-only methods see the Markus-Yamabe column through integrate_linear.
                    let mut lp = zoo::markus_yamabe();
                    let mut x = vec![1.0, 0.0];
                    integrate_linear(m, &mut lp, 0.0, p.t1, &mut x, 1, opts).unwrap()
                } else {
                    run(m, &p, opts).1
                };
                out += &format!(
                    "{} {} {}: {} {} {} {} {}\n",
                    m.name(),
                    name,
                    label,
                    st.steps,
                    st.rejected,
                    st.rhs_evaluations,
                    st.halvings,
                    st.doublings
                );
            }
        }
    }
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &out).unwrap();
        return;
    }
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    if old != out {
        let old_lines: std::collections::HashSet<&str> = old.lines().collect();
        let new_lines: std::collections::HashSet<&str> = out.lines().collect();
        let mut msg = String::new();
        for l in old.lines().filter(|l| !new_lines.contains(l)) {
            msg += &format!("- {l}\n");
        }
        for l in out.lines().filter(|l| !old_lines.contains(l)) {
            msg += &format!("+ {l}\n");
        }
        panic!(
            "integrator statistics changed ({}):\n{msg}If intended, regenerate with\n  UPDATE_SNAPSHOTS=1 cargo test --release --test integrators statistics_snapshot",
            path.display()
        );
    }
}

/// y' = 1 from y(t0) = t0: y(t) = t, so the end value shows where an integration stopped
/// (DHPCG-style overshoot by a fraction of a step would be visible as an error ~h).
/// Forward and backward, adaptive and fixed.
#[test]
fn every_method_ends_exactly_at_t1() {
    struct Clock;
    impl floquet_lab::integrators::OdeSystem for Clock {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = 1.0;
        }
    }
    for &m in Method::ALL.iter().filter(|m| !m.info().linear_only) {
        for (t0, t1) in [(0.0, 2.0 * std::f64::consts::PI), (1.0, 1.0 + 1.0 / 3.0), (5.0, -2.5)] {
            let mut settings = vec![Options { fixed_steps: Some(7), ..Options::default() }];
            if m.is_adaptive() {
                settings.push(Options::with_tol(m, 1e-6));
                settings.push(Options { h_init: Some(0.7), ..Options::with_tol(m, 1e-3) });
            }
            for opts in settings {
                let mut y = [t0];
                integrate(m, &mut Clock, t0, t1, &mut y, &opts).unwrap();
                assert!((y[0] - t1).abs() <= 1e-13 * t1.abs().max(1.0), "{m} from {t0} to {t1}: ended at {}", y[0]);
            }
        }
    }
}

/// Backward integration (t1 < t0) works for every method: the growing problem run from 3
/// back to 0 reaches e^0 = 1.
#[test]
fn backward_integration() {
    let p = zoo::problem("growth");
    for &m in Method::ALL.iter().filter(|m| !m.info().linear_only) {
        let opts = if m.is_adaptive() {
            Options::with_tol(m, 1e-8)
        } else {
            Options { fixed_steps: Some(200), ..Options::default() }
        };
        let mut y = p.exact(p.t1);
        integrate(m, &mut p.system(), p.t1, p.t0, &mut y, &opts).unwrap();
        assert!((y[0] - 1.0).abs() < 1e-6, "{m}: {}", y[0]);
    }
}

/// Budgets and blow-ups end in typed errors, never in a hang or a wrong "success".
#[test]
fn errors_are_typed() {
    use floquet_lab::integrators::IntegrationError as E;
    // A right-hand side that turns NaN beyond t = 0.9 (as a model with a singular
    // parameter would).
    struct Blowup;
    impl floquet_lab::integrators::OdeSystem for Blowup {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = if t > 0.9 { f64::NAN } else { y[0] };
        }
    }
    let kepler = zoo::problem("kepler-e0.5");
    for &m in Method::ALL.iter().filter(|m| !m.info().linear_only) {
        // Fixed and adaptive, straight into the NaN region: caught and reported.
        let mut y = [1.0];
        let r = integrate(m, &mut Blowup, 0.0, 2.0, &mut y, &Options { fixed_steps: Some(4), ..Options::default() });
        assert!(matches!(r, Err(E::NonFinite { .. })), "{m}: {r:?}");
        if m.is_adaptive() {
            let mut y = [1.0];
            let r = integrate(m, &mut Blowup, 0.0, 2.0, &mut y, &Options::default());
            assert!(matches!(r, Err(E::NonFinite { .. })), "{m}: {r:?}");
        }
        let base = if m.is_adaptive() {
            Options::with_tol(m, 1e-8)
        } else {
            Options { fixed_steps: Some(1000), ..Options::default() }
        };
        let mut y = kepler.y0();
        let r = integrate(m, &mut kepler.system(), 0.0, 7.0, &mut y, &Options { max_steps: 5, ..base.clone() });
        assert!(matches!(r, Err(E::MaxSteps { max: 5, .. })), "{m}: {r:?}");
        let mut y = kepler.y0();
        let r = integrate(m, &mut kepler.system(), 0.0, 7.0, &mut y, &Options { max_rhs: 50, ..base.clone() });
        assert!(matches!(r, Err(E::MaxEvaluations { max: 50, .. })), "{m}: {r:?}");
        let mut y = kepler.y0();
        let r = integrate(m, &mut kepler.system(), 0.0, 7.0, &mut y, &Options { deadline: Some(0.0), ..base.clone() });
        assert!(matches!(r, Err(E::Deadline { .. })), "{m}: {r:?}");
        let mut y = kepler.y0();
        let r = integrate(m, &mut kepler.system(), 0.0, 7.0, &mut y, &Options { fixed_steps: Some(0), ..base.clone() });
        assert!(matches!(r, Err(E::InvalidOption(_))), "{m}: {r:?}");
    }
}

/// DRKGS gives up after 10 bisections of h0 (IHLF = 11) with StepTooSmall at the sub-step
/// h0/2^10; its weights are validated; doubling restores h0 once the solution smooths out.
#[test]
fn rkgill_package_rules() {
    use floquet_lab::integrators::IntegrationError as E;
    let p = zoo::problem("kepler-e0.9");
    let mut y = p.y0();
    let h0 = 0.5;
    let r = integrate(Method::RungeKuttaGill, &mut p.system(), 0.0, 7.0, &mut y, &Options { rtol: 1e-300, h_init: Some(h0), ..Options::default() });
    match r {
        Err(E::StepTooSmall { h, .. }) => assert_eq!(h, h0 / 1024.0),
        other => panic!("{other:?}"),
    }
    let mut y = p.y0();
    let r = integrate(Method::RungeKuttaGill, &mut p.system(), 0.0, 7.0, &mut y, &Options { weights: Some(vec![1.0; 3]), ..Options::default() });
    assert!(matches!(r, Err(E::InvalidOption(_))), "{r:?}");
    // Pericentre at t = 2π forces halvings, the slow arc after it doublings; the last step
    // is never above h0.
    let mut y = p.y0();
    let st = integrate(Method::RungeKuttaGill, &mut p.system(), 0.0, 7.0, &mut y, &Options { rtol: 1e-6, h_init: Some(h0), ..Options::default() }).unwrap();
    assert!(st.halvings >= 5 && st.doublings >= 3, "{st:?}");
    assert_eq!(st.halvings, st.rejected);
    assert!(st.last_step <= h0);
    assert_eq!(st.rhs_evaluations, 1 + 11 * (st.steps / 2) + 7 * st.rejected, "{st:?}");
}

/// DREBS: `max_order` p selects JM = p/2 − 1 (so drebs4 with p = 8 is drebs8), invalid
/// orders are refused, and the O(h^4) setting costs far more than O(h^8) at a tight
/// tolerance (the paper's 442 s against its reference).
#[test]
fn drebs_order_selection() {
    use floquet_lab::integrators::IntegrationError as E;
    let p = zoo::problem("kepler-e0.5");
    let opts = Options::with_tol(Method::Drebs8, 1e-8);
    let (_, s8) = run(Method::Drebs8, &p, &opts);
    let (_, s4as8) = run(Method::Drebs4, &p, &Options { max_order: Some(8), ..opts.clone() });
    assert_eq!(s8, s4as8);
    let (_, s4) = run(Method::Drebs4, &p, &opts);
    assert!(s4.rhs_evaluations > 20 * s8.rhs_evaluations, "{} vs {}", s4.rhs_evaluations, s8.rhs_evaluations);
    for bad in [2, 5, 16] {
        let mut y = p.y0();
        let r = integrate(Method::Drebs8, &mut p.system(), 0.0, 7.0, &mut y, &Options { max_order: Some(bad), ..opts.clone() });
        assert!(matches!(r, Err(E::InvalidOption(_))), "{bad}: {r:?}");
    }
    // JM = 6 (IMSL's recommendation, O(h^14)) runs and is cheaper still at tight tolerance.
    let (err, s14) = run(Method::Drebs8, &p, &Options { max_order: Some(14), ..Options::with_tol(Method::Drebs8, 1e-10) });
    let (_, s8t) = run(Method::Drebs8, &p, &Options::with_tol(Method::Drebs8, 1e-10));
    assert!(err < 1e-8 && s14.steps < s8t.steps, "{err:e} {s14:?} {s8t:?}");
}

/// The well-damped pair (eigenvalues −1, −20) over [0, 20]: every step of every adaptive
/// method is error-controlled, so the end error stays within a small multiple of the
/// tolerance. (ABM4 used to take its RK4 restart and finishing steps untested: its step
/// grew past RK4's stability limit, and at tol 1e-3 the error was 6e9, all 13 rejections
/// being of PECE steps.) Measured worst: 38× (DRKGS at 1e-4); ABM4 at most 0.1×.
#[test]
fn damped_pair_every_step_is_tested() {
    let p = zoo::problem("damped-pair");
    let mut failures = vec![];
    for &m in Method::ALL.iter().filter(|m| m.is_adaptive() && !m.info().linear_only) {
        for tol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-8] {
            let opts = Options::with_tol(m, tol);
            let (err, st) = run(m, &p, &opts);
            if !(err <= 100.0 * tol) {
                failures.push(format!("{m} at tol {tol:e}: error {err:.2e} = {:.0}× tol ({} steps, {} rejected)", err / tol, st.steps, st.rejected));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every N-pass column starts from a unit vector, whose other components are exact zeros.
/// Every adaptive method must integrate each column of the block-diagonal N = 4 system and
/// of the N = 6 chain (couplings at distances up to 5) from e_j to within its tolerance
/// factor of the exact Φ(t1)e_j. (DREBS's jump test |S(n_j)| > 64/u·|S(n_{j−1})| used to
/// fire whenever the previous row held an exact 0, so drebs4 stopped with "step too small"
/// at t = 0 on the chain.)
#[test]
fn every_adaptive_method_starts_from_unit_vectors() {
    let mut failures = vec![];
    for mut lp in [zoo::block4(), zoo::chain6()] {
        let (n, t1, name) = (lp.n, lp.t1, lp.name);
        let phi = lp.phi(t1);
        for &m in Method::ALL.iter().filter(|m| m.is_adaptive()) {
            let (mut f, _) = tolerance_factor(m).unwrap_or((1e3, 1e3));
            // DHPCG and DRKGS test a weighted mean of |error| over all N components (weights
            // 1/N): a column with few non-zero components sees its tolerance loosened by up
            // to N. Measured worst: hamming 85× on block4 from e2 at 1e-8.
            if matches!(m.name(), "hamming" | "rkgill") {
                f *= n as f64;
            }
            for tol in [1e-4, 1e-6, 1e-8] {
                for j in 0..n {
                    let mut x = vec![0.0; n];
                    x[j] = 1.0;
                    let opts = Options::with_tol(m, tol);
                    match integrate_linear(m, &mut lp, 0.0, t1, &mut x, 1, &opts) {
                        Ok(_) => {
                            let exact: Vec<f64> = (0..n).map(|i| phi[i * n + j]).collect();
                            let err = mixed_error(&x, &exact);
                            if !(err <= f * tol) {
                                failures.push(format!("{m} on {name} from e{} at tol {tol:e}: error {err:.2e} (allowed {f}× tol)", j + 1));
                            }
                        }
                        Err(e) => failures.push(format!("{m} on {name} from e{} at tol {tol:e}: {e}", j + 1)),
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A method refuses an option it does not read, naming the option and the method, instead
/// of silently ignoring it; `Options::with_tol` sets exactly the tolerances it reads.
#[test]
fn options_a_method_does_not_read_are_refused() {
    use floquet_lab::integrators::{IntegrationError as E, Opt};
    let p = zoo::problem("decay");
    let refused = |m: Method, opts: Options, field: &str| {
        let mut y = p.y0();
        match integrate(m, &mut p.system(), p.t0, p.t1, &mut y, &opts) {
            Err(E::InvalidOption(msg)) => assert!(msg.contains(m.name()) && msg.contains(field), "{m}: {msg}"),
            other => panic!("{m} with {field} set: {other:?}"),
        }
    };
    refused(Method::Hamming, Options { rtol: 1e-3, ..Options::default() }, "rtol");
    refused(Method::Dverk, Options { atol: 1e-3, ..Options::default() }, "atol");
    refused(Method::Drebs4, Options { atol: 1e-3, ..Options::default() }, "atol");
    refused(Method::Rk4, Options { fixed_steps: Some(10), h_init: Some(0.1), ..Options::default() }, "h_init");
    refused(Method::Dopri5, Options { weights: Some(vec![1.0]), ..Options::default() }, "weights");
    refused(Method::Dopri5, Options { max_order: Some(4), ..Options::default() }, "max_order");
    refused(Method::Hamming, Options { h_min: 1e-6, ..Options::default() }, "h_min");
    // At fixed steps the control is off: a tolerance or an initial step is not read either.
    refused(Method::Dopri5, Options { fixed_steps: Some(10), h_init: Some(0.1), ..Options::default() }, "h_init");
    refused(Method::Dverk, Options { fixed_steps: Some(10), rtol: 1e-3, ..Options::default() }, "rtol");
    for &m in Method::ALL {
        let reads = m.info().reads;
        let o = Options::with_tol(m, 1e-5);
        assert_eq!(Opt::Rtol.is_set(&o), reads.contains(&Opt::Rtol), "{m}");
        assert_eq!(Opt::Atol.is_set(&o), reads.contains(&Opt::Atol), "{m}");
        // Every method reads its own declared options without refusing them.
        let mut y = p.y0();
        let o = if m.is_adaptive() { o } else { Options { fixed_steps: Some(8), ..Options::default() } };
        if !m.info().linear_only {
            integrate(m, &mut p.system(), p.t0, p.t1, &mut y, &o).unwrap_or_else(|e| panic!("{m}: {e}"));
        }
    }
}

/// DOPRI5's error estimate across a jump of f, from its tableau: for y′ = H(t − θh) (f jumps
/// by 1 at the fraction θ of a step of h = 1), the propagated value's error Σ_{c_i>θ} b_i −
/// (1 − θ) and the estimate Σ_{c_i>θ} e_i (the last e on the slope at the new point, c = 1).
fn dopri5_jump_step(theta: f64) -> (f64, f64) {
    use floquet_lab::integrators::rk::{dopri5::TABLEAU, erk::ErrorEstimate};
    let ErrorEstimate::Embedded { e, q, .. } = TABLEAU.error else { unreachable!("DOPRI5 has an embedded pair") };
    let c: Vec<f64> = TABLEAU.real_c().into_iter().chain([1.0]).collect();
    let after = |w: &[f64]| -> f64 { w.iter().zip(&c).filter(|(_, &ci)| ci > theta).map(|(wi, _)| wi).sum() };
    (after(&TABLEAU.real_b()) - (1.0 - theta), after(&e.weights()) / q)
}

/// Why DOPRI5 in N-pass is less accurate than in single pass where A(t) jumps (docs/numerics.md
/// §10): the step across a jump, not the control (Hairer's, faithfully).
/// * DOPRI5's estimate barely sees a jump in the first 80 % of a step (error weights before
///   c = 0.3 sum to 71/57600, before 0.8 to −0.0030, where the propagated value misses by up
///   to 0.26): the error is up to 169 times the estimate (θ → 0.3), 129 times at θ = 1/4, and
///   DOPRI5 takes y′ = H(t − 1/4) over [0, 1] at tol 1e-3 in one accepted step with an error
///   of 0.159.
/// * On the jump chain of tests/zoo (N = 8) at 25 tolerances 1e-4 … 1e-10, through the jumps
///   err/tol (geometric mean) is ≥ 40 in both schemes (measured 148 single, 216 N-pass) and
///   N-pass/single ≥ 1.2 (measured 1.46); integrated piece by piece, every step ending at a
///   jump, err/tol is ≤ 6 (measured 2.9, 2.8) and N-pass/single within [0.8, 1.25] (0.94).
/// * The jump step's error depends on where the jump falls in it: single pass has one step
///   sequence for all columns, so the columns' err/tol rise and fall together over the
///   tolerances (mean correlation of their logarithms ≥ 0.7, measured 0.97); N-pass has a
///   sequence per column, N independent draws (≤ 0.4, measured 0.09), and the FTM's error
///   is the largest of them.
#[test]
fn dopri5_n_pass_gap_is_the_jump_step() {
    let (err, est) = dopri5_jump_step(0.25);
    assert!(((err / est).abs() - 129.0).abs() < 0.5, "θ = 1/4: error {err} against estimate {est}");
    let worst = (1..80).map(|k| dopri5_jump_step(k as f64 / 100.0)).map(|(e, s)| (e / s).abs()).fold(0.0, f64::max);
    assert!(worst > 150.0, "largest error/estimate before c = 0.8: {worst}");
    struct Step;
    impl floquet_lab::integrators::OdeSystem for Step {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = if t > 0.25 { 1.0 } else { 0.0 };
        }
    }
    let mut y = [0.0];
    let opts = Options { h_init: Some(1.0), ..Options::with_tol(Method::Dopri5, 1e-3) };
    let st = integrate(Method::Dopri5, &mut Step, 0.0, 1.0, &mut y, &opts).unwrap();
    assert_eq!((st.steps, st.rejected), (1, 0));
    assert!((y[0] - 0.75 - err).abs() < 1e-15 && err > 0.15, "y(1) = {} (exact 0.75)", y[0]);

    let n = zoo::JumpChain::N;
    let reference = zoo::JumpChain::new().phi(Method::Dop853, &Options::with_tol(Method::Dop853, 1e-13), true, true).unwrap();
    let gm = |v: &[f64]| (v.iter().map(|x| x.ln()).sum::<f64>() / v.len() as f64).exp();
    // [single, N-pass] × [through, split]: err/tol per tolerance; log column errors through.
    let mut ratio = [[vec![], vec![]], [vec![], vec![]]];
    let mut columns = [vec![vec![]; n], vec![vec![]; n]];
    for k in 0..25 {
        let tol = 10f64.powf(-4.0 - 6.0 * k as f64 / 24.0);
        let opts = Options::with_tol(Method::Dopri5, tol);
        for (s, single) in [true, false].into_iter().enumerate() {
            for (w, split) in [false, true].into_iter().enumerate() {
                let phi = zoo::JumpChain::new().phi(Method::Dopri5, &opts, single, split).unwrap();
                let col = |j: usize| (0..n).map(|i| (phi[i * n + j] - reference[i * n + j]).abs()).fold(0.0, f64::max);
                ratio[s][w].push((0..n).map(col).fold(0.0, f64::max) / tol);
                if !split {
                    (0..n).for_each(|j| columns[s][j].push((col(j) / tol).ln()));
                }
            }
        }
    }
    let gap = |w: usize| gm(&ratio[1][w]) / gm(&ratio[0][w]);
    let correlation = |cols: &[Vec<f64>]| {
        let centred: Vec<Vec<f64>> = cols.iter().map(|c| { let m = c.iter().sum::<f64>() / c.len() as f64; c.iter().map(|x| x - m).collect() }).collect();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut sum = 0.0;
        for a in 0..n {
            for b in a + 1..n {
                sum += dot(&centred[a], &centred[b]) / (dot(&centred[a], &centred[a]) * dot(&centred[b], &centred[b])).sqrt();
            }
        }
        sum / (n * (n - 1) / 2) as f64
    };
    let (cs, cn) = (correlation(&columns[0]), correlation(&columns[1]));
    println!(
        "jump chain, DOPRI5: err/tol through: single {:.1}, N-pass {:.1} (gap {:.2}); split: single {:.1}, N-pass {:.1} (gap {:.2}); column correlation single {cs:.2}, N-pass {cn:.2}",
        gm(&ratio[0][0]), gm(&ratio[1][0]), gap(0), gm(&ratio[0][1]), gm(&ratio[1][1]), gap(1)
    );
    assert!(gm(&ratio[0][0]) >= 40.0 && gm(&ratio[1][0]) >= 40.0, "through the jumps");
    assert!(gm(&ratio[0][1]) <= 6.0 && gm(&ratio[1][1]) <= 6.0, "piece by piece");
    assert!(gap(0) >= 1.2 && (0.8..=1.25).contains(&gap(1)), "gaps {} and {}", gap(0), gap(1));
    assert!(cs >= 0.7 && cn <= 0.4, "column correlations {cs}, {cn}");
}
