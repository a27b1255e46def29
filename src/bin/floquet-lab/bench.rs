//! `floquet-lab bench`: the native half of the benchmarks (the page runs the same library
//! code compiled to wasm; `./build.sh bench` runs both and writes BENCHMARKS.md).

use super::{bad, next_tok, number, text, unknown, Failure, Tok};
use floquet_lab::bench::{self, Case, CaseTime, Plan, Rotors, SweepChunk};
use floquet_lab::integrators::Method;
use floquet_lab::analysis::study::run::Setting;
use serde::Serialize;

pub const BENCH_USAGE: &str = "\
floquet-lab bench: FTM timings for every method × scheme × evaluation × blades at the
setting calibrated for --figures (default 3) significant figures, A(ψ) evaluation times and
operation counts, and sweep throughput; one JSON object on stdout

  --plan FILE          take the calibrated cases from FILE (the `plan` of an earlier run)
                       instead of calibrating
  --blades-list L      blade counts (default 1,3,4,5,8)
  --methods a,b,…      methods (default all)
  --figures r          significant figures to calibrate for (default 3)
  --sweep-points K     points of the sweep (default 1000; 0 skips it)
  --plan-only          print only the calibrated plan (the input of --plan)
  --threads T          sweep threads (default: one per core)
  --no-coupled         skip the rows of the coupled 4-blade rotor (N = 19, every method in
                       N-pass, single pass, cyclic and cyclic N-pass), the uncoupled 5-blade
                       rotor in the cyclic scheme and the coupled sweep point
";

#[derive(Serialize)]
struct Output {
    plan: Plan,
    cases: Vec<CaseTime>,
    a_eval: Vec<bench::AEvalTime>,
    sin_cos_seconds: f64,
    op_counts: bench::OpCounts,
    tally_matches_dual: bool,
    sweep: Option<SweepOut>,
    point: Option<bench::PointBreakdown>,
    coupled: Option<CoupledOut>,
    trimmed_point: Option<bench::TrimmedPoint>,
    orbit_solvers: Option<bench::SolverComparison>,
    /// What each exponent's error estimate (its companion FTM) costs beside the FTM.
    estimate: Vec<bench::EstimateCost>,
    /// The rotor on a moving hub: its calibrated cases timed, and the Coleman diagram's points.
    hub: HubOut,
}

#[derive(Serialize)]
struct HubOut {
    cases: Vec<bench::hub::HubTime>,
    failures: Vec<String>,
    coleman: Option<bench::hub::ColemanTime>,
}

/// The hub's rows: every method calibrated, timed natively; the Coleman diagram's 200 points
/// at the fastest single-pass setting of the one-damper-out rotor.
fn hub_bench(methods: &[Method], figures: u32) -> Result<HubOut, Failure> {
    let fail = |e: floquet_lab::api::ApiError| Failure { code: 1, msg: format!("hub bench: {e}") };
    let (plan, failures) = bench::hub::hub_plan(methods, figures).map_err(fail)?;
    let cases: Vec<bench::hub::HubTime> = plan.iter().map(bench::hub::time_hub_case).collect::<Result<_, _>>().map_err(fail)?;
    let fastest = cases.iter().filter(|t| t.case.preset == "hammond-4-one-out").min_by(|a, b| a.seconds.total_cmp(&b.seconds));
    let coleman = fastest.map(|t| bench::hub::time_coleman(&t.case, 200)).transpose().map_err(fail)?;
    Ok(HubOut { cases, failures, coleman })
}

/// The coupled rows: their plan, the FTM times (sparse and full), A(ψ) times and the
/// coupled sweep point with the method and setting whose cyclic run is fastest natively.
#[derive(Serialize)]
struct CoupledOut {
    plan: bench::CoupledPlan,
    cases: Vec<bench::CoupledTime>,
    a_eval: Vec<bench::CoupledAEval>,
    point_spec: Option<bench::SweepSpec>,
    point: Option<bench::PointBreakdown>,
    /// Newton iterations of the point's moment and propulsive trim (each one shooting and
    /// one loads evaluation over the orbit).
    point_trim_iterations: Option<usize>,
    /// The same rotor and case as a sweep computes a point at 3 figures (warm-started,
    /// `trim_figures` = 3, exponents only).
    trimmed_spec: Option<bench::SweepSpec>,
    trimmed_point: Option<bench::TrimmedPoint>,
}

