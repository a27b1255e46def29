//! # Floquet Lab
//!
//! Floquet transition matrices (FTMs) and stability of rotors whose rigid blades flap and
//! lead-lag, after Gaonkar, Simha Prasad & Sastry, "On computing Floquet transition
//! matrices of rotorcraft", 5th European Rotorcraft Forum, 1979.
//!
//! The rooms, each importing only those before it (docs/architecture.md, checked by
//! tests/architecture.rs): [`base`] (clock, named values) → [`integrators`] → [`model`]
//! (parameters, blade, orbit, trim, A(ψ); the rotor on a moving hub) → [`floquet`] (FTM
//! schemes, spectrum, multiblade names, verdict) → [`bound`] (the trim's bound on the
//! exponent error, and what figures need of it) → [`api`] (requests, reports) → [`analysis`] (time response, study) → the bench
//! (feature `bench`) → the wasm facade and the CLI.
//!
//! ```
//! use floquet_lab::api::{FtmConfig, run_ftm};
//! let mut cfg = FtmConfig::preset("hover").unwrap();
//! cfg.tol = Some(1e-9);
//! let report = run_ftm(&cfg).unwrap();
//! assert_eq!(report.exponents.len(), 4);
//! // every exponent of a damped rotor has a negative real part
//! assert!(report.exponents.iter().all(|e| e.re < 0.0));
//! ```

pub mod analysis;
pub mod api;
pub mod base;
#[cfg(feature = "bench")]
pub mod bench;
pub mod bound;
pub mod floquet;
pub mod integrators;
pub mod model;
#[cfg(target_arch = "wasm32")]
pub mod wasm_api;
