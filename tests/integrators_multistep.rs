//! Tests of the multistep and exponential integrators: Hamming (DHPCG), ABM4, Gear
//! (DIFSUB Adams and BDF), Shampine-Gordon (DE/STEP), Hsu, Magnus 4/6, Gauss-Legendre 6.

use floquet_lab::integrators::multistep::hamming::{Hamming, HammingEvent};
use floquet_lab::integrators::{
    integrate, integrate_linear, IntegrationError, LinearOde, Method, OdeSystem, Options,
};
use nalgebra::DMatrix;

mod zoo;
use zoo::detest;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------
// Problems
// ---------------------------------------------------------------------------------------

/// A 2×2 linear periodic system with a known fundamental matrix:
/// Φ(t) = e^{c(1 − cos t)} P(t) e^{Bt}, P(t) = rotation by θ(t) = a sin t, so
/// A(t) = a cos t·J + P(t) B P(t)ᵀ + c sin t·I (J = [[0, −1], [1, 0]]), period 2π,
/// tr A = tr B + 2c sin t… i.e. ∫₀ᵗ tr A = tr B·t + 2c(1 − cos t).
struct Periodic2 {
    a: f64,
    b: [f64; 4],
    c: f64,
    cur: [f64; 4],
    evals: u64,
}

impl Periodic2 {
    fn new() -> Self {
        Periodic2 { a: 0.5, b: [-0.2, 1.0, -2.0, -0.1], c: 0.3, cur: [0.0; 4], evals: 0 }
    }
    fn exact(&self, t: f64) -> DMatrix<f64> {
        let th = self.a * t.sin();
        let p = DMatrix::from_row_slice(2, 2, &[th.cos(), -th.sin(), th.sin(), th.cos()]);
        let eb = (DMatrix::from_row_slice(2, 2, &self.b) * t).exp();
        p * eb * (self.c * (1.0 - t.cos())).exp()
    }
    fn trace_integral(&self, t: f64) -> f64 {
        (self.b[0] + self.b[3]) * t + 2.0 * self.c * (1.0 - t.cos())
    }
}

impl LinearOde for Periodic2 {
    fn dim(&self) -> usize {
        2
    }
    fn eval_a(&mut self, t: f64) {
        self.evals += 1;
        let th = self.a * t.sin();
        let thd = self.a * t.cos();
        let (cs, sn) = (th.cos(), th.sin());
        let p = [cs, -sn, sn, cs];
        let b = &self.b;
        // P B
        let pb = [p[0] * b[0] + p[1] * b[2], p[0] * b[1] + p[1] * b[3], p[2] * b[0] + p[3] * b[2], p[2] * b[1] + p[3] * b[3]];
        // (P B) Pᵀ
        let m = [
            pb[0] * p[0] + pb[1] * p[1],
            pb[0] * p[2] + pb[1] * p[3],
            pb[2] * p[0] + pb[3] * p[1],
            pb[2] * p[2] + pb[3] * p[3],
        ];
        let s = self.c * t.sin();
        self.cur = [m[0] + s, m[1] - thd, m[2] + thd, m[3] + s];
    }
    fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
        for j in 0..m {
            y[j] = self.cur[0] * x[j] + self.cur[1] * x[m + j];
            y[m + j] = self.cur[2] * x[j] + self.cur[3] * x[m + j];
        }
    }
    fn dense_a(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.cur);
    }
    fn a_evaluations(&self) -> u64 {
        self.evals
    }
}

/// y' = λ y (scalar), counting evaluations.
struct Decay {
    lambda: f64,
    evals: u64,
}
impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        self.evals += 1;
        dy[0] = self.lambda * y[0];
    }
}

/// Nonlinear test problem with a known solution: the Volterra-free "rotating logistic"
/// y1' = −y2 + y1(1 − r²)/2·0, kept simple: y' = [y2, −y1] scaled by (1 + 0.5 sin t), whose
/// solution is a rotation by the angle φ(t) = t + 0.5(1 − cos t).
struct TimeScaledOscillator;
impl OdeSystem for TimeScaledOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let s = 1.0 + 0.5 * t.sin();
        dy[0] = s * y[1];
        dy[1] = -s * y[0];
    }
}
fn oscillator_exact(t: f64) -> [f64; 2] {
    let phi = t + 0.5 * (1.0 - t.cos());
    [phi.cos() * 1.0 + phi.sin() * 0.0, -phi.sin()]
}

fn err_max(a: &[f64], b: &DMatrix<f64>) -> f64 {
    let mut e = 0.0f64;
    for i in 0..2 {
        for j in 0..2 {
            e = e.max((a[i * 2 + j] - b[(i, j)]).abs());
        }
    }
    e
}

/// Φ(t1) of Periodic2 with `method` at K fixed steps (single pass, m = 2).
fn ftm_fixed(method: Method, k: u64, t1: f64, max_order: Option<usize>) -> (Vec<f64>, u64, floquet_lab::integrators::Stats) {
    let mut sys = Periodic2::new();
    let mut x = vec![1.0, 0.0, 0.0, 1.0];
    let opts = Options { fixed_steps: Some(k), max_order, ..Options::default() };
    let st = integrate_linear(method, &mut sys, 0.0, t1, &mut x, 2, &opts).unwrap();
    (x, sys.evals, st)
}

fn observed_order(method: Method, k: u64, max_order: Option<usize>) -> (f64, f64, f64) {
    let exact = Periodic2::new().exact(2.0 * PI);
    let (x1, _, _) = ftm_fixed(method, k, 2.0 * PI, max_order);
    let (x2, _, _) = ftm_fixed(method, 2 * k, 2.0 * PI, max_order);
    let (e1, e2) = (err_max(&x1, &exact), err_max(&x2, &exact));
    ((e1 / e2).log2(), e1, e2)
}

// ---------------------------------------------------------------------------------------
// Orders at fixed steps
// ---------------------------------------------------------------------------------------

