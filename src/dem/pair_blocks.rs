//! Blocks of the pair loop: the listed pairs split so that each pair's
//! force is added to both its particles where it is computed, on several
//! threads, and every particle still sums its forces in pair order, the
//! order of one sequential loop over the pairs (i, j). The sums are then
//! the same, bit for bit, for any thread count and any cut.
//!
//! The particles are cut into consecutive index ranges, the blocks. Block b
//! owns the pairs (i, j) whose i lies in it. Because j > i, such a pair's j
//! lies in block b or later; the blocks are cut so that it always lies in
//! b or b + 1: block b + 1 ends no earlier than the largest j + 1 of block
//! b's pairs. A pair whose j lies in the next block is a *cross* pair.
//!
//! The loop runs in two passes, each over all blocks side by side:
//! 1. every block evaluates its cross pairs into slots of their own;
//! 2. every block adds to its own particles, in pair order: first the j
//!    side of the previous block's cross pairs (which precede all of its
//!    own pairs), then its own pairs, evaluating those that are not cross
//!    pairs and adding both their sides, and the i side of the cross ones.
//!
//! So a block writes only its own particles and its own pairs' slots.

use std::ops::Range;
use std::sync::Mutex;

use super::team::Team;

/// Fewest particles in a block: below this, a task costs more than it does.
const MIN_BLOCK: usize = 256;

/// Blocks per worker thread when there are several: two give the work
/// stealing room to even out blocks of unequal cost. Each extra block adds
/// cross pairs (a pass of their own and a slot each), so there are no more
/// blocks than that; one thread gets one block and no cross pairs at all.
const BLOCKS_PER_THREAD: usize = 2;

/// The particles per block [`PairBlocks::build`] aims at for `n` particles
/// on `threads` worker threads: one block for one thread, else
/// [`BLOCKS_PER_THREAD`] per thread, never fewer than [`MIN_BLOCK`]
/// particles. Any cut gives the same sums, so this changes speed only.
pub fn block_target(n: usize, threads: usize) -> usize {
    match threads {
        0 | 1 => n.max(1),
        t => n.div_ceil(BLOCKS_PER_THREAD * t).max(MIN_BLOCK),
    }
}

/// One block: its particles, the pairs whose i lies in it, and where its
/// cross pairs sit in the list of all cross pairs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    pub particles: Range<usize>,
    pub pairs: Range<usize>,
    pub cross: Range<usize>,
}

/// The blocks of one neighbour build and their cross pairs.
#[derive(Debug, Clone, Default)]
pub struct PairBlocks {
    blocks: Vec<Block>,
    /// Indices of the cross pairs, block by block, in pair order.
    cross: Vec<u32>,
}

impl PairBlocks {
    /// Cut `n` particles into blocks of at least `target` particles for
    /// `pairs` ((i, j), i < j, sorted); a block grows past `target` where
    /// the previous block's pairs reach further.
    pub fn build(&mut self, pairs: &[(u32, u32)], n: usize, target: usize) {
        self.blocks.clear();
        self.cross.clear();
        let (mut start, mut first_pair, mut reach) = (0usize, 0usize, 0usize);
        while start < n {
            let end = (start + target.max(1)).max(reach).min(n);
            let mut last_pair = first_pair;
            let mut next_reach = end;
            let first_cross = self.cross.len();
            while last_pair < pairs.len() && (pairs[last_pair].0 as usize) < end {
                let j = pairs[last_pair].1 as usize;
                next_reach = next_reach.max(j + 1);
                if j >= end {
                    self.cross.push(last_pair as u32);
                }
                last_pair += 1;
            }
            self.blocks.push(Block { particles: start..end, pairs: first_pair..last_pair, cross: first_cross..self.cross.len() });
            (start, first_pair, reach) = (end, last_pair, next_reach);
        }
    }

    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    /// The cross pairs of `block`, in pair order.
    pub fn cross_pairs(&self, block: &Block) -> &[u32] {
        &self.cross[block.cross.clone()]
    }

    /// Cross pairs of all blocks.
    pub fn cross_count(&self) -> usize {
        self.cross.len()
    }
}

/// The three kinds of index a block's slices are cut by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Particle,
    Pair,
    Cross,
}

/// A mutable slice cut by one kind of index, handed to blocks; an empty
/// slice (a buffer not in use) stays empty in every part.
pub struct Cut<'a, T>(pub Kind, pub &'a mut [T]);

/// Slices that can be cut at a block's start.
pub trait SplitSlots: Sized + Send {
    /// Split at `block`'s start, `base` being the block the slices begin at.
    fn split_at(self, base: &Block, block: &Block) -> (Self, Self);
}

