//! The run driver the methods share: the work bounds checked at every step, the run context
//! of the multistep and extrapolation packages, the fixed-step mode and the starting-step
//! heuristic.

use super::options::Options;
use super::system::{IntegrationError, OdeSystem, Stats};


/// Shared guard for every step loop: step and evaluation limits, the deadline, and
/// finiteness of the state. Called once per attempted step.
#[inline]
pub(crate) fn check_budget(
    stats: &Stats,
    opts: &Options,
    t: f64,
) -> Result<(), IntegrationError> {
    if stats.steps + stats.rejected >= opts.max_steps {
        return Err(IntegrationError::MaxSteps { max: opts.max_steps, t });
    }
    if stats.rhs_evaluations >= opts.max_rhs {
        return Err(IntegrationError::MaxEvaluations { max: opts.max_rhs, t });
    }
    // Reading the clock costs ~20 ns natively and more in wasm: check every 64 steps.
    if let Some(d) = opts.deadline {
        if (stats.steps + stats.rejected) % 64 == 0 && crate::base::clock::now_seconds() > d {
            return Err(IntegrationError::Deadline { t, steps: stats.steps });
        }
    }
    Ok(())
}

/// One integration from t0 to t1 as the multistep and extrapolation packages (DHPCG, DRKGS,
/// DREBS, DIFSUB, DE/STEP) and ABM4 run it inside their own loops: the interval and its
/// direction, the options, the statistics and the work bounds; DRKGS and DREBS also take
/// the reach-t1 test and the shared fixed-step mode from it.
pub(crate) struct Run<'o> {
    pub t0: f64,
    pub t1: f64,
    pub dir: f64,
    pub opts: &'o Options,
    pub stats: Stats,
}

impl<'o> Run<'o> {
    /// A run of a method whose propagated order is `order`.
    pub fn new(t0: f64, t1: f64, opts: &'o Options, order: u32) -> Self {
        Run { t0, t1, dir: (t1 - t0).signum(), opts, stats: Stats { last_order: order, ..Stats::default() } }
    }

    /// Nothing to integrate: t1 = t0.
    pub fn is_empty(&self) -> bool {
        self.t1 == self.t0
    }

    /// The work bounds at t ([`check_budget`]).
    pub fn budget(&self, t: f64) -> Result<(), IntegrationError> {
        check_budget(&self.stats, self.opts, t)
    }

    /// True when a span s (≥ 0) from t reaches or passes t1.
    pub fn reaches(&self, t: f64, span: f64) -> bool {
        (t + self.dir * span - self.t1) * self.dir >= 0.0
    }

    /// K fixed steps through [`run_fixed_steps`]; the statistics of the run.
    pub fn fixed_steps(
        mut self,
        k: u64,
        y: &mut [f64],
        step: impl FnMut(f64, f64, f64, &mut [f64]) -> u64,
    ) -> Result<Stats, IntegrationError> {
        run_fixed_steps(k, self.t0, self.t1, y, self.opts, &mut self.stats, step)?;
        Ok(self.stats)
    }
}

/// Drive K equal steps of (t1 − t0)/K with error control off (`Options::fixed_steps`), the
/// last one ending at t1 exactly. `step(t, h, tn, y)` advances y from t by h (h signed) to
/// the grid point tn and
/// returns the right-hand side evaluations it made. Budget and finiteness are checked as
/// in the adaptive loops.
pub(crate) fn run_fixed_steps(
    k: u64,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    opts: &Options,
    stats: &mut Stats,
    mut step: impl FnMut(f64, f64, f64, &mut [f64]) -> u64,
) -> Result<(), IntegrationError> {
    if k == 0 {
        return Err(IntegrationError::InvalidOption("steps must be at least 1".into()));
    }
    let h = (t1 - t0) / k as f64;
    let mut t = t0;
    for j in 0..k {
        check_budget(stats, opts, t)?;
        let tn = if j + 1 == k { t1 } else { t0 + (j + 1) as f64 * h };
        stats.rhs_evaluations += step(t, tn - t, tn, y);
        stats.accepted(tn, (tn - t).abs(), y)?;
        t = tn;
    }
    Ok(())
}

