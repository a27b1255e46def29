//! Trim: the controls (θ0, θc, θs) and inflow λ for which the periodic orbit meets the
//! chosen conditions (docs/model.md §3).
//!
//! * `fixed`: θ0, θc, θs and λ as given.
//! * `thrust`: θ0 adjusted so that C_T/σ meets its target; cyclic and λ as given.
//! * `moment-propulsive`: θ0, θc, θs and λ so that C_T/σ = target, β1c = β1s = 0 (zero hub
//!   moment for hinge-centred spring blades) and λ obeys momentum theory with the shaft
//!   tilt of propulsive trim, λ = μ tan α + C_T/(2√(μ² + λ²)),
//!   tan α = (½ μ² f + σ C_H/σ)/C_T.
//!
//! Model.md describes the inflow as an outer fixed-point loop; here all four unknowns go
//! into one damped Newton iteration with a finite-difference Jacobian, which converges in
//! a handful of iterations and has a single residual to report.

use super::blade::{Blade, Loads, Variant};
use super::orbit::{self, Accuracy, FourierOrbit, OrbitError};
use super::harmonic;
use super::params::RotorParams;
use serde::Serialize;

/// How the controls are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrimMode {
    Fixed,
    Thrust,
    MomentPropulsive,
}

impl crate::base::named::Named for TrimMode {
    const ALL: &'static [(TrimMode, &'static str)] = &[(TrimMode::Fixed, "fixed"), (TrimMode::Thrust, "thrust"), (TrimMode::MomentPropulsive, "moment-propulsive")];
}

impl TrimMode {
    /// The controls this mode solves for.
    pub fn unknowns(self) -> &'static [&'static str] {
        match self {
            TrimMode::Fixed => &[],
            TrimMode::Thrust => &["th0"],
            TrimMode::MomentPropulsive => &["th0", "thc", "ths", "lam"],
        }
    }
}

