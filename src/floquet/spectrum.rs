//! Characteristic multipliers Λ (eigenvalues of the FTM), exponents η = ln Λ / 2π, modes,
//! and the checks that come with every FTM: Liouville's identity and, for n blades, the
//! n-fold repetition of the single-blade exponents.
//!
//! Eigenvalues come from nalgebra's real Schur decomposition with an iteration bound
//! (`Schur::try_new`), never from an unbounded iteration.

use crate::base::sort::sort_by;
use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;
use std::f64::consts::TAU;

/// A complex number as it appears in reports.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct C64 {
    pub re: f64,
    pub im: f64,
}

impl From<Complex<f64>> for C64 {
    fn from(c: Complex<f64>) -> C64 {
        C64 { re: c.re, im: c.im }
    }
}

impl C64 {
    pub fn c(self) -> Complex<f64> {
        Complex::new(self.re, self.im)
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StabilityError {
    #[error("the eigenvalue iteration did not converge within {0} sweeps (matrix has non-finite or extreme entries)")]
    NoConvergence(usize),
    #[error("the FTM has a zero or non-finite multiplier; its logarithm is undefined")]
    Singular,
}

const MAX_SCHUR_ITER: usize = 10_000;

/// Eigenvalues of the row-major n×n matrix `phi`.
pub fn multipliers(phi: &[f64], n: usize) -> Result<Vec<C64>, StabilityError> {
    if !phi.iter().all(|v| v.is_finite()) {
        return Err(StabilityError::Singular);
    }
    let m = DMatrix::from_row_slice(n, n, phi);
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, MAX_SCHUR_ITER)
        .ok_or(StabilityError::NoConvergence(MAX_SCHUR_ITER))?;
    Ok(schur.complex_eigenvalues().iter().map(|&c| C64::from(c)).collect())
}

/// η = ln Λ / 2π on the principal branch: Re η = ln|Λ|/2π, Im η = arg Λ / 2π ∈ (−½, ½].
pub fn exponent(l: C64) -> Result<C64, StabilityError> {
    let r = l.re.hypot(l.im);
    if r.is_nan() || r <= 0.0 || r.is_infinite() {
        return Err(StabilityError::Singular);
    }
    let mut arg = l.im.atan2(l.re);
    if arg <= -std::f64::consts::PI {
        arg = std::f64::consts::PI;
    }
    Ok(C64 { re: r.ln() / TAU, im: arg / TAU })
}

/// Sort the exponents least damped first, each conjugate pair as (+, −), so that the
/// order does not depend on the eigen-solver's. Real parts closer than 1e-9 count as
/// equal, which keeps the n copies of a mode of an n-blade rotor together.
pub fn order(pairs: &mut [(C64, C64)]) {
    order_by(pairs, |p| p.0);
}

/// [`order`] for anything with an exponent `key`. A comparison with a tolerance is not a
/// total order (a ≈ b ≈ c with a ≉ c), which a sort may refuse (it panicked from about 20
/// blades): so the real parts are sorted exactly first, then each run of real parts within
/// the tolerance of its first is one cluster, ordered by |Im η| and Im η.
pub fn order_by<T>(v: &mut [T], key: impl Fn(&T) -> C64) {
    sort_by(v, |a, b| key(b).re.total_cmp(&key(a).re));
    let mut i = 0;
    while i < v.len() {
        let r0 = key(&v[i]).re;
        let mut j = i + 1;
        while j < v.len() && (key(&v[j]).re - r0).abs() <= 1e-9 * r0.abs().max(key(&v[j]).re.abs()).max(1e-3) {
            j += 1;
        }
        sort_by(&mut v[i..j], |a, b| key(b).im.abs().total_cmp(&key(a).im.abs()).then(key(b).im.total_cmp(&key(a).im)));
        i = j;
    }
}

/// The multipliers of Φ(2π) = Rⁿ from the eigenvalues μ of R = S⁻¹Φ(2π/n) (cyclic
/// schemes): Λ = μⁿ, with an imaginary part below 1e-12 |Λ| (rounding of a real Λ reached
/// from a complex μ) set to zero so that real multipliers stay real. Gives (Λ, μ) pairs.
pub fn passage_multipliers(r: &[f64], n: usize, blades: usize) -> Result<Vec<(C64, C64)>, StabilityError> {
    let mu = multipliers(r, n)?;
    Ok(mu
        .into_iter()
        .map(|m| {
            let mut l = m.c().powi(blades as i32);
            if l.im.abs() <= 1e-12 * l.norm() {
                l.im = 0.0;
            }
            (C64::from(l), m)
        })
        .collect())
}

/// The passage exponent's frequency n·arg μ / 2π ∈ (−n/2, n/2]: the mode's frequency per
/// rev known modulo n (instead of modulo 1), as seen at a fixed azimuth of the disc.
pub fn passage_frequency(mu: C64, blades: usize) -> f64 {
    let mut arg = mu.im.atan2(mu.re);
    if arg <= -std::f64::consts::PI {
        arg = std::f64::consts::PI;
    }
    blades as f64 * arg / TAU
}

/// What the cyclic schemes add to the modes: R = S⁻¹Φ(2π/n) (row-major N×N), the
/// eigenvalue μ of R behind each multiplier (in the multipliers' order), and n.
pub struct PassageSpectrum<'a> {
    pub r: &'a [f64],
    pub mu: &'a [C64],
    pub blades: usize,
}

