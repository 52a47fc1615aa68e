//! The compression natively (`templates/compress.tera`): the vented piston
//! starts a gap above the highest particle centre and holds each normal
//! stress in turn, at most at its quasi-static speed, until the piston's
//! height creeps no more.

use super::params::Compress;
use super::stage::{StageRun, Stop};
use super::tool::{Controller, add_mesh, hold};
use crate::dem::contact::ContactLaw;
use crate::dem::model::cohesion::Cohesion;

/// The series columns of the compression.
pub const COLUMNS: &str = "target_pa fz tz z omega phase";

/// Run the compression on the prepared vessel of `run`; `disc_stl` is the
/// piston's mesh, `law` its contact law.
pub fn run<C: Cohesion>(run: &mut StageRun<C>, p: &Compress, disc_stl: &str, law: ContactLaw<C>) -> Result<(), Stop> {
    let z0 = run.z_top() + p.tool.gap;
    let wall = add_mesh(&mut run.sys, disc_stl, z0, law)?;
    run.tool = Some(wall);
    let mut ctl = Controller::new(&p.common, wall, p.tool.radius, p.tool.torque_factor, z0);
    for (k, s) in p.steps.iter().enumerate() {
        ctl.set(s.pa, s.vmax);
        hold(run, &mut ctl, &format!("step{}", k + 1), &p.creep, p.creep_windows)?;
    }
    Ok(())
}
