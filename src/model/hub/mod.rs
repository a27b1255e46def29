//! The rotor on a moving hub (ground resonance, docs/ground_resonance.md): its parameters and
//! their conversion from SI units, the blades' linearised equations in their own axes, the
//! periodic A(ψ) of the whole rotor, and the frames in which it is constant.

pub mod body;
pub mod constant;
pub mod dimensional;
pub mod linear;
pub mod params;
pub mod plane;
pub mod presets;
pub mod system;

pub use constant::{coleman_quartic, constant_route, constant_system, constant_transition, deutsch, ColemanEstimate, ConstantRoute, ConstantSystem};
pub use linear::Local;
pub use dimensional::{Dimensional, OMEGA};
pub use params::{BladeMismatch, HubParams};
pub use body::{rotor_inertia, BodyRotor, SecondOrder};
pub use plane::PlaneRotor;
pub use system::HubRotor;
