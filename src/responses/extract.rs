//! Stage series → responses: the per-test extraction the engines' output
//! goes through (see the module doc of [`crate::responses`]).

use super::compress::{CompressibilityCurve, CompressionStep, compressibility_curve};
use super::locus::{YieldLocus, YieldPoint, yield_locus};
use super::mohr::{MohrAnalysis, mohr_analysis_on_locus};
use super::peak::{PeakCriterion, YieldPeak, yield_peak};
use super::series::{StageSeries, columns};
use super::setpoint::{DEFAULT_SET_POINT_TOLERANCE, SetPointCheck, set_point_check};
use super::stats::mean;
use super::steady::{SteadyCriterion, SteadyState, steady_state};
use super::wall::{WallFriction, wall_friction};
use super::{ResponseError, ResponseKey};
use serde::Serialize;

/// Criteria used by the stage extractions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExtractOptions {
    pub steady: SteadyCriterion,
    pub peak: PeakCriterion,
    /// Relative set-point tolerance (warning above it).
    pub set_point_tolerance: f64,
}

impl Default for ExtractOptions {
    fn default() -> Self {
        ExtractOptions {
            steady: SteadyCriterion::default(),
            peak: PeakCriterion::default(),
            set_point_tolerance: DEFAULT_SET_POINT_TOLERANCE,
        }
    }
}

/// A held stage: steady τ (or head height) and the normal stress achieved
/// over the same window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyStage {
    pub stage: String,
    /// Steady window of the tested column.
    pub steady: SteadyState,
    /// Mean σ over the steady window [Pa].
    pub normal_stress_pa: f64,
    pub set_point: SetPointCheck,
}

/// Steady-state of column `column` of a held stage, with its σ set-point
/// check over the same window.
pub fn steady_stage(series: &StageSeries, column: &str, target_pa: f64, opts: &ExtractOptions) -> Result<SteadyStage, ResponseError> {
    let t = series.column(columns::TIME_S)?;
    let v = series.column(column)?;
    let sigma = series.column(columns::NORMAL_STRESS_PA)?;
    let steady = steady_state(&format!("stage `{}` column `{column}`", series.stage), t, v, &opts.steady)?;
    let window = &sigma[steady.start_index..=steady.end_index];
    Ok(SteadyStage {
        stage: series.stage.clone(),
        steady,
        normal_stress_pa: mean(window),
        set_point: set_point_check(&series.stage, target_pa, window, opts.set_point_tolerance)?,
    })
}

/// One yield stage: the peak of τ and σ at it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct YieldStage {
    pub stage: String,
    pub peak: YieldPeak,
    /// (σ, τ) at the peak: σ is the mean over the smoothing window around
    /// the peak, τ the smoothed peak value [Pa].
    pub point: YieldPoint,
    /// Set-point check over the same smoothing window.
    pub set_point: SetPointCheck,
}

/// Yield point of one stage series (columns `time_s`, `shear_stress_pa`,
/// `normal_stress_pa`).
pub fn yield_stage(series: &StageSeries, target_pa: f64, opts: &ExtractOptions) -> Result<YieldStage, ResponseError> {
    let t = series.column(columns::TIME_S)?;
    let tau = series.column(columns::SHEAR_STRESS_PA)?;
    let sigma = series.column(columns::NORMAL_STRESS_PA)?;
    let peak = yield_peak(&format!("stage `{}` shear stress", series.stage), t, tau, &opts.peak)?;
    let half = peak.smoothing_samples / 2;
    let a = peak.index.saturating_sub(half);
    let b = (peak.index + half).min(sigma.len() - 1);
    let window = &sigma[a..=b];
    Ok(YieldStage {
        stage: series.stage.clone(),
        point: YieldPoint {
            normal_stress_pa: mean(window),
            shear_stress_pa: peak.value,
        },
        peak,
        set_point: set_point_check(&series.stage, target_pa, window, opts.set_point_tolerance)?,
    })
}

/// Result of a shear-cell test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShearTest {
    /// Pre-shear stage (steady τ).
    pub pre_shear: SteadyStage,
    pub yield_stages: Vec<YieldStage>,
    pub locus: YieldLocus,
    /// Mohr analysis; `None` with the reason in `mohr_note` when neither
    /// construction applies.
    pub mohr: Option<MohrAnalysis>,
    pub mohr_note: Option<String>,
}

impl ShearTest {
    /// `pre_shear_stress` [kPa], `yield_slope` [-], `yield_intercept` [kPa].
    pub fn responses(&self) -> Vec<(ResponseKey, f64)> {
        vec![
            (ResponseKey::PreShearStress, self.pre_shear.steady.mean / 1e3),
            (ResponseKey::YieldSlope, self.locus.slope()),
            (ResponseKey::YieldIntercept, self.locus.intercept_kpa()),
        ]
    }
}

