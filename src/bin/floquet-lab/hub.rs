//! `floquet-lab ftm --params FILE.json`: the rotor on a moving hub (docs/ground_resonance.md),
//! its parameters from a JSON file (a case's `params` in tests/data/ground_resonance_cases.json
//! runs as it is), `--dimensional FILE.json --omega W` for a rotor in SI units, or
//! `--preset` with the name of one of its presets (`floquet-lab presets` lists them).

use floquet_lab::api::hub::{run_hub, HubConfig, HubReport, HubRequest};
use floquet_lab::api::FtmRequest;

use crate::{bad, Failure};

/// Where the hub's parameters come from.
pub struct HubInput {
    /// A preset of the rotor on a moving hub (`--preset` with one of their names).
    pub preset: Option<String>,
    pub params: Option<String>,
    pub dimensional: Option<String>,
    pub omega: Option<f64>,
    /// `--route`: how a sweep's points are computed (ftm or constant).
    pub route: Option<String>,
}

impl HubInput {
    /// No hub input at all.
    pub const NONE: HubInput = HubInput { preset: None, params: None, dimensional: None, omega: None, route: None };

    /// Whether a rotor on a moving hub was given (`--route` alone gives none).
    pub fn asked(&self) -> bool {
        self.preset.is_some() || self.params.is_some() || self.dimensional.is_some() || self.omega.is_some()
    }

    /// `--route` without a rotor on a moving hub: refused by name.
    pub fn route_without_hub(&self) -> Result<(), Failure> {
        match (&self.route, self.asked()) {
            (Some(r), false) => Err(bad(format!("--route {r} is read only for the rotor on a moving hub: give --params FILE, --dimensional FILE --omega W or a hub preset"))),
            _ => Ok(()),
        }
    }
}

/// Read a JSON file as a value, naming the flag and the file in the error.
fn read_json<T: serde::de::DeserializeOwned>(flag: &str, path: &str) -> Result<T, Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("--{flag} {path}: {e}")))?;
    serde_json::from_str(&text).map_err(|e| bad(format!("--{flag} {path}: {e}")))
}

/// The hub request of the command line: the solver options of `req` (its rotor's are
/// refused: they belong to the rigid rotor on a fixed shaft).
pub fn request(input: &HubInput, req: &FtmRequest, trim_figures: Option<u32>) -> Result<HubRequest, Failure> {
    let rotor_fields = [
        ("preset", req.preset.is_some()),
        ("blades", req.blades.is_some()),
        ("variant", req.variant.is_some()),
        ("trim", req.trim.is_some()),
        ("eval", req.eval.is_some()),
        ("inflow", req.inflow.is_some() || req.inflow_mass.is_some() || req.inflow_massflow.is_some()),
        ("trim-figures", trim_figures.is_some()),
    ];
    if let Some((name, _)) = rotor_fields.iter().find(|(_, set)| *set) {
        return Err(bad(format!("--{name} is an option of the rotor on a fixed shaft, not read with --params or --dimensional (the hub's parameters are in the file: n, e, c_lag, Mx, …)")));
    }
    if let Some(name) = req.params.keys().next() {
        return Err(bad(format!("--{name} is a parameter of the rotor on a fixed shaft; with a moving hub set it in the --params file (docs/ground_resonance.md lists the names)")));
    }
    let params = match &input.params {
        Some(path) => read_json("params", path)?,
        None => serde_json::Map::new(),
    };
    let dimensional = input.dimensional.as_deref().map(|p| read_json("dimensional", p)).transpose()?;
    Ok(HubRequest {
        preset: input.preset.clone(),
        params,
        dimensional,
        omega: input.omega,
        method: req.method.clone(),
        scheme: req.scheme.clone(),
        tol: req.tol,
        steps: req.steps,
        h_init: req.h_init,
        max_steps: req.max_steps,
        max_evaluations: req.max_evaluations,
        budget_seconds: req.budget_seconds,
        error_estimate: req.error_estimate,
        route: input.route.clone(),
    })
}

