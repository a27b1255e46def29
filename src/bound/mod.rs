//! A first-order bound on how far the trim's errors move the exponents (docs/trim.md).
//!
//! The rotor's exponents are, for uncoupled blades, those of one blade's linearisation
//! x′ = A(ψ) x about its orbit y*(ψ) at the trimmed controls x*. The trim delivers
//! ỹ = y* + e (shooting residual, integration error, Fourier truncation) at controls
//! x̃ = x* + δx, and A(ψ) itself from a series with entry error ε_s. To first order
//! (λ a simple multiplier of the monodromy M with right and left eigenvectors v, w)
//!
//! δη = (1/2π) ∫₀^{2π} ℓ(ψ)ᵀ δA(ψ) r(ψ) dψ / (wᵀv),  r = Φ(ψ) v,  ℓᵀ = wᵀ Φ(ψ)⁻¹,
//!
//! with δA = Σ_c ∂A/∂y_c e_c + ε_s (rows 3, 4) + (dA/dx) δx. This module evaluates the
//! three coefficients per exponent (Φ by RK4 over 32 steps, ∂A/∂y_c by differences of the
//! dual-number Jacobian, trapezoidal quadrature of the periodic integrand) and the bound
//!
//! |δη| ≤ S_orbit·e_max + S_series·ε_s + Σ_u |∂η/∂x_u| δx_u,
//!
//! the last from the trim's own derivatives of M in the controls.
//!
//! The rooms: [`terms`] (the bound and a trim's error terms), [`uncoupled`] and
//! [`coupled`] (the two bounds), [`need`] (what f figures ask of a bound, on the FTM's
//! exponents).

pub mod coupled;
pub mod need;
pub mod terms;
pub mod uncoupled;

pub use coupled::coupled_bound;
pub use terms::ExponentBound;
pub use uncoupled::bound;