pub const TRIM_MAX_ITER: usize = 30;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrimError {
    #[error("trim did not converge: residual {residual:e} after {iterations} iterations (limit {limit}); try another trim mode or start value")]
    NotConverged { residual: f64, iterations: usize, limit: usize },
    #[error("trim left the allowed range: {0}")]
    OutOfRange(String),
    #[error(transparent)]
    Orbit(#[from] OrbitError),
}

/// A trimmed blade: controls, orbit and loads.
#[derive(Clone, Debug, Serialize)]
pub struct Trim {
    pub mode: TrimMode,
    pub th0: f64,
    pub thc: f64,
    pub ths: f64,
    pub lam: f64,
    /// Trim iterations (0 for fixed controls).
    pub iterations: usize,
    /// Largest trim residual at the end.
    pub residual: f64,
    pub loads: Loads,
    pub shooting: orbit::Shooting,
    pub orbit: orbit::FourierOrbit,
    /// The targets the orbit and the trim were solved to.
    pub accuracy: Accuracy,
    /// The target a neighbouring trim should try first (set by the caller that checked
    /// this one's bound; None: the default first try).
    pub next_tolerance: Option<f64>,
    /// Orbits solved (Newton shooting from a start) and their DOP853 steps, over the trim.
    pub orbit_solves: usize,
    pub orbit_steps: u64,
    /// The residuals' Jacobian in the unknowns and the monodromy matrix's derivatives in
    /// them, from the last Newton iteration (None when no iteration ran).
    #[serde(skip)]
    pub sensitivity: Option<Sensitivity>,
}

impl Trim {
    /// How its orbit was found: harmonic balance (which leaves no DOP853 steps in its
    /// [`orbit::Shooting`]) or Newton shooting (also where harmonic balance failed and
    /// shooting was tried); None without an orbit (the classic flap equation).
    pub fn orbit_solver(&self) -> Option<orbit::OrbitSolver> {
        if self.orbit_solves == 0 {
            None
        } else if self.accuracy.solver == orbit::OrbitSolver::HarmonicBalance && self.shooting.steps == 0 {
            Some(orbit::OrbitSolver::HarmonicBalance)
        } else {
            Some(orbit::OrbitSolver::Shooting)
        }
    }
}

/// Derivatives of the trim's last Newton iteration (finite differences): the residuals'
/// Jacobian `jac[(row, col)]` over the unknowns (rows and columns in [`TrimMode::unknowns`]
/// order) and ∂M/∂x_u (row-major 4×4) per unknown.
#[derive(Clone, Debug)]
pub struct Sensitivity {
    pub jac: nalgebra::DMatrix<f64>,
    pub dmono: Vec<[f64; 16]>,
}

impl Trim {
    /// The parameter set with the trimmed controls in place.
    pub fn params(&self, base: &RotorParams) -> RotorParams {
        RotorParams { th0: self.th0, thc: self.thc, ths: self.ths, lam: self.lam, ..base.clone() }
    }
}

/// One orbit at given controls: from Newton shooting (no series yet), or from harmonic
/// balance with its series.
type Solved = (orbit::Shooting, Loads, Option<FourierOrbit>);

/// Orbit and loads for the given controls, by Newton shooting from `guess` or (the solver
/// of the looser targets of [`Accuracy::at`]) by harmonic balance from `start` (src/model/harmonic.rs, measured faster
/// in docs/trim.md §6), whose [`orbit::Shooting`] has the orbit's y*(0), no shooting
/// residual (its error is in the series' truncation error), no DOP853 steps, the Newton
/// iterations, and the monodromy matrix only when `monodromy` asks for it (zeros otherwise).
/// Where harmonic balance fails, Newton shooting is tried and its orbit fitted.
fn evaluate(
    base: &RotorParams,
    variant: Variant,
    x: &[f64; 4],
    (guess, start): ([f64; 4], Option<&FourierOrbit>),
    monodromy: bool,
    acc: &Accuracy,
    deadline: Option<f64>,
) -> Result<Solved, OrbitError> {
    let blade = blade_at(base, variant, x);
    let shoot = || orbit::shoot_with_loads(&blade, guess, acc, deadline).map(|(sh, ld)| (sh, ld, None));
    if acc.solver == orbit::OrbitSolver::Shooting {
        return shoot();
    }
    let h = match harmonic::solve(&blade, start, acc, deadline) {
        Ok(h) => h,
        Err(e @ OrbitError::Integration(crate::integrators::IntegrationError::Deadline { .. })) => return Err(e),
        // Where harmonic balance fails (near a resonance, far from its start), shooting may
        // not: its orbit fitted, and with the RK4 monodromy about the fit when asked for, so
        // that the difference columns' ∂M/∂x_u compare like with like.
        Err(_) => {
            let (mut sh, ld, _) = shoot()?;
            let fo = FourierOrbit::fit_to(&blade, &sh.y0, acc, deadline)?;
            if monodromy {
                sh.monodromy = harmonic::monodromy(&blade, &fo)?;
            }
            return Ok((sh, ld, Some(fo)));
        }
    };
    let monodromy = if monodromy { harmonic::monodromy(&blade, &h.orbit)? } else { [0.0; 16] };
    let sh = orbit::Shooting { y0: h.orbit.eval(0.0), monodromy, iterations: h.iterations, residual: 0.0, steps: 0 };
    Ok((sh, h.loads, Some(h.orbit)))
}

fn blade_at(base: &RotorParams, variant: Variant, x: &[f64; 4]) -> Blade {
    Blade::new(RotorParams { th0: x[0], thc: x[1], ths: x[2], lam: x[3], ..base.clone() }, variant)
}

/// Residuals of the trim conditions for `mode` (unused entries are zero).
fn residuals(mode: TrimMode, p: &RotorParams, x: &[f64; 4], ld: &Loads) -> [f64; 4] {
    match mode {
        TrimMode::Fixed => [0.0; 4],
        TrimMode::Thrust => [ld.ct_sigma - p.ct_sigma, 0.0, 0.0, 0.0],
        TrimMode::MomentPropulsive => {
            let ct = p.sigma * ld.ct_sigma;
            let lam = x[3];
            let tan_a = (0.5 * p.mu * p.mu * p.f_area + p.sigma * ld.ch_sigma) / ct;
            let lam_momentum = p.mu * tan_a + ct / (2.0 * (p.mu * p.mu + lam * lam).sqrt());
            [ld.ct_sigma - p.ct_sigma, ld.beta1c, ld.beta1s, lam - lam_momentum]
        }
    }
}

/// The first control of (θ0, θc, θs, λ) outside its allowed range, described.
fn out_of_range(x: &[f64; 4]) -> Option<String> {
    for (name, v) in [("th0", x[0]), ("thc", x[1]), ("ths", x[2]), ("lam", x[3])] {
        let def = super::params::find(name).expect("controls are parameters");
        if !(def.min..=def.max).contains(&v) {
            return Some(format!("the trim needs {name} = {v:.6}, outside {} ≤ {name} ≤ {}", def.min, def.max));
        }
    }
    None
}

/// Trim the blade. For `Fixed` this is just the orbit.
pub fn trim(base: &RotorParams, variant: Variant, mode: TrimMode) -> Result<Trim, TrimError> {
    trim_with_limit(base, variant, mode, TRIM_MAX_ITER, None)
}

/// Where a trim starts: y*(0) and the controls (θ0, θc, θs, λ) of a neighbouring
/// solution (warm start in sweeps), and that solution's derivatives, which a trim solved
/// looser than the tightest takes as its first Jacobian (updated by Broyden's rule) instead
/// of differencing. Only the start changes, not the convergence tests.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrimStart {
    pub y0: [f64; 4],
    pub controls: [f64; 4],
    /// The neighbour's residual Jacobian (row-major k×k, k unknowns) and ∂M/∂x_u.
    #[serde(skip)]
    pub derivatives: Option<(usize, [f64; 16], [[f64; 16]; 4])>,
    /// The target the neighbour's bound suggests (a sweep's next point tries it first).
    #[serde(skip)]
    pub tolerance: Option<f64>,
    /// The neighbour's (β, ζ) series, where harmonic balance starts from.
    #[serde(skip)]
    pub orbit: Option<StartSeries>,
}