/// Shear test: pre-shear stage (target σ_pre) and yield stages with their
/// targets σ_k [Pa]. The Mohr analysis uses the through-pre-shear-point
/// construction and falls back to tangent-at-σ_pre (noted in `mohr_note`)
/// when the pre-shear point lies above the locus.
pub fn shear_test(
    pre_shear: &StageSeries,
    pre_shear_target_pa: f64,
    yields: &[(StageSeries, f64)],
    opts: &ExtractOptions,
) -> Result<ShearTest, ResponseError> {
    let pre = steady_stage(pre_shear, columns::SHEAR_STRESS_PA, pre_shear_target_pa, opts)?;
    let stages = yields
        .iter()
        .map(|(s, target)| yield_stage(s, *target, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let points: Vec<YieldPoint> = stages.iter().map(|s| s.point).collect();
    let locus = yield_locus(&points)?;
    let (sigma_pre, tau_pre) = (pre.normal_stress_pa, pre.steady.mean);
    let (mohr, mohr_note) = match MohrAnalysis::from_locus(&locus, sigma_pre, tau_pre) {
        Ok(m) => (Some(m), None),
        Err(first) => match mohr_analysis_on_locus(locus.slope(), locus.intercept_pa(), sigma_pre) {
            Ok(m) => (Some(m), Some(format!("{first}; used the tangent-at-σ_pre construction"))),
            Err(second) => (None, Some(format!("{first}; {second}"))),
        },
    };
    Ok(ShearTest {
        pre_shear: pre,
        yield_stages: stages,
        locus,
        mohr,
        mohr_note,
    })
}

/// Result of a compressibility test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompressTest {
    /// One per held step: steady piston height and set-point check.
    pub holds: Vec<SteadyStage>,
    pub curve: CompressibilityCurve,
    /// Compressibility at the top stress [%].
    pub top_percent: f64,
}

impl CompressTest {
    /// `compressibility` [%].
    pub fn responses(&self) -> Vec<(ResponseKey, f64)> {
        vec![(ResponseKey::Compressibility, self.top_percent)]
    }
}

/// Compressibility test from one series per held step (columns `time_s`,
/// `head_z_m`, `normal_stress_pa`) with its target σ [Pa]; the piston height
/// of a step is the mean of the steady window of `head_z_m`, its stress the
/// achieved mean σ over that window. See [`compressibility_curve`] for the
/// definition of travel and initial height.
pub fn compress_test(floor_z_m: f64, bed_top_z_m: f64, holds: &[(StageSeries, f64)], opts: &ExtractOptions) -> Result<CompressTest, ResponseError> {
    let holds = holds
        .iter()
        .map(|(s, target)| steady_stage(s, columns::HEAD_Z_M, *target, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let steps: Vec<CompressionStep> = holds
        .iter()
        .map(|h| CompressionStep {
            normal_stress_pa: h.normal_stress_pa,
            piston_z_m: h.steady.mean,
        })
        .collect();
    let curve = compressibility_curve(floor_z_m, bed_top_z_m, &steps)?;
    let top_percent = curve.at_top_stress().map(|p| p.percent).unwrap_or(f64::NAN);
    Ok(CompressTest {
        holds,
        curve,
        top_percent,
    })
}

/// Result of a wall-friction test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallFrictionTest {
    pub stages: Vec<SteadyStage>,
    pub wall: WallFriction,
}

impl WallFrictionTest {
    /// `wall_friction_angle` [deg].
    pub fn responses(&self) -> Vec<(ResponseKey, f64)> {
        vec![(ResponseKey::WallFrictionAngle, self.wall.angle_deg)]
    }
}

/// Wall friction from one series per normal-stress stage (columns
/// `time_s`, `shear_stress_pa`, `normal_stress_pa`) with its target σ [Pa]:
/// steady τ and achieved σ per stage, then [`wall_friction`].
pub fn wall_friction_test(stages: &[(StageSeries, f64)], opts: &ExtractOptions) -> Result<WallFrictionTest, ResponseError> {
    let stages = stages
        .iter()
        .map(|(s, target)| steady_stage(s, columns::SHEAR_STRESS_PA, *target, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let sigma: Vec<f64> = stages.iter().map(|s| s.normal_stress_pa).collect();
    let tau: Vec<f64> = stages.iter().map(|s| s.steady.mean).collect();
    Ok(WallFrictionTest {
        wall: wall_friction(&sigma, &tau)?,
        stages,
    })
}
