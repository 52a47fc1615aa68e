//! Stage series → responses: the per-test extraction the engines' output
//! goes through (see the module doc of [`crate::responses`]).

use super::compress::{CompressibilityCurve, CompressionStep, compressibility_curve};
use super::locus::{YieldLocus, YieldPoint, yield_locus};
use super::mohr::{MohrAnalysis, mohr_analysis_on_locus};
use super::series::{StageSeries, columns};
use super::setpoint::{DEFAULT_SET_POINT_TOLERANCE, SetPointCheck, set_point_check};
use super::stats::mean;
use super::steady::{DriftReference, SteadyCriterion, SteadyState, SteadyWindow, steady_state, steady_state_kept};
use super::wall::{WallFriction, wall_friction};
use super::yield_rule::{YieldDetection, YieldRule, detect_yield};
use super::{ResponseError, ResponseKey};
use serde::Serialize;

/// Criteria used by the stage extractions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExtractOptions {
    /// Steadiness of τ (pre-shear, wall friction).
    pub steady: SteadyCriterion,
    /// Steadiness of the piston height in a compression hold; its drift is
    /// always taken relative to the initial bed height (the `reference`
    /// given here is replaced).
    pub compress_steady: SteadyCriterion,
    /// Yield-point rule; the engines set it to the one their yield decks
    /// stop on.
    pub yield_rule: YieldRule,
    /// Relative set-point tolerance (warning above it).
    pub set_point_tolerance: f64,
    /// Fewest yield points a locus is fitted from; `None`: all of them.
    pub min_yield_points: Option<usize>,
    /// Steadiness of the head height over the pre-shear's steady window
    /// (critical state: τ and the bed volume steady); `None`: not tested.
    /// Its window is replaced by the one τ was steady over.
    pub pre_shear_height: Option<SteadyCriterion>,
    /// Read τ_pre and σ_pre as means over this trailing part of the
    /// pre-shear rotation ([`PreShearReading`]); `None`: over the steady
    /// window of τ.
    pub pre_shear_reading: Option<ReadingWindow>,
    /// Scale the yield points' τ by the reading's τ over the steady
    /// window's ([`ShearTest::yield_scale`]); without `pre_shear_reading`
    /// nothing is scaled.
    pub normalise_yields: bool,
    /// Every hold of the stage ended on the deck's own window-mean test (no
    /// loop reached its cap). A steady window that then fails the re-test
    /// on the printed samples, which scatter more than the deck's window
    /// means, is kept and flagged (`over_limit`) instead of refused; with
    /// `false` (a capped loop, or unknown) it is refused.
    pub deck_accepted: bool,
}

