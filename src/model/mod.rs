//! The rotor: parameters, the blade equations and their Jacobian, the trim orbit, the
//! n-blade A(ψ) in full and sparse form, and the presets.

pub mod blade;
pub mod choices;
pub mod dual;
pub mod harmonic;
pub mod hub;
pub mod inflow;
pub mod orbit;
pub mod params;
pub mod presets;
pub mod rotor;
pub mod series;
pub mod trim;

pub use blade::{Blade, Variant};
pub use hub::{HubParams, HubRotor};
pub use params::{ParamDef, ParamError, RotorParams, PARAMS};
pub use rotor::{AEval, ASeries, EvalMode, Rotor};
pub use trim::{Trim, TrimMode};
