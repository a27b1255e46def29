//! The modes of a rotor on a moving hub, each named from its Floquet solution over one
//! revolution (docs/ground_resonance.md §7), never from Im η: frequencies are known modulo
//! 1/rev in η (§8.4; the regressing lag at 1 − ν = 0.715 shows as ±0.285), and only the
//! eigenvector says which integer to add.
//!
//! **Method.** A mode's solution is x(ψ) = Φ(ψ) v = e^{ηψ} p(ψ) with Φ(2π) v = Λ v and
//! p 2π-periodic. Φ(ψ_j) is integrated at ψ_j = 2πj/M, M = [`SAMPLES`] (DOP853,
//! rtol = atol = 1e-12), and p(ψ_j) = e^{−ηψ_j} Φ(ψ_j) v is turned into fixed-frame
//! coordinates at each sample: per blade degree of freedom the multiblade coordinates
//! (collective, cyclic (jc, js) for j = 1 … ⌊(n − 1)/2⌋, differential for even n, with the
//! blades at ψ_j + 2πk/n; displacements and rates alike) and the body's and the inflow's
//! states as they are (the body's x, y, φ, θ and their rates, the inflow's ν0, νs, νc). Their discrete Fourier transform in ψ gives harmonics h: harmonic h of a fixed-frame
//! coordinate oscillates at Im η + h in the fixed frame, so the fixed-frame frequency is
//! |Im η + h| of the dominant harmonic, and no ±1 has to be guessed. Where multiblade
//! coordinates make A constant (identical blades, n ≥ 3) the solution is one harmonic and this
//! is exactly the constant matrix's eigenvalue; elsewhere (dissimilar blades, n = 2 on an
//! anisotropic support) it is the harmonic carrying the most of the norm below. The
//! rotating (blade-frame) frequency is the same pick on the blades' own states.
//!
//! **Shares.** The norm is an energy: the average over the revolution of
//! Σ m_c |q_c′|² + k_c |q_c|² with each coordinate's own mass and stiffness, the coupling
//! terms left out: a blade's flap and lag have unit inertia and the stiffness ν² of their
//! rotating natural frequency (ν_ζ² = wz² + e S*, ν_β² = p² + e S*), the hub the mass
//! M + n m* and the support stiffness, the body's roll and pitch their inertia with the
//! blades' about the centre of gravity and their springs, the inflow's states weight 1. An energy, because it weighs a lag angle and a hub
//! displacement (in R) by what moving them costs: the state's plain norm calls the coalesced
//! regressing lag and body whirl of the tuned undamped 3-blade rotor 99.9 % lag (the
//! reference cases' labels), this one 0.28 lag regressing / 0.72 body whirl.
//! A stiffness below 10⁻⁶ m (a frequency of 10⁻³/rev) counts as 10⁻⁶ m, so that a
//! rigid-body mode (η = 0, nothing moving) still has a norm. Parseval splits the blades'
//! energy exactly into the multiblade coordinates (n|q0|², (n/2)(|qjc|² +
//! |qjs|²), n|qd|²), and the harmonics split it further, so the shares sum to 1.
//!
//! **Names.** A cyclic pair's harmonic at fixed-frame frequency ω is two circular whirls,
//! (qc + i qs) at +ω and (qc − i qs) at −ω, each with its own energy (|qc ± i qs|² n/4). A
//! whirl at signed fixed-frame frequency Ω < 1 turns slower than the rotor, so its pattern
//! regresses relative to the blades: "regressing" (the lag at 1 − ν, or for ν > 1 backward
//! at ν − 1); Ω ≥ 1 is "advancing" (1 + ν). Cyclic orders j ≥ 2 (n ≥ 5) do not reach the hub
//! and are named "cyclic j". The groups: "lag collective", "lag regressing", "lag
//! advancing", "lag cyclic j", "lag differential" and the same for flap (whose faster whirl
//! is "flap progressing"); the hub "body x" and "body y", or "body whirl" (x and y together)
//! on an isotropic support; "body roll", "body pitch" and "inflow". A mode is named by
//! its largest share, or where that is below [`COUPLED_BELOW`] by its two largest with their
//! shares, "lag regressing 0.55 / body whirl 0.40".
//!
//! * n = 2: only collective and differential exist. The differential drives the hub through
//!   e^{±iψ} (Σ ζ_k sin ψ_k = 2 ζ_d sin ψ), so a differential mode's hub motion sits at its
//!   frequency ± 1; the differential coordinate itself is counted at its own harmonic.
//! * Dissimilar blades: the multiblade coordinates do not decouple and each eigenvector mixes
//!   every multiblade component and several harmonics; the names are then the best
//!   description, not an exact one, and the shares say how mixed the mode is.
//! * A repeated multiplier (identical blades: collective and differential lag, the cyclic
//!   orders j ≥ 2) has an eigenspace, not an eigenvector: within it the vectors are chosen
//!   one at a time, each the one most in one group among those left.
//!
//! **Cost.** One integration of Φ (N columns) over the revolution in M pieces: measured 416 to
//! 1152 evaluations of A against 374 to 638 for a single-pass FTM at the same tolerance
//! (N = 8 … 36), so one to about two and a half FTMs; then one SVD of Φ(2π) − Λ per
//! multiplier and O(N M²) per mode for the transforms (about 1 ms in release for N = 12).
//! Not an inner loop: it allocates.
//!
//! **A sweep's points** ([`point_modes`], the Coleman diagram's) cannot afford that second
//! integration. Where multiblade coordinates make A constant, each fixed-frame coordinate of
//! a mode is one harmonic, q(ψ) = q(0) e^{(η + ih)ψ}, so the state at ψ = 0 and its
//! derivative A(0) v give h (q′/q = η + ih, a whirl qc ± i qs at a time) and the energies at
//! ψ = 0 are the revolution's averages: the same names, shares and fixed-frame frequencies
//! as the sampled route (tests/hub_point_modes.rs). For dissimilar blades, or two blades on
//! an anisotropic support, a coordinate carries several harmonics and the same reading is an
//! approximation: on the reference cases each name's groups agree and the shares to 0.02,
//! the frequencies to rounding except where q(0) is dominated by another harmonic than the
//! revolution's average (Hammond's rotor with one damper out at 20 rad/s: its least damped
//! mode at 0.286 for the sampled 0.714). The eigenvectors come by inverse iteration.

