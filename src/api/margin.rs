//! A map point: the least damped mode of a configuration, its error estimate and the start
//! of the next point.

use crate::floquet;
use crate::floquet::estimate::margin_error;
use crate::floquet::spectrum::{self, C64};
use crate::model::trim::TrimStart;
use crate::model::Rotor;

use super::config::FtmConfig;
use super::error::ApiError;
use super::exponents::ftm_spectrum;
use super::report::lean_ftm;

/// What a map point needs: the damping and degree of freedom of the least damped mode (as
/// [`run_ftm_from`](super::run_ftm_from)'s modes give them, [`spectrum::least_damped`]), its
/// error estimate, the target its trim was solved to and the start of the next point (with
/// `trim_figures`, its first target aimed at half the need, as a sweep's), without the
/// other modes, the checks or the trim's bound (unless `trim_figures` needs it).
pub fn run_margin_from(cfg: &FtmConfig, warm: Option<TrimStart>) -> Result<MarginPoint, ApiError> {
    let mut lean = lean_ftm(cfg, warm)?;
    let (exponents, multipliers, _) = ftm_spectrum(&lean.ftm)?;
    let margin = least_damped_of(&lean.ftm, &lean.rotor, &multipliers)?;
    let error = lean.errors(cfg, &exponents).map(|e| margin_error(&exponents, &e));
    Ok(MarginPoint { margin, error, tolerance: lean.tr.accuracy.shoot_tol, next: TrimStart::of(&lean.tr) })
}

/// The damping and degree of freedom of the FTM's least damped mode.
fn least_damped_of(ftm: &floquet::Ftm, rotor: &Rotor, multipliers: &[C64]) -> Result<(f64, &'static str), ApiError> {
    spectrum::least_damped(&ftm.phi, ftm.n, multipliers, rotor.bs, rotor.blade_states()).ok_or_else(|| ApiError::Conflict("the FTM has no mode".into()))
}

/// A map point: the damping and degree of freedom of its least damped mode, its error
/// estimate, the target its trim was solved to and the start of the next point.
#[derive(Clone, Debug, PartialEq)]
pub struct MarginPoint {
    pub margin: (f64, &'static str),
    /// The margin's error estimate ([`crate::floquet::estimate`]; null without one).
    pub error: Option<f64>,
    pub tolerance: f64,
    pub next: TrimStart,
}
