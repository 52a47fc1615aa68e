//! VTK output of a native stage (legacy ASCII `.vtk`, POLYDATA), for
//! ParaView: with `numerics.dumps = true`, once per window, the particles
//! (`particles.<step>.vtk`: points with radius, velocity and angular
//! velocity; checked with VTK's own `vtkPolyDataReader`) and each mesh wall (`mesh<k>.<step>.vtk`: its triangles), as
//! the decks' `dump … custom` writes theirs.

use crate::dem::System;
use crate::dem::model::cohesion::Cohesion;
use crate::dem::walls::WallShape;
use std::fmt::Write as _;
use std::path::Path;

/// The particles of `sys` as a VTK file.
pub fn particles<C: Cohesion>(sys: &System<C>) -> String {
    let p = &sys.particles;
    let n = p.len();
    let mut s = format!("# vtk DataFile Version 3.0\nft4cal native particles, step {}\nASCII\nDATASET POLYDATA\nPOINTS {n} double\n", sys.step);
    for x in &p.x {
        let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for k in 0..n {
        let _ = writeln!(s, "1 {k}");
    }
    let _ = writeln!(s, "POINT_DATA {n}\nSCALARS radius double 1\nLOOKUP_TABLE default");
    for r in &p.radius {
        let _ = writeln!(s, "{r:e}");
    }
    // The velocity as the active vectors; the angular velocity as a field
    // array (a legacy reader takes only one VECTORS block by default).
    let _ = writeln!(s, "VECTORS velocity double");
    for x in &p.v {
        let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
    }
    let _ = writeln!(s, "FIELD point_arrays 1\nangular_velocity 3 {n} double");
    for x in &p.omega {
        let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
    }
    s
}

/// The triangles of mesh wall `w` of `sys` as a VTK file (`None` for a primitive wall).
pub fn mesh<C: Cohesion>(sys: &System<C>, w: usize) -> Option<String> {
    let WallShape::Mesh(m) = &sys.walls.get(w)?.shape else { return None };
    let t = m.triangles();
    let mut s = format!("# vtk DataFile Version 3.0\nft4cal native mesh {w}, step {}\nASCII\nDATASET POLYDATA\nPOINTS {} double\n", sys.step, 3 * t.len());
    for c in t.iter().flat_map(|t| t.corners) {
        let _ = writeln!(s, "{:e} {:e} {:e}", c.x, c.y, c.z);
    }
    let _ = writeln!(s, "POLYGONS {} {}", t.len(), 4 * t.len());
    for k in 0..t.len() {
        let _ = writeln!(s, "3 {} {} {}", 3 * k, 3 * k + 1, 3 * k + 2);
    }
    Some(s)
}

/// Write the particles and every mesh wall of `sys` into `dir`.
pub fn write<C: Cohesion>(sys: &System<C>, dir: &Path) -> std::io::Result<()> {
    crate::util::write_atomic(&dir.join(format!("particles.{}.vtk", sys.step)), particles(sys).as_bytes())?;
    for w in 0..sys.walls.len() {
        if let Some(text) = mesh(sys, w) {
            crate::util::write_atomic(&dir.join(format!("mesh{w}.{}.vtk", sys.step)), text.as_bytes())?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::contact::ContactLaw;
    use crate::dem::material::{Elastic, PairCoefficients};
    use crate::dem::mesh::Mesh;
    use crate::dem::model::cohesion::NoCohesion;
    use crate::dem::particles::ParticleInit;
    use crate::dem::walls::Wall;
    use crate::dem::contact::sphere_triangle::Triangle;
    use crate::dem::Vec3;

    /// The files are what ParaView's legacy reader takes: counts that match
    /// the rows, one vertex cell per particle, one polygon per triangle.
    #[test]
    fn particles_and_meshes_are_legacy_vtk_polydata() {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let law = ContactLaw::new(PairCoefficients::new(m, m, 0.5, 0.3).unwrap(), NoCohesion);
        let mut sys = System::new(law, 1e-7).unwrap();
        for k in 0..3 {
            sys.add_particle(ParticleInit { x: Vec3::new(k as f64 * 1e-3, 0.0, 0.0), v: Vec3::new(0.0, 0.0, -1.0), omega: Vec3::ZERO, radius_m: 1e-4, density_kg_m3: 1540.0 }).unwrap();
        }
        let tri = Triangle::new(Vec3::new(0.0, 0.0, -1e-3), Vec3::new(1e-3, 0.0, -1e-3), Vec3::new(0.0, 1e-3, -1e-3)).unwrap();
        sys.walls.push(Wall::new(WallShape::Mesh(Mesh::new(vec![tri]).unwrap()), law));
        let p = particles(&sys);
        assert!(p.starts_with("# vtk DataFile Version 3.0\n") && p.contains("POINTS 3 double\n") && p.contains("VERTICES 3 6\n1 0\n1 1\n1 2\n"));
        assert!(p.contains("POINT_DATA 3\nSCALARS radius double 1\nLOOKUP_TABLE default\n1e-4\n") && p.contains("VECTORS velocity double\n0e0 0e0 -1e0\n"));
        assert!(p.contains("FIELD point_arrays 1\nangular_velocity 3 3 double\n0e0 0e0 0e0\n"));
        let t = mesh(&sys, 0).unwrap();
        assert!(t.contains("POINTS 3 double\n") && t.contains("POLYGONS 1 4\n3 0 1 2\n"), "{t}");
    }
}
