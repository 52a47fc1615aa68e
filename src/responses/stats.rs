//! Small statistics shared by the responses: checks, mean/std, least-squares
//! line, centred moving average.

use super::ResponseError;

/// Fail on empty, mismatched or non-finite input.
pub(crate) fn check_series(what: &str, x: &[f64], y: &[f64], needed: usize) -> Result<(), ResponseError> {
    if x.len() != y.len() {
        return Err(ResponseError::LengthMismatch {
            what: what.to_string(),
            left: x.len(),
            right: y.len(),
        });
    }
    check_finite(what, x)?;
    check_finite(what, y)?;
    if x.len() < needed {
        return Err(ResponseError::TooFewPoints {
            what: what.to_string(),
            needed,
            got: x.len(),
        });
    }
    Ok(())
}

/// Fail on the first non-finite value.
pub(crate) fn check_finite(what: &str, v: &[f64]) -> Result<(), ResponseError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(ResponseError::NonFinite {
            what: what.to_string(),
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}

/// Arithmetic mean (NaN for an empty slice).
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Sample standard deviation (n − 1 denominator; 0 for one value).
pub fn std_dev(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// Standard error of the mean by batch means: split `v` into `batches`
/// consecutive equal batches (the remainder at the start is dropped), then
/// SE = std(batch means)/√batches. Unlike σ/√n it stays honest for
/// autocorrelated noise (DEM stresses) as long as a batch is much longer
/// than the correlation time. `None` with fewer than 2 batches or fewer
/// than 2 samples per batch.
pub fn batch_means_se(v: &[f64], batches: usize) -> Option<f64> {
    if batches < 2 {
        return None;
    }
    batch_means(v, batches).map(|means| std_dev(&means) / (batches as f64).sqrt())
}

/// Means of `batches` consecutive equal batches of `v`, the remainder at
/// the start dropped; `None` with fewer than 2 samples per batch.
pub fn batch_means(v: &[f64], batches: usize) -> Option<Vec<f64>> {
    if batches == 0 || v.len() < 2 * batches {
        return None;
    }
    let size = v.len() / batches;
    let skip = v.len() - size * batches;
    Some(v[skip..].chunks(size).map(mean).collect())
}

/// Ordinary least-squares line y = slope·x + intercept.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LineFit {
    pub slope: f64,
    pub intercept: f64,
    /// Coefficient of determination 1 − SS_res/SS_tot (1 when SS_tot = 0
    /// and the fit is exact).
    pub r2: f64,
    /// Standard error of the slope, s/√Sxx with s² = SS_res/(n − 2);
    /// `None` for n = 2.
    pub slope_se: Option<f64>,
    /// Standard error of the intercept, s·√(1/n + x̄²/Sxx); `None` for n = 2.
    pub intercept_se: Option<f64>,
    /// Residual standard deviation s; `None` for n = 2.
    pub residual_std: Option<f64>,
    /// Number of points.
    pub n: usize,
}

impl LineFit {
    /// ŷ at x.
    pub fn at(&self, x: f64) -> f64 {
        self.slope * x + self.intercept
    }
}

/// Least-squares line through (x, y): slope = Sxy/Sxx,
/// intercept = ȳ − slope·x̄, with R² and standard errors (n − 2 degrees of
/// freedom). Needs ≥ 2 points with distinct x.
pub fn fit_line(what: &str, x: &[f64], y: &[f64]) -> Result<LineFit, ResponseError> {
    check_series(what, x, y, 2)?;
    let n = x.len();
    let (mx, my) = (mean(x), mean(y));
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let scale = x.iter().fold(0.0f64, |m, a| m.max(a.abs())).max(f64::MIN_POSITIVE);
    if sxx <= (scale * 1e-12).powi(2) * n as f64 {
        return Err(ResponseError::DegenerateFit {
            what: what.to_string(),
            reason: "all x values are equal; a line needs at least two distinct x".to_string(),
        });
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ss_res: f64 = x.iter().zip(y).map(|(a, b)| (b - slope * a - intercept).powi(2)).sum();
    let r2 = if syy > 0.0 { 1.0 - ss_res / syy } else { 1.0 };
    let (slope_se, intercept_se, residual_std) = if n > 2 {
        let s = (ss_res / (n - 2) as f64).sqrt();
        (
            Some(s / sxx.sqrt()),
            Some(s * (1.0 / n as f64 + mx * mx / sxx).sqrt()),
            Some(s),
        )
    } else {
        (None, None, None)
    };
    Ok(LineFit {
        slope,
        intercept,
        r2,
        slope_se,
        intercept_se,
        residual_std,
        n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn line_fit_matches_hand_values() {
        // x = 1,2,3,4; y = 2,4,5,4. x̄ = 2.5, ȳ = 3.75, Sxx = 5, Sxy = 3.5,
        // slope = 0.7, intercept = 2.0, fitted 2.7, 3.4, 4.1, 4.8,
        // SS_res = 0.49 + 0.36 + 0.81 + 0.64 = 2.3, SS_tot = 4.75,
        // s = √(2.3/2), se_slope = s/√5, se_int = s·√(1/4 + 6.25/5).
        let f = fit_line("t", &[1.0, 2.0, 3.0, 4.0], &[2.0, 4.0, 5.0, 4.0]).unwrap();
        assert_relative_eq!(f.slope, 0.7, epsilon = 1e-12);
        assert_relative_eq!(f.intercept, 2.0, epsilon = 1e-12);
        assert_relative_eq!(f.r2, 1.0 - 2.3 / 4.75, epsilon = 1e-12);
        let s = (2.3f64 / 2.0).sqrt();
        assert_relative_eq!(f.slope_se.unwrap(), s / 5f64.sqrt(), epsilon = 1e-12);
        assert_relative_eq!(
            f.intercept_se.unwrap(),
            s * (0.25f64 + 6.25 / 5.0).sqrt(),
            epsilon = 1e-12
        );
        assert!(fit_line("t", &[1.0, 1.0], &[1.0, 2.0]).is_err());
    }
}
