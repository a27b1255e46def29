//! The trim orbit of one blade by harmonic balance (Fourier collocation): Newton directly on
//! the orbit's truncated Fourier series of (β, ζ), represented by its values at M = 2H + 1
//! equally spaced azimuths (for odd M the values and the H harmonics are the same unknowns,
//! related by the DFT), so that β′, ζ′, β″, ζ″ are exact derivatives of the series
//! (spectral differentiation matrices) and the residual is β″ − f_β, ζ″ − f_ζ at the M
//! collocation points. The Jacobian comes from the blade equations on dual numbers
//! ([`Blade::accelerations`] on [`D4`]). No integrator is involved: the alternative to
//! Newton shooting with DOP853 ([`super::orbit`]), measured against it in docs/trim.md.
//!
//! The error estimate is a posteriori: after Newton has converged, the defect
//! β″ − f_β, ζ″ − f_ζ of the series is evaluated at the collocation points and at the M
//! midpoints between them, and the orbit error is estimated as the discrete Green's
//! operator's norm ‖L⁻¹‖∞ (L the collocation Jacobian) times the largest defect, for the
//! angles and, through the differentiation matrix, for the rates. H starts where the Fourier
//! fit of the shot orbit starts (7 harmonics for targets of 1e-7 and looser, 15 tighter;
//! more when the start has more, and on the grid predicted from the start's own solve when
//! harmonic balance solved it) and grows (by at least 1.4 in H, up to 63) until the estimate
//! meets the target.

use super::blade::{Blade, Loads, N_LOADS};
use super::dual::D4;
use super::orbit::{Accuracy, FourierOrbit, OrbitError};
use crate::integrators::{self, IntegrationError, Method, OdeSystem, Options};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

/// Newton iterations per harmonic count.
const MAX_ITER: usize = 30;
/// The harmonic counts of the grids (their grids built once). A solve refines by a factor of
/// at least 1.4 in H ([`next_grid`]); a start from a neighbour's orbit may land on any of them
/// ([`start_grid`]), so that the grid solved on is close to the coarsest that meets the
/// target (the solve's cost grows as H³).
const HARMONICS: [usize; 12] = [7, 9, 11, 13, 15, 18, 21, 25, 31, 37, 45, 63];
static GRIDS: [OnceLock<Grid>; 12] = [const { OnceLock::new() }; 12];
/// The grid of 15 harmonics, where targets tighter than 1e-7 start.
const FIFTEEN: usize = 4;

/// The next grid after `level` when its orbit misses the target: H at least 1.4 times.
fn next_grid(level: usize) -> usize {
    (level + 1..HARMONICS.len()).find(|&l| HARMONICS[l] * 10 >= HARMONICS[level] * 14).unwrap_or(HARMONICS.len() - 1)
}
/// Largest |β|, |ζ| at a collocation point (as in Newton shooting): a fast exit when Newton
/// runs away near a resonance.
const AMPLITUDE_LIMIT: f64 = 1.5;

/// A harmonic-balance orbit.
#[derive(Clone, Debug, Serialize)]
pub struct HarmonicOrbit {
    /// The series of all four states ([`FourierOrbit::truncation_error`] is the estimate
    /// below plus the dropped harmonics' sum).
    pub orbit: FourierOrbit,
    /// Loads: means of [`Blade::load_integrands`] over the 2M collocation and midpoints.
    pub loads: Loads,
    /// Collocation points of the final solve (M = 2H + 1).
    pub points: usize,
    /// Newton iterations over all harmonic counts tried.
    pub iterations: usize,
    /// Blade equations evaluated on dual numbers (with the Jacobian) and on f64.
    pub jacobian_evaluations: usize,
    pub evaluations: usize,
    /// Largest defect |β″ − f_β|, |ζ″ − f_ζ| at the collocation points and midpoints.
    pub defect: f64,
    /// ‖L⁻¹‖∞ for the angles and for the rates.
    pub inverse_norm: [f64; 2],
    /// Estimated max over ψ of the orbit error, angles and rates: ‖L⁻¹‖ · defect.
    pub error_estimate: f64,
}