/// Harmonics of (β, ζ) a [`TrimStart`] carries.
pub const START_HARMONICS: usize = 15;

/// The mean, cos kψ and sin kψ coefficients (k = 1..=[`START_HARMONICS`]) of β and ζ:
/// `c[s][0]` the mean, `c[s][2k − 1]` the cos and `c[s][2k]` the sin coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartSeries {
    pub c: [[f64; 2 * START_HARMONICS + 1]; 2],
    /// [`FourierOrbit::start_points`] of the series it came from.
    pub start_points: usize,
}

impl StartSeries {
    /// The first [`START_HARMONICS`] harmonics of β and ζ of `fo`.
    pub fn of(fo: &FourierOrbit) -> StartSeries {
        let mut c = [[0.0; 2 * START_HARMONICS + 1]; 2];
        for (s, cs) in c.iter_mut().enumerate() {
            cs[0] = fo.a[s][0];
            for k in 1..=fo.harmonics.min(START_HARMONICS) {
                cs[2 * k - 1] = fo.a[s][k];
                cs[2 * k] = fo.b[s][k];
            }
        }
        StartSeries { c, start_points: fo.start_points }
    }
    /// The series of all four states (the rates differentiated).
    pub fn orbit(&self) -> FourierOrbit {
        let h = START_HARMONICS;
        let mut a: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; h + 1]);
        let mut b: [Vec<f64>; 4] = std::array::from_fn(|_| vec![0.0; h + 1]);
        for s in 0..2 {
            a[s][0] = self.c[s][0];
            for k in 1..=h {
                (a[s][k], b[s][k]) = (self.c[s][2 * k - 1], self.c[s][2 * k]);
                (a[2 + s][k], b[2 + s][k]) = (k as f64 * b[s][k], -(k as f64) * a[s][k]);
            }
        }
        FourierOrbit { harmonics: h, samples: 0, truncation_error: f64::NAN, a, b, start_points: self.start_points }
    }
}

impl TrimStart {
    /// The start of a trim result.
    pub fn of(t: &Trim) -> TrimStart {
        let derivatives = t.sensitivity.as_ref().map(|s| {
            let k = s.jac.nrows();
            let mut jac = [0.0; 16];
            let mut dm = [[0.0; 16]; 4];
            for r in 0..k {
                for c in 0..k {
                    jac[r * k + c] = s.jac[(r, c)];
                }
                dm[r] = s.dmono[r];
            }
            (k, jac, dm)
        });
        let tolerance = t.next_tolerance;
        let orbit = (t.orbit.harmonics > 0).then(|| StartSeries::of(&t.orbit));
        TrimStart { y0: t.shooting.y0, controls: [t.th0, t.thc, t.ths, t.lam], derivatives, tolerance, orbit }
    }
    /// Linear extrapolation 2·self − older (the next point of an evenly spaced sweep).
    pub fn extrapolate(&self, older: &TrimStart) -> TrimStart {
        let ex = |a: [f64; 4], b: [f64; 4]| std::array::from_fn(|i| 2.0 * a[i] - b[i]);
        let orbit = match (self.orbit, older.orbit) {
            (Some(a), Some(b)) => Some(StartSeries { c: std::array::from_fn(|s| std::array::from_fn(|k| 2.0 * a.c[s][k] - b.c[s][k])), start_points: a.start_points }),
            (a, _) => a,
        };
        TrimStart { y0: ex(self.y0, older.y0), controls: ex(self.controls, older.controls), orbit, ..*self }
    }
    /// The carried derivatives for `k` unknowns.
    fn sensitivity(&self, k: usize) -> Option<Sensitivity> {
        let (n, jac, dm) = self.derivatives?;
        (n == k && k > 0).then(|| Sensitivity { jac: nalgebra::DMatrix::from_row_slice(k, k, &jac[..k * k]), dmono: dm[..k].to_vec() })
    }
}

