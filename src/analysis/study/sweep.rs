//! Parameter sweeps: the exponents of every mode over a range of one parameter, followed
//! continuously, and stability maps over two parameters. Points are independent, so a
//! sweep can be split into shards (`--shard i/n`: every n-th point) and merged.

use crate::base::sort::sort_by;
use crate::api::{self, ApiError, FtmRequest};
use crate::model::trim::TrimStart;
use crate::model::params;
use crate::floquet::spectrum::C64;
use serde::{Deserialize, Serialize};

/// One axis of a sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Axis {
    pub param: String,
    pub from: f64,
    pub to: f64,
    pub points: usize,
}

pub const MAX_POINTS: usize = 100_000;
/// A sharded grid: its shards stream their points (`--shard i/n`) and `study merge` joins
/// them, so it may be larger than a sweep held in one process (a 1000 × 1000 map).
pub const MAX_SHARDED_POINTS: usize = 10_000_000;

impl Axis {
    /// Check the parameter name, the range and the point count.
    pub fn validate(&self) -> Result<(), ApiError> {
        let def = params::find(&self.param).ok_or_else(|| ApiError::Choice {
            field: "sweep parameter",
            value: self.param.clone(),
            allowed: params::known_names(),
        })?;
        for v in [self.from, self.to] {
            params::check(def, v)?;
        }
        if !(2..=MAX_POINTS).contains(&self.points) {
            return Err(ApiError::Range {
                field: "points",
                value: self.points.to_string(),
                min: "2".into(),
                max: MAX_POINTS.to_string(),
            });
        }
        Ok(())
    }
    pub fn value(&self, i: usize) -> f64 {
        self.from + (self.to - self.from) * i as f64 / (self.points - 1) as f64
    }
}

/// One evaluated point (a JSON line of a shard).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Point {
    /// Index in the whole grid (row-major over the axes).
    pub index: usize,
    pub values: Vec<f64>,
    pub exponents: Option<Vec<C64>>,
    /// Each exponent's error estimate, in the order of `exponents` (null without one; shards
    /// of earlier versions have none). JSON writes an infinite estimate (unknown) as null,
    /// read back as infinity.
    #[serde(default, deserialize_with = "unknown_as_infinite")]
    pub errors: Option<Vec<f64>>,
    /// max Re η: negative means stable.
    pub margin: Option<f64>,
    /// The margin's error ([`crate::floquet::estimate::margin_error`]): the point is decided where |margin| exceeds it
    /// (null without estimates, and where it is infinite: then `errors` holds a null).
    #[serde(default)]
    pub margin_error: Option<f64>,
    pub error: Option<String>,
}

/// Read a list of estimates whose unknown (infinite) entries JSON wrote as null.
fn unknown_as_infinite<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    let v: Option<Vec<Option<f64>>> = Option::deserialize(d)?;
    Ok(v.map(|v| v.into_iter().map(|x| x.unwrap_or(f64::INFINITY)).collect()))
}

/// The grid size of a sweep.
pub fn grid_size(axes: &[Axis]) -> usize {
    axes.iter().map(|a| a.points).product()
}

/// Parameter values of grid index `idx` (row-major: the last axis varies fastest).
pub fn grid_values(axes: &[Axis], mut idx: usize) -> Vec<f64> {
    let mut v = vec![0.0; axes.len()];
    for (k, a) in axes.iter().enumerate().rev() {
        v[k] = a.value(idx % a.points);
        idx /= a.points;
    }
    v
}

/// Evaluate one grid point; a failure is recorded in the point, not raised.
pub fn point(base: &FtmRequest, axes: &[Axis], index: usize) -> Point {
    point_to(base, axes, index, None, None).0
}

/// [`point`] with the trim solved to what `trim_figures` figures need
/// ([`api::FtmConfig::trim_figures`]; None: the tightest).
pub fn point_figures(base: &FtmRequest, axes: &[Axis], index: usize, trim_figures: Option<u32>) -> Point {
    point_to(base, axes, index, None, trim_figures).0
}

/// [`point`] with the trim started from `warm` ([`warm_or_cold`]) and solved to what
/// `trim_figures` need; also returns the point's trim as the next start.
fn point_to(base: &FtmRequest, axes: &[Axis], index: usize, warm: Option<TrimStart>, trim_figures: Option<u32>) -> (Point, Option<TrimStart>) {
    let values = grid_values(axes, index);
    let mut req = base.clone();
    for (a, v) in axes.iter().zip(&values) {
        let name = params::find(&a.param).map(|d| d.name).unwrap_or(&a.param);
        req.params.insert(name.to_string(), *v);
    }
    let run = |w| api::FtmConfig::from_request(&req).and_then(|c| api::run_exponents_from(&api::FtmConfig { trim_figures, ..c }, w));
    match warm_or_cold(warm, run) {
        Ok((exponents, errors, next)) => {
            let margin = exponents.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
            let margin_error = errors.as_ref().map(|e| crate::floquet::estimate::margin_error(&exponents, e));
            (Point { index, values, exponents: Some(exponents), errors, margin: Some(margin), margin_error, error: None }, Some(next))
        }
        Err(e) => (Point { index, values, exponents: None, errors: None, margin: None, margin_error: None, error: Some(e.to_string()) }, None),
    }
}

