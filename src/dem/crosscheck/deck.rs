//! The LIGGGHTS deck of a scenario, rendered with tera from
//! `templates/crosscheck/scenario.lmp.tera`.

use serde::Serialize;

use super::{CrosscheckError, Scenario, WallSpec};
use crate::dem::Vec3;
use crate::dem::contact::sphere_triangle::Triangle;
use crate::dem::model::cohesion::PropertyKind;

/// The deck template, compiled into the binary.
pub const TEMPLATE: &str = include_str!("../../../templates/crosscheck/scenario.lmp.tera");
/// File names in the scenario's directory.
pub const DECK_FILE: &str = "in.crosscheck";
pub const DUMP_FILE: &str = "forces.dump";
/// The native run's frames, written beside LIGGGHTS' dump.
pub const NATIVE_DUMP_FILE: &str = "native.dump";

/// A number in shortest round-trip form (`{:e}`), so LIGGGHTS reads the
/// same `f64` the native engine uses.
pub fn num(v: f64) -> String {
    format!("{v:e}")
}

#[derive(Serialize)]
struct Atom {
    x: String,
    y: String,
    z: String,
    diameter: String,
    density: String,
    vx: String,
    vy: String,
    vz: String,
    wx: String,
    wy: String,
    wz: String,
}

#[derive(Serialize)]
struct Prop {
    name: &'static str,
    pair: bool,
    pair_value: String,
    wall_value: String,
}

#[derive(Serialize)]
struct Gravity {
    magnitude: String,
    x: String,
    y: String,
    z: String,
}

#[derive(Serialize)]
struct Force {
    id: usize,
    base: [String; 3],
    amplitude: [String; 3],
    angular: String,
}

