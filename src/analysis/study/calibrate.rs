//! Automatic tolerance calibration: the largest tolerance (or fewest fixed steps) that
//! gives at least r significant figures on every damping value. The paper found these by
//! trial and error.
//!
//! # Non-monotone accuracy
//! Accuracy is not monotone in the tolerance: error terms can cancel at one loose
//! tolerance and not at a tighter one, and step-halving codes (DHPCG, DRKGS) jump between
//! step sequences. A setting is therefore accepted only if it is **robust**: it and every
//! point of the search grid in the two decades tighter than it (tolerances down to
//! tol/100, or step counts up to 4K) also reach r figures. The search scans a grid of four
//! points per decade (or step counts growing by 2^¼) from loose to tight until it finds
//! the first robust point, then bisects (in log tolerance, or in integer steps) between it
//! and the next looser grid point, keeping a midpoint only if it is robust too: it and the
//! eight points of its own grid (its tolerance divided by 10^(k/4), or its step count times
//! 2^(k/4), k = 1..8) reach r figures. So the rule holds for the setting returned.
//!
//! # The edge of the search
//! Tolerances are searched from 1 (the loosest the API accepts) to 1e-13, step counts from
//! 1 to 2^20. When the loosest setting is already robust the cheapest setting for r figures
//! lies outside the search: the calibration says so with `at_bound = true`, and tables and
//! findings never present it as the cheapest setting.

use super::accuracy::{accuracy, Accuracy, Reference};
use super::run::{run, time_ftm, RunResult, Setting, Timing};
use crate::api::ApiError;
use crate::floquet::Scheme;
use crate::integrators::{LinearOde, Method};
use serde::Serialize;

/// Loosest and tightest tolerances searched (the loosest is the API's largest).
const TOL_LOOSE: f64 = crate::api::TOL_MAX;
const TOL_TIGHT: f64 = 1e-13;
/// Smallest and largest step counts searched.
const STEPS_MIN: f64 = 1.0;
const STEPS_MAX: f64 = 1_048_576.0;
/// Grid points per decade (tolerances) / per doubling (steps), and the robustness window.
const PER_DECADE: f64 = 4.0;
const WINDOW: usize = 8;

/// One tried setting.
#[derive(Clone, Debug, Serialize)]
pub struct Try {
    pub setting: Setting,
    pub figures: Option<u32>,
    pub error: Option<String>,
}

/// A calibrated run.
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    pub method: &'static str,
    pub scheme: &'static str,
    pub target_figures: u32,
    pub setting: Setting,
    /// Figures reached at the calibrated setting.
    pub figures: u32,
    /// The setting is the loosest of the search (tol 1, or 1 step) and already robust: the
    /// cheapest setting for the target lies beyond the search, so this is not it.
    pub at_bound: bool,
    pub accuracy: Accuracy,
    pub run: RunResult,
    pub timing: Timing,
    /// Every setting tried, in order.
    pub tries: Vec<Try>,
}

struct Search<'a> {
    rotor: &'a mut dyn LinearOde,
    method: Method,
    scheme: Scheme,
    reference: &'a Reference,
    target: u32,
    tries: Vec<Try>,
}

impl Search<'_> {
    fn figures(&mut self, s: Setting) -> Option<(u32, RunResult, Accuracy)> {
        match run(self.rotor, self.method, self.scheme, s) {
            Ok(r) => {
                let a = accuracy(&r.exponents, &r.multipliers, &r.phi, self.reference);
                self.tries.push(Try { setting: s, figures: Some(a.min_figures), error: None });
                Some((a.min_figures, r, a))
            }
            Err(e) => {
                self.tries.push(Try { setting: s, figures: None, error: Some(e.to_string()) });
                None
            }
        }
    }
    /// Reaches the target; a setting already tried is not run again.
    fn passes(&mut self, s: Setting) -> bool {
        if let Some(t) = self.tries.iter().find(|t| t.setting == s) {
            return t.figures.is_some_and(|f| f >= self.target);
        }
        matches!(self.figures(s), Some((f, _, _)) if f >= self.target)
    }
    /// `s` passes and so do the eight points of its own grid over the next two decades
    /// (tolerances down to tol/100, or step counts up to 4K), tried loosest first; as in
    /// the scan, points beyond the tight end of the search (1e-13, 2^20 steps) are not run.
    fn robust(&mut self, s: Setting) -> bool {
        if !self.passes(s) {
            return false;
        }
        (1..=WINDOW).all(|k| {
            let t = match s {
                Setting::Tol(t) => Setting::Tol(t * 10f64.powf(-(k as f64) / PER_DECADE)),
                Setting::Steps(n) => Setting::Steps((n as f64 * 2f64.powf(k as f64 / PER_DECADE)).round() as u64),
            };
            let beyond = match t {
                Setting::Tol(x) => x < TOL_TIGHT * (1.0 - 1e-9),
                Setting::Steps(n) => n as f64 > STEPS_MAX,
            };
            t == s || beyond || self.passes(t)
        })
    }
}

