//! Contact model and material properties as LIGGGHTS `fix property/global`
//! lines, built from data: the parameter table
//! [`crate::config::scene::PARAMETERS`] gives keyword and property names,
//! the scene gives values. Templates only iterate.

use crate::config::scene::{PropertyKind, Scene};
use serde::Serialize;

/// Atom types: 1 particles, 2 wall material (vessel, piston, wall-friction
/// disc), 3 shear head (particle material: the blades shear powder on powder).
pub const ATOM_TYPES: usize = 3;

/// One `fix <id> all property/global <name> <values>` line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Property {
    pub id: String,
    pub name: String,
    /// Everything after the name, e.g. `peratomtype 2.5e7 2.5e7 2.5e7`.
    pub values: String,
}

/// `model hertz tangential history [cohesion <keyword>]`.
pub fn contact_keywords(scene: &Scene) -> String {
    let mut s = String::from("model hertz tangential history");
    if let Some(k) = scene.cohesion.model.keyword() {
        s.push_str(" cohesion ");
        s.push_str(k);
    }
    s
}

/// The model settings that follow the model keywords of `pair_style gran`
/// and the geometry of every `fix wall/gran` (LIGGGHTS wants them after the
/// wall geometry): ` tangential_reduce on` when the cohesion reduces the
/// normal force that enters the Coulomb limit, else empty.
pub fn model_settings(scene: &Scene) -> String {
    if scene.cohesion.tangential_reduce && scene.cohesion.model.keyword().is_some() { " tangential_reduce on".into() } else { String::new() }
}

fn fmt(x: f64) -> String {
    format!("{x:e}")
}

/// Per-type-pair matrix: particle–particle value `pp`, particle–wall value `pw`;
/// type 3 (head) behaves like a particle.
fn pair_matrix(pp: f64, pw: f64) -> String {
    let is_wall = |t: usize| t == 2;
    let mut v = vec![format!("peratomtypepair {ATOM_TYPES}")];
    for i in 1..=ATOM_TYPES {
        for j in 1..=ATOM_TYPES {
            v.push(fmt(if is_wall(i) || is_wall(j) { pw } else { pp }));
        }
    }
    v.join(" ")
}

/// Material and cohesion properties of the scene, in deck order.
pub fn properties(scene: &Scene) -> Result<Vec<Property>, String> {
    let m = &scene.material;
    let per_type = |p: f64, w: f64| format!("peratomtype {} {} {}", fmt(p), fmt(w), fmt(p));
    let mut props = vec![
        ("youngsModulus", per_type(m.young_pa, scene.wall_young_pa())),
        ("poissonsRatio", per_type(m.poisson, scene.wall_poisson())),
        ("coefficientRestitution", pair_matrix(m.restitution, scene.wall_restitution())),
        ("coefficientFriction", pair_matrix(m.friction, scene.wall_friction())),
    ]
    .into_iter()
    .map(|(n, v)| (n.to_string(), v))
    .collect::<Vec<_>>();
    for (p, value) in scene.cohesion_values()? {
        let Some(c) = p.cohesion else { continue };
        let values = match c.kind {
            PropertyKind::Peratomtypepair => pair_matrix(value, value),
            PropertyKind::Scalar => format!("scalar {}", fmt(value)),
        };
        props.push((c.property.to_string(), values));
    }
    Ok(props
        .into_iter()
        .enumerate()
        .map(|(i, (name, values))| Property { id: format!("m{}", i + 1), name, values })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn plugin_model_properties_come_from_the_table() {
        let s = Scene::parse(
            Path::new("s.toml"),
            "[cohesion]\nmodel = \"sjkr_hys\"\ncohesion_energy_density = 5000\nbond_number = 2000\nhysteresis_factor = 0.7\n",
        )
        .unwrap();
        assert_eq!(contact_keywords(&s), "model hertz tangential history cohesion sjkr_hys");
        let p = properties(&s).unwrap();
        let names: Vec<_> = p.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            ["youngsModulus", "poissonsRatio", "coefficientRestitution", "coefficientFriction", "cohesionEnergyDensity", "initialBondNumber", "hysteresisFactor"]
        );
        assert_eq!(p[6].values, format!("peratomtypepair 3{}", " 7e-1".repeat(9)));
    }

    #[test]
    fn wall_friction_sits_on_every_pair_with_type_2() {
        let s = Scene::parse(Path::new("s.toml"), "[material]\nfriction = 0.1\n[wall]\nfriction = 0.3\n").unwrap();
        let p = properties(&s).unwrap();
        assert_eq!(p[3].values, "peratomtypepair 3 1e-1 3e-1 1e-1 3e-1 3e-1 3e-1 1e-1 3e-1 1e-1");
        assert_eq!(contact_keywords(&s), "model hertz tangential history");
    }
}
