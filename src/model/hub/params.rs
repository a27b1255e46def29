//! The parameters of the rotor on a moving hub (docs/ground_resonance.md §2): nondimensional
//! as the rigid blade's (moments over I_bΩ², forces over I_bΩ²/R), their ranges and the
//! checks that name the field, and the conversion of a dimensional (SI) rotor at a rotor
//! speed Ω, so that a sweep in Ω changes every parameter that depends on it.

use crate::model::params::{self as rotor_params, ParamError};
use serde::{Deserialize, Serialize};

/// Every parameter of the rotor on a moving hub.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HubParams {
    /// Blades, 2–8 (one blade would leave the hub a net rotating force).
    pub n: usize,
    /// Flap degree of freedom on (lag is always on).
    pub flap: bool,
    /// Quasi-steady hover aerodynamics of the rigid blade (needs `flap`, e = 0).
    pub aero: bool,
    /// Hinge offset over R.
    pub e: f64,
    /// S* = S_b R / I_b, first moment over inertia (about the hinge).
    pub s_star: f64,
    /// m* = m_b R² / I_b (the blade's mass as the hub sees it).
    pub m_star: f64,
    /// Structural lag stiffness as a frequency: K_ζ/(I_bΩ²) = wz².
    pub wz: f64,
    /// Structural flap stiffness: K_β/(I_bΩ²) = p² − 1.
    pub p: f64,
    /// Lag damper C_ζ/(I_bΩ): one value for every blade, or one per blade.
    pub c_lag: Vec<f64>,
    /// Body mass in x over I_b/R², the blades excluded.
    #[serde(rename = "Mx")]
    pub mx: f64,
    /// Body mass in y over I_b/R², the blades excluded.
    #[serde(rename = "My")]
    pub my: f64,
    /// Support stiffness K R²/(I_bΩ²) in x and y.
    pub kx: f64,
    pub ky: f64,
    /// Support damping C R²/(I_bΩ) in x and y.
    pub cx: f64,
    pub cy: f64,
    /// Lock number, collective, inflow ratio, profile drag, lift slope and the
    /// profile-drag normal force switch of the rigid blade (only with `aero`).
    pub gamma: f64,
    pub th0: f64,
    pub lam: f64,
    pub cd0: f64,
    pub a: f64,
    pub kd: f64,
}

impl Default for HubParams {
    fn default() -> Self {
        HubParams {
            n: 4,
            flap: false,
            aero: false,
            e: 0.0,
            s_star: 1.5,
            m_star: 3.0,
            wz: 0.0,
            p: 1.0,
            c_lag: vec![0.0],
            mx: 10.0,
            my: 10.0,
            kx: 1.0,
            ky: 1.0,
            cx: 0.0,
            cy: 0.0,
            gamma: 5.0,
            th0: 0.2,
            lam: 0.05,
            cd0: 0.01,
            a: std::f64::consts::TAU,
            kd: 1.0,
        }
    }
}

/// Blade counts the model takes.
pub const BLADES: (usize, usize) = (2, 8);

/// Check `value` against [min, max] (max infinite: only the lower bound); the error names
/// the field as the rigid blade's parameters do.
fn check(name: &str, value: f64, min: f64, max: f64) -> Result<(), ParamError> {
    let name = name.to_string();
    if !value.is_finite() {
        return Err(ParamError::NotFinite { name, value });
    }
    if value < min || value > max {
        return Err(if max.is_infinite() {
            ParamError::Below { name, value, min }
        } else {
            ParamError::OutOfRange { name, value, min, max }
        });
    }
    Ok(())
}

