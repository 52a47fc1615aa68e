//! Broad phase: a cell list builds a Verlet list of particle pairs with a
//! skin, as LIGGGHTS' `neighbor <skin> bin` with `neigh_modify delay 0
//! check yes` does.
//!
//! - Pair (i, j), i < j, is listed when |x_i − x_j| < r_i + r_j + skin [m].
//! - The list is rebuilt when some particle has moved more than skin/2
//!   since the last build (then no pair can have closed unseen: two
//!   particles approach by at most 2 · skin/2), or when particles were
//!   added.
//! - Cells are cubes of edge 2 r_max + skin over the particles' bounding
//!   box, so every listed pair lies in the same or an adjacent cell.
//!
//! The pairs are sorted by (i, j). Each pair keeps a slot, whose contact
//! history a rebuild carries over to the same pair in the new list
//! ([`NeighborList::update`]). Each build also cuts the pairs into blocks
//! ([`PairBlocks`]), so the force loop can run on several threads with the
//! same result for any thread count.
//!
//! Buffers are reused between builds: after the first builds, a rebuild
//! allocates only when the number of pairs grows past every earlier count.

use super::Vec3;
use rayon::prelude::*;

use super::pair_blocks::{PairBlocks, block_target};
use super::particles::PARALLEL_MIN_PARTICLES;

/// Largest number of cells per particle the grid may have; a sparse cloud
/// with a large bounding box gets larger cells instead.
const MAX_CELLS_PER_PARTICLE: usize = 8;

/// A Verlet list of particle pairs, built from a cell list.
#[derive(Debug, Clone, Default)]
pub struct NeighborList {
    skin: f64,
    /// Listed pairs (i, j), i < j, sorted.
    pairs: Vec<(u32, u32)>,
    /// The previous build's pairs, kept to carry slots over.
    old_pairs: Vec<(u32, u32)>,
    /// Positions at the last build [m].
    x_built: Vec<Vec3>,
    /// The pairs' blocks for the force loop.
    blocks: PairBlocks,
    /// Cell list: particles sorted by cell, and where each cell starts.
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    by_cell: Vec<u32>,
    builds: u64,
    /// The list, `x_built` and the blocks stand for the particles as they
    /// are numbered now (false before the first build and after a
    /// renumbering, a preset or a truncation, until the next build).
    current: bool,
}

/// The grid of one build: origin [m], cell edge [m], cells per axis.
#[derive(Debug, Clone, Copy)]
struct Grid {
    origin: Vec3,
    edge: f64,
    dims: [usize; 3],
}

impl Grid {
    /// A grid over `x` with cells of at least `min_edge` [m].
    fn over(x: &[Vec3], min_edge: f64) -> Grid {
        let (mut lo, mut hi) = (x[0], x[0]);
        for p in x {
            lo = Vec3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z));
            hi = Vec3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z));
        }
        let extent = hi - lo;
        let max_cells = (MAX_CELLS_PER_PARTICLE * x.len()).max(27) as f64;
        let mut edge = min_edge;
        let count = |edge: f64| (0..3).map(|a| (extent.get(a) / edge).floor() + 1.0).product::<f64>();
        // Enlarge the cells until the grid is small enough (a sparse cloud).
        while count(edge) > max_cells {
            edge *= 1.5;
        }
        let dims = [0, 1, 2].map(|a| (extent.get(a) / edge).floor() as usize + 1);
        Grid { origin: lo, edge, dims }
    }

    /// The cell coordinates of a point inside the grid's box.
    fn coords(&self, p: Vec3) -> [usize; 3] {
        let d = p - self.origin;
        [0, 1, 2].map(|a| ((d.get(a) / self.edge) as usize).min(self.dims[a] - 1))
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    fn cells(&self) -> usize {
        self.dims.iter().product()
    }
}

