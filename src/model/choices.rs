//! The parameters chosen by name from a list (the inflow model, docs/inflow.md), in the same
//! catalogue as the numbers of [`super::params`]: the CLI flag is `--long`, the request and
//! URL key `name`.

use super::inflow::{InflowKind, InflowMass, InflowMassflow};
use crate::base::named::Named;
use serde::Serialize;

/// A parameter chosen by name from a list (the inflow model, docs/inflow.md), in the same
/// table as the numbers: the CLI flag is `--long`, the request and URL key `name`.
#[derive(Clone, Debug, Serialize)]
pub struct ChoiceDef {
    pub name: &'static str,
    pub long: &'static str,
    pub meaning: &'static str,
    pub default: &'static str,
    pub values: Vec<&'static str>,
}

/// The chosen-by-name parameters, in display order. Their defaults are the paper's
/// uncoupled rotor, so a request or link that does not name them is unchanged.
pub fn choices() -> Vec<ChoiceDef> {
    fn def<T: Named + Default>(name: &'static str, long: &'static str, meaning: &'static str) -> ChoiceDef {
        ChoiceDef { name, long, meaning, default: T::default().name(), values: T::ALL.iter().map(|v| v.1).collect() }
    }
    vec![
        def::<InflowKind>("inflow", "inflow", "blades coupled by 3-state Pitt-Peters inflow: none (uniform inflow), dynamic (N = 4n + 3) or quasi-steady (M = 0); n ≥ 3"),
        def::<InflowMass>("inflow_mass", "inflow-mass", "apparent mass of the ν0 state: impermeable-disc 8/(3π) or pitt-peters 128/(75π)"),
        def::<InflowMassflow>("inflow_massflow", "inflow-massflow", "mass-flow parameter: v (one V for the three states) or ha-quang (diag(V_T, V, V))"),
    ]
}

/// A chosen-by-name parameter by short or long name.
pub fn find_choice(name: &str) -> Option<ChoiceDef> {
    let norm = name.replace('_', "-");
    choices().into_iter().find(|d| d.name == name || d.long == norm)
}

