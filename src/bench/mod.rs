//! Benchmarks: one code for the native CLI (`floquet-lab bench`) and the page
//! (`www/bench.html`, driven headless by `tests/e2e/bench.mjs`), so that wasm and native
//! time the same work. `./build.sh bench` runs both and writes BENCHMARKS.md.
//!
//! * [`calibrate_plan`]: per method × scheme × blades, the setting (tolerance or step
//!   count) calibrated for r significant figures with [`crate::analysis::study::calibrate`] against
//!   [`crate::analysis::study::reference`] (sparse evaluation; full takes the same setting).
//! * [`time_case`]: the median time of one FTM for a case in an evaluation mode
//!   (timing by repetition, [`crate::analysis::study::run::time_repeated`]).
//! * [`time_a_eval`]: the time of one A(ψ) evaluation; [`op_counts`]: its operation count.
//! * [`sweep_chunk`]: a stretch of a parameter sweep, the way `study sweep` computes it.
//!
//! Nothing here asserts a time: the figures are reported, the targets are read off them.

use crate::base::sort::sort_by;
use crate::api::{self, ApiError, FtmConfig, FtmRequest};
use crate::base::clock::now_seconds;
use crate::floquet::{self, Scheme};
use crate::integrators::{LinearOde, Method, Stats};
use crate::model::dual::{Scalar, D4};
use crate::model::{trim, AEval, EvalMode, Rotor};
use crate::base::named::Named;
use crate::analysis::study::run::{time_repeated, Setting};
use crate::analysis::study::sweep::{self, Axis};
use crate::analysis::study::{calibrate, reference};
use serde::{Deserialize, Serialize};

pub mod hub;
use std::hint::black_box;

/// The rotor of every benchmark: the paper's rotor (`paper-fitted`, whose exponents are
/// the paper's Table 2), with n blades.
pub const BENCH_PRESET: &str = "paper-fitted";
/// Blade counts benchmarked.
pub const BLADES: &[usize] = &[1, 3, 4, 5, 8];
/// Significant figures the settings are calibrated for.
pub const FIGURES: u32 = 3;

/// One benchmark case: a method in a scheme on n blades, at its calibrated setting.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Case {
    pub method: String,
    pub scheme: String,
    pub blades: usize,
    pub setting: Setting,
    /// Figures reached at the setting in the calibration.
    pub figures: u32,
}

/// A method × scheme × blades that could not be calibrated.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CalibrationFailure {
    pub method: String,
    pub scheme: String,
    pub blades: usize,
    pub error: String,
}

/// Calibrated cases.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plan {
    pub preset: String,
    pub figures: u32,
    pub cases: Vec<Case>,
    pub failures: Vec<CalibrationFailure>,
    /// Wall time of the calibration, seconds.
    pub seconds: f64,
}

/// The bench rotor with `blades` blades (trimmed once per call).
pub fn bench_rotor(blades: usize, eval: EvalMode) -> Result<Rotor, ApiError> {
    let mut cfg = FtmConfig::preset(BENCH_PRESET)?;
    cfg.blades = blades;
    cfg.eval = eval;
    Ok(api::build_rotor(&cfg)?.0)
}

/// Rotors by blade count, trimmed once.
pub struct Rotors {
    one: Rotor,
    cache: Vec<Rotor>,
}

impl Rotors {
    pub fn new() -> Result<Rotors, ApiError> {
        Ok(Rotors { one: bench_rotor(1, EvalMode::Sparse)?, cache: Vec::new() })
    }
    /// The rotor with `blades` blades in this evaluation and A(ψ) mode.
    pub fn get(&mut self, blades: usize, eval: EvalMode, a_eval: AEval) -> &mut Rotor {
        let i = match self.cache.iter().position(|r| r.blades == blades) {
            Some(i) => i,
            None => {
                self.cache.push(self.one.with_blades(blades));
                self.cache.len() - 1
            }
        };
        let r = &mut self.cache[i];
        if r.mode != eval {
            r.set_mode(eval);
        }
        r.set_a_eval(a_eval);
        r
    }
}

fn method(name: &str) -> Result<Method, ApiError> {
    Method::from_name(name).ok_or_else(|| ApiError::Choice { field: "method", value: name.into(), allowed: Method::names() })
}

fn scheme(name: &str) -> Result<Scheme, ApiError> {
    Scheme::from_name(name).ok_or_else(|| ApiError::Choice { field: "scheme", value: name.into(), allowed: Scheme::names() })
}

fn eval_mode(name: &str) -> Result<EvalMode, ApiError> {
    EvalMode::from_name(name).ok_or_else(|| ApiError::Choice { field: "eval", value: name.into(), allowed: EvalMode::names() })
}

fn a_eval_mode(name: &str) -> Result<AEval, ApiError> {
    AEval::from_name(name).ok_or_else(|| ApiError::Choice { field: "a_eval", value: name.into(), allowed: AEval::names() })
}

/// Calibrate every method in the three schemes on each blade count (sparse evaluation).
pub fn calibrate_plan(blades: &[usize], methods: &[Method], figures: u32) -> Result<Plan, ApiError> {
    let t0 = now_seconds();
    let mut rotors = Rotors::new()?;
    let mut cases = Vec::new();
    let mut failures = Vec::new();
    for &nb in blades {
        let rotor = rotors.get(nb, EvalMode::Sparse, AEval::Fourier);
        let r = reference(rotor)?;
        for &m in methods {
            for s in [Scheme::SinglePass, Scheme::NPass, Scheme::Block] {
                match calibrate(rotor, m, s, &r, figures) {
                    Ok(c) => cases.push(Case {
                        method: m.name().into(),
                        scheme: s.name().into(),
                        blades: nb,
                        setting: c.setting,
                        figures: c.figures,
                    }),
                    Err(e) => failures.push(CalibrationFailure {
                        method: m.name().into(),
                        scheme: s.name().into(),
                        blades: nb,
                        error: e.to_string(),
                    }),
                }
            }
        }
    }
    Ok(Plan { preset: BENCH_PRESET.into(), figures, cases, failures, seconds: now_seconds() - t0 })
}

