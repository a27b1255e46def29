//! `floquet-lab study …`: the paper's study from the command line.

use super::{bad, ftm_option, next_tok, number, text, unknown, Failure, Tok};
use floquet_lab::api::{ApiError, FtmConfig, FtmRequest};
use floquet_lab::integrators::Method;
use floquet_lab::base::named::Named;
use floquet_lab::analysis::study::sweep::{self, Axis, Point};
use floquet_lab::analysis::study::{self, tables};
use lexopt::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};

pub const STUDY_USAGE: &str = "\
floquet-lab study: the paper's study, automated (every command takes the FTM options too;
the preset defaults to paper-fitted, whose exponents are the paper's)

  study reference       reference exponents (high-order method, tight tolerance, cross-checked)
  study calibrate       largest tolerance (or fewest steps) giving --figures r (default 3)
                        significant figures on every damping value, for --method/--scheme/--eval
  study table2          every method (or --methods a,b,…) calibrated in both schemes, one blade
  study table3          Hamming over 1, 3, 4, 5 blades: N-pass and single pass, full and sparse
  study table4          time of one function evaluation, the same cells
  study table5          the paper's time model, eqs. (12) and (13), the same cells
  study figures         Figures 1-4 as data: time and single/N-pass ratio against blades
                        (--blades-list 1,2,3,4,5,6,8 by default)
  study work-precision  damping error, A(ψ) evaluations and time over a series of tolerances
                        (or step counts) for every method (or --methods a,b,…)
  study report          Tables 2-5, the figures' data and the findings as one Markdown report
  study coupled         beyond the paper: every method (or --methods a,b,…) calibrated in
                        N-pass, single pass, cyclic and cyclic N-pass on the rotor coupled by
                        dynamic inflow (preset inflow-4-blade-mu0.3 unless --preset), sparse
                        against full, nonzeros counted; Markdown, or --json
  study sweep           --param P --from a --to b --points n [--param2 Q --from2 c --to2 d
                        --points2 m] [--shard i/n]: exponents of every mode over a range, modes
                        followed continuously; two parameters give a stability map. With
                        --shard i/n, only every n-th point, as JSON lines, for a job array;
                        --trim-figures r (1 to 12): each trim solved only as tightly as r
                        figures of the exponents need (docs/trim.md; default the tightest)
                        The rotor on a moving hub (--params FILE, --dimensional FILE --omega W
                        or a hub preset): its parameters, c_lag[k], omega (an SI rotor's
                        rad/s) or speed (a multiple of a nondimensional rotor's own, 0.2 to 5)
                        as axes, each point's margin ± its error estimate; --route constant:
                        each point from the constant matrix, where a frame makes it constant
  study hub             beyond the paper: every method (or --methods a,b,…) calibrated to
                        --figures on rotors on a moving hub (Hammond's with every damper and
                        with one out at 26 rad/s, flap-lag blades with hover aero), in the
                        schemes each allows; Markdown, or --json
  study coverage        each exponent's error estimate against its actual error (a DOP853
                        reference at tol 1e-13): every method (or --methods a,b,…) at tol 1e-2,
                        1e-4, 1e-6, 1e-8 (16, 64, 256, 1024 steps for the fixed-step methods)
                        on every preset (or --preset P); Markdown, or --json
  study merge FILE…     merge the JSON-lines output of the shards into the finished sweep

  --figures r           target significant figures (1 to 12, default 3)
  --method-set M        for table3-5 and figures: the method (default hamming)
  --json                JSON on stdout instead of tables
";

struct Opts {
    req: FtmRequest,
    json: bool,
    figures: u32,
    methods: Option<Vec<Method>>,
    method_set: Option<Method>,
    blades_list: Option<Vec<usize>>,
    axes: [(Option<String>, Option<f64>, Option<f64>, Option<usize>); 2],
    shard: Option<(usize, usize)>,
    files: Vec<String>,
    trim_figures: Option<u32>,
    hub: crate::hub::HubInput,
}

fn method(name: &str) -> Result<Method, Failure> {
    Method::from_name(name).ok_or_else(|| bad(format!("method = '{name}' is not allowed; choose one of: {}", Method::names())))
}