use crate::base::sort::sort_by;
use crate::api::error::ApiError;
use crate::floquet::spectrum::C64;
use crate::integrators::{self, LinearOde, Method, Options};
use crate::model::hub::{rotor_inertia, HubRotor};
use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;
use std::f64::consts::TAU;

type C = Complex<f64>;

/// Samples of the revolution: harmonics −15 … 16 are resolved, and a mode's p(ψ) has almost
/// none beyond a few (the constant cases have one).
pub const SAMPLES: usize = 32;

/// A mode whose largest share is below this is named by its two largest ("coupled").
pub const COUPLED_BELOW: f64 = 0.8;

/// Multipliers closer than this (relative to max(1, |Λ|)) are one repeated multiplier.
const REPEATED: f64 = 1e-8;

/// The smallest stiffness per unit mass in the norm (module docs).
const STIFFNESS_FLOOR: f64 = 1e-6;

/// One mode of a rotor on a moving hub (a complex pair as its member with Im Λ > 0).
#[derive(Clone, Debug, Serialize)]
pub struct HubMode {
    /// Re η, per radian of azimuth (negative is stable).
    pub damping: f64,
    /// η = ln Λ / 2π, Im η ∈ [0, ½].
    pub exponent: C64,
    pub multiplier: C64,
    /// True for a complex-conjugate pair, false for a real multiplier.
    pub pair: bool,
    /// Per rev, ≥ 0: |Im η + h| for the dominant harmonic h of the fixed-frame coordinates.
    pub fixed_frame_frequency: f64,
    /// Per rev, ≥ 0: the same on the blades' own (rotating) states; NaN for a sweep point's
    /// modes ([`point_modes`]).
    pub rotating_frequency: f64,
    /// −Re η / |(Re η, fixed-frame frequency)|: the damping ratio a fixed-frame observer sees.
    pub damping_ratio: f64,
    /// "lag regressing", "body y", or for a coupled mode "lag regressing 0.55 / body y 0.40".
    pub name: String,
    /// Every group's share of the mode's energy (module docs), largest first; they sum to 1.
    pub shares: Vec<(String, f64)>,
    /// |e^{−2πη} Φ(2π) v − v| / |v| with this module's own Φ(2π): near the integration
    /// tolerance when `phi`, the multipliers and the rotor belong together.
    pub defect: f64,
    /// The periodic part's displacements over one revolution, for an animation (None for
    /// the modes of a sweep point, which are found without the samples).
    pub motion: Option<ModeMotion>,
}

/// A mode's periodic part p(ψ) at ψ_j = 2πj/`samples`, j = 0 … samples − 1: per sample each
/// blade's flap (when `flap`) and lag (rad), then the hub's x and y (over R), complex as
/// (re, im) pairs in `values`, scaled so that the largest modulus is 1. The motion itself is
/// Re(e^{ηψ} p(ψ) a) for any complex amplitude a; without the growth, Re(e^{i Im η ψ} p(ψ) a).
#[derive(Clone, Debug, Serialize)]
pub struct ModeMotion {
    pub samples: usize,
    pub blades: usize,
    pub flap: bool,
    pub values: Vec<f64>,
}

/// The word for a cyclic whirl faster than the rotor: the lag's "advancing", the flap's
/// "progressing" (the usual names of the two).
fn forward(dof: &str) -> &'static str {
    if dof == "flap" {
        "progressing"
    } else {
        "advancing"
    }
}

/// Where each coordinate is and how it is weighed.
struct Layout {
    n: usize,
    /// Degrees of freedom per blade (1: lag; 2: flap, lag) and states per blade.
    dofs: usize,
    bs: usize,
    hub: usize,
    /// Whether the body translates (its first two states x, y).
    trans: bool,
    /// Stiffness weight of each degree of freedom's displacement (mass 1).
    stiff: Vec<f64>,
    names: Vec<&'static str>,
    /// The fixed-frame coordinates in the order `fixed_coordinates` writes them.
    atoms: Vec<Atom>,
    groups: Vec<String>,
    /// [dof][j]: the groups of cyclic order j (`cyclic_group`).
    cyclic: Vec<Vec<[usize; 2]>>,
}