/// The time of one case in one evaluation mode.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseTime {
    pub method: String,
    pub scheme: String,
    pub blades: usize,
    pub eval: String,
    pub a_eval: String,
    pub setting: Setting,
    /// Median time of one FTM, seconds.
    pub seconds: f64,
    pub runs: usize,
    /// The run's counts (flattened into the same JSON object).
    #[serde(flatten)]
    pub stats: Stats,
}

/// Time one FTM of `case` with evaluation `eval` (`full`/`sparse`) and A(ψ) by `a_eval`
/// (`fourier`/`dual`).
pub fn time_case(rotors: &mut Rotors, case: &Case, eval: &str, a_eval: &str) -> Result<CaseTime, ApiError> {
    let (m, s, e, ae) = (method(&case.method)?, scheme(&case.scheme)?, eval_mode(eval)?, a_eval_mode(a_eval)?);
    let rotor = rotors.get(case.blades, e, ae);
    let opts = case.setting.options(m);
    let f = floquet::ftm(rotor, m, s, &opts)?;
    let t = time_repeated(|| floquet::ftm(rotor, m, s, &opts).map(|_| ()).map_err(ApiError::from))?;
    Ok(CaseTime {
        method: case.method.clone(),
        scheme: case.scheme.clone(),
        blades: case.blades,
        eval: eval.into(),
        a_eval: rotor.a_eval().name().into(),
        setting: case.setting,
        seconds: t.median_seconds,
        runs: t.runs,
        stats: f.stats,
    })
}

/// The time of one A(ψ) evaluation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AEvalTime {
    pub blades: usize,
    pub a_eval: String,
    /// One `eval_a` (all blades' dense rows), seconds.
    pub seconds: f64,
    /// Per blade block, seconds.
    pub seconds_per_block: f64,
}

/// Time `eval_a` of the sparse rotor with `blades` blades.
pub fn time_a_eval(rotors: &mut Rotors, blades: usize, a_eval: &str) -> Result<AEvalTime, ApiError> {
    let ae = a_eval_mode(a_eval)?;
    let rotor = rotors.get(blades, EvalMode::Sparse, ae);
    let s = a_eval_seconds(rotor);
    Ok(AEvalTime { blades, a_eval: rotor.a_eval().name().into(), seconds: s, seconds_per_block: s / blades as f64 })
}

/// The median time of one `eval_a` of `rotor`, seconds: 64 evaluations per timed call, at
/// azimuths spread over the revolution.
fn a_eval_seconds(rotor: &mut Rotor) -> f64 {
    let mut psi = 0.0;
    let t = time_repeated::<()>(|| {
        for _ in 0..64 {
            psi += 0.0981;
            rotor.eval_a(black_box(psi));
        }
        black_box(&*rotor);
        Ok(())
    })
    .unwrap_or_else(|_| unreachable!());
    t.median_seconds / 64.0
}

/// Median time of one `f64::sin_cos` (the elementary function A(ψ) calls), seconds.
pub fn time_sin_cos() -> f64 {
    let mut x = 0.1f64;
    let mut acc = 0.0;
    let t = time_repeated::<()>(|| {
        for _ in 0..256 {
            x += 0.0137;
            let (s, c) = black_box(x).sin_cos();
            acc += s + c;
        }
        black_box(acc);
        Ok(())
    })
    .unwrap_or_else(|_| unreachable!());
    t.median_seconds / 256.0
}

// ---- operation counts ------------------------------------------------------------------

thread_local! {
    static TALLY: std::cell::RefCell<OpTally> = std::cell::RefCell::new(OpTally::default());
}

/// Counts of the scalar operations of one evaluation of the blade equations.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct OpTally {
    /// Scalar ± scalar.
    pub add: u64,
    /// Scalar × scalar.
    pub mul: u64,
    /// Scalar ÷ scalar.
    pub div: u64,
    /// Scalar ± f64 constant.
    pub add_c: u64,
    /// Scalar × f64 constant.
    pub mul_c: u64,
    /// Scalar ÷ f64 constant.
    pub div_c: u64,
    /// Negations.
    pub neg: u64,
    /// sin or cos of a scalar (each one `sin_cos` call in [`D4`]).
    pub trig: u64,
    /// sin_cos of a scalar (one call for both).
    pub sin_cos: u64,
}

/// A scalar that counts what the blade equations do with it.
#[derive(Clone, Copy, Debug)]
struct Counted(f64);

fn tally(f: impl FnOnce(&mut OpTally)) {
    TALLY.with(|t| f(&mut t.borrow_mut()));
}

macro_rules! counted_op {
    ($tr:ident, $f:ident, $rhs:ty, $field:ident, $op:tt, $get:expr) => {
        #[allow(clippy::suspicious_arithmetic_impl)]
        impl std::ops::$tr<$rhs> for Counted {
            type Output = Counted;
            #[inline]
            fn $f(self, o: $rhs) -> Counted {
                tally(|t| t.$field += 1);
                #[allow(clippy::redundant_closure_call)]
                Counted(self.0 $op ($get)(o))
            }
        }
    };
}
counted_op!(Add, add, Counted, add, +, |o: Counted| o.0);
counted_op!(Sub, sub, Counted, add, -, |o: Counted| o.0);
counted_op!(Mul, mul, Counted, mul, *, |o: Counted| o.0);
counted_op!(Div, div, Counted, div, /, |o: Counted| o.0);
counted_op!(Add, add, f64, add_c, +, |o: f64| o);
counted_op!(Sub, sub, f64, add_c, -, |o: f64| o);
counted_op!(Mul, mul, f64, mul_c, *, |o: f64| o);
counted_op!(Div, div, f64, div_c, /, |o: f64| o);