/// The options; the preset defaults to `default_preset`.
fn parse(parser: &mut lexopt::Parser, default_preset: &str) -> Result<Opts, Failure> {
    let mut o = Opts {
        req: FtmRequest::default(),
        json: false,
        figures: 3,
        methods: None,
        method_set: None,
        blades_list: None,
        axes: Default::default(),
        shard: None,
        files: Vec::new(),
        trim_figures: None,
        hub: crate::hub::HubInput::NONE,
    };
    while let Some(arg) = next_tok(parser)? {
        if ftm_option(&arg, parser, &mut o.req)? {
            continue;
        }
        let name = match arg {
            Tok::Long(n) => n,
            Tok::Value(v) => {
                o.files.push(v.to_string_lossy().into_owned());
                continue;
            }
            other => return Err(unknown(other)),
        };
        match name.as_str() {
            "json" => o.json = true,
            "params" => o.hub.params = Some(text(parser, "params")?),
            "dimensional" => o.hub.dimensional = Some(text(parser, "dimensional")?),
            "omega" => o.hub.omega = Some(number(parser, "omega")?),
            "route" => o.hub.route = Some(text(parser, "route")?),
            "figures" => {
                let r: u32 = number(parser, "figures")?;
                if !(1..=12).contains(&r) {
                    return Err(bad(format!("figures = {r} is out of range: allowed 1 ≤ figures ≤ 12")));
                }
                o.figures = r;
            }
            "trim-figures" => o.trim_figures = Some(number(parser, "trim-figures")?),
            "methods" => {
                let v = text(parser, "methods")?;
                o.methods = Some(v.split(',').map(|s| method(s.trim())).collect::<Result<_, _>>()?);
            }
            "method-set" => o.method_set = Some(method(&text(parser, "method-set")?)?),
            "blades-list" => {
                let v = text(parser, "blades-list")?;
                let list: Vec<usize> = v
                    .split(',')
                    .map(|s| s.trim().parse::<usize>().ok().filter(|n| (1..=32).contains(n)))
                    .collect::<Option<_>>()
                    .ok_or_else(|| bad(format!("--blades-list: '{v}' must be comma-separated blade counts from 1 to 32")))?;
                o.blades_list = Some(list);
            }
            "param" => o.axes[0].0 = Some(text(parser, "param")?),
            "from" => o.axes[0].1 = Some(number(parser, "from")?),
            "to" => o.axes[0].2 = Some(number(parser, "to")?),
            "points" => o.axes[0].3 = Some(number(parser, "points")?),
            "param2" => o.axes[1].0 = Some(text(parser, "param2")?),
            "from2" => o.axes[1].1 = Some(number(parser, "from2")?),
            "to2" => o.axes[1].2 = Some(number(parser, "to2")?),
            "points2" => o.axes[1].3 = Some(number(parser, "points2")?),
            "shard" => {
                let v = text(parser, "shard")?;
                let parsed = v.split_once('/').and_then(|(a, b)| Some((a.trim().parse::<usize>().ok()?, b.trim().parse::<usize>().ok()?)));
                match parsed {
                    Some((i, n)) if n >= 1 && i < n => o.shard = Some((i, n)),
                    _ => return Err(bad(format!("--shard: '{v}' must be i/n with 0 ≤ i < n, e.g. 0/4"))),
                }
            }
            _ => return Err(unknown(Tok::Long(name))),
        }
    }
    if o.req.preset.as_deref().is_some_and(|p| floquet_lab::model::hub::presets::find_hub_preset(p).is_some()) {
        o.hub.preset = o.req.preset.take();
    }
    o.hub.route_without_hub()?;
    if o.req.preset.is_none() && !o.hub.asked() {
        o.req.preset = Some(default_preset.into());
    }
    Ok(o)
}

fn emit<T: Serialize>(v: &T) -> Result<(), Failure> {
    println!("{}", serde_json::to_string(v).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
    Ok(())
}

fn cfg(o: &Opts) -> Result<FtmConfig, Failure> {
    // The study chooses its own tolerances; only the model and the scheme matter here.
    let mut r = o.req.clone();
    r.tol = None;
    r.steps = None;
    r.method = None;
    Ok(FtmConfig::from_request(&r)?)
}

fn hamming(o: &Opts) -> Result<Method, Failure> {
    match o.method_set {
        Some(m) => Ok(m),
        None => method("hamming"),
    }
}

pub fn main(parser: &mut lexopt::Parser) -> Result<(), Failure> {
    let sub = match parser.next()? {
        Some(Value(v)) => v.string()?,
        Some(Long("help")) | Some(Short('h')) | None => {
            print!("{STUDY_USAGE}");
            return Ok(());
        }
        Some(other) => return Err(bad(format!("expected a study command before {}", other.unexpected()))),
    };
    if sub == "help" {
        print!("{STUDY_USAGE}");
        return Ok(());
    }
    let o = parse(parser, match sub.as_str() { "coupled" => study::coupled::PRESET, "coverage" => "all", _ => "paper-fitted" })?;
    if o.hub.asked() && sub != "sweep" {
        // Only the sweep runs the rotor on a moving hub (and `study hub` its own rotors).
        return Err(bad(format!("study {sub} does not read --params, --dimensional, --omega or a moving-hub preset; `study sweep` and `ftm` read them (`study hub` compares the methods on its own rotors)")));
    }
    if o.trim_figures.is_some() && sub != "sweep" {
        // Only a sweep solves its trims to what r figures need; the others compare methods on
        // the tightest trim, so the option would change nothing.
        return Err(bad(format!("study {sub} does not read --trim-figures (it solves every trim to the tightest); `study sweep` and `ftm` read it")));
    }
    match sub.as_str() {
        "reference" => reference_cmd(&o),
        "calibrate" => calibrate_cmd(&o),
        "table2" => table2_cmd(&o),
        "table3" | "table4" | "table5" | "figures" => blades_cmd(&sub, &o),
        "work-precision" => work_precision_cmd(&o),
        "report" => report_cmd(&o),
        "coupled" => coupled_cmd(&o),
        "sweep" => sweep_cmd(&o),
        "merge" => merge_cmd(&o),
        "coverage" => coverage_cmd(&o),
        "hub" => crate::hub_study::main(o.methods.clone(), o.figures, o.json),
        other => Err(bad(format!(
            "unknown study command '{other}'; commands: reference, calibrate, table2, table3, table4, table5, figures, work-precision, sweep, merge, report, coupled, coverage, hub, help"
        ))),
    }
}

fn coverage_cmd(o: &Opts) -> Result<(), Failure> {
    use floquet_lab::analysis::study::coverage;
    let presets: Vec<&'static str> = match o.req.preset.as_deref() {
        Some("all") | None => Vec::new(),
        Some(p) => vec![floquet_lab::model::presets::find(p).ok_or_else(|| bad(format!("unknown preset '{p}'")))?.name],
    };
    let runs = coverage::runs(o.methods.as_deref().unwrap_or(&[]), &presets)?;
    let lines = coverage::lines(&runs);
    if o.json {
        return emit(&serde_json::json!({ "lines": lines, "runs": runs }));
    }
    println!("| method | runs | covered | actual/estimate: median | worst | companion/run rhs: median | largest | wrong verdicts | cannot tell |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for l in &lines {
        println!("| {} | {} | {:.1} % | {:.3} | {:.2} | {:.2} | {:.2} | {} | {} |", l.method, l.runs, 100.0 * l.covered, l.median, l.worst, l.cost_median, l.cost, l.wrong, l.cannot_tell);
    }
    let worst = runs.iter().max_by(|a, b| a.worst.total_cmp(&b.worst));
    if let Some(all) = lines.last() {
        println!("\nthe least damped exponent alone: covered in {:.1} % of the runs", 100.0 * all.covered_least);
    }
    if let Some(w) = worst {
        println!("worst: {} {} {}: actual/estimate {:.2} (least damped mode {:.2})", w.preset, w.method, w.setting, w.worst, w.least_damped);
    }
    Ok(())
}

