//! Benchmarks of the rotor on a moving hub (docs/ground_resonance.md): each method calibrated
//! to r figures on Hammond's rotor with one damper out at 26 rad/s (N = 12, the full
//! revolution), on four flap-lag blades with hover aerodynamics (N = 20) and on four such
//! blades on a body that rolls and pitches (N = 20, docs/air_resonance.md), timed; and the
//! points of the Coleman diagram (one Ω sweep of Hammond's one-damper-out rotor).

use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};

use crate::analysis::study::run::{time_ftm, time_repeated, Setting};
use crate::analysis::study::{calibrate, reference};
use crate::api::hub::{margins_with_modes, HubConfig, HubRequest};
use crate::api::ApiError;
use crate::base::named::Named;
use crate::floquet::Scheme;
use crate::integrators::{LinearOde, Method};
use crate::model::hub::HubRotor;

/// The rotors: (label, preset, rotor speed, parameters changed, schemes).
fn rotors() -> [(&'static str, &'static str, Option<f64>, Map<String, Value>, &'static [Scheme]); 3] {
    let four = json!({ "n": 4 }).as_object().cloned().unwrap_or_default();
    [
        ("hammond-4-one-out at 26 rad/s", "hammond-4-one-out", Some(26.0), Map::new(), &[Scheme::SinglePass]),
        ("flap-lag-aero-3 with 4 blades", "flap-lag-aero-3", None, four.clone(), &[Scheme::SinglePass, Scheme::Cyclic]),
        ("gimbal-hingeless-9 with 4 blades", "gimbal-hingeless-9", None, four, &[Scheme::SinglePass, Scheme::Cyclic]),
    ]
}

/// One calibrated case.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HubCase {
    pub rotor: String,
    pub preset: String,
    pub omega: Option<f64>,
    pub params: Map<String, Value>,
    pub method: String,
    pub scheme: String,
    pub setting: Setting,
    pub figures: u32,
}

impl HubCase {
    fn request(&self) -> HubRequest {
        HubRequest { preset: Some(self.preset.clone()), omega: self.omega, params: self.params.clone(), ..HubRequest::default() }
    }
}

/// Every method of `methods` calibrated to `figures` on each rotor and scheme; failures named.
pub fn hub_plan(methods: &[Method], figures: u32) -> Result<(Vec<HubCase>, Vec<String>), ApiError> {
    let (mut cases, mut failures) = (Vec::new(), Vec::new());
    for (label, preset, omega, params, schemes) in rotors() {
        let req = HubRequest { preset: Some(preset.into()), omega, params: params.clone(), ..HubRequest::default() };
        let mut rotor = HubRotor::new(&HubConfig::from_request(&req)?.hub)?;
        let r = reference(&mut rotor)?;
        for &s in schemes {
            for &m in methods {
                match calibrate(&mut rotor, m, s, &r, figures) {
                    Ok(c) if !c.at_bound => cases.push(HubCase { rotor: label.into(), preset: preset.into(), omega, params: params.clone(), method: m.name().into(), scheme: s.name().into(), setting: c.setting, figures: c.figures }),
                    Ok(_) => failures.push(format!("{label} {} {}: calibrated at the search's bound", m.name(), s.name())),
                    Err(e) => failures.push(format!("{label} {} {}: {e}", m.name(), s.name())),
                }
            }
        }
    }
    Ok((cases, failures))
}

/// A timed case: N, its counts and the median FTM time.
#[derive(Clone, Debug, Serialize)]
pub struct HubTime {
    pub case: HubCase,
    pub n: usize,
    /// A(ψ) formed (once per stage time) and the method's right-hand sides, each one A·X.
    pub a_evaluations: u64,
    pub rhs_evaluations: u64,
    pub steps: u64,
    pub seconds: f64,
}

/// Time one case's FTM.
pub fn time_hub_case(case: &HubCase) -> Result<HubTime, ApiError> {
    let mut rotor = HubRotor::new(&HubConfig::from_request(&case.request())?.hub)?;
    let (m, s) = (method_of(&case.method)?, scheme_of(&case.scheme)?);
    let run = crate::analysis::study::run::run(&mut rotor, m, s, case.setting)?;
    let t = time_ftm(&mut rotor, m, s, case.setting)?;
    Ok(HubTime { case: case.clone(), n: rotor.dim(), a_evaluations: run.stats.a_evaluations, rhs_evaluations: run.stats.rhs_evaluations, steps: run.stats.steps, seconds: t.median_seconds })
}

fn method_of(name: &str) -> Result<Method, ApiError> {
    Method::from_name(name).ok_or_else(|| ApiError::Choice { field: "method", value: name.into(), allowed: Method::names() })
}

fn scheme_of(name: &str) -> Result<Scheme, ApiError> {
    Scheme::from_name(name).ok_or_else(|| ApiError::Choice { field: "scheme", value: name.into(), allowed: Scheme::names() })
}

/// The Coleman diagram's points: `points` rotor speeds of Hammond's one-damper-out rotor
/// from 10 to 40 rad/s at `case`'s method and setting, each with its error estimate and its
/// named modes (as the page's diagram has them).
#[derive(Clone, Debug, Serialize)]
pub struct ColemanTime {
    pub points: usize,
    pub method: String,
    pub setting: Setting,
    pub unstable: usize,
    pub seconds: f64,
}

/// Time the Coleman diagram's points (one call, as one worker computes them).
pub fn time_coleman(case: &HubCase, points: usize) -> Result<ColemanTime, ApiError> {
    let (tol, steps) = match case.setting {
        Setting::Tol(t) => (Some(t), None),
        Setting::Steps(k) => (None, Some(k)),
    };
    let req = HubRequest { preset: Some("hammond-4-one-out".into()), method: Some(case.method.clone()), tol, steps, ..HubRequest::default() };
    let omegas: Vec<f64> = (0..points).map(|i| 10.0 + 30.0 * i as f64 / (points.max(2) - 1) as f64).collect();
    let names = ["omega".to_string()];
    let out = margins_with_modes(&req, &names, &omegas)?;
    let unstable = out.iter().filter(|p| p.as_ref().is_ok_and(|m| m.margin > m.error.unwrap_or(0.0))).count();
    let t = time_repeated(|| margins_with_modes(&req, &names, &omegas).map(|_| ()))?;
    Ok(ColemanTime { points, method: case.method.clone(), setting: case.setting, unstable, seconds: t.median_seconds })
}
