//! The scripted cross-check scenarios. Each name holds the model keyword
//! and the kind (impact, oblique, wall, cluster). Time steps are chosen so
//! that the first 1 000 steps contain the whole event (a contact lasts a
//! few hundred steps).

use super::{CohesionChoice, ContactMaterial, Scenario, WallSpec};
use crate::dem::Vec3;
use crate::dem::contact::sphere_cylinder::Cylinder;
use crate::dem::contact::sphere_plane::Plane;
use crate::dem::contact::sphere_triangle::Triangle;
use crate::dem::model::cohesion::{Hsf, Hvdw, Sjkr2, Sjkr3, SjkrHys};
use crate::dem::particles::ParticleInit;
use crate::dem::system::AddedForce;

/// Particle radius [m] and density [kg/m³] of most scenarios (200 µm lactose-like).
const R: f64 = 1e-4;
const RHO: f64 = 1540.0;
const G: Vec3 = Vec3::new(0.0, 0.0, -9.81);

fn material(restitution: f64, friction: f64) -> ContactMaterial {
    ContactMaterial { young_pa: 2.5e7, poisson: 0.3, restitution, friction }
}

fn particle(x: Vec3, v: Vec3, omega: Vec3, radius_m: f64) -> ParticleInit {
    ParticleInit { x, v, omega, radius_m, density_kg_m3: RHO }
}

fn unit(v: Vec3) -> Vec3 {
    v * (1.0 / v.norm())
}

fn base(name: String, about: &'static str, cohesion: CohesionChoice, dt: f64) -> Scenario {
    Scenario {
        name,
        about,
        cohesion,
        particle: material(0.5, 0.3),
        wall: material(0.5, 0.3),
        particles: Vec::new(),
        walls: Vec::new(),
        gravity: Vec3::ZERO,
        forces: Vec::new(),
        dt,
        steps: 1000,
        limit_force: false,
        contact_distance_factor: super::CONTACT_DISTANCE_FACTOR,
    }
}

/// Two spheres (radii r1, r2) approaching head-on along a skew axis at
/// relative normal speed `vn` and tangential speed `vt` [m/s], touching
/// after about 20 steps.
fn pair(s: &mut Scenario, r1: f64, r2: f64, vn: f64, vt: f64, spin: bool) {
    let n = unit(Vec3::new(1.0, 2.0, 2.0));
    let t = unit(Vec3::new(2.0, -1.0, 0.0));
    let gap = vn * 20.0 * s.dt;
    let x2 = n * (r1 + r2 + gap);
    let (w1, w2) = if spin { (Vec3::new(0.0, 0.0, 300.0), Vec3::new(100.0, -50.0, 0.0)) } else { (Vec3::ZERO, Vec3::ZERO) };
    s.particles.push(particle(Vec3::ZERO, n * (0.5 * vn) + t * (0.5 * vt), w1, r1));
    s.particles.push(particle(x2, n * (-0.5 * vn) - t * (0.5 * vt), w2, r2));
}

fn impacts(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    let m = cohesion.name();
    let speeds: &[(f64, f64, &str)] =
        if cohesion == CohesionChoice::None { &[(0.1, 3e-8, "0.1"), (1.0, 2e-8, "1"), (3.0, 2e-8, "3")] } else { &[(0.3, 2e-8, "0.3")] };
    for &(v, dt, label) in speeds {
        let mut s = base(format!("{m}_impact_pair_{label}ms"), "normal impact of two spheres (radii 100 and 70 µm)", cohesion, dt);
        pair(&mut s, R, 0.7 * R, v, 0.0, false);
        out.push(s);
    }
}

fn obliques(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    let m = cohesion.name();
    let mut s = base(format!("{m}_oblique_pair_sliding"), "oblique impact, μ = 0.1, tangential 1 m/s: slides", cohesion, 2e-8);
    s.particle.friction = 0.1;
    pair(&mut s, R, 0.8 * R, 0.5, 1.0, true);
    out.push(s);
    if cohesion == CohesionChoice::None {
        let mut s = base(format!("{m}_oblique_pair_sticking"), "oblique impact, μ = 0.5, tangential 0.02 m/s: sticks", cohesion, 2e-8);
        s.particle.friction = 0.5;
        pair(&mut s, R, 0.8 * R, 0.5, 0.02, true);
        out.push(s);
    }
}

