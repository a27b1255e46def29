//! The verdict: the stability of a rotor in one sentence, from its modes.
//!
//! A mode's amplitude changes by e^{2π Re η} per revolution, so a disturbance in it halves
//! (Re η < 0) or doubles (Re η > 0) in ln 2 / (2π |Re η|) revolutions. With error
//! estimates ([`crate::floquet::estimate`]) a sign counts only where |Re η| exceeds its
//! estimate: otherwise the verdict is "cannot tell at this accuracy", with the setting
//! that would tell.

use crate::floquet::spectrum::Mode;
use serde::Serialize;
use std::f64::consts::{LN_2, TAU};

/// What the Result view says first, and the numbers it says.
#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    /// "stable" (every mode decays, each by more than its error estimate), "unstable" (a
    /// mode grows by more than its estimate), "cannot-tell" (neither: a damping within its
    /// estimate of zero), "neutral" (no estimate was made and the least damped mode's
    /// damping is exactly 0).
    pub status: &'static str,
    /// `status` is "stable".
    pub stable: bool,
    /// Whether the dampings carried error estimates; without them the sign of Re η decides.
    pub estimated: bool,
    /// Modes (as listed in the report's `modes`, an oscillating pair counted once) that grow
    /// by more than their error estimate (Re η > its estimate).
    pub unstable_modes: usize,
    /// The mode the verdict is about, numbered from 1 in the report's `modes`: the one
    /// nearest to growing (largest Re η plus its estimate) when stable or undecided, the one
    /// surest to grow (largest Re η minus its estimate) when unstable; the least damped mode
    /// when there are no estimates.
    pub mode: usize,
    pub dof: &'static str,
    pub per_rev: f64,
    pub damping: f64,
    /// The error estimate of `damping` (null without estimates).
    pub damping_error: Option<f64>,
    pub damping_ratio: f64,
    /// ln 2 / (2π |Re η|) when the mode decays, else null.
    pub revs_to_halve: Option<f64>,
    /// ln 2 / (2π Re η) when the mode grows, else null.
    pub revs_to_double: Option<f64>,
    /// "cannot-tell": the setting that would tell (the tolerance or step count to use), or
    /// why none of the method's settings would.
    pub would_tell: Option<String>,
    /// The plain-words sentence.
    pub sentence: String,
}

/// Each mode's error estimate in two parts: what the integration contributes (it shrinks
/// with a tighter setting) and what it does not change (the trim's bound, rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeError {
    pub integration: f64,
    pub fixed: f64,
}

impl ModeError {
    pub fn total(self) -> f64 {
        self.integration + self.fixed
    }
}

/// The setting a run was made at, for the advice of an undecided verdict.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setting {
    /// An adaptive method's tolerance, and the smallest the method takes.
    Tol { tol: f64, min: f64 },
    /// Steps per revolution, the method's convergence order, and the most steps allowed.
    Steps { steps: u64, order: u32, max: u64 },
    /// A method that never steps above its initial step h0 and only halves and doubles it
    /// (DHPCG, DRKGS): at a loose tolerance a tighter one often takes the very same steps,
    /// and the setting that tells is more steps or a smaller h0. `steps`: the run's accepted
    /// steps per revolution; `order` and `max` as [`Setting::Steps`].
    Capped { steps: u64, order: u32, max: u64 },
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

/// The verdict of modes sorted least damped first (as [`crate::floquet::spectrum::modes`]
/// gives them), with each mode's error estimate (`errors`, in the modes' order) and the
/// setting it was computed at, or without estimates (`None`: the sign of Re η decides).
pub fn verdict(modes: &[Mode], errors: Option<(&[ModeError], Setting)>) -> Option<Verdict> {
    // A damping that is not a number gives no verdict at all, not a neutral one.
    if modes.is_empty() || modes.iter().any(|m| !m.damping.is_finite()) {
        return None;
    }
    let e = |i: usize| errors.map_or(0.0, |(es, _)| es.get(i).map_or(f64::INFINITY, |x| x.total()));
    if errors.is_some_and(|(es, _)| es.iter().any(|x| x.total().is_nan())) {
        return None;
    }
    let by = |key: &dyn Fn(usize) -> f64| (0..modes.len()).max_by(|&a, &b| key(a).total_cmp(&key(b))).unwrap_or(0);
    let unstable = (0..modes.len()).filter(|&i| modes[i].damping > e(i)).count();
    let estimated = errors.is_some();
    let (status, i) = if unstable > 0 {
        ("unstable", by(&|i| modes[i].damping - e(i)))
    } else {
        let i = by(&|i| modes[i].damping + e(i));
        let m = modes[i].damping;
        if m + e(i) < 0.0 {
            ("stable", i)
        } else if !estimated && m == 0.0 {
            ("neutral", i)
        } else {
            ("cannot-tell", i)
        }
    };
    let m = &modes[i];
    let would_tell = (status == "cannot-tell").then(|| errors.map(|(es, s)| advice(modes, es, s))).flatten();
    let least = by(&|i| modes[i].damping) == i;
    let sentence = sentence(status, unstable, modes.len(), m, least, errors.map(|_| e(i)), would_tell.as_deref());
    let revs = revs_to_factor_two(m.damping);
    Some(Verdict {
        status,
        stable: status == "stable",
        estimated,
        unstable_modes: unstable,
        mode: i + 1,
        dof: m.dof,
        per_rev: m.per_rev,
        damping: m.damping,
        damping_error: errors.map(|_| e(i)),
        damping_ratio: m.damping_ratio,
        revs_to_halve: (status == "stable" || (!estimated && m.damping < 0.0)).then_some(revs),
        revs_to_double: (status == "unstable").then_some(revs),
        would_tell,
        sentence,
    })
}

