//! A scenario in the native engine: build the [`System`], run it, record
//! every step as LIGGGHTS' dump would.

use super::dump::{AtomState, Frame};
use super::{CohesionChoice, ContactMaterial, Scenario, WallSpec};
use crate::dem::DemError;
use crate::dem::contact::ContactLaw;
use crate::dem::material::{Elastic, PairCoefficients};
use crate::dem::mesh::Mesh;
use crate::dem::model::cohesion::{Cohesion, NoCohesion};
use crate::dem::system::{ContactSample, System};
use crate::dem::walls::{AxialMotion, Wall, WallShape};

/// What a native run records: one frame per step (0 = after the set-up
/// pass) and the contacts of that step's force evaluation.
#[derive(Debug, Clone)]
pub struct NativeRun {
    pub frames: Vec<Frame>,
    pub contacts: Vec<Vec<ContactSample>>,
}

/// Run `s` natively.
pub fn run(s: &Scenario) -> Result<NativeRun, DemError> {
    match s.cohesion {
        CohesionChoice::None => run_with(s, NoCohesion),
        CohesionChoice::Sjkr2(m) => run_with(s, m),
        CohesionChoice::Sjkr3(m) => run_with(s, m),
        CohesionChoice::SjkrHys(m) => run_with(s, m),
        CohesionChoice::Hvdw(m) => run_with(s, m),
        CohesionChoice::Hsf(m) => run_with(s, m),
    }
}

/// The system of a scenario with cohesion model `C`.
pub fn build<C: Cohesion>(s: &Scenario, cohesion: C) -> Result<System<C>, DemError> {
    let pe = Elastic::new(s.particle.young_pa, s.particle.poisson)?;
    let we = Elastic::new(s.wall.young_pa, s.wall.poisson)?;
    let coeff = |a: Elastic, b: Elastic, m: &ContactMaterial| PairCoefficients::new(a, b, m.restitution, m.friction);
    let mut pair_law = ContactLaw::new(coeff(pe, pe, &s.particle)?, cohesion);
    pair_law.normal.limit_force = s.limit_force;
    let mut wall_law = ContactLaw::new(coeff(pe, we, &s.wall)?, cohesion);
    wall_law.normal.limit_force = s.limit_force;
    let mut sys = System::new(pair_law, s.dt)?;
    sys.contact_distance_factor = s.contact_distance_factor;
    for p in &s.particles {
        sys.add_particle(*p)?;
    }
    for w in &s.walls {
        let (shape, omega) = match w {
            WallSpec::Plane(p) => (WallShape::Plane(*p), 0.0),
            WallSpec::Cylinder(c) => (WallShape::Cylinder(*c), 0.0),
            WallSpec::Mesh(m) => (WallShape::Mesh(Mesh::new(m.triangles.clone())?), m.omega_rad_s),
        };
        let mut wall = Wall::new(shape, wall_law);
        wall.set_motion(AxialMotion { vz_m_s: 0.0, omega_rad_s: omega })?;
        sys.walls.push(wall);
    }
    sys.gravity = s.gravity;
    for f in &s.forces {
        sys.add_force(*f)?;
    }
    Ok(sys)
}

fn run_with<C: Cohesion>(s: &Scenario, cohesion: C) -> Result<NativeRun, DemError> {
    let mut sys = build(s, cohesion)?;
    sys.record_contacts = true;
    let mut run = NativeRun { frames: Vec::with_capacity(s.steps as usize + 1), contacts: Vec::new() };
    sys.setup();
    record(&sys, &mut run);
    for _ in 0..s.steps {
        sys.step();
        record(&sys, &mut run);
    }
    Ok(run)
}

fn record<C: Cohesion>(sys: &System<C>, run: &mut NativeRun) {
    let p = &sys.particles;
    let atoms = (0..p.len())
        .map(|k| AtomState { x: p.x[k], v: p.v[k], f: p.f[k], omega: p.omega[k], torque: p.torque[k] })
        .collect();
    run.frames.push(Frame { step: sys.step, atoms });
    run.contacts.push(sys.contacts.clone());
}
