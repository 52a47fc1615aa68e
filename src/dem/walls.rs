//! Walls: LIGGGHTS primitive planes and cylinders and triangle meshes, each
//! with its own contact law and per-contact history.
//!
//! Each wall keeps a candidate list of (particle, element) contacts: the
//! elements within r + skin of the particle when the list was built. The
//! system rebuilds it whenever it rebuilds the particle pairs (some
//! particle moved more than skin/2; the walls are static), and a candidate
//! listed before keeps its history. Contacts are evaluated in parallel (a
//! wall with fewer than [`PARALLEL_MIN_SLOTS`] candidates, or a pass that
//! records its contacts, serially): a
//! mesh one task per particle (it applies its edge and corner rules to the
//! particle's candidates together, [`Mesh::resolve`]), a primitive one per
//! candidate with its geometry inlined. They are summed per
//! particle in element order by the block that owns the particle
//! ([`Wall::add_to`]); the wall's load is summed afterwards, in candidate
//! order ([`Wall::settle_load`]).

use std::borrow::{Borrow, BorrowMut};
use std::ops::Range;

use rayon::prelude::*;

use super::Vec3;
use super::contact::sphere_cylinder::{self, Cylinder};
use super::contact::sphere_plane::{self, Plane};
use super::contact::{ContactHistory, ContactLaw, Partner};
use super::mesh::{Candidate, Mesh, RawContact};
use super::mesh_bins::TriangleBins;
use super::model::cohesion::Cohesion;
use super::neighbor::{carry_over, new_indices, sort_keyed};
use super::particles::{ParticleState, Particles};
use super::system::{ContactPartner, ContactSample};

/// Fewest candidates for which a wall evaluates its contacts in parallel.
/// Chosen, not tuned: it keeps the floor and cylinder of the smoke bed on
/// the calling thread, where perf had found 13 % of a 2-thread pre-shear in
/// the pool's scheduling; the value's own effect was not measured apart
/// from the other changes (validation/native-speed/README.md).
const PARALLEL_MIN_SLOTS: usize = 512;

/// The shape of a wall.
#[derive(Debug, Clone, PartialEq)]
pub enum WallShape {
    /// A primitive plane (`xplane`/`yplane`/`zplane`).
    Plane(Plane),
    /// A primitive cylinder (`xcylinder`/`ycylinder`/`zcylinder`).
    Cylinder(Cylinder),
    /// A triangle mesh (`mesh/surface`) with LIGGGHTS' rules for shared
    /// edges and corners.
    Mesh(Mesh),
}

impl WallShape {
    /// Whether element `e` (0 for a primitive) is within `r` of a sphere
    /// centred at `x`.
    fn near(&self, e: usize, x: Vec3, r: f64) -> bool {
        match self {
            WallShape::Plane(p) => sphere_plane::geometry(x, r, p).is_some(),
            WallShape::Cylinder(c) => sphere_cylinder::geometry(x, r, c).is_some(),
            WallShape::Mesh(m) => m.near(e, x, r),
        }
    }
}

/// What one candidate's evaluation leaves for the sum into its particle.
/// The force, torque and point are this step's only when `touching`: a
/// candidate that does not touch clears the flag alone.
#[derive(Debug, Clone, Copy, Default)]
struct WallOutcome {
    touching: bool,
    /// Force and torque on the particle [N], [N m].
    force: Vec3,
    torque: Vec3,
    /// The contact point on the wall [m].
    point: Vec3,
}

/// The motion of a mesh wall about the vessel's axis (z through the
/// origin), as the decks move their tools: `move/mesh linear/variable 0 0
/// v_z` and `rotate/variable origin 0 0 0 axis 0 0 1 omega ω`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AxialMotion {
    /// Speed along z [m/s].
    pub vz_m_s: f64,
    /// Spin about z [rad/s], counter-clockwise seen from above.
    pub omega_rad_s: f64,
}

