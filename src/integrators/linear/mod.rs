//! Methods for linear systems only, which need A(t) itself (Magnus, Hsu, Gauss collocation), and the small dense matrix kernels they share.

pub(crate) mod dense;
pub mod gauss6;
pub mod hsu;
pub mod magnus;