fn coupled_bench(methods: &[Method], figures: u32) -> Result<CoupledOut, Failure> {
    eprintln!("bench: calibrating the coupled rows ({} methods)", methods.len());
    let plan = bench::coupled_plan(methods, figures).map_err(fail)?;
    let mut rotors = bench::CoupledRotors::new().map_err(fail)?;
    let mut cases = Vec::new();
    for c in &plan.cases {
        for eval in ["sparse", "full"] {
            match bench::time_coupled_case(&mut rotors, c, eval) {
                Ok(t) => cases.push(t),
                Err(e) => eprintln!("bench: {} {} {} {eval}: {e}", c.rotor, c.method, c.scheme),
            }
        }
    }
    let a_eval = [bench::COUPLED, bench::UNCOUPLED_5].iter().map(|r| bench::time_coupled_a_eval(&mut rotors, r)).collect::<Result<Vec<_>, _>>().map_err(fail)?;
    // The sweep point runs the fastest coupled cyclic case (not at the bound of its search).
    let best = cases
        .iter()
        .filter(|t| t.rotor == bench::COUPLED && t.scheme == "cyclic" && t.eval == "sparse" && !t.at_bound)
        .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
        .and_then(|t| plan.cases.iter().find(|c| c.rotor == t.rotor && c.method == t.method && c.scheme == t.scheme));
    let point_spec = best.map(bench::coupled_point_spec);
    let point = point_spec.as_ref().map(|s| bench::point_breakdown(s).map_err(fail)).transpose()?;
    let point_trim_iterations = match &point_spec {
        Some(s) => {
            let mut req = s.base.clone();
            req.params.insert(s.axis.param.clone(), s.axis.value(s.axis.points / 2));
            let cfg = floquet_lab::api::FtmConfig::from_request(&req).map_err(fail)?;
            Some(floquet_lab::api::run_ftm(&cfg).map_err(fail)?.trim.iterations)
        }
        None => None,
    };
    let trimmed_spec = best.map(bench::coupled_trimmed_spec);
    let trimmed_point = trimmed_spec.as_ref().map(|s| bench::trimmed_point(s).map_err(fail)).transpose()?;
    Ok(CoupledOut { plan, cases, a_eval, point_spec, point, point_trim_iterations, trimmed_spec, trimmed_point })
}

#[derive(Serialize)]
struct SweepOut {
    spec: bench::SweepSpec,
    points: usize,
    threads: usize,
    seconds: f64,
    ftms_per_second: f64,
    failed: usize,
    chunks: Vec<SweepChunk>,
}

fn fail(e: floquet_lab::api::ApiError) -> Failure {
    Failure::from(e)
}