impl HubParams {
    /// The structural parameters with their ranges (docs/ground_resonance.md §2).
    fn ranges(&self) -> [(&'static str, f64, f64, f64); 12] {
        let inf = f64::INFINITY;
        [
            ("e", self.e, 0.0, 0.15),
            ("s_star", self.s_star, 1.0, 2.0),
            ("m_star", self.m_star, 2.0, 4.0),
            ("wz", self.wz, 0.0, 1.5),
            ("p", self.p, 1.0, 1.3),
            ("Mx", self.mx, 1.0, 1e4),
            ("My", self.my, 1.0, 1e4),
            ("kx", self.kx, 0.0, inf),
            ("ky", self.ky, 0.0, inf),
            ("cx", self.cx, 0.0, inf),
            ("cy", self.cy, 0.0, inf),
            ("n", self.n as f64, BLADES.0 as f64, BLADES.1 as f64),
        ]
    }

    /// The aerodynamic parameters, checked against the rigid blade's table (model::params).
    fn aero_values(&self) -> [(&'static str, f64); 6] {
        [("gamma", self.gamma), ("th0", self.th0), ("lam", self.lam), ("cd0", self.cd0), ("a", self.a), ("kd", self.kd)]
    }

    /// Blade k's lag damper (one value serves every blade).
    pub fn lag_damper(&self, k: usize) -> f64 {
        if self.c_lag.len() == 1 {
            self.c_lag[0]
        } else {
            self.c_lag[k]
        }
    }

    /// Per-blade state count: [β, ζ, β′, ζ′] with flap, [ζ, ζ′] without.
    pub fn block(&self) -> usize {
        if self.flap {
            4
        } else {
            2
        }
    }

    /// Order of the first-order system: the blades' states and the hub's [x, y, x′, y′].
    pub fn dim(&self) -> usize {
        self.n * self.block() + 4
    }

    /// Equal mass, stiffness and damping in x and y: the support looks the same from every
    /// direction, which makes the rotating-hub axes a constant-coefficient frame.
    pub fn isotropic(&self) -> bool {
        self.mx == self.my && self.kx == self.ky && self.cx == self.cy
    }

    /// Check every parameter and the combinations the model needs; the error names the
    /// field and what it may be.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value, min, max) in self.ranges() {
            check(name, value, min, max)?;
        }
        if self.c_lag.len() != 1 && self.c_lag.len() != self.n {
            return Err(ParamError::Inconsistent(format!(
                "c_lag has {} values: give one (every blade) or n = {} (one per blade)",
                self.c_lag.len(),
                self.n
            )));
        }
        for (k, &c) in self.c_lag.iter().enumerate() {
            let name = if self.c_lag.len() == 1 { "c_lag".to_string() } else { format!("c_lag[{k}]") };
            check(&name, c, 0.0, 1.0)?;
        }
        if self.aero {
            self.validate_aero()?;
        }
        Ok(())
    }

    /// The aerodynamic option's own needs (docs/ground_resonance.md §8.7).
    fn validate_aero(&self) -> Result<(), ParamError> {
        if !self.flap {
            return Err(ParamError::Inconsistent(
                "aero = true needs flap = true: the rigid blade's hover loads act through flap and lag".into(),
            ));
        }
        if self.e != 0.0 {
            return Err(ParamError::Inconsistent(format!(
                "aero = true needs e = 0 (got e = {}): the blade's load integrals start at a hinge at the centre",
                self.e
            )));
        }
        if self.wz <= 0.0 {
            return Err(ParamError::Inconsistent(
                "aero = true needs wz > 0: with e = 0 only the lag spring holds the blade against its drag, \
                 otherwise there is no hover equilibrium"
                    .into(),
            ));
        }
        for (name, value) in self.aero_values() {
            let def = rotor_params::find(name).expect("the rigid blade defines every aerodynamic parameter");
            check(name, value, def.min, def.max)?;
        }
        Ok(())
    }
}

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

/// The first blade whose parameters differ from blade 0's: the blade-passage (cyclic)
/// scheme needs identical blades, and this says which one is not.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeMismatch {
    /// The blade, k = 0 … n − 1 (blade k sits at ψ + 2πk/n).
    pub blade: usize,
    pub field: &'static str,
    pub value: f64,
    /// Blade 0's value.
    pub reference: f64,
}

impl std::fmt::Display for BladeMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the cyclic scheme needs identical blades: blade {}'s {} {} differs from blade 0's {} (blades k = 0…n−1, blade k at ψ + 2πk/n)",
            self.blade, self.field, self.value, self.reference
        )
    }
}

impl HubParams {
    /// `None` when every blade is like blade 0 (only the lag dampers may differ), otherwise
    /// the first that is not.
    pub fn blade_mismatch(&self) -> Option<BladeMismatch> {
        let reference = self.lag_damper(0);
        (1..self.n).map(|k| (k, self.lag_damper(k))).find(|&(_, v)| v != reference).map(|(blade, value)| BladeMismatch {
            blade,
            field: "c_lag",
            value,
            reference,
        })
    }

    /// Identical blades: A(ψ + 2π/n) is A(ψ) with the blades renumbered.
    pub fn identical_blades(&self) -> bool {
        self.blade_mismatch().is_none()
    }
}
