//! The rotor on a moving hub (docs/ground_resonance.md) as the API runs it: the request and
//! its validation ([`request`]), one configuration end to end ([`report`]) and the points of
//! a sweep or a map ([`margins`]).

pub mod margins;
pub mod report;
pub mod request;

pub use margins::{margins, HubMargin};
pub use report::{run_hub, ColemanCheck, ConstantCheck, HubReport};
pub use request::{params_of, HubConfig, HubRequest};