/// A fixed-frame coordinate (Scalar) or a cyclic pair (jc, js: two coordinates), with the
/// square root of its weight in the norm.
#[derive(Clone, Copy)]
enum Atom {
    Scalar { group: usize, scale: f64 },
    Pair { dof: usize, j: usize, scale: f64 },
}

impl Layout {
    fn new(rotor: &HubRotor) -> Layout {
        let p = rotor.params();
        let dofs = p.block() / 2;
        let floor = |k: f64, m: f64| k.max(STIFFNESS_FLOOR * m);
        let (nu_b, nu_z) = (p.p * p.p + p.e * p.s_star, p.wz * p.wz + p.e * p.s_star);
        let (stiff, names) = if dofs == 2 { (vec![floor(nu_b, 1.0), floor(nu_z, 1.0)], vec!["flap", "lag"]) } else { (vec![floor(nu_z, 1.0)], vec!["lag"]) };
        let mut lay = Layout { n: p.n, dofs, bs: p.block(), hub: rotor.hub_index(), trans: p.trans, stiff, names, atoms: Vec::new(), groups: Vec::new(), cyclic: Vec::new() };
        let n = p.n as f64;
        for d in 0..dofs {
            let name = lay.names[d];
            lay.group(format!("{name} collective"));
            if p.n >= 3 {
                lay.group(format!("{name} regressing"));
                lay.group(format!("{name} {}", forward(name)));
            }
            for j in 2..=(p.n - 1) / 2 {
                lay.group(format!("{name} cyclic {j}"));
            }
            if p.n % 2 == 0 {
                lay.group(format!("{name} differential"));
            }
            for w in [lay.stiff[d], 1.0] {
                let g = lay.group(format!("{name} collective"));
                lay.atoms.push(Atom::Scalar { group: g, scale: (n * w).sqrt() });
                for j in 1..=(p.n - 1) / 2 {
                    lay.atoms.push(Atom::Pair { dof: d, j, scale: (n * w / 4.0).sqrt() });
                }
                if p.n % 2 == 0 {
                    let g = lay.group(format!("{name} differential"));
                    lay.atoms.push(Atom::Scalar { group: g, scale: (n * w).sqrt() });
                }
            }
        }
        lay.body(rotor);
        lay.index_cyclic();
        lay
    }

    /// The body's coordinates and then their rates, as the state holds them, and the
    /// inflow's states: each with its own mass (blades included) and stiffness.
    fn body(&mut self, rotor: &HubRotor) {
        let p = rotor.params();
        let floor = |k: f64, m: f64| k.max(STIFFNESS_FLOOR * m);
        let blades = p.n as f64 * p.m_star;
        let inertia = rotor_inertia(p, (rotor.local().beta0, rotor.local().zeta0));
        let mut dofs: Vec<(usize, f64, f64)> = Vec::new();
        if p.trans {
            let (mx, my) = (p.mx + blades, p.my + blades);
            let (gx, gy) = if p.isotropic() {
                let g = self.group("body whirl".into());
                (g, g)
            } else {
                (self.group("body x".into()), self.group("body y".into()))
            };
            dofs.extend([(gx, floor(p.kx, mx), mx), (gy, floor(p.ky, my), my)]);
        }
        for (on, name, i, k) in [(p.roll, "body roll", p.ix + inertia[0], p.kphi), (p.pitch, "body pitch", p.iy + inertia[1], p.kth)] {
            if on {
                let g = self.group(name.into());
                dofs.push((g, floor(k, i), i));
            }
        }
        for &(g, k, _) in &dofs {
            self.atoms.push(Atom::Scalar { group: g, scale: k.sqrt() });
        }
        for &(g, _, m) in &dofs {
            self.atoms.push(Atom::Scalar { group: g, scale: m.sqrt() });
        }
        if p.inflow {
            let g = self.group("inflow".into());
            for _ in 0..3 {
                self.atoms.push(Atom::Scalar { group: g, scale: 1.0 });
            }
        }
    }

    /// The index of group `name`, added if new (only while the layout is made).
    fn group(&mut self, name: String) -> usize {
        self.groups.iter().position(|g| *g == name).unwrap_or_else(|| {
            self.groups.push(name);
            self.groups.len() - 1
        })
    }

    /// The group of cyclic order j of degree of freedom `dof` whirling at signed fixed-frame
    /// frequency `omega` (module docs: regressing below 1/rev).
    fn cyclic_group(&self, dof: usize, j: usize, omega: f64) -> usize {
        self.cyclic[dof][j][usize::from(j == 1 && omega >= 1.0)]
    }

    /// Each cyclic order's groups (regressing and advancing, or progressing, for j = 1),
    /// looked up once.
    fn index_cyclic(&mut self) {
        let find = |groups: &[String], name: String| groups.iter().position(|g| *g == name).expect("Layout::new made every group");
        self.cyclic = (0..self.dofs)
            .map(|dof| {
                let d = self.names[dof];
                (0..=(self.n - 1) / 2)
                    .map(|j| match j {
                        0 => [0, 0],
                        1 => [find(&self.groups, format!("{d} regressing")), find(&self.groups, format!("{d} {}", forward(d)))],
                        _ => [find(&self.groups, format!("{d} cyclic {j}")); 2],
                    })
                    .collect()
            })
            .collect();
    }