fn reference_cmd(o: &Opts) -> Result<(), Failure> {
    let c = cfg(o)?;
    let mut rotor = tables::rotor_of(&c)?;
    let r = study::reference(&mut rotor)?;
    if o.json {
        return emit(&r);
    }
    println!("reference: {} at tol {:e}; check: {} ({})", r.method, r.tol, r.check_method, r.check_setting);
    for e in &r.exponents {
        println!("  {:>14.9} {:>+14.9}i", e.re, e.im);
    }
    println!("agreement: {:.2e} (largest |Δη|), {:.2e} (largest relative damping difference)", r.agreement, r.damping_agreement);
    Ok(())
}

fn calibrate_cmd(o: &Opts) -> Result<(), Failure> {
    let full = FtmConfig::from_request(&o.req)?;
    let mut rotor = tables::rotor_of(&full)?;
    let r = study::reference(&mut rotor)?;
    let c = study::calibrate(&mut rotor, full.method, full.scheme, &r, o.figures)?;
    if o.json {
        return emit(&c);
    }
    println!(
        "{} ({}, {}): {} gives {} figures (target {}) with {} steps, {} rejected, {} A(ψ) evaluations; {:.1} µs per FTM (median of {} runs)",
        c.method,
        c.scheme,
        full.eval.name(),
        c.setting.describe(),
        c.figures,
        c.target_figures,
        c.run.stats.steps,
        c.run.stats.rejected,
        c.run.stats.a_evaluations,
        c.timing.median_seconds * 1e6,
        c.timing.runs
    );
    if c.at_bound {
        println!("at the bound of the search: the loosest setting tried already gives the target robustly, so the cheapest setting lies beyond it (at_bound = true)");
    }
    println!("{} settings tried", c.tries.len());
    Ok(())
}

fn table2_cmd(o: &Opts) -> Result<(), Failure> {
    let c = cfg(o)?;
    let methods = o.methods.clone().unwrap_or_else(|| Method::ALL.to_vec());
    let t = tables::table2(&c, &methods, o.figures)?;
    if o.json {
        return emit(&t);
    }
    print_table2(&t);
    Ok(())
}

/// Tables 3-5 and the figures: `sub` says which.
fn blades_cmd(sub: &str, o: &Opts) -> Result<(), Failure> {
    let c = cfg(o)?;
    let default: &[usize] = if sub == "figures" { &[1, 2, 3, 4, 5, 6, 8] } else { &[1, 3, 4, 5] };
    let blades = o.blades_list.clone().unwrap_or_else(|| default.to_vec());
    let s = tables::blade_study(&c, hamming(o)?, &blades, o.figures)?;
    if o.json {
        return emit(&s);
    }
    print_blades(sub, &s);
    Ok(())
}

fn work_precision_cmd(o: &Opts) -> Result<(), Failure> {
    let c = cfg(o)?;
    let methods = o.methods.clone().unwrap_or_else(|| Method::ALL.to_vec());
    let (r, wp) = tables::work_precision(&c, &methods, c.scheme)?;
    if o.json {
        #[derive(Serialize)]
        struct Out<'a> {
            reference: &'a study::Reference,
            series: &'a [tables::WorkPrecision],
        }
        return emit(&Out { reference: &r, series: &wp });
    }
    for s in &wp {
        println!("{} ({}):", s.method, s.scheme);
        println!("  {:>16} {:>12} {:>6} {:>12} {:>12}", "setting", "damp. error", "figs", "A evals", "µs");
        for p in &s.points {
            match &p.error {
                Some(e) => println!("  {:>16} failed: {e}", p.setting.describe()),
                None => println!(
                    "  {:>16} {:>12.3e} {:>6} {:>12} {:>12.1}",
                    p.setting.describe(),
                    p.max_damping_rel_error,
                    p.figures,
                    p.stats.as_ref().map_or(0, |s| s.a_evaluations),
                    p.seconds * 1e6
                ),
            }
        }
    }
    Ok(())
}