/// One mode (an exponent with Im η ≥ 0; its conjugate is implied for pairs).
#[derive(Clone, Debug, Serialize)]
pub struct Mode {
    /// Damping Re η, per radian of azimuth (negative is stable).
    pub damping: f64,
    /// The estimate of the exponent's error |δη| (modulo i; it bounds the damping's and the
    /// frequency's), null where no estimate was made (`crate::floquet::estimate`).
    pub error: Option<f64>,
    /// Im η ∈ [0, ½]: the frequency modulo 1/rev.
    pub frequency: f64,
    /// The per-rev frequency it stands for, chosen as k ± frequency nearest the blade's
    /// rotating natural frequency of the dominant degree of freedom (p or ωζ).
    pub per_rev: f64,
    /// −Re η / |η| with the per-rev frequency.
    pub damping_ratio: f64,
    /// "flap" or "lag": the larger share of the eigenvector, or for real multipliers that of
    /// the subspace the real multipliers of one sign span together (see `dof_labels`).
    pub dof: &'static str,
    /// Share of the eigenvector's squared magnitude in flap states.
    pub flap_share: f64,
    /// Share in the inflow states (0 without dynamic inflow).
    pub inflow_share: f64,
    /// True for a complex-conjugate pair, false for a real multiplier.
    pub pair: bool,
    pub multiplier: C64,
    /// The mode shape: per blade the complex flap (β) and lag (ζ) displacement amplitude of
    /// the mode's eigenvector v (Φ v = Λ v), so that blade b moves as Re(shape[b] · e^(ηψ))
    /// along the mode, up to a common factor. Normalised so that the first of the largest
    /// displacement components (to 1e-6) is exactly 1 + 0i; the modulus is
    /// the amplitude and the argument the phase of each component relative to it. For a
    /// real multiplier the shape is real up to rounding. `lag` is None (null in JSON) for
    /// flap-only blades ([β, β′]). The multipliers of an n-blade rotor without coupling
    /// repeat n times: each copy's shape is then the eigenvector of the repeated eigenspace
    /// that is most in one multiblade pattern (`crate::floquet::multiblade::vectors`), the one its
    /// `name` says (collective, cyclic progressive or regressive, differential).
    pub shape: Vec<BladeShape>,
    /// The eigenvector the shape is taken from (velocities too), unit length.
    #[serde(skip)]
    pub(crate) vector: Option<DVector<Complex<f64>>>,
    /// The rotor engineer's name: dof and multiblade component, for a cyclic pair
    /// progressive or regressive with its fixed-frame frequency (`crate::floquet::multiblade`);
    /// "flap" or "lag" for a single blade.
    pub name: String,
    /// Share of each multiblade component of the eigenvector at ψ = 0 (empty for one blade).
    pub multiblade: std::collections::BTreeMap<String, f64>,
    /// A cyclic pair's frequency in the fixed frame (per_rev ± j), per rev.
    pub fixed_frame_frequency: Option<f64>,
    /// Cyclic schemes: the eigenvalue μ of S⁻¹Φ(2π/n) with μⁿ = Λ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passage_multiplier: Option<C64>,
    /// Cyclic schemes: n·arg μ / 2π ∈ (−n/2, n/2], the frequency per rev known modulo n
    /// instead of 1 (it equals `frequency` modulo 1), as seen at a fixed azimuth of the disc.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passage_frequency: Option<f64>,
}