/// Calibrate `method` in `scheme` on `rotor` (its evaluation mode) for `target` figures.
///
/// # Errors
/// [`ApiError::Conflict`] when no setting in the searched range reaches the target.
pub fn calibrate(
    rotor: &mut dyn LinearOde,
    method: Method,
    scheme: Scheme,
    reference: &Reference,
    target: u32,
) -> Result<Calibration, ApiError> {
    let adaptive = method.is_adaptive();
    let grid: Vec<Setting> = if adaptive {
        let n = ((TOL_LOOSE / TOL_TIGHT).log10() * PER_DECADE).round() as i32;
        (0..=n).map(|k| Setting::Tol(TOL_LOOSE * 10f64.powf(-k as f64 / PER_DECADE))).collect()
    } else {
        let n = ((STEPS_MAX / STEPS_MIN).log2() * PER_DECADE).round() as i32;
        let mut v: Vec<u64> = (0..=n).map(|k| (STEPS_MIN * 2f64.powf(k as f64 / PER_DECADE)).round() as u64).collect();
        v.dedup();
        v.into_iter().map(Setting::Steps).collect()
    };
    let mut s = Search { rotor, method, scheme, reference, target, tries: Vec::new() };
    let mut pass: Vec<Option<bool>> = vec![None; grid.len()];
    let mut found = None;
    let mut i = 0;
    'scan: while i < grid.len() {
        let p = *pass[i].get_or_insert_with(|| s.passes(grid[i]));
        if !p {
            i += 1;
            continue;
        }
        for j in i + 1..(i + 1 + WINDOW).min(grid.len()) {
            let pj = *pass[j].get_or_insert_with(|| s.passes(grid[j]));
            if !pj {
                i = j + 1;
                continue 'scan;
            }
        }
        found = Some(i);
        break;
    }
    let Some(i) = found else {
        return Err(ApiError::Conflict(format!(
            "{method} in {} never reached {target} significant figures between {} and {}",
            crate::base::named::Named::name(scheme),
            grid[0].describe(),
            grid[grid.len() - 1].describe()
        )));
    };
    // Bisect between the robust grid point and the next looser one.
    let mut best = grid[i];
    if i > 0 {
        let mut loose = grid[i - 1];
        for _ in 0..6 {
            let mid = match (loose, best) {
                (Setting::Tol(a), Setting::Tol(b)) => Setting::Tol((a * b).sqrt()),
                (Setting::Steps(a), Setting::Steps(b)) => {
                    if b - a <= 1 {
                        break;
                    }
                    Setting::Steps((a + b) / 2)
                }
                _ => unreachable!("one grid has one kind of setting"),
            };
            if s.robust(mid) {
                best = mid;
            } else {
                loose = mid;
            }
        }
    }
    let (figures, result, acc) = s.figures(best).ok_or_else(|| ApiError::Conflict("calibrated run failed on repetition".into()))?;
    let timing = time_ftm(s.rotor, method, scheme, best)?;
    Ok(Calibration {
        method: method.name(),
        scheme: crate::base::named::Named::name(scheme),
        target_figures: target,
        setting: best,
        figures,
        at_bound: i == 0,
        accuracy: acc,
        run: result,
        timing,
        tries: s.tries,
    })
}