impl std::ops::Neg for Counted {
    type Output = Counted;
    fn neg(self) -> Counted {
        tally(|t| t.neg += 1);
        Counted(-self.0)
    }
}

impl Scalar for Counted {
    fn cst(v: f64) -> Self {
        Counted(v)
    }
    // Through sin_cos, as D4 computes them, so that the values agree bit for bit.
    fn sin(self) -> Self {
        tally(|t| t.trig += 1);
        Counted(self.0.sin_cos().0)
    }
    fn cos(self) -> Self {
        tally(|t| t.trig += 1);
        Counted(self.0.sin_cos().1)
    }
    fn sin_cos(self) -> (Self, Self) {
        tally(|t| t.sin_cos += 1);
        let (s, c) = self.0.sin_cos();
        (Counted(s), Counted(c))
    }
    fn value(self) -> f64 {
        self.0
    }
}

/// The operation count of one A(ψ) block and its cost in floating-point operations.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OpCounts {
    /// Scalar operations of the blade equations (one call of `accelerations`).
    pub scalar_ops: OpTally,
    /// The same on 4-slot dual numbers, in flops: a D4 add is 5, a multiply 13 (1 + 4·3),
    /// a divide 14 (of which one a division), ± f64 1, × f64 5, ÷ f64 6, negation 5,
    /// sin/cos 4 multiplies and sin_cos 8, plus one sin_cos call.
    pub dual_flops: u64,
    /// sin_cos calls of one dual block: the equations' sin/cos plus the f64 `sin_cos` of ψ.
    pub dual_sin_cos: u64,
    /// Orbit harmonics H and the flops of y*(ψ) from its series: the recurrence
    /// (6 per harmonic) and 4 components × 4 flops per harmonic; 1 sin_cos call.
    pub orbit_harmonics: usize,
    pub orbit_flops: u64,
    /// A-series harmonics H_A; flops of one A(ψ) from it for n blades: the cos/sin table
    /// (6 per harmonic, once) + n × 8 entries × 4 flops × (H_A + 1); 1 sin_cos call.
    pub a_series_harmonics: usize,
    pub a_series_flops_per_blade: u64,
    pub a_series_table_flops: u64,
    pub a_series_truncation_error: f64,
}

/// Count the operations of one A(ψ) block of the bench rotor.
pub fn op_counts() -> Result<OpCounts, ApiError> {
    let rotor = bench_rotor(1, EvalMode::Sparse)?;
    let y = rotor.orbit.eval(0.7);
    TALLY.with(|t| *t.borrow_mut() = OpTally::default());
    let yc = [Counted(y[0]), Counted(y[1]), Counted(y[2]), Counted(y[3])];
    let _ = black_box(rotor.blade.accelerations(0.7, &yc));
    let t = TALLY.with(|t| *t.borrow());
    let dual_flops = t.add * 5 + t.mul * 13 + t.div * 14 + t.add_c + t.mul_c * 5 + t.div_c * 6 + t.neg * 5 + t.trig * 4 + t.sin_cos * 8;
    let h = rotor.orbit.harmonics as u64;
    let (ha, err) = rotor.a_series().map(|s| (s.harmonics, s.truncation_error)).unwrap_or((0, f64::NAN));
    Ok(OpCounts {
        scalar_ops: t,
        dual_flops,
        dual_sin_cos: t.trig + t.sin_cos + 1,
        orbit_harmonics: rotor.orbit.harmonics,
        orbit_flops: h * 6 + h * 4 * 4,
        a_series_harmonics: ha,
        a_series_flops_per_blade: 8 * 4 * (ha as u64 + 1),
        a_series_table_flops: 6 * (ha as u64 + 1),
        a_series_truncation_error: err,
    })
}

/// Check that [`Counted`] and [`D4`] run the same equations (a guard for the tally): the
/// values agree to rounding (D4 divides by multiplying with the reciprocal).
pub fn tally_matches_dual() -> bool {
    let Ok(rotor) = bench_rotor(1, EvalMode::Sparse) else { return false };
    let y = rotor.orbit.eval(0.3);
    let yc = [Counted(y[0]), Counted(y[1]), Counted(y[2]), Counted(y[3])];
    let yd = [D4::var(y[0], 0), D4::var(y[1], 1), D4::var(y[2], 2), D4::var(y[3], 3)];
    let (a, b) = rotor.blade.accelerations(0.3, &yc);
    let (c, d) = rotor.blade.accelerations(0.3, &yd);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-13 * (1.0 + y.abs());
    close(a.0, c.v) && close(b.0, d.v)
}

// ---- sweeps ------------------------------------------------------------------------------

/// A sweep to benchmark: `base` (an FTM request) over `axis`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepSpec {
    pub base: FtmRequest,
    pub axis: Axis,
}

/// What a stretch of a sweep cost.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct SweepChunk {
    pub start: usize,
    pub end: usize,
    pub failed: usize,
    /// Wall time of the stretch, seconds.
    pub seconds: f64,
    /// Σ of the points' largest Re η (a checksum that the points were computed).
    pub margin_sum: f64,
}

/// The benchmark sweep: the 5-blade rotor, `points` values of μ from 0.2 to 0.4, with
/// the calibrated setting of Hamming single pass sparse (or `setting`).
pub fn default_sweep(points: usize, setting: Setting) -> SweepSpec {
    let mut base = FtmRequest {
        preset: Some(BENCH_PRESET.into()),
        blades: Some(5),
        method: Some("hamming".into()),
        scheme: Some("single-pass".into()),
        eval: Some("sparse".into()),
        ..FtmRequest::default()
    };
    match setting {
        Setting::Tol(t) => base.tol = Some(t),
        Setting::Steps(k) => base.steps = Some(k),
    }
    SweepSpec { base, axis: Axis { param: "mu".into(), from: 0.2, to: 0.4, points } }
}

