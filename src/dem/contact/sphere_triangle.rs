//! Sphere–triangle contact geometry (a LIGGGHTS `mesh/surface` element):
//! the closest point of the triangle to the sphere centre, on its face, an
//! edge or a vertex.

use super::ContactGeometry;
use crate::dem::{DemError, Vec3};

/// A triangle with corners `a`, `b`, `c` [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    pub corners: [Vec3; 3],
}

impl Triangle {
    /// A triangle; its corners must not be collinear.
    pub fn new(a: Vec3, b: Vec3, c: Vec3) -> Result<Triangle, DemError> {
        let area2 = (b - a).cross(c - a).norm();
        let scale = (b - a).norm().max((c - a).norm()).max((c - b).norm());
        if area2.is_nan() || area2 <= 1e-12 * scale * scale {
            return Err(DemError::InvalidParameter {
                what: "triangle area [m²]",
                value: 0.5 * area2,
                accepted: "three corners that are not collinear",
            });
        }
        Ok(Triangle { corners: [a, b, c] })
    }
}

/// Which feature of a triangle is closest to a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feature {
    /// The interior of the face.
    Face,
    /// Edge k, from corner k to corner (k+1) mod 3.
    Edge(usize),
    /// Corner k.
    Vertex(usize),
}

/// Closest point of `t` to `p` and the feature it lies on (Voronoi-region
/// test on the barycentric coordinates, as in Ericson, *Real-Time Collision
/// Detection* §5.1.5).
pub fn closest_point(p: Vec3, t: &Triangle) -> (Vec3, Feature) {
    let [a, b, c] = t.corners;
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, Feature::Edge(0));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, Feature::Face)
}

/// Contact of a sphere (centre `x`, radius `radius` [m]) with triangle `t`,
/// or `None`. δn = r - |x - c| with c the closest point; e_n = (x - c)/|x - c|
/// points from the triangle to the centre, so edge and vertex contacts push
/// radially away from the edge or corner.
pub fn geometry(x: Vec3, radius: f64, t: &Triangle) -> Option<(ContactGeometry, Feature)> {
    let (c, feature) = closest_point(x, t);
    let delta = x - c;
    let dist = delta.norm();
    if dist >= radius || dist == 0.0 {
        return None;
    }
    Some((ContactGeometry::wall(radius, delta, radius - dist), feature))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn tri() -> Triangle {
        Triangle::new(
            Vec3::ZERO,
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        )
        .unwrap()
    }

    #[test]
    fn face_edge_and_vertex_regions() {
        let t = tri();
        let (c, f) = closest_point(Vec3::new(0.2, 0.2, 0.5), &t);
        assert_eq!(f, Feature::Face);
        assert!((c - Vec3::new(0.2, 0.2, 0.0)).norm() < 1e-15);
        assert_eq!(
            closest_point(Vec3::new(0.5, -0.3, 0.1), &t),
            (Vec3::new(0.5, 0.0, 0.0), Feature::Edge(0))
        );
        assert_eq!(
            closest_point(Vec3::new(-0.2, -0.3, 0.1), &t),
            (Vec3::ZERO, Feature::Vertex(0))
        );
        let (c, f) = closest_point(Vec3::new(1.0, 1.0, 0.0), &t);
        assert_eq!(f, Feature::Edge(1));
        assert!((c - Vec3::new(0.5, 0.5, 0.0)).norm() < 1e-15);
        assert!(
            Triangle::new(
                Vec3::ZERO,
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(2.0, 0.0, 0.0)
            )
            .is_err()
        );
    }

    /// Brute force: the closest of (n+1)(n+2)/2 points of a barycentric grid.
    fn brute_force(p: Vec3, t: &Triangle, n: usize) -> Vec3 {
        let [a, b, c] = t.corners;
        let mut best = a;
        for i in 0..=n {
            for j in 0..=(n - i) {
                let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                let q = a + (b - a) * u + (c - a) * v;
                if (q - p).norm2() < (best - p).norm2() {
                    best = q;
                }
            }
        }
        best
    }

    fn point() -> impl Strategy<Value = Vec3> {
        (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// The exact closest point is never farther than the best grid point,
        /// and the best grid point is at most one grid cell (longest edge / n)
        /// farther. Then |bf - q|² ≤ 2 d·cell + cell² (Pythagoras about the
        /// closest point), so the two normals differ by at most 2|bf - q|/d.
        #[test]
        fn closest_point_matches_brute_force(a in point(), b in point(), c in point(), p in point()) {
            let Ok(t) = Triangle::new(a, b, c) else { return Ok(()) };
            let n = 300;
            let (q, _) = closest_point(p, &t);
            let bf = brute_force(p, &t, n);
            let cell = (b - a).norm().max((c - a).norm()).max((c - b).norm()) / n as f64;
            let (d_exact, d_bf) = ((p - q).norm(), (p - bf).norm());
            prop_assert!(d_exact <= d_bf + 1e-12, "exact {} > brute {}", d_exact, d_bf);
            prop_assert!(d_bf - d_exact <= cell, "brute {} exact {} cell {}", d_bf, d_exact, cell);
            if d_exact > 10.0 * cell {
                let n_exact = (p - q) * (1.0 / d_exact);
                let n_bf = (p - bf) * (1.0 / d_bf);
                let bound = 2.0 * (2.0 * d_exact * cell + cell * cell).sqrt() / d_exact;
                prop_assert!((n_exact - n_bf).norm() <= bound, "{:?} vs {:?} (bound {})", n_exact, n_bf, bound);
            }
            // The closest point lies in the triangle's plane.
            let normal = (b - a).cross(c - a);
            prop_assert!(((q - a).dot(normal) / normal.norm()).abs() < 1e-9);
        }
    }
}