/// The flap and lag displacement of one blade in a mode shape (see [`Mode::shape`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BladeShape {
    pub flap: C64,
    pub lag: Option<C64>,
}

/// Eigenvector of `phi` for the eigenvalue `l`, by two steps of inverse iteration with a
/// slightly shifted eigenvalue (bounded work).
pub(crate) fn eigenvector(phi: &DMatrix<f64>, l: Complex<f64>) -> Option<DVector<Complex<f64>>> {
    let n = phi.nrows();
    inverse_iteration(phi, l, 1e-10, DVector::from_fn(n, |i, _| start_entry(i)), 2)
}

/// [`eigenvector`] for each of the eigenvalues `ls` of one matrix: the same inverse
/// iteration (shift, start, two steps), on the Hessenberg form H = Qᵀ phi Q computed once,
/// so that each shifted solve is an O(n²) elimination of H's subdiagonal instead of an
/// O(n³) LU of phi (v = Q y for H's vector y; Q is orthogonal, so the norms are the same).
/// None for an eigenvalue whose shifted H is singular or whose iterate is zero or not finite.
pub(crate) fn eigenvectors(phi: &DMatrix<f64>, ls: &[Complex<f64>]) -> Vec<Option<DVector<Complex<f64>>>> {
    let n = phi.nrows();
    if n < 3 {
        return ls.iter().map(|&l| eigenvector(phi, l)).collect();
    }
    let (q, h) = nalgebra::linalg::Hessenberg::new(phi.clone()).unpack();
    let zero = Complex::new(0.0, 0.0);
    let start: Vec<Complex<f64>> = (0..n).map(|i| (0..n).fold(zero, |a, k| a + start_entry(k) * q[(k, i)])).collect();
    // Row-major H − σI, its L multipliers below the diagonal, and the row swaps.
    let mut a = vec![zero; n * n];
    let mut swapped = vec![false; n];
    let mut y = vec![zero; n];
    ls.iter()
        .map(|&l| {
            let off = 1e-10 * l.norm().max(1e-300);
            let shift = l + Complex::new(off, off);
            for i in 0..n {
                for j in 0..n {
                    a[i * n + j] = if j + 1 >= i { Complex::new(h[(i, j)], 0.0) } else { zero };
                }
                a[i * n + i] -= shift;
            }
            for k in 0..n - 1 {
                swapped[k] = a[(k + 1) * n + k].norm_sqr() > a[k * n + k].norm_sqr();
                if swapped[k] {
                    for j in k..n {
                        a.swap(k * n + j, (k + 1) * n + j);
                    }
                }
                let p = a[k * n + k];
                if p == zero {
                    return None;
                }
                let f = a[(k + 1) * n + k] / p;
                a[(k + 1) * n + k] = f;
                for j in k + 1..n {
                    let t = a[k * n + j];
                    a[(k + 1) * n + j] -= f * t;
                }
            }
            if a[n * n - 1] == zero {
                return None;
            }
            y.copy_from_slice(&start);
            for _ in 0..2 {
                for k in 0..n - 1 {
                    if swapped[k] {
                        y.swap(k, k + 1);
                    }
                    let t = y[k];
                    y[k + 1] -= a[(k + 1) * n + k] * t;
                }
                for i in (0..n).rev() {
                    let mut s = y[i];
                    for j in i + 1..n {
                        s -= a[i * n + j] * y[j];
                    }
                    y[i] = s / a[i * n + i];
                }
                let norm = y.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
                if !(norm.is_finite() && norm > 0.0) {
                    return None;
                }
                y.iter_mut().for_each(|z| *z /= norm);
            }
            Some(DVector::from_fn(n, |i, _| (0..n).fold(zero, |acc, k| acc + y[k] * q[(i, k)])))
        })
        .collect()
}

