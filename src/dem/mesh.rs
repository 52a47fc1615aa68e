//! A triangle mesh wall with LIGGGHTS' rules for contacts that reach a
//! shared edge or corner (`fix mesh/surface`; surface_mesh_I.h,
//! fix_contact_history_mesh_I.h), so that a sphere on the seam between two
//! triangles of a flat face feels one contact, not two.
//!
//! Set up once from the triangles:
//! - Nodes are the same when every coordinate differs by at most
//!   [`PRECISION_M`]. Triangles sharing two nodes are edge neighbours.
//! - Two triangles are coplanar when |n_a · n_b| ≥ `curvature`, the cosine
//!   of LIGGGHTS' curvature angle (default [`DEFAULT_CURVATURE`]).
//! - An edge shared by coplanar triangles is inactive on both; an edge
//!   shared at a fold belongs to the triangle with the higher index; a
//!   boundary edge is active.
//! - A corner is inactive when two of the edges meeting there are colinear
//!   or none of them is active; otherwise only the triangle with the
//!   highest index among those sharing the node keeps it.
//!
//! A contact whose closest point lies on an inactive edge or corner does
//! not count. Per particle and step ([`Mesh::resolve`]), visiting the
//! triangles in order as LIGGGHTS does:
//! - a triangle that was in contact the step before keeps its contact while
//!   it touches;
//! - a new face contact is refused when a coplanar triangle sharing a node
//!   with it, visited before it, is in contact this step, and otherwise
//!   takes over the history of such a triangle among the partners (the
//!   contact slid across the seam);
//! - new edge and corner contacts are filtered by the active flags only.
//!
//! So, as in LIGGGHTS, a sphere within the face tolerance of two coplanar
//! triangles counts on both when its partner comes later in the order
//! (checked against LIGGGHTS by `crosscheck`'s seam scenarios). The
//! contact with one triangle is found as LIGGGHTS finds it, from the
//! centre's barycentric coordinates ([`Mesh::contact`]), including its
//! obtuse-corner rule, which holds for corner 2 only
//! (`none_wall_triangle_obtuse_*`).

use std::borrow::BorrowMut;

use super::contact::ContactGeometry;
use super::contact::sphere_triangle::{self, Triangle};
use super::{DemError, Vec3};

/// LIGGGHTS' node-matching tolerance, per coordinate [m].
pub const PRECISION_M: f64 = 1e-8;
/// LIGGGHTS' default coplanarity threshold: cos(0.256°) = 1 − 1e-5.
pub const DEFAULT_CURVATURE: f64 = 1.0 - 1e-5;

/// Triangles with the activity of their edges and corners.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    triangles: Vec<Triangle>,
    /// The largest distance of a node from the z axis [m]: the axial
    /// motion keeps it, so it is computed once.
    axis_reach_m: f64,
    /// Edge k runs from corner k to corner (k + 1) mod 3.
    active_edges: Vec<[bool; 3]>,
    active_corners: Vec<[bool; 3]>,
    /// Per triangle, the coplanar triangles sharing at least one node with it
    /// (sorted).
    coplanar_neighbours: Vec<Vec<u32>>,
    /// Per triangle, the unit normal (right-handed over its corners), in
    /// its current position.
    normals: Vec<Vec3>,
    /// Per triangle, what its contact search needs ([`Barycentric`]).
    barycentric: Vec<Barycentric>,
}