impl NeighborList {
    /// An empty list.
    pub fn new() -> NeighborList {
        NeighborList {
            skin: 0.0,
            pairs: Vec::new(),
            old_pairs: Vec::new(),
            x_built: Vec::new(),
            blocks: PairBlocks::default(),
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            by_cell: Vec::new(),
            builds: 0,
            current: false,
        }
    }

    /// The skin of the last build [m].
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Listed pairs (i, j), i < j, sorted.
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// The blocks of the last build's pairs.
    pub fn blocks(&self) -> &PairBlocks {
        &self.blocks
    }

    /// Builds so far.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Whether the list must be rebuilt for positions `x`: particles were
    /// added or removed, or one has moved more than skin/2 since the build.
    pub fn is_stale(&self, x: &[Vec3]) -> bool {
        if !self.built_for(x.len()) {
            return true;
        }
        let moved = |(k, x): (usize, &Vec3)| self.moved_far(k, *x);
        if x.len() >= PARALLEL_MIN_PARTICLES { x.par_iter().enumerate().any(moved) } else { x.iter().enumerate().any(moved) }
    }

    /// Whether the last build stands for `n` particles as numbered now.
    fn built_for(&self, n: usize) -> bool {
        self.current && n == self.x_built.len()
    }

    /// Whether particle `k`, now at `x`, has moved more than skin/2 since
    /// the build, |x − x_built|² > (skin/2)² [m²] (true for a particle the
    /// build did not have).
    #[inline]
    pub fn moved_far(&self, k: usize, x: Vec3) -> bool {
        self.x_built.get(k).is_none_or(|b| (x - *b).norm2() > 0.25 * self.skin * self.skin)
    }

    /// Rebuild the list if it is stale or `skin` [m] changed. `slots` holds
    /// one value per listed pair (a contact history); after a rebuild, a
    /// pair listed before keeps its value and a new pair gets
    /// `T::default()`. Returns whether the list was rebuilt.
    pub fn update<T: Default + Copy>(&mut self, x: &[Vec3], radius: &[f64], skin: f64, slots: &mut Vec<T>) -> bool {
        self.update_knowing(x, radius, skin, slots, None)
    }

    /// [`NeighborList::update`], told by `moved` whether some particle has
    /// moved more than skin/2 ([`NeighborList::moved_far`] of every
    /// particle, tested by the caller; `None`: test it here).
    pub fn update_knowing<T: Default + Copy>(&mut self, x: &[Vec3], radius: &[f64], skin: f64, slots: &mut Vec<T>, moved: Option<bool>) -> bool {
        let stale = match moved {
            Some(moved) => moved || !self.built_for(x.len()),
            None => self.is_stale(x),
        };
        if skin == self.skin && !stale {
            return false;
        }
        self.skin = skin;
        std::mem::swap(&mut self.pairs, &mut self.old_pairs);
        self.build(x, radius);
        carry_over(&self.old_pairs, &self.pairs, slots);
        true
    }

    /// The order that sorts particles at positions `x` by cell of a grid
    /// with cells of 2 r_max + skin (ties by index): neighbours then sit
    /// near each other in memory.
    pub fn spatial_order(&self, x: &[Vec3], radius: &[f64], skin: f64) -> Vec<usize> {
        if x.is_empty() {
            return Vec::new();
        }
        let r_max = radius.iter().fold(0.0f64, |a, &r| a.max(r));
        let grid = Grid::over(x, (2.0 * r_max + skin).max(f64::MIN_POSITIVE));
        let mut order: Vec<usize> = (0..x.len()).collect();
        order.sort_by_key(|&k| (grid.index(grid.coords(x[k])), k));
        order
    }

