//! The blade-and-hub equations of docs/ground_resonance.md §3 in one blade's rotating axes,
//! their hover equilibrium and their linearisation.
//!
//! The nonlinear equations are written once, generic over [`Scalar`], with the hub's
//! velocity and acceleration given by their components along e_r(φ) and e_t(φ), φ = ψ_k − ζ
//! (the blade's span and chord directions in the plane). On dual numbers they give every
//! coefficient of the linearised equations at once; in these axes the coefficients do not
//! depend on ψ, so the rotor's A(ψ) only turns them into fixed axes (system.rs). Turning a
//! blade's static hub force by δφ = −δζ is the one term the local derivatives miss; it is
//! added here.

use super::params::HubParams;
use crate::model::params::ParamError;
use crate::model::dual::{Dual, Scalar};

/// The variables of the local linearisation: β, ζ, β′, ζ′, β″, ζ″ and the hub's velocity
/// (v_r, v_t) and acceleration (a_r, a_t) along e_r(φ), e_t(φ).
pub type D10 = Dual<10>;

/// Indices into the variables of [`D10`].
const DISP: [usize; 2] = [0, 1];
const RATE: [usize; 2] = [2, 3];
const ACC: [usize; 2] = [4, 5];
const VEL_HUB: usize = 6;
const ACC_HUB: usize = 8;

/// Blade and hub residuals of one blade, left-hand side minus loads: (r_β, r_ζ) of the blade
/// rows without the lag damper (per blade, added by the rotor), and the force the blade puts
/// on the hub's equation along (e_r, e_t): S* times the span axis' second derivative, minus
/// the aerodynamic force.
pub fn residuals<S: Scalar>(p: &HubParams, v: &[S; 10]) -> ([S; 2], [S; 2]) {
    let [beta, zeta, db, dz, ddb, ddz, vr, vt, ar, at] = *v;
    let (sb, cb) = beta.sin_cos();
    let (sz, cz) = zeta.sin_cos();
    let w = S::cst(1.0) - dz;
    let es = p.e * p.s_star;
    let (kb, kz) = (p.p * p.p - 1.0, p.wz * p.wz);
    let mut rb = ddb + sb * cb * w * w + sb * cz * es + beta * kb - sb * ar * p.s_star;
    let mut rz = cb * cb * ddz + sb * cb * db * w * 2.0 + cb * sz * es + zeta * kz - cb * at * p.s_star;
    // The span axis' second derivative along (e_r, e_t): −cos β (β′² + φ′²) − sin β β″ and
    // −2 sin β β′ φ′ + cos β φ″, with φ′ = 1 − ζ′, φ″ = −ζ″.
    let hr = -(cb * (db * db + w * w) + sb * ddb);
    let ht = -(sb * db * w * 2.0 + cb * ddz);
    let mut hub = [hr * p.s_star, ht * p.s_star];
    if p.aero {
        let q = hover_loads(p, beta, dz, db, vr, vt);
        rb = rb - q[0];
        rz = rz - q[1];
        hub = [hub[0] - q[2], hub[1] - q[3]];
    }
    ([rb, rz], hub)
}

/// The rigid blade's exact-variant hover loads with the hub's velocity in the air-relative
/// velocity (docs/ground_resonance.md §3): U_T = x(1 − ζ′) cos β + v_t, U_P = x β′ − sin β v_r
/// + λ cos β. Returns (Qβ, Qζ) and the hub force along (e_r, e_t), (γ/2)(−F_z sin β, −F_d).
fn hover_loads<S: Scalar>(p: &HubParams, beta: S, dz: S, db: S, vr: S, vt: S) -> [S; 4] {
    let (sb, cb) = beta.sin_cos();
    let delta = p.cd0 / p.a;
    let k = 1.0 + p.kd * delta;
    let (t1, t0) = ((S::cst(1.0) - dz) * cb, vt);
    let (p1, p0) = (db, -(sb * vr) + cb * p.lam);
    let th = p.th0;
    let s2 = t1 * t1 * 0.25 + t0 * t1 * (2.0 / 3.0) + t0 * t0 * 0.5;
    let s11 = p1 * t1 * 0.25 + (p1 * t0 + p0 * t1) * (1.0 / 3.0) + p0 * t0 * 0.5;
    let sp2 = p1 * p1 * 0.25 + p0 * p1 * (2.0 / 3.0) + p0 * p0 * 0.5;
    let i_t2 = t1 * t1 * (1.0 / 3.0) + t0 * t1 + t0 * t0;
    let i_pt = p1 * t1 * (1.0 / 3.0) + (p1 * t0 + p0 * t1) * 0.5 + p0 * t0;
    let i_p2 = p1 * p1 * (1.0 / 3.0) + p0 * p1 + p0 * p0;
    let g = 0.5 * p.gamma;
    let f_beta = s2 * th - s11 * k;
    let f_zeta = s11 * th - sp2 + s2 * delta;
    let f_z = i_t2 * th - i_pt * k;
    let f_d = i_pt * th - i_p2 + i_t2 * delta;
    [f_beta * g, cb * f_zeta * g, -(f_z * sb) * g, -f_d * g]
}

