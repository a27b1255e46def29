//! Blades coupled by 3-state dynamic inflow (docs/inflow.md): the new Jacobian columns and
//! rows against finite differences, the reference cases of tests/data/inflow_cases.json
//! (an independent implementation), and the checks of docs/inflow.md: coupling off, the
//! hover multiblade eigenvalues, the quasi-steady limit, Liouville, the schemes.

use floquet_lab::api::{self, FtmConfig, FtmRequest};
use floquet_lab::floquet::{ftm, Scheme};
use floquet_lab::integrators::Method;
use floquet_lab::model::dual::D7;
use floquet_lab::model::inflow::{InflowKind, InflowMass, InflowMassflow};
use floquet_lab::model::{Blade, EvalMode, RotorParams, Variant};
use floquet_lab::floquet::spectrum::{self, C64};
use nalgebra::DMatrix;
use serde_json::Value;
use std::f64::consts::TAU;

fn cases() -> Vec<Value> {
    let v: Value = serde_json::from_str(include_str!("data/inflow_cases.json")).expect("the data file is JSON");
    v["cases"].as_array().unwrap().clone()
}

/// The preset that stands for a reference case.
fn preset_of(case: &str) -> &'static str {
    match case {
        "hover_n3" => "inflow-3-blade-hover",
        "hover_n4" => "inflow-4-blade-hover",
        "mu0.2_n3" => "inflow-3-blade-mu0.2",
        "mu0.3_n4" => "inflow-4-blade-mu0.3",
        "mu0.3_n3_HaQuang_PP128" => "inflow-3-blade-mu0.3-haquang",
        other => panic!("no preset for case {other}"),
    }
}

/// A preset's configuration with DOP853 at rtol = atol = 1e-12, as the reference used.
fn tight(preset: &str) -> FtmConfig {
    let mut c = FtmConfig::preset(preset).unwrap();
    c.method = Method::Dop853;
    c.tol = Some(1e-12);
    c
}

fn exps(v: &Value) -> Vec<C64> {
    v.as_array().unwrap().iter().map(|p| C64 { re: p[0].as_f64().unwrap(), im: p[1].as_f64().unwrap() }).collect()
}

/// The largest distance between two equally long sets of exponents, paired greedily by
/// increasing distance; with `modulo_i` imaginary parts count modulo 1 (exponents of Φ(2π)
/// against eigenvalues of a constant matrix).
fn distance(a: &[C64], b: &[C64], modulo_i: bool) -> f64 {
    assert_eq!(a.len(), b.len(), "sets of different sizes: {a:?} against {b:?}");
    let d = |x: &C64, y: &C64| {
        let mut di = x.im - y.im;
        if modulo_i {
            di -= di.round();
        }
        (x.re - y.re).hypot(di)
    };
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            cand.push((d(x, y), i, j));
        }
    }
    cand.sort_by(|p, q| p.0.partial_cmp(&q.0).unwrap());
    let (mut ua, mut ub, mut worst, mut paired) = (vec![false; a.len()], vec![false; b.len()], 0.0f64, 0);
    for (dist, i, j) in cand {
        if !ua[i] && !ub[j] {
            ua[i] = true;
            ub[j] = true;
            worst = worst.max(dist);
            paired += 1;
        }
    }
    assert_eq!(paired, a.len());
    worst
}

/// Eigenvalues of a row-major matrix.
fn eig(a: &[f64], n: usize) -> Vec<C64> {
    DMatrix::from_row_slice(n, n, a).complex_eigenvalues().iter().map(|&c| C64::from(c)).collect()
}

