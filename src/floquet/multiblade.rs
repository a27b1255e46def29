//! Multiblade (Coleman) coordinates of a mode and the name rotor engineers give it
//! (docs/model.md, "Multiblade coordinates and mode names").
//!
//! For n blades at ψ_k = ψ + 2πk/n (ψ = 0 for an eigenvector of the FTM), per degree of
//! freedom q (flap β or lag ζ, displacement and rate alike):
//! collective q0 = (1/n) Σ q_k, cyclic q_jc = (2/n) Σ q_k cos jψ_k, q_js = (2/n) Σ q_k sin jψ_k
//! for j = 1..⌊(n−1)/2⌋, differential q_d = (1/n) Σ q_k (−1)^k for even n. A component's
//! share is its part of the eigenvector's squared norm (Parseval: n|q0|², (n/2)|q_jc|²,
//! (n/2)|q_js|², n|q_d|², and |ν|² for each inflow state), so the shares sum to one.

use crate::base::sort::sort_by;
use nalgebra::{Complex, DMatrix, DVector};
use std::collections::BTreeMap;
use std::f64::consts::TAU;

type CVec = DVector<Complex<f64>>;

/// What the multiblade transform says about one mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Description {
    /// Share of each component ("flap collective", "lag 1c", "inflow ν0", …).
    pub shares: BTreeMap<String, f64>,
    /// "flap", "lag differential", "lag regressive (1c/1s), 0.40/rev in the fixed frame", …
    pub name: String,
    /// For a cyclic pair: its frequency in the fixed frame, per_rev ± j.
    pub fixed_frame_frequency: Option<f64>,
}

/// The state slots of one degree of freedom within a blade: flap (β, β′) or lag (ζ, ζ′).
fn slots(bs: usize, dof: usize) -> [usize; 2] {
    match (bs, dof) {
        (4, 0) => [0, 2],
        (4, _) => [1, 3],
        _ => [0, 1],
    }
}

/// The Coleman components of one blade state slot of `v`: collective, the cyclic (c, s)
/// pairs j = 1..⌊(n−1)/2⌋, and the differential for even n.
pub fn coleman(v: &[Complex<f64>], blades: usize, bs: usize, slot: usize) -> (Complex<f64>, Vec<(Complex<f64>, Complex<f64>)>, Option<Complex<f64>>) {
    let n = blades as f64;
    let q = |k: usize| v[k * bs + slot];
    let c0 = (0..blades).map(q).sum::<Complex<f64>>() / n;
    let cyc = (1..=(blades - 1) / 2)
        .map(|j| {
            let (mut c, mut s) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
            for k in 0..blades {
                let a = j as f64 * TAU * k as f64 / n;
                c += q(k) * a.cos();
                s += q(k) * a.sin();
            }
            (c * (2.0 / n), s * (2.0 / n))
        })
        .collect();
    let d = (blades % 2 == 0).then(|| (0..blades).map(|k| if k % 2 == 0 { q(k) } else { -q(k) }).sum::<Complex<f64>>() / n);
    (c0, cyc, d)
}

const DOFS: [&str; 2] = ["flap", "lag"];
const INFLOW: [&str; 3] = ["ν0", "νs", "νc"];

/// Shares of every component of `v` (blades of `bs` states, then the inflow states).
pub fn shares(v: &[Complex<f64>], blades: usize, bs: usize) -> BTreeMap<String, f64> {
    let total: f64 = v.iter().map(|x| x.norm_sqr()).sum::<f64>().max(f64::MIN_POSITIVE);
    let n = blades as f64;
    let mut out = BTreeMap::new();
    let ndof = if bs == 4 { 2 } else { 1 };
    for (dof, name) in DOFS.iter().enumerate().take(ndof) {
        let mut add = |key: String, w: f64| *out.entry(key).or_insert(0.0) += w / total;
        for slot in slots(bs, dof) {
            let (c0, cyc, d) = coleman(v, blades, bs, slot);
            add(format!("{name} collective"), n * c0.norm_sqr());
            for (j, (c, s)) in cyc.iter().enumerate() {
                add(format!("{name} {}c", j + 1), n / 2.0 * c.norm_sqr());
                add(format!("{name} {}s", j + 1), n / 2.0 * s.norm_sqr());
            }
            if let Some(d) = d {
                add(format!("{name} differential"), n * d.norm_sqr());
            }
        }
    }
    for (i, x) in v.iter().skip(blades * bs).enumerate() {
        out.insert(format!("inflow {}", INFLOW[i.min(2)]), x.norm_sqr() / total);
    }
    out
}