/// What LIGGGHTS' contact search needs of one triangle
/// (`TriMesh::resolveTriSphereContactBary`), all of it unchanged by the
/// mesh's rigid motion.
///
/// The sphere centre's barycentric coordinates λ₀, λ₁, λ₂ in the
/// triangle's plane are each compared with −ε/(2 r_b), where ε is the mesh
/// precision ([`PRECISION_M`]) and r_b the largest distance of a corner
/// from the centroid. The pattern of those above it picks the feature:
/// all three, the face (the contact is with the plane through the
/// triangle, even a little past an edge); two, the edge between their
/// corners (or a corner, when the projection falls beyond the edge's ends
/// by more than 1e-10 m); one, that corner. A corner region whose angle is
/// obtuse also holds points nearer an edge; LIGGGHTS projects onto the
/// adjacent edges there for corner 2 only (its obtuse flag is overwritten
/// per corner in turn, so only corner 2's survives), and so does this.
///
/// With E₀ = n₁ − n₀, E₂ = n₀ − n₂ and p = x − n₀ (LIGGGHTS'
/// `calcBaryTriCoords` on unit edges, written without their roots):
/// λ₁ = (p·E₀ |E₂|² − (p·E₂)(E₀·E₂)) / D, λ₂ = ((p·E₀)(E₀·E₂) − p·E₂ |E₀|²) / D,
/// D = |E₀|²|E₂|² − (E₀·E₂)², λ₀ = 1 − λ₁ − λ₂.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Barycentric {
    e0_sq: f64,
    e2_sq: f64,
    e0_e2: f64,
    /// D.
    det: f64,
    /// −ε/(2 r_b).
    lowest: f64,
    /// Edge k's length [m], from corner k to corner (k + 1) mod 3.
    edge_len: [f64; 3],
    /// The angle at corner 2 is obtuse.
    obtuse_corner_2: bool,
}

/// How far past an edge's end a projection still counts as on the edge
/// [m] (LIGGGHTS' `SMALL_TRIMESH`).
const EDGE_END_M: f64 = 1e-10;

impl Barycentric {
    fn of(t: &Triangle) -> Barycentric {
        let [n0, n1, n2] = t.corners;
        let (e0, e2) = (n1 - n0, n0 - n2);
        let centroid = (n0 + n1 + n2) * (1.0 / 3.0);
        let r_bound = t.corners.iter().map(|&c| (c - centroid).norm()).fold(0.0, f64::max);
        let edge_len = [0, 1, 2].map(|k| (t.corners[(k + 1) % 3] - t.corners[k]).norm());
        let (e0_sq, e2_sq, e0_e2) = (e0.norm2(), e2.norm2(), e0.dot(e2));
        Barycentric {
            e0_sq,
            e2_sq,
            e0_e2,
            det: e0_sq * e2_sq - e0_e2 * e0_e2,
            lowest: -PRECISION_M / (2.0 * r_bound),
            edge_len,
            obtuse_corner_2: (n0 - n2).dot(n2 - n1) > 0.0,
        }
    }

    /// Which coordinates of `x` in `t` (the triangle this was made for, in
    /// its current position) are above the tolerance: bit k for λ_k
    /// (LIGGGHTS' `barySign`; 7 is the face).
    fn sign(&self, t: &Triangle, x: Vec3) -> u8 {
        let [n0, n1, n2] = t.corners;
        let p = x - n0;
        let (a, b) = (p.dot(n1 - n0), p.dot(n0 - n2));
        let l1 = (a * self.e2_sq - b * self.e0_e2) / self.det;
        let l2 = (a * self.e0_e2 - b * self.e0_sq) / self.det;
        u8::from(1.0 - l1 - l2 > self.lowest) + 2 * u8::from(l1 > self.lowest) + 4 * u8::from(l2 > self.lowest)
    }
}

/// One candidate's contact before the per-particle rules are applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawContact {
    pub geometry: ContactGeometry,
    pub face: bool,
}

fn same_node(a: Vec3, b: Vec3) -> bool {
    (a.x - b.x).abs() <= PRECISION_M && (a.y - b.y).abs() <= PRECISION_M && (a.z - b.z).abs() <= PRECISION_M
}

fn unit_normal(t: &Triangle) -> Vec3 {
    let [a, b, c] = t.corners;
    let n = (b - a).cross(c - a);
    n * (1.0 / n.norm())
}

impl Mesh {
    /// A mesh with LIGGGHTS' default curvature.
    pub fn new(triangles: Vec<Triangle>) -> Result<Mesh, DemError> {
        Mesh::with_curvature(triangles, DEFAULT_CURVATURE)
    }

