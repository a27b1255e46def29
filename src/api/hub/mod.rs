//! The rotor on a moving hub (docs/ground_resonance.md) as the API runs it: the request and
//! its validation ([`request`]) and one configuration end to end ([`report`]).

pub mod report;
pub mod request;

pub use report::{run_hub, ColemanCheck, ConstantCheck, HubReport};
pub use request::{params_of, HubConfig, HubRequest};
