//! Integrators for y' = f(t, y), and for linear matrix systems X' = A(t) X.
//!
//! # Shape
//! * [`OdeSystem`]: the one trait a user implements for a general system.
//! * [`LinearOde`]: a linear system given by A(t). The adapters [`MatrixSystem`]
//!   (single pass: the N×m state X, one A(t) evaluation per stage for all m columns) and
//!   [`ColumnSystem`] (one column, one A(t) evaluation per stage) turn it into an
//!   [`OdeSystem`]. Methods that need A itself (Magnus, Hsu) override
//!   [`Integrator::integrate_linear`].
//! * [`Integrator`]: one method. Each method lives in its own file; [`Method`] names them
//!   all and [`integrate`] / [`integrate_linear`] dispatch by name.
//!
//! Every integration ends exactly at `t1`. Work buffers are allocated once per call to
//! `integrate`, never inside the step loop.

use std::fmt;

pub mod abm4;
pub(crate) mod dense;
pub mod dop853;
pub mod erk;
pub mod dopri5;
pub mod drebs;
pub mod dverk;
pub mod gauss6;
pub mod gear;
pub mod hamming;
pub mod hsu;
pub mod magnus;
pub mod rk4;
pub mod rkf45;
pub mod rkgill;
pub mod shampine_gordon;

use serde::{Deserialize, Serialize};

/// A system y' = f(t, y) of fixed dimension.
pub trait OdeSystem {
    /// Number of components of y.
    fn dim(&self) -> usize;
    /// Write f(t, y) into `dy` (both of length `dim()`).
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

/// A linear system X' = A(t) X with an N×N matrix A(t), applied to N×m states stored
/// row-major (row i of X is `x[i*m .. (i+1)*m]`).
pub trait LinearOde {
    /// N, the order of A.
    fn dim(&self) -> usize;
    /// Evaluate A(t) into the system's own buffer (one "A evaluation").
    fn eval_a(&mut self, t: f64);
    /// y = A x for the most recently evaluated A; x and y are N×m row-major.
    fn apply(&self, x: &[f64], y: &mut [f64], m: usize);
    /// Copy the most recently evaluated A into `out` as a dense row-major N×N matrix.
    fn dense_a(&self, out: &mut [f64]);
    /// Number of A(t) evaluations made so far.
    fn a_evaluations(&self) -> u64;
    /// `Some(b)` when A(t) is block-diagonal with b×b blocks at every t (uncoupled
    /// subsystems, e.g. the blades of a rotor); the FTM engine's block scheme needs it.
    fn block_size(&self) -> Option<usize> {
        None
    }
    /// `Some` when the system is isotropic under a blade passage (equal, equally spaced
    /// blades): A(t + 2π/n) = S A(t) Sᵀ with S the shift of [`Passage`]; the FTM engine's
    /// cyclic schemes need it.
    fn passage(&self) -> Option<Passage> {
        None
    }
}

/// The symmetry of an isotropic rotor under one blade passage T = 2π/`blades`: the state
/// is `blades` blocks of `block` states followed by `fixed` states (the inflow's), and
/// A(t + T) = S A(t) Sᵀ with S the shift (S x)_k = x_{k+1 mod n} of the blade blocks, the
/// fixed states unchanged (docs/numerics.md, "Floquet over one blade passage").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Passage {
    pub blades: usize,
    pub block: usize,
    pub fixed: usize,
}

/// Single-pass adapter: the state is the whole N×m matrix X (row-major), so one A(t)
/// evaluation serves every column. Never forms I⊗A.
pub struct MatrixSystem<'a, L: LinearOde + ?Sized> {
    pub sys: &'a mut L,
    pub m: usize,
}

impl<L: LinearOde + ?Sized> OdeSystem for MatrixSystem<'_, L> {
    fn dim(&self) -> usize {
        self.sys.dim() * self.m
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.sys.eval_a(t);
        self.sys.apply(y, dy, self.m);
    }
}