/// Spectral differentiation and midpoint interpolation on M = 2H + 1 points.
struct Grid {
    m: usize,
    psi: Vec<f64>,
    /// First and second derivative matrices (row-major M×M); the first also as a matrix.
    d1: Vec<f64>,
    d1m: DMatrix<f64>,
    d2: Vec<f64>,
    /// Interpolation to the midpoints ψ_j + π/M, of the values, the first and the second
    /// derivatives.
    s0: Vec<f64>,
    s1: Vec<f64>,
    s2: Vec<f64>,
    /// (sin, cos) of 2π i / M, i = 0..M (the DFT's factors).
    trig: Vec<(f64, f64)>,
}

fn matmul(a: &[f64], b: &[f64], m: usize) -> Vec<f64> {
    let mut c = vec![0.0; m * m];
    for i in 0..m {
        for k in 0..m {
            let aik = a[i * m + k];
            for j in 0..m {
                c[i * m + j] += aik * b[k * m + j];
            }
        }
    }
    c
}

impl Grid {
    fn new(harmonics: usize) -> Grid {
        let m = 2 * harmonics + 1;
        let h = TAU / m as f64;
        let psi: Vec<f64> = (0..m).map(|j| j as f64 * h).collect();
        // Odd M: D_jk = ½ (−1)^(j−k) / sin((j − k) h / 2), zero diagonal; D² is exact.
        let mut d1 = vec![0.0; m * m];
        for j in 0..m {
            for k in 0..m {
                if j != k {
                    let n = j as i64 - k as i64;
                    let sign = if n.rem_euclid(2) == 0 { 1.0 } else { -1.0 };
                    d1[j * m + k] = 0.5 * sign / (n as f64 * h / 2.0).sin();
                }
            }
        }
        let d2 = matmul(&d1, &d1, m);
        // The interpolant through the M values: Σ_k q_k sin(M x/2) / (M sin(x/2)), x = ψ − ψ_k.
        let mut s0 = vec![0.0; m * m];
        for j in 0..m {
            for k in 0..m {
                let x = (j as f64 + 0.5 - k as f64) * h;
                s0[j * m + k] = (m as f64 * x / 2.0).sin() / (m as f64 * (x / 2.0).sin());
            }
        }
        let s1 = matmul(&s0, &d1, m);
        let s2 = matmul(&s0, &d2, m);
        let d1m = DMatrix::from_row_slice(m, m, &d1);
        let trig = (0..m).map(|i| (TAU * i as f64 / m as f64).sin_cos()).collect();
        Grid { m, psi, d1, d1m, d2, s0, s1, s2, trig }
    }

    fn apply(mat: &[f64], q: &[f64], j: usize, m: usize) -> f64 {
        mat[j * m..(j + 1) * m].iter().zip(q).map(|(a, b)| a * b).sum()
    }
}

