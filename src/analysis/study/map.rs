//! Stability-map points as the page computes them: a chunk of points, each reduced to its
//! least damped mode (damping and degree of freedom), each trim started from the previous
//! point's in the chunk (mostly along a row of the grid: the page's coarse-to-fine order
//! steps along rows and jumps between them; extrapolated from the two before it where the
//! three are evenly spaced on a row or column), so the trim needs fewer iterations; a
//! warm-started point that fails is computed again from a cold start ([`warm_or_cold`]), so
//! a warm start never turns a point into a failure.

use super::sweep::warm_or_cold;
use crate::api::{self, ApiError, FtmRequest, MarginPoint};
use crate::model::params;
use crate::model::trim::TrimStart;
use serde::Serialize;

/// The least damped mode of one point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Margin {
    /// max Re η over the modes (per radian of azimuth; positive is unstable).
    pub damping: f64,
    /// Its degree of freedom ("flap", "lag" or "inflow").
    pub dof: &'static str,
    /// The estimate of `damping`'s error ([`crate::floquet::estimate::margin_error`]): the
    /// point's sign is decided only where |damping| exceeds it (None without an estimate).
    pub error: Option<f64>,
    /// The target the point's trim was solved to (1e-12: the tightest).
    pub tolerance: f64,
}

/// Chunks larger than this are refused (a chunk is one worker task: it must stay short).
pub const MAX_CHUNK: usize = 4096;

/// The margins of the points `values` (`names.len()` values a point, in the order of
/// `names`) of the rotor `base`: one result a point, in order; a point's error is its own.
/// An unknown parameter name or a ragged `values` is the call's error.
pub fn margins(base: &FtmRequest, names: &[String], values: &[f64]) -> Result<Vec<Result<Margin, String>>, ApiError> {
    margins_to(base, names, values, None)
}

/// [`margins`] with each trim solved to what `trim_figures` figures need
/// ([`crate::api::FtmConfig::trim_figures`]; None: the tightest).
pub fn margins_to(base: &FtmRequest, names: &[String], values: &[f64], trim_figures: Option<u32>) -> Result<Vec<Result<Margin, String>>, ApiError> {
    let names: Vec<&'static str> = names
        .iter()
        .map(|n| params::find(n).map(|d| d.name).ok_or_else(|| ApiError::Conflict(format!("map parameter '{n}' is not a parameter (the catalogue lists them)"))))
        .collect::<Result<_, _>>()?;
    if names.is_empty() || values.len() % names.len() != 0 {
        return Err(ApiError::Conflict(format!("map values: {} numbers are not whole points of {} values", values.len(), names.len())));
    }
    let count = values.len() / names.len();
    if count > MAX_CHUNK {
        return Err(ApiError::Range { field: "map chunk points", value: count.to_string(), min: "1".into(), max: MAX_CHUNK.to_string() });
    }
    if let Some(f) = trim_figures {
        if !(api::FIGURES_MIN..=api::FIGURES_MAX).contains(&f) {
            return Err(ApiError::Range { field: "trim_figures", value: f.to_string(), min: api::FIGURES_MIN.to_string(), max: api::FIGURES_MAX.to_string() });
        }
    }
    let request = |point: &[f64]| {
        let mut req = base.clone();
        for (name, v) in names.iter().zip(point) {
            req.params.insert(name.to_string(), *v);
        }
        req
    };
    let run = |point: &[f64], start: Option<TrimStart>| {
        let req = request(point);
        warm_or_cold(start, |w| api::FtmConfig::from_request(&req).and_then(|c| api::run_margin_from(&api::FtmConfig { trim_figures, ..c }, w)))
    };
    let points: Vec<&[f64]> = values.chunks(names.len()).collect();
    Ok(drive(&points, &run))
}

/// The margins of `points` in order, each computed by `run(point, start)` from the previous
/// point's start.
fn drive<F: Fn(&[f64], Option<TrimStart>) -> Result<MarginPoint, ApiError>>(points: &[&[f64]], run: &F) -> Vec<Result<Margin, String>> {
    let mut out = Vec::with_capacity(points.len());
    let mut warm: Option<TrimStart> = None;
    // The start before `warm` (its point's), while the two lie on the current line.
    let mut older: Option<TrimStart> = None;
    let mut previous: Option<&[f64]> = None;
    let mut before: Option<&[f64]> = None;
    for &point in points {
        // The trim Jacobian and ∂M/∂x_u carry to a point along the same row or column only:
        // a chunk of the coarse-to-fine order also jumps between rows, and a Broyden start
        // (and the bound's control part) from a distant point's derivatives is no start.
        if previous.is_some_and(|p| jumps(p, point)) {
            if let Some(w) = warm.as_mut() {
                w.derivatives = None;
            }
        }
        // Three evenly spaced points of one row or column (a chunk of a grid row): the start
        // extrapolated from the two before, as a sweep's is (`sweep::points_warm_to`).
        let start = match (previous, before, &warm, &older) {
            (Some(p), Some(b), Some(w), Some(o)) if evenly_spaced(b, p, point) => Some(w.extrapolate(o)),
            _ => warm,
        };
        before = previous;
        previous = Some(point);
        match run(point, start) {
            Ok(p) => {
                out.push(Ok(Margin { damping: p.margin.0, dof: p.margin.1, error: p.error, tolerance: p.tolerance }));
                older = warm.replace(p.next);
            }
            Err(e) => {
                (warm, older) = (None, None);
                out.push(Err(e.to_string()));
            }
        }
    }
    out
}