/// A small deterministic generator, so the "random" states are the same on every run.
struct Lcg(u64);
impl Lcg {
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// (β″, ζ″, τ_T, τ_s, τ_c) in f64 at (y, ν).
fn response(blade: &Blade, psi: f64, y: &[f64; 4], nu: &[f64; 3]) -> [f64; 5] {
    let ((ddb, ddz), t) = blade.inflow_response(psi, y, nu);
    [ddb, ddz, t[0], t[1], t[2]]
}

#[test]
fn coupled_jacobian_matches_finite_differences_at_random_states() {
    let mut rng = Lcg(20261215);
    for variant in [Variant::Exact, Variant::Small] {
        for case in 0..8 {
            // Every parameter the blade reads, drawn in its range (elastic coupling in half the cases).
            let mut p = RotorParams::default();
            let ranges = [("mu", 0.0, 0.5), ("th0", 0.0, 0.3), ("thc", -0.05, 0.05), ("ths", -0.05, 0.05), ("thtw", -0.2, 0.0),
                ("lam", 0.0, 0.08), ("kb", -0.5, 0.5), ("kz", -0.5, 0.5), ("cs", 0.0, 0.1), ("wz", 0.6, 1.5), ("p", 1.05, 1.3),
                ("R", if case >= 4 { 0.1 } else { 0.0 }, if case >= 4 { 1.0 } else { 0.0 })];
            for (name, lo, hi) in ranges {
                p.set(name, rng.range(lo, hi)).unwrap();
            }
            let blade = Blade::new(p, variant);
            for _ in 0..20 {
                let psi = rng.range(0.0, TAU);
                let y = [rng.range(-0.3, 0.3), rng.range(-0.1, 0.1), rng.range(-0.3, 0.3), rng.range(-0.1, 0.1)];
                // At ν = 0 the blade rows are the uncoupled Jacobian and F is the blade's own.
                let (jb, jt) = blade.coupled_jacobian(psi, &y);
                let (f, j4) = blade.rhs_and_jacobian(psi, &y);
                let f0 = response(&blade, psi, &y, &[0.0; 3]);
                for r in 0..2 {
                    assert!((f0[r] - f[2 + r]).abs() <= 1e-14 * (1.0 + f[2 + r].abs()), "{variant:?}: F with ν = 0 differs");
                    for c in 0..4 {
                        assert!((jb[r][c] - j4[r][c]).abs() <= 1e-13 * (1.0 + j4[r][c].abs()), "{variant:?}: blade rows differ");
                    }
                }
                // The Jacobian at a state with inflow, and at ν = 0, against central differences.
                let nu = [rng.range(-0.02, 0.02), rng.range(-0.02, 0.02), rng.range(-0.02, 0.02)];
                for (at_nu, rows) in [([0.0; 3], [jb[0], jb[1], jt[0], jt[1], jt[2]]), (nu, dual_rows(&blade, psi, &y, &nu))] {
                    let mut z = [0.0; 7];
                    z[..4].copy_from_slice(&y);
                    z[4..].copy_from_slice(&at_nu);
                    for c in 0..7 {
                        let h = 1e-6;
                        let (mut zp, mut zm) = (z, z);
                        zp[c] += h;
                        zm[c] -= h;
                        let split = |z: &[f64; 7]| ([z[0], z[1], z[2], z[3]], [z[4], z[5], z[6]]);
                        let ((yp, np), (ym, nm)) = (split(&zp), split(&zm));
                        let (fp, fm) = (response(&blade, psi, &yp, &np), response(&blade, psi, &ym, &nm));
                        for r in 0..5 {
                            let fd = (fp[r] - fm[r]) / (2.0 * h);
                            assert!(
                                (fd - rows[r][c]).abs() <= 1e-7 * (1.0 + rows[r][c].abs()),
                                "{variant:?} case {case}: ∂out{r}/∂z{c} = {} but finite differences give {fd} (ψ = {psi}, y = {y:?}, ν = {at_nu:?})",
                                rows[r][c]
                            );
                        }
                    }
                }
            }
        }
    }
}

/// All five rows' gradients by dual numbers at (y, ν).
fn dual_rows(blade: &Blade, psi: f64, y: &[f64; 4], nu: &[f64; 3]) -> [[f64; 7]; 5] {
    let yd: [D7; 4] = std::array::from_fn(|i| D7::var(y[i], i));
    let nd: [D7; 3] = std::array::from_fn(|i| D7::var(nu[i], 4 + i));
    let ((ddb, ddz), t) = blade.inflow_response(psi, &yd, &nd);
    [ddb.d, ddz.d, t[0].d, t[1].d, t[2].d]
}

/// docs/inflow.md §3: in hover with the textbook geometry the loads' own inflow
/// derivative summed over the blades is −(σa/2)·diag(k/2, k/8, k/8), whatever the coning.
#[test]
fn hover_self_coupling_has_its_closed_form() {
    let p = RotorParams { mu: 0.0, lam: 0.05, th0: 0.17, ..RotorParams::default() };
    let k = 1.0 + p.kd * p.cd0 / p.a;
    let blade = Blade::new(p.clone(), Variant::Small);
    for n in [3usize, 4, 5] {
        let mut d = [[0.0; 3]; 3];
        for b in 0..n {
            let psi = 0.3 + TAU * b as f64 / n as f64;
            let (_, jt) = blade.coupled_jacobian(psi, &[0.05, 0.003, 0.0, 0.0]);
            for i in 0..3 {
                for j in 0..3 {
                    d[i][j] += p.sigma / n as f64 * jt[i][4 + j];
                }
            }
        }
        let want = [k / 2.0, k / 8.0, k / 8.0];
        for i in 0..3 {
            for j in 0..3 {
                let w = if i == j { -p.sigma * p.a / 2.0 * want[i] } else { 0.0 };
                assert!((d[i][j] - w).abs() < 1e-15, "n = {n}: D̄[{i}][{j}] = {} against {w}", d[i][j]);
            }
        }
    }
}

/// The largest difference between a report's M, K and a reference case's.
fn operator_error(m: &floquet_lab::model::inflow::InflowModel, inf: &Value) -> f64 {
    let mut err = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let mij = if i == j { m.m[i] } else { 0.0 };
            err = err.max((mij - inf["M"][i][j].as_f64().unwrap()).abs());
            err = err.max((m.k[i][j] - inf["K"][i][j].as_f64().unwrap()).abs());
        }
    }
    err
}