/// [`trim`] with a given iteration limit and an optional wall-clock deadline.
pub fn trim_with_limit(
    base: &RotorParams,
    variant: Variant,
    mode: TrimMode,
    max_iter: usize,
    deadline: Option<f64>,
) -> Result<Trim, TrimError> {
    trim_to(base, variant, mode, max_iter, deadline, None, &Accuracy::TIGHT)
}

/// [`trim_with_limit`] starting from `start` (shooting from its y*(0); the unknown controls
/// from its controls) instead of from rest and the given controls, with the orbit and the
/// trim solved to the targets of `acc` ([`Accuracy::TIGHT`]: the tightest).
pub fn trim_to(
    base: &RotorParams,
    variant: Variant,
    mode: TrimMode,
    max_iter: usize,
    deadline: Option<f64>,
    start: Option<TrimStart>,
    acc: &Accuracy,
) -> Result<Trim, TrimError> {
    if variant == Variant::ClassicFlap {
        // The classic flap equation is linear about β = 0: no orbit, no trim.
        return Ok(Trim {
            mode: TrimMode::Fixed,
            th0: base.th0,
            thc: base.thc,
            ths: base.ths,
            lam: base.lam,
            iterations: 0,
            residual: 0.0,
            loads: Loads::default(),
            shooting: orbit::Shooting { y0: [0.0; 4], monodromy: [0.0; 16], iterations: 0, residual: 0.0, steps: 0 },
            orbit: orbit::FourierOrbit::zero(),
            accuracy: *acc,
            next_tolerance: None,
            orbit_solves: 0,
            orbit_steps: 0,
            sensitivity: None,
        });
    }
    let orbits = Orbits { base, variant, acc, deadline, solves: 0, steps: 0 };
    let mut newton = Newton::start(orbits, mode, max_iter, start)?;
    newton.iterate()?;
    newton.finish()
}

/// The orbits of one trim (its base, variant, targets and deadline fixed), counted.
struct Orbits<'a> {
    base: &'a RotorParams,
    variant: Variant,
    acc: &'a Accuracy,
    deadline: Option<f64>,
    /// Orbits solved and their DOP853 steps.
    solves: usize,
    steps: u64,
}

impl Orbits<'_> {
    /// [`evaluate`] at the controls `x`.
    fn solve(&mut self, x: &[f64; 4], from: ([f64; 4], Option<&FourierOrbit>), monodromy: bool) -> Result<Solved, OrbitError> {
        self.solves += 1;
        let out = evaluate(self.base, self.variant, x, from, monodromy, self.acc, self.deadline);
        if let Ok((sh, _, _)) = &out {
            self.steps += sh.steps;
        }
        out
    }
}

/// The largest residual.
fn norm(r: &[f64; 4]) -> f64 {
    r.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The damped Newton iteration of a trim: the controls with their orbit, loads and
/// residuals, and the derivatives carried from one iteration to the next.
struct Newton<'a> {
    orbits: Orbits<'a>,
    mode: TrimMode,
    max_iter: usize,
    /// Indices of the unknowns in x = (θ0, θc, θs, λ).
    unknowns: &'static [usize],
    x: [f64; 4],
    sh: orbit::Shooting,
    ld: Loads,
    r: [f64; 4],
    /// Where the next orbit starts: shooting from guess, harmonic balance from series
    /// (None: from rest).
    guess: [f64; 4],
    series: Option<FourierOrbit>,
    iterations: usize,
    sensitivity: Option<Sensitivity>,
    /// A Jacobian to take instead of differencing (the neighbour's, then Broyden's).
    carried: Option<Sensitivity>,
    /// The finite-difference step.
    step: f64,
}

