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
use super::orbit::{self, OrbitError};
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

impl crate::named::Named for TrimMode {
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

/// Trim residual target (C_T/σ, β1c, β1s in rad, λ).
const TRIM_TOL: f64 = 1e-11;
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
}

impl Trim {
    /// The parameter set with the trimmed controls in place.
    pub fn params(&self, base: &RotorParams) -> RotorParams {
        RotorParams { th0: self.th0, thc: self.thc, ths: self.ths, lam: self.lam, ..base.clone() }
    }
}

/// Orbit and loads for the given controls, starting Newton shooting at `guess`.
fn evaluate(
    base: &RotorParams,
    variant: Variant,
    x: &[f64; 4],
    guess: [f64; 4],
    deadline: Option<f64>,
) -> Result<(orbit::Shooting, Loads), OrbitError> {
    let p = RotorParams { th0: x[0], thc: x[1], ths: x[2], lam: x[3], ..base.clone() };
    let blade = Blade::new(p, variant);
    orbit::shoot_with_loads(&blade, guess, deadline)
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
/// solution (warm start in sweeps). Only the start changes, not the convergence tests.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrimStart {
    pub y0: [f64; 4],
    pub controls: [f64; 4],
}

impl TrimStart {
    /// The start of a trim result.
    pub fn of(t: &Trim) -> TrimStart {
        TrimStart { y0: t.shooting.y0, controls: [t.th0, t.thc, t.ths, t.lam] }
    }
    /// Linear extrapolation 2·self − older (the next point of an evenly spaced sweep).
    pub fn extrapolate(&self, older: &TrimStart) -> TrimStart {
        let ex = |a: [f64; 4], b: [f64; 4]| std::array::from_fn(|i| 2.0 * a[i] - b[i]);
        TrimStart { y0: ex(self.y0, older.y0), controls: ex(self.controls, older.controls) }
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
    trim_from(base, variant, mode, max_iter, deadline, None)
}

/// [`trim_with_limit`] starting from `start` (shooting from its y*(0); the unknown controls
/// from its controls) instead of from rest and the given controls.
pub fn trim_from(
    base: &RotorParams,
    variant: Variant,
    mode: TrimMode,
    max_iter: usize,
    deadline: Option<f64>,
    start: Option<TrimStart>,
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
            shooting: orbit::Shooting { y0: [0.0; 4], monodromy: [0.0; 16], iterations: 0, residual: 0.0 },
            orbit: orbit::FourierOrbit::zero(),
        });
    }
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
    if let Some(s) = start {
        guess = s.y0;
        for &u in unknowns {
            x[u] = s.controls[u];
        }
        // A start outside the controls' range is no start.
        if out_of_range(&x).is_some() {
            x = [base.th0, base.thc, base.ths, lam_start];
        }
    }
    let (mut sh, mut ld) = evaluate(base, variant, &x, guess, deadline)?;
    guess = sh.y0;
    let mut r = residuals(mode, base, &x, &ld);
    let norm = |r: &[f64; 4]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut iterations = 0;
    while norm(&r) > TRIM_TOL {
        if iterations == max_iter {
            return Err(TrimError::NotConverged { residual: norm(&r), iterations, limit: max_iter });
        }
        iterations += 1;
        let k = unknowns.len();
        // Finite-difference Jacobian of the residuals in the unknowns.
        let mut jac = nalgebra::DMatrix::<f64>::zeros(k, k);
        for (col, &u) in unknowns.iter().enumerate() {
            let step = 1e-6;
            let mut xp = x;
            xp[u] += step;
            let (_, ldp) = evaluate(base, variant, &xp, guess, deadline)?;
            let rp = residuals(mode, base, &xp, &ldp);
            for (row, &v) in unknowns.iter().enumerate() {
                jac[(row, col)] = (rp[v] - r[v]) / step;
            }
        }
        let rhs = nalgebra::DVector::from_iterator(k, unknowns.iter().map(|&u| -r[u]));
        let delta = jac.lu().solve(&rhs).ok_or_else(|| TrimError::NotConverged {
            residual: norm(&r),
            iterations,
            limit: max_iter,
        })?;
        // Damped Newton: halve the step until the residual falls. A step that leaves the
        // controls' allowed range is not tried (an orbit far outside it can be expensive
        // or meaningless); if every damped step leaves it, the trim needs controls the
        // model does not allow, and the error says which.
        let mut lambda = 1.0;
        let mut accepted = false;
        let mut violation = None;
        for _ in 0..8 {
            let mut xn = x;
            for (i, &u) in unknowns.iter().enumerate() {
                xn[u] += lambda * delta[i];
            }
            if let Some(v) = out_of_range(&xn) {
                violation.get_or_insert(v);
                lambda *= 0.5;
                continue;
            }
            if let Ok((shn, ldn)) = evaluate(base, variant, &xn, guess, deadline) {
                let rn = residuals(mode, base, &xn, &ldn);
                if norm(&rn) < norm(&r) || lambda < 0.01 {
                    x = xn;
                    sh = shn;
                    ld = ldn;
                    r = rn;
                    guess = sh.y0;
                    accepted = true;
                    break;
                }
            }
            lambda *= 0.5;
        }
        if !accepted {
            if let Some(v) = violation {
                return Err(TrimError::OutOfRange(v));
            }
            return Err(TrimError::NotConverged { residual: norm(&r), iterations, limit: max_iter });
        }
    }
    if let Some(v) = out_of_range(&x) {
        return Err(TrimError::OutOfRange(v));
    }
    let blade = Blade::new(RotorParams { th0: x[0], thc: x[1], ths: x[2], lam: x[3], ..base.clone() }, variant);
    let fo = orbit::FourierOrbit::fit(&blade, &sh.y0, deadline)?;
    Ok(Trim {
        mode,
        th0: x[0],
        thc: x[1],
        ths: x[2],
        lam: x[3],
        iterations,
        residual: norm(&r),
        loads: ld,
        shooting: sh,
        orbit: fo,
    })
}
