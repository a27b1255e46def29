//! The verdict: the stability of a rotor in one sentence, from its modes.
//!
//! A mode's amplitude changes by e^{2π Re η} per revolution, so a disturbance in it halves
//! (Re η < 0) or doubles (Re η > 0) in ln 2 / (2π |Re η|) revolutions.

use crate::floquet::spectrum::Mode;
use serde::Serialize;
use std::f64::consts::{LN_2, TAU};

/// What the Result view says first, and the numbers it says.
#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    /// Every mode decays (every Re η < 0).
    pub stable: bool,
    /// Modes (as listed in the report's `modes`, an oscillating pair counted once) that grow (Re η > 0).
    pub unstable_modes: usize,
    /// The least damped mode, numbered from 1 in the report's `modes` (least damped first).
    pub mode: usize,
    pub dof: &'static str,
    pub per_rev: f64,
    pub damping: f64,
    pub damping_ratio: f64,
    /// ln 2 / (2π |Re η|) when the mode decays, else null.
    pub revs_to_halve: Option<f64>,
    /// ln 2 / (2π Re η) when the mode grows, else null.
    pub revs_to_double: Option<f64>,
    /// The plain-words sentence.
    pub sentence: String,
}

/// Revolutions for a disturbance in a mode of damping Re η = `damping` to halve or double.
pub fn revs_to_factor_two(damping: f64) -> f64 {
    LN_2 / (TAU * damping.abs())
}

/// `x` to three significant figures, without an exponent.
pub fn three_figures(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (2 - x.abs().log10().floor() as i64).max(0) as usize;
    format!("{x:.decimals$}").replace('-', "−")
}

/// The verdict of modes sorted least damped first (as [`crate::floquet::spectrum::modes`] gives them).
pub fn verdict(modes: &[Mode]) -> Option<Verdict> {
    // A damping that is not a number gives no verdict at all, not a neutral one.
    if modes.iter().any(|m| !m.damping.is_finite()) {
        return None;
    }
    let (i, m) = modes.iter().enumerate().max_by(|a, b| a.1.damping.total_cmp(&b.1.damping))?;
    // A mode of damping exactly 0 neither grows nor dies out: it is not counted as growing,
    // and the rotor is not called stable.
    let unstable = modes.iter().filter(|m| m.damping > 0.0).count();
    let stable = m.damping < 0.0;
    let revs = revs_to_factor_two(m.damping);
    let what = format!(
        "the {} mode at {}/rev (damping ratio {})",
        m.dof,
        three_figures(m.per_rev),
        three_figures(m.damping_ratio)
    );
    let (head, fate) = if stable {
        ("Stable: every disturbance dies out.".to_string(), format!("a disturbance in it takes {} revolutions to halve", three_figures(revs)))
    } else if m.damping > 0.0 {
        let count = if unstable == 1 { "one mode grows".to_string() } else { format!("{unstable} of {} modes grow", modes.len()) };
        (format!("Unstable: {count}."), format!("a disturbance in it doubles every {} revolutions", three_figures(revs)))
    } else {
        ("Neutrally stable: a disturbance neither dies out nor grows.".to_string(), "its amplitude stays the same".to_string())
    };
    let sentence = format!("{head} The least damped is {what}; {fate}.");
    Some(Verdict {
        stable,
        unstable_modes: unstable,
        mode: i + 1,
        dof: m.dof,
        per_rev: m.per_rev,
        damping: m.damping,
        damping_ratio: m.damping_ratio,
        revs_to_halve: (m.damping < 0.0).then_some(revs),
        revs_to_double: (m.damping > 0.0).then_some(revs),
        sentence,
    })
}
