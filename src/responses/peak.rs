//! Yield-peak detection: τ rises, peaks and drops.

use super::ResponseError;
use super::stats::{check_series, moving_average, std_dev};

/// How a peak is recognised.
///
/// The series is smoothed by a centred moving average of
/// `smoothing_samples` samples. Walking forward, the running maximum of the
/// smoothed series is a peak once the smoothed series has fallen below it
/// by the drop threshold and had risen to it by at least the same amount
/// from its lowest earlier value. The threshold is
/// max(`min_drop_fraction`·|peak|, `noise_factor`·σ_noise/√w), where
/// σ_noise is the standard deviation of raw − smoothed, so noise alone does
/// not make a peak. Only samples with a full smoothing window are used.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PeakCriterion {
    /// Moving-average width w (odd; an even value is increased by one).
    pub smoothing_samples: usize,
    /// Smallest drop after the peak, relative to the peak.
    pub min_drop_fraction: f64,
    /// Smallest drop in units of the smoothed noise σ_noise/√w.
    pub noise_factor: f64,
}

impl Default for PeakCriterion {
    /// w = 11, drop ≥ 5 % of the peak and ≥ 4 smoothed-noise σ
    /// **[decision]**.
    fn default() -> Self {
        PeakCriterion {
            smoothing_samples: 11,
            min_drop_fraction: 0.05,
            noise_factor: 4.0,
        }
    }
}

/// A detected yield peak.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct YieldPeak {
    /// Sample index and time of the smoothed maximum.
    pub index: usize,
    pub time_s: f64,
    /// The smoothed value at the peak (the yield value reported).
    pub value: f64,
    /// The largest raw value within the smoothing window around the peak
    /// (biased upwards by noise; for information).
    pub raw_max_near_peak: f64,
    /// Index and time where the drop confirmed the peak.
    pub confirmed_index: usize,
    pub confirmed_s: f64,
    /// The drop threshold used and the noise estimate σ_noise behind it.
    pub drop_threshold: f64,
    pub noise_std: f64,
    /// The smoothing width actually used.
    pub smoothing_samples: usize,
}

/// Find the first yield peak of `values(time_s)`; `what` names the series.
/// Returns [`ResponseError::NoPeak`] when the series never drops after a
/// rise by the threshold (still rising, flat, or only falling).
pub fn yield_peak(
    what: &str,
    time_s: &[f64],
    values: &[f64],
    criterion: &PeakCriterion,
) -> Result<YieldPeak, ResponseError> {
    let w = criterion.smoothing_samples.max(1) | 1;
    check_series(what, time_s, values, w + 2)?;
    if !(criterion.min_drop_fraction >= 0.0 && criterion.noise_factor >= 0.0) {
        return Err(ResponseError::InvalidParameter {
            what: what.to_string(),
            message: "min_drop_fraction and noise_factor must be ≥ 0".to_string(),
        });
    }
    let s = moving_average(values, w);
    let resid: Vec<f64> = values.iter().zip(&s).map(|(v, m)| v - m).collect();
    let noise_std = std_dev(&resid);
    let noise_floor = criterion.noise_factor * noise_std / (w as f64).sqrt();
    let threshold = |peak: f64| (criterion.min_drop_fraction * peak.abs()).max(noise_floor);
    let half = w / 2;
    let (lo, hi) = (half, values.len() - 1 - half);
    let mut low = s[lo];
    let mut best = lo;
    let mut low_before_best = s[lo];
    for i in lo..=hi {
        if s[i] > s[best] {
            best = i;
            low_before_best = low;
        }
        low = low.min(s[i]);
        let th = threshold(s[best]);
        if s[best] - s[i] >= th && th > 0.0 {
            if s[best] - low_before_best >= th {
                let a = best.saturating_sub(half);
                let b = (best + half).min(values.len() - 1);
                return Ok(YieldPeak {
                    index: best,
                    time_s: time_s[best],
                    value: s[best],
                    raw_max_near_peak: values[a..=b].iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                    confirmed_index: i,
                    confirmed_s: time_s[i],
                    drop_threshold: th,
                    noise_std,
                    smoothing_samples: w,
                });
            }
            // A fall without a preceding rise: start looking afresh from here.
            best = i;
            low = s[i];
            low_before_best = s[i];
        }
    }
    let th = threshold(s[best]);
    let reason = if best == hi {
        format!(
            "the smoothed series (w = {w}) is still rising at its end (t = {:.4e} s, value {:.4e}); shear longer",
            time_s[hi], s[hi]
        )
    } else {
        format!(
            "after the maximum {:.4e} at t = {:.4e} s the smoothed series (w = {w}) falls by only {:.4e}, less than the threshold {:.4e}",
            s[best],
            time_s[best],
            s[best] - s[best..=hi].iter().cloned().fold(f64::INFINITY, f64::min),
            th
        )
    };
    Err(ResponseError::NoPeak {
        what: what.to_string(),
        reason,
    })
}
