//! The error estimate of an FTM's exponents: the same FTM computed once more at a looser
//! setting (the companion), and each exponent's distance to the companion's nearest.
//!
//! Why a looser companion estimates the error of the run itself: with η the exact
//! exponent, η₁ the run's and η₂ the companion's, |η₁ − η₂| ≥ |η₂ − η| − |η₁ − η|, which is
//! at least |η₁ − η| whenever the companion's error is at least twice the run's. A method
//! whose error follows its setting makes it about 10 (adaptive, tolerance × 10) or 2^p
//! (order p, half the steps) times the run's, so the difference overestimates the run's
//! error by about that factor; docs/numerics.md §11 measures how often it covers.
//! A looser companion costs less than the run (an adaptive method's work grows as
//! tol^(−1/p)); docs/numerics.md §11 gives the measured ratios.
//!
//! Exponents are compared modulo i (Im η is known modulo 1 per rev, as ln Λ is modulo 2πi).

use crate::base::sort::sort_by;
use crate::floquet::spectrum::C64;

/// The setting of the companion FTM.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Companion {
    /// An adaptive method at this tolerance.
    Tol(f64),
    /// A fixed-step run with this many steps per revolution.
    Steps(u64),
}

impl std::fmt::Display for Companion {
    /// "tol 1e-7" or "100 steps".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Companion::Tol(t) => write!(f, "tol {t:e}"),
            Companion::Steps(k) => write!(f, "{k} steps"),
        }
    }
}

/// The fixed-step companions of a run of `k` steps per revolution over `passages`: first
/// [`companion_steps`], then, where that fails, twice the steps per passage.
pub fn step_companions(k: u64, passages: u64) -> [Companion; 2] {
    let p = passages.max(1);
    [Companion::Steps(companion_steps(k, p)), Companion::Steps(2 * k.div_ceil(p).max(1) * p)]
}

/// The companion of an adaptive run at `tol`: 10·tol, or tol/10 where 10·tol would pass
/// `tol_max` (the largest tolerance a method takes).
pub fn companion_tol(tol: f64, tol_max: f64) -> f64 {
    let t = if tol * 10.0 <= tol_max { tol * 10.0 } else { tol / 10.0 };
    // 1e-6 × 10 is 9.999999999999999e-6 in binary: the decimal value a user would type.
    format!("{t:.12e}").parse().unwrap_or(t)
}

/// The companion of a fixed-step run of `k` steps per revolution over passages of
/// 2π/`passages` (1 for the full-revolution schemes; a cyclic scheme takes ⌈k/n⌉ steps per
/// passage): half the steps per passage, or twice as many where there is one.
pub fn companion_steps(k: u64, passages: u64) -> u64 {
    let per = k.div_ceil(passages.max(1)).max(1);
    let fewer = per / 2;
    if fewer >= 1 {
        fewer * passages.max(1)
    } else {
        2 * per * passages.max(1)
    }
}

/// |a − b| with Im taken modulo 1: the distance of two exponents as multipliers see them.
pub fn distance(a: C64, b: C64) -> f64 {
    let dr = a.re - b.re;
    let di = a.im - b.im;
    let di = di - di.round();
    dr.hypot(di)
}

/// The share of the FTM's error, as the exponents see it, that every exponent is given at
/// least ([`seen_by_all`]).
pub const FLOOR_SHARE: f64 = 0.1;

/// Each estimate `d_i` raised to at least [`FLOOR_SHARE`] of the FTM's error as the other
/// exponents see it: an exponent's error δη is δΛ/(2πΛ) to first order, so the difference
/// δΛ_j = 2π|Λ_j| d_j that exponent j shows is an error of the same FTM that reaches every
/// eigenvalue, the more the smaller |Λ_i| (a strongly damped mode). Two runs of one method
/// can happen to agree on one exponent while both are off (DREBS4 at tol 1e-6 on
/// `inflow-4-blade-hover`: an inflow mode at Re η = −0.34 off by 3.9e-10 with a difference of
/// 9.9e-12, its lag modes' 1.5e-8).
pub fn seen_by_all(run: &[C64], d: &[f64]) -> Vec<f64> {
    let modulus = |e: &C64| (std::f64::consts::TAU * e.re).exp();
    let seen = run.iter().zip(d).map(|(e, d)| d * modulus(e)).filter(|x| x.is_finite()).fold(0.0, f64::max);
    run.iter().zip(d).map(|(e, &d)| d.max(FLOOR_SHARE * seen / modulus(e))).collect()
}