/// Entry i of the start vector of inverse iteration.
fn start_entry(i: usize) -> Complex<f64> {
    Complex::new(1.0 + 0.1 * i as f64, 0.3)
}

/// `steps` steps of inverse iteration from `v` with the shift l + offset·|l|·(1 + i).
fn inverse_iteration(phi: &DMatrix<f64>, l: Complex<f64>, offset: f64, mut v: DVector<Complex<f64>>, steps: usize) -> Option<DVector<Complex<f64>>> {
    let n = phi.nrows();
    let shift = l + Complex::new(offset * l.norm().max(1e-300), offset * l.norm().max(1e-300));
    let m = DMatrix::from_fn(n, n, |i, j| Complex::new(phi[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) });
    let lu = m.lu();
    for _ in 0..steps {
        v = lu.solve(&v)?;
        let nv = v.norm();
        if !(nv.is_finite() && nv > 0.0) {
            return None;
        }
        v /= Complex::new(nv, 0.0);
    }
    Some(v)
}

/// `v` turned and scaled so that its largest displacement component (blade state i with
/// i mod bs < bs/2; inflow states after `blade_states` are not displacements) is exactly 1;
/// None if it has no displacement.
pub(crate) fn displacement_normalised(v: &DVector<Complex<f64>>, bs: usize, blade_states: usize) -> Option<DVector<Complex<f64>>> {
    let disp = || (0..blade_states.min(v.len())).filter(|&i| i % bs < bs / 2);
    let top = disp().map(|i| v[i].norm()).fold(0.0, f64::max);
    // The first of the largest to 1e-6: a multiblade pattern has equal amplitudes on every
    // blade, and the choice must not hang on rounding (native and wasm round differently).
    let big = disp().find(|&i| v[i].norm() >= top * (1.0 - 1e-6))?;
    let scale = v[big].norm();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let turn = v[big].conj() / Complex::new(scale * scale, 0.0);
    let mut w = v * turn;
    // |v_big|² / |v_big|², exactly.
    w[big] = Complex::new(1.0, 0.0);
    Some(w)
}

/// The mode shape of eigenvector `v` (see [`Mode::shape`]); empty if there is none.
fn blade_shapes(v: Option<&DVector<Complex<f64>>>, bs: usize, blade_states: usize) -> Vec<BladeShape> {
    let Some(w) = v.and_then(|v| displacement_normalised(v, bs, blade_states)) else { return Vec::new() };
    // + 0.0 turns the −0 of a blade that does not move into 0.
    let c = |z: Complex<f64>| C64 { re: z.re + 0.0, im: z.im + 0.0 };
    (0..blade_states / bs)
        .map(|b| BladeShape { flap: c(w[b * bs]), lag: (bs == 4).then(|| c(w[b * bs + 1])) })
        .collect()
}

