//! The periodic equilibrium (trim orbit) y*(ψ) of one blade for given controls, by Newton
//! shooting on y(2π; y0) = y0 with the variational equation (docs/model.md §3), its loads,
//! and its representation as a truncated Fourier series (§8 item 3), so that A(ψ) is an
//! explicit periodic function for every FTM integrator.

use super::blade::{Blade, Loads, N_LOADS};
use crate::integrators::{self, IntegrationError, Method, OdeSystem, Options};
use serde::Serialize;
use std::f64::consts::TAU;

/// Integrator and tolerances used for every orbit computation. Tight, because the FTM's
/// accuracy can be no better than the orbit that defines A(ψ).
pub const ORBIT_METHOD: Method = Method::Dop853;
const ORBIT_RTOL: f64 = 1e-13;
const ORBIT_ATOL: f64 = 1e-14;
/// Newton shooting stops when max |y(2π) − y0| is below this.
const SHOOT_TOL: f64 = 1e-12;
const SHOOT_MAX_ITER: usize = 40;
/// Largest |β|, |ζ|, |β′|, |ζ′| an orbit start may have: far beyond any trimmed rotor, and
/// a fast exit when shooting runs away near a resonance.
const SHOOT_AMPLITUDE_LIMIT: f64 = 1.5;
/// Fourier truncation target: largest deviation of the series from the integrated orbit.
const FOURIER_TARGET: f64 = 1e-12;

/// How tightly the orbit (and the trim around it) is solved: the shooting residual, the
/// integrator's tolerances, the Fourier series' target. [`Accuracy::TIGHT`] is the default
/// (every figure double precision can give); [`Accuracy::at`] loosens all of them together
/// for an answer that needs fewer figures (docs/trim.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Accuracy {
    /// Newton shooting stops when max |y(2π) − y0| is below this.
    pub shoot_tol: f64,
    pub rtol: f64,
    pub atol: f64,
    /// Largest deviation of the orbit's Fourier series from the integrated orbit.
    pub fourier_target: f64,
    /// Trim residual target (C_T/σ, β1c, β1s in rad, λ).
    pub trim_tol: f64,
    /// The A(ψ) series' target, relative to its largest entry.
    pub a_series_target: f64,
    /// How the trim finds the orbit.
    pub solver: OrbitSolver,
}

/// The trim's orbit solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OrbitSolver {
    /// Newton shooting with DOP853 and the variational equations, then the Fourier fit.
    Shooting,
    /// Harmonic balance (src/model/harmonic.rs): Newton on the Fourier series itself.
    HarmonicBalance,
}

impl Accuracy {
    pub const TIGHT: Accuracy = Accuracy {
        shoot_tol: SHOOT_TOL,
        rtol: ORBIT_RTOL,
        atol: ORBIT_ATOL,
        fourier_target: FOURIER_TARGET,
        trim_tol: 1e-11,
        a_series_target: super::series::A_SERIES_TARGET,
        solver: OrbitSolver::Shooting,
    };

    /// Every target at `tau` (the integrator's rtol a tenth of it, atol a hundredth), never
    /// tighter than [`Accuracy::TIGHT`], the orbit by harmonic balance (measured faster than
    /// shooting at these targets, docs/trim.md §6); `tau` at or below 1e-12 is
    /// [`Accuracy::TIGHT`].
    pub fn at(tau: f64) -> Accuracy {
        let t = Accuracy::TIGHT;
        if !(tau > t.shoot_tol) {
            return t;
        }
        Accuracy {
            shoot_tol: tau,
            rtol: (0.1 * tau).max(t.rtol),
            atol: (0.01 * tau).max(t.atol),
            fourier_target: tau.max(t.fourier_target),
            trim_tol: tau.max(t.trim_tol),
            a_series_target: tau.max(t.a_series_target),
            solver: OrbitSolver::HarmonicBalance,
        }
    }

    pub fn is_tight(&self) -> bool {
        *self == Accuracy::TIGHT
    }
}

