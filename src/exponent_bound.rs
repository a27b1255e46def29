//! A first-order bound on how far the trim's errors move the exponents (docs/trim.md).
//!
//! The rotor's exponents are, for uncoupled blades, those of one blade's linearisation
//! x′ = A(ψ) x about its orbit y*(ψ) at the trimmed controls x*. The trim delivers
//! ỹ = y* + e (shooting residual, integration error, Fourier truncation) at controls
//! x̃ = x* + δx, and A(ψ) itself from a series with entry error ε_s. To first order
//! (λ a simple multiplier of the monodromy M with right and left eigenvectors v, w)
//!
//! δη = (1/2π) ∫₀^{2π} ℓ(ψ)ᵀ δA(ψ) r(ψ) dψ / (wᵀv),  r = Φ(ψ) v,  ℓᵀ = wᵀ Φ(ψ)⁻¹,
//!
//! with δA = Σ_c ∂A/∂y_c e_c + ε_s (rows 3, 4) + (dA/dx) δx. This module evaluates the
//! three coefficients per exponent (Φ by RK4 over 32 steps, ∂A/∂y_c by differences of the
//! dual-number Jacobian, trapezoidal quadrature of the periodic integrand) and the bound
//!
//! |δη| ≤ S_orbit·e_max + S_series·ε_s + Σ_u |∂η/∂x_u| δx_u,
//!
//! the last from the trim's own derivatives of M in the controls.

use crate::floquet;
use crate::integrators::Passage;
use crate::model::inflow::{InflowKind, InflowModel};
use crate::model::orbit::{FourierOrbit, Shooting};
use crate::model::trim::{Sensitivity, Trim, TrimMode};
use crate::model::Blade;
use crate::stability::{self, C64};
use nalgebra::{Complex, DMatrix, Matrix4, Vector4};
use serde::Serialize;
use std::f64::consts::TAU;

/// RK4 steps (and quadrature points) over one revolution.
const STEPS: usize = 32;
/// Difference step of ∂A/∂y.
const DY: f64 = 1e-6;

/// The bound and its parts.
#[derive(Clone, Debug, Serialize)]
pub struct ExponentBound {
    /// Bound on max |ỹ(ψ) − y*(ψ)| (rad, rad/rev): shooting residual carried over the
    /// revolution, integration tolerance, the series' truncation.
    pub orbit_error: f64,
    /// Bound on each unknown control's error (rad, or λ), from the trim residual.
    pub control_error: f64,
    /// Largest A(ψ) series error (absolute, per entry).
    pub series_error: f64,
    /// The blade's exponents the bound is for (from the RK4 monodromy).
    pub exponents: Vec<C64>,
    /// Per exponent: the bound on |δη| (orbit + series + controls).
    pub bounds: Vec<f64>,
    /// Per exponent, S_orbit: |δη| per unit of max |ỹ − y*| (to first order).
    pub orbit_coefficients: Vec<f64>,
    /// Per exponent, S_series: |δη| per unit of A(ψ) entry error.
    pub series_coefficients: Vec<f64>,
    /// Per exponent, |∂η/∂x_u| for each unknown control in the trim mode's order (empty
    /// when no trim iteration ran).
    pub control_coefficients: Vec<Vec<f64>>,
    /// Coupled blades only (docs/trim.md §5): the inflow border's series error (absolute,
    /// per entry of B, C, D), the inflow model's thrust error |δC_T|, and per exponent
    /// their coefficients |δη| per unit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub border_error: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thrust_error: Option<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub border_coefficients: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub thrust_coefficients: Vec<f64>,
    /// The largest of `bounds`.
    pub bound: f64,
}

impl ExponentBound {
    /// The bound from its parts (uncoupled: no border or thrust terms), `bound` the largest.
    #[allow(clippy::too_many_arguments)]
    fn new(
        orbit_error: f64,
        control_error: f64,
        series_error: f64,
        exponents: Vec<C64>,
        bounds: Vec<f64>,
        orbit_coefficients: Vec<f64>,
        series_coefficients: Vec<f64>,
        control_coefficients: Vec<Vec<f64>>,
    ) -> ExponentBound {
        let bound = bounds.iter().fold(0.0f64, |a, &b| a.max(b));
        ExponentBound {
            orbit_error,
            control_error,
            series_error,
            exponents,
            bounds,
            orbit_coefficients,
            series_coefficients,
            control_coefficients,
            border_error: None,
            thrust_error: None,
            border_coefficients: Vec::new(),
            thrust_coefficients: Vec::new(),
            bound,
        }
    }
}

/// A trim's own error terms, which a bound's coefficients multiply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrimErrors {
    pub orbit: f64,
    pub control: f64,
    pub series: f64,
    pub border: f64,
    pub thrust: f64,
}