#[test]
fn reference_cases_are_reproduced_with_their_trim() {
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let cfg = tight(preset_of(name));
        assert_eq!(cfg.blades as u64, case["n"].as_u64().unwrap(), "{name}: blades");
        let r = api::run_ftm(&cfg).unwrap();
        assert_eq!(r.n as u64, case["N"].as_u64().unwrap());
        // The trim: controls, inflow and the orbit's start.
        let (p, t) = (&case["params"], &case["trim"]);
        let mut trim_err = 0.0f64;
        for (got, key) in [(r.trim.th0, "th0"), (r.trim.thc, "thc"), (r.trim.ths, "ths"), (r.trim.lam, "lam")] {
            trim_err = trim_err.max((got - p[key].as_f64().unwrap()).abs());
        }
        for c in 0..4 {
            trim_err = trim_err.max((r.trim.y0[c] - t["y_star_0"][c].as_f64().unwrap()).abs());
        }
        trim_err = trim_err.max((r.trim.beta0 - t["beta0"].as_f64().unwrap()).abs());
        assert!(trim_err < 1e-10, "{name}: trim differs by {trim_err:e}");
        // The inflow operator.
        let (m, inf) = (r.inflow.as_ref().unwrap(), &case["inflow"]);
        let mut op_err = operator_error(m, inf);
        for (got, key) in [(m.v_t, "V_T"), (m.v, "V"), (m.chi, "chi"), (m.x, "X"), (m.lam_i, "lam_i"), (m.ct, "CT")] {
            op_err = op_err.max((got - inf[key].as_f64().unwrap()).abs());
        }
        assert!(op_err < 1e-10, "{name}: M, K or the mass flow differ by {op_err:e}");
        // The exponents, and Liouville: Σ Re η = ⟨tr A⟩ and det Φ = e^{∫tr A}.
        let d = distance(&r.exponents, &exps(&case["exponents"]), false);
        let mean_trace = r.trace_integral / TAU;
        let sum_re: f64 = r.exponents.iter().map(|e| e.re).sum();
        let trace_err = (mean_trace - case["mean_trace_A"].as_f64().unwrap()).abs();
        println!("{name}: exponents within {d:.2e}, trim {trim_err:.2e}, M/K {op_err:.2e}, ⟨tr A⟩ {trace_err:.2e}, Liouville {:.2e}", r.liouville_error);
        assert!(d < 5e-9, "{name}: exponents differ from the reference by {d:e}");
        assert!(trace_err < 1e-10, "{name}: ⟨tr A⟩ = {mean_trace} against {}", case["mean_trace_A"]);
        assert!((sum_re - mean_trace).abs() < 1e-10, "{name}: Σ Re η = {sum_re} against ⟨tr A⟩ = {mean_trace}");
        assert!(r.liouville_error < 1e-9, "{name}: Liouville error {:e}", r.liouville_error);
        assert!(r.repeat_error.is_none(), "coupled blades do not repeat");
    }
}

/// docs/inflow.md §8 (a): with the border switched off the exponents are n copies of the
/// single-blade set (the reference file's) and the eigenvalues of −M⁻¹K (from its M, K).
#[test]
fn coupling_off_gives_the_uncoupled_set_and_the_inflow_eigenvalues() {
    for case in cases().iter().filter(|c| c["name"] == "mu0.2_n3" || c["name"] == "mu0.3_n4") {
        let cfg = tight(preset_of(case["name"].as_str().unwrap()));
        let (mut rotor, _, _) = api::build_rotor(&cfg).unwrap();
        rotor.coupling_mut().unwrap().model.border_scale = 0.0;
        let f = ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &cfg.options()).unwrap();
        let (got, _) = api::spectrum(&f.phi, f.n).unwrap();
        let mut want = Vec::new();
        for _ in 0..cfg.blades {
            want.extend(exps(&case["uncoupled_single_blade_exponents"]));
        }
        let inf = &case["inflow"];
        let a: Vec<f64> = (0..9).map(|e| -inf["K"][e / 3][e % 3].as_f64().unwrap() / inf["M"][e / 3][e / 3].as_f64().unwrap()).collect();
        want.extend(eig(&a, 3));
        let d = distance(&got, &want, true);
        println!("{}: coupling off within {d:.2e}", case["name"]);
        assert!(d < 1e-10, "{}: {d:e}", case["name"]);
    }
}