    /// The fixed-frame coordinates of state `x` at azimuth ψ, in the order of `atoms`.
    fn fixed_coordinates(&self, psi: f64, x: &[C], out: &mut Vec<C>) {
        self.fixed_into(psi, x, None, out);
    }

    /// The fixed-frame coordinates of `x` at ψ, or with `dx` = x′ their derivative in ψ
    /// (the multiblade weights turn with ψ: the cyclic ones add j times the other of the pair).
    fn fixed_into(&self, psi: f64, x: &[C], dx: Option<&[C]>, out: &mut Vec<C>) {
        out.clear();
        let n = self.n as f64;
        let az = |k: usize| psi + TAU * k as f64 / n;
        let zero = C::new(0.0, 0.0);
        let lead = dx.unwrap_or(x);
        for d in 0..self.dofs {
            for slot in [d, self.dofs + d] {
                let q = |k: usize| lead[k * self.bs + slot];
                // The turning weights' part, only in a derivative.
                let turned = |k: usize| if dx.is_some() { x[k * self.bs + slot] } else { zero };
                out.push((0..self.n).map(q).sum::<C>() / n);
                for j in 1..=(self.n - 1) / 2 {
                    let (mut c, mut s) = (zero, zero);
                    let jf = j as f64;
                    for k in 0..self.n {
                        let (sn, cs) = (jf * az(k)).sin_cos();
                        c += q(k) * cs - turned(k) * (jf * sn);
                        s += q(k) * sn + turned(k) * (jf * cs);
                    }
                    out.push(c * (2.0 / n));
                    out.push(s * (2.0 / n));
                }
                if self.n % 2 == 0 {
                    out.push((0..self.n).map(|k| if k % 2 == 0 { q(k) } else { -q(k) }).sum::<C>() / n);
                }
            }
        }
        out.extend_from_slice(&lead[self.hub..]);
    }

    /// Each blade's displacements (flap, lag) and the hub's x, y of state `x`, as they are
    /// (zero where the body does not translate): what an animation of the mode moves.
    fn motion_of(&self, x: &[C], out: &mut Vec<C>) {
        for k in 0..self.n {
            out.extend((0..self.dofs).map(|d| x[k * self.bs + d]));
        }
        if self.trans {
            out.extend_from_slice(&x[self.hub..self.hub + 2]);
        } else {
            out.extend([C::new(0.0, 0.0); 2]);
        }
    }

    /// The blades' own states of `x`, weighed as in the norm.
    fn rotating_coordinates(&self, x: &[C], out: &mut Vec<C>) {
        out.clear();
        for k in 0..self.n {
            for d in 0..self.dofs {
                out.push(x[k * self.bs + d] * self.stiff[d].sqrt());
                out.push(x[k * self.bs + self.dofs + d]);
            }
        }
    }
}

/// Φ(ψ_j) at ψ_j = 2πj/M, j = 0 … M (Φ(0) = I), each row-major N×N.
fn transition_samples(rotor: &mut HubRotor, deadline: Option<f64>) -> Result<Vec<Vec<f64>>, ApiError> {
    let n = rotor.dim();
    // Each piece starts with its whole length as the first step: the revolution's own steps
    // are about that long at this tolerance, and the start heuristic would begin far shorter.
    let opts = Options { rtol: 1e-12, atol: 1e-12, h_init: Some(TAU / SAMPLES as f64), deadline, ..Options::default() };
    let mut phi = vec![0.0; n * n];
    for i in 0..n {
        phi[i * n + i] = 1.0;
    }
    let mut out = vec![phi.clone()];
    for j in 0..SAMPLES {
        let (t0, t1) = (TAU * j as f64 / SAMPLES as f64, TAU * (j + 1) as f64 / SAMPLES as f64);
        integrators::integrate_linear(Method::Dop853, rotor, t0, t1, &mut phi, n, &opts)?;
        out.push(phi.clone());
    }
    Ok(out)
}

/// Orthonormal basis (N×r) of the r-dimensional eigenspace of `phi` nearest the eigenvalue
/// `l`: the right singular vectors of Φ − ΛI for its r smallest singular values.
fn eigenspace(phi: &DMatrix<f64>, l: C, r: usize) -> Result<DMatrix<C>, ApiError> {
    let n = phi.nrows();
    let m = DMatrix::from_fn(n, n, |i, j| C::new(phi[(i, j)], 0.0) - if i == j { l } else { C::new(0.0, 0.0) });
    let vt = nalgebra::linalg::SVD::try_new(m, false, true, f64::EPSILON, 10_000)
        .and_then(|svd| svd.v_t)
        .ok_or_else(|| ApiError::Conflict(format!("the modes: the SVD of Φ − ΛI did not converge (Λ = {l})")))?;
    Ok(DMatrix::from_fn(n, r, |i, c| vt[(n - 1 - c, i)].conj()))
}

