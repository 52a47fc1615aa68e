//! Particle state as a struct of arrays (one `Vec` per quantity), the layout
//! the bulk engine's cell lists and force loops stream through.

use rayon::prelude::*;

use super::contact::BodyState;
use super::material::sphere_mass;
use super::{DemError, Vec3, positive};

/// Fewest particles for which a per-particle loop outside a step's block
/// regions ([`Particles::for_each_motion`]: the integrator when the pair
/// blocks do not cover the particles, as after particles are added; the
/// neighbour list's staleness test at set-up) runs on the thread pool.
/// Chosen, not tuned (validation/native-speed/README.md). Each particle is
/// independent, so either way gives the same bits.
pub const PARALLEL_MIN_PARTICLES: usize = 4096;

/// What the integrator reads and moves of one particle.
pub struct Motion<'a> {
    pub x: &'a mut Vec3,
    pub v: &'a mut Vec3,
    pub omega: &'a mut Vec3,
    pub f: Vec3,
    pub torque: Vec3,
    pub radius: f64,
    pub mass: f64,
}

/// All particles of a system. Index `k` in every array is particle `k`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Position [m].
    pub x: Vec<Vec3>,
    /// Velocity [m/s].
    pub v: Vec<Vec3>,
    /// Angular velocity [rad/s].
    pub omega: Vec<Vec3>,
    /// Force of the current step [N].
    pub f: Vec<Vec3>,
    /// Torque of the current step [N m].
    pub torque: Vec<Vec3>,
    /// Radius [m].
    pub radius: Vec<f64>,
    /// Density [kg/m³].
    pub density: Vec<f64>,
    /// Mass [kg], 4/3 π r³ ρ.
    pub mass: Vec<f64>,
}

/// The initial state of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleInit {
    pub x: Vec3,
    pub v: Vec3,
    pub omega: Vec3,
    pub radius_m: f64,
    pub density_kg_m3: f64,
}

/// The particles' positions, velocities and properties, read-only (the
/// part of [`Particles`] a force loop reads).
#[derive(Debug, Clone, Copy)]
pub struct ParticleState<'a> {
    pub x: &'a [Vec3],
    pub v: &'a [Vec3],
    pub omega: &'a [Vec3],
    pub radius: &'a [f64],
    pub density: &'a [f64],
    pub mass: &'a [f64],
}

impl ParticleState<'_> {
    /// The state of particle `k` a contact needs.
    #[inline(always)]
    pub fn body(&self, k: usize) -> BodyState {
        BodyState { v: self.v[k], omega: self.omega[k], radius: self.radius[k], mass: self.mass[k], density: self.density[k] }
    }
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Add a particle; returns its index.
    pub fn push(&mut self, p: ParticleInit) -> Result<usize, DemError> {
        positive("particle radius [m]", p.radius_m)?;
        positive("particle density [kg/m³]", p.density_kg_m3)?;
        for (what, v) in [
            ("position [m]", p.x),
            ("velocity [m/s]", p.v),
            ("angular velocity [rad/s]", p.omega),
        ] {
            if ![v.x, v.y, v.z].iter().all(|c| c.is_finite()) {
                return Err(DemError::InvalidParameter {
                    what,
                    value: f64::NAN,
                    accepted: "finite components",
                });
            }
        }
        self.x.push(p.x);
        self.v.push(p.v);
        self.omega.push(p.omega);
        self.f.push(Vec3::ZERO);
        self.torque.push(Vec3::ZERO);
        self.radius.push(p.radius_m);
        self.density.push(p.density_kg_m3);
        self.mass.push(sphere_mass(p.radius_m, p.density_kg_m3));
        Ok(self.len() - 1)
    }

    /// The state of particle `k` a contact needs.
    #[inline]
    pub fn body(&self, k: usize) -> BodyState {
        self.state().body(k)
    }

    /// Everything but the forces, read-only.
    pub fn state(&self) -> ParticleState<'_> {
        ParticleState { x: &self.x, v: &self.v, omega: &self.omega, radius: &self.radius, density: &self.density, mass: &self.mass }
    }

    /// Reorder the particles: particle `order[k]` becomes particle `k`
    /// (`order` is a permutation of 0..len).
    pub fn permute(&mut self, order: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            let old = std::mem::take(v);
            v.extend(order.iter().map(|&k| old[k]));
        }
        apply(&mut self.x, order);
        apply(&mut self.v, order);
        apply(&mut self.omega, order);
        apply(&mut self.f, order);
        apply(&mut self.torque, order);
        apply(&mut self.radius, order);
        apply(&mut self.density, order);
        apply(&mut self.mass, order);
    }

    /// Keep the first `n` particles only.
    pub fn truncate(&mut self, n: usize) {
        self.x.truncate(n);
        self.v.truncate(n);
        self.omega.truncate(n);
        self.f.truncate(n);
        self.torque.truncate(n);
        self.radius.truncate(n);
        self.density.truncate(n);
        self.mass.truncate(n);
    }

    /// The highest centre z [m] (`f64::MIN` for no particles).
    pub fn highest_centre_m(&self) -> f64 {
        self.x.iter().map(|x| x.z).fold(f64::MIN, f64::max)
    }

    /// The largest speed |v| [m/s] (0 for no particles).
    pub fn max_speed(&self) -> f64 {
        self.v.iter().map(|v| v.norm2()).fold(0.0, f64::max).sqrt()
    }

    /// Run `work` on every particle's [`Motion`], on the thread pool from
    /// [`PARALLEL_MIN_PARTICLES`] particles on.
    pub fn for_each_motion<W: Fn(Motion<'_>) + Sync + Send>(&mut self, work: W) {
        let Particles { x, v, omega, f, torque, radius, mass, .. } = self;
        macro_rules! each {
            ($iter:ident, $iter_mut:ident) => {
                x.$iter_mut().zip(v.$iter_mut()).zip(omega.$iter_mut()).zip(f.$iter()).zip(torque.$iter()).zip(radius.$iter()).zip(mass.$iter()).for_each(
                    |((((((x, v), omega), f), torque), radius), mass)| work(Motion { x, v, omega, f: *f, torque: *torque, radius: *radius, mass: *mass }),
                )
            };
        }
        if x.len() >= PARALLEL_MIN_PARTICLES {
            each!(par_iter, par_iter_mut)
        } else {
            each!(iter, iter_mut)
        }
    }

    /// Set every force and torque to zero.
    pub fn clear_forces(&mut self) {
        self.f.iter_mut().for_each(|f| *f = Vec3::ZERO);
        self.torque.iter_mut().for_each(|t| *t = Vec3::ZERO);
    }

    /// Kinetic energy Σ ½ m v² + ½ I ω² with I = 0.4 m r² [J].
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|k| {
                0.5 * self.mass[k] * self.v[k].norm2()
                    + 0.5 * 0.4 * self.mass[k] * self.radius[k].powi(2) * self.omega[k].norm2()
            })
            .sum()
    }
}
