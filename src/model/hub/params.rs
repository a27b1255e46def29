//! The parameters of the rotor on a moving hub (docs/ground_resonance.md §2): nondimensional
//! as the rigid blade's (moments over I_bΩ², forces over I_bΩ²/R), their ranges and the
//! checks that name the field, and whether the blades are identical.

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
    /// The body's degrees of freedom (docs/air_resonance.md §2): translation x, y (the
    /// ground-resonance hub, on by default), roll φ and pitch θ about the centre of gravity
    /// (off by default, so that a ground-resonance input means what it always did).
    pub trans: bool,
    pub roll: bool,
    pub pitch: bool,
    /// Hub height above the body's centre of gravity (or gimbal pivot), over R.
    pub h: f64,
    /// Body roll and pitch inertia about the centre of gravity over I_b, the blades excluded.
    #[serde(rename = "Ix")]
    pub ix: f64,
    #[serde(rename = "Iy")]
    pub iy: f64,
    /// Roll and pitch springs K/(I_bΩ²) and dampers C/(I_bΩ) on the body's angles.
    pub kphi: f64,
    pub kth: f64,
    pub cphi: f64,
    pub cth: f64,
    /// Three-state dynamic inflow in hover (needs `aero`, n ≥ 3), solidity and the apparent
    /// mass of the uniform component.
    pub inflow: bool,
    pub sigma: f64,
    pub m0: f64,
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
            trans: true,
            roll: false,
            pitch: false,
            h: 0.0,
            ix: 20.0,
            iy: 20.0,
            kphi: 0.0,
            kth: 0.0,
            cphi: 0.0,
            cth: 0.0,
            inflow: false,
            sigma: 0.05,
            m0: 8.0 / (3.0 * std::f64::consts::PI),
        }
    }
}

/// Blade counts the model takes.
pub const BLADES: (usize, usize) = (2, 8);

/// Check `value` against [min, max] (max infinite: only the lower bound); the error names
/// the field as the rigid blade's parameters do.
pub(crate) fn check(name: &str, value: f64, min: f64, max: f64) -> Result<(), ParamError> {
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
    fn ranges(&self) -> [(&'static str, f64, f64, f64); 19] {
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
            ("h", self.h, -0.5, 0.5),
            ("Ix", self.ix, 1.0, 1e7),
            ("Iy", self.iy, 1.0, 1e7),
            ("kphi", self.kphi, 0.0, inf),
            ("kth", self.kth, 0.0, inf),
            ("cphi", self.cphi, 0.0, inf),
            ("cth", self.cth, 0.0, inf),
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

    /// The body's degrees of freedom in state order: x, y (with `trans`), φ, θ.
    pub fn body_dofs(&self) -> usize {
        2 * self.trans as usize + self.roll as usize + self.pitch as usize
    }

    /// The states after the blades': the body's coordinates, their rates, the inflow's three.
    pub fn fixed_states(&self) -> usize {
        2 * self.body_dofs() + 3 * self.inflow as usize
    }

    /// Order of the first-order system: the blades' states, then the body's and the inflow's.
    pub fn dim(&self) -> usize {
        self.n * self.block() + self.fixed_states()
    }

    /// The ground-resonance rotor (docs/ground_resonance.md): the hub translates and nothing
    /// else moves; the other configurations are the air-resonance model's.
    pub fn plane(&self) -> bool {
        self.trans && !self.roll && !self.pitch && !self.inflow
    }

    /// Equal mass, stiffness and damping in x and y: the support looks the same from every
    /// direction, which makes the rotating-hub axes a constant-coefficient frame.
    pub fn isotropic(&self) -> bool {
        self.plane() && self.mx == self.my && self.kx == self.ky && self.cx == self.cy
    }

    /// Check every parameter and the combinations the model needs; the error names the
    /// field and what it may be.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value, min, max) in self.ranges() {
            check(name, value, min, max)?;
        }
        // S_b² ≤ m_b I_b for any mass distribution (Cauchy–Schwarz): beyond it the kinetic
        // energy is not positive and the mass matrix can be singular.
        if self.s_star * self.s_star > self.m_star {
            return Err(ParamError::Inconsistent(format!(
                "s_star = {} and m_star = {} do not fit one blade: s_star² ≤ m_star for any mass distribution (S_b² ≤ m_b I_b)",
                self.s_star, self.m_star
            )));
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
        if self.inflow {
            self.validate_inflow()?;
        }
        Ok(())
    }

    /// Dynamic inflow's needs: loads to drive it and three blades or more for its cyclic
    /// components (docs/air_resonance.md §3).
    fn validate_inflow(&self) -> Result<(), ParamError> {
        if !self.aero {
            return Err(ParamError::Inconsistent("inflow = true needs aero = true: the inflow is driven by the blades' loads".into()));
        }
        if self.n < 3 {
            return Err(ParamError::Inconsistent(format!(
                "inflow = true needs n ≥ 3 (got n = {}): two blades cannot carry the inflow's cyclic components",
                self.n
            )));
        }
        if !(self.lam > 0.0) {
            return Err(ParamError::Inconsistent(format!(
                "inflow = true needs lam > 0 (got lam = {}): the inflow's stiffness is the mass flow λ + C_T/(2λ)",
                self.lam
            )));
        }
        check("sigma", self.sigma, 0.005, 0.3)?;
        check("m0", self.m0, 0.01, 10.0)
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