fn plane_wall(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    let m = cohesion.name();
    let dt = 2.5e-8;
    let mut s = base(format!("{m}_wall_plane_impact"), "sphere hits the plane z = 0 obliquely with spin, under gravity", cohesion, dt);
    s.gravity = G;
    s.walls.push(WallSpec::Plane(Plane::new(2, 0.0)));
    s.particles.push(particle(Vec3::new(1e-4, -2e-4, R + 0.5 * 20.0 * dt), Vec3::new(0.3, 0.1, -0.5), Vec3::new(0.0, 50.0, 20.0), R));
    out.push(s);
}

fn cylinder_wall(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    let m = cohesion.name();
    let dt = 2.5e-8;
    let mut s = base(format!("{m}_wall_cylinder_impact"), "sphere hits the inside of a vessel wall (zcylinder R = 1 mm)", cohesion, dt);
    s.gravity = G;
    let radial = unit(Vec3::new(3f64.sqrt(), 1.0, 0.0));
    let tangent = Vec3::new(-radial.y, radial.x, 0.0);
    s.walls.push(WallSpec::Cylinder(Cylinder::new(2, 1e-3, [0.0, 0.0]).expect("valid cylinder")));
    let x = radial * (1e-3 - R - 0.5 * 20.0 * dt);
    s.particles.push(particle(x, radial * 0.5 + tangent * 0.3 + Vec3::new(0.0, 0.0, -0.1), Vec3::new(10.0, 0.0, 40.0), R));
    out.push(s);
}

/// Oblique pair impact and oblique plane impact with `tangential_reduce on`
/// and `limitForce on`, so the cohesion force lowers the Coulomb limit and
/// tensile normal forces are clamped.
fn reduced(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    let m = cohesion.name();
    let c = cohesion.with_tangential_reduce(true);
    let mut s = base(format!("{m}_oblique_pair_reduce_limit"), "oblique impact, tangential_reduce on, limitForce on", c, 2e-8);
    s.limit_force = true;
    pair(&mut s, R, 0.8 * R, 0.3, 0.3, true);
    out.push(s);
    let dt = 2.5e-8;
    let mut s = base(format!("{m}_wall_plane_reduce_limit"), "oblique plane impact, tangential_reduce on, limitForce on", c, dt);
    s.limit_force = true;
    s.gravity = G;
    s.walls.push(WallSpec::Plane(Plane::new(2, 0.0)));
    s.particles.push(particle(Vec3::new(0.0, 0.0, R + 0.3 * 20.0 * dt), Vec3::new(0.2, 0.0, -0.3), Vec3::new(0.0, -80.0, 0.0), R));
    out.push(s);
}

/// The stage decks' walls and bed with `tangential_reduce on` (and
/// `limitForce` off, as the decks have it): the cylinder impact, the
/// turning disc mesh, and the settling cluster at the decks'
/// `contact_distance_factor` 1. The reduction lowers the Coulomb limit by
/// the cohesion force; the plane and pair scenarios above check it alone.
fn reduced_as_the_decks(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    let c = cohesion.with_tangential_reduce(true);
    let mut walls = Vec::new();
    cylinder_wall(c, &mut walls);
    rolling_across_a_seam(c, "turning_disc_seam", 50.0, Crossing::Outward, &mut walls);
    let mut cluster = cluster_of(c, format!("{}_cluster_settle", c.name()), "10 touching spheres settling in a cylinder on a floor");
    cluster.contact_distance_factor = 1.0;
    walls.push(cluster);
    for mut s in walls {
        s.name += "_reduce";
        out.push(s);
    }
}

/// A particle resting on the plane z = 0 driven by F_z(n) = -F0 (offset + amplitude cos(2π cycles n / 1000)).
fn loaded_on_plane(cohesion: CohesionChoice, kind: &str, about: &'static str, f0: f64, offset: f64, amplitude: f64, cycles: f64) -> Scenario {
    let m = cohesion.name();
    let mut s = base(format!("{m}_wall_plane_{kind}"), about, cohesion, 5e-7);
    s.particle.restitution = 0.3;
    s.wall.restitution = 0.3;
    s.gravity = G;
    s.walls.push(WallSpec::Plane(Plane::new(2, 0.0)));
    s.particles.push(particle(Vec3::new(0.0, 0.0, R - 1e-8), Vec3::ZERO, Vec3::ZERO, R));
    s.forces.push(AddedForce {
        particle: 0,
        base_n: Vec3::new(0.0, 0.0, -f0 * offset),
        amplitude_n: Vec3::new(0.0, 0.0, -f0 * amplitude),
        angular_per_step: 2.0 * std::f64::consts::PI * cycles / 1000.0,
    });
    s
}

