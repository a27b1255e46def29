//! One rigid blade with spring-restrained flap and lag hinges at the centre of rotation,
//! quasi-steady strip aerodynamics and uniform inflow (docs/model.md §2).
//!
//! The nonlinear equations F(ψ, y), y = [β, ζ, β′, ζ′], are written once, generic over
//! [`Scalar`]; evaluated on dual numbers they give the exact Jacobian ∂F/∂y, which is the
//! perturbation matrix A(ψ) along the trim orbit (§2.6).

use super::dual::{Scalar, D4, D7};
use super::params::RotorParams;
use serde::Serialize;

/// Which equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// Full trigonometric kinematics (docs/model.md §2).
    Exact,
    /// Moderate-deflection ordering: cos β → 1, sin β → β in the aerodynamics (§2.8).
    Small,
    /// Lag frozen, trim ignored: the classic Peters-Hohenemser flap equation (§2.7),
    /// two states [β, β′] per blade.
    ClassicFlap,
}

impl crate::base::named::Named for Variant {
    const ALL: &'static [(Variant, &'static str)] = &[(Variant::Exact, "exact"), (Variant::Small, "small"), (Variant::ClassicFlap, "classic-flap")];
}

impl Variant {
    /// States per blade.
    pub fn states(self) -> usize {
        match self {
            Variant::ClassicFlap => 2,
            _ => 4,
        }
    }
}

/// Integrated loads of one revolution (docs/model.md §3), averages over ψ.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Loads {
    pub ct_sigma: f64,
    pub ch_sigma: f64,
    pub cy_sigma: f64,
    pub beta0: f64,
    pub beta1c: f64,
    pub beta1s: f64,
    pub zeta0: f64,
}

/// Number of load integrands returned by [`Blade::load_integrands`].
pub const N_LOADS: usize = 7;

/// The blade equations for one parameter set (controls and inflow included).
#[derive(Clone, Debug)]
pub struct Blade {
    pub p: RotorParams,
    pub variant: Variant,
    delta: f64,
    k: f64,
}

/// The kinematic quantities of §2.1 and the radial integrals of §2.3.
#[derive(Clone, Copy)]
struct Aero<S> {
    t1: S,
    t0: S,
    p1: S,
    p0: S,
    theta: S,
    /// sin β and cos β of the exact variant (one `sin_cos`, shared with the inertia terms);
    /// β and 1 in the small variant, which does not use them.
    sb: S,
    cb: S,
}

impl Blade {
    pub fn new(p: RotorParams, variant: Variant) -> Blade {
        let delta = p.cd0 / p.a;
        let k = 1.0 + p.kd * delta;
        Blade { p, variant, delta, k }
    }

    /// U_T = x·T1 + T0, U_P = x·P1 + P0 and the root pitch θr (§2.1, §2.8).
    #[inline]
    fn kinematics<S: Scalar>(&self, psi: f64, y: &[S; 4]) -> Aero<S> {
        let p = &self.p;
        let [beta, zeta, dbeta, dzeta] = *y;
        let (spsi, cpsi) = psi.sin_cos();
        let theta = S::cst(p.th0 + p.thc * cpsi + p.ths * spsi) + (beta - p.bref) * p.kb + zeta * p.kz;
        match self.variant {
            Variant::Small => Aero {
                t1: S::cst(1.0) - dzeta,
                t0: (S::cst(spsi) - zeta * cpsi) * p.mu,
                p1: dbeta,
                p0: beta * (S::cst(cpsi) + zeta * spsi) * p.mu + p.lam,
                theta,
                sb: beta,
                cb: S::cst(1.0),
            },
            _ => {
                let (sb, cb) = beta.sin_cos();
                let (sa, ca) = (-zeta + psi).sin_cos();
                Aero {
                    t1: (S::cst(1.0) - dzeta) * cb,
                    t0: sa * p.mu,
                    p1: dbeta,
                    p0: sb * ca * p.mu + cb * p.lam,
                    theta,
                    sb,
                    cb,
                }
            }
        }
    }

    /// Spring forces Fs = ∂V/∂q, q = (β, ζ), with the Ormiston-Hodges coupling (§2.4).
    #[inline]
    fn springs<S: Scalar>(&self, beta: S, zeta: S, theta: S) -> (S, S) {
        let p = &self.p;
        let kb = p.p * p.p - 1.0;
        let kz = p.wz * p.wz;
        if p.rc == 0.0 {
            return (beta * kb, zeta * kz);
        }
        let r = p.rc;
        let d = 1.0 / kz - 1.0 / kb;
        let th2 = theta * 2.0;
        let (s2, c2) = th2.sin_cos();
        let one_m_c2 = S::cst(1.0) - c2;
        let c11 = one_m_c2 * (r * d / 2.0) + 1.0 / kb;
        let c22 = S::cst(1.0 / kz) - one_m_c2 * (r * d / 2.0);
        let c12 = s2 * (-r * d / 2.0);
        let det = c11 * c22 - c12 * c12;
        let (k11, k22, k12) = (c22 / det, c11 / det, -c12 / det);
        // C' = R d [[s2, −c2], [−c2, −s2]], K' = −K C' K.
        let (d11, d12, d22) = (s2 * (r * d), -c2 * (r * d), -s2 * (r * d));
        // M = C' K
        let m11 = d11 * k11 + d12 * k12;
        let m12 = d11 * k12 + d12 * k22;
        let m21 = d12 * k11 + d22 * k12;
        let m22 = d12 * k12 + d22 * k22;
        let kp11 = -(k11 * m11 + k12 * m21);
        let kp12 = -(k11 * m12 + k12 * m22);
        let kp22 = -(k12 * m12 + k22 * m22);
        let quad = (beta * beta * kp11 + beta * zeta * kp12 * 2.0 + zeta * zeta * kp22) * 0.5;
        (k11 * beta + k12 * zeta + quad * p.kb, k12 * beta + k22 * zeta + quad * p.kz)
    }