/// Shares of the squared magnitude in flap states (β, β′ of each 4-state blade) and in
/// inflow states (from `blade_states` on).
fn shares_of(v: &DVector<Complex<f64>>, blade_states: usize) -> (f64, f64) {
    let (mut f, mut t, mut nu) = (0.0, 0.0, 0.0);
    for (i, x) in v.iter().enumerate() {
        let w = x.norm_sqr();
        t += w;
        if i >= blade_states {
            nu += w;
        } else if i % 4 == 0 || i % 4 == 2 {
            f += w;
        }
    }
    if t > 0.0 { (f / t, nu / t) } else { (0.5, 0.0) }
}

/// A mode's degree of freedom from its shares: inflow when most of it is in the inflow
/// states, else flap or lag by the larger share of the blade states.
fn by_shares(flap: f64, inflow: f64) -> &'static str {
    if inflow > 0.5 {
        "inflow"
    } else if flap >= 0.5 - inflow / 2.0 {
        "flap"
    } else {
        "lag"
    }
}

/// A real multiplier's eigenvector (complex, of arbitrary phase from the solver) as a real
/// unit vector: rotated so that its largest component is real.
fn real_unit(v: &DVector<Complex<f64>>) -> DVector<f64> {
    let big = v.iter().copied().max_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr())).unwrap_or(Complex::new(1.0, 0.0));
    let phase = if big.norm() > 0.0 { big.conj() / big.norm() } else { Complex::new(1.0, 0.0) };
    let r = DVector::from_iterator(v.len(), v.iter().map(|x| (x * phase).re));
    let n = r.norm();
    if n > 0.0 { r / n } else { r }
}

/// Flap share of the span of real unit vectors: an orthonormal basis (modified Gram-Schmidt)
/// and the mean squared weight of its flap states; None if they are dependent to rounding.
fn span_flap_share(vs: &[DVector<f64>]) -> Option<f64> {
    let mut basis: Vec<DVector<f64>> = Vec::with_capacity(vs.len());
    for v in vs {
        let mut w = v.clone();
        for q in &basis {
            let c = q.dot(&w);
            w -= q * c;
        }
        let n = w.norm();
        if n < 1e-8 {
            return None;
        }
        basis.push(w / n);
    }
    let f: f64 = basis.iter().map(|q| q.iter().enumerate().filter(|(i, _)| i % 4 == 0 || i % 4 == 2).map(|(_, x)| x * x).sum::<f64>()).sum();
    Some(f / basis.len() as f64)
}

/// Degree of freedom of each mode (complex pair or real multiplier, its eigenvector and flap
/// share): a pair by its own share; the real multipliers of one sign together, by the flap
/// share of the subspace their eigenvectors span. Real multipliers come in twos when a pair's
/// frequency locks at a multiple of ½ per rev; their eigenvectors are then mixtures whose own
/// shares mislead (at θ0 = 0.58 on paper-nearest one lag eigenvector is 59 % flap), while the
/// plane they span continues the pair's (42 % flap there).
/// With coupled blades (inflow states) each mode keeps the label of its own shares.
fn dof_labels(modes: &[Found], bs: usize, coupled: bool) -> Vec<&'static str> {
    let mut dofs: Vec<&'static str> = modes.iter().map(|m| by_shares(m.1, m.2)).collect();
    if coupled {
        // Three inflow states make three eigenvalues: those with the largest inflow shares
        // (a pair counting two). The inflow states, of the order of λ, are small beside the
        // blade angles they move with, so a share above ½ would miss them.
        let mut by_inflow: Vec<usize> = (0..modes.len()).collect();
        sort_by(&mut by_inflow, |&a, &b| modes[b].2.total_cmp(&modes[a].2));
        let mut left = 3;
        for k in by_inflow {
            let c = if modes[k].0 { 2 } else { 1 };
            if c <= left {
                dofs[k] = "inflow";
                left -= c;
            } else if dofs[k] == "inflow" {
                dofs[k] = if modes[k].1 >= 0.5 - modes[k].2 / 2.0 { "flap" } else { "lag" };
            }
        }
        return dofs;
    }
    if bs != 4 {
        return dofs;
    }
    for negative in [true, false] {
        let group: Vec<usize> = (0..modes.len()).filter(|&k| !modes[k].0 && (modes[k].3.re < 0.0) == negative).collect();
        if group.len() < 2 {
            continue;
        }
        let vs: Option<Vec<DVector<f64>>> = group.iter().map(|&k| modes[k].4.as_ref().map(real_unit)).collect();
        if let Some(share) = vs.and_then(|vs| span_flap_share(&vs)) {
            for &k in &group {
                dofs[k] = by_shares(share, 0.0);
            }
        }
    }
    dofs
}