#[test]
fn observed_orders_at_fixed_steps() {
    // (method, K, expected order = MethodInfo::convergence_order)
    let cases: &[(Method, u64)] = &[
        (Method::Hamming, 128),
        (Method::Abm4, 64),
        (Method::Gear, 64),
        (Method::GearBdf, 64),
        (Method::ShampineGordon, 32),
        (Method::Hsu, 32),
        (Method::Magnus4, 16),
        (Method::Magnus6, 16),
        (Method::Gauss6, 16),
    ];
    for &(m, k) in cases {
        let (p, e1, e2) = observed_order(m, k, None);
        let want = m.info().convergence_order as f64;
        println!("{:<16} K={:<4} err {:.3e} -> {:.3e}  order {:.2} (want {})", m.name(), k, e1, e2, p, want);
        assert!((p - want).abs() <= 0.3, "{}: observed order {p:.2}, expected {want}", m.name());
    }
}

#[test]
fn variable_order_methods_at_other_fixed_orders() {
    // Shampine-Gordon at order k is order k+1 (local extrapolation); Gear at q is order q.
    let (p, _, _) = observed_order(Method::ShampineGordon, 32, Some(2));
    assert!((p - 3.0).abs() <= 0.3, "SG k=2: {p}");
    let (p, _, _) = observed_order(Method::Gear, 32, Some(2));
    assert!((p - 2.0).abs() <= 0.3, "Gear Adams q=2: {p}");
    let (p, _, _) = observed_order(Method::GearBdf, 64, Some(3));
    assert!((p - 3.0).abs() <= 0.3, "Gear BDF q=3: {p}");
}

/// A(t) = A0 + A1 cos t + A2 sin t, N×N, deterministic pseudo-random entries.
struct Fourier {
    n: usize,
    a: [Vec<f64>; 3],
    cur: Vec<f64>,
    evals: u64,
}
impl Fourier {
    fn new(n: usize) -> Self {
        let mut seed: u64 = 12345;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let scale = 3.0 / (n as f64).sqrt();
        let mut mk = |shift: f64| (0..n * n).map(|k| next() * scale + if k % (n + 1) == 0 { shift } else { 0.0 }).collect::<Vec<_>>();
        let a = [mk(-0.3), mk(0.0), mk(0.0)];
        Fourier { n, a, cur: vec![0.0; n * n], evals: 0 }
    }
}
impl LinearOde for Fourier {
    fn dim(&self) -> usize {
        self.n
    }
    fn eval_a(&mut self, t: f64) {
        self.evals += 1;
        let (c, s) = (t.cos(), t.sin());
        for k in 0..self.n * self.n {
            self.cur[k] = self.a[0][k] + c * self.a[1][k] + s * self.a[2][k];
        }
    }
    fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
        let n = self.n;
        for i in 0..n {
            for j in 0..m {
                y[i * m + j] = (0..n).map(|k| self.cur[i * n + k] * x[k * m + j]).sum();
            }
        }
    }
    fn dense_a(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.cur);
    }
    fn a_evaluations(&self) -> u64 {
        self.evals
    }
}

