//! How well each exponent's error estimate covers its actual error: every method at four
//! settings on every preset, the actual error measured against a tight reference by another
//! method (DOP853 at tol 1e-13, which Magnus 6 and Gauss 6 at thousands of steps confirm to
//! 2.1e-13). `floquet-lab study coverage` prints the table of docs/numerics.md §11.

use crate::base::sort::sort_by;
use crate::api::{self, ApiError, FtmConfig, FtmReport};
use crate::floquet::estimate::differences;
use crate::integrators::Method;
use crate::model::presets;
use serde::Serialize;

/// The settings of the table: tolerances for the adaptive methods, steps for the others.
pub const TOLERANCES: [f64; 4] = [1e-2, 1e-4, 1e-6, 1e-8];
pub const STEPS: [u64; 4] = [16, 64, 256, 1024];

/// One run: the worst actual error ÷ estimate over its exponents, and the least damped
/// exponent's.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    pub preset: &'static str,
    pub method: &'static str,
    /// "tol 1e-4" or "64 steps".
    pub setting: String,
    pub worst: f64,
    pub least_damped: f64,
    /// The companions' right-hand sides over the run's.
    pub cost: f64,
    /// The verdict and the reference's.
    pub status: &'static str,
    pub reference_status: &'static str,
}

/// One method's line of the table.
#[derive(Clone, Debug, Serialize)]
pub struct Line {
    pub method: &'static str,
    pub runs: usize,
    /// Share of runs with every exponent within its estimate.
    pub covered: f64,
    /// Share of runs with the least damped exponent within its estimate.
    pub covered_least: f64,
    pub median: f64,
    pub worst: f64,
    /// The companions' cost over the run's (right-hand sides): the median and the largest.
    pub cost_median: f64,
    pub cost: f64,
    /// Runs whose verdict differs from the reference's without saying it cannot tell.
    pub wrong: usize,
    pub cannot_tell: usize,
}

fn reference(preset: &str) -> Result<FtmReport, ApiError> {
    let c = FtmConfig::preset(preset)?;
    api::run_ftm(&FtmConfig { method: Method::Dop853, tol: Some(1e-13), error_estimate: false, ..c })
}

/// The runs of `methods` on `presets` (all of both when empty).
pub fn runs(methods: &[Method], presets: &[&'static str]) -> Result<Vec<Run>, ApiError> {
    let methods = if methods.is_empty() { Method::ALL } else { methods };
    let all: Vec<&'static str> = presets::all().iter().map(|p| p.name).collect();
    let presets = if presets.is_empty() { &all[..] } else { presets };
    let mut out = Vec::new();
    for &p in presets {
        let r = reference(p)?;
        for &m in methods {
            for k in 0..4 {
                let base = FtmConfig { method: m, ..FtmConfig::preset(p)? };
                let (cfg, setting) = if m.is_adaptive() {
                    (FtmConfig { tol: Some(TOLERANCES[k]), ..base }, format!("tol {:e}", TOLERANCES[k]))
                } else {
                    (FtmConfig { steps: Some(STEPS[k]), ..base }, format!("{} steps", STEPS[k]))
                };
                out.push(one(p, m, setting, &api::run_ftm(&cfg)?, &r));
            }
        }
    }
    Ok(out)
}

fn one(preset: &'static str, m: Method, setting: String, run: &FtmReport, r: &FtmReport) -> Run {
    let actual = differences(&run.exponents, &r.exponents);
    let (worst, least, cost) = match &run.error_estimate {
        Some(e) => (
            actual.iter().zip(&e.exponents).map(|(a, e)| a / e).fold(0.0, f64::max),
            actual[0] / e.exponents[0],
            e.stats.rhs_evaluations as f64 / run.stats.counts.rhs_evaluations.max(1) as f64,
        ),
        None => (f64::INFINITY, f64::INFINITY, 0.0),
    };
    let status = |x: &FtmReport| x.verdict.as_ref().map_or("none", |v| v.status);
    Run { preset, method: m.name(), setting, worst, least_damped: least, cost, status: status(run), reference_status: status(r) }
}

/// The table's lines, a method each, and the line of all runs.
pub fn lines(runs: &[Run]) -> Vec<Line> {
    let mut names: Vec<&'static str> = Vec::new();
    for r in runs {
        if !names.contains(&r.method) {
            names.push(r.method);
        }
    }
    let mut out: Vec<Line> = names.iter().map(|&m| line(m, runs.iter().filter(|r| r.method == m))).collect();
    out.push(line("all", runs.iter()));
    out
}

fn line<'a>(method: &'static str, runs: impl Iterator<Item = &'a Run>) -> Line {
    let rs: Vec<&Run> = runs.collect();
    let mut w: Vec<f64> = rs.iter().map(|r| r.worst).collect();
    sort_by(&mut w, f64::total_cmp);
    let mut c: Vec<f64> = rs.iter().map(|r| r.cost).collect();
    sort_by(&mut c, f64::total_cmp);
    let n = rs.len().max(1);
    Line {
        method,
        runs: rs.len(),
        covered: rs.iter().filter(|r| r.worst <= 1.0).count() as f64 / n as f64,
        covered_least: rs.iter().filter(|r| r.least_damped <= 1.0).count() as f64 / n as f64,
        median: w.get(w.len() / 2).copied().unwrap_or(f64::NAN),
        worst: w.last().copied().unwrap_or(f64::NAN),
        cost_median: c.get(c.len() / 2).copied().unwrap_or(f64::NAN),
        cost: c.last().copied().unwrap_or(f64::NAN),
        wrong: rs.iter().filter(|r| r.status != "cannot-tell" && r.status != r.reference_status).count(),
        cannot_tell: rs.iter().filter(|r| r.status == "cannot-tell").count(),
    }
}
