//! One FTM run on a built rotor with a given method setting, timed as the study times
//! everything: by repetition until at least 50 ms have passed, reporting the median.

use crate::base::sort::sort_by;
use crate::api::{self, ApiError};
use crate::base::clock::now_seconds;
use crate::floquet::{self, Scheme};
use crate::integrators::{LinearOde, Method, Options, Stats};
use crate::floquet::spectrum::C64;
use serde::{Deserialize, Serialize};

/// A tolerance (adaptive methods) or a step count (fixed-step methods).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Setting {
    Tol(f64),
    Steps(u64),
}

/// Most steps of one study run: a study explores loose and tight settings alike, so the
/// bound is above the API's default; calibration and timing use the same.
pub const STUDY_MAX_STEPS: u64 = 2_000_000;

impl Setting {
    /// The integrator options of every study run (calibration, timing, tables) of
    /// `method` at this setting (a tolerance goes to the fields the method reads).
    pub fn options(self, method: Method) -> Options {
        match self {
            Setting::Tol(t) => Options { max_steps: STUDY_MAX_STEPS, ..Options::with_tol(method, t) },
            Setting::Steps(k) => Options { max_steps: STUDY_MAX_STEPS, fixed_steps: Some(k), ..Options::default() },
        }
    }
    pub fn describe(self) -> String {
        match self {
            Setting::Tol(t) => format!("tol {t:.3e}"),
            Setting::Steps(k) => format!("{k} steps"),
        }
    }
}

/// What one run gives.
#[derive(Clone, Debug, Serialize)]
pub struct RunResult {
    pub method: &'static str,
    pub scheme: &'static str,
    pub setting: Setting,
    pub exponents: Vec<C64>,
    pub multipliers: Vec<C64>,
    #[serde(skip)]
    pub phi: Vec<f64>,
    pub stats: Stats,
    /// Wall time of this single run.
    pub seconds: f64,
}

/// Integrate once and take the spectrum.
pub fn run(rotor: &mut dyn LinearOde, method: Method, scheme: Scheme, setting: Setting) -> Result<RunResult, ApiError> {
    let opts = setting.options(method);
    let f = floquet::ftm(rotor, method, scheme, &opts)?;
    let (exponents, multipliers) = api::spectrum(&f.phi, f.n)?;
    Ok(RunResult {
        method: method.name(),
        scheme: crate::base::named::Named::name(scheme),
        setting,
        exponents,
        multipliers,
        phi: f.phi,
        stats: f.stats,
        seconds: f.seconds,
    })
}

/// A timing by repetition.
#[derive(Clone, Debug, Serialize)]
pub struct Timing {
    /// Median wall time of one run, seconds.
    pub median_seconds: f64,
    /// Runs made.
    pub runs: usize,
    /// Total time spent, seconds.
    pub total_seconds: f64,
}

/// Minimum total time of a timing, seconds.
pub const MIN_TIMING_SECONDS: f64 = 0.05;

/// Shortest batch of a timing, seconds: browser clocks step by 0.1 ms (Chromium without
/// cross-origin isolation), so a batch of 4 ms is read to ±2.5 %.
pub const BATCH_SECONDS: f64 = 4e-3;

/// Time `f` by repetition until at least [`MIN_TIMING_SECONDS`] have passed (and at
/// least 3 batches). Runs are grouped into batches of at least [`BATCH_SECONDS`], the batch
/// size found by doubling (so a coarse clock that reads 0 for one run cannot make it
/// huge); the median is over batches.
pub fn time_repeated<E>(mut f: impl FnMut() -> Result<(), E>) -> Result<Timing, E> {
    let start = now_seconds();
    f()?;
    let mut runs = 1;
    let mut samples = Vec::new();
    let mut batch = 1usize;
    loop {
        let t0 = now_seconds();
        for _ in 0..batch {
            f()?;
        }
        runs += batch;
        let dt = now_seconds() - t0;
        if dt >= BATCH_SECONDS || batch >= 1 << 24 {
            samples.push(dt / batch as f64);
            break;
        }
        batch *= 2;
    }
    while now_seconds() - start < MIN_TIMING_SECONDS || samples.len() < 3 {
        let t0 = now_seconds();
        for _ in 0..batch {
            f()?;
        }
        samples.push((now_seconds() - t0) / batch as f64);
        runs += batch;
        if samples.len() > 100_000 {
            break;
        }
    }
    sort_by(&mut samples, |a, b| a.total_cmp(b));
    let median = samples[samples.len() / 2];
    Ok(Timing { median_seconds: median, runs, total_seconds: now_seconds() - start })
}

/// Median time of one FTM with this setting.
pub fn time_ftm(rotor: &mut dyn LinearOde, method: Method, scheme: Scheme, setting: Setting) -> Result<Timing, ApiError> {
    let opts = setting.options(method);
    time_repeated(|| floquet::ftm(rotor, method, scheme, &opts).map(|_| ()).map_err(ApiError::from))
}
