//! Time integration as LIGGGHTS `fix nve/sphere` (velocity Verlet for
//! translation and rotation of spheres).

use super::Vec3;
use super::particles::{Motion, Particles};

/// Moment of inertia factor of a solid sphere, I = 0.4 m r².
const INERTIA: f64 = 0.4;

/// Velocity Verlet for spheres, in `fix nve/sphere`'s order:
/// - initial step: v ← v + (dt/2) F/m; x ← x + dt v; ω ← ω + (dt/2) T/I;
/// - (forces of the new positions are computed);
/// - final step: v ← v + (dt/2) F/m; ω ← ω + (dt/2) T/I,
///
/// with I = 0.4 m r² [kg m²], dt [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NveSphere {
    pub dt: f64,
}

impl NveSphere {
    /// First half of a step: half kick, drift, half spin.
    pub fn initial(&self, p: &mut Particles) {
        p.for_each_motion(|m| self.initial_one(m));
    }

    /// Second half of a step: half kick and half spin with the new forces.
    pub fn finish(&self, p: &mut Particles) {
        p.for_each_motion(|m| self.finish_one(m.v, m.omega, m.f, m.torque, m.radius, m.mass));
    }

    /// [`NveSphere::initial`] for one particle: the half kick and half spin
    /// of [`NveSphere::finish_one`], and the drift x ← x + dt v [m] with the
    /// kicked v (the spin does not touch x or v, so the order of the two is
    /// that of `fix nve/sphere`'s in effect).
    #[inline]
    pub fn initial_one(&self, m: Motion<'_>) {
        self.finish_one(m.v, m.omega, m.f, m.torque, m.radius, m.mass);
        m.x.x += self.dt * m.v.x;
        m.x.y += self.dt * m.v.y;
        m.x.z += self.dt * m.v.z;
    }

    /// [`NveSphere::finish`] for one particle: velocity `v` [m/s] and spin
    /// `omega` [rad/s] from its force `f` [N] and torque `t` [N m].
    #[inline]
    pub fn finish_one(&self, v: &mut Vec3, omega: &mut Vec3, f: Vec3, t: Vec3, radius: f64, mass: f64) {
        self.half_kick(v, f, mass);
        self.half_spin(omega, t, radius, mass);
    }

    /// v += (dt/2)·f/m.
    #[inline]
    fn half_kick(&self, v: &mut Vec3, f: Vec3, mass: f64) {
        let dtfm = 0.5 * self.dt / mass;
        v.x += dtfm * f.x;
        v.y += dtfm * f.y;
        v.z += dtfm * f.z;
    }

    /// ω += (dt/2)·T/(I_factor·m·r²) (solid sphere, LIGGGHTS order of operations).
    #[inline]
    fn half_spin(&self, w: &mut Vec3, t: Vec3, radius: f64, mass: f64) {
        let dtfrotate = 0.5 * self.dt / INERTIA;
        let dtirotate = dtfrotate / (radius * radius * mass);
        w.x += dtirotate * t.x;
        w.y += dtirotate * t.y;
        w.z += dtirotate * t.z;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::Vec3;
    use crate::dem::particles::ParticleInit;

    #[test]
    fn constant_force_is_integrated_exactly() {
        // Velocity Verlet is exact for constant acceleration:
        // z(t) = v0 t + a t²/2, here a = -9.81, v0 = 1, t = 100 · 1e-4 = 0.01 s.
        let mut p = Particles::default();
        p.push(ParticleInit {
            x: Vec3::ZERO,
            v: Vec3::new(0.0, 0.0, 1.0),
            omega: Vec3::ZERO,
            radius_m: 1e-3,
            density_kg_m3: 1000.0,
        })
        .unwrap();
        let nve = NveSphere { dt: 1e-4 };
        let m = p.mass[0];
        p.f[0] = Vec3::new(0.0, 0.0, -9.81 * m);
        for _ in 0..100 {
            nve.initial(&mut p);
            p.f[0] = Vec3::new(0.0, 0.0, -9.81 * m);
            nve.finish(&mut p);
        }
        let t = 0.01;
        assert!((p.x[0].z - (t - 0.5 * 9.81 * t * t)).abs() < 1e-14);
        assert!((p.v[0].z - (1.0 - 9.81 * t)).abs() < 1e-13);
    }

    #[test]
    fn torque_spins_a_sphere_at_t_over_i() {
        let mut p = Particles::default();
        p.push(ParticleInit {
            x: Vec3::ZERO,
            v: Vec3::ZERO,
            omega: Vec3::ZERO,
            radius_m: 1e-3,
            density_kg_m3: 1000.0,
        })
        .unwrap();
        let nve = NveSphere { dt: 1e-3 };
        let i = 0.4 * p.mass[0] * 1e-6;
        p.torque[0] = Vec3::new(0.0, 0.0, 1e-9);
        nve.initial(&mut p);
        nve.finish(&mut p);
        assert!((p.omega[0].z - 1e-9 / i * 1e-3).abs() < 1e-12);
    }
}
