//! Walls: LIGGGHTS primitive planes and cylinders and triangle meshes, each
//! with its own contact law and per-contact history.
//!
//! Each wall keeps a candidate list of (particle, element) contacts: the
//! elements within r + skin of the particle when the list was built. The
//! system rebuilds it whenever it rebuilds the particle pairs (some
//! particle moved more than skin/2; the walls are static), and a candidate
//! listed before keeps its history. Contacts are evaluated in parallel, one
//! slot per candidate, and summed per particle in element order.

use rayon::prelude::*;

use super::Vec3;
use super::contact::sphere_cylinder::{self, Cylinder};
use super::contact::sphere_plane::{self, Plane};
use super::contact::sphere_triangle::{self, Triangle};
use super::contact::{ContactGeometry, ContactHistory, ContactLaw, Partner};
use super::model::cohesion::Cohesion;
use super::neighbor::carry_over;
use super::particles::Particles;
use super::system::{ContactPartner, ContactSample};

/// Candidates per parallel task.
const CANDIDATES_PER_TASK: usize = 512;

/// The shape of a wall.
#[derive(Debug, Clone, PartialEq)]
pub enum WallShape {
    /// A primitive plane (`xplane`/`yplane`/`zplane`).
    Plane(Plane),
    /// A primitive cylinder (`xcylinder`/`ycylinder`/`zcylinder`).
    Cylinder(Cylinder),
    /// A triangle mesh (`mesh/surface`). Each triangle is its own contact;
    /// the sharing of edges between neighbouring triangles that LIGGGHTS
    /// resolves is not handled yet (a single triangle or separate triangles
    /// are exact).
    Mesh(Vec<Triangle>),
}

impl WallShape {
    /// Number of contact elements: 1 for a primitive, the triangles of a mesh.
    fn elements(&self) -> usize {
        match self {
            WallShape::Mesh(t) => t.len(),
            _ => 1,
        }
    }

    /// The contact of a sphere (centre `x`, radius `r`) with element `e`.
    fn contact(&self, e: usize, x: Vec3, r: f64) -> Option<ContactGeometry> {
        match self {
            WallShape::Plane(p) => sphere_plane::geometry(x, r, p),
            WallShape::Cylinder(c) => sphere_cylinder::geometry(x, r, c),
            WallShape::Mesh(tris) => sphere_triangle::geometry(x, r, &tris[e]).map(|(g, _)| g),
        }
    }
}

/// What one candidate's evaluation leaves for the sum per particle.
#[derive(Debug, Clone, Copy, Default)]
struct WallOutcome {
    touching: bool,
    force: Vec3,
    torque: Vec3,
    sample: Option<ContactSample>,
}

/// A wall with its law and the history of its contacts.
#[derive(Debug, Clone)]
pub struct Wall<C: Cohesion> {
    pub shape: WallShape,
    pub law: ContactLaw<C>,
    /// Wall velocity [m/s] (a translating wall; primitives in LIGGGHTS are static).
    pub velocity: Vec3,
    /// (particle, element), sorted; `start[k]..start[k + 1]` are particle k's.
    candidates: Vec<(u32, u32)>,
    old_candidates: Vec<(u32, u32)>,
    start: Vec<u32>,
    history: Vec<ContactHistory<C::History>>,
    out: Vec<WallOutcome>,
}

impl<C: Cohesion> Wall<C> {
    /// A static wall.
    pub fn new(shape: WallShape, law: ContactLaw<C>) -> Wall<C> {
        Wall {
            shape,
            law,
            velocity: Vec3::ZERO,
            candidates: Vec::new(),
            old_candidates: Vec::new(),
            start: Vec::new(),
            history: Vec::new(),
            out: Vec::new(),
        }
    }

    /// Whether the candidate list covers `n` particles (a wall added after
    /// the last rebuild, or particles added, need a rebuild).
    pub(crate) fn is_built_for(&self, n: usize) -> bool {
        self.start.len() == n + 1
    }

    /// List the elements within r + `skin` [m] of each particle; a
    /// candidate listed before keeps its history.
    pub(crate) fn rebuild(&mut self, p: &Particles, skin: f64) {
        std::mem::swap(&mut self.candidates, &mut self.old_candidates);
        self.candidates.clear();
        self.start.clear();
        self.start.push(0);
        for k in 0..p.len() {
            for e in 0..self.shape.elements() {
                if self.shape.contact(e, p.x[k], p.radius[k] + skin).is_some() {
                    self.candidates.push((k as u32, e as u32));
                }
            }
            self.start.push(self.candidates.len() as u32);
        }
        carry_over(&self.old_candidates, &self.candidates, &mut self.history);
    }

    /// Add this wall's contact forces and torques to `p` (wall `w` in the
    /// recorded contacts; recorded only when `contacts` is given). `update`
    /// advances the histories (false in the set-up pass).
    pub(crate) fn add_forces(&mut self, p: &mut Particles, dt: f64, update: bool, w: usize, contacts: Option<&mut Vec<ContactSample>>) {
        let record = contacts.is_some();
        self.out.resize(self.candidates.len(), WallOutcome::default());
        let (shape, law, velocity, state) = (&self.shape, &self.law, self.velocity, &*p);
        self.candidates
            .par_iter()
            .zip(self.history.par_iter_mut())
            .zip(self.out.par_iter_mut())
            .with_min_len(CANDIDATES_PER_TASK)
            .for_each(|((&(k, e), history), out)| {
                let (k, e) = (k as usize, e as usize);
                let Some(g) = shape.contact(e, state.x[k], state.radius[k]) else {
                    *history = ContactHistory::default();
                    *out = WallOutcome::default();
                    return;
                };
                let c = law.evaluate(&g, &state.body(k), &Partner::Wall { velocity }, history, dt, update);
                let sample = record.then(|| ContactSample::new(k, ContactPartner::Wall(w, e), &g, &c));
                *out = WallOutcome { touching: true, force: c.force_i, torque: c.torque_i, sample };
            });
        let (start, out) = (&self.start, &self.out);
        p.f.par_iter_mut().zip(p.torque.par_iter_mut()).enumerate().for_each(|(k, (f, t))| {
            for o in &out[start[k] as usize..start[k + 1] as usize] {
                if o.touching {
                    *f += o.force;
                    *t += o.torque;
                }
            }
        });
        if let Some(contacts) = contacts {
            contacts.extend(self.out.iter().filter_map(|o| o.sample));
        }
    }
}