fn report_cmd(o: &Opts) -> Result<(), Failure> {
    let c = cfg(o)?;
    let methods = o.methods.clone().unwrap_or_else(|| Method::ALL.to_vec());
    let t2 = tables::table2(&c, &methods, o.figures)?;
    let blades = o.blades_list.clone().unwrap_or_else(|| vec![1, 2, 3, 4, 5, 6, 8]);
    let bs = tables::blade_study(&c, hamming(o)?, &blades, o.figures)?;
    if o.json {
        #[derive(Serialize)]
        struct Out<'a> {
            table2: &'a tables::Table2,
            blades: &'a tables::BladeStudy,
        }
        return emit(&Out { table2: &t2, blades: &bs });
    }
    print_report(&t2, &bs);
    Ok(())
}

fn coupled_cmd(o: &Opts) -> Result<(), Failure> {
    let c = cfg(o)?;
    let methods = o.methods.clone().unwrap_or_else(|| Method::ALL.to_vec());
    let s = study::coupled::coupled_study(&c, &methods, o.figures)?;
    if o.json {
        return emit(&s);
    }
    print_coupled(&s);
    Ok(())
}

/// The axes given on the command line: (suffix, param, from, to, points), the second
/// optional.
fn given_axes(o: &Opts) -> Result<Vec<(&'static str, String, f64, f64, Option<usize>)>, Failure> {
    let mut v = Vec::new();
    for (k, (p, f, t, n)) in o.axes.iter().enumerate() {
        let sfx = if k == 0 { "" } else { "2" };
        match (p, f, t, n) {
            (None, None, None, None) if k == 1 => continue,
            (Some(p), Some(f), Some(t), n) => v.push((sfx, p.clone(), *f, *t, *n)),
            _ => return Err(bad(format!("a sweep needs --param{sfx}, --from{sfx} and --to{sfx} (and optionally --points{sfx})"))),
        }
    }
    Ok(v)
}

fn axes(o: &Opts) -> Result<Vec<Axis>, Failure> {
    given_axes(o)?
        .into_iter()
        .map(|(_, param, from, to, n)| {
            let a = Axis { param, from, to, points: n.unwrap_or(51) };
            a.validate()?;
            Ok(a)
        })
        .collect()
}

/// The first JSON line of a shard: what sweep the points belong to.
#[derive(Serialize, Deserialize)]
struct ShardHeader {
    axes: Vec<Axis>,
    base: FtmRequest,
    total: usize,
    shard: (usize, usize),
}

fn sweep_cmd(o: &Opts) -> Result<(), Failure> {
    if o.hub.asked() {
        return hub_sweep_cmd(o);
    }
    let ax = axes(o)?;
    if let Some((i, n)) = o.shard {
        FtmConfig { trim_figures: o.trim_figures, ..FtmConfig::from_request(&o.req)? }.validate()?;
        let total = sweep::grid_size(&ax);
        if total > sweep::MAX_SHARDED_POINTS {
            return Err(ApiError::Range { field: "points", value: total.to_string(), min: "2".into(), max: sweep::MAX_SHARDED_POINTS.to_string() }.into());
        }
        let out = std::io::stdout();
        let mut w = out.lock();
        let header = ShardHeader { axes: ax.clone(), base: o.req.clone(), total, shard: (i, n) };
        let write_err = |e: std::io::Error| Failure { code: 1, msg: format!("writing the shard to stdout: {e}") };
        writeln!(w, "{}", serde_json::to_string(&header).unwrap()).map_err(write_err)?;
        for idx in sweep::shard_indices(total, i, n) {
            let p = sweep::point_figures(&o.req, &ax, idx, o.trim_figures);
            writeln!(w, "{}", serde_json::to_string(&p).unwrap()).map_err(write_err)?;
        }
        return Ok(());
    }
    let s = sweep::sweep_to(&o.req, ax, o.trim_figures)?;
    print_sweep(&s, o.json)
}

/// A sweep of the rotor on a moving hub: its own parameter names, no shards.
fn hub_sweep_cmd(o: &Opts) -> Result<(), Failure> {
    if o.shard.is_some() {
        return Err(bad("--shard is not read for the rotor on a moving hub (its points are cheap)"));
    }
    if o.trim_figures.is_some() {
        return Err(bad("--trim-figures is not read for the rotor on a moving hub (it has no trim)"));
    }
    let mut v = Vec::new();
    for (sfx, p, f, t, n) in given_axes(o)? {
        if !f.is_finite() || !t.is_finite() {
            return Err(bad(format!("--from{sfx} and --to{sfx} must be finite numbers (got {f} and {t})")));
        }
        v.push((p, f, t, n.unwrap_or(51)));
    }
    let total: usize = v.iter().map(|a| a.3).product();
    let most = floquet_lab::api::hub::margins::MAX_POINTS;
    if v.iter().any(|a| a.3 == 0) || total > most {
        return Err(bad(format!("--points × --points2 = {total} is out of range: allowed 1 to {most} points in all")));
    }
    crate::hub_sweep::main(&o.hub, &o.req, v, o.json)
}

