//! The options every method takes ([`Options`]), the ones some methods read and others do
//! not ([`Opt`]), and the facts each method states about itself ([`MethodInfo`]).

use serde::Serialize;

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
    /// Wall-clock deadline as a [`crate::base::clock::now_seconds`] value.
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