/// Largest |v|.
fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The orbit of `blade` by harmonic balance, to `acc.fourier_target` (estimated), from
/// `start` (a neighbouring orbit; None: from rest).
/// Gives up at the wall-clock `deadline` ([`crate::base::clock::now_seconds`] value) if one is set.
pub fn solve(blade: &Blade, start: Option<&FourierOrbit>, acc: &Accuracy, deadline: Option<f64>) -> Result<HarmonicOrbit, OrbitError> {
    let target = acc.fourier_target;
    // A start with more harmonics than the first grid has starts on the grid that has them.
    let first = if target >= 1e-7 { 0 } else { FIFTEEN };
    let needed = start.map_or(0, |s| (0..=s.harmonics).rev().find(|&k| (0..4).any(|c| s.a[c][k] != 0.0 || s.b[c][k] != 0.0)).unwrap_or(0));
    // A start solved by harmonic balance names the grid to start on (its series keeps fewer
    // harmonics than the grid needs to meet the target: the grids below it would be solved
    // only to be refined).
    let hinted = start.and_then(|s| HARMONICS.iter().position(|&h| 2 * h + 1 == s.start_points));
    let first = hinted.unwrap_or(first);
    let mut level = (first..HARMONICS.len()).find(|&l| HARMONICS[l] >= needed).unwrap_or(HARMONICS.len() - 1);
    let mut q: Vec<f64> = Vec::new();
    let (mut iterations, mut jac_evals, mut evals) = (0, 0, 0);
    let mut reached = f64::INFINITY;
    let mut prev_grid = level;
    loop {
        let harmonics = HARMONICS[level];
        let g = GRIDS[level].get_or_init(|| Grid::new(harmonics));
        let m = g.m;
        // Start values at the collocation points: the previous harmonic count's series, the
        // neighbour's orbit, or rest.
        let prev = std::mem::take(&mut q);
        q = vec![0.0; 2 * m];
        if !prev.is_empty() {
            let fo = series(&prev, GRIDS[prev_grid].get().expect("the previous grid"), target, 0.0, None);
            fill(&mut q, g, &fo);
        } else if let Some(s) = start {
            fill(&mut q, g, s);
        }
        let (lu, its, je) = newton(blade, g, &mut q, target, deadline)?;
        iterations += its;
        jac_evals += je;
        // A posteriori: the defect at the collocation points and the midpoints.
        let mut defect = 0.0f64;
        let mut load_sum = [0.0; N_LOADS];
        for mid in [false, true] {
            for j in 0..m {
                let (qb, qz) = (&q[..m], &q[m..]);
                let (y, acc2, psi) = if mid {
                    let y = [Grid::apply(&g.s0, qb, j, m), Grid::apply(&g.s0, qz, j, m), Grid::apply(&g.s1, qb, j, m), Grid::apply(&g.s1, qz, j, m)];
                    (y, [Grid::apply(&g.s2, qb, j, m), Grid::apply(&g.s2, qz, j, m)], g.psi[j] + PI / m as f64)
                } else {
                    let y = [qb[j], qz[j], Grid::apply(&g.d1, qb, j, m), Grid::apply(&g.d1, qz, j, m)];
                    (y, [Grid::apply(&g.d2, qb, j, m), Grid::apply(&g.d2, qz, j, m)], g.psi[j])
                };
                let (fb, fz) = blade.accelerations(psi, &y);
                defect = defect.max((acc2[0] - fb).abs()).max((acc2[1] - fz).abs());
                for (s, v) in load_sum.iter_mut().zip(blade.load_integrands(psi, &y)) {
                    *s += v;
                }
                evals += 1;
            }
        }
        let inv = lu.try_inverse().ok_or(OrbitError::Singular)?;
        let n = 2 * m;
        let angles = (0..n).map(|i| (0..n).map(|k| inv[(i, k)].abs()).sum::<f64>()).fold(0.0, f64::max);
        let mut rates = 0.0f64;
        for c in 0..2 {
            let dz = &g.d1m * inv.rows(c * m, m);
            rates = rates.max(dz.row_iter().map(|r| r.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max));
        }
        let estimate = angles.max(rates) * defect;
        if estimate <= target || level + 1 == HARMONICS.len() {
            if !(estimate <= target) {
                return Err(OrbitError::Fourier { target, reached: estimate, samples: m });
            }
            let orbit = series(&q, g, target, estimate, Some((level, angles.max(rates))));
            let means: [f64; N_LOADS] = std::array::from_fn(|i| load_sum[i] / (2 * m) as f64);
            return Ok(HarmonicOrbit {
                orbit,
                loads: Loads::from_means(&means),
                points: m,
                iterations,
                jacobian_evaluations: jac_evals,
                evaluations: evals,
                defect,
                inverse_norm: [angles, rates],
                error_estimate: estimate,
            });
        }
        if !(estimate < reached) && reached.is_finite() {
            return Err(OrbitError::Fourier { target, reached: estimate, samples: m });
        }
        reached = estimate;
        // The next grid's start values interpolate the series of this one.
        prev_grid = level;
        level = next_grid(level);
    }
}

