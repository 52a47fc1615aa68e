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
    /// `peratomtype`, `peratomtypepair` or `scalar`.
    pub style: &'static str,
    /// The numbers of `values`: one per type, a row-major matrix over type
    /// pairs, or the scalar.
    pub numbers: Vec<f64>,
}

/// `model hertz tangential history [cohesion <keyword>] [rolling_friction <model>]`.
pub fn contact_keywords(scene: &Scene) -> String {
    let mut s = String::from("model hertz tangential history");
    if let Some(k) = scene.cohesion.model.keyword() {
        s.push_str(" cohesion ");
        s.push_str(k);
    }
    if scene.rolling() {
        s.push_str(" rolling_friction ");
        s.push_str(scene.material.rolling_model.keyword());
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

/// Is atom type `t` (1-based) the wall material? Type 2 is, in the decks
/// and in exported materials alike; every other type is particle material.
fn is_wall(t: usize) -> bool {
    t == 2
}

/// The numbers of one property before they become a line.
enum Values {
    /// Particle value, wall value.
    PerType(f64, f64),
    /// Particle–particle value, value of any pair with a wall.
    PerPair(f64, f64),
    Scalar(f64),
}

impl Values {
    fn numbers(&self, types: usize) -> (&'static str, Vec<f64>) {
        match *self {
            Values::PerType(p, w) => ("peratomtype", (1..=types).map(|t| if is_wall(t) { w } else { p }).collect()),
            Values::PerPair(pp, pw) => (
                "peratomtypepair",
                (1..=types).flat_map(|i| (1..=types).map(move |j| if is_wall(i) || is_wall(j) { pw } else { pp })).collect(),
            ),
            Values::Scalar(v) => ("scalar", vec![v]),
        }
    }
}

/// Material and cohesion properties of the scene, in deck order, for the
/// decks' [`ATOM_TYPES`] types (type 3, the head, behaves like a particle).
pub fn properties(scene: &Scene) -> Result<Vec<Property>, String> {
    properties_for_types(scene, ATOM_TYPES)
}

/// The same properties over `types` atom types (at least 2): type 2 is the
/// wall material, every other type the particle material.
pub fn properties_for_types(scene: &Scene, types: usize) -> Result<Vec<Property>, String> {
    let m = &scene.material;
    let mut props = vec![
        ("youngsModulus", Values::PerType(m.young_pa, scene.wall_young_pa())),
        ("poissonsRatio", Values::PerType(m.poisson, scene.wall_poisson())),
        ("coefficientRestitution", Values::PerPair(m.restitution, scene.wall_restitution())),
        ("coefficientFriction", Values::PerPair(m.friction, scene.wall_friction())),
    ];
    if scene.rolling() {
        props.push(("coefficientRollingFriction", Values::PerPair(m.rolling_friction, scene.wall_rolling_friction())));
    }
    for (p, value) in scene.cohesion_values()? {
        let Some(c) = p.cohesion else { continue };
        let values = match c.kind {
            PropertyKind::Peratomtypepair => Values::PerPair(value, value),
            PropertyKind::Scalar => Values::Scalar(value),
        };
        props.push((c.property, values));
    }
    Ok(props
        .into_iter()
        .enumerate()
        .map(|(i, (name, v))| {
            let (style, numbers) = v.numbers(types);
            let count = if style == "peratomtypepair" { format!(" {types}") } else { String::new() };
            let values = format!("{style}{count} {}", numbers.iter().map(|&x| fmt(x)).collect::<Vec<_>>().join(" "));
            Property { id: format!("m{}", i + 1), name: name.to_string(), values, style, numbers }
        })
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

    #[test]
    fn rolling_resistance_adds_its_model_and_property_only_when_on() {
        let off = Scene::parse(Path::new("s.toml"), "").unwrap();
        assert!(!contact_keywords(&off).contains("rolling") && properties(&off).unwrap().iter().all(|p| p.name != "coefficientRollingFriction"));
        let s = Scene::parse(Path::new("s.toml"), "[material]\nrolling_friction = 0.1\n[wall]\nrolling_friction = 0.2\n[cohesion]\nmodel = \"sjkr2\"\ncohesion_energy_density = 1000\n").unwrap();
        assert_eq!(contact_keywords(&s), "model hertz tangential history cohesion sjkr2 rolling_friction epsd2");
        let p = properties_for_types(&s, 2).unwrap();
        let r = p.iter().find(|p| p.name == "coefficientRollingFriction").unwrap();
        assert_eq!(r.numbers, vec![0.1, 0.2, 0.2, 0.2]);
        let cdt = Scene::parse(Path::new("s.toml"), "[material]\nrolling_friction = 0.1\nrolling_model = \"cdt\"\n").unwrap();
        assert!(contact_keywords(&cdt).ends_with("rolling_friction cdt"));
        let e = Scene::parse(Path::new("s.toml"), "[material]\nrolling_friction = 0.1\n[cohesion]\nmodel = \"sjkr3\"\ncohesion_energy_density = 1000\nbond_number = 1\n").unwrap_err().to_string();
        assert!(e.contains("material.rolling_friction") && e.contains("`none` and `sjkr2` only"), "{e}");
    }

    #[test]
    fn two_types_for_an_exported_material() {
        let s = Scene::parse(Path::new("s.toml"), "[material]\nfriction = 0.1\nyoung_pa = 2e7\n[wall]\nfriction = 0.3\nyoung_pa = 2e11\n").unwrap();
        let p = properties_for_types(&s, 2).unwrap();
        assert_eq!(p[0].values, "peratomtype 2e7 2e11");
        assert_eq!(p[3].values, "peratomtypepair 2 1e-1 3e-1 3e-1 3e-1");
        assert_eq!((p[3].style, p[3].numbers.clone()), ("peratomtypepair", vec![0.1, 0.3, 0.3, 0.3]));
    }
}
