//! Single frictionless collisions, measured the same way in either engine:
//! the energy error of an elastic collision against the time step, and the
//! restitution coefficient a damped collision returns against the one asked
//! for (`docs/numerics.md#energy-and-restitution`).
//!
//! A case is a [`Scenario`], so it runs natively ([`super::native::run`]) and
//! in LIGGGHTS ([`super::run_liggghts`]); both hand back one [`Frame`] per
//! step, and [`measure`] reads the collision from the frames alone:
//! - the normal overlap from the positions, δ = 2r − |x₂ − x₁| (pair) or
//!   δ = r − z (plane z = 0, one-triangle mesh in z = 0);
//! - the energy E = Σ ½ m v² + U(δ), U = 8/15 E* √R* δ^{5/2} (Hertz; no
//!   friction and head-on, so nothing rotates);
//! - restitution e = −v_n,after / v_n,before from the frames before the
//!   contact and after it ended.
//!
//! Velocity Verlet (`fix nve/sphere`) is second order, so the largest
//! energy error inside an elastic contact falls as dt²: [`convergence_order`]
//! fits it.

use super::dump::Frame;
use super::{CohesionChoice, ContactMaterial, Scenario, WallSpec};
use crate::dem::Vec3;
use crate::dem::contact::sphere_plane::Plane;
use crate::dem::contact::sphere_triangle::Triangle;
use crate::dem::material::{Elastic, PairCoefficients, sphere_mass};
use crate::dem::particles::ParticleInit;
use serde::Serialize;

/// Radius [m], density [kg/m³], Young's modulus [Pa] and Poisson's ratio of
/// the colliding spheres (the scene defaults: 200 µm lactose, 25 MPa).
const R: f64 = 1e-4;
const RHO: f64 = 1540.0;
const YOUNG: f64 = 2.5e7;
const POISSON: f64 = 0.3;

/// Steps of free flight before the spheres touch.
const APPROACH_STEPS: f64 = 5.0;

/// 2 ∫₀¹ dx/√(1 − x^{5/2}): the Hertz contact time t_c = 2.943 δ_max / v
/// (Johnson, *Contact Mechanics* §11.4).
const HERTZ_DURATION: f64 = 2.943_275_184_324_705;

/// What the sphere hits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Collider {
    /// An equal sphere, head-on (pair style).
    Pair,
    /// The primitive wall z = 0 (`wall/gran … primitive zplane`).
    Plane,
    /// A one-triangle mesh in z = 0 (`wall/gran … mesh`), hit on its face.
    Mesh,
}

impl Collider {
    pub const ALL: [Collider; 3] = [Collider::Pair, Collider::Plane, Collider::Mesh];

    pub fn as_str(self) -> &'static str {
        match self {
            Collider::Pair => "pair",
            Collider::Plane => "plane",
            Collider::Mesh => "mesh",
        }
    }
}

/// One collision to run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CollisionCase {
    pub collider: Collider,
    /// Restitution coefficient asked for (1 = elastic) [-].
    pub restitution: f64,
    /// Normal impact speed (relative, for a pair) [m/s].
    pub speed_m_s: f64,
    /// Time steps per elastic Hertz contact time, t_c / dt [-].
    pub steps_per_contact: f64,
}

/// What a collision did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CollisionFigures {
    /// −v_n,after / v_n,before [-].
    pub restitution: f64,
    /// Largest |E − E₀|/E₀ while in contact (E includes the Hertz energy) [-].
    pub max_energy_error: f64,
    /// (KE_after − KE_before)/KE_before [-] (−(1 − e²) for a damped one).
    pub energy_change: f64,
    /// Steps with δ > 0.
    pub contact_steps: usize,
    /// The deepest overlap of a frame [m].
    pub max_overlap_m: f64,
}

impl CollisionCase {
    /// Effective radius R* and mass m* of the contact.
    fn reduced(&self) -> (f64, f64) {
        let m = sphere_mass(R, RHO);
        match self.collider {
            Collider::Pair => (0.5 * R, 0.5 * m),
            Collider::Plane | Collider::Mesh => (R, m),
        }
    }