/// docs/inflow.md §7: in hover the FTM exponents are, modulo i, the eigenvalues of the
/// constant-coefficient system in multiblade coordinates, assembled here from the blade's
/// partials at the blades' azimuths (not from the rotor's A(ψ)).
#[test]
fn hover_exponents_are_the_multiblade_eigenvalues() {
    for (preset, blades) in [("inflow-3-blade-hover", 3usize), ("inflow-4-blade-hover", 4)] {
        let cfg = tight(preset);
        let r = api::run_ftm(&cfg).unwrap();
        let (rotor, _, _) = api::build_rotor(&cfg).unwrap();
        let model = rotor.coupling().unwrap().model.clone();
        let (mbc, a0) = multiblade_matrix(&rotor.blade, &rotor.orbit, blades, &model);
        let size = (mbc.len() as f64).sqrt() as usize;
        let d = distance(&r.exponents, &eig(&mbc, size), true);
        println!("{preset}: FTM against multiblade eigenvalues {d:.2e}");
        assert!(d < 1e-9, "{preset}: {d:e}");
        // The uncoupled blade (and the reactionless pair of n = 4) is A0's spectrum.
        let case = cases().into_iter().find(|c| c["name"] == if blades == 3 { "hover_n3" } else { "hover_n4" }).unwrap();
        let d0 = distance(&eig(&a0, 4), &exps(&case["uncoupled_single_blade_exponents"]), true);
        assert!(d0 < 1e-9, "{preset}: A0 against the uncoupled blade {d0:e}");
        check_names_against_multiblade(preset, &r.modes, &mbc, size, blades);
    }
}

/// Each mode's name against the constant-coefficient multiblade system: the eigenvalue s of
/// the same damping (to 1e-9) has |Im s| = the named fixed-frame frequency (a cyclic pair:
/// ω + 1 progressive, |ω − 1| regressive; collective and differential: ω itself), and its
/// eigenvector's largest block (collective, 1c + 1s, differential, inflow) is the named one.
fn check_names_against_multiblade(preset: &str, modes: &[spectrum::Mode], mbc: &[f64], size: usize, blades: usize) {
    use nalgebra::Complex;
    let m = DMatrix::from_row_slice(size, size, mbc).map(|x| Complex::new(x, 0.0));
    let spectrum = eig(mbc, size);
    for mode in modes.iter().filter(|m| m.pair && !m.name.starts_with("inflow")) {
        let s = spectrum
            .iter()
            .filter(|s| s.im > 0.0 && (s.re - mode.damping).abs() < 1e-9)
            .min_by(|a, b| (a.re - mode.damping).abs().total_cmp(&(b.re - mode.damping).abs()))
            .unwrap_or_else(|| panic!("{preset}: no multiblade eigenvalue for {}", mode.name));
        let named = mode.fixed_frame_frequency.unwrap_or(mode.per_rev);
        println!("{preset}: {:<55} s = {:.6} + {:.6}i", mode.name, s.re, s.im);
        assert!((s.im - named).abs() < 1e-8, "{preset}: {} but the multiblade eigenvalue is {s:?}", mode.name);
        // The eigenvector by inverse iteration, and its blocks' squared norms.
        let shift = Complex::new(s.re + 1e-9, s.im + 1e-9);
        let lu = (m.clone() - DMatrix::from_diagonal_element(size, size, shift)).lu();
        let mut x = nalgebra::DVector::from_element(size, Complex::new(1.0, 0.3));
        for _ in 0..3 {
            x = lu.solve(&x).unwrap();
            x.unscale_mut(x.norm());
        }
        let block = |b: usize| (0..4).map(|i| x[4 * b + i].norm_sqr()).sum::<f64>();
        let nb = (size - 3) / 4;
        let flap_lag = |b: usize| {
            let (f, l) = ([0, 2].iter().map(|&i| x[4 * b + i].norm_sqr()).sum::<f64>(), [1, 3].iter().map(|&i| x[4 * b + i].norm_sqr()).sum::<f64>());
            if f > l { "flap" } else { "lag" }
        };
        let (coll, cyc, diff) = (block(0), block(1) + block(2), if nb == 4 { block(3) } else { 0.0 });
        let (which, b) = if coll >= cyc && coll >= diff { ("collective", 0) } else if cyc >= diff { ("1c/1s", 1) } else { ("differential", 3) };
        assert!(mode.name.contains(which), "{preset}: {} but the multiblade eigenvector is mostly {which}", mode.name);
        assert!(mode.name.starts_with(flap_lag(b)), "{preset}: {} but the multiblade eigenvector is {}", mode.name, flap_lag(b));
        assert_eq!(blades % 2 == 0, nb == 4);
    }
}