    /// Renumber the particles after [`crate::dem::particles::Particles::permute`]
    /// with `order` (new index k = old index `order[k]`): the listed pairs
    /// and their `slots` follow, and the next [`NeighborList::update`]
    /// rebuilds. A pair whose two particles swap places (i < j no longer)
    /// gets `flip` on its slot: a contact's tangential spring, seen from the
    /// other particle, changes sign.
    pub fn renumber<T: Copy>(&mut self, order: &[usize], slots: &mut [T], flip: impl Fn(&mut T)) {
        let new_of = new_indices(order);
        for (pair, slot) in self.pairs.iter_mut().zip(slots.iter_mut()) {
            let (a, b) = (new_of[pair.0 as usize], new_of[pair.1 as usize]);
            if a > b {
                flip(slot);
            }
            *pair = (a.min(b), a.max(b));
        }
        sort_keyed(&mut self.pairs, slots);
        self.x_built.clear();
        self.current = false;
    }

    /// Take `pairs` (sorted, i < j) as the last build's list, their
    /// histories in the slots aligned with them: the next
    /// [`NeighborList::update`] rebuilds and carries them over (a contact
    /// handed on from an earlier run).
    pub fn preset(&mut self, pairs: Vec<(u32, u32)>) {
        self.pairs = pairs;
        self.x_built.clear();
        self.current = false;
    }

    /// Forget the pairs with a particle at index `n` or above (after
    /// [`NeighborList::renumber`] put the particles to remove last), and
    /// their `slots`; the next [`NeighborList::update`] rebuilds.
    pub fn truncate<T>(&mut self, n: usize, slots: &mut Vec<T>) {
        // j > i, so a pair is kept when j is.
        let mut pairs = self.pairs.iter();
        slots.retain(|_| pairs.next().is_some_and(|&(_, j)| (j as usize) < n));
        self.pairs.retain(|&(_, j)| (j as usize) < n);
        self.x_built.clear();
        self.current = false;
    }

    /// Build the pair list for positions `x` and radii `radius` [m].
    fn build(&mut self, x: &[Vec3], radius: &[f64]) {
        let n = x.len();
        self.pairs.clear();
        self.x_built.clear();
        self.x_built.extend_from_slice(x);
        self.builds += 1;
        self.current = true;
        if n > 0 {
            let r_max = radius.iter().fold(0.0f64, |a, &r| a.max(r));
            let grid = Grid::over(x, (2.0 * r_max + self.skin).max(f64::MIN_POSITIVE));
            self.sort_into_cells(x, &grid);
            self.collect_pairs(x, radius, &grid);
        }
        self.blocks.build(&self.pairs, n, block_target(n, rayon::current_num_threads()));
    }

