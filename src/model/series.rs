//! Smooth periodic functions of ψ as Fourier series: E of them side by side ([`Series`]),
//! fitted from samples and checked between them, evaluated with one table of cos jψ, sin jψ
//! ([`harmonics_table`], [`sum_series`]) or with the recurrence as it goes ([`series_at`]).
//! The rotor's A(ψ) rows and the inflow border are such series.

use serde::Serialize;
use std::f64::consts::TAU;

/// Largest deviation allowed between the Fourier series of A's dense rows and the
/// dual-number rows, relative to the largest entry.
pub const A_SERIES_TARGET: f64 = 1e-12;

/// E smooth periodic functions of ψ as Fourier series side by side:
/// r(ψ) = Σ_{j=0}^{H} (c_j cos jψ + s_j sin jψ).
#[derive(Clone, Debug, Serialize)]
pub struct Series<const E: usize> {
    /// Harmonics kept (H).
    pub harmonics: usize,
    /// Samples the coefficients came from.
    pub samples: usize,
    /// Largest |series − sampled function| at the azimuths between the samples.
    pub truncation_error: f64,
    /// Largest |entry| over the samples.
    pub scale: f64,
    #[serde(skip)]
    cos: Vec<[f64; E]>,
    #[serde(skip)]
    sin: Vec<[f64; E]>,
}

impl<const E: usize> Series<E> {
    /// Fit the series of `flat` (blade 0's entries at ψ): M samples, doubled from 64
    /// to 1024 until the series matches `flat` to [`A_SERIES_TARGET`] (relative to the
    /// largest entry) at the M points between the samples. None if it never does.
    pub fn fit(flat: impl Fn(f64) -> [f64; E]) -> Option<Series<E>> {
        Self::fit_to(flat, A_SERIES_TARGET)
    }

    /// [`Series::fit`] to a relative `target` (64 samples first, or 32 for a target of
    /// 1e-8 and looser).
    pub fn fit_to(flat: impl Fn(f64) -> [f64; E], target: f64) -> Option<Series<E>> {
        let mut m = if target >= 1e-8 { 32 } else { 64 };
        while m <= 1024 {
            let dpsi = TAU / (2 * m) as f64;
            let pts: Vec<[f64; E]> = (0..2 * m).map(|j| flat(j as f64 * dpsi)).collect();
            let scale = pts.iter().flat_map(|p| p.iter()).fold(0.0f64, |a, v| a.max(v.abs())).max(f64::MIN_POSITIVE);
            let trig: Vec<(f64, f64)> = (0..m).map(|i| (TAU * i as f64 / m as f64).sin_cos()).collect();
            let half = m / 2;
            let mut cos = vec![[0.0; E]; half];
            let mut sin = vec![[0.0; E]; half];
            for k in 0..half {
                for (j, p) in pts.iter().step_by(2).enumerate() {
                    let (sn, cs) = trig[(k * j) % m];
                    for e in 0..E {
                        cos[k][e] += p[e] * cs;
                        sin[k][e] += p[e] * sn;
                    }
                }
                let w = if k == 0 { 1.0 / m as f64 } else { 2.0 / m as f64 };
                for e in 0..E {
                    cos[k][e] *= w;
                    sin[k][e] *= w;
                }
            }
            // The fewest harmonics whose dropped tail is negligible against the target.
            let tail = |h: usize| -> f64 {
                (0..E).map(|e| (h + 1..half).map(|k| cos[k][e].abs() + sin[k][e].abs()).sum::<f64>()).fold(0.0, f64::max)
            };
            let mut h = half - 1;
            while h > 1 && tail(h - 1) < 0.1 * target * scale {
                h -= 1;
            }
            cos.truncate(h + 1);
            sin.truncate(h + 1);
            let mut s = Series { harmonics: h, samples: m, truncation_error: 0.0, scale, cos, sin };
            let mut err = 0.0f64;
            let mut tab = vec![(0.0, 0.0); h + 1];
            for (j, p) in pts.iter().enumerate().skip(1).step_by(2) {
                let mut v = [0.0; E];
                harmonics_table(j as f64 * dpsi, &mut tab);
                sum_series(&s.cos, &s.sin, &tab, &mut v);
                for e in 0..E {
                    err = err.max((v[e] - p[e]).abs());
                }
            }
            s.truncation_error = err;
            if err <= target * scale {
                return Some(s);
            }
            m *= 2;
        }
        None
    }

    /// The coefficients of r(ψ + φ): c′_j = c_j cos jφ + s_j sin jφ, s′_j = s_j cos jφ − c_j sin jφ.
    pub(super) fn shifted(&self, phi: f64) -> Coefficients<E> {
        let mut tab = vec![(0.0, 0.0); self.harmonics + 1];
        harmonics_table(phi, &mut tab);
        let mut c = self.cos.clone();
        let mut s = self.sin.clone();
        for (j, &(cj, sj)) in tab.iter().enumerate() {
            for e in 0..E {
                c[j][e] = self.cos[j][e] * cj + self.sin[j][e] * sj;
                s[j][e] = self.sin[j][e] * cj - self.cos[j][e] * sj;
            }
        }
        (c, s)
    }
}

/// (cos jψ, sin jψ) for j = 0..tab.len() by the angle-addition recurrence.
#[inline]
pub(super) fn harmonics_table(psi: f64, tab: &mut [(f64, f64)]) {
    let (s1, c1) = psi.sin_cos();
    let (mut c, mut s) = (1.0, 0.0);
    for t in tab.iter_mut() {
        *t = (c, s);
        let cn = c * c1 - s * s1;
        s = s * c1 + c * s1;
        c = cn;
    }
}

/// v = Σ_j cos[j]·tab[j].0 + sin[j]·tab[j].1.
#[inline]
pub(super) fn sum_series<const E: usize>(cos: &[[f64; E]], sin: &[[f64; E]], tab: &[(f64, f64)], v: &mut [f64; E]) {
    let mut acc = [0.0; E];
    for ((cj, sj), &(c, s)) in cos.iter().zip(sin).zip(tab) {
        for e in 0..E {
            acc[e] += cj[e] * c + sj[e] * s;
        }
    }
    *v = acc;
}

/// A blade's series (its coefficients) at ψ, with cos jψ, sin jψ by the angle-addition
/// recurrence as it goes (no table).
#[inline]
pub(super) fn series_at<const E: usize>(coefficients: &Coefficients<E>, psi: f64) -> [f64; E] {
    let (s1, c1) = psi.sin_cos();
    let (mut c, mut s) = (1.0, 0.0);
    let mut acc = [0.0; E];
    for (cj, sj) in coefficients.0.iter().zip(&coefficients.1) {
        for e in 0..E {
            acc[e] += cj[e] * c + sj[e] * s;
        }
        let cn = c * c1 - s * s1;
        s = s * c1 + c * s1;
        c = cn;
    }
    acc
}

/// The cos and sin coefficients of one blade's series, E entries per harmonic.
pub(super) type Coefficients<const E: usize> = (Vec<[f64; E]>, Vec<[f64; E]>);

