//! Walls: LIGGGHTS primitive planes and cylinders and triangle meshes, each
//! with its own contact law and per-contact history.

use std::collections::BTreeMap;

use super::Vec3;
use super::contact::sphere_cylinder::{self, Cylinder};
use super::contact::sphere_plane::{self, Plane};
use super::contact::sphere_triangle::{self, Triangle};
use super::contact::{ContactGeometry, ContactHistory, ContactLaw};
use super::model::cohesion::Cohesion;

/// The shape of a wall.
#[derive(Debug, Clone, PartialEq)]
pub enum WallShape {
    /// A primitive plane (`xplane`/`yplane`/`zplane`).
    Plane(Plane),
    /// A primitive cylinder (`xcylinder`/`ycylinder`/`zcylinder`).
    Cylinder(Cylinder),
    /// A triangle mesh (`mesh/surface`). Each triangle is its own contact;
    /// the sharing of edges between neighbouring triangles that LIGGGHTS
    /// resolves is not handled yet (a single triangle or separate triangles
    /// are exact).
    Mesh(Vec<Triangle>),
}

/// A wall with its law and the history of its contacts, keyed by
/// (particle index, element index); primitives have one element, 0.
#[derive(Debug, Clone)]
pub struct Wall<C: Cohesion> {
    pub shape: WallShape,
    pub law: ContactLaw<C>,
    /// Wall velocity [m/s] (a translating wall; primitives in LIGGGHTS are static).
    pub velocity: Vec3,
    pub(crate) history: BTreeMap<(usize, usize), ContactHistory<C::History>>,
}

impl<C: Cohesion> Wall<C> {
    /// A static wall.
    pub fn new(shape: WallShape, law: ContactLaw<C>) -> Wall<C> {
        Wall {
            shape,
            law,
            velocity: Vec3::ZERO,
            history: BTreeMap::new(),
        }
    }

    /// Every element of this wall that a sphere (centre `x`, radius `r`)
    /// touches, with the contact geometry: `f(element, geometry)`.
    pub fn for_each_contact(&self, x: Vec3, r: f64, mut f: impl FnMut(usize, ContactGeometry)) {
        match &self.shape {
            WallShape::Plane(p) => {
                if let Some(g) = sphere_plane::geometry(x, r, p) {
                    f(0, g)
                }
            }
            WallShape::Cylinder(c) => {
                if let Some(g) = sphere_cylinder::geometry(x, r, c) {
                    f(0, g)
                }
            }
            WallShape::Mesh(tris) => {
                for (k, t) in tris.iter().enumerate() {
                    if let Some((g, _)) = sphere_triangle::geometry(x, r, t) {
                        f(k, g)
                    }
                }
            }
        }
    }
}
