//! Inner step loops allocate nothing: the number of heap allocations of an integration
//! does not depend on how many steps it takes. A counting global allocator (this test
//! binary only) compares runs of very different lengths.

mod zoo;

use floquet_lab::api::{build_rotor, FtmConfig};
use floquet_lab::floquet::{ftm, Scheme};
use floquet_lab::integrators::{integrate, integrate_linear, LinearOde, Method, Options};
use floquet_lab::model::inflow::InflowKind;
use floquet_lab::model::{AEval, EvalMode};
use std::alloc::{GlobalAlloc, Layout, System};

struct Counting;

thread_local! {
    // Only the measuring thread counts, into its own counter: the test harness's threads
    // allocate too, and the tests run in parallel.
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static ALLOCS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

fn note() {
    // try_with: the allocator may run while a thread's locals are being torn down.
    let _ = COUNTING.try_with(|c| {
        if c.get() {
            let _ = ALLOCS.try_with(|a| a.set(a.get() + 1));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn count(f: impl FnOnce()) -> u64 {
    let before = ALLOCS.with(|a| a.get());
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCS.with(|a| a.get()) - before
}

#[test]
fn allocations_do_not_grow_with_steps() {
    let p = zoo::problem("kepler-e0.5");
    for &m in Method::ALL {
        let mut runs: Vec<(String, Options)> = vec![
            ("K = 10".into(), Options { fixed_steps: Some(10), ..Options::default() }),
            ("K = 1000".into(), Options { fixed_steps: Some(1000), ..Options::default() }),
        ];
        if m.is_adaptive() {
            // A small initial step keeps DHPCG's halving range (h0/1024 to h0) sufficient.
            let h_init = Some(0.01);
            runs.push(("tol 1e-3".into(), Options { h_init, ..Options::with_tol(m, 1e-3) }));
            runs.push(("tol 1e-10".into(), Options { h_init, ..Options::with_tol(m, 1e-10) }));
        }
        let mut counts = vec![];
        for (label, opts) in &runs {
            // The system, the state and the options are made outside the counted region.
            let mut lp = zoo::block4();
            let mut x = vec![0.0; 16];
            for i in 0..4 {
                x[i * 4 + i] = 1.0;
            }
            let mut y = p.y0();
            let mut sys = p.system();
            let n = if m.info().linear_only {
                count(|| {
                    integrate_linear(m, &mut lp, 0.0, 6.0, &mut x, 4, opts).unwrap();
                })
            } else {
                count(|| {
                    integrate(m, &mut sys, 0.0, 7.0, &mut y, opts).unwrap();
                })
            };
            counts.push((label.clone(), n));
        }
        println!("{m}: {counts:?}");
        // Fixed-step runs (10 vs 1000 steps) and adaptive runs (tens vs thousands of steps)
        // each allocate the same number of buffers; the two modes may differ.
        for pair in counts.chunks(2) {
            assert_eq!(pair[0].1, pair[1].1, "{m}: allocations depend on the step count: {counts:?}");
        }
        assert!(counts.iter().all(|(_, n)| *n <= 64), "{m}: too many allocations for one integration: {counts:?}");
    }
}

/// The FTM engine on the rotor: one FTM allocates its result and the integrator's work
/// buffers, a fixed number of them; A(ψ) evaluation (dual numbers or its Fourier series)
/// and the products A·X allocate nothing, so the count does not grow with the step count.
#[test]
fn ftm_allocations_do_not_grow_with_steps() {
    let mut cfg = FtmConfig::preset("paper-fitted").unwrap();
    cfg.blades = 3;
    let methods = [Method::Rk4, Method::Hamming, Method::Dopri5, Method::Magnus4, Method::ShampineGordon];
    check_rotor(&cfg, &methods);
}

/// The coupled rotor (docs/inflow.md): its border is evaluated into buffers sized once, so
/// A(ψ), its products, its dense form and its trace allocate nothing, and an FTM's
/// allocations do not grow with its steps.
#[test]
fn coupled_rotor_allocates_nothing_per_step() {
    for kind in [InflowKind::Dynamic, InflowKind::QuasiSteady] {
        let mut cfg = FtmConfig::preset("inflow-3-blade-mu0.2").unwrap();
        cfg.inflow.inflow = kind;
        check_rotor(&cfg, &[Method::Dopri5, Method::Magnus4]);
    }
}

/// Every evaluation mode of `cfg`'s rotor: no allocation in A(ψ) and A·X, and the same
/// allocations for a short and a long FTM with each of `methods` in both schemes.
fn check_rotor(cfg: &FtmConfig, methods: &[Method]) {
    let (base, _, _) = build_rotor(cfg).unwrap();
    for mode in [EvalMode::Sparse, EvalMode::Full] {
        for a_eval in [AEval::Fourier, AEval::Dual] {
            let mut rotor = base.clone();
            rotor.set_mode(mode);
            assert!(rotor.set_a_eval(a_eval));
            // A(ψ) evaluations, products, the dense A and the trace alone: no allocation at all.
            let n = rotor.dim();
            let x = vec![0.5; n * n];
            let mut y = vec![0.0; n * n];
            let mut dense = vec![0.0; n * n];
            let k = count(|| {
                for j in 0..1000 {
                    rotor.eval_a(j as f64 * 0.01);
                    rotor.apply(&x, &mut y, n);
                    rotor.apply(&x[..n], &mut y[..n], 1);
                    rotor.dense_a(&mut dense);
                    std::hint::black_box(rotor.trace(j as f64 * 0.01));
                }
            });
            assert_eq!(k, 0, "{mode:?}/{a_eval:?}: A(ψ), A·X or tr A allocated {k} times");
            for &m in methods {
                for scheme in [Scheme::SinglePass, Scheme::NPass] {
                    let runs: Vec<Options> = if m.is_adaptive() {
                        vec![Options::with_tol(m, 1e-3), Options::with_tol(m, 1e-9)]
                    } else {
                        vec![
                            Options { fixed_steps: Some(20), ..Options::default() },
                            Options { fixed_steps: Some(2000), ..Options::default() },
                        ]
                    };
                    let mut counts = vec![];
                    for opts in &runs {
                        let mut steps = 0;
                        let a = count(|| {
                            steps = ftm(&mut rotor, m, scheme, opts).unwrap().stats.steps;
                        });
                        counts.push((steps, a));
                    }
                    println!("{m} {scheme:?} {mode:?} {a_eval:?}: (steps, allocations) {counts:?}");
                    assert!(counts[1].0 >= 3 * counts[0].0, "{m}: the runs should differ in length: {counts:?}");
                    assert_eq!(counts[0].1, counts[1].1, "{m} {scheme:?} {mode:?} {a_eval:?}: allocations grow with the steps: {counts:?}");
                }
            }
        }
    }
}

/// The rotor on a moving hub (model::hub): evaluating A(ψ) and applying it allocate nothing.
#[test]
fn hub_rotor_evaluations_allocate_nothing() {
    use floquet_lab::model::hub::{HubParams, HubRotor};
    let p = HubParams {
        n: 3, flap: true, aero: true, wz: 0.7, p: 1.15, c_lag: vec![0.1, 0.0, 0.1], mx: 30.0, my: 20.0, kx: 3.5, ky: 2.6,
        ..HubParams::default()
    };
    let mut rotor = HubRotor::new(&p).unwrap();
    let n = rotor.dim();
    let x = vec![0.5; n * n];
    let mut y = vec![0.0; n * n];
    let allocs = count(|| {
        for k in 0..100 {
            rotor.eval_a(k as f64 * 0.1);
            rotor.apply(&x, &mut y, n);
            rotor.apply(&x[..n], &mut y[..n], 1);
        }
    });
    assert_eq!(allocs, 0);
    assert!(y.iter().all(|v| v.is_finite()));
}
