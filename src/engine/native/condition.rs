//! The conditioning natively (`templates/condition.tera`): the blade mesh
//! starts a gap above the bed, traverses down to its lowest height and back
//! up, `cycles` times, turning at ω while moving at the axial speed; it is
//! then taken out, the bed settles and is split at the rim, and one more
//! window runs.

use super::params::Condition;
use super::stage::{KineticMean, Settling, StageRun, Stepper, Stop, WindowMean, settle};
use super::tool::add_mesh;
use crate::dem::System;
use crate::dem::contact::ContactLaw;
use crate::dem::model::cohesion::Cohesion;
use crate::dem::walls::AxialMotion;

/// The settling stepper with the blade's force and torque in the rows
/// (`fz tz`, zero once the blade is out).
struct WithBlade {
    settling: Settling,
    blade: Option<usize>,
}

impl KineticMean for WithBlade {
    fn take_ke(&mut self) -> f64 {
        self.settling.take_ke()
    }
}

impl<C: Cohesion> Stepper<C> for WithBlade {
    fn after(&mut self, sys: &System<C>, step: u64) {
        Stepper::<C>::after(&mut self.settling, sys, step);
    }

    fn row(&self, sys: &System<C>, phase: f64) -> Vec<f64> {
        let mut row = Stepper::<C>::row(&self.settling, sys, phase);
        let l = self.blade.map(|b| sys.walls[b].load()).unwrap_or_default();
        row.insert(4, l.force_n.z);
        row.insert(5, l.torque_n_m.z);
        row
    }
}

/// The series columns of the conditioning.
pub const COLUMNS: &str = "atoms mass ke ztop fz tz phase";

/// Run the conditioning on the filled vessel of `run`; `blade_stl` is the
/// blade mesh, `law` its contact law.
pub fn run<C: Cohesion>(run: &mut StageRun<C>, p: &Condition, blade_stl: &str, law: ContactLaw<C>) -> Result<(), Stop> {
    let z_high = run.z_top() + p.blade.gap + p.blade.height / 2.0;
    let blade = add_mesh(&mut run.sys, blade_stl, z_high, 0.0, law)?;
    run.tool = Some(blade);
    let traverse = ((z_high - p.blade.z_low) / (p.axial_speed * p.common.dt)).floor().max(0.0) as u64;
    run.say(&format!("FT4CAL conditioning traverse {traverse} steps from {z_high:e} m to {:e} m", p.blade.z_low));
    let mut stepper = WithBlade { settling: Settling { sample_every: p.common.sample_every, ke: WindowMean::default() }, blade: Some(blade) };
    for _ in 0..p.cycles {
        for vz in [-p.axial_speed, p.axial_speed] {
            run.sys.walls[blade].set_motion(AxialMotion { vz_m_s: vz, omega_rad_s: p.omega }).map_err(|e| Stop::Error(e.to_string()))?;
            run.advance(traverse, &mut stepper)?;
        }
    }
    run.sys.walls.remove(blade);
    run.tool = None;
    stepper.blade = None;
    stepper.settling.ke = WindowMean::default();
    settle(run, &mut stepper, p.settle.settle_ke, p.settle.max_settle_windows)?;
    run.split(p.settle.split);
    run.phase = 1.0;
    run.advance(p.common.window, &mut stepper)?;
    let p = &run.sys.particles;
    let (n, m) = (p.len(), p.mass.iter().sum::<f64>());
    run.say(&format!("FT4CAL conditioned atoms={n} mass={m:e}"));
    Ok(())
}