impl AxialMotion {
    /// The velocity of the wall's material point at `p` [m/s]: v_z ẑ + ω ẑ × p.
    pub fn velocity_at(&self, p: Vec3) -> Vec3 {
        Vec3::new(-self.omega_rad_s * p.y, self.omega_rad_s * p.x, self.vz_m_s)
    }
}

/// What the particles exert on a wall in the last force pass.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WallLoad {
    /// Force [N] (−Σ of the contact forces on the particles).
    pub force_n: Vec3,
    /// Torque about the origin [N m], Σ c × F over the contact points c.
    pub torque_n_m: Vec3,
    /// Contacts that counted.
    pub contacts: usize,
}

/// One (particle, element) candidate: its state across steps and this
/// step's outcome.
#[derive(Debug, Clone, Copy, Default)]
struct Slot<H> {
    particle: u32,
    /// `triangle` is the element (0 for a primitive).
    rules: Candidate,
    history: ContactHistory<H>,
    out: WallOutcome,
}

impl<H> Borrow<Candidate> for Slot<H> {
    fn borrow(&self) -> &Candidate {
        &self.rules
    }
}

impl<H> BorrowMut<Candidate> for Slot<H> {
    fn borrow_mut(&mut self) -> &mut Candidate {
        &mut self.rules
    }
}

/// A wall with its law and the history of its contacts.
#[derive(Debug, Clone)]
pub struct Wall<C: Cohesion> {
    pub shape: WallShape,
    pub law: ContactLaw<C>,
    /// Wall velocity [m/s] (a translating wall; primitives in LIGGGHTS are static).
    pub velocity: Vec3,
    motion: AxialMotion,
    /// The motion of the last step's move, which sets the velocity of the
    /// mesh's points: LIGGGHTS sets a mesh's node velocities when `fix
    /// move/mesh` moves it, so before the first step (the set-up pass of
    /// the first `run`) a mesh about to turn is still at rest.
    moved_by: AxialMotion,
    /// A bound on how far any node has moved since the candidates were built [m].
    moved_m: f64,
    load: WallLoad,
    /// (particle, element), sorted by particle.
    candidates: Vec<(u32, u32)>,
    old_candidates: Vec<(u32, u32)>,
    /// The particle count the candidates were built for (`None`: to build).
    built_for: Option<usize>,
    slots: Vec<Slot<C::History>>,
    /// The slots' contacts of the last force pass, one per slot (`None`:
    /// not touching), when it recorded them; empty otherwise.
    samples: Vec<Option<ContactSample>>,
    /// A mesh's triangles binned for the candidate search.
    bins: TriangleBins,
}

impl<C: Cohesion> Wall<C> {
    /// A static wall.
    pub fn new(shape: WallShape, law: ContactLaw<C>) -> Wall<C> {
        Wall {
            shape,
            law,
            velocity: Vec3::ZERO,
            motion: AxialMotion::default(),
            moved_by: AxialMotion::default(),
            moved_m: 0.0,
            load: WallLoad::default(),
            candidates: Vec::new(),
            old_candidates: Vec::new(),
            built_for: None,
            slots: Vec::new(),
            samples: Vec::new(),
            bins: TriangleBins::default(),
        }
    }

    /// Move this mesh wall about the vessel axis (effective from the next
    /// step); primitives cannot move, as in LIGGGHTS.
    pub fn set_motion(&mut self, motion: AxialMotion) -> Result<(), super::DemError> {
        if !self.is_mesh() && motion != AxialMotion::default() {
            return Err(super::DemError::InvalidParameter {
                what: "wall motion (primitive wall)",
                value: motion.vz_m_s.abs().max(motion.omega_rad_s.abs()),
                accepted: "no motion: only mesh walls move",
            });
        }
        self.motion = motion;
        Ok(())
    }

    /// A triangle mesh (else a primitive plane or cylinder).
    pub fn is_mesh(&self) -> bool {
        matches!(self.shape, WallShape::Mesh(_))
    }

    pub fn motion(&self) -> AxialMotion {
        self.motion
    }

    /// What the particles exerted on this wall in the last force pass.
    pub fn load(&self) -> WallLoad {
        self.load
    }

