//! A map row's carried checks (docs/trim.md §7): along a row of a map of a coupled rotor in a
//! cyclic scheme, most trims are checked with a neighbour's bound coefficients and their own
//! error terms instead of a bound of their own. This module holds every rule of it:
//!
//! * where a point starts ([`MapStart`]: the neighbour's trim start and its coefficients);
//! * how a point's trim was checked ([`TrimCheck`]) and the two decisions that make it
//!   ([`carried_check`]: the carried estimate within [`CARRY_MARGIN`] of the need;
//!   [`own_check`]: the point's own bound within the need, or the target to try next);
//! * the coefficients a point hands on ([`carried_from`], grown by [`closeness`]);
//! * the row's state ([`Row`]): the points passed by carried checks since the last own bound,
//!   settled by the drift of the own bound that ends their run.
//!
//! The map's driver (`analysis::study::map`) and the point's computation (`api::margin`)
//! only call these.

use super::need::{excess, need};
use super::terms::{least_damping, ExponentBound, Sensitivities};
use crate::floquet::spectrum::C64;
use crate::model::trim::TrimStart;

/// Points a map carries a bound's coefficients along its row before computing them again.
pub const CARRY_POINTS: u32 = 8;
/// The share of the need a carried check may use: the rest covers how the coefficients
/// change along the row (docs/trim.md §7 measures it).
pub const CARRY_MARGIN: f64 = 0.5;

/// Where a map point starts: the neighbour's trim start and, along a row, the coefficients
/// of the neighbour's bound it may be checked with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapStart {
    pub trim: TrimStart,
    pub carried: Option<Sensitivities>,
}

impl MapStart {
    /// A start that carries no coefficients.
    pub fn of(trim: TrimStart) -> MapStart {
        MapStart { trim, carried: None }
    }
    /// Linear extrapolation of the trim start from the two before (an evenly spaced row);
    /// the coefficients are this start's.
    pub fn extrapolate(&self, older: &MapStart) -> MapStart {
        MapStart { trim: self.trim.extrapolate(&older.trim), carried: self.carried }
    }
    /// The start of a point off this one's row or column: the trim Jacobian, ∂M/∂x_u and
    /// the coefficients belong to the neighbour's line and are dropped.
    pub fn off_the_line(&mut self) {
        self.trim.derivatives = None;
        self.carried = None;
    }
}

/// How a map point's trim was checked (docs/trim.md §7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrimCheck {
    /// With a neighbour's coefficients and its own error terms: their estimate of the
    /// bound over the need (at most [`CARRY_MARGIN`]), and the factor it includes for
    /// eigenvalues that have come closer (at least 1).
    Carried { estimate: f64, closer: f64 },
    /// With its own bound (or none needed: the tightest trim). `drift`: where the start
    /// carried a neighbour's coefficients, the point's own bound over their estimate at
    /// the same trim (over the need both).
    Own { drift: Option<f64> },
}

/// The carried check of a point: passed (its [`TrimCheck::Carried`]) when carrying is asked
/// for and the estimate (over the need, with the closeness factor) is within
/// [`CARRY_MARGIN`]; None: the point needs its own bound.
pub fn carried_check(estimate: Option<(f64, f64)>, carry: bool) -> Option<TrimCheck> {
    match estimate {
        Some((x, closer)) if carry && x <= CARRY_MARGIN => Some(TrimCheck::Carried { estimate: x, closer }),
        _ => None,
    }
}

/// The trim a point must be solved to again: `target` (0: the tightest) and the drift of
/// its own bound against the carried estimate, as in [`TrimCheck::Own`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Retry {
    pub target: f64,
    pub drift: Option<f64>,
}

/// The own-bound check of a point trimmed to `tau`: its bound's excess `x` over the need
/// (≤ 1 passes), against the carried estimate it had (for the drift). Over the need: the
/// target smaller by the excess (times 2), or the tightest where the excess is not finite.
pub fn own_check(x: f64, tau: f64, estimate: Option<f64>) -> Result<TrimCheck, Retry> {
    let drift = estimate.map(|e| x / e);
    if x.is_nan() || x > 1.0 {
        return Err(Retry { target: if x.is_finite() { tau / (2.0 * x) } else { 0.0 }, drift });
    }
    Ok(TrimCheck::Own { drift })
}

