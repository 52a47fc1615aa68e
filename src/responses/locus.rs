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
    /// τ \[Pa\] against σ \[Pa\]: slope \[-\], intercept τ0 \[Pa\].
    pub fit: LineFit,
    pub points: Vec<YieldPoint>,
}

impl YieldLocus {
    /// Slope \[-\] (tan of the angle of linearised internal friction).
    pub fn slope(&self) -> f64 {
        self.fit.slope
    }
    /// τ0 \[Pa\].
    pub fn intercept_pa(&self) -> f64 {
        self.fit.intercept
    }
    /// τ0 \[kPa\], the `yield_intercept` response.
    pub fn intercept_kpa(&self) -> f64 {
        self.fit.intercept / 1e3
    }
    /// Standard error of the slope \[-\] (`None` with two points).
    pub fn slope_se(&self) -> Option<f64> {
        self.fit.slope_se
    }
    /// Standard error of τ0 \[kPa\] (`None` with two points).
    pub fn intercept_se_kpa(&self) -> Option<f64> {
        self.fit.intercept_se.map(|v| v / 1e3)
    }
    /// R² of the fit.
    pub fn r2(&self) -> f64 {
        self.fit.r2
    }
    /// τ on the locus at σ \[Pa\].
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::responses::testutil::Noise;

    const SIGMA: [f64; 5] = [2000.0, 1750.0, 1500.0, 1250.0, 1000.0];

    fn points(mut tau: impl FnMut(f64) -> f64) -> Vec<YieldPoint> {
        SIGMA
            .iter()
            .map(|&s| YieldPoint {
                normal_stress_pa: s,
                shear_stress_pa: tau(s),
            })
            .collect()
    }

    #[test]
    fn exact_points_give_the_line_back_in_kpa() {
        let l = yield_locus(&points(|s| 0.608 * s + 140.0)).unwrap();
        assert!((l.slope() - 0.608).abs() < 1e-12);
        assert!((l.intercept_kpa() - 0.14).abs() < 1e-12);
        assert!((l.r2() - 1.0).abs() < 1e-12);
        assert!(l.slope_se().unwrap() < 1e-12);
        assert!((l.shear_stress_pa_at(2500.0) - 1660.0).abs() < 1e-9);
    }

    /// Noise σ_τ = 10 Pa on 5 points: theory SE(slope) = σ/√Sxx with
    /// Sxx = 625 000 Pa² → 0.01265; SE(τ0) = σ·√(1/5 + 1500²/Sxx) = 19.49 Pa.
    /// Errors must stay within 4 theory SE; the reported SE must be of the
    /// right size (within a factor 3: with 3 degrees of freedom s/σ varies a lot).
    #[test]
    fn noisy_points_stay_within_their_standard_errors() {
        let (se_slope, se_int) = (
            10.0 / 625_000f64.sqrt(),
            10.0 * (0.2f64 + 1500.0f64.powi(2) / 625_000.0).sqrt(),
        );
        let mut reported = Vec::new();
        for seed in 0..20 {
            let mut n = Noise::new(seed);
            let l = yield_locus(&points(|s| 0.6 * s + 140.0 + 10.0 * n.normal())).unwrap();
            assert!((l.slope() - 0.6).abs() < 4.0 * se_slope, "seed {seed}: {}", l.slope());
            assert!(
                (l.intercept_pa() - 140.0).abs() < 4.0 * se_int,
                "seed {seed}: {}",
                l.intercept_pa()
            );
            reported.push(l.slope_se().unwrap() / se_slope);
        }
        let mean_ratio = reported.iter().sum::<f64>() / reported.len() as f64;
        assert!(mean_ratio > 1.0 / 3.0 && mean_ratio < 3.0, "{mean_ratio}");
    }

    #[test]
    fn too_few_or_identical_points_are_errors() {
        assert!(yield_locus(&points(|s| s)[..1]).is_err());
        let same = [YieldPoint {
            normal_stress_pa: 1.0,
            shear_stress_pa: 1.0,
        }; 3];
        assert!(matches!(yield_locus(&same), Err(ResponseError::DegenerateFit { .. })));
    }
}
