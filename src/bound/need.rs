//! What a number of significant figures asks of the trim's bound (docs/trim.md): the need
//! ½·10^−f, the first target tried, the excess of a bound over the need and the next
//! point's aimed target.

use super::terms::ExponentBound;

/// The first target tried for `figures` figures: 10^−(f+3) (docs/trim.md).
pub fn first_target(figures: u32) -> f64 {
    10f64.powi(-(figures as i32 + 3))
}

/// Half a unit of the `figures`-th figure, relative: ½·10^−f (the need of [`excess`]).
pub fn need(figures: u32) -> f64 {
    0.5 * 10f64.powi(-(figures as i32))
}

/// How much the bound must shrink to leave `figures` figures with a safety factor of 10
/// on every damping value (≤ 1 when it already does): max over the blade's exponents of
/// bound_i / (½·10^−f·|Re η_i|).
pub fn excess(b: &ExponentBound, figures: u32) -> f64 {
    let need = need(figures);
    // A bound that is not a number leaves no figure known.
    b.bounds.iter().zip(&b.exponents).map(|(&bi, e)| bi / (need * e.re.abs())).map(|v| if v.is_nan() { f64::INFINITY } else { v }).fold(0.0, f64::max)
}

/// The next point's first target: the one that leaves its excess x at `share` of the need
/// (the bound is about proportional to τ), at most 10^−(f+3); None for an excess that is
/// not a positive number.
pub fn aimed(tau: f64, x: f64, figures: u32, share: f64) -> Option<f64> {
    (x.is_finite() && x > 0.0).then(|| (tau * share / x).min(first_target(figures)))
}
