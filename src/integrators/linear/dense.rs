//! Small dense linear algebra on row-major slices, with caller-owned buffers, for the
//! integrators that need A itself (Magnus, Hsu, Gauss collocation, Gear's Newton iteration).
//!
//! Nothing here allocates after construction: [`Expm`] owns its work space, and the LU
//! routines work in place. nalgebra's `Matrix::exp` implements the same Higham (2005)
//! scaling-and-squaring Padé scheme, but it builds new matrices on every call, which the
//! step loops must not do; hence this allocation-free version.

/// c = a·b with a n×n and b, c n×m (row-major). `c` must not alias `a` or `b`.
pub fn matmul(a: &[f64], b: &[f64], c: &mut [f64], n: usize, m: usize) {
    for i in 0..n {
        let ci = &mut c[i * m..(i + 1) * m];
        ci.iter_mut().for_each(|v| *v = 0.0);
        for k in 0..n {
            let aik = a[i * n + k];
            if aik == 0.0 {
                continue;
            }
            let bk = &b[k * m..(k + 1) * m];
            for j in 0..m {
                ci[j] += aik * bk[j];
            }
        }
    }
}

/// c = a·b − b·a (the commutator [a, b]) for n×n matrices; `w` is n×n scratch.
pub fn commutator(a: &[f64], b: &[f64], c: &mut [f64], w: &mut [f64], n: usize) {
    matmul(a, b, c, n, n);
    matmul(b, a, w, n, n);
    for (ci, wi) in c.iter_mut().zip(w.iter()) {
        *ci -= *wi;
    }
}

/// The maximum column sum ‖a‖₁ of an n×n matrix.
pub fn norm1(a: &[f64], n: usize) -> f64 {
    (0..n).map(|j| (0..n).map(|i| a[i * n + j].abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// In-place LU factorisation with partial pivoting of the n×n matrix `a`.
/// Returns false when a pivot is exactly zero (singular matrix).
pub fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let inv = 1.0 / a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] * inv;
            a[i * n + k] = l;
            if l != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
            }
        }
    }
    true
}

/// Solve (LU) X = B in place for an n×m right-hand side B (row-major), after [`lu_factor`].
pub fn lu_solve(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64], m: usize) {
    for k in 0..n {
        let p = piv[k];
        if p != k {
            for j in 0..m {
                b.swap(k * m + j, p * m + j);
            }
        }
    }
    for i in 0..n {
        for k in 0..i {
            let l = lu[i * n + k];
            if l != 0.0 {
                for j in 0..m {
                    b[i * m + j] -= l * b[k * m + j];
                }
            }
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let u = lu[i * n + k];
            if u != 0.0 {
                for j in 0..m {
                    b[i * m + j] -= u * b[k * m + j];
                }
            }
        }
        let d = 1.0 / lu[i * n + i];
        for j in 0..m {
            b[i * m + j] *= d;
        }
    }
}

/// Padé [9/9] coefficients b_0..b_9 (Higham 2005, "The scaling and squaring method for the
/// matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26, 1179-1193, eq. (2.11)).
const PADE9: [f64; 10] = [
    17643225600.0,
    8821612800.0,
    2075673600.0,
    302702400.0,
    30270240.0,
    2162160.0,
    110880.0,
    3960.0,
    90.0,
    1.0,
];
/// θ_9 of Higham (2005), Table 2.3: for ‖A‖₁ ≤ θ_9 the [9/9] approximant has backward
/// error below the unit roundoff 2^-53.
const THETA9: f64 = 2.097847961257068;

/// Allocation-free matrix exponential of an n×n matrix by scaling and squaring with the
/// [9/9] Padé approximant (Higham 2005, with the fixed degree 9 instead of the 3..13 choice:
/// simpler, and at most one squaring more than the optimal choice).
pub struct Expm {
    n: usize,
    a2: Vec<f64>,
    a4: Vec<f64>,
    a6: Vec<f64>,
    a8: Vec<f64>,
    u: Vec<f64>,
    v: Vec<f64>,
    t: Vec<f64>,
    piv: Vec<usize>,
}

