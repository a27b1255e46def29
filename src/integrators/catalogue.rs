//! The catalogue of methods: every method by name ([`Method`]), its facts, and the one
//! dispatch from a name to the integrator that runs it ([`integrate`], [`integrate_linear`]),
//! refusing an option the method does not read ([`check_options`]).

use std::fmt;

use super::extrapolation::drebs;
use super::linear::{gauss6, hsu, magnus};
use super::multistep::{abm4, gear, hamming, shampine_gordon};
use super::options::{MethodInfo, Opt, Options};
use super::rk::{dop853, dopri5, dverk, rk4, rkf45, rkgill};
use super::system::{IntegrationError, Integrator, LinearOde, OdeSystem, Stats};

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

        /// Integrate X' = A(t) X (N×m, row-major) with the named method. The system is a
        /// trait object so that each method is compiled once, not once per system type.
        ///
        /// # Errors
        /// As [`integrate`].
        pub fn integrate_linear(
            method: Method,
            sys: &mut dyn LinearOde,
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

