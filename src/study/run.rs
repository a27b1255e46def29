//! One FTM run on a built rotor with a given method setting, timed as the study times
//! everything: by repetition until at least 50 ms have passed, reporting the median.

use crate::api::{self, ApiError};
use crate::clock::now_seconds;
use crate::floquet::{self, Scheme};
use crate::integrators::{Method, Options, Stats};
use crate::model::Rotor;
use crate::stability::C64;
use serde::Serialize;

/// A tolerance (adaptive methods) or a step count (fixed-step methods).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Setting {
    Tol(f64),
    Steps(u64),
}

impl Setting {
    pub fn options(self) -> Options {
        match self {
            Setting::Tol(t) => Options { rtol: t, atol: t, ..Options::default() },
            Setting::Steps(k) => Options { fixed_steps: Some(k), ..Options::default() },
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
pub fn run(rotor: &mut Rotor, method: Method, scheme: Scheme, setting: Setting) -> Result<RunResult, ApiError> {
    let mut opts = setting.options();
    // Bounded work: a study explores loose and tight settings alike.
    opts.max_steps = 2_000_000;
    let f = floquet::ftm(rotor, method, scheme, &opts)?;
    let (exponents, multipliers) = api::spectrum(&f.phi, f.n)?;
    Ok(RunResult {
        method: method.name(),
        scheme: crate::named::Named::name(scheme),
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

/// Time `f` by repetition until at least [`MIN_TIMING_SECONDS`] have passed (and at
/// least 3 runs). Runs shorter than 1 ms are grouped into batches of at least 1 ms, so
/// that coarse browser clocks still give a per-run figure; the median is over batches.
pub fn time_repeated<E>(mut f: impl FnMut() -> Result<(), E>) -> Result<Timing, E> {
    let start = now_seconds();
    // The batch size is found by doubling until a batch takes 1 ms. (Deriving it from one
    // first run fails under a coarse clock: a run shorter than the clock's tick measures 0
    // and gave the largest batch, 10^6 runs, which took minutes in a browser worker.)
    let mut batch = 1usize;
    let mut runs = 0;
    loop {
        let t0 = now_seconds();
        for _ in 0..batch {
            f()?;
        }
        runs += batch;
        if now_seconds() - t0 >= 1e-3 || batch >= 1_000_000 {
            break;
        }
        batch *= 2;
    }
    let mut samples = Vec::new();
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
    samples.sort_by(|a, b| a.total_cmp(b));
    let median = samples[samples.len() / 2];
    Ok(Timing { median_seconds: median, runs, total_seconds: now_seconds() - start })
}

/// Median time of one FTM with this setting.
pub fn time_ftm(rotor: &mut Rotor, method: Method, scheme: Scheme, setting: Setting) -> Result<Timing, ApiError> {
    let opts = setting.options();
    time_repeated(|| floquet::ftm(rotor, method, scheme, &opts).map(|_| ()).map_err(ApiError::from))
}
