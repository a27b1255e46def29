//! Classic fourth-order Runge-Kutta with fixed steps h = (t1 − t0)/K.
//!
//! Kutta (1901); tableau c = (0, ½, ½, 1), b = (1/6, 1/3, 1/3, 1/6). Reads
//! `Options::fixed_steps` (K, required); four evaluations per step, through the shared fixed-step
//! mode of [`crate::integrators::rk::erk`], the fourth stage at the grid point the step ends on. The last step
//! is taken to `t1` itself, so the end point carries no accumulated rounding of t. The
//! statistics' last step is its size |h|, as for every method.

use crate::integrators::rk::erk::{self, Comb, ErrorEstimate, Frac, Stage, Sum, Tableau};
use crate::integrators::{IntegrationError, Integrator, MethodInfo, OdeSystem, Options, Stats};

pub const INFO: MethodInfo = MethodInfo {
    name: "rk4",
    family: "Runge-Kutta (one-step), fixed step",
    order: "4",
    convergence_order: 4,
    adaptive: false,
    linear_only: false,
    source: "W. Kutta, Z. Math. Phys. 46 (1901) 435-453; Hairer, Norsett & Wanner, Solving ODEs I, II.1",
    reads: &[crate::integrators::Opt::FixedSteps],
};

/// The classic tableau, each stage argument y + (h/2)·k_j or y + h·k3 and the new value
/// y + (h/6)·((k1 + 2(k2 + k3)) + k4), the textbook's rounding.
pub const TABLEAU: Tableau = Tableau {
    rows: &[
        Stage { c: Frac::real(0.5), arg: Comb { h: Frac::real(0.5), sum: Sum::Stage(0) } },
        Stage { c: Frac::real(0.5), arg: Comb { h: Frac::real(0.5), sum: Sum::Stage(1) } },
        Stage { c: Frac::ONE, arg: Comb { h: Frac::ONE, sum: Sum::Stage(2) } },
    ],
    b: Comb { h: Frac { p: 1.0, q: 6.0 }, sum: Sum::Grouped { w: &[1.0, 2.0, 2.0, 1.0], eval: weights } },
    error: ErrorEstimate::None,
    order: 4,
    end_stages_at_t1: false,
    fixed_end_at_tn: true,
};

fn weights(k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let (k0, k1, k2, k3) = (&k[0][..n], &k[1][..n], &k[2][..n], &k[3][..n]);
    for i in 0..n {
        out[i] = k0[i] + 2.0 * (k1[i] + k2[i]) + k3[i];
    }
}

/// Classic RK4 (fixed step).
pub struct Rk4;

impl Integrator for Rk4 {
    fn integrate<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        opts: &Options,
    ) -> Result<Stats, IntegrationError> {
        let k = crate::integrators::required_steps(opts, "rk4")?;
        erk::fixed(&TABLEAU, sys, k, t0, t1, y, opts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records the times f is evaluated at.
    struct Times(Vec<f64>);
    impl OdeSystem for Times {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) {
            self.0.push(t);
            dy[0] = 1.0;
        }
    }

    /// The fourth stage is evaluated at the grid point itself (t1 on the last step), not
    /// at t + (t1 − t), which rounds differently here.
    #[test]
    fn last_stage_at_the_grid_point() {
        let (t0, t1) = (-6.73, 2.18);
        assert_ne!(t0 + (t1 - t0), t1, "the case must tell the two apart");
        let mut sys = Times(vec![]);
        let mut y = [0.0];
        let st = Rk4.integrate(&mut sys, t0, t1, &mut y, &Options { fixed_steps: Some(1), ..Options::default() }).unwrap();
        assert_eq!(st.rhs_evaluations, 4);
        assert_eq!(sys.0, vec![t0, t0 + 0.5 * (t1 - t0), t0 + 0.5 * (t1 - t0), t1]);
        assert_eq!(y[0], t1 - t0);
    }
}
