//! A DEM system: particles, walls, the contact laws and one time step in
//! LIGGGHTS' order (`run`: set-up force pass, then per step
//! `nve/sphere` initial → pair forces → wall forces → gravity → added
//! forces → `nve/sphere` final).

use std::collections::BTreeMap;

use super::contact::{ContactForces, ContactGeometry, ContactHistory, ContactLaw, Partner, sphere_sphere};
use super::integrate::NveSphere;
use super::model::cohesion::Cohesion;
use super::particles::{ParticleInit, Particles};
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
    pub integrator: NveSphere,
    /// Steps done.
    pub step: u64,
    /// Record every contact of each force evaluation in `contacts`.
    pub record_contacts: bool,
    pub contacts: Vec<ContactSample>,
    pair_history: BTreeMap<(usize, usize), ContactHistory<C::History>>,
    set_up: bool,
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
            integrator: NveSphere { dt },
            step: 0,
            record_contacts: false,
            contacts: Vec::new(),
            pair_history: BTreeMap::new(),
            set_up: false,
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
        self.compute_forces(false);
        self.set_up = true;
    }

    /// One time step.
    pub fn step(&mut self) {
        if !self.set_up {
            self.setup();
        }
        self.integrator.initial(&mut self.particles);
        self.step += 1;
        self.compute_forces(true);
        self.integrator.finish(&mut self.particles);
    }

    /// Forces and torques of the current positions and velocities.
    fn compute_forces(&mut self, update: bool) {
        let dt = self.integrator.dt;
        self.particles.clear_forces();
        self.contacts.clear();
        let record = self.record_contacts;
        // Particle pairs. A contact keeps its history only while it stays
        // closed: the map is rebuilt every evaluation from the contacts found.
        let mut old = std::mem::take(&mut self.pair_history);
        for (i, j) in self.candidate_pairs() {
            let p = &self.particles;
            let Some(g) = sphere_sphere::geometry(p.x[i], p.radius[i], p.x[j], p.radius[j]) else {
                continue;
            };
            let (bi, bj) = (p.body(i), p.body(j));
            let mut history = old.remove(&(i, j)).unwrap_or_default();
            let c = self.pair_law.evaluate(&g, &bi, &Partner::Particle(bj), &mut history, dt, update);
            self.pair_history.insert((i, j), history);
            let p = &mut self.particles;
            p.f[i] += c.force_i;
            p.f[j] -= c.force_i;
            p.torque[i] += c.torque_i;
            p.torque[j] += c.torque_j;
            if record {
                self.contacts.push(ContactSample::new(i, ContactPartner::Particle(j), &g, &c));
            }
        }
        // Walls, each with its own law and history.
        let n = self.particles.len();
        for (w, wall) in self.walls.iter_mut().enumerate() {
            let mut old = std::mem::take(&mut wall.history);
            let mut new = BTreeMap::new();
            let (law, velocity) = (wall.law, wall.velocity);
            for i in 0..n {
                let (x, r, bi) = (self.particles.x[i], self.particles.radius[i], self.particles.body(i));
                wall.for_each_contact(x, r, |e, g| {
                    let mut history = old.remove(&(i, e)).unwrap_or_default();
                    let c = law.evaluate(&g, &bi, &Partner::Wall { velocity }, &mut history, dt, update);
                    new.insert((i, e), history);
                    self.particles.f[i] += c.force_i;
                    self.particles.torque[i] += c.torque_i;
                    if record {
                        self.contacts.push(ContactSample::new(i, ContactPartner::Wall(w, e), &g, &c));
                    }
                });
            }
            wall.history = new;
        }
        // Gravity, then added forces (the order of the fixes in the decks).
        let p = &mut self.particles;
        for i in 0..n {
            let m = p.mass[i];
            p.f[i].x += m * self.gravity.x;
            p.f[i].y += m * self.gravity.y;
            p.f[i].z += m * self.gravity.z;
        }
        for a in &self.added_forces {
            p.f[a.particle] += a.at(self.step);
        }
    }

    /// Pairs (i, j), i < j, that may touch: all pairs here. The bulk engine
    /// replaces this by a cell list; everything else stays as it is.
    fn candidate_pairs(&self) -> Vec<(usize, usize)> {
        let n = self.particles.len();
        (0..n).flat_map(|i| ((i + 1)..n).map(move |j| (i, j))).collect()
    }
}

impl ContactSample {
    fn new(i: usize, partner: ContactPartner, g: &ContactGeometry, c: &ContactForces) -> ContactSample {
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