/// The (4·n_basis + 3)² multiblade matrix (row-major) and the blade's own A0.
fn multiblade_matrix(
    blade: &Blade,
    orbit: &floquet_lab::model::orbit::FourierOrbit,
    n: usize,
    model: &floquet_lab::model::inflow::InflowModel,
) -> (Vec<f64>, Vec<f64>) {
    // Basis functions of the blade index: collective, 1c, 1s, and (even n) differential.
    let mut basis: Vec<(fn(f64, usize) -> f64, f64)> =
        vec![(|_, _| 1.0, 1.0 / n as f64), (|p, _| p.cos(), 2.0 / n as f64), (|p, _| p.sin(), 2.0 / n as f64)];
    if n % 2 == 0 {
        basis.push((|_, k| if k % 2 == 0 { 1.0 } else { -1.0 }, 1.0 / n as f64));
    }
    let nb = basis.len();
    let size = 4 * nb + 3;
    let mut m = vec![0.0; size * size];
    let terms: Vec<_> = (0..n)
        .map(|k| {
            let psi = TAU * k as f64 / n as f64;
            (psi, blade.coupled_jacobian(psi, &orbit.eval(psi)))
        })
        .collect();
    let (jb0, _) = terms[0].1;
    let a0: Vec<f64> = (0..16)
        .map(|e| match e / 4 {
            0 => if e % 4 == 2 { 1.0 } else { 0.0 },
            1 => if e % 4 == 3 { 1.0 } else { 0.0 },
            r => jb0[r - 2][e % 4],
        })
        .collect();
    let w = model.sigma / n as f64;
    let nu = 4 * nb;
    for (j, (e, wj)) in basis.iter().enumerate() {
        for r in 0..4 {
            for c in 0..4 {
                m[(4 * j + r) * size + 4 * j + c] = a0[4 * r + c];
            }
        }
        for (k, (psi, (jb, jt))) in terms.iter().enumerate() {
            let ek = e(*psi, k);
            for r in 0..2 {
                for i in 0..3 {
                    m[(4 * j + 2 + r) * size + nu + i] += wj * ek * jb[r][4 + i];
                }
            }
            for i in 0..3 {
                for c in 0..4 {
                    m[(nu + i) * size + 4 * j + c] += w * ek * jt[i][c] / model.m[i];
                }
            }
        }
    }
    // The rotating frame of the cyclic pair: y_1c′ = … − y_1s, y_1s′ = … + y_1c.
    for r in 0..4 {
        m[(4 + r) * size + 8 + r] -= 1.0;
        m[(8 + r) * size + 4 + r] += 1.0;
    }
    for i in 0..3 {
        for l in 0..3 {
            let dbar: f64 = terms.iter().map(|(_, (_, jt))| w * jt[i][4 + l]).sum();
            m[(nu + i) * size + nu + l] = (dbar - model.k[i][l]) / model.m[i];
        }
    }
    (m, a0)
}

/// docs/inflow.md §6: as M → 0 the dynamic-inflow blade exponents tend to the quasi-steady
/// ones, and the distance falls with the scale of M (first order).
#[test]
fn small_inflow_mass_tends_to_the_quasi_steady_rotor() {
    let mut qs_cfg = tight("inflow-3-blade-mu0.2");
    qs_cfg.inflow.inflow = InflowKind::QuasiSteady;
    let qs = api::run_ftm(&qs_cfg).unwrap();
    assert_eq!(qs.n, 12);
    assert!(qs.liouville_error < 1e-9, "quasi-steady Liouville error {:e}", qs.liouville_error);
    let cfg = tight("inflow-3-blade-mu0.2");
    let mut dist = Vec::new();
    for scale in [1e-2, 1e-3] {
        let (mut rotor, _, _) = api::build_rotor(&cfg).unwrap();
        let c = rotor.coupling_mut().unwrap();
        c.model.m = c.model.m.map(|m| m * scale);
        let f = ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &cfg.options()).unwrap();
        // The three inflow multipliers are e^{−2π·O(1/scale)}: keep the 12 largest.
        let mut mults = spectrum::multipliers(&f.phi, f.n).unwrap();
        mults.sort_by(|a, b| b.c().norm().partial_cmp(&a.c().norm()).unwrap());
        let blade: Vec<C64> = mults[..12].iter().map(|&l| spectrum::exponent(l).unwrap()).collect();
        dist.push(distance(&blade, &qs.exponents, false));
    }
    println!("quasi-steady limit: M × 1e-2: {:.3e}, M × 1e-3: {:.3e}", dist[0], dist[1]);
    assert!(dist[1] < 2e-4, "M × 1e-3: {:e}", dist[1]);
    let ratio = dist[0] / dist[1];
    assert!((8.0..12.5).contains(&ratio), "not first order in the scale: {dist:?}");
}