fn load_cycles(cohesion: CohesionChoice, f0: f64, out: &mut Vec<Scenario>) {
    out.push(loaded_on_plane(cohesion, "load_unload", "load → unload → reload twice on a plane, never detaching", f0, 0.6, 0.5, 2.0));
    out.push(loaded_on_plane(cohesion, "pulloff", "press, pull off past the cohesion force, fall back and reload", f0, 0.6, 1.0, 1.0));
}

/// Nine spheres in a 3×3 square touching each other, the floor and a
/// cylinder, and one on top in a hollow; radii and velocities slightly perturbed.
fn cluster(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    out.push(cluster_of(cohesion, format!("{}_cluster_settle", cohesion.name()), "10 touching spheres settling under gravity in a cylinder on a floor"));
}

/// The cluster at LIGGGHTS' default `contact_distance_factor` 1, the
/// stage decks' setting: pairs that separate keep their springs while
/// listed and take them up again when they touch again.
fn cluster_keeping_springs(out: &mut Vec<Scenario>) {
    let mut s = cluster_of(CohesionChoice::None, "none_cluster_settle_springs_kept".into(), "the settling cluster at contact_distance_factor 1: separated pairs keep their springs");
    s.contact_distance_factor = 1.0;
    out.push(s);
}

fn cluster_of(cohesion: CohesionChoice, name: String, about: &'static str) -> Scenario {
    let mut s = base(name, about, cohesion, 5e-7);
    s.gravity = G;
    let overlap = 1e-7;
    let spacing = 2.0 * R - overlap;
    let mut k = 0.0f64;
    let mut push = |s: &mut Scenario, x: Vec3| {
        k += 1.0;
        let r = R * (1.0 + 5e-4 * (k * 1.7).sin());
        let v = Vec3::new((k * 2.3).sin(), (k * 3.1).cos(), (k * 0.7).sin()) * 0.02;
        s.particles.push(particle(x, v, Vec3::new(0.0, 0.0, 10.0 * (k * 1.3).cos()), r));
    };
    for i in -1..=1 {
        for j in -1..=1 {
            push(&mut s, Vec3::new(i as f64 * spacing, j as f64 * spacing, R - 0.5 * overlap));
        }
    }
    push(&mut s, Vec3::new(0.5 * spacing, 0.5 * spacing, R - 0.5 * overlap + spacing / 2f64.sqrt()));
    s.walls.push(WallSpec::Plane(Plane::new(2, 0.0)));
    let corner = (2.0f64).sqrt() * spacing + R;
    s.walls.push(WallSpec::Cylinder(Cylinder::new(2, corner - 0.5 * overlap, [0.0, 0.0]).expect("valid cylinder")));
    s
}

/// A sphere falling onto one triangle (mesh) at its face, an edge or a corner.
fn triangles(out: &mut Vec<Scenario>) {
    let t = Triangle::new(Vec3::new(-1e-3, -1e-3, 0.0), Vec3::new(1e-3, -1e-3, 0.0), Vec3::new(0.0, 1e-3, 0.0)).expect("valid triangle");
    let dt = 2.5e-8;
    let cases = [
        ("face", Vec3::new(1e-4, 0.0, 0.0), "sphere hits a mesh triangle on its face"),
        ("edge", Vec3::new(0.0, -1e-3 - 0.5 * R, 0.0), "sphere hits a mesh triangle on an edge"),
        ("vertex", Vec3::new(0.0, 1e-3 + 0.5 * R, 0.0), "sphere hits a mesh triangle on a corner"),
    ];
    for (kind, xy, about) in cases {
        let mut s = base(format!("none_wall_triangle_{kind}"), about, CohesionChoice::None, dt);
        s.gravity = G;
        s.walls.push(WallSpec::mesh(vec![t]));
        // Start where the sphere is 10 steps of fall (0.5 m/s) from touching.
        let d_lateral = (xy.y.abs() - 1e-3).max(0.0);
        let touch_z = (R * R - d_lateral * d_lateral).sqrt();
        s.particles.push(particle(Vec3::new(xy.x, xy.y, touch_z + 0.5 * 20.0 * dt), Vec3::new(0.1, 0.05, -0.5), Vec3::new(0.0, 30.0, 0.0), R));
        out.push(s);
    }
}