/// The groups a mode is named by: (name, share), a cyclic pair as one group.
fn groups(shares: &BTreeMap<String, f64>, blades: usize, dofs: &[&str], inflow: bool) -> Vec<(String, f64)> {
    let g = |k: &str| shares.get(k).copied().unwrap_or(0.0);
    let mut out = Vec::new();
    for d in dofs {
        out.push((format!("{d} collective"), g(&format!("{d} collective"))));
        for j in 1..=(blades - 1) / 2 {
            out.push((format!("{d} cyclic {j}"), g(&format!("{d} {j}c")) + g(&format!("{d} {j}s"))));
        }
        if blades % 2 == 0 {
            out.push((format!("{d} differential"), g(&format!("{d} differential"))));
        }
    }
    if inflow {
        out.push(("inflow ν0".into(), g("inflow ν0")));
        out.push(("inflow νs/νc".into(), g("inflow νs") + g("inflow νc")));
    }
    out
}

/// Whirl of the cyclic-j components of one degree of freedom: |a + ib|² − |a − ib|² summed
/// over displacement and rate (a = q_jc, b = q_js). Positive when the complex solution's
/// tilt e^{ηψ}(a cos jψ_k + b sin jψ_k) is the e^{−ijψ_k} wave, the one whose blade-k
/// phase lags blade 0's by 2πjk/n.
fn whirl(v: &[Complex<f64>], blades: usize, bs: usize, dof: usize, j: usize) -> f64 {
    let i = Complex::new(0.0, 1.0);
    slots(bs, dof)
        .iter()
        .map(|&slot| {
            let (a, b) = coleman(v, blades, bs, slot).1[j - 1];
            (a + i * b).norm_sqr() - (a - i * b).norm_sqr()
        })
        .sum()
}

/// Describe a mode: its eigenvector `v` at ψ = 0 (None for a single blade), its degree of
/// freedom `dof` (as `spectrum::modes` labels it), whether it is a complex pair, Im η of the
/// multiplier with Im ≥ 0 (`frequency` ∈ [0, ½]) and the rotating-frame frequency `per_rev`
/// chosen for it (k ± frequency).
///
/// Naming: the largest group of shares: for uncoupled blades among those of `dof`, for
/// coupled blades among the blade groups, and for an inflow mode among ν0 and νs/νc. For the
/// cyclic pair j of a complex mode with rotating-frame frequency ω = per_rev: the blade-k
/// motion of the complex solution is e^{i(Ω ψ + 2πmk/n)}, and the pattern travels with the
/// rotation relative to the blades (progressive) when Ω and the interblade phase m have
/// opposite signs. `whirl` > 0 means m = −j; per_rev = k + frequency means Ω = +ω, and
/// per_rev = k − frequency means Ω = −ω. Progressive: fixed-frame frequency ω + j;
/// regressive: |ω − j|.
pub fn describe(v: Option<&CVec>, blades: usize, bs: usize, dof: &'static str, pair: bool, frequency: f64, per_rev: f64) -> Description {
    let Some(v) = v.filter(|_| blades > 1) else {
        let shares = BTreeMap::new();
        return Description { shares, name: dof.to_string(), fixed_frame_frequency: None };
    };
    let v = v.as_slice();
    let sh = shares(v, blades, bs);
    let inflow = v.len() > blades * bs;
    let all: &[&str] = if bs == 4 { &DOFS } else { &DOFS[..1] };
    let dofs: Vec<&str> = match dof {
        "inflow" => vec![],
        d if !inflow && all.contains(&d) => vec![d],
        _ => all.to_vec(),
    };
    let gs = groups(&sh, blades, &dofs, dof == "inflow" || dofs.is_empty());
    let (best, _) = gs.iter().fold(("".to_string(), -1.0), |acc, (k, s)| if *s > acc.1 { (k.clone(), *s) } else { acc });
    let mut fixed = None;
    let name = match best.split_once(" cyclic ") {
        Some((d, j)) => {
            let j: usize = j.parse().unwrap_or(1);
            let harmonic = format!("{j}c/{j}s");
            if !pair {
                format!("{d} cyclic ({harmonic})")
            } else {
                let di = DOFS.iter().position(|x| *x == d).unwrap_or(0);
                let m_negative = whirl(v, blades, bs, di, j) > 0.0;
                let k = (per_rev - frequency).round();
                let omega_positive = (per_rev - frequency - k).abs() <= (per_rev + frequency - (per_rev + frequency).round()).abs();
                let progressive = m_negative == omega_positive;
                let f = if progressive { per_rev + j as f64 } else { (per_rev - j as f64).abs() };
                fixed = Some(f);
                let sense = if progressive { "progressive" } else { "regressive" };
                format!("{d} {sense} ({harmonic}), {f:.2}/rev in the fixed frame")
            }
        }
        None => best,
    };
    Description { shares: sh, name, fixed_frame_frequency: fixed }
}

