//! Mode shapes (`Mode::shape`) checked against an eigen-decomposition they do not use: the
//! null space of Φ − ΛI by nalgebra's complex SVD (the library finds shapes by inverse
//! iteration). Also their normalisation, real shapes of real multipliers, flap-only blades,
//! and where the copies of a mode of an uncoupled n-blade rotor live.

use floquet_lab::api::{run_ftm, FtmConfig, FtmReport};
use floquet_lab::response::{run_response, Initial};
use floquet_lab::stability::{BladeShape, Mode};
use nalgebra::{Complex, DMatrix, DVector};

type C = Complex<f64>;

fn report(preset: &str, f: impl FnOnce(&mut FtmConfig)) -> FtmReport {
    let mut c = FtmConfig::preset(preset).unwrap();
    c.tol = Some(1e-10);
    f(&mut c);
    run_ftm(&c).unwrap()
}

/// An orthonormal basis (columns) of the null space of the n×n `m`: the right singular
/// vectors whose singular value is at most `rel` times the largest.
fn null_space(m: DMatrix<C>, rel: f64) -> DMatrix<C> {
    let n = m.ncols();
    let svd = m.try_svd(true, true, 1e-15, 10_000).expect("the SVD converges");
    let vt = svd.v_t.unwrap();
    let top = svd.singular_values.max();
    let cols: Vec<DVector<C>> = (0..n).filter(|&k| svd.singular_values[k] <= rel * top).map(|k| vt.row(k).adjoint()).collect();
    assert!(!cols.is_empty(), "Φ − ΛI has no singular value under {rel:e} of the largest: {}", svd.singular_values);
    DMatrix::from_columns(&cols)
}

fn shifted(phi: &[f64], n: usize, l: C) -> DMatrix<C> {
    DMatrix::from_fn(n, n, |i, j| C::new(phi[i * n + j], 0.0) - if i == j { l } else { C::new(0.0, 0.0) })
}

/// The displacements of a shape in state order: β, ζ of each blade (β alone when flap-only).
fn displacements(shape: &[BladeShape], bs: usize) -> DVector<C> {
    if bs == 2 {
        return DVector::from_iterator(shape.len(), shape.iter().map(|b| b.flap.c()));
    }
    DVector::from_iterator(shape.len() * 2, shape.iter().flat_map(|b| [b.flap.c(), b.lag.map_or(C::new(f64::NAN, 0.0), |z| z.c())]))
}

fn is_displacement(i: usize, bs: usize) -> bool {
    i % bs < bs / 2
}

/// The shape as a combination of the null space's displacement parts: the relative residual
/// of the least-squares fit, and the full vector it reconstructs.
fn fit(null: &DMatrix<C>, bs: usize, d: &DVector<C>) -> (f64, DVector<C>) {
    let n = null.nrows();
    let rows: Vec<usize> = (0..n).filter(|&i| is_displacement(i, bs)).collect();
    let dn = DMatrix::from_fn(rows.len(), null.ncols(), |r, c| null[(rows[r], c)]);
    let c = dn.clone().svd(true, true).solve(d, 1e-14).unwrap();
    ((&dn * &c - d).norm() / d.norm(), null * c)
}

/// Every mode's shape is the displacement part of an eigenvector of Φ for its multiplier.
fn check_eigen(r: &FtmReport) -> f64 {
    let (n, blades) = (r.n, r.config.blades);
    let bs = n / blades;
    let phi = DMatrix::from_row_slice(n, n, &r.ftm).map(|x| C::new(x, 0.0));
    let mut worst = 0.0f64;
    for (k, m) in r.modes.iter().enumerate() {
        assert_eq!(m.shape.len(), blades, "mode {}: {} blades in the shape", k + 1, m.shape.len());
        let d = displacements(&m.shape, bs);
        if bs == 2 {
            assert!(m.shape.iter().all(|b| b.lag.is_none()), "a flap-only blade has a lag amplitude");
        } else {
            assert!(m.shape.iter().all(|b| b.lag.is_some()), "a flap-lag blade has no lag amplitude");
        }
        // The eigenvectors for Λ to 1e-10 (a repeated multiplier's copies differ by rounding).
        let null = null_space(shifted(&r.ftm, n, m.multiplier.c()), 1e-10);
        let (res, v) = fit(&null, bs, &d);
        let eig = (&phi * &v - &v * m.multiplier.c()).norm() / v.norm();
        assert!(res <= 1e-8, "{:?} mode {}: the shape is {res:e} (relative) from the displacements of the eigenvectors for Λ ({} of them)", r.config.preset, k + 1, null.ncols());
        assert!(eig <= 1e-8, "mode {}: |Φv − Λv| / |v| = {eig:e}", k + 1);
        worst = worst.max(res);
    }
    worst
}

/// The largest modulus is 1, and that component is exactly 1 + 0i.
fn check_normalised(m: &Mode) {
    let all: Vec<C> = m.shape.iter().flat_map(|b| std::iter::once(b.flap.c()).chain(b.lag.map(|z| z.c()))).collect();
    let top = all.iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert_eq!(top, 1.0, "largest modulus {top}");
    assert!(all.iter().any(|z| z.re == 1.0 && z.im == 0.0), "no component is exactly 1 + 0i: {all:?}");
}