/// N-pass and single pass, full and sparse, give the same FTM on the coupled rotor; the
/// sparse form has the arrowhead's 28n + 9 nonzeros; a method that needs A itself (Magnus)
/// agrees; the block scheme is refused with its reason.
#[test]
fn schemes_agree_on_the_coupled_rotor() {
    for kind in [InflowKind::Dynamic, InflowKind::QuasiSteady] {
        let mut cfg = tight("inflow-4-blade-mu0.3");
        cfg.inflow.inflow = kind;
        let reference = api::run_ftm(&cfg).unwrap();
        let nnz = if kind == InflowKind::Dynamic { 28 * 4 + 9 } else { 2 * 4 + 8 * 16 };
        assert_eq!(reference.nonzeros, nnz);
        for (scheme, eval) in [(Scheme::NPass, EvalMode::Sparse), (Scheme::SinglePass, EvalMode::Full), (Scheme::NPass, EvalMode::Full)] {
            let r = api::run_ftm(&FtmConfig { scheme, eval, ..cfg.clone() }).unwrap();
            let diff = r.ftm.iter().zip(&reference.ftm).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(diff < 1e-10, "{kind:?} {scheme:?} {eval:?}: FTM differs by {diff:e}");
        }
        let magnus = api::run_ftm(&FtmConfig { method: Method::Magnus4, tol: None, steps: Some(1024), ..cfg.clone() }).unwrap();
        let d = distance(&magnus.exponents, &reference.exponents, false);
        assert!(d < 1e-9, "{kind:?}: Magnus4 (1024 steps) against DOP853: {d:e}");
        let e = api::run_ftm(&FtmConfig { scheme: Scheme::Block, ..cfg.clone() }).unwrap_err().to_string();
        assert!(e.contains("block scheme") && e.contains("uncoupled") && e.contains("single-pass"), "{e}");
    }
    // With the Peters-HaQuang mass flow and m0 = 128/(75π) as well.
    let cfg = tight("inflow-3-blade-mu0.3-haquang");
    assert_eq!((cfg.inflow.inflow_mass, cfg.inflow.inflow_massflow), (InflowMass::PittPeters, InflowMassflow::HaQuang));
    let a = api::run_ftm(&cfg).unwrap();
    let b = api::run_ftm(&FtmConfig { scheme: Scheme::NPass, eval: EvalMode::Full, ..cfg }).unwrap();
    assert!(distance(&a.exponents, &b.exponents, false) < 1e-10);
}

/// The border's Fourier series (the default evaluation, as for the blade rows) gives the
/// FTM that the dual numbers give.
#[test]
fn fourier_border_matches_dual_numbers() {
    use floquet_lab::model::AEval;
    for kind in [InflowKind::Dynamic, InflowKind::QuasiSteady] {
        let mut cfg = tight("inflow-4-blade-mu0.3");
        cfg.inflow.inflow = kind;
        let (mut rotor, _, _) = api::build_rotor(&cfg).unwrap();
        let s = rotor.coupling().unwrap().series().expect("the border has a series");
        let (harmonics, err, scale) = (s.harmonics, s.truncation_error, s.scale);
        assert!(err <= 1e-12 * scale, "{kind:?}: border series error {err:e}");
        assert_eq!(rotor.a_eval(), AEval::Fourier);
        let a = ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &cfg.options()).unwrap();
        assert!(rotor.set_a_eval(AEval::Dual));
        let b = ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &cfg.options()).unwrap();
        let diff = a.phi.iter().zip(&b.phi).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        println!("{kind:?}: border series H = {}, FTMs from series and dual numbers within {diff:.1e}", harmonics);
        assert!(diff < 1e-10, "{kind:?}: {diff:e}");
    }
}