/// The coarsest grid at or below `level` on which an orbit near the one solved on the grid of
/// `level` (its β and ζ coefficients `a`, `b` up to H = `top`) is predicted to meet `target`:
/// the harmonics a coarser grid cannot hold leave it a defect of about Σ k² (|a_k| + |b_k|)
/// over them (measured: 0.65 of the defect of the orbit solved on that grid), taken twice,
/// times the inverse norm, within half the target. A wrong prediction costs a solve on that
/// grid, which then refines.
fn start_grid(a: &[Vec<f64>; 4], b: &[Vec<f64>; 4], top: usize, level: usize, inverse_norm: f64, target: f64) -> usize {
    (0..level)
        .find(|&l| {
            let defect = (0..2).map(|c| (HARMONICS[l] + 1..=top).map(|k| (k * k) as f64 * (a[c][k].abs() + b[c][k].abs())).sum::<f64>()).fold(0.0, f64::max);
            2.0 * defect * inverse_norm <= 0.5 * target
        })
        .unwrap_or(level)
}

/// (β, ζ) of `fo` at the collocation points of `g`.
fn fill(q: &mut [f64], g: &Grid, fo: &FourierOrbit) {
    for j in 0..g.m {
        let y = fo.eval(g.psi[j]);
        q[j] = y[0];
        q[g.m + j] = y[1];
    }
}

/// Newton on the collocation residual from `q`, to a step below a tenth of `target`: the LU
/// factors of the last Jacobian, the iterations and the dual-number evaluations.
fn newton(blade: &Blade, g: &Grid, q: &mut [f64], target: f64, deadline: Option<f64>) -> Result<(nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>, usize, usize), OrbitError> {
    let m = g.m;
    let n = 2 * m;
    let mut jac = DMatrix::<f64>::zeros(n, n);
    let mut r = DVector::<f64>::zeros(n);
    let mut last_res = f64::INFINITY;
    let mut step = vec![0.0; n];
    let mut delta = DVector::<f64>::zeros(n);
    let mut evals = 0;
    for it in 0..MAX_ITER {
        if deadline.is_some_and(|d| crate::base::clock::now_seconds() > d) {
            return Err(IntegrationError::Deadline { t: 0.0, steps: it as u64 }.into());
        }
        jac.fill(0.0);
        for j in 0..m {
            let (qb, qz) = (&q[..m], &q[m..]);
            let y = [D4::var(q[j], 0), D4::var(q[m + j], 1), D4::var(Grid::apply(&g.d1, qb, j, m), 2), D4::var(Grid::apply(&g.d1, qz, j, m), 3)];
            let (fb, fz) = blade.accelerations(g.psi[j], &y);
            evals += 1;
            for (e, f) in [(0, fb), (1, fz)] {
                let row = e * m + j;
                r[row] = Grid::apply(&g.d2, &q[e * m..(e + 1) * m], j, m) - f.v;
                for c in 0..2 {
                    let col = c * m;
                    if c == e {
                        for k in 0..m {
                            jac[(row, col + k)] += g.d2[j * m + k];
                        }
                    }
                    for k in 0..m {
                        jac[(row, col + k)] -= f.d[2 + c] * g.d1[j * m + k];
                    }
                    jac[(row, col + j)] -= f.d[c];
                }
            }
        }
        let res = max_abs(r.iter().copied());
        if !res.is_finite() {
            return Err(OrbitError::NotConverged { residual: res, iterations: it, limit: MAX_ITER });
        }
        if it > 0 && res > 4.0 * last_res {
            // Halve a step that grew the residual a lot, and evaluate again.
            for (qi, s) in q.iter_mut().zip(&mut step) {
                *s *= 0.5;
                *qi -= *s;
            }
            continue;
        }
        last_res = res;
        // The factors are returned with the orbit (its error estimate): jac is rebuilt next.
        let lu = jac.clone().lu();
        delta.copy_from(&r);
        delta.neg_mut();
        if !lu.solve_mut(&mut delta) {
            return Err(OrbitError::Singular);
        }
        for ((qi, s), d) in q.iter_mut().zip(&mut step).zip(delta.iter()) {
            *s = *d;
            *qi += d;
        }
        let amplitude = max_abs(q.iter().copied());
        if !(amplitude <= AMPLITUDE_LIMIT) {
            return Err(OrbitError::HarmonicDiverged { amplitude, limit: AMPLITUDE_LIMIT, iterations: it + 1 });
        }
        // Quadratic convergence leaves an error of order step² after a step of a tenth of
        // the target; the defect measured afterwards (at these points too) checks it.
        if max_abs(delta.iter().copied()) <= 0.1 * target {
            return Ok((lu, it + 1, evals));
        }
    }
    Err(OrbitError::NotConverged { residual: last_res, iterations: MAX_ITER, limit: MAX_ITER })
}