/// The figures quoted in `gauss6`'s docs: error of Φ(2π) at K fixed steps and A(t)
/// evaluations on Periodic2, and on a 20×20 Fourier-type A(t) also the time per FTM.
/// Prints; asserts only the ranking that the docs claim.
#[test]
fn measure_linear_methods() {
    let exact = Periodic2::new().exact(2.0 * PI);
    let mut e32 = std::collections::HashMap::new();
    for m in [Method::Gauss6, Method::Magnus6, Method::Magnus4, Method::Hsu, Method::Rk4] {
        let mut line = format!("{:<8}", m.name());
        for k in [16u64, 32, 64] {
            let (x, ev, _) = ftm_fixed(m, k, 2.0 * PI, None);
            let e = err_max(&x, &exact);
            if k == 32 {
                e32.insert(m.name(), e);
            }
            line += &format!(" K={k}: {e:.1e} ({ev} A)");
        }
        println!("{line}");
    }
    assert!(e32["gauss6"] < e32["magnus6"] && e32["magnus6"] < e32["magnus4"] / 10.0 && e32["magnus4"] < e32["rk4"]);

    for n in [4usize, 20] {
        let ident = |n: usize| (0..n * n).map(|k| if k % (n + 1) == 0 { 1.0 } else { 0.0 }).collect::<Vec<f64>>();
        let mut reference = ident(n);
        let opts = Options { fixed_steps: Some(1024), ..Options::default() };
        integrate_linear(Method::Magnus6, &mut Fourier::new(n), 0.0, 2.0 * PI, &mut reference, n, &opts).unwrap();
        let scale = reference.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for m in [Method::Gauss6, Method::Magnus6, Method::Magnus4, Method::Rk4] {
            let mut line = format!("N={n} {:<8}", m.name());
            for k in [32u64, 64, 128] {
                let opts = Options { fixed_steps: Some(k), ..Options::default() };
                let reps = 20;
                let t = std::time::Instant::now();
                let mut x = ident(n);
                for _ in 0..reps {
                    x = ident(n);
                    integrate_linear(m, &mut Fourier::new(n), 0.0, 2.0 * PI, &mut x, n, &opts).unwrap();
                }
                let us = t.elapsed().as_secs_f64() / reps as f64 * 1e6;
                let e = x.iter().zip(&reference).fold(0.0f64, |a, (p, q)| a.max((p - q).abs())) / scale;
                line += &format!(" K={k}: {e:.1e} {us:.0} us");
            }
            println!("{line}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Hamming (DHPCG): a worked example of the control, checked step by step
// ---------------------------------------------------------------------------------------

/// Ralston's RK4 for y' = −y, typed again from the tableau (docs/numerics.md §2).
fn ralston_decay(y: f64, h: f64) -> f64 {
    let k1 = -y;
    let k2 = -(y + 0.4 * h * k1);
    let k3 = -(y + h * (0.29697760924775360 * k1 + 0.15875964497103583 * k2));
    let k4 = -(y + h * (0.21810038822592047 * k1 - 3.0509651486929308 * k2 + 3.8328647604670103 * k3));
    y + h * (0.17476028226269037 * k1 - 0.55148066287873294 * k2 + 1.2055355993965235 * k3 + 0.17118478121951903 * k4)
}

fn run_hamming_decay(t1: f64) -> (Result<floquet_lab::integrators::Stats, IntegrationError>, f64, u64, Vec<HammingEvent>) {
    let mut sys = Decay { lambda: -1.0, evals: 0 };
    let mut y = [1.0];
    let mut trace = Vec::new();
    let mut record = |e| trace.push(e);
    let mut hm = Hamming::observed(&mut record);
    let opts = Options { h_init: Some(0.5), atol: 1e-6, ..Options::default() };
    let r = floquet_lab::integrators::Integrator::integrate(&mut hm, &mut sys, 0.0, t1, &mut y, &opts);
    (r, y[0], sys.evals, trace)
}

/// Run-length summary of the trace: ("start", h) / ("halve", h_new) / ("double", h_new) /
/// ("steps", h) with the count of accepted steps.
fn summarize(tr: &[HammingEvent]) -> Vec<(&'static str, f64, usize)> {
    let mut out: Vec<(&'static str, f64, usize)> = Vec::new();
    for e in tr {
        match e {
            HammingEvent::StartTest { h, accepted, .. } => out.push((if *accepted { "start-ok" } else { "start-fail" }, *h, 1)),
            HammingEvent::StartPoint { .. } => {}
            HammingEvent::Halve { h_new, .. } => out.push(("halve", *h_new, 1)),
            HammingEvent::Double { h_new, .. } => out.push(("double", *h_new, 1)),
            HammingEvent::Accept { h, .. } => match out.last_mut() {
                Some(("steps", hh, c)) if *hh == *h => *c += 1,
                _ => out.push(("steps", *h, 1)),
            },
        }
    }
    out
}

#[test]
fn hamming_dhpcg_control_worked_example() {
    // y' = −y, y(0) = 1 on [0, 6], h0 = 0.5, ε = 1e-6, one component (weight 1).
    let (r, y, evals, tr) = run_hamming_decay(6.0);
    let st = r.unwrap();
    // The sequence of control decisions and step sizes.
    let want: Vec<(&str, f64, usize)> = vec![
        ("start-fail", 0.25, 1),  // δ = 1.52e-5 > ε
        ("start-ok", 0.125, 1),   // δ = 4.9e-7 ≤ ε; start grid 0.125, 0.25, 0.375
        ("halve", 0.0625, 1),     // first PC step from 0.375: δ = 9.6e-6 ≥ ε
        ("steps", 0.0625, 1),     // to 0.4375
        ("halve", 0.03125, 1),    // δ = 1.14e-6 ≥ ε
        ("steps", 0.03125, 6),    // to 0.625: ISTEP = 6, δ ≤ ε/50
        ("double", 0.0625, 1),
        ("steps", 0.0625, 38),    // to 3.0
        ("double", 0.125, 1),
        ("steps", 0.125, 24),     // to 6.0 (h never above h0/4 here: IHLF = 2 at the end)
    ];
    assert_eq!(summarize(&tr), want);
    assert_eq!((st.steps, st.rejected, st.halvings, st.doublings), (72, 2, 4, 2));
    // evaluations: start 12 + 7·(2 bisections) + 2 per accepted PC step + 3 per PC halving
    assert_eq!(st.rhs_evaluations, 12 + 7 * 2 + 2 * 69 + 3 * 2);
    assert_eq!(evals, st.rhs_evaluations);
    assert_eq!(st.last_step, 0.125);
    assert!((y - (-6.0f64).exp()).abs() < 2e-7, "y(6) = {y}, error {:e}", y - (-6.0f64).exp());

    // The doubling test is δ ≤ ε/50 at an even ISTEP ≥ 4: at ISTEP = 4 (x = 0.5625) δ was
    // 2.4e-8 > 2e-8 (no doubling), at ISTEP = 6 (x = 0.625) 1.1e-8.
    let delta_at = |xq: f64| {
        tr.iter()
            .find_map(|e| match e {
                HammingEvent::Accept { x, delta, .. } if (x - xq).abs() < 1e-12 => Some(*delta),
                _ => None,
            })
            .unwrap()
    };
    assert!(delta_at(0.5625) > 0.02e-6 && delta_at(0.625) <= 0.02e-6);

    // Independent hand computation of the start, the rejected step, the halving
    // interpolation and the first accepted PC step.
    let h = 0.125;
    let yhat = ralston_decay(1.0, 0.5);
    let a1 = ralston_decay(1.0, 0.25);
    let a2 = ralston_decay(a1, 0.25);
    assert!(((a2 - yhat).abs() / 15.0 - 1.5200508965e-5).abs() < 1e-13);
    let r1 = ralston_decay(1.0, h);
    let r2 = ralston_decay(r1, h);
    assert!(((r2 - a1).abs() / 15.0) <= 1e-6); // the new ŷ is the old first half step
    let r3 = ralston_decay(r2, h);
    let (f0, f1, f2, f3) = (-1.0, -r1, -r2, -r3);
    let y1 = 1.0 + h / 24.0 * (9.0 * f0 + 19.0 * f1 - 5.0 * f2 + f3);
    let f1 = -y1;
    let y2 = 1.0 + h / 3.0 * (f0 + 4.0 * f1 + f2);
    let f2 = -y2;
    let y3 = 1.0 + 3.0 * h / 8.0 * (f0 + 3.0 * f1 + 3.0 * f2 + f3);
    let f3 = -y3;
    let start: Vec<f64> = tr
        .iter()
        .filter_map(|e| match e {
            HammingEvent::StartPoint { y, .. } => Some(y[0]),
            _ => None,
        })
        .collect();
    assert_eq!(start.len(), 3);
    for (got, want) in start.iter().zip([y1, y2, y3]) {
        assert!((got - want).abs() < 1e-15, "start value {got} vs {want}");
    }
    // first PC attempt from 0.375 with D = 0: rejected
    let p = 1.0 + 4.0 * h / 3.0 * (2.0 * f3 - f2 + 2.0 * f1);
    let c = (9.0 * y3 - y1 + 3.0 * h * (-p + 2.0 * f3 - f2)) / 8.0;
    let d_rej = p - c;
    match &tr[5] {
        HammingEvent::Halve { x, delta, .. } => {
            assert_eq!(*x, 0.375);
            assert!((delta - d_rej.abs()).abs() < 1e-18, "{delta} vs {}", d_rej.abs());
        }
        e => panic!("expected the halving, got {e:?}"),
    }
    // halving: new back values at 0.3125 and 0.1875, D from the Simpson-3/8 residual
    let hn = 0.0625;
    let ya = (80.0 * y3 + 135.0 * y2 + 40.0 * y1 + 1.0) / 256.0 - 15.0 / 128.0 * hn * (f3 - 6.0 * f2 - f1);
    let yb = (12.0 * y3 + 135.0 * y2 + 108.0 * y1 + 1.0) / 256.0 - 3.0 / 128.0 * hn * (f3 + 18.0 * f2 - 9.0 * f1);
    let (fa, fb) = (-ya, -yb);
    // (the refined start values themselves are off by up to 8.5e-7: Simpson-3/8 over 3h)
    assert!((ya - (-0.3125f64).exp()).abs() < 1e-6 && (yb - (-0.1875f64).exp()).abs() < 1e-6);
    let d = 242.0 / 27.0 * (y3 - yb) - 121.0 / 36.0 * hn * (f3 + 3.0 * (fa + f2) + fb);
    // the accepted step to 0.4375: predictor, modifier (112/121), corrector (1/8), final (9/121)
    let p = yb + 4.0 * hn / 3.0 * (2.0 * f3 - fa + 2.0 * f2);
    let m = p - 112.0 / 121.0 * d;
    let c = (9.0 * y3 - y2 + 3.0 * hn * (-m + 2.0 * f3 - fa)) / 8.0;
    let dn = p - c;
    let y4 = c + 9.0 / 121.0 * dn;
    match &tr[6] {
        HammingEvent::Accept { x, delta, y, .. } => {
            assert_eq!(*x, 0.4375);
            assert!((delta - dn.abs()).abs() < 1e-18, "δ {delta} vs {}", dn.abs());
            assert!((y[0] - y4).abs() < 1e-15, "y {} vs {y4}", y[0]);
        }
        e => panic!("expected the accepted step, got {e:?}"),
    }
}

#[test]
fn hamming_end_point_by_hermite_interpolation() {
    // Same run to t1 = 5.9, which is not on the final grid (0.125): the step to 6.0 is
    // accepted and y(5.9) is the cubic Hermite interpolant on [5.875, 6.0].
    let (r, y, evals, tr) = run_hamming_decay(5.9);
    let st = r.unwrap();
    assert_eq!(st.steps, 72);
    assert_eq!(evals, 170);
    match tr.last().unwrap() {
        HammingEvent::Accept { x, .. } => assert_eq!(*x, 6.0),
        e => panic!("{e:?}"),
    }
    let err = (y - (-5.9f64).exp()).abs();
    assert!(err < 3e-7, "error at 5.9: {err:e}");
    // and the interpolant is not simply the end value
    assert!((y - (-6.0f64).exp()).abs() > 1e-4);
}

#[test]
fn hamming_gives_up_after_ten_bisections() {
    // λ = −50 so that the start test value cannot round to zero at h0/2^10
    let mut sys = Decay { lambda: -50.0, evals: 0 };
    let mut y = [1.0];
    let opts = Options { h_init: Some(0.5), atol: 1e-30, ..Options::default() };
    let r = integrate(Method::Hamming, &mut sys, 0.0, 1.0, &mut y, &opts);
    match r {
        Err(IntegrationError::StepTooSmall { h, .. }) => assert_eq!(h, 0.5 / 1024.0),
        other => panic!("{other:?}"),
    }
    // start: f0 + first step (3) + 10 rounds of 7
    assert_eq!(sys.evals, 4 + 70);
}

#[test]
fn hamming_interpolation_formulas_are_exact_for_quartics() {
    // The halving formulas of §2.4 reproduce y at x_n − h/2 and x_n − 3h/2 for y = t⁴
    // (h = 1, x_n = 0, h_new = ½); checked here on the formulas as the module uses them.
    let y = |t: f64| t.powi(4);
    let f = |t: f64| 4.0 * t.powi(3);
    let hn = 0.5;
    let ya = (80.0 * y(0.0) + 135.0 * y(-1.0) + 40.0 * y(-2.0) + y(-3.0)) / 256.0
        - 15.0 / 128.0 * hn * (f(0.0) - 6.0 * f(-1.0) - f(-2.0));
    let yb = (12.0 * y(0.0) + 135.0 * y(-1.0) + 108.0 * y(-2.0) + y(-3.0)) / 256.0
        - 3.0 / 128.0 * hn * (f(0.0) + 18.0 * f(-1.0) - 9.0 * f(-2.0));
    assert!((ya - y(-0.5)).abs() < 1e-13, "{ya}");
    assert!((yb - y(-1.5)).abs() < 1e-13, "{yb}");
}

// ---------------------------------------------------------------------------------------
// Magnus, Hsu, Gauss: Liouville
// ---------------------------------------------------------------------------------------

#[test]
fn liouville_determinant() {
    let t1 = 3.0; // not a period: ∫ tr A = −0.9 + 0.6(1 − cos 3)
    let sys = Periodic2::new();
    let want = sys.trace_integral(t1).exp();
    // (method, K, bound on |det Φ / exp ∫tr A − 1|)
    for (m, k, bound) in [
        (Method::Magnus4, 32u64, 1e-7),
        (Method::Magnus6, 32, 1e-11),
        (Method::Hsu, 32, 2e-3),
        (Method::Gauss6, 32, 1e-9),
    ] {
        let (x, _, _) = ftm_fixed(m, k, t1, None);
        let det = x[0] * x[3] - x[1] * x[2];
        let rel = (det / want - 1.0).abs();
        println!("{}: det error {rel:.2e}", m.name());
        assert!(rel < bound, "{}: |det/exp∫trA − 1| = {rel:e}", m.name());
    }
    // Hsu's trapezoidal quadrature of tr A is second order: K → 2K divides the error by 4
    let rel = |k| {
        let (x, _, _) = ftm_fixed(Method::Hsu, k, t1, None);
        ((x[0] * x[3] - x[1] * x[2]) / want - 1.0).abs()
    };
    let ratio = rel(32) / rel(64);
    assert!((ratio - 4.0).abs() < 0.2, "Hsu det error ratio {ratio}");
}

#[test]
fn linear_only_methods_refuse_general_systems() {
    for m in Method::ALL.iter().copied() {
        let lin = matches!(m, Method::Hsu | Method::Magnus4 | Method::Magnus6 | Method::Gauss6);
        assert_eq!(m.info().linear_only, lin, "{}", m.name());
        if lin {
            let mut sys = Decay { lambda: -1.0, evals: 0 };
            let mut y = [1.0];
            let opts = Options { fixed_steps: Some(8), ..Options::default() };
            match integrate(m, &mut sys, 0.0, 1.0, &mut y, &opts) {
                Err(IntegrationError::InvalidOption(msg)) => assert!(msg.contains("linear"), "{msg}"),
                other => panic!("{}: {other:?}", m.name()),
            }
            assert_eq!(sys.evals, 0);
        }
    }
}

#[test]
fn exponential_methods_count_a_evaluations() {
    for (m, k, want) in [(Method::Hsu, 20u64, 21u64), (Method::Magnus4, 20, 40), (Method::Magnus6, 20, 60), (Method::Gauss6, 20, 60)] {
        let (_, evals, st) = ftm_fixed(m, k, 2.0 * PI, None);
        assert_eq!((evals, st.rhs_evaluations, st.steps), (want, want, k), "{}", m.name());
    }
}

// ---------------------------------------------------------------------------------------
// Gear and Shampine-Gordon: tolerance proportionality, order changes, exact end
// ---------------------------------------------------------------------------------------

/// Records the largest t at which f was evaluated.
struct Recording<S> {
    inner: S,
    t_max: f64,
}
impl<S: OdeSystem> OdeSystem for Recording<S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.t_max = self.t_max.max(t);
        self.inner.rhs(t, y, dy);
    }
}

fn adaptive_errors(m: Method, tol: f64) -> (f64, f64, floquet_lab::integrators::Stats, floquet_lab::integrators::Stats) {
    let exact = Periodic2::new().exact(2.0 * PI);
    let opts = Options::with_tol(m, tol);
    let mut sys = Periodic2::new();
    let mut x = vec![1.0, 0.0, 0.0, 1.0];
    let s1 = integrate_linear(m, &mut sys, 0.0, 2.0 * PI, &mut x, 2, &opts).unwrap();
    let e1 = err_max(&x, &exact);
    let mut osc = Recording { inner: TimeScaledOscillator, t_max: f64::NEG_INFINITY };
    let mut y = [1.0, 0.0];
    let s2 = integrate(m, &mut osc, 0.0, 10.0, &mut y, &opts).unwrap();
    assert_eq!(osc.t_max, 10.0, "{}: f evaluated up to {} (must end exactly at t1)", m.name(), osc.t_max);
    let ex = oscillator_exact(10.0);
    let e2 = (y[0] - ex[0]).abs().max((y[1] - ex[1]).abs());
    (e1, e2, s1, s2)
}

#[test]
fn gear_and_shampine_gordon_tolerance_proportionality() {
    for m in [Method::Gear, Method::GearBdf, Method::ShampineGordon] {
        let mut prev: Option<(f64, f64, u64)> = None;
        for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let (e1, e2, s1, s2) = adaptive_errors(m, tol);
            println!(
                "{:<16} tol {tol:.0e}: FTM err/tol {:.2} ({} f, {} order changes, last order {}); oscillator err/tol {:.2} ({} f)",
                m.name(), e1 / tol, s1.rhs_evaluations, s1.order_changes, s1.last_order, e2 / tol, s2.rhs_evaluations
            );
            // achieved error within a factor 20 of the tolerance on both problems
            for (e, what) in [(e1, "FTM"), (e2, "oscillator")] {
                assert!(e / tol < 20.0 && e / tol > 0.05, "{} {what}: err {e:e} at tol {tol:e}", m.name());
            }
            // the order really varies, and goes up as the tolerance tightens
            assert!(s1.order_changes >= 3 && s2.order_changes >= 3, "{}: order changes {} {}", m.name(), s1.order_changes, s2.order_changes);
            if let Some((p1, p2, nfe)) = prev {
                // 100× tighter tolerance: at least 10× smaller error (proportionality), more work
                assert!(e1 < p1 / 10.0 && e2 < p2 / 10.0, "{} at {tol:e}: {e1:e} vs {p1:e}, {e2:e} vs {p2:e}", m.name());
                assert!(s1.rhs_evaluations > nfe);
            }
            prev = Some((e1, e2, s1.rhs_evaluations));
        }
        let (_, _, s, _) = adaptive_errors(m, 1e-8);
        assert!(s.last_order >= 5, "{}: order at 1e-8 is {}", m.name(), s.last_order);
    }
}

#[test]
fn multistep_methods_cost_two_evaluations_per_step() {
    // Hamming, ABM4 and Shampine-Gordon are PECE: two f per step after the start; Gear's
    // functional iteration at least two.
    let exact = Periodic2::new().exact(2.0 * PI);
    // The predictor's and the corrector's f are at the same time: one A(t) serves both.
    for (m, k, start) in [(Method::Hamming, 100u64, 16u64), (Method::Abm4, 100, 13)] {
        let (x, evals, st) = ftm_fixed(m, k, 2.0 * PI, None);
        assert_eq!(st.rhs_evaluations, start + 2 * (k - 3), "{}", m.name());
        let (_, more, _) = ftm_fixed(m, k + 10, 2.0 * PI, None);
        assert_eq!(more - evals, 10, "{}: one A(t) a PECE step", m.name());
        assert_eq!(st.steps, k);
        assert!(err_max(&x, &exact) < 1e-5);
    }
    // SG at fixed order 4: f0 + 4 RK4 steps (4 f each) + 2 per PECE step
    let (_, _, st) = ftm_fixed(Method::ShampineGordon, 100, 2.0 * PI, None);
    assert_eq!((st.rhs_evaluations, st.steps), (1 + 4 * 4 + 2 * 96, 100));
    let (_, _, s1, _) = adaptive_errors(Method::ShampineGordon, 1e-6);
    assert!(s1.rhs_evaluations <= 2 * (s1.steps + s1.rejected) + 1);
}

// ---------------------------------------------------------------------------------------
// Non-finite values
// ---------------------------------------------------------------------------------------

struct NanAfter(f64);
impl OdeSystem for NanAfter {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let v = if t > self.0 { f64::NAN } else { 1.0 };
        dy[0] = v * y[1];
        dy[1] = -y[0];
    }
}
struct NanLinear(Periodic2, f64);
impl LinearOde for NanLinear {
    fn dim(&self) -> usize {
        2
    }
    fn eval_a(&mut self, t: f64) {
        self.0.eval_a(t);
        if t > self.1 {
            self.0.cur[0] = f64::NAN;
        }
    }
    fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
        self.0.apply(x, y, m)
    }
    fn dense_a(&self, out: &mut [f64]) {
        self.0.dense_a(out)
    }
    fn a_evaluations(&self) -> u64 {
        self.0.evals
    }
}