/// The same eigenspace by inverse iteration: r fixed start vectors, two solves with the LU
/// of Φ − ΛI (Λ moved by 1e-10 of its size so that the factors stay finite), then made
/// orthonormal. A tenth of the SVD's cost, for the sweep's points; the eigenvalue is simple
/// or semisimple (the rotor's repeated multipliers are), so the iterates span its eigenspace.
fn eigenspace_by_iteration(phi: &DMatrix<f64>, l: C, r: usize) -> Result<DMatrix<C>, ApiError> {
    let n = phi.nrows();
    let shift = l + C::new(1e-10, 0.7e-10) * l.norm().max(1.0);
    let m = DMatrix::from_fn(n, n, |i, j| C::new(phi[(i, j)], 0.0) - if i == j { shift } else { C::new(0.0, 0.0) });
    let lu = m.lu();
    let mut x = DMatrix::from_fn(n, r, |i, c| C::from_polar(1.0, 1.7 * i as f64 + 2.3 * c as f64 + 0.4 * (i * c) as f64));
    for _ in 0..2 {
        x = lu.solve(&x).ok_or_else(|| ApiError::Conflict(format!("the modes: Φ − ΛI could not be solved (Λ = {l})")))?;
        let big = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
        if !(big.is_finite() && big > 0.0) {
            return Err(ApiError::Conflict(format!("the modes: inverse iteration failed (Λ = {l})")));
        }
        x /= C::new(big, 0.0);
    }
    Ok(x.qr().q())
}

/// Multipliers with Im ≥ 0 (one per pair) grouped into repeated ones (indices into the lists).
fn clusters(mults: &[C64]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    for k in (0..mults.len()).filter(|&k| mults[k].im >= 0.0) {
        let near = |i: usize| (mults[i].c() - mults[k].c()).norm() <= REPEATED * mults[k].c().norm().max(1.0);
        match out.iter_mut().find(|c| near(c[0])) {
            Some(c) => c.push(k),
            None => out.push(vec![k]),
        }
    }
    out
}

/// A mode's (or an eigenspace's) energy split into rows: each row a group, a harmonic h and
/// one value per basis vector, its squared modulus that row's energy (module docs).
struct Features {
    fixed: DMatrix<C>,
    fixed_rows: Vec<(usize, i64)>,
    rotating: DMatrix<C>,
    rotating_h: Vec<i64>,
    /// e^{−2πη} Φ(2π) v − v for each basis vector v (N×r).
    defect: DMatrix<C>,
    /// Per basis vector, the periodic part's blade and hub displacements at the samples
    /// (`Layout::motion_of`, sample after sample); empty without samples.
    motion: Vec<Vec<C>>,
}

/// One basis vector's spectra: the fixed-frame coordinates' and the blades' own, each
/// coordinate's values at the harmonics in DFT order, with its defect and motion.
struct Spectra {
    fixed: Vec<Vec<C>>,
    rotating: Vec<Vec<C>>,
    defect: Vec<C>,
    motion: Vec<C>,
}

/// The harmonics resolved by the samples: −M/2 + 1 … M/2.
fn harmonic(idx: usize) -> i64 {
    let h = idx as i64;
    if h > SAMPLES as i64 / 2 { h - SAMPLES as i64 } else { h }
}

/// The discrete Fourier transform in ψ of sampled coordinates `samples[j][c]`: out[c][h].
fn dft(samples: &[Vec<C>]) -> Vec<Vec<C>> {
    let m = samples.len();
    let count = samples[0].len();
    // The m roots of unity once, not a sine and cosine per term.
    let roots: Vec<C> = (0..m).map(|k| C::from_polar(1.0, -TAU * k as f64 / m as f64)).collect();
    (0..count)
        .map(|c| {
            (0..m)
                .map(|h| {
                    let s: C = (0..m).map(|j| samples[j][c] * roots[(h * j) % m]).sum();
                    s / m as f64
                })
                .collect()
        })
        .collect()
}

/// The harmonic of a coordinate q of the solution e^{ηψ} p(ψ) that is one harmonic, from q
/// and q′ at one azimuth: q′/q = η + ih. 0 for a coordinate at rest.
fn harmonic_at(q: C, dq: C, im: f64) -> usize {
    if q.norm() == 0.0 {
        return 0;
    }
    let h = ((dq / q).im - im).round().clamp(-(SAMPLES as f64), SAMPLES as f64) as i64;
    h.rem_euclid(SAMPLES as i64) as usize
}

impl Spectra {
    /// From the samples of Φ (module docs).
    fn sampled(lay: &Layout, phis: &[Vec<f64>], eta: C, v: &[C]) -> Spectra {
        let n = v.len();
        let (mut fx, mut rot, mut buf, mut motion) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut defect = vec![C::new(0.0, 0.0); n];
        for (j, phi) in phis.iter().enumerate() {
            let psi = TAU * j as f64 / SAMPLES as f64;
            let e = (-eta * psi).exp();
            let p: Vec<C> = (0..n).map(|i| (0..n).map(|l| v[l] * phi[i * n + l]).sum::<C>() * e).collect();
            if j == SAMPLES {
                defect = p.iter().zip(v).map(|(a, b)| a - b).collect();
                continue;
            }
            lay.fixed_coordinates(psi, &p, &mut buf);
            fx.push(buf.clone());
            lay.rotating_coordinates(&p, &mut buf);
            rot.push(buf.clone());
            lay.motion_of(&p, &mut motion);
        }
        Spectra { fixed: dft(&fx), rotating: dft(&rot), defect, motion }
    }

