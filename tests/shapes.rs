//! Mode shapes (`Mode::shape`) checked against an eigen-decomposition they do not use: the
//! null space of Φ − ΛI by nalgebra's complex SVD (the library finds shapes by inverse
//! iteration). Also their normalisation, real shapes of real multipliers, flap-only blades,
//! and where the copies of a mode of an uncoupled n-blade rotor live.

use floquet_lab::api::{run_ftm, FtmConfig, FtmReport};
use floquet_lab::analysis::response::{run_response, Initial};
use floquet_lab::floquet::spectrum::{BladeShape, Mode};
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
        // The eigenvectors for Λ to 1e-7: the copies of a repeated multiplier differ by the
        // integration error, and a shape may be any vector of their eigenspace (the one its
        // multiblade name describes); |Φv − Λv| below checks it is an eigenvector still.
        let null = null_space(shifted(&r.ftm, n, m.multiplier.c()), 1e-7);
        let (res, v) = fit(&null, bs, &d);
        let eig = (&phi * &v - &v * m.multiplier.c()).norm() / v.norm();
        assert!(res <= 1e-8, "{:?} mode {}: the shape is {res:e} (relative) from the displacements of the eigenvectors for Λ ({} of them)", r.config.preset, k + 1, null.ncols());
        assert!(eig <= 1e-8, "mode {}: |Φv − Λv| / |v| = {eig:e}", k + 1);
        worst = worst.max(res);
    }
    worst
}

/// The largest modulus is 1 (to 1e-6), and one component is exactly 1 + 0i.
fn check_normalised(m: &Mode) {
    let all: Vec<C> = m.shape.iter().flat_map(|b| std::iter::once(b.flap.c()).chain(b.lag.map(|z| z.c()))).collect();
    let top = all.iter().map(|z| z.norm()).fold(0.0, f64::max);
    // The first component of the largest modulus to 1e-6 is the one scaled to 1.
    assert!((1.0..=1.0 + 1e-6).contains(&top), "largest modulus {top}");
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

#[test]
fn in_hover_each_copy_of_a_mode_shows_the_multiblade_pattern_its_name_says() {
    // In hover the n copies of a blade mode are the multiblade patterns exactly: blade k
    // moves as e^{2πi m k / n} times blade 0, with m = 0 (collective), n/2 (differential)
    // and ±1 (the cyclic pair, one direction for progressive, the other for regressive).
    for blades in [3, 4] {
        let r = report("hover", |c| c.blades = blades);
        let bs = r.n / blades;
        let mut steps: Vec<(String, f64)> = Vec::new();
        for m in &r.modes {
            let b0 = m.shape[0].flap.c();
            assert!(b0.norm() > 1e-6, "{}: blade 1 does not move", m.name);
            // The same amplitude on every blade, and one phase step from blade to blade.
            let step = (m.shape[1].flap.c() / b0).arg();
            for (k, s) in m.shape.iter().enumerate() {
                let want = b0 * C::from_polar(1.0, step * k as f64);
                assert!((s.flap.c() - want).norm() < 1e-7, "{} ({blades} blades): blade {} is not blade 1 turned by {step} per blade", m.name, k + 1);
            }
            let expected = if m.name.contains("collective") {
                Some(0.0)
            } else if m.name.contains("differential") {
                Some(std::f64::consts::PI)
            } else {
                None
            };
            match expected {
                Some(e) => assert!((step.abs() - e).abs() < 1e-7, "{}: phase step {step}", m.name),
                None => {
                    assert!(m.name.contains("progressive") || m.name.contains("regressive"), "{}", m.name);
                    assert!((step.abs() - std::f64::consts::TAU / blades as f64).abs() < 1e-7, "{}: phase step {step}", m.name);
                }
            }
            steps.push((m.name.clone(), step));
        }
        // Progressive and regressive step opposite ways, for each dof.
        for dof in ["flap", "lag"] {
            let of = |w: &str| steps.iter().find(|(n, _)| n.starts_with(dof) && n.contains(w)).map(|(_, s)| *s).unwrap();
            assert!(of("progressive") * of("regressive") < 0.0, "{dof}: progressive {} and regressive {} step the same way", of("progressive"), of("regressive"));
        }
        assert_eq!(bs, 4);
    }
}

/// A response started from mode k starts from the real part of the eigenvector its shape
/// shows: the same displacements.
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
        }
    }
}
