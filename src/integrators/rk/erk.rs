//! Explicit Runge-Kutta pairs as data: a [`Tableau`] (stage rows, weights, the error
//! estimate, order), a step controller (a [`Control`]: [`Hairer`] for DOPRI5 and DOP853,
//! RKF45's and DVERK's in their files) and one driver ([`integrate`]) that owns the stage
//! kernel, accept/reject, the work bounds, NaN detection and statistics. A new pair is a
//! tableau and a controller choice, not a new loop.
//!
//! Each row keeps its package's arithmetic, so a port stays bit-identical to its package's
//! rounding: a stage argument is y + (h·p/q)·Σ with the factor p/q and the sum as the
//! package writes them: real coefficients in stage order (Hairer's codes), integer
//! numerators over a common divisor in stage order (DVERK), or the package's own grouping
//! of integer terms (RKF45's FEHL, the classic RK4). Stage times are t + h·p/q likewise.
//!
//! `Options::fixed_steps = Some(K)`: K steps of (t1 − t0)/K of the propagated formula with
//! the control off, through the fixed-step mode the packages share (`run_fixed_steps`).

use crate::integrators::{check_budget, initial_step, run_fixed_steps, IntegrationError, OdeSystem, Options, StartNorm, Stats};

/// A factor p/q, applied to h as (h·p)/q: the rounding of `3.0*h/32.0` or `h/2197.0` in
/// the Fortran, and of `c*h` when q = 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frac {
    pub p: f64,
    pub q: f64,
}

impl Frac {
    pub const ONE: Frac = Frac { p: 1.0, q: 1.0 };
    /// p/1.
    pub const fn real(p: f64) -> Frac {
        Frac { p, q: 1.0 }
    }
    #[inline]
    fn of(self, h: f64) -> f64 {
        h * self.p / self.q
    }
}

