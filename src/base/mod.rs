//! What every room uses: the clock (wall time natively and in the browser, and an injected
//! clock for tests) and values chosen by name.

pub mod clock;
pub mod named;
