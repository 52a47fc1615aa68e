//! Sphere–sphere contact geometry (LIGGGHTS `pair gran`).

use super::ContactGeometry;
use crate::dem::Vec3;

/// Contact of sphere i (centre `xi`, radius `ri` [m]) with sphere j, or
/// `None` when |x_i - x_j| ≥ r_i + r_j. δn = r_i + r_j - |x_i - x_j|,
/// e_n = (x_i - x_j)/|x_i - x_j|.
#[inline(always)]
pub fn geometry(xi: Vec3, ri: f64, xj: Vec3, rj: f64) -> Option<ContactGeometry> {
    let delta = Vec3::new(xi.x - xj.x, xi.y - xj.y, xi.z - xj.z);
    let rsq = delta.x * delta.x + delta.y * delta.y + delta.z * delta.z;
    let radsum = ri + rj;
    if rsq >= radsum * radsum {
        return None;
    }
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let en = Vec3::new(delta.x * rinv, delta.y * rinv, delta.z * rinv);
    let deltan = radsum - r;
    Some(ContactGeometry {
        delta,
        r,
        rinv,
        en,
        deltan,
        lever_overlap: deltan,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlap_and_normal() {
        let g = geometry(Vec3::new(0.0, 0.0, 1.9e-4), 1e-4, Vec3::ZERO, 1e-4).unwrap();
        assert!((g.deltan - 1e-5).abs() < 1e-18);
        assert_eq!(g.en, Vec3::new(0.0, 0.0, 1.0));
        assert!(geometry(Vec3::new(0.0, 0.0, 2e-4), 1e-4, Vec3::ZERO, 1e-4).is_none());
    }
}