/// A sphere falling beside the obtuse corner of a triangle, where that
/// corner's barycentric region holds points nearer an edge: LIGGGHTS takes
/// the distance to the corner there, except at corner 2, where it projects
/// onto the edges ([`crate::dem::mesh`]). The corner is obtuse (147°:
/// edges along (±1, −0.3)), and the sphere centre lies 60 µm from it at 30°
/// above the x axis, in the corner's barycentric region, 43.7 µm in the
/// plane from the edge towards (1, −0.3).
fn obtuse_corners(out: &mut Vec<Scenario>) {
    let (apex, left, right) = (Vec3::ZERO, Vec3::new(-1e-3, -0.3e-3, 0.0), Vec3::new(1e-3, -0.3e-3, 0.0));
    let dt = 2.5e-8;
    for (kind, corners) in [("corner0", [apex, right, left]), ("corner2", [right, left, apex])] {
        let mut s = base(format!("none_wall_triangle_obtuse_{kind}"), "sphere falls beside a triangle's obtuse corner, nearer an edge", CohesionChoice::None, dt);
        s.gravity = G;
        s.walls.push(WallSpec::mesh(vec![Triangle::new(corners[0], corners[1], corners[2]).expect("a proper triangle")]));
        let a = std::f64::consts::PI / 6.0;
        let xy = Vec3::new(a.cos(), a.sin(), 0.0) * 6e-5;
        // 10 steps of fall (0.5 m/s) above touching the corner.
        let touch_z = (R * R - xy.norm2()).sqrt();
        s.particles.push(particle(xy + Vec3::new(0.0, 0.0, touch_z + 0.5 * 20.0 * dt), Vec3::new(0.05, 0.02, -0.5), Vec3::new(0.0, 30.0, 0.0), R));
        out.push(s);
    }
}

/// How a sphere crosses the ring-2 chord of the disc mesh in
/// [`rolling_across_a_seam`].
#[derive(Clone, Copy)]
enum Crossing {
    /// Outward at 0.1 m/s from 4 µm inside the chord, into a triangle of
    /// higher index: 1e-8 m per step, so no step falls within LIGGGHTS'
    /// face tolerance of both triangles.
    Outward,
    /// Inward at 0.01 m/s from 0.3 µm outside the chord, into a triangle of
    /// lower index: 1e-9 m per step, so several steps fall within the face
    /// tolerance of both triangles.
    Inward,
}

/// A sphere rolling across a seam of a flat disc mesh (the wall-friction
/// disc's fan of three rings, 1 mm across), pressed on it with 1e-5 N and
/// pushed along by 1e-6 N: the contact sticks (the friction it needs,
/// 2/7 of the push, is a tenth of μF_n) while its point crosses between a
/// ring-2 and a ring-3 triangle after about 300–400 steps, so the
/// tangential spring is handed from one triangle to the other loaded. On a
/// turning disc (`omega_rad_s`) the sphere starts carried with the disc;
/// LIGGGHTS moves the mesh after the particles' drift, as the stage decks
/// do.
fn rolling_across_a_seam(cohesion: CohesionChoice, kind: &str, omega_rad_s: f64, crossing: Crossing, out: &mut Vec<Scenario>) {
    let m = cohesion.name();
    let about = match (omega_rad_s == 0.0, crossing) {
        (true, Crossing::Outward) => "sphere rolls across a seam of a static disc mesh, its tangential spring loaded",
        (true, Crossing::Inward) => "sphere rolls slowly onto a lower-index triangle of a static disc mesh, spring loaded",
        (false, _) => "sphere carried by a turning disc mesh rolls across one of its seams, spring loaded",
    };
    let mut s = base(format!("{m}_wall_mesh_{kind}"), about, cohesion, 1e-7);
    s.particle.restitution = 0.3;
    s.wall.restitution = 0.3;
    s.gravity = G;
    s.walls.push(disc_mesh(omega_rad_s));
    // Along 15°, the middle of the ring-2 chord from 0° to 30° (radius 2/3
    // mm), whose distance from the centre is (2/3 mm) cos 15° = 0.6440 mm.
    let angle = std::f64::consts::PI / 12.0;
    let chord = 2e-3 / 3.0 * angle.cos();
    let radial = Vec3::new(angle.cos(), angle.sin(), 0.0);
    let (r0, rolling) = match crossing {
        Crossing::Outward => (6.40e-4, 0.1),
        Crossing::Inward => (chord + 3e-7, -0.01),
    };
    let across = Vec3::new(-radial.y, radial.x, 0.0);
    let x = radial * r0 + Vec3::new(0.0, 0.0, R - 1.4e-7);
    let carried = Vec3::new(-omega_rad_s * x.y, omega_rad_s * x.x, 0.0);
    s.particles.push(particle(x, carried + radial * rolling, across * (rolling / R), R));
    let push = radial * (1e-6 * rolling.signum());
    s.forces.push(AddedForce { particle: 0, base_n: push + Vec3::new(0.0, 0.0, -1e-5), amplitude_n: Vec3::ZERO, angular_per_step: 0.0 });
    out.push(s);
}

