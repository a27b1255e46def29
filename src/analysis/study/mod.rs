//! The paper's study, automated: reference values, significant figures, tolerance
//! calibration, timing and the time model, Tables 2-5 and Figures 1-4, work-precision
//! data, parameter sweeps and the coverage of the exponents' error estimates. The CLI (`floquet-lab study …`) and the page both call it.

pub mod accuracy;
pub mod calibrate;
pub mod coupled;
pub mod coverage;
pub mod hub;
pub mod paper;
pub mod map;
pub mod run;
pub mod sweep;
pub mod tables;
pub mod timemodel;

pub use accuracy::{accuracy, reference, significant_figures, Accuracy, Reference};
pub use calibrate::{calibrate, Calibration};
pub use run::{Setting, Timing};