/// Points `start..end` of a sweep, computed as `study sweep` computes them (each trim
/// warm-started from its neighbours, [`sweep::points_warm`]).
pub fn sweep_chunk(spec: &SweepSpec, start: usize, end: usize) -> SweepChunk {
    let t0 = now_seconds();
    let axes = std::slice::from_ref(&spec.axis);
    let mut c = SweepChunk { start, end, ..SweepChunk::default() };
    for p in sweep::points_warm(&spec.base, axes, start..end.min(spec.axis.points)) {
        match p.margin {
            Some(m) => c.margin_sum += m,
            None => c.failed += 1,
        }
    }
    c.seconds = now_seconds() - t0;
    c
}

/// Where the time of one sweep point goes: trim (shooting, loads, Fourier fit) and FTM.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PointBreakdown {
    pub total_seconds: f64,
    /// Trim, orbit and its Fourier series, and the A(ψ) series ([`api::build_rotor`]).
    pub trim_seconds: f64,
    pub ftm_seconds: f64,
    /// The rest: spectrum, modes, Liouville and repetition checks, the report.
    pub other_seconds: f64,
    pub shooting_iterations: usize,
    pub orbit_harmonics: usize,
    pub orbit_samples: usize,
}

/// Time one point of the sweep and its parts (each the median of repetitions).
pub fn point_breakdown(spec: &SweepSpec) -> Result<PointBreakdown, ApiError> {
    let mut req = spec.base.clone();
    req.params.insert(spec.axis.param.clone(), spec.axis.value(spec.axis.points / 2));
    let cfg = FtmConfig::from_request(&req)?;
    let total = time_repeated(|| api::run_ftm(&cfg).map(|_| ()))?.median_seconds;
    let trim = time_repeated(|| api::build_rotor(&cfg).map(|_| ()))?.median_seconds;
    let (mut rotor, tr, _) = api::build_rotor(&cfg)?;
    let opts = cfg.options();
    let ftm = time_repeated(|| floquet::ftm(&mut rotor, cfg.method, cfg.scheme, &opts).map(|_| ()).map_err(ApiError::from))?
        .median_seconds;
    Ok(PointBreakdown {
        total_seconds: total,
        trim_seconds: trim,
        ftm_seconds: ftm,
        other_seconds: (total - trim - ftm).max(0.0),
        shooting_iterations: tr.shooting.iterations,
        orbit_harmonics: tr.orbit.harmonics,
        orbit_samples: tr.orbit.samples,
    })
}

// ---- the coupled rotor and the cyclic scheme ---------------------------------------------

/// The coupled benchmark rotor: four blades coupled by dynamic inflow at μ = 0.3 (N = 19).
pub const COUPLED_PRESET: &str = "inflow-4-blade-mu0.3";
/// The coupled rotor's schemes; the uncoupled five-blade rotor runs `cyclic` only.
pub const COUPLED_SCHEMES: [Scheme; 4] = [Scheme::NPass, Scheme::SinglePass, Scheme::Cyclic, Scheme::CyclicNPass];
/// The two rotors of these rows, by name.
pub const COUPLED: &str = "coupled-4";
pub const UNCOUPLED_5: &str = "uncoupled-5";

/// The coupled rotor ([`COUPLED_PRESET`]) and the bench rotor with five blades, trimmed once.
pub struct CoupledRotors {
    coupled: Rotor,
    uncoupled: Rotor,
}

impl CoupledRotors {
    pub fn new() -> Result<CoupledRotors, ApiError> {
        Ok(CoupledRotors { coupled: api::build_rotor(&FtmConfig::preset(COUPLED_PRESET)?)?.0, uncoupled: bench_rotor(5, EvalMode::Sparse)? })
    }
    /// The rotor named `name` ([`COUPLED`] or [`UNCOUPLED_5`]) in evaluation mode `eval`.
    pub fn get(&mut self, name: &str, eval: EvalMode) -> Result<&mut Rotor, ApiError> {
        let r = match name {
            COUPLED => &mut self.coupled,
            UNCOUPLED_5 => &mut self.uncoupled,
            other => return Err(ApiError::Choice { field: "rotor", value: other.into(), allowed: format!("{COUPLED}, {UNCOUPLED_5}") }),
        };
        if r.mode != eval {
            r.set_mode(eval);
        }
        Ok(r)
    }
}

/// A case of these rows: a method in a scheme on one of the two rotors, at its calibrated setting.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CoupledCase {
    pub rotor: String,
    pub method: String,
    pub scheme: String,
    pub setting: Setting,
    pub figures: u32,
    /// The calibration stopped at the loosest setting of its search (not the cheapest).
    pub at_bound: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CoupledPlan {
    pub figures: u32,
    pub cases: Vec<CoupledCase>,
    /// "rotor method scheme: error" for each case that could not be calibrated.
    pub failures: Vec<String>,
    pub seconds: f64,
}

/// Calibrate every method in [`COUPLED_SCHEMES`] on the coupled rotor and in the cyclic
/// scheme on the uncoupled five-blade rotor (sparse evaluation).
pub fn coupled_plan(methods: &[Method], figures: u32) -> Result<CoupledPlan, ApiError> {
    let t0 = now_seconds();
    let mut rotors = CoupledRotors::new()?;
    let (mut cases, mut failures) = (Vec::new(), Vec::new());
    for (name, schemes) in [(COUPLED, &COUPLED_SCHEMES[..]), (UNCOUPLED_5, &[Scheme::Cyclic][..])] {
        let rotor = rotors.get(name, EvalMode::Sparse)?;
        let r = reference(rotor)?;
        for &m in methods {
            for &s in schemes {
                match calibrate(rotor, m, s, &r, figures) {
                    Ok(c) => cases.push(CoupledCase {
                        rotor: name.into(),
                        method: m.name().into(),
                        scheme: s.name().into(),
                        setting: c.setting,
                        figures: c.figures,
                        at_bound: c.at_bound,
                    }),
                    Err(e) => failures.push(format!("{name} {} {}: {e}", m.name(), s.name())),
                }
            }
        }
    }
    Ok(CoupledPlan { figures, cases, failures, seconds: now_seconds() - t0 })
}