    /// A mesh whose coplanarity threshold is `curvature`, a cosine in
    /// [cos 60°, 1] (LIGGGHTS' `curvature` keyword gives the angle).
    pub fn with_curvature(triangles: Vec<Triangle>, curvature: f64) -> Result<Mesh, DemError> {
        if !(0.5..=1.0).contains(&curvature) {
            return Err(DemError::InvalidParameter { what: "mesh curvature (cosine)", value: curvature, accepted: "a cosine in [0.5, 1] (an angle of 0° to 60°)" });
        }
        let n = triangles.len();
        let normals: Vec<Vec3> = triangles.iter().map(unit_normal).collect();
        let coplanar = |a: usize, b: usize| normals[a].dot(normals[b]).abs() >= curvature;
        let shares_node = |a: usize, b: usize| triangles[a].corners.iter().any(|p| triangles[b].corners.iter().any(|q| same_node(*p, *q)));
        let mut active_edges = vec![[true; 3]; n];
        for a in 0..n {
            for b in a + 1..n {
                for ea in 0..3 {
                    let (p0, p1) = (triangles[a].corners[ea], triangles[a].corners[(ea + 1) % 3]);
                    for eb in 0..3 {
                        let (q0, q1) = (triangles[b].corners[eb], triangles[b].corners[(eb + 1) % 3]);
                        if (same_node(p0, q0) && same_node(p1, q1)) || (same_node(p0, q1) && same_node(p1, q0)) {
                            // Coplanar: a seam, inactive on both; a fold: the higher index owns it.
                            active_edges[a][ea] = false;
                            if coplanar(a, b) {
                                active_edges[b][eb] = false;
                            }
                        }
                    }
                }
            }
        }
        let active_corners = (0..n).map(|t| [0, 1, 2].map(|c| corner_is_active(&triangles, &active_edges, t, c, curvature))).collect();
        let coplanar_neighbours = (0..n).map(|a| (0..n).filter(|&b| b != a && coplanar(a, b) && shares_node(a, b)).map(|b| b as u32).collect()).collect();
        let axis_reach_m = triangles.iter().flat_map(|t| t.corners).map(|p| p.x.hypot(p.y)).fold(0.0, f64::max);
        let barycentric = triangles.iter().map(Barycentric::of).collect();
        Ok(Mesh { triangles, axis_reach_m, active_edges, active_corners, coplanar_neighbours, normals, barycentric })
    }

    /// Move the mesh rigidly about the vessel axis (z through the origin):
    /// rotate by `angle` [rad] about it, then shift by `dz` [m] along it. The
    /// activity flags do not change (they are frame-invariant).
    pub fn move_axially(&mut self, dz: f64, angle: f64) {
        let (sin, cos) = angle.sin_cos();
        for t in &mut self.triangles {
            for p in &mut t.corners {
                *p = Vec3::new(cos * p.x - sin * p.y, sin * p.x + cos * p.y, p.z + dz);
            }
        }
        // From the moved corners (not turned themselves), as each contact
        // would compute it: the same bits as before, once per move.
        for (n, t) in self.normals.iter_mut().zip(&self.triangles) {
            *n = unit_normal(t);
        }
    }

    /// The triangles, in their current position.
    pub fn triangles(&self) -> &[Triangle] {
        &self.triangles
    }

    /// The largest distance of a node from the z axis [m] (unchanged by
    /// [`Mesh::move_axially`]).
    pub fn axis_reach(&self) -> f64 {
        self.axis_reach_m
    }

    /// Whether edge `k` of triangle `t` counts for contacts.
    pub fn edge_active(&self, t: usize, k: usize) -> bool {
        self.active_edges[t][k]
    }

    /// Whether corner `k` of triangle `t` counts for contacts.
    pub fn corner_active(&self, t: usize, k: usize) -> bool {
        self.active_corners[t][k]
    }

    /// Whether triangles `a` and `b` are coplanar and share a node.
    pub fn coplanar_neighbours(&self, a: usize, b: usize) -> bool {
        self.coplanar_neighbours[a].binary_search(&(b as u32)).is_ok()
    }

