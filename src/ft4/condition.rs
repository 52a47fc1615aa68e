//! The FT4 conditioning cycle and split
//! (`docs/ft4-procedures.md#conditioning-and-split`): from the settled,
//! overfilled vessel, the two-bladed twisted blade traverses the bed down
//! to near the floor and back up along a helix, the bed settles, and the
//! excess above the rim is split off; `condition.restart` is then where
//! every test starts. With `cycles = 0` the fill is split at once
//! ([`super::fill`]).

use super::FinishedRun;
use super::fill::{FILL, settle_ke_j};
use crate::engine::Failure;
use crate::responses::{Bed, bed as bed_of};
use crate::deck::{DeckError, Planner, StageKind, StageSpec, StartPoint, mesh};
use serde_json::json;

/// Stage name of the conditioning.
pub const CONDITION: &str = "condition";
/// The restart it writes.
pub const CONDITION_RESTART: &str = "condition.restart";

/// Add the conditioning stage (nothing when `conditioning.cycles` is 0).
pub fn plan(p: &mut Planner) -> Result<(), DeckError> {
    let c = p.scene.conditioning.clone();
    if c.cycles == 0 {
        return Ok(());
    }
    let g = &p.geometry;
    let radius = c.blade_diameter_fraction * g.vessel_radius_m;
    let height = c.blade_height_fraction * 2.0 * radius;
    let z_low = c.bottom_clearance_fraction * g.vessel_height_m + height / 2.0;
    let gap = 0.6 * g.d_max_m;
    let axial = c.axial_speed_m_s();
    let mut ctx = p.context(CONDITION);
    ctx.insert("cycles", &c.cycles);
    ctx.insert("blade", &json!({"radius": radius, "height": height, "z_low": z_low, "gap": gap}));
    ctx.insert("helix_angle", &c.helix_angle_deg);
    ctx.insert("tip_speed", &c.tip_speed_m_s);
    ctx.insert("axial_speed", &axial);
    // Negative: the right-handed helicoid blades then lift the powder ahead of them.
    ctx.insert("omega", &(-c.tip_speed_m_s / radius));
    ctx.insert("settle_ke", &settle_ke_j(p));
    ctx.insert("max_settle_windows", &p.scene.numerics.max_settle_windows);
    ctx.insert("split", &p.scene.conditioning.split);
    // The bed top is below the insertion column's top: a traverse is at most that far.
    let traverse_steps = ((g.insert_top_m + gap + height / 2.0 - z_low) / (axial * p.stage_dt_s("condition"))).ceil() as u64;
    let spec = StageSpec {
        name: CONDITION.into(),
        kind: StageKind::Condition { cycles: c.cycles },
        depends_on: Some(FILL.into()),
        restart: Some(CONDITION_RESTART.into()),
        cost_steps: 2 * c.cycles as u64 * traverse_steps + (p.scene.numerics.max_settle_windows as u64 + 1) * p.window_steps(),
        allowance_steps: 0,
        reference_speed_m_s: c.tip_speed_m_s,
    };
    p.stage(spec, "condition.tera", &ctx)?;
    let (hub, angle) = (c.hub_fraction * radius, c.blade_tip_angle_deg);
    p.mesh("blade.stl", "blade", || mesh::conditioning_blade(radius, hub, height, angle, 6, 3));
    p.start = Some(StartPoint { stage: CONDITION.into(), restart: CONDITION_RESTART.into() });
    Ok(())
}

/// The bed the tests started from: the last row of the preparing stage's
/// series (`atoms`, `mass`: after the split); `None` when that stage did
/// not finish (its failure is on record).
pub fn bed(run: &FinishedRun) -> Option<Result<Bed, Failure>> {
    let name = [CONDITION, FILL].into_iter().find(|n| run.manifest.stage(n).is_some())?;
    let stage = run.manifest.stage(name)?;
    let table = run.outcomes.get(name).filter(|o| o.is_ok())?.series.as_ref()?;
    let last = |col: &str| table.column(col).ok().and_then(|c| c.last().copied());
    let g = &run.manifest.geometry;
    let got = match (last("atoms"), last("mass")) {
        (Some(n), Some(m)) => bed_of(&stage.name, n as u64, m, g.vessel_radius_m, g.vessel_height_m, run.scene.material.density_kg_m3).map_err(|e| e.to_string()),
        _ => Err(format!("{} has no `atoms` and `mass` columns", crate::deck::SERIES_FILE)),
    };
    Some(got.map_err(|m| Failure::extraction(name, m)))
}
