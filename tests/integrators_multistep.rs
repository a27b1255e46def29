//! Tests of the multistep and exponential integrators: Hamming (DHPCG), ABM4, Gear
//! (DIFSUB Adams and BDF), Shampine-Gordon (DE/STEP), Hsu, Magnus 4/6, Gauss-Legendre 6.

use floquet_lab::integrators::hamming::{Hamming, HammingEvent};
use floquet_lab::integrators::{
    integrate, integrate_linear, IntegrationError, LinearOde, Method, MatrixSystem, OdeSystem, Options,
};
use nalgebra::DMatrix;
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

/// A nonlinear problem: the Kepler-free logistic y' = y(1 − y) + cos t·0.1, reference from
/// a very tight DOPRI5 run.
struct Logistic;
impl OdeSystem for Logistic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * (1.0 - y[0]) + 0.1 * t.cos();
        dy[1] = -y[1] + y[0] * y[0];
    }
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

#[test]
fn measure_linear_methods() {
    let exact = Periodic2::new().exact(2.0 * PI);
    for m in [Method::Gauss6, Method::Magnus6, Method::Magnus4, Method::Hsu, Method::Rk4] {
        let mut line = format!("{:<8}", m.name());
        for k in [16u64, 32, 64] {
            let (x, ev, _) = ftm_fixed(m, k, 2.0 * PI, None);
            line += &format!(" K={k}: {:.1e} ({ev} A)", err_max(&x, &exact));
        }
        println!("{line}");
    }
}

#[test]
#[ignore]
fn debug_orders() {
    let exact = Periodic2::new().exact(2.0 * PI);
    for m in [Method::Hamming, Method::Abm4, Method::Gear, Method::GearBdf, Method::ShampineGordon] {
        let mut line = format!("{:<16}", m.name());
        for k in [16u64, 32, 64, 128, 256, 512, 1024] {
            let (x, _, _) = ftm_fixed(m, k, 2.0 * PI, None);
            line += &format!(" {:.2e}", err_max(&x, &exact));
        }
        println!("{line}");
    }
}
