//! Wall friction (`docs/ft4-procedures.md#wall-friction`): a disc of wall
//! material consolidates the bed, then rotates while holding each of a
//! decreasing series of normal stresses; the wall friction angle is
//! atan(slope) of the steady τ against σ.

use super::compress::disc_mesh;
use super::series::ToolSeries;
use super::{FinishedRun, Ft4Test, TestDetails, TestReport};
use crate::config::scene::TestKind;
use crate::deck::{DeckError, Planner, StageKind, StageSpec};
use crate::engine::{Failure, SetPointSummary};
use crate::report::run_figures;
use crate::responses::{ExtractOptions, ResponseError, WallFrictionTest, wall_friction_test};
use serde_json::json;

/// Stage name of the wall-friction test.
pub const WALLFRIC: &str = "wallfric";

/// The wall-friction test.
pub struct WallFriction;

/// One rotating hold per decreasing set point.
fn extract(s: &ToolSeries, steps_pa: &[f64], o: &ExtractOptions) -> Result<WallFrictionTest, ResponseError> {
    wall_friction_test(&s.holds(steps_pa, true)?, o)
}

impl Ft4Test for WallFriction {
    fn kind(&self) -> TestKind {
        TestKind::Wallfric
    }

    fn plan(&self, p: &mut Planner) -> Result<(), DeckError> {
        let wf = &p.scene.wallfric;
        let mut c = p.test_context(WALLFRIC)?;
        c.insert("tool", &p.disc_tool("disc"));
        c.insert("consolidation_pa", &wf.consolidation_pa);
        c.insert("vmax", &p.tool_speed_m_s(wf.consolidation_pa));
        let consolidate = p.loading_max_windows(WALLFRIC, wf.consolidation_pa);
        c.insert("consolidate_max_windows", &consolidate);
        let r = p.geometry.tool_radius_m;
        let n = &p.scene.numerics;
        let first_min = wf.first_step_min_windows(p.scene.material.diameter_m, n.window_steps, p.stage_dt_s(WALLFRIC));
        if first_min + n.steady_windows > n.max_windows {
            return Err(DeckError::Scene(format!(
                "wallfric.min_travel_d = {} d needs {first_min} windows of the first step, more than numerics.max_windows = {} leaves for the {} steady windows; raise numerics.max_windows or lower the travel",
                wf.min_travel_d, n.max_windows, n.steady_windows
            )));
        }
        let step = |k: usize, s: f64| json!({"pa": s, "omega": wf.step_tip_speed_m_s(s) / r, "vmax": p.tool_speed_m_s(s), "min_windows": if k == 0 { first_min } else { 0 }});
        let steps: Vec<_> = wf.steps_pa.iter().enumerate().map(|(k, &s)| step(k, s)).collect();
        c.insert("steps", &steps);
        c.insert("tip_speed", &wf.tip_speed_m_s);
        let spec = StageSpec {
            name: WALLFRIC.into(),
            kind: StageKind::Wallfric { consolidation_pa: wf.consolidation_pa, steps_pa: wf.steps_pa.clone() },
            depends_on: Some(p.start()?.stage.clone()),
            restart: None,
            cost_steps: p.loop_cap_steps() + wf.steps_pa.len() as u64 * (p.loop_cap_steps() + p.window_steps()),
            allowance_steps: p.allowance_steps(&[consolidate]),
            reference_speed_m_s: wf.steps_pa.iter().map(|&s| wf.step_tip_speed_m_s(s).max(p.tool_speed_m_s(s))).fold(p.tool_speed_m_s(wf.consolidation_pa), f64::max),
        };
        p.stage(spec, "wallfric.tera", &c)?;
        disc_mesh(p);
        Ok(())
    }

    fn evaluate(&self, run: &FinishedRun) -> Option<Result<TestReport, Failure>> {
        let st = run.manifest.stage(WALLFRIC)?;
        let StageKind::Wallfric { steps_pa, .. } = &st.kind else { return None };
        let s = run.series(st)?;
        let w = match extract(&s, steps_pa, &run.options_for(WALLFRIC)) {
            Ok(w) => w,
            Err(e) => return Some(Err(Failure::extraction(WALLFRIC, e.to_string()))),
        };
        let mut rep = TestReport::new(w.responses(), TestDetails::Wallfric(Box::new(w.clone())));
        rep.set_points = w.stages.iter().map(|h| SetPointSummary::of(&h.stage, &h.set_point)).collect();
        rep.warnings = super::kept_window_warnings(&w.stages);
        // The largest I of the steps (the lowest σ at one speed).
        let largest = w.stages.iter().filter_map(|h| run.inertial_number(h.omega_rad_s, s.radius_m, h.normal_stress_pa)).reduce(f64::max);
        rep.inertial_numbers.extend(largest.map(|i| (WALLFRIC.to_string(), i)));
        rep.figures.push(run.figure("figures/wall-locus.svg", |p| run_figures::wall_locus(p, &w)));
        Some(Ok(rep))
    }
}
