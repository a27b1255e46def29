//! What is computed from many reports: the time response to a disturbance ([`response`]) and
//! the study (calibration, the paper's tables and figures, sweeps, map chunks; [`study`]).

pub mod response;
pub mod study;
