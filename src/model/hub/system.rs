//! The rotor on a moving hub as one linear periodic system: the ground-resonance rotor
//! (the hub translates, nothing else moves) by its own Schur-complement evaluation
//! (plane.rs), every other body (roll, pitch, a fixed body, inflow) by the assembled
//! equations of body.rs. Both follow the same state layout: the blades' states, then the
//! body's coordinates, their rates and the inflow's states.

use super::body::BodyRotor;
use super::linear::Local;
use super::params::HubParams;
use super::plane::PlaneRotor;
use crate::integrators::{LinearOde, Passage};
use crate::model::params::ParamError;

#[derive(Clone, Debug)]
pub enum HubRotor {
    Plane(PlaneRotor),
    Body(BodyRotor),
}

impl HubRotor {
    /// Validate `p`, find the hover equilibrium and linearise about it.
    pub fn new(p: &HubParams) -> Result<HubRotor, ParamError> {
        Ok(if p.plane() { HubRotor::Plane(PlaneRotor::new(p)?) } else { HubRotor::Body(BodyRotor::new(p)?) })
    }

    /// The general assembly for any parameters, the ground-resonance rotor included: a
    /// second evaluation of the same A(ψ) to check the fast one against.
    pub fn assembled(p: &HubParams) -> Result<HubRotor, ParamError> {
        Ok(HubRotor::Body(BodyRotor::new(p)?))
    }

    pub fn params(&self) -> &HubParams {
        match self {
            HubRotor::Plane(r) => r.params(),
            HubRotor::Body(r) => r.params(),
        }
    }

    /// The blades' linearised equations in their own axes, and the equilibrium (β0, ζ0).
    pub fn local(&self) -> &Local {
        match self {
            HubRotor::Plane(r) => r.local(),
            HubRotor::Body(r) => r.local(),
        }
    }

    /// Index of the first state after the blades' (the body's first coordinate).
    pub fn hub_index(&self) -> usize {
        match self {
            HubRotor::Plane(r) => r.hub_index(),
            HubRotor::Body(r) => r.hub_index(),
        }
    }
}

impl LinearOde for HubRotor {
    fn dim(&self) -> usize {
        match self {
            HubRotor::Plane(r) => r.dim(),
            HubRotor::Body(r) => r.dim(),
        }
    }

    fn eval_a(&mut self, psi: f64) {
        match self {
            HubRotor::Plane(r) => r.eval_a(psi),
            HubRotor::Body(r) => r.eval_a(psi),
        }
    }

    fn apply(&self, x: &[f64], y: &mut [f64], m: usize) {
        match self {
            HubRotor::Plane(r) => r.apply(x, y, m),
            HubRotor::Body(r) => r.apply(x, y, m),
        }
    }

    fn dense_a(&self, out: &mut [f64]) {
        match self {
            HubRotor::Plane(r) => r.dense_a(out),
            HubRotor::Body(r) => r.dense_a(out),
        }
    }

    fn a_evaluations(&self) -> u64 {
        match self {
            HubRotor::Plane(r) => r.a_evaluations(),
            HubRotor::Body(r) => r.a_evaluations(),
        }
    }

    fn block_size(&self) -> Option<usize> {
        None
    }

    fn passage(&self) -> Option<Passage> {
        match self {
            HubRotor::Plane(r) => r.passage(),
            HubRotor::Body(r) => r.passage(),
        }
    }
}
