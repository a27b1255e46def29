//! The bound and its parts ([`ExponentBound`]), a trim's own error terms ([`TrimErrors`],
//! [`trim_errors`]) and the bound's coefficients reduced to one number per term
//! ([`Sensitivities`], what a map's row carries).

use crate::model::inflow::InflowModel;
use crate::model::orbit::Shooting;
use crate::model::trim::{Sensitivity, Trim};
use crate::model::Blade;
use crate::floquet::spectrum::C64;
use serde::Serialize;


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
    pub(super) fn new(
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

/// min_i |Re η_i| (∞ for none): the m of [`Sensitivities`].
pub fn least_damping(exponents: &[C64]) -> f64 {
    exponents.iter().map(|e| e.re.abs()).fold(f64::INFINITY, f64::min)
}

/// The error terms of a trim solved by harmonic balance (the orbit's own estimate: no
/// shooting residual to carry over the revolution) for a rotor with the given series
/// errors and, for blades coupled by dynamic inflow, the `model` (its thrust error):
/// those a fresh [`bound`](super::bound) or [`coupled_bound`](super::coupled_bound) would compute. None for a shooting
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
pub(super) fn thrust_error(tr: &Trim, model: &InflowModel, target: f64) -> f64 {
    (model.sigma * (tr.loads.ct_sigma - target)).abs()
}

/// The controls' error bound ‖J⁻¹‖∞ · residual and the derivatives it came from (None
/// without derivatives and with a zero residual: error 0); Err when the trim has a
/// residual but no derivatives to carry it, or J is singular: no bound.
pub(super) fn controls(tr: &Trim) -> Result<(f64, Option<&Sensitivity>), ()> {
    match &tr.sensitivity {
        Some(s) if tr.residual > 0.0 => {
            let inv = s.jac.clone().try_inverse().ok_or(())?;
            Ok(((0..inv.nrows()).map(|i| inv.row(i).iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max) * tr.residual, Some(s)))
        }
        None if tr.residual > 0.0 => Err(()),
        _ => Ok((0.0, None)),
    }
}

/// [`orbit_error`](super::uncoupled::orbit_error) without the shooting residual's term: the integration tolerances and
/// the Fourier truncation.
pub(super) fn orbit_error_terms(tr: &Trim, sh: &Shooting) -> f64 {
    let ymax = sh.y0.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let acc = &tr.accuracy;
    10.0 * (acc.rtol * ymax + acc.atol) + tr.orbit.truncation_error
}
