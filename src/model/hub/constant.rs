//! Where the rotor on a moving hub has constant coefficients (docs/ground_resonance.md §4),
//! the constant matrix there and its eigenvalues: the second route to the exponents, which
//! are these eigenvalues modulo i. And, for identical lag-only blades (n ≥ 3) on an isotropic
//! support, Coleman's quartic and the two-mode Deutsch estimate (§5).
//!
//! * Identical blades, n ≥ 3, hover, any support: multiblade coordinates. The hub sees only
//!   the 1c/1s coordinates, and the blade sums of cos 2ψ_k, sin 2ψ_k vanish, so the
//!   transformed matrix is constant.
//! * Any blades on an isotropic support: the hub's displacement in axes turning with the
//!   rotor, (x, y) = R(ψ) (u, v); each blade sits at a fixed angle to those axes.
//!
//! The transform z = L(ψ) w turns x′ = A x into w′ = L⁻¹(A L − L′) w; it is applied to each
//! state component alike (a blade's rates as its displacements), and L(2π) = L(0), so Φ(2π)
//! is similar to exp(2πW). The matrix is formed at a few azimuths and its largest change
//! between them is reported: a check of the claim, not an assumption.

use super::params::HubParams;
use crate::model::params::ParamError;
use super::system::HubRotor;
use crate::integrators::LinearOde;
use nalgebra::{Complex, DMatrix, Matrix4};
use serde::Serialize;

/// A frame in which the coefficients are constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConstantRoute {
    /// Multiblade (Coleman) coordinates, the hub in fixed axes.
    Multiblade,
    /// Individual blade coordinates, the hub in axes turning with the rotor.
    RotatingHub,
}

impl ConstantRoute {
    /// Whether the route makes `p`'s coefficients constant.
    pub fn applies(self, p: &HubParams) -> bool {
        match self {
            ConstantRoute::Multiblade => p.n >= 3 && p.identical_blades(),
            ConstantRoute::RotatingHub => p.isotropic(),
        }
    }
}

/// The constant-coefficient route for `p`, multiblade first; `None` where the coefficients
/// are periodic in every frame here (dissimilar blades, or two blades, on an anisotropic
/// support or on a body that rolls or pitches).
pub fn constant_route(p: &HubParams) -> Option<ConstantRoute> {
    [ConstantRoute::Multiblade, ConstantRoute::RotatingHub].into_iter().find(|r| r.applies(p))
}

/// The constant matrix W of a route and what it gives.
#[derive(Clone, Debug, Serialize)]
pub struct ConstantSystem {
    pub route: ConstantRoute,
    pub dim: usize,
    /// W at ψ = 0, row-major.
    pub matrix: Vec<f64>,
    /// max |W(ψ) − W(0)| over the azimuths sampled.
    pub variation: f64,
    /// The eigenvalues of W: the Floquet exponents modulo i, with the frequencies of the
    /// frame (multiblade: fixed-frame frequencies).
    #[serde(skip)]
    pub eigenvalues: Vec<Complex<f64>>,
}

/// Azimuths at which W is formed (0 first; the others arbitrary, none a multiple of 2π/n).
const AZIMUTHS: [f64; 5] = [0.0, 0.3, 1.1, 2.9, 4.4];

/// L(ψ) and L′(ψ) of `route` for the rotor's state layout.
fn transform(rotor: &HubRotor, route: ConstantRoute, psi: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let p = rotor.params();
    let (dim, bs, hb, n) = (rotor.dim(), p.block(), rotor.hub_index(), p.n);
    let mut l = DMatrix::identity(dim, dim);
    let mut lp = DMatrix::zeros(dim, dim);
    if route == ConstantRoute::Multiblade {
        for k in 0..n {
            let pk = psi + std::f64::consts::TAU * k as f64 / n as f64;
            for (m, (b, db)) in multiblade_basis(n, k, pk).into_iter().enumerate() {
                for s in 0..bs {
                    l[(k * bs + s, m * bs + s)] = b;
                    lp[(k * bs + s, m * bs + s)] = db;
                }
            }
        }
    } else {
        let (s, c) = psi.sin_cos();
        for o in [hb, hb + 2] {
            l[(o, o)] = c;
            l[(o, o + 1)] = -s;
            l[(o + 1, o)] = s;
            l[(o + 1, o + 1)] = c;
            lp[(o, o)] = -s;
            lp[(o, o + 1)] = -c;
            lp[(o + 1, o)] = c;
            lp[(o + 1, o + 1)] = -s;
        }
    }
    (l, lp)
}

