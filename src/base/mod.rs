//! What every room uses: the clock (wall time natively and in the browser, and an injected
//! clock for tests), values chosen by name and one shared stable sort.

pub mod clock;
pub mod named;
pub mod sort;