fn merge_cmd(o: &Opts) -> Result<(), Failure> {
    if o.files.is_empty() {
        return Err(bad("study merge needs the shard files (JSON lines from study sweep --shard i/n)"));
    }
    let mut header: Option<ShardHeader> = None;
    let mut points: Vec<Point> = Vec::new();
    let mut seen_shards = std::collections::BTreeSet::new();
    for f in &o.files {
        let file = std::fs::File::open(f).map_err(|e| bad(format!("{f}: {e}")))?;
        let mut lines = std::io::BufReader::new(file).lines();
        let first = lines.next().ok_or_else(|| bad(format!("{f}: empty shard file")))?.map_err(|e| bad(format!("{f}: {e}")))?;
        let h: ShardHeader = serde_json::from_str(&first).map_err(|e| bad(format!("{f}: first line is not a shard header: {e}")))?;
        if let Some(h0) = &header {
            if h0.axes.len() != h.axes.len()
                || h0.total != h.total
                || serde_json::to_string(&h0.axes).unwrap() != serde_json::to_string(&h.axes).unwrap()
                || serde_json::to_string(&h0.base).unwrap() != serde_json::to_string(&h.base).unwrap()
            {
                return Err(bad(format!("{f}: belongs to another sweep than {}", o.files[0])));
            }
        }
        if !seen_shards.insert(h.shard) {
            return Err(bad(format!("{f}: shard {}/{} is given twice", h.shard.0, h.shard.1)));
        }
        for (ln, l) in lines.enumerate() {
            let l = l.map_err(|e| bad(format!("{f}: {e}")))?;
            if l.trim().is_empty() {
                continue;
            }
            let p: Point = serde_json::from_str(&l).map_err(|e| bad(format!("{f}:{}: not a sweep point: {e}", ln + 2)))?;
            points.push(p);
        }
        header.get_or_insert(h);
    }
    let h = header.unwrap();
    let s = sweep::assemble(h.axes, points)?;
    print_sweep(&s, o.json)
}

/// Whether a sweep point's margin lies within its error estimate of zero.
fn undecided(p: &sweep::Point) -> bool {
    // An infinite margin error (unknown) comes back from JSON as null, with a null, read as
    // infinity, among `errors`.
    let infinite = p.errors.as_ref().is_some_and(|e| e.iter().any(|x| x.is_infinite()));
    p.margin.is_some() && (infinite || p.margin_error.is_some_and(|e| p.margin.is_some_and(|m| m.abs() <= e)))
}