/// Whether a and b differ in more than one coordinate (not on one row or column).
fn jumps(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).filter(|(x, y)| x != y).count() > 1
}

/// c − b = b − a in one coordinate (to a relative 1e-9), the others equal.
fn evenly_spaced(a: &[f64], b: &[f64], c: &[f64]) -> bool {
    let moved: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i] || b[i] != c[i]).collect();
    match moved[..] {
        [i] => {
            let (d1, d2) = (b[i] - a[i], c[i] - b[i]);
            d1 != 0.0 && (d2 - d1).abs() <= 1e-9 * d1.abs()
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::{drive, evenly_spaced};
    use crate::api::{ApiError, MarginPoint};
    use crate::model::trim::TrimStart;
    use std::cell::RefCell;

    #[test]
    fn a_point_starts_from_the_one_before_on_its_line_and_a_failure_is_its_own() {
        // A row of three evenly spaced points, a jump to another row, a failing point.
        let values = [[0.0, 1.0], [1.0, 1.0], [2.0, 1.0], [0.0, 2.0], [1.0, 2.0], [2.0, 2.0]];
        let refs: Vec<&[f64]> = values.iter().map(|v| &v[..]).collect();
        let starts = RefCell::new(Vec::new());
        let run = |point: &[f64], start: Option<TrimStart>| {
            starts.borrow_mut().push(start.map(|s| (s.controls[0], s.derivatives.is_some())));
            if point == [1.0, 2.0] {
                return Err(ApiError::Conflict("point (1, 2) fails".into()));
            }
            // The next start's θ0 is the point's x (an evenly spaced row extrapolates it).
            let derivatives = Some((4, [0.0; 16], [[0.0; 16]; 4]));
            let next = TrimStart { y0: [0.0; 4], controls: [point[0], 0.0, 0.0, 0.0], derivatives, tolerance: None, orbit: None };
            Ok(MarginPoint { margin: (-point[0] - 10.0 * point[1], "lag"), error: None, tolerance: 1e-6, next })
        };
        let out: Vec<Result<f64, String>> = drive(&refs, &run).into_iter().map(|m| m.map(|m| m.damping)).collect();
        // Point 2 starts from 2·1 − 0 (extrapolated); point 3 (a jump) from 2 without the
        // derivatives; point 5 after the failure cold.
        assert_eq!(*starts.borrow(), vec![None, Some((0.0, true)), Some((2.0, true)), Some((2.0, false)), Some((0.0, true)), None]);
        assert_eq!(out[..4], [Ok(-10.0), Ok(-11.0), Ok(-12.0), Ok(-20.0)]);
        assert!(out[4].as_ref().is_err_and(|e| e.contains("(1, 2)")) && out[5] == Ok(-22.0), "{out:?}");
    }

    #[test]
    fn extrapolation_only_along_evenly_spaced_rows_and_columns() {
        // A grid row (linspace's rounding included) and a column.
        let xs: Vec<f64> = (0..5).map(|i| 0.2 + 0.2 * i as f64 / 99.0).collect();
        assert!(evenly_spaced(&[xs[0], 1.2], &[xs[1], 1.2], &[xs[2], 1.2]));
        assert!(evenly_spaced(&[0.3, 0.8], &[0.3, 0.808], &[0.3, 0.816]));
        // Uneven, a jump to another row, a corner, a repeated point.
        assert!(!evenly_spaced(&[0.2, 1.2], &[0.25, 1.2], &[0.31, 1.2]));
        assert!(!evenly_spaced(&[0.2, 1.2], &[0.25, 1.2], &[0.3, 1.3]));
        assert!(!evenly_spaced(&[0.2, 1.2], &[0.25, 1.2], &[0.25, 1.3]));
        assert!(!evenly_spaced(&[0.2, 1.2], &[0.2, 1.2], &[0.2, 1.2]));
    }
}