/// How close, in units of the sum of their estimates, two exponents are grouped by
/// [`shared`]: the n copies of an uncoupled blade's exponent split by rounding and by the
/// integration's error, by up to about 3× their individual estimates (DHPCG at tol 1e-8 on
/// three blades).
pub const GROUPING: f64 = 4.0;

/// For each exponent of `run`, its distance (modulo i) to the nearest exponent of
/// `companion`, each of the companion's used once (the closest pairs matched first), so
/// that two exponents of the run never both lean on one of the companion's. With fewer
/// exponents in the companion than in the run, the unmatched get infinity.
pub fn differences(run: &[C64], companion: &[C64]) -> Vec<f64> {
    let d = matched(run, companion);
    // Im η is known modulo 1, so no difference exceeds about ½: beyond a quarter the two
    // runs do not locate the exponent at all, and their difference says nothing of its error.
    d.into_iter().map(|x| if x > UNRESOLVED { f64::INFINITY } else { x }).collect()
}

/// A difference beyond which an exponent's estimate is infinite ([`differences`]).
pub const UNRESOLVED: f64 = 0.25;

/// [`differences`] before the limit.
fn matched(run: &[C64], companion: &[C64]) -> Vec<f64> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(run.len() * companion.len());
    for (i, &a) in run.iter().enumerate() {
        for (j, &b) in companion.iter().enumerate() {
            pairs.push((distance(a, b), i, j));
        }
    }
    sort_by(&mut pairs, |x, y| x.0.total_cmp(&y.0));
    let mut out = vec![f64::INFINITY; run.len()];
    let mut done = vec![false; run.len()];
    let mut used = vec![false; companion.len()];
    for (d, i, j) in pairs {
        if !done[i] && !used[j] {
            out[i] = d;
            done[i] = true;
            used[j] = true;
        }
    }
    out
}

/// Each exponent's estimate `d` raised to the largest in its group, and at least half the
/// group's spread: exponents closer than [`GROUPING`] times the sum of their estimates
/// (modulo i), directly or through others. Their
/// matching to the companion's is ambiguous (the n copies of an uncoupled blade's exponent
/// split by rounding and by the integration's error, and the nearest copy of the
/// companion's may belong to another), so none of them is known better than the worst.
pub fn shared(run: &[C64], d: &[f64]) -> Vec<f64> {
    let n = run.len();
    let mut group: Vec<usize> = (0..n).collect();
    fn root(g: &mut [usize], mut i: usize) -> usize {
        while g[i] != i {
            g[i] = g[g[i]];
            i = g[i];
        }
        i
    }
    for i in 0..n {
        for j in i + 1..n {
            if distance(run[i], run[j]) <= GROUPING * (d[i] + d[j]) {
                let (a, b) = (root(&mut group, i), root(&mut group, j));
                group[a] = b;
            }
        }
    }
    let mut worst = vec![0.0f64; n];
    let roots: Vec<usize> = (0..n).map(|i| root(&mut group, i)).collect();
    for i in 0..n {
        worst[roots[i]] = worst[roots[i]].max(d[i]);
        for j in 0..i {
            if roots[j] == roots[i] {
                worst[roots[i]] = worst[roots[i]].max(distance(run[i], run[j]) / 2.0);
            }
        }
    }
    (0..n).map(|i| worst[roots[i]]).collect()
}