/// A bound's coefficients reduced to one number per error term, for the next points of a
/// map's row (docs/trim.md §7): C_t = max_i S_{t,i}·m/|Re η_i| over the exponents i, with
/// m = min_i |Re η_i| (the control term's S the sum over the controls). For any errors e,
/// Σ_t C_t e_t / m is then at least max_i B_i/|Re η_i| with the bound's own coefficients,
/// the quantity a trim's figures are checked on; `age` counts the points it has been
/// carried to. The coefficients grow like 1/(distance between two eigenvalues) where two
/// meet, which the least |Re η| does not see: `closeness` is how close they are where the
/// coefficients were computed, as `api::run_margin_from` measures it (κ₀, docs/trim.md §7;
/// NaN until set, which leaves no estimate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensitivities {
    pub orbit: f64,
    pub control: f64,
    pub series: f64,
    pub border: f64,
    pub thrust: f64,
    pub closeness: f64,
    pub age: u32,
}

impl Sensitivities {
    /// The estimate of max_i B_i/|Re η_i| at a point with errors `e` whose exponents'
    /// least |Re η| is `m` (NaN-free inputs give a number; m = 0 gives ∞).
    pub fn relative(&self, e: &TrimErrors, m: f64) -> f64 {
        (self.orbit * e.orbit + self.control * e.control + self.series * e.series + self.border * e.border + self.thrust * e.thrust) / m
    }

    /// The coefficients times `factor`.
    pub fn scaled(&self, factor: f64) -> Sensitivities {
        let k = |v: f64| v * factor;
        Sensitivities { orbit: k(self.orbit), control: k(self.control), series: k(self.series), border: k(self.border), thrust: k(self.thrust), ..*self }
    }
}

impl ExponentBound {
    /// The error terms this bound was computed with.
    pub fn errors(&self) -> TrimErrors {
        TrimErrors {
            orbit: self.orbit_error,
            control: self.control_error,
            series: self.series_error,
            border: self.border_error.unwrap_or(0.0),
            thrust: self.thrust_error.unwrap_or(0.0),
        }
    }

    /// Its coefficients as [`Sensitivities`] (age 0, closeness unset); None when an exponent has Re η = 0
    /// or a coefficient is not a finite number.
    pub fn sensitivities(&self) -> Option<Sensitivities> {
        let m = least_damping(&self.exponents);
        if !(m > 0.0 && m.is_finite()) {
            return None;
        }
        let (mut c, n) = (Sensitivities { orbit: 0.0, control: 0.0, series: 0.0, border: 0.0, thrust: 0.0, closeness: f64::NAN, age: 0 }, self.exponents.len());
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        // A coefficient that is not a number counts as ∞ (f64::max would drop it).
        let big = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
        for i in 0..n {
            let w = m / self.exponents[i].re.abs();
            c.orbit = c.orbit.max(big(w * self.orbit_coefficients[i]));
            c.series = c.series.max(big(w * self.series_coefficients[i]));
            c.control = c.control.max(big(w * self.control_coefficients[i].iter().sum::<f64>()));
            c.border = c.border.max(big(w * at(&self.border_coefficients, i)));
            c.thrust = c.thrust.max(big(w * at(&self.thrust_coefficients, i)));
        }
        [c.orbit, c.control, c.series, c.border, c.thrust].iter().all(|v| v.is_finite()).then_some(c)
    }
}

/// min_i |Re η_i| (∞ for none): the m of [`Sensitivities`].
pub fn least_damping(exponents: &[C64]) -> f64 {
    exponents.iter().map(|e| e.re.abs()).fold(f64::INFINITY, f64::min)
}

/// The error terms of a trim solved by harmonic balance (the orbit's own estimate: no
/// shooting residual to carry over the revolution) for a rotor with the given series
/// errors and, for blades coupled by dynamic inflow, the `model` (its thrust error):
/// those a fresh [`bound`] or [`coupled_bound`] would compute. None for a shooting
/// orbit with a residual (its term needs the blade's Φ) or without a control bound.
pub fn trim_errors(blade: &Blade, tr: &Trim, model: Option<&InflowModel>, series_error: f64, border_error: f64) -> Option<TrimErrors> {
    if tr.shooting.residual != 0.0 {
        return None;
    }
    let (control, _) = controls(tr).ok()?;
    let thrust = model.map_or(0.0, |m| thrust_error(tr, m, blade.p.ct_sigma));
    Some(TrimErrors { orbit: orbit_error_terms(tr, &tr.shooting), control, series: series_error, border: if model.is_some() { border_error } else { 0.0 }, thrust })
}

/// The model's thrust error: the exact trim's C_T is σ·target, the model's σ·C_T/σ of the
/// orbit.
fn thrust_error(tr: &Trim, model: &InflowModel, target: f64) -> f64 {
    (model.sigma * (tr.loads.ct_sigma - target)).abs()
}

/// The controls' error bound ‖J⁻¹‖∞ · residual and the derivatives it came from (None
/// without derivatives and with a zero residual: error 0); Err when the trim has a
/// residual but no derivatives to carry it, or J is singular: no bound.
fn controls(tr: &Trim) -> Result<(f64, Option<&Sensitivity>), ()> {
    match &tr.sensitivity {
        Some(s) if tr.residual > 0.0 => {
            let inv = s.jac.clone().try_inverse().ok_or(())?;
            Ok(((0..inv.nrows()).map(|i| inv.row(i).iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max) * tr.residual, Some(s)))
        }
        None if tr.residual > 0.0 => Err(()),
        _ => Ok((0.0, None)),
    }
}

/// Φ at the step points and the blade's dense rows there.
struct Revolution {
    phi: Vec<Matrix4<f64>>,
    rows: Vec<[[f64; 4]; 2]>,
    psi: Vec<f64>,
}

