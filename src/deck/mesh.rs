//! STL meshes of the moving tools, generated from the scaled geometry.
//!
//! Meshes are coarse on purpose (LIGGGHTS mesh contacts cost per element):
//! a flat disc is a centre fan plus rings, a blade is one rectangle (two
//! triangles). Blades stop at `blade_inner_radius_m`, so no node is shared
//! by many elements (LIGGGHTS refuses an element with more than 5
//! neighbours, which blades meeting at the axis would create).

use std::fmt::Write;

/// A point [m].
pub type Point = [f64; 3];
/// A triangle, counter-clockwise seen from its normal.
pub type Triangle = [Point; 3];

/// A flat disc of radius `radius_m` in the plane z = `z_m`, normal +z or −z.
/// `rings` concentric rings, ring k (1-based) with 6k segments.
pub fn disc(radius_m: f64, z_m: f64, rings: usize, normal_up: bool) -> Vec<Triangle> {
    let rings = rings.max(1);
    let ring = |k: usize| -> Vec<Point> {
        let n = 6 * k;
        let r = radius_m * k as f64 / rings as f64;
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [r * a.cos(), r * a.sin(), z_m]
            })
            .collect()
    };
    let mut tris = Vec::new();
    let centre = [0.0, 0.0, z_m];
    let first = ring(1);
    for i in 0..first.len() {
        tris.push([centre, first[i], first[(i + 1) % first.len()]]);
    }
    for k in 2..=rings {
        let inner = ring(k - 1);
        let outer = ring(k);
        let (m, n) = (inner.len(), outer.len());
        // Merge the two rings by angle: advance whichever ring's next node comes first.
        let (mut a, mut b) = (0usize, 0usize);
        while a < m || b < n {
            let ta = if a < m { (a + 1) as f64 / m as f64 } else { f64::INFINITY };
            let tb = if b < n { (b + 1) as f64 / n as f64 } else { f64::INFINITY };
            if tb <= ta {
                tris.push([inner[a % m], outer[b % n], outer[(b + 1) % n]]);
                b += 1;
            } else {
                tris.push([inner[a % m], outer[b % n], inner[(a + 1) % m]]);
                a += 1;
            }
        }
    }
    if !normal_up {
        for t in &mut tris {
            t.swap(1, 2);
        }
    }
    tris
}

/// The shear head: a plate (disc) at z = `blade_height_m` and `blades`
/// radial blades from r = `inner_radius_m` to `radius_m`, z ∈ [0, blade_height_m],
/// rotated half a blade pitch off the x axis.
pub fn shear_head(radius_m: f64, blade_height_m: f64, blades: usize, inner_radius_m: f64) -> Vec<Triangle> {
    let mut tris = disc(radius_m, blade_height_m, 3, false);
    for k in 0..blades {
        let a = std::f64::consts::TAU * (k as f64 + 0.5) / blades as f64;
        let (c, s) = (a.cos(), a.sin());
        let p0 = [inner_radius_m * c, inner_radius_m * s, 0.0];
        let p1 = [radius_m * c, radius_m * s, 0.0];
        let p2 = [radius_m * c, radius_m * s, blade_height_m];
        let p3 = [inner_radius_m * c, inner_radius_m * s, blade_height_m];
        tris.push([p0, p1, p2]);
        tris.push([p0, p2, p3]);
    }
    tris
}

/// The FT4 conditioning blade: a two-bladed, twisted impeller. Each blade
/// is a strip of a constant-pitch helicoid z = p·(φ − φ_k)/(2π) from
/// r = `hub_radius_m` to `radius_m`, over the axial extent |z| ≤
/// `height_m`/2 (the same angular span Δφ = 2π·height/p at every radius,
/// so the chord grows towards the tip), with pitch p = 2π·R·tan β from the
/// blade angle β at the tip (`tip_angle_deg`, measured from the
/// horizontal): steeper towards the hub, the twist of a propeller. The two
/// blades sit at φ_k = 0 and π, z centred on 0 (the blade's reference
/// height). `radial` × `chord` quads per blade, two triangles each.
pub fn conditioning_blade(radius_m: f64, hub_radius_m: f64, height_m: f64, tip_angle_deg: f64, radial: usize, chord: usize) -> Vec<Triangle> {
    let pitch = std::f64::consts::TAU * radius_m * tip_angle_deg.to_radians().tan();
    let span = std::f64::consts::TAU * height_m / pitch;
    let (radial, chord) = (radial.max(1), chord.max(1));
    let point = |phi0: f64, i: usize, j: usize| -> Point {
        let r = hub_radius_m + (radius_m - hub_radius_m) * i as f64 / radial as f64;
        let t = j as f64 / chord as f64 - 0.5; // −½ … ½ along the chord
        let phi = phi0 + t * span;
        [r * phi.cos(), r * phi.sin(), t * height_m]
    };
    let mut tris = Vec::new();
    for phi0 in [0.0, std::f64::consts::PI] {
        for i in 0..radial {
            for j in 0..chord {
                let (a, b, c, d) = (point(phi0, i, j), point(phi0, i + 1, j), point(phi0, i + 1, j + 1), point(phi0, i, j + 1));
                tris.push([a, b, c]);
                tris.push([a, c, d]);
            }
        }
    }
    tris
}

fn normal(t: &Triangle) -> Point {
    let u = [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]];
    let v = [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]];
    let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l > 0.0 { [n[0] / l, n[1] / l, n[2] / l] } else { [0.0, 0.0, 0.0] }
}

