//! Beyond the paper: its comparison rerun on a rotor whose blades are coupled by dynamic
//! inflow (docs/inflow.md), where the repeated-pair check and the block structure are gone.
//! Every method is calibrated to r figures (study::calibrate) in four schemes: N-pass and
//! single pass over the revolution, and both over one blade passage (`cyclic`,
//! `cyclic-n-pass`, docs/numerics.md); each calibrated setting is timed with the sparse
//! (arrowhead) and the full evaluation of A(ψ), and the arrowhead's nonzeros are counted
//! against the uncoupled rotor's block diagonal.

use super::accuracy::{reference, Reference};
use super::calibrate::calibrate;
use super::run::{run, time_ftm, Setting};
use crate::api::{self, ApiError, FtmConfig};
use crate::floquet::Scheme;
use crate::integrators::{LinearOde, Method, Stats};
use crate::model::inflow::InflowKind;
use crate::model::{EvalMode, Rotor};
use crate::base::named::Named;
use crate::floquet::spectrum::C64;
use serde::Serialize;

/// The rotor of the study: four blades coupled by dynamic inflow at μ = 0.3 (N = 19).
pub const PRESET: &str = "inflow-4-blade-mu0.3";
/// The schemes compared, in the order of the table.
pub const SCHEMES: [Scheme; 4] = [Scheme::NPass, Scheme::SinglePass, Scheme::Cyclic, Scheme::CyclicNPass];
/// The tolerance of the cyclic-against-full-revolution check (DOP853).
const CHECK_TOL: f64 = 1e-12;