    /// Move a mesh by its motion over one step of `dt` [s] (after the
    /// particles' drift, as `fix move/mesh` follows `fix nve/sphere`).
    pub(crate) fn advance(&mut self, dt: f64) {
        let m = self.motion;
        self.moved_by = m;
        if let WallShape::Mesh(mesh) = &mut self.shape
            && m != AxialMotion::default()
        {
            mesh.move_axially(m.vz_m_s * dt, m.omega_rad_s * dt);
            self.moved_m += (m.vz_m_s.abs() + m.omega_rad_s.abs() * mesh.axis_reach()) * dt;
        }
    }

    /// Whether the candidate list must be rebuilt for `n` particles and
    /// skin `skin` [m]: never built, particles added, or the mesh moved more
    /// than skin/2 since (a particle within skin/2 of its place then cannot
    /// have come within reach unseen).
    pub(crate) fn needs_rebuild(&self, n: usize, skin: f64) -> bool {
        self.built_for != Some(n) || self.moved_m > 0.5 * skin
    }

    /// Renumber the particles (new index k = old index `order[k]`): the
    /// candidates and their histories follow, and the wall rebuilds its
    /// list at the next force pass.
    pub(crate) fn renumber(&mut self, order: &[usize]) {
        let new_of = new_indices(order);
        for (key, slot) in self.candidates.iter_mut().zip(self.slots.iter_mut()) {
            key.0 = new_of[key.0 as usize];
            slot.particle = key.0;
        }
        sort_keyed(&mut self.candidates, &mut self.slots);
        self.built_for = None;
    }

    /// Forget the candidates of particles at index `n` or above (after
    /// [`Wall::renumber`] put the particles to remove last).
    pub(crate) fn truncate(&mut self, n: usize) {
        let keep = self.candidates.partition_point(|&(k, _)| (k as usize) < n);
        self.candidates.truncate(keep);
        self.slots.truncate(keep);
        self.built_for = None;
    }

    /// The contacts that counted in the last force pass, with their
    /// histories: (particle, element, history), sorted.
    pub fn contact_histories(&self) -> Vec<(u32, u32, ContactHistory<C::History>)> {
        self.candidates.iter().zip(&self.slots).filter(|(_, s)| s.out.touching).map(|(&(k, e), s)| (k, e, s.history)).collect()
    }

    /// Take `contacts` over as the contacts that counted in the step
    /// before, with their histories (a restart: LIGGGHTS' restart keeps a
    /// wall's history for a wall issued again with the same fix id). They
    /// are kept when the candidates are built, for as long as they touch.
    pub fn restore_contact_histories(&mut self, mut contacts: Vec<(u32, u32, ContactHistory<C::History>)>) {
        contacts.sort_by_key(|&(k, e, _)| (k, e));
        contacts.dedup_by_key(|&mut (k, e, _)| (k, e));
        self.candidates = contacts.iter().map(|&(k, e, _)| (k, e)).collect();
        self.slots = contacts
            .iter()
            .map(|&(particle, triangle, history)| Slot { particle, rules: Candidate { triangle, partner: true, ..Candidate::default() }, history, out: WallOutcome::default() })
            .collect();
        self.built_for = None;
    }

    /// The deepest overlap of a particle with this wall in the last force
    /// pass [m] (`None`: no contact).
    pub fn max_overlap_m(&self) -> Option<f64> {
        self.slots.iter().filter(|s| s.out.touching).filter_map(|s| s.rules.raw.map(|r| r.geometry.deltan)).reduce(f64::max)
    }

