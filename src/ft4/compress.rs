//! Compressibility (`docs/ft4-procedures.md#compressibility`): a vented
//! piston loads the filled bed step by step and holds each normal stress
//! until the piston creeps no more; compressibility = piston travel /
//! initial bed height at each step, the response at the top stress.

use super::series::ToolSeries;
use super::{FinishedRun, Ft4Test, TestDetails, TestReport};
use crate::config::scene::{InitialHeight, TestKind};
use crate::deck::{DeckError, Planner, StageKind, StageSpec, mesh};
use crate::engine::{Failure, SetPointSummary};
use crate::report::run_figures;
use crate::responses::series::columns;
use crate::responses::{CompressTest, ExtractOptions, ResponseError, StageSeries, compress_test, inertial_number_of_compression, max_speed_m_s};
use serde_json::json;

/// Stage name of the compression.
pub const COMPRESS: &str = "compress";

/// The compressibility test.
pub struct Compress;

/// Add the flat disc the piston and the wall-friction disc share.
pub(super) fn disc_mesh(p: &mut Planner) {
    let r = p.geometry.tool_radius_m;
    p.mesh("disc.stl", "disc", || mesh::disc(r, 0.0, 3, false));
}

/// One hold per set point; travel counts from the initial bed top
/// `bed_top_m` (the split surface where the piston met it, or the rim).
fn extract(s: &ToolSeries, steps_pa: &[f64], bed_top_m: f64, o: &ExtractOptions) -> Result<(CompressTest, Vec<StageSeries>), ResponseError> {
    let holds = s.holds(steps_pa, false)?;
    let test = compress_test(0.0, bed_top_m, &holds, o)?;
    Ok((test, holds.into_iter().map(|(h, _)| h).collect()))
}

/// The piston height where it met the split surface: the first sample
/// whose σ reaches `fraction` of the first set point [m].
fn contact_height_m(s: &ToolSeries, first_step_pa: f64, fraction: f64) -> Result<f64, ResponseError> {
    let all = s.select(Some("approach"), |_, _, _| true)?;
    let (sigma, z) = (all.column(columns::NORMAL_STRESS_PA)?, all.column(columns::HEAD_Z_M)?);
    let threshold = fraction * first_step_pa;
    sigma.iter().zip(z).find(|(sg, _)| **sg >= threshold).map(|(_, z)| *z).ok_or_else(|| ResponseError::InvalidParameter {
        what: format!("stage `{}`", s.name),
        message: format!("the piston never carried {threshold} Pa ({fraction} of the first step): it never met the bed"),
    })
}

/// The largest inertial number of the loading: per step, the fastest piston
/// speed of its rows at that step's set point (`None` without a height column).
fn loading_inertial_number(run: &FinishedRun, holds: &[StageSeries], steps_pa: &[f64]) -> Option<f64> {
    let m = &run.scene.material;
    let h = run.manifest.geometry.vessel_height_m;
    holds
        .iter()
        .zip(steps_pa)
        .filter_map(|(s, &sigma)| {
            let v = max_speed_m_s(s.column(columns::TIME_S).ok()?, s.column(columns::HEAD_Z_M).ok()?);
            inertial_number_of_compression(v, h, m.diameter_m, sigma, m.density_kg_m3).ok()
        })
        .reduce(f64::max)
}

impl Ft4Test for Compress {
    fn kind(&self) -> TestKind {
        TestKind::Compress
    }

    fn plan(&self, p: &mut Planner) -> Result<(), DeckError> {
        let cs = &p.scene.compress;
        let mut c = p.test_context(COMPRESS)?;
        c.insert("tool", &p.disc_tool("piston"));
        let caps: Vec<u64> = cs.steps_pa.iter().map(|&s| p.loading_max_windows(COMPRESS, s)).collect();
        let steps: Vec<_> = cs.steps_pa.iter().zip(&caps).map(|(&s, cap)| json!({"pa": s, "vmax": p.tool_speed_m_s(s), "max_windows": cap})).collect();
        c.insert("vmax", &steps[0]["vmax"]);
        c.insert("steps", &steps);
        c.insert("creep_tolerance", &cs.creep_tolerance);
        c.insert("creep", &json!([{"q": "zw", "scale": p.geometry.vessel_height_m, "tol": cs.creep_tolerance}]));
        c.insert("creep_windows", &cs.creep_windows);
        let spec = StageSpec {
            name: COMPRESS.into(),
            kind: StageKind::Compress { steps_pa: cs.steps_pa.clone() },
            depends_on: Some(p.start()?.stage.clone()),
            restart: None,
            cost_steps: cs.steps_pa.len() as u64 * (p.loop_cap_steps() + p.window_steps()),
            allowance_steps: p.allowance_steps(&caps),
            reference_speed_m_s: cs.steps_pa.iter().map(|&s| p.tool_speed_m_s(s)).fold(0.0, f64::max),
        };
        p.stage(spec, "compress.tera", &c)?;
        disc_mesh(p);
        Ok(())
    }

    fn evaluate(&self, run: &FinishedRun) -> Option<Result<TestReport, Failure>> {
        let st = run.manifest.stage(COMPRESS)?;
        let StageKind::Compress { steps_pa } = &st.kind else { return None };
        let s = run.series(st)?;
        let cs = &run.scene.compress;
        let top = match cs.initial_height {
            InitialHeight::Rim => Ok(run.manifest.geometry.vessel_height_m),
            InitialHeight::Contact => contact_height_m(&s, steps_pa[0], cs.contact_fraction),
        };
        let (c, holds) = match top.and_then(|top| extract(&s, steps_pa, top, &run.options_for(COMPRESS))) {
            Ok(c) => c,
            Err(e) => return Some(Err(Failure::extraction(COMPRESS, e.to_string()))),
        };
        let mut rep = TestReport::new(c.responses(), TestDetails::Compress(Box::new(c.clone())));
        rep.set_points = c.holds.iter().map(|h| SetPointSummary::of(&h.stage, &h.set_point)).collect();
        rep.warnings = super::kept_window_warnings(&c.holds);
        rep.inertial_numbers.extend(loading_inertial_number(run, &holds, steps_pa).map(|i| (COMPRESS.to_string(), i)));
        rep.figures.push(run.figure("figures/compressibility.svg", |p| run_figures::compressibility(p, &c)));
        Some(Ok(rep))
    }
}
