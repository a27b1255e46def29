//! The bound of blades coupled by dynamic inflow (docs/trim.md §5): the same integrals over
//! the coupled rotor's passage operator, with the inflow border's and the thrust's terms.

use crate::floquet;
use crate::integrators::Passage;
use crate::model::inflow::{InflowKind, InflowModel};
use crate::model::trim::{Trim, TrimMode};
use crate::model::params::RotorParams;
use crate::model::Blade;
use crate::floquet::spectrum::{self, C64};
use nalgebra::{Complex, DMatrix, Matrix4, Vector4};
use std::f64::consts::TAU;

use super::terms::{controls, thrust_error, ExponentBound};
use super::uncoupled::{orbit_error, Revolution, DY, STEPS};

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
    let g = PassageGrid::new(blade, tr, model, blades);
    // R = Π⁻¹ Φ(2π/n) and its eigenvalues μ (the multipliers are λ = μⁿ). R's eigenpairs,
    // not Φ(2π)'s: every error term here is the same for every blade (one orbit, one series),
    // so it keeps the blade-shift symmetry and each μ moves as a simple eigenvalue, where a
    // λ of Φ(2π) repeats (blades beyond the inflow's classes 0 and ±1, from n = 5 on; or
    // μ, μ̄ with a real μⁿ).
    let (dim, pass) = (g.dim, g.pass);
    let r_flat = floquet::shift_rows(&g.phi[pass * dim * dim..], dim, Passage { blades, block: 4, fixed: 3 });
    let r_pass = DMatrix::from_row_slice(dim, dim, &r_flat);
    let mus = spectrum::multipliers(&r_flat, dim).ok()?;
    let rev = g.blade_revolution();
    let e_orbit = orbit_error(tr, &tr.shooting, &rev);
    let (control_error, sens) = controls(tr).ok()?;
    let k_unknowns = sens.map_or(0, |s| s.jac.nrows());
    if k_unknowns != 0 && k_unknowns != tr.mode.unknowns().len() {
        return None;
    }
    let d = g.derivatives(tr, &rev, k_unknowns > 0)?;
    let ct_error = thrust_error(tr, model, g.p.ct_sigma);
    let eig = Eigenpairs::of(&r_pass, &mus)?;
    let (right_at, left_at) = g.vectors_at(&eig)?;
    let s = g.sums(&eig, &d, &right_at, &left_at);
    let (mut exponents, mut bounds) = (Vec::with_capacity(dim), Vec::with_capacity(dim));
    let (mut so, mut ss, mut sc, mut sb, mut st) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, l) in mus.iter().enumerate() {
        let c = eig.reps.iter().position(|&r| r == eig.partner[i].unwrap_or(i))?;
        // Trapezoid over the period: Σ (2π/S) f / 2π = Σ f / S, the sums n times the
        // first passage's.
        let q = blades as f64 / (g.steps as f64 * eig.wv[c]);
        let controls: Vec<f64> = s.control[c].iter().map(|z| q * z.norm()).collect();
        let b = q * (s.orbit[c] * e_orbit + s.series[c] * series_error + s.border[c] * border_error + s.ct[c].norm() * ct_error)
            + controls.iter().sum::<f64>() * control_error;
        exponents.push(spectrum::exponent(C64::from(l.c().powu(blades as u32))).ok()?);
        bounds.push(b);
        so.push(q * s.orbit[c]);
        ss.push(q * s.series[c]);
        sc.push(controls);
        sb.push(q * s.border[c]);
        st.push(q * s.ct[c].norm());
    }
    Some(ExponentBound {
        border_error: Some(border_error),
        thrust_error: Some(ct_error),
        border_coefficients: sb,
        thrust_coefficients: st,
        ..ExponentBound::new(e_orbit, control_error, series_error, exponents, bounds, so, ss, sc)
    })
}