    /// (β″, ζ″) of the nonlinear equations (§2.4, §2.8). Not for the classic variant.
    #[inline]
    pub fn accelerations<S: Scalar>(&self, psi: f64, y: &[S; 4]) -> (S, S) {
        self.dynamics(y, &self.kinematics(psi, y)).0
    }

    /// (β″, ζ″) for the kinematics `aero` (which may carry an inflow perturbation), and
    /// the flap-moment integral Fβ that the hub moments of docs/inflow.md §3 reuse.
    #[inline]
    fn dynamics<S: Scalar>(&self, y: &[S; 4], aero: &Aero<S>) -> ((S, S), S) {
        let p = &self.p;
        let [beta, zeta, dbeta, dzeta] = *y;
        let Aero { t1, t0, p1, p0, theta, sb, cb } = *aero;
        let s2 = t1 * t1 * 0.25 + t0 * t1 * (2.0 / 3.0) + t0 * t0 * 0.5;
        let s2t = t1 * t1 * 0.2 + t0 * t1 * 0.5 + t0 * t0 * (1.0 / 3.0);
        let s11 = p1 * t1 * 0.25 + (p1 * t0 + p0 * t1) * (1.0 / 3.0) + p0 * t0 * 0.5;
        let s11t = p1 * t1 * 0.2 + (p1 * t0 + p0 * t1) * 0.25 + p0 * t0 * (1.0 / 3.0);
        let sp2 = p1 * p1 * 0.25 + p0 * p1 * (2.0 / 3.0) + p0 * p0 * 0.5;
        let f_beta = theta * s2 + s2t * p.thtw - s11 * self.k;
        let f_zeta = theta * s11 + s11t * p.thtw - sp2 + s2 * self.delta;
        let (fs_b, fs_z) = self.springs(beta, zeta, theta);
        let half_g = 0.5 * p.gamma;
        match self.variant {
            Variant::Small => {
                let ddb = f_beta * half_g - beta + beta * dzeta * 2.0 - fs_b;
                let ddz = f_zeta * half_g - beta * dbeta * 2.0 - fs_z - dzeta * p.cs;
                ((ddb, ddz), f_beta)
            }
            _ => {
                let w = S::cst(1.0) - dzeta;
                let ddb = f_beta * half_g - w * w * sb * cb - fs_b;
                let num = cb * f_zeta * half_g - w * dbeta * sb * cb * 2.0 - fs_z - dzeta * p.cs;
                ((ddb, num / (cb * cb)), f_beta)
            }
        }
    }

    /// The blade under an inflow perturbation ν = (ν0, νs, νc) (docs/inflow.md §2, §3):
    /// (β″, ζ″) and the blade's thrust and hub-moment integrands (τ_T, τ_s, τ_c), without
    /// the factor σ/n. δλ = ν0 + r (νs sin φ + νc cos φ) is resolved normal to the blade like
    /// λ, at the section's place in the disc (exact variant: r = x cos β, φ = ψ − ζ; small:
    /// the textbook r = x, φ = ψ). On [`D7`] it gives the coupled rotor's new rows and columns.
    #[inline]
    pub fn inflow_response<S: Scalar>(&self, psi: f64, y: &[S; 4], nu: &[S; 3]) -> ((S, S), [S; 3]) {
        let mut aero = self.kinematics(psi, y);
        let (w_t, w_m, (sphi, cphi)) = match self.variant {
            Variant::Small => (S::cst(1.0), S::cst(1.0), (S::cst(psi.sin()), S::cst(psi.cos()))),
            _ => (aero.cb, aero.cb * aero.cb, (-y[1] + psi).sin_cos()),
        };
        aero.p0 = aero.p0 + nu[0] * w_t;
        aero.p1 = aero.p1 + (nu[1] * sphi + nu[2] * cphi) * w_m;
        let (acc, f_beta) = self.dynamics(y, &aero);
        let Aero { t1, t0, p1, p0, theta, .. } = aero;
        let i_t2 = t1 * t1 * (1.0 / 3.0) + t0 * t1 + t0 * t0;
        let i_pt = p1 * t1 * (1.0 / 3.0) + (p1 * t0 + p0 * t1) * 0.5 + p0 * t0;
        let s2 = t1 * t1 * 0.25 + t0 * t1 * (2.0 / 3.0) + t0 * t0 * 0.5;
        let z = theta * i_t2 + s2 * self.p.thtw - i_pt * self.k;
        let half_a = 0.5 * self.p.a;
        let moment = w_m * f_beta * half_a;
        (acc, [w_t * z * half_a, moment * sphi, moment * cphi])
    }

