//! The paper's Tables 2 to 5 and Figures 1 to 4 recomputed, with the published numbers
//! beside ours, and the work-precision data of every method.

use crate::base::sort::sort_by;
use super::accuracy::{reference, Reference};
use super::calibrate::{calibrate, Calibration};
use super::paper;
use super::run::{run, time_ftm, Setting};
use super::timemodel::{self, OpTimes};
use crate::api::{ApiError, FtmConfig};
use crate::floquet::Scheme;
use crate::integrators::{LinearOde, Method, Stats};
use crate::model::{EvalMode, Rotor};
use crate::floquet::spectrum::C64;
use serde::Serialize;

/// One cell of Table 2: a method calibrated in one scheme.
#[derive(Clone, Debug, Serialize)]
pub struct Table2Cell {
    pub setting: Setting,
    pub figures: u32,
    /// The calibration stopped at the loosest setting of its search (see
    /// [`Calibration::at_bound`]): not the cheapest setting for the target.
    pub at_bound: bool,
    pub exponents: Vec<C64>,
    pub damping_rel_error: Vec<f64>,
    pub modulus_rel_error: Vec<f64>,
    pub frequency_rel_error: Vec<f64>,
    /// max |Φ − Φ*| / max |Φ*|.
    pub ftm_rel_error: f64,
    /// The calibrated run's counts (flattened into the cell's JSON object).
    #[serde(flatten)]
    pub stats: Stats,
    /// Median time of one FTM, seconds.
    pub seconds: f64,
    /// The generalised time model's prediction (E·τ + S·D·κ), seconds; None when κ could
    /// not be measured (the reason is in the row's `errors`).
    pub predicted_seconds: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Table2Row {
    pub method: &'static str,
    pub family: &'static str,
    pub order: &'static str,
    pub npass: Option<Table2Cell>,
    pub single: Option<Table2Cell>,
    /// Why a cell is missing.
    pub errors: Vec<String>,
    /// single-pass time / N-pass time, measured and as the time model predicts.
    pub single_over_npass: Option<f64>,
    pub single_over_npass_predicted: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Table2 {
    pub target_figures: u32,
    pub reference: Reference,
    pub rows: Vec<Table2Row>,
    pub paper: &'static [paper::Table2Row],
    pub ops: OpTimes,
    pub tau_npass: f64,
    pub tau_single: f64,
    pub findings: Vec<String>,
}

/// The trimmed rotor of a configuration, in its evaluation mode.
pub fn rotor_of(cfg: &FtmConfig) -> Result<Rotor, ApiError> {
    Ok(crate::api::build_rotor(cfg)?.0)
}

fn cell(c: &Calibration, (tau, product): (f64, f64), kappa: Option<f64>, dim: usize) -> Table2Cell {
    let s = &c.run.stats;
    Table2Cell {
        setting: c.setting,
        figures: c.figures,
        at_bound: c.at_bound,
        exponents: c.run.exponents.clone(),
        damping_rel_error: c.accuracy.damping_rel_error.clone(),
        modulus_rel_error: c.accuracy.modulus_rel_error.clone(),
        frequency_rel_error: c.accuracy.frequency_rel_error.clone(),
        ftm_rel_error: c.accuracy.ftm_rel_error,
        stats: s.clone(),
        seconds: c.timing.median_seconds,
        predicted_seconds: kappa.map(|k| timemodel::general(s.a_evaluations, s.rhs_evaluations, s.steps + s.rejected, dim, tau, product, k)),
    }
}

/// Table 2: every method calibrated to `target` figures in both schemes.
pub fn table2(cfg: &FtmConfig, methods: &[Method], target: u32) -> Result<Table2, ApiError> {
    let mut rotor = rotor_of(cfg)?;
    let reference = reference(&mut rotor)?;
    let ops = timemodel::op_times();
    let times = timemodel::function_times(&mut rotor);
    let n = rotor.dim();
    let mut rows = Vec::new();
    for &m in methods {
        let info = m.info();
        let mut row = Table2Row {
            method: info.name,
            family: info.family,
            order: info.order,
            npass: None,
            single: None,
            errors: Vec::new(),
            single_over_npass: None,
            single_over_npass_predicted: None,
        };
        for scheme in [Scheme::NPass, Scheme::SinglePass] {
            let (tau, dim, m_cols) = if scheme == Scheme::NPass { ((times.tau_npass, times.product_npass), n, 1) } else { ((times.tau_single, times.product_single), n * n, n) };
            match calibrate(&mut rotor, m, scheme, &reference, target) {
                Ok(c) => {
                    let kappa = match timemodel::vector_work(m, n, m_cols, &ops) {
                        Ok(k) => Some(k),
                        Err(e) => {
                            row.errors.push(format!("{}: time model: κ not measured: {e}", crate::base::named::Named::name(scheme)));
                            None
                        }
                    };
                    let cl = cell(&c, tau, kappa, dim);
                    if scheme == Scheme::NPass {
                        row.npass = Some(cl);
                    } else {
                        row.single = Some(cl);
                    }
                }
                Err(e) => row.errors.push(format!("{}: {e}", crate::base::named::Named::name(scheme))),
            }
        }
        if let (Some(a), Some(b)) = (&row.npass, &row.single) {
            row.single_over_npass = Some(b.seconds / a.seconds);
            row.single_over_npass_predicted = b.predicted_seconds.zip(a.predicted_seconds).map(|(b, a)| b / a);
        }
        rows.push(row);
    }
    let mut t = Table2 {
        target_figures: target,
        reference,
        rows,
        paper: paper::TABLE2,
        ops,
        tau_npass: times.tau_npass,
        tau_single: times.tau_single,
        findings: Vec::new(),
    };
    t.findings = table2_findings(&t);
    Ok(t)
}

/// The methods the paper ran (Table 2 and its text), as this program names them.
pub const PAPER_METHODS: &[&str] = &["rkgill", "rkf45", "dverk", "hamming", "abm4", "drebs4", "drebs8", "gear", "shampine-gordon", "hsu"];

/// The findings of a Table 2 (also for a table assembled from rows computed apart).
pub fn table2_findings(t: &Table2) -> Vec<String> {
    let mut f = Vec::new();
    // A cell at the bound of the calibration's search is not the cheapest setting for the
    // target: it takes part in no ranking and no saving.
    let ranked = |c: &Option<Table2Cell>| c.as_ref().filter(|c| !c.at_bound).cloned();
    let at_bound: Vec<String> = t
        .rows
        .iter()
        .flat_map(|r| [("N-pass", &r.npass), ("single pass", &r.single)].into_iter().filter_map(move |(n, c)| c.as_ref().filter(|c| c.at_bound).map(|c| format!("{} {n} ({})", r.method, c.setting.describe()))))
        .collect();
    if !at_bound.is_empty() {
        f.push(format!(
            "At the bound of the search, so left out of every ranking below (the loosest setting searched already gives {} figures robustly; the cheapest setting is not known): {}.",
            t.target_figures,
            at_bound.join(", ")
        ));
    }
    // Among the paper's own methods first: its claim was about them.
    let paper_rows: Vec<&Table2Row> = t.rows.iter().filter(|r| PAPER_METHODS.contains(&r.method)).collect();
    let mut by_time: Vec<(&str, f64, u64)> =
        paper_rows.iter().filter_map(|r| ranked(&r.single).map(|c| (r.method, c.seconds, c.stats.a_evaluations))).collect();
    sort_by(&mut by_time, |a, b| a.1.total_cmp(&b.1));
    if !by_time.is_empty() {
        let list: Vec<String> = by_time.iter().map(|(m, s, e)| format!("{m} {:.1} µs ({e} A evaluations)", s * 1e6)).collect();
        let verdict = if by_time[0].0 == "hamming" {
            "Hamming is cheapest, as the paper found".to_string()
        } else {
            let h = by_time.iter().position(|x| x.0 == "hamming").map(|i| i + 1);
            format!(
                "the paper found Hamming cheapest (7 s single-pass); here {} is, and Hamming ranks {}",
                by_time[0].0,
                h.map(|i| i.to_string()).unwrap_or("—".into())
            )
        };
        f.push(format!("Among the paper's methods at {} figures, single pass, by time: {}; {verdict}.", t.target_figures, list.join(", ")));
    }
    let cheapest = |pick: &dyn Fn(&Table2Row) -> Option<&Table2Cell>, key: &dyn Fn(&Table2Cell) -> f64| {
        t.rows
            .iter()
            .filter_map(|r| pick(r).filter(|c| !c.at_bound).map(|c| (r.method, key(c))))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    };
    let both_ranked = |r: &Table2Row| ranked(&r.npass).is_some() && ranked(&r.single).is_some();
    if let Some((m, s)) = cheapest(&|r| r.single.as_ref(), &|c| c.seconds) {
        let paper = if m == "hamming" { "as the paper found" } else { "the paper found Hamming cheapest (7 s single-pass)" };
        let which = if t.rows.len() == crate::integrators::Method::ALL.len() { "all methods" } else { "the methods run" };
        f.push(format!("Cheapest of {which} at {} figures in single pass by time: {m}, {:.1} µs per FTM; {paper}.", t.target_figures, s * 1e6));
    }
    if let Some((m, e)) = cheapest(&|r| r.single.as_ref(), &|c| c.stats.a_evaluations as f64) {
        f.push(format!("Fewest A(ψ) evaluations at {} figures in single pass (of the methods run): {m}, {e} evaluations.", t.target_figures));
    }
    if let Some((m, s)) = cheapest(&|r| r.npass.as_ref(), &|c| c.seconds) {
        f.push(format!("Cheapest in N-pass (of the methods run): {m}, {:.1} µs per FTM.", s * 1e6));
    }
    if let Some(h) = t.rows.iter().find(|r| r.method == "hamming" && both_ranked(r)) {
        if let Some(x) = h.single_over_npass {
            f.push(format!(
                "Single-pass saving for Hamming: {:.0}% (single/N-pass time {:.3}); the paper: 59% (7 s against 17 s).",
                (1.0 - x) * 100.0,
                x
            ));
        }
    }
    let savings: Vec<String> = t
        .rows
        .iter()
        .filter(|r| both_ranked(r))
        .filter_map(|r| r.single_over_npass.map(|x| format!("{} {:.0}%", r.method, (1.0 - x) * 100.0)))
        .collect();
    if !savings.is_empty() {
        f.push(format!("Single-pass saving by method (1 − single/N-pass time): {}.", savings.join(", ")));
    }
    f
}

/// Hamming at one blade count: the four timings, the function-evaluation times and the
/// paper's time model (Tables 3, 4, 5 and Figures 1-4 are all read from these rows).
#[derive(Clone, Debug, Serialize)]
pub struct BladeRow {
    pub blades: usize,
    pub n: usize,
    pub setting_npass: Setting,
    pub setting_single: Setting,
    /// The calibrations stopped at the loosest setting of their search (not the cheapest).
    pub at_bound_npass: bool,
    pub at_bound_single: bool,
    pub figures_npass: u32,
    pub figures_single: u32,
    /// Steps summed over the columns (N-pass) and steps (single pass).
    pub steps_npass: u64,
    pub steps_single: u64,
    /// Measured median FTM times, seconds: [N-pass full, N-pass sparse, single full, single sparse].
    pub measured: [f64; 4],
    /// τ per function evaluation, seconds, in the same order.
    pub tau: [f64; 4],
    /// Eqs. (12) and (13) with the measured τ, a, μ and steps, same order.
    pub predicted: [f64; 4],
    /// single/N-pass, measured: [full, sparse].
    pub ratio_measured: [f64; 2],
    pub ratio_predicted: [f64; 2],
}

#[derive(Clone, Debug, Serialize)]
pub struct BladeStudy {
    pub method: &'static str,
    pub target_figures: u32,
    pub ops: OpTimes,
    pub rows: Vec<BladeRow>,
    pub paper_table3: &'static [paper::TimeRow],
    pub paper_table4: &'static [(usize, f64, f64, f64, f64)],
    pub paper_table5: &'static [paper::TimeRow],
    pub findings: Vec<String>,
}

/// Hamming (or `method`) over a list of blade counts, calibrated per blade count and
/// scheme on the sparse evaluation (full and sparse take the same steps).
pub fn blade_study(cfg: &FtmConfig, method: Method, blades: &[usize], target: u32) -> Result<BladeStudy, ApiError> {
    let base = rotor_of(cfg)?;
    let ops = timemodel::op_times();
    let mut rows = Vec::new();
    for &nb in blades {
        let mut rotor = base.with_blades(nb);
        rotor.set_mode(EvalMode::Sparse);
        let reference = reference(&mut rotor)?;
        let cn = calibrate(&mut rotor, method, Scheme::NPass, &reference, target)?;
        let cs = calibrate(&mut rotor, method, Scheme::SinglePass, &reference, target)?;
        let n = rotor.dim();
        let mut measured = [0.0; 4];
        let mut tau = [0.0; 4];
        for (k, mode) in [EvalMode::Full, EvalMode::Sparse].into_iter().enumerate() {
            rotor.set_mode(mode);
            measured[k] = time_ftm(&mut rotor, method, Scheme::NPass, cn.setting)?.median_seconds;
            measured[2 + k] = time_ftm(&mut rotor, method, Scheme::SinglePass, cs.setting)?.median_seconds;
            // The paper's equations charge τ (A formed and applied) to each of Hamming's
            // two right-hand sides a step, as its code did.
            let t = timemodel::function_times(&mut rotor);
            tau[k] = t.tau_npass;
            tau[2 + k] = t.tau_single;
        }
        let sn = cn.run.stats.steps as f64;
        let ss = cs.run.stats.steps as f64;
        let predicted = [
            timemodel::hamming_npass(sn, n, tau[0], &ops),
            timemodel::hamming_npass(sn, n, tau[1], &ops),
            timemodel::hamming_single(ss, n, tau[2], &ops),
            timemodel::hamming_single(ss, n, tau[3], &ops),
        ];
        rows.push(BladeRow {
            blades: nb,
            n,
            setting_npass: cn.setting,
            setting_single: cs.setting,
            at_bound_npass: cn.at_bound,
            at_bound_single: cs.at_bound,
            figures_npass: cn.figures,
            figures_single: cs.figures,
            steps_npass: cn.run.stats.steps,
            steps_single: cs.run.stats.steps,
            measured,
            tau,
            predicted,
            ratio_measured: [measured[2] / measured[0], measured[3] / measured[1]],
            ratio_predicted: [predicted[2] / predicted[0], predicted[3] / predicted[1]],
        });
    }
    let mut s = BladeStudy {
        method: method.name(),
        target_figures: target,
        ops,
        rows,
        paper_table3: paper::TABLE3,
        paper_table4: paper::TABLE4,
        paper_table5: paper::TABLE5,
        findings: Vec::new(),
    };
    s.findings = blade_findings(&s);
    Ok(s)
}

/// The findings of a blade study (also for one assembled from rows computed apart).
pub fn blade_findings(s: &BladeStudy) -> Vec<String> {
    let mut f = Vec::new();
    let fmt_ratios = |k: usize| {
        s.rows.iter().map(|r| format!("{} blade(s) {:.3}", r.blades, r.ratio_measured[k])).collect::<Vec<_>>().join(", ")
    };
    f.push(format!(
        "Single/N-pass time ratio, full: {}; the paper: 0.412, 0.322, 0.310, 0.291 for 1, 3, 4, 5 blades.",
        fmt_ratios(0)
    ));
    f.push(format!("Single/N-pass time ratio, sparse: {}; the paper: 0.263, 0.235, 0.205 for 3, 4, 5 blades.", fmt_ratios(1)));
    let sp: Vec<String> = s
        .rows
        .iter()
        .map(|r| format!("{} blade(s) {:.3}", r.blades, r.measured[3] / r.measured[2]))
        .collect();
    f.push(format!(
        "Effect of sparseness, single-pass sparse/full time: {}; the paper: 0.741, 0.673, 0.619 for 3, 4, 5 blades (40/54, 66/98, 99/160).",
        sp.join(", ")
    ));
    let pr: Vec<String> = s
        .rows
        .iter()
        .map(|r| format!("{} blade(s) {:.2}/{:.2}", r.blades, r.predicted[2] / r.measured[2], r.predicted[3] / r.measured[3]))
        .collect();
    f.push(format!(
        "Time model (eq. 13) against measurement, single pass full/sparse, predicted/measured: {}; in the paper Table 5 over Table 3 gives 0.46-0.60 for single pass.",
        pr.join(", ")
    ));
    if let (Some(first), Some(last)) = (s.rows.first(), s.rows.last()) {
        let trend = if last.ratio_measured[0] < first.ratio_measured[0] { "falls" } else { "does not fall" };
        f.push(format!(
            "With more blades the single-pass ratio (full) {trend}: {:.3} at {} blade(s) against {:.3} at {}; in 1979 it fell from 0.412 to 0.291.",
            first.ratio_measured[0], first.blades, last.ratio_measured[0], last.blades
        ));
    }
    f
}

/// One point of a work-precision series.
#[derive(Clone, Debug, Serialize)]
pub struct WorkPoint {
    pub setting: Setting,
    pub max_damping_rel_error: f64,
    pub figures: u32,
    /// The run's counts (flattened; absent for a failed point).
    #[serde(flatten)]
    pub stats: Option<Stats>,
    pub seconds: f64,
    pub error: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct WorkPrecision {
    pub method: &'static str,
    pub scheme: &'static str,
    pub points: Vec<WorkPoint>,
}

/// Work-precision series for each method: adaptive methods at tolerances 1e-2 … 1e-12,
/// fixed-step ones at 8 … 8192 steps.
pub fn work_precision(cfg: &FtmConfig, methods: &[Method], scheme: Scheme) -> Result<(Reference, Vec<WorkPrecision>), ApiError> {
    let mut rotor = rotor_of(cfg)?;
    let reference = reference(&mut rotor)?;
    let mut out = Vec::new();
    for &m in methods {
        let settings: Vec<Setting> = if m.is_adaptive() {
            (2..=12).map(|k| Setting::Tol(10f64.powi(-k))).collect()
        } else {
            (3..=13).map(|k| Setting::Steps(1u64 << k)).collect()
        };
        let mut points = Vec::new();
        for s in settings {
            match run(&mut rotor, m, scheme, s) {
                Ok(r) => {
                    let a = super::accuracy::accuracy(&r.exponents, &r.multipliers, &r.phi, &reference);
                    // The timing repeats the same run; if it fails the point says so.
                    let (secs, error) = match time_ftm(&mut rotor, m, scheme, s) {
                        Ok(t) => (t.median_seconds, None),
                        Err(e) => (f64::NAN, Some(format!("timing failed: {e}"))),
                    };
                    points.push(WorkPoint {
                        setting: s,
                        max_damping_rel_error: a.max_damping_rel_error,
                        figures: a.min_figures,
                        stats: Some(r.stats),
                        seconds: secs,
                        error,
                    });
                }
                Err(e) => points.push(WorkPoint {
                    setting: s,
                    max_damping_rel_error: f64::NAN,
                    figures: 0,
                    stats: None,
                    seconds: f64::NAN,
                    error: Some(e.to_string()),
                }),
            }
        }
        out.push(WorkPrecision { method: m.name(), scheme: crate::base::named::Named::name(scheme), points });
    }
    Ok((reference, out))
}
