//! The rotor parameters: one definition of each (name, unit, meaning, default, range),
//! used by the CLI, the wasm API, the URL codec and the form.
//!
//! Values and meanings follow docs/model.md §1. Ranges are those
//! over which the model is meaningful (no reversed flow, small inflow angles) and the
//! integrations stay well posed.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One parameter's definition.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ParamDef {
    /// Short name (CLI flag `--name`, URL key, JSON key).
    pub name: &'static str,
    /// Descriptive name (also accepted by the CLI with dashes, e.g. `--advance-ratio`).
    pub long: &'static str,
    pub symbol: &'static str,
    pub unit: &'static str,
    pub meaning: &'static str,
    pub default: f64,
    pub min: f64,
    pub max: f64,
}

macro_rules! params {
    ($( $field:ident, $name:literal, $long:literal, $sym:literal, $unit:literal, $def:expr, $min:expr, $max:expr, $meaning:literal; )*) => {
        /// Every rotor parameter, non-dimensional as in docs/model.md §1.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct RotorParams { $( #[serde(rename = $name)] pub $field: f64, )* }

        /// The table of definitions, in display order.
        pub const PARAMS: &[ParamDef] = &[ $( ParamDef { name: $name, long: $long, symbol: $sym, unit: $unit,
            meaning: $meaning, default: $def, min: $min, max: $max }, )* ];

        impl Default for RotorParams {
            fn default() -> Self { RotorParams { $( $field: $def, )* } }
        }

        impl RotorParams {
            /// Read a parameter by short name.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name { $( $name => Some(self.$field), )* _ => None }
            }
            /// Set a parameter by short name, without range checking (see [`RotorParams::validate`]).
            pub fn set_unchecked(&mut self, name: &str, v: f64) -> bool {
                match name { $( $name => { self.$field = v; true } )* _ => false }
            }
        }
    };
}

params! {
    p, "p", "flap-frequency", "p", "/rev", 1.15, 1.0, 5.0,
        "rotating flap frequency ωβ/Ω (p² = 1 + Kβ/(I_b Ω²))";
    wz, "wz", "lag-frequency", "ωζ", "/rev", 1.4, 0.05, 5.0,
        "rotating lag frequency ωζ/Ω (0.6-0.7 soft, 1.4 stiff in-plane)";
    gamma, "gamma", "lock-number", "γ", "-", 5.0, 0.0, 20.0,
        "Lock number ρacR⁴/I_b: aerodynamic over inertial forces";
    a, "a", "lift-slope", "a", "1/rad", std::f64::consts::TAU, 0.1, 10.0,
        "lift-curve slope of the blade section";
    cd0, "cd0", "profile-drag", "C_d0", "-", 0.01, 0.0, 0.1,
        "profile drag coefficient";
    sigma, "sigma", "solidity", "σ", "-", 0.05, 0.005, 0.3,
        "solidity, blade area over disc area (momentum inflow of the trim, and the coupling strength of dynamic inflow)";
    mu, "mu", "advance-ratio", "μ", "-", 0.4, 0.0, 1.0,
        "advance ratio: forward speed in the disc plane over tip speed";
    lam, "lam", "inflow-ratio", "λ", "-", 0.05, -0.3, 0.5,
        "uniform inflow ratio, positive down through the disc (fixed and thrust trims)";
    th0, "th0", "collective", "θ0", "rad", 0.2, -0.5, 0.8,
        "collective pitch (given for fixed trim, the start value otherwise)";
    thc, "thc", "cyclic-cos", "θc", "rad", 0.0, -0.5, 0.5,
        "cosine cyclic pitch";
    ths, "ths", "cyclic-sin", "θs", "rad", 0.0, -0.5, 0.5,
        "sine cyclic pitch";
    thtw, "thtw", "twist", "θ_tw", "rad", 0.0, -0.5, 0.5,
        "linear twist, θ = … + θ_tw·x";
    kb, "kb", "pitch-flap", "θβ", "rad/rad", 0.0, -2.0, 2.0,
        "pitch-flap coupling ratio (δ3 effect)";
    kz, "kz", "pitch-lag", "θζ", "rad/rad", 0.0, -2.0, 2.0,
        "pitch-lag coupling ratio";
    bref, "bref", "coupling-reference", "β_ref", "rad", 0.0, -0.5, 0.5,
        "reference flap angle of the pitch-flap coupling";
    rc, "R", "elastic-coupling", "R", "-", 0.0, 0.0, 1.0,
        "Ormiston-Hodges elastic coupling (0: all flexibility inboard of the pitch bearing)";
    cs, "cs", "lag-damping", "c_s", "-", 0.0, 0.0, 2.0,
        "structural lag damping, coefficient of ζ′ (= 2 η_s ωζ)";
    kd, "kd", "drag-normal-force", "κ", "-", 1.0, 0.0, 1.0,
        "1 keeps the −D·φ (profile drag) part of the normal force, 0 drops it";
    ct_sigma, "CT_sigma", "thrust-target", "C_T/σ", "-", 0.1, 0.01, 0.2,
        "thrust coefficient over solidity, the target of thrust and moment trims";
    f_area, "f_area", "drag-area", "f/πR²", "-", 0.01, 0.0, 0.1,
        "flat-plate drag area over disc area (propulsive trim)";
}

/// A value outside its allowed range, or an unknown name.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    #[error("{name} = {value} is out of range: allowed {min} ≤ {name} ≤ {max}")]
    OutOfRange { name: String, value: f64, min: f64, max: f64 },
    /// A value below the bound of a parameter that has no upper one.
    #[error("{name} = {value} is out of range: allowed {name} ≥ {min}")]
    Below { name: String, value: f64, min: f64 },
    #[error("{name} must be a finite number, got {value}")]
    NotFinite { name: String, value: f64 },
    #[error("unknown parameter '{name}'; known: {known}")]
    Unknown { name: String, known: String },
    #[error("{0}")]
    Inconsistent(String),
}

/// Look up a definition by short or long name (dashes or underscores).
pub fn find(name: &str) -> Option<&'static ParamDef> {
    let norm = name.replace('_', "-");
    PARAMS.iter().find(|d| d.name == name || d.long == norm)
}

/// Comma-separated short names, for messages.
pub fn known_names() -> String {
    PARAMS.iter().map(|d| d.name).collect::<Vec<_>>().join(", ")
}

/// Check one value against its definition.
pub fn check(def: &ParamDef, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError::NotFinite { name: def.name.into(), value });
    }
    if value < def.min || value > def.max {
        return Err(ParamError::OutOfRange { name: def.name.into(), value, min: def.min, max: def.max });
    }
    Ok(())
}

impl RotorParams {
    /// Set a parameter by short or long name, checking its range.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let def = find(name).ok_or_else(|| ParamError::Unknown { name: name.into(), known: known_names() })?;
        check(def, value)?;
        self.set_unchecked(def.name, value);
        Ok(())
    }

    /// Check every parameter, and the combinations the model needs.
    pub fn validate(&self) -> Result<(), ParamError> {
        for d in PARAMS {
            check(d, self.get(d.name).expect("every definition has a field"))?;
        }
        if self.rc > 0.0 && self.p <= 1.0 + 1e-6 {
            return Err(ParamError::Inconsistent(format!(
                "R = {} needs a flap spring: p must exceed 1 (got p = {}); set R = 0 for an articulated blade",
                self.rc, self.p
            )));
        }
        Ok(())
    }

    /// All values by short name.
    pub fn to_map(&self) -> BTreeMap<String, f64> {
        PARAMS.iter().map(|d| (d.name.to_string(), self.get(d.name).unwrap())).collect()
    }
}