/// The time of one coupled case in one evaluation mode, with what bounds it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CoupledTime {
    pub rotor: String,
    pub method: String,
    pub scheme: String,
    pub eval: String,
    pub setting: Setting,
    pub at_bound: bool,
    pub n: usize,
    pub nonzeros: usize,
    /// Median time of one FTM, seconds.
    pub seconds: f64,
    pub runs: usize,
    /// Multiply-adds of the A·X products in this evaluation: rhs evaluations × (nonzeros,
    /// or N² for full) × the columns of each product (N in single pass, 1 in N-pass).
    pub product_flops: u64,
    #[serde(flatten)]
    pub stats: Stats,
}

/// Time one FTM of a coupled case in evaluation `eval` (`sparse`/`full`).
pub fn time_coupled_case(rotors: &mut CoupledRotors, case: &CoupledCase, eval: &str) -> Result<CoupledTime, ApiError> {
    let (m, s, e) = (method(&case.method)?, scheme(&case.scheme)?, eval_mode(eval)?);
    let rotor = rotors.get(&case.rotor, e)?;
    let opts = case.setting.options(m);
    let f = floquet::ftm(rotor, m, s, &opts)?;
    let t = time_repeated(|| floquet::ftm(rotor, m, s, &opts).map(|_| ()).map_err(ApiError::from))?;
    let (n, nonzeros) = (rotor.dim(), rotor.nonzeros());
    let cols = if matches!(s, Scheme::SinglePass | Scheme::Cyclic | Scheme::Block) { n as u64 } else { 1 };
    let per = if e == EvalMode::Full { (n * n) as u64 } else { nonzeros as u64 };
    Ok(CoupledTime {
        rotor: case.rotor.clone(),
        method: case.method.clone(),
        scheme: case.scheme.clone(),
        eval: eval.into(),
        setting: case.setting,
        at_bound: case.at_bound,
        n,
        nonzeros,
        seconds: t.median_seconds,
        runs: t.runs,
        product_flops: f.stats.rhs_evaluations * per * cols,
        stats: f.stats,
    })
}

/// The time of one A(ψ) evaluation of a coupled-rows rotor (sparse), seconds.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CoupledAEval {
    pub rotor: String,
    pub n: usize,
    pub nonzeros: usize,
    pub seconds: f64,
    /// Harmonics of the blade rows' series (H_A) and of the inflow border's (H_B, 27
    /// entries per blade: B, C and D of docs/inflow.md), when there are series.
    pub blade_harmonics: Option<usize>,
    pub border_harmonics: Option<usize>,
    /// Flops of one evaluation from the series: per blade 8 entries × 4 × (H_A + 1), and
    /// with the border 27 × 4 × (H_B + 1) plus its own cos/sin recurrence 6 × (H_B + 1);
    /// once the blade rows' recurrence 6 × (H_A + 1).
    pub flops: Option<u64>,
    /// `sin_cos` calls of one evaluation (one for the blade rows, one per blade's border).
    pub sin_cos: u64,
}

pub fn time_coupled_a_eval(rotors: &mut CoupledRotors, name: &str) -> Result<CoupledAEval, ApiError> {
    let rotor = rotors.get(name, EvalMode::Sparse)?;
    let seconds = a_eval_seconds(rotor);
    let ha = rotor.a_series().map(|s| s.harmonics);
    let hb = rotor.coupling().and_then(|c| c.series()).map(|s| s.harmonics);
    let n = rotor.blades as u64;
    let border = |h: usize| n * (27 * 4 + 6) * (h as u64 + 1);
    let flops = ha.map(|h| n * 8 * 4 * (h as u64 + 1) + 6 * (h as u64 + 1) + hb.map_or(0, border));
    let sin_cos = 1 + if hb.is_some() { n } else { 0 };
    Ok(CoupledAEval { rotor: name.into(), n: rotor.dim(), nonzeros: rotor.nonzeros(), seconds, blade_harmonics: ha, border_harmonics: hb, flops, sin_cos })
}

/// The coupled sweep point: trim + FTM + report of the coupled rotor at μ = 0.3 with
/// `case`'s method, scheme and setting (the middle of a 3-point μ axis, for [`point_breakdown`]).
pub fn coupled_point_spec(case: &CoupledCase) -> SweepSpec {
    let mut base = FtmRequest {
        preset: Some(COUPLED_PRESET.into()),
        method: Some(case.method.clone()),
        scheme: Some(case.scheme.clone()),
        eval: Some("sparse".into()),
        ..FtmRequest::default()
    };
    match case.setting {
        Setting::Tol(t) => base.tol = Some(t),
        Setting::Steps(k) => base.steps = Some(k),
    }
    SweepSpec { base, axis: Axis { param: "mu".into(), from: 0.25, to: 0.35, points: 3 } }
}

/// The coupled sweep point at 3 figures ([`trimmed_point`]): `case`'s method, scheme and
/// setting on the coupled rotor at μ = 0.30, warm-started from μ = 0.29 and 0.28 (a 5-point
/// μ axis 0.28 to 0.32).
pub fn coupled_trimmed_spec(case: &CoupledCase) -> SweepSpec {
    SweepSpec { axis: Axis { param: "mu".into(), from: 0.28, to: 0.32, points: 5 }, ..coupled_point_spec(case) }
}