impl Expm {
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n * n];
        Expm { n, a2: z(), a4: z(), a6: z(), a8: z(), u: z(), v: z(), t: z(), piv: vec![0; n] }
    }

    /// Number of squarings that the scaling chose for a matrix of 1-norm `nrm`.
    pub fn squarings(nrm: f64) -> u32 {
        if nrm <= THETA9 {
            0
        } else {
            (nrm / THETA9).log2().ceil().max(0.0) as u32
        }
    }

    /// out = exp(a). `a` is not modified. Returns false if the Padé denominator is singular
    /// (only for non-finite input).
    pub fn exp(&mut self, a: &[f64], out: &mut [f64]) -> bool {
        let n = self.n;
        let s = Self::squarings(norm1(a, n));
        let scale = 0.5f64.powi(s as i32);
        // t = a / 2^s
        for (ti, ai) in self.t.iter_mut().zip(a) {
            *ti = ai * scale;
        }
        matmul(&self.t, &self.t, &mut self.a2, n, n);
        matmul(&self.a2, &self.a2, &mut self.a4, n, n);
        matmul(&self.a4, &self.a2, &mut self.a6, n, n);
        matmul(&self.a4, &self.a4, &mut self.a8, n, n);
        let b = &PADE9;
        // u = t (b9 A8 + b7 A6 + b5 A4 + b3 A2 + b1 I); v = b8 A8 + b6 A6 + b4 A4 + b2 A2 + b0 I
        for k in 0..n * n {
            out[k] = b[9] * self.a8[k] + b[7] * self.a6[k] + b[5] * self.a4[k] + b[3] * self.a2[k];
            self.v[k] = b[8] * self.a8[k] + b[6] * self.a6[k] + b[4] * self.a4[k] + b[2] * self.a2[k];
        }
        for i in 0..n {
            out[i * n + i] += b[1];
            self.v[i * n + i] += b[0];
        }
        matmul(&self.t, out, &mut self.u, n, n);
        // (v − u) r = (v + u)
        for k in 0..n * n {
            let (uk, vk) = (self.u[k], self.v[k]);
            self.t[k] = vk - uk;
            out[k] = vk + uk;
        }
        if !lu_factor(&mut self.t, n, &mut self.piv) {
            return false;
        }
        lu_solve(&self.t, n, &self.piv, out, n);
        for _ in 0..s {
            matmul(out, out, &mut self.u, n, n);
            out.copy_from_slice(&self.u);
        }
        true
    }
}

/// Apply an N×N propagator `p` to the N×m state `x` in place (x ← p·x), using `w` (N×m).
pub fn propagate(p: &[f64], x: &mut [f64], w: &mut [f64], n: usize, m: usize) {
    matmul(p, x, w, n, m);
    x.copy_from_slice(w);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm_rotation_and_nalgebra() {
        // exp([[0, θ], [−θ, 0]]) = [[cos θ, sin θ], [−sin θ, cos θ]], θ = 7 (three squarings)
        let th = 7.0;
        let mut e = Expm::new(2);
        let mut out = [0.0; 4];
        assert!(e.exp(&[0.0, th, -th, 0.0], &mut out));
        let want = [th.cos(), th.sin(), -th.sin(), th.cos()];
        for k in 0..4 {
            assert!((out[k] - want[k]).abs() < 1e-14, "{k}: {} vs {}", out[k], want[k]);
        }
        // a non-normal 4×4 compared with nalgebra's exp
        let a = [
            -1.0, 2.0, 0.5, 0.0, 0.3, -4.0, 1.0, 2.0, 0.0, 0.7, -0.2, 3.0, 1.5, 0.0, -2.0, -6.0,
        ];
        let mut out = [0.0; 16];
        let mut e = Expm::new(4);
        assert!(e.exp(&a, &mut out));
        let na = nalgebra::DMatrix::from_row_slice(4, 4, &a).exp();
        for i in 0..4 {
            for j in 0..4 {
                let d = (out[i * 4 + j] - na[(i, j)]).abs();
                assert!(d < 1e-13 * (1.0 + na[(i, j)].abs()), "({i},{j}) {d:e}");
            }
        }
    }

    #[test]
    fn lu_solves() {
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let orig = a;
        let mut piv = [0; 3];
        assert!(lu_factor(&mut a, 3, &mut piv));
        let mut b = [1.0, 2.0, 3.0];
        lu_solve(&a, 3, &piv, &mut b, 1);
        for i in 0..3 {
            let r: f64 = (0..3).map(|k| orig[i * 3 + k] * b[k]).sum();
            assert!((r - [1.0, 2.0, 3.0][i]).abs() < 1e-14);
        }
    }
}