/// Run the hub rotor and print its report (a table, or one JSON object).
pub fn main(input: &HubInput, req: &FtmRequest, trim_figures: Option<u32>, json: bool) -> Result<(), Failure> {
    let cfg = HubConfig::from_request(&request(input, req, trim_figures)?)?;
    let report = run_hub(&cfg)?;
    if json {
        println!("{}", serde_json::to_string(&report).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
    } else {
        print_report(&report);
    }
    Ok(())
}

fn print_report(r: &HubReport) {
    let p = &r.params;
    println!("rotor on a moving hub: {} blades, N = {}, e {}, S* {}, m* {}, wz {}, flap {}, aero {}", p.n, r.n, p.e, p.s_star, p.m_star, p.wz, p.flap, p.aero);
    if p.trans {
        println!("hub: Mx {} My {} kx {} ky {} cx {} cy {}; lag dampers c_lag {:?}", p.mx, p.my, p.kx, p.ky, p.cx, p.cy, p.c_lag);
    } else {
        println!("hub: no translation; lag dampers c_lag {:?}", p.c_lag);
    }
    if p.roll || p.pitch {
        let on = |b: bool| if b { "on" } else { "off" };
        println!(
            "body: roll {} (Ix {} kphi {} cphi {}), pitch {} (Iy {} kth {} cth {}), hub height h {}",
            on(p.roll), p.ix, p.kphi, p.cphi, on(p.pitch), p.iy, p.kth, p.cth, p.h
        );
    }
    if p.inflow {
        println!("dynamic inflow: 3 states, sigma {} m0 {}", p.sigma, p.m0);
    }
    if let Some(w) = r.omega {
        println!("converted from SI at Ω = {w} rad/s");
    }
    let setting = r.tol.map_or_else(|| format!("{} steps", r.steps.unwrap_or(0)), |t| format!("tol {t:.2e}"));
    println!("method: {} ({setting}), {}", r.method, r.scheme);
    println!();
    println!("{:>4} {:>14} {:>10} {:>12} {:>26}", "#", "Re η", "± error", "Im η", "multiplier");
    let errors = r.error_estimate.as_ref().map(|e| &e.exponents);
    for (i, (e, m)) in r.exponents.iter().zip(&r.multipliers).enumerate() {
        let err = errors.map_or_else(|| "—".to_string(), |v| format!("{:.1e}", v[i]));
        println!("{:>4} {:>14.9} {:>10} {:>12.8} {:>12.6} {:+.6}i", i + 1, e.re, err, e.im, m.re, m.im);
    }
    if let Some(note) = &r.error_estimate_note {
        println!("error: {note}");
    }
    println!();
    println!("{:>4} {:>14} {:>10} {:>11} {:>11} {:>9}  name (shares of the mode's energy)", "mode", "damping", "± error", "fixed /rev", "blade /rev", "ζ");
    for (i, m) in r.modes.iter().enumerate() {
        let err = m.error.map_or_else(|| "—".to_string(), |e| format!("{e:.1e}"));
        let x = &m.mode;
        println!("{:>4} {:>14.9} {:>10} {:>11.6} {:>11.6} {:>9.5}  {}", i + 1, x.damping, err, x.fixed_frame_frequency, x.rotating_frequency, x.damping_ratio, x.name);
    }
    if let Some(v) = &r.verdict {
        println!();
        println!("verdict: {}", v.sentence);
    }
    println!();
    if let Some(c) = &r.constant {
        println!("second route: the constant matrix ({:?}) has the FTM's exponents modulo i to {:.1e} (its variation over ψ {:.1e})", c.route, c.max_difference, c.variation);
    }
    if let Some(c) = &r.coleman {
        println!("Coleman's quartic: its roots are FTM exponents (or conjugates) modulo i to {:.1e}", c.max_difference);
    }
    if let Some(d) = &r.deutsch {
        println!(
            "Deutsch: ν {:.6}, ω_body {:.6}, 1 − ν {:.6}, detuning {:+.6}, a b / κ² = {:.4} ({}); body damping cx for a b = κ²: {:.6}",
            d.nu,
            d.omega_body,
            d.omega_regressing_lag,
            d.detuning,
            d.deutsch_margin,
            if d.approx_stable { "two-mode estimate: stable" } else { "two-mode estimate: unstable" },
            d.required_cx
        );
    }
    println!("checks: Liouville |det Φ − e^∫trA|/e^∫trA = {:.2e} (a necessary check only)", r.liouville_error);
    println!("cost: {} steps ({} rejected), {} A(ψ) evaluations, {:.3} ms", r.stats.steps, r.stats.rejected, r.stats.a_evaluations, 1e3 * r.seconds);
    println!("note: {}", r.note);
}
