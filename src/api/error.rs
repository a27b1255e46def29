//! What can go wrong with a request ([`ApiError`]): every message names the field, the value
//! and what is allowed; an integration that reached a work bound says which and how to raise it.

use crate::integrators::IntegrationError;
use crate::model::params::ParamError;
use crate::model::trim::TrimError;
use crate::floquet::spectrum::StabilityError;

/// Anything wrong with a request, naming the field, the value and what is allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ApiError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("{field} = '{value}' is not allowed; choose one of: {allowed}")]
    Choice { field: &'static str, value: String, allowed: String },
    #[error("{field} = {value} is out of range: allowed {min} ≤ {field} ≤ {max}")]
    Range { field: &'static str, value: String, min: String, max: String },
    #[error("{0}")]
    Conflict(String),
    #[error("{0}")]
    Budget(String),
    #[error(transparent)]
    Trim(#[from] TrimError),
    #[error("integration failed: {0}")]
    Integration(#[from] IntegrationError),
    #[error(transparent)]
    Stability(#[from] StabilityError),
}
