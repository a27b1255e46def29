//! The command-line front end: parse, call the library, print. JSON goes to stdout
//! alone; messages go to stderr. Exit status: 0 success, 1 computation failed (trim,
//! integration), 2 bad input.

use floquet_lab::api::{self, ApiError, FtmConfig, FtmReport, FtmRequest};
use floquet_lab::integrators::Method;
use floquet_lab::base::named::Named;
use floquet_lab::model::hub::presets::{find_hub_preset, hub_presets};
use floquet_lab::model::{choices, params, presets};
use lexopt::prelude::*;
use std::process::ExitCode;

#[cfg(feature = "bench")]
mod bench;
mod hub;
mod hub_study;
mod hub_sweep;
mod response;
mod study;

const USAGE: &str = "\
floquet-lab: Floquet transition matrices and stability of flap-lag rotors

USAGE:
  floquet-lab ftm [OPTIONS]        compute one FTM and its stability
  floquet-lab response [OPTIONS]   the response to a disturbance over k revolutions
                                   (`floquet-lab response --help`)
  floquet-lab methods [--json]     list the integration methods
  floquet-lab presets [--json]     list the presets
  floquet-lab params [--json]      list the model parameters with units, defaults and ranges
  floquet-lab catalogue            every parameter, preset, method and limit as one JSON object
  floquet-lab study CMD [OPTIONS]  the paper's study: tables 2-5, figures, calibration,
                                   work-precision, sweeps (`floquet-lab study help`)
  floquet-lab bench [OPTIONS]      benchmarks as JSON (`floquet-lab bench --help`; ./build.sh bench
                                   runs them natively and in Chromium and writes BENCHMARKS.md)
  floquet-lab help                 this text

FTM OPTIONS:
  --preset P          paper-nearest (default), paper-fitted, hover, propulsive-trim,
                      classic-flap, paper-1-blade, paper-3-blade, paper-4-blade, paper-5-blade,
                      inflow-3-blade-hover, inflow-4-blade-hover, inflow-3-blade-mu0.2,
                      inflow-3-blade-mu0.3, inflow-4-blade-mu0.3, inflow-3-blade-mu0.3-haquang
  --blades n          number of blades, 1 to 32
  --variant V         exact | small | classic-flap
  --trim T            fixed | thrust | moment-propulsive
  --method M          integration method (see `floquet-lab methods`); default dopri5
  --scheme S          single-pass (default) | n-pass | block (single pass over the diagonal
                      blocks only: the blades are uncoupled) | cyclic | cyclic-n-pass
                      (single or N-pass over one blade passage 2π/n only, Φ(2π) = (S⁻¹Φ(2π/n))ⁿ;
                      --steps then counts steps per revolution)
  --eval E            sparse (default) | full
  --inflow I          none (default) | dynamic | quasi-steady: blades coupled by 3-state
                      Pitt-Peters inflow (3 blades or more; docs/inflow.md)
  --inflow-mass M     impermeable-disc (default, m0 = 8/(3π)) | pitt-peters (128/(75π))
  --inflow-massflow F v (default, one V) | ha-quang (diag(V_T, V, V))
  --tol T             tolerance of adaptive methods, 1e-14 to 1; default 1e-8 (it sets the
                      tolerances the method reads: `floquet-lab methods` lists them)
  --steps K           step count of fixed-step methods (default 200), or fixed steps for adaptive ones
  --h-init H          initial step of adaptive methods, 1e-8 to 2π (DHPCG and DRKGS never
                      step above it and halve it at most ten times)
  --max-steps K       most steps per integration (default 1000000)
  --max-evaluations E most right-hand side evaluations per integration (default 50000000)
  --budget-seconds S  wall-clock budget of the job (default 120)
  --trim-figures r    (ftm and study sweep) significant figures the exponents need, 1 to 12:
                      below 8 the orbit and the trim are solved only as tightly as that needs
                      (docs/trim.md); default: as tightly as double precision allows
  --no-error-estimate skip each exponent's error estimate (a companion FTM at a 10× looser
                      tolerance or half the steps, docs/numerics.md §11): faster, and the
                      verdict then goes by the sign of the damping alone
  --<param> v         any model parameter by short or long name, e.g. --mu 0.3, --lock-number 6
  --json              one JSON object on stdout instead of the table

