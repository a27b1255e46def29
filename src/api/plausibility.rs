//! Where a case leaves the model's range of validity: the blade's aerodynamics are linear
//! in the angle of attack (attached flow, no stall) and its loads are expanded in small
//! pitch, flap and lag angles (docs/model.md §9). A case beyond a limit is still
//! computed; the report says which limit it passes, by how much, and why the limit is there.

use serde::Serialize;

use crate::model::orbit::FourierOrbit;

/// Blade loading beyond which the linear lift of the model is not to be trusted. Blade
/// element theory with uniform inflow gives a mean lift coefficient of 6 C_T/σ (0.9 here);
/// measured rotor stall boundaries lie near C_T/σ = 0.12 to 0.15 (McHugh 1978, reproduced in
/// Leishman, Principles of Helicopter Aerodynamics, 2nd ed., 2006).
pub const CT_SIGMA_LIMIT: f64 = 0.15;

/// Largest pitch, flap or lag angle (rad, 20°) of the small-angle expansions: there sin θ
/// departs from θ by 2 % and tan θ by 4 %.
pub const ANGLE_LIMIT: f64 = 0.35;

/// Azimuths at which the trimmed orbit is sampled for its largest flap and lag angles.
const SAMPLES: usize = 72;

/// One limit of the model that the case passes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plausibility {
    /// `ct_sigma`, `pitch`, `flap` or `lag`.
    pub quantity: &'static str,
    /// The case's value (C_T/σ, or the largest angle in rad).
    pub value: f64,
    pub limit: f64,
    /// One sentence for the user: what passes which limit, and what that means.
    pub message: String,
}

/// The trimmed case as the checks read it.
pub struct TrimmedCase<'a> {
    pub ct_sigma: f64,
    pub th0: f64,
    pub thc: f64,
    pub ths: f64,
    /// Linear twist θ_tw (rad over the radius).
    pub thtw: f64,
    pub orbit: &'a FourierOrbit,
}

/// The largest |β| and |ζ| of the orbit over a revolution.
fn orbit_angles(orbit: &FourierOrbit) -> (f64, f64) {
    (0..SAMPLES).fold((0.0_f64, 0.0_f64), |(b, z), k| {
        let y = orbit.eval(2.0 * std::f64::consts::PI * k as f64 / SAMPLES as f64);
        (b.max(y[0].abs()), z.max(y[1].abs()))
    })
}

fn degrees(rad: f64) -> f64 {
    rad.to_degrees()
}

/// The limits `case` passes, in the order C_T/σ, pitch, flap, lag; empty when none.
pub fn check(case: &TrimmedCase) -> Vec<Plausibility> {
    let mut out = Vec::new();
    if case.ct_sigma > CT_SIGMA_LIMIT {
        out.push(Plausibility {
            quantity: "ct_sigma",
            value: case.ct_sigma,
            limit: CT_SIGMA_LIMIT,
            message: format!(
                "Blade loading C_T/σ = {:.3} is beyond {CT_SIGMA_LIMIT}, where real rotors stall (measured stall boundaries lie near 0.12 to 0.15, McHugh 1978; mean lift coefficient 6 C_T/σ = {:.2}): the model's lift stays linear, so its damping is that of a blade that cannot stall.",
                case.ct_sigma,
                6.0 * case.ct_sigma
            ),
        });
    }
    // The pitch over the blade (root and tip with the twist) and the revolution (cyclic).
    let pitch = case.th0.abs().max((case.th0 + case.thtw).abs()) + case.thc.hypot(case.ths);
    let (flap, lag) = orbit_angles(case.orbit);
    for (quantity, what, value) in [("pitch", "blade pitch", pitch), ("flap", "flap angle of the trim", flap), ("lag", "lag angle of the trim", lag)] {
        if value > ANGLE_LIMIT {
            out.push(Plausibility {
                quantity,
                value,
                limit: ANGLE_LIMIT,
                message: format!(
                    "The largest {what} is {value:.3} rad ({:.0}°), beyond the small angles of the model ({ANGLE_LIMIT} rad, {:.0}°).",
                    degrees(value),
                    degrees(ANGLE_LIMIT)
                ),
            });
        }
    }
    out
}
