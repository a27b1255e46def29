//! The catalogue the page and `floquet-lab catalogue` read: every parameter, choice, preset,
//! method and limit.

use crate::floquet::Scheme;
use crate::integrators::Method;
use crate::model::params::{self};
use crate::model::{choices, presets};
use crate::model::trim::TrimMode;
use crate::model::{EvalMode, Variant};
use crate::base::named::Named;
use serde::Serialize;

use super::config::{
    BLADES_MAX, BUDGET_SECONDS_MAX, BUDGET_SECONDS_MIN, DEFAULT_BUDGET_SECONDS, DEFAULT_MAX_EVALUATIONS, DEFAULT_MAX_STEPS, DEFAULT_METHOD, DEFAULT_PRESET, DEFAULT_STEPS,
    DEFAULT_TOL, FIGURES_MAX, FIGURES_MIN, MAX_EVALUATIONS_LIMIT, MAX_STEPS_LIMIT, STEPS_MAX, TOL_MAX, TOL_MIN,
};

/// Parameter definitions, presets and methods, for forms and listings.
#[derive(Clone, Debug, Serialize)]
pub struct Catalogue {
    pub params: Vec<params::ParamDef>,
    /// The parameters chosen by name (inflow, inflow_mass, inflow_massflow).
    pub choices: Vec<choices::ChoiceDef>,
    pub presets: Vec<presets::Preset>,
    pub methods: Vec<crate::integrators::MethodInfo>,
    pub variants: Vec<&'static str>,
    pub trims: Vec<&'static str>,
    pub schemes: Vec<&'static str>,
    pub evals: Vec<&'static str>,
    pub tol_min: f64,
    pub tol_max: f64,
    pub steps_max: u64,
    pub blades_max: usize,
    /// What an unset field of a request becomes.
    pub defaults: Defaults,
    /// Significant figures a calibration may target.
    pub figures_min: u32,
    pub figures_max: u32,
    /// Bounded-work limits: (min, max, default) of max_steps, max_evaluations, budget_seconds.
    pub max_steps: (u64, u64, u64),
    pub max_evaluations: (u64, u64, u64),
    pub budget_seconds: (f64, f64, f64),
    /// The controls each trim mode finds (the others are taken as given).
    pub trim_unknowns: Vec<(&'static str, Vec<&'static str>)>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Defaults {
    pub preset: &'static str,
    pub method: &'static str,
    pub scheme: &'static str,
    pub eval: &'static str,
    pub tol: f64,
    pub steps: u64,
}

pub fn catalogue() -> Catalogue {
    Catalogue {
        params: params::PARAMS.to_vec(),
        choices: choices::choices(),
        presets: presets::all(),
        methods: Method::ALL.iter().map(|m| m.info()).collect(),
        variants: Variant::ALL.iter().map(|v| v.1).collect(),
        trims: TrimMode::ALL.iter().map(|v| v.1).collect(),
        schemes: Scheme::ALL.iter().map(|v| v.1).collect(),
        evals: EvalMode::ALL.iter().map(|v| v.1).collect(),
        tol_min: TOL_MIN,
        tol_max: TOL_MAX,
        steps_max: STEPS_MAX,
        blades_max: BLADES_MAX,
        defaults: Defaults {
            preset: DEFAULT_PRESET,
            method: DEFAULT_METHOD.name(),
            scheme: Scheme::SinglePass.name(),
            eval: EvalMode::Sparse.name(),
            tol: DEFAULT_TOL,
            steps: DEFAULT_STEPS,
        },
        figures_min: FIGURES_MIN,
        figures_max: FIGURES_MAX,
        max_steps: (1, MAX_STEPS_LIMIT, DEFAULT_MAX_STEPS),
        max_evaluations: (1, MAX_EVALUATIONS_LIMIT, DEFAULT_MAX_EVALUATIONS),
        budget_seconds: (BUDGET_SECONDS_MIN, BUDGET_SECONDS_MAX, DEFAULT_BUDGET_SECONDS),
        trim_unknowns: TrimMode::ALL.iter().map(|(m, n)| (*n, m.unknowns().to_vec())).collect(),
    }
}