pub fn main(parser: &mut lexopt::Parser) -> Result<(), Failure> {
    let mut plan_file = None;
    let mut plan_only = false;
    let mut blades = bench::BLADES.to_vec();
    let mut methods = Method::ALL.to_vec();
    let mut figures = bench::FIGURES;
    let mut sweep_points = 1000usize;
    let mut threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let mut with_coupled = true;
    while let Some(arg) = next_tok(parser)? {
        let Tok::Long(name) = arg else { return Err(unknown(arg)) };
        match name.as_str() {
            "help" => {
                print!("{BENCH_USAGE}");
                return Ok(());
            }
            "plan" => plan_file = Some(text(parser, "plan")?),
            "plan-only" => plan_only = true,
            "blades-list" => {
                let v = text(parser, "blades-list")?;
                blades = v
                    .split(',')
                    .map(|s| s.trim().parse::<usize>().ok().filter(|n| (1..=32).contains(n)))
                    .collect::<Option<_>>()
                    .ok_or_else(|| bad(format!("--blades-list: '{v}' must be comma-separated blade counts from 1 to 32")))?;
            }
            "methods" => {
                let v = text(parser, "methods")?;
                methods = v
                    .split(',')
                    .map(|s| Method::from_name(s.trim()).ok_or_else(|| bad(format!("--methods: unknown method '{s}'; choose from {}", Method::names()))))
                    .collect::<Result<_, _>>()?;
            }
            "figures" => figures = number(parser, "figures")?,
            "sweep-points" => sweep_points = number(parser, "sweep-points")?,
            "threads" => threads = number::<usize>(parser, "threads")?.max(1),
            "no-coupled" => with_coupled = false,
            _ => return Err(unknown(Tok::Long(name))),
        }
    }
    let plan: Plan = match plan_file {
        Some(f) => {
            let s = std::fs::read_to_string(&f).map_err(|e| bad(format!("--plan {f}: {e}")))?;
            serde_json::from_str(&s).map_err(|e| bad(format!("--plan {f}: {e}")))?
        }
        None => {
            eprintln!("bench: calibrating {} methods × 2 schemes × blades {blades:?} for {figures} figures", methods.len());
            bench::calibrate_plan(&blades, &methods, figures).map_err(fail)?
        }
    };
    eprintln!("bench: {} cases ({} could not be calibrated)", plan.cases.len(), plan.failures.len());
    if plan_only {
        println!("{}", serde_json::to_string(&plan).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
        return Ok(());
    }
    let mut rotors = Rotors::new().map_err(fail)?;
    let mut cases = Vec::new();
    for (i, c) in plan.cases.iter().enumerate() {
        for (eval, a_eval) in [("sparse", "fourier"), ("full", "fourier"), ("sparse", "dual")] {
            match bench::time_case(&mut rotors, c, eval, a_eval) {
                Ok(t) => cases.push(t),
                Err(e) => eprintln!("bench: {} {} {} blades {eval}/{a_eval}: {e}", c.method, c.scheme, c.blades),
            }
        }
        if (i + 1) % 20 == 0 {
            eprintln!("bench: timed {}/{} cases", i + 1, plan.cases.len());
        }
    }
    let mut a_eval = Vec::new();
    for &nb in &blades {
        for ae in ["dual", "fourier"] {
            a_eval.push(bench::time_a_eval(&mut rotors, nb, ae).map_err(fail)?);
        }
    }
    let sin_cos_seconds = bench::time_sin_cos();
    let op_counts = bench::op_counts().map_err(fail)?;
    let mut trimmed = None;
    let mut orbit_solvers = None;
    let (sweep, point) = if sweep_points >= 2 {
        let spec = bench::default_sweep(sweep_points, sweep_setting(&plan)?);
        let point = bench::point_breakdown(&spec).map_err(fail)?;
        trimmed = Some(bench::trimmed_point(&spec).map_err(fail)?);
        orbit_solvers = Some(bench::solver_comparison(&spec).map_err(fail)?);
        let t0 = floquet_lab::base::clock::now_seconds();
        let per = sweep_points.div_ceil(threads);
        let chunks: Vec<SweepChunk> = std::thread::scope(|s| {
            let hs: Vec<_> = (0..threads)
                .map(|k| {
                    let spec = &spec;
                    s.spawn(move || bench::sweep_chunk(spec, k * per, ((k + 1) * per).min(sweep_points)))
                })
                .collect();
            hs.into_iter().map(|h| h.join().expect("sweep thread")).collect()
        });
        let seconds = floquet_lab::base::clock::now_seconds() - t0;
        let failed = chunks.iter().map(|c| c.failed).sum();
        (Some(SweepOut { spec: spec.clone(), points: sweep_points, threads, seconds, ftms_per_second: sweep_points as f64 / seconds, failed, chunks }), Some(point))
    } else {
        (None, None)
    };
    let coupled = if with_coupled { Some(coupled_bench(&methods, figures)?) } else { None };
    let estimate = bench::estimate_costs().map_err(fail)?;
    eprintln!("bench: the rotor on a moving hub");
    let hub = hub_bench(&methods, figures)?;
    let out = Output { plan, cases, a_eval, sin_cos_seconds, op_counts, tally_matches_dual: bench::tally_matches_dual(), sweep, point, coupled, trimmed_point: trimmed, orbit_solvers, estimate, hub };
    println!("{}", serde_json::to_string(&out).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
    Ok(())
}

/// The sweep runs Hamming single pass at its calibrated 5-blade setting; a plan without
/// that case cannot time the sweep (no setting is made up for it).
pub fn sweep_setting(plan: &Plan) -> Result<Setting, Failure> {
    plan.cases
        .iter()
        .find(|c: &&Case| c.method == "hamming" && c.scheme == "single-pass" && c.blades == 5)
        .map(|c| c.setting)
        .ok_or_else(|| Failure {
            code: 2,
            msg: "the sweep benchmark runs Hamming single pass at its calibrated 5-blade setting, and the plan has no such case (include hamming, single-pass and 5 blades)".into(),
        })
}