    /// List the elements within r + `skin` [m] of each particle; a
    /// candidate listed before keeps its history.
    pub(crate) fn rebuild(&mut self, p: &Particles, skin: f64) {
        self.moved_m = 0.0;
        std::mem::swap(&mut self.candidates, &mut self.old_candidates);
        self.candidates.clear();
        self.built_for = Some(p.len());
        if let WallShape::Mesh(m) = &self.shape {
            // Only the triangles binned near the particle can be within its reach.
            let r_max = p.radius.iter().fold(0.0f64, |a, &r| a.max(r));
            self.bins.build(m.triangles(), r_max + skin);
            for k in 0..p.len() {
                for &e in self.bins.near(p.x[k]) {
                    if m.near(e as usize, p.x[k], p.radius[k] + skin) {
                        self.candidates.push((k as u32, e));
                    }
                }
            }
        } else {
            for k in 0..p.len() {
                if self.shape.near(0, p.x[k], p.radius[k] + skin) {
                    self.candidates.push((k as u32, 0));
                }
            }
        }
        carry_over(&self.old_candidates, &self.candidates, &mut self.slots);
        for (slot, &(k, e)) in self.slots.iter_mut().zip(&self.candidates) {
            slot.particle = k;
            slot.rules.triangle = e;
        }
    }

    /// Evaluate this wall's contacts with the particles of `state` (wall
    /// `w` in the recorded samples; samples are kept, one per candidate,
    /// only when `record`). `update` advances the histories (false in the
    /// set-up pass). The outcomes wait in the candidates, the samples
    /// beside them, for [`Wall::add_to`] and [`Wall::settle_load`].
    /// `fork`: a wall with many candidates may share them out on the rayon
    /// pool (false on a team's thread, which is no pool's); a recording
    /// pass (the cross-checks' small scenes) runs on this thread.
    pub(crate) fn evaluate(&mut self, state: ParticleState<'_>, dt: f64, update: bool, w: usize, record: bool, fork: bool) {
        let Wall { shape, law, velocity, moved_by, slots, samples, .. } = self;
        let (velocity, motion) = (*velocity, *moved_by);
        samples.clear();
        if record {
            samples.resize(slots.len(), None);
        }
        // The law on a candidate of particle k at x whose rules are settled.
        let settle = |k: usize, x: Vec3, s: &mut Slot<C::History>, sample: Option<&mut Option<ContactSample>>| {
            s.rules.partner = s.rules.counts;
            let raw = s.rules.raw.filter(|_| s.rules.counts);
            let Some(RawContact { geometry: g, .. }) = raw else {
                s.history = ContactHistory::default();
                s.out.touching = false;
                return;
            };
            let point = x - g.delta;
            let partner = Partner::Wall { velocity: velocity + motion.velocity_at(point) };
            let c = law.evaluate(&g, &state.body(k), &partner, &mut s.history, dt, update);
            if let Some(sample) = sample {
                *sample = Some(ContactSample::new(k, ContactPartner::Wall(w, s.rules.triangle as usize), &g, &c));
            }
            s.out = WallOutcome { touching: true, force: c.force_i, torque: c.torque_i, point };
        };
        let parallel = fork && slots.len() >= PARALLEL_MIN_SLOTS;
        match shape {
            WallShape::Mesh(m) => {
                // One particle's candidates together: the edge and corner rules.
                let contacts_of = |slots: &mut [Slot<C::History>], samples: Option<&mut [Option<ContactSample>]>| {
                    let k = slots[0].particle as usize;
                    let (x, r) = (state.x[k], state.radius[k]);
                    for s in slots.iter_mut() {
                        s.rules.raw = m.contact(s.rules.triangle as usize, x, r);
                        s.rules.counts = s.rules.raw.is_some();
                    }
                    m.resolve(slots);
                    for i in 0..slots.len() {
                        if let Some(from) = slots[i].rules.history_from {
                            slots[i].history = slots[from as usize].history;
                        }
                    }
                    match samples {
                        Some(samples) => slots.iter_mut().zip(samples).for_each(|(s, sample)| settle(k, x, s, Some(sample))),
                        None => slots.iter_mut().for_each(|s| settle(k, x, s, None)),
                    }
                };
                let same_particle = |a: &Slot<C::History>, b: &Slot<C::History>| a.particle == b.particle;
                if record {
                    let mut first = 0;
                    for chunk in slots.chunk_by_mut(same_particle) {
                        let n = chunk.len();
                        contacts_of(chunk, Some(&mut samples[first..first + n]));
                        first += n;
                    }
                } else if parallel {
                    slots.par_chunk_by_mut(same_particle).for_each(|c| contacts_of(c, None));
                } else {
                    // Few candidates (a small bed's tool): on this thread,
                    // sparing the fork and join of a parallel loop.
                    slots.chunk_by_mut(same_particle).for_each(|c| contacts_of(c, None));
                }
            }
            WallShape::Plane(p) => evaluate_faces(slots, samples, state, parallel, &|x, r| sphere_plane::geometry(x, r, p), &settle),
            WallShape::Cylinder(c) => evaluate_faces(slots, samples, state, parallel, &|x, r| sphere_cylinder::geometry(x, r, c), &settle),
        }
    }

