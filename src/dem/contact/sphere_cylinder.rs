//! Sphere–cylinder contact geometry (LIGGGHTS primitive wall
//! `xcylinder`/`ycylinder`/`zcylinder`), e.g. the inside of a vessel wall.

use super::ContactGeometry;
use crate::dem::{DemError, Vec3};

/// An infinite cylinder of radius `radius_m` around the line parallel to
/// `axis` (0, 1, 2) through (`centre_m[0]`, `centre_m[1]`) in the two other
/// coordinates (in cyclic order: for z these are x, y). Like LIGGGHTS it
/// repels from both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    pub axis: usize,
    pub radius_m: f64,
    pub centre_m: [f64; 2],
}

impl Cylinder {
    pub fn new(axis: usize, radius_m: f64, centre_m: [f64; 2]) -> Result<Cylinder, DemError> {
        if axis > 2 {
            return Err(DemError::InvalidParameter {
                what: "cylinder axis (0 = x, 1 = y, 2 = z)",
                value: axis as f64,
                accepted: "axis 0, 1 or 2",
            });
        }
        crate::dem::positive("cylinder radius [m]", radius_m)?;
        Ok(Cylinder {
            axis,
            radius_m,
            centre_m,
        })
    }
}

/// Contact of a sphere (centre `x`, radius `radius` [m]) with `cyl`, or
/// `None`. Inside: δn = r - (R - ρ) with ρ the distance from the axis,
/// e_n points inwards (towards the axis). A centre on the axis has no
/// defined normal and gives no contact.
#[inline]
pub fn geometry(x: Vec3, radius: f64, cyl: &Cylinder) -> Option<ContactGeometry> {
    let (ay, az) = ((cyl.axis + 1) % 3, (cyl.axis + 2) % 3);
    let dy = x.get(ay) - cyl.centre_m[0];
    let dz = x.get(az) - cyl.centre_m[1];
    let dist = (dy * dy + dz * dz).sqrt();
    if dist == 0.0 {
        return None;
    }
    let (gap, ty, tz) = if dist > cyl.radius_m {
        let fact = (dist - cyl.radius_m) / dist;
        (dist - cyl.radius_m - radius, dy * fact, dz * fact)
    } else {
        let fact = (cyl.radius_m - dist) / dist;
        (cyl.radius_m - dist - radius, -(dy * fact), -(dz * fact))
    };
    if gap > 0.0 {
        return None;
    }
    let mut delta = Vec3::ZERO;
    delta.set(ay, ty);
    delta.set(az, tz);
    Some(ContactGeometry::wall(radius, delta, -gap))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_contact_points_to_the_axis() {
        let c = Cylinder::new(2, 1e-3, [0.0, 0.0]).unwrap();
        let g = geometry(Vec3::new(0.0, 0.95e-3, 0.3), 0.6e-4, &c).unwrap();
        assert!((g.deltan - 1e-5).abs() < 1e-15);
        assert!((g.en - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
        assert!(geometry(Vec3::new(0.0, 0.5e-3, 0.0), 0.6e-4, &c).is_none());
    }
}
