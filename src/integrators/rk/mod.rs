//! One-step Runge-Kutta methods: the explicit kernel and driver (`erk`) with the pairs it runs, RK4, and DRKGS's Runge-Kutta-Gill.

pub mod dop853;
pub mod dopri5;
pub mod dverk;
pub mod erk;
pub mod rk4;
pub mod rkf45;
pub mod rkgill;