    /// Add the forces and torques of the evaluated contacts of the
    /// particles `particles` to `f` and `torque`, whose element 0 is
    /// particle `particles.start`: each particle's in candidate order. The
    /// candidates are sorted by particle (every renumbering or truncation
    /// rebuilds them before the next evaluation).
    pub(crate) fn add_to(&self, particles: Range<usize>, f: &mut [Vec3], torque: &mut [Vec3]) {
        let first = self.slots.partition_point(|s| (s.particle as usize) < particles.start);
        let last = first + self.slots[first..].partition_point(|s| (s.particle as usize) < particles.end);
        for s in self.slots[first..last].iter().filter(|s| s.out.touching) {
            let k = s.particle as usize - particles.start;
            f[k] += s.out.force;
            torque[k] += s.out.torque;
        }
    }

    /// The wall's load from the evaluated contacts, summed in candidate
    /// order: F = −Σ Fᵢ [N] and T = Σ cᵢ × (−Fᵢ) [N m] about the origin
    /// over the contact points cᵢ; their samples are appended to
    /// `contacts` when given.
    pub(crate) fn settle_load(&mut self, contacts: Option<&mut Vec<ContactSample>>) {
        let mut load = WallLoad::default();
        for s in self.slots.iter().filter(|s| s.out.touching) {
            load = WallLoad { force_n: load.force_n - s.out.force, torque_n_m: load.torque_n_m + s.out.point.cross(-s.out.force), contacts: load.contacts + 1 };
        }
        self.load = load;
        debug_assert!(self.samples.is_empty() || self.samples.len() == self.slots.len(), "one sample per candidate");
        if let Some(contacts) = contacts {
            contacts.extend(self.samples.iter().filter_map(|s| *s));
        }
    }
}

/// [`Wall::evaluate`] of a primitive wall: each candidate a face contact of
/// its particle (centre x, radius r) by `geometry`, then `settle`d; its
/// sample into `samples` when they are recorded (`samples` as long as
/// `slots`), else in parallel when `parallel`. The geometry is the
/// primitive's own function, inlined here, instead of a call through
/// [`WallShape::contact`] for every candidate.
fn evaluate_faces<H, G, S>(slots: &mut [Slot<H>], samples: &mut [Option<ContactSample>], state: ParticleState<'_>, parallel: bool, geometry: &G, settle: &S)
where
    H: Send,
    G: Fn(Vec3, f64) -> Option<super::contact::ContactGeometry> + Sync,
    S: Fn(usize, Vec3, &mut Slot<H>, Option<&mut Option<ContactSample>>) + Sync,
{
    let face = |s: &mut Slot<H>, sample: Option<&mut Option<ContactSample>>| {
        let k = s.particle as usize;
        let x = state.x[k];
        s.rules.raw = geometry(x, state.radius[k]).map(|geometry| RawContact { geometry, face: true });
        s.rules.counts = s.rules.raw.is_some();
        settle(k, x, s, sample);
    };
    if !samples.is_empty() {
        slots.iter_mut().zip(samples).for_each(|(s, sample)| face(s, Some(sample)));
    } else if parallel {
        slots.par_iter_mut().for_each(|s| face(s, None));
    } else {
        slots.iter_mut().for_each(|s| face(s, None));
    }
}