    /// From the state at ψ = 0 alone, each fixed-frame coordinate (each whirl of a cyclic
    /// pair) taken as one harmonic, found from its derivative x′(0) = A(0) v (`a0`,
    /// row-major). Exact where multiblade coordinates make A constant; elsewhere an
    /// approximation (module docs).
    fn at_start(lay: &Layout, a0: &[f64], phi: &[f64], eta: C, v: &[C]) -> Spectra {
        let n = v.len();
        let times = |m: &[f64], x: &[C]| -> Vec<C> { (0..n).map(|i| (0..n).map(|l| x[l] * m[i * n + l]).sum()).collect() };
        let dv = times(a0, v);
        let (mut q, mut dq) = (Vec::new(), Vec::new());
        lay.fixed_into(0.0, v, None, &mut q);
        lay.fixed_into(0.0, v, Some(&dv), &mut dq);
        let mut fixed = vec![vec![C::new(0.0, 0.0); SAMPLES]; q.len()];
        let (i, mut c) = (C::new(0.0, 1.0), 0);
        for atom in &lay.atoms {
            if let Atom::Pair { .. } = atom {
                // The two whirls qc ± i qs, each at its own harmonic (as `fixed_rows_of` reads them).
                for sign in [1.0, -1.0] {
                    let (w, dw) = (q[c] + i * q[c + 1] * sign, dq[c] + i * dq[c + 1] * sign);
                    let h = harmonic_at(w, dw, eta.im);
                    fixed[c][h] += w / 2.0;
                    fixed[c + 1][h] += w / (i * 2.0 * sign);
                }
                c += 2;
            } else {
                fixed[c][harmonic_at(q[c], dq[c], eta.im)] = q[c];
                c += 1;
            }
        }
        let e = (-eta * TAU).exp();
        let defect = times(phi, v).iter().zip(v).map(|(a, b)| a * e - b).collect();
        // No blade-frame spectrum: a blade sees a cyclic mode at ω ± j, two harmonics.
        Spectra { fixed, rotating: Vec::new(), defect, motion: Vec::new() }
    }
}

impl Features {
    /// The features of a basis (one `Spectra` per vector) of exponent η.
    fn new(lay: &Layout, eta: C, basis: Vec<Spectra>) -> Features {
        let r = basis.len();
        let (mut cols_fixed, mut cols_rot) = (Vec::new(), Vec::new());
        let (mut fixed_rows, mut rotating_h) = (Vec::new(), Vec::new());
        let n = basis.first().map_or(0, |s| s.defect.len());
        let mut defect = DMatrix::<C>::zeros(n, r);
        let mut motion = Vec::new();
        // The harmonics some vector has (all, from samples; one a coordinate, from ψ = 0).
        let mut keep = vec![vec![false; SAMPLES]; basis.first().map_or(0, |s| s.fixed.len())];
        for s in &basis {
            for (k, y) in keep.iter_mut().zip(&s.fixed) {
                k.iter_mut().zip(y).for_each(|(k, v)| *k |= v.norm() > 0.0);
            }
        }
        for (c, s) in basis.into_iter().enumerate() {
            for (i, d) in s.defect.iter().enumerate() {
                defect[(i, c)] = *d;
            }
            let (rows, values) = fixed_rows_of(lay, &s.fixed, &keep, eta.im);
            fixed_rows = rows;
            cols_fixed.push(values);
            rotating_h = s.rotating.iter().flat_map(|y| (0..y.len()).map(harmonic)).collect();
            cols_rot.push(s.rotating.into_iter().flatten().collect::<Vec<C>>());
            motion.push(s.motion);
        }
        let fixed = DMatrix::from_fn(fixed_rows.len(), r, |i, c| cols_fixed[c][i]);
        let rotating = DMatrix::from_fn(rotating_h.len(), r, |i, c| cols_rot[c][i]);
        Features { fixed, fixed_rows, rotating, rotating_h, defect, motion }
    }
}

/// The rows (group, harmonic) and values of the transformed fixed-frame coordinates `y[c][h]`
/// of a solution with Im η = `im`: a cyclic pair's harmonic as its two circular whirls.
/// Only the harmonics `keep[c][idx]` of coordinate c (of either of a pair) are rows.
fn fixed_rows_of(lay: &Layout, y: &[Vec<C>], keep: &[Vec<bool>], im: f64) -> (Vec<(usize, i64)>, Vec<C>) {
    let (mut rows, mut values) = (Vec::new(), Vec::new());
    let i = C::new(0.0, 1.0);
    let mut c = 0;
    for &atom in &lay.atoms {
        let pair = matches!(atom, Atom::Pair { .. });
        for idx in (0..SAMPLES).filter(|&idx| keep[c][idx] || (pair && keep[c + 1][idx])) {
            let h = harmonic(idx);
            match atom {
                Atom::Scalar { group, scale } => {
                    rows.push((group, h));
                    values.push(y[c][idx] * scale);
                }
                Atom::Pair { dof, j, scale } => {
                    let (a, b) = (y[c][idx], y[c + 1][idx]);
                    let omega = im + h as f64;
                    rows.push((lay.cyclic_group(dof, j, omega), h));
                    values.push((a + i * b) * scale);
                    rows.push((lay.cyclic_group(dof, j, -omega), h));
                    values.push((a - i * b) * scale);
                }
            }
        }
        c += if matches!(atom, Atom::Pair { .. }) { 2 } else { 1 };
    }
    (rows, values)
}