ROTOR ON A MOVING HUB (ground resonance, docs/ground_resonance.md):
  --preset P          coleman-4-light, coleman-4-deutsch, hammond-4, hammond-4-one-out (SI:
                      --omega sets the rotor speed, default 20 rad/s), two-blade-aniso,
                      flap-lag-aero-3; --params FILE then changes some of its parameters
  --params FILE       the hub rotor's parameters as a JSON object (n, flap, aero, e, s_star,
                      m_star, wz, p, c_lag (a number or one per blade), Mx, My, kx, ky, cx,
                      cy, gamma, th0, lam, cd0, a, kd); with --method, --scheme, --tol,
                      --steps and the work bounds above
  --dimensional FILE  instead, the rotor in SI units (radius, blade_mass, first_moment,
                      inertia, hinge_offset, lag_stiffness, flap_stiffness, lag_damping,
                      body_mass, support_stiffness, support_damping, n, flap), with
  --omega W           the rotor speed in rad/s it is converted at
  --route R           (study sweep) how each point is computed: ftm (the default: the FTM in
                      --method and --scheme) or constant (where a frame makes the coefficients
                      constant: the constant matrix's eigenvalues, nothing integrated, no
                      --method, --scheme or --tol read)
";

pub(crate) struct Failure {
    pub(crate) code: u8,
    pub(crate) msg: String,
}

impl From<ApiError> for Failure {
    fn from(e: ApiError) -> Failure {
        let code = match e {
            ApiError::Trim(_) | ApiError::Integration(_) | ApiError::Stability(_) | ApiError::Budget(_) => 1,
            _ => 2,
        };
        Failure { code, msg: e.to_string() }
    }
}

pub(crate) fn bad(msg: impl Into<String>) -> Failure {
    Failure { code: 2, msg: msg.into() }
}

impl From<lexopt::Error> for Failure {
    fn from(e: lexopt::Error) -> Failure {
        bad(format!("{e}; see `floquet-lab help`"))
    }
}

fn main() -> ExitCode {
    // Behave like other Unix tools when the reader of stdout goes away (`… | head`): stop
    // quietly instead of panicking on a broken pipe.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.msg);
            ExitCode::from(f.code)
        }
    }
}