/// One trimmed sweep point: the 5-blade rotor of the sweep at its middle μ under
/// moment-propulsive trim, the FTM at the sweep's setting (3 figures), the trim solved to
/// what 3 figures need (`trim_figures` = 3) and only what a sweep point needs (the
/// exponents), its trim warm-started from the two previous points as a sweep starts it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrimmedPoint {
    /// The warm-started point as the sweep computes it (trim, FTM, exponents).
    pub point_seconds: f64,
    /// Its parts: the trim (orbit, loads, Fourier fit, A(ψ) series, bound, the spectrum its
    /// figures are checked on: the build's time less the FTM's), the FTM, the exponents.
    pub trim_seconds: f64,
    pub ftm_seconds: f64,
    pub spectrum_seconds: f64,
    /// The trim's bound alone ([`api::trim_bound`]), a part of `trim_seconds`.
    pub bound_seconds: f64,
    /// The same point at the tightest trim with the full report (the sweep before
    /// `trim_figures` and the sweep report).
    pub tight_point_seconds: f64,
    pub trim_iterations: usize,
    pub shooting_iterations: usize,
    /// Orbits the trim solved (start, difference columns, steps) and the DOP853 steps of
    /// their variational revolutions; the FTM's A(ψ) evaluations.
    pub orbit_solves: usize,
    pub orbit_steps: u64,
    pub ftm_a_evaluations: u64,
    /// Unknown controls of the trim (finite-difference columns per Newton iteration).
    pub unknowns: usize,
    pub harmonics: usize,
    pub samples: usize,
    /// The target the trim was solved to, and its bound on the exponent error.
    pub tolerance: f64,
    pub bound: f64,
}

/// The request of [`TrimmedPoint`] at sweep index `i`.
fn trimmed_request(spec: &SweepSpec, i: usize, figures: Option<u32>) -> Result<FtmConfig, ApiError> {
    let mut req = spec.base.clone();
    req.trim = Some("moment-propulsive".into());
    req.params.insert(spec.axis.param.clone(), spec.axis.value(i));
    Ok(FtmConfig { trim_figures: figures, ..FtmConfig::from_request(&req)? })
}

/// Time [`TrimmedPoint`] (each part the median of its repetitions).
pub fn trimmed_point(spec: &SweepSpec) -> Result<TrimmedPoint, ApiError> {
    let mid = spec.axis.points / 2;
    if mid < 2 {
        return Err(ApiError::Conflict("the trimmed sweep point needs a sweep of at least 4 points (two before the middle)".into()));
    }
    let start_of = |i: usize, figures| -> Result<trim::TrimStart, ApiError> { Ok(api::run_exponents_from(&trimmed_request(spec, i, figures)?, None)?.2) };
    let (a, b) = (start_of(mid - 1, Some(3))?, start_of(mid - 2, Some(3))?);
    let warm = Some(a.extrapolate(&b));
    let cfg = trimmed_request(spec, mid, Some(3))?;
    let point = time_repeated(|| api::run_exponents_from(&cfg, warm).map(|_| ()))?.median_seconds;
    let opts = cfg.options();
    // At 3 figures the build checks the trim on the FTM it hands on: the trim is the rest.
    let build_s = time_repeated(|| api::build_rotor_bounded(&cfg, &opts, warm, false).map(|_| ()))?.median_seconds;
    let api::Bounded { mut rotor, tr, bound, .. } = api::build_rotor_bounded(&cfg, &opts, warm, true)?;
    let ftm = floquet::ftm(&mut rotor, cfg.method, cfg.scheme, &opts)?;
    let ftm_s = time_repeated(|| floquet::ftm(&mut rotor, cfg.method, cfg.scheme, &opts).map(|_| ()).map_err(ApiError::from))?.median_seconds;
    let trim_s = build_s - ftm_s;
    let spectrum_s = time_repeated(|| api::spectrum(&ftm.phi, ftm.n).map(|_| ()))?.median_seconds;
    let bound_s = time_repeated(|| api::trim_bound(&rotor, &tr).map(|_| ()).ok_or(ApiError::Conflict("the trimmed point has no bound".into())))?.median_seconds;
    let tight_cfg = trimmed_request(spec, mid, None)?;
    let (ta, tb) = (start_of(mid - 1, None)?, start_of(mid - 2, None)?);
    let tight_warm = Some(ta.extrapolate(&tb));
    let tight = time_repeated(|| api::run_ftm_from(&tight_cfg, tight_warm).map(|_| ()))?.median_seconds;
    Ok(TrimmedPoint {
        point_seconds: point,
        trim_seconds: trim_s,
        ftm_seconds: ftm_s,
        spectrum_seconds: spectrum_s,
        bound_seconds: bound_s,
        tight_point_seconds: tight,
        trim_iterations: tr.iterations,
        shooting_iterations: tr.shooting.iterations,
        orbit_solves: tr.orbit_solves,
        orbit_steps: tr.orbit_steps,
        ftm_a_evaluations: ftm.stats.a_evaluations,
        unknowns: tr.mode.unknowns().len(),
        harmonics: tr.orbit.harmonics,
        samples: tr.orbit.samples,
        tolerance: tr.accuracy.shoot_tol,
        bound: bound.map_or(f64::NAN, |b| b.bound),
    })
}

/// One orbit solver at one start (see [`orbit_solvers`]).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OrbitSolverRow {
    /// "shooting" (Newton shooting with DOP853 and the variational equations, then the
    /// Fourier fit), "shooting-chord" (warm only: the orbit and its loads alone, each step
    /// with the previous sweep point's monodromy by RK4 about its series,
    /// [`crate::model::orbit::shoot_chord`], then the Fourier fit) or "harmonic-balance" (src/model/harmonic.rs).
    pub solver: String,
    /// "cold" (from rest) or "warm" (from the two previous sweep points, extrapolated).
    pub start: String,
    pub seconds: f64,
    /// Newton iterations (shooting: revolutions of the variational system).
    pub iterations: usize,
    /// Shooting: accepted DOP853 steps of the 27-state variational system (the chord: of
    /// the 11 states of the orbit and its loads); harmonic balance: blade equations on dual
    /// numbers (with the Jacobian), then on f64.
    pub steps: u64,
    pub jacobian_evaluations: usize,
    pub evaluations: usize,
    /// Harmonics of the series and the samples or collocation points it came from.
    pub harmonics: usize,
    pub samples: usize,
    /// Largest |series − tightest shooting orbit| over ψ (997 azimuths, four states).
    pub deviation: f64,
}

