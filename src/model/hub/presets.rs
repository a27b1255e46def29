//! Named rotors on a moving hub: Coleman's tuned rotor with light damping and with damping
//! that meets the Deutsch product, Hammond's rotor in SI units with every damper and with one
//! out, a two-bladed rotor on an anisotropic mount, flap-lag blades with hover aerodynamics
//! (docs/ground_resonance.md, "Presets"), and a soft-in-plane hingeless model rotor on a
//! gimballed body that rolls and pitches (docs/air_resonance.md).

use super::dimensional::Dimensional;
use super::params::HubParams;

/// Where a preset's parameters come from.
#[derive(Clone, Debug, PartialEq)]
pub enum PresetRotor {
    Params(HubParams),
    /// A rotor in SI units and the rotor speed (rad/s) it opens at.
    Dimensional(Dimensional, f64),
}

/// A named rotor on a moving hub.
#[derive(Clone, Debug, PartialEq)]
pub struct HubPreset {
    pub name: &'static str,
    pub title: &'static str,
    pub note: &'static str,
    pub rotor: PresetRotor,
}

/// Coleman's four-bladed rotor: e = 0.05, S* = 1.5, m* = 3, no lag spring (ν² = e S* = 0.075),
/// a body of mass 400 on an isotropic support tuned to the regressing lag, 1 − ν.
fn coleman4(c_lag: f64, c_body: f64) -> HubParams {
    let m = 400.0 + 4.0 * 3.0;
    let nu = (0.05f64 * 1.5).sqrt();
    let k = m * (1.0 - nu) * (1.0 - nu);
    HubParams { n: 4, e: 0.05, c_lag: vec![c_lag], mx: 400.0, my: 400.0, kx: k, ky: k, cx: c_body, cy: c_body, ..HubParams::default() }
}

/// A soft-in-plane hingeless model rotor on a gimbal at collective `th0` (rad): three blades,
/// p = 1.12, ν_ζ = 0.65, γ = 6, no lag damper; the body's roll near the regressing lag
/// (1 − ν_ζ = 0.35/rev) and its pitch above it, lightly damped by the gimbal. Representative
/// values of the class the model-rotor experiments used, not any test article's.
fn gimbal(th0: f64, lam: f64) -> HubParams {
    HubParams {
        n: 3,
        flap: true,
        aero: true,
        wz: 0.65,
        p: 1.12,
        gamma: 6.0,
        th0,
        lam,
        c_lag: vec![0.0],
        trans: false,
        roll: true,
        pitch: true,
        h: 0.25,
        ix: 18.0,
        iy: 38.0,
        kphi: 2.18,
        kth: 8.11,
        cphi: 0.2,
        cth: 0.2,
        ..HubParams::default()
    }
}

/// Every preset, in the order the page lists them.
pub fn hub_presets() -> Vec<HubPreset> {
    let hammond = Dimensional::hammond();
    let one_out = Dimensional { lag_damping: vec![4067.5, 4067.5, 4067.5, 0.0], ..hammond.clone() };
    vec![
        HubPreset {
            name: "coleman-4-light",
            title: "Coleman's rotor, tuned, light damping",
            note: "Four blades on an isotropic support whose frequency equals the regressing lag's, 1 − ν: inside Coleman's region, and the dampers (c_lag 0.01, cx 0.5) are far below the Deutsch product: unstable.",
            rotor: PresetRotor::Params(coleman4(0.01, 0.5)),
        },
        HubPreset {
            name: "coleman-4-deutsch",
            title: "Coleman's rotor, tuned, damping meeting Deutsch",
            note: "The same tuned rotor with c_lag 0.2 and cx 40: the damping product exceeds κ² and no detuning is unstable (the exact threshold at tuning is cx = 31.4565 for c_lag 0.2).",
            rotor: PresetRotor::Params(coleman4(0.2, 40.0)),
        },
        HubPreset {
            name: "hammond-4",
            title: "Hammond's rotor (SI), every damper working",
            note: "Hammond (JAHS 1974): four blades on an anisotropic support, in SI units converted at the rotor speed Ω (rad/s; it opens at 20). Identical blades: constant in multiblade coordinates.",
            rotor: PresetRotor::Dimensional(hammond, 20.0),
        },
        HubPreset {
            name: "hammond-4-one-out",
            title: "Hammond's rotor (SI), one lag damper out",
            note: "Hammond's rotor with blade 3's damper inoperative: dissimilar blades on an anisotropic support, periodic in every frame even in hover, so Floquet theory is the only exact route. Stable at Ω = 20 rad/s; sweep Ω to find where it is not.",
            rotor: PresetRotor::Dimensional(one_out, 20.0),
        },
        HubPreset {
            name: "two-blade-aniso",
            title: "Two blades on an anisotropic mount",
            note: "A two-bladed rotor (e = 0.05, c_lag 0.05) whose mount is stiffer in y than in x: with two blades the equations stay periodic in hover in every frame (no multiblade transform makes them constant), so only Floquet theory answers.",
            rotor: PresetRotor::Params(HubParams { n: 2, e: 0.05, c_lag: vec![0.05], mx: 400.0, my: 400.0, kx: 150.0, ky: 214.0746416529025, cx: 2.0, cy: 2.0, ..HubParams::default() }),
        },
        HubPreset {
            name: "flap-lag-aero-3",
            title: "Flap-lag blades with hover aerodynamics, three blades",
            note: "The lab's flap-lag blade (exact variant, hover, θ0 = 0.2, λ = 0.05, γ = 5), soft in-plane (wz 0.7, p 1.15), without dampers, on an anisotropic support (Mx 30, My 20, kx 3.51, ky 2.61).",
            rotor: PresetRotor::Params(HubParams { n: 3, flap: true, aero: true, e: 0.0, wz: 0.7, p: 1.15, c_lag: vec![0.0], mx: 30.0, my: 20.0, kx: 3.51, ky: 2.61, ..HubParams::default() }),
        },
        HubPreset {
            name: "gimbal-hingeless-0",
            title: "Hingeless model rotor on a gimbal, θ0 = 0 (representative values)",
            note: "Air resonance in hover: three soft-in-plane hingeless blades (p 1.12, ν_ζ 0.65, γ 6, no lag damper) on a body that rolls and pitches about a gimbal 0.25 R below the hub (Ix 18, Iy 38, gimbal springs for about 0.33/rev in roll and 0.45/rev in pitch, dampers 0.2), at zero collective and no inflow. The values are representative of the model-rotor experiments' class, not the test article's.",
            rotor: PresetRotor::Params(gimbal(0.0, 0.0)),
        },
        HubPreset {
            name: "gimbal-hingeless-9",
            title: "Hingeless model rotor on a gimbal, θ0 = 9° (representative values)",
            note: "The same gimballed rotor at θ0 = 9° (0.1571 rad) with inflow λ = 0.04: the thrust brings coning and flap-lag coupling into the regressing lag's damping. Representative values, not the test article's.",
            rotor: PresetRotor::Params(gimbal(9f64.to_radians(), 0.04)),
        },
    ]
}

/// The preset named `name`.
pub fn find_hub_preset(name: &str) -> Option<HubPreset> {
    hub_presets().into_iter().find(|p| p.name == name)
}