#[test]
fn bad_inflow_requests_name_the_field_and_the_range() {
    let run = |req: FtmRequest| api::run_request(&req).unwrap_err().to_string();
    let dynamic = || Some("dynamic".to_string());
    for blades in [1usize, 2] {
        let e = run(FtmRequest { preset: Some("paper-fitted".into()), blades: Some(blades), inflow: dynamic(), ..Default::default() });
        assert!(e.contains(&format!("blades = {blades}")) && e.contains("3 ≤ blades ≤ 32"), "{e}");
    }
    let e = run(FtmRequest { preset: Some("classic-flap".into()), blades: Some(3), inflow: dynamic(), ..Default::default() });
    assert!(e.contains("variant = exact or small"), "{e}");
    let e = run(FtmRequest { inflow: Some("wake".into()), ..Default::default() });
    assert!(e.contains("inflow = 'wake'") && e.contains("none, dynamic, quasi-steady"), "{e}");
    let e = run(FtmRequest { inflow_mass: Some("heavy".into()), ..Default::default() });
    assert!(e.contains("inflow_mass = 'heavy'") && e.contains("impermeable-disc, pitt-peters"), "{e}");
    let e = run(FtmRequest { inflow_massflow: Some("u".into()), ..Default::default() });
    assert!(e.contains("inflow_massflow = 'u'") && e.contains("v, ha-quang"), "{e}");
    // A fixed-control trim with upward flow through the disc has no wake skew.
    let mut params = std::collections::BTreeMap::new();
    params.insert("lam".to_string(), -0.01);
    let e = run(FtmRequest { preset: Some("paper-3-blade".into()), inflow: dynamic(), params, ..Default::default() });
    assert!(e.contains("lam = -0.01") && e.contains("lam > 0"), "{e}");
}

/// Without the new fields a request is the paper's uncoupled rotor, as before.
#[test]
fn requests_without_inflow_are_uncoupled() {
    let r = api::run_request(&FtmRequest { preset: Some("paper-3-blade".into()), ..Default::default() }).unwrap();
    assert_eq!((r.n, r.nonzeros), (12, 30));
    assert!(r.inflow.is_none() && r.repeat_error.unwrap() < 1e-6);
    assert_eq!(r.config.inflow, Default::default());
}

/// docs/inflow.md §6, an analytic limit: hover, small variant, no drag, lag far away
/// (ωζ = 20), quasi-steady inflow. The collective flap mode's damping coefficient becomes
/// c = (γ/8)[1 − (2σa/9)/(4λ + σa/4)] (from δC_T = (σa/2)(−ν0/2 − β′/3), 4λν0 = δC_T and
/// the flap moment −β′/4 − ν0/3), so Re η = −c/2; without inflow it is −γ/16.
#[test]
fn quasi_steady_collective_flap_damping_has_its_closed_form() {
    use floquet_lab::model::inflow::{Coupling, InflowModel, InflowSettings};
    use floquet_lab::model::trim::{trim, TrimMode};
    use floquet_lab::model::Rotor;
    // ωζ = 20 is beyond the parameter table's range, so the pieces are put together here.
    let base = RotorParams { mu: 0.0, cd0: 0.0, wz: 20.0, ..RotorParams::default() };
    let tr = trim(&base, Variant::Small, TrimMode::MomentPropulsive).unwrap();
    assert!((tr.lam - 0.05).abs() < 1e-12, "hover momentum inflow √(C_T/2) = 0.05, got {}", tr.lam);
    let settings = InflowSettings { inflow: InflowKind::QuasiSteady, ..InflowSettings::default() };
    let model = InflowModel::new(settings, 0.0, tr.lam, base.sigma * tr.loads.ct_sigma, base.sigma).unwrap();
    let blade = Blade::new(tr.params(&base), Variant::Small);
    let mut rotor = Rotor::new(blade, tr.orbit.clone(), 3, EvalMode::Sparse).with_coupling(Coupling::new(model, 3));
    let opts = floquet_lab::integrators::Options { rtol: 1e-12, atol: 1e-12, ..Default::default() };
    let f = ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &opts).unwrap();
    let (e, _) = api::spectrum(&f.phi, f.n).unwrap();
    let sa = base.sigma * base.a;
    let c = base.gamma / 8.0 * (1.0 - (2.0 * sa / 9.0) / (4.0 * tr.lam + sa / 4.0));
    let nearest = e.iter().map(|z| (z.re + c / 2.0).abs()).fold(f64::INFINITY, f64::min);
    println!("collective flap: analytic Re η = {:.7}, nearest exponent within {nearest:.1e}", -c / 2.0);
    // The closed form drops the lag coupling and the coning terms: agreement to 1e-5.
    assert!(nearest < 1e-5, "no exponent near the analytic {} (nearest {nearest:e}): {e:?}", -c / 2.0);
    // The independent implementation's multiblade eigenvalue for this case (docs/inflow.md
    // §6 quotes it as −0.2341763 ± 1.1259i): the same mode, to the digits quoted.
    let mode = e.iter().find(|z| (z.re + c / 2.0).abs() < 1e-5 && z.im > 0.0).unwrap();
    assert!((mode.re + 0.2341763).abs() < 1e-6 && (mode.im - 0.1259).abs() < 1e-4, "{mode:?}");
}

