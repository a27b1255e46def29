//! Extrapolation: DREBS (Gragg-Bulirsch-Stoer).

pub mod drebs;