impl<T: Send> SplitSlots for Cut<'_, T> {
    fn split_at(self, base: &Block, block: &Block) -> (Self, Self) {
        let Cut(kind, slice) = self;
        let at = match kind {
            Kind::Particle => block.particles.start - base.particles.start,
            Kind::Pair => block.pairs.start - base.pairs.start,
            Kind::Cross => block.cross.start - base.cross.start,
        };
        let (a, b) = if slice.is_empty() { (slice, &mut [][..]) } else { slice.split_at_mut(at) };
        (Cut(kind, a), Cut(kind, b))
    }
}

macro_rules! split_tuple {
    ($($t:ident $a:ident $b:ident),+) => {
        impl<$($t: SplitSlots),+> SplitSlots for ($($t,)+) {
            fn split_at(self, base: &Block, block: &Block) -> (Self, Self) {
                let ($($a,)+) = self;
                $(let ($a, $b) = $a.split_at(base, block);)+
                (($($a,)+), ($($b,)+))
            }
        }
    };
}
split_tuple!(A a0 a1, B b0 b1);
split_tuple!(A a0 a1, B b0 b1, C c0 c1);
split_tuple!(A a0 a1, B b0 b1, C c0 c1, D d0 d1);
split_tuple!(A a0 a1, B b0 b1, C c0 c1, D d0 d1, E e0 e1);

/// Run `work(b, block, slots)` on every block b side by side (rayon), each
/// with the slots cut at its start: a slice's element 0 is the block's
/// first particle, pair or cross pair. `slots` begin at `blocks[0]`.
pub fn run_blocks<S: SplitSlots, W>(blocks: &[Block], slots: S, work: &W)
where
    W: Fn(usize, &Block, S) + Sync,
{
    run_from(0, blocks, slots, work);
}

/// Most blocks [`run_blocks_on`] hands to a [`Team`] (their slots are cut
/// into an array on the stack); more run through [`run_blocks`].
pub const MAX_TEAM_BLOCKS: usize = 64;

/// [`run_blocks`] on the threads of `team`: block k is task k.
pub fn run_blocks_on<S: SplitSlots, W>(team: &mut Team, blocks: &[Block], slots: S, work: &W)
where
    W: Fn(usize, &Block, S) + Sync,
{
    // One thread needs no cells (rayon's join then runs in order).
    if team.threads() == 1 || blocks.len() > MAX_TEAM_BLOCKS {
        return run_blocks(blocks, slots, work);
    }
    let cells = block_cells(blocks, slots);
    team.run(blocks.len(), &|k| work(k, &blocks[k], take(&cells[k])));
}

