//! What a number of significant figures asks of the trim's bound (docs/trim.md): the need
//! ½·10^−f, the first target tried, the excess of a bound over the need (measured on the
//! FTM's exponents) and the next point's aimed target.

use super::terms::ExponentBound;
use crate::floquet::estimate::distance;
use crate::floquet::spectrum::C64;

/// The first target tried for `figures` figures: 10^−(f+3) (docs/trim.md).
pub fn first_target(figures: u32) -> f64 {
    10f64.powi(-(figures as i32 + 3))
}

/// Half a unit of the `figures`-th figure, relative: ½·10^−f (the need of [`excess`]).
pub fn need(figures: u32) -> f64 {
    0.5 * 10f64.powi(-(figures as i32))
}

/// How much the bound must shrink to leave `figures` figures with a safety factor of 10
/// on every damping value of the FTM (≤ 1 when it already does): max over the bound's
/// exponents of bound_i / (½·10^−f·|Re η_i|), η_i the FTM's exponent nearest (modulo i) to
/// the bound's i-th. The figures asked for are the FTM's: near the stability boundary the
/// bound's own exponents (RK4, 32 steps) can be far from zero where the FTM's are not, and a
/// need measured on them passed trims that flipped the FTM's sign (docs/trim.md §7). With no
/// FTM exponents, the bound's own.
pub fn excess(b: &ExponentBound, figures: u32, ftm: &[C64]) -> f64 {
    let need = need(figures);
    let nearest = |list: &[C64], e: &C64| list.iter().enumerate().min_by(|x, y| distance(*x.1, *e).total_cmp(&distance(*y.1, *e))).map(|(i, _)| i);
    // A bound that is not a number leaves no figure known.
    let ratio = |bi: f64, re: f64| if (bi / (need * re.abs())).is_nan() { f64::INFINITY } else { bi / (need * re.abs()) };
    // Each bound exponent on its nearest FTM exponent, and each FTM exponent with the bound of
    // its nearest bound exponent: where two of one side crowd onto one of the other (near a
    // coalescence), the other's least damped is not left out.
    let one = b.bounds.iter().zip(&b.exponents).map(|(&bi, e)| ratio(bi, nearest(ftm, e).map_or(e.re, |j| ftm[j].re))).fold(0.0, f64::max);
    let other = ftm.iter().filter_map(|e| nearest(&b.exponents, e).map(|i| ratio(b.bounds[i], e.re))).fold(0.0, f64::max);
    one.max(other)
}

/// The next point's first target: the one that leaves its excess x at `share` of the need
/// (the bound is about proportional to τ), at most 10^−(f+3); None for an excess that is
/// not a positive number.
pub fn aimed(tau: f64, x: f64, figures: u32, share: f64) -> Option<f64> {
    (x.is_finite() && x > 0.0).then(|| (tau * share / x).min(first_target(figures)))
}

#[cfg(test)]
mod tests {
    use super::{excess, ExponentBound};
    use crate::floquet::spectrum::C64;

    fn c(re: f64, im: f64) -> C64 {
        C64 { re, im }
    }

    #[test]
    fn the_excess_is_measured_on_the_nearest_ftm_exponent() {
        // Two bound exponents, bounds 1e-7 and 1e-6; at 3 figures the need is 5e-4·|Re η|.
        let b = ExponentBound::new(0.0, 0.0, 0.0, vec![c(-1e-3, 0.4), c(-0.3, 0.25)], vec![1e-7, 1e-6], vec![0.0; 2], vec![0.0; 2], vec![]);
        // On its own exponents: max(1e-7/5e-7, 1e-6/1.5e-4) = 0.2.
        assert!((excess(&b, 3, &[]) - 0.2).abs() < 1e-12);
        // The FTM's least damped mode at −1e-5 (its Im 1.4: the same mode modulo i): 20.
        let ftm = [c(-0.31, -0.75), c(-1e-5, 1.4)];
        assert!((excess(&b, 3, &ftm) - 20.0).abs() < 1e-9, "{}", excess(&b, 3, &ftm));
        // Two bound exponents crowd onto one FTM exponent; the FTM's other, less damped one
        // still counts, with the bound of its nearest (1e-7 / (5e-4 · 1e-4) = 2; one way
        // only it would be 0.1).
        let crowd = ExponentBound::new(0.0, 0.0, 0.0, vec![c(-0.020, 0.5), c(-0.021, 0.5)], vec![1e-7, 1e-6], vec![0.0; 2], vec![0.0; 2], vec![]);
        let x = excess(&crowd, 3, &[c(-1e-4, 0.5), c(-0.020, 0.5)]);
        assert!((x - 2.0).abs() < 1e-9, "{x}");
        // At zero damping no figure is known.
        assert_eq!(excess(&b, 3, &[c(0.0, 0.4), c(-0.3, 0.25)]), f64::INFINITY);
    }
}