/// The coefficients a map carries from a point's own bound, with the closeness of its
/// FTM's passage eigenvalues ([`closeness`]); None without them. Only a cyclic scheme's FTM
/// gives the passage eigenvalues the bound's own exponents come from (R's, distinct in
/// general), and only blades coupled by inflow carry: an uncoupled rotor's bound is one
/// blade's 4 × 4 and cheap, and a carried check without κ was not safe for it
/// (docs/trim.md §7). The coefficients are normalised by the bound's own least |Re η|
/// (RK4) and the check divides by the FTM's: they are grown so that at this point the
/// estimate with the FTM's is at least the bound's own excess.
pub fn carried_from(b: &ExponentBound, exponents: &[C64], mu: &[C64], figures: u32) -> Option<Sensitivities> {
    if b.border_error.is_none() {
        return None;
    }
    let closeness = closeness(exponents, mu).filter(|c| c.is_finite())?;
    let s = b.sensitivities()?;
    let least = least_damping(exponents);
    let need = need(figures);
    let (own, estimate) = (excess(b, figures), s.relative(&b.errors(), least) / need);
    let grow = if estimate > 0.0 { (own / estimate).max(1.0) } else { 1.0 };
    grow.is_finite().then(|| Sensitivities { closeness, ..s.scaled(grow) })
}

/// max_i (m/|Re η_i|)/d_i over the passage eigenvalues μ_i (their exponents η_i in the same
/// order, m the least |Re η|, d_i the distance from μ_i to the nearest other μ): a bound's
/// coefficient of mode i grows like 1/d_i where two eigenvalues meet, and enters the
/// carried coefficients weighted by m/|Re η_i|. None for fewer than two; ∞ where two
/// coincide or a damping is 0.
pub fn closeness(exponents: &[C64], mu: &[C64]) -> Option<f64> {
    if mu.len() < 2 || mu.len() != exponents.len() {
        return None;
    }
    let m = least_damping(exponents);
    let mut most = 0.0f64;
    for (i, a) in mu.iter().enumerate() {
        let d = mu.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, b)| (a.re - b.re).hypot(a.im - b.im)).fold(f64::INFINITY, f64::min);
        let k = m / exponents[i].re.abs() / d;
        most = most.max(if k.is_nan() { f64::INFINITY } else { k });
    }
    Some(most)
}

/// A point passed by a carried check, waiting for the own bound that ends its run.
#[derive(Clone, Debug, PartialEq)]
pub struct Pending<S> {
    /// Its place in the chunk.
    pub index: usize,
    /// The carried check's estimate (over the need).
    pub estimate: f64,
    /// The start it was computed from, to compute it again from.
    pub start: S,
}

/// A map row's run of carried checks: empty after an own bound, growing by one with each
/// point a carried check passes, settled when a point with its own bound ends the run
/// ([`Row::own`]) or when the run breaks off without one ([`Row::end`], then [`Row::own`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Row<S> {
    pending: Vec<Pending<S>>,
}

impl<S> Default for Row<S> {
    fn default() -> Self {
        Row { pending: Vec::new() }
    }
}

impl<S> Row<S> {
    /// The points waiting.
    pub fn pending(&self) -> &[Pending<S>] {
        &self.pending
    }

    /// A point passed by a carried check joins the run.
    pub fn carried(&mut self, index: usize, estimate: f64, start: S) {
        self.pending.push(Pending { index, estimate, start });
    }

    /// A point with its own bound (drift as in [`TrimCheck::Own`]) ends the run: the points
    /// of the run to compute again with their own bound, those whose estimate grown by the
    /// drift (never shrunk by it) exceeds the need; all of them without a drift. The run is
    /// empty after.
    pub fn own(&mut self, drift: Option<f64>) -> Vec<Pending<S>> {
        self.pending.drain(..).filter(|p| needs_own_bound(p.estimate, drift)).collect()
    }

    /// The run breaks off without an own bound (the next point jumps to another line, a
    /// point failed, the chunk ended): its last point, to compute again with its own bound
    /// (its drift, or None where that fails, then settles the rest through [`Row::own`]);
    /// None for an empty run.
    pub fn end(&mut self) -> Option<Pending<S>> {
        self.pending.pop()
    }
}

