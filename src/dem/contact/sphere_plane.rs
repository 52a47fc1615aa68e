//! Sphere–plane contact geometry (LIGGGHTS primitive wall `xplane`/`yplane`/`zplane`).

use super::ContactGeometry;
use crate::dem::{DemError, Vec3};

/// The plane x_axis = offset [m] (axis 0 = x, 1 = y, 2 = z). Like a
/// LIGGGHTS primitive plane it repels from both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub axis: usize,
    pub offset_m: f64,
}

impl Plane {
    /// Plane normal to `axis` (0, 1, 2) through `offset_m`. Panics on another axis;
    /// use [`Plane::try_new`] for user input.
    pub fn new(axis: usize, offset_m: f64) -> Plane {
        Plane::try_new(axis, offset_m).expect("axis 0, 1 or 2")
    }

    /// Plane normal to `axis`, checked.
    pub fn try_new(axis: usize, offset_m: f64) -> Result<Plane, DemError> {
        if axis > 2 || !offset_m.is_finite() {
            return Err(DemError::InvalidParameter {
                what: "plane axis (0 = x, 1 = y, 2 = z)",
                value: axis as f64,
                accepted: "axis 0, 1 or 2 and a finite offset",
            });
        }
        Ok(Plane { axis, offset_m })
    }
}

/// Contact of a sphere (centre `x`, radius `radius` [m]) with `plane`, or
/// `None` when the distance exceeds the radius. δn = r - |x_a - offset|;
/// e_n points from the plane to the centre.
#[inline]
pub fn geometry(x: Vec3, radius: f64, plane: &Plane) -> Option<ContactGeometry> {
    let pos = x.get(plane.axis);
    let gap = if pos > plane.offset_m {
        pos - plane.offset_m - radius
    } else {
        plane.offset_m - pos - radius
    };
    if gap > 0.0 {
        return None;
    }
    let mut delta = Vec3::ZERO;
    delta.set(plane.axis, -(plane.offset_m - pos));
    Some(ContactGeometry::wall(radius, delta, -gap))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_sides_repel() {
        let p = Plane::new(2, 0.0);
        let above = geometry(Vec3::new(0.0, 0.0, 0.9e-4), 1e-4, &p).unwrap();
        assert_eq!(above.en, Vec3::new(0.0, 0.0, 1.0));
        assert!((above.deltan - 1e-5).abs() < 1e-18);
        let below = geometry(Vec3::new(0.0, 0.0, -0.9e-4), 1e-4, &p).unwrap();
        assert_eq!(below.en, Vec3::new(0.0, 0.0, -1.0));
        assert!(geometry(Vec3::new(0.0, 0.0, 1.1e-4), 1e-4, &p).is_none());
        assert!(Plane::try_new(3, 0.0).is_err());
    }
}
