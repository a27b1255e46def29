//! Reports for the rotor on a moving hub (`crate::model::hub`, docs/ground_resonance.md):
//! [`modes`] names each mode from its eigenvector over one revolution (fixed-frame and
//! rotating frequencies, energy shares of the multiblade and body components).

pub mod modes;