/// The coupled rotor on the bound's grid: S steps a revolution (h = 2π/S), the orbit and
/// blade 0's pieces at the half steps (blade k at ψ reads index + k·2S/n), the sparse A at
/// the first passage's half steps and Φ at its step points.
///
/// The blades are identical and evenly spaced, so A(ψ + 2π/n) = Π A(ψ) Π⁻¹ with Π the blade
/// shift ((Π x)_k = x_{k+1}, the inflow states unchanged): the revolution is n copies of its
/// first passage (P = S/n steps). Φ(2π) = Rⁿ with R = Π⁻¹ Φ(2π/n), and over passage p the
/// integrands repeat those of the first passage with the blades renamed (r picks up μ^p and
/// ℓ μ^−p, R v = μ v): the sums over the revolution are n times the sums over the first
/// passage, blades and all.
struct PassageGrid<'a> {
    blade: &'a Blade,
    model: &'a InflowModel,
    p: RotorParams,
    n: usize,
    nb: usize,
    dim: usize,
    steps: usize,
    pass: usize,
    h: f64,
    /// The inflow rows' weights σ/(n m_i).
    w: [f64; 3],
    ys: Vec<[f64; 4]>,
    half: Vec<Pieces>,
    a_half: HalfSteps,
    /// Φ at the first passage's step points, row-major, Φ_0 = I.
    phi: Vec<f64>,
}

/// The derivatives of the pieces the bound integrates: ∂/∂y_c at the step points, each
/// unknown control's total derivative (direct, and through the orbit's derivative), the
/// inflow operator's ∂K per control (nonzero for λ) and ∂K/∂C_T.
struct Derivatives {
    dy: Vec<[Flat; 4]>,
    dpieces: Vec<Vec<Flat>>,
    dk: Vec<[[f64; 3]; 3]>,
    dk_ct: [[f64; 3]; 3],
}

/// The sums over the first passage, per representative exponent.
struct Sums {
    orbit: Vec<f64>,
    series: Vec<f64>,
    border: Vec<f64>,
    ct: Vec<Complex<f64>>,
    control: Vec<Vec<Complex<f64>>>,
}

