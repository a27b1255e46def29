//! Every integrator on the rotor FTM: three significant figures on every damping value of
//! `paper-nearest` at some setting, and eight at a tight one (Hsu's method, of order two,
//! shows its order instead).

use floquet_lab::api::FtmConfig;
use floquet_lab::floquet::Scheme;
use floquet_lab::integrators::Method;
use floquet_lab::study::run::{run, Setting};
use floquet_lab::study::{self, tables};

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
    let err = |rotor: &mut _, k: u64| {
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