    /// Counting sort of the particles by cell.
    fn sort_into_cells(&mut self, x: &[Vec3], grid: &Grid) {
        self.cell_of.clear();
        self.cell_of.extend(x.iter().map(|p| grid.index(grid.coords(*p)) as u32));
        self.cell_start.clear();
        self.cell_start.resize(grid.cells() + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..grid.cells() {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.by_cell.clear();
        self.by_cell.resize(x.len(), 0);
        // Fill each cell from its start; `cell_start[c]` advances and is
        // restored afterwards by shifting.
        for (k, &c) in self.cell_of.iter().enumerate() {
            let at = &mut self.cell_start[c as usize];
            self.by_cell[*at as usize] = k as u32;
            *at += 1;
        }
        for c in (1..=grid.cells()).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// Every pair i < j closer than r_i + r_j + skin, sorted by (i, j).
    fn collect_pairs(&mut self, x: &[Vec3], radius: &[f64], grid: &Grid) {
        for i in 0..x.len() {
            let first = self.pairs.len();
            let c = grid.coords(x[i]);
            let range = |a: usize| c[a].saturating_sub(1)..=(c[a] + 1).min(grid.dims[a] - 1);
            for cz in range(2) {
                for cy in range(1) {
                    for cx in range(0) {
                        let cell = grid.index([cx, cy, cz]);
                        for &j in &self.by_cell[self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize] {
                            let j = j as usize;
                            let reach = radius[i] + radius[j] + self.skin;
                            if j > i && (x[i] - x[j]).norm2() < reach * reach {
                                self.pairs.push((i as u32, j as u32));
                            }
                        }
                    }
                }
            }
            self.pairs[first..].sort_unstable();
        }
    }
}

/// The inverse of a renumbering: `new_of[old] = k` where `order[k] = old`.
pub(crate) fn new_indices(order: &[usize]) -> Vec<u32> {
    let mut new_of = vec![0u32; order.len()];
    for (k, &old) in order.iter().enumerate() {
        new_of[old] = k as u32;
    }
    new_of
}

/// Sort `keys` and the `slots` aligned with them by key.
pub(crate) fn sort_keyed<T: Copy>(keys: &mut [(u32, u32)], slots: &mut [T]) {
    let mut keyed: Vec<((u32, u32), T)> = keys.iter().copied().zip(slots.iter().copied()).collect();
    keyed.sort_unstable_by_key(|e| e.0);
    for (k, (key, slot)) in keyed.into_iter().enumerate() {
        keys[k] = key;
        slots[k] = slot;
    }
}

/// Rearrange `slots` (aligned with `old`) to align with `new`: a key in
/// both keeps its value, a new key gets the default. Both lists are sorted.
pub(crate) fn carry_over<T: Default + Copy>(old: &[(u32, u32)], new: &[(u32, u32)], slots: &mut Vec<T>) {
    let had = slots.len().min(old.len());
    // Merge forwards into the tail of an extended buffer, then drop the head.
    slots.resize(had + new.len(), T::default());
    let (kept, fresh) = slots.split_at_mut(had);
    let mut o = 0;
    for (k, pair) in new.iter().enumerate() {
        while o < had && old[o] < *pair {
            o += 1;
        }
        fresh[k] = if o < had && old[o] == *pair { kept[o] } else { T::default() };
    }
    slots.drain(..had);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn cloud(n: usize, seed: u64) -> (Vec<Vec3>, Vec<f64>) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let x = (0..n).map(|_| Vec3::new(rng.random::<f64>() * 2e-3, rng.random::<f64>() * 1e-3, rng.random::<f64>() * 3e-3)).collect();
        let r = (0..n).map(|_| 5e-5 + 5e-5 * rng.random::<f64>()).collect();
        (x, r)
    }

    /// The pairs an O(N²) loop finds within r_i + r_j + skin.
    fn brute_force(x: &[Vec3], r: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let mut v = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let reach = r[i] + r[j] + skin;
                if (x[i] - x[j]).norm2() < reach * reach {
                    v.push((i as u32, j as u32));
                }
            }
        }
        v
    }

    #[test]
    fn the_cell_list_finds_exactly_the_pairs_of_the_brute_force_loop() {
        for (n, seed) in [(1, 1), (2, 2), (300, 3), (2000, 4)] {
            let (x, r) = cloud(n, seed);
            let mut list = NeighborList::new();
            let mut slots: Vec<u8> = Vec::new();
            assert!(list.update(&x, &r, 2e-5, &mut slots));
            assert_eq!(list.pairs(), brute_force(&x, &r, 2e-5).as_slice(), "n = {n}");
            assert_eq!(slots.len(), list.pairs().len());
        }
    }

    #[test]
    fn a_sparse_cloud_gets_a_bounded_grid_and_the_same_pairs() {
        // Two clumps a kilometre apart: the grid must not have 1e14 cells.
        let (mut x, r) = cloud(200, 5);
        for p in x.iter_mut().skip(100) {
            p.x += 1e3;
        }
        let mut list = NeighborList::new();
        list.update(&x, &r, 1e-5, &mut Vec::<u8>::new());
        assert_eq!(list.pairs(), brute_force(&x, &r, 1e-5).as_slice());
        assert!(list.cell_start.len() <= MAX_CELLS_PER_PARTICLE * 200 + 2);
    }