    fn young_eff_pa() -> f64 {
        let e = Elastic::new(YOUNG, POISSON).expect("valid constants");
        PairCoefficients::new(e, e, 1.0, 0.0).expect("valid constants").young_eff_pa
    }

    /// Deepest overlap of the elastic collision, δ_max = (15 m* v² / (16 E* √R*))^{2/5}
    /// ([`crate::dem::model::hertz::impact_overlap`]) [m].
    pub fn impact_overlap_m(&self) -> f64 {
        let (r, m) = self.reduced();
        crate::dem::model::hertz::impact_overlap(Self::young_eff_pa(), r, m, self.speed_m_s)
    }

    /// Hertz contact time of the elastic collision, t_c = 2.943 δ_max/v [s].
    pub fn contact_time_s(&self) -> f64 {
        HERTZ_DURATION * self.impact_overlap_m() / self.speed_m_s
    }

    /// The time step [s].
    pub fn dt_s(&self) -> f64 {
        self.contact_time_s() / self.steps_per_contact
    }

    /// The time step as a fraction of the spheres' Rayleigh time.
    pub fn dt_fraction_of_rayleigh(&self) -> f64 {
        self.dt_s() / crate::dem::material::rayleigh_time(R, RHO, Elastic::new(YOUNG, POISSON).expect("valid constants"))
    }

    /// `collision_<collider>_e<e>_n<steps per contact>`.
    pub fn name(&self) -> String {
        format!("collision_{}_e{}_n{}", self.collider.as_str(), self.restitution, self.steps_per_contact)
    }

    /// The scenario: no gravity, no friction, touching after
    /// [`APPROACH_STEPS`] steps, run until well after separation.
    pub fn scenario(&self) -> Scenario {
        let dt = self.dt_s();
        let v = self.speed_m_s;
        let gap = APPROACH_STEPS * v * dt;
        let material = ContactMaterial { young_pa: YOUNG, poisson: POISSON, restitution: self.restitution, friction: 0.0 };
        let p = |x: Vec3, v: Vec3| ParticleInit { x, v, omega: Vec3::ZERO, radius_m: R, density_kg_m3: RHO };
        let (particles, walls) = match self.collider {
            Collider::Pair => (vec![p(Vec3::ZERO, Vec3::new(0.5 * v, 0.0, 0.0)), p(Vec3::new(2.0 * R + gap, 0.0, 0.0), Vec3::new(-0.5 * v, 0.0, 0.0))], vec![]),
            Collider::Plane => (vec![p(Vec3::new(0.0, 0.0, R + gap), Vec3::new(0.0, 0.0, -v))], vec![WallSpec::Plane(Plane::new(2, 0.0))]),
            Collider::Mesh => {
                let s = 10.0 * R;
                let t = Triangle::new(Vec3::new(-s, -s, 0.0), Vec3::new(s, -s, 0.0), Vec3::new(0.0, s, 0.0)).expect("a proper triangle");
                (vec![p(Vec3::new(0.0, 0.0, R + gap), Vec3::new(0.0, 0.0, -v))], vec![WallSpec::mesh(vec![t])])
            }
        };
        Scenario {
            name: self.name(),
            about: "frictionless head-on collision (energy and restitution check)",
            cohesion: CohesionChoice::None,
            particle: material,
            wall: material,
            particles,
            walls,
            gravity: Vec3::ZERO,
            forces: Vec::new(),
            dt,
            // A strongly damped contact lasts longer than the elastic t_c (e = 0.1: ~1.6 t_c).
            steps: (2.0 * APPROACH_STEPS + 3.0 * self.steps_per_contact).ceil() as u64,
            limit_force: false,
            contact_distance_factor: super::CONTACT_DISTANCE_FACTOR,
        }
    }

