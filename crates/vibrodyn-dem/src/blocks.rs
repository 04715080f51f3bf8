//! Contiguous particle blocks of the force evaluation.
//!
//! The pair list is sorted by its first particle, so the pairs whose first particle lies in a
//! block form one contiguous range. A pair whose second particle lies in a later block is a
//! *cross* pair: its force is computed before the blocks start, and each block adds the cross
//! forces it receives before any of its own pairs. Since every cross pair precedes, in pair
//! order, every pair of the receiving block, each particle sums its contributions in ascending
//! pair order whatever the number of blocks, and so the result is the same bits for any block
//! count (one block is the plain serial loop).

use crate::neighbor::NeighborList;

/// Particles per block on one thread: a block's particles, pairs and histories (about 300 B a
/// particle) then stay in a 512 KiB cache while the block is worked on.
const CACHE_BLOCK_PARTICLES: usize = 1024;
/// Blocks per thread at least (more than one, so that rayon can balance uneven blocks).
const BLOCKS_PER_THREAD: usize = 4;

/// The block layout for one neighbour list and one block count.
#[derive(Debug, Clone, Default)]
pub(crate) struct BlockLayout {
    /// Block `t` holds particles `particle_start[t]..particle_start[t + 1]`.
    pub(crate) particle_start: Vec<usize>,
    /// ... and pairs `pair_start[t]..pair_start[t + 1]` (its particles first).
    pub(crate) pair_start: Vec<usize>,
    /// Cross pairs (pair indices, ascending); block `t` owns `cross_start[t]..cross_start[t + 1]`.
    pub(crate) cross: Vec<u32>,
    pub(crate) cross_start: Vec<usize>,
    /// (Receiving particle, cross id) of block `t`,
    /// `incoming[incoming_start[t]..incoming_start[t + 1]]`, sorted by particle, then pair.
    pub(crate) incoming: Vec<(u32, u32)>,
    pub(crate) incoming_start: Vec<usize>,
    /// The neighbour-list build and block count this layout was made for.
    made_for: Option<(u64, usize, usize)>,
}

/// Number of blocks for `n` particles on `threads` threads: cache-sized, and at least
/// [`BLOCKS_PER_THREAD`] a thread when there are several and enough particles.
pub(crate) fn block_count(n: usize, threads: usize) -> usize {
    let by_cache = n.div_ceil(CACHE_BLOCK_PARTICLES);
    let by_threads = if threads > 1 {
        (threads * BLOCKS_PER_THREAD).min(n / (CACHE_BLOCK_PARTICLES / 4))
    } else {
        1
    };
    by_cache.max(by_threads).max(1)
}

impl BlockLayout {
    /// Number of blocks.
    pub(crate) fn len(&self) -> usize {
        self.particle_start.len().saturating_sub(1)
    }

    /// Make the layout for `list` (of `n` particles) in `blocks` blocks, unless it is made
    /// already.
    pub(crate) fn update(&mut self, list: &NeighborList, n: usize, blocks: usize) {
        let key = (list.builds(), blocks, n);
        if self.made_for == Some(key) {
            return;
        }
        let pairs = &list.pairs;
        self.particle_start.clear();
        self.particle_start
            .extend((0..=blocks).map(|t| t * n / blocks));
        self.pair_start.clear();
        self.pair_start.extend(
            self.particle_start
                .iter()
                .map(|&b| pairs.partition_point(|p| (p[0] as usize) < b)),
        );
        self.cross.clear();
        self.cross_start.clear();
        self.cross_start.push(0);
        for t in 0..blocks {
            let end = self.particle_start[t + 1];
            let first = self.pair_start[t];
            let range = &pairs[first..self.pair_start[t + 1]];
            for (p, pair) in range.iter().enumerate() {
                if pair[1] as usize >= end {
                    self.cross.push((first + p) as u32);
                }
            }
            self.cross_start.push(self.cross.len());
        }
        // Incoming lists: cross ids grouped by receiving block, sorted by (particle, pair).
        let mut by_target: Vec<(u32, u32)> = self
            .cross
            .iter()
            .enumerate()
            .map(|(cid, &p)| (pairs[p as usize][1], cid as u32))
            .collect();
        by_target.sort_unstable();
        self.incoming_start.clear();
        self.incoming_start.extend(
            self.particle_start
                .iter()
                .map(|&b| by_target.partition_point(|&(j, _)| (j as usize) < b)),
        );
        self.incoming = by_target;
        self.made_for = Some(key);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_pairs_are_the_pairs_that_leave_their_block() {
        let mut list = NeighborList::new(0.0, None);
        // Six particles on a line, touching their neighbours and next-but-one.
        let q: Vec<f64> = (0..6).flat_map(|k| [k as f64, 0.0, 0.0]).collect();
        list.build(&q, &[1.1; 6]);
        assert_eq!(list.pairs.len(), 9);
        let mut layout = BlockLayout::default();
        layout.update(&list, 6, 2);
        assert_eq!(layout.particle_start, vec![0, 3, 6]);
        // Pairs (1,3), (2,3), (2,4) leave block 0.
        let crossing: Vec<[u32; 2]> = layout
            .cross
            .iter()
            .map(|&p| list.pairs[p as usize])
            .collect();
        assert_eq!(crossing, vec![[1, 3], [2, 3], [2, 4]]);
        assert_eq!(layout.cross_start, vec![0, 3, 3]);
        // Block 1 receives them, particle 3 first (pairs in ascending order), then 4.
        let received: Vec<[u32; 2]> = layout.incoming
            [layout.incoming_start[1]..layout.incoming_start[2]]
            .iter()
            .map(|&(_, c)| list.pairs[layout.cross[c as usize] as usize])
            .collect();
        assert_eq!(received, vec![[1, 3], [2, 3], [2, 4]]);
    }

    #[test]
    fn blocks_fit_the_cache_and_the_threads() {
        assert_eq!(block_count(500, 1), 1);
        assert_eq!(block_count(100, 2), 1);
        assert_eq!(block_count(8000, 1), 8);
        assert_eq!(block_count(2000, 2), 7);
        assert_eq!(block_count(2000, 3), 7);
        assert_eq!(block_count(32000, 2), 32);
    }
}
