//! Named configurations, defined once for the CLI, the wasm API and the page.

use super::blade::Variant;
use super::inflow::{InflowKind, InflowMass, InflowMassflow, InflowSettings};
use super::params::RotorParams;
use super::trim::TrimMode;
use serde::Serialize;

/// A named rotor and flight condition.
#[derive(Clone, Debug, Serialize)]
pub struct Preset {
    pub name: &'static str,
    pub title: &'static str,
    /// What the preset is, and how far it is from the paper (shown wherever it is used).
    pub note: &'static str,
    pub blades: usize,
    pub variant: Variant,
    pub trim: TrimMode,
    pub params: RotorParams,
    /// inflow, inflow_mass, inflow_massflow (none for the paper's uncoupled rotors).
    #[serde(flatten)]
    pub inflow: InflowSettings,
}

fn nearest() -> RotorParams {
    RotorParams { mu: 0.4, th0: 0.2, lam: 0.05, wz: 1.4, ..RotorParams::default() }
}

/// docs/model.md §7: a four-parameter fit of (θ0, λ, μ, ωζ) to the four numbers of the
/// paper's Bulirsch-Stoer row of Table 2.
fn fitted() -> RotorParams {
    RotorParams { th0: 0.21728, lam: 0.04989, mu: 0.37703, wz: 1.38457, ..RotorParams::default() }
}

const FITTED_NOTE: &str = "Fitted case, not the paper's own: θ0, λ, μ and ωζ were fitted to the four numbers of Table 2's Bulirsch-Stoer row (−0.003531 ± 0.389068i, −0.308186 ± 0.107021i), which this reproduces to 3e-6. The paper prints neither its equations nor its parameters; Peters' small terms and trim are unknown.";

/// Every preset, in display order.
pub fn all() -> Vec<Preset> {
    let mut v = vec![
        Preset {
            name: "paper-nearest",
            title: "Nearest round case to the paper's Table 2",
            note: "Untrimmed, μ = 0.4, θ0 = 0.2, λ = 0.05, ωζ = 1.4, γ = 5, p = 1.15, exact equations. The nearest round parameter set to Table 2 (docs/model.md §7); its exponents differ from the paper's in the third digit of the lag frequency.",
            blades: 1,
            variant: Variant::Exact,
            trim: TrimMode::Fixed,
            params: nearest(),
            inflow: InflowSettings::default(),
        },
        Preset {
            name: "paper-fitted",
            title: "Fit to the paper's Table 2 (four-parameter fit)",
            note: FITTED_NOTE,
            blades: 1,
            variant: Variant::Exact,
            trim: TrimMode::Fixed,
            params: fitted(),
            inflow: InflowSettings::default(),
        },
        Preset {
            name: "hover",
            title: "Hover, fixed controls",
            note: "μ = 0, θ0 = 0.2, λ = 0.05: A is constant, so the FTM is expm(2πA).",
            blades: 1,
            variant: Variant::Exact,
            trim: TrimMode::Fixed,
            params: RotorParams { mu: 0.0, ..nearest() },
            inflow: InflowSettings::default(),
        },
        Preset {
            name: "propulsive-trim",
            title: "Moment and propulsive trim at μ = 0.2",
            note: "C_T/σ = 0.1, β1c = β1s = 0, momentum inflow with shaft tilt (σ = 0.05, f = 0.01).",
            blades: 1,
            variant: Variant::Exact,
            trim: TrimMode::MomentPropulsive,
            params: RotorParams { mu: 0.2, ..nearest() },
            inflow: InflowSettings::default(),
        },
        Preset {
            name: "classic-flap",
            title: "Classic flap equation (Peters-Hohenemser)",
            note: "Lag frozen, no trim: β″ + (γ/8)(1 + 4/3 μ sin ψ)β′ + [p² + (γ/8)(4/3 μ cos ψ + μ² sin 2ψ)]β = 0.",
            blades: 1,
            variant: Variant::ClassicFlap,
            trim: TrimMode::Fixed,
            params: nearest(),
            inflow: InflowSettings::default(),
        },
    ];
    for n in [1usize, 3, 4, 5] {
        v.push(Preset {
            name: match n {
                1 => "paper-1-blade",
                3 => "paper-3-blade",
                4 => "paper-4-blade",
                _ => "paper-5-blade",
            },
            title: match n {
                1 => "The paper's single-blade rotor (N = 4), fitted parameters",
                3 => "The paper's three-blade rotor (N = 12), fitted parameters",
                4 => "The paper's four-blade rotor (N = 16), fitted parameters",
                _ => "The paper's five-blade rotor (N = 20), fitted parameters",
            },
            note: FITTED_NOTE,
            blades: n,
            variant: Variant::Exact,
            trim: TrimMode::Fixed,
            params: fitted(),
            inflow: InflowSettings::default(),
        });
    }
    v.extend(coupled());
    v
}

/// The rotors of the reference cases of docs/inflow.md (tests/data/inflow_cases.json):
/// moment and propulsive trim (C_T/σ = 0.1, σ = 0.05, f = 0.01), γ = 5, p = 1.15,
/// ωζ = 1.4, exact equations, blades coupled by dynamic inflow.
fn coupled() -> Vec<Preset> {
    let dynamic = InflowSettings { inflow: InflowKind::Dynamic, ..InflowSettings::default() };
    let haquang =
        InflowSettings { inflow: InflowKind::Dynamic, inflow_mass: InflowMass::PittPeters, inflow_massflow: InflowMassflow::HaQuang };
    let case = |name, title, blades, mu, inflow| Preset {
        name,
        title,
        note: "Blades coupled by 3-state Pitt-Peters dynamic inflow about the uniform-inflow trim (docs/inflow.md); the exponents are those of the reference case of the same rotor in tests/data/inflow_cases.json.",
        blades,
        variant: Variant::Exact,
        trim: TrimMode::MomentPropulsive,
        params: RotorParams { mu, ..nearest() },
        inflow,
    };
    vec![
        case("inflow-3-blade-hover", "Three blades coupled by dynamic inflow, hover (N = 15)", 3, 0.0, dynamic),
        case("inflow-4-blade-hover", "Four blades coupled by dynamic inflow, hover (N = 19)", 4, 0.0, dynamic),
        case("inflow-3-blade-mu0.2", "Three blades coupled by dynamic inflow, μ = 0.2 (N = 15)", 3, 0.2, dynamic),
        Preset {
            note: "Blades coupled by 3-state Pitt-Peters dynamic inflow about the uniform-inflow trim (docs/inflow.md), with the default m0 = 8/(3π) and mass flow V. Its trim, M, K and uncoupled blade are those of the four-blade reference case at μ = 0.3 in tests/data/inflow_cases.json (σ is held, so they do not depend on n).",
            ..case("inflow-3-blade-mu0.3", "Three blades coupled by dynamic inflow, μ = 0.3 (N = 15)", 3, 0.3, dynamic)
        },
        case("inflow-4-blade-mu0.3", "Four blades coupled by dynamic inflow, μ = 0.3 (N = 19)", 4, 0.3, dynamic),
        case(
            "inflow-3-blade-mu0.3-haquang",
            "Three blades, dynamic inflow with Peters-HaQuang mass flow and m0 = 128/(75π), μ = 0.3 (N = 15)",
            3,
            0.3,
            haquang,
        ),
    ]
}

/// Look a preset up by name.
pub fn find(name: &str) -> Option<Preset> {
    all().into_iter().find(|p| p.name.eq_ignore_ascii_case(name))
}

/// The list of names, for error messages.
pub fn names() -> String {
    all().iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}
