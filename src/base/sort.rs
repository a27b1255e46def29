//! Stable sorting through one shared instantiation of the standard library's sort.
//!
//! `slice::sort_by` is compiled anew for every element type and comparator, about 5 KiB of
//! WebAssembly each (its quicksort, merges and small-sort networks), and the crate sorts
//! short lists in some twenty places. [`sort_by`] orders an index permutation with a
//! comparator object instead, one compiled sort for all of them, then moves the elements
//! into that order along the permutation's cycles.

use std::cmp::Ordering;

/// Sort `v` stably by `cmp`: the order `slice::sort_by` gives.
pub fn sort_by<T>(v: &mut [T], cmp: impl Fn(&T, &T) -> Ordering) {
    let mut order: Vec<usize> = (0..v.len()).collect();
    sort_indices(&mut order, &|a, b| cmp(&v[a], &v[b]));
    permute(v, &mut order);
}

/// The one instantiation: indices ordered by a comparator object (stable).
fn sort_indices(order: &mut [usize], cmp: &dyn Fn(usize, usize) -> Ordering) {
    order.sort_by(|&a, &b| cmp(a, b));
}

/// Rearrange `v` so that its element i is the one that was at `order[i]`, cycle by cycle
/// with swaps; `order` is used up (each visited entry marked).
fn permute<T>(v: &mut [T], order: &mut [usize]) {
    const DONE: usize = usize::MAX;
    for i in 0..v.len() {
        let mut j = i;
        while order[j] != DONE {
            let k = order[j];
            order[j] = DONE;
            if k == i {
                break;
            }
            v.swap(j, k);
            j = k;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::sort_by;

    /// The standard library's stable sort on the same keys, ties kept in their order:
    /// lists of every length to 40 with repeated keys, by a key and by a reversed key.
    #[test]
    fn the_order_is_the_standard_stable_sort() {
        let mut seed = 12345u64;
        for len in 0..40 {
            let v: Vec<(u32, usize)> = (0..len)
                .map(|i| {
                    seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    (((seed >> 33) % 7) as u32, i)
                })
                .collect();
            for reverse in [false, true] {
                let cmp = |a: &(u32, usize), b: &(u32, usize)| if reverse { b.0.cmp(&a.0) } else { a.0.cmp(&b.0) };
                let (mut ours, mut std) = (v.clone(), v.clone());
                sort_by(&mut ours, cmp);
                std.sort_by(cmp);
                assert_eq!(ours, std, "length {len}, reversed {reverse}");
            }
        }
    }
}
