//! A stage's series (the table every engine hands back,
//! `docs/ft4-procedures.md#stage-outputs`) → engine-independent
//! [`StageSeries`] with canonical columns, and the extraction options the
//! decks imply.
//!
//! Column conversions (SI): σ = F_z/(πR²), τ = 3|T_z|/(2πR³) with R the
//! tool radius ([`crate::responses::normal_stress_series_pa`],
//! [`crate::responses::shear_stress_series_pa`],
//! `docs/ft4-procedures.md#conversions`).

use crate::config::scene::Scene;
use crate::deck::Manifest;
use crate::parse::Table;
use crate::responses::series::columns;
use crate::responses::{
    DriftReference, ExtractOptions, ReadingWindow, ResponseError, StageSeries, SteadyCriterion, SteadyWindow, normal_stress_series_pa, shear_stress_series_pa,
};

/// A stage's series table with the tool radius and torque factor k
/// (τ = k·|T|/R³) that convert it.
pub struct ToolSeries<'a> {
    pub name: &'a str,
    pub table: &'a Table,
    pub radius_m: f64,
    pub torque_factor: f64,
}

impl ToolSeries<'_> {
    /// The rows selected by `keep(target_pa, omega, phase)` as a
    /// [`StageSeries`] with canonical columns, named `<stage>:<label>`
    /// (`<stage>` without a label).
    pub fn select(&self, label: Option<&str>, keep: impl Fn(f64, f64, f64) -> bool) -> Result<StageSeries, ResponseError> {
        let col = |n: &str| {
            self.table.column(n).map(|c| c.to_vec()).map_err(|e| ResponseError::MissingColumn {
                stage: self.name.to_string(),
                name: n.to_string(),
                available: e.to_string(),
            })
        };
        let (t, target, fz, tz, omega, phase) =
            (col("time")?, col("target_pa")?, col("fz")?, col("tz")?, col("omega")?, col("phase")?);
        let z = self.table.column("z").ok().map(|c| c.to_vec());
        let rows: Vec<usize> = (0..t.len()).filter(|&i| keep(target[i], omega[i], phase[i])).collect();
        let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let mut cols = vec![
            (columns::TIME_S.to_string(), pick(&t)),
            (columns::NORMAL_STRESS_PA.to_string(), normal_stress_series_pa(&pick(&fz), self.radius_m)?),
            (columns::SHEAR_STRESS_PA.to_string(), shear_stress_series_pa(&pick(&tz), self.radius_m, self.torque_factor)?),
            (columns::HEAD_OMEGA_RAD_S.to_string(), pick(&omega)),
        ];
        if let Some(z) = z {
            cols.push((columns::HEAD_Z_M.to_string(), pick(&z)));
        }
        let name = label.map_or_else(|| self.name.to_string(), |l| format!("{}:{l}", self.name));
        StageSeries::new(name, cols)
    }
}

impl ToolSeries<'_> {
    /// One series per held set point (rows whose `target_pa` is that set
    /// point; only while the tool rotates when `rotating`), named
    /// `<stage>:<σ>Pa`, with its set point.
    pub fn holds(&self, steps_pa: &[f64], rotating: bool) -> Result<Vec<(StageSeries, f64)>, ResponseError> {
        steps_pa
            .iter()
            .map(|&p| Ok((self.select(Some(&format!("{p}Pa")), |t, w, _| same_set_point(t, p) && (!rotating || w > 0.0))?, p)))
            .collect()
    }
}

