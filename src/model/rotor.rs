//! The n-blade rotor's perturbation matrix A(ψ) (docs/model.md §4): blades without coupling,
//! blade k read at ψ + 2πk/n, A = blockdiag(A_0 … A_{n−1}) with the per-blade state order
//! [β_k, ζ_k, β_k′, ζ_k′] (or [β_k, β_k′] for the classic flap variant).
//!
//! Two evaluation modes, as in the paper's "Full" and sparse runs:
//! * [`EvalMode::Full`]: A is stored as a dense N×N matrix and every product runs over
//!   all N² entries (N³ per matrix product in single pass).
//! * [`EvalMode::Sparse`]: only the nonzeros are touched: per 4-state block two identity
//!   rows (copies) and two dense rows of 4, i.e. 10 nonzeros (3 for the 2-state block).

use super::blade::{Blade, Variant};
use super::orbit::FourierOrbit;
use crate::integrators::LinearOde;
use serde::Serialize;
use std::f64::consts::TAU;

/// How A(ψ)·X is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EvalMode {
    Full,
    Sparse,
}

impl crate::named::Named for EvalMode {
    const ALL: &'static [(EvalMode, &'static str)] = &[(EvalMode::Full, "full"), (EvalMode::Sparse, "sparse")];
}

/// x′ = A(ψ) x for the whole rotor.
#[derive(Clone, Debug)]
pub struct Rotor {
    pub blade: Blade,
    pub orbit: FourierOrbit,
    pub blades: usize,
    pub mode: EvalMode,
    /// States per blade (4, or 2 for the classic flap variant).
    pub bs: usize,
    /// Dense rows of each block: for 4 states rows 2 and 3 (∂β″/∂y, ∂ζ″/∂y); for 2
    /// states row 1 in the first two slots.
    rows: Vec<[[f64; 4]; 2]>,
    /// The dense N×N matrix (full mode only).
    dense: Vec<f64>,
    count: u64,
}

impl Rotor {
    pub fn new(blade: Blade, orbit: FourierOrbit, blades: usize, mode: EvalMode) -> Rotor {
        let bs = blade.variant.states();
        let n = bs * blades;
        let dense = if mode == EvalMode::Full { vec![0.0; n * n] } else { Vec::new() };
        Rotor { blade, orbit, blades, mode, bs, rows: vec![[[0.0; 4]; 2]; blades], dense, count: 0 }
    }

    /// Switch between full and sparse evaluation (the trim and orbit stay).
    pub fn set_mode(&mut self, mode: EvalMode) {
        self.mode = mode;
        let n = self.bs * self.blades;
        self.dense = if mode == EvalMode::Full { vec![0.0; n * n] } else { Vec::new() };
    }

    /// The same rotor with another number of blades.
    pub fn with_blades(&self, blades: usize) -> Rotor {
        Rotor::new(self.blade.clone(), self.orbit.clone(), blades, self.mode)
    }

    /// Nonzeros of A: 10 per 4-state block, 3 per 2-state block.
    pub fn nonzeros(&self) -> usize {
        self.blades * (self.bs / 2 + (self.bs / 2) * self.bs)
    }

    /// The dense rows of one blade's block at azimuth ψ (this blade's own azimuth).
    #[inline]
    pub fn block_rows(&self, psi: f64) -> [[f64; 4]; 2] {
        match self.blade.variant {
            Variant::ClassicFlap => {
                let (c, k) = self.blade.classic_flap_coefficients(psi);
                [[-k, -c, 0.0, 0.0], [0.0; 4]]
            }
            _ => {
                let y = self.orbit.eval(psi);
                self.blade.rhs_and_jacobian(psi, &y).1
            }
        }
    }

    /// Trace of A at ψ (only the dense rows have diagonal entries).
    pub fn trace(&self, psi: f64) -> f64 {
        (0..self.blades)
            .map(|k| {
                let r = self.block_rows(psi + TAU * k as f64 / self.blades as f64);
                if self.bs == 2 { r[0][1] } else { r[0][2] + r[1][3] }
            })
            .sum()
    }
}

impl LinearOde for Rotor {
    fn dim(&self) -> usize {
        self.bs * self.blades
    }

    fn eval_a(&mut self, t: f64) {
        self.count += 1;
        for k in 0..self.blades {
            self.rows[k] = self.block_rows(t + TAU * k as f64 / self.blades as f64);
        }
        if self.mode == EvalMode::Full {
            let n = self.dim();
            let bs = self.bs;
            let h = bs / 2;
            for k in 0..self.blades {
                let o = k * bs;
                for i in 0..h {
                    self.dense[(o + i) * n + o + h + i] = 1.0;
                    for c in 0..bs {
                        self.dense[(o + h + i) * n + o + c] = self.rows[k][i][c];
                    }
                }
            }
        }
    }

    fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
        let n = self.dim();
        match self.mode {
            EvalMode::Full => {
                // Every entry, zeros included: the paper's "Full".
                for i in 0..n {
                    let yi = &mut y[i * m..(i + 1) * m];
                    yi.fill(0.0);
                    let arow = &self.dense[i * n..(i + 1) * n];
                    for (k, &aik) in arow.iter().enumerate() {
                        let xk = &x[k * m..(k + 1) * m];
                        for j in 0..m {
                            yi[j] += aik * xk[j];
                        }
                    }
                }
            }
            EvalMode::Sparse => {
                if self.bs == 4 {
                    for (b, r) in self.rows.iter().enumerate() {
                        let o = 4 * b * m;
                        let (x0, x1, x2, x3) = (o, o + m, o + 2 * m, o + 3 * m);
                        y[x0..x1].copy_from_slice(&x[x2..x3]);
                        y[x1..x2].copy_from_slice(&x[x3..x3 + m]);
                        for j in 0..m {
                            let (a, bz, c, d) = (x[x0 + j], x[x1 + j], x[x2 + j], x[x3 + j]);
                            y[x2 + j] = r[0][0] * a + r[0][1] * bz + r[0][2] * c + r[0][3] * d;
                            y[x3 + j] = r[1][0] * a + r[1][1] * bz + r[1][2] * c + r[1][3] * d;
                        }
                    }
                } else {
                    for (b, r) in self.rows.iter().enumerate() {
                        let o = 2 * b * m;
                        y[o..o + m].copy_from_slice(&x[o + m..o + 2 * m]);
                        for j in 0..m {
                            y[o + m + j] = r[0][0] * x[o + j] + r[0][1] * x[o + m + j];
                        }
                    }
                }
            }
        }
    }

    fn dense_a(&self, out: &mut [f64]) {
        let n = self.dim();
        out[..n * n].fill(0.0);
        let bs = self.bs;
        let h = bs / 2;
        for k in 0..self.blades {
            let o = k * bs;
            for i in 0..h {
                out[(o + i) * n + o + h + i] = 1.0;
                for c in 0..bs {
                    out[(o + h + i) * n + o + c] = self.rows[k][i][c];
                }
            }
        }
    }

    fn a_evaluations(&self) -> u64 {
        self.count
    }
}
