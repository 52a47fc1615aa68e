//! A DEM system: particles, walls, the contact laws and one time step in
//! LIGGGHTS' order (`run`: set-up force pass, then per step
//! `nve/sphere` initial → pair forces → wall forces → gravity → added
//! forces → drag → `nve/sphere` final).
//!
//! Particle pairs come from a Verlet list ([`NeighborList`]). Their forces
//! are evaluated block by block, blocks side by side on the threads, and
//! each particle sums them in pair order ([`crate::dem::pair_blocks`]):
//! the result is the same for any thread count, and the same as a
//! sequential loop over the pairs in (i, j) order.
//!
//! A step is three parallel regions over the blocks, back to back, run by
//! a [`Team`] of as many threads as the rayon pool the step runs in (its
//! helpers spin between regions instead of sleeping): the first half of the
//! integration with the neighbour list's staleness test; the cross pairs
//! beside the walls' contacts; and each block's sums (pairs, walls,
//! gravity, added forces, drag) with the second half of the integration.
//! Between them one thread moves the walls, rebuilds the neighbour list
//! and the walls' candidates when due, and sums the walls' loads.

use std::sync::atomic::{AtomicBool, Ordering};

use super::contact::{ContactForces, ContactGeometry, ContactHistory, ContactLaw, Partner, sphere_sphere};
use super::integrate::NveSphere;
use super::model::cohesion::Cohesion;
use super::neighbor::NeighborList;
use super::pair_blocks::{Block, Cut, Kind, MAX_TEAM_BLOCKS, block_cells, cells, run_blocks, run_blocks_on, take};
use super::particles::{Motion, ParticleInit, ParticleState, Particles};
use super::team::Team;
use super::walls::Wall;
use super::{DemError, Vec3, positive};

/// A force added to one particle, F(n) = base + amplitude · cos(ω_step · n)
/// [N] at step n (LIGGGHTS `fix addforce` with equal-style variables of `step`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AddedForce {
    pub particle: usize,
    pub base_n: Vec3,
    pub amplitude_n: Vec3,
    /// ω_step [rad per step].
    pub angular_per_step: f64,
}

impl AddedForce {
    /// The force at step `n` [N].
    pub fn at(&self, n: u64) -> Vec3 {
        let c = (self.angular_per_step * n as f64).cos();
        Vec3::new(
            self.base_n.x + self.amplitude_n.x * c,
            self.base_n.y + self.amplitude_n.y * c,
            self.base_n.z + self.amplitude_n.z * c,
        )
    }
}

/// Particle pairs `(i, j)`, i < j, with their contact histories.
pub type PairHistories<H> = Vec<((u32, u32), ContactHistory<H>)>;

/// The other side of a recorded contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ContactPartner {
    Particle(usize),
    /// Wall index and element index.
    Wall(usize, usize),
}

/// One contact of the last force evaluation (recorded on request).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSample {
    pub i: usize,
    pub partner: ContactPartner,
    /// Overlap δn [m] and centre distance r [m].
    pub deltan: f64,
    pub r: f64,
    /// Elastic Hertz force k_n δn [N] and the signed cohesion force [N].
    pub elastic_n: f64,
    pub cohesion_n: f64,
    /// Normal force entering the Coulomb limit [N] and the tangential force on i [N].
    pub force_n: f64,
    pub tangential: Vec3,
    /// Total contact force on i [N].
    pub force_i: Vec3,
}

/// What the first pass of the pair loop leaves for a touching cross pair
/// (see [`crate::dem::pair_blocks`]): the force on i and both torques.
#[derive(Debug, Clone, Copy)]
struct PairOutcome {
    force_i: Vec3,
    torque_i: Vec3,
    torque_j: Vec3,
}

/// Particles, walls and laws, generic over the cohesion model `C`.
#[derive(Debug, Clone)]
pub struct System<C: Cohesion> {
    pub particles: Particles,
    /// Law between particles.
    pub pair_law: ContactLaw<C>,
    pub walls: Vec<Wall<C>>,
    /// Gravitational acceleration [m/s²].
    pub gravity: Vec3,
    pub added_forces: Vec<AddedForce>,
    /// A drag F = −m c v on every particle, c [1/s] (0: none): the fill's
    /// settling drag `fix addforce -mass*(g/v_t)*v`, c = g/v_t.
    pub drag_per_s: f64,
    pub integrator: NveSphere,
    /// Steps done.
    pub step: u64,
    /// Record every contact of each force evaluation in `contacts`.
    pub record_contacts: bool,
    pub contacts: Vec<ContactSample>,
    /// Neighbour skin [m]; `None`: half the largest particle diameter (the
    /// decks' default `skin_fraction`).
    pub skin_m: Option<f64>,
    /// LIGGGHTS' `neigh_modify contact_distance_factor` f (≥ 1): a listed
    /// pair that does not touch starts afresh (`surfacesClose`) when its
    /// centres are closer than f·(r_i + r_j). At LIGGGHTS' default 1, the
    /// stage decks' setting, a pair that separated keeps its tangential
    /// spring (and its cohesion history) while it stays listed, and takes
    /// it up again if it touches again; the crosscheck decks set 1.01; ∞
    /// resets every pair that separates.
    pub contact_distance_factor: f64,
    neighbors: NeighborList,
    /// History of each listed pair, aligned with the list.
    pair_history: Vec<ContactHistory<C::History>>,
    /// The outcome of each cross pair (`None`: it does not touch).
    cross_out: Vec<Option<PairOutcome>>,
    /// Each listed pair's recorded contact (only while contacts are recorded).
    pair_samples: Vec<Option<ContactSample>>,
    /// Which listed pairs touched in the last force pass.
    pair_touching: Vec<bool>,
    set_up: bool,
    /// The threads of the parallel regions (as many as the rayon pool's).
    team: Team,
}