/// The hover equilibrium (β0, ζ0), the same for every blade, the hub at rest: (0, 0) without
/// aerodynamics, otherwise Newton's method on the blade residuals from (0, 0).
pub fn equilibrium(p: &HubParams) -> Result<(f64, f64), ParamError> {
    if !p.aero {
        return Ok((0.0, 0.0));
    }
    let mut y = [0.0f64; 2];
    for _ in 0..50 {
        let mut v = [D10::cst(0.0); 10];
        v[0] = D10::var(y[0], 0);
        v[1] = D10::var(y[1], 1);
        let ([rb, rz], _) = residuals(p, &v);
        let (j, r) = ([[rb.d[0], rb.d[1]], [rz.d[0], rz.d[1]]], [rb.v, rz.v]);
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let step = [(r[0] * j[1][1] - r[1] * j[0][1]) / det, (r[1] * j[0][0] - r[0] * j[1][0]) / det];
        y = [y[0] - step[0], y[1] - step[1]];
        if !(y[0].is_finite() && y[1].is_finite()) {
            break;
        }
        if step[0].abs().max(step[1].abs()) <= 1e-15 {
            return Ok((y[0], y[1]));
        }
    }
    Err(ParamError::Inconsistent(format!(
        "no hover equilibrium found from β = ζ = 0 (Newton's method stopped at β = {}, ζ = {})",
        y[0], y[1]
    )))
}

/// One blade's linearised equations in its rotating axes, for its `dof` degrees of freedom
/// ([β, ζ] with flap, [ζ] without; index j below). Rows i are the blade's equations, or the
/// hub force's components along (e_r, e_t); columns the blade's displacements, rates and
/// accelerations, or the hub's velocity and acceleration along (e_r, e_t).
#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    pub dof: usize,
    pub beta0: f64,
    pub zeta0: f64,
    /// Blade rows: on the blade's accelerations, displacements and rates (no damper).
    pub mass: [[f64; 2]; 2],
    pub stiff: [[f64; 2]; 2],
    pub damp: [[f64; 2]; 2],
    /// Blade rows: on the hub's acceleration and velocity along (e_r, e_t).
    pub hub_acc: [[f64; 2]; 2],
    pub hub_vel: [[f64; 2]; 2],
    /// Hub rows (e_r, e_t): on the blade's accelerations, displacements and rates.
    pub h_acc: [[f64; 2]; 2],
    pub h_stiff: [[f64; 2]; 2],
    pub h_damp: [[f64; 2]; 2],
    /// Hub rows: on the hub's velocity along (e_r, e_t) (the aerodynamic damping).
    pub h_vel: [[f64; 2]; 2],
}

impl Local {
    /// Linearise about the hover equilibrium.
    pub fn new(p: &HubParams) -> Result<Local, ParamError> {
        let (beta0, zeta0) = equilibrium(p)?;
        let mut v: [D10; 10] = std::array::from_fn(|i| D10::var(0.0, i));
        v[0] = D10::var(beta0, 0);
        v[1] = D10::var(zeta0, 1);
        let (blade, hub) = residuals(p, &v);
        // The dofs in use: with flap both β and ζ, otherwise ζ only.
        let (dof, first) = if p.flap { (2, 0) } else { (1, 1) };
        let var = |set: [usize; 2], j: usize| set[first + j];
        let pick = |row: &D10, set: [usize; 2]| -> [f64; 2] {
            std::array::from_fn(|j| if j < dof { row.d[var(set, j)] } else { 0.0 })
        };
        let pair = |row: &D10, at: usize| [row.d[at], row.d[at + 1]];
        let rows = |f: &dyn Fn(&D10) -> [f64; 2], src: &[D10; 2], n: usize| -> [[f64; 2]; 2] {
            std::array::from_fn(|i| if i < n { f(&src[i]) } else { [0.0; 2] })
        };
        let bl = if p.flap { blade } else { [blade[1], blade[1]] };
        let mut l = Local {
            dof,
            beta0,
            zeta0,
            mass: rows(&|r| pick(r, ACC), &bl, dof),
            stiff: rows(&|r| pick(r, DISP), &bl, dof),
            damp: rows(&|r| pick(r, RATE), &bl, dof),
            hub_acc: rows(&|r| pair(r, ACC_HUB), &bl, dof),
            hub_vel: rows(&|r| pair(r, VEL_HUB), &bl, dof),
            h_acc: rows(&|r| pick(r, ACC), &hub, 2),
            h_stiff: rows(&|r| pick(r, DISP), &hub, 2),
            h_damp: rows(&|r| pick(r, RATE), &hub, 2),
            h_vel: rows(&|r| pair(r, VEL_HUB), &hub, 2),
        };
        // The static hub force h0 turned by δφ = −δζ: d(h_r e_r + h_t e_t)/dφ = h_r e_t − h_t e_r,
        // so the ζ column gains (h0_t, −h0_r). ζ is the last dof.
        let z = dof - 1;
        l.h_stiff[0][z] += hub[1].v;
        l.h_stiff[1][z] -= hub[0].v;
        Ok(l)
    }
}
