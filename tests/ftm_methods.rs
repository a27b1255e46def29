//! Every integrator on the rotor FTM: three significant figures on every damping value of
//! `paper-nearest` at some setting, and eight at a tight one (Hsu's method, of order two,
//! shows its order instead).

use floquet_lab::api::FtmConfig;
use floquet_lab::floquet::Scheme;
use floquet_lab::integrators::Method;
use floquet_lab::analysis::study::run::{run, Setting};
use floquet_lab::analysis::study::{self, tables};

#[test]
fn every_method_reaches_three_and_eight_figures() {
    let mut rotor = tables::rotor_of(&FtmConfig::preset("paper-nearest").unwrap()).unwrap();
    let reference = study::reference(&mut rotor).unwrap();
    assert!(reference.agreement < 1e-10, "reference agreement {}", reference.agreement);
    let mut failures = Vec::new();
    for &m in Method::ALL.iter().filter(|m| m.name() != "hsu") {
        for target in [3u32, 8] {
            match study::calibrate(&mut rotor, m, Scheme::SinglePass, &reference, target) {
                Ok(c) => {
                    println!("{m}: {target} figures at {} ({} A evaluations)", c.setting.describe(), c.run.stats.a_evaluations);
                    if c.figures < target {
                        failures.push(format!("{m}: {} figures at {:?}", c.figures, c.setting));
                    }
                }
                Err(e) => failures.push(format!("{m}: {target} figures not reached: {e}")),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn hsu_shows_second_order_on_the_damping() {
    let mut rotor = tables::rotor_of(&FtmConfig::preset("paper-nearest").unwrap()).unwrap();
    let reference = study::reference(&mut rotor).unwrap();
    let hsu = Method::from_name("hsu").unwrap();
    let err = |rotor: &mut floquet_lab::model::rotor::Rotor, k: u64| {
        let r = run(rotor, hsu, Scheme::SinglePass, Setting::Steps(k)).unwrap();
        study::accuracy(&r.exponents, &r.multipliers, &r.phi, &reference).max_damping_rel_error
    };
    let (e1, e2, e3) = (err(&mut rotor, 256), err(&mut rotor, 512), err(&mut rotor, 1024));
    for (a, b) in [(e1, e2), (e2, e3)] {
        let order = (a / b).log2();
        assert!((order - 2.0).abs() < 0.3, "observed order {order:.2} ({a:.2e} → {b:.2e})");
    }
    // Three figures are within its reach at a few hundred steps.
    let c = study::calibrate(&mut rotor, hsu, Scheme::SinglePass, &reference, 3).unwrap();
    assert!(c.figures >= 3);
}

/// FNV-1a over the bits of every entry: equal hashes mean bit-identical FTMs.
fn bits_hash(phi: &[f64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in phi {
        for b in v.to_bits().to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// A fingerprint of the FTM's values that another platform's libm (sin, cos, exp rounded
/// another way) moves by a few ulps only: Σ w_i φ_i with the weights w_i = 1 + (i mod 7)/7, and
/// the scale Σ |w_i φ_i| its tolerance is relative to.
fn fingerprint(phi: &[f64]) -> (f64, f64) {
    let w = |i: usize| 1.0 + (i % 7) as f64 / 7.0;
    phi.iter().enumerate().fold((0.0, 0.0), |(s, a), (i, &v)| (s + w(i) * v, a + (w(i) * v).abs()))
}

/// Two snapshot lines agree: the same words but the fingerprint, which may differ by
/// [`FINGERPRINT_TOLERANCE`] of its scale (the bits hash is reported, not required: it pins the
/// FTM bit for bit on the platform the snapshot was made on).
fn lines_agree(a: &str, b: &str) -> bool {
    let (wa, wb): (Vec<&str>, Vec<&str>) = (a.split_whitespace().collect(), b.split_whitespace().collect());
    if wa.len() != wb.len() {
        return false;
    }
    let number = |w: &str| w.strip_prefix("fp=").and_then(|v| v.parse::<f64>().ok());
    let scale = wa.iter().find_map(|w| w.strip_prefix("scale=").and_then(|v| v.parse::<f64>().ok()));
    wa.iter().zip(&wb).all(|(x, y)| match (number(x), number(y), scale) {
        (Some(u), Some(v), Some(sc)) => (u - v).abs() <= FINGERPRINT_TOLERANCE * sc,
        _ => x == y || (x.starts_with("bits=") && y.starts_with("bits=")) || (x.starts_with("scale=") && y.starts_with("scale=")),
    })
}

/// How far another platform's FTM may move the fingerprint, relative to its scale: a few
/// hundred ulps, far below any change of method, formula or step sequence (the counts must
/// match exactly).
const FINGERPRINT_TOLERANCE: f64 = 1e-13;

/// Every method × scheme on two rotors (1 and 3 blades): the exact step, rejection and
/// evaluation counts and the FTM's fingerprint within a few hundred ulps (its bits hash beside,
/// for this platform), against tests/snapshots/ftm_bits.txt. A refactoring of the integrators
/// must leave every line unchanged (or say which method it changed on purpose). Regenerate after an intended change with
/// `UPDATE_SNAPSHOTS=1 cargo test --release --test ftm_methods ftm_bits_snapshot`.
#[test]
fn ftm_bits_snapshot() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/ftm_bits.txt");
    let mut out = String::from(
        "# rotor method scheme setting: steps rejected a_evaluations rhs_evaluations, the FTM's fingerprint (Σ w_i φ_i, within 1e-13 of its scale), its bits hash (this platform's)\n\
         # Generated by tests/ftm_methods.rs::ftm_bits_snapshot; regenerate with\n\
         # UPDATE_SNAPSHOTS=1 cargo test --release --test ftm_methods ftm_bits_snapshot\n",
    );
    for preset in ["paper-nearest", "paper-3-blade"] {
        let mut rotor = tables::rotor_of(&FtmConfig::preset(preset).unwrap()).unwrap();
        for &m in Method::ALL {
            // Adaptive methods also at fixed steps (their control off).
            let settings = if m.is_adaptive() { vec![Setting::Tol(1e-6), Setting::Steps(64)] } else { vec![Setting::Steps(64)] };
            for (setting, scheme) in settings.into_iter().flat_map(|s| [Scheme::SinglePass, Scheme::NPass, Scheme::Block].map(|sc| (s, sc))) {
                let line = match run(&mut rotor, m, scheme, setting) {
                    Ok(r) => {
                        let s = &r.stats;
                        let (fp, scale) = fingerprint(&r.phi);
                        format!("{} {} {} {} fp={fp:.17e} scale={scale:.3e} bits={:016x}", s.steps, s.rejected, s.a_evaluations, s.rhs_evaluations, bits_hash(&r.phi))
                    }
                    Err(e) => format!("error {e}"),
                };
                out += &format!("{preset} {m} {} {}: {}\n", floquet_lab::base::named::Named::name(scheme), setting.describe(), line);
            }
        }
    }
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&path, &out).unwrap();
        return;
    }
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    let changed: Vec<String> = old
        .lines()
        .zip(out.lines())
        .filter(|(a, b)| !lines_agree(a, b))
        .map(|(a, b)| format!("- {a}\n+ {b}"))
        .collect();
    assert!(changed.is_empty() && old.lines().count() == out.lines().count(), "FTM counts or values changed ({}):\n{}", path.display(), changed.join("\n"));
    let bits_differ = old.lines().zip(out.lines()).filter(|(a, b)| a != b).count();
    if bits_differ > 0 {
        eprintln!("{bits_differ} FTMs agree within the tolerance but not bit for bit (another platform's libm?)");
    }
}

#[test]
fn snapshot_lines_agree_within_the_fingerprint_tolerance_only() {
    let line = |steps: u32, fp: f64, bits: &str| format!("paper-nearest rk4 single-pass 64 steps: {steps} 0 256 256 fp={fp:.17e} scale=4.000e0 bits={bits}");
    let a = line(64, 1.2345678901234567, "c05066ac3da56db3");
    // Another platform: a few ulps off, other bits.
    assert!(lines_agree(&a, &line(64, 1.2345678901234567 + 8.0 * f64::EPSILON, "0123456789abcdef")));
    // A change of method or step sequence: the value moves beyond the tolerance, or a count.
    assert!(!lines_agree(&a, &line(64, 1.2345678901234567 + 1e-12, "c05066ac3da56db3")));
    assert!(!lines_agree(&a, &line(65, 1.2345678901234567, "c05066ac3da56db3")));
    assert!(!lines_agree(&a, "paper-nearest rk4 single-pass 64 steps: error step size too small"));
}

/// DREBS with JM = 1 at tol 1e-10 on the rotor, single pass and N-pass. While its error
/// scale S_i started at |y_i(0)| (DREBS's S = Y), every zero entry of Φ(0) = I had the scale
/// TOL, the step halved 9 times, and JM = 1's growth factor (at most 1 after row 1) kept the
/// halved step: 3 276 673 steps single pass, over the million-step limit (at ψ = 1.92).
/// With S_i started at max(|y_i(0)|, 1): 9002 steps single pass, 30336 over the four columns
/// N-pass, damping errors 5.2e-11 and 8.7e-11 against the DOP853 reference.
#[test]
fn drebs4_reaches_tol_1e_10_on_the_rotor() {
    let mut rotor = tables::rotor_of(&FtmConfig::preset("paper-nearest").unwrap()).unwrap();
    let reference = study::reference(&mut rotor).unwrap();
    let m = Method::from_name("drebs4").unwrap();
    for (scheme, most) in [(Scheme::SinglePass, 20_000), (Scheme::NPass, 60_000)] {
        let r = run(&mut rotor, m, scheme, Setting::Tol(1e-10)).unwrap_or_else(|e| panic!("drebs4 {scheme:?} at 1e-10: {e}"));
        let acc = study::accuracy(&r.exponents, &r.multipliers, &r.phi, &reference);
        println!("drebs4 {scheme:?} tol 1e-10: {} steps, {} halvings, damping error {:.2e}", r.stats.steps, r.stats.halvings, acc.max_damping_rel_error);
        assert!(r.stats.steps < most, "drebs4 {scheme:?}: {} steps", r.stats.steps);
        assert!(acc.max_damping_rel_error < 1e-9, "drebs4 {scheme:?}: damping error {:e}", acc.max_damping_rel_error);
    }
}