#[test]
fn non_finite_values_are_reported_with_the_step() {
    let mine = [
        Method::Hamming,
        Method::Abm4,
        Method::Gear,
        Method::GearBdf,
        Method::ShampineGordon,
        Method::Hsu,
        Method::Magnus4,
        Method::Magnus6,
        Method::Gauss6,
    ];
    for m in mine {
        for fixed in [Some(40u64), None] {
            if fixed.is_none() && !m.is_adaptive() {
                continue;
            }
            let opts = match fixed {
                Some(k) => Options { fixed_steps: Some(k), ..Options::default() },
                None => Options::with_tol(m, 1e-6),
            };
            let mut sys = NanLinear(Periodic2::new(), 1.0);
            let mut x = vec![1.0, 0.0, 0.0, 1.0];
            match integrate_linear(m, &mut sys, 0.0, 2.0, &mut x, 2, &opts) {
                Err(IntegrationError::NonFinite { t, step }) => {
                    assert!(t > 1.0 && t <= 2.0 && step >= 1, "{} {fixed:?}: t {t} step {step}", m.name());
                    if fixed.is_some() {
                        // h = 0.05: the first step that reaches past t = 1 is step 21 (20 for
                        // methods that evaluate inside the step)
                        assert!((20..=22).contains(&step), "{} {fixed:?}: step {step}", m.name());
                    }
                }
                other => panic!("{} {fixed:?}: {other:?}", m.name()),
            }
            if !m.info().linear_only {
                let mut y = [1.0, 0.0];
                let r = integrate(m, &mut NanAfter(1.0), 0.0, 2.0, &mut y, &opts);
                assert!(matches!(r, Err(IntegrationError::NonFinite { .. })), "{} {fixed:?}: {r:?}", m.name());
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Stiffness: BDF with Newton versus Adams with functional iteration; ABM4's control
// ---------------------------------------------------------------------------------------

/// y' = −1000 (y − cos t) − sin t, y(0) = 1: solution cos t, stiff (λ = −1000).
struct StiffCos;
impl OdeSystem for StiffCos {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -1000.0 * (y[0] - t.cos()) - t.sin();
    }
}

#[test]
fn gear_bdf_handles_stiffness_that_adams_cannot() {
    let opts = Options { rtol: 1e-6, atol: 1e-6, ..Options::default() };
    let mut y = [1.0];
    let bdf = integrate(Method::GearBdf, &mut StiffCos, 0.0, 2.0, &mut y, &opts).unwrap();
    assert!((y[0] - 2f64.cos()).abs() < 1e-5, "bdf error {:e}", y[0] - 2f64.cos());
    let mut y = [1.0];
    let adams = integrate(Method::Gear, &mut StiffCos, 0.0, 2.0, &mut y, &opts).unwrap();
    assert!((y[0] - 2f64.cos()).abs() < 1e-5);
    println!("stiff: bdf {} steps {} f, adams {} steps {} f", bdf.steps, bdf.rhs_evaluations, adams.steps, adams.rhs_evaluations);
    // Adams is held to h|λ| ≲ 1 by its functional iteration / stability; BDF is not.
    assert!(bdf.steps * 10 < adams.steps, "bdf {} vs adams {}", bdf.steps, adams.steps);
    assert!(bdf.last_step > 0.01, "BDF's last step {}", bdf.last_step);
}

#[test]
fn abm4_control_reaches_t1_exactly_and_tightens() {
    let mut prev = f64::INFINITY;
    for tol in [1e-4, 1e-6, 1e-8] {
        let opts = Options::with_tol(Method::Abm4, tol);
        let mut osc = Recording { inner: TimeScaledOscillator, t_max: f64::NEG_INFINITY };
        let mut y = [1.0, 0.0];
        let st = integrate(Method::Abm4, &mut osc, 0.0, 10.0, &mut y, &opts).unwrap();
        assert_eq!(osc.t_max, 10.0);
        let ex = oscillator_exact(10.0);
        let e = (y[0] - ex[0]).abs().max((y[1] - ex[1]).abs());
        // per-step control: the global error is a modest multiple of tol, shrinking with it
        assert!(e < 100.0 * tol && e < prev / 20.0, "tol {tol:e}: err {e:e}");
        assert!(st.rejected > 0 || tol < 1e-4);
        prev = e;
    }
}

/// y1' = −y1, y2' = −y2 with y2(0) = 1000: the second component's absolute errors are
/// 1000× larger.
struct TwoDecays;
impl OdeSystem for TwoDecays {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -y[0];
        dy[1] = -y[1];
    }
}

#[test]
fn hamming_error_weights_are_the_ssp_a_i() {
    let run = |weights: Option<Vec<f64>>| {
        let mut trace = Vec::new();
        let mut record = |e| trace.push(e);
        let mut hm = Hamming::observed(&mut record);
        let mut y = [1.0, 1000.0];
        let opts = Options { h_init: Some(0.5), atol: 1e-6, weights, ..Options::default() };
        let st = floquet_lab::integrators::Integrator::integrate(&mut hm, &mut TwoDecays, 0.0, 6.0, &mut y, &opts).unwrap();
        (st, summarize(&trace))
    };
    // weights (1, 0): the control sees only y1, exactly the one-component worked example
    let (st, tr) = run(Some(vec![1.0, 0.0]));
    let (_, _, _, tr1) = run_hamming_decay(6.0);
    assert_eq!(tr, summarize(&tr1));
    assert_eq!((st.steps, st.halvings, st.doublings), (72, 4, 2));
    // default weights 1/N = ½: y2 dominates Σ a_i|D_i| (500× the worked example's), so the
    // start needs more bisections and the run more steps
    let (st2, _) = run(None);
    assert!(st2.halvings > st.halvings && st2.steps > 2 * st.steps, "{st2:?}");
    // wrong length is refused
    let mut y = [1.0, 1000.0];
    let opts = Options { weights: Some(vec![1.0]), ..Options::default() };
    assert!(matches!(integrate(Method::Hamming, &mut TwoDecays, 0.0, 1.0, &mut y, &opts), Err(IntegrationError::InvalidOption(_))));
}

/// Hamming lands on an off-grid t1 with an interpolant of the method's order: for
/// y' = 4t³ the Ralston start and the PC steps are exact (polynomial of degree 4), so the
/// error at t1 is the interpolant's alone. The cubic Hermite used before gave 1.5e-7 and
/// 2.1e-7 here at ε = 1e-12 (an error floor of h⁴/16); the quintic Hermite is exact for
/// degree 5.
#[test]
fn hamming_end_point_has_no_error_floor() {
    struct Quartic;
    impl OdeSystem for Quartic {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = 4.0 * t * t * t;
        }
    }
    for t1 in [1.0, 1.01, 1.0123, 1.1] {
        let mut y = [0.0];
        let opts = Options { h_init: Some(0.05), ..Options::with_tol(Method::Hamming, 1e-12) };
        integrate(Method::Hamming, &mut Quartic, 0.0, t1, &mut y, &opts).unwrap();
        let exact = t1 * t1 * t1 * t1;
        let err = (y[0] - exact).abs() / exact;
        assert!(err < 1e-14, "t1 = {t1}: relative error {err:.2e}");
    }
}

// ---------------------------------------------------------------------------------------
// A coefficient with jumps: Meissner's equation
// ---------------------------------------------------------------------------------------

/// Meissner's equation x'' + (a + b·sgn cos t) x = 0 as X' = A(t) X, X = (x, x'): A(t) is
/// piecewise constant with jumps at π/2 and 3π/2, k = a + b on the outer quarters and
/// a − b < 0 in between.
struct Meissner {
    a: f64,
    b: f64,
    k: f64,
}

impl Meissner {
    const A: f64 = 0.25;
    const B: f64 = 1.0;
    fn new() -> Self {
        Meissner { a: Self::A, b: Self::B, k: 0.0 }
    }
    /// exp(τ [[0, 1], [−k, 0]]) in closed form (cos/sin for k > 0, cosh/sinh for k < 0).
    fn step(k: f64, tau: f64) -> DMatrix<f64> {
        let w = k.abs().sqrt();
        let (c, s, ws) = if k > 0.0 {
            ((w * tau).cos(), (w * tau).sin() / w, -w * (w * tau).sin())
        } else {
            ((w * tau).cosh(), (w * tau).sinh() / w, w * (w * tau).sinh())
        };
        DMatrix::from_row_slice(2, 2, &[c, s, ws, c])
    }
    /// Φ(2π) = e^{A₊π/2} e^{A₋π} e^{A₊π/2}, independent of the integrators.
    fn exact_ftm() -> DMatrix<f64> {
        let (plus, minus) = (Self::A + Self::B, Self::A - Self::B);
        Self::step(plus, PI / 2.0) * Self::step(minus, PI) * Self::step(plus, PI / 2.0)
    }
}

impl LinearOde for Meissner {
    fn dim(&self) -> usize {
        2
    }
    fn eval_a(&mut self, t: f64) {
        self.k = self.a + self.b * t.cos().signum();
    }
    fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
        for j in 0..m {
            y[j] = x[m + j];
            y[m + j] = -self.k * x[j];
        }
    }
    fn dense_a(&self, out: &mut [f64]) {
        out.copy_from_slice(&[0.0, 1.0, -self.k, 0.0]);
    }
    fn a_evaluations(&self) -> u64 {
        0
    }
}