/// Eigenvectors for the multipliers `ls` (all with Im ≥ 0) of Φ, `given` where the solver
/// gave one. A cluster of c equal multipliers (identical uncoupled blades) spans a
/// c-dimensional eigenspace whose single inverse-iteration vector says nothing of its
/// multiblade make-up: there each member gets the vector of the eigenspace most in one
/// interblade phase pattern m (blade k ∝ e^{2πimk/n}), the c patterns with the largest
/// weight, each once. In hover the eigenspace holds these patterns exactly.
pub fn vectors(phi: &DMatrix<f64>, ls: &[Complex<f64>], given: &[Option<CVec>], blades: usize, bs: usize) -> Vec<Option<CVec>> {
    let mut out: Vec<Option<CVec>> = given.to_vec();
    if blades < 2 {
        return out;
    }
    let mut done = vec![false; ls.len()];
    for i in 0..ls.len() {
        if done[i] {
            continue;
        }
        let tol = 1e-7 * ls[i].norm().max(1e-300);
        let cluster: Vec<usize> = (i..ls.len()).filter(|&k| !done[k] && (ls[k] - ls[i]).norm() <= tol).collect();
        for &k in &cluster {
            done[k] = true;
        }
        if cluster.len() == 1 && out[i].is_some() {
            continue;
        }
        if let Some(vs) = eigenspace(phi, ls[i], cluster.len()).map(|q| by_pattern(&q, blades, bs)) {
            for (&k, v) in cluster.iter().zip(vs) {
                out[k] = Some(v);
            }
        }
    }
    out
}

/// An orthonormal basis (N×c) of the eigenspace of Φ near `l`: inverse iteration from c
/// different starting vectors, then modified Gram-Schmidt; None if they fall together.
fn eigenspace(phi: &DMatrix<f64>, l: Complex<f64>, c: usize) -> Option<DMatrix<Complex<f64>>> {
    let n = phi.nrows();
    let eps = 1e-10 * l.norm().max(1e-300);
    let shift = l + Complex::new(eps, eps);
    let lu = DMatrix::from_fn(n, n, |i, j| Complex::new(phi[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) }).lu();
    let mut q = DMatrix::from_fn(n, c, |i, j| Complex::new(((i * 7 + j * 13 + 1) % 11) as f64 + 0.5, ((i * 3 + j * 5) % 7) as f64 - 3.0));
    for _ in 0..2 {
        q = lu.solve(&q)?;
        for j in 0..c {
            for p in 0..j {
                let dot = q.column(p).dotc(&q.column(j));
                let qp = q.column(p).clone_owned();
                q.column_mut(j).axpy(-dot, &qp, Complex::new(1.0, 0.0));
            }
            let nj = q.column(j).norm();
            if !(nj.is_finite() && nj > 1e-8 * q.norm()) {
                return None;
            }
            q.column_mut(j).unscale_mut(nj);
        }
    }
    Some(q)
}

/// For the eigenspace basis `q`: the vectors most in each interblade phase pattern, the
/// c (= columns of q) strongest patterns, strongest first.
fn by_pattern(q: &DMatrix<Complex<f64>>, blades: usize, bs: usize) -> Vec<CVec> {
    let c = q.ncols();
    let mut cand: Vec<(f64, usize, CVec)> = (0..blades)
        .map(|m| {
            // P_m q: each blade slot replaced by its pattern-m part, inflow states dropped.
            let pq = DMatrix::from_fn(q.nrows(), c, |r, j| {
                if r >= blades * bs {
                    return Complex::new(0.0, 0.0);
                }
                let (k, slot) = (r / bs, r % bs);
                let sum: Complex<f64> = (0..blades).map(|l| q[(l * bs + slot, j)] * Complex::from_polar(1.0, TAU * (m * (k + blades - l) % blades) as f64 / blades as f64)).sum();
                sum / blades as f64
            });
            let h = q.adjoint() * pq;
            // Dominant eigenvector of the Hermitian c×c compression by power iteration.
            let mut y = DVector::from_fn(c, |j, _| Complex::new(1.0 + j as f64 * 0.37, 0.1));
            for _ in 0..60 {
                let hy = &h * &y;
                let ny = hy.norm();
                if ny < 1e-300 {
                    break;
                }
                y = hy.unscale(ny);
            }
            let weight = y.dotc(&(&h * &y)).re;
            let v = q * y;
            let nv = v.norm().max(1e-300);
            (weight, m, v.unscale(nv))
        })
        .collect();
    sort_by(&mut cand, |a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    cand.into_iter().take(c).map(|x| x.2).collect::<Vec<_>>().into_iter().chain(std::iter::repeat_with(|| q.column(0).clone_owned())).take(c).collect()
}