    /// The contact of a sphere (centre `x`, radius `r` [m]) with triangle
    /// `t`, if it touches the face or an active edge or corner, found as
    /// LIGGGHTS finds it ([`Barycentric`]).
    ///
    /// A face contact is with the plane of the triangle
    /// (`resolveFaceContactBary`): its normal is the face normal, also a
    /// little past an edge. So a sphere exactly on a seam touches the faces
    /// on both sides, not two inactive edges, and a sphere rolling over a
    /// seam of a flat mesh keeps the face normal.
    pub fn contact(&self, t: usize, x: Vec3, r: f64) -> Option<RawContact> {
        let tri = &self.triangles[t];
        let n = self.normals[t];
        let height = (x - tri.corners[0]).dot(n);
        // Every point of the triangle is at least |height| from x, so a
        // candidate farther from its plane than r cannot touch; the margin
        // leaves the answer at rounding level to the full test below.
        if height.abs() > r * (1.0 + 1e-12) {
            return None;
        }
        let sign = self.barycentric[t].sign(tri, x);
        let closest = match sign {
            7 => x - n * height,
            1 => self.corner_point(t, 0, x)?,
            2 => self.corner_point(t, 1, x)?,
            4 => self.corner_point(t, 2, x)?,
            3 => self.edge_point(t, 0, x)?,
            6 => self.edge_point(t, 1, x)?,
            5 => self.edge_point(t, 2, x)?,
            _ => return None,
        };
        let delta = x - closest;
        let dist = delta.norm();
        (dist < r && dist > 0.0).then(|| RawContact { geometry: ContactGeometry::wall(r, delta, r - dist), face: sign == 7 })
    }

    /// The closest point of edge `k` of triangle `t` to `x`, or of the
    /// corner beyond whose end `x` projects; `None` when that feature is
    /// inactive (`resolveEdgeContactBary`).
    fn edge_point(&self, t: usize, k: usize, x: Vec3) -> Option<Vec3> {
        let n = self.triangles[t].corners;
        let (ip, len) = ((k + 1) % 3, self.barycentric[t].edge_len[k]);
        let e = (n[ip] - n[k]) * (1.0 / len);
        let along = (x - n[k]).dot(e);
        if along < -EDGE_END_M {
            self.active_corners[t][k].then_some(n[k])
        } else if along > len + EDGE_END_M {
            self.active_corners[t][ip].then_some(n[ip])
        } else {
            self.active_edges[t][k].then(|| n[k] + e * along)
        }
    }

    /// Corner `k` of triangle `t`, or for an obtuse corner 2 the closest
    /// point of an adjacent edge (or that edge's far corner) when `x`
    /// projects onto it; `None` when that feature is inactive
    /// (`resolveCornerContactBary`).
    fn corner_point(&self, t: usize, k: usize, x: Vec3) -> Option<Vec3> {
        let n = self.triangles[t].corners;
        let b = &self.barycentric[t];
        if k == 2 && b.obtuse_corner_2 {
            let (ip, ipp) = ((k + 1) % 3, (k + 2) % 3);
            let to_x = x - n[k];
            // Edge ipp runs from corner ipp to this corner.
            let e = (n[k] - n[ipp]) * (1.0 / b.edge_len[ipp]);
            let along = to_x.dot(e);
            if along < EDGE_END_M {
                return if along > -b.edge_len[ipp] { self.active_edges[t][ipp].then(|| n[k] + e * along) } else { self.active_corners[t][ipp].then_some(n[ipp]) };
            }
            let e = (n[ip] - n[k]) * (1.0 / b.edge_len[k]);
            let along = to_x.dot(e);
            if along > -EDGE_END_M {
                return if along < b.edge_len[k] { self.active_edges[t][k].then(|| n[k] + e * along) } else { self.active_corners[t][ip].then_some(n[ip]) };
            }
        }
        self.active_corners[t][k].then_some(n[k])
    }

    /// Whether a sphere (centre `x`, radius `r` [m]) is within `r` of
    /// triangle `t`, whatever feature is closest (the candidate test).
    pub fn near(&self, t: usize, x: Vec3, r: f64) -> bool {
        sphere_triangle::geometry(x, r, &self.triangles[t]).is_some()
    }