/// A failure to find the orbit.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OrbitError {
    #[error("periodic orbit did not converge: residual {residual:e} after {iterations} Newton shooting iterations (limit {limit})")]
    NotConverged { residual: f64, iterations: usize, limit: usize },
    #[error("periodic orbit integration failed: {0}")]
    Integration(#[from] IntegrationError),
    #[error("periodic orbit is singular: the monodromy matrix has a multiplier at 1 (no isolated orbit)")]
    Singular,
    #[error("periodic orbit diverged: Newton shooting reached |y(0)| = {amplitude:.3} (> {limit} rad, rad/rev) after {iterations} iterations; a 1/rev resonance (ωζ or p near 1) or an unstable trim")]
    Diverged { amplitude: f64, limit: f64, iterations: usize },
    #[error("periodic orbit diverged: harmonic balance reached |β| or |ζ| = {amplitude:.3} (> {limit} rad) at a collocation point after {iterations} Newton iterations; a 1/rev resonance (ωζ or p near 1) or an unstable trim")]
    HarmonicDiverged { amplitude: f64, limit: f64, iterations: usize },
    #[error("Fourier series of the orbit did not reach {target:e} (reached {reached:e} with {samples} samples)")]
    Fourier { target: f64, reached: f64, samples: usize },
}

fn orbit_options(acc: &Accuracy, deadline: Option<f64>) -> Options {
    Options { rtol: acc.rtol, atol: acc.atol, max_steps: 200_000, deadline, ..Options::default() }
}

/// [y, Φ (4×4 row-major), running integrals of the load integrands] with y′ = F,
/// Φ′ = ∂F/∂y Φ; the loads ride along so that the last shooting integration (from the
/// converged y*(0)) gives them without another revolution.
struct Variational<'a>(&'a Blade);

const VAR_DIM: usize = 20 + N_LOADS;

impl OdeSystem for Variational<'_> {
    fn dim(&self) -> usize {
        VAR_DIM
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let ys = [y[0], y[1], y[2], y[3]];
        let (f, j) = self.0.rhs_and_jacobian(t, &ys);
        dy[..4].copy_from_slice(&f);
        let phi = &y[4..20];
        for c in 0..4 {
            dy[4 + c] = phi[8 + c];
            dy[8 + c] = phi[12 + c];
            dy[12 + c] = j[0][0] * phi[c] + j[0][1] * phi[4 + c] + j[0][2] * phi[8 + c] + j[0][3] * phi[12 + c];
            dy[16 + c] = j[1][0] * phi[c] + j[1][1] * phi[4 + c] + j[1][2] * phi[8 + c] + j[1][3] * phi[12 + c];
        }
        dy[20..].copy_from_slice(&self.0.load_integrands(t, &ys));
    }
}

/// y′ = F(ψ, y) alone (sampling the orbit for its Fourier series).
struct Plain<'a>(&'a Blade);

impl OdeSystem for Plain<'_> {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let ys = [y[0], y[1], y[2], y[3]];
        dy.copy_from_slice(&self.0.rhs(t, &ys));
    }
}

/// [y, running integrals of the load integrands].
struct WithLoads<'a>(&'a Blade);

impl OdeSystem for WithLoads<'_> {
    fn dim(&self) -> usize {
        4 + N_LOADS
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let ys = [y[0], y[1], y[2], y[3]];
        dy[..4].copy_from_slice(&self.0.rhs(t, &ys));
        dy[4..].copy_from_slice(&self.0.load_integrands(t, &ys));
    }
}

/// Result of Newton shooting.
#[derive(Clone, Debug, Serialize)]
pub struct Shooting {
    /// y*(0).
    pub y0: [f64; 4],
    /// Monodromy matrix of the nonlinear orbit (row-major 4×4), a by-product.
    pub monodromy: [f64; 16],
    pub iterations: usize,
    pub residual: f64,
    /// Accepted DOP853 steps over all the revolutions of the 27-state variational system
    /// this shooting integrated.
    pub steps: u64,
}

/// Find y*(0) by Newton shooting from `guess`, giving up at the wall-clock `deadline`
/// ([`crate::base::clock::now_seconds`] value) if one is set.
pub fn shoot(blade: &Blade, guess: [f64; 4], deadline: Option<f64>) -> Result<Shooting, OrbitError> {
    Ok(shoot_with_loads(blade, guess, &Accuracy::TIGHT, deadline)?.0)
}

/// Residual above which a shooting iteration integrates at [`LOOSE_RTOL`]: far from the
/// orbit, a Newton step needs neither the tight residual nor the tight monodromy matrix.
const LOOSE_ABOVE: f64 = 1e-4;
const LOOSE_RTOL: f64 = 1e-9;

