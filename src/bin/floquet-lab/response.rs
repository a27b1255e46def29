//! `floquet-lab response`: the response to a disturbance over k revolutions
//! (`floquet_lab::analysis::response`), as a table of whole revolutions or as JSON.

use crate::{bad, ftm_option, next_tok, number, text, unknown, Failure, Tok};
use floquet_lab::api::FtmRequest;
use floquet_lab::analysis::response::{self, ResponseReport, DEFAULT_REVS, REVS_MAX, REVS_MIN, SAMPLES_PER_REV};
use floquet_lab::floquet::verdict::three_figures;

const USAGE: &str = "\
floquet-lab response [FTM OPTIONS] [--revs k] [--init S] [--json]

The response x(2πj + ψ) = Φ(ψ) Φ(2π)^j x(0) to a disturbance over k revolutions, sampled
48 times a revolution: the FTM, then one pass over one revolution with the same method.

  --revs k      revolutions, 1 to 50 (default 20, as in the page)
  --init S      the disturbance at ψ = 0 (default mode:1):
                  mode:K   mode K of the FTM report's modes (1 = least damped): the real
                           part of its eigenvector, largest displacement 1
                  flap:B   unit flap displacement β = 1 of blade B (1 to blades)
                  lag:B    unit lag displacement ζ = 1 of blade B
                  vec:x1,…,xN  the whole state, N = 4 × blades numbers in the order
                           β1, ζ1, β1′, ζ1′, β2, … (2 × blades for the classic flap)
  --json        one JSON object: revolutions, states (row-major samples × N), labels,
                x0, envelope, modes, closure_error, stats, config

Every option of `floquet-lab ftm` applies (preset, parameters, method, tolerance, …).
";

fn help() -> Result<(), Failure> {
    print!("{USAGE}");
    Ok(())
}

pub(crate) fn main(parser: &mut lexopt::Parser) -> Result<(), Failure> {
    let mut req = FtmRequest::default();
    let (mut revs, mut init, mut json) = (DEFAULT_REVS, "mode:1".to_string(), false);
    while let Some(arg) = next_tok(parser)? {
        if ftm_option(&arg, parser, &mut req)? {
            continue;
        }
        match arg {
            Tok::Long(n) if n == "revs" => {
                let v: i64 = number(parser, "revs")?;
                if !(REVS_MIN as i64..=REVS_MAX as i64).contains(&v) {
                    return Err(bad(format!("--revs = {v} is out of range: allowed {REVS_MIN} ≤ revs ≤ {REVS_MAX}")));
                }
                revs = v as usize;
            }
            Tok::Long(n) if n == "init" => init = text(parser, "init")?,
            Tok::Long(n) if n == "json" => json = true,
            Tok::Short('h') => return help(),
            Tok::Long(n) if n == "help" => return help(),
            other => return Err(unknown(other)),
        }
    }
    let r = response::run_response_request(&req, revs, &init)?;
    if json {
        println!("{}", serde_json::to_string(&r).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
    } else {
        print_table(&r);
    }
    Ok(())
}

fn print_table(r: &ResponseReport) {
    let c = &r.config;
    println!(
        "response to {} over {} revolutions: {} blade(s), N = {}, {}, trim {}{}; {} ({}), {} samples a revolution",
        r.init,
        r.revs,
        r.blades,
        r.n,
        c.variant,
        c.trim,
        c.preset.as_ref().map(|p| format!(", preset {p}")).unwrap_or_default(),
        c.method,
        c.tol.map(|t| format!("tol {t:e}")).or(c.steps.map(|k| format!("{k} steps"))).unwrap_or_default(),
        SAMPLES_PER_REV
    );
    let e = &r.envelope;
    println!(
        "envelope: {:.6} e^(Re η ψ) of mode {} ({}, Re η = {:.6}: the amplitude changes by e^(2π Re η) = {} a revolution)",
        e.amplitude,
        e.mode,
        e.dof,
        e.damping,
        three_figures((std::f64::consts::TAU * e.damping).exp())
    );
    println!("second pass against the FTM's powers: {:.1e} (relative)", r.closure_error);
    println!();
    let shown: Vec<usize> = (0..r.n).filter(|i| i % (r.n / r.blades) < (r.n / r.blades) / 2).collect();
    print!("{:>5} {:>12}", "rev", "envelope");
    for &i in &shown {
        print!(" {:>12}", r.labels[i]);
    }
    println!();
    for j in 0..=r.revs {
        let row = &r.states[j * r.samples_per_rev * r.n..][..r.n];
        let env = e.amplitude * (std::f64::consts::TAU * j as f64 * e.damping).exp();
        print!("{:>5} {:>12.6}", j, env);
        for &i in &shown {
            print!(" {:>12.6}", row[i]);
        }
        println!();
    }
}