    #[test]
    fn the_list_is_rebuilt_only_past_half_the_skin_and_slots_follow_their_pairs() {
        let (mut x, r) = cloud(500, 6);
        let skin = 2e-5;
        let mut list = NeighborList::new();
        let mut slots: Vec<(u32, u32)> = Vec::new();
        list.update(&x, &r, skin, &mut slots);
        // Mark every slot with its pair.
        slots.copy_from_slice(list.pairs());
        x[7].x += 0.49 * skin;
        assert!(!list.update(&x, &r, skin, &mut slots), "moved less than skin/2");
        x[7].x += 0.02 * skin;
        assert!(list.update(&x, &r, skin, &mut slots), "moved more than skin/2");
        assert_eq!(list.builds(), 2);
        assert_eq!(list.pairs(), brute_force(&x, &r, skin).as_slice());
        for (pair, slot) in list.pairs().iter().zip(&slots) {
            assert!(*slot == *pair || *slot == (0, 0), "slot {slot:?} on pair {pair:?}");
        }
        // Moving a particle far away drops its pairs and creates new ones with default slots.
        x[7] = Vec3::new(-1.0, -1.0, -1.0);
        x[8] = Vec3::new(-1.0, -1.0, -1.0 + 1e-4);
        list.update(&x, &r, skin, &mut slots);
        let k = list.pairs().iter().position(|p| *p == (7, 8)).expect("the new pair is listed");
        assert_eq!(slots[k], (0, 0));
        assert_eq!(slots.len(), list.pairs().len());
    }

    #[test]
    fn every_build_cuts_its_pairs_into_blocks() {
        let (x, r) = cloud(400, 7);
        let mut list = NeighborList::new();
        list.update(&x, &r, 3e-5, &mut Vec::<u8>::new());
        let blocks = list.blocks().blocks();
        assert_eq!(blocks.iter().map(|b| b.pairs.len()).sum::<usize>(), list.pairs().len());
        assert_eq!(blocks.iter().map(|b| b.particles.len()).sum::<usize>(), x.len());
    }

    #[test]
    fn a_truncation_rebuilds_even_down_to_no_particles() {
        let (x, r) = (vec![Vec3::ZERO, Vec3::new(1.5e-4, 0.0, 0.0)], vec![1e-4; 2]);
        let mut list = NeighborList::new();
        let mut slots = Vec::<u8>::new();
        assert!(list.update(&x, &r, 1e-5, &mut slots));
        assert_eq!(list.pairs().len(), 1);
        list.truncate(0, &mut slots);
        // Told that nothing moved, the list still rebuilds for the new count.
        assert!(list.update_knowing(&[], &[], 1e-5, &mut slots, Some(false)), "after a truncation");
        assert!(list.blocks().blocks().is_empty() && list.pairs().is_empty());
        assert!(!list.update_knowing(&[], &[], 1e-5, &mut slots, Some(false)), "built for no particles");
        assert!(list.update(&x, &r, 1e-5, &mut slots), "particles added");
        list.truncate(0, &mut slots);
        assert!(list.update(&[], &[], 1e-5, &mut slots), "after a truncation, testing here");
    }

    #[test]
    fn adding_particles_or_changing_the_skin_rebuilds() {
        let (mut x, mut r) = cloud(50, 8);
        let mut list = NeighborList::new();
        list.update(&x, &r, 1e-5, &mut Vec::<u8>::new());
        assert!(!list.update(&x, &r, 1e-5, &mut Vec::<u8>::new()));
        assert!(list.update(&x, &r, 2e-5, &mut Vec::<u8>::new()), "a new skin rebuilds");
        x.push(x[0] + Vec3::new(1e-5, 0.0, 0.0));
        r.push(5e-5);
        assert!(list.update(&x, &r, 2e-5, &mut Vec::<u8>::new()));
        assert!(list.pairs().contains(&(0, 50)));
    }
}