/// The four-state series of the collocation values `q` on `g` (M = 2H + 1 per angle), keeping the
/// fewest harmonics whose dropped tail is below a tenth of `target`; its truncation error is
/// `estimate` plus the dropped tail. With `solved` = (its grid's level, ‖L⁻¹‖) of an orbit that
/// met the target, also the grid a neighbour starts on ([`start_grid`], from the coefficients
/// before the truncation).
fn series(q: &[f64], g: &Grid, target: f64, estimate: f64, solved: Option<(usize, f64)>) -> FourierOrbit {
    let m = g.m;
    let harmonics = (m - 1) / 2;
    let mut a: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; harmonics + 1]);
    let mut b: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; harmonics + 1]);
    for k in 0..=harmonics {
        let w = if k == 0 { 1.0 / m as f64 } else { 2.0 / m as f64 };
        for j in 0..m {
            let (sn, cs) = g.trig[(k * j) % m];
            for c in 0..2 {
                a[c][k] += w * q[c * m + j] * cs;
                b[c][k] += w * q[c * m + j] * sn;
            }
        }
        // The rates: d/dψ (a cos kψ + b sin kψ) = k b cos kψ − k a sin kψ.
        for c in 0..2 {
            a[2 + c][k] = k as f64 * b[c][k];
            b[2 + c][k] = -(k as f64) * a[c][k];
        }
    }
    let start_points = solved.map_or(0, |(level, norm)| 2 * HARMONICS[start_grid(&a, &b, harmonics, level, norm, target)] + 1);
    let tail = |h: usize| -> f64 { (0..4).map(|c| (h + 1..=harmonics).map(|k| a[c][k].abs() + b[c][k].abs()).sum::<f64>()).fold(0.0, f64::max) };
    let mut h = harmonics;
    while h > 1 && tail(h - 1) < 0.1 * target {
        h -= 1;
    }
    let dropped = tail(h);
    for c in 0..4 {
        a[c].truncate(h + 1);
        b[c].truncate(h + 1);
    }
    FourierOrbit { harmonics: h, samples: m, truncation_error: estimate + dropped, a, b, start_points }
}

/// Φ′ = A(ψ) Φ about a series orbit, A from the dual-number Jacobian.
struct Linearised<'a>(&'a Blade, &'a FourierOrbit);

impl OdeSystem for Linearised<'_> {
    fn dim(&self) -> usize {
        16
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (_, j) = self.0.rhs_and_jacobian(t, &self.1.eval(t));
        for c in 0..4 {
            dy[c] = y[8 + c];
            dy[4 + c] = y[12 + c];
            dy[8 + c] = j[0][0] * y[c] + j[0][1] * y[4 + c] + j[0][2] * y[8 + c] + j[0][3] * y[12 + c];
            dy[12 + c] = j[1][0] * y[c] + j[1][1] * y[4 + c] + j[1][2] * y[8 + c] + j[1][3] * y[12 + c];
        }
    }
}

/// Steps of the RK4 revolution in [`monodromy`].
pub const MONODROMY_STEPS: u64 = 32;

/// The monodromy matrix (row-major 4×4) of the blade linearised about `orbit`, by RK4 over
/// [`MONODROMY_STEPS`] equal steps: harmonic balance does not give it, and the trim's
/// control derivatives ∂M/∂x_u (docs/trim.md §2) are differences of it. The fixed steps make
/// its discretisation error smooth in the controls, so that it largely cancels in them.
pub fn monodromy(blade: &Blade, orbit: &FourierOrbit) -> Result<[f64; 16], OrbitError> {
    let mut phi = [0.0; 16];
    for i in 0..4 {
        phi[5 * i] = 1.0;
    }
    let opts = Options { fixed_steps: Some(MONODROMY_STEPS), ..Options::default() };
    integrators::integrate(Method::Rk4, &mut Linearised(blade, orbit), 0.0, TAU, &mut phi, &opts)?;
    Ok(phi)
}
