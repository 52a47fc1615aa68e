//! Wall friction angle from the wall τ–σ points.

use super::ResponseError;
use super::stats::{LineFit, fit_line};
use serde::Serialize;

/// Wall yield locus and its angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallFriction {
    /// φ_w = atan(slope) \[deg\], the `wall_friction_angle` response.
    pub angle_deg: f64,
    /// τ \[Pa\] against σ \[Pa\].
    pub fit: LineFit,
}

/// Least-squares line τ = slope·σ + b through the steady wall points
/// (σ_k, τ_k) \[Pa\]; φ_w = atan(slope) in degrees.
pub fn wall_friction(normal_stress_pa: &[f64], shear_stress_pa: &[f64]) -> Result<WallFriction, ResponseError> {
    let fit = fit_line("wall friction", normal_stress_pa, shear_stress_pa)?;
    Ok(WallFriction {
        angle_deg: fit.slope.atan().to_degrees(),
        fit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::responses::testutil::Noise;

    /// Seven stages σ = 1…7 kPa. Exact τ = tan 12°·σ + 50 Pa gives 12°.
    /// With σ_τ = 20 Pa noise: SE(slope) = 20/√Sxx, Sxx = 28·10⁶ Pa² →
    /// 0.00378; dφ = d(slope)·cos²φ → 0.207°; allow 4 SE = 0.83°.
    #[test]
    fn angle_from_the_slope() {
        let sigma: Vec<f64> = (1..=7).map(|k| 1000.0 * k as f64).collect();
        let tan = 12f64.to_radians().tan();
        let tau: Vec<f64> = sigma.iter().map(|s| tan * s + 50.0).collect();
        let w = wall_friction(&sigma, &tau).unwrap();
        assert!((w.angle_deg - 12.0).abs() < 1e-9 && (w.fit.intercept - 50.0).abs() < 1e-9);
        for seed in 0..20 {
            let noisy = Noise::new(seed).add(&tau, 20.0);
            let w = wall_friction(&sigma, &noisy).unwrap();
            assert!((w.angle_deg - 12.0).abs() < 0.83, "seed {seed}: {}", w.angle_deg);
        }
    }
}
