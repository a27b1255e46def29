//! The error estimate of a report's exponents: the companion FTM of the same rotor at a
//! looser setting ([`crate::floquet::estimate`]), plus the trim's bound and rounding.

use crate::bound::ExponentBound;
use crate::floquet::estimate::{companion_tol, differences, seen_by_all, shared, step_companions, Companion};
use crate::floquet::spectrum::C64;
use crate::floquet::verdict::{ModeError, Setting};
use crate::floquet;
use crate::integrators::{LinearOde, Method, Options, Stats};
use std::f64::consts::TAU;
use serde::Serialize;

use super::config::{FtmConfig, DEFAULT_TOL, STEPS_MAX, TOL_MAX, TOL_MIN};
use super::exponents::ftm_spectrum;

/// The rounding floor of an exponent's estimate, per unit of 1 + |η|: two tight FTMs by
/// independent methods (DOP853 at tol 1e-13 against Magnus 6 at 2048 steps and Gauss 6 at
/// 4096) differ by up to 2.1e-13 (1 + |η|) in the exponents of the presets, most in the
/// strongly damped inflow modes (docs/numerics.md §11).
pub const ROUNDING: f64 = 1024.0 * f64::EPSILON;

/// What each exponent's error is estimated to be, and how.
#[derive(Clone, Debug, Serialize)]
pub struct ErrorEstimate {
    /// The companion FTMs' settings: a tolerance 10× looser (tol/10 above 0.1), or half
    /// the steps per passage (twice as many where there is one) of a fixed-step run and of
    /// DHPCG's and DRKGS's accepted steps (DHPCG has both).
    pub companions: Vec<Companion>,
    /// Per exponent of the report, in its order: the estimate of |η − η_exact| modulo i,
    /// the sum of the three parts below.
    pub exponents: Vec<f64>,
    /// Per exponent: |η − η_companion| modulo i, the nearest of the companion's matched, at
    /// least a tenth of the FTM's error as the other exponents see it ([`seen_by_all`]),
    /// raised to the largest among exponents whose error discs overlap ([`shared`]).
    pub integration: Vec<f64>,
    /// The trim's first-order bound on the exponents' error (its largest), added to each;
    /// null where the trim has no bound (then it is solved to the tightest, 1e-12).
    pub trim: Option<f64>,
    /// Per exponent: rounding, [`ROUNDING`] (1 + |η|).
    pub rounding: Vec<f64>,
    /// The companion's counts (its time in `seconds`).
    pub stats: Stats,
    pub seconds: f64,
}

impl ErrorEstimate {
    /// The two parts the verdict weighs for the exponent at `i`.
    pub fn part(&self, i: usize) -> ModeError {
        ModeError { integration: self.integration[i], fixed: self.trim.unwrap_or(0.0) + self.rounding[i] }
    }
}

/// The setting of `cfg` as the verdict's advice reads it; `run`: the FTM's counts (DHPCG's
/// and DRKGS's advice is more steps than they took, [`Setting::Capped`]).
pub fn setting(cfg: &FtmConfig, run: &floquet::Ftm) -> Setting {
    let order = cfg.method.info().convergence_order;
    match (cfg.options().fixed_steps, cfg.method) {
        (Some(steps), _) => Setting::Steps { steps, order, max: STEPS_MAX },
        (None, Method::Hamming | Method::RungeKuttaGill) => {
            let per_rev = (run.stats.steps / integrations(cfg, run)).max(1) * passages(cfg);
            Setting::Capped { steps: per_rev, order, max: STEPS_MAX }
        }
        (None, _) => Setting::Tol { tol: cfg.tol.unwrap_or(DEFAULT_TOL), min: TOL_MIN },
    }
}

/// The integrations an FTM's counts add up: N for the N-pass schemes, else one.
fn integrations(cfg: &FtmConfig, run: &floquet::Ftm) -> u64 {
    if matches!(cfg.scheme, floquet::Scheme::NPass | floquet::Scheme::CyclicNPass) {
        run.n as u64
    } else {
        1
    }
}

/// The companions a run needs: each group's first setting that succeeds is used (the
/// looser one, then one tighter), and every group is computed; an exponent's estimate is
/// the largest difference over the groups.
///
/// DHPCG and DRKGS never step above their h0 (`h_init`, default a sixteenth of the
/// interval) and change their step only by halving and doubling, so a tolerance 10×
/// looser often takes the very same steps (at a loose tolerance, all of h0) and differs in
/// nothing: their companion takes half their accepted steps, equal, with the control off
/// (`run` is the run's counts over `integrations` integrations, N for the N-pass schemes).
/// DHPCG's error also comes from its start (Ralston steps from h0 halved until they pass)
/// and equal steps miss it, so DHPCG has a second companion, the tolerance 10× looser with
/// h0 doubled (docs/numerics.md §11 measures both).
fn companions(cfg: &FtmConfig, run: &Stats, integrations: u64) -> Vec<[Companion; 2]> {
    let tol = cfg.tol.unwrap_or(DEFAULT_TOL);
    let first = companion_tol(tol, TOL_MAX);
    // Looser first, then tol/10; above 0.1 the first is tol/10 already and stands alone.
    let tols = [Companion::Tol(first), Companion::Tol(if first > tol { companion_tol(tol, 0.0).max(TOL_MIN) } else { first })];
    match (cfg.options().fixed_steps, cfg.method) {
        (Some(k), _) => vec![step_companions(k, passages(cfg))],
        (None, Method::RungeKuttaGill) => vec![halved(cfg, run, integrations)],
        (None, Method::Hamming) => vec![halved(cfg, run, integrations), tols],
        (None, _) => vec![tols],
    }
}