/// `run(warm)`; when a warm start fails, `run(None)` from a cold start, so a warm start
/// never turns a point into a failure.
pub fn warm_or_cold<S: Copy, T>(warm: Option<S>, run: impl Fn(Option<S>) -> Result<T, ApiError>) -> Result<T, ApiError> {
    match (warm, run(warm)) {
        (Some(_), Err(_)) => run(None),
        (_, r) => r,
    }
}

/// Points of `indices` in order, each trim started from the previous points' (extrapolated
/// linearly from the last two when both succeeded): the neighbours of an evenly spaced
/// sweep are close, so Newton shooting needs fewer iterations.
pub fn points_warm(base: &FtmRequest, axes: &[Axis], indices: impl IntoIterator<Item = usize>) -> Vec<Point> {
    points_warm_to(base, axes, indices, None)
}

/// [`points_warm`] with the trims solved to what `trim_figures` figures need.
pub fn points_warm_to(base: &FtmRequest, axes: &[Axis], indices: impl IntoIterator<Item = usize>, trim_figures: Option<u32>) -> Vec<Point> {
    let mut out = Vec::new();
    let (mut last, mut older): (Option<TrimStart>, Option<TrimStart>) = (None, None);
    for i in indices {
        let warm = match (last, older) {
            (Some(a), Some(b)) => Some(a.extrapolate(&b)),
            (a, _) => a,
        };
        let (p, next) = point_to(base, axes, i, warm, trim_figures);
        older = if next.is_some() { last } else { None };
        last = next;
        out.push(p);
    }
    out
}

/// Indices of shard `i` of `n` (every n-th point, starting at i).
pub fn shard_indices(total: usize, i: usize, n: usize) -> impl Iterator<Item = usize> {
    (i..total).step_by(n.max(1))
}

/// Modes followed across a one-parameter sweep.
#[derive(Clone, Debug, Serialize)]
pub struct Tracked {
    pub values: Vec<f64>,
    /// `modes[m][i]`: exponent of mode m at point i, with Im η unwrapped (continuous,
    /// no jump at ±½) — so it may leave (−½, ½]. None where the point failed.
    pub modes: Vec<Vec<Option<C64>>>,
    pub margin: Vec<Option<f64>>,
    /// Parameter values where the margin crosses zero (linear interpolation).
    pub boundaries: Vec<f64>,
    /// Intervals where an oscillatory mode's frequency locks to a multiple of ½ per rev.
    pub locked: Vec<Locked>,
    pub failed: Vec<usize>,
}

/// Frequency locking: over consecutive points a complex-conjugate pair of modes has real
/// multipliers (Im η at a multiple of ½) of different magnitude, so one frequency carries two
/// dampings; on at least one side of the interval the two are a conjugate pair again, or the
/// interval is the whole sweep (`open`, only for negative multipliers: a pair of real negative
/// multipliers has no constant-coefficient counterpart, so it is a locked pair).
#[derive(Clone, Debug, Serialize)]
pub struct Locked {
    /// The two tracked modes (indices into `Tracked::modes`), the less damped first inside.
    pub modes: [usize; 2],
    /// Every blade's copy of the same pair (n identical blades repeat it n times), `modes` first.
    pub copies: Vec<[usize; 2]>,
    /// First and last point of the interval (indices into `values`).
    pub first: usize,
    pub last: usize,
    /// Their parameter values; the onset and end lie within one grid step outside.
    pub from: f64,
    pub to: f64,
    /// The fractional frequency it locks at: 0 (positive multipliers: locked at a whole
    /// number per rev, or simply overdamped) or 0.5 (negative multipliers).
    pub at: f64,
    /// No conjugate pair on either side: the sweep is locked from end to end.
    pub open: bool,
}

/// Im η is a multiple of ½ to rounding: the multiplier is real.
fn real_multiplier(e: C64) -> bool {
    (2.0 * e.im - (2.0 * e.im).round()).abs() < 1e-9
}

/// a and b are a conjugate pair (Im η modulo 1), to a relative 1e-6.
fn conjugates(a: C64, b: C64) -> bool {
    let scale = a.re.abs().max(b.re.abs()).max(1e-12);
    let im = a.im + b.im;
    (a.re - b.re).abs() <= 1e-6 * scale && (im - im.round()).abs() <= 1e-6 && !real_multiplier(a)
}

