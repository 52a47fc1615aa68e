//! The compression natively (`templates/compress.tera`): the vented piston
//! starts a gap above the highest particle centre and holds each normal
//! stress in turn, at most at its quasi-static speed, until the piston's
//! height creeps no more.

use super::params::Compress;
use super::stage::{StageRun, Stop};
use super::tool::{HoldLimits, hold, place};
use crate::dem::contact::ContactLaw;
use crate::dem::model::cohesion::Cohesion;

/// Run the compression on the prepared vessel of `run`; `disc_stl` is the
/// piston's mesh, `law` its contact law.
pub fn run<C: Cohesion>(run: &mut StageRun<C>, p: &Compress, disc_stl: &str, law: ContactLaw<C>) -> Result<(), Stop> {
    let mut ctl = place(run, &p.tool, disc_stl, law)?;
    for (k, s) in p.steps.iter().enumerate() {
        ctl.set(s.pa, s.vmax);
        let limits = HoldLimits { max_windows: s.max_windows, min_windows: 0, span: p.creep_windows };
        hold(run, &mut ctl, &format!("step{}", k + 1), &p.creep, limits)?;
    }
    Ok(())
}