fn run() -> Result<(), Failure> {
    let mut parser = lexopt::Parser::from_env();
    let cmd = match parser.next()? {
        Some(Value(v)) => v.string()?,
        Some(Long("help")) | Some(Short('h')) | None => {
            print!("{USAGE}");
            return Ok(());
        }
        Some(other) => return Err(bad(format!("expected a command before {}; see `floquet-lab help`", other.unexpected()))),
    };
    match cmd.as_str() {
        "ftm" => ftm(&mut parser),
        "response" => response::main(&mut parser),
        "methods" => listing(&mut parser, List::Methods),
        "presets" => listing(&mut parser, List::Presets),
        "params" => listing(&mut parser, List::Params),
        "study" => study::main(&mut parser),
        "catalogue" => {
            println!("{}", serde_json::to_string(&api::catalogue()).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
            Ok(())
        }
        #[cfg(feature = "bench")]
        "bench" => bench::main(&mut parser),
        #[cfg(not(feature = "bench"))]
        "bench" => Err(Failure { code: 2, msg: "this floquet-lab was built without the benchmarks (--no-default-features): build it with the default features, as ./build.sh bench does".into() }),
        "help" => {
            print!("{USAGE}");
            Ok(())
        }
        other => Err(bad(format!("unknown command '{other}'; commands: ftm, response, methods, presets, params, catalogue, study, bench, help"))),
    }
}

pub(crate) fn number<T: std::str::FromStr>(parser: &mut lexopt::Parser, flag: &str) -> Result<T, Failure> {
    let v = parser.value().map_err(|_| bad(format!("--{flag} needs a value")))?.string()?;
    v.trim().parse::<T>().map_err(|_| bad(format!("--{flag}: '{v}' is not a valid number")))
}

pub(crate) fn text(parser: &mut lexopt::Parser, flag: &str) -> Result<String, Failure> {
    Ok(parser.value().map_err(|_| bad(format!("--{flag} needs a value")))?.string()?)
}

/// A command-line token that no longer borrows the parser.
pub(crate) enum Tok {
    Long(String),
    Short(char),
    Value(std::ffi::OsString),
}

pub(crate) fn next_tok(parser: &mut lexopt::Parser) -> Result<Option<Tok>, Failure> {
    Ok(match parser.next()? {
        None => None,
        Some(Long(n)) => Some(Tok::Long(n.to_string())),
        Some(Short(c)) => Some(Tok::Short(c)),
        Some(Value(v)) => Some(Tok::Value(v)),
    })
}

/// Take one of the FTM options into `req`; false if `arg` is not one of them.
pub(crate) fn ftm_option(arg: &Tok, parser: &mut lexopt::Parser, req: &mut FtmRequest) -> Result<bool, Failure> {
    let Tok::Long(name) = arg else { return Ok(false) };
    match name.as_str() {
        "preset" => req.preset = Some(text(parser, "preset")?),
        "blades" => req.blades = Some(number(parser, "blades")?),
        "variant" => req.variant = Some(text(parser, "variant")?),
        "trim" => req.trim = Some(text(parser, "trim")?),
        "method" => req.method = Some(text(parser, "method")?),
        "scheme" => req.scheme = Some(text(parser, "scheme")?),
        "eval" => req.eval = Some(text(parser, "eval")?),
        "tol" => req.tol = Some(number(parser, "tol")?),
        "steps" => req.steps = Some(number(parser, "steps")?),
        "h-init" => req.h_init = Some(number(parser, "h-init")?),
        "max-steps" => req.max_steps = Some(number(parser, "max-steps")?),
        "max-evaluations" => req.max_evaluations = Some(number(parser, "max-evaluations")?),
        "budget-seconds" => req.budget_seconds = Some(number(parser, "budget-seconds")?),
        "no-error-estimate" => req.error_estimate = Some(false),
        other => {
            if let Some(def) = choices::find_choice(other) {
                let v = Some(text(parser, other)?);
                match def.name {
                    "inflow" => req.inflow = v,
                    "inflow_mass" => req.inflow_mass = v,
                    _ => req.inflow_massflow = v,
                }
                return Ok(true);
            }
            let Some(def) = params::find(other) else { return Ok(false) };
            let v: f64 = number(parser, other)?;
            req.params.insert(def.name.to_string(), v);
        }
    }
    Ok(true)
}

pub(crate) fn unknown(arg: Tok) -> Failure {
    match arg {
        Tok::Long(name) => bad(format!("unknown option --{name}; model parameters: {}; see `floquet-lab help`", params::known_names())),
        Tok::Short(c) => bad(format!("unknown option -{c}; see `floquet-lab help`")),
        Tok::Value(v) => bad(format!("unexpected argument '{}'; see `floquet-lab help`", v.to_string_lossy())),
    }
}

fn ftm(parser: &mut lexopt::Parser) -> Result<(), Failure> {
    let mut req = FtmRequest::default();
    let mut json = false;
    let mut trim_figures = None;
    let mut moving = hub::HubInput::NONE;
    while let Some(arg) = next_tok(parser)? {
        if ftm_option(&arg, parser, &mut req)? {
            continue;
        }
        match arg {
            Tok::Long(n) if n == "json" => json = true,
            Tok::Long(n) if n == "params" => moving.params = Some(text(parser, "params")?),
            Tok::Long(n) if n == "dimensional" => moving.dimensional = Some(text(parser, "dimensional")?),
            Tok::Long(n) if n == "omega" => moving.omega = Some(number(parser, "omega")?),
            Tok::Long(n) if n == "route" => moving.route = Some(text(parser, "route")?),
            Tok::Long(n) if n == "trim-figures" => trim_figures = Some(number(parser, "trim-figures")?),
            Tok::Long(n) if n == "help" => {
                print!("{USAGE}");
                return Ok(());
            }
            Tok::Short('h') => {
                print!("{USAGE}");
                return Ok(());
            }
            other => return Err(unknown(other)),
        }
    }
    if req.preset.as_deref().is_some_and(|p| find_hub_preset(p).is_some()) {
        moving.preset = req.preset.take();
    }
    moving.route_without_hub()?;
    if moving.asked() {
        return hub::main(&moving, &req, trim_figures, json);
    }
    let cfg = FtmConfig { trim_figures, ..FtmConfig::from_request(&req)? };
    let report = api::run_ftm(&cfg)?;
    if json {
        println!("{}", serde_json::to_string(&report).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
    } else {
        print_table(&report);
    }
    Ok(())
}

enum List {
    Methods,
    Presets,
    Params,
}

fn listing(parser: &mut lexopt::Parser, what: List) -> Result<(), Failure> {
    let mut json = false;
    while let Some(arg) = parser.next()? {
        match arg {
            Long("json") => json = true,
            other => return Err(bad(format!("{}; see `floquet-lab help`", other.unexpected()))),
        }
    }
    let to_json = |v: serde_json::Value| println!("{v}");
    match what {
        List::Methods => {
            let infos: Vec<_> = Method::ALL.iter().map(|m| m.info()).collect();
            if json {
                to_json(serde_json::to_value(&infos).unwrap());
            } else {
                println!("{:<16} {:<7} {:<9} family / source", "method", "order", "control");
                for i in infos {
                    let control = if i.adaptive { "adaptive" } else { "fixed" };
                    println!("{:<16} {:<7} {:<9} {}", i.name, i.order, control, i.family);
                    println!("{:<34} {}", "", i.source);
                    let reads: Vec<&str> = i.reads.iter().map(|o| o.name()).collect();
                    println!("{:<34} reads: {}", "", reads.join(", "));
                }
            }
        }
        List::Presets => {
            let all = presets::all();
            if json {
                to_json(serde_json::to_value(&all).unwrap());
            } else {
                for p in all {
                    println!("{:<16} {} (blades {}, {}, trim {})", p.name, p.title, p.blades, p.variant.name(), p.trim.name());
                }
                println!("\nrotor on a moving hub (ground resonance, docs/ground_resonance.md):");
                for p in hub_presets() {
                    println!("{:<18} {}", p.name, p.title);
                }
            }
        }
        List::Params => {
            if json {
                to_json(serde_json::to_value(params::PARAMS).unwrap());
            } else {
                println!("{:<9} {:<20} {:<8} {:>9} {:>8} {:>8}  meaning", "name", "long name", "unit", "default", "min", "max");
                for d in params::PARAMS {
                    println!(
                        "{:<9} {:<20} {:<8} {:>9.5} {:>8} {:>8}  {}",
                        d.name, d.long, d.unit, d.default, d.min, d.max, d.meaning
                    );
                }
                for d in choices::choices() {
                    println!("{:<16} {:<20} default {:<17} {}: {}", d.name, d.long, d.default, d.values.join(" | "), d.meaning);
                }
            }
        }
    }
    Ok(())
}

/// How the error column was found, or why there is none.
fn print_estimate(r: &FtmReport) {
    match (&r.error_estimate, &r.error_estimate_note) {
        (Some(e), _) => {
            let with: Vec<String> = e.companions.iter().map(|c| c.to_string()).collect();
            let trim = e.trim.map_or("the trim solved to the tightest".to_string(), |b| format!("+ the trim's bound {b:.1e}"));
            println!(
                "error: each exponent's |η − η at {}| (the same FTM again at that setting) {trim}, {} right-hand sides more",
                with.join(" and "),
                e.stats.rhs_evaluations
            );
        }
        (None, Some(note)) => println!("error: {note}"),
        (None, None) => {}
    }
}

fn print_table(r: &FtmReport) {
    let c = &r.config;
    println!(
        "rotor: {} blade(s), N = {}, {} equations, trim {}{}",
        c.blades,
        r.n,
        c.variant,
        c.trim,
        c.preset.as_ref().map(|p| format!(", preset {p}")).unwrap_or_default()
    );
    let setting = match (c.tol, c.steps) {
        (Some(t), _) => format!("tol {t:e}"),
        // The cyclic schemes integrate one blade passage: ⌈K/n⌉ steps each, n of them a
        // revolution.
        (None, Some(k)) if c.scheme.starts_with("cyclic") => {
            let per = k.div_ceil(c.blades as u64);
            format!("{k} steps asked: {per} a blade passage, {} a revolution", per * c.blades as u64)
        }
        (None, Some(k)) => format!("{k} steps"),
        _ => String::new(),
    };
    println!("method: {} ({}), {}, {}", c.method, setting, c.scheme, c.eval);
    if let Some(m) = &r.inflow {
        println!(
            "inflow: {} ({}, mass flow {}): V_T {:.6}  V {:.6}  χ {:.6}  m0 {:.6}",
            c.inflow.inflow.name(),
            c.inflow.inflow_mass.name(),
            c.inflow.inflow_massflow.name(),
            m.v_t,
            m.v,
            m.chi,
            m.m[0]
        );
    }
    let t = &r.trim;
    println!(
        "trim: θ0 {:.6}  θc {:.6}  θs {:.6}  λ {:.6}  C_T/σ {:.6}  β0 {:.6}  β1c {:.6}  β1s {:.6}",
        t.th0, t.thc, t.ths, t.lam, t.ct_sigma, t.beta0, t.beta1c, t.beta1s
    );
    let (by, error) = match t.orbit_solver {
        Some(floquet_lab::model::orbit::OrbitSolver::HarmonicBalance) => ("harmonic balance", "error estimate"),
        _ => ("Newton shooting", "truncation error"),
    };
    println!(
        "      {} trim iterations (residual {:.1e}), orbit by {by} ({} iterations), {} harmonics ({error} {:.1e})",
        t.iterations, t.residual, t.shooting_iterations, t.harmonics, t.truncation_error
    );
    if let Some(b) = &t.bound {
        println!("      solved to {:.0e}: exponent error from the trim ≤ {:.1e} (first order, docs/trim.md)", t.tolerance, b.bound);
    }
    println!();
    let cyclic = r.modes.iter().any(|m| m.passage_frequency.is_some());
    let head = if cyclic { format!("  passage freq. (mod {})", r.config.blades) } else { String::new() };
    println!("{:>4}  {:>12} {:>9} {:>12}  {:>9}  {:>5}  {:>11}  {:>24}{head}  name", "mode", "damping", "± error", "frequency", "per rev", "dof", "damp. ratio", "multiplier");
    for (i, m) in r.modes.iter().enumerate() {
        let f = if m.pair { format!("±{:.6}", m.frequency) } else { format!("{:.6}", m.frequency) };
        let mult = if m.pair {
            format!("{:.6} ± {:.6}i", m.multiplier.re, m.multiplier.im)
        } else {
            format!("{:.6}", m.multiplier.re)
        };
        let passage = m.passage_frequency.map_or(String::new(), |f| format!("  {f:>21.6}"));
        let err = m.error.map_or("—".to_string(), |e| format!("{e:.1e}"));
        println!(
            "{:>4}  {:>12.6} {:>9} {:>12}  {:>9.4}  {:>5}  {:>11.5}  {:>24}{passage}  {}",
            i + 1,
            m.damping,
            err,
            f,
            m.per_rev,
            m.dof,
            m.damping_ratio,
            mult,
            m.name
        );
    }
    print_estimate(r);
    if let Some(v) = &r.verdict {
        println!();
        println!("verdict: {}", v.sentence);
    }
    for w in &r.plausibility {
        println!("warning: {}", w.message);
    }
    println!();
    let s = &r.stats.counts;
    println!(
        "cost: {} steps ({} rejected), {} A(ψ) evaluations, {} right-hand sides, {:.3} ms",
        s.steps,
        s.rejected,
        s.a_evaluations,
        s.rhs_evaluations,
        r.stats.seconds * 1e3
    );
    println!(
        "checks: Liouville |det Φ − e^∫trA|/e^∫trA = {:.2e} (∫trA = {:.10})",
        r.liouville_error, r.trace_integral
    );
    if let Some(e) = r.repeat_error {
        println!("        {} blades repeat the single-blade exponents to {:.2e}", c.blades, e);
    }
    if let Some(n) = &r.note {
        println!();
        println!("note: {n}");
    }
}