/// A multiplier with Im ≥ 0 on its way to a mode: complex pair or not, flap and inflow
/// shares, the multiplier, its eigenvector.
type Found = (bool, f64, f64, Complex<f64>, Option<DVector<Complex<f64>>>);

/// The multipliers a mode is made of: one of each conjugate pair (Im ≥ 0) and the real ones.
fn kept_of(mults: &[C64]) -> Vec<usize> {
    (0..mults.len()).filter(|&k| mults[k].im >= 0.0).collect()
}

/// Multiplier `l` on its way to a mode, with its eigenvector `v`: its shares.
fn found_of(v: Option<DVector<Complex<f64>>>, l: C64, bs: usize, blade_states: usize) -> Found {
    let (flap, inflow) = if bs == 2 { (1.0, 0.0) } else { v.as_ref().map_or((0.5, 0.0), |v| shares_of(v, blade_states)) };
    (l.im > 0.0, flap, inflow, l.c(), v)
}

/// The least damped of the [`modes`] (the first of the largest Re η in the order of
/// `mults`): its damping and its degree of freedom as [`modes`] names it, from the
/// eigenvectors that name depends on only (its own; a real multiplier's, those of the real
/// multipliers of its sign too; with inflow states, all), not the shapes, multiblade names
/// and the other modes' vectors. None without a mode.
pub fn least_damped(phi: &[f64], n: usize, mults: &[C64], bs: usize, blade_states: usize) -> Option<(f64, &'static str)> {
    let kept = kept_of(mults);
    let mut best: Option<(usize, f64)> = None;
    for (k, &idx) in kept.iter().enumerate() {
        if let Ok(eta) = exponent(mults[idx]) {
            if best.map_or(true, |(_, d)| eta.re > d) {
                best = Some((k, eta.re));
            }
        }
    }
    let (top, damping) = best?;
    let m = DMatrix::from_row_slice(n, n, phi);
    let l = |k: usize| mults[kept[k]];
    let coupled = blade_states < n;
    let needed = |k: usize| coupled || k == top || (l(top).im == 0.0 && l(k).im == 0.0 && (l(k).re < 0.0) == (l(top).re < 0.0));
    // The other modes' entries only say that they are not in the label's group.
    let wanted: Vec<usize> = (0..kept.len()).filter(|&k| needed(k)).collect();
    let mut vs = eigenvectors(&m, &wanted.iter().map(|&k| l(k).c()).collect::<Vec<_>>()).into_iter();
    let found: Vec<Found> = (0..kept.len())
        .map(|k| if needed(k) { found_of(vs.next().flatten(), l(k), bs, blade_states) } else { (l(k).im > 0.0, 0.5, 0.0, l(k).c(), None) })
        .collect();
    Some((damping, dof_labels(&found, bs, coupled)[top]))
}