/// The error of the margin m = max Re η from each exponent's estimate, such that |m| beyond
/// it decides the sign exactly where the verdict does (stable: max(Re η + e) < 0; unstable:
/// max(Re η − e) > 0): m − max(Re η − e) for m ≥ 0, max(Re η + e) − m below.
pub fn margin_error(exponents: &[C64], errors: &[f64]) -> f64 {
    let m = exponents.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    let upper = exponents.iter().zip(errors).map(|(x, e)| x.re + e).fold(f64::NEG_INFINITY, f64::max);
    let lower = exponents.iter().zip(errors).map(|(x, e)| x.re - e).fold(f64::NEG_INFINITY, f64::max);
    // |m| ≤ e exactly where neither max(Re η − e_i) > 0 (unstable) nor max(Re η + e_i) < 0
    // (stable) decides.
    if m >= 0.0 {
        m - lower
    } else {
        upper - m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64 { re, im }
    }

    #[test]
    fn exponents_compare_modulo_i() {
        assert!((distance(c(-0.1, 0.499), c(-0.1, -0.499)) - 0.002).abs() < 1e-12);
        assert!((distance(c(0.0, 0.0), c(0.003, 0.004)) - 0.005).abs() < 1e-15);
    }

    #[test]
    fn each_companion_exponent_is_matched_once() {
        // The run's two exponents are both nearest the companion's first: the closer one
        // takes it, the other the next.
        let run = [c(-0.10, 0.2), c(-0.11, 0.2)];
        let comp = [c(-0.101, 0.2), c(-0.2, 0.2)];
        let d = differences(&run, &comp);
        assert!((d[0] - 0.001).abs() < 1e-12, "{d:?}");
        assert!((d[1] - 0.09).abs() < 1e-12, "{d:?}");
        assert_eq!(differences(&run, &comp[..1])[1], f64::INFINITY);
    }

    #[test]
    fn overlapping_discs_share_the_largest_estimate() {
        // Three copies of one exponent split by 3e-8, one with a lucky near match; a far
        // exponent keeps its own.
        let run = [c(-0.3, 0.1), c(-0.3, 0.1 + 1.5e-8), c(-0.3, 0.1 + 3e-8), c(-0.1, 0.4)];
        let d = [1.7e-8, 1.3e-8, 1.1e-9, 5e-9];
        assert_eq!(shared(&run, &d), vec![1.7e-8, 1.7e-8, 1.7e-8, 5e-9]);
        // Copies 3.4e-8 apart with estimates of 1e-9 each are 17× the sum apart: their own.
        let d = [1e-9, 1e-9, 1e-9, 1e-9];
        assert_eq!(shared(&run[..1].iter().chain(&[c(-0.3, 0.1 + 3.4e-8)]).copied().collect::<Vec<_>>(), &d[..2]), vec![1e-9, 1e-9]);
        // Two copies 4e-8 apart with estimates 6e-9: one group, half the spread.
        let two = [c(-0.3, 0.1), c(-0.3, 0.1 + 4e-8)];
        let h = shared(&two, &[6e-9, 5e-9]);
        assert!((h[0] - 2e-8).abs() < 1e-15 && h[0] == h[1], "{h:?}");
    }

    #[test]
    fn a_strongly_damped_mode_gets_a_share_of_the_ftms_error() {
        // |Λ| = e^(−2π·0.34) = 0.118 against 0.99: a tenth of 1.5e-8 · 0.99 / 0.118.
        let run = [c(-0.0016, 0.4), c(-0.34, 0.0)];
        let f = seen_by_all(&run, &[1.5e-8, 1e-11]);
        assert_eq!(f[0], 1.5e-8);
        let want = 0.1 * 1.5e-8 * (std::f64::consts::TAU * -0.0016f64).exp() / (std::f64::consts::TAU * -0.34f64).exp();
        assert!((f[1] - want).abs() < 1e-22 && f[1] > 1.2e-9, "{f:?}");
    }

    #[test]
    fn the_margin_decides_where_the_verdict_does() {
        // +0.01 ± 0.001 surely grows although −0.05 ± 0.1 could too: unstable, decided.
        let e = margin_error(&[c(0.01, 0.4), c(-0.05, 0.1)], &[0.001, 0.1]);
        assert!((e - 0.001).abs() < 1e-15, "{e}");
        // −0.01 ± 0.001 and −0.05 ± 0.1: the second may grow; undecided (|m| ≤ e).
        let e = margin_error(&[c(-0.01, 0.4), c(-0.05, 0.1)], &[0.001, 0.1]);
        assert!(0.01 <= e && (e - 0.06).abs() < 1e-15, "{e}");
        // A difference beyond a quarter per rev is no estimate.
        assert_eq!(differences(&[c(0.8, 0.3)], &[c(0.2, -0.3)]), vec![f64::INFINITY]);
    }

    #[test]
    fn companions_are_looser_and_differ() {
        assert_eq!(companion_tol(1e-6, 1.0), 1e-5);
        assert_eq!(companion_tol(0.5, 1.0), 0.05);
        assert_eq!(companion_steps(200, 1), 100);
        assert_eq!(companion_steps(1, 1), 2);
        // Cyclic, 4 blades: 200 per rev is 50 per passage; the companion 25 per passage.
        assert_eq!(companion_steps(200, 4), 100);
        // 6 per rev on 4 blades is 2 per passage; the companion 1 per passage (4 per rev).
        assert_eq!(companion_steps(6, 4), 4);
        // One step per passage: twice as many.
        assert_eq!(companion_steps(3, 4), 8);
    }
}