impl<'a> Newton<'a> {
    /// The start controls and their orbit.
    fn start(mut orbits: Orbits<'a>, mode: TrimMode, max_iter: usize, start: Option<TrimStart>) -> Result<Self, TrimError> {
        let (base, acc) = (orbits.base, orbits.acc);
        // Momentum inflow of hover as the start value for propulsive trim.
        let lam_start = if mode == TrimMode::MomentPropulsive {
            (base.sigma * base.ct_sigma / 2.0).sqrt().max(base.lam)
        } else {
            base.lam
        };
        let mut x = [base.th0, base.thc, base.ths, lam_start];
        let unknowns: &[usize] = match mode {
            TrimMode::Fixed => &[],
            TrimMode::Thrust => &[0],
            TrimMode::MomentPropulsive => &[0, 1, 2, 3],
        };
        let mut guess = [0.0; 4];
        // Harmonic balance's start: the neighbour's series (None: from rest).
        let mut series: Option<FourierOrbit> = None;
        if let Some(s) = start {
            guess = s.y0;
            series = s.orbit.map(|o| o.orbit());
            for &u in unknowns {
                x[u] = s.controls[u];
            }
            // A start outside the controls' range is no start.
            if out_of_range(&x).is_some() {
                x = [base.th0, base.thc, base.ths, lam_start];
            }
        }
        let (sh, ld, fo) = orbits.solve(&x, (guess, series.as_ref()), false)?;
        let r = residuals(mode, base, &x, &ld);
        // The finite-difference step: 1e-6, or √rtol (at most 1e-4) above the integration noise
        // of a looser orbit.
        let step = acc.rtol.sqrt().clamp(1e-6, 1e-4);
        let k = unknowns.len();
        // A looser trim starts from the neighbour's Jacobian (Broyden-updated after each step)
        // and differences only when a step with it fails to reduce the residual.
        let carried = if acc.is_tight() { None } else { start.and_then(|s| s.sensitivity(k)) };
        Ok(Newton { orbits, mode, max_iter, unknowns, x, guess: sh.y0, sh, ld, r, series: fo, iterations: 0, sensitivity: None, carried, step })
    }

    fn not_converged(&self) -> TrimError {
        TrimError::NotConverged { residual: norm(&self.r), iterations: self.iterations, limit: self.max_iter }
    }

    /// Newton steps until the residual meets the trim tolerance.
    fn iterate(&mut self) -> Result<(), TrimError> {
        let k = self.unknowns.len();
        while norm(&self.r) > self.orbits.acc.trim_tol {
            if self.iterations == self.max_iter {
                return Err(self.not_converged());
            }
            self.iterations += 1;
            let reused = self.carried.is_some();
            let jac = match self.carried.take() {
                Some(s) => {
                    let j = s.jac.clone();
                    self.sensitivity = Some(s);
                    j
                }
                None => self.jacobian()?,
            };
            let rhs = nalgebra::DVector::from_iterator(k, self.unknowns.iter().map(|&u| -self.r[u]));
            let Some(delta) = jac.clone().lu().solve(&rhs) else {
                if reused {
                    continue;
                }
                return Err(self.not_converged());
            };
            let r_before = self.r;
            let lambda = match self.line_search(&delta, reused) {
                Ok(lambda) => lambda,
                // Difference the Jacobian afresh in the next iteration.
                Err(_) if reused => continue,
                Err(Some(v)) => return Err(TrimError::OutOfRange(v)),
                Err(None) => return Err(self.not_converged()),
            };
            if !self.orbits.acc.is_tight() {
                self.broyden(&jac, &delta, lambda, &r_before);
            }
        }
        Ok(())
    }

