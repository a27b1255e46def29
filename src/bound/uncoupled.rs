//! The bound of uncoupled blades: one blade's 4 × 4 linearisation, Φ by RK4 over 32 steps,
//! ∂A/∂y by differences of the dual-number Jacobian, the integrand by trapezoidal quadrature
//! (docs/trim.md).

use crate::model::orbit::{FourierOrbit, Shooting};
use crate::model::trim::Trim;
use crate::model::Blade;
use crate::floquet::spectrum::{self};
use nalgebra::{Complex, DMatrix, Matrix4, Vector4};
use std::f64::consts::TAU;

use super::terms::{controls, orbit_error_terms, ExponentBound};

/// RK4 steps (and quadrature points) over one revolution.
pub(super) const STEPS: usize = 32;

/// Difference step of ∂A/∂y.
pub(super) const DY: f64 = 1e-6;

/// Φ at the step points and the blade's dense rows there.
pub(super) struct Revolution {
    pub(super) phi: Vec<Matrix4<f64>>,
    pub(super) rows: Vec<[[f64; 4]; 2]>,
    pub(super) psi: Vec<f64>,
}

pub(super) fn a_of(rows: &[[f64; 4]; 2]) -> Matrix4<f64> {
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for c in 0..4 {
        a[(2, c)] = rows[0][c];
        a[(3, c)] = rows[1][c];
    }
    a
}

pub(super) fn revolution(blade: &Blade, orbit: &FourierOrbit) -> Revolution {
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

pub(super) fn cvec(v: &nalgebra::DVector<Complex<f64>>) -> Vector4<Complex<f64>> {
    Vector4::new(v[0], v[1], v[2], v[3])
}

/// Bound on max |ỹ − y*| from the shooting residual, the integration tolerances and the
/// Fourier truncation.
pub(super) fn orbit_error(tr: &Trim, sh: &Shooting, rev: &Revolution) -> f64 {
    let m = Matrix4::from_row_slice(&sh.monodromy) - Matrix4::identity();
    let inv_norm = m.try_inverse().map_or(f64::INFINITY, |i| row_sum_norm(&i));
    let phi_max = rev.phi.iter().map(row_sum_norm).fold(1.0, f64::max);
    phi_max * inv_norm * sh.residual + orbit_error_terms(tr, sh)
}

pub(super) fn row_sum_norm(m: &Matrix4<f64>) -> f64 {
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
    let mults = spectrum::multipliers(&flat, 4).ok()?;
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
        let v = cvec(&spectrum::eigenvector(&md, lc)?);
        let w = cvec(&spectrum::eigenvector(&mdt, lc)?);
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
        exponents.push(spectrum::exponent(*l).ok()?);
        bounds.push(b);
        so.push(q * s_orbit);
        ss.push(q * s_series);
        sc.push(s_control);
    }
    Some(ExponentBound::new(e_orbit, control_error, series_error, exponents, bounds, so, ss, sc))
}