/// The plain-words sentence of a verdict about mode `m` with error estimate `err`.
/// `least`: `m` is the least damped mode (else, for "unstable", the surest to grow).
fn sentence(status: &str, unstable: usize, modes: usize, m: &Mode, least: bool, err: Option<f64>, would_tell: Option<&str>) -> String {
    let damping = match err {
        Some(e) => format!("damping {} ± {}", three_figures(m.damping), estimate_figures(e)),
        None => format!("damping {}", three_figures(m.damping)),
    };
    let what = format!("the {} mode at {}/rev ({damping}, damping ratio {})", m.dof, three_figures(m.per_rev), three_figures(m.damping_ratio));
    let revs = three_figures(revs_to_factor_two(m.damping));
    let body = match status {
        "stable" => format!("Stable: every disturbance dies out. The least damped is {what}; a disturbance in it takes {revs} revolutions to halve."),
        "unstable" => {
            let count = if unstable == 1 { "one mode grows".to_string() } else { format!("{unstable} of {modes} modes grow") };
            let which = if least { "The least damped is" } else { "The surest to grow is" };
            format!("Unstable: {count}. {which} {what}; a disturbance in it doubles every {revs} revolutions.")
        }
        "neutral" => format!("Neutrally stable: a disturbance neither dies out nor grows. The least damped is {what}; its amplitude stays the same."),
        _ => format!(
            "Cannot tell at this accuracy: {what} is within its error estimate of zero damping, so its sign is not known.{}",
            would_tell.map_or(String::new(), |w| format!(" {w}"))
        ),
    };
    if err.is_none() {
        format!("{body} (No error estimate was made: the sign of the computed damping decides.)")
    } else {
        body
    }
}

/// An error estimate to two significant figures, in the exponent form for small ones.
pub fn estimate_figures(e: f64) -> String {
    if !e.is_finite() {
        return "∞".into();
    }
    if e != 0.0 && e.abs() < 1e-3 {
        format!("{e:.1e}").replace("e-", "e−")
    } else {
        three_figures(e)
    }
}

/// What would decide the undecided modes: the setting that brings every undecided mode's
/// integration error below half its |Re η| less the part no setting changes, assuming the
/// error follows the tolerance (adaptive) or the step to the method's order (fixed steps).
fn advice(modes: &[Mode], errors: &[ModeError], setting: Setting) -> String {
    let mut ratio: f64 = 0.0;
    for (m, e) in modes.iter().zip(errors) {
        if m.damping.abs() <= e.total() && !e.integration.is_finite() {
            return "Its error is not known at this setting (the run and its looser companion differ by more than a quarter per rev, or the estimate failed: the report's error_estimate_note says why); try a much tighter setting.".into();
        }
        if m.damping.abs() <= e.total() {
            let room = m.damping.abs() / 2.0 - e.fixed;
            ratio = ratio.max(if room > 0.0 { e.integration / room } else { f64::INFINITY });
        }
    }
    let none = "No setting of this method is likely to tell: the damping is smaller than the error the trim or rounding leaves (try the tightest trim), or zero.";
    match setting {
        Setting::Tol { tol, min } => {
            let t = nice_below(tol / ratio.max(10.0));
            if t.is_finite() && t >= min {
                format!("A tolerance of {} or tighter would likely tell.", tolerance_text(t))
            } else {
                none.into()
            }
        }
        Setting::Capped { steps, order, max } => match more_steps(steps, order, ratio, max) {
            Some(k) => format!(
                "{} fixed steps per revolution or more, or an initial step (h_init) of {} or smaller, would likely tell (this method never steps above h_init: a tighter tolerance alone may take the same steps).",
                nice_above(k),
                tolerance_text(nice_below(TAU / k))
            ),
            None => none.into(),
        },
        Setting::Steps { steps, order, max } => match more_steps(steps, order, ratio, max) {
            Some(k) => format!("{} steps per revolution or more would likely tell.", nice_above(k)),
            None => none.into(),
        },
    }
}

/// The steps per revolution that shrink an error `ratio` times too large by at least the
/// factor of halving the step, `steps` now, at a method's `order`; None above `max`.
fn more_steps(steps: u64, order: u32, ratio: f64, max: u64) -> Option<f64> {
    let k = (steps as f64 * ratio.max(2f64.powi(order as i32)).powf(1.0 / order.max(1) as f64)).ceil();
    (k.is_finite() && k <= max as f64).then_some(k)
}
/// The largest of 1, 2, 5 × 10^k at or below `x`.
fn nice_below(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 0.0;
    }
    let p = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0].into_iter().map(|m| m * p).find(|&v| v <= x * (1.0 + 1e-12)).unwrap_or(p)
}