/// A grid value as the sweep's table prints it, without float noise (0.58, not 0.5800000000000001).
fn short(v: f64) -> String {
    let t = format!("{v:.6}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn print_sweep(s: &sweep::Sweep, json: bool) -> Result<(), Failure> {
    if json {
        return emit(s);
    }
    if let Some(t) = &s.tracked {
        let a = &s.axes[0];
        print!("{:>10} {:>10} {:>9}", a.param, "margin", "± error");
        for m in 0..t.modes.len() {
            print!(" {:>22}", format!("mode {}", m + 1));
        }
        println!();
        for (i, v) in t.values.iter().enumerate() {
            let err = s.points.get(i).and_then(|p| p.margin_error).map_or("—".to_string(), |e| format!("{e:.1e}"));
            print!("{:>10.4} {:>10} {err:>9}", v, t.margin[i].map(|m| format!("{m:.6}")).unwrap_or("failed".into()));
            for m in &t.modes {
                match m[i] {
                    Some(e) => print!(" {:>10.6} {:>+10.6}i", e.re, e.im),
                    None => print!(" {:>22}", "—"),
                }
            }
            println!();
        }
        let open = s.points.iter().filter(|p| undecided(p)).count();
        if open > 0 {
            println!("{open} of {} points cannot tell at this accuracy (|margin| within its error estimate)", s.points.len());
        }
        if t.boundaries.is_empty() {
            println!("no stability boundary in the range");
        } else {
            println!("stability boundary at {} = {:?}", a.param, t.boundaries);
        }
        for l in &t.locked {
            let range = if l.open {
                format!("over the whole range of {}", a.param)
            } else {
                format!("for {} from {} to {} (onset and end within one step outside)", a.param, short(l.from), short(l.to))
            };
            let what = if l.at == 0.5 {
                "frequency locked at k + ½ per rev, Im η = ½ (two real negative multipliers, two dampings)"
            } else {
                "a pair turned real (two positive multipliers): overdamped, or locked at a whole number per rev"
            };
            let copies = if l.copies.len() > 1 { format!(" (one such pair per blade, {} in all)", l.copies.len()) } else { String::new() };
            println!("{what} {range}: modes {} and {}{copies}", l.modes[0] + 1, l.modes[1] + 1);
        }
    }
    if let Some(m) = &s.map {
        let (a0, a1) = (&s.axes[0], &s.axes[1]);
        println!("stability map: rows {} from {} to {}, columns {} from {} to {}; '.' stable, '#' unstable, '~' cannot tell at this accuracy, '?' failed", a0.param, a0.from, a0.to, a1.param, a1.from, a1.to);
        for (i, row) in m.iter().enumerate() {
            let line: String = row
                .iter()
                .enumerate()
                .map(|(j, v)| match v {
                    _ if s.points.get(i * row.len() + j).is_some_and(undecided) => '~',
                    Some(x) if *x < 0.0 => '.',
                    Some(_) => '#',
                    None => '?',
                })
                .collect();
            println!("{line}");
        }
    }
    if s.failed > 0 {
        println!("{} point(s) failed; their errors are in the JSON output", s.failed);
    }
    Ok(())
}

fn paper_row(p: &floquet_lab::analysis::study::paper::TimeRow) -> String {
    let o = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_else(|| "*".into());
    format!("{} blade(s): {} {} {} {}, ratios {} {}", p.0, p.1, o(p.2), p.3, o(p.4), p.5, o(p.6))
}

fn us(x: f64) -> String {
    if x < 1e-5 { format!("{:.3}", x * 1e6) } else { format!("{:.1}", x * 1e6) }
}

/// A calibrated setting, marked when it is the loosest of the search.
fn setting_text(setting: &study::Setting, at_bound: bool) -> String {
    if at_bound { format!("{} (at bound)", setting.describe()) } else { setting.describe() }
}

fn print_table2(t: &tables::Table2) {
    let r = &t.reference;
    println!("Table 2: one blade, every method calibrated to {} significant figures on every damping value", t.target_figures);
    println!("reference: {} at tol {:e}, checked by {} ({}): agreement {:.1e}", r.method, r.tol, r.check_method, r.check_setting, r.agreement);
    for e in r.exponents.iter().filter(|e| e.im >= 0.0) {
        println!("  {:.6} ± {:.6}i", e.re, e.im);
    }
    println!();
    println!("{:<16} {:<6} {:>16} {:>5} {:>10} {:>10} {:>8} {:>10} {:>10}", "method", "scheme", "setting", "figs", "err lag", "err flap", "A evals", "µs", "model µs");
    for row in &t.rows {
        for (name, c) in [("N-pass", &row.npass), ("single", &row.single)] {
            if let Some(c) = c {
                let e = &c.damping_rel_error;
                println!(
                    "{:<16} {:<6} {:>16} {:>5} {:>10.2e} {:>10.2e} {:>8} {:>10} {:>10}",
                    row.method,
                    name,
                    setting_text(&c.setting, c.at_bound),
                    c.figures,
                    e.first().copied().unwrap_or(f64::NAN),
                    e.get(2).copied().unwrap_or(f64::NAN),
                    c.stats.a_evaluations,
                    us(c.seconds),
                    c.predicted_seconds.map(us).unwrap_or_else(|| "—".into())
                );
            }
        }
        for e in &row.errors {
            println!("{:<16} {e}", row.method);
        }
    }
    println!();
    println!("The paper (IBM 360/44, seconds): method, exponents, N-pass, single pass");
    for p in t.paper {
        println!(
            "  {:<34} {:.6} ± {:.6}i, {:.6} ± {:.6}i  {:>6} {:>6}",
            p.method,
            p.exponents[0].0,
            p.exponents[0].1,
            p.exponents[1].0,
            p.exponents[1].1,
            p.npass_seconds.map(|x| x.to_string()).unwrap_or("—".into()),
            p.single_seconds.map(|x| x.to_string()).unwrap_or("—".into())
        );
    }
    println!();
    for f in &t.findings {
        println!("* {f}");
    }
}

/// Figures 1-4 as data series against the number of blades.
fn print_figures(s: &tables::BladeStudy) {
    let series = |title: &str, k: [usize; 2]| {
        println!("\n{title}");
        println!("{:>6} {:>16} {:>16} {:>16} {:>16}", "blades", "N-pass measured", "N-pass model", "single measured", "single model");
        for r in &s.rows {
            println!("{:>6} {:>16} {:>16} {:>16} {:>16}", r.blades, us(r.measured[k[0]]), us(r.predicted[k[0]]), us(r.measured[k[1]]), us(r.predicted[k[1]]));
        }
    };
    let ratios = |title: &str, k: usize| {
        println!("\n{title}");
        println!("{:>6} {:>10} {:>10}", "blades", "measured", "model");
        for r in &s.rows {
            println!("{:>6} {:>10.3} {:>10.3}", r.blades, r.ratio_measured[k], r.ratio_predicted[k]);
        }
    };
    series("Figure 1: µs per FTM against blades, sparseness not exploited (full)", [0, 2]);
    ratios("Figure 2: single-pass / N-pass time, full (paper: 0.412, 0.322, 0.310, 0.291 at 1, 3, 4, 5 blades)", 0);
    series("Figure 3: µs per FTM against blades, sparseness exploited", [1, 3]);
    ratios("Figure 4: single-pass / N-pass time, sparse (paper: 0.263, 0.235, 0.205 at 3, 4, 5 blades)", 1);
    println!();
    for f in &s.findings {
        println!("* {f}");
    }
}

fn print_blades(which: &str, s: &tables::BladeStudy) {
    println!(
        "{} over blades, calibrated to {} figures; a = {:.3} ns, μ = {:.3} ns (one add, one multiply in an L1-resident vector loop: current processors pipeline both at the same rate)",
        s.method,
        s.target_figures,
        s.ops.add * 1e9,
        s.ops.mul * 1e9
    );
    if which == "figures" {
        print_figures(s);
        return;
    }
    let label = ["N-pass full", "N-pass sparse", "single full", "single sparse"];
    let (vals, unit, paper): (Box<dyn Fn(&tables::BladeRow) -> [f64; 4]>, &str, Vec<String>) = match which {
        "table4" => (
            Box::new(|r| r.tau),
            "µs per function evaluation (3 decimals: ns)",
            s.paper_table4.iter().map(|p| format!("{} blade(s): {} {} {} {}", p.0, p.1, p.2, p.3, p.4)).collect(),
        ),
        "table5" => (
            Box::new(|r| r.predicted),
            "µs per FTM, from eqs. (12) and (13)",
            s.paper_table5.iter().map(paper_row).collect(),
        ),
        _ => (
            Box::new(|r| r.measured),
            "µs per FTM, measured",
            s.paper_table3.iter().map(paper_row).collect(),
        ),
    };
    println!("{unit}");
    println!("{:>6} {:>4} {:>14} {:>14} {:>14} {:>14} {:>11} {:>11}", "blades", "N", label[0], label[1], label[2], label[3], "ratio full", "ratio sp.");
    for r in &s.rows {
        let v = vals(r);
        let ratio = if which == "table5" { r.ratio_predicted } else { [v[2] / v[0], v[3] / v[1]] };
        println!(
            "{:>6} {:>4} {:>14} {:>14} {:>14} {:>14} {:>11.3} {:>11.3}",
            r.blades,
            r.n,
            us(v[0]),
            us(v[1]),
            us(v[2]),
            us(v[3]),
            ratio[0],
            ratio[1]
        );
    }
    println!("settings: {}", s.rows.iter().map(|r| format!("{} blades N-pass {} / single {}", r.blades, setting_text(&r.setting_npass, r.at_bound_npass), setting_text(&r.setting_single, r.at_bound_single))).collect::<Vec<_>>().join("; "));
    println!("the paper (IBM 360/44, seconds): N-pass full, sparse, single full, sparse (* no appreciable sparseness)");
    for p in paper {
        println!("  {p}");
    }
    println!();
    for f in &s.findings {
        println!("* {f}");
    }
}


fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split(':').nth(1)).map(|m| m.trim().to_string()))
        .unwrap_or_else(|| "unknown CPU".into())
}

