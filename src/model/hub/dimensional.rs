//! A rotor on a moving hub in SI units (the Hammond table of docs/ground_resonance.md §9) and
//! its conversion to the nondimensional parameters at a rotor speed Ω, so that a sweep in Ω
//! changes every parameter that depends on it.

use super::params::{check, HubParams};
use crate::model::params::ParamError;
use serde::{Deserialize, Serialize};

/// Rotor speeds an SI rotor is converted at, rad/s.
pub const OMEGA: (f64, f64) = (0.1, 1e4);

/// A rotor on a moving hub in SI units (the Hammond table of docs/ground_resonance.md §9),
/// converted at a rotor speed by [`HubParams::from_dimensional`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dimensional {
    pub n: usize,
    /// R, m: the length unit; it cancels from every exponent (it scales the hub coordinate).
    pub radius: f64,
    /// m_b, kg.
    pub blade_mass: f64,
    /// S_b about the lag hinge, kg·m.
    pub first_moment: f64,
    /// I_b about the lag hinge, kg·m².
    pub inertia: f64,
    /// Hinge offset, m.
    pub hinge_offset: f64,
    /// K_ζ, N·m/rad.
    pub lag_stiffness: f64,
    /// K_β, N·m/rad (used with `flap`).
    pub flap_stiffness: f64,
    /// C_ζ, N·m·s/rad: one value or one per blade (0: damper inoperative).
    pub lag_damping: Vec<f64>,
    /// M_x, M_y, kg, the blades excluded.
    pub body_mass: [f64; 2],
    /// K_x, K_y, N/m.
    pub support_stiffness: [f64; 2],
    /// C_x, C_y, N·s/m.
    pub support_damping: [f64; 2],
    pub flap: bool,
}

impl Dimensional {
    /// Hammond's rotor (JAHS 19(4), 1974) as a public multibody model transcribes it, all
    /// four dampers working, R = 5.5 m (docs/ground_resonance.md §9).
    pub fn hammond() -> Dimensional {
        Dimensional {
            n: 4,
            radius: 5.5,
            blade_mass: 94.9,
            first_moment: 289.1,
            inertia: 1084.7,
            hinge_offset: 0.3048,
            lag_stiffness: 0.0,
            flap_stiffness: 0.0,
            lag_damping: vec![4067.5],
            body_mass: [8026.6, 3283.6],
            support_stiffness: [1_240_481.8, 1_240_481.8],
            support_damping: [51_078.7, 25_539.3],
            flap: false,
        }
    }
}

impl HubParams {
    /// The nondimensional parameters of `d` at rotor speed `omega` (rad/s): stiffnesses scale
    /// as 1/Ω², dampers as 1/Ω, masses, lengths and moments not at all; the aerodynamic
    /// parameters keep their defaults and `aero` is off.
    pub fn from_dimensional(d: &Dimensional, omega: f64) -> Result<HubParams, ParamError> {
        let p = Self::convert(d, omega)?;
        p.validate()?;
        Ok(p)
    }

    /// [`HubParams::from_dimensional`] without checking the converted parameters' ranges
    /// (the SI values themselves are checked): for a request that changes some of them
    /// before they are checked. The ranges assume R is the rotor's radius.
    pub fn convert(d: &Dimensional, omega: f64) -> Result<HubParams, ParamError> {
        let inf = f64::INFINITY;
        // Positive, said as such (the smallest positive double is no range to read).
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParamError::Inconsistent(format!("{name} = {v} is out of range: allowed {name} > 0")))
            }
        };
        if !(omega.is_finite() && (OMEGA.0..=OMEGA.1).contains(&omega)) {
            return Err(ParamError::OutOfRange { name: "omega".into(), value: omega, min: OMEGA.0, max: OMEGA.1 });
        }
        for (name, v) in [("radius", d.radius), ("blade_mass", d.blade_mass), ("first_moment", d.first_moment), ("inertia", d.inertia)] {
            positive(name, v)?;
        }
        for (name, v) in [("hinge_offset", d.hinge_offset), ("lag_stiffness", d.lag_stiffness), ("flap_stiffness", d.flap_stiffness)] {
            check(name, v, 0.0, inf)?;
        }
        let (r, ib) = (d.radius, d.inertia);
        let stiff = |k: f64| k * r * r / (ib * omega * omega);
        let damp = |c: f64| c * r * r / (ib * omega);
        Ok(HubParams {
            n: d.n,
            flap: d.flap,
            e: d.hinge_offset / r,
            s_star: d.first_moment * r / ib,
            m_star: d.blade_mass * r * r / ib,
            wz: (d.lag_stiffness / (ib * omega * omega)).sqrt(),
            p: (1.0 + d.flap_stiffness / (ib * omega * omega)).sqrt(),
            c_lag: d.lag_damping.iter().map(|c| c / (ib * omega)).collect(),
            mx: d.body_mass[0] * r * r / ib,
            my: d.body_mass[1] * r * r / ib,
            kx: stiff(d.support_stiffness[0]),
            ky: stiff(d.support_stiffness[1]),
            cx: damp(d.support_damping[0]),
            cy: damp(d.support_damping[1]),
            ..HubParams::default()
        })
    }
}