impl<C: Cohesion> System<C> {
    /// An empty system with time step `dt` [s].
    pub fn new(pair_law: ContactLaw<C>, dt: f64) -> Result<System<C>, DemError> {
        positive("time step [s]", dt)?;
        Ok(System {
            particles: Particles::default(),
            pair_law,
            walls: Vec::new(),
            gravity: Vec3::ZERO,
            added_forces: Vec::new(),
            drag_per_s: 0.0,
            integrator: NveSphere { dt },
            step: 0,
            record_contacts: false,
            contacts: Vec::new(),
            skin_m: None,
            contact_distance_factor: 1.0,
            neighbors: NeighborList::new(),
            pair_history: Vec::new(),
            cross_out: Vec::new(),
            pair_samples: Vec::new(),
            pair_touching: Vec::new(),
            set_up: false,
            team: Team::new(1),
        })
    }

    /// Add a particle; returns its index.
    pub fn add_particle(&mut self, p: ParticleInit) -> Result<usize, DemError> {
        self.particles.push(p)
    }

    /// Add a force on a particle.
    pub fn add_force(&mut self, f: AddedForce) -> Result<(), DemError> {
        if f.particle >= self.particles.len() {
            return Err(DemError::NoSuchParticle {
                index: f.particle,
                count: self.particles.len(),
            });
        }
        self.added_forces.push(f);
        Ok(())
    }

    /// The set-up force pass of a LIGGGHTS `run`: forces of the initial
    /// state, without advancing any contact history. Called by the first
    /// [`System::step`] if not called before.
    pub fn setup(&mut self) {
        self.compute_forces(false, None, None);
        self.set_up = true;
    }

    /// One time step.
    pub fn step(&mut self) {
        let threads = rayon::current_num_threads();
        if self.team.requested() != threads {
            self.team = Team::new(threads);
        }
        if !self.set_up {
            self.setup();
        }
        let moved = self.initial();
        for wall in &mut self.walls {
            wall.advance(self.integrator.dt);
        }
        self.step += 1;
        self.compute_forces(true, Some(self.integrator), moved);
    }

    /// The first half of a step (`nve/sphere` initial), block by block on
    /// the threads when the last neighbour build's blocks cover the
    /// particles, which then also tells whether a particle moved more than
    /// skin/2 (`Some`); else on this thread (`None`: not tested). It is a
    /// region of the [`Team`] of its own, little work, but one gap less
    /// for the helpers to wait through on this thread.
    fn initial(&mut self) -> Option<bool> {
        let blocks = self.neighbors.blocks().blocks();
        let n = self.particles.len();
        if blocks.last().is_none_or(|b| b.particles.end != n) {
            self.integrator.initial(&mut self.particles);
            return None;
        }
        let (nve, neighbors, team) = (self.integrator, &self.neighbors, &mut self.team);
        let Particles { x, v, omega, f, torque, radius, mass, .. } = &mut self.particles;
        let (f, torque, radius, mass) = (&f[..], &torque[..], &radius[..], &mass[..]);
        let moved = AtomicBool::new(false);
        let slots = (Cut(Kind::Particle, &mut x[..]), Cut(Kind::Particle, &mut v[..]), Cut(Kind::Particle, &mut omega[..]));
        run_blocks_on(team, blocks, slots, &|_, block: &Block, (Cut(_, x), Cut(_, v), Cut(_, omega))| {
            let mut far = false;
            for (l, k) in block.particles.clone().enumerate() {
                nve.initial_one(Motion { x: &mut x[l], v: &mut v[l], omega: &mut omega[l], f: f[k], torque: torque[k], radius: radius[k], mass: mass[k] });
                far |= neighbors.moved_far(k, x[l]);
            }
            if far {
                moved.store(true, Ordering::Relaxed);
            }
        });
        Some(moved.into_inner())
    }

    /// Forces and torques of the current positions and velocities: the
    /// particle pairs', then each wall's (in wall order), then gravity,
    /// the added forces and the drag (the order of the fixes in the decks),
    /// summed per particle in that order; then `finish` (the step's
    /// second half, if given); then each wall's load and, when recorded,
    /// the contacts (pairs, then walls in order). See [`System::forces`].
    fn compute_forces(&mut self, update: bool, finish: Option<NveSphere>, moved: Option<bool>) {
        self.contacts.clear();
        self.forces(update, finish, moved);
        let contacts = &mut self.contacts;
        if self.record_contacts {
            contacts.extend(self.pair_samples.iter().flatten().copied());
        }
        for wall in &mut self.walls {
            wall.settle_load(self.record_contacts.then_some(&mut *contacts));
        }
    }

    /// Remove the particles for which `keep` is false, as LIGGGHTS'
    /// `delete_atoms … compress no` does: the others keep their order,
    /// their contacts and the contacts' histories. Added forces on removed
    /// particles go with them. Returns how many were removed.
    pub fn remove_particles(&mut self, keep: &[bool]) -> usize {
        let n = self.particles.len();
        let (mut order, removed): (Vec<usize>, Vec<usize>) = (0..n).partition(|&k| keep.get(k).copied().unwrap_or(true));
        let kept = order.len();
        if kept == n {
            return 0;
        }
        order.extend(removed);
        self.particles.permute(&order);
        // Kept particles keep their relative order, so no kept pair swaps sides.
        self.neighbors.renumber(&order, &mut self.pair_history, |h| h.shear = -h.shear);
        self.neighbors.truncate(kept, &mut self.pair_history);
        self.particles.truncate(kept);
        for wall in &mut self.walls {
            wall.renumber(&order);
            wall.truncate(kept);
        }
        let new_of = super::neighbor::new_indices(&order);
        self.added_forces.retain_mut(|a| {
            a.particle = new_of[a.particle] as usize;
            a.particle < kept
        });
        self.set_up = false;
        n - kept
    }

    /// The particle pairs with a contact history, and the histories: what
    /// a restart hands on (`(i, j)` sorted, i < j).
    pub fn pair_histories(&self) -> PairHistories<C::History> {
        // LIGGGHTS' restart keeps every pair whose contact was not closed:
        // the touching ones and those that separated with a spring kept.
        let touching = |k: usize| self.pair_touching.get(k).copied().unwrap_or(false);
        let kept = |k: usize, h: &ContactHistory<C::History>| touching(k) || *h != ContactHistory::default();
        self.neighbors.pairs().iter().zip(&self.pair_history).enumerate().filter(|(k, (_, h))| kept(*k, h)).map(|(_, (p, h))| (*p, *h)).collect()
    }

