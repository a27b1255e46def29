//! The rotor on a moving hub (docs/ground_resonance.md) as the API runs it: the request and
//! its validation ([`request`]), the modes named from their eigenvectors ([`modes`]), one
//! configuration end to end ([`report`]), a point's spectrum by its route ([`route`]) and the
//! points of a sweep or a map ([`margins`]).

pub mod margins;
pub mod modes;
pub mod report;
pub mod request;
pub mod route;

pub use margins::{margins, margins_with_modes, HubMargin, PointMode};
pub use modes::{hub_modes, point_modes, HubMode, ModeMotion};
pub use report::{hub_exponents, run_hub, ColemanCheck, ConstantCheck, Exponents, HubModeReport, HubReport};
pub use request::{params_of, HubConfig, HubRequest, PointRoute};
pub use route::{point_spectrum, PointSpectrum};