/// The wall-friction disc's mesh (a fan of three rings, 1 mm across) in
/// the plane z = 0, turning about z at `omega_rad_s`.
fn disc_mesh(omega_rad_s: f64) -> WallSpec {
    let v = |p: [f64; 3]| Vec3::new(p[0], p[1], p[2]);
    let triangles = crate::deck::mesh::disc(1e-3, 0.0, 3, true)
        .into_iter()
        .map(|t| Triangle::new(v(t[0]), v(t[1]), v(t[2])).expect("a proper triangle"))
        .collect();
    WallSpec::Mesh(super::MeshWall { triangles, omega_rad_s })
}

/// A sphere at rest set on the disc mesh turning at 50 rad/s (0.03 m/s
/// under it), pressed on with 1.5e-7 N, about the cohesion force, so the
/// contact slides at the Coulomb limit that `tangential_reduce` lowers,
/// through net normal forces of both signs.
fn sliding_on_a_turning_disc(cohesion: CohesionChoice, out: &mut Vec<Scenario>) {
    let c = cohesion.with_tangential_reduce(true);
    let mut s = base(format!("{}_wall_mesh_turning_disc_slide_reduce", c.name()), "sphere set at rest on a turning disc mesh slides, tangential_reduce on", c, 1e-7);
    s.particle.restitution = 0.3;
    s.wall.restitution = 0.3;
    s.gravity = G;
    s.walls.push(disc_mesh(50.0));
    let x = Vec3::new(6e-4, 1e-4, R - 5e-8);
    s.particles.push(particle(x, Vec3::ZERO, Vec3::ZERO, R));
    s.forces.push(AddedForce { particle: 0, base_n: Vec3::new(0.0, 0.0, -1.5e-7), amplitude_n: Vec3::ZERO, angular_per_step: 0.0 });
    out.push(s);
}

/// Whether the fold of [`across_a_fold`] rises to a ridge or sinks to a valley.
#[derive(Clone, Copy)]
enum Fold {
    Ridge,
    Valley,
}