/// [`shoot`], and the loads of the converged orbit from the last shooting integration.
///
/// Iterations whose previous residual exceeded [`LOOSE_ABOVE`] integrate at rtol
/// [`LOOSE_RTOL`]; once the residual is below it every integration is at the orbit
/// tolerance, so convergence (residual < 1e-12), the monodromy matrix and the loads are
/// always those of a tight integration.
pub fn shoot_with_loads(blade: &Blade, guess: [f64; 4], acc: &Accuracy, deadline: Option<f64>) -> Result<(Shooting, Loads), OrbitError> {
    let tight = orbit_options(acc, deadline);
    let loose_rtol = LOOSE_RTOL.max(acc.rtol);
    let loose = Options { rtol: loose_rtol, atol: loose_rtol * 0.1, ..orbit_options(acc, deadline) };
    let mut y0 = guess;
    let mut state = [0.0; VAR_DIM];
    let mut last_res = f64::INFINITY;
    // The residual of the last integration and whether it was tight.
    let mut prev: Option<(f64, bool)> = None;
    let mut steps = 0;
    for it in 0..SHOOT_MAX_ITER {
        state.fill(0.0);
        state[..4].copy_from_slice(&y0);
        for i in 0..4 {
            state[4 + 5 * i] = 1.0;
        }
        let is_tight = !matches!(prev, Some((r, _)) if r > LOOSE_ABOVE) || it + 1 >= SHOOT_MAX_ITER;
        // The first iteration from a cold guess is loose too when the guess is zero.
        let is_tight = is_tight && !(prev.is_none() && guess == [0.0; 4]);
        let opts = if is_tight { &tight } else { &loose };
        steps += integrators::integrate(ORBIT_METHOD, &mut Variational(blade), 0.0, TAU, &mut state, opts)?.steps;
        let mut r = [0.0; 4];
        for i in 0..4 {
            r[i] = state[i] - y0[i];
        }
        let res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut mono = [0.0; 16];
        mono.copy_from_slice(&state[4..20]);
        if res < acc.shoot_tol && is_tight {
            let mut m = [0.0; N_LOADS];
            for i in 0..N_LOADS {
                m[i] = state[20 + i] / TAU;
            }
            return Ok((Shooting { y0, monodromy: mono, iterations: it, residual: res, steps }, Loads::from_means(&m)));
        }
        prev = Some((res, is_tight));
        if res < acc.shoot_tol {
            // Converged on a loose integration: confirm with a tight one from the same y0.
            continue;
        }
        // Newton: (M − I) δ = −r.
        let m = nalgebra::Matrix4::from_row_slice(&mono) - nalgebra::Matrix4::identity();
        let rhs = nalgebra::Vector4::new(-r[0], -r[1], -r[2], -r[3]);
        let delta = m.lu().solve(&rhs).ok_or(OrbitError::Singular)?;
        // Damp a step that would grow the residual a lot (far from the orbit).
        let scale = if res > 4.0 * last_res { 0.5 } else { 1.0 };
        last_res = res;
        for i in 0..4 {
            y0[i] += scale * delta[i];
        }
        let amplitude = y0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(amplitude <= SHOOT_AMPLITUDE_LIMIT) {
            return Err(OrbitError::Diverged { amplitude, limit: SHOOT_AMPLITUDE_LIMIT, iterations: it + 1 });
        }
    }
    Err(OrbitError::NotConverged { residual: last_res, iterations: SHOOT_MAX_ITER, limit: SHOOT_MAX_ITER })
}

/// Result of [`shoot_chord`].
#[derive(Clone, Debug, Serialize)]
pub struct Chord {
    pub y0: [f64; 4],
    /// Revolutions integrated (the last one confirms the residual).
    pub iterations: usize,
    pub residual: f64,
    /// Accepted DOP853 steps over all of them, of the 4 + 7 states of the orbit and its loads.
    pub steps: u64,
}