fn print_report(t: &tables::Table2, b: &tables::BladeStudy) {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!("# The paper's study, recomputed\n");
    println!("Generated by `floquet-lab study report` (native build) on {} ({} cores). Times are medians of repeated runs (at least 50 ms each); they vary between machines, so compare ratios. The paper's times are CPU seconds on an IBM 360/44.\n", cpu_model(), cores);
    println!("Rotor: preset `paper-fitted` (a four-parameter fit to the paper's Table 2 exponents, not the paper's own case, which is not known). Accuracy: significant figures of every damping value, eq. (14), against a reference by {} at tol {:e}, checked by {} ({}): agreement {:.1e}.\n", t.reference.method, t.reference.tol, t.reference.check_method, t.reference.check_setting, t.reference.agreement);
    println!("## Findings\n");
    for f in t.findings.iter().chain(&b.findings) {
        println!("* {f}");
    }
    println!("\n## Table 2: every method calibrated to {} figures, one blade\n", t.target_figures);
    println!("The setting is the largest tolerance (or fewest steps) that gives the target on every damping value, robust over the two decades tighter (see `study calibrate`). Errors are relative errors of the damping (lag, flap). \"model\" is the generalised time model F·(τ − τ_P) + E·τ_P + S·D·κ (F formations of A(ψ), once per stage time; E right-hand sides, τ_P the product alone).\n");
    println!("| method | scheme | setting | figures | error lag | error flap | modulus error lag, flap | FTM error | A(ψ) evaluations | µs per FTM | model µs | single/N-pass measured, model |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &t.rows {
        for (name, c) in [("N-pass", &r.npass), ("single", &r.single)] {
            if let Some(c) = c {
                let e = &c.damping_rel_error;
                let me = &c.modulus_rel_error;
                println!(
                    "| {} | {} | {} | {} | {:.2e} | {:.2e} | {:.1e}, {:.1e} | {:.1e} | {} | {:.1} | {} | {} |",
                    r.method, name, setting_text(&c.setting, c.at_bound), c.figures, e[0], e.get(2).copied().unwrap_or(f64::NAN),
                    me[0], me.get(2).copied().unwrap_or(f64::NAN), c.ftm_rel_error, c.stats.a_evaluations,
                    c.seconds * 1e6, c.predicted_seconds.map(|p| format!("{:.1}", p * 1e6)).unwrap_or_else(|| "—".into()),
                    match (name, r.single_over_npass, r.single_over_npass_predicted) {
                        ("single", Some(a), Some(b)) => format!("{a:.3}, {b:.3}"),
                        _ => String::new(),
                    }
                );
            }
        }
        for e in &r.errors {
            println!("| {} | — | {e} | | | | | | | | | |", r.method);
        }
    }
    println!("\nThe paper's Table 2 (IBM 360/44):\n");
    println!("| method | exponents | relative errors | figures | N-pass s | single s |");
    println!("|---|---|---|---|---|---|");
    for p in t.paper {
        println!(
            "| {} | {:.6} ± {:.6}i, {:.6} ± {:.6}i | {} | {} | {} | {} |",
            p.method, p.exponents[0].0, p.exponents[0].1, p.exponents[1].0, p.exponents[1].1,
            p.rel_error.map(|e| format!("{}, {}", e[0], e[1])).unwrap_or("—".into()),
            p.figures.map(|e| format!("{}, {}", e[0], e[1])).unwrap_or("—".into()),
            p.npass_seconds.map(|x| x.to_string()).unwrap_or("—".into()),
            p.single_seconds.map(|x| x.to_string()).unwrap_or("—".into())
        );
    }
    println!("\n## Tables 3, 4, 5 and Figures 1-4: {} over blades\n", b.method);
    println!("a = {:.3} ns, μ = {:.3} ns (one add, one multiply, in a vectorised loop).\n", b.ops.add * 1e9, b.ops.mul * 1e9);
    println!("| blades | N | setting N-pass / single | measured µs: N-pass full, sparse, single full, sparse | single/N-pass full, sparse | τ ns: N-pass full, sparse, single full, sparse | eqs. (12)-(13) µs, same order | predicted ratio full, sparse |");
    println!("|---|---|---|---|---|---|---|---|");
    for r in &b.rows {
        println!(
            "| {} | {} | {} / {} | {:.1}, {:.1}, {:.1}, {:.1} | {:.3}, {:.3} | {:.0}, {:.0}, {:.0}, {:.0} | {:.1}, {:.1}, {:.1}, {:.1} | {:.3}, {:.3} |",
            r.blades, r.n, setting_text(&r.setting_npass, r.at_bound_npass), setting_text(&r.setting_single, r.at_bound_single),
            r.measured[0] * 1e6, r.measured[1] * 1e6, r.measured[2] * 1e6, r.measured[3] * 1e6,
            r.ratio_measured[0], r.ratio_measured[1],
            r.tau[0] * 1e9, r.tau[1] * 1e9, r.tau[2] * 1e9, r.tau[3] * 1e9,
            r.predicted[0] * 1e6, r.predicted[1] * 1e6, r.predicted[2] * 1e6, r.predicted[3] * 1e6,
            r.ratio_predicted[0], r.ratio_predicted[1]
        );
    }
    println!("\nThe paper: Table 3 (measured s), Table 5 (eqs. 12-13, s), Table 4 (s per function evaluation):\n");
    println!("| blades | Table 3: N-pass full, sparse, single full, sparse | ratios | Table 5: same | ratios | Table 4: N-pass full, sparse, single full, sparse |");
    println!("|---|---|---|---|---|---|");
    let o = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or("*".into());
    for ((t3, t5), t4) in b.paper_table3.iter().zip(b.paper_table5).zip(b.paper_table4) {
        println!(
            "| {} | {}, {}, {}, {} | {}, {} | {}, {}, {}, {} | {}, {} | {}, {}, {}, {} |",
            t3.0, t3.1, o(t3.2), t3.3, o(t3.4), t3.5, o(t3.6), t5.1, o(t5.2), t5.3, o(t5.4), t5.5, o(t5.6), t4.1, t4.2, t4.3, t4.4
        );
    }
    println!("\n(* no appreciable sparseness, as printed. Table 4's single-blade N-pass full entry 0.128 is ten times its sparse neighbour and larger than the 3-blade entry: most likely a misprint of 0.0128.)");
}