/// Whether a companion did the very work of the run (then, deterministic, it computed the
/// same numbers and its difference is 0 whatever the run's error).
fn same_work(a: &Stats, b: &Stats) -> bool {
    a.steps == b.steps && a.rejected == b.rejected && a.rhs_evaluations == b.rhs_evaluations && a.last_step == b.last_step
}

/// The fixed-step companions of a run's own accepted steps: half of them per passage (or
/// twice where there is one).
fn halved(cfg: &FtmConfig, run: &Stats, integrations: u64) -> [Companion; 2] {
    step_companions((run.steps / integrations.max(1)).max(1) * passages(cfg), passages(cfg))
}

/// The passages a revolution is integrated in: the blades for a cyclic scheme, else one.
fn passages(cfg: &FtmConfig) -> u64 {
    if cfg.scheme.is_cyclic() {
        cfg.blades as u64
    } else {
        1
    }
}

/// The integrator options of a companion: `opts` (work bounds, deadline) with its setting;
/// DHPCG's looser companion doubles h0 (at most the interval), the step it never exceeds.
fn companion_options(cfg: &FtmConfig, c: Companion, opts: &Options) -> Options {
    match c {
        Companion::Steps(k) => Options { fixed_steps: Some(k), rtol: Options::default().rtol, atol: Options::default().atol, h_init: None, ..opts.clone() },
        Companion::Tol(t) => {
            let o = Options::with_tol(cfg.method, t);
            let interval = if cfg.scheme.is_cyclic() { TAU / cfg.blades as f64 } else { TAU };
            let looser = cfg.method == Method::Hamming && t > cfg.tol.unwrap_or(DEFAULT_TOL);
            let h_init = if looser { Some((2.0 * opts.h_init.unwrap_or(interval / 16.0)).min(interval)) } else { opts.h_init };
            Options { rtol: o.rtol, atol: o.atol, h_init, ..opts.clone() }
        }
    }
}

/// The companion FTM of one group: its setting, exponents and counts, or why none.
fn companion_of(cfg: &FtmConfig, rotor: &mut dyn LinearOde, group: [Companion; 2], opts: &Options) -> Result<(Companion, Vec<C64>, floquet::Ftm), String> {
    let mut why = Vec::new();
    for c in group {
        let o = companion_options(cfg, c, opts);
        match floquet::ftm(rotor, cfg.method, cfg.scheme, &o) {
            Ok(ftm) => match ftm_spectrum(&ftm) {
                Ok(s) => return Ok((c, s.0, ftm)),
                Err(e) => why.push(format!("the companion at {} has no spectrum: {e}", c)),
            },
            Err(e) => why.push(format!("the companion at {} failed: {e}", c)),
        }
    }
    Err(why.join("; "))
}

/// The estimate for the report's `exponents` of `rotor`, computed with `opts` (the run's
/// work bounds and deadline). Err: why there is none (a group's companions all failed).
pub fn estimate(cfg: &FtmConfig, rotor: &mut dyn LinearOde, run: &floquet::Ftm, exponents: &[C64], bound: Option<&ExponentBound>, opts: &Options) -> Result<ErrorEstimate, String> {
    let integrations = integrations(cfg, run);
    let mut used = Vec::new();
    let mut stats = Stats::default();
    let mut seconds = 0.0;
    let mut worst = vec![0.0f64; exponents.len()];
    let taken = halved(cfg, &run.stats, integrations);
    for group in companions(cfg, &run.stats, integrations) {
        let (mut c, mut other, mut ftm) = companion_of(cfg, rotor, group, opts)?;
        if same_work(&ftm.stats, &run.stats) {
            // The same steps as the run (its step was bounded by something else than the
            // tolerance: h_max, the interval): the same numbers, blind. Half its steps.
            (c, other, ftm) = companion_of(cfg, rotor, taken, opts)?;
        }
        for (w, d) in worst.iter_mut().zip(differences(exponents, &other)) {
            *w = w.max(d);
        }
        used.push(c);
        stats.accumulate(&ftm.stats);
        seconds += ftm.seconds;
    }
    let integration = shared(exponents, &seen_by_all(exponents, &worst));
    let trim = bound.map(|b| b.bound);
    let rounding: Vec<f64> = exponents.iter().map(|e| ROUNDING * (1.0 + e.re.hypot(e.im))).collect();
    let total = integration.iter().zip(&rounding).map(|(i, r)| i + r + trim.unwrap_or(0.0)).collect();
    Ok(ErrorEstimate { companions: used, exponents: total, integration, trim, rounding, stats, seconds })
}
