//! A map row's carried checks (docs/trim.md §7): along a row of a map of a coupled rotor in a
//! cyclic scheme, most trims are checked with a neighbour's bound coefficients and their own
//! error terms instead of a bound of their own. This module holds every rule of it:
//!
//! * where a point starts ([`MapStart`]: the neighbour's trim start and its coefficients);
//! * how a point's trim was checked ([`TrimCheck`]) and the decisions that make it
//!   ([`estimate`]: the neighbour's coefficients times the point's own error terms;
//!   [`carried_check`]: that estimate within [`CARRY_MARGIN`] of the need, for coefficients
//!   carried fewer than [`CARRY_POINTS`] points; [`own_check`]: the point's own bound within
//!   the need, or the target to try next);
//! * the coefficients a point hands on ([`carried_from`], grown by [`closeness`]);
//! * the row's state ([`Row`]): the points passed by carried checks since the last own bound,
//!   and what the map computes again when a point ends their run or the run breaks off
//!   ([`Settle`]).
//!
//! The map's driver (`analysis::study::map`) and the point's computation (`api::margin`)
//! only call these.

use super::need::{excess, need};
use super::terms::{least_damping, ExponentBound, Sensitivities, TrimErrors};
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

/// The carried estimate of a point's bound over the need: the neighbour's coefficients `s`
/// times the point's own error terms over its FTM's least |Re η|, grown by how much closer
/// its passage eigenvalues have come ([`closeness`] now over `s.closeness`, at least 1), and
/// that factor. None without error terms, without a finite closeness ratio or for a NaN.
pub fn estimate(s: &Sensitivities, errors: Option<TrimErrors>, closeness_now: Option<f64>, least: f64, figures: u32) -> Option<(f64, f64)> {
    // Where the eigenvalues have come closer than where the coefficients were computed, the
    // coefficients grow by the ratio (docs/trim.md §7); none that is a number: no estimate.
    let closer = closeness_now.map(|c| c / s.closeness).filter(|r| r.is_finite()).map(|r| r.max(1.0));
    errors.zip(closer).map(|(e, c)| (c * s.relative(&e, least) / need(figures), c)).filter(|(x, _)| !x.is_nan())
}