/// `study coupled` as Markdown: the findings, then one row per method and scheme.
fn print_coupled(s: &study::coupled::CoupledStudy) {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!("# Beyond the paper: the coupled rotor\n");
    println!("Generated by `floquet-lab study coupled` (native build) on {} ({} cores). Preset `{}`: {} blades coupled by dynamic inflow, N = {}. Every method calibrated to {} figures on every damping value against {} at tol {:e} (checked by {}: agreement {:.1e}). Times are medians of repeated runs (at least 50 ms each) and vary between machines; the counts do not.\n", cpu_model(), cores, s.preset, s.blades, s.n, s.target_figures, s.reference.method, s.reference.tol, s.reference.check_method, s.reference.agreement);
    println!("## Findings\n");
    for f in &s.findings {
        println!("* {f}");
    }
    println!("\n## Every method in every scheme\n");
    println!("| method | scheme | setting | figures | max damping error | steps | rejected | A(ψ) evaluations | A·X multiply-adds sparse | µs sparse | µs full | sparse/full |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &s.rows {
        for c in &r.cells {
            println!(
                "| {} | {} | {} | {} | {:.2e} | {} | {} | {} | {:.3e} | {:.1} | {:.1} | {:.2} |",
                r.method, c.scheme, setting_text(&c.setting, c.at_bound), c.figures, c.max_damping_rel_error, c.stats.steps, c.stats.rejected,
                c.stats.a_evaluations, c.product_flops_sparse as f64, c.seconds * 1e6, c.seconds_full * 1e6, c.seconds / c.seconds_full
            );
        }
        for e in &r.errors {
            println!("| {} | — | {e} | | | | | | | | | |", r.method);
        }
    }
}
