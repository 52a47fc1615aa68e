//! A scene's contact physics in the native engine, as the decks' physics
//! include sets it up (`templates/common/physics.tera`): the laws between
//! particles and with the wall material (atom type 2), the stage's time
//! step, the neighbour skin, gravity, and the vessel (the floor z = 0 and
//! the cylinder of the vessel radius about z).

use super::contact::ContactLaw;
use super::contact::sphere_cylinder::Cylinder;
use super::contact::sphere_plane::Plane;
use super::crosscheck::CohesionChoice;
use super::material::{Elastic, PairCoefficients};
use super::model::cohesion::{Cohesion, Sjkr2};
use super::particles::ParticleInit;
use super::system::System;
use super::walls::{Wall, WallShape};
use super::{DemError, Vec3};
use crate::config::scene::{CohesionModel, GRAVITY_M_S2, Scene};
use crate::deck::{ScaledGeometry, TimeStep};

/// What the native engine takes from a scene for one stage kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenePhysics {
    /// Time step [s]: the stage kind's fraction of the Rayleigh time.
    pub dt_s: f64,
    /// Neighbour skin [m]: `skin_fraction` × the largest diameter.
    pub skin_m: f64,
    pub vessel_radius_m: f64,
    /// Particle–particle and particle–wall coefficients.
    pub pair: PairCoefficients,
    pub wall: PairCoefficients,
    pub cohesion: CohesionChoice,
}

impl ScenePhysics {
    /// The physics of stage kind `stage_kind` (`fill`, `compress`, …) of `scene`.
    pub fn of(scene: &Scene, stage_kind: &str) -> Result<ScenePhysics, String> {
        let (m, n) = (&scene.material, &scene.numerics);
        let g = ScaledGeometry::new(scene);
        let rayleigh_s = TimeStep::of_scene(scene).map_err(|e| e.to_string())?.rayleigh_s;
        let particle = Elastic::new(m.young_pa, m.poisson).map_err(|e| e.to_string())?;
        let wall = Elastic::new(scene.wall_young_pa(), scene.wall_poisson()).map_err(|e| e.to_string())?;
        let coefficients = |b: Elastic, e: f64, mu: f64| PairCoefficients::new(particle, b, e, mu).map_err(|e| e.to_string());
        if scene.rolling() {
            return Err("the native engine has no rolling resistance yet: set material.rolling_friction = 0, or use --runner liggghts".into());
        }
        Ok(ScenePhysics {
            dt_s: n.dt_fraction_of(stage_kind) * rayleigh_s,
            skin_m: n.skin_fraction * g.d_max_m,
            vessel_radius_m: g.vessel_radius_m,
            pair: coefficients(particle, m.restitution, m.friction)?,
            wall: coefficients(wall, scene.wall_restitution(), scene.wall_friction())?,
            cohesion: cohesion_of(scene)?,
        })
    }

    /// A system of `particles` in the vessel with this physics and cohesion
    /// model `cohesion`: the floor and the cylinder, gravity along −z.
    pub fn vessel_system<C: Cohesion>(&self, cohesion: C, particles: &[ParticleInit]) -> Result<System<C>, DemError> {
        let mut sys = System::new(ContactLaw::new(self.pair, cohesion), self.dt_s)?;
        for p in particles {
            sys.add_particle(*p)?;
        }
        let wall_law = ContactLaw::new(self.wall, cohesion);
        sys.walls.push(Wall::new(WallShape::Plane(Plane::new(2, 0.0)), wall_law));
        sys.walls.push(Wall::new(WallShape::Cylinder(Cylinder::new(2, self.vessel_radius_m, [0.0, 0.0])?), wall_law));
        sys.gravity = Vec3::new(0.0, 0.0, -GRAVITY_M_S2);
        sys.skin_m = Some(self.skin_m);
        Ok(sys)
    }
}

/// The scene's cohesion model as the native engine's type (the models
/// built into Debian's LIGGGHTS so far).
fn cohesion_of(scene: &Scene) -> Result<CohesionChoice, String> {
    let value = |name: &str| scene.cohesion_values().ok().and_then(|v| v.iter().find(|(p, _)| p.name == name).map(|(_, v)| *v));
    let choice = match scene.cohesion.model {
        CohesionModel::None => CohesionChoice::None,
        CohesionModel::Sjkr2 => {
            let ced = value("cohesion_energy_density").ok_or("sjkr2 needs cohesion.cohesion_energy_density")?;
            CohesionChoice::Sjkr2(Sjkr2::new(ced).map_err(|e| e.to_string())?)
        }
        other => return Err(format!("the native engine does not run cohesion model `{}` in scenes yet (none and sjkr2 only): use --runner liggghts", other.as_str())),
    };
    Ok(choice.with_tangential_reduce(scene.cohesion.tangential_reduce))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn the_physics_is_the_decks() {
        let s = Scene::parse(Path::new("s.toml"), "[material]\nfriction = 0.2\n[wall]\nfriction = 0.3\n[cohesion]\nmodel = \"sjkr2\"\ncohesion_energy_density = 4e4\n").unwrap();
        let p = ScenePhysics::of(&s, "compress").unwrap();
        let planner_dt = TimeStep::of_scene(&s).unwrap();
        assert!((p.dt_s / planner_dt.dt_s - s.numerics.dt_fraction_of("compress") / planner_dt.fraction).abs() < 1e-12);
        assert_eq!((p.pair.friction, p.wall.friction), (0.2, 0.3));
        assert!(matches!(p.cohesion, CohesionChoice::Sjkr2(m) if m.cohesion_energy_density_j_m3 == 4e4));
        let sys = p.vessel_system(Sjkr2::new(4e4).unwrap(), &[]).unwrap();
        assert_eq!(sys.walls.len(), 2);
        let hys = Scene::parse(Path::new("s.toml"), "[cohesion]\nmodel = \"sjkr_hys\"\ncohesion_energy_density = 5000\nbond_number = 2000\nhysteresis_factor = 0.7\n").unwrap();
        assert!(ScenePhysics::of(&hys, "fill").unwrap_err().contains("sjkr_hys"));
    }
}