    /// Take the pair histories of [`System::pair_histories`] (for the
    /// particles as they are numbered now); they are carried over to the
    /// pairs of the next neighbour build.
    pub fn restore_pair_histories(&mut self, pairs: PairHistories<C::History>) {
        let (keys, histories): (Vec<_>, Vec<_>) = pairs.into_iter().unzip();
        self.neighbors.preset(keys);
        self.pair_history = histories;
        self.pair_touching.clear();
        self.set_up = false;
    }

    /// The deepest particle–particle overlap of the last force pass and the
    /// mean over the touching pairs [m] (`None`: no pair touches).
    pub fn pair_overlaps_m(&self) -> Option<(f64, f64)> {
        let p = &self.particles;
        let (mut max, mut sum, mut count) = (f64::MIN, 0.0, 0usize);
        for (&(i, j), &t) in self.neighbors.pairs().iter().zip(&self.pair_touching) {
            if t {
                let (i, j) = (i as usize, j as usize);
                let d = p.radius[i] + p.radius[j] - (p.x[i] - p.x[j]).norm();
                max = max.max(d);
                sum += d;
                count += 1;
            }
        }
        (count > 0).then(|| (max, sum / count as f64))
    }

    /// Sort the particles in space (by cell of the neighbour grid), as
    /// LIGGGHTS' `atom_modify sort` does, so that a particle's neighbours sit
    /// near it in memory. **Particle indices change**: particle `order[k]`
    /// becomes particle `k` (the returned order); contact histories and
    /// added forces follow their particles.
    pub fn sort_spatially(&mut self) -> Vec<usize> {
        let p = &mut self.particles;
        let skin = self.skin_m.unwrap_or_else(|| p.radius.iter().fold(0.0f64, |a, &r| a.max(r)));
        let order = self.neighbors.spatial_order(&p.x, &p.radius, skin);
        p.permute(&order);
        self.neighbors.renumber(&order, &mut self.pair_history, |h| h.shear = -h.shear);
        for wall in &mut self.walls {
            wall.renumber(&order);
        }
        let new_of = super::neighbor::new_indices(&order);
        for a in &mut self.added_forces {
            a.particle = new_of[a.particle] as usize;
        }
        order
    }

    /// Pairs in the neighbour list, and of them those that touched in the
    /// last force pass.
    pub fn pair_counts(&self) -> (usize, usize) {
        (self.neighbors.pairs().len(), self.pair_touching.iter().filter(|&&t| t).count())
    }

    /// Blocks the pair loop is cut into (see [`crate::dem::pair_blocks`]):
    /// at most this many threads share it.
    pub fn pair_blocks(&self) -> usize {
        self.neighbors.blocks().blocks().len()
    }

    /// Neighbour list rebuilds so far.
    pub fn neighbor_builds(&self) -> u64 {
        self.neighbors.builds()
    }

