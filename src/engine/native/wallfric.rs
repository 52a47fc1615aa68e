//! The wall friction natively (`templates/wallfric.tera`): the disc of
//! wall material starts a gap above the bed, consolidates it without
//! turning, then turns at each step's speed while holding each normal
//! stress in turn until τ is steady.

use super::params::Wallfric;
use super::stage::{StageRun, Stop};
use super::tool::{HoldLimits, Spin, hold, place};
use crate::dem::contact::ContactLaw;
use crate::dem::model::cohesion::Cohesion;

/// Run the wall friction on the prepared vessel of `run`; `disc_stl` is the
/// disc's mesh, `law` its contact law.
pub fn run<C: Cohesion>(run: &mut StageRun<C>, p: &Wallfric, disc_stl: &str, law: ContactLaw<C>) -> Result<(), Stop> {
    let mut ctl = place(run, &p.tool, disc_stl, law)?;
    let c = &p.common;
    ctl.set(p.consolidation_pa, p.vmax);
    hold(run, &mut ctl, "consolidate", &[], HoldLimits { max_windows: p.consolidate_max_windows, min_windows: 0, span: 1 })?;
    for (k, s) in p.steps.iter().enumerate() {
        ctl.set(s.pa, s.vmax);
        ctl.spin = Spin::At(s.omega);
        let limits = HoldLimits { max_windows: c.max_windows, min_windows: s.min_windows, span: c.steady_windows };
        hold(run, &mut ctl, &format!("step{}", k + 1), &p.steady_tau, limits)?;
    }
    Ok(())
}