fn a_of(rows: &[[f64; 4]; 2]) -> Matrix4<f64> {
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for c in 0..4 {
        a[(2, c)] = rows[0][c];
        a[(3, c)] = rows[1][c];
    }
    a
}

fn revolution(blade: &Blade, orbit: &FourierOrbit) -> Revolution {
    let h = TAU / STEPS as f64;
    let rows_at = |psi: f64| blade.rhs_and_jacobian(psi, &orbit.eval(psi)).1;
    let mut phi = Vec::with_capacity(STEPS + 1);
    let mut rows = Vec::with_capacity(STEPS + 1);
    let mut psi = Vec::with_capacity(STEPS + 1);
    let mut p = Matrix4::identity();
    let mut r0 = rows_at(0.0);
    for k in 0..STEPS {
        let t = k as f64 * h;
        phi.push(p);
        rows.push(r0);
        psi.push(t);
        let (a0, am) = (a_of(&r0), a_of(&rows_at(t + 0.5 * h)));
        r0 = rows_at(t + h);
        let a1 = a_of(&r0);
        let k1 = a0 * p;
        let k2 = am * (p + k1 * (0.5 * h));
        let k3 = am * (p + k2 * (0.5 * h));
        let k4 = a1 * (p + k3 * h);
        p += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    phi.push(p);
    Revolution { phi, rows, psi }
}

fn cvec(v: &nalgebra::DVector<Complex<f64>>) -> Vector4<Complex<f64>> {
    Vector4::new(v[0], v[1], v[2], v[3])
}

/// Bound on max |ỹ − y*| from the shooting residual, the integration tolerances and the
/// Fourier truncation.
fn orbit_error(tr: &Trim, sh: &Shooting, rev: &Revolution) -> f64 {
    let m = Matrix4::from_row_slice(&sh.monodromy) - Matrix4::identity();
    let inv_norm = m.try_inverse().map_or(f64::INFINITY, |i| row_sum_norm(&i));
    let phi_max = rev.phi.iter().map(row_sum_norm).fold(1.0, f64::max);
    phi_max * inv_norm * sh.residual + orbit_error_terms(tr, sh)
}

/// [`orbit_error`] without the shooting residual's term: the integration tolerances and
/// the Fourier truncation.
fn orbit_error_terms(tr: &Trim, sh: &Shooting) -> f64 {
    let ymax = sh.y0.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let acc = &tr.accuracy;
    10.0 * (acc.rtol * ymax + acc.atol) + tr.orbit.truncation_error
}

fn row_sum_norm(m: &Matrix4<f64>) -> f64 {
    (0..4).map(|i| (0..4).map(|j| m[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// The bound for a trimmed blade whose A(ψ) series has entry error `series_error` (0 when
/// A comes from dual numbers). None for a blade without an orbit (classic flap) or when a
/// multiplier is not simple enough for first-order theory (an eigenvector fails).
pub fn bound(blade: &Blade, tr: &Trim, series_error: f64) -> Option<ExponentBound> {
    if blade.variant.states() != 4 {
        return None;
    }
    let rev = revolution(blade, &tr.orbit);
    let mono = rev.phi[STEPS];
    let md = DMatrix::from_fn(4, 4, |i, j| mono[(i, j)]);
    let flat: Vec<f64> = (0..16).map(|i| mono[(i / 4, i % 4)]).collect();
    let mults = stability::multipliers(&flat, 4).ok()?;
    let mdt = md.transpose();
    let e_orbit = orbit_error(tr, &tr.shooting, &rev);
    // Control error: |δx| ≤ |J⁻¹| · residual (every residual at most tr.residual).
    // Trimmed controls with a residual but no derivatives to carry it: no bound.
    let (control_error, sens) = controls(tr).ok()?;
    let dmono = sens.map_or(&[][..], |s| s.dmono.as_slice());
    let inverses: Vec<Matrix4<f64>> = rev.phi[..STEPS].iter().map(|p| p.try_inverse()).collect::<Option<_>>()?;
    // ∂(rows)/∂y_c at each quadrature point, by differences.
    let drows: Vec<[[[f64; 4]; 2]; 4]> = (0..STEPS)
        .map(|k| {
            let y = tr.orbit.eval(rev.psi[k]);
            std::array::from_fn(|c| {
                let mut yp = y;
                yp[c] += DY;
                let rp = blade.rhs_and_jacobian(rev.psi[k], &yp).1;
                std::array::from_fn(|row| std::array::from_fn(|j| (rp[row][j] - rev.rows[k][row][j]) / DY))
            })
        })
        .collect();
    let mut exponents = Vec::with_capacity(4);
    let mut bounds = Vec::with_capacity(4);
    let (mut so, mut ss, mut sc) = (Vec::with_capacity(4), Vec::with_capacity(4), Vec::with_capacity(4));
    for l in &mults {
        let lc = l.c();
        let v = cvec(&stability::eigenvector(&md, lc)?);
        let w = cvec(&stability::eigenvector(&mdt, lc)?);
        let wv = w.dot(&v).norm();
        if !(wv > 0.0 && wv.is_finite()) {
            return None;
        }
        let (mut s_orbit, mut s_series) = (0.0, 0.0);
        for k in 0..STEPS {
            let pc = rev.phi[k].map(|x| Complex::new(x, 0.0));
            let r = pc * v;
            let ell = inverses[k].transpose().map(|x| Complex::new(x, 0.0)) * w;
            let r1: f64 = r.iter().map(|z| z.norm()).sum();
            s_series += (ell[2].norm() + ell[3].norm()) * r1;
            for d in &drows[k] {
                let dr = |row: usize| (0..4).fold(Complex::new(0.0, 0.0), |a, j| a + r[j] * d[row][j]);
                s_orbit += (ell[2] * dr(0) + ell[3] * dr(1)).norm();
            }
        }
        // Trapezoid over the period: Σ (2π/K) f / 2π = Σ f / K.
        let q = 1.0 / (STEPS as f64 * wv);
        let mut b = q * (s_orbit * e_orbit + s_series * series_error);
        // ∂η/∂x_u = wᵀ (∂M/∂x_u) v / (wᵀv · 2πλ).
        let mut s_control = Vec::with_capacity(dmono.len());
        for dm in dmono {
            let dmc = Matrix4::from_row_slice(dm).map(|x| Complex::new(x, 0.0));
            let d = (w.dot(&(dmc * v))).norm() / (wv * TAU * lc.norm());
            b += d * control_error;
            s_control.push(d);
        }
        exponents.push(stability::exponent(*l).ok()?);
        bounds.push(b);
        so.push(q * s_orbit);
        ss.push(q * s_series);
        sc.push(s_control);
    }
    Some(ExponentBound::new(e_orbit, control_error, series_error, exponents, bounds, so, ss, sc))
}

// ---- blades coupled by dynamic inflow ------------------------------------------------------

/// One blade's raw pieces of the coupled A(ψ) at its azimuth: the dual-number Jacobian of
/// its two dense rows in (y, ν) (2×7: the blade rows and B) and of the inflow forcing (3×7:
/// C and D), as `Blade::coupled_jacobian` gives them.
type Pieces = ([[f64; 7]; 2], [[f64; 7]; 3]);

/// A change of one blade's pieces, row by row: its two dense rows, then the three inflow
/// rows, each over the blade's 4 columns and the inflow's 3.
type Flat = [f64; 35];

fn flat_diff(a: &Pieces, b: &Pieces, h: f64) -> Flat {
    let mut d = [0.0; 35];
    let rows = a.0.iter().chain(&a.1).zip(b.0.iter().chain(&b.1));
    for (out, (ra, rb)) in d.chunks_exact_mut(7).zip(rows) {
        for ((o, x), y) in out.iter_mut().zip(ra).zip(rb) {
            *o = (x - y) / h;
        }
    }
    d
}

/// The coupled A (dynamic inflow, N = 4n + 3) at one rotor azimuth from each blade's
/// pieces at its own azimuth (docs/inflow.md §5), entry by entry in a fixed order (its
/// sparsity does not change with ψ): every blade's two kinematic entries and its two
/// dense rows over its own states and the inflow's, the inflow rows over the blade states,
/// then the inflow's own 3×3 block.
fn coupled_entries(per_blade: &[&Pieces], k_mat: &[[f64; 3]; 3], m: &[f64; 3], sn: f64, mut put: impl FnMut(usize, usize, f64)) {
    let nb = 4 * per_blade.len();
    let mut dbar = [[0.0; 3]; 3];
    for (k, (jb, jt)) in per_blade.iter().enumerate() {
        put(4 * k, 4 * k + 2, 1.0);
        put(4 * k + 1, 4 * k + 3, 1.0);
        for r in 0..2 {
            for c in 0..7 {
                put(4 * k + 2 + r, if c < 4 { 4 * k + c } else { nb + c - 4 }, jb[r][c]);
            }
        }
        for i in 0..3 {
            for c in 0..4 {
                put(nb + i, 4 * k + c, sn * jt[i][c] / m[i]);
            }
            for j in 0..3 {
                dbar[i][j] += sn * jt[i][4 + j];
            }
        }
    }
    for i in 0..3 {
        for j in 0..3 {
            put(nb + i, nb + j, (dbar[i][j] - k_mat[i][j]) / m[i]);
        }
    }
}

/// A sparse A(ψ) at the half steps of the first blade passage: its (row, column) pattern and the
/// values, `pattern.len()` a half step.
struct HalfSteps {
    pattern: Vec<(usize, usize)>,
    values: Vec<f64>,
}

impl HalfSteps {
    fn at(&self, i: usize) -> &[f64] {
        let e = self.pattern.len();
        &self.values[i * e..(i + 1) * e]
    }

    /// y = A x (or Aᵀ x) for the row-major `dim` × `w` blocks x, y.
    fn product(&self, a: &[f64], transpose: bool, x: &[f64], y: &mut [f64], w: usize) {
        y.fill(0.0);
        for (&(r, c), &v) in self.pattern.iter().zip(a) {
            let (to, from) = if transpose { (c, r) } else { (r, c) };
            let (yr, xr) = (&mut y[to * w..(to + 1) * w], &x[from * w..(from + 1) * w]);
            for (yi, xi) in yr.iter_mut().zip(xr) {
                *yi += v * xi;
            }
        }
    }

    /// One RK4 step of x′ = A x over h with A = a0, am, a1 at its start, middle and end, in
    /// place; `k` holds five scratch blocks of x's size. With `transpose`, x ← Pᵀ x for that
    /// step's propagator P, which is the same RK4 step with Aᵀ and the ends swapped (a1ᵀ
    /// first): the products of P's expansion in h, transposed, come in reverse order.
    #[allow(clippy::too_many_arguments)]
    fn rk4_step(&self, a0: &[f64], am: &[f64], a1: &[f64], transpose: bool, h: f64, x: &mut [f64], w: usize, k: &mut [Vec<f64>; 5]) {
        let (first, last) = if transpose { (a1, a0) } else { (a0, a1) };
        let [k1, k2, k3, k4, t] = k;
        self.product(first, transpose, x, k1, w);
        t.iter_mut().zip(x.iter()).zip(k1.iter()).for_each(|((t, x), k)| *t = x + 0.5 * h * k);
        self.product(am, transpose, t, k2, w);
        t.iter_mut().zip(x.iter()).zip(k2.iter()).for_each(|((t, x), k)| *t = x + 0.5 * h * k);
        self.product(am, transpose, t, k3, w);
        t.iter_mut().zip(x.iter()).zip(k3.iter()).for_each(|((t, x), k)| *t = x + h * k);
        self.product(last, transpose, t, k4, w);
        for i in 0..x.len() {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

/// |z| without `hypot`'s care for overflow (these are O(1) products of eigenvectors).
#[inline]
fn abs(z: Complex<f64>) -> f64 {
    (z.re * z.re + z.im * z.im).sqrt()
}

/// RK4 over one revolution of S = `steps` steps for x′ = A x + g, A and g given at the
/// half steps (index i at ψ = i·h/2, read modulo 2S): x at the step points from `x0`.
fn rk4_points<T>(steps: usize, h: f64, x0: T, f: impl Fn(usize, &T) -> T, axpy: impl Fn(&T, &T, f64) -> T) -> Vec<T>
where
    T: Clone,
{
    let mut out = Vec::with_capacity(steps + 1);
    let mut x = x0;
    for j in 0..steps {
        out.push(x.clone());
        let k1 = f(2 * j, &x);
        let k2 = f(2 * j + 1, &axpy(&x, &k1, 0.5 * h));
        let k3 = f(2 * j + 1, &axpy(&x, &k2, 0.5 * h));
        let k4 = f(2 * j + 2, &axpy(&x, &k3, h));
        let sum = axpy(&axpy(&axpy(&k1, &k2, 2.0), &k3, 2.0), &k4, 1.0);
        x = axpy(&x, &sum, h / 6.0);
    }
    out.push(x);
    out
}

/// The bound for `blades` blades coupled by the dynamic inflow `model` (docs/trim.md §5):
/// the exponents of the whole rotor (N = 4n + 3), Φ by RK4 with S steps a revolution (S the
/// multiple of n at or above 32, so that every blade's azimuth is a step point) over the
/// first blade passage, the exponents from the passage operator's eigenpairs, the same orbit error
/// as [`bound`] in every blade's rows and in the inflow border (B, C, D), the blade rows'
/// series error `series_error` and the border's `border_error`, the controls' error through
/// the blade (the orbit's derivative in each control from the periodic variational
/// equation) and, for λ, through M ν′ + K ν as well, and the model's thrust error
/// σ |C_T/σ − target|. None for quasi-steady inflow, a trim without a thrust condition
/// (fixed controls: the model's thrust is then the orbit's own, which this bound does not
/// carry), a blade without an orbit, or an eigenvalue of the passage operator that is not
/// simple.
pub fn coupled_bound(blade: &Blade, tr: &Trim, model: &InflowModel, blades: usize, series_error: f64, border_error: f64) -> Option<ExponentBound> {
    if blade.variant.states() != 4 || model.settings.inflow != InflowKind::Dynamic || tr.mode == TrimMode::Fixed || blades < 3 {
        return None;
    }
    let n = blades;
    let nb = 4 * n;
    let dim = nb + 3;
    let steps = STEPS.div_ceil(n) * n;
    let h = TAU / steps as f64;
    let sn = model.sigma / n as f64;
    let w = [sn / model.m[0], sn / model.m[1], sn / model.m[2]];
    let p = tr.params(&blade.p);
    // The orbit and blade 0's pieces at the half steps (blade k at ψ reads index + k·2S/n).
    let ys: Vec<[f64; 4]> = (0..2 * steps).map(|i| tr.orbit.eval(i as f64 * 0.5 * h)).collect();
    let half: Vec<Pieces> = (0..2 * steps).map(|i| blade.coupled_jacobian(i as f64 * 0.5 * h, &ys[i])).collect();
    // The blades are identical and evenly spaced, so A(ψ + 2π/n) = Π A(ψ) Π⁻¹ with Π the
    // blade shift ((Π x)_k = x_{k+1}, the inflow states unchanged): the revolution is n
    // copies of its first passage (P = S/n steps). Φ(2π) = Rⁿ with R = Π⁻¹ Φ(2π/n), and over
    // passage p the integrands below repeat those of the first passage with the blades
    // renamed (r picks up μ^p and ℓ μ^−p, R v = μ v): the sums over the revolution are n
    // times the sums over the first passage, blades and all.
    let pass = steps / n;
    let shift = 2 * pass;
    let mut a_half = HalfSteps { pattern: Vec::new(), values: Vec::new() };
    let mut per: Vec<&Pieces> = Vec::with_capacity(n);
    for i in 0..=2 * pass {
        per.clear();
        per.extend((0..n).map(|k| &half[(i + k * shift) % (2 * steps)]));
        let first = i == 0;
        coupled_entries(&per, &model.k, &model.m, sn, |r, c, v| {
            if first {
                a_half.pattern.push((r, c));
            }
            a_half.values.push(v);
        });
    }
    let a_of = |i: usize| a_half.at(i);
    // Φ at the first passage's step points (row-major, Φ_0 = I), by RK4 with the sparse A.
    let mut scratch: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; dim * dim]);
    let mut phi = vec![0.0; (pass + 1) * dim * dim];
    for a in 0..dim {
        phi[a * dim + a] = 1.0;
    }
    for j in 0..pass {
        let (done, next) = phi.split_at_mut((j + 1) * dim * dim);
        let x = &mut next[..dim * dim];
        x.copy_from_slice(&done[j * dim * dim..]);
        a_half.rk4_step(a_of(2 * j), a_of(2 * j + 1), a_of(2 * j + 2), false, h, x, dim, &mut scratch);
    }
    let t_pass = DMatrix::from_row_slice(dim, dim, &phi[pass * dim * dim..]);
    // R = Π⁻¹ Φ(2π/n) and its eigenvalues μ (the multipliers are λ = μⁿ). R's eigenpairs,
    // not Φ(2π)'s: every error term here is the same for every blade (one orbit, one series),
    // so it keeps the blade-shift symmetry and each μ moves as a simple eigenvalue, where a
    // λ of Φ(2π) repeats (blades beyond the inflow's classes 0 and ±1, from n = 5 on; or
    // μ, μ̄ with a real μⁿ).
    let r_flat = floquet::shift_rows(&phi[pass * dim * dim..], dim, Passage { blades: n, block: 4, fixed: 3 });
    let r_pass = DMatrix::from_row_slice(dim, dim, &r_flat);
    let mus = stability::multipliers(&r_flat, dim).ok()?;
    // The blade's own 4×4 A_b (its block, uncoupled) and Φ_b at the step points, for the
    // orbit error and the orbit's derivatives in the controls.
    let ab = |i: usize| {
        let (jb, _) = &half[i % (2 * steps)];
        let mut a = Matrix4::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        for c in 0..4 {
            a[(2, c)] = jb[0][c];
            a[(3, c)] = jb[1][c];
        }
        a
    };
    let phib = rk4_points(steps, h, Matrix4::identity(), |i, x| ab(i) * x, |x, y, c| x + y * c);
    let rev = Revolution { phi: phib, rows: Vec::new(), psi: Vec::new() };
    let e_orbit = orbit_error(tr, &tr.shooting, &rev);
    let (control_error, sens) = controls(tr).ok()?;
    let k_unknowns = sens.map_or(0, |s| s.jac.nrows());
    let names = tr.mode.unknowns();
    if k_unknowns != 0 && k_unknowns != names.len() {
        return None;
    }
    // ∂pieces/∂y_c at the step points.
    let dy: Vec<[Flat; 4]> = (0..steps)
        .map(|j| {
            let psi = j as f64 * h;
            std::array::from_fn(|c| {
                let mut yp = ys[2 * j];
                yp[c] += DY;
                flat_diff(&blade.coupled_jacobian(psi, &yp), &half[2 * j], DY)
            })
        })
        .collect();
    // Per unknown control: the pieces' total derivative at the step points (direct, and
    // through the orbit's derivative z_u, the periodic solution of z′ = A_b z + ∂F/∂x_u),
    // and for λ the inflow operator's ∂K/∂λ at the same thrust.
    let k_of = |lam: f64, ct: f64| InflowModel::new(model.settings, p.mu, lam, ct, model.sigma).ok().map(|m| m.k);
    let dk_of = |lam: f64, ct: f64, step: f64| -> Option<[[f64; 3]; 3]> {
        let kp = k_of(lam, ct)?;
        Some(std::array::from_fn(|i| std::array::from_fn(|j| (kp[i][j] - model.k[i][j]) / step)))
    };
    let mut dpieces: Vec<Vec<Flat>> = Vec::new();
    let mut dk: Vec<[[f64; 3]; 3]> = Vec::new();
    if k_unknowns > 0 {
        let f0: Vec<[f64; 4]> = (0..2 * steps).map(|i| blade.rhs(i as f64 * 0.5 * h, &ys[i])).collect();
        for name in names {
            let v = p.get(name)?;
            let step = 1e-6 * v.abs().max(1.0);
            let mut q = p.clone();
            q.set_unchecked(name, v + step);
            let bq = Blade::new(q, blade.variant);
            let g: Vec<Vector4<f64>> = (0..2 * steps)
                .map(|i| {
                    let f1 = bq.rhs(i as f64 * 0.5 * h, &ys[i]);
                    Vector4::from_fn(|r, _| (f1[r] - f0[i][r]) / step)
                })
                .collect();
            // Particular solution from z(0) = 0, then z(0) = (I − Φ_b(2π))⁻¹ z_p(2π).
            let zp = rk4_points(steps, h, Vector4::zeros(), |i, z| ab(i) * z + g[i % (2 * steps)], |x, y, c| x + y * c);
            let z0 = (Matrix4::identity() - rev.phi[steps]).try_inverse()? * zp[steps];
            let d: Vec<Flat> = (0..steps)
                .map(|j| {
                    let zj = rev.phi[j] * z0 + zp[j];
                    let mut t = flat_diff(&bq.coupled_jacobian(j as f64 * h, &ys[2 * j]), &half[2 * j], step);
                    for c in 0..4 {
                        for e in 0..35 {
                            t[e] += dy[j][c][e] * zj[c];
                        }
                    }
                    t
                })
                .collect();
            dpieces.push(d);
            dk.push(if *name == "lam" { dk_of(tr.lam + step, model.ct, step)? } else { [[0.0; 3]; 3] });
        }
    }
    let ct_error = thrust_error(tr, model, p.ct_sigma);
    let ct_step = 1e-6 * model.ct.abs().max(1e-6);
    let dk_ct = dk_of(tr.lam, model.ct + ct_step, ct_step)?;

    // A conjugate μ shares its partner's eigenvectors, conjugated, and its bound.
    let mut partner: Vec<Option<usize>> = vec![None; mus.len()];
    let mut reps: Vec<usize> = Vec::new();
    for (i, l) in mus.iter().enumerate() {
        partner[i] = reps.iter().copied().find(|&r| l.im != 0.0 && mus[r].re == l.re && mus[r].im == -l.im);
        if partner[i].is_none() {
            reps.push(i);
        }
    }
    let m = reps.len();
    // The right and left eigenvectors of the representatives as dim × 2m row-major blocks:
    // their real parts, then their imaginary parts.
    let cols = 2 * m;
    let (mut v_blk, mut w_blk) = (vec![0.0; dim * cols], vec![0.0; dim * cols]);
    // Right eigenvectors of R by inverse iteration (a conjugate μ's conjugated), the left ones
    // the rows of their inverse (wᵀv = 1; the μ are simple, or it is singular).
    let mut own = stability::eigenvectors(&r_pass, &reps.iter().map(|&i| mus[i].c()).collect::<Vec<_>>()).into_iter();
    let mut right: Vec<nalgebra::DVector<Complex<f64>>> = Vec::with_capacity(mus.len());
    for i in 0..mus.len() {
        let v = match partner[i] {
            Some(r) => right[r].map(|z| z.conj()),
            None => own.next().flatten()?,
        };
        right.push(v);
    }
    let left = DMatrix::from_columns(&right).try_inverse()?;
    let mut wv = vec![0.0; m];
    for (c, &i) in reps.iter().enumerate() {
        let v = &right[i];
        let wl = left.row(i).transpose();
        wv[c] = wl.dot(v).norm();
        if !(wv[c] > 0.0 && wv[c].is_finite()) {
            return None;
        }
        for r in 0..dim {
            (v_blk[r * cols + c], v_blk[r * cols + m + c]) = (v[r].re, v[r].im);
            (w_blk[r * cols + c], w_blk[r * cols + m + c]) = (wl[r].re, wl[r].im);
        }
    }
    // The right vectors r_j = Φ_j v and the left ones ℓ(ψ_j)ᵀ = wᵀ Φ_j⁻¹ = ℓ(2π/n)ᵀ P_{S/n−1} ⋯ P_j,
    // backwards from ℓ(2π/n) = Φ(2π/n)⁻ᵀ w through the step propagators' transposes (so that
    // ℓ_jᵀ r_j = wᵀ v at every step point, as in exact arithmetic), as blocks like v's (P is
    // real).
    let mut right_at = vec![0.0; pass * dim * cols];
    for j in 0..pass {
        let (p, out) = (&phi[j * dim * dim..(j + 1) * dim * dim], &mut right_at[j * dim * cols..(j + 1) * dim * cols]);
        for a in 0..dim {
            let row = &mut out[a * cols..(a + 1) * cols];
            for b in 0..dim {
                let pab = p[a * dim + b];
                for (o, v) in row.iter_mut().zip(&v_blk[b * cols..(b + 1) * cols]) {
                    *o += pab * v;
                }
            }
        }
    }
    let t_inv = t_pass.try_inverse()?;
    let mut left_at = vec![0.0; (pass + 1) * dim * cols];
    for (a, row) in left_at[pass * dim * cols..].chunks_exact_mut(cols).enumerate() {
        for b in 0..dim {
            let tba = t_inv[(b, a)];
            for (o, w) in row.iter_mut().zip(&w_blk[b * cols..(b + 1) * cols]) {
                *o += tba * w;
            }
        }
    }
    let mut scratch: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; dim * cols]);
    for j in (0..pass).rev() {
        let (before, after) = left_at.split_at_mut((j + 1) * dim * cols);
        let x = &mut before[j * dim * cols..];
        x.copy_from_slice(&after[..dim * cols]);
        a_half.rk4_step(a_of(2 * j), a_of(2 * j + 1), a_of(2 * j + 2), true, h, x, cols, &mut scratch);
    }
    let zero = Complex::new(0.0, 0.0);
    let (mut s_orbit, mut s_series, mut s_border) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    let mut s_ct = vec![zero; m];
    let mut s_control = vec![vec![zero; dpieces.len()]; m];
    let (mut r, mut ell) = (vec![zero; dim], vec![zero; dim]);
    let k_product = |dkm: &[[f64; 3]; 3], ell: &[Complex<f64>], r: &[Complex<f64>]| -> Complex<f64> {
        (0..3).fold(zero, |a, i| a - ell[nb + i] * (0..3).fold(zero, |b, j| b + r[nb + j] * dkm[i][j]) / model.m[i])
    };
    // Per step point, blade k and exponent: the 5 × 7 products O = ℓ_row r_col over blade k's
    // block of δA (its two dense rows and the inflow rows, the latter scaled by w; its own
    // states' and the inflow's columns), then ℓᵀ δA r = Σ d ∘ O for each d (the four ∂/∂y_c,
    // then each control's total derivative).
    let nd = 4 + dpieces.len();
    let (mut o_re, mut o_im) = ([0.0; 35], [0.0; 35]);
    for j in 0..pass {
        let (rj, lj) = (&right_at[j * dim * cols..(j + 1) * dim * cols], &left_at[j * dim * cols..(j + 1) * dim * cols]);
        for k in 0..n {
            let idx = (j + k * pass) % steps;
            for c in 0..m {
                let (mut rr, mut ri) = ([0.0; 7], [0.0; 7]);
                for col in 0..7 {
                    let a = if col < 4 { 4 * k + col } else { nb + col - 4 };
                    (rr[col], ri[col]) = (rj[a * cols + c], rj[a * cols + m + c]);
                }
                for row in 0..5 {
                    let (a, s) = if row < 2 { (4 * k + 2 + row, 1.0) } else { (nb + row - 2, w[row - 2]) };
                    let (lr, li) = (lj[a * cols + c] * s, lj[a * cols + m + c] * s);
                    for col in 0..7 {
                        o_re[7 * row + col] = lr * rr[col] - li * ri[col];
                        o_im[7 * row + col] = lr * ri[col] + li * rr[col];
                    }
                }
                for di in 0..nd {
                    let d: &Flat = if di < 4 { &dy[idx][di] } else { &dpieces[di - 4][idx] };
                    let (mut zr, mut zi) = (0.0, 0.0);
                    for e in 0..35 {
                        zr += d[e] * o_re[e];
                        zi += d[e] * o_im[e];
                    }
                    let z = Complex::new(zr, zi);
                    if di < 4 {
                        s_orbit[c] += abs(z);
                    } else {
                        s_control[c][di - 4] += z;
                    }
                }
            }
        }
        for c in 0..m {
            for a in 0..dim {
                r[a] = Complex::new(rj[a * cols + c], rj[a * cols + m + c]);
                ell[a] = Complex::new(lj[a * cols + c], lj[a * cols + m + c]);
            }
            let r_nu: f64 = r[nb..].iter().map(|&z| abs(z)).sum();
            let ell_nu: f64 = (0..3).map(|i| abs(ell[nb + i]) * w[i]).sum();
            for k in 0..n {
                let r_k: f64 = r[4 * k..4 * k + 4].iter().map(|&z| abs(z)).sum();
                let ell_k = abs(ell[4 * k + 2]) + abs(ell[4 * k + 3]);
                s_series[c] += ell_k * r_k;
                s_border[c] += ell_k * r_nu + ell_nu * (r_k + r_nu);
            }
            for (u, dkm) in dk.iter().enumerate() {
                s_control[c][u] += k_product(dkm, &ell, &r);
            }
            s_ct[c] += k_product(&dk_ct, &ell, &r);
        }
    }
    let (mut exponents, mut bounds) = (Vec::with_capacity(dim), Vec::with_capacity(dim));
    let (mut so, mut ss, mut sc, mut sb, mut st) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, l) in mus.iter().enumerate() {
        let c = reps.iter().position(|&r| r == partner[i].unwrap_or(i))?;
        // Trapezoid over the period: Σ (2π/S) f / 2π = Σ f / S, the sums n times the
        // first passage's.
        let q = n as f64 / (steps as f64 * wv[c]);
        let controls: Vec<f64> = s_control[c].iter().map(|z| q * z.norm()).collect();
        let b = q * (s_orbit[c] * e_orbit + s_series[c] * series_error + s_border[c] * border_error + s_ct[c].norm() * ct_error)
            + controls.iter().sum::<f64>() * control_error;
        exponents.push(stability::exponent(C64::from(l.c().powu(n as u32))).ok()?);
        bounds.push(b);
        so.push(q * s_orbit[c]);
        ss.push(q * s_series[c]);
        sc.push(controls);
        sb.push(q * s_border[c]);
        st.push(q * s_ct[c].norm());
    }
    Some(ExponentBound {
        border_error: Some(border_error),
        thrust_error: Some(ct_error),
        border_coefficients: sb,
        thrust_coefficients: st,
        ..ExponentBound::new(e_orbit, control_error, series_error, exponents, bounds, so, ss, sc)
    })
}