/// Equal to a relative 1e-6: two blades' copies of one mode (or the two of a pair outside).
fn same_damping(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-12)
}

/// Maximal runs of points where mode `m` has a real multiplier; a failed point inside a run
/// (real on both sides) does not split it.
fn real_runs(modes: &[Vec<Option<C64>>], m: usize) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut open: Option<(usize, usize)> = None;
    for (i, e) in modes[m].iter().enumerate() {
        match e {
            Some(e) if real_multiplier(*e) => open = Some(open.map_or((i, i), |(f, _)| (f, i))),
            Some(_) => out.extend(open.take()),
            None => {}
        }
    }
    out.extend(open);
    out
}

/// The locked intervals of tracked modes (see [`Locked`]); every blade's copy of one
/// interval is one entry.
fn locked_intervals(values: &[f64], modes: &[Vec<Option<C64>>]) -> Vec<Locked> {
    let at = |m: usize, i: usize| modes[m].get(i).copied().flatten();
    let runs: Vec<Vec<(usize, usize)>> = (0..modes.len()).map(|m| real_runs(modes, m)).collect();
    let mut used: Vec<(usize, usize)> = Vec::new(); // (mode, first point) already paired
    let mut found: Vec<Locked> = Vec::new();
    for m in 0..modes.len() {
        for &(first, last) in &runs[m] {
            if used.contains(&(m, first)) {
                continue;
            }
            let valid: Vec<usize> = (first..=last).filter(|&i| at(m, i).is_some()).collect();
            let mid = valid[valid.len() / 2];
            let edge = |k: usize, j: Option<usize>| match (j.and_then(|j| at(m, j)), j.and_then(|j| at(k, j))) {
                (Some(a), Some(b)) => conjugates(a, b),
                _ => false,
            };
            let before = first.checked_sub(1);
            let after = Some(last + 1).filter(|&j| j < values.len());
            let candidate = |k: usize| {
                k != m && !used.contains(&(k, first)) && runs[k].contains(&(first, last))
                    && !same_damping(at(m, mid).unwrap().re, at(k, mid).unwrap().re)
            };
            let paired = (0..modes.len()).find(|&k| candidate(k) && (edge(k, before) || edge(k, after)));
            let half = (at(m, mid).unwrap().im.abs().fract() - 0.5).abs() < 0.25;
            let whole = first == 0 && last + 1 == values.len() && half;
            let Some((k, open)) = paired.map(|k| (k, false)).or_else(|| (0..modes.len()).find(|&k| whole && candidate(k)).map(|k| (k, true))) else {
                continue;
            };
            // Every blade's copy of the two branches: the same run and the same dampings. Which
            // copy pairs with which is not defined for identical blades; they are paired in order.
            let like = |x: usize| -> Vec<usize> {
                (0..modes.len())
                    .filter(|&j| !used.contains(&(j, first)) && runs[j].contains(&(first, last)) && same_damping(at(j, mid).unwrap().re, at(x, mid).unwrap().re))
                    .collect()
            };
            let (ms, ks) = (like(m), like(k));
            let upper = if at(m, mid).unwrap().re >= at(k, mid).unwrap().re { 0 } else { 1 };
            let copies: Vec<[usize; 2]> = ms.iter().zip(&ks).map(|(&a, &b)| if upper == 0 { [a, b] } else { [b, a] }).collect();
            for p in &copies {
                used.extend([(p[0], first), (p[1], first)]);
            }
            found.push(Locked {
                modes: copies[0],
                copies,
                first,
                last,
                from: values[first],
                to: values[last],
                at: if half { 0.5 } else { 0.0 },
                open,
            });
        }
    }
    found
}

