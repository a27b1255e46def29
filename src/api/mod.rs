//! One request → one report: the front door that the CLI and the wasm facade share.
//!
//! [`FtmRequest`] is what a user sends (every field optional; a preset fills the rest),
//! [`FtmConfig`] the validated configuration, [`run_ftm`] does trim → A(ψ) → FTM →
//! stability, and [`FtmReport`] is the JSON the CLI prints with `--json` and the page
//! receives.
//!
//! The rooms: [`config`] (request, configuration and limits), [`error`], [`build`] (the
//! trimmed rotor and its bound), [`report`] (one configuration end to end), [`margin`] (a
//! map point), [`exponents`] (an FTM's sorted spectrum), [`estimate`] (the exponents' error estimate), [`plausibility`] (where a case leaves the
//! model's range of validity), [`catalogue`].

pub mod build;
pub mod catalogue;
pub mod config;
pub mod error;
pub mod estimate;
pub mod exponents;
pub mod hub;
pub mod margin;
pub mod plausibility;
pub mod report;

pub use error::ApiError;
pub use config::{ConfigSummary, BLADES_MAX, BLADES_MIN, BUDGET_SECONDS_MAX, BUDGET_SECONDS_MIN, DEFAULT_BUDGET_SECONDS, DEFAULT_MAX_EVALUATIONS, DEFAULT_MAX_STEPS, DEFAULT_METHOD, DEFAULT_PRESET, DEFAULT_STEPS, DEFAULT_TOL, FIGURES_MAX, FIGURES_MIN, FtmConfig, FtmRequest, MAX_EVALUATIONS_LIMIT, MAX_STEPS_LIMIT, STEPS_MAX, STEPS_MIN, TOL_MAX, TOL_MIN, check_tol};
pub use build::{build_rotor, build_rotor_bounded, build_rotor_from, build_rotor_until, trim_bound, Bounded};
pub use exponents::{ftm_spectrum, passage_spectrum, spectrum};
pub use report::{FtmReport, RunStats, TrimReport, run_exponents_from, run_ftm, run_ftm_from, run_request};
pub use estimate::ErrorEstimate;
pub use margin::{run_margin_from, MarginPoint};
pub use catalogue::{Catalogue, Defaults, catalogue};
pub(crate) use report::run_ftm_rotor;
pub(crate) use config::budget_hint;