/// Gear and Gear-BDF compute the FTM of a coefficient with jumps. At a jump the error test
/// fails three times in a row, DIFSUB restarts at order 1 with h kept, and at order 1 the
/// published DIFSUB ends with KFLAG = −4 (which stopped every such FTM); the port divides
/// h by 10 there, as Hindmarsh's GEAR and LSODE do, and steps through the jump. The
/// reference is the closed-form product of matrix exponentials. Measured error/tol: 3.4 to
/// 7.3 (Adams), 4.2 to 39 (BDF) at tol 1e-6, 1e-8, 1e-10; allowed 100.
#[test]
fn gear_solves_an_ftm_whose_coefficient_jumps() {
    let exact = Meissner::exact_ftm();
    assert!((exact.determinant() - 1.0).abs() < 1e-13, "det of the reference {}", exact.determinant());
    for m in [Method::Gear, Method::GearBdf] {
        for tol in [1e-6, 1e-8, 1e-10] {
            let mut x = vec![1.0, 0.0, 0.0, 1.0];
            let st = integrate_linear(m, &mut Meissner::new(), 0.0, 2.0 * PI, &mut x, 2, &Options::with_tol(m, tol))
                .unwrap_or_else(|e| panic!("{} at tol {tol:e}: {e}", m.name()));
            let err = (0..4).map(|i| (x[i] - exact[(i / 2, i % 2)]).abs() / exact[(i / 2, i % 2)].abs().max(1.0)).fold(0.0, f64::max);
            println!("meissner {:<8} tol {tol:.0e}: err/tol {:.1}, {} steps, {} rejected", m.name(), err / tol, st.steps, st.rejected);
            assert!(err < 100.0 * tol, "{} at tol {tol:e}: error {err:e}", m.name());
        }
    }
}