/// Follow modes through points sorted along one axis: each point's exponents are paired
/// with the previous point's (predicted linearly from the two before), nearest first, with
/// Im η compared modulo 1, so neither re-ordering by the eigen-solver nor the principal
/// branch makes a mode jump.
pub fn track(points: &[Point]) -> Tracked {
    let values: Vec<f64> = points.iter().map(|p| p.values[0]).collect();
    let nmodes = points.iter().filter_map(|p| p.exponents.as_ref().map(|e| e.len())).max().unwrap_or(0);
    let mut modes: Vec<Vec<Option<C64>>> = vec![Vec::with_capacity(points.len()); nmodes];
    let mut last: Vec<Option<C64>> = vec![None; nmodes];
    let mut prev: Vec<Option<C64>> = vec![None; nmodes];
    let mut failed = Vec::new();
    for p in points {
        let Some(ex) = p.exponents.as_ref().filter(|e| e.len() == nmodes) else {
            failed.push(p.index);
            for m in modes.iter_mut() {
                m.push(None);
            }
            continue;
        };
        if last.iter().all(|l| l.is_none()) {
            for (m, e) in ex.iter().enumerate() {
                modes[m].push(Some(*e));
                last[m] = Some(*e);
            }
            continue;
        }
        let predicted: Vec<C64> = (0..nmodes)
            .map(|m| match (last[m], prev[m]) {
                (Some(l), Some(q)) => C64 { re: 2.0 * l.re - q.re, im: 2.0 * l.im - q.im },
                (Some(l), None) => l,
                _ => C64 { re: 0.0, im: 0.0 },
            })
            .collect();
        let mut cand = Vec::with_capacity(nmodes * nmodes);
        for (m, pr) in predicted.iter().enumerate() {
            for (k, e) in ex.iter().enumerate() {
                let dim = (e.im - pr.im) - (e.im - pr.im).round();
                cand.push(((e.re - pr.re).hypot(dim), m, k));
            }
        }
        sort_by(&mut cand, |a, b| a.0.total_cmp(&b.0));
        let mut taken_m = vec![false; nmodes];
        let mut taken_k = vec![false; nmodes];
        let mut assign = vec![0usize; nmodes];
        for (_, m, k) in cand {
            if !taken_m[m] && !taken_k[k] {
                taken_m[m] = true;
                taken_k[k] = true;
                assign[m] = k;
            }
        }
        for m in 0..nmodes {
            let e = ex[assign[m]];
            // Unwrap Im η next to the previous value of this mode.
            let im = match last[m] {
                Some(l) => e.im + (l.im - e.im).round(),
                None => e.im,
            };
            let u = C64 { re: e.re, im };
            modes[m].push(Some(u));
            prev[m] = last[m];
            last[m] = Some(u);
        }
    }
    let margin: Vec<Option<f64>> = points.iter().map(|p| p.margin).collect();
    let mut boundaries = Vec::new();
    for i in 1..points.len() {
        if let (Some(a), Some(b)) = (margin[i - 1], margin[i]) {
            if (a < 0.0) != (b < 0.0) {
                let (x0, x1) = (values[i - 1], values[i]);
                boundaries.push(x0 + (x1 - x0) * a / (a - b));
            }
        }
    }
    let locked = locked_intervals(&values, &modes);
    Tracked { values, modes, margin, boundaries, locked, failed }
}

/// A finished sweep.
#[derive(Clone, Debug, Serialize)]
pub struct Sweep {
    pub axes: Vec<Axis>,
    pub points: Vec<Point>,
    /// One-parameter sweeps: the modes followed along the axis.
    pub tracked: Option<Tracked>,
    /// Two-parameter sweeps: `margin[i][j]` at (axis 0 value i, axis 1 value j).
    pub map: Option<Vec<Vec<Option<f64>>>>,
    pub failed: usize,
}

/// Assemble points (from one run or merged shards) into a sweep.
pub fn assemble(axes: Vec<Axis>, mut points: Vec<Point>) -> Result<Sweep, ApiError> {
    sort_by(&mut points, |a, b| a.index.cmp(&b.index));
    points.dedup_by_key(|p| p.index);
    let total = grid_size(&axes);
    if points.len() != total {
        return Err(ApiError::Conflict(format!(
            "the sweep has {total} points but {} were given: a shard is missing or belongs to another sweep",
            points.len()
        )));
    }
    let failed = points.iter().filter(|p| p.error.is_some()).count();
    let (tracked, map) = if axes.len() == 1 {
        (Some(track(&points)), None)
    } else {
        let (n0, n1) = (axes[0].points, axes[1].points);
        let map = (0..n0).map(|i| (0..n1).map(|j| points[i * n1 + j].margin).collect()).collect();
        (None, Some(map))
    };
    Ok(Sweep { axes, points, tracked, map, failed })
}

/// Run a whole sweep in this process.
pub fn sweep(base: &FtmRequest, axes: Vec<Axis>) -> Result<Sweep, ApiError> {
    sweep_to(base, axes, None)
}

/// [`sweep`] with the trims solved to what `trim_figures` figures need.
pub fn sweep_to(base: &FtmRequest, axes: Vec<Axis>, trim_figures: Option<u32>) -> Result<Sweep, ApiError> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(ApiError::Conflict("a sweep has one or two parameters".into()));
    }
    for a in &axes {
        a.validate()?;
    }
    if grid_size(&axes) > MAX_POINTS {
        return Err(ApiError::Range {
            field: "points",
            value: grid_size(&axes).to_string(),
            min: "2".into(),
            max: MAX_POINTS.to_string(),
        });
    }
    // Validate the base once, so a bad base is one error rather than a failed sweep.
    crate::api::FtmConfig { trim_figures, ..crate::api::FtmConfig::from_request(base)? }.validate()?;
    let points = points_warm_to(base, &axes, 0..grid_size(&axes), trim_figures);
    assemble(axes, points)
}
