//! The yield locus τ = slope·σ + τ0 through the yield points.

use super::ResponseError;
use super::stats::{LineFit, fit_line};

/// One yield point (normal stress at yield, peak shear stress), SI.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct YieldPoint {
    pub normal_stress_pa: f64,
    pub shear_stress_pa: f64,
}

/// The least-squares yield locus (SI inside; `_kpa` accessors for reports).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct YieldLocus {
    /// τ [Pa] against σ [Pa]: slope [-], intercept τ0 [Pa].
    pub fit: LineFit,
    pub points: Vec<YieldPoint>,
}

impl YieldLocus {
    /// Slope [-] (tan of the angle of linearised internal friction).
    pub fn slope(&self) -> f64 {
        self.fit.slope
    }
    /// τ0 [Pa].
    pub fn intercept_pa(&self) -> f64 {
        self.fit.intercept
    }
    /// τ0 [kPa], the `yield_intercept` response.
    pub fn intercept_kpa(&self) -> f64 {
        self.fit.intercept / 1e3
    }
    /// Standard error of the slope [-] (`None` with two points).
    pub fn slope_se(&self) -> Option<f64> {
        self.fit.slope_se
    }
    /// Standard error of τ0 [kPa] (`None` with two points).
    pub fn intercept_se_kpa(&self) -> Option<f64> {
        self.fit.intercept_se.map(|v| v / 1e3)
    }
    /// R² of the fit.
    pub fn r2(&self) -> f64 {
        self.fit.r2
    }
    /// τ on the locus at σ [Pa].
    pub fn shear_stress_pa_at(&self, normal_stress_pa: f64) -> f64 {
        self.fit.at(normal_stress_pa)
    }
}

/// Least-squares line τ = slope·σ + τ0 through ≥ 2 yield points with
/// distinct σ (standard errors need ≥ 3).
pub fn yield_locus(points: &[YieldPoint]) -> Result<YieldLocus, ResponseError> {
    let sigma: Vec<f64> = points.iter().map(|p| p.normal_stress_pa).collect();
    let tau: Vec<f64> = points.iter().map(|p| p.shear_stress_pa).collect();
    Ok(YieldLocus {
        fit: fit_line("yield locus", &sigma, &tau)?,
        points: points.to_vec(),
    })
}