/// `slots` cut at every block's start, block k's in cell k (at most
/// [`MAX_TEAM_BLOCKS`] blocks), for [`take`] on the team's threads.
pub fn block_cells<S: SplitSlots>(blocks: &[Block], slots: S) -> [Mutex<Option<S>>; MAX_TEAM_BLOCKS] {
    assert!(blocks.len() <= MAX_TEAM_BLOCKS, "{} blocks, at most {MAX_TEAM_BLOCKS}", blocks.len());
    let cells: [Mutex<Option<S>>; MAX_TEAM_BLOCKS] = std::array::from_fn(|_| Mutex::new(None));
    let mut rest = slots;
    for (k, pair) in blocks.windows(2).enumerate() {
        let (this, next) = rest.split_at(&pair[0], &pair[1]);
        *cells[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(this);
        rest = next;
    }
    if let Some(last) = cells.get(blocks.len().wrapping_sub(1)) {
        *last.lock().unwrap_or_else(|e| e.into_inner()) = Some(rest);
    }
    cells
}

/// `items` in cells 0, 1, … (at most [`MAX_TEAM_BLOCKS`]), for [`take`]
/// on a team's threads.
pub fn cells<T>(mut items: impl ExactSizeIterator<Item = T>) -> [Mutex<Option<T>>; MAX_TEAM_BLOCKS] {
    assert!(items.len() <= MAX_TEAM_BLOCKS, "{} items, at most {MAX_TEAM_BLOCKS}", items.len());
    std::array::from_fn(|_| Mutex::new(items.next()))
}

/// The item a cell holds, taken once (each task takes its own).
pub fn take<S>(cell: &Mutex<Option<S>>) -> S {
    cell.lock().unwrap_or_else(|e| e.into_inner()).take().expect("each cell is taken once")
}

fn run_from<S: SplitSlots, W>(first: usize, blocks: &[Block], slots: S, work: &W)
where
    W: Fn(usize, &Block, S) + Sync,
{
    match blocks {
        [] => {}
        [block] => work(first, block, slots),
        _ => {
            let mid = blocks.len() / 2;
            let (left, right) = slots.split_at(&blocks[0], &blocks[mid]);
            rayon::join(|| run_from(first, &blocks[..mid], left, work), || run_from(first + mid, &blocks[mid..], right, work));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pairs of a chain i–(i+1) and i–(i+span).
    fn chain(n: u32, span: u32) -> Vec<(u32, u32)> {
        let mut pairs: Vec<(u32, u32)> = (0..n).flat_map(|i| [(i, i + 1), (i, i + span)]).filter(|&(_, j)| j < n).collect();
        pairs.sort_unstable();
        pairs.dedup();
        pairs
    }

    fn check(pairs: &[(u32, u32)], n: usize) -> PairBlocks {
        let mut cut = PairBlocks::default();
        cut.build(pairs, n, MIN_BLOCK);
        let blocks = cut.blocks();
        // The blocks tile the particles and the pairs.
        assert_eq!(blocks.iter().map(|b| b.particles.len()).sum::<usize>(), n);
        assert_eq!(blocks.iter().map(|b| b.pairs.len()).sum::<usize>(), pairs.len());
        for (k, b) in blocks.iter().enumerate() {
            let next_end = blocks.get(k + 1).map_or(b.particles.end, |n| n.particles.end);
            for (p, &(i, j)) in pairs.iter().enumerate().take(b.pairs.end).skip(b.pairs.start) {
                let (i, j) = (i as usize, j as usize);
                assert!(b.particles.contains(&i), "{b:?} ({i}, {j})");
                // j in this block or the next; cross pairs are exactly those in the next.
                assert!(j < next_end, "{b:?} ({i}, {j})");
                assert_eq!(j >= b.particles.end, cut.cross_pairs(b).contains(&(p as u32)));
            }
        }
        cut
    }

    #[test]
    fn every_pair_lies_in_its_block_or_reaches_the_next_one_only() {
        let n = 4000;
        let short = check(&chain(n, 30), n as usize);
        assert!(short.blocks().len() >= 10, "{:?}", short.blocks());
        // A long reach makes the blocks longer, never wrong.
        let long = check(&chain(n, 900), n as usize);
        assert!(long.blocks().len() < short.blocks().len());
        check(&chain(n, 3999), n as usize);
        check(&[], 10);
        check(&[], 0);
    }

    #[test]
    fn one_thread_gets_one_block_and_more_threads_two_each() {
        assert_eq!(block_target(1229, 1), 1229);
        assert_eq!(block_target(12_000, 2), 3000);
        assert_eq!(block_target(1229, 2), 308);
        // Small beds keep blocks worth a task.
        assert_eq!(block_target(600, 4), MIN_BLOCK);
        let n = 4000;
        let pairs = chain(n as u32, 30);
        let mut cut = PairBlocks::default();
        cut.build(&pairs, n, block_target(n, 1));
        assert_eq!((cut.blocks().len(), cut.cross_count()), (1, 0));
        cut.build(&pairs, n, block_target(n, 2));
        assert_eq!(cut.blocks().len(), 4);
        // Each of the 3 cuts is crossed by one pair (i, i + 1) and 30 pairs (i, i + 30).
        assert_eq!(cut.cross_count(), 3 * 31);
    }

    #[test]
    fn each_block_gets_its_own_slots_from_its_start() {
        let n = 3000usize;
        let pairs = chain(n as u32, 40);
        let mut cut = PairBlocks::default();
        cut.build(&pairs, n, MIN_BLOCK);
        let mut owner = vec![usize::MAX; n];
        let mut seen = vec![0u32; pairs.len()];
        let mut cross = vec![u32::MAX; cut.cross_count()];
        let slots = (Cut(Kind::Particle, &mut owner[..]), Cut(Kind::Pair, &mut seen[..]), Cut(Kind::Cross, &mut cross[..]));
        run_blocks(cut.blocks(), slots, &|_, block: &Block, (Cut(_, own), Cut(_, seen), Cut(_, cross))| {
            for (k, o) in own.iter_mut().take(block.particles.len()).enumerate() {
                *o = block.particles.start + k;
            }
            for s in seen.iter_mut().take(block.pairs.len()) {
                *s += 1;
            }
            for (c, &p) in cut.cross_pairs(block).iter().enumerate() {
                cross[c] = p;
            }
        });
        // Every slot was reached at its own global index, every pair once.
        assert!(owner.iter().enumerate().all(|(k, &o)| o == k));
        assert!(seen.iter().all(|&s| s == 1));
        assert_eq!(cross, cut.cross);
    }
}