/// A turning mesh: `move/mesh rotate/variable` of mesh `mesh` (1-based) at `omega` [rad/s].
#[derive(Serialize)]
struct Spin {
    mesh: usize,
    omega: String,
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// The deck and any mesh files: `(file name, text)`.
pub fn render(s: &Scenario) -> Result<Vec<(String, String)>, CrosscheckError> {
    let mut ctx = tera::Context::new();
    ctx.insert("name", &s.name);
    let (lo, hi) = bounding_box(s);
    ctx.insert("box_lo", &lo.map(num));
    ctx.insert("box_hi", &hi.map(num));
    let rmax = s.particles.iter().map(|p| p.radius_m).fold(0.0, f64::max);
    ctx.insert("skin", &num(rmax));
    ctx.insert("young", &num(s.particle.young_pa));
    ctx.insert("young_wall", &num(s.wall.young_pa));
    ctx.insert("poisson", &num(s.particle.poisson));
    ctx.insert("poisson_wall", &num(s.wall.poisson));
    ctx.insert("restitution", &num(s.particle.restitution));
    ctx.insert("restitution_wall", &num(s.wall.restitution));
    ctx.insert("friction", &num(s.particle.friction));
    ctx.insert("friction_wall", &num(s.wall.friction));
    let props: Vec<Prop> = s
        .cohesion
        .properties()
        .into_iter()
        .map(|p| Prop { name: p.name, pair: p.kind == PropertyKind::PerTypePair, pair_value: num(p.value), wall_value: num(p.value) })
        .collect();
    ctx.insert("properties", &props);
    ctx.insert("cohesion", &s.cohesion.keyword());
    let mut settings = String::new();
    if s.limit_force {
        settings += " limitForce on";
    }
    if s.cohesion.tangential_reduce() {
        settings += " tangential_reduce on";
    }
    ctx.insert("settings", &settings);
    ctx.insert("dt", &num(s.dt));
    ctx.insert("contact_distance_factor", &num(s.contact_distance_factor));
    let atoms: Vec<Atom> = s
        .particles
        .iter()
        .map(|p| Atom {
            x: num(p.x.x),
            y: num(p.x.y),
            z: num(p.x.z),
            diameter: num(2.0 * p.radius_m),
            density: num(p.density_kg_m3),
            vx: num(p.v.x),
            vy: num(p.v.y),
            vz: num(p.v.z),
            wx: num(p.omega.x),
            wy: num(p.omega.y),
            wz: num(p.omega.z),
        })
        .collect();
    ctx.insert("atoms", &atoms);
    let mut files = Vec::new();
    let mut meshes = Vec::new();
    let mut walls = Vec::new();
    let mut spins = Vec::new();
    for w in &s.walls {
        match w {
            WallSpec::Plane(p) => walls.push(format!("primitive type 2 {}plane {}", AXES[p.axis], num(p.offset_m))),
            WallSpec::Cylinder(c) => walls.push(format!(
                "primitive type 2 {}cylinder {} {} {}",
                AXES[c.axis],
                num(c.radius_m),
                num(c.centre_m[0]),
                num(c.centre_m[1])
            )),
            WallSpec::Mesh(m) => {
                let file = format!("mesh{}.stl", meshes.len() + 1);
                files.push((file.clone(), stl(&m.triangles)));
                meshes.push(file);
                walls.push(format!("mesh n_meshes 1 meshes mesh{}", meshes.len()));
                if m.omega_rad_s != 0.0 {
                    spins.push(Spin { mesh: meshes.len(), omega: num(m.omega_rad_s) });
                }
            }
        }
    }
    ctx.insert("meshes", &meshes);
    ctx.insert("walls", &walls);
    ctx.insert("spins", &spins);
    let g = s.gravity.norm();
    let gravity = (g > 0.0).then(|| Gravity {
        magnitude: num(g),
        x: num(s.gravity.x / g),
        y: num(s.gravity.y / g),
        z: num(s.gravity.z / g),
    });
    ctx.insert("gravity", &gravity);
    let forces: Vec<Force> = s
        .forces
        .iter()
        .map(|f| Force {
            id: f.particle + 1,
            base: [num(f.base_n.x), num(f.base_n.y), num(f.base_n.z)],
            amplitude: [num(f.amplitude_n.x), num(f.amplitude_n.y), num(f.amplitude_n.z)],
            angular: num(f.angular_per_step),
        })
        .collect();
    ctx.insert("forces", &forces);
    ctx.insert("dump", DUMP_FILE);
    ctx.insert("steps", &s.steps);
    let deck = tera::Tera::one_off(TEMPLATE, &ctx, false)
        .map_err(|e| CrosscheckError::Template { scenario: s.name.clone(), message: format!("{e:?}") })?;
    files.insert(0, (DECK_FILE.to_string(), deck));
    Ok(files)
}

/// A box around everything that may move or touch: particles, planes and
/// cylinders, with a margin of 5 mm.
fn bounding_box(s: &Scenario) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut take = |v: Vec3| {
        for k in 0..3 {
            lo[k] = lo[k].min(v.get(k));
            hi[k] = hi[k].max(v.get(k));
        }
    };
    for p in &s.particles {
        take(p.x);
    }
    for w in &s.walls {
        match w {
            WallSpec::Plane(p) => {
                let mut v = s.particles[0].x;
                v.set(p.axis, p.offset_m);
                take(v);
            }
            WallSpec::Cylinder(c) => {
                let (a1, a2) = ((c.axis + 1) % 3, (c.axis + 2) % 3);
                for sign in [-1.0, 1.0] {
                    let mut v = s.particles[0].x;
                    v.set(a1, c.centre_m[0] + sign * c.radius_m);
                    v.set(a2, c.centre_m[1] + sign * c.radius_m);
                    take(v);
                }
            }
            WallSpec::Mesh(m) => m.triangles.iter().flat_map(|t| t.corners).for_each(&mut take),
        }
    }
    let margin = 5e-3;
    (lo.map(|v| v - margin), hi.map(|v| v + margin))
}

/// An ASCII STL of `triangles`.
fn stl(triangles: &[Triangle]) -> String {
    let v = |p: Vec3| format!("      vertex {} {} {}\n", num(p.x), num(p.y), num(p.z));
    let mut text = String::from("solid crosscheck\n");
    for t in triangles {
        let [a, b, c] = t.corners;
        let n = (b - a).cross(c - a);
        let n = n * (1.0 / n.norm());
        text += &format!("  facet normal {} {} {}\n    outer loop\n{}{}{}    endloop\n  endfacet\n", num(n.x), num(n.y), num(n.z), v(a), v(b), v(c));
    }
    text + "endsolid crosscheck\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for v in [0.1, 1e-4, 6.450736915371042e-9, 1.0 / 3.0, -3.0, 0.0] {
            assert_eq!(num(v).parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn every_scenario_renders() {
        for s in super::super::scenarios::all() {
            let files = render(&s).unwrap();
            let deck = &files[0].1;
            assert!(deck.contains("pair_style gran model hertz tangential history"), "{}", s.name);
            assert!(deck.contains(&format!("run {}", s.steps)));
            assert_eq!(deck.matches("create_atoms 1 single").count(), s.particles.len());
            if let Some(k) = s.cohesion.keyword() {
                assert!(deck.contains(&format!("cohesion {k}")), "{}", s.name);
            }
        }
    }
}