/// Shooting with the cheapest variational solve there is, none: the chord method. Every
/// revolution integrates the orbit and its load integrals alone (4 + 7 states, the blade
/// equations on f64), and every step solves (M₀ − I) δ = −r with the monodromy `m0` of a
/// neighbouring orbit (row-major 4×4) instead of this orbit's own, so it converges linearly
/// where the rate ‖(M₀ − I)⁻¹ (M − M₀)‖ is below 1, and returns an error as soon as a
/// revolution's residual does not fall. It is measured against Newton shooting and harmonic
/// balance (`bench::orbit_solvers`, docs/trim.md §6) and not used by the trim: its orbit has
/// no monodromy of its own, which the trim's control derivatives and its bound need.
pub fn shoot_chord(blade: &Blade, guess: [f64; 4], m0: &[f64; 16], acc: &Accuracy, deadline: Option<f64>) -> Result<(Chord, Loads), OrbitError> {
    let opts = orbit_options(acc, deadline);
    let lu = (nalgebra::Matrix4::from_row_slice(m0) - nalgebra::Matrix4::identity()).lu();
    let mut y0 = guess;
    let mut state = [0.0; 4 + N_LOADS];
    let mut steps = 0;
    let mut last_res = f64::INFINITY;
    for it in 0..SHOOT_MAX_ITER {
        state.fill(0.0);
        state[..4].copy_from_slice(&y0);
        steps += integrators::integrate(ORBIT_METHOD, &mut WithLoads(blade), 0.0, TAU, &mut state, &opts)?.steps;
        let r: [f64; 4] = std::array::from_fn(|i| state[i] - y0[i]);
        let res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if res < acc.shoot_tol {
            let means: [f64; N_LOADS] = std::array::from_fn(|i| state[4 + i] / TAU);
            return Ok((Chord { y0, iterations: it + 1, residual: res, steps }, Loads::from_means(&means)));
        }
        if !(res < last_res) {
            // A chord that does not contract is no solver here.
            return Err(OrbitError::NotConverged { residual: res, iterations: it + 1, limit: SHOOT_MAX_ITER });
        }
        last_res = res;
        let delta = lu.solve(&nalgebra::Vector4::new(-r[0], -r[1], -r[2], -r[3])).ok_or(OrbitError::Singular)?;
        for i in 0..4 {
            y0[i] += delta[i];
        }
    }
    Err(OrbitError::NotConverged { residual: last_res, iterations: SHOOT_MAX_ITER, limit: SHOOT_MAX_ITER })
}

/// Loads over one revolution starting from y*(0).
pub fn loads(blade: &Blade, y0: &[f64; 4], deadline: Option<f64>) -> Result<Loads, OrbitError> {
    let mut s = vec![0.0; 4 + N_LOADS];
    s[..4].copy_from_slice(y0);
    integrators::integrate(ORBIT_METHOD, &mut WithLoads(blade), 0.0, TAU, &mut s, &orbit_options(&Accuracy::TIGHT, deadline))?;
    let mut m = [0.0; N_LOADS];
    for i in 0..N_LOADS {
        m[i] = s[4 + i] / TAU;
    }
    Ok(Loads::from_means(&m))
}

/// y*(ψ) = a0 + Σ_{k=1}^{H} (a_k cos kψ + b_k sin kψ), per state component.
#[derive(Clone, Debug, Serialize)]
pub struct FourierOrbit {
    /// Harmonics kept (H).
    pub harmonics: usize,
    /// Samples of the orbit the coefficients came from.
    pub samples: usize,
    /// Largest |series − integrated orbit| at azimuths between the samples.
    pub truncation_error: f64,
    /// cos coefficients, `a[c][k]`, k = 0..=H (`a[c][0]` is the mean).
    pub a: [Vec<f64>; 4],
    /// sin coefficients, `b[c][k]` (`b[c][0]` = 0).
    pub b: [Vec<f64>; 4],
    /// For an orbit solved by harmonic balance, the collocation points (M) a neighbouring
    /// orbit started from this one is solved on first (`harmonic::solve`); 0 otherwise.
    #[serde(skip)]
    pub start_points: usize,
}

impl FourierOrbit {
    /// The zero orbit (classic flap variant, no trim).
    pub fn zero() -> FourierOrbit {
        let z = || vec![0.0];
        FourierOrbit { harmonics: 0, samples: 0, truncation_error: 0.0, a: [z(), z(), z(), z()], b: [z(), z(), z(), z()], start_points: 0 }
    }

    /// Evaluate y*(ψ) with the angle-addition recurrence (no trigonometric call per
    /// harmonic).
    #[inline]
    pub fn eval(&self, psi: f64) -> [f64; 4] {
        let mut y = [self.a[0][0], self.a[1][0], self.a[2][0], self.a[3][0]];
        let (s1, c1) = psi.sin_cos();
        let (mut s, mut c) = (s1, c1);
        for k in 1..=self.harmonics {
            for (comp, yc) in y.iter_mut().enumerate() {
                *yc += self.a[comp][k] * c + self.b[comp][k] * s;
            }
            let cn = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = cn;
        }
        y
    }