    /// Normal overlap [m] and normal velocity (approach negative) [m/s] of a frame.
    fn overlap_and_normal_speed(&self, f: &Frame) -> Option<(f64, f64)> {
        match self.collider {
            Collider::Pair => {
                let (a, b) = (f.atoms.first()?, f.atoms.get(1)?);
                let d = b.x - a.x;
                let n = d * (1.0 / d.norm());
                Some((2.0 * R - d.norm(), (b.v - a.v).dot(n)))
            }
            Collider::Plane | Collider::Mesh => {
                let a = f.atoms.first()?;
                Some((R - a.x.z, a.v.z))
            }
        }
    }

    /// Kinetic plus Hertz elastic energy of a frame [J].
    fn energy(&self, f: &Frame, delta: f64) -> f64 {
        let m = sphere_mass(R, RHO);
        let ke: f64 = f.atoms.iter().map(|a| 0.5 * m * a.v.dot(a.v)).sum();
        let (r, _) = self.reduced();
        ke + crate::dem::model::hertz::elastic_energy(Self::young_eff_pa(), r, delta.max(0.0))
    }
}

/// Read the collision from the frames of its run.
pub fn measure(case: &CollisionCase, frames: &[Frame]) -> Result<CollisionFigures, String> {
    let first = frames.first().ok_or("no frames")?;
    let (d0, vn0) = case.overlap_and_normal_speed(first).ok_or("the first frame lacks the particles")?;
    if d0 > 0.0 {
        return Err("the spheres touch in the first frame".into());
    }
    let e0 = case.energy(first, d0);
    let (mut touched, mut steps, mut max_err, mut deepest) = (false, 0usize, 0.0f64, 0.0f64);
    for f in frames {
        let (d, vn) = case.overlap_and_normal_speed(f).ok_or_else(|| format!("frame of step {} lacks the particles", f.step))?;
        if d > 0.0 {
            touched = true;
            steps += 1;
            max_err = max_err.max((case.energy(f, d) - e0).abs() / e0);
            deepest = deepest.max(d);
        } else if touched {
            return Ok(CollisionFigures { restitution: -vn / vn0, max_energy_error: max_err, energy_change: case.energy(f, d) / e0 - 1.0, contact_steps: steps, max_overlap_m: deepest });
        }
    }
    Err(if touched { "the contact had not ended by the last frame".into() } else { "the spheres never touched".into() })
}

/// Least-squares slope of ln(error) against ln(dt): the order p of
/// error ∝ dt^p (`None` with fewer than two positive errors).
pub fn convergence_order(dt_and_error: &[(f64, f64)]) -> Option<f64> {
    crate::plan::scatter::PowerLaw::fit(dt_and_error).map(|p| p.exponent)
}

/// Steps per contact of the convergence study (dt halves each time).
pub const CONVERGENCE_STEPS: [f64; 4] = [25.0, 50.0, 100.0, 200.0];

/// Impact speed of the checks [m/s]: a fast FT4 collision (tip speeds
/// are 0.01–0.1 m/s, conditioning and fill impacts up to ~0.5 m/s).
pub const CHECK_SPEED_M_S: f64 = 0.5;

/// The elastic cases of the convergence study for `collider`.
pub fn convergence_cases(collider: Collider) -> Vec<CollisionCase> {
    CONVERGENCE_STEPS.iter().map(|&n| CollisionCase { collider, restitution: 1.0, speed_m_s: CHECK_SPEED_M_S, steps_per_contact: n }).collect()
}

/// Restitution coefficients the restitution check asks for.
pub const CHECK_RESTITUTIONS: [f64; 3] = [0.1, 0.5, 0.9];

/// Steps per contact of the restitution check.
pub const RESTITUTION_STEPS: f64 = 1000.0;