/// Modes of an FTM for blades with `bs` states each ([β, ζ, β′, ζ′] or [β, β′]), the
/// states from `blade_states` on being inflow states, and nominal frequencies p (flap) and
/// ωζ (lag). With a cyclic scheme's `passage`, each eigenvector is R's for μ (also one of
/// Φ(2π) = Rⁿ for Λ = μⁿ, and well defined where Λ repeats: the n copies of an uncoupled
/// blade's multiplier are n distinct μ), and each mode carries its μ and passage frequency.
pub fn modes(phi: &[f64], n: usize, mults: &[C64], bs: usize, blade_states: usize, p: f64, wz: f64, passage: Option<&PassageSpectrum>) -> Vec<Mode> {
    // Shares, names and shapes from Φ(2π) itself, whatever the scheme: a cyclic run's Φ(2π) is
    // the full revolution's (Rⁿ exactly), and where Λ repeats (identical blades, a locked
    // pair) multiblade::vectors picks the cleanest pattern of its eigenspace, the same as
    // single pass does; R's μ is kept for the passage frequency.
    let m = DMatrix::from_row_slice(n, n, phi);
    let mut out = Vec::new();
    let mu_of = |k: usize| passage.map(|s| s.mu[k]);
    let kept = kept_of(mults);
    // One LU a multiplier ([`eigenvector`]), as the reports have always had them: the shapes are
    // shown to 10 digits, and the Hessenberg form's rounding differs in the last of them.
    let found: Vec<Found> = kept.iter().map(|&k| found_of(eigenvector(&m, mults[k].c()), mults[k], bs, blade_states)).collect();
    let dofs = dof_labels(&found, bs, blade_states < n);
    let ls: Vec<Complex<f64>> = kept.iter().map(|&k| mults[k].c()).collect();
    let given: Vec<Option<DVector<Complex<f64>>>> = found.iter().map(|f| f.4.clone()).collect();
    let vectors = crate::floquet::multiblade::vectors(&m, &ls, &given, blade_states / bs, bs);
    for (k, &idx) in kept.iter().enumerate() {
        let l = mults[idx];
        let Ok(eta) = exponent(l) else { continue };
        let (flap_share, inflow_share, dof) = (found[k].1, found[k].2, dofs[k]);
        // An inflow mode has no rotating natural frequency: its principal frequency stands.
        let nominal = match dof {
            "flap" => p,
            "lag" => wz,
            _ => eta.im.abs(),
        };
        let b = eta.im.abs();
        let mut best = b;
        for k in 0..=8 {
            for c in [k as f64 + b, k as f64 - b] {
                if c >= 0.0 && (c - nominal).abs() < (best - nominal).abs() {
                    best = c;
                }
            }
        }
        let mag = eta.re.hypot(best);
        let mb = crate::floquet::multiblade::describe(vectors[k].as_ref(), blade_states / bs, bs, dof, l.im > 0.0, b, best);
        out.push(Mode {
            damping: eta.re,
            error: None,
            frequency: b,
            per_rev: best,
            damping_ratio: if mag > 0.0 { -eta.re / mag } else { 0.0 },
            dof,
            flap_share,
            inflow_share,
            pair: l.im > 0.0,
            multiplier: l,
            name: mb.name,
            multiblade: mb.shares,
            fixed_frame_frequency: mb.fixed_frame_frequency,
            // The shape is the eigenvector the name describes.
            shape: blade_shapes(vectors[k].as_ref(), bs, blade_states),
            vector: vectors[k].clone(),
            passage_multiplier: mu_of(idx),
            passage_frequency: passage.map(|s| passage_frequency(s.mu[idx], s.blades)),
        });
    }
    sort_by(&mut out, |a, b| b.damping.partial_cmp(&a.damping).unwrap_or(std::cmp::Ordering::Equal));
    out
}

/// |det Φ − e^{∫tr A}| / e^{∫tr A}: Liouville's identity, a consistency check that a wrong
/// FTM can pass (it sees only Σ Re η, not how the damping is shared among the modes).
pub fn liouville_error(phi: &[f64], n: usize, trace_integral: f64) -> (f64, f64) {
    let det = DMatrix::from_row_slice(n, n, phi).lu().determinant();
    let e = trace_integral.exp();
    ((det - e).abs() / e, det)
}