    /// Linear extrapolation 2·self − older, coefficient by coefficient (the start of the
    /// next point of an evenly spaced sweep).
    pub fn extrapolate(&self, older: &FourierOrbit) -> FourierOrbit {
        let h = self.harmonics.max(older.harmonics);
        let coef = |v: &[Vec<f64>; 4], w: &[Vec<f64>; 4]| -> [Vec<f64>; 4] {
            std::array::from_fn(|c| (0..=h).map(|k| 2.0 * v[c].get(k).unwrap_or(&0.0) - w[c].get(k).unwrap_or(&0.0)).collect())
        };
        FourierOrbit { harmonics: h, samples: 0, truncation_error: f64::NAN, a: coef(&self.a, &older.a), b: coef(&self.b, &older.b), start_points: self.start_points }
    }

    /// Sample the orbit from y*(0) at 2M points, fit M of them, and check the others.
    pub fn fit(blade: &Blade, y0: &[f64; 4], deadline: Option<f64>) -> Result<FourierOrbit, OrbitError> {
        Self::fit_to(blade, y0, &Accuracy::TIGHT, deadline)
    }

    /// [`FourierOrbit::fit`] to the targets of `acc` (64 samples first; 32 for a target of
    /// 1e-8 and looser, 16 for 1e-7 and looser).
    pub fn fit_to(blade: &Blade, y0: &[f64; 4], acc: &Accuracy, deadline: Option<f64>) -> Result<FourierOrbit, OrbitError> {
        let target = acc.fourier_target;
        let mut reached = f64::INFINITY;
        let mut m = if target >= 1e-7 { 16 } else if target >= 1e-8 { 32 } else { 64 };
        while m <= 1024 {
            let fo = Self::fit_with(blade, y0, m, acc, deadline)?;
            if fo.truncation_error <= target {
                return Ok(fo);
            }
            reached = fo.truncation_error;
            m *= 2;
        }
        Err(OrbitError::Fourier { target, reached, samples: m / 2 })
    }

    fn fit_with(blade: &Blade, y0: &[f64; 4], m: usize, acc: &Accuracy, deadline: Option<f64>) -> Result<FourierOrbit, OrbitError> {
        let target = acc.fourier_target;
        let mut opts = orbit_options(acc, deadline);
        let mut sys = Plain(blade);
        let mut s = [0.0; 4];
        s.copy_from_slice(y0);
        let mut pts = Vec::with_capacity(2 * m);
        pts.push(*y0);
        let dpsi = TAU / (2 * m) as f64;
        for j in 0..2 * m - 1 {
            let st = integrators::integrate(ORBIT_METHOD, &mut sys, j as f64 * dpsi, (j + 1) as f64 * dpsi, &mut s, &opts)?;
            opts.h_init = Some(st.last_step);
            pts.push([s[0], s[1], s[2], s[3]]);
        }
        let grid: Vec<[f64; 4]> = pts.iter().step_by(2).copied().collect();
        let half = m / 2;
        let mut a: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; half]);
        let mut b: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; half]);
        for k in 0..half {
            for (j, g) in grid.iter().enumerate() {
                let ang = TAU * ((k * j) % m) as f64 / m as f64;
                let (sn, cs) = ang.sin_cos();
                for c in 0..4 {
                    a[c][k] += g[c] * cs;
                    b[c][k] += g[c] * sn;
                }
            }
            let w = if k == 0 { 1.0 / m as f64 } else { 2.0 / m as f64 };
            for c in 0..4 {
                a[c][k] *= w;
                b[c][k] *= w;
            }
        }
        // Keep the fewest harmonics whose dropped tail is negligible against the target.
        let tail = |h: usize| -> f64 {
            (0..4).map(|c| (h + 1..half).map(|k| a[c][k].abs() + b[c][k].abs()).sum::<f64>()).fold(0.0, f64::max)
        };
        let mut h = half - 1;
        while h > 1 && tail(h - 1) < 0.1 * target {
            h -= 1;
        }
        for c in 0..4 {
            a[c].truncate(h + 1);
            b[c].truncate(h + 1);
        }
        let mut fo = FourierOrbit { harmonics: h, samples: m, truncation_error: 0.0, a, b, start_points: 0 };
        let mut err = 0.0f64;
        for (j, p) in pts.iter().enumerate().skip(1).step_by(2) {
            let e = fo.eval(j as f64 * dpsi);
            for c in 0..4 {
                err = err.max((e[c] - p[c]).abs());
            }
        }
        fo.truncation_error = err;
        Ok(fo)
    }
}