    /// Every particle's force and torque, in two parallel regions over the
    /// pair blocks (a listed pair that does not touch keeps or drops its
    /// history by [`System::contact_distance_factor`]).
    /// 1. The cross pairs (pass 1 of [`crate::dem::pair_blocks`]) beside
    ///    the walls' contacts, which read the particles and write only
    ///    their own candidates.
    /// 2. Each block's particles: cleared, then the pair forces in pair
    ///    order (pass 2, which reads only the block's own particles), each
    ///    wall's, gravity, the added forces and the drag; then `finish`,
    ///    the step's second half (`nve/sphere` final), if given. A
    ///    particle's sum has the order of one sequential loop, so the
    ///    result is the same for any thread count.
    ///
    /// `moved`: whether a particle moved more than skin/2 since the
    /// neighbour build, if known ([`NeighborList::update_knowing`]).
    fn forces(&mut self, update: bool, finish: Option<NveSphere>, moved: Option<bool>) {
        let dt = self.integrator.dt;
        let record = self.record_contacts;
        let p = &mut self.particles;
        let skin = self.skin_m.unwrap_or_else(|| p.radius.iter().fold(0.0f64, |a, &r| a.max(r)));
        let rebuilt = self.neighbors.update_knowing(&p.x, &p.radius, skin, &mut self.pair_history, moved);
        for wall in self.walls.iter_mut().filter(|w| rebuilt || w.needs_rebuild(p.len(), skin)) {
            wall.rebuild(p, skin);
        }
        let pairs = self.neighbors.pairs();
        self.pair_touching.resize(pairs.len(), false);
        self.pair_samples.clear();
        if record {
            self.pair_samples.resize(pairs.len(), None);
        }
        let Particles { x, v, omega, f, torque, radius, density, mass } = p;
        let (x, radius, density, mass) = (&x[..], &radius[..], &density[..], &mass[..]);
        let particles = ParticleState { x, v: &v[..], omega: &omega[..], radius, density, mass };
        let state = PairState { law: &self.pair_law, dt, update, close_sq: self.contact_distance_factor * self.contact_distance_factor };
        let cut = self.neighbors.blocks();
        let blocks = cut.blocks();
        // Every slot is written by the first pass.
        self.cross_out.resize(cut.cross_count(), None);
        // Region 1: the cross pairs into their own slots, beside the walls.
        let slots = (
            Cut(Kind::Pair, &mut self.pair_history[..]),
            Cut(Kind::Pair, &mut self.pair_touching[..]),
            Cut(Kind::Pair, &mut self.pair_samples[..]),
            Cut(Kind::Cross, &mut self.cross_out[..]),
        );
        let cross = |block: &Block, (Cut(_, history), Cut(_, touching), Cut(_, samples), Cut(_, out)): (Cut<_>, Cut<bool>, Cut<_>, Cut<_>)| {
            for (c, &p) in cut.cross_pairs(block).iter().enumerate() {
                let k = p as usize - block.pairs.start;
                out[c] = state.contact(&particles, 0, pairs[p as usize], &mut history[k], &mut touching[k], samples.get_mut(k));
            }
        };
        let (walls, team) = (&mut self.walls, &mut self.team);
        if team.threads() == 1 || blocks.len() > MAX_TEAM_BLOCKS || walls.len() > MAX_TEAM_BLOCKS {
            rayon::join(
                || run_blocks(blocks, slots, &|_, block: &Block, s| cross(block, s)),
                || {
                    for (w, wall) in walls.iter_mut().enumerate() {
                        wall.evaluate(particles, dt, update, w, record, true);
                    }
                },
            );
        } else {
            // Tasks: each wall (on its own thread, unforked), then each
            // block's cross pairs.
            let n_walls = walls.len();
            let (wall_cells, cross_cells) = (cells(walls.iter_mut()), block_cells(blocks, slots));
            team.run(n_walls + blocks.len(), &|k| match k.checked_sub(n_walls) {
                None => take(&wall_cells[k]).evaluate(particles, dt, update, k, record, false),
                Some(b) => cross(&blocks[b], take(&cross_cells[b])),
            });
        }
        // Region 2: each block's particles in pair order (the previous
        // block's cross pairs, j side, then the block's own pairs), then
        // the walls and the body forces.
        let (cross_out, walls) = (&self.cross_out, &self.walls);
        let body = BodyForces { gravity: self.gravity, drag_per_s: self.drag_per_s, step: self.step, added: &self.added_forces };
        let slots = (
            (Cut(Kind::Particle, &mut f[..]), Cut(Kind::Particle, &mut torque[..]), Cut(Kind::Particle, &mut v[..]), Cut(Kind::Particle, &mut omega[..])),
            (Cut(Kind::Pair, &mut self.pair_history[..]), Cut(Kind::Pair, &mut self.pair_touching[..]), Cut(Kind::Pair, &mut self.pair_samples[..])),
        );
        run_blocks_on(&mut self.team, blocks, slots, &|b, block: &Block, ((Cut(_, f), Cut(_, t), Cut(_, v), Cut(_, omega)), (Cut(_, history), Cut(_, touching), Cut(_, samples)))| {
            let (base, own) = (block.particles.start, block.particles.clone());
            let n = own.len();
            let (f, t, v, omega) = (&mut f[..n], &mut t[..n], &mut v[..n], &mut omega[..n]);
            let (radius, mass) = (&radius[own.clone()], &mass[own.clone()]);
            f.fill(Vec3::ZERO);
            t.fill(Vec3::ZERO);
            if let Some(prev) = b.checked_sub(1).map(|a| &blocks[a]) {
                for (&p, out) in cut.cross_pairs(prev).iter().zip(&cross_out[prev.cross.clone()]) {
                    if let Some(o) = out {
                        let j = pairs[p as usize].1 as usize - base;
                        f[j] -= o.force_i;
                        t[j] += o.torque_j;
                    }
                }
            }
            // The block's own particles, read where pass 2 reads them.
            let local = ParticleState { x: &x[own.clone()], v, omega, radius, density: &density[own.clone()], mass };
            let mut cross = block.cross.start;
            for (k, &(i, j)) in pairs[block.pairs.clone()].iter().enumerate() {
                let (li, lj) = (i as usize - base, j as usize - base);
                if j as usize >= block.particles.end {
                    if let Some(o) = &cross_out[cross] {
                        f[li] += o.force_i;
                        t[li] += o.torque_i;
                    }
                    cross += 1;
                } else if let Some(o) = state.contact(&local, base, (i, j), &mut history[k], &mut touching[k], samples.get_mut(k)) {
                    f[li] += o.force_i;
                    t[li] += o.torque_i;
                    f[lj] -= o.force_i;
                    t[lj] += o.torque_j;
                }
            }
            for wall in walls {
                wall.add_to(own.clone(), f, t);
            }
            body.add_to(own, f, v, mass);
            if let Some(nve) = &finish {
                for k in 0..n {
                    nve.finish_one(&mut v[k], &mut omega[k], f[k], t[k], radius[k], mass[k]);
                }
            }
        });
    }
}

/// The forces on each particle's body after its contacts, in the decks'
/// order: gravity F = m g, the added forces, the drag F = −m c v [N].
struct BodyForces<'a> {
    gravity: Vec3,
    /// c [1/s] (0: no drag).
    drag_per_s: f64,
    /// The step the added forces are evaluated at.
    step: u64,
    added: &'a [AddedForce],
}

impl BodyForces<'_> {
    /// Add the body forces to the particles `own`, whose forces `f`,
    /// velocities `v` [m/s] and masses `mass` [kg] start at `own.start`.
    fn add_to(&self, own: std::ops::Range<usize>, f: &mut [Vec3], v: &[Vec3], mass: &[f64]) {
        let g = self.gravity;
        for (f, &m) in f.iter_mut().zip(mass) {
            f.x += m * g.x;
            f.y += m * g.y;
            f.z += m * g.z;
        }
        for a in self.added.iter().filter(|a| own.contains(&a.particle)) {
            f[a.particle - own.start] += a.at(self.step);
        }
        if self.drag_per_s != 0.0 {
            for ((f, &m), &v) in f.iter_mut().zip(mass).zip(v) {
                *f += v * (-m * self.drag_per_s);
            }
        }
    }
}

/// What the pair loop reads beside the particles: the law, the step and
/// whether histories advance.
struct PairState<'a, C: Cohesion> {
    law: &'a ContactLaw<C>,
    dt: f64,
    update: bool,
    /// f² of [`System::contact_distance_factor`].
    close_sq: f64,
}