impl<'a> PassageGrid<'a> {
    fn new(blade: &'a Blade, tr: &Trim, model: &'a InflowModel, n: usize) -> PassageGrid<'a> {
        let nb = 4 * n;
        let dim = nb + 3;
        let steps = STEPS.div_ceil(n) * n;
        let h = TAU / steps as f64;
        let sn = model.sigma / n as f64;
        let w = [sn / model.m[0], sn / model.m[1], sn / model.m[2]];
        let p = tr.params(&blade.p);
        let ys: Vec<[f64; 4]> = (0..2 * steps).map(|i| tr.orbit.eval(i as f64 * 0.5 * h)).collect();
        let half: Vec<Pieces> = (0..2 * steps).map(|i| blade.coupled_jacobian(i as f64 * 0.5 * h, &ys[i])).collect();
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
        // Φ at the first passage's step points by RK4 with the sparse A.
        let mut scratch: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; dim * dim]);
        let mut phi = vec![0.0; (pass + 1) * dim * dim];
        for a in 0..dim {
            phi[a * dim + a] = 1.0;
        }
        for j in 0..pass {
            let (done, next) = phi.split_at_mut((j + 1) * dim * dim);
            let x = &mut next[..dim * dim];
            x.copy_from_slice(&done[j * dim * dim..]);
            a_half.rk4_step(a_half.at(2 * j), a_half.at(2 * j + 1), a_half.at(2 * j + 2), false, h, x, dim, &mut scratch);
        }
        PassageGrid { blade, model, p, n, nb, dim, steps, pass, h, w, ys, half, a_half, phi }
    }

    /// The blade's own 4×4 A_b (its block, uncoupled) at half step `i`.
    fn ab(&self, i: usize) -> Matrix4<f64> {
        let (jb, _) = &self.half[i % (2 * self.steps)];
        let mut a = Matrix4::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        for c in 0..4 {
            a[(2, c)] = jb[0][c];
            a[(3, c)] = jb[1][c];
        }
        a
    }

    /// Φ_b of the blade alone at the step points, for the orbit error and the orbit's
    /// derivatives in the controls.
    fn blade_revolution(&self) -> Revolution {
        let phib = rk4_points(self.steps, self.h, Matrix4::identity(), |i, x| self.ab(i) * x, |x, y, c| x + y * c);
        Revolution { phi: phib, rows: Vec::new(), psi: Vec::new() }
    }

    /// The inflow operator's K at (λ, C_T).
    fn k_of(&self, lam: f64, ct: f64) -> Option<[[f64; 3]; 3]> {
        InflowModel::new(self.model.settings, self.p.mu, lam, ct, self.model.sigma).ok().map(|m| m.k)
    }

    /// (K(λ, C_T) − K)/step.
    fn dk_of(&self, lam: f64, ct: f64, step: f64) -> Option<[[f64; 3]; 3]> {
        let kp = self.k_of(lam, ct)?;
        Some(std::array::from_fn(|i| std::array::from_fn(|j| (kp[i][j] - self.model.k[i][j]) / step)))
    }

    /// The pieces' derivatives; the controls' only with `with_controls` (a trim that solves for
    /// some).
    fn derivatives(&self, tr: &Trim, rev: &Revolution, with_controls: bool) -> Option<Derivatives> {
        let (steps, h) = (self.steps, self.h);
        let dy: Vec<[Flat; 4]> = (0..steps)
            .map(|j| {
                let psi = j as f64 * h;
                std::array::from_fn(|c| {
                    let mut yp = self.ys[2 * j];
                    yp[c] += DY;
                    flat_diff(&self.blade.coupled_jacobian(psi, &yp), &self.half[2 * j], DY)
                })
            })
            .collect();
        let mut dpieces: Vec<Vec<Flat>> = Vec::new();
        let mut dk: Vec<[[f64; 3]; 3]> = Vec::new();
        if with_controls {
            let f0: Vec<[f64; 4]> = (0..2 * steps).map(|i| self.blade.rhs(i as f64 * 0.5 * h, &self.ys[i])).collect();
            for name in tr.mode.unknowns() {
                let (d, step) = self.control_derivative(name, &f0, &dy, rev)?;
                dpieces.push(d);
                dk.push(if *name == "lam" { self.dk_of(tr.lam + step, self.model.ct, step)? } else { [[0.0; 3]; 3] });
            }
        }
        let ct_step = 1e-6 * self.model.ct.abs().max(1e-6);
        let dk_ct = self.dk_of(tr.lam, self.model.ct + ct_step, ct_step)?;
        Some(Derivatives { dy, dpieces, dk, dk_ct })
    }

    /// One control's total derivative of the pieces at the step points (direct, and through
    /// the orbit's derivative z_u, the periodic solution of z′ = A_b z + ∂F/∂x_u), and the
    /// difference step.
    fn control_derivative(&self, name: &str, f0: &[[f64; 4]], dy: &[[Flat; 4]], rev: &Revolution) -> Option<(Vec<Flat>, f64)> {
        let (steps, h) = (self.steps, self.h);
        let v = self.p.get(name)?;
        let step = 1e-6 * v.abs().max(1.0);
        let mut q = self.p.clone();
        q.set_unchecked(name, v + step);
        let bq = Blade::new(q, self.blade.variant);
        let g: Vec<Vector4<f64>> = (0..2 * steps)
            .map(|i| {
                let f1 = bq.rhs(i as f64 * 0.5 * h, &self.ys[i]);
                Vector4::from_fn(|r, _| (f1[r] - f0[i][r]) / step)
            })
            .collect();
        // Particular solution from z(0) = 0, then z(0) = (I − Φ_b(2π))⁻¹ z_p(2π).
        let zp = rk4_points(steps, h, Vector4::zeros(), |i, z| self.ab(i) * z + g[i % (2 * steps)], |x, y, c| x + y * c);
        let z0 = (Matrix4::identity() - rev.phi[steps]).try_inverse()? * zp[steps];
        let d: Vec<Flat> = (0..steps)
            .map(|j| {
                let zj = rev.phi[j] * z0 + zp[j];
                let mut t = flat_diff(&bq.coupled_jacobian(j as f64 * h, &self.ys[2 * j]), &self.half[2 * j], step);
                for c in 0..4 {
                    for e in 0..35 {
                        t[e] += dy[j][c][e] * zj[c];
                    }
                }
                t
            })
            .collect();
        Some((d, step))
    }

    /// The right vectors r_j = Φ_j v and the left ones ℓ(ψ_j)ᵀ = wᵀ Φ_j⁻¹ = ℓ(2π/n)ᵀ P_{S/n−1} ⋯ P_j,
    /// backwards from ℓ(2π/n) = Φ(2π/n)⁻ᵀ w through the step propagators' transposes (so that
    /// ℓ_jᵀ r_j = wᵀ v at every step point, as in exact arithmetic), as blocks like v's (P is
    /// real).
    fn vectors_at(&self, eig: &Eigenpairs) -> Option<(Vec<f64>, Vec<f64>)> {
        let (dim, pass, cols) = (self.dim, self.pass, eig.cols);
        let mut right_at = vec![0.0; pass * dim * cols];
        for j in 0..pass {
            let (p, out) = (&self.phi[j * dim * dim..(j + 1) * dim * dim], &mut right_at[j * dim * cols..(j + 1) * dim * cols]);
            for a in 0..dim {
                let row = &mut out[a * cols..(a + 1) * cols];
                for b in 0..dim {
                    let pab = p[a * dim + b];
                    for (o, v) in row.iter_mut().zip(&eig.v_blk[b * cols..(b + 1) * cols]) {
                        *o += pab * v;
                    }
                }
            }
        }
        let t_inv = DMatrix::from_row_slice(dim, dim, &self.phi[pass * dim * dim..]).try_inverse()?;
        let mut left_at = vec![0.0; (pass + 1) * dim * cols];
        for (a, row) in left_at[pass * dim * cols..].chunks_exact_mut(cols).enumerate() {
            for b in 0..dim {
                let tba = t_inv[(b, a)];
                for (o, w) in row.iter_mut().zip(&eig.w_blk[b * cols..(b + 1) * cols]) {
                    *o += tba * w;
                }
            }
        }
        let mut scratch: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; dim * cols]);
        for j in (0..pass).rev() {
            let (before, after) = left_at.split_at_mut((j + 1) * dim * cols);
            let x = &mut before[j * dim * cols..];
            x.copy_from_slice(&after[..dim * cols]);
            self.a_half.rk4_step(self.a_half.at(2 * j), self.a_half.at(2 * j + 1), self.a_half.at(2 * j + 2), true, self.h, x, cols, &mut scratch);
        }
        Some((right_at, left_at))
    }

    /// The sums of ℓᵀ δA r over the first passage's step points for every representative:
    /// the orbit's (|·| of each ∂/∂y_c), the series', the border's, the thrust's and each
    /// control's.
    fn sums(&self, eig: &Eigenpairs, d: &Derivatives, right_at: &[f64], left_at: &[f64]) -> Sums {
        let (dim, nb, cols, m) = (self.dim, self.nb, eig.cols, eig.reps.len());
        let zero = Complex::new(0.0, 0.0);
        let mut s = Sums { orbit: vec![0.0; m], series: vec![0.0; m], border: vec![0.0; m], ct: vec![zero; m], control: vec![vec![zero; d.dpieces.len()]; m] };
        let (mut r, mut ell) = (vec![zero; dim], vec![zero; dim]);
        for j in 0..self.pass {
            let (rj, lj) = (&right_at[j * dim * cols..(j + 1) * dim * cols], &left_at[j * dim * cols..(j + 1) * dim * cols]);
            for k in 0..self.n {
                self.block_sums(j, k, m, cols, rj, lj, d, &mut s);
            }
            for c in 0..m {
                for a in 0..dim {
                    r[a] = Complex::new(rj[a * cols + c], rj[a * cols + m + c]);
                    ell[a] = Complex::new(lj[a * cols + c], lj[a * cols + m + c]);
                }
                let r_nu: f64 = r[nb..].iter().map(|&z| abs(z)).sum();
                let ell_nu: f64 = (0..3).map(|i| abs(ell[nb + i]) * self.w[i]).sum();
                for k in 0..self.n {
                    let r_k: f64 = r[4 * k..4 * k + 4].iter().map(|&z| abs(z)).sum();
                    let ell_k = abs(ell[4 * k + 2]) + abs(ell[4 * k + 3]);
                    s.series[c] += ell_k * r_k;
                    s.border[c] += ell_k * r_nu + ell_nu * (r_k + r_nu);
                }
                for (u, dkm) in d.dk.iter().enumerate() {
                    s.control[c][u] += self.k_product(dkm, &ell, &r);
                }
                s.ct[c] += self.k_product(&d.dk_ct, &ell, &r);
            }
        }
        s
    }

    /// −Σ_i ℓ_ν,i (δK r_ν)_i / m_i: the inflow operator's change seen by one exponent.
    fn k_product(&self, dkm: &[[f64; 3]; 3], ell: &[Complex<f64>], r: &[Complex<f64>]) -> Complex<f64> {
        let (zero, nb) = (Complex::new(0.0, 0.0), self.nb);
        (0..3).fold(zero, |a, i| a - ell[nb + i] * (0..3).fold(zero, |b, j| b + r[nb + j] * dkm[i][j]) / self.model.m[i])
    }

    /// At step point j and blade k, per exponent: the 5 × 7 products O = ℓ_row r_col over
    /// blade k's block of δA (its two dense rows and the inflow rows, the latter scaled by w;
    /// its own states' and the inflow's columns), then ℓᵀ δA r = Σ d ∘ O for each d (the four
    /// ∂/∂y_c, then each control's total derivative).
    #[allow(clippy::too_many_arguments)]
    fn block_sums(&self, j: usize, k: usize, m: usize, cols: usize, rj: &[f64], lj: &[f64], d: &Derivatives, s: &mut Sums) {
        let nb = self.nb;
        let idx = (j + k * self.pass) % self.steps;
        let nd = 4 + d.dpieces.len();
        let (mut o_re, mut o_im) = ([0.0; 35], [0.0; 35]);
        for c in 0..m {
            let (mut rr, mut ri) = ([0.0; 7], [0.0; 7]);
            for col in 0..7 {
                let a = if col < 4 { 4 * k + col } else { nb + col - 4 };
                (rr[col], ri[col]) = (rj[a * cols + c], rj[a * cols + m + c]);
            }
            for row in 0..5 {
                let (a, sc) = if row < 2 { (4 * k + 2 + row, 1.0) } else { (nb + row - 2, self.w[row - 2]) };
                let (lr, li) = (lj[a * cols + c] * sc, lj[a * cols + m + c] * sc);
                for col in 0..7 {
                    o_re[7 * row + col] = lr * rr[col] - li * ri[col];
                    o_im[7 * row + col] = lr * ri[col] + li * rr[col];
                }
            }
            for di in 0..nd {
                let dd: &Flat = if di < 4 { &d.dy[idx][di] } else { &d.dpieces[di - 4][idx] };
                let (mut zr, mut zi) = (0.0, 0.0);
                for e in 0..35 {
                    zr += dd[e] * o_re[e];
                    zi += dd[e] * o_im[e];
                }
                let z = Complex::new(zr, zi);
                if di < 4 {
                    s.orbit[c] += abs(z);
                } else {
                    s.control[c][di - 4] += z;
                }
            }
        }
    }
}