/// The carried check of a point: passed when carrying is asked for, the coefficients have
/// been carried fewer than [`CARRY_POINTS`] points and the estimate (over the need, with its
/// closeness factor, [`estimate`]) is within [`CARRY_MARGIN`]: its [`TrimCheck::Carried`]
/// and the coefficients one point older. None: the point needs its own bound.
pub fn carried_check(estimate: Option<(f64, f64)>, s: &Sensitivities, asked: bool) -> Option<(TrimCheck, Sensitivities)> {
    match estimate {
        Some((x, closer)) if asked && s.age < CARRY_POINTS && x <= CARRY_MARGIN => Some((TrimCheck::Carried { estimate: x, closer }, Sensitivities { age: s.age + 1, ..*s })),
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
/// point a carried check passes. A point with its own bound and a drift ends the run and
/// names the points to compute again; one without a drift, or a run that breaks off (the next
/// point jumps to another line, a point failed, the chunk ended), has its last carried point
/// computed again with its own bound first, whose drift settles the rest ([`Settle`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Row<S> {
    pending: Vec<Pending<S>>,
}

/// What a map computes after a transition of its row.
#[derive(Clone, Debug, PartialEq)]
pub enum Settle<S> {
    /// Nothing.
    Done,
    /// These points again, each with its own bound; the run is empty.
    Again(Vec<Pending<S>>),
    /// This last point of the run again, with its own bound; its drift (None where that
    /// fails or gives none) then goes to [`Row::settled`].
    Last(Pending<S>),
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

    /// A point computed from `start`, checked as `check`: a carried check joins the run; an
    /// own bound with a drift ends it, and the points whose estimate grown by the drift (never
    /// shrunk by it) exceeds the need are computed again; an own bound without a drift ends it
    /// as a break-off does ([`Row::break_off`]).
    pub fn point(&mut self, index: usize, check: TrimCheck, start: S) -> Settle<S> {
        match check {
            TrimCheck::Carried { estimate, .. } => {
                self.pending.push(Pending { index, estimate, start });
                Settle::Done
            }
            TrimCheck::Own { drift: Some(d) } => Settle::Again(self.settled(Some(d))),
            TrimCheck::Own { drift: None } => self.break_off(),
        }
    }

    /// The run breaks off without an own bound: its last point, to compute again with its
    /// own bound ([`Settle::Last`]); nothing for an empty run.
    pub fn break_off(&mut self) -> Settle<S> {
        match self.pending.pop() {
            Some(p) => Settle::Last(p),
            None => Settle::Done,
        }
    }

    /// The rest of the run settled by the drift of the point that ended it (None: all of them
    /// again): the points to compute again. The run is empty after.
    pub fn settled(&mut self, drift: Option<f64>) -> Vec<Pending<S>> {
        self.pending.drain(..).filter(|p| needs_own_bound(p.estimate, drift)).collect()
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

    fn coefficients(age: u32) -> Sensitivities {
        Sensitivities { orbit: 1.0, control: 2.0, series: 3.0, border: 4.0, thrust: 5.0, closeness: 2.0, age }
    }

    #[test]
    fn a_carried_check_passes_within_the_margin_when_asked_and_not_carried_too_long() {
        let s = coefficients(3);
        assert_eq!(carried_check(Some((0.3, 1.1)), &s, true), Some((TrimCheck::Carried { estimate: 0.3, closer: 1.1 }, coefficients(4))));
        assert_eq!(carried_check(Some((CARRY_MARGIN, 1.0)), &s, true).map(|c| c.0), Some(TrimCheck::Carried { estimate: CARRY_MARGIN, closer: 1.0 }));
        // Over the margin, not asked for (the run's last point), no estimate, not a number.
        assert_eq!(carried_check(Some((0.51, 1.0)), &s, true), None);
        assert_eq!(carried_check(Some((0.1, 1.0)), &s, false), None);
        assert_eq!(carried_check(None, &s, true), None);
        assert_eq!(carried_check(Some((f64::NAN, 1.0)), &s, true), None);
        // Carried CARRY_POINTS points already: its own bound.
        assert_eq!(carried_check(Some((0.1, 1.0)), &coefficients(CARRY_POINTS - 1), true).map(|c| c.1.age), Some(CARRY_POINTS));
        assert_eq!(carried_check(Some((0.1, 1.0)), &coefficients(CARRY_POINTS), true), None);
    }

    #[test]
    fn the_carried_estimate_grows_where_eigenvalues_come_closer_and_never_shrinks() {
        let s = coefficients(0);
        let e = TrimErrors { orbit: 1e-8, control: 1e-8, series: 0.0, border: 0.0, thrust: 0.0 };
        // (1 + 2)·1e-8 / 0.01 over the need ½·10⁻³ = 6e-3; closeness 3 against 2: × 1.5.
        let (x, c) = estimate(&s, Some(e), Some(3.0), 0.01, 3).unwrap();
        assert!((c - 1.5).abs() < 1e-15 && (x - 9e-3).abs() < 1e-15, "{x} {c}");
        // Farther apart than at the neighbour: the factor stays 1.
        assert_eq!(estimate(&s, Some(e), Some(1.0), 0.01, 3).map(|v| v.1), Some(1.0));
        // No error terms, no closeness, an infinite one, a NaN estimate: none.
        assert_eq!(estimate(&s, None, Some(3.0), 0.01, 3), None);
        assert_eq!(estimate(&s, Some(e), None, 0.01, 3), None);
        assert_eq!(estimate(&s, Some(e), Some(f64::INFINITY), 0.01, 3), None);
        assert_eq!(estimate(&s, Some(TrimErrors { orbit: f64::NAN, ..e }), Some(3.0), 0.01, 3), None);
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

    fn carried(estimate: f64) -> TrimCheck {
        TrimCheck::Carried { estimate, closer: 1.0 }
    }

    #[test]
    fn an_own_bound_with_a_drift_settles_the_run() {
        let mut row = Row::default();
        assert_eq!(row.point(0, TrimCheck::Own { drift: Some(3.0) }, 'z'), Settle::Again(vec![]), "an empty run has nothing to settle");
        for (i, (x, s)) in [(0.2, 'a'), (0.45, 'b'), (0.3, 'c')].into_iter().enumerate() {
            assert_eq!(row.point(i + 1, carried(x), s), Settle::Done);
        }
        assert_eq!(row.pending().len(), 3);
        // A drift of 2.5: 0.45 · 2.5 > 1 is computed again, 0.2 · 2.5 and 0.3 · 2.5 are not.
        assert_eq!(row.point(4, TrimCheck::Own { drift: Some(2.5) }, 'd'), Settle::Again(vec![Pending { index: 2, estimate: 0.45, start: 'b' }]));
        assert!(row.pending().is_empty(), "the run is empty after its own bound");
        // A drift that is not a number: all of them again.
        row.point(5, carried(0.01), 'e');
        assert_eq!(row.point(6, TrimCheck::Own { drift: Some(f64::NAN) }, 'f'), Settle::Again(vec![Pending { index: 5, estimate: 0.01, start: 'e' }]));
    }

    #[test]
    fn an_own_bound_without_a_drift_or_a_break_off_computes_the_last_point_first() {
        let mut row: Row<u8> = Row::default();
        assert_eq!(row.break_off(), Settle::Done, "nothing to compute after an empty run");
        assert_eq!(row.point(0, TrimCheck::Own { drift: None }, 0), Settle::Done);
        row.point(1, carried(0.2), 10);
        row.point(2, carried(0.4), 20);
        row.point(3, carried(0.1), 30);
        // An own bound without a drift: the last carried point is computed with its own bound,
        // and its drift 2.6 settles the others (0.4 · 2.6 > 1 again, 0.2 · 2.6 not).
        assert_eq!(row.point(4, TrimCheck::Own { drift: None }, 40), Settle::Last(Pending { index: 3, estimate: 0.1, start: 30 }));
        assert_eq!(row.settled(Some(2.6)).iter().map(|p| p.index).collect::<Vec<_>>(), vec![2]);
        assert!(row.pending().is_empty());
        // Failure path: a break-off whose last point's own computation failed (no drift): all
        // the rest again.
        row.point(7, carried(0.05), 70);
        row.point(8, carried(0.05), 80);
        assert_eq!(row.break_off(), Settle::Last(Pending { index: 8, estimate: 0.05, start: 80 }));
        assert_eq!(row.settled(None).iter().map(|p| p.index).collect::<Vec<_>>(), vec![7]);
        assert!(row.pending().is_empty());
    }

    #[test]
    fn a_start_off_the_line_drops_what_belongs_to_the_line() {
        let trim = TrimStart { y0: [0.1; 4], controls: [0.2; 4], derivatives: Some((1, [1.0; 16], [[0.5; 16]; 4])), tolerance: Some(1e-6), orbit: None };
        let s = coefficients(2);
        let mut start = MapStart { trim, carried: Some(s) };
        let older = MapStart { trim: TrimStart { y0: [0.0; 4], controls: [0.1; 4], ..trim }, carried: None };
        let ex = start.extrapolate(&older);
        assert_eq!((ex.trim.y0, ex.trim.controls, ex.carried), ([0.2; 4], [0.30000000000000004; 4], Some(s)));
        start.off_the_line();
        assert_eq!((start.trim.derivatives, start.carried, start.trim.tolerance), (None, None, Some(1e-6)));
    }
}