/// How a row sums the stages k_1, k_2, …
#[derive(Clone, Copy, Debug)]
pub enum Sum {
    /// One stage itself (no multiplication): y + (h·p/q)·k_j.
    Stage(usize),
    /// Σ_j w_j k_j in stage order from 0.0, zero weights skipped (Hairer's loops; at most
    /// 12 nonzero).
    Seq(&'static [f64]),
    /// Σ_j w_j k_j in stage order from 0.0 over every weight, zeros included (DVERK's
    /// loops: a non-finite stage reaches the sum even where its weight is zero).
    All(&'static [f64]),
    /// w_1 k_1 + w_2 k_2 + … written out as one expression, every weight (DHPCG's lines).
    Terms(&'static [f64]),
    /// The package's grouping of the same terms: `eval(k, out)` writes out_i; `w` are the
    /// weights it sums, in stage order (the data its tests check the grouping against).
    Grouped { w: &'static [f64], eval: fn(&[Vec<f64>], &mut [f64]) },
}

impl Sum {
    /// The weights in stage order (a one for [`Sum::Stage`]).
    pub fn weights(&self) -> Vec<f64> {
        match *self {
            Sum::Stage(j) => {
                let mut w = vec![0.0; j + 1];
                w[j] = 1.0;
                w
            }
            Sum::Seq(w) | Sum::All(w) | Sum::Terms(w) | Sum::Grouped { w, .. } => w.to_vec(),
        }
    }

    /// How a sum of weights adds its terms: (skip zero weights, start from 0.0).
    fn order(&self) -> (bool, bool) {
        match self {
            Sum::Seq(_) => (true, true),
            Sum::All(_) => (false, true),
            _ => (false, false),
        }
    }

    /// out = y + f·Σ over the stages `k` (`acc` is scratch for a sum). The loops run over
    /// zipped slices, so they vectorise.
    #[inline]
    fn combine(&self, k: &[Vec<f64>], y: &[f64], f: f64, acc: &mut [f64], out: &mut [f64]) {
        let sum: &[f64] = match *self {
            Sum::Stage(j) => &k[j],
            Sum::Seq(w) | Sum::All(w) | Sum::Terms(w) => return seq(w, self.order(), k, Some((y, f)), out),
            Sum::Grouped { eval, .. } => {
                eval(k, acc);
                acc
            }
        };
        for ((o, &yi), &si) in out.iter_mut().zip(y).zip(sum) {
            *o = yi + f * si;
        }
    }

    /// out = Σ itself (an error estimate's difference).
    fn total(&self, k: &[Vec<f64>], out: &mut [f64]) {
        match *self {
            Sum::Stage(j) => out.copy_from_slice(&k[j]),
            Sum::Seq(w) | Sum::All(w) | Sum::Terms(w) => seq(w, self.order(), k, None, out),
            Sum::Grouped { eval, .. } => eval(k, out),
        }
    }
}

/// out_i = (y_i + f·) Σ_j w_j k_j,i in stage order (`order` = (skip zero weights, start
/// from 0.0), see [`Sum`]): the terms gathered, then one fused pass over the components for
/// their count, so each component sees the same operations as the package's loop or
/// expression and the pass vectorises.
#[inline]
fn seq(w: &[f64], order: (bool, bool), k: &[Vec<f64>], base: Option<(&[f64], f64)>, out: &mut [f64]) {
    const MAX: usize = 12;
    let n = out.len();
    let (skip, zero) = order;
    let mut a = [0.0; MAX];
    let mut ks: [&[f64]; MAX] = [&[]; MAX];
    let mut m = 0;
    for (j, &wj) in w.iter().enumerate() {
        if !(skip && wj == 0.0) {
            a[m] = wj;
            ks[m] = &k[j][..n];
            m += 1;
        }
    }
    macro_rules! fuse {
        ($($m:literal)*) => {
            match (m, zero) {
                (0, _) => fused::<0, true>(&a, &ks, base, out),
                $(($m, true) => fused::<$m, true>(&a, &ks, base, out),
                ($m, false) => fused::<$m, false>(&a, &ks, base, out),)*
                _ => unreachable!("a row of more than 12 terms"),
            }
        };
    }
    fuse!(1 2 3 4 5 6 7 8 9 10 11 12)
}

/// out_i = y_i + f·S_i with `base` = (y, f), or S_i itself, where S_i = 0.0 + a_0·k_0,i
/// + … + a_(M−1)·k_(M−1),i (Z) or a_0·k_0,i + … (not Z); M known at compile time.
#[inline]
fn fused<const M: usize, const Z: bool>(a: &[f64], ks: &[&[f64]], base: Option<(&[f64], f64)>, out: &mut [f64]) {
    let n = out.len();
    let a: [f64; M] = std::array::from_fn(|t| a[t]);
    let ks: [&[f64]; M] = std::array::from_fn(|t| &ks[t][..n]);
    let sum = |i: usize| {
        if M == 0 {
            return 0.0;
        }
        let (mut s, first) = if Z { (0.0, 0) } else { (a[0] * ks[0][i], 1) };
        for t in first..M {
            s += a[t] * ks[t][i];
        }
        s
    };
    match base {
        Some((y, f)) => {
            let y = &y[..n];
            for (i, o) in out.iter_mut().enumerate() {
                *o = y[i] + f * sum(i);
            }
        }
        None => {
            for (i, o) in out.iter_mut().enumerate() {
                *o = sum(i);
            }
        }
    }
}

/// y + (h·p/q)·Σ: a stage argument or the propagated value.
#[derive(Clone, Copy, Debug)]
pub struct Comb {
    pub h: Frac,
    pub sum: Sum,
}

impl Comb {
    /// h·Σ_j a_j k_j with real coefficients (Hairer's rows).
    pub const fn real(a: &'static [f64]) -> Comb {
        Comb { h: Frac::ONE, sum: Sum::Seq(a) }
    }
}

/// One stage after the first: its time t + h·c (c = 1: the step's end) and its argument.
#[derive(Clone, Copy, Debug)]
pub struct Stage {
    pub c: Frac,
    pub arg: Comb,
}

impl Stage {
    /// A Hairer row: time t + c·h, argument y + h·Σ a_j k_j; a single coefficient is
    /// y + (h·a)·k₁, the rounding of the second stage in DOPRI5's and DOP853's codes.
    pub const fn real(c: f64, a: &'static [f64]) -> Stage {
        let arg = if a.len() == 1 { Comb { h: Frac::real(a[0]), sum: Sum::Stage(0) } } else { Comb::real(a) };
        Stage { c: Frac::real(c), arg }
    }
}

/// How a pair estimates its local error.
#[derive(Clone, Copy, Debug)]
pub enum ErrorEstimate {
    /// The difference of the embedded pair: d_i = Σ_j e_j k_j,i (the last stage being the
    /// slope at the new point when `new_slope`), the weights' common divisor `q`; the
    /// controller's norm turns d into the error it tests.
    Embedded { e: Sum, q: f64, new_slope: bool },
    /// DOP853's combination of a 5th-order difference (weights `er` on the stages) and a
    /// 3rd-order one (b against `bhh` on stages 1, 9 and 12):
    /// err = |h|·err5/√(N·(err5 + 0.01·err3)).
    Dop853 { er: &'static [f64], bhh: [f64; 3] },
    /// None: fixed steps only.
    None,
}

/// An explicit Runge-Kutta pair: its stages after the first, f(t, y), as `rows`, the
/// propagated value `b`, the error estimate, and the order of the propagated solution (also
/// Hairer's HINIT order for the starting step).
#[derive(Clone, Copy, Debug)]
pub struct Tableau {
    pub rows: &'static [Stage],
    pub b: Comb,
    pub error: ErrorEstimate,
    pub order: u32,
    /// On the last step, evaluate the stages at c = 1 at t1 itself (DOPRI5's port) rather
    /// than at t + h.
    pub end_stages_at_t1: bool,
    /// At fixed steps, evaluate the stages at c = 1 at the grid point the step ends on
    /// (t1 on the last step: RK4's port) rather than at t + h.
    pub fixed_end_at_tn: bool,
}

impl Tableau {
    /// The number of stages: the first, f(t, y), and one per row.
    pub const fn stages(&self) -> usize {
        self.rows.len() + 1
    }

    /// Row r (0-based, r = 0 the first stage) of the stage matrix as real numbers, and b,
    /// c: the coefficients its tests check against the order conditions.
    pub fn real_a(&self, r: usize) -> Vec<f64> {
        if r == 0 {
            return vec![];
        }
        let row = &self.rows[r - 1].arg;
        row.sum.weights().iter().map(|w| row.h.p * w / row.h.q).collect()
    }
    pub fn real_b(&self) -> Vec<f64> {
        self.b.sum.weights().iter().map(|w| self.b.h.p * w / self.b.h.q).collect()
    }
    pub fn real_c(&self) -> Vec<f64> {
        std::iter::once(0.0).chain(self.rows.iter().map(|r| r.c.p / r.c.q)).collect()
    }
}

/// One attempted step, as the controller sets it: the signed step of the stages, the time
/// it ends at, and whether it is the last.
#[derive(Clone, Copy, Debug)]
pub struct Attempt {
    pub hs: f64,
    pub tnew: f64,
    pub last: bool,
}

/// A package's step-size control: its start, how it lands on t1, its error norm, its
/// accept test and its rules after an accepted or a rejected step. The driver
/// ([`integrate`]) calls `start` once, then per attempt `attempt`, `error`, `passes` and
/// `accepted` or `rejected`.
pub trait Control {
    /// True when the slope at a step's end is evaluated as soon as the step is accepted,
    /// the last one included (Hairer's codes, RKF45); false when it is evaluated at the start
    /// of the next step, after the work-bound check, and never after the last (DVERK).
    const SLOPE_ON_ACCEPT: bool = true;

    /// The options' checks made before any evaluation.
    fn check(&self, _opts: &Options) -> Result<(), IntegrationError> {
        Ok(())
    }

    /// Choose the first step; `w.k[0]` holds f(t0, y) when `SLOPE_ON_ACCEPT`.
    #[allow(clippy::too_many_arguments)]
    fn start<S: OdeSystem + ?Sized>(
        &mut self,
        tab: &Tableau,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &[f64],
        w: &mut Work,
        opts: &Options,
        stats: &mut Stats,
    ) -> Result<(), IntegrationError>;

    /// The next attempt from (t, y); `retry` after a rejection.
    fn attempt(&mut self, t: f64, y: &[f64], retry: bool, opts: &Options) -> Result<Attempt, IntegrationError>;

    /// The error of the attempt just computed (`w.ynew`, and the difference in `w.d` when
    /// the tableau has an embedded pair).
    fn error(&mut self, tab: &Tableau, w: &Work, y: &[f64], at: &Attempt, t: f64, stats: &Stats) -> Result<f64, IntegrationError>;

    /// The package's accept test.
    fn passes(&self, err: f64) -> bool {
        err <= 1.0
    }

    /// After an accepted step: the step size booked in the statistics; sets the next step.
    fn accepted(&mut self, err: f64) -> f64;

    /// After a rejected step from t: the retry's step, or the package's stop.
    fn rejected(&mut self, err: f64, t: f64, opts: &Options) -> Result<(), IntegrationError>;
}

/// Hairer's step-size control (DOPRI5, DOP853; HNW I, II.4 and II.10): err in the RMS norm
/// of h·d_i/sk_i with sk_i = atol + rtol·max(|y_i|, |y_new,i|) (or DOP853's estimate);
/// fac = err^expo / facold^β / safe clipped to [1/fac_max, 1/fac_min], h_new = h/fac, no
/// growth right after a rejection, after a rejection h_new = h / min(1/fac_min,
/// err^expo/safe); h ≤ hmax = min(h_max, |t1 − t0|); the step that would pass t1
/// (t + 1.01h beyond it) is shortened to end on it; stop when h < h_min or
/// 0.1|h| ≤ u|t| (IDID = −3). β = 0 is the plain controller, β > 0 Gustafsson's PI (Lund)
/// form. Starting step: `h_init`, else HINIT.
#[derive(Clone, Copy, Debug)]
pub struct HairerControl {
    pub safe: f64,
    pub beta: f64,
    /// Smallest and largest step ratio h_new/h (DOPRI5: 0.2 and 10; DOP853: 0.333 and 6).
    pub fac_min: f64,
    pub fac_max: f64,
    /// The exponent of err (DOPRI5: 1/5 − 0.75β; DOP853: 1/8 − 0.2β).
    pub expo: f64,
}

/// A [`HairerControl`] in a run.
pub struct Hairer {
    c: HairerControl,
    rule: &'static str,
    facold: f64,
    rejected_last: bool,
    h: f64,
    hmax: f64,
    dir: f64,
    t1: f64,
    last: bool,
    tol: (f64, f64),
}

impl Hairer {
    /// `rule` is the method's "step too small" rule for the message.
    pub fn new(c: HairerControl, rule: &'static str) -> Self {
        Hairer {
            c,
            rule,
            facold: 1e-4,
            rejected_last: false,
            h: 0.0,
            hmax: 0.0,
            dir: 1.0,
            t1: 0.0,
            last: false,
            tol: (0.0, 0.0),
        }
    }
}

impl Control for Hairer {
    fn check(&self, opts: &Options) -> Result<(), IntegrationError> {
        if !(opts.rtol > 0.0 || opts.atol > 0.0) {
            return Err(IntegrationError::InvalidOption("rtol or atol must be positive".into()));
        }
        Ok(())
    }

    fn start<S: OdeSystem + ?Sized>(
        &mut self,
        tab: &Tableau,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &[f64],
        w: &mut Work,
        opts: &Options,
        stats: &mut Stats,
    ) -> Result<(), IntegrationError> {
        self.dir = (t1 - t0).signum();
        self.t1 = t1;
        self.tol = (opts.atol, opts.rtol);
        self.hmax = opts.h_max.min((t1 - t0).abs());
        self.h = match opts.h_init {
            Some(h) if h > 0.0 => h.min(self.hmax),
            _ => {
                let (k0, rest) = w.k.split_at_mut(1);
                let how = StartNorm::Hairer { iord: tab.order as i32 };
                initial_step(sys, t0, y, &k0[0], self.dir, how, opts, &mut w.yt, &mut rest[0], stats).min(self.hmax)
            }
        };
        Ok(())
    }

    fn attempt(&mut self, t: f64, _y: &[f64], _retry: bool, opts: &Options) -> Result<Attempt, IntegrationError> {
        let (h, dir, t1) = (self.h, self.dir, self.t1);
        if h < opts.h_min || 0.1 * h.abs() <= f64::EPSILON * t.abs() {
            return Err(IntegrationError::StepTooSmall { t, h, rule: self.rule });
        }
        if (t + 1.01 * dir * h - t1) * dir > 0.0 {
            self.h = (t1 - t).abs();
            self.last = true;
        }
        let hs = if self.last { t1 - t } else { dir * self.h };
        Ok(Attempt { hs, tnew: if self.last { t1 } else { t + hs }, last: self.last })
    }

    fn error(&mut self, tab: &Tableau, w: &Work, y: &[f64], at: &Attempt, _t: f64, _stats: &Stats) -> Result<f64, IntegrationError> {
        let n = y.len();
        let (atol, rtol) = self.tol;
        let sk = |i: usize| atol + rtol * y[i].abs().max(w.ynew[i].abs());
        let h = at.hs;
        Ok(match tab.error {
            ErrorEstimate::Embedded { q, .. } => {
                let mut err = 0.0;
                for i in 0..n {
                    let v = h * (w.d[i] / q) / sk(i);
                    err += v * v;
                }
                (err / n as f64).sqrt()
            }
            ErrorEstimate::Dop853 { bhh, .. } => {
                let s = tab.stages();
                let (mut err5, mut err3) = (0.0, 0.0);
                for i in 0..n {
                    let (e5, inc) = (w.d[i], w.d3[i]);
                    let e3 = inc - bhh[0] * w.k[0][i] - bhh[1] * w.k[8][i] - bhh[2] * w.k[s - 1][i];
                    let sc = sk(i);
                    err5 += (e5 / sc) * (e5 / sc);
                    err3 += (e3 / sc) * (e3 / sc);
                }
                let mut deno = err5 + 0.01 * err3;
                if deno <= 0.0 {
                    deno = 1.0;
                }
                h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt()
            }
            ErrorEstimate::None => 0.0,
        })
    }

    fn accepted(&mut self, err: f64) -> f64 {
        let h = self.h;
        let (facc1, facc2) = (1.0 / self.c.fac_min, 1.0 / self.c.fac_max);
        let fac11 = err.powf(self.c.expo);
        let fac = (fac11 / self.facold.powf(self.c.beta) / self.c.safe).clamp(facc2, facc1);
        self.facold = err.max(1e-4);
        let mut hnew = (h / fac).min(self.hmax);
        if self.rejected_last {
            hnew = hnew.min(h);
        }
        self.rejected_last = false;
        self.h = hnew;
        h
    }

    fn rejected(&mut self, err: f64, _t: f64, _opts: &Options) -> Result<(), IntegrationError> {
        self.rejected_last = true;
        self.last = false;
        self.h /= (1.0 / self.c.fac_min).min(err.powf(self.c.expo) / self.c.safe);
        Ok(())
    }
}

/// Work space of the stage kernel, allocated once per call: the stages (and the slope at
/// the new point), a stage argument, the new value, the error estimate's sums (`d`, and
/// DOP853's propagated increment `d3`) and a scratch row.
pub struct Work {
    pub(crate) k: Vec<Vec<f64>>,
    pub(crate) yt: Vec<f64>,
    pub(crate) ynew: Vec<f64>,
    pub(crate) d: Vec<f64>,
    pub(crate) d3: Vec<f64>,
    acc: Vec<f64>,
}

impl Work {
    /// Buffers for `tab` on n components; the error sums and the scratch row only when the
    /// tableau uses them.
    pub fn new(tab: &Tableau, n: usize) -> Self {
        let grouped = tab.rows.iter().map(|r| r.arg.sum).chain([tab.b.sum]).any(|s| matches!(s, Sum::Grouped { .. }));
        let sized = |used: bool| if used { vec![0.0; n] } else { Vec::new() };
        Work {
            k: (0..=tab.stages()).map(|_| vec![0.0; n]).collect(),
            yt: vec![0.0; n],
            ynew: vec![0.0; n],
            d: sized(!matches!(tab.error, ErrorEstimate::None)),
            d3: sized(matches!(tab.error, ErrorEstimate::Dop853 { .. })),
            acc: sized(grouped),
        }
    }

    /// Stages 2..s from (t, y) with k[0] = f(t, y), then y_new = y + (h·p/q)·Σ b; `tend`
    /// is the time of the stages at c = 1. s − 1 evaluations.
    pub fn stages<S: OdeSystem + ?Sized>(&mut self, tab: &Tableau, sys: &mut S, t: f64, h: f64, tend: f64, y: &[f64]) {
        for (r, row) in tab.rows.iter().enumerate() {
            row.arg.sum.combine(&self.k, y, row.arg.h.of(h), &mut self.acc, &mut self.yt);
            let tr = if row.c == Frac::ONE { tend } else { t + row.c.of(h) };
            sys.rhs(tr, &self.yt, &mut self.k[r + 1]);
        }
        tab.b.sum.combine(&self.k, y, tab.b.h.of(h), &mut self.acc, &mut self.ynew);
    }

    /// The error estimate's sums of the stages: the embedded difference into `d`, or DOP853's
    /// fifth-order difference into `d` and the propagated increment Σ b_j k_j into `d3`
    /// (every stage, zero weights included, in stage order).
    fn differences(&mut self, tab: &Tableau) {
        match tab.error {
            ErrorEstimate::Embedded { e, .. } => e.total(&self.k, &mut self.d),
            ErrorEstimate::Dop853 { er, .. } => {
                let Sum::Seq(b) = tab.b.sum else { unreachable!("DOP853's weights are real coefficients") };
                for (w, out) in [(er, &mut self.d), (b, &mut self.d3)] {
                    out.fill(0.0);
                    for (j, &a) in w.iter().enumerate() {
                        for (o, &kj) in out.iter_mut().zip(&self.k[j]) {
                            *o += a * kj;
                        }
                    }
                }
            }
            ErrorEstimate::None => {}
        }
    }

    /// The stages' value y_new after [`Work::stages`].
    pub fn ynew(&self) -> &[f64] {
        &self.ynew
    }

    /// The first stage's slot, f(t, y), to be set before [`Work::stages`].
    pub fn k0_mut(&mut self) -> &mut [f64] {
        &mut self.k[0]
    }
}

/// K fixed steps of `tab`'s propagated formula from t0 to t1 (the control off).
pub fn fixed<S: OdeSystem + ?Sized>(
    tab: &Tableau,
    sys: &mut S,
    k: u64,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    opts: &Options,
) -> Result<Stats, IntegrationError> {
    let mut stats = Stats { last_order: tab.order, ..Stats::default() };
    let mut w = Work::new(tab, y.len());
    run_fixed_steps(k, t0, t1, y, opts, &mut stats, |t, h, tn, y| {
        sys.rhs(t, y, &mut w.k[0]);
        w.stages(tab, sys, t, h, if tab.fixed_end_at_tn { tn } else { t + h }, y);
        y.copy_from_slice(&w.ynew);
        tab.stages() as u64
    })?;
    Ok(stats)
}

/// Integrate y' = f(t, y) from t0 to t1 with the pair `tab` under the control `ctl`
/// (fixed steps when `Options::fixed_steps` is set).
pub fn integrate<S: OdeSystem + ?Sized, C: Control>(
    tab: &Tableau,
    ctl: &mut C,
    sys: &mut S,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    opts: &Options,
) -> Result<Stats, IntegrationError> {
    if t1 == t0 {
        return Ok(Stats { last_order: tab.order, ..Stats::default() });
    }
    if let Some(k) = crate::integrators::optional_steps(opts)? {
        return fixed(tab, sys, k, t0, t1, y, opts);
    }
    let n = y.len();
    let s = tab.stages();
    let mut stats = Stats { last_order: tab.order, ..Stats::default() };
    ctl.check(opts)?;
    let mut w = Work::new(tab, n);
    let mut t = t0;
    // The slope at a step's start: evaluated now and on acceptance, or (DVERK) after the
    // work-bound check of the step it starts.
    let deferred = !C::SLOPE_ON_ACCEPT;
    if !deferred {
        sys.rhs(t, y, &mut w.k[0]);
        stats.rhs_evaluations += 1;
    }
    ctl.start(tab, sys, t0, t1, y, &mut w, opts, &mut stats)?;
    let new_slope_in_error = matches!(tab.error, ErrorEstimate::Embedded { new_slope: true, .. });
    let (mut retry, mut pending) = (false, deferred);
    loop {
        check_budget(&stats, opts, t)?;
        if pending {
            sys.rhs(t, y, &mut w.k[0]);
            stats.rhs_evaluations += 1;
            pending = false;
        }
        let at = ctl.attempt(t, y, retry, opts)?;
        let tend = if at.last && tab.end_stages_at_t1 { t1 } else { t + at.hs };
        w.stages(tab, sys, t, at.hs, tend, y);
        stats.rhs_evaluations += (s - 1) as u64;
        if new_slope_in_error {
            sys.rhs(at.tnew, &w.ynew, &mut w.k[s]);
            stats.rhs_evaluations += 1;
        }
        w.differences(tab);
        let err = ctl.error(tab, &w, y, &at, t, &stats)?;
        if !err.is_finite() {
            return Err(IntegrationError::NonFinite { t, step: stats.steps + 1 });
        }
        if ctl.passes(err) {
            let h = ctl.accepted(err);
            t = at.tnew;
            y.copy_from_slice(&w.ynew);
            if new_slope_in_error {
                w.k.swap(0, s);
            } else if deferred {
                pending = true;
            } else {
                sys.rhs(t, y, &mut w.k[s]);
                stats.rhs_evaluations += 1;
                w.k.swap(0, s);
            }
            stats.accepted(t, h, y)?;
            if at.last {
                return Ok(stats);
            }
            retry = false;
        } else {
            stats.rejected += 1;
            ctl.rejected(err, t, opts)?;
            retry = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every tableau on the kernel, with the order its propagated weights have.
    fn tableaux() -> Vec<(&'static str, Tableau)> {
        vec![
            ("dopri5", crate::integrators::rk::dopri5::TABLEAU),
            ("dop853", crate::integrators::rk::dop853::TABLEAU),
            ("rkf45", crate::integrators::rk::rkf45::TABLEAU),
            ("dverk", crate::integrators::rk::dverk::TABLEAU),
            ("rk4", crate::integrators::rk::rk4::TABLEAU),
            ("ralston", crate::integrators::multistep::hamming::RALSTON),
        ]
    }

    /// A grouped sum (a package's own rounding) adds the terms its weights state: on
    /// random stages it agrees with the plain sum of the weights to rounding.
    #[test]
    fn grouped_sums_add_their_weights() {
        let mut seed = 0x9e3779b97f4a7c15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut checked = 0;
        for (name, tab) in tableaux() {
            let n = 7;
            let k: Vec<Vec<f64>> = (0..=tab.stages()).map(|_| (0..n).map(|_| rnd()).collect()).collect();
            let sums = tab.rows.iter().map(|r| r.arg.sum).chain([tab.b.sum]).chain(match tab.error {
                ErrorEstimate::Embedded { e, .. } => Some(e),
                _ => None,
            });
            for sum in sums {
                let Sum::Grouped { w, eval } = sum else { continue };
                let mut out = vec![0.0; n];
                eval(&k, &mut out);
                for i in 0..n {
                    let plain: f64 = w.iter().enumerate().map(|(j, a)| a * k[j][i]).sum();
                    let size: f64 = w.iter().enumerate().map(|(j, a)| (a * k[j][i]).abs()).sum();
                    assert!((out[i] - plain).abs() <= 1e-14 * size, "{name}: {} vs {plain}", out[i]);
                }
                checked += 1;
            }
        }
        assert_eq!(checked, 7, "RKF45: rows 3-6, the fifth-order value and the difference; RK4: the weights");
    }

    /// Rows sum to c, the propagated weights integrate t^(q−1) exactly up to the tableau's
    /// order (the quadrature conditions) and no further, and an embedded difference
    /// vanishes on polynomials below the propagated order: the data each package's rows carry.
    #[test]
    fn rows_sum_to_c_and_weights_have_their_order() {
        for (name, tab) in tableaux() {
            for sum in tab.rows.iter().map(|r| r.arg.sum).chain([tab.b.sum]) {
                if let Sum::Seq(w) = sum {
                    assert!(w.iter().filter(|&&a| a != 0.0).count() <= 12, "{name}: a row the kernel cannot fuse");
                }
            }
            let c = tab.real_c();
            assert_eq!(c.len(), tab.stages(), "{name}");
            for r in 1..tab.stages() {
                let sum: f64 = tab.real_a(r).iter().sum();
                assert!((sum - c[r]).abs() < 1e-14, "{name} row {r}: {sum} vs {}", c[r]);
            }
            let b = tab.real_b();
            for q in 1..=tab.order as i32 {
                let v: f64 = b.iter().enumerate().map(|(j, w)| w * c[j].powi(q - 1)).sum();
                assert!((v - 1.0 / q as f64).abs() < 1e-13, "{name}: b, q = {q}: {v}");
            }
            let q = tab.order as i32 + 1;
            let v: f64 = b.iter().enumerate().map(|(j, w)| w * c[j].powi(q - 1)).sum();
            // One degree more is not integrated exactly: the stated order is the weights' own.
            assert!((v - 1.0 / q as f64).abs() > 1e-6, "{name}: b exact one order beyond {}", tab.order);
            // An embedded difference integrates t^(p−1) to zero up to the lower order
            // (its last weight on the slope at the new point, c = 1, when it uses it).
            if let ErrorEstimate::Embedded { e, q, new_slope } = tab.error {
                let mut ce = c.clone();
                if new_slope {
                    ce.push(1.0);
                }
                let e = e.weights();
                assert_eq!(e.len(), ce.len(), "{name}");
                for p in 1..tab.order as i32 {
                    let v: f64 = e.iter().zip(&ce).map(|(w, cj)| w / q * cj.powi(p - 1)).sum();
                    assert!(v.abs() < 1e-14, "{name}: error weights, p = {p}: {v}");
                }
                let p = tab.order as i32;
                let v: f64 = e.iter().zip(&ce).map(|(w, cj)| w / q * cj.powi(p - 1)).sum();
                assert!(v.abs() > 1e-6, "{name}: the error weights vanish at the higher order too");
            }
        }
    }
}
