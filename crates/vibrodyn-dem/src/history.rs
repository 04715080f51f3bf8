//! Tangential contact history keyed by pair: carried across neighbour-list rebuilds by a merge
//! of the two sorted pair lists, so the result is independent of thread count and timing.

use crate::law::History;

/// Map `old_history` (aligned with the sorted `old_pairs`) onto the sorted `new_pairs`; pairs
/// absent from the old list start at zero. Pairs that dropped out of the list lose their
/// history; they were farther apart than the skin allows for a touching pair.
pub(crate) fn remap(
    old_pairs: &[[u32; 2]],
    old_history: &[History],
    new_pairs: &[[u32; 2]],
) -> Vec<History> {
    let mut out = vec![[0.0; 2]; new_pairs.len()];
    let mut k = 0;
    for (slot, p) in out.iter_mut().zip(new_pairs) {
        while k < old_pairs.len() && old_pairs[k] < *p {
            k += 1;
        }
        if k < old_pairs.len() && old_pairs[k] == *p {
            *slot = old_history[k];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remap_keeps_common_pairs() {
        let old = [[0, 1], [0, 3], [2, 5]];
        let hist = [[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]];
        let new = [[0, 2], [0, 3], [1, 4], [2, 5]];
        let out = remap(&old, &hist, &new);
        assert_eq!(out, vec![[0.0, 0.0], [2.0, 0.0], [0.0, 0.0], [3.0, 0.0]]);
    }
}
