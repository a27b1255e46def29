//! Inner step loops allocate nothing: the number of heap allocations of an integration
//! does not depend on how many steps it takes. A counting global allocator (this test
//! binary only) compares runs of very different lengths.

mod zoo;

use floquet_lab::integrators::{integrate, integrate_linear, Method, Options};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;
static ALLOCS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    // Only the measuring thread counts: the test harness's own threads allocate too.
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn note() {
    if COUNTING.with(|c| c.get()) {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
    }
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
    let before = ALLOCS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCS.load(Ordering::Relaxed) - before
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
            runs.push(("tol 1e-3".into(), Options { rtol: 1e-3, atol: 1e-3, h_init, ..Options::default() }));
            runs.push(("tol 1e-10".into(), Options { rtol: 1e-10, atol: 1e-10, h_init, ..Options::default() }));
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