    /// The per-particle rules over one particle's candidates (in triangle
    /// order), whose `triangle`, `raw` and `partner` are set: fills `counts`,
    /// and for a new face contact `history_from`.
    ///
    /// LIGGGHTS' `FixContactHistoryMesh::handleContact`, visiting the
    /// triangles in order:
    /// - a partner of the step before counts while it touches;
    /// - a new face contact is refused when a coplanar neighbour visited
    ///   before it counts this step; otherwise it counts, and takes the
    ///   history of a coplanar neighbour among the partners (the step
    ///   before's, or new ones visited before it).
    ///
    /// So a sphere within the face tolerance of two coplanar triangles,
    /// whose partner comes later in the order than the other triangle,
    /// counts on both, each with the spring handed over, until one of them
    /// no longer touches: LIGGGHTS doubles the contact there
    /// (`crosscheck`'s `none_wall_mesh_rolling_seam_inward`). Where several
    /// neighbours could hand their history over, LIGGGHTS takes the last in
    /// its partner slots; here the last in triangle order.
    pub fn resolve<S: BorrowMut<Candidate>>(&self, candidates: &mut [S]) {
        for c in candidates.iter_mut() {
            let c = c.borrow_mut();
            c.counts = false;
            c.history_from = None;
        }
        for i in 0..candidates.len() {
            let Candidate { triangle, raw, partner, .. } = *candidates[i].borrow();
            let Some(raw) = raw else { continue };
            if partner || !raw.face {
                candidates[i].borrow_mut().counts = true;
                continue;
            }
            let all = &*candidates;
            let neighbour = |j: usize| j != i && self.coplanar_neighbours(triangle as usize, all[j].borrow().triangle as usize);
            if (0..i).any(|j| neighbour(j) && all[j].borrow().counts) {
                continue;
            }
            let listed = |j: usize| all[j].borrow().partner || (j < i && all[j].borrow().counts);
            let from = (0..all.len()).rev().find(|&j| neighbour(j) && listed(j));
            let c = candidates[i].borrow_mut();
            c.counts = true;
            c.history_from = from.map(|j| j as u32);
        }
    }
}

/// Corner `c` of triangle `t` counts when no two of the edges meeting at
/// its node are colinear, one of them is active, and `t` has the highest
/// index of the triangles sharing the node.
fn corner_is_active(triangles: &[Triangle], active_edges: &[[bool; 3]], t: usize, c: usize, curvature: f64) -> bool {
    let node = triangles[t].corners[c];
    // Every (triangle, corner) at this node, and the edges meeting there.
    let sharing = || (0..triangles.len()).flat_map(|u| (0..3).map(move |k| (u, k))).filter(|&(u, k)| same_node(triangles[u].corners[k], node));
    let edges: Vec<(Vec3, bool)> = sharing()
        .flat_map(|(u, k)| {
            let tri = &triangles[u].corners;
            [(tri[(k + 1) % 3] - tri[k], active_edges[u][k]), (tri[(k + 2) % 3] - tri[k], active_edges[u][(k + 2) % 3])]
        })
        .map(|(d, active)| (d * (1.0 / d.norm()), active))
        .collect();
    let colinear = edges.iter().enumerate().any(|(i, a)| {
        edges[i + 1..].iter().any(|b| {
            let dot = a.0.dot(b.0);
            // The same edge seen from two triangles is not a pair of colinear edges.
            dot.abs() > curvature && dot < curvature
        })
    });
    let owner = sharing().map(|(u, _)| u).max() == Some(t);
    owner && !colinear && edges.iter().any(|e| e.1)
}