    /// At the state y (and ν = 0): ∂(β″, ζ″)/∂(y, ν) and ∂(τ_T, τ_s, τ_c)/∂(y, ν), columns
    /// (β, ζ, β′, ζ′, ν0, νs, νc), by dual numbers.
    #[inline]
    pub fn coupled_jacobian(&self, psi: f64, y: &[f64; 4]) -> ([[f64; 7]; 2], [[f64; 7]; 3]) {
        let yd: [D7; 4] = std::array::from_fn(|i| D7::var(y[i], i));
        let nu: [D7; 3] = std::array::from_fn(|i| D7::var(0.0, 4 + i));
        let ((ddb, ddz), tau) = self.inflow_response(psi, &yd, &nu);
        ([ddb.d, ddz.d], [tau[0].d, tau[1].d, tau[2].d])
    }

    /// The classic flap equation β″ + C(ψ) β′ + K(ψ) β = 0 (§2.7): returns (C, K).
    #[inline]
    pub fn classic_flap_coefficients(&self, psi: f64) -> (f64, f64) {
        let p = &self.p;
        let g8 = p.gamma / 8.0;
        let c = g8 * (1.0 + 4.0 / 3.0 * p.mu * psi.sin());
        let k = p.p * p.p + g8 * (4.0 / 3.0 * p.mu * psi.cos() + p.mu * p.mu * (2.0 * psi).sin());
        (c, k)
    }

    /// y′ = F(ψ, y) of the nonlinear equations.
    pub fn rhs(&self, psi: f64, y: &[f64; 4]) -> [f64; 4] {
        let (ddb, ddz) = self.accelerations(psi, y);
        [y[2], y[3], ddb, ddz]
    }

    /// F(ψ, y) and the two dense rows ∂β″/∂y and ∂ζ″/∂y of A = ∂F/∂y.
    #[inline]
    pub fn rhs_and_jacobian(&self, psi: f64, y: &[f64; 4]) -> ([f64; 4], [[f64; 4]; 2]) {
        let yd = [D4::var(y[0], 0), D4::var(y[1], 1), D4::var(y[2], 2), D4::var(y[3], 3)];
        let (ddb, ddz) = self.accelerations(psi, &yd);
        ([y[2], y[3], ddb.v, ddz.v], [ddb.d, ddz.d])
    }

    /// The integrands of [`Loads`] at one azimuth: thrust, H and Y forces (over σ),
    /// β, β cos ψ, β sin ψ and ζ (docs/model.md §3).
    pub fn load_integrands(&self, psi: f64, y: &[f64; 4]) -> [f64; N_LOADS] {
        let p = &self.p;
        let Aero { t1, t0, p1, p0, theta, .. } = self.kinematics(psi, y);
        let (beta, zeta) = (y[0], y[1]);
        let i_t2 = t1 * t1 / 3.0 + t0 * t1 + t0 * t0;
        let i_pt = p1 * t1 / 3.0 + (p1 * t0 + p0 * t1) / 2.0 + p0 * t0;
        let i_p2 = p1 * p1 / 3.0 + p0 * p1 + p0 * p0;
        let s2 = t1 * t1 * 0.25 + t0 * t1 * (2.0 / 3.0) + t0 * t0 * 0.5;
        let s11 = p1 * t1 * 0.25 + (p1 * t0 + p0 * t1) * (1.0 / 3.0) + p0 * t0 * 0.5;
        let fz = 0.5 * p.a * (theta * i_t2 + p.thtw * s2 - self.k * i_pt);
        let fd = 0.5 * p.a * (theta * i_pt + p.thtw * s11 - i_p2 + self.delta * i_t2);
        let (sb, cb) = match self.variant {
            Variant::Small => (beta, 1.0),
            _ => beta.sin_cos(),
        };
        let (sz, cz) = zeta.sin_cos();
        let fr = -fz * sb * cz - fd * sz;
        let ft = fz * sb * sz - fd * cz;
        let (spsi, cpsi) = psi.sin_cos();
        [
            cb * fz,
            fr * cpsi - ft * spsi,
            fr * spsi + ft * cpsi,
            beta,
            2.0 * beta * cpsi,
            2.0 * beta * spsi,
            zeta,
        ]
    }
}

impl Loads {
    /// From the averages of [`Blade::load_integrands`].
    pub fn from_means(m: &[f64; N_LOADS]) -> Loads {
        Loads {
            ct_sigma: m[0],
            ch_sigma: m[1],
            cy_sigma: m[2],
            beta0: m[3],
            beta1c: m[4],
            beta1s: m[5],
            zeta0: m[6],
        }
    }
}
