//! Stage outputs (`series.txt` of the decks) → engine-independent
//! [`StageSeries`] → responses through [`crate::responses`].
//!
//! Column conversions (SI): σ = F_z/(πR²), τ = 3|T_z|/(2πR³) with R the
//! tool radius ([`crate::responses::normal_stress_series_pa`],
//! [`crate::responses::shear_stress_series_pa`]).

use crate::deck::{Manifest, StageKind};
use crate::parse::PrintFile;
use crate::responses::series::columns;
use crate::responses::{
    CompressTest, ExtractOptions, ResponseError, ShearTest, StageSeries, SteadyWindow, WallFrictionTest,
    compress_test, normal_stress_series_pa, shear_stress_series_pa, shear_test, wall_friction_test,
};

/// A stage's print file with the tool radius that converts it.
pub struct ToolSeries<'a> {
    pub name: &'a str,
    pub print: &'a PrintFile,
    pub radius_m: f64,
}

impl ToolSeries<'_> {
    /// The rows selected by `keep(target_pa, omega, phase)` as a
    /// [`StageSeries`] with canonical columns.
    pub fn select(&self, label: &str, keep: impl Fn(f64, f64, f64) -> bool) -> Result<StageSeries, ResponseError> {
        let col = |n: &str| {
            self.print.column(n).map(|c| c.to_vec()).map_err(|e| ResponseError::MissingColumn {
                stage: self.name.to_string(),
                name: n.to_string(),
                available: e.to_string(),
            })
        };
        let (t, target, fz, tz, omega, phase) =
            (col("time")?, col("target_pa")?, col("fz")?, col("tz")?, col("omega")?, col("phase")?);
        let z = self.print.column("z").ok().map(|c| c.to_vec());
        let rows: Vec<usize> = (0..t.len()).filter(|&i| keep(target[i], omega[i], phase[i])).collect();
        let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let mut cols = vec![
            (columns::TIME_S.to_string(), pick(&t)),
            (columns::NORMAL_STRESS_PA.to_string(), normal_stress_series_pa(&pick(&fz), self.radius_m)?),
            (columns::SHEAR_STRESS_PA.to_string(), shear_stress_series_pa(&pick(&tz), self.radius_m)?),
            (columns::HEAD_OMEGA_RAD_S.to_string(), pick(&omega)),
        ];
        if let Some(z) = z {
            cols.push((columns::HEAD_Z_M.to_string(), pick(&z)));
        }
        StageSeries::new(format!("{}:{label}", self.name), cols)
    }
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

/// Extraction options for the decks of `manifest`: the steady window of τ
/// is the last `steady_windows` deck windows of a hold (those the deck's
/// drift test judged steady); the yield rule is the one the yield decks
/// stop on.
pub fn options(manifest: &Manifest, window_steps: usize, steady_windows: usize, set_point_tolerance: f64) -> ExtractOptions {
    let mut o = ExtractOptions::default();
    if let Some(rule) = manifest.yield_rule {
        o.yield_rule = rule;
    }
    o.steady.window = SteadyWindow::LastSeconds(steady_windows as f64 * window_steps as f64 * manifest.timestep.dt_s);
    o.set_point_tolerance = set_point_tolerance;
    o
}

/// Shear test: pre-shear rows while rotating (relaxation excluded), yield
/// rows while rotating (from the first sample after the rotation starts,
/// which the yield deck aligns with its windows).
pub fn shear(pre: &ToolSeries, yields: &[(ToolSeries, f64)], sigma_pre_pa: f64, o: &ExtractOptions) -> Result<ShearTest, ResponseError> {
    let pre_s = pre.select("preshear", |_, w, p| w > 0.0 && p != 2.0)?;
    let ys = yields
        .iter()
        .map(|(s, sigma)| Ok((s.select("yield", |_, w, _| w > 0.0)?, *sigma)))
        .collect::<Result<Vec<_>, ResponseError>>()?;
    shear_test(&pre_s, sigma_pre_pa, &ys, o)
}

/// Compressibility: one hold per set point; the initial bed height is the
/// vessel rim (the bed is trimmed there), travel is measured from the rim.
pub fn compress(s: &ToolSeries, steps_pa: &[f64], rim_m: f64, o: &ExtractOptions) -> Result<CompressTest, ResponseError> {
    let holds = steps_pa
        .iter()
        .map(|&p| Ok((s.select(&format!("{p}Pa"), |t, _, _| same(t, p))?, p)))
        .collect::<Result<Vec<_>, ResponseError>>()?;
    compress_test(0.0, rim_m, &holds, o)
}

/// Wall friction: one rotating hold per decreasing set point.
pub fn wallfric(s: &ToolSeries, steps_pa: &[f64], o: &ExtractOptions) -> Result<WallFrictionTest, ResponseError> {
    let holds = steps_pa
        .iter()
        .map(|&p| Ok((s.select(&format!("{p}Pa"), |t, w, _| same(t, p) && w > 0.0)?, p)))
        .collect::<Result<Vec<_>, ResponseError>>()?;
    wall_friction_test(&holds, o)
}

/// Tool radius of a stage kind [m].
pub fn tool_radius(manifest: &Manifest, kind: &StageKind) -> f64 {
    match kind {
        StageKind::ShearPre { .. } | StageKind::ShearYield { .. } => manifest.geometry.head_radius_m,
        _ => manifest.geometry.tool_radius_m,
    }
}
