//! A stable sort that every caller shares: the standard library's stable sort is compiled once
//! per element type and comparison, about 2 KB of the page's download each time; this one sorts
//! positions through a single compiled copy and then moves the elements into that order. For the
//! short lists of the page, the figures and the link (a timeline, a window's stance edges, marks,
//! plot points), not for the time step.

use std::cmp::Ordering;

/// The order `0..n` sorted stably by `cmp` on positions (one compiled copy for every caller).
fn positions(n: usize, cmp: &dyn Fn(usize, usize) -> Ordering) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| cmp(i, j));
    order
}

/// Sorts `v` by `cmp`, keeping equal elements in their order, like `slice::sort_by`.
pub fn sort_by<T>(v: &mut [T], cmp: impl Fn(&T, &T) -> Ordering) {
    let order = positions(v.len(), &|i, j| cmp(&v[i], &v[j]));
    // Swap each element into place, tracking where the ones not placed yet went.
    let mut at: Vec<usize> = (0..v.len()).collect(); // at[p]: original index now at p
    let mut pos = at.clone(); // pos[i]: where original index i is now
    for (k, &want) in order.iter().enumerate() {
        let p = pos[want];
        if p != k {
            v.swap(k, p);
            let moved = at[k];
            at[p] = moved;
            pos[moved] = p;
            at[k] = want;
            pos[want] = k;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorts_like_the_standard_stable_sort() {
        // Pairs with many equal keys, so that stability shows; many lengths and orders.
        let mut state = 12345u64;
        for n in 0..60 {
            for _ in 0..20 {
                let v: Vec<(u8, usize)> = (0..n)
                    .map(|i| {
                        state = state
                            .wrapping_mul(6364136223846793005)
                            .wrapping_add(1442695040888963407);
                        ((state >> 60) as u8, i)
                    })
                    .collect();
                let mut want = v.clone();
                want.sort_by_key(|a| a.0);
                let mut got = v;
                sort_by(&mut got, |a, b| a.0.cmp(&b.0));
                assert_eq!(got, want);
            }
        }
    }
}
