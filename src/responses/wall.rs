//! Wall friction angle from the wall τ–σ points.

use super::ResponseError;
use super::stats::{LineFit, fit_line};
use serde::Serialize;

/// Wall yield locus and its angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallFriction {
    /// φ_w = atan(slope) [deg], the `wall_friction_angle` response.
    pub angle_deg: f64,
    /// τ [Pa] against σ [Pa].
    pub fit: LineFit,
}

/// Least-squares line τ = slope·σ + b through the steady wall points
/// (σ_k, τ_k) [Pa]; φ_w = atan(slope) in degrees.
pub fn wall_friction(normal_stress_pa: &[f64], shear_stress_pa: &[f64]) -> Result<WallFriction, ResponseError> {
    let fit = fit_line("wall friction", normal_stress_pa, shear_stress_pa)?;
    Ok(WallFriction {
        angle_deg: fit.slope.atan().to_degrees(),
        fit,
    })
}