/// One method in one scheme, calibrated.
#[derive(Clone, Debug, Serialize)]
pub struct CoupledCell {
    pub scheme: &'static str,
    pub setting: Setting,
    pub figures: u32,
    pub at_bound: bool,
    pub max_damping_rel_error: f64,
    pub exponents: Vec<C64>,
    /// The calibrated run's counts (flattened).
    #[serde(flatten)]
    pub stats: Stats,
    /// Multiply-adds of the A·X products: rhs evaluations × nonzeros (or N²) × columns.
    pub product_flops_sparse: u64,
    pub product_flops_full: u64,
    /// Median FTM time with the sparse and the full evaluation at the same setting, seconds.
    pub seconds: f64,
    pub seconds_full: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct CoupledRow {
    pub method: &'static str,
    pub family: &'static str,
    pub order: &'static str,
    /// One per scheme of [`SCHEMES`] that calibrated (the others are in `errors`).
    pub cells: Vec<CoupledCell>,
    pub errors: Vec<String>,
    /// The single-pass sparse/full time of the same method and setting on the same rotor
    /// without the inflow coupling (block-diagonal A).
    pub uncoupled_sparse_over_full: Option<f64>,
}

/// Nonzeros of A(ψ), coupled (arrowhead) and uncoupled (block diagonal).
#[derive(Clone, Debug, Serialize)]
pub struct Sparseness {
    pub n: usize,
    pub nonzeros: usize,
    pub uncoupled_n: usize,
    pub uncoupled_nonzeros: usize,
}

impl Sparseness {
    pub fn fraction(&self) -> f64 {
        self.nonzeros as f64 / (self.n * self.n) as f64
    }
    pub fn uncoupled_fraction(&self) -> f64 {
        self.uncoupled_nonzeros as f64 / (self.uncoupled_n * self.uncoupled_n) as f64
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct CoupledStudy {
    pub preset: String,
    pub blades: usize,
    pub n: usize,
    pub target_figures: u32,
    pub reference: Reference,
    pub sparseness: Sparseness,
    /// Largest distance between the cyclic and the full-revolution multipliers (single
    /// pass, DOP853 at tol 1e-12).
    pub cyclic_multiplier_difference: f64,
    pub rows: Vec<CoupledRow>,
    pub findings: Vec<String>,
}

/// The configuration of the study: the coupled preset, with the request's model settings.
pub fn config() -> FtmConfig {
    FtmConfig::preset(PRESET).expect("the coupled preset exists")
}

fn columns(scheme: Scheme, n: usize) -> u64 {
    if matches!(scheme, Scheme::SinglePass | Scheme::Cyclic) {
        n as u64
    } else {
        1
    }
}

fn cell(rotor: &mut Rotor, m: Method, scheme: Scheme, reference: &Reference, target: u32) -> Result<CoupledCell, ApiError> {
    rotor.set_mode(EvalMode::Sparse);
    let c = calibrate(rotor, m, scheme, reference, target)?;
    rotor.set_mode(EvalMode::Full);
    let full = time_ftm(rotor, m, scheme, c.setting);
    rotor.set_mode(EvalMode::Sparse);
    let (n, nnz) = (rotor.dim() as u64, rotor.nonzeros() as u64);
    let products = c.run.stats.rhs_evaluations * columns(scheme, rotor.dim());
    Ok(CoupledCell {
        scheme: scheme.name(),
        setting: c.setting,
        figures: c.figures,
        at_bound: c.at_bound,
        max_damping_rel_error: c.accuracy.max_damping_rel_error,
        exponents: c.run.exponents.clone(),
        stats: c.run.stats.clone(),
        product_flops_sparse: products * nnz,
        product_flops_full: products * n * n,
        seconds: c.timing.median_seconds,
        seconds_full: full?.median_seconds,
    })
}

/// The study of `cfg`'s coupled rotor (the CLI and the page pass [`config`]) for `methods`.
pub fn coupled_study(cfg: &FtmConfig, methods: &[Method], target: u32) -> Result<CoupledStudy, ApiError> {
    if cfg.inflow.inflow == InflowKind::None {
        return Err(ApiError::Conflict("the coupled study needs a rotor coupled by inflow (inflow = dynamic or quasi-steady)".into()));
    }
    let mut rotor = api::build_rotor(cfg)?.0;
    rotor.set_mode(EvalMode::Sparse);
    let mut plain = api::build_rotor(&FtmConfig { inflow: crate::model::inflow::InflowSettings::default(), ..cfg.clone() })?.0;
    let reference = reference(&mut rotor)?;
    let sparseness = Sparseness { n: rotor.dim(), nonzeros: rotor.nonzeros(), uncoupled_n: plain.dim(), uncoupled_nonzeros: plain.nonzeros() };
    let full = run(&mut rotor, Method::Dop853, Scheme::SinglePass, Setting::Tol(CHECK_TOL))?;
    let cyc = run(&mut rotor, Method::Dop853, Scheme::Cyclic, Setting::Tol(CHECK_TOL))?;
    let cyclic_multiplier_difference = multiplier_distance(&full.multipliers, &cyc.multipliers);
    let mut rows = Vec::new();
    for &m in methods {
        let info = m.info();
        let mut row = CoupledRow { method: info.name, family: info.family, order: info.order, cells: Vec::new(), errors: Vec::new(), uncoupled_sparse_over_full: None };
        for scheme in SCHEMES {
            match cell(&mut rotor, m, scheme, &reference, target) {
                Ok(c) => row.cells.push(c),
                Err(e) => row.errors.push(format!("{}: {e}", scheme.name())),
            }
        }
        if let Some(c) = row.cells.iter().find(|c| c.scheme == Scheme::SinglePass.name()) {
            row.uncoupled_sparse_over_full = sparse_over_full(&mut plain, m, c.setting).ok();
        }
        rows.push(row);
    }
    let mut s = CoupledStudy {
        preset: cfg.preset.clone().unwrap_or_else(|| "(none)".into()),
        blades: cfg.blades,
        n: rotor.dim(),
        target_figures: target,
        reference,
        sparseness,
        cyclic_multiplier_difference,
        rows,
        findings: Vec::new(),
    };
    s.findings = coupled_findings(&s);
    Ok(s)
}

fn sparse_over_full(rotor: &mut Rotor, m: Method, s: Setting) -> Result<f64, ApiError> {
    rotor.set_mode(EvalMode::Sparse);
    let sparse = time_ftm(rotor, m, Scheme::SinglePass, s)?.median_seconds;
    rotor.set_mode(EvalMode::Full);
    let full = time_ftm(rotor, m, Scheme::SinglePass, s)?.median_seconds;
    Ok(sparse / full)
}

/// The largest distance between two multiplier sets, paired nearest first.
fn multiplier_distance(a: &[C64], b: &[C64]) -> f64 {
    let partner = super::accuracy::match_exponents(a, b);
    partner.iter().enumerate().map(|(j, &i)| if i == usize::MAX { f64::INFINITY } else { (a[i].c() - b[j].c()).norm() }).fold(0.0, f64::max)
}

/// A method's cell in one scheme, unless it is at the bound of the search.
fn ranked<'a>(r: &'a CoupledRow, scheme: Scheme) -> Option<&'a CoupledCell> {
    r.cells.iter().find(|c| c.scheme == scheme.name() && !c.at_bound)
}

/// The findings of a coupled study (also for one assembled from rows computed apart).
pub fn coupled_findings(s: &CoupledStudy) -> Vec<String> {
    let mut f = Vec::new();
    let sp = &s.sparseness;
    f.push(format!(
        "Sparseness: A(ψ) of the coupled rotor has {} nonzeros of {} ({:.1} %); without the inflow coupling the {} blades' block diagonal has {} of {} ({:.1} %). The single-pass product A·Φ costs {} multiply-adds sparse against {} full ({:.3}); uncoupled {} against {} ({:.3}).",
        sp.nonzeros,
        sp.n * sp.n,
        100.0 * sp.fraction(),
        s.blades,
        sp.uncoupled_nonzeros,
        sp.uncoupled_n * sp.uncoupled_n,
        100.0 * sp.uncoupled_fraction(),
        sp.nonzeros * sp.n,
        sp.n.pow(3),
        sp.fraction(),
        sp.uncoupled_nonzeros * sp.uncoupled_n,
        sp.uncoupled_n.pow(3),
        sp.uncoupled_fraction()
    ));
    let measured: Vec<String> = s
        .rows
        .iter()
        .filter_map(|r| {
            let c = ranked(r, Scheme::SinglePass)?;
            Some(format!("{} {:.2} ({})", r.method, c.seconds / c.seconds_full, r.uncoupled_sparse_over_full.map_or("—".into(), |u| format!("{u:.2}"))))
        })
        .collect();
    if !measured.is_empty() {
        f.push(format!("Single-pass sparse/full time, coupled (uncoupled at the same setting in brackets): {}.", measured.join(", ")));
    }
    f.push(format!(
        "Cyclic against full revolution: the multipliers differ by {:.1e} (DOP853, tol 1e-12, single pass).",
        s.cyclic_multiplier_difference
    ));
    for scheme in SCHEMES {
        let best = s.rows.iter().filter_map(|r| ranked(r, scheme).map(|c| (r.method, c))).min_by(|a, b| a.1.seconds.total_cmp(&b.1.seconds));
        let fewest = s.rows.iter().filter_map(|r| ranked(r, scheme).map(|c| (r.method, c))).min_by_key(|x| x.1.stats.a_evaluations);
        if let (Some((m, c)), Some((mf, cf))) = (best, fewest) {
            f.push(format!(
                "{}: cheapest {m}, {:.1} µs ({} steps, {} A evaluations, {:.2e} product multiply-adds); fewest A evaluations {mf} ({}).",
                scheme.name(),
                c.seconds * 1e6,
                c.stats.steps,
                c.stats.a_evaluations,
                c.product_flops_sparse as f64,
                cf.stats.a_evaluations
            ));
        }
    }
    let ratio = |num: Scheme, den: Scheme, what: &str| -> Option<String> {
        let v: Vec<String> = s
            .rows
            .iter()
            .filter_map(|r| {
                let (a, b) = (ranked(r, num)?, ranked(r, den)?);
                Some(format!("{} {:.2} ({}/{} A evaluations)", r.method, a.seconds / b.seconds, a.stats.a_evaluations, b.stats.a_evaluations))
            })
            .collect();
        (!v.is_empty()).then(|| format!("{what}: {}.", v.join(", ")))
    };
    f.extend(ratio(Scheme::SinglePass, Scheme::NPass, "Single pass over N-pass time"));
    f.extend(ratio(Scheme::Cyclic, Scheme::SinglePass, "Cyclic over full-revolution time, single pass"));
    let at_bound: Vec<String> =
        s.rows.iter().flat_map(|r| r.cells.iter().filter(|c| c.at_bound).map(move |c| format!("{} {} ({})", r.method, c.scheme, c.setting.describe()))).collect();
    if !at_bound.is_empty() {
        f.push(format!(
            "At the bound of the calibration's search, so left out of every ranking (the loosest setting searched already gives {} figures robustly): {}.",
            s.target_figures,
            at_bound.join(", ")
        ));
    }
    f
}