/// A sphere rolling at 0.1 m/s, pressed on with 1e-5 N, across the fold
/// x = 0 between two triangles (1 mm across) tilted 3° from the plane
/// z = 0, as the twisted blade and the head are folded between their
/// triangles. The triangles are not coplanar, so the fold edge is active on
/// the triangle of higher index only ([`crate::dem::mesh`]). Over the
/// ridge the sphere touches the first triangle's face and the second's
/// edge at once until its centre passes x = −R sin 3° = −5.2 µm (step
/// 282), then the second triangle alone, at its edge. In the valley it
/// touches the first face, then both faces (steps 652–932, |x| within
/// about 1.5 µm), then the second.
fn across_a_fold(cohesion: CohesionChoice, fold: Fold, out: &mut Vec<Scenario>) {
    let (kind, about, sign) = match fold {
        Fold::Ridge => ("ridge", "sphere rolls over a 3° ridge between two mesh triangles, through their shared edge", 1.0),
        Fold::Valley => ("valley", "sphere rolls through a 3° valley between two mesh triangles, touching both", -1.0),
    };
    let reduce = if cohesion.tangential_reduce() { "_reduce" } else { "" };
    let mut s = base(format!("{}_wall_mesh_fold_{kind}{reduce}", cohesion.name()), about, cohesion, 1e-7);
    s.particle.restitution = 0.3;
    s.wall.restitution = 0.3;
    let tilt = 3f64.to_radians();
    let drop = -sign * 1e-3 * tilt.tan();
    let (y0, y1) = (Vec3::new(0.0, -1e-3, 0.0), Vec3::new(0.0, 1e-3, 0.0));
    let left = Triangle::new(y0, y1, Vec3::new(-1e-3, 0.0, drop)).expect("a proper triangle");
    let right = Triangle::new(y1, y0, Vec3::new(1e-3, 0.0, drop)).expect("a proper triangle");
    s.walls.push(WallSpec::mesh(vec![left, right]));
    // On the left face, 8 µm (of the centre's x) before the fold, sunk by
    // the static Hertz overlap under 1e-5 N (0.14 µm).
    let normal = Vec3::new(-sign * tilt.sin(), 0.0, tilt.cos());
    let x_c = -8e-6;
    let foot = Vec3::new(x_c + (R - 1.4e-7) * sign * tilt.sin(), 0.0, 0.0);
    let foot = Vec3::new(foot.x, 0.0, foot.x * sign * tilt.tan());
    let along = Vec3::new(tilt.cos(), 0.0, sign * tilt.sin());
    s.particles.push(particle(foot + normal * (R - 1.4e-7), along * 0.1, Vec3::new(0.0, 0.1 / R, 0.0), R));
    s.forces.push(AddedForce { particle: 0, base_n: Vec3::new(0.0, 0.0, -1e-5), amplitude_n: Vec3::ZERO, angular_per_step: 0.0 });
    out.push(s);
}

