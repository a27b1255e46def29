//! The systems every method integrates: a general y' = f(t, y) ([`OdeSystem`]) and a linear
//! X' = A(t) X ([`LinearOde`]) with its single-pass and N-pass adapters; one method's trait
//! ([`Integrator`]), what an integration did ([`Stats`]) and why it stopped early
//! ([`IntegrationError`]).

use super::options::Options;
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

/// Single-pass adapter (and N-pass's, one column at a time with m = 1): the state is the
/// whole N×m matrix X (row-major), so one A(t) evaluation serves every column. Never forms I⊗A. A(t) is evaluated only when t differs
/// from the last right-hand side's: stages at the same time (RK4's two midpoints, DOPRI5's
/// last stage and its first-same-as-last) share one evaluation, the arithmetic unchanged.
pub struct MatrixSystem<'a, L: LinearOde + ?Sized> {
    pub sys: &'a mut L,
    pub m: usize,
    /// The time A was last evaluated at, by this adapter (None: not yet). Private: the
    /// adapter alone may evaluate A while it holds the system.
    at: Option<f64>,
}

impl<'a, L: LinearOde + ?Sized> MatrixSystem<'a, L> {
    pub fn new(sys: &'a mut L, m: usize) -> Self {
        MatrixSystem { sys, m, at: None }
    }
}

impl<L: LinearOde + ?Sized> OdeSystem for MatrixSystem<'_, L> {
    fn dim(&self) -> usize {
        self.sys.dim() * self.m
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        if self.at != Some(t) {
            self.sys.eval_a(t);
            self.at = Some(t);
        }
        self.sys.apply(y, dy, self.m);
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
    /// the system in [`MatrixSystem`], so A(t) is evaluated once per stage time for all columns.
    fn integrate_linear<L: LinearOde + ?Sized>(
        &mut self,
        sys: &mut L,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        m: usize,
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let mut ms = MatrixSystem::new(sys, m);
        self.integrate(&mut ms, t0, t1, x, opts)
    }
}

/// True when every component is finite.
#[inline]
pub(crate) fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
}