/// Energy of each group in the feature column `f`.
fn group_energies(f: &DVector<C>, rows: &[(usize, i64)], groups: usize) -> Vec<f64> {
    let mut e = vec![0.0; groups];
    for (k, &(g, _)) in rows.iter().enumerate() {
        e[g] += f[k].norm_sqr();
    }
    e
}

/// Within an eigenspace of dimension r, r coefficient vectors chosen one at a time, each the
/// one with the largest share in one group among the directions left (energy-orthogonal to
/// those chosen). For r = 1, the eigenvector itself.
fn choose(feat: &Features, groups: usize) -> Vec<DVector<C>> {
    let r = feat.fixed.ncols();
    if r == 1 {
        return vec![DVector::from_element(1, C::new(1.0, 0.0))];
    }
    // Energy-orthonormal coordinates: G = F^H F = U D U^H, B = U D^{-1/2}.
    let g = feat.fixed.adjoint() * &feat.fixed;
    let eig = nalgebra::linalg::SymmetricEigen::new(g);
    let b = DMatrix::from_fn(r, r, |i, j| eig.eigenvectors[(i, j)] / eig.eigenvalues[j].max(f64::MIN_POSITIVE).sqrt());
    let fb = &feat.fixed * &b;
    let per_group: Vec<DMatrix<C>> = (0..groups)
        .map(|gi| {
            let rows: Vec<usize> = (0..feat.fixed_rows.len()).filter(|&k| feat.fixed_rows[k].0 == gi).collect();
            let sub = DMatrix::from_fn(rows.len(), r, |i, j| fb[(rows[i], j)]);
            sub.adjoint() * sub
        })
        .collect();
    let mut q = DMatrix::<C>::identity(r, r);
    let mut out = Vec::new();
    while q.ncols() > 0 {
        let best = per_group
            .iter()
            .map(|h| nalgebra::linalg::SymmetricEigen::new(q.adjoint() * h * &q))
            .max_by(|a, b| a.eigenvalues.max().total_cmp(&b.eigenvalues.max()))
            .expect("a rotor has groups");
        let top = best.eigenvalues.imax();
        out.push(&b * &q * best.eigenvectors.column(top));
        let rest: Vec<usize> = (0..q.ncols()).filter(|&k| k != top).collect();
        q = &q * DMatrix::from_fn(q.ncols(), rest.len(), |i, j| best.eigenvectors[(i, rest[j])]);
    }
    out
}

/// The dominant harmonic of rows with harmonics `hs` in feature column `f`.
fn dominant(f: &DVector<C>, hs: impl Iterator<Item = i64>) -> i64 {
    let mut by_h = vec![0.0; SAMPLES];
    for (k, h) in hs.enumerate() {
        by_h[h.rem_euclid(SAMPLES as i64) as usize] += f[k].norm_sqr();
    }
    harmonic((0..SAMPLES).max_by(|&a, &b| by_h[a].total_cmp(&by_h[b])).unwrap_or(0))
}

/// The name from the shares (largest first): one group, or two with their shares.
fn name_of(shares: &[(String, f64)]) -> String {
    match shares {
        [(a, s), (b, t), ..] if *s < COUPLED_BELOW => format!("{a} {s:.2} / {b} {t:.2}"),
        [(a, _), ..] => a.clone(),
        [] => String::new(),
    }
}

/// One mode from the features of its eigenspace and its coefficient vector `coef`.
fn mode_of(lay: &Layout, feat: &Features, coef: &DVector<C>, eta: C64, multiplier: C64) -> HubMode {
    let f = &feat.fixed * coef;
    let energies = group_energies(&f, &feat.fixed_rows, lay.groups.len());
    let total: f64 = energies.iter().sum();
    let mut shares: Vec<(String, f64)> = lay.groups.iter().cloned().zip(energies.iter().map(|e| e / total)).collect();
    sort_by(&mut shares, |a, b| b.1.total_cmp(&a.1));
    let fixed = (eta.im + dominant(&f, feat.fixed_rows.iter().map(|r| r.1)) as f64).abs();
    let rotating = match feat.rotating_h.is_empty() {
        true => f64::NAN,
        false => (eta.im + dominant(&(&feat.rotating * coef), feat.rotating_h.iter().copied()) as f64).abs(),
    };
    // The basis is orthonormal, so |V c| = |c|.
    let defect = (&feat.defect * coef).norm() / coef.norm().max(f64::MIN_POSITIVE);
    let mag = eta.re.hypot(fixed);
    HubMode {
        damping: eta.re,
        exponent: eta,
        multiplier,
        pair: multiplier.im > 0.0,
        fixed_frame_frequency: fixed,
        rotating_frequency: rotating,
        damping_ratio: if mag > 0.0 { -eta.re / mag } else { 0.0 },
        name: name_of(&shares),
        shares,
        defect,
        motion: motion_of(lay, feat, coef),
    }
}