/// Every scenario, in a fixed order.
pub fn all() -> Vec<Scenario> {
    let mut out = Vec::new();
    let none = CohesionChoice::None;
    impacts(none, &mut out);
    obliques(none, &mut out);
    plane_wall(none, &mut out);
    cylinder_wall(none, &mut out);
    cluster(none, &mut out);
    cluster_keeping_springs(&mut out);
    triangles(&mut out);
    obtuse_corners(&mut out);
    rolling_across_a_seam(none, "rolling_seam", 0.0, Crossing::Outward, &mut out);
    rolling_across_a_seam(none, "rolling_seam_inward", 0.0, Crossing::Inward, &mut out);
    rolling_across_a_seam(none, "turning_disc_seam", 50.0, Crossing::Outward, &mut out);
    across_a_fold(none, Fold::Ridge, &mut out);
    across_a_fold(none, Fold::Valley, &mut out);

    let sjkr2 = CohesionChoice::Sjkr2(Sjkr2::new(9e4).expect("valid"));
    impacts(sjkr2, &mut out);
    obliques(sjkr2, &mut out);
    plane_wall(sjkr2, &mut out);
    cylinder_wall(sjkr2, &mut out);
    load_cycles(sjkr2, 1e-5, &mut out);
    cluster(sjkr2, &mut out);
    reduced(sjkr2, &mut out);
    reduced_as_the_decks(sjkr2, &mut out);
    sliding_on_a_turning_disc(sjkr2, &mut out);
    across_a_fold(sjkr2.with_tangential_reduce(true), Fold::Ridge, &mut out);
    rolling_across_a_seam(sjkr2, "turning_disc_seam", 50.0, Crossing::Outward, &mut out);

    let plugins = [
        (CohesionChoice::Sjkr3(Sjkr3::new(1e4, 100.0).expect("valid")), 5e-5),
        (CohesionChoice::SjkrHys(SjkrHys::new(5e4, 100.0, 0.6).expect("valid")), 5e-5),
        (CohesionChoice::Hvdw(Hvdw::new(100.0, 2e4).expect("valid")), 1e-4),
        (CohesionChoice::Hsf(Hsf::new(100.0, 1000.0).expect("valid")), 2e-4),
    ];
    for (c, f0) in plugins {
        impacts(c, &mut out);
        load_cycles(c, f0, &mut out);
        cluster(c, &mut out);
        reduced(c, &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_model_and_kind_and_are_unique() {
        let all = all();
        let mut names: Vec<&str> = all.iter().map(|s| s.name.as_str()).collect();
        for s in &all {
            assert!(s.name.starts_with(s.cohesion.name()), "{}", s.name);
            assert!(["impact", "oblique", "wall", "cluster"].iter().any(|k| s.name.contains(k)), "{}", s.name);
        }
        names.sort();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n);
    }
}

#[cfg(test)]
mod regime_tests {
    use super::*;
    use crate::dem::crosscheck::native;
    use crate::dem::system::{ContactPartner, ContactSample};

    /// The contact-steps of a run with a normal force, after the set-up pass.
    fn loaded_samples(run: &native::NativeRun) -> Vec<&ContactSample> {
        run.contacts.iter().skip(1).flatten().filter(|c| c.force_n != 0.0).collect()
    }

    /// Whether contact `c` slides: |F_t| = μ|F_n| to `rel` of |F_n|.
    fn at_limit(c: &ContactSample, mu: f64, rel: f64) -> bool {
        (c.tangential.norm() - mu * c.force_n.abs()).abs() <= rel * c.force_n.abs()
    }

    /// Fraction of contact-steps at the Coulomb limit |F_t| = μ|F_n|.
    fn sliding_fraction(name: &str, mu: f64) -> f64 {
        let s = all().into_iter().find(|s| s.name == name).expect("scenario exists");
        let run = native::run(&s).unwrap();
        let samples = loaded_samples(&run);
        assert!(samples.len() > 100, "{name}: only {} contact steps", samples.len());
        let sliding = samples.iter().filter(|c| at_limit(c, mu, 1e-12)).count();
        sliding as f64 / samples.len() as f64
    }

    #[test]
    fn sliding_scenario_slides_and_sticking_scenario_sticks() {
        let slide = sliding_fraction("none_oblique_pair_sliding", 0.1);
        let stick = sliding_fraction("none_oblique_pair_sticking", 0.5);
        assert!(slide > 0.9, "sliding fraction {slide}");
        assert!(stick < 0.2, "sliding fraction {stick}");
    }

    /// The seam scenarios check the hand-over of a loaded spring only if
    /// the contact moves to another triangle within the compared steps
    /// while it sticks with a tangential force well above what a spring
    /// restarted at the seam would carry. The inward one checks LIGGGHTS'
    /// double contact only if some steps count both triangles.
    #[test]
    fn seam_scenarios_hand_a_loaded_sticking_spring_to_another_triangle() {
        let seams: Vec<Scenario> = all().into_iter().filter(|s| s.name.contains("_seam")).collect();
        assert_eq!(seams.len(), 5);
        for s in seams {
            let run = native::run(&s).unwrap();
            let steps = &run.contacts[..1001];
            let doubled = steps.iter().filter(|c| c.len() == 2).count();
            assert!(steps.iter().all(|c| !c.is_empty() && c.len() <= 2), "{}: one or two contacts at every step", s.name);
            let on: Vec<(usize, f64, f64)> = steps
                .iter()
                .map(|c| {
                    let ContactPartner::Wall(_, t) = c[0].partner else { panic!("a wall contact") };
                    (t, c[0].tangential.norm(), c[0].force_n.abs())
                })
                .collect();
            let first = (1..on.len()).find(|&k| steps[k].len() == 2 || on[k].0 != on[k - 1].0).expect("the contact moves");
            // Rolling under the push P needs the friction 2P/7 (I = 2mR²/5); a
            // spring restarted at the seam would carry k_t |v_t| dt, orders less.
            let (_, ft, fnorm) = on[first - 1];
            let rolling = 2.0 / 7.0 * s.forces[0].base_n.x.hypot(s.forces[0].base_n.y);
            let mu_fn = s.wall.friction * fnorm;
            assert!((ft / rolling - 1.0).abs() < 0.2 && ft < 0.5 * mu_fn, "{}: |F_t| = {ft:e} N, rolling needs {rolling:e} N, μF_n = {mu_fn:e} N", s.name);
            assert!(first > 200 && first < 500, "{}: crosses at step {first}", s.name);
            if s.name.contains("inward") {
                assert!(doubled >= 2, "{}: {doubled} steps count both triangles", s.name);
            } else {
                assert_eq!(doubled, 0, "{}", s.name);
            }
        }
    }

    /// The obtuse-corner scenarios check LIGGGHTS' corner rule only if the
    /// sphere touches where the corner and the nearest edge are at
    /// different distances: at corner 0 the contact is with the corner
    /// (LIGGGHTS' distance to the node), at corner 2 with the edge.
    #[test]
    fn obtuse_corner_scenarios_touch_the_corner_or_the_edge_as_liggghts_does() {
        for (kind, to_corner) in [("corner0", true), ("corner2", false)] {
            let s = all().into_iter().find(|s| s.name == format!("none_wall_triangle_obtuse_{kind}")).unwrap();
            let run = native::run(&s).unwrap();
            let WallSpec::Mesh(m) = &s.walls[0] else { panic!("a mesh") };
            let t = m.triangles[0];
            let apex = if to_corner { t.corners[0] } else { t.corners[2] };
            let edge_end = if to_corner { t.corners[1] } else { t.corners[0] };
            let e = (edge_end - apex) * (1.0 / (edge_end - apex).norm());
            let mut touched = 0;
            for (frame, contacts) in run.frames.iter().zip(&run.contacts) {
                let Some(c) = contacts.first() else { continue };
                let x = frame.atoms[0].x;
                let (corner, edge) = ((x - apex).norm(), ((x - apex) - e * (x - apex).dot(e)).norm());
                assert!(corner > 1.05 * edge, "{kind}: corner {corner:e} m, edge {edge:e} m");
                let want = if to_corner { corner } else { edge };
                assert!((c.r / want - 1.0).abs() < 1e-12, "{kind}: contact at {:e} m, the {} at {want:e} m", c.r, if to_corner { "corner" } else { "edge" });
                touched += 1;
            }
            assert!(touched > 100, "{kind}: {touched} steps in contact");
        }
    }

    /// The reduced-limit scenarios check `tangential_reduce` only where
    /// contacts slide at μ|F_n + F_coh|, some of them with a net tensile
    /// normal force (LIGGGHTS takes its magnitude).
    #[test]
    fn reduced_scenarios_slide_at_the_reduced_limit_through_both_signs() {
        for name in ["sjkr2_wall_cylinder_impact_reduce", "sjkr2_cluster_settle_reduce", "sjkr2_wall_mesh_turning_disc_slide_reduce"] {
            let s = all().into_iter().find(|s| s.name == name).unwrap();
            assert!(s.cohesion.tangential_reduce() && !s.limit_force, "{name}");
            let run = native::run(&s).unwrap();
            let samples = loaded_samples(&run);
            let mu = |c: &ContactSample| match c.partner {
                ContactPartner::Particle(_) => s.particle.friction,
                ContactPartner::Wall(..) => s.wall.friction,
            };
            let sliding = samples.iter().filter(|c| at_limit(c, mu(c), 1e-9)).count();
            let tensile = samples.iter().filter(|c| c.force_n < 0.0).count();
            assert!(sliding * 5 > samples.len() && tensile * 20 > samples.len(), "{name}: {sliding} at the limit, {tensile} tensile of {}", samples.len());
        }
    }

    /// Over the ridge the sphere touches the first face and the second
    /// triangle's edge at once, then one of them; in the valley one face,
    /// then both.
    #[test]
    fn fold_scenarios_touch_face_and_edge_or_both_faces() {
        for (name, first, later) in [("none_wall_mesh_fold_ridge", 2, 1), ("sjkr2_wall_mesh_fold_ridge_reduce", 2, 1), ("none_wall_mesh_fold_valley", 1, 2)] {
            let s = all().into_iter().find(|s| s.name == name).unwrap();
            let run = native::run(&s).unwrap();
            let counts: Vec<usize> = run.contacts[..1001].iter().map(|c| c.len()).collect();
            let switch = counts.iter().position(|&n| n == later).unwrap_or_else(|| panic!("{name}: never {later} contacts"));
            assert!(counts[..switch].iter().all(|&n| n == first) && switch > 100, "{name}: {first} contacts until step {switch}");
            assert!(counts[switch..].iter().filter(|&&n| n == later).count() > 100, "{name}");
        }
    }

    #[test]
    fn pulloff_scenarios_detach_and_reload() {
        for s in all().into_iter().filter(|s| s.name.contains("pulloff")) {
            let run = native::run(&s).unwrap();
            let touching: Vec<bool> = run.contacts.iter().map(|c| !c.is_empty()).collect();
            let opened = touching.windows(2).filter(|w| w[0] && !w[1]).count();
            let closed = touching.windows(2).filter(|w| !w[0] && w[1]).count();
            assert!(opened >= 1 && closed >= 1, "{}: opened {opened}, closed {closed}", s.name);
        }
    }
}