/// The median of `v` (the mean of the middle two for an even count).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 { v[m] } else { 0.5 * (v[m - 1] + v[m]) }
}

/// End-point errors over tol (mixed measure, at DETEST's t = 20) of `m` at rtol = atol = tol
/// on every problem of the DETEST subset, against `reference`.
fn detest_ratios(m: Method, tol: f64, reference: &[Vec<f64>]) -> Vec<f64> {
    detest::problems()
        .iter()
        .zip(reference)
        .map(|(d, r)| {
            let p = &d.problem;
            let mut y = p.y0();
            let opts = Options { max_steps: 10_000_000, ..Options::with_tol(m, tol) };
            integrate(m, &mut p.system(), p.t0, p.t1, &mut y, &opts).unwrap_or_else(|e| panic!("{m} on {}: {e}", p.name));
            zoo::mixed_error(&y, r) / tol
        })
        .collect()
}

/// ABM4's error is proportional to the tolerance as DOPRI5's is, over the DETEST subset
/// (tests/zoo/detest.rs) at tol 1e-4, 1e-6, 1e-8, 1e-10:
/// * at every tolerance, the median over the problems of ABM4's error ÷ DOPRI5's is at most
///   3 (measured 0.09, 0.38, 1.74, 1.30; with the per-step control before, 0.57, 2.4, 10.7
///   and 32);
/// * ABM4's median err/tol varies by less than 4× over the four tolerances (measured 0.96 to
///   2.34; DOPRI5's 2.46 to 3.57; per step it grew as tol^(−1/5), 2.37 to 148).
#[test]
fn abm4_error_tracks_dopri5_on_detest() {
    let reference: Vec<Vec<f64>> = detest::problems().iter().map(|d| d.problem.exact(detest::T1)).collect();
    let tols = [1e-4, 1e-6, 1e-8, 1e-10];
    let runs: Vec<(Vec<f64>, Vec<f64>)> = tols.iter().map(|&tol| (detest_ratios(Method::Abm4, tol, &reference), detest_ratios(Method::Dopri5, tol, &reference))).collect();
    for (j, d) in detest::problems().iter().enumerate() {
        let row = |f: fn(&(Vec<f64>, Vec<f64>)) -> &Vec<f64>| runs.iter().map(|r| format!("{:9.3}", f(r)[j])).collect::<String>();
        println!("DETEST {:<3} err/tol at 1e-4 … 1e-10: abm4 {} | dopri5 {}", d.problem.name, row(|r| &r.0), row(|r| &r.1));
    }
    let mut failures = vec![];
    let mut medians = vec![];
    for (tol, (abm, dp)) in tols.iter().zip(&runs) {
        let ratio = median(abm.iter().zip(dp).map(|(a, d)| a / d).collect());
        let (ma, md) = (median(abm.clone()), median(dp.clone()));
        println!("tol {tol:.0e}: median err/tol abm4 {ma:.2}, dopri5 {md:.2}; median of abm4 ÷ dopri5 {ratio:.2}");
        if !(ratio <= 3.0) {
            failures.push(format!("tol {tol:e}: median ABM4/DOPRI5 error ratio {ratio:.2}"));
        }
        medians.push(ma);
    }
    let spread = medians.iter().cloned().fold(0.0, f64::max) / medians.iter().cloned().fold(f64::INFINITY, f64::min);
    if !(spread < 4.0) {
        failures.push(format!("ABM4's median err/tol varies {spread:.1}× over the tolerances: {medians:?}"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}


/// ABM4 crosses the jumps of A(t) (tests/zoo's `JumpChain`, N = 8, jumps at π/2 and 3π/2)
/// in single pass and N-pass at tol 1e-4 … 1e-10, within 80·tol of Φ(2π) (measured 4.8× to
/// 41×; with the per-step control before, 37× to 341×). Per unit step alone a step across a
/// jump has a local error O(h), est/h does not fall with h, and ABM4 stopped with "step too
/// small" at the first jump at all seven tolerances; with the jump rule and the rounding
/// allowance (src/integrators/multistep/abm4.rs) such a step is tested per step.
#[test]
fn abm4_crosses_jumps() {
    let reference = zoo::JumpChain::new().phi(Method::Dop853, &Options::with_tol(Method::Dop853, 1e-13), true, true).unwrap();
    let mut failures = vec![];
    for k in 0..7 {
        let tol = 10f64.powi(-4 - k);
        for single in [true, false] {
            match zoo::JumpChain::new().phi(Method::Abm4, &Options::with_tol(Method::Abm4, tol), single, false) {
                Ok(phi) => {
                    let err = phi.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                    println!("abm4 jump chain tol {tol:.0e} single {single}: err/tol {:.1}", err / tol);
                    if !(err <= 80.0 * tol) {
                        failures.push(format!("tol {tol:e}, single pass {single}: error {err:.2e}"));
                    }
                }
                Err(e) => failures.push(format!("tol {tol:e}, single pass {single}: {e}")),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