impl<C: Cohesion> PairState<'_, C> {
    /// Pair (i, j)'s forces, its touching flag and, when recorded, its
    /// contact, from the particles `p`, whose element 0 is particle `base`;
    /// a pair that does not touch starts afresh only within the contact
    /// distance factor ([`System::contact_distance_factor`]).
    #[inline(always)]
    fn contact(&self, p: &ParticleState<'_>, base: usize, (gi, gj): (u32, u32), history: &mut ContactHistory<C::History>, touching: &mut bool, sample: Option<&mut Option<ContactSample>>) -> Option<PairOutcome> {
        let (i, j) = (gi as usize - base, gj as usize - base);
        let Some(g) = sphere_sphere::geometry(p.x[i], p.radius[i], p.x[j], p.radius[j]) else {
            let radsum = p.radius[i] + p.radius[j];
            if self.close_sq > 1.0 && (p.x[i] - p.x[j]).norm2() < self.close_sq * radsum * radsum {
                *history = ContactHistory::default();
            }
            *touching = false;
            return None;
        };
        *touching = true;
        let c = self.law.evaluate(&g, &p.body(i), &Partner::Particle(p.body(j)), history, self.dt, self.update);
        if let Some(sample) = sample {
            *sample = Some(ContactSample::new(gi as usize, ContactPartner::Particle(gj as usize), &g, &c));
        }
        Some(PairOutcome { force_i: c.force_i, torque_i: c.torque_i, torque_j: c.torque_j })
    }
}