/// Do two set points agree (to 1e-9 relative)?
fn same_set_point(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

/// Factor by which the extraction's drift limit exceeds the deck's: the
/// deck tests window means of a sample every 10 steps (200 in the default
/// 2000-step window), the extraction a least-squares line through the 20
/// printed rows per window, whose slope scatters more; a hold the deck
/// accepted must not fail on that noise **\[decision\]**. With the default tolerances it gives the 5 % (τ) and
/// 0.2 % (piston height) limits used before they were derived.
pub const DRIFT_MARGIN: f64 = 4.0 / 3.0;

/// The drift limit of the extraction for a deck test over `windows` window
/// means with tolerance `deck_tolerance`: the deck's least-squares drift
/// spans `windows − 1` window lengths, the extraction's `windows`
/// (first to last sample), so the same trend reads windows/(windows − 1)
/// times larger there; times [`DRIFT_MARGIN`].
pub fn extraction_drift_limit(deck_tolerance: f64, windows: usize) -> f64 {
    let n = windows.max(2) as f64;
    deck_tolerance * n / (n - 1.0) * DRIFT_MARGIN
}

/// Extraction options for the decks of `manifest`, rendered from `scene`:
/// the steady window of τ (pre-shear, wall friction) is the last
/// `numerics.steady_windows` deck windows of a hold, that of a compression
/// step the last `compress.creep_windows` (the windows the deck's drift
/// test judged steady), with drift limits from the deck's tolerances
/// ([`extraction_drift_limit`]); the yield rule is the one the yield decks
/// stop on.
pub fn options(manifest: &Manifest, scene: &Scene) -> ExtractOptions {
    options_at(manifest, scene, manifest.timestep.dt_s)
}

/// [`options`] for a stage that runs at time step `dt_s` [s]
/// (`numerics.stage_dt_fraction`): its windows last that many seconds.
pub fn options_at(manifest: &Manifest, scene: &Scene, dt_s: f64) -> ExtractOptions {
    let n = &scene.numerics;
    let window_s = |windows: usize| SteadyWindow::LastSeconds(windows as f64 * n.window_steps as f64 * dt_s);
    let mut o = ExtractOptions::default();
    if let Some(rule) = manifest.yield_rule {
        o.yield_rule = rule;
    }
    o.steady.window = window_s(n.steady_windows);
    o.steady.max_relative_drift = extraction_drift_limit(n.steady_tolerance, n.steady_windows);
    let c = &scene.compress;
    o.compress_steady.window = window_s(c.creep_windows);
    o.compress_steady.max_relative_drift = extraction_drift_limit(c.creep_tolerance, c.creep_windows);
    o.min_yield_points = scene.shear.min_yield_points;
    o.pre_shear_height = Some(SteadyCriterion {
        window: window_s(n.steady_windows),
        max_relative_drift: extraction_drift_limit(scene.shear.height_tolerance, n.steady_windows),
        min_samples: 20,
        reference: DriftReference::Scale(manifest.geometry.vessel_height_m),
    });
    let s = &scene.shear;
    let read_s = s.pre_shear_read_s(scene.material.diameter_m, scene.geometry.blade_inner_radius_fraction);
    o.pre_shear_reading = read_s.map(|seconds| ReadingWindow { seconds, travel_d: s.pre_shear_read_travel_d });
    o.normalise_yields = s.normalise_yields;
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// Hand values: 3 % over 5 windows → 3 %·5/4·4/3 = 5 %; 1e-3 over 3
    /// windows → 1e-3·3/2·4/3 = 0.2 %; 2 windows → 1e-3·2·4/3.
    #[test]
    fn drift_limits_follow_the_deck_tolerances() {
        assert!((extraction_drift_limit(0.03, 5) - 0.05).abs() < 1e-15);
        assert!((extraction_drift_limit(1e-3, 3) - 0.002).abs() < 1e-15);
        assert!((extraction_drift_limit(1e-3, 2) - 8e-3 / 3.0).abs() < 1e-15);
    }

    /// The steady windows are the deck windows the holds test: 4 windows of
    /// 2000 steps for τ and 2 for a compression step here, in seconds of the
    /// manifest's time step; the limits come from the scene's tolerances.
    #[test]
    fn options_take_windows_and_limits_from_the_scene() {
        let scene = Scene::parse(
            Path::new("s.toml"),
            "[numerics]\nparticles = 300\nwindow_steps = 2000\nsteady_windows = 4\nsteady_tolerance = 0.06\n\
             [compress]\ncreep_windows = 2\ncreep_tolerance = 3e-3\n",
        )
        .unwrap();
        let plan = crate::ft4::plan(&scene, None, crate::config::scene::Ranks::Fixed(1), 1).unwrap();
        let o = options(&plan.manifest, &scene);
        let dt = plan.manifest.timestep.dt_s;
        let SteadyWindow::LastSeconds(tau_s) = o.steady.window else { panic!("{:?}", o.steady.window) };
        let SteadyWindow::LastSeconds(z_s) = o.compress_steady.window else { panic!("{:?}", o.compress_steady.window) };
        assert!((tau_s / (8000.0 * dt) - 1.0).abs() < 1e-12, "{tau_s}");
        assert!((z_s / (4000.0 * dt) - 1.0).abs() < 1e-12, "{z_s}");
        assert!((o.steady.max_relative_drift - 0.06 * 4.0 / 3.0 * DRIFT_MARGIN).abs() < 1e-15);
        assert!((o.compress_steady.max_relative_drift - 3e-3 * 2.0 * DRIFT_MARGIN).abs() < 1e-15);
        assert_eq!(Some(o.yield_rule), plan.manifest.yield_rule);
    }
}
