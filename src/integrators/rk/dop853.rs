//! Dormand-Prince 8(5,3) with Hairer's DOP853 step control.
//!
//! P. J. Prince & J. R. Dormand, "High order embedded Runge-Kutta formulae", J. Comput.
//! Appl. Math. 7 (1981) 67-75; E. Hairer, S. P. Nørsett & G. Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed. (1993) §II.5 and §II.10, and Hairer's code DOP853
//! (<http://www.unige.ch/~hairer/software.html>), whose coefficients (to 30 digits) are used.
//!
//! # The formula
//! Twelve stages (c = 0, c2..c11, 1) and an eighth-order solution with weights on stages
//! 1, 6..12; the value at the new point is the first stage of the next step (FSAL), so a
//! step costs 12 evaluations (11 after a rejection: the first slope is kept).
//!
//! # Error estimate (DOP853's combined 5th/3rd-order estimator)
//! With sk_i = atol + rtol·max(|y_i|, |y_new,i|), err5 = Σ_i (e5_i/sk_i)² where e5 is the
//! difference of the 8th- and an embedded 5th-order solution (weights ER), err3 = Σ_i
//! (e3_i/sk_i)² with e3 the difference to a 3rd-order solution (weights BHH on stages 1, 9,
//! 12), and
//! err = |h| · err5 / sqrt(n · (err5 + 0.01·err3)).
//! For small h, 0.01·err3 dominates the denominator and err ≈ |h|·err5/√(0.01·n·err3):
//! the squared 5th-order difference over the 3rd-order one, (h⁶)²/h⁴ = h⁸ in the step, an
//! estimate that scales like the 8th-order solution's error; where err5 dominates (large
//! steps) it falls back to the plain 5th-order estimate |h|·√(err5/n).
//!
//! # Step control (DOP853 defaults)
//! fac = err^(1/8)/safe clipped to [1/6, 1/0.333], safe = 0.9, β = 0 (no PI term),
//! h_new = h/fac; after a rejection h_new = h / min(1/0.333, err^(1/8)/0.9) and no growth
//! on the next accepted step; accept if err ≤ 1. Starting step (unless `Options::h_init`)
//! by Hairer's HINIT with IORD = 8 (the shared `initial_step`, his 2-norms and thresholds).
//! The last step is stretched
//! or shortened to end at t1 when t + 1.01h passes it. hmax = `Options::h_max` (DOP853:
//! t1 − t0). Not ported: the stiffness detection (NSTIFF) and dense output. Unlike DOP853's
//! NREJCT, rejections of the very first step are counted too.
//!
//! With `Options::fixed_steps = Some(K)`: K steps of (t1 − t0)/K of the eighth-order
//! formula, control off.
//!
//! The pair is a [`Tableau`] and a [`HairerControl`] driven by the shared explicit
//! Runge-Kutta driver ([`crate::integrators::rk::erk`]).

// Hairer's 30-digit coefficients are kept as published.
#![allow(clippy::excessive_precision)]

use crate::integrators::rk::erk::{self, Comb, ErrorEstimate, Hairer, HairerControl, Stage, Tableau};
use crate::integrators::{IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Stats};

/// The rule behind [`IntegrationError::StepTooSmall`], stated in its message.
const RULE_TOO_SMALL: &str = "DOP853 stops when h < h_min or 0.1·|h| ≤ u·|t| (Hairer's IDID = −3)";

pub const INFO: MethodInfo = MethodInfo {
    name: "dop853",
    family: "Runge-Kutta embedded pair, adaptive",
    order: "8(5,3)",
    convergence_order: 8,
    adaptive: true,
    linear_only: false,
    source: "Prince & Dormand, J. Comput. Appl. Math. 7 (1981) 67-75; Hairer's DOP853 (HNW I, II.5, II.10)",
    reads: &[crate::integrators::Opt::Rtol, crate::integrators::Opt::Atol, crate::integrators::Opt::HInit, crate::integrators::Opt::HMin, crate::integrators::Opt::HMax, crate::integrators::Opt::FixedSteps],
};

/// Number of stages.
const S: usize = 12;

