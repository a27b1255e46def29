//! The bound and its parts ([`ExponentBound`]) and the trim's error terms its
//! coefficients multiply.

use crate::model::inflow::InflowModel;
use crate::model::orbit::Shooting;
use crate::model::trim::{Sensitivity, Trim};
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
