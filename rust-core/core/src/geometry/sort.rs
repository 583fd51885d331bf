//! The crate's sorts. Natively the standard library's `sort_by`; in WebAssembly every one goes
//! through [`stable_order`], a single compiled copy of the standard library's stable sort (of
//! indices), instead of one copy of its sort code (3-5 KB each) for every element type and
//! comparator (issue #7, docs/benchmarks.md). The results are the same either way: a stable
//! sort by a total order has one result, and each comparator given here is one.

use std::cmp::Ordering;

/// Sorts `v` stably by `cmp`, which must be a total order (the crate's comparators are
/// `total_cmp` and `Ord` chains).
pub fn sort_by<T: Copy>(v: &mut [T], cmp: impl Fn(&T, &T) -> Ordering) {
    #[cfg(not(target_family = "wasm"))]
    v.sort_by(cmp);
    #[cfg(target_family = "wasm")]
    by_order(v, cmp);
}

/// [`sort_by`] in WebAssembly: the order of the indices, then the elements in it.
pub fn by_order<T: Copy>(v: &mut [T], cmp: impl Fn(&T, &T) -> Ordering) {
    let order = stable_order(v.len(), &|a, b| cmp(&v[a], &v[b]));
    let source = v.to_vec();
    for (slot, i) in v.iter_mut().zip(order) {
        *slot = source[i];
    }
}

/// Sorts `v` in its `Ord` order (natively `sort_unstable`: for a total order on values, equal
/// values are alike, so stable and unstable sorts agree).
pub fn sort_ord<T: Copy + Ord>(v: &mut [T]) {
    #[cfg(not(target_family = "wasm"))]
    v.sort_unstable();
    #[cfg(target_family = "wasm")]
    by_order(v, T::cmp);
}

/// [`sort_by`], natively through `sort_unstable_by` (the same result for a total order
/// under which only identical elements are equal).
pub fn sort_unstable_by<T: Copy>(v: &mut [T], cmp: impl Fn(&T, &T) -> Ordering) {
    #[cfg(not(target_family = "wasm"))]
    v.sort_unstable_by(cmp);
    #[cfg(target_family = "wasm")]
    by_order(v, cmp);
}

/// `0..n` sorted stably by `cmp` on the indices.
#[inline(never)]
pub fn stable_order(n: usize, cmp: &dyn Fn(usize, usize) -> Ordering) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| cmp(a, b));
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::rng::Rng;
    use stride_test::stride_test;

    #[stride_test]
    fn the_order_of_indices_sorts_as_the_standard_library_does() {
        let mut rng = Rng::new(7);
        for n in [0, 1, 2, 5, 19, 20, 21, 64, 300, 1000] {
            // Few distinct keys, so that stability matters.
            let v: Vec<(f64, usize)> = (0..n).map(|i| ((rng.below(7) as f64) * 0.5, i)).collect();
            let mut std_sorted = v.clone();
            std_sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut ours = v.clone();
            by_order(&mut ours, |a, b| a.0.total_cmp(&b.0));
            assert_eq!(ours, std_sorted);
            let mut unstable = v.clone();
            unstable.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut ours = v.clone();
            sort_unstable_by(&mut ours, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            assert_eq!(ours, unstable);
            let keys: Vec<usize> = v.iter().map(|p| p.1 % 5).collect();
            let mut ord = keys.clone();
            sort_ord(&mut ord);
            let mut std_ord = keys.clone();
            std_ord.sort();
            assert_eq!(ord, std_ord);
        }
    }
}