/// The orbit alone at the middle point of [`trimmed_point`]'s sweep, at the controls and the
/// target its 3-figure trim ended with: Newton shooting (plus the Fourier fit) against
/// harmonic balance, cold and warm.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OrbitSolvers {
    pub tolerance: f64,
    pub rows: Vec<OrbitSolverRow>,
}

pub fn orbit_solvers(spec: &SweepSpec) -> Result<OrbitSolvers, ApiError> {
    use crate::model::orbit::{self, Accuracy, FourierOrbit, OrbitSolver};
    use crate::model::{harmonic, Blade};
    let mid = spec.axis.points / 2;
    if mid < 2 {
        return Err(ApiError::Conflict("the orbit solvers need a sweep of at least 4 points (two before the middle)".into()));
    }
    let trim_at = |i: usize, warm| -> Result<trim::Trim, ApiError> {
        let cfg = trimmed_request(spec, i, Some(3))?;
        Ok(api::build_rotor_bounded(&cfg, &cfg.options(), warm, false)?.tr)
    };
    let (a, b) = (trim_at(mid - 1, None)?, trim_at(mid - 2, None)?);
    let warm = trim::TrimStart::of(&a).extrapolate(&trim::TrimStart::of(&b));
    let cfg = trimmed_request(spec, mid, Some(3))?;
    let tr = trim_at(mid, Some(warm))?;
    let acc = Accuracy { solver: OrbitSolver::Shooting, ..tr.accuracy };
    let blade = Blade::new(tr.params(&cfg.params), cfg.variant);
    let tight = orbit::shoot(&blade, tr.shooting.y0, None).map_err(|e| ApiError::Conflict(e.to_string()))?;
    let tight = FourierOrbit::fit(&blade, &tight.y0, None).map_err(|e| ApiError::Conflict(e.to_string()))?;
    let start_orbit = a.orbit.extrapolate(&b.orbit);
    let deviation = |o: &FourierOrbit| {
        (0..997).map(|i| std::f64::consts::TAU * (i as f64 + 0.31) / 997.0).fold(0.0f64, |d, psi| {
            let (x, y) = (o.eval(psi), tight.eval(psi));
            (0..4).fold(d, |d, c| d.max((x[c] - y[c]).abs()))
        })
    };
    let fail = |e: orbit::OrbitError| ApiError::Conflict(e.to_string());
    // The chord's matrix: the previous point's monodromy, by RK4 about its series (its
    // 3-figure trim solved the orbit by harmonic balance, which gives none).
    let cfg_a = trimmed_request(spec, mid - 1, Some(3))?;
    let m0 = harmonic::monodromy(&Blade::new(a.params(&cfg_a.params), cfg_a.variant), &a.orbit).map_err(fail)?;
    let mut rows = Vec::new();
    for (start, y0, so) in [("cold", [0.0; 4], None), ("warm", warm.y0, Some(&start_orbit))] {
        let shoot = || -> Result<(orbit::Shooting, FourierOrbit), ApiError> {
            let (sh, _) = orbit::shoot_with_loads(&blade, y0, &acc, None).map_err(fail)?;
            let fo = FourierOrbit::fit_to(&blade, &sh.y0, &acc, None).map_err(fail)?;
            Ok((sh, fo))
        };
        let seconds = time_repeated(|| shoot().map(|r| drop(black_box(r))))?.median_seconds;
        let (sh, fo) = shoot()?;
        rows.push(OrbitSolverRow {
            solver: solver_name(OrbitSolver::Shooting).into(),
            start: start.into(),
            seconds,
            iterations: sh.iterations + 1,
            steps: sh.steps,
            jacobian_evaluations: 0,
            evaluations: 0,
            harmonics: fo.harmonics,
            samples: fo.samples,
            deviation: deviation(&fo),
        });
        if so.is_some() {
            // Shooting without the variational equations: the previous point's monodromy.
            let chord = || -> Result<(orbit::Chord, FourierOrbit), ApiError> {
                let (c, _) = orbit::shoot_chord(&blade, y0, &m0, &acc, None).map_err(fail)?;
                let fo = FourierOrbit::fit_to(&blade, &c.y0, &acc, None).map_err(fail)?;
                Ok((c, fo))
            };
            let seconds = time_repeated(|| chord().map(|r| drop(black_box(r))))?.median_seconds;
            let (c, fo) = chord()?;
            rows.push(OrbitSolverRow {
                solver: "shooting-chord".into(),
                start: start.into(),
                seconds,
                iterations: c.iterations,
                steps: c.steps,
                jacobian_evaluations: 0,
                evaluations: 0,
                harmonics: fo.harmonics,
                samples: fo.samples,
                deviation: deviation(&fo),
            });
        }
        let hb = || harmonic::solve(&blade, so, &acc, None).map_err(fail);
        let seconds = time_repeated(|| hb().map(|r| drop(black_box(r))))?.median_seconds;
        let h = hb()?;
        rows.push(OrbitSolverRow {
            solver: solver_name(OrbitSolver::HarmonicBalance).into(),
            start: start.into(),
            seconds,
            iterations: h.iterations,
            steps: 0,
            jacobian_evaluations: h.jacobian_evaluations,
            evaluations: h.evaluations,
            harmonics: h.orbit.harmonics,
            samples: h.points,
            deviation: deviation(&h.orbit),
        });
    }
    Ok(OrbitSolvers { tolerance: acc.shoot_tol, rows })
}