impl Default for ExtractOptions {
    fn default() -> Self {
        ExtractOptions {
            steady: SteadyCriterion::default(),
            // Piston creep ≤ 0.2 % of the bed height over the last 40 % of a
            // hold: 0.1 percentage point of compressibility [decision].
            compress_steady: SteadyCriterion {
                window: SteadyWindow::LastFraction(0.4),
                max_relative_drift: 0.002,
                min_samples: 20,
                reference: DriftReference::Mean,
            },
            yield_rule: YieldRule::default(),
            set_point_tolerance: DEFAULT_SET_POINT_TOLERANCE,
            min_yield_points: None,
            pre_shear_height: None,
            pre_shear_reading: None,
            normalise_yields: false,
            deck_accepted: false,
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
    /// Mean σ over the steady window \[Pa\].
    pub normal_stress_pa: f64,
    pub set_point: SetPointCheck,
    /// Mean |ω| of the tool over the steady window \[rad/s\], the speed it
    /// ran at (from the series' `head_omega_rad_s` column; `None` without it).
    pub omega_rad_s: Option<f64>,
    /// The tool height over the same window, when its steadiness was
    /// tested too (pre-shear: critical state).
    pub height: Option<SteadyState>,
}

/// Mean |ω| over rows `from..to` of `series` \[rad/s\], `None` when the
/// series has no `head_omega_rad_s` column.
fn mean_speed(series: &StageSeries, from: usize, to: usize) -> Option<f64> {
    let w = series.column(columns::HEAD_OMEGA_RAD_S).ok()?;
    Some(mean(&w[from..to].iter().map(|x| x.abs()).collect::<Vec<f64>>()))
}

/// Steady-state of column `column` of a held stage, with its σ set-point
/// check over the same window.
pub fn steady_stage(
    series: &StageSeries,
    column: &str,
    target_pa: f64,
    opts: &ExtractOptions,
) -> Result<SteadyStage, ResponseError> {
    steady_stage_with(series, column, target_pa, &opts.steady, opts)
}

/// [`steady_state`], or [`steady_state_kept`] when the deck accepted the
/// holds (`deck_accepted`).
fn steady_of(what: &str, t: &[f64], v: &[f64], criterion: &SteadyCriterion, deck_accepted: bool) -> Result<SteadyState, ResponseError> {
    if deck_accepted { steady_state_kept(what, t, v, criterion) } else { steady_state(what, t, v, criterion) }
}

fn steady_stage_with(
    series: &StageSeries,
    column: &str,
    target_pa: f64,
    criterion: &SteadyCriterion,
    opts: &ExtractOptions,
) -> Result<SteadyStage, ResponseError> {
    let t = series.column(columns::TIME_S)?;
    let v = series.column(column)?;
    let sigma = series.column(columns::NORMAL_STRESS_PA)?;
    let steady = steady_of(&format!("stage `{}` column `{column}`", series.stage), t, v, criterion, opts.deck_accepted)?;
    let window = &sigma[steady.start_index..=steady.end_index];
    Ok(SteadyStage {
        stage: series.stage.clone(),
        steady,
        normal_stress_pa: mean(window),
        set_point: set_point_check(&series.stage, target_pa, window, opts.set_point_tolerance)?,
        omega_rad_s: mean_speed(series, steady.start_index, steady.end_index + 1),
        height: None,
    })
}

/// One yield stage: its yield point (window rule of [`detect_yield`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct YieldStage {
    pub stage: String,
    pub detection: YieldDetection,
    /// (σ, τ) of the yield point: means over its window \[Pa\], τ scaled
    /// by [`ShearTest::yield_scale`] when that is set.
    pub point: YieldPoint,
    /// Set-point check over the same window.
    pub set_point: SetPointCheck,
    /// Mean |ω| of the head over the same window \[rad/s\] (`None` without
    /// a `head_omega_rad_s` column).
    pub omega_rad_s: Option<f64>,
    /// The lowest normal stress while the head was unloaded from σ_pre to
    /// σ_k before it rotated \[Pa\] (`None` when not measured): near 0, the
    /// head lost contact with the bed.
    pub unload_min_normal_stress_pa: Option<f64>,
}

/// Yield point of one stage series (columns `time_s`, `shear_stress_pa`,
/// `normal_stress_pa`), sampled from the start of rotation.
pub fn yield_stage(series: &StageSeries, target_pa: f64, opts: &ExtractOptions) -> Result<YieldStage, ResponseError> {
    let t = series.column(columns::TIME_S)?;
    let tau = series.column(columns::SHEAR_STRESS_PA)?;
    let sigma = series.column(columns::NORMAL_STRESS_PA)?;
    let d = detect_yield(&format!("stage `{}` shear stress", series.stage), t, tau, sigma, &opts.yield_rule)?;
    let spw = opts.yield_rule.samples_per_window;
    let rows = (d.window - 1) * spw..d.window * spw;
    let window = &sigma[rows.clone()];
    Ok(YieldStage {
        omega_rad_s: mean_speed(series, rows.start, rows.end),
        stage: series.stage.clone(),
        point: YieldPoint {
            normal_stress_pa: d.normal_stress_pa,
            shear_stress_pa: d.shear_stress_pa,
        },
        set_point: set_point_check(&series.stage, target_pa, window, opts.set_point_tolerance)?,
        detection: d,
        unload_min_normal_stress_pa: None,
    })
}

/// A yield stage that gave no yield point, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissingYieldPoint {
    pub stage: String,
    /// Its normal stress set point σ_k \[Pa\].
    pub target_pa: f64,
    pub reason: String,
}

/// The trailing part of a pre-shear rotation τ_pre is read over.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReadingWindow {
    /// Its length in simulated time \[s\] …
    pub seconds: f64,
    /// … and the travel at mid-blade radius that is \[nominal diameters\].
    pub travel_d: f64,
}

/// τ_pre and σ_pre read as means over the last part of the pre-shear
/// rotation ([`ReadingWindow`]), longer than the steady windows: past the
/// bed's contraction τ wanders by several per cent over a fraction of a
/// diameter of travel, so a short window samples one phase of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PreShearReading {
    /// The travel asked for \[d\].
    pub travel_d: f64,
    /// τ over the window: mean, batch-means standard error `mean_se`, and
    /// drift (`drift_per_s` with its sign). The drift is reported, not
    /// tested (its limit is infinite, `null` in JSON): over 1.5 d the wander
    /// alone tilts the line by −16 to +17 % of the mean, both signs, in ten
    /// runs at 4 600 particles (to +45 % at 1 340), so one run's drift cannot tell a bed still
    /// contracting; the mean signed drift over a sweep's seeds can. The
    /// deck's steady windows at the end are what is tested.
    pub shear: SteadyState,
    /// Mean σ over the same window \[Pa\].
    pub normal_stress_pa: f64,
}