/// Area of a triangle [m²].
pub fn area(t: &Triangle) -> f64 {
    let u = [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]];
    let v = [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]];
    let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
}

/// ASCII STL text (coordinates with 10 significant digits).
pub fn to_stl(name: &str, tris: &[Triangle]) -> String {
    let mut s = format!("solid {name}\n");
    for t in tris {
        let n = normal(t);
        let _ = writeln!(s, "facet normal {:.6e} {:.6e} {:.6e}\n outer loop", n[0], n[1], n[2]);
        for p in t {
            let _ = writeln!(s, "  vertex {:.9e} {:.9e} {:.9e}", p[0], p[1], p[2]);
        }
        s.push_str(" endloop\nendfacet\n");
    }
    let _ = writeln!(s, "endsolid {name}");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn key(p: &Point) -> [i64; 3] {
        p.map(|x| (x * 1e12).round() as i64)
    }

    /// The discretised disc is the regular 6·rings-gon: area (n/2) R² sin(2π/n).
    #[test]
    fn disc_area_is_the_outer_polygon() {
        for rings in 1..5 {
            let r = 1.3e-3;
            let tris = disc(r, 0.0, rings, true);
            let a: f64 = tris.iter().map(area).sum();
            let n = (6 * rings) as f64;
            let expected = n / 2.0 * r * r * (std::f64::consts::TAU / n).sin();
            assert!((a / expected - 1.0).abs() < 1e-12, "rings {rings}: {a} vs {expected}");
            assert!(tris.iter().all(|t| normal(t)[2] > 0.999));
        }
    }

    /// Each plate edge is shared by at most two triangles and no blade
    /// touches the axis or another blade.
    #[test]
    fn head_is_manifold_and_blades_stay_off_the_axis() {
        let (r, h, nb, rin) = (1.1e-3, 0.24e-3, 18, 0.17e-3);
        let tris = shear_head(r, h, nb, rin);
        let mut edges: HashMap<([i64; 3], [i64; 3]), usize> = HashMap::new();
        for t in &tris {
            for i in 0..3 {
                let (a, b) = (key(&t[i]), key(&t[(i + 1) % 3]));
                *edges.entry(if a < b { (a, b) } else { (b, a) }).or_default() += 1;
            }
        }
        assert!(edges.values().all(|&c| c <= 2));
        let blades = &tris[tris.len() - 2 * nb..];
        for t in blades {
            for p in t {
                assert!((p[0].hypot(p[1])) >= rin * (1.0 - 1e-12));
            }
        }
        // blade area = nb · (r − rin) · h
        let a: f64 = blades.iter().map(area).sum();
        assert!((a / (nb as f64 * (r - rin) * h) - 1.0).abs() < 1e-12);
    }

    /// Every blade node lies on the helicoid z = p(φ − φ_k)/2π with
    /// p = 2πR·tan β; the blade spans [r_hub, R] and |z| ≤ h/2; its edges
    /// are shared by at most two triangles; hand value of the span: R = 1,
    /// β = 45°, h = 0.5 → p = 2π, Δφ = 0.5 rad.
    #[test]
    fn conditioning_blade_is_a_twisted_helicoid_pair() {
        let (r, hub, h, beta) = (1.0, 0.1, 0.5, 45.0);
        let tris = conditioning_blade(r, hub, h, beta, 4, 3);
        assert_eq!(tris.len(), 2 * 2 * 4 * 3);
        let p = std::f64::consts::TAU * r * 1.0;
        for t in &tris {
            for q in t {
                let rr = q[0].hypot(q[1]);
                assert!(rr >= hub - 1e-12 && rr <= r + 1e-12 && q[2].abs() <= h / 2.0 + 1e-12, "{q:?}");
                // φ of the node relative to its blade (0 or π), folded into (−π/2, π/2].
                let mut phi = q[1].atan2(q[0]);
                if phi > std::f64::consts::FRAC_PI_2 {
                    phi -= std::f64::consts::PI;
                } else if phi < -std::f64::consts::FRAC_PI_2 {
                    phi += std::f64::consts::PI;
                }
                assert!((q[2] - p * phi / std::f64::consts::TAU).abs() < 1e-12, "{q:?}");
            }
        }
        let ends: Vec<f64> = tris.iter().flatten().filter(|q| (q[0].hypot(q[1]) - r).abs() < 1e-12).map(|q| q[1].atan2(q[0]).abs()).filter(|a| *a < 1.0).collect();
        let widest = ends.iter().cloned().fold(0.0, f64::max);
        assert!((2.0 * widest - 0.5).abs() < 1e-12, "angular span {}", 2.0 * widest);
        let mut edges: HashMap<([i64; 3], [i64; 3]), usize> = HashMap::new();
        for t in &tris {
            for i in 0..3 {
                let (a, b) = (key(&t[i]), key(&t[(i + 1) % 3]));
                *edges.entry(if a < b { (a, b) } else { (b, a) }).or_default() += 1;
            }
        }
        assert!(edges.values().all(|&c| c <= 2));
    }

    #[test]
    fn stl_has_one_facet_per_triangle() {
        let tris = disc(1e-3, 0.0, 2, true);
        let s = to_stl("disc", &tris);
        assert_eq!(s.matches("endfacet").count(), tris.len());
        assert!(s.starts_with("solid disc\n") && s.trim_end().ends_with("endsolid disc"));
    }
}
