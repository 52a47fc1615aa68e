//! Contacts: geometry per pair kind (one file each) and the force of one
//! contact, evaluated in LIGGGHTS' order surface → normal → cohesion →
//! tangential (`contact_models.h`, `surface_model_default.h`).

pub mod sphere_cylinder;
pub mod sphere_plane;
pub mod sphere_sphere;
pub mod sphere_triangle;

use crate::dem::Vec3;
use crate::dem::material::PairCoefficients;
use crate::dem::model::cohesion::{Cohesion, CohesionInput};
use crate::dem::model::hertz::{HertzNormal, NormalForce};
use crate::dem::model::tangential_history::{TangentialHistory, TangentialInput};

/// Where two surfaces touch, in LIGGGHTS' terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Vector from the partner (centre of particle j, or the contact point on
    /// a wall) to the centre of particle i [m] (LIGGGHTS `sidata.delta`).
    pub delta: Vec3,
    /// |delta| [m].
    pub r: f64,
    /// 1/r [1/m].
    pub rinv: f64,
    /// Unit normal e_n = delta / r, pointing towards particle i.
    pub en: Vec3,
    /// Overlap δn = (r_i + r_j) - r, or r_i - r on a wall [m], > 0 in contact.
    pub deltan: f64,
    /// The overlap the wall code hands to the surface model (computed from
    /// the wall distance before r is); it sets the lever arm of a wall contact.
    /// Equal to `deltan` for pairs.
    pub lever_overlap: f64,
}

impl ContactGeometry {
    /// Geometry of a wall contact from the vector `delta` (contact point →
    /// particle centre, length = distance) and the overlap the wall
    /// distance function reports, mirroring `fix_wall_gran`.
    pub fn wall(radius_i: f64, delta: Vec3, overlap: f64) -> ContactGeometry {
        let r = radius_i - overlap;
        let rinv = 1.0 / r;
        let en = Vec3::new(delta.x * rinv, delta.y * rinv, delta.z * rinv);
        ContactGeometry {
            delta,
            r,
            rinv,
            en,
            deltan: radius_i - r,
            lever_overlap: overlap,
        }
    }
}

/// The part of a particle's state a contact needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Velocity [m/s] and angular velocity [rad/s].
    pub v: Vec3,
    pub omega: Vec3,
    /// Radius [m], mass [kg], density [kg/m³].
    pub radius: f64,
    pub mass: f64,
    pub density: f64,
}

/// The other side of a contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Partner {
    /// Another particle.
    Particle(BodyState),
    /// A wall moving with `velocity` [m/s] at the contact point.
    Wall { velocity: Vec3 },
}

/// History of one contact: the tangential spring ξ [m] and the cohesion
/// model's own history. `Default` is a new contact.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactHistory<H> {
    pub shear: Vec3,
    pub cohesion: H,
}

/// Result of one contact evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForces {
    /// Force on particle i [N]; particle j receives -force_i.
    pub force_i: Vec3,
    /// Torques on i and j [N m] (torque_j is zero on a wall).
    pub torque_i: Vec3,
    pub torque_j: Vec3,
    /// The normal model's output (F_n, F_h, stiffnesses).
    pub normal: NormalForce,
    /// Signed cohesion force along e_n [N] (< 0 attractive).
    pub cohesion_n: f64,
    /// The normal force that entered the Coulomb limit [N] (F_n, plus the
    /// cohesion force under `tangential_reduce`).
    pub force_n: f64,
    /// Tangential force on i [N].
    pub tangential: Vec3,
}

/// The complete contact law of one pair of materials: Hertz normal force,
/// tangential history and the cohesion model `C` (docs/contact-law.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw<C: Cohesion> {
    pub coefficients: PairCoefficients,
    pub normal: HertzNormal,
    pub tangential: TangentialHistory,
    pub cohesion: C,
}

impl<C: Cohesion> ContactLaw<C> {
    /// A law with LIGGGHTS' default normal settings.
    pub fn new(coefficients: PairCoefficients, cohesion: C) -> ContactLaw<C> {
        ContactLaw {
            coefficients,
            normal: HertzNormal::default(),
            tangential: TangentialHistory,
            cohesion,
        }
    }