/// Abscissae c_1..c_12 (c_12 = 1).
pub(crate) const C: [f64; S] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510e+00,
    0.281649658092772603273242802490e+00,
    0.333333333333333333333333333333e+00,
    0.25e+00,
    0.307692307692307692307692307692e+00,
    0.651282051282051282051282051282e+00,
    0.6e+00,
    0.857142857142857142857142857142e+00,
    1.0,
];

/// Stage matrix, row s = stage s+1 (zeros where DOP853 has none).
pub(crate) const A: [[f64; S]; S] = {
    let mut a = [[0.0; S]; S];
    a[1][0] = 5.26001519587677318785587544488e-2;
    a[2][0] = 1.97250569845378994544595329183e-2;
    a[2][1] = 5.91751709536136983633785987549e-2;
    a[3][0] = 2.95875854768068491816892993775e-2;
    a[3][2] = 8.87627564304205475450678981324e-2;
    a[4][0] = 2.41365134159266685502369798665e-1;
    a[4][2] = -8.84549479328286085344864962717e-1;
    a[4][3] = 9.24834003261792003115737966543e-1;
    a[5][0] = 3.7037037037037037037037037037e-2;
    a[5][3] = 1.70828608729473871279604482173e-1;
    a[5][4] = 1.25467687566822425016691814123e-1;
    a[6][0] = 3.7109375e-2;
    a[6][3] = 1.70252211019544039314978060272e-1;
    a[6][4] = 6.02165389804559606850219397283e-2;
    a[6][5] = -1.7578125e-2;
    a[7][0] = 3.70920001185047927108779319836e-2;
    a[7][3] = 1.70383925712239993810214054705e-1;
    a[7][4] = 1.07262030446373284651809199168e-1;
    a[7][5] = -1.53194377486244017527936158236e-2;
    a[7][6] = 8.27378916381402288758473766002e-3;
    a[8][0] = 6.24110958716075717114429577812e-1;
    a[8][3] = -3.36089262944694129406857109825e0;
    a[8][4] = -8.68219346841726006818189891453e-1;
    a[8][5] = 2.75920996994467083049415600797e1;
    a[8][6] = 2.01540675504778934086186788979e1;
    a[8][7] = -4.34898841810699588477366255144e1;
    a[9][0] = 4.77662536438264365890433908527e-1;
    a[9][3] = -2.48811461997166764192642586468e0;
    a[9][4] = -5.90290826836842996371446475743e-1;
    a[9][5] = 2.12300514481811942347288949897e1;
    a[9][6] = 1.52792336328824235832596922938e1;
    a[9][7] = -3.32882109689848629194453265587e1;
    a[9][8] = -2.03312017085086261358222928593e-2;
    a[10][0] = -9.3714243008598732571704021658e-1;
    a[10][3] = 5.18637242884406370830023853209e0;
    a[10][4] = 1.09143734899672957818500254654e0;
    a[10][5] = -8.14978701074692612513997267357e0;
    a[10][6] = -1.85200656599969598641566180701e1;
    a[10][7] = 2.27394870993505042818970056734e1;
    a[10][8] = 2.49360555267965238987089396762e0;
    a[10][9] = -3.0467644718982195003823669022e0;
    a[11][0] = 2.27331014751653820792359768449e0;
    a[11][3] = -1.05344954667372501984066689879e1;
    a[11][4] = -2.00087205822486249909675718444e0;
    a[11][5] = -1.79589318631187989172765950534e1;
    a[11][6] = 2.79488845294199600508499808837e1;
    a[11][7] = -2.85899827713502369474065508674e0;
    a[11][8] = -8.87285693353062954433549289258e0;
    a[11][9] = 1.23605671757943030647266201528e1;
    a[11][10] = 6.43392746015763530355970484046e-1;
    a
};

/// Eighth-order weights (stages 2..5 have none).
pub(crate) const B: [f64; S] = [
    5.42937341165687622380535766363e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.45031289275240888144113950566e0,
    1.89151789931450038304281599044e0,
    -5.8012039600105847814672114227e0,
    3.1116436695781989440891606237e-1,
    -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2,
];

/// Differences to the embedded fifth-order solution (ER).
pub(crate) const ER: [f64; S] = [
    0.1312004499419488073250102996e-01,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753e+01,
    -0.4957589496572501915214079952e+00,
    0.1664377182454986536961530415e+01,
    -0.3503288487499736816886487290e+00,
    0.3341791187130174790297318841e+00,
    0.8192320648511571246570742613e-01,
    -0.2235530786388629525884427845e-01,
];