/// Whether a point passed by a carried check with estimate `x` (over the need) must be
/// computed again with its own bound, given the drift of the own bound that ended its run
/// (None: its run had none): the estimate grown by the drift, never shrunk by it, exceeds
/// the need.
fn needs_own_bound(x: f64, drift: Option<f64>) -> bool {
    match drift {
        Some(d) if !d.is_nan() => {
            let grown = x * d.max(1.0);
            grown.is_nan() || grown > 1.0
        }
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_carried_point_is_computed_again_where_the_drift_leaves_less_than_the_need() {
        assert!(!needs_own_bound(0.4, Some(1.2)));
        assert!(!needs_own_bound(0.5, Some(2.0)));
        assert!(needs_own_bound(0.5, Some(2.01)));
        // A drift below 1 does not loosen the check; none (or not a number) recomputes.
        assert!(!needs_own_bound(0.5, Some(0.5)));
        assert!(needs_own_bound(0.1, None));
        assert!(needs_own_bound(0.1, Some(f64::NAN)));
        assert!(needs_own_bound(0.0, Some(f64::INFINITY)));
    }

    #[test]
    fn a_carried_check_passes_within_the_margin_and_only_when_asked() {
        assert_eq!(carried_check(Some((0.3, 1.1)), true), Some(TrimCheck::Carried { estimate: 0.3, closer: 1.1 }));
        assert_eq!(carried_check(Some((CARRY_MARGIN, 1.0)), true), Some(TrimCheck::Carried { estimate: CARRY_MARGIN, closer: 1.0 }));
        // Over the margin, not asked for (the run's last point, or carried too long), no estimate.
        assert_eq!(carried_check(Some((0.51, 1.0)), true), None);
        assert_eq!(carried_check(Some((0.1, 1.0)), false), None);
        assert_eq!(carried_check(None, true), None);
        assert_eq!(carried_check(Some((f64::NAN, 1.0)), true), None);
    }

    #[test]
    fn an_own_bound_passes_within_the_need_or_names_the_next_target() {
        assert_eq!(own_check(0.8, 1e-6, Some(0.4)), Ok(TrimCheck::Own { drift: Some(2.0) }));
        assert_eq!(own_check(1.0, 1e-6, None), Ok(TrimCheck::Own { drift: None }));
        // Over the need: the target smaller by twice the excess, the drift kept.
        assert_eq!(own_check(4.0, 1e-6, Some(2.0)), Err(Retry { target: 1.25e-7, drift: Some(2.0) }));
        // No number, or an infinite excess: the tightest.
        assert_eq!(own_check(f64::NAN, 1e-6, None), Err(Retry { target: 0.0, drift: None }));
        assert_eq!(own_check(f64::INFINITY, 1e-6, None), Err(Retry { target: 0.0, drift: None }));
    }

    #[test]
    fn a_row_settles_its_carried_points_with_the_drift_of_the_own_bound_that_ends_the_run() {
        let mut row = Row::default();
        assert!(row.own(None).is_empty(), "an empty run has nothing to settle");
        row.carried(1, 0.2, 'a');
        row.carried(2, 0.45, 'b');
        row.carried(3, 0.3, 'c');
        assert_eq!(row.pending().len(), 3);
        // A drift of 2.5: 0.45 · 2.5 > 1 is computed again, 0.2 · 2.5 and 0.3 · 2.5 are not.
        let again = row.own(Some(2.5));
        assert_eq!(again, vec![Pending { index: 2, estimate: 0.45, start: 'b' }]);
        assert!(row.pending().is_empty(), "the run is empty after its own bound");
        // No drift (the own bound had no carried estimate to compare): all computed again.
        row.carried(5, 0.01, 'd');
        row.carried(6, 0.02, 'e');
        assert_eq!(row.own(None).iter().map(|p| p.index).collect::<Vec<_>>(), vec![5, 6]);
    }

    #[test]
    fn a_run_that_breaks_off_computes_its_last_point_and_settles_the_rest_by_it() {
        let mut row: Row<u8> = Row::default();
        assert_eq!(row.end(), None, "nothing to compute after an empty run");
        row.carried(1, 0.2, 10);
        row.carried(2, 0.4, 20);
        row.carried(3, 0.1, 30);
        // The last point is computed with its own bound: its drift 2.6 settles the others
        // (0.4 · 2.6 > 1 is computed again, 0.2 · 2.6 is not).
        assert_eq!(row.end(), Some(Pending { index: 3, estimate: 0.1, start: 30 }));
        assert_eq!(row.own(Some(2.6)).iter().map(|p| p.index).collect::<Vec<_>>(), vec![2]);
        // Failure path: the last point's own computation failed (no drift): all the rest again.
        row.carried(7, 0.05, 70);
        row.carried(8, 0.05, 80);
        assert_eq!(row.end().map(|p| p.index), Some(8));
        assert_eq!(row.own(None).iter().map(|p| p.index).collect::<Vec<_>>(), vec![7]);
        assert!(row.pending().is_empty());
    }

    #[test]
    fn a_start_off_the_line_drops_what_belongs_to_the_line() {
        let trim = TrimStart { y0: [0.1; 4], controls: [0.2; 4], derivatives: Some((1, [1.0; 16], [[0.5; 16]; 4])), tolerance: Some(1e-6), orbit: None };
        let s = Sensitivities { orbit: 1.0, control: 2.0, series: 3.0, border: 4.0, thrust: 5.0, closeness: 1.5, age: 2 };
        let mut start = MapStart { trim, carried: Some(s) };
        let older = MapStart { trim: TrimStart { y0: [0.0; 4], controls: [0.1; 4], ..trim }, carried: None };
        let ex = start.extrapolate(&older);
        assert_eq!((ex.trim.y0, ex.trim.controls, ex.carried), ([0.2; 4], [0.30000000000000004; 4], Some(s)));
        start.off_the_line();
        assert_eq!((start.trim.derivatives, start.carried, start.trim.tolerance), (None, None, Some(1e-6)));
    }
}