    /// Forces of one contact between particle i and `partner`, as LIGGGHTS
    /// computes them. `update` advances the history (false in the set-up pass).
    #[inline(always)]
    pub fn evaluate(
        &self,
        g: &ContactGeometry,
        i: &BodyState,
        partner: &Partner,
        history: &mut ContactHistory<C::History>,
        dt: f64,
        update: bool,
    ) -> ContactForces {
        let en = g.en;
        // Surface model: relative velocities of the contact point.
        let (v_j, is_wall) = match partner {
            Partner::Particle(j) => (j.v, false),
            Partner::Wall { velocity } => (*velocity, true),
        };
        let vr = Vec3::new(i.v.x - v_j.x, i.v.y - v_j.y, i.v.z - v_j.z);
        let vn = vr.x * en.x + vr.y * en.y + vr.z * en.z;
        let vt = Vec3::new(vr.x - vn * en.x, vr.y - vn * en.y, vr.z - vn * en.z);
        let (cri, crj, wr) = match partner {
            Partner::Wall { .. } => {
                let cr = i.radius - 0.5 * g.lever_overlap;
                (
                    cr,
                    0.0,
                    Vec3::new(
                        cr * i.omega.x * g.rinv,
                        cr * i.omega.y * g.rinv,
                        cr * i.omega.z * g.rinv,
                    ),
                )
            }
            Partner::Particle(j) => {
                let cri = i.radius - 0.5 * g.deltan;
                let crj = j.radius - 0.5 * g.deltan;
                let wr = Vec3::new(
                    (cri * i.omega.x + crj * j.omega.x) * g.rinv,
                    (cri * i.omega.y + crj * j.omega.y) * g.rinv,
                    (cri * i.omega.z + crj * j.omega.z) * g.rinv,
                );
                (cri, crj, wr)
            }
        };
        let d = g.delta;
        let vtr = Vec3::new(
            vt.x - (d.z * wr.y - d.y * wr.z),
            vt.y - (d.x * wr.z - d.z * wr.x),
            vt.z - (d.y * wr.x - d.x * wr.y),
        );

        // Normal model.
        let (reff, meff, radius_j, density_j) = match partner {
            Partner::Particle(j) => (
                i.radius * j.radius / (i.radius + j.radius),
                i.mass * j.mass / (i.mass + j.mass),
                Some(j.radius),
                j.density,
            ),
            Partner::Wall { .. } => (i.radius, i.mass, None, i.density),
        };
        let normal = self
            .normal
            .force(&self.coefficients, reff, meff, g.deltan, vn);
        let mut force_n = normal.force_n;
        let mut force_i = Vec3::new(force_n * en.x, force_n * en.y, force_n * en.z);

        // Cohesion model.
        let cohesion_input = CohesionInput {
            deltan: g.deltan,
            r: g.r,
            radius_i: i.radius,
            radius_j,
            density_i: i.density,
            density_j,
            elastic_n: normal.elastic_n,
        };
        let cohesion_n = self
            .cohesion
            .normal_force(&cohesion_input, &mut history.cohesion, update);
        if C::LIGGGHTS_KEYWORD.is_some() {
            if self.cohesion.tangential_reduce() {
                force_n += cohesion_n;
            }
            force_i.x += cohesion_n * en.x;
            force_i.y += cohesion_n * en.y;
            force_i.z += cohesion_n * en.z;
        }

        // Tangential model.
        let t_input = TangentialInput {
            en,
            vt: vtr,
            kt: normal.kt,
            gamma_t: normal.gamma_t,
            friction: self.coefficients.friction,
            force_n,
            dt,
        };
        let ft = self.tangential.force(&t_input, &mut history.shear, update);
        let tor = Vec3::new(
            en.y * ft.z - en.z * ft.y,
            en.z * ft.x - en.x * ft.z,
            en.x * ft.y - en.y * ft.x,
        );
        let torque_i = Vec3::new(-cri * tor.x, -cri * tor.y, -cri * tor.z);
        let torque_j = if is_wall {
            Vec3::ZERO
        } else {
            Vec3::new(-crj * tor.x, -crj * tor.y, -crj * tor.z)
        };
        force_i.x += ft.x;
        force_i.y += ft.y;
        force_i.z += ft.z;
        ContactForces {
            force_i,
            torque_i,
            torque_j,
            normal,
            cohesion_n,
            force_n,
            tangential: ft,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::material::{Elastic, PairCoefficients};
    use crate::dem::model::cohesion::{NoCohesion, Sjkr2};
    use proptest::prelude::*;

    fn body(v: Vec3, omega: Vec3, radius: f64) -> BodyState {
        BodyState {
            v,
            omega,
            radius,
            mass: crate::dem::material::sphere_mass(radius, 1540.0),
            density: 1540.0,
        }
    }

    fn law() -> ContactLaw<Sjkr2> {
        let m = Elastic::new(25e6, 0.3).unwrap();
        ContactLaw::new(
            PairCoefficients::new(m, m, 0.5, 0.4).unwrap(),
            Sjkr2::new(5e4).unwrap(),
        )
    }

    fn vec3() -> impl Strategy<Value = Vec3> {
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    proptest! {
        /// Newton's third law and conservation of angular momentum: the force
        /// on j is -F_i, and x_i × F_i + x_j × F_j + τ_i + τ_j = 0 because the
        /// lever arms r_i - δ/2 and r_j - δ/2 add up to the centre distance.
        #[test]
        fn pair_forces_conserve_momentum_and_angular_momentum(
            dir in vec3(), vi in vec3(), vj in vec3(), wi in vec3(), wj in vec3(),
            overlap in 1e-8..2e-6f64, shear in vec3(),
        ) {
            prop_assume!(dir.norm() > 0.1);
            let (ri, rj) = (1e-4, 6e-5);
            let xi = Vec3::new(1e-3, -2e-3, 5e-4);
            let xj = xi + dir * ((ri + rj - overlap) / dir.norm());
            let g = sphere_sphere::geometry(xi, ri, xj, rj).unwrap();
            let bi = body(vi, wi * 1e3, ri);
            let bj = body(vj, wj * 1e3, rj);
            let mut h = ContactHistory { shear: shear * 1e-7, cohesion: () };
            let f = law().evaluate(&g, &bi, &Partner::Particle(bj), &mut h, 1e-7, true);
            let fj = -f.force_i;
            let l = xi.cross(f.force_i) + xj.cross(fj) + f.torque_i + f.torque_j;
            let scale = f.force_i.norm() * xi.norm().max(1e-4) + 1e-30;
            prop_assert!(l.norm() / scale < 1e-9, "angular momentum residue {:?} vs {}", l, scale);
            // Normal force follows e_n from j to i: repulsion pushes i away from j.
            prop_assert!((g.en - (xi - xj) * (1.0 / (xi - xj).norm())).norm() < 1e-12);
        }
    }

    #[test]
    fn no_cohesion_and_zero_sjkr2_give_identical_forces() {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let c = PairCoefficients::new(m, m, 0.5, 0.4).unwrap();
        let g =
            sphere_sphere::geometry(Vec3::ZERO, 1e-4, Vec3::new(0.0, 0.0, 1.99e-4), 1e-4).unwrap();
        let bi = body(Vec3::new(0.1, 0.0, 0.2), Vec3::ZERO, 1e-4);
        let bj = body(Vec3::ZERO, Vec3::new(0.0, 30.0, 0.0), 1e-4);
        let a = ContactLaw::new(c, NoCohesion).evaluate(
            &g,
            &bi,
            &Partner::Particle(bj),
            &mut Default::default(),
            1e-7,
            true,
        );
        let b = ContactLaw::new(c, Sjkr2::new(0.0).unwrap()).evaluate(
            &g,
            &bi,
            &Partner::Particle(bj),
            &mut Default::default(),
            1e-7,
            true,
        );
        assert_eq!(a.force_i, b.force_i);
        assert_eq!(a.torque_i, b.torque_i);
    }

    #[test]
    fn pure_rolling_on_a_wall_has_no_slip() {
        // A sphere rolling at v = ω (r - δ/2) on the plane z = 0 has zero
        // contact-point velocity, so a fresh contact gets no tangential force.
        let (r, d) = (1e-4, 1e-7);
        let g = sphere_plane::geometry(
            Vec3::new(0.0, 0.0, r - d),
            r,
            &sphere_plane::Plane::new(2, 0.0),
        )
        .unwrap();
        let omega = 100.0;
        let v = omega * (r - 0.5 * d);
        let b = body(Vec3::new(v, 0.0, 0.0), Vec3::new(0.0, omega, 0.0), r);
        let f = law().evaluate(
            &g,
            &b,
            &Partner::Wall {
                velocity: Vec3::ZERO,
            },
            &mut Default::default(),
            1e-7,
            true,
        );
        assert!(
            f.tangential.norm() < 1e-12 * f.force_i.norm(),
            "{:?}",
            f.tangential
        );
    }
}