/// Blade k's multiblade basis at its azimuth ψ_k and the basis' derivatives: collective 1,
/// cyclic cos jψ_k and sin jψ_k (j = 1 … ⌊(n − 1)/2⌋), differential (−1)^k for even n.
fn multiblade_basis(n: usize, k: usize, pk: f64) -> Vec<(f64, f64)> {
    let mut b = vec![(1.0, 0.0)];
    for j in 1..=(n - 1) / 2 {
        let (s, c) = (j as f64 * pk).sin_cos();
        b.push((c, -(j as f64) * s));
        b.push((s, j as f64 * c));
    }
    if n % 2 == 0 {
        b.push((if k % 2 == 0 { 1.0 } else { -1.0 }, 0.0));
    }
    b
}

/// W = L⁻¹(A L − L′) at ψ.
fn transformed(rotor: &mut HubRotor, route: ConstantRoute, psi: f64) -> DMatrix<f64> {
    let dim = rotor.dim();
    let mut a = vec![0.0; dim * dim];
    rotor.eval_a(psi);
    rotor.dense_a(&mut a);
    let a = DMatrix::from_row_slice(dim, dim, &a);
    let (l, lp) = transform(rotor, route, psi);
    let rhs = a * &l - lp;
    l.lu().solve(&rhs).expect("the transforms are invertible")
}