/// `k` rounded up to two significant figures.
fn nice_above(k: f64) -> u64 {
    let p = 10f64.powf((k.log10().floor() - 1.0).max(0.0));
    ((k / p).ceil() * p) as u64
}

/// A tolerance as a user types it: 1e-6, 2e-7.
fn tolerance_text(t: f64) -> String {
    let e = t.log10().floor() as i32;
    let m = (t / 10f64.powi(e)).round() as i32;
    if m == 1 {
        format!("1e{e}")
    } else {
        format!("{m}e{e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(damping: f64) -> Mode {
        Mode {
            damping,
            error: None,
            frequency: 0.4,
            per_rev: 1.4,
            damping_ratio: -damping / 1.4,
            dof: "lag",
            flap_share: 0.0,
            inflow_share: 0.0,
            pair: true,
            multiplier: crate::floquet::spectrum::C64 { re: 0.0, im: 1.0 },
            shape: Vec::new(),
            vector: None,
            name: "lag".into(),
            multiblade: Default::default(),
            fixed_frame_frequency: None,
            passage_multiplier: None,
            passage_frequency: None,
        }
    }

    fn err(integration: f64) -> ModeError {
        ModeError { integration, fixed: 0.0 }
    }

    const TOL: Setting = Setting::Tol { tol: 1e-2, min: 1e-14 };

    #[test]
    fn a_sign_counts_only_beyond_its_estimate() {
        let modes = [mode(0.001), mode(-0.3)];
        let v = verdict(&modes, Some((&[err(0.0319), err(0.004)], TOL))).unwrap();
        assert_eq!((v.status, v.mode), ("cannot-tell", 1));
        // 0.0319 / (0.001 / 2) = 63.8 → tol/63.8 = 1.57e-4 → the 1-2-5 value below: 1e-4.
        assert_eq!(v.would_tell.as_deref(), Some("A tolerance of 1e-4 or tighter would likely tell."));
        let v = verdict(&modes, Some((&[err(1e-4), err(1e-4)], TOL))).unwrap();
        assert_eq!((v.status, v.unstable_modes), ("unstable", 1));
        let v = verdict(&[mode(-0.004), mode(-0.3)], Some((&[err(1e-4), err(1e-4)], TOL))).unwrap();
        assert!(v.stable && v.status == "stable" && v.damping_error == Some(1e-4));
    }

    #[test]
    fn the_mode_named_is_the_one_that_decides() {
        // The least damped is undecided (0.02 ± 0.1) but another surely grows (0.01 ± 0.001).
        let modes = [mode(0.02), mode(0.01)];
        let v = verdict(&modes, Some((&[err(0.1), err(0.001)], TOL))).unwrap();
        assert_eq!((v.status, v.mode, v.unstable_modes), ("unstable", 2, 1));
        assert!(v.sentence.contains("The surest to grow is"), "{}", v.sentence);
        // Both decay, but the second's estimate reaches zero: cannot tell, about the second.
        let v = verdict(&[mode(-0.01), mode(-0.02)], Some((&[err(0.001), err(0.05)], TOL))).unwrap();
        assert_eq!((v.status, v.mode), ("cannot-tell", 2));
    }

    #[test]
    fn advice_for_steps_and_when_nothing_would_tell() {
        let steps = Setting::Steps { steps: 16, order: 4, max: 10_000_000 };
        // 0.01 / 0.0005 = 20 → 16 · 20^(1/4) = 33.8 → 34 steps.
        let v = verdict(&[mode(0.001)], Some((&[err(0.01)], steps))).unwrap();
        assert_eq!(v.would_tell.as_deref(), Some("34 steps per revolution or more would likely tell."));
        // The trim's bound alone exceeds half the damping: no setting of the method helps.
        let v = verdict(&[mode(0.001)], Some((&[ModeError { integration: 1e-3, fixed: 6e-4 }], TOL))).unwrap();
        assert!(v.would_tell.unwrap().starts_with("No setting of this method"));
        // A capped method at 32 steps: 20 → 32 · 20^(1/4) = 67.7 → 68 steps; 2π/68 = 0.092 → 5e-2.
        let capped = Setting::Capped { steps: 32, order: 4, max: 10_000_000 };
        let v = verdict(&[mode(0.001)], Some((&[err(0.01)], capped))).unwrap();
        assert!(v.would_tell.as_deref().unwrap().starts_with("68 fixed steps per revolution or more, or an initial step (h_init) of 5e-2 or smaller"), "{:?}", v.would_tell);
        // The advice never passes the smallest tolerance.
        let v = verdict(&[mode(1e-15)], Some((&[err(1e-6)], Setting::Tol { tol: 1e-8, min: 1e-14 }))).unwrap();
        assert!(v.would_tell.unwrap().starts_with("No setting"));
    }
}