    /// Finite-difference Jacobian of the residuals in the unknowns, kept with ∂M/∂x_u as
    /// the sensitivity.
    fn jacobian(&mut self) -> Result<nalgebra::DMatrix<f64>, TrimError> {
        let (unknowns, step, k) = (self.unknowns, self.step, self.unknowns.len());
        let (base, variant) = (self.orbits.base, self.orbits.variant);
        let mut jac = nalgebra::DMatrix::<f64>::zeros(k, k);
        let mut dmono = Vec::with_capacity(k);
        if let Some(o) = &self.series {
            // Harmonic balance gives no monodromy matrix: the base one for ∂M/∂x_u.
            self.sh.monodromy = harmonic::monodromy(&blade_at(base, variant, &self.x), o)?;
        }
        for (col, &u) in unknowns.iter().enumerate() {
            let mut xp = self.x;
            xp[u] += step;
            let (shp, ldp, _) = self.orbits.solve(&xp, (self.guess, self.series.as_ref()), true)?;
            let rp = residuals(self.mode, base, &xp, &ldp);
            for (row, &v) in unknowns.iter().enumerate() {
                jac[(row, col)] = (rp[v] - self.r[v]) / step;
            }
            dmono.push(std::array::from_fn(|i| (shp.monodromy[i] - self.sh.monodromy[i]) / step));
        }
        self.sensitivity = Some(Sensitivity { jac: jac.clone(), dmono });
        Ok(jac)
    }

    /// Damped Newton: halve the step until the residual falls. A step that leaves the
    /// controls' allowed range is not tried (an orbit far outside it can be expensive
    /// or meaningless); if every damped step leaves it, the trim needs controls the
    /// model does not allow, and the error says which. Ok(λ) of the step taken, else the
    /// first range violation met (None: none).
    fn line_search(&mut self, delta: &nalgebra::DVector<f64>, reused: bool) -> Result<f64, Option<String>> {
        let mut lambda = 1.0;
        let mut violation = None;
        // With a carried Jacobian only the full step is tried.
        for _ in 0..if reused { 1 } else { 8 } {
            let mut xn = self.x;
            for (i, &u) in self.unknowns.iter().enumerate() {
                xn[u] += lambda * delta[i];
            }
            if let Some(v) = out_of_range(&xn) {
                violation.get_or_insert(v);
                lambda *= 0.5;
                continue;
            }
            if let Ok((shn, ldn, fon)) = self.orbits.solve(&xn, (self.guess, self.series.as_ref()), false) {
                let rn = residuals(self.mode, self.orbits.base, &xn, &ldn);
                if norm(&rn) < norm(&self.r) || lambda < 0.01 {
                    self.x = xn;
                    self.sh = shn;
                    self.ld = ldn;
                    self.r = rn;
                    self.guess = self.sh.y0;
                    self.series = fon;
                    return Ok(lambda);
                }
            }
            lambda *= 0.5;
        }
        Err(violation)
    }

    /// Broyden's update J += (Δr − J Δx) Δxᵀ / ΔxᵀΔx for the next iteration.
    fn broyden(&mut self, jac: &nalgebra::DMatrix<f64>, delta: &nalgebra::DVector<f64>, lambda: f64, r_before: &[f64; 4]) {
        let k = self.unknowns.len();
        let dx = nalgebra::DVector::from_iterator(k, delta.iter().map(|d| lambda * d));
        let dr = nalgebra::DVector::from_iterator(k, self.unknowns.iter().map(|&u| self.r[u] - r_before[u]));
        let dd = dx.dot(&dx);
        if dd > 0.0 {
            let j = jac + (&dr - jac * &dx) * dx.transpose() / dd;
            self.carried = self.sensitivity.as_ref().map(|s| Sensitivity { jac: j, dmono: s.dmono.clone() });
        }
    }

    /// The trim at the converged controls.
    fn finish(mut self) -> Result<Trim, TrimError> {
        let (base, variant, acc) = (self.orbits.base, self.orbits.variant, self.orbits.acc);
        // The derivatives the trim ends with: Broyden's last update, or with no iteration at all
        // the neighbour's, which the bound's control term then uses.
        if let Some(c) = self.carried {
            self.sensitivity = Some(c);
        }
        let x = self.x;
        if let Some(v) = out_of_range(&x) {
            return Err(TrimError::OutOfRange(v));
        }
        let fo = match self.series {
            Some(fo) => fo,
            None => FourierOrbit::fit_to(&blade_at(base, variant, &x), &self.sh.y0, acc, self.orbits.deadline)?,
        };
        Ok(Trim {
            mode: self.mode,
            th0: x[0],
            thc: x[1],
            ths: x[2],
            lam: x[3],
            iterations: self.iterations,
            residual: norm(&self.r),
            loads: self.ld,
            shooting: self.sh,
            orbit: fo,
            accuracy: *acc,
            next_tolerance: None,
            orbit_solves: self.orbits.solves,
            orbit_steps: self.orbits.steps,
            sensitivity: self.sensitivity,
        })
    }
}