/// The damped cases of the restitution check for `collider`.
pub fn restitution_cases(collider: Collider) -> Vec<CollisionCase> {
    CHECK_RESTITUTIONS.iter().map(|&e| CollisionCase { collider, restitution: e, speed_m_s: CHECK_SPEED_M_S, steps_per_contact: RESTITUTION_STEPS }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn native(case: &CollisionCase) -> CollisionFigures {
        let run = super::super::native::run(&case.scenario()).unwrap();
        measure(case, &run.frames).unwrap()
    }

    /// Velocity Verlet is second order: the largest energy error inside an
    /// elastic contact falls as dt², for the pair, the plane and the mesh.
    /// Bound: order 2 ± 0.2 (measured: printed); a first-order integrator
    /// (order 1) or a wrong Hertz energy (error not vanishing) fails it.
    #[test]
    fn physics_elastic_collision_energy_error_is_second_order_in_dt() {
        for collider in Collider::ALL {
            let pts: Vec<(f64, f64)> = convergence_cases(collider)
                .iter()
                .map(|c| {
                    let f = native(c);
                    eprintln!("native {}: {} steps/contact (dt = {:.3} t_R): max energy error {:.3e}, after {:+.2e}", collider.as_str(), c.steps_per_contact, c.dt_fraction_of_rayleigh(), f.max_energy_error, f.energy_change);
                    (c.dt_s(), f.max_energy_error)
                })
                .collect();
            let p = convergence_order(&pts).unwrap();
            eprintln!("native {}: order {p:.3}", collider.as_str());
            assert!((p - 2.0).abs() < 0.2, "{}: order {p}", collider.as_str());
            assert!(pts[3].1 < 1e-4, "{}: {:?}", collider.as_str(), pts);
        }
    }

    /// The deepest overlap of an elastic collision is the one the energy
    /// balance gives, δ_max = (15 m* v²/(16 E*√R*))^{2/5} (used by the
    /// time-step limits' impact term). At 200 steps per contact the frames
    /// sample the peak within half a step, 3.4e-5 δ_max (δ'' = −1.25 v²/δ_max
    /// at the peak), and Verlet's energy error there is 3.5e-5 (→ 1.4e-5 in
    /// δ): bound 2e-4. A wrong exponent or factor misses it by far more.
    #[test]
    fn physics_elastic_collision_reaches_the_hertz_impact_overlap() {
        for collider in Collider::ALL {
            let c = convergence_cases(collider).into_iter().find(|c| c.steps_per_contact == 200.0).unwrap();
            let f = native(&c);
            let rel = f.max_overlap_m / c.impact_overlap_m() - 1.0;
            eprintln!("native {}: deepest overlap {:.6e} m against {:.6e} ({rel:+.2e})", collider.as_str(), f.max_overlap_m, c.impact_overlap_m());
            assert!(rel.abs() < 2e-4, "{}: {rel}", collider.as_str());
        }
    }

    /// The damping law returns the restitution asked for: within 0.5 % for
    /// e = 0.1, 0.5, 0.9 at 1 000 steps per contact (measured: printed; the
    /// error is first order in dt, −0.85 % at e = 0.1 and 200 steps, and
    /// vanishes as dt → 0: the model itself returns e exactly).
    #[test]
    fn physics_restitution_matches_the_request_for_pair_plane_and_mesh() {
        for collider in Collider::ALL {
            for c in restitution_cases(collider) {
                let f = native(&c);
                let err = f.restitution / c.restitution - 1.0;
                eprintln!("native {}: e = {} → {:.5} ({:+.3} %)", collider.as_str(), c.restitution, f.restitution, 100.0 * err);
                assert!(err.abs() < 5e-3, "{} e = {}: {}", collider.as_str(), c.restitution, f.restitution);
            }
        }
    }

    /// Hand values of the fit: errors 1, 1/4, 1/16 at dt 1, 1/2, 1/4 are order 2.
    #[test]
    fn convergence_order_of_a_power_law() {
        let p = convergence_order(&[(1.0, 1.0), (0.5, 0.25), (0.25, 0.0625)]).unwrap();
        approx::assert_relative_eq!(p, 2.0, max_relative = 1e-12);
        assert_eq!(convergence_order(&[(1.0, 0.0), (0.5, 0.1)]), None);
    }
}