/// The passage operator's eigenpairs the bound integrates: one representative of each
/// conjugate pair (a conjugate μ shares its partner's eigenvectors, conjugated, and its
/// bound), its right and left eigenvectors as dim × 2m row-major blocks (their real parts,
/// then their imaginary parts) and |wᵀv|.
struct Eigenpairs {
    partner: Vec<Option<usize>>,
    reps: Vec<usize>,
    cols: usize,
    v_blk: Vec<f64>,
    w_blk: Vec<f64>,
    wv: Vec<f64>,
}

impl Eigenpairs {
    /// Right eigenvectors of R by inverse iteration (a conjugate μ's conjugated), the left
    /// ones the rows of their inverse (wᵀv = 1; the μ are simple, or it is singular).
    fn of(r_pass: &DMatrix<f64>, mus: &[C64]) -> Option<Eigenpairs> {
        let dim = r_pass.nrows();
        let mut partner: Vec<Option<usize>> = vec![None; mus.len()];
        let mut reps: Vec<usize> = Vec::new();
        for (i, l) in mus.iter().enumerate() {
            partner[i] = reps.iter().copied().find(|&r| l.im != 0.0 && mus[r].re == l.re && mus[r].im == -l.im);
            if partner[i].is_none() {
                reps.push(i);
            }
        }
        let m = reps.len();
        let cols = 2 * m;
        let (mut v_blk, mut w_blk) = (vec![0.0; dim * cols], vec![0.0; dim * cols]);
        let mut own = spectrum::eigenvectors(r_pass, &reps.iter().map(|&i| mus[i].c()).collect::<Vec<_>>()).into_iter();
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
        Some(Eigenpairs { partner, reps, cols, v_blk, w_blk, wv })
    }
}