/// N-pass adapter: one column x' = A(t) x; A(t) is evaluated at every right-hand side.
pub struct ColumnSystem<'a, L: LinearOde + ?Sized> {
    pub sys: &'a mut L,
}

impl<L: LinearOde + ?Sized> OdeSystem for ColumnSystem<'_, L> {
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.sys.eval_a(t);
        self.sys.apply(y, dy, 1);
    }
}

/// Options shared by every method. Each method declares the ones it reads
/// ([`MethodInfo::reads`]); setting one it does not read is an error ([`check_options`]).
#[derive(Clone, Debug)]
pub struct Options {
    /// Relative tolerance of adaptive methods.
    pub rtol: f64,
    /// Absolute tolerance of adaptive methods.
    pub atol: f64,
    /// Initial step; `None` lets the method choose as its package did.
    pub h_init: Option<f64>,
    /// Smallest step allowed before giving up with [`IntegrationError::StepTooSmall`].
    pub h_min: f64,
    /// Largest step allowed.
    pub h_max: f64,
    /// Accepted plus rejected steps allowed in one call.
    pub max_steps: u64,
    /// Right-hand side evaluations allowed in one call.
    pub max_rhs: u64,
    /// Step count K (h = (t1 − t0)/K). Fixed-step methods require it; adaptive methods,
    /// when it is set, take K equal steps with their error control switched off (this is
    /// how the convergence-order tests and `--steps` drive them).
    pub fixed_steps: Option<u64>,
    /// Per-component error weights, for packages that take them (DHPCG, DRKGS).
    pub weights: Option<Vec<f64>>,
    /// Highest order, for methods with a selectable one (extrapolation, variable order).
    pub max_order: Option<usize>,
    /// Wall-clock deadline as a [`crate::clock::now_seconds`] value.
    pub deadline: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 1_000_000,
            max_rhs: 50_000_000,
            fixed_steps: None,
            weights: None,
            max_order: None,
            deadline: None,
        }
    }
}

/// What an integration did. Read back with absent counts as zero (files written before a
/// count existed still load).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Right-hand side evaluations f(t, y) (for matrix methods: A·X products).
    pub rhs_evaluations: u64,
    /// A(t) evaluations (filled by the FTM engine from the system's counter).
    pub a_evaluations: u64,
    /// Step halvings (DHPCG, DRKGS, DREBS).
    pub halvings: u64,
    /// Step doublings (DHPCG, DRKGS).
    pub doublings: u64,
    /// Changes of order (variable-order methods).
    pub order_changes: u64,
    /// Order used on the last step.
    pub last_order: u32,
    /// Size of the last accepted step.
    pub last_step: f64,
}

impl Stats {
    /// Book an accepted step of size `h` ending at `t` with state `y`: one more step, the
    /// last step size, and [`IntegrationError::NonFinite`] if `y` holds a NaN or infinity.
    pub(crate) fn accepted(&mut self, t: f64, h: f64, y: &[f64]) -> Result<(), IntegrationError> {
        self.steps += 1;
        self.last_step = h;
        if all_finite(y) {
            Ok(())
        } else {
            Err(IntegrationError::NonFinite { t, step: self.steps })
        }
    }