#[test]
fn shapes_are_eigenvector_displacements_normalised_to_one() {
    let cases = [
        report("paper-nearest", |_| {}),
        report("paper-3-blade", |_| {}),
        report("paper-5-blade", |_| {}),
        report("hover", |c| c.blades = 3),
        report("classic-flap", |c| c.blades = 2),
        // Two real negative multipliers (a lag pair locked at ½/rev) and a flap pair.
        report("paper-nearest", |c| c.params.th0 = 0.58),
    ];
    for r in &cases {
        let worst = check_eigen(r);
        println!("{:?}, {} blades: largest shape residual {worst:.1e}", r.config.preset, r.config.blades);
        for m in &r.modes {
            check_normalised(m);
        }
    }
    // A real multiplier's shape is real up to rounding.
    let locked = &cases[5];
    let reals: Vec<&Mode> = locked.modes.iter().filter(|m| !m.pair).collect();
    assert_eq!(reals.len(), 2, "θ0 = 0.58 no longer locks the lag pair");
    for m in reals {
        let im = m.shape.iter().map(|b| b.flap.im.abs().max(b.lag.unwrap().im.abs())).fold(0.0, f64::max);
        assert!(im <= 1e-12, "a real multiplier's shape has an imaginary part {im:e}");
    }
}

/// The blades a shape moves (a component above 1e-12) and whether any other is exactly zero.
fn moving(m: &Mode) -> Vec<usize> {
    let amp = |b: &BladeShape| b.flap.c().norm().max(b.lag.map_or(0.0, |z| z.c().norm()));
    m.shape.iter().enumerate().filter(|(_, b)| amp(b) > 1e-12).map(|(i, _)| i).collect()
}

#[test]
fn each_copy_of_an_uncoupled_rotors_mode_lives_on_one_blade_of_its_own() {
    for (preset, blades) in [("paper-3-blade", 3), ("paper-5-blade", 5), ("hover", 3), ("classic-flap", 4)] {
        let r = report(preset, |c| c.blades = blades);
        let (n, bs) = (r.n, r.n / blades);
        // The copies of one single-blade mode: n modes in a row of (nearly) one multiplier.
        assert_eq!(r.modes.len() % blades, 0);
        for group in r.modes.chunks(blades) {
            let l = group[0].multiplier.c();
            assert!(group.iter().all(|m| (m.multiplier.c() - l).norm() < 1e-6 * l.norm()), "{preset}: the modes do not come in {blades} copies");
            let mut on: Vec<usize> = Vec::new();
            for m in group {
                let b = moving(m);
                assert_eq!(b.len(), 1, "{preset}: a copy moves blades {b:?}, not one");
                // Every other blade is exactly still (Φ is block diagonal).
                for (i, s) in m.shape.iter().enumerate().filter(|(i, _)| *i != b[0]) {
                    assert!(s.flap.re == 0.0 && s.flap.im == 0.0 && s.lag.is_none_or(|z| z.re == 0.0 && z.im == 0.0), "blade {i} moves a little");
                }
                // Its blade's shape is the shape of that blade's own block of Φ (4×4 or 2×2).
                let o = b[0] * bs;
                let block: Vec<f64> = (0..bs).flat_map(|i| (0..bs).map(move |j| (i, j))).map(|(i, j)| r.ftm[(o + i) * n + o + j]).collect();
                let null = null_space(shifted(&block, bs, m.multiplier.c()), 1e-9);
                assert_eq!(null.ncols(), 1);
                let s = &m.shape[b[0]];
                let d = displacements(std::slice::from_ref(s), bs);
                let (res, _) = fit(&null, bs, &d);
                assert!(res <= 1e-8, "{preset}: blade {}'s shape is {res:e} from its block's", b[0] + 1);
                on.push(b[0]);
            }
            on.sort();
            assert_eq!(on, (0..blades).collect::<Vec<_>>(), "{preset}: the {blades} copies do not take a blade each");
        }
        // In hover A is constant: every blade's copy has the same shape.
        if preset == "hover" {
            for group in r.modes.chunks(blades) {
                let s0 = group[0].shape[moving(&group[0])[0]];
                for m in group {
                    let s = m.shape[moving(m)[0]];
                    assert!((s.flap.c() - s0.flap.c()).norm() < 1e-8 && (s.lag.unwrap().c() - s0.lag.unwrap().c()).norm() < 1e-8, "hover: the copies' shapes differ");
                }
            }
        }
    }
}


/// A response started from mode k starts from the real part of the eigenvector its shape
/// shows: the same displacements, and on an uncoupled rotor the same one blade.
#[test]
fn a_response_from_a_mode_starts_from_its_shape() {
    let mut cfg = FtmConfig::preset("paper-3-blade").unwrap();
    cfg.tol = Some(1e-10);
    let r = run_ftm(&cfg).unwrap();
    for k in 1..=r.modes.len() {
        let resp = run_response(&cfg, 1, &Initial::Mode(k)).unwrap();
        let shape = &r.modes[k - 1].shape;
        for (b, s) in shape.iter().enumerate() {
            let (beta, zeta) = (resp.x0[4 * b], resp.x0[4 * b + 1]);
            assert!((beta - s.flap.re).abs() <= 1e-12 && (zeta - s.lag.unwrap().re).abs() <= 1e-12, "mode {k} blade {}: x0 ({beta}, {zeta}), shape ({}, {})", b + 1, s.flap.re, s.lag.unwrap().re);
            if moving(&r.modes[k - 1]) != [b] {
                assert!(resp.x0[4 * b..4 * b + 4].iter().all(|&x| x == 0.0), "mode {k}: the start moves blade {} too", b + 1);
            }
        }
    }
}
