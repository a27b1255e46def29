//! `floquet-lab study sweep` for the rotor on a moving hub (`--params FILE`, `--dimensional
//! FILE --omega W` or a hub preset): one or two parameters over a grid (any name of
//! docs/ground_resonance.md's table, `c_lag[k]` one blade's damper, `omega` an SI rotor's
//! speed), each point's margin max Re η with its error estimate, and the boundary.

use floquet_lab::api::hub::{margins, HubMargin};
use floquet_lab::api::FtmRequest;
use serde::Serialize;

use crate::hub::{request, HubInput};
use crate::Failure;

/// One grid axis: name, from, to, points.
pub type HubAxis = (String, f64, f64, usize);

#[derive(Serialize)]
struct HubPoint {
    values: Vec<f64>,
    #[serde(flatten)]
    margin: Option<HubMargin>,
    error_message: Option<String>,
}

#[derive(Serialize)]
struct HubSweep {
    axes: Vec<HubAxis>,
    points: Vec<HubPoint>,
}

/// Evenly spaced values from `a` to `b` (both included).
fn grid(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| if n == 1 { a } else { a + (b - a) * i as f64 / (n - 1) as f64 }).collect()
}

/// Whether a point's sign is decided: the word the table prints.
fn word(m: &HubMargin) -> &'static str {
    match m.error {
        Some(e) if m.margin.abs() <= e => "cannot tell",
        _ if m.margin > 0.0 => "unstable",
        _ => "stable",
    }
}

/// Run the sweep of `axes` (one or two) and print it.
pub fn main(input: &HubInput, req: &FtmRequest, axes: Vec<HubAxis>, json: bool) -> Result<(), Failure> {
    let base = request(input, req, None)?;
    let names: Vec<String> = axes.iter().map(|a| a.0.clone()).collect();
    let columns: Vec<Vec<f64>> = axes.iter().map(|a| grid(a.1, a.2, a.3)).collect();
    let values: Vec<Vec<f64>> = match &columns[..] {
        [x] => x.iter().map(|&v| vec![v]).collect(),
        [x, y] => y.iter().flat_map(|&w| x.iter().map(move |&v| vec![v, w])).collect(),
        _ => return Err(crate::bad("a sweep takes one or two parameters")),
    };
    let flat: Vec<f64> = values.iter().flatten().copied().collect();
    let out = margins(&base, &names, &flat)?;
    let points: Vec<HubPoint> = values.into_iter().zip(out).map(|(values, r)| match r {
        Ok(m) => HubPoint { values, margin: Some(m), error_message: None },
        Err(e) => HubPoint { values, margin: None, error_message: Some(e) },
    }).collect();
    if json {
        println!("{}", serde_json::to_string(&HubSweep { axes, points }).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
        return Ok(());
    }
    print_table(&names, &points);
    Ok(())
}

fn print_table(names: &[String], points: &[HubPoint]) {
    for n in names {
        print!("{n:>12} ");
    }
    println!("{:>13} {:>9} {:>11}  verdict", "max Re η", "± error", "Im η");
    let (mut unstable, mut open) = (0, 0);
    for p in points {
        for v in &p.values {
            print!("{v:>12.6} ");
        }
        match (&p.margin, &p.error_message) {
            (Some(m), _) => {
                let e = m.error.map_or("—".to_string(), |e| format!("{e:.1e}"));
                println!("{:>13.9} {e:>9} {:>11.6}  {}", m.margin, m.frequency, word(m));
                unstable += (word(m) == "unstable") as usize;
                open += (word(m) == "cannot tell") as usize;
            }
            (None, e) => println!("failed: {}", e.as_deref().unwrap_or("")),
        }
    }
    println!("{unstable} of {} points unstable, {open} cannot tell at this accuracy", points.len());
}