/// Read τ and σ of the pre-shear series over window `w`.
fn pre_shear_reading(series: &StageSeries, w: &ReadingWindow) -> Result<PreShearReading, ResponseError> {
    let t = series.column(columns::TIME_S)?;
    let criterion = SteadyCriterion {
        window: SteadyWindow::LastSeconds(w.seconds),
        max_relative_drift: f64::INFINITY,
        min_samples: 20,
        reference: DriftReference::Mean,
    };
    let what = format!("stage `{}` pre-shear reading over {} d", series.stage, w.travel_d);
    let shear = steady_state_kept(&what, t, series.column(columns::SHEAR_STRESS_PA)?, &criterion)?;
    let sigma = series.column(columns::NORMAL_STRESS_PA)?;
    Ok(PreShearReading { travel_d: w.travel_d, shear, normal_stress_pa: mean(&sigma[shear.start_index..=shear.end_index]) })
}

/// Result of a shear-cell test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShearTest {
    /// Pre-shear stage (steady τ).
    pub pre_shear: SteadyStage,
    /// τ_pre and σ_pre over the reading travel, when one is set
    /// ([`ExtractOptions::pre_shear_reading`]).
    pub pre_shear_reading: Option<PreShearReading>,
    /// The factor every yield point's τ was scaled by: τ_pre of the reading
    /// over the steady window's τ, the state the yield stages start from
    /// (`None`: not scaled). The detections keep the τ measured.
    pub yield_scale: Option<f64>,
    /// The yield stages with a yield point; the locus goes through these.
    pub yield_stages: Vec<YieldStage>,
    /// The yield stages without one (only when
    /// [`ExtractOptions::min_yield_points`] allows fewer than all).
    pub missing_yield_points: Vec<MissingYieldPoint>,
    pub locus: YieldLocus,
    /// Mohr analysis; `None` with the reason in `mohr_note` when neither
    /// construction applies.
    pub mohr: Option<MohrAnalysis>,
    pub mohr_note: Option<String>,
}

impl ShearTest {
    /// `pre_shear_stress` \[kPa\], `yield_slope` \[-\], `yield_intercept` \[kPa\].
    pub fn responses(&self) -> Vec<(ResponseKey, f64)> {
        vec![
            (ResponseKey::PreShearStress, self.pre_shear_point_pa().1 / 1e3),
            (ResponseKey::YieldSlope, self.locus.slope()),
            (ResponseKey::YieldIntercept, self.locus.intercept_kpa()),
        ]
    }

    /// The pre-shear point (σ_pre, τ_pre) \[Pa\]: the reading's means, else
    /// those of the steady window.
    pub fn pre_shear_point_pa(&self) -> (f64, f64) {
        pre_shear_point_pa(&self.pre_shear, self.pre_shear_reading.as_ref())
    }
}

/// (σ_pre, τ_pre) \[Pa\] of `reading`, else of `pre`'s steady window.
fn pre_shear_point_pa(pre: &SteadyStage, reading: Option<&PreShearReading>) -> (f64, f64) {
    match reading {
        Some(r) => (r.normal_stress_pa, r.shear.mean),
        None => (pre.normal_stress_pa, pre.steady.mean),
    }
}