impl ContactSample {
    pub(crate) fn new(i: usize, partner: ContactPartner, g: &ContactGeometry, c: &ContactForces) -> ContactSample {
        ContactSample {
            i,
            partner,
            deltan: g.deltan,
            r: g.r,
            elastic_n: c.normal.elastic_n,
            cohesion_n: c.cohesion_n,
            force_n: c.force_n,
            tangential: c.tangential,
            force_i: c.force_i,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::contact::sphere_plane::Plane;
    use crate::dem::material::{Elastic, PairCoefficients};
    use crate::dem::model::cohesion::Sjkr2;
    use crate::dem::particles::ParticleInit;
    use crate::dem::walls::{Wall, WallShape};
    use rand::{Rng, SeedableRng};

    const R: f64 = 1e-4;

    /// `n` particles on a jittered lattice of spacing 1.9 r in a box of
    /// planes, overlapping and moving, with SJKR2 cohesion and gravity: a
    /// bed that rearranges quickly, so the neighbour list rebuilds often.
    fn bed(n: usize, skin_m: Option<f64>) -> System<Sjkr2> {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = ContactLaw::new(PairCoefficients::new(m, m, 0.5, 0.3).unwrap(), Sjkr2::new(2e4).unwrap());
        let mut sys = System::new(law, 2e-7).unwrap();
        let side = (n as f64).cbrt().ceil() as usize;
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        for k in 0..n {
            let (a, b, c) = (k % side, (k / side) % side, k / (side * side));
            let mut centred = || Vec3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5);
            let x = Vec3::new(2.0 + 1.9 * a as f64, 2.0 + 1.9 * b as f64, 2.0 + 1.9 * c as f64) * R + centred() * (0.1 * R);
            let v = centred() * 0.05;
            let radius_m = R * (0.9 + 0.2 * rng.random::<f64>());
            sys.add_particle(ParticleInit { x, v, omega: Vec3::ZERO, radius_m, density_kg_m3: 1500.0 }).unwrap();
        }
        let top = (3.0 + 1.9 * side as f64) * R;
        for (axis, offset) in [(0, 0.0), (0, top), (1, 0.0), (1, top), (2, 0.0)] {
            sys.walls.push(Wall::new(WallShape::Plane(Plane::new(axis, offset)), law));
        }
        sys.gravity = Vec3::new(0.0, 0.0, -9.81);
        sys.skin_m = skin_m;
        sys
    }

    fn state(sys: &System<Sjkr2>) -> Vec<[Vec3; 4]> {
        let p = &sys.particles;
        (0..p.len()).map(|k| [p.x[k], p.v[k], p.omega[k], p.f[k]]).collect()
    }

    /// The skin changes only how often the list is rebuilt, never a force,
    /// when every pair that separates starts afresh (contact distance
    /// factor ∞; at LIGGGHTS' 1 a separated pair's spring lasts while it
    /// is listed, so there the skin matters, as in LIGGGHTS): skin 0 (a
    /// list of the touching pairs, rebuilt every step) and a wide skin give
    /// bitwise the same trajectory, histories carried over included.
    #[test]
    fn the_skin_changes_no_force_and_histories_survive_rebuilds() {
        let (mut tight, mut wide) = (bed(600, Some(0.0)), bed(600, Some(0.3 * R)));
        (tight.contact_distance_factor, wide.contact_distance_factor) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..400 {
            tight.step();
            wide.step();
        }
        assert_eq!(state(&tight), state(&wide));
        assert!(tight.neighbor_builds() >= 400);
        let w = wide.neighbor_builds();
        assert!((2..100).contains(&w), "the wide skin rebuilt {w} times in 400 steps");
        // The comparison is not empty: contacts carried history through rebuilds.
        assert!(wide.pair_history.iter().any(|h| h.shear.norm() > 0.0));
    }

    /// Removing particles (the split) keeps the others' order, contacts
    /// and histories: a bed with five far-away particles at the front,
    /// removed half-way, then steps bitwise as the bed that never had them,
    /// although every kept particle's index shifted by five.
    #[test]
    fn removed_particles_leave_the_others_and_their_contacts_as_they_were() {
        let plain = bed(600, None);
        let mut with_extra = System::new(plain.pair_law, plain.integrator.dt).unwrap();
        for k in 0..5 {
            let x = Vec3::new((2.0 + 4.0 * k as f64) * R, 3.0 * R, 1.0);
            with_extra.add_particle(ParticleInit { x, v: Vec3::ZERO, omega: Vec3::ZERO, radius_m: R, density_kg_m3: 1500.0 }).unwrap();
        }
        for k in 0..plain.particles.len() {
            let p = &plain.particles;
            with_extra.add_particle(ParticleInit { x: p.x[k], v: p.v[k], omega: p.omega[k], radius_m: p.radius[k], density_kg_m3: p.density[k] }).unwrap();
        }
        (with_extra.walls, with_extra.gravity, with_extra.skin_m) = (plain.walls.clone(), plain.gravity, plain.skin_m);
        let mut plain = plain;
        for _ in 0..200 {
            plain.step();
            with_extra.step();
        }
        let keep: Vec<bool> = (0..605).map(|k| k >= 5).collect();
        assert_eq!(with_extra.remove_particles(&keep), 5);
        assert!(with_extra.pair_history.iter().any(|h| h.shear.norm() > 0.0), "the kept contacts have tangential history");
        plain.setup();
        for _ in 0..200 {
            plain.step();
            with_extra.step();
        }
        assert_eq!(state(&plain), state(&with_extra));
    }

    /// The pair histories handed to a fresh system of the same particles
    /// continue the contacts: without walls, the two trajectories are
    /// bitwise the same (a restart); dropped, the tangential springs start
    /// afresh and the trajectories part.
    #[test]
    fn handed_on_pair_histories_continue_the_contacts() {
        let mut first = bed(400, None);
        for _ in 0..300 {
            first.step();
        }
        let fresh = |from: &System<Sjkr2>| {
            let mut s = System::new(from.pair_law, from.integrator.dt).unwrap();
            let p = &from.particles;
            for k in 0..p.len() {
                s.add_particle(ParticleInit { x: p.x[k], v: p.v[k], omega: p.omega[k], radius_m: p.radius[k], density_kg_m3: p.density[k] }).unwrap();
            }
            (s.gravity, s.skin_m, s.step) = (from.gravity, from.skin_m, from.step);
            s
        };
        let (mut resumed, mut forgetful) = (fresh(&first), fresh(&first));
        let histories = first.pair_histories();
        assert!(histories.iter().any(|(_, h)| h.shear.norm() > 0.0));
        resumed.restore_pair_histories(histories);
        first.walls.clear();
        first.setup();
        for _ in 0..200 {
            first.step();
            resumed.step();
            forgetful.step();
        }
        assert_eq!(state(&first), state(&resumed));
        assert_ne!(state(&first), state(&forgetful));
    }

    /// The drag F = −m c v is what `fix addforce` adds: a free particle's
    /// velocity decays as e^(−c t). At c·dt = 1e-3 the integrator, which
    /// evaluates the drag on the half-step velocity, lags the exponential by
    /// 4.8e-4 relative after 1 000 steps (measured); the tolerance is 1e-3.
    #[test]
    fn the_settling_drag_slows_a_free_particle_exponentially() {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = ContactLaw::new(PairCoefficients::new(m, m, 0.5, 0.3).unwrap(), Sjkr2::new(2e4).unwrap());
        let mut sys = System::new(law, 1e-5).unwrap();
        sys.add_particle(ParticleInit { x: Vec3::ZERO, v: Vec3::new(0.1, 0.0, 0.0), omega: Vec3::ZERO, radius_m: R, density_kg_m3: 1500.0 }).unwrap();
        sys.drag_per_s = 98.1;
        for _ in 0..1000 {
            sys.step();
        }
        let expected = 0.1 * (-98.1f64 * 1e-2).exp();
        let got = sys.particles.v[0].x;
        assert!((got / expected - 1.0).abs() < 1e-3, "v = {got:e}, e^(-ct) gives {expected:e}");
    }

    /// Sorting the particles in space renumbers them and changes nothing
    /// else: histories and added forces follow their particles. Only the
    /// order of the force sums changes, so states agree to rounding.
    #[test]
    fn sorting_in_space_keeps_every_particle_and_contact() {
        let (mut plain, mut sorted) = (bed(800, None), bed(800, None));
        for sys in [&mut plain, &mut sorted] {
            sys.add_force(AddedForce { particle: 5, base_n: Vec3::new(1e-7, 0.0, 0.0), amplitude_n: Vec3::ZERO, angular_per_step: 0.0 }).unwrap();
        }
        for _ in 0..150 {
            plain.step();
            sorted.step();
        }
        let order = sorted.sort_spatially();
        assert_ne!(order, (0..800).collect::<Vec<_>>(), "the lattice order is not the cell order");
        for _ in 0..150 {
            plain.step();
            sorted.step();
        }
        let worst = order.iter().enumerate().map(|(k, &old)| (sorted.particles.x[k] - plain.particles.x[old]).norm() / R + (sorted.particles.v[k] - plain.particles.v[old]).norm() / 0.05).fold(0.0, f64::max);
        assert!(worst < 1e-9, "largest difference {worst:e}");
        assert_eq!(sorted.added_forces[0].particle, order.iter().position(|&o| o == 5).unwrap());
    }

    /// The blocked force pass sums each particle's forces in the order of
    /// one sequential loop: the listed pairs in pair order, then each
    /// wall's contacts, then gravity, the added forces (two on one
    /// particle) and the drag; then the second half of the step. Bit for
    /// bit, on a 2-thread pool (several blocks, cross pairs).
    #[test]
    fn the_blocked_force_pass_gives_the_bits_of_a_sequential_one() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        pool.install(|| {
            let mut sys = bed(3000, None);
            // The floor and the first side walls moved in to touch the outer layers.
            for (wall, axis) in sys.walls.iter_mut().zip([0, 0, 1, 1, 2]).step_by(2) {
                wall.shape = WallShape::Plane(Plane::new(axis, 1.15 * R));
            }
            for a in [0.7, -0.2] {
                let f = AddedForce { particle: 1500, base_n: Vec3::new(a, 0.1, 0.0) * 1e-6, amplitude_n: Vec3::new(0.0, 0.0, a) * 1e-6, angular_per_step: 0.1 };
                sys.add_force(f).unwrap();
            }
            sys.drag_per_s = 30.0;
            for _ in 0..50 {
                sys.step();
            }
            let cut = sys.neighbors.blocks();
            assert!(cut.blocks().len() >= 4 && cut.cross_count() > 100, "several blocks and cross pairs");
            assert_eq!(sys.team.threads(), 2, "the regions run on a team of the pool's 2 threads");
            let mut reference = sys.clone();
            sys.particles.f.fill(Vec3::new(1.0, 2.0, 3.0));
            sys.particles.torque.fill(Vec3::new(3.0, 2.0, 1.0));
            sys.forces(true, Some(sys.integrator), None);
            // The sequential loop, on the same list and histories.
            let p = &mut reference.particles;
            p.clear_forces();
            for (k, &(i, j)) in reference.neighbors.pairs().iter().enumerate() {
                let (i, j) = (i as usize, j as usize);
                let history = &mut reference.pair_history[k];
                // At contact_distance_factor 1 a pair that does not touch keeps its spring.
                let Some(g) = sphere_sphere::geometry(p.x[i], p.radius[i], p.x[j], p.radius[j]) else {
                    continue;
                };
                let c = reference.pair_law.evaluate(&g, &p.body(i), &Partner::Particle(p.body(j)), history, reference.integrator.dt, true);
                p.f[i] += c.force_i;
                p.torque[i] += c.torque_i;
                p.f[j] -= c.force_i;
                p.torque[j] += c.torque_j;
            }
            let n = p.len();
            for (w, wall) in reference.walls.iter_mut().enumerate() {
                wall.evaluate(p.state(), reference.integrator.dt, true, w, false, true);
                wall.add_to(0..n, &mut p.f, &mut p.torque);
            }
            let g = reference.gravity;
            for (f, &m) in p.f.iter_mut().zip(&p.mass) {
                *f += Vec3::new(m * g.x, m * g.y, m * g.z);
            }
            for a in &reference.added_forces {
                p.f[a.particle] += a.at(reference.step);
            }
            for k in 0..n {
                p.f[k] += p.v[k] * (-p.mass[k] * reference.drag_per_s);
            }
            reference.integrator.finish(p);
            let wall_contacts: Vec<usize> = sys.walls.iter().map(|w| w.contact_histories().len()).collect();
            assert!(wall_contacts.iter().step_by(2).all(|&c| c > 50), "particles touch the moved walls: {wall_contacts:?}");
            assert_eq!(sys.particles.f, p.f);
            assert_eq!(sys.particles.torque, p.torque);
            assert_eq!(sys.particles.v, p.v);
            assert_eq!(sys.particles.omega, p.omega);
            assert_eq!(sys.pair_history, reference.pair_history);
        });
    }