/// The three-blade rotor at μ = 0.3 with the default inflow (m0 = 8/(3π), mass flow V) has no
/// reference case of its own, but σ is held, so its uniform-inflow trim, M and K are the
/// four-blade case's at μ = 0.3, and with the border off its exponents are three copies of
/// that case's uncoupled blade and the eigenvalues of −M⁻¹K (all from the reference file).
/// Its cyclic multipliers equal the full revolution's, and Liouville holds.
#[test]
fn three_blade_rotor_at_mu_03_with_the_default_inflow() {
    let case = cases().into_iter().find(|c| c["name"] == "mu0.3_n4").unwrap();
    let cfg = tight("inflow-3-blade-mu0.3");
    assert_eq!(cfg.blades, 3);
    assert_eq!((cfg.inflow.inflow, cfg.inflow.inflow_mass, cfg.inflow.inflow_massflow), (InflowKind::Dynamic, InflowMass::ImpermeableDisc, InflowMassflow::V));
    let r = api::run_ftm(&cfg).unwrap();
    assert_eq!(r.n, 15);
    let p = &case["params"];
    let mut trim_err = 0.0f64;
    for (got, key) in [(r.trim.th0, "th0"), (r.trim.thc, "thc"), (r.trim.ths, "ths"), (r.trim.lam, "lam")] {
        trim_err = trim_err.max((got - p[key].as_f64().unwrap()).abs());
    }
    let inf = &case["inflow"];
    let op_err = operator_error(r.inflow.as_ref().unwrap(), inf);
    assert!(trim_err < 1e-10 && op_err < 1e-10, "trim {trim_err:e}, M/K {op_err:e}");
    // Coupling off.
    let (mut rotor, _, _) = api::build_rotor(&cfg).unwrap();
    rotor.coupling_mut().unwrap().model.border_scale = 0.0;
    let f = ftm(&mut rotor, Method::Dop853, Scheme::SinglePass, &cfg.options()).unwrap();
    let (got, _) = api::spectrum(&f.phi, f.n).unwrap();
    let mut want = Vec::new();
    for _ in 0..3 {
        want.extend(exps(&case["uncoupled_single_blade_exponents"]));
    }
    let a: Vec<f64> = (0..9).map(|e| -inf["K"][e / 3][e % 3].as_f64().unwrap() / inf["M"][e / 3][e / 3].as_f64().unwrap()).collect();
    want.extend(eig(&a, 3));
    let off = distance(&got, &want, true);
    // Cyclic against the full revolution, single and N-pass, two methods.
    let mut cyc_err = 0.0f64;
    for method in [Method::Dop853, Method::Dopri5] {
        let full = api::run_ftm(&FtmConfig { method, ..cfg.clone() }).unwrap();
        for scheme in [Scheme::Cyclic, Scheme::CyclicNPass] {
            let c = api::run_ftm(&FtmConfig { method, scheme, ..cfg.clone() }).unwrap();
            let d = distance(&full.exponents, &c.exponents, false);
            cyc_err = cyc_err.max(d);
        }
    }
    let sum_re: f64 = r.exponents.iter().map(|e| e.re).sum();
    println!("inflow-3-blade-mu0.3: trim {trim_err:.1e}, M/K {op_err:.1e}, coupling off {off:.1e}, cyclic {cyc_err:.1e}, Liouville {:.1e}", r.liouville_error);
    assert!(off < 1e-10, "coupling off: {off:e}");
    assert!(cyc_err < 1e-10, "cyclic against full revolution: {cyc_err:e}");
    assert!(r.liouville_error < 1e-9, "Liouville error {:e}", r.liouville_error);
    assert!((sum_re - r.trace_integral / TAU).abs() < 1e-10, "Σ Re η = {sum_re} against ⟨tr A⟩");
    assert!(r.exponents.iter().all(|e| e.re < 0.0), "the coupled rotor is stable: {:?}", r.exponents);
}
