//! Integrators for y' = f(t, y), and for linear matrix systems X' = A(t) X.
//!
//! # Shape
//! * [`OdeSystem`]: the one trait a user implements for a general system.
//! * [`LinearOde`]: a linear system given by A(t). The adapter [`MatrixSystem`]
//!   (the N×m state X, one A(t) evaluation per stage time for all m columns; N-pass runs
//!   each column with m = 1) turns it into an
//!   [`OdeSystem`]. Methods that need A itself (Magnus, Hsu) override
//!   [`Integrator::integrate_linear`].
//! * [`Integrator`]: one method. Each method lives in its own file; [`Method`] names them
//!   all and [`integrate`] / [`integrate_linear`] dispatch by name.
//!
//! Every integration ends exactly at `t1`. Work buffers are allocated once per call to
//! `integrate`, never inside the step loop.
//!
//! # Rooms
//! * [`system`]: the traits and what an integration reports; [`options`]: the options and
//!   each method's facts; [`driver`]: the work bounds, the run context and the step-start
//!   rules the methods share; [`catalogue`]: the methods by name and the dispatch.
//! * The methods by family: [`rk`] (one-step Runge-Kutta: the explicit kernel and its
//!   pairs, DRKGS), [`multistep`] (DHPCG, ABM4, DIFSUB, DE/STEP), [`extrapolation`] (DREBS),
//!   [`linear`] (Magnus, Hsu and Gauss collocation, which need A(t) itself).

pub mod catalogue;
pub mod driver;
pub mod extrapolation;
pub mod linear;
pub mod multistep;
pub mod options;
pub mod rk;
pub mod system;

pub use catalogue::{check_options, integrate, integrate_linear, Method};
pub(crate) use driver::{check_budget, initial_step, optional_steps, required_steps, run_fixed_steps, Run, StartNorm};
pub use options::{MethodInfo, Opt, Options};
pub(crate) use system::all_finite;
pub use system::{IntegrationError, Integrator, LinearOde, MatrixSystem, OdeSystem, Passage, Stats};
#[cfg(test)]
pub(crate) use driver::test_systems;