    /// Add another run's counts (N-pass sums over columns); last_* take the other's.
    pub fn accumulate(&mut self, o: &Stats) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evaluations += o.rhs_evaluations;
        self.a_evaluations += o.a_evaluations;
        self.halvings += o.halvings;
        self.doublings += o.doublings;
        self.order_changes += o.order_changes;
        self.last_order = o.last_order;
        self.last_step = o.last_step;
    }
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    #[error("maximum number of steps ({max}) reached at t = {t}")]
    MaxSteps { max: u64, t: f64 },
    #[error("maximum number of right-hand side evaluations ({max}) reached at t = {t}")]
    MaxEvaluations { max: u64, t: f64 },
    /// `rule` is the method's own stopping rule, stated in the message.
    #[error("step size {h:e} too small at t = {t}: {rule} (the tolerance is too tight for this method or the problem too stiff)")]
    StepTooSmall { t: f64, h: f64, rule: &'static str },
    #[error("non-finite value (NaN or infinity) appeared at step {step}, t = {t}")]
    NonFinite { t: f64, step: u64 },
    #[error("wall-clock budget exhausted at t = {t} after {steps} steps")]
    Deadline { t: f64, steps: u64 },
    #[error("invalid integrator option: {0}")]
    InvalidOption(String),
}

/// One integration method.
pub trait Integrator {
    /// Integrate y from `t0` to exactly `t1`, in place.
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError>;

    /// Integrate X' = A(t) X for an N×m row-major state X, in place. The default wraps
    /// the system in [`MatrixSystem`], so A(t) is evaluated once per stage for all columns.
    fn integrate_linear<L: LinearOde + ?Sized>(
        &mut self,
        sys: &mut L,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        m: usize,
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let mut ms = MatrixSystem { sys, m };
        self.integrate(&mut ms, t0, t1, x, opts)
    }
}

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
        if (stats.steps + stats.rejected) % 64 == 0 && crate::clock::now_seconds() > d {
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

/// True when every component is finite.
#[inline]
pub(crate) fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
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

/// Every method reachable by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Classic fourth-order Runge-Kutta, fixed step.
    Rk4,
    /// Dormand-Prince 5(4) with Hairer's step control.
    Dopri5,
    /// Hamming's modified predictor-corrector as IBM SSP DHPCG.
    Hamming,
    /// Adams-Bashforth-Moulton 4 (PECE), RK4 start.
    Abm4,
    /// Gear's DIFSUB, Adams orders 1-7 with functional iteration.
    Gear,
    /// Gear's DIFSUB, BDF orders 1-6 with Newton iteration.
    GearBdf,
    /// Shampine-Gordon DE/STEP, variable-order Adams PECE 1-12.
    ShampineGordon,
    /// Hsu's method (piecewise-constant A, product of exponentials). Linear only.
    Hsu,
    /// Magnus, order 4 (2 Gauss points). Linear only.
    Magnus4,
    /// Magnus, order 6 (3 Gauss points). Linear only.
    Magnus6,
    /// Gauss-Legendre collocation, order 6, one linear solve per step. Linear only.
    Gauss6,
    /// Runge-Kutta-Gill with step doubling, as IBM SSP DRKGS.
    RungeKuttaGill,
    /// Runge-Kutta-Fehlberg 4(5), as Watts & Shampine's RKF45.
    Rkf45,
    /// Verner 6(5), as Hull-Enright-Jackson DVERK.
    Dverk,
    /// Dormand-Prince 8(5,3) with Hairer's DOP853 step control.
    Dop853,
    /// Bulirsch-Stoer extrapolation as IMSL DREBS, the paper's "O(h^4)" setting (JM = 1).
    Drebs4,
    /// Bulirsch-Stoer extrapolation as IMSL DREBS, the paper's "O(h^8)" setting (JM = 3).
    Drebs8,
}

/// Facts about a method, for listings and for choosing options.
#[derive(Clone, Debug, Serialize)]
pub struct MethodInfo {
    pub name: &'static str,
    pub family: &'static str,
    /// Order as the literature writes it ("5(4)", "1-12").
    pub order: &'static str,
    /// Order of global convergence at fixed steps (the propagated solution; for
    /// variable-order methods, at `Options::max_order` or its default).
    pub convergence_order: u32,
    /// True when the method controls its own step from a tolerance.
    pub adaptive: bool,
    /// True when the method needs A(t) itself (Magnus, Hsu, Gauss collocation): it can
    /// only integrate a [`LinearOde`], and its `integrate` returns
    /// [`IntegrationError::InvalidOption`].
    pub linear_only: bool,
    pub source: &'static str,
    /// The options of [`Options`] the method reads besides the work bounds; setting any
    /// other is refused ([`check_options`]).
    pub reads: &'static [Opt],
}