/// The whole trimmed point of [`trimmed_point`] (trim at the 3-figure target its first try
/// used, the A(ψ) series, the trim's bound, the FTM and the spectrum) with each orbit
/// solver, cold (the trim from its default start) and warm (from the two previous points).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PointSolverRow {
    pub solver: String,
    pub start: String,
    pub seconds: f64,
    pub trim_iterations: usize,
    pub orbit_solves: usize,
    /// Newton iterations of the last orbit solve.
    pub orbit_iterations: usize,
    pub harmonics: usize,
    pub bound: f64,
}

/// [`orbit_solvers`] and [`PointSolverRow`]s at the middle point of the sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SolverComparison {
    pub orbit: OrbitSolvers,
    pub point: Vec<PointSolverRow>,
}

pub fn solver_comparison(spec: &SweepSpec) -> Result<SolverComparison, ApiError> {
    use crate::model::orbit::{Accuracy, OrbitSolver};
    use crate::model::Blade;
    let orbit = orbit_solvers(spec)?;
    let mid = spec.axis.points / 2;
    let start_of = |i: usize| -> Result<trim::TrimStart, ApiError> { Ok(api::run_exponents_from(&trimmed_request(spec, i, Some(3))?, None)?.2) };
    let warm = start_of(mid - 1)?.extrapolate(&start_of(mid - 2)?);
    let cfg = trimmed_request(spec, mid, Some(3))?;
    let opts = cfg.options();
    let mut point = Vec::new();
    for solver in [OrbitSolver::Shooting, OrbitSolver::HarmonicBalance] {
        let acc = Accuracy { solver, ..Accuracy::at(orbit.tolerance) };
        for (start, from) in [("cold", None), ("warm", Some(warm))] {
            let run = || -> Result<(trim::Trim, f64), ApiError> {
                let tr = trim::trim_to(&cfg.params, cfg.variant, cfg.trim, trim::TRIM_MAX_ITER, None, from, &acc)?;
                let mut rotor = Rotor::new_to(Blade::new(tr.params(&cfg.params), cfg.variant), tr.orbit.clone(), cfg.blades, cfg.eval, acc.a_series_target);
                let series_error = if rotor.a_eval() == AEval::Fourier { rotor.a_series().map_or(0.0, |s| s.truncation_error) } else { 0.0 };
                let bound = crate::bound::bound(&rotor.blade, &tr, series_error).map_or(f64::NAN, |b| b.bound);
                let ftm = floquet::ftm(&mut rotor, cfg.method, cfg.scheme, &opts)?;
                black_box(api::spectrum(&ftm.phi, ftm.n)?);
                Ok((tr, bound))
            };
            let seconds = time_repeated(|| run().map(|r| drop(black_box(r))))?.median_seconds;
            let (tr, bound) = run()?;
            point.push(PointSolverRow {
                solver: solver_name(solver).into(),
                start: start.into(),
                seconds,
                trim_iterations: tr.iterations,
                orbit_solves: tr.orbit_solves,
                orbit_iterations: tr.shooting.iterations + usize::from(solver == OrbitSolver::Shooting),
                harmonics: tr.orbit.harmonics,
                bound,
            });
        }
    }
    Ok(SolverComparison { orbit, point })
}

fn solver_name(s: crate::model::orbit::OrbitSolver) -> &'static str {
    match s {
        crate::model::orbit::OrbitSolver::Shooting => "shooting",
        crate::model::orbit::OrbitSolver::HarmonicBalance => "harmonic-balance",
    }
}

/// What each exponent's error estimate costs beside the FTM it is for: one configuration.
#[derive(Clone, Debug, Serialize)]
pub struct EstimateCost {
    pub preset: &'static str,
    pub method: &'static str,
    pub scheme: &'static str,
    pub tol: f64,
    /// Median wall time of the FTM alone and of its companion FTM(s), seconds.
    pub ftm_seconds: f64,
    pub companion_seconds: f64,
    /// Right-hand sides of the FTM and of the companion(s).
    pub ftm_rhs: u64,
    pub companion_rhs: u64,
}

/// [`EstimateCost`] of the default method on one blade, five blades in the cyclic scheme
/// and the coupled four-blade rotor, and of DHPCG (two companions) on one blade.
pub fn estimate_costs() -> Result<Vec<EstimateCost>, ApiError> {
    let cases = [
        ("paper-nearest", Method::Dopri5, Scheme::SinglePass, 1e-8),
        ("paper-5-blade", Method::Dopri5, Scheme::Cyclic, 1e-8),
        ("inflow-4-blade-mu0.3", Method::Dopri5, Scheme::Cyclic, 1e-8),
        ("paper-nearest", Method::Hamming, Scheme::SinglePass, 1e-6),
    ];
    let mut out = Vec::new();
    for (preset, method, scheme, tol) in cases {
        let cfg = FtmConfig { method, scheme, tol: Some(tol), ..FtmConfig::preset(preset)? };
        let mut ftm = Vec::new();
        let mut comp = Vec::new();
        let mut counts = (0, 0);
        for _ in 0..15 {
            let r = api::run_ftm(&cfg)?;
            let e = r.error_estimate.ok_or_else(|| ApiError::Conflict(r.error_estimate_note.unwrap_or_default()))?;
            ftm.push(r.stats.seconds);
            comp.push(e.seconds);
            counts = (r.stats.counts.rhs_evaluations, e.stats.rhs_evaluations);
        }
        let median = |v: &mut Vec<f64>| {
            sort_by(v, f64::total_cmp);
            v[v.len() / 2]
        };
        out.push(EstimateCost {
            preset,
            method: method.name(),
            scheme: scheme.name(),
            tol,
            ftm_seconds: median(&mut ftm),
            companion_seconds: median(&mut comp),
            ftm_rhs: counts.0,
            companion_rhs: counts.1,
        });
    }
    Ok(out)
}
