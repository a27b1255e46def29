//! Beyond the paper: the paper's comparison on rotors on a moving hub
//! (docs/ground_resonance.md), where every blade row of A(ψ) is dense (the blades are coupled
//! through the hub) and, with one damper out, the equations are periodic over the full
//! revolution only. Every method is calibrated to r figures (study::calibrate) on Hammond's
//! rotor with every damper (the four schemes) and with one out (single pass and N-pass: the
//! blade-passage schemes do not apply), and on three flap-lag blades with hover aerodynamics
//! on an anisotropic support (four schemes), against the DOP853 reference of each rotor.

use super::accuracy::{reference, Reference};
use super::calibrate::calibrate;
use super::run::Setting;
use crate::api::hub::{HubConfig, HubRequest};
use crate::api::ApiError;
use crate::base::named::Named;
use crate::floquet::Scheme;
use crate::integrators::{LinearOde, Method, Stats};
use crate::model::hub::HubRotor;
use serde::Serialize;

/// The rotors of the study: (preset, rotor speed for an SI one).
pub const CASES: [(&str, Option<f64>); 3] = [("hammond-4", Some(26.0)), ("hammond-4-one-out", Some(26.0)), ("flap-lag-aero-3", None)];
/// The schemes tried, in the order of the table (the blade-passage ones only for identical blades).
pub const SCHEMES: [Scheme; 4] = [Scheme::NPass, Scheme::SinglePass, Scheme::Cyclic, Scheme::CyclicNPass];

/// One method in one scheme, calibrated.
#[derive(Clone, Debug, Serialize)]
pub struct HubCell {
    pub scheme: &'static str,
    pub setting: Setting,
    pub figures: u32,
    pub at_bound: bool,
    pub max_damping_rel_error: f64,
    #[serde(flatten)]
    pub stats: Stats,
    /// Median FTM time at the calibrated setting, seconds.
    pub seconds: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct HubRow {
    pub method: &'static str,
    pub cells: Vec<HubCell>,
    /// The schemes that did not calibrate, with why.
    pub errors: Vec<String>,
}

/// One rotor of the study.
#[derive(Clone, Debug, Serialize)]
pub struct HubCase {
    pub preset: &'static str,
    pub omega: Option<f64>,
    pub blades: usize,
    /// States, and the nonzeros of A(ψ) at ψ = 0.
    pub n: usize,
    pub nonzeros: usize,
    pub identical_blades: bool,
    pub reference: Reference,
    pub rows: Vec<HubRow>,
}

#[derive(Clone, Debug, Serialize)]
pub struct HubStudy {
    pub target_figures: u32,
    pub cases: Vec<HubCase>,
    pub findings: Vec<String>,
}

/// Nonzeros of A(0).
fn nonzeros(rotor: &mut HubRotor) -> usize {
    let n = rotor.dim();
    let mut a = vec![0.0; n * n];
    rotor.eval_a(0.0);
    rotor.dense_a(&mut a);
    a.iter().filter(|v| **v != 0.0).count()
}

/// One case: every method in every scheme the rotor allows.
fn case(preset: &'static str, omega: Option<f64>, methods: &[Method], target: u32) -> Result<HubCase, ApiError> {
    let cfg = HubConfig::from_request(&HubRequest { preset: Some(preset.into()), omega, ..HubRequest::default() })?;
    let mut rotor = HubRotor::new(&cfg.hub)?;
    let reference = reference(&mut rotor)?;
    let identical = cfg.hub.identical_blades();
    let schemes: Vec<Scheme> = SCHEMES.into_iter().filter(|s| identical || !s.is_cyclic()).collect();
    let rows = methods
        .iter()
        .map(|&m| {
            let (mut cells, mut errors) = (Vec::new(), Vec::new());
            for &s in &schemes {
                match calibrate(&mut rotor, m, s, &reference, target) {
                    Ok(c) => cells.push(HubCell {
                        scheme: s.name(),
                        setting: c.setting,
                        figures: c.figures,
                        at_bound: c.at_bound,
                        max_damping_rel_error: c.accuracy.max_damping_rel_error,
                        stats: c.run.stats.clone(),
                        seconds: c.timing.median_seconds,
                    }),
                    Err(e) => errors.push(format!("{}: {e}", s.name())),
                }
            }
            HubRow { method: m.name(), cells, errors }
        })
        .collect();
    Ok(HubCase { preset, omega, blades: cfg.hub.n, n: rotor.dim(), nonzeros: nonzeros(&mut rotor), identical_blades: identical, reference, rows })
}

/// The study for `methods` at `target` figures.
pub fn hub_study(methods: &[Method], target: u32) -> Result<HubStudy, ApiError> {
    let cases = CASES.iter().map(|&(p, w)| case(p, w, methods, target)).collect::<Result<Vec<_>, _>>()?;
    let findings = findings(&cases);
    Ok(HubStudy { target_figures: target, cases, findings })
}

/// Per case and scheme, the method with the fewest A(ψ) evaluations and the fastest, in words.
fn findings(cases: &[HubCase]) -> Vec<String> {
    let mut out = Vec::new();
    for c in cases {
        let schemes: Vec<&str> = SCHEMES.iter().map(|s| s.name()).filter(|s| c.rows.iter().any(|r| r.cells.iter().any(|x| x.scheme == *s))).collect();
        for s in schemes {
            let cells: Vec<(&str, &HubCell)> = c.rows.iter().filter_map(|r| r.cells.iter().find(|x| x.scheme == s && !x.at_bound).map(|x| (r.method, x))).collect();
            let fewest = cells.iter().min_by_key(|(_, x)| x.stats.a_evaluations);
            let fastest = cells.iter().min_by(|a, b| a.1.seconds.total_cmp(&b.1.seconds));
            if let (Some((fm, f)), Some((tm, t))) = (fewest, fastest) {
                out.push(format!(
                    "{} (N = {}, A(ψ) {} of {} entries nonzero), {s}: fewest A(ψ) evaluations {fm} ({}), fastest {tm} ({:.1} µs)",
                    c.preset,
                    c.n,
                    c.nonzeros,
                    c.n * c.n,
                    f.stats.a_evaluations,
                    1e6 * t.seconds
                ));
            }
        }
    }
    out
}