/// The mode's combination of its basis's motions, its largest displacement 1 (None without
/// samples).
fn motion_of(lay: &Layout, feat: &Features, coef: &DVector<C>) -> Option<ModeMotion> {
    let len = feat.motion.first().map_or(0, Vec::len);
    if len == 0 {
        return None;
    }
    let mut m: Vec<C> = (0..len).map(|i| feat.motion.iter().zip(coef.iter()).map(|(v, c)| v[i] * c).sum()).collect();
    let big = m.iter().map(|z| z.norm()).fold(0.0, f64::max);
    if big > 0.0 {
        m.iter_mut().for_each(|z| *z /= big);
    }
    Some(ModeMotion { samples: SAMPLES, blades: lay.n, flap: lay.dofs == 2, values: m.iter().flat_map(|z| [z.re, z.im]).collect() })
}

/// The modes of `rotor` from its FTM `phi` (N×N row-major over ψ ∈ [0, 2π]) and the
/// exponents and multipliers in the order `crate::api::spectrum` gives them: one per
/// complex pair (Im Λ > 0) and per real multiplier, least damped first (module docs).
///
/// # Errors
/// Lists whose lengths do not fit together, DOP853 failing over the revolution (its budget
/// or the `deadline` reached), or an SVD that does not converge.
pub fn hub_modes(rotor: &mut HubRotor, phi: &[f64], exponents: &[C64], multipliers: &[C64], deadline: Option<f64>) -> Result<Vec<HubMode>, ApiError> {
    checked(rotor, phi, exponents, multipliers)?;
    let phis = transition_samples(rotor, deadline)?;
    named(rotor, phi, exponents, multipliers, false, |lay, eta, v| Spectra::sampled(lay, &phis, eta, v))
}

/// The modes of a sweep point, found without integrating again: as [`hub_modes`], but each
/// coordinate's harmonic from the eigenvector at ψ = 0 and its derivative A(0) v, and the
/// shares from the energies at ψ = 0. Exact (the same names, shares and frequencies as
/// [`hub_modes`] to rounding) where multiblade coordinates make A constant (identical
/// blades, n ≥ 3, in hover); for dissimilar blades or two blades on an anisotropic support,
/// whose coordinates carry several harmonics, an approximation. No `motion` and no
/// rotating frequency (NaN). The eigenvectors by inverse iteration instead of an SVD.
///
/// # Errors
/// As [`hub_modes`], without the integration's.
pub fn point_modes(rotor: &mut HubRotor, phi: &[f64], exponents: &[C64], multipliers: &[C64]) -> Result<Vec<HubMode>, ApiError> {
    let n = checked(rotor, phi, exponents, multipliers)?;
    let mut a0 = vec![0.0; n * n];
    rotor.eval_a(0.0);
    rotor.dense_a(&mut a0);
    named(rotor, phi, exponents, multipliers, true, |lay, eta, v| Spectra::at_start(lay, &a0, phi, eta, v))
}

/// N, where the lists fit together.
fn checked(rotor: &HubRotor, phi: &[f64], exponents: &[C64], multipliers: &[C64]) -> Result<usize, ApiError> {
    let n = rotor.dim();
    if exponents.len() != multipliers.len() || phi.len() != n * n {
        return Err(ApiError::Conflict(format!("the modes: {} exponents, {} multipliers and {} entries of Φ for N = {n}", exponents.len(), multipliers.len(), phi.len())));
    }
    Ok(n)
}

/// Each multiplier's (or repeated multiplier's) modes, their spectra from `spectra`.
fn named(rotor: &HubRotor, phi: &[f64], exponents: &[C64], multipliers: &[C64], lean: bool, spectra: impl Fn(&Layout, C, &[C]) -> Spectra) -> Result<Vec<HubMode>, ApiError> {
    let n = rotor.dim();
    let lay = Layout::new(rotor);
    let m = DMatrix::from_row_slice(n, n, phi);
    let mut out = Vec::new();
    for cluster in clusters(multipliers) {
        let l = cluster.iter().map(|&k| multipliers[k].c()).sum::<C>() / cluster.len() as f64;
        let v = if lean { eigenspace_by_iteration(&m, l, cluster.len())? } else { eigenspace(&m, l, cluster.len())? };
        let eta = exponents[cluster[0]];
        let basis = (0..v.ncols()).map(|c| spectra(&lay, eta.c(), &v.column(c).iter().copied().collect::<Vec<C>>())).collect();
        let feat = Features::new(&lay, eta.c(), basis);
        for (&k, coef) in cluster.iter().zip(choose(&feat, lay.groups.len())) {
            out.push(mode_of(&lay, &feat, &coef, exponents[k], multipliers[k]));
        }
    }
    sort(&mut out);
    Ok(out)
}

/// Least damped first; damping within 1e-9 (relative, at least 1e-12) counts as equal and
/// such modes go by name, so that the order of a repeated multiplier's modes (collective and
/// differential) does not hang on rounding. Sorted exactly first, then by runs, as
/// `crate::floquet::spectrum::order_by` does (a comparison with a tolerance is no order).
fn sort(modes: &mut [HubMode]) {
    sort_by(modes, |a, b| b.damping.total_cmp(&a.damping));
    let mut i = 0;
    while i < modes.len() {
        let r0 = modes[i].damping;
        let j = (i + 1..modes.len()).find(|&j| (modes[j].damping - r0).abs() > 1e-9 * r0.abs().max(1e-3)).unwrap_or(modes.len());
        sort_by(&mut modes[i..j], |a, b| a.name.cmp(&b.name));
        i = j;
    }
}