impl Method {
    /// Every method, in listing order.
    pub const ALL: &'static [Method] = &[
        Method::Rk4,
        Method::RungeKuttaGill,
        Method::Rkf45,
        Method::Dverk,
        Method::Hamming,
        Method::Abm4,
        Method::Drebs4,
        Method::Drebs8,
        Method::Gear,
        Method::GearBdf,
        Method::ShampineGordon,
        Method::Hsu,
        Method::Dopri5,
        Method::Dop853,
        Method::Magnus4,
        Method::Magnus6,
        Method::Gauss6,
    ];

    pub fn name(self) -> &'static str {
        self.info().name
    }

    pub fn is_adaptive(self) -> bool {
        self.info().adaptive
    }

    /// Look a method up by its name (case-insensitive).
    pub fn from_name(s: &str) -> Option<Method> {
        Method::ALL.iter().copied().find(|m| m.name().eq_ignore_ascii_case(s))
    }

    /// The list of names, for error messages.
    pub fn names() -> String {
        Method::ALL.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The one table of methods: each variant with its [`MethodInfo`] and the integrator that
/// runs it. It generates [`Method::info`], [`integrate`] and [`integrate_linear`].
macro_rules! method_table {
    ($($variant:ident => $info:path, $make:expr;)*) => {
        impl Method {
            /// The method's name, family, order, source and the options it reads.
            pub fn info(self) -> MethodInfo {
                match self {
                    $(Method::$variant => $info,)*
                }
            }
        }

        /// Integrate a general system with the named method.
        ///
        /// # Errors
        /// Besides the method's own: [`IntegrationError::InvalidOption`] when `opts` sets an
        /// option the method does not read ([`check_options`]).
        pub fn integrate<S: OdeSystem + ?Sized>(
            method: Method,
            sys: &mut S,
            t0: f64,
            t1: f64,
            y: &mut [f64],
            opts: &Options,
        ) -> Result<Stats, IntegrationError> {
            check_options(method, opts)?;
            match method {
                $(Method::$variant => $make.integrate(sys, t0, t1, y, opts),)*
            }
        }

        /// Integrate X' = A(t) X (N×m, row-major) with the named method.
        ///
        /// # Errors
        /// As [`integrate`].
        pub fn integrate_linear<L: LinearOde + ?Sized>(
            method: Method,
            sys: &mut L,
            t0: f64,
            t1: f64,
            x: &mut [f64],
            m: usize,
            opts: &Options,
        ) -> Result<Stats, IntegrationError> {
            check_options(method, opts)?;
            match method {
                $(Method::$variant => $make.integrate_linear(sys, t0, t1, x, m, opts),)*
            }
        }
    };
}

method_table! {
    Rk4 => rk4::INFO, rk4::Rk4;
    Dopri5 => dopri5::INFO, dopri5::Dopri5;
    Hamming => hamming::INFO, hamming::Hamming::default();
    Abm4 => abm4::INFO, abm4::Abm4;
    Gear => gear::INFO_ADAMS, gear::Gear::adams();
    GearBdf => gear::INFO_BDF, gear::Gear::bdf();
    ShampineGordon => shampine_gordon::INFO, shampine_gordon::ShampineGordon;
    Hsu => hsu::INFO, hsu::Hsu;
    Magnus4 => magnus::INFO4, magnus::Magnus4;
    Magnus6 => magnus::INFO6, magnus::Magnus6;
    Gauss6 => gauss6::INFO, gauss6::Gauss6;
    RungeKuttaGill => rkgill::INFO, rkgill::RungeKuttaGill;
    Rkf45 => rkf45::INFO, rkf45::Rkf45;
    Dverk => dverk::INFO, dverk::Dverk;
    Dop853 => dop853::INFO, dop853::Dop853;
    Drebs4 => drebs::INFO_4, drebs::BulirschStoer::order4();
    Drebs8 => drebs::INFO_8, drebs::BulirschStoer::order8();
}

/// An option of [`Options`] that some methods read and others do not. The work bounds
/// (`max_steps`, `max_rhs`, `deadline`) are read by every method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Opt {
    Rtol,
    Atol,
    HInit,
    HMin,
    HMax,
    FixedSteps,
    Weights,
    MaxOrder,
}

