//! `floquet-lab study hub`: the methods compared on rotors on a moving hub
//! (`analysis::study::hub`), as Markdown or JSON.

use floquet_lab::analysis::study::hub::{hub_study, HubCase};
use floquet_lab::analysis::study::Setting;
use floquet_lab::integrators::Method;

use crate::Failure;

fn setting(s: &Setting) -> String {
    match s {
        Setting::Tol(t) => format!("tol {t:.2e}"),
        Setting::Steps(k) => format!("{k} steps"),
    }
}

fn print_case(c: &HubCase) {
    let speed = c.omega.map_or(String::new(), |w| format!(" at Ω = {w} rad/s"));
    println!("## {}{speed}: {} blades, N = {}, {} of {} entries of A(0) nonzero{}\n", c.preset, c.blades, c.n, c.nonzeros, c.n * c.n, if c.identical_blades { "" } else { " (dissimilar blades: full revolution only)" });
    println!("Reference: {} at tol {:e}, checked by {} ({}): exponents agree to {:.1e}.\n", c.reference.method, c.reference.tol, c.reference.check_method, c.reference.check_setting, c.reference.agreement);
    println!("| method | scheme | setting | figures | A(ψ) evaluations | steps | µs |");
    println!("|---|---|---|---|---|---|---|");
    for r in &c.rows {
        for x in &r.cells {
            let bound = if x.at_bound { " (at bound)" } else { "" };
            println!("| {} | {} | {}{bound} | {} | {} | {} | {:.1} |", r.method, x.scheme, setting(&x.setting), x.figures, x.stats.a_evaluations, x.stats.steps, 1e6 * x.seconds);
        }
        for e in &r.errors {
            println!("| {} | {e} | | | | | |", r.method);
        }
    }
    println!();
}

/// Run the study and print it.
pub fn main(methods: Option<Vec<Method>>, figures: u32, json: bool) -> Result<(), Failure> {
    let s = hub_study(&methods.unwrap_or_else(|| Method::ALL.to_vec()), figures)?;
    if json {
        println!("{}", serde_json::to_string(&s).map_err(|e| Failure { code: 1, msg: e.to_string() })?);
        return Ok(());
    }
    println!("# The methods on rotors on a moving hub ({} figures)\n", s.target_figures);
    for c in &s.cases {
        print_case(c);
    }
    println!("## Findings\n");
    for f in &s.findings {
        println!("* {f}");
    }
    Ok(())
}