    /// Forces are summed per particle in pair order, so the thread count
    /// changes nothing, although it changes the cut into blocks.
    #[test]
    fn one_and_two_threads_give_the_same_bits() {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut sys = bed(3000, None);
                for _ in 0..100 {
                    sys.step();
                }
                // One thread gets one block; two get several, whose cross
                // pairs take the two-pass path.
                assert_eq!(sys.team.threads(), threads);
                let blocks = sys.neighbors.blocks();
                if threads == 1 {
                    assert_eq!(blocks.blocks().len(), 1);
                } else {
                    assert!(blocks.blocks().len() >= 3 && blocks.cross_count() > 0, "{} blocks", blocks.blocks().len());
                }
                state(&sys)
            })
        };
        assert_eq!(run(1), run(2));
    }
}

#[cfg(test)]
mod mesh_tests {
    use super::*;
    use crate::dem::contact::sphere_plane::Plane;
    use crate::dem::contact::sphere_triangle::Triangle;
    use crate::dem::material::{Elastic, PairCoefficients};
    use crate::dem::mesh::Mesh;
    use crate::dem::model::cohesion::NoCohesion;
    use crate::dem::particles::ParticleInit;
    use crate::dem::walls::{AxialMotion, Wall, WallShape};

    const R: f64 = 1e-4;

    /// One sphere pressed onto z = 0 by gravity and carried across it by
    /// the floor moving at `BELT` (a wall's contact velocity), held back by a
    /// force of half the Coulomb limit: the contact sticks, its tangential
    /// spring loaded. The floor is given as `floor`.
    fn ride(floor: WallShape, start: Vec3) -> Vec<(Vec3, Vec3, Vec3)> {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = ContactLaw::new(PairCoefficients::new(m, m, 0.5, 0.3).unwrap(), NoCohesion);
        let mut sys = System::new(law, 1e-7).unwrap();
        let p = ParticleInit { x: start, v: BELT, omega: Vec3::ZERO, radius_m: R, density_kg_m3: 1500.0 };
        sys.add_particle(p).unwrap();
        let mut floor = Wall::new(floor, law);
        floor.velocity = BELT;
        sys.walls.push(floor);
        sys.gravity = Vec3::new(0.0, 0.0, -G);
        let weight = sys.particles.mass[0] * G;
        let back = BELT * (-0.5 * 0.3 * weight / BELT.norm());
        sys.add_force(AddedForce { particle: 0, base_n: back, amplitude_n: Vec3::ZERO, angular_per_step: 0.0 }).unwrap();
        (0..20_000)
            .map(|_| {
                sys.step();
                (sys.particles.x[0], sys.particles.v[0], sys.particles.omega[0])
            })
            .collect()
    }

    /// Gravity ×10 [m/s²] and the floor's velocity [m/s], across the seam.
    const G: f64 = 98.1;
    const BELT: Vec3 = Vec3::new(-0.14, 0.14, 0.0);