impl Opt {
    pub const ALL: [Opt; 8] = [Opt::Rtol, Opt::Atol, Opt::HInit, Opt::HMin, Opt::HMax, Opt::FixedSteps, Opt::Weights, Opt::MaxOrder];

    /// The field's name in [`Options`].
    pub fn name(self) -> &'static str {
        match self {
            Opt::Rtol => "rtol",
            Opt::Atol => "atol",
            Opt::HInit => "h_init",
            Opt::HMin => "h_min",
            Opt::HMax => "h_max",
            Opt::FixedSteps => "fixed_steps",
            Opt::Weights => "weights",
            Opt::MaxOrder => "max_order",
        }
    }

    /// True when `opts` sets this option (it differs from [`Options::default`]).
    pub fn is_set(self, opts: &Options) -> bool {
        let d = Options::default();
        match self {
            Opt::Rtol => opts.rtol != d.rtol,
            Opt::Atol => opts.atol != d.atol,
            Opt::HInit => opts.h_init.is_some(),
            Opt::HMin => opts.h_min != d.h_min,
            Opt::HMax => opts.h_max != d.h_max,
            Opt::FixedSteps => opts.fixed_steps.is_some(),
            Opt::Weights => opts.weights.is_some(),
            Opt::MaxOrder => opts.max_order.is_some(),
        }
    }
}

/// Refuse an option the method does not read, naming both, instead of ignoring it (a
/// tolerance given to a method that reads another one would otherwise change nothing).
///
/// # Errors
/// [`IntegrationError::InvalidOption`] for the first option `opts` sets that `method`
/// does not read.
pub fn check_options(method: Method, opts: &Options) -> Result<(), IntegrationError> {
    let info = method.info();
    // At fixed steps an adaptive method takes K equal steps with its control off: only the
    // step count (and, for the variable-order codes, the order) is read.
    if opts.fixed_steps.is_some() && info.adaptive {
        for o in [Opt::Rtol, Opt::Atol, Opt::HInit, Opt::HMin, Opt::HMax, Opt::Weights] {
            if o.is_set(opts) {
                return Err(IntegrationError::InvalidOption(format!(
                    "{} with fixed_steps takes K equal steps with its step control off and does not read {}",
                    info.name,
                    o.name()
                )));
            }
        }
    }
    for o in Opt::ALL {
        if o.is_set(opts) && !info.reads.contains(&o) {
            let reads: Vec<&str> = info.reads.iter().map(|r| r.name()).collect();
            return Err(IntegrationError::InvalidOption(format!(
                "{} does not read {} (it reads {}, and the work bounds max_steps, max_rhs, deadline)",
                info.name,
                o.name(),
                if reads.is_empty() { "none of the others".to_string() } else { reads.join(", ") }
            )));
        }
    }
    Ok(())
}

impl Options {
    /// Default options with the tolerance `tol` in the fields `method` reads (rtol, atol or
    /// both), the others left unset.
    pub fn with_tol(method: Method, tol: f64) -> Options {
        let reads = method.info().reads;
        let d = Options::default();
        Options {
            rtol: if reads.contains(&Opt::Rtol) { tol } else { d.rtol },
            atol: if reads.contains(&Opt::Atol) { tol } else { d.atol },
            ..d
        }
    }
}
