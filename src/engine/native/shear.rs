//! The shear cell natively (`templates/shear_pre.tera`,
//! `templates/shear_yield.tera`): the head consolidates the bed to σ_pre,
//! pre-shears it at the tip speed until τ and the head height are steady,
//! relaxes τ under a torque controller and hands its place on; each yield
//! point then unloads to σ_k, spins the head up and stops at the yield
//! rule's peak or plateau.

use super::params::{ShearPre, ShearYield};
use super::stage::{StageRun, Stop, ToolPlace};
use super::tool::{Controller, HoldLimits, Spin, add_mesh, hold, measure, place};
use crate::dem::contact::{ContactHistory, ContactLaw};
use crate::dem::model::cohesion::Cohesion;
use crate::responses::{YieldKind, YieldWatch};

/// Run the pre-shear on the prepared vessel of `run`; returns where the head ended.
pub fn pre<C: Cohesion>(run: &mut StageRun<C>, p: &ShearPre, head_stl: &str, law: ContactLaw<C>) -> Result<ToolPlace, Stop> {
    let mut ctl = place(run, &p.tool, head_stl, law)?;
    let c = &p.common;
    ctl.set(p.pre_shear_pa, p.vmax);
    hold(run, &mut ctl, "consolidate", &[], HoldLimits { max_windows: p.consolidate_max_windows, min_windows: 0, span: 1 })?;
    ctl.spin = Spin::At(p.omega);
    // Not before the minimum travel, and up to the deck's cap.
    let limits = HoldLimits { max_windows: p.preshear_max_windows, min_windows: p.preshear_min_windows, span: c.steady_windows };
    hold(run, &mut ctl, "preshear", &p.preshear_steady, limits)?;
    // T_ref: the last window's mean torque (the deck's `f_sw[2]`).
    ctl.spin = Spin::Relax { omega: p.omega, tz_ref: ctl.last_tz_n_m };
    for _ in 0..p.relax_windows {
        measure(run, &mut ctl, "relax", 2.0)?;
    }
    Ok(ToolPlace { z_m: ctl.z_m, angle_rad: ctl.angle_rad })
}

/// Run yield point `p` from the pre-shear's end: the head put back at `head`.
pub fn yield_point<C: Cohesion>(
    run: &mut StageRun<C>,
    p: &ShearYield,
    head_stl: &str,
    head: ToolPlace,
    law: ContactLaw<C>,
    contacts: Vec<(u32, u32, ContactHistory<C::History>)>,
) -> Result<(), Stop> {
    let wall = add_mesh(&mut run.sys, head_stl, head.z_m, head.angle_rad, law)?;
    run.sys.walls[wall].restore_contact_histories(contacts);
    run.tool = Some(wall);
    let c = &p.common;
    let mut ctl = Controller::new(c, wall, &p.tool, head.z_m, head.angle_rad);
    ctl.set(p.yield_pa, p.vmax);
    hold(run, &mut ctl, "unload", &[], HoldLimits { max_windows: c.max_windows, min_windows: 0, span: 1 })?;
    // Windows start at a multiple of the yield window, so each averages
    // exactly the series rows printed in it.
    let w = p.peak_window;
    let align = (w - run.sys.step % w) % w;
    run.advance(align, &mut ctl)?;
    ctl.spin = Spin::Ramp { omega: p.omega, from: run.sys.step, steps: p.ramp_steps };
    ctl.sample_every = c.print_every;
    ctl.take();
    run.phase = 1.0;
    // The extraction's own stop rule, one window at a time.
    let mut watch = YieldWatch::default();
    let mut kind = None;
    for n in 1..=p.max_peak_windows {
        run.advance(w, &mut ctl)?;
        let win = ctl.take();
        run.say(&format!("FT4CAL window peak {n} sigma={:e} tau={:e}", win.sigma_pa, win.tau_pa));
        kind = watch.push(win.tau_pa, &p.rule);
        if kind.is_some() {
            break;
        }
    }
    if kind.is_none() {
        run.say("FT4CAL capped peak");
    }
    let label = if kind == Some(YieldKind::Plateau) { "plateau" } else { "peak" };
    run.say(&format!("FT4CAL measured yield {label} tau_max={:e}", watch.best().1));
    Ok(())
}