/// Shear test: pre-shear stage (target σ_pre) and yield stages with their
/// targets σ_k \[Pa\]; yield points by `opts.yield_rule`. `unavailable`
/// lists yield stages that produced no series (a failed run). The locus
/// needs [`ExtractOptions::min_yield_points`] points (default: every stage,
/// and the first stage's error is returned as it is). The Mohr analysis
/// uses the through-pre-shear-point
/// construction and falls back to tangent-at-σ_pre (noted in `mohr_note`)
/// when the pre-shear point lies above the locus.
pub fn shear_test(
    pre_shear: &StageSeries,
    pre_shear_target_pa: f64,
    yields: &[(StageSeries, f64)],
    unavailable: Vec<MissingYieldPoint>,
    opts: &ExtractOptions,
) -> Result<ShearTest, ResponseError> {
    let mut pre = steady_stage(pre_shear, columns::SHEAR_STRESS_PA, pre_shear_target_pa, opts).map_err(ResponseError::on_the_pre_shear)?;
    if let Some(c) = opts.pre_shear_height {
        let t = pre_shear.column(columns::TIME_S)?;
        let z = pre_shear.column(columns::HEAD_Z_M)?;
        let window = SteadyCriterion { window: SteadyWindow::LastSeconds(pre.steady.end_s - pre.steady.start_s), ..c };
        pre.height = Some(steady_of(&format!("stage `{}` head height", pre_shear.stage), t, z, &window, opts.deck_accepted)?);
    }
    let reading = opts.pre_shear_reading.map(|w| pre_shear_reading(pre_shear, &w)).transpose()?;
    let required = opts.min_yield_points.unwrap_or(yields.len() + unavailable.len());
    let (mut stages, mut missing) = (Vec::new(), unavailable);
    for (s, target) in yields {
        match yield_stage(s, *target, opts) {
            Ok(y) => stages.push(y),
            Err(e) if opts.min_yield_points.is_none() => return Err(e),
            Err(e) => missing.push(MissingYieldPoint { stage: s.stage.clone(), target_pa: *target, reason: e.to_string() }),
        }
    }
    if stages.len() < required {
        let why: Vec<String> = missing.iter().map(|m| format!("{}: {}", m.stage, m.reason)).collect();
        return Err(ResponseError::TooFewPoints {
            what: format!("yield locus (missing yield points: {})", why.join("; ")),
            needed: required,
            got: stages.len(),
        });
    }
    let yield_scale = reading.as_ref().filter(|_| opts.normalise_yields).map(|r| r.shear.mean / pre.steady.mean);
    if let Some(f) = yield_scale {
        stages.iter_mut().for_each(|s| s.point.shear_stress_pa *= f);
    }
    let points: Vec<YieldPoint> = stages.iter().map(|s| s.point).collect();
    let locus = yield_locus(&points)?;
    let (sigma_pre, tau_pre) = pre_shear_point_pa(&pre, reading.as_ref());
    let (mohr, mohr_note) = match MohrAnalysis::from_locus(&locus, sigma_pre, tau_pre) {
        Ok(m) => (Some(m), None),
        Err(first) => match mohr_analysis_on_locus(locus.slope(), locus.intercept_pa(), sigma_pre) {
            Ok(m) => (
                Some(m),
                Some(format!("{first}; used the tangent-at-σ_pre construction")),
            ),
            Err(second) => (None, Some(format!("{first}; {second}"))),
        },
    };
    Ok(ShearTest {
        pre_shear: pre,
        pre_shear_reading: reading,
        yield_scale,
        yield_stages: stages,
        missing_yield_points: missing,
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
    /// Compressibility at the top stress \[%\].
    pub top_percent: f64,
}

impl CompressTest {
    /// `compressibility` \[%\].
    pub fn responses(&self) -> Vec<(ResponseKey, f64)> {
        vec![(ResponseKey::Compressibility, self.top_percent)]
    }
}

/// Compressibility test from one series per held step (columns `time_s`,
/// `head_z_m`, `normal_stress_pa`) with its target σ \[Pa\]; the piston height
/// of a step is the mean of the steady window of `head_z_m`, its stress the
/// achieved mean σ over that window; steadiness is
/// [`ExtractOptions::compress_steady`] with the drift relative to the bed
/// height. See [`compressibility_curve`] for the
/// definition of travel and initial height.
pub fn compress_test(
    floor_z_m: f64,
    bed_top_z_m: f64,
    holds: &[(StageSeries, f64)],
    opts: &ExtractOptions,
) -> Result<CompressTest, ResponseError> {
    let criterion = SteadyCriterion {
        reference: DriftReference::Scale(bed_top_z_m - floor_z_m),
        ..opts.compress_steady
    };
    let holds = holds
        .iter()
        .map(|(s, target)| steady_stage_with(s, columns::HEAD_Z_M, *target, &criterion, opts).map_err(ResponseError::on_the_compression))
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
    /// `wall_friction_angle` \[deg\].
    pub fn responses(&self) -> Vec<(ResponseKey, f64)> {
        vec![(ResponseKey::WallFrictionAngle, self.wall.angle_deg)]
    }
}

/// Wall friction from one series per normal-stress stage (columns
/// `time_s`, `shear_stress_pa`, `normal_stress_pa`) with its target σ \[Pa\]:
/// steady τ and achieved σ per stage, then [`wall_friction`].
pub fn wall_friction_test(
    stages: &[(StageSeries, f64)],
    opts: &ExtractOptions,
) -> Result<WallFrictionTest, ResponseError> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::responses::testutil::{Noise, times};

    fn stage(name: &str, cols: Vec<(&str, Vec<f64>)>) -> StageSeries {
        StageSeries::new(name, cols.into_iter().map(|(n, v)| (n.to_string(), v)).collect()).unwrap()
    }

    /// A pre-shear at σ = 3000 Pa (noise 15 Pa) with τ(t) (noise 9.2 Pa)
    /// sampled at `t`.
    fn pre_shear_series(t: &[f64], tau: impl Fn(f64) -> f64, n: &mut Noise) -> StageSeries {
        stage(
            "preshear",
            vec![
                ("time_s", t.to_vec()),
                ("normal_stress_pa", n.add(&vec![3000.0; t.len()], 15.0)),
                ("shear_stress_pa", n.add(&t.iter().map(|&t| tau(t)).collect::<Vec<_>>(), 9.2)),
            ],
        )
    }

    /// τ wandering past the contraction: 1840 + 100·sin(2πt/0.2) Pa.
    fn wandering_tau(t: f64) -> f64 {
        1840.0 + 100.0 * (2.0 * std::f64::consts::PI * t / 0.2).sin()
    }

    /// Five yield stages peaking at τ = 0.6σ_k + 140 Pa, noise 0.5 % on τ and σ.
    fn synthetic_yields(n: &mut Noise) -> Vec<(StageSeries, f64)> {
        [2000.0, 1750.0, 1500.0, 1250.0, 1000.0]
            .iter()
            .map(|&s| {
                let tau_y = 0.6 * s + 140.0;
                let tt = times(600, 0.3);
                let tau: Vec<f64> = tt.iter().map(|t| tau_y * (t / 0.1) * (1.0 - t / 0.1).exp()).collect();
                let st = stage(
                    &format!("yield_{s}"),
                    vec![
                        ("time_s", tt),
                        ("normal_stress_pa", n.add(&[s; 600], 0.005 * s)),
                        ("shear_stress_pa", n.add(&tau, 0.005 * tau_y)),
                    ],
                );
                (st, s)
            })
            .collect()
    }

    /// Pre-shear τ wandering as DEM's does past the contraction:
    /// 1840 + 100·sin(2πt/0.2) Pa over 2 s (2001 samples), noise 9.2 Pa; σ
    /// 3000 Pa, noise 15 Pa. A 0.1 s steady window (half a period, from
    /// t = 1.9 s, where the sine turns negative) reads the lower half wave,
    /// 1840 − 2·100/π = 1776.3 Pa; the reading over the last 1 s (five periods)
    /// averages the wave out: 1840 Pa within 4 SE of white noise over 1001
    /// samples (4·9.2/√1001 = 1.16 Pa; the sine's leftover over 5 periods
    /// on samples, one sample in 1001 counted twice, is < 0.1 Pa): 1.2 Pa.
    /// The response, the Mohr point and σ_pre follow the reading. A 20 %
    /// rise across the reading is reported with its sign, not refused:
    /// 1840 to 2208 Pa, a drift of 368 Pa/s on the mean 2024 Pa, 0.2/1.1 =
    /// 18.2 % across the window.
    #[test]
    fn pre_shear_reading_averages_a_wandering_tau_over_its_travel() {
        let mut n = Noise::new(7);
        let t = times(2001, 2.0);
        let wave = pre_shear_series(&t, wandering_tau, &mut n);
        let yields = synthetic_yields(&mut n);
        let mut opts = ExtractOptions { deck_accepted: true, ..ExtractOptions::default() };
        opts.steady.window = SteadyWindow::LastSeconds(0.1);
        let short = shear_test(&wave, 3000.0, &yields, Vec::new(), &opts).unwrap();
        assert!(short.pre_shear_reading.is_none());
        assert!((short.pre_shear.steady.mean - 1776.3).abs() < 4.0 * 9.2 / 10.0, "{:?}", short.pre_shear.steady);
        opts.pre_shear_reading = Some(ReadingWindow { seconds: 1.0, travel_d: 1.5 });
        let r = shear_test(&wave, 3000.0, &yields, Vec::new(), &opts).unwrap();
        let reading = r.pre_shear_reading.as_ref().unwrap();
        assert_eq!((reading.shear.samples, reading.travel_d), (1001, 1.5));
        assert!((reading.shear.mean - 1840.0).abs() < 1.2, "{:?}", reading.shear);
        assert!((reading.normal_stress_pa - 3000.0).abs() < 4.0 * 15.0 / 1001f64.sqrt());
        assert!(reading.shear.mean_se.unwrap() > 0.0 && !reading.shear.over_limit);
        assert_eq!(r.responses()[0].1, reading.shear.mean / 1e3);
        assert_eq!(r.pre_shear_point_pa(), (reading.normal_stress_pa, reading.shear.mean));
        assert_eq!(r.pre_shear, short.pre_shear, "the steady test itself is unchanged");
        let rising = pre_shear_series(&t, |t| 1840.0 * (1.0 + 0.2 * (t - 1.0)), &mut n);
        let r = shear_test(&rising, 3000.0, &yields, Vec::new(), &opts).unwrap();
        let reading = r.pre_shear_reading.unwrap();
        let s = reading.shear;
        assert!((s.relative_drift - 0.2 / 1.1).abs() < 0.005 && (s.drift_per_s - 368.0).abs() < 2.0 && !s.over_limit, "{s:?}");
    }

    /// `normalise_yields`: on the wandering pre-shear above (the steady
    /// window at 1776.3 Pa, the reading at 1840 Pa), every yield τ is
    /// scaled by reading/steady, exactly, and the locus with it (slope and
    /// τ0 by the same factor, the fit being linear in τ); the detections
    /// keep the τ measured; without a reading nothing is scaled. A
    /// pre-shear with no steady window says so with the small-bed hint.
    #[test]
    fn normalised_yields_are_scaled_by_the_reading_over_the_steady_window() {
        let mut n = Noise::new(7);
        let wave = pre_shear_series(&times(2001, 2.0), wandering_tau, &mut n);
        let yields = synthetic_yields(&mut n);
        let mut opts = ExtractOptions { deck_accepted: true, pre_shear_reading: Some(ReadingWindow { seconds: 1.0, travel_d: 1.5 }), ..ExtractOptions::default() };
        opts.steady.window = SteadyWindow::LastSeconds(0.1);
        let raw = shear_test(&wave, 3000.0, &yields, Vec::new(), &opts).unwrap();
        opts.normalise_yields = true;
        let scaled = shear_test(&wave, 3000.0, &yields, Vec::new(), &opts).unwrap();
        let f = scaled.pre_shear_reading.as_ref().unwrap().shear.mean / scaled.pre_shear.steady.mean;
        assert!(raw.yield_scale.is_none() && (f - 1840.0 / 1776.3).abs() < 0.002, "{f}");
        assert_eq!(scaled.yield_scale, Some(f));
        for (a, b) in raw.yield_stages.iter().zip(&scaled.yield_stages) {
            assert_eq!(b.point.shear_stress_pa, a.point.shear_stress_pa * f);
            assert_eq!((b.point.normal_stress_pa, b.detection.shear_stress_pa), (a.point.normal_stress_pa, a.detection.shear_stress_pa));
        }
        assert!((scaled.locus.slope() / raw.locus.slope() - f).abs() < 1e-12 && (scaled.locus.intercept_pa() / raw.locus.intercept_pa() - f).abs() < 1e-9);
        opts.pre_shear_reading = None;
        assert!(shear_test(&wave, 3000.0, &yields, Vec::new(), &opts).unwrap().yield_scale.is_none());
        // A pre-shear still rising 50 %/s has no steady window, and its
        // error says why a small bed may never have one.
        let rising = pre_shear_series(&times(2001, 2.0), |t| 1000.0 * (1.0 + 0.5 * t), &mut n);
        let e = shear_test(&rising, 3000.0, &yields, Vec::new(), &ExtractOptions::default()).unwrap_err();
        assert!(matches!(e, ResponseError::NoSteadyWindow { hint, .. } if hint.contains("a few hundred particles")), "{e}");
    }

    /// A synthetic shear test on the locus τ = 0.6σ + 140 Pa: pre-shear at
    /// σ_pre = 3 kPa levelling off at τ_pre = 1840 Pa (100 Pa below the
    /// locus), five yield stages peaking at 0.6σ_k + 140. Noise 0.5 % on τ
    /// and σ. Each yield value, the largest 10-sample window mean near the
    /// flat top (curvature costs ≤ 0.04 %, the maximum of ~10 window means
    /// with SD 0.5 %/√10 = 0.16 % adds ≤ 3 SD = 0.5 %), is within 0.54 % of
    /// its τ, 7.2 Pa at τ = 1340 Pa; its σ (a window mean, 3 SD = 0.5 %·σ_k
    /// = 10 Pa at 2 kPa) moves the point by 0.6·10 = 6 Pa along τ: ≤ 13 Pa;
    /// propagated through the five-point fit in the worst case
    /// (Σ|σ_k − σ̄|/Sxx = 0.0024 /Pa; Σ|c_k| = 3.8 for τ0) that bounds the
    /// slope error by 0.031 and τ0 by 49 Pa.
    #[test]
    fn shear_test_recovers_the_locus_and_mohr_quantities() {
        let mut n = Noise::new(42);
        let pre = pre_shear_series(&times(1000, 1.0), |t| 1840.0 * (1.0 - (-t / 0.05).exp()), &mut n);
        let yields = synthetic_yields(&mut n);
        let r = shear_test(&pre, 3000.0, &yields, Vec::new(), &ExtractOptions::default()).unwrap();
        assert!(
            (r.pre_shear.steady.mean - 1840.0).abs() < 4.0 * 9.2 / 20.0,
            "{:?}",
            r.pre_shear.steady
        );
        assert!(!r.pre_shear.set_point.warning);
        assert!((r.locus.slope() - 0.6).abs() < 0.031, "{:?}", r.locus.fit);
        assert!((r.locus.intercept_pa() - 140.0).abs() < 49.0, "{:?}", r.locus.fit);
        let m = r.mohr.expect("pre-shear point below the locus");
        assert!(r.mohr_note.is_none());
        assert!(m.mps_pa > 3000.0 && m.uys_pa > 0.0 && m.ffc.unwrap() > 1.0);
        let keys: Vec<_> = r.responses().into_iter().map(|(k, _)| k).collect();
        assert_eq!(
            keys,
            [
                ResponseKey::PreShearStress,
                ResponseKey::YieldSlope,
                ResponseKey::YieldIntercept
            ]
        );
        assert!((r.responses()[0].1 - 1.840).abs() < 0.002);
        assert!(r.missing_yield_points.is_empty());

        // The 1.5 kPa stage rises without a peak or plateau (τ grows 10 % per
        // window to the end), and the 1 kPa stage never ran.
        let mut some = yields.clone();
        let (tt, n_rows) = (times(600, 0.3), 600);
        let creep: Vec<f64> = (0..n_rows).map(|i| 500.0 * 1.1f64.powi(i as i32 / 10)).collect();
        some[2].0 = stage("yield_1500", vec![("time_s", tt), ("normal_stress_pa", vec![1500.0; n_rows]), ("shear_stress_pa", creep)]);
        let gone = || vec![MissingYieldPoint { stage: "yield_1000".into(), target_pa: 1000.0, reason: "the stage failed".into() }];
        let four = &some[..4];
        // Default (all points required): the stage's own error.
        let e = shear_test(&pre, 3000.0, four, gone(), &ExtractOptions::default()).unwrap_err();
        assert!(matches!(e, ResponseError::NoPeak { .. }), "{e}");
        // Three required: the locus through the three found points. Worst
        // case as above with σ_k = 2000, 1750, 1250: Σ|σ_k − σ̄|/Sxx =
        // 833/291 667 = 0.00286 /Pa, times 13 Pa → slope within 0.037.
        let three = ExtractOptions { min_yield_points: Some(3), ..ExtractOptions::default() };
        let r3 = shear_test(&pre, 3000.0, four, gone(), &three).unwrap();
        let found: Vec<&str> = r3.yield_stages.iter().map(|y| y.stage.as_str()).collect();
        assert_eq!(found, ["yield_2000", "yield_1750", "yield_1250"]);
        let miss: Vec<&str> = r3.missing_yield_points.iter().map(|m| m.stage.as_str()).collect();
        assert_eq!(miss, ["yield_1000", "yield_1500"]);
        assert!(r3.missing_yield_points[1].reason.contains("no yield point"), "{:?}", r3.missing_yield_points[1]);
        assert!((r3.locus.slope() - 0.6).abs() < 0.037, "{:?}", r3.locus.fit);
        // Four required, three found: refused with every missing stage named.
        let four_req = ExtractOptions { min_yield_points: Some(4), ..ExtractOptions::default() };
        let e = shear_test(&pre, 3000.0, four, gone(), &four_req).unwrap_err().to_string();
        assert!(e.contains("needs at least 4 points, got 3") && e.contains("yield_1000: the stage failed") && e.contains("yield_1500:"), "{e}");
    }

    /// Holds at 1, 2, …, 15 kPa with the piston settling exponentially to
    /// z_k = 0.02·(1 − 0.05·σ_k/15 kPa) (5 % at 15 kPa) plus 1 µm noise: the
    /// steady window (400 samples) averages it to 4·1e-6/√400 = 0.2 µm, i.e.
    /// 0.001 percentage points.
    #[test]
    fn compress_test_reads_the_settled_piston_height() {
        let mut n = Noise::new(3);
        let t = times(1000, 0.5);
        let holds: Vec<(StageSeries, f64)> = [1e3, 2e3, 4e3, 8e3, 15e3]
            .iter()
            .map(|&s| {
                let z_end = 0.02 * (1.0 - 0.05 * s / 15e3);
                let z: Vec<f64> = t.iter().map(|t| z_end + 1e-4 * (-t / 0.02).exp()).collect();
                let st = stage(
                    "hold",
                    vec![
                        ("time_s", t.clone()),
                        ("head_z_m", n.add(&z, 1e-6)),
                        ("normal_stress_pa", vec![s; 1000]),
                    ],
                );
                (st, s)
            })
            .collect();
        let c = compress_test(0.0, 0.02, &holds, &ExtractOptions::default()).unwrap();
        assert!((c.top_percent - 5.0).abs() < 0.001, "{}", c.top_percent);
        assert!((c.curve.points[1].percent - 0.05 * 2.0 / 15.0 * 100.0).abs() < 0.001);
        assert_eq!(c.responses()[0].0, ResponseKey::Compressibility);
        // A piston still creeping 1 mm per 0.5 s moves 0.4 mm in the window:
        // 2 % of the 20 mm bed, above the 0.2 % criterion.
        let creeping = stage(
            "creep",
            vec![
                ("time_s", t.clone()),
                ("head_z_m", t.iter().map(|t| 0.019 - 2e-3 * t).collect()),
                ("normal_stress_pa", vec![15e3; 1000]),
            ],
        );
        let e = compress_test(0.0, 0.02, &[(creeping.clone(), 15e3)], &ExtractOptions::default()).unwrap_err();
        assert!(
            matches!(e, ResponseError::NoSteadyWindow { relative_drift, window_s, hint, .. }
                if (relative_drift - 2e-3 * window_s / 0.02).abs() < 1e-9 && hint.contains("loading_travel_fraction")),
            "{e}"
        );
        // When the deck's own test ended the hold, the window is kept and flagged.
        let accepted = ExtractOptions { deck_accepted: true, ..ExtractOptions::default() };
        let kept = compress_test(0.0, 0.02, &[(creeping, 15e3)], &accepted).unwrap();
        let s = kept.holds[0].steady;
        assert!(s.over_limit && (s.relative_drift - 2e-3 * (s.end_s - s.start_s) / 0.02).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn wall_friction_test_and_missing_columns() {
        let t = times(200, 1.0);
        let tan = 10f64.to_radians().tan();
        let stages: Vec<(StageSeries, f64)> = [7e3, 5e3, 3e3, 1e3]
            .iter()
            .map(|&s| {
                let st = stage(
                    "wall",
                    vec![
                        ("time_s", t.clone()),
                        ("normal_stress_pa", vec![s; 200]),
                        ("shear_stress_pa", vec![tan * s; 200]),
                    ],
                );
                (st, s)
            })
            .collect();
        let w = wall_friction_test(&stages, &ExtractOptions::default()).unwrap();
        assert!((w.wall.angle_deg - 10.0).abs() < 1e-9);
        assert!(w.stages.iter().all(|s| s.omega_rad_s.is_none()), "no ω column, no speed");
        // The speed a stage ran at is the mean |ω| over its steady window
        // (the last 40 % = samples 120…199 of t = 0…1 s): ω = −0.5 before,
        // −0.8 inside (a clockwise head) → 0.8 rad/s.
        let omega: Vec<f64> = (0..200).map(|i| if i < 120 { -0.5 } else { -0.8 }).collect();
        let spun = stage(
            "wall",
            vec![
                ("time_s", t.clone()),
                ("normal_stress_pa", vec![1e3; 200]),
                ("shear_stress_pa", vec![tan * 1e3; 200]),
                ("head_omega_rad_s", omega),
            ],
        );
        let h = steady_stage(&spun, "shear_stress_pa", 1e3, &ExtractOptions::default()).unwrap();
        assert_eq!(h.steady.start_index, 120, "{:?}", h.steady);
        assert!((h.omega_rad_s.unwrap() - 0.8).abs() < 1e-12, "{:?}", h.omega_rad_s);
        let bare = stage("bare", vec![("time_s", t.clone())]);
        let e = wall_friction_test(&[(bare, 1e3)], &ExtractOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no column `shear_stress_pa`") && e.contains("time_s"), "{e}");
    }
}