/// Systems shared by the methods' unit tests.
#[cfg(test)]
pub(crate) mod test_systems {
    use super::OdeSystem;

    /// y' = 0: every error estimate vanishes, so a step sequence shows the control rules.
    pub struct Still;
    impl OdeSystem for Still {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _y: &[f64], dy: &mut [f64]) {
            dy[0] = 0.0;
        }
    }
}

/// `Options::fixed_steps`, refusing zero: the K of adaptive methods run at fixed steps.
pub(crate) fn optional_steps(opts: &Options) -> Result<Option<u64>, IntegrationError> {
    match opts.fixed_steps {
        Some(0) => Err(IntegrationError::InvalidOption("steps must be at least 1".into())),
        other => Ok(other),
    }
}

/// The step count K of a fixed-step method (`name` for the message when it is missing).
pub(crate) fn required_steps(opts: &Options, name: &str) -> Result<u64, IntegrationError> {
    optional_steps(opts)?.ok_or_else(|| IntegrationError::InvalidOption(format!("{name} needs a step count (steps)")))
}

/// How [`initial_step`] measures: Hairer's HINIT or SciPy's `select_initial_step`.
#[derive(Clone, Copy)]
pub(crate) enum StartNorm {
    /// HINIT of DOPRI5 and DOP853: Euclidean norms (sums of squares), h1 exponent 1/IORD.
    Hairer { iord: i32 },
    /// SciPy: root-mean-square norms, h1 exponent 1/(p + 1) for an error estimate of
    /// order p; for the multistep codes whose packages choose no starting step of their
    /// own (ABM4, p = 4; DIFSUB's order-1 start, p = 1).
    Rms { order: i32 },
}

/// Hairer's starting-step heuristic (HNW I, II.4, "automatic selection of initial step
/// size"; the function HINIT of DOPRI5 and DOP853), costing one extra evaluation: with
/// sk = atol + rtol·|y0_i| and the norm of `how`, h = 0.01·‖y0‖/‖f0‖ (10⁻⁶ when either
/// squared norm is ≤ 1e-10), an explicit Euler step of h, d2 = ‖f1 − f0‖/h,
/// h1 = (0.01/max(d2, ‖f0‖))^(exponent) (max(10⁻⁶, 10⁻³h) when that maximum is ≤ 1e-15),
/// and the result min(100h, h1, h_max).
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    dir: f64,
    how: StartNorm,
    opts: &Options,
    y1: &mut [f64],
    f1: &mut [f64],
    stats: &mut Stats,
) -> f64 {
    let n = y0.len();
    let (per, exponent) = match how {
        StartNorm::Hairer { iord } => (1.0, 1.0 / iord as f64),
        StartNorm::Rms { order } => (1.0 / n as f64, 1.0 / (order as f64 + 1.0)),
    };
    let sc = |i: usize| opts.atol + opts.rtol * y0[i].abs();
    let (mut dny, mut dnf) = (0.0, 0.0);
    for i in 0..n {
        dny += (y0[i] / sc(i)).powi(2);
        dnf += (f0[i] / sc(i)).powi(2);
    }
    let (dny, dnf) = (dny * per, dnf * per);
    let mut h0 = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { (dny / dnf).sqrt() * 0.01 };
    h0 = h0.min(opts.h_max);
    for i in 0..n {
        y1[i] = y0[i] + dir * h0 * f0[i];
    }
    sys.rhs(t0 + dir * h0, y1, f1);
    stats.rhs_evaluations += 1;
    let mut d2 = 0.0;
    for i in 0..n {
        d2 += ((f1[i] - f0[i]) / sc(i)).powi(2);
    }
    let d2 = (d2 * per).sqrt() / h0;
    let d12 = d2.max(dnf.sqrt());
    let h1 = if d12 <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d12).powf(exponent) };
    (100.0 * h0).min(h1).min(opts.h_max)
}