/// Third-order solution's weights on stages 1, 9 and 12 (BHH).
pub(crate) const BHH: [f64; 3] = [
    0.244094488188976377952755905512e+00,
    0.733846688281611857341361741547e+00,
    0.220588235294117647058823529412e-01,
];

/// The Dormand-Prince 8(5,3) pair: twelve stages, the eighth-order weights propagated,
/// DOP853's combined 5th/3rd-order error estimate.
pub const TABLEAU: Tableau = Tableau {
    rows: &[
        Stage::real(C[1], A[1].split_at(1).0),
        Stage::real(C[2], A[2].split_at(2).0),
        Stage::real(C[3], A[3].split_at(3).0),
        Stage::real(C[4], A[4].split_at(4).0),
        Stage::real(C[5], A[5].split_at(5).0),
        Stage::real(C[6], A[6].split_at(6).0),
        Stage::real(C[7], A[7].split_at(7).0),
        Stage::real(C[8], A[8].split_at(8).0),
        Stage::real(C[9], A[9].split_at(9).0),
        Stage::real(C[10], A[10].split_at(10).0),
        Stage::real(C[11], A[11].split_at(11).0),
    ],
    b: Comb::real(&B),
    error: ErrorEstimate::Dop853 { er: &ER, bhh: BHH },
    order: 8,
    end_stages_at_t1: false,
    fixed_end_at_tn: false,
};

/// DOP853's controller: β = 0 (no PI term), safety 0.9, step ratio in [0.333, 6].
pub const CONTROL: HairerControl = HairerControl { safe: 0.9, beta: 0.0, fac_min: 0.333, fac_max: 6.0, expo: 1.0 / 8.0 };

/// Dormand-Prince 8(5,3), adaptive.
pub struct Dop853;

impl Integrator for Dop853 {
    fn integrate<Sy: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut Sy,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        erk::integrate(&TABLEAU, &mut Hairer::new(CONTROL, RULE_TOO_SMALL), sys, t0, t1, y, opts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Row sums give c, and the quadrature conditions Σ b_i c_i^(q−1) = 1/q hold for
    /// q = 1..8; the 5th-order difference ER integrates polynomials up to degree 4 to zero;
    /// the 3rd-order weights (with b) integrate 1, t, t² exactly.
    #[test]
    fn tableau_conditions() {
        for s in 0..S {
            let sum: f64 = A[s].iter().sum();
            assert!((sum - C[s]).abs() < 1e-14, "row {}: {sum} vs {}", s + 1, C[s]);
        }
        for q in 1..=8 {
            let v: f64 = (0..S).map(|i| B[i] * C[i].powi(q - 1)).sum();
            assert!((v - 1.0 / q as f64).abs() < 1e-14, "b, q = {q}: {v}");
        }
        for q in 1..=5 {
            let v: f64 = (0..S).map(|i| ER[i] * C[i].powi(q - 1)).sum();
            assert!(v.abs() < 1e-13, "ER, q = {q}: {v}");
        }
        // e3 = Σ b k − (bhh1 k1 + bhh2 k9 + bhh3 k12): a 3rd-order solution's weights.
        let idx = [0usize, 8, 11];
        for q in 1..=3 {
            let v: f64 = (0..3).map(|m| BHH[m] * C[idx[m]].powi(q - 1)).sum();
            assert!((v - 1.0 / q as f64).abs() < 1e-14, "bhh, q = {q}: {v}");
        }
        // Two order-8 tree conditions beyond quadrature: Σ b_i a_ij c_j^6 = 1/56 and
        // Σ b_i c_i^3 a_ij c_j^3 = 1/32 (bushy-tree conditions of order 8).
        let mut t1 = 0.0;
        let mut t2 = 0.0;
        for i in 0..S {
            for j in 0..S {
                t1 += B[i] * A[i][j] * C[j].powi(6);
                t2 += B[i] * C[i].powi(3) * A[i][j] * C[j].powi(3);
            }
        }
        assert!((t1 - 1.0 / 56.0).abs() < 1e-13, "{t1}");
        assert!((t2 - 1.0 / 32.0).abs() < 1e-13, "{t2}");
    }
}