    /// A flat square of two triangles is the plane: a sphere that rides
    /// across their seam, its tangential spring carried over to the new
    /// triangle, follows the plane's trajectory to rounding. Without the seam
    /// rules it would feel two contacts on the seam, or none; without the
    /// carried spring it would slip.
    #[test]
    fn a_sphere_crosses_a_seam_as_on_a_plane() {
        let v = |x, y| Vec3::new(x, y, 0.0);
        let l = 1e-3;
        let square = vec![Triangle::new(v(0.0, 0.0), v(l, 0.0), v(l, l)).unwrap(), Triangle::new(v(0.0, 0.0), v(l, l), v(0.0, l)).unwrap()];
        // Starts on triangle 0, 0.028 mm from the seam, at 0.2 m/s across it:
        // it crosses after ~1 400 of the 20 000 steps and ends inside the
        // square. It starts near its resting overlap under 10 g,
        // (3 m g / (4 E* √R))^(2/3) = 23 nm, so it stays in contact.
        let start = Vec3::new(0.5e-3, 0.46e-3, R - 2.3e-8);
        let on_mesh = ride(WallShape::Mesh(Mesh::new(square).unwrap()), start);
        let on_plane = ride(WallShape::Plane(Plane::new(2, 0.0)), start);
        let crossed = on_mesh.iter().position(|s| s.0.y > s.0.x).expect("the sphere crosses the seam");
        assert!((500..5_000).contains(&crossed), "crossed at step {crossed}");
        assert!(on_mesh[crossed - 5..crossed + 5].iter().all(|s| s.0.z < R), "in contact while crossing");
        let scale = |a: Vec3, b: Vec3| (a - b).norm() / b.norm().max(1e-30);
        let worst = on_mesh.iter().zip(&on_plane).map(|(a, b)| scale(a.0, b.0).max(scale(a.1, b.1))).fold(0.0, f64::max);
        // Plane and triangle compute the same overlap by different roundings:
        // relative differences of order 1e-14 over 20 000 steps.
        assert!(worst < 1e-9, "largest relative difference {worst:e}");
    }

    fn square_mesh(half: f64, z: f64) -> Mesh {
        let v = |x, y| Vec3::new(x, y, z);
        let h = half;
        Mesh::new(vec![Triangle::new(v(-h, -h), v(h, -h), v(h, h)).unwrap(), Triangle::new(v(-h, -h), v(h, h), v(-h, h)).unwrap()]).unwrap()
    }

    fn one_sphere_on(floor: Mesh, motion: AxialMotion, x: Vec3, gravity: f64) -> System<NoCohesion> {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = ContactLaw::new(PairCoefficients::new(m, m, 0.5, 0.4).unwrap(), NoCohesion);
        let mut sys = System::new(law, 1e-7).unwrap();
        sys.add_particle(ParticleInit { x, v: Vec3::ZERO, omega: Vec3::ZERO, radius_m: R, density_kg_m3: 1500.0 }).unwrap();
        let mut wall = Wall::new(WallShape::Mesh(floor), law);
        wall.set_motion(motion).unwrap();
        sys.walls.push(wall);
        sys.gravity = Vec3::new(0.0, 0.0, -gravity);
        sys
    }

    /// A disc spinning at ω under a sphere at rest at radius a slides under
    /// it: the friction on the sphere is μ m g along the disc's motion (+y at
    /// (a, 0)), so the disc feels F_z = −m g and the torque T_z = −a μ m g.
    #[test]
    fn a_spinning_mesh_drags_a_resting_sphere_and_feels_the_torque() {
        let (a, omega) = (3e-3, 20.0);
        let mut sys = one_sphere_on(square_mesh(5e-3, 0.0), AxialMotion::default(), Vec3::new(a, 0.0, R - 2.3e-8), G);
        let weight = sys.particles.mass[0] * G;
        // Settle on the disc at rest (the bounce of the start damps out), then spin it.
        for _ in 0..5000 {
            sys.step();
        }
        sys.walls[0].set_motion(AxialMotion { vz_m_s: 0.0, omega_rad_s: omega }).unwrap();
        for _ in 0..100 {
            sys.step();
        }
        let load = sys.walls[0].load();
        assert_eq!(load.contacts, 1);
        // Sliding at ω a = 0.06 m/s: Coulomb's limit μ F_n, F_n = m g once
        // settled (0.1 %).
        assert!((load.force_n.z / -weight - 1.0).abs() < 1e-3, "F_z {} vs −m g {}", load.force_n.z, -weight);
        let t_expected = -a * 0.4 * load.force_n.z.abs();
        assert!((load.torque_n_m.z / t_expected - 1.0).abs() < 1e-3, "T_z {} vs {}", load.torque_n_m.z, t_expected);
        assert!(sys.particles.v[0].y > 0.0 && sys.particles.v[0].x.abs() < 1e-3 * sys.particles.v[0].y, "dragged along +y: {:?}", sys.particles.v[0]);
    }

    /// A mesh moving at v_z and ω is where its motion puts it after n steps,
    /// and a mesh that comes from beyond the skin still hits a particle: its
    /// candidates are rebuilt once it has moved skin/2.
    #[test]
    fn a_moving_mesh_goes_where_its_motion_takes_it_and_finds_new_contacts() {
        let (vz, omega, dt, n) = (-1.5, 3.0, 1e-7, 4000);
        // A piston starting 5 skins (5 r) above a free sphere's top, moving
        // down 0.6 mm: it reaches the sphere after 3 333 steps.
        let z0 = R + 5.0 * R;
        let mut sys = one_sphere_on(square_mesh(1e-3, z0), AxialMotion { vz_m_s: vz, omega_rad_s: omega }, Vec3::ZERO, 0.0);
        sys.skin_m = Some(R);
        let corner0 = Vec3::new(-1e-3, -1e-3, z0);
        for _ in 0..n {
            sys.step();
        }
        let WallShape::Mesh(m) = &sys.walls[0].shape else { unreachable!() };
        let (t, angle) = (n as f64 * dt, omega * n as f64 * dt);
        let expected = Vec3::new(corner0.x * angle.cos() - corner0.y * angle.sin(), corner0.x * angle.sin() + corner0.y * angle.cos(), z0 + vz * t);
        assert!((m.triangles()[0].corners[0] - expected).norm() < 1e-15, "{:?} vs {expected:?}", m.triangles()[0].corners[0]);
        // Built at the start, its candidate list was empty (5 r > r + skin).
        assert!(sys.particles.v[0].z < 0.0, "the sphere was hit: {:?}", sys.particles.v[0]);
        assert!(sys.walls[0].set_motion(AxialMotion::default()).is_ok());
        let mut plane = Wall::new(WallShape::Plane(crate::dem::contact::sphere_plane::Plane::new(2, 0.0)), sys.pair_law);
        assert!(plane.set_motion(AxialMotion { vz_m_s: 1.0, omega_rad_s: 0.0 }).is_err());
    }
}