/// For an n-blade rotor without coupling: the largest distance between each of the
/// N exponents and its partner among the single-blade exponents, each single-blade
/// exponent taking exactly n partners. The single-blade set is the spectrum of blade 0's
/// own diagonal block of Φ (its transition matrix over one revolution).
pub fn repeat_error(phi: &[f64], n: usize, blades: usize, exps: &[C64]) -> Result<f64, StabilityError> {
    let bs = n / blades;
    let block: Vec<f64> = (0..bs).flat_map(|i| (0..bs).map(move |j| (i, j))).map(|(i, j)| phi[i * n + j]).collect();
    let reference: Vec<C64> = multipliers(&block, bs)?.into_iter().map(exponent).collect::<Result<_, _>>()?;
    // Greedy assignment by increasing distance, capacity `blades` per reference exponent.
    let mut cand: Vec<(f64, usize, usize)> = Vec::with_capacity(exps.len() * bs);
    for (i, e) in exps.iter().enumerate() {
        for (j, r) in reference.iter().enumerate() {
            cand.push(((e.c() - r.c()).norm(), i, j));
        }
    }
    sort_by(&mut cand, |a, b| a.0.partial_cmp(&b.0).unwrap());
    let mut used = vec![false; exps.len()];
    let mut cap = vec![blades; bs];
    let mut worst = 0.0f64;
    for (d, i, j) in cand {
        if !used[i] && cap[j] > 0 {
            used[i] = true;
            cap[j] -= 1;
            worst = worst.max(d);
        }
    }
    Ok(worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 12 × 12 matrix S D S⁻¹ with known eigenvalues: conjugate pairs (two of them 1e-6
    /// apart, like a rotor's blade copies), real ones of both signs.
    fn known() -> (DMatrix<f64>, Vec<Complex<f64>>) {
        let pairs = [(0.9, 0.3), (0.9, 0.300001), (-0.5, 0.7), (0.2, -0.95)];
        let reals = [0.7, -0.4, 1.3, 0.05];
        let n = 2 * pairs.len() + reals.len();
        let mut d = DMatrix::<f64>::zeros(n, n);
        let mut eig = Vec::new();
        for (k, &(re, im)) in pairs.iter().enumerate() {
            let i = 2 * k;
            (d[(i, i)], d[(i, i + 1)], d[(i + 1, i)], d[(i + 1, i + 1)]) = (re, im, -im, re);
            eig.extend([Complex::new(re, im), Complex::new(re, -im)]);
        }
        for (k, &r) in reals.iter().enumerate() {
            d[(2 * pairs.len() + k, 2 * pairs.len() + k)] = r;
            eig.push(Complex::new(r, 0.0));
        }
        let s = DMatrix::from_fn(n, n, |i, j| if i == j { 2.0 } else { ((3 * i + 7 * j) % 11) as f64 / 11.0 - 0.45 });
        (&s * d * s.clone().try_inverse().unwrap(), eig)
    }

    #[test]
    fn hessenberg_eigenvectors_solve_the_eigenproblem_and_match_one_lu_each() {
        let (a, eig) = known();
        let vs = eigenvectors(&a, &eig);
        let scale = a.norm();
        for (l, v) in eig.iter().zip(&vs) {
            let v = v.as_ref().expect("an eigenvector");
            let ac = a.map(|x| Complex::new(x, 0.0));
            // The residual against the known eigenvalue, not the iteration's own shift.
            let r = (&ac * v - v * *l).norm() / v.norm();
            assert!(r <= 1e-8 * scale, "λ = {l}: residual {r:.2e}");
            let w = eigenvector(&a, *l).unwrap();
            let overlap = v.dotc(&w).norm() / (v.norm() * w.norm());
            assert!((1.0 - overlap).abs() <= 1e-9, "λ = {l}: overlap with the LU's vector {overlap}");
        }
    }
}
