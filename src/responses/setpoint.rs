//! Set-point check: did a stage hold its target normal stress?

use super::ResponseError;
use super::stats::{check_finite, mean, std_dev};
use serde::Serialize;

/// Relative deviation of the achieved mean above which a stage is flagged
/// (5 %, the brief's figure) **\[decision\]**.
pub const DEFAULT_SET_POINT_TOLERANCE: f64 = 0.05;

/// Achieved versus target normal stress of one stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetPointCheck {
    pub stage: String,
    pub target_pa: f64,
    /// Mean and sample standard deviation of the samples checked.
    pub mean_pa: f64,
    pub std_pa: f64,
    pub samples: usize,
    /// (mean − target)/target.
    pub relative_deviation: f64,
    /// Tolerance on |relative_deviation|.
    pub tolerance: f64,
    /// |relative_deviation| > tolerance.
    pub warning: bool,
}

/// Compare the mean of `normal_stress_pa` (the samples the response uses,
/// e.g. the steady window) with `target_pa` > 0.
pub fn set_point_check(
    stage: &str,
    target_pa: f64,
    normal_stress_pa: &[f64],
    tolerance: f64,
) -> Result<SetPointCheck, ResponseError> {
    let what = format!("set point of stage `{stage}`");
    if !(target_pa.is_finite() && target_pa > 0.0 && tolerance >= 0.0) {
        return Err(ResponseError::InvalidParameter {
            what,
            message: format!("target must be > 0 Pa and tolerance ≥ 0, got {target_pa} Pa and {tolerance}"),
        });
    }
    if normal_stress_pa.is_empty() {
        return Err(ResponseError::TooFewPoints {
            what,
            needed: 1,
            got: 0,
        });
    }
    check_finite(&what, normal_stress_pa)?;
    let m = mean(normal_stress_pa);
    let rel = (m - target_pa) / target_pa;
    Ok(SetPointCheck {
        stage: stage.to_string(),
        target_pa,
        mean_pa: m,
        std_pa: std_dev(normal_stress_pa),
        samples: normal_stress_pa.len(),
        relative_deviation: rel,
        tolerance,
        warning: rel.abs() > tolerance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::responses::testutil::Noise;

    #[test]
    fn warning_above_the_tolerance() {
        let ok = set_point_check("yield_1", 3000.0, &[2900.0; 10], DEFAULT_SET_POINT_TOLERANCE).unwrap();
        assert!((ok.relative_deviation + 1.0 / 30.0).abs() < 1e-12 && !ok.warning);
        let bad = set_point_check("yield_1", 3000.0, &[2800.0; 10], DEFAULT_SET_POINT_TOLERANCE).unwrap();
        assert!(bad.warning && (bad.relative_deviation + 1.0 / 15.0).abs() < 1e-12);
        assert!(set_point_check("x", 0.0, &[1.0], 0.05).is_err());
        assert!(set_point_check("x", 1.0, &[], 0.05).is_err());
    }

    /// 400 samples N(2900, 50²): mean within 4·50/√400 = 10 Pa of 2900.
    #[test]
    fn noisy_mean_and_std() {
        let v = Noise::new(7).add(&[2900.0; 400], 50.0);
        let c = set_point_check("preshear", 3000.0, &v, 0.05).unwrap();
        assert!(
            (c.mean_pa - 2900.0).abs() < 10.0 && (c.std_pa - 50.0).abs() < 7.1,
            "{c:?}"
        );
        assert!(!c.warning && c.samples == 400);
    }
}