/// One (particle, triangle) candidate as [`Mesh::resolve`] sees it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Candidate {
    pub triangle: u32,
    /// The contact before the rules ([`Mesh::contact`]).
    pub raw: Option<RawContact>,
    /// It counted the step before.
    pub partner: bool,
    /// It counts this step.
    pub counts: bool,
    /// The candidate (index among the particle's) whose history a new face
    /// contact takes over.
    pub history_from: Option<u32>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Triangle {
        let v = |p: [f64; 3]| Vec3::new(p[0], p[1], p[2]);
        Triangle::new(v(a), v(b), v(c)).unwrap()
    }

    /// The unit square z = 0 as two triangles sharing the diagonal (0,0)–(1,1).
    fn square() -> Mesh {
        Mesh::new(vec![tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]), tri([0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0])]).unwrap()
    }

    #[test]
    fn a_seam_is_inactive_the_boundary_active_and_only_real_corners_count() {
        let m = square();
        // Triangle 0: edges (0,0)-(1,0), (1,0)-(1,1), (1,1)-(0,0) = the seam.
        assert_eq!([m.edge_active(0, 0), m.edge_active(0, 1), m.edge_active(0, 2)], [true, true, false]);
        assert_eq!([m.edge_active(1, 0), m.edge_active(1, 1), m.edge_active(1, 2)], [false, true, true]);
        // Corner (1,0) belongs to triangle 0 alone: active. The corners on the
        // seam are shared; the higher index, triangle 1, keeps them.
        assert!(m.corner_active(0, 1));
        assert!(!m.corner_active(0, 0) && m.corner_active(1, 0));
        assert!(!m.corner_active(0, 2) && m.corner_active(1, 1));
        assert!(m.coplanar_neighbours(0, 1) && m.coplanar_neighbours(1, 0));
    }

    #[test]
    fn a_corner_on_a_straight_boundary_is_inactive() {
        // Two triangles side by side along y = 0: the shared node (1,0,0) lies
        // on a straight boundary run (0,0)-(1,0)-(2,0).
        let m = Mesh::new(vec![tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]), tri([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.0, 0.0])]).unwrap();
        assert!(!m.corner_active(0, 1) && !m.corner_active(1, 0));
    }

    #[test]
    fn a_fold_belongs_to_the_higher_index() {
        // Two faces at 90° sharing the edge x = 0..1, y = z = 0.
        let m = Mesh::new(vec![tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), tri([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])]).unwrap();
        assert!(!m.edge_active(0, 0));
        assert!(m.edge_active(1, 2));
        assert!(!m.coplanar_neighbours(0, 1));
    }

    /// A sphere centred on the seam touches both triangles' faces within
    /// rounding, or their inactive edge: a new contact counts once; a
    /// partner on the later triangle counts beside the new one, as in
    /// LIGGGHTS.
    #[test]
    fn a_sphere_on_the_seam_counts_as_in_liggghts_and_slides_across_with_its_history() {
        let m = square();
        let r = 0.1;
        let at = |x: Vec3, partners: [bool; 2]| {
            let mut c: Vec<Candidate> = (0..2).map(|t| Candidate { triangle: t as u32, raw: m.contact(t, x, r), partner: partners[t], ..Default::default() }).collect();
            m.resolve(&mut c);
            c
        };
        let counted = |c: &[Candidate]| c.iter().filter(|c| c.counts).count();
        for x in [Vec3::new(0.5, 0.5, 0.09), Vec3::new(0.5, 0.5 + 1e-12, 0.09), Vec3::new(0.5, 0.5 - 1e-12, 0.09), Vec3::new(0.4, 0.42, 0.09)] {
            let c = at(x, [false, false]);
            assert_eq!(counted(&c), 1, "at {x:?}: {c:?}");
        }
        // Exactly on the seam both faces touch (the tolerance). A partner
        // visited first keeps the contact and the other is refused; a partner
        // visited second is kept too, after the first has taken its history:
        // LIGGGHTS counts the contact twice there.
        let c = at(Vec3::new(0.5, 0.5, 0.09), [true, false]);
        assert!(c.iter().all(|c| c.raw.is_some_and(|r| r.face)), "{c:?}");
        assert_eq!(c.iter().map(|c| c.counts).collect::<Vec<_>>(), [true, false], "{c:?}");
        let c = at(Vec3::new(0.5, 0.5, 0.09), [false, true]);
        assert_eq!(c.iter().map(|c| c.counts).collect::<Vec<_>>(), [true, true], "{c:?}");
        assert_eq!(c[0].history_from, Some(1), "{c:?}");
        // Sliding from triangle 0 onto triangle 1: the new face contact takes
        // over the old partner's history once the old one no longer counts.
        let c = at(Vec3::new(0.3, 0.6, 0.09), [true, false]);
        assert!(c[0].raw.is_none(), "triangle 0's closest point is its inactive seam");
        assert!(c[1].counts && c[1].history_from == Some(0), "{c:?}");
    }

    #[test]
    fn an_edge_of_a_lone_triangle_and_a_bad_curvature() {
        let m = Mesh::new(vec![tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])]).unwrap();
        let c = m.contact(0, Vec3::new(0.5, -0.05, 0.0), 0.1).expect("a boundary edge counts");
        assert!(!c.face);
        assert!(Mesh::with_curvature(vec![], 0.2).is_err());
    }
}