/// Eigenvalues of a real square matrix by nalgebra's Schur decomposition (bounded iteration).
fn eigenvalues(w: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, ParamError> {
    let schur = nalgebra::linalg::Schur::try_new(w.clone(), f64::EPSILON, 10_000)
        .ok_or_else(|| ParamError::Inconsistent("the eigenvalues of the constant matrix did not converge".into()))?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

/// The constant matrix of `route` for `rotor` and its eigenvalues; an error when the route
/// does not apply to its parameters ([`ConstantRoute::applies`]).
pub fn constant_system(rotor: &HubRotor, route: ConstantRoute) -> Result<ConstantSystem, ParamError> {
    if !route.applies(rotor.params()) {
        return Err(ParamError::Inconsistent(match route {
            ConstantRoute::Multiblade => "multiblade coordinates make the coefficients constant only for identical blades, n ≥ 3".into(),
            ConstantRoute::RotatingHub => "rotating hub axes make the coefficients constant only on an isotropic support (Mx = My, kx = ky, cx = cy)".into(),
        }));
    }
    let mut r = rotor.clone();
    let w0 = transformed(&mut r, route, AZIMUTHS[0]);
    let variation = AZIMUTHS[1..].iter().map(|&psi| (transformed(&mut r, route, psi) - &w0).amax()).fold(0.0, f64::max);
    Ok(ConstantSystem {
        route,
        dim: w0.nrows(),
        eigenvalues: eigenvalues(&w0)?,
        matrix: w0.transpose().as_slice().to_vec(),
        variation,
    })
}

/// Φ(2π) by the constant route: L(0) e^{2πW} L(0)⁻¹ (L(2π) = L(0)), row-major N×N, from the
/// matrix of [`constant_system`] for the same rotor; exact where W is constant, which
/// `sys.variation` measures. Padé scaling and squaring (nalgebra's `exp`).
pub fn constant_transition(rotor: &HubRotor, sys: &ConstantSystem) -> Result<Vec<f64>, ParamError> {
    let n = sys.dim;
    if rotor.dim() != n || sys.matrix.len() != n * n {
        return Err(ParamError::Inconsistent(format!("the constant matrix is {n}×{n} for a rotor of {} states", rotor.dim())));
    }
    let w = DMatrix::from_row_slice(n, n, &sys.matrix) * std::f64::consts::TAU;
    let (l, _) = transform(rotor, sys.route, 0.0);
    let l_inv = l.clone().try_inverse().ok_or_else(|| ParamError::Inconsistent("the transform at ψ = 0 is singular".into()))?;
    let phi = l * w.exp() * l_inv;
    Ok(phi.transpose().as_slice().to_vec())
}

/// Whether Coleman's lag-and-body analysis holds: identical lag-only blades (n ≥ 3) without
/// aerodynamics on an isotropic support.
fn coleman_case(p: &HubParams) -> bool {
    p.n >= 3 && !p.flap && !p.aero && p.identical_blades() && p.isotropic()
}

/// The roots s of Coleman's quartic (docs/ground_resonance.md §5),
/// [(s − i)² + c(s − i) + ν²][m s² + c_h s + k] − (n/2) S*² s⁴ = 0, with ν² = wz² + e S*,
/// m = Mx + n m*: the regressing and advancing lag modes and the body's whirls in the fixed
/// frame, for w = ζ_1c + iζ_1s and z = x + iy ∝ e^{sψ}. With their conjugates they are the
/// eight eigenvalues of the cyclic lag and body modes. `None` outside [`coleman_case`].
pub fn coleman_quartic(p: &HubParams) -> Option<[Complex<f64>; 4]> {
    if !coleman_case(p) {
        return None;
    }
    let i = Complex::new(0.0, 1.0);
    let (c, nu2) = (p.lag_damper(0), p.wz * p.wz + p.e * p.s_star);
    let (m, ch, k) = (p.mx + p.n as f64 * p.m_star, p.cx, p.kx);
    // L(s) = s² + l1 s + l0, B(s) = m s² + ch s + k.
    let (l1, l0) = (c - 2.0 * i, nu2 - 1.0 - c * i);
    let coef = [
        l0 * k,
        l0 * ch + l1 * k,
        l0 * m + l1 * ch + k,
        l1 * m + ch,
        Complex::from(m - 0.5 * p.n as f64 * p.s_star * p.s_star),
    ];
    // The companion matrix of the monic quartic; its complex Schur form is triangular.
    let mut comp = Matrix4::<Complex<f64>>::zeros();
    for r in 1..4 {
        comp[(r, r - 1)] = Complex::from(1.0);
    }
    for r in 0..4 {
        comp[(r, 3)] = -coef[r] / coef[4];
    }
    let schur = nalgebra::linalg::Schur::try_new(comp, f64::EPSILON, 10_000)?;
    let t = schur.unpack().1;
    Some(std::array::from_fn(|r| t[(r, r)]))
}

/// Coleman's two-mode estimate near the crossing of the regressing lag (1 − ν in the fixed
/// frame) and the body's forward whirl ω_b (docs/ground_resonance.md §5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ColemanEstimate {
    /// ν = √(wz² + e S*), the rotating lag frequency.
    pub nu: f64,
    /// ω_b = √(kx/m), m = Mx + n m*.
    pub omega_body: f64,
    /// 1 − ν.
    pub omega_regressing_lag: f64,
    /// Δ = ω_b − (1 − ν).
    pub detuning: f64,
    /// a = c/2, the lag mode's decay rate; b = cx/(2m), the body's.
    pub a: f64,
    pub b: f64,
    /// κ² = n S*² ω_b³ / (8 ν m), the coupling.
    pub kappa2: f64,
    /// a b / κ²: at 1 or more no detuning is unstable (the Deutsch criterion).
    pub deutsch_margin: f64,
    /// a b [1 + Δ²/(a + b)²] > κ² (undamped: |Δ| > 2κ, neutrally stable).
    pub approx_stable: bool,
    /// The body damping cx that makes a b = κ² (infinite without a lag damper).
    pub required_cx: f64,
}

/// [`ColemanEstimate`] where Coleman's analysis holds, the lag is soft in plane (0 < ν < 1)
/// and the body has a frequency (kx > 0).
pub fn deutsch(p: &HubParams) -> Option<ColemanEstimate> {
    let nu = (p.wz * p.wz + p.e * p.s_star).sqrt();
    let m = p.mx + p.n as f64 * p.m_star;
    let omega_body = (p.kx / m).sqrt();
    // Only a soft-in-plane lag (0 < ν < 1) regresses into the body's forward whirl, and only
    // a body on a spring has one.
    if !coleman_case(p) || !(nu > 0.0 && nu < 1.0) || omega_body <= 0.0 {
        return None;
    }
    let kappa2 = p.n as f64 * p.s_star * p.s_star * omega_body.powi(3) / (8.0 * nu * m);
    let (a, b) = (0.5 * p.lag_damper(0), p.cx / (2.0 * m));
    let detuning = omega_body - (1.0 - nu);
    let approx_stable = if a + b > 0.0 {
        a * b * (1.0 + detuning * detuning / ((a + b) * (a + b))) > kappa2
    } else {
        detuning.abs() > 2.0 * kappa2.sqrt()
    };
    Some(ColemanEstimate {
        nu,
        omega_body,
        omega_regressing_lag: 1.0 - nu,
        detuning,
        a,
        b,
        kappa2,
        deutsch_margin: a * b / kappa2,
        approx_stable,
        required_cx: if a > 0.0 { 2.0 * m * kappa2 / a } else { f64::INFINITY },
    })
}
