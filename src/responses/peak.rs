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
/// max(`min_drop_fraction`·|peak|, `noise_factor`·√2·σ_s), where σ_s is
/// the noise left in the smoothed series (√2·σ_s is the scatter of the
/// difference of two smoothed values), so noise alone does not make a peak.
/// σ_s is the larger of two estimates: σ_noise/√w with σ_noise the standard
/// deviation of raw − smoothed (right for white noise), and a robust
/// estimate from the smoothed series itself, 1.4826·MAD(Δ²)/√6 with
/// Δ²_i = s_{i+w} − 2s_i + s_{i−w} (second differences at lag w cancel a
/// smooth trend; for white noise of the smoothed series their std is
/// √6·σ_s). The second estimate matters for DEM stresses, whose noise is
/// strongly autocorrelated (lag-one correlation ≈ 0.98 measured on a
/// LIGGGHTS torque series) and hardly reduced by smoothing. Neither
/// estimate sees fluctuations slower than the smoothing window, so with
/// correlated noise give `relative_noise`: the coefficient of variation of
/// the smoothed series measured on an independent steady stage (the
/// pre-shear, see [`smoothed_relative_noise`]); σ_s is then at least
/// `relative_noise`·|peak|. Only samples with a full smoothing window are
/// used.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PeakCriterion {
    /// Moving-average width w (odd; an even value is increased by one).
    pub smoothing_samples: usize,
    /// Smallest drop after the peak, relative to the peak.
    pub min_drop_fraction: f64,
    /// Smallest drop (and rise) in units of √2·σ_s.
    pub noise_factor: f64,
    /// Coefficient of variation of the smoothed series from an independent
    /// steady stage; `None` = estimate the noise from the series only.
    pub relative_noise: Option<f64>,
}

impl Default for PeakCriterion {
    /// w = 11, drop ≥ 5 % of the peak and ≥ 6·√2 σ_s **\[decision\]**. The
    /// factor 6 is measured, not guessed: on 600 samples of white noise
    /// with 5 % or 10 % CV, a factor 4 gave false peaks in 37 of 400 seeds,
    /// 5 in 1 of 400, 6 in none (the walk tests many windows, so the factor
    /// must cover that multiplicity).
    fn default() -> Self {
        PeakCriterion {
            smoothing_samples: 11,
            min_drop_fraction: 0.05,
            noise_factor: 6.0,
            relative_noise: None,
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
    /// The drop threshold used.
    pub drop_threshold: f64,
    /// σ_noise, the standard deviation of raw − smoothed.
    pub noise_std: f64,
    /// σ_s estimated from the series itself (the threshold may use the
    /// larger `relative_noise`·|peak|).
    pub smoothed_noise_std: f64,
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
    let half = w / 2;
    let resid: Vec<f64> = values.iter().zip(&s).map(|(v, m)| v - m).collect();
    let noise_std = std_dev(&resid);
    // A rise or a drop is the difference of two smoothed values, each with
    // noise σ_noise/√w: its scatter is √2·σ_noise/√w.
    let smoothed_noise_std =
        (noise_std / (w as f64).sqrt()).max(robust_smoothed_noise(&s[half..values.len() - half], w));
    if criterion.relative_noise.is_some_and(|r| !(r.is_finite() && r >= 0.0)) {
        return Err(ResponseError::InvalidParameter {
            what: what.to_string(),
            message: format!(
                "relative_noise must be finite and ≥ 0, got {:?}",
                criterion.relative_noise
            ),
        });
    }
    let k = criterion.noise_factor * std::f64::consts::SQRT_2;
    let noise_floor = k * smoothed_noise_std;
    let relative = criterion.relative_noise.unwrap_or(0.0);
    let threshold = |peak: f64| {
        (criterion.min_drop_fraction * peak.abs())
            .max(noise_floor)
            .max(k * relative * peak.abs())
    };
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
                    smoothed_noise_std,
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
    let reason = if s[best] - s[hi] <= th {
        format!(
            "no drop beyond the threshold {th:.4e} after the maximum {:.4e} at t = {:.4e} s: the smoothed series (w = {w}) is still rising, or flat within noise, at its end (t = {:.4e} s, value {:.4e}); shear longer",
            s[best], time_s[best], time_s[hi], s[hi]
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

/// Coefficient of variation of `values` smoothed by the centred moving
/// average of width `w` (odd): std(smoothed)/|mean|, using only samples with
/// a full window. Measured on a steady stage (pre-shear τ), it is the
/// `relative_noise` of a [`PeakCriterion`]. `None` when fewer than
/// 2·w samples or the mean is 0.
pub fn smoothed_relative_noise(values: &[f64], w: usize) -> Option<f64> {
    let w = w.max(1) | 1;
    if values.len() < 2 * w || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let half = w / 2;
    let s = moving_average(values, w);
    let inner = &s[half..s.len() - half];
    let m = super::stats::mean(inner);
    (m != 0.0).then(|| std_dev(inner) / m.abs())
}

/// 1.4826·MAD of the lag-`w` second differences of `s`, divided by √6: a
/// trend-insensitive estimate of the noise in the smoothed series `s`
/// (0 when `s` is too short).
fn robust_smoothed_noise(s: &[f64], w: usize) -> f64 {
    if s.len() <= 2 * w {
        return 0.0;
    }
    let mut d: Vec<f64> = (w..s.len() - w)
        .map(|i| (s[i + w] - 2.0 * s[i] + s[i - w]).abs())
        .collect();
    let mid = d.len() / 2;
    let (_, median, _) = d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    1.4826 * *median / 6f64.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::responses::testutil::{Noise, times};

    /// τ(t) = τp·(t/tp)·e^(1 − t/tp): rises, peaks exactly at t = tp with
    /// τp, then falls to 0.41 τp at 3 tp.
    fn curve(t: &[f64], tp: f64, tau_p: f64) -> Vec<f64> {
        t.iter().map(|t| tau_p * (t / tp) * (1.0 - t / tp).exp()).collect()
    }

    /// 600 samples over 3 tp, noise σ = 2 % of τp, w = 11. Tolerance on the
    /// value: the smoothed noise is 2 %/√11 = 0.60 %; taking the maximum of
    /// the smoothed series over the flat top biases it up by a few of those,
    /// so allow 4 × 0.60 % = 2.4 %, plus the smoothing bias of the curvature,
    /// (w² − 1)/24·h²·|τ''| = 5·(tp/200)²·τp/tp² = 0.0125 %: 2.5 % in all.
    /// Time: within the top the curve is flat to 2.4 % for |t − tp| < 0.22 tp.
    #[test]
    fn finds_the_peak_of_a_noisy_rise_and_fall() {
        let (tp, tau_p) = (0.1, 1500.0);
        let t = times(600, 3.0 * tp);
        let clean = curve(&t, tp, tau_p);
        let noise_free = yield_peak("tau", &t, &clean, &PeakCriterion::default()).unwrap();
        assert!((noise_free.value - tau_p).abs() < 2e-4 * tau_p, "{noise_free:?}");
        assert!((noise_free.time_s - tp).abs() <= 3.0 * tp / 599.0);
        for seed in 0..20 {
            let v = Noise::new(seed).add(&clean, 0.02 * tau_p);
            let p = yield_peak("tau", &t, &v, &PeakCriterion::default()).unwrap();
            assert!((p.value - tau_p).abs() < 0.025 * tau_p, "seed {seed}: {p:?}");
            assert!((p.time_s - tp).abs() < 0.22 * tp, "seed {seed}: {p:?}");
            assert!(p.confirmed_index > p.index && p.smoothing_samples == 11);
            assert!(
                (p.noise_std / (0.02 * tau_p) - 1.0).abs() < 0.2,
                "noise estimate {}",
                p.noise_std
            );
        }
    }

    #[test]
    fn no_peak_when_still_rising_flat_or_only_falling() {
        const SEEDS: u64 = 200;
        let t = times(500, 1.0);
        let rising: Vec<f64> = t.iter().map(|t| 1000.0 * t).collect();
        let levelling: Vec<f64> = t.iter().map(|t| 1000.0 * (1.0 - (-t / 0.3).exp())).collect();
        let falling: Vec<f64> = t.iter().map(|t| 1000.0 * (-t).exp()).collect();
        for seed in 0..SEEDS {
            let mut n = Noise::new(100 + seed);
            // σ = 2 % noise, the smoothed noise is 0.6 %: a 5 % drop never
            // comes from noise; at 5 % noise the noise term of the threshold
            // (6·√2·1.5 % = 12.8 %) must hold.
            for (name, v) in [
                ("rising", n.add(&rising, 20.0)),
                ("levelling", n.add(&levelling, 20.0)),
                ("flat", n.add(&vec![1000.0; 500], 20.0)),
                ("flat, 5 % noise", n.add(&vec![1000.0; 500], 50.0)),
                ("falling", n.add(&falling, 20.0)),
            ] {
                match yield_peak(name, &t, &v, &PeakCriterion::default()) {
                    Err(ResponseError::NoPeak { reason, .. }) => {
                        if name == "rising" {
                            assert!(reason.contains("still rising"), "{reason}");
                        }
                    }
                    other => panic!("{name} seed {seed}: {other:?}"),
                }
            }
        }
    }

    /// A peak followed by a plateau 15 % lower (residual flow) is found; a
    /// later, higher bump does not replace the first peak.
    #[test]
    fn the_first_confirmed_peak_wins() {
        let t = times(800, 4.0);
        let v: Vec<f64> = t
            .iter()
            .map(|&t| {
                let first = 1000.0 * (t / 0.5) * (1.0 - t / 0.5).exp();
                if t < 0.9 {
                    first
                } else {
                    first.max(850.0) + if t > 3.0 { 400.0 } else { 0.0 }
                }
            })
            .collect();
        let p = yield_peak("tau", &t, &v, &PeakCriterion::default()).unwrap();
        assert!((p.time_s - 0.5).abs() < 0.01 && (p.value - 1000.0).abs() < 1.0, "{p:?}");
    }

    /// Stationary AR(1) noise, lag-one correlation rho, std sigma.
    fn ar1(n: &mut Noise, len: usize, rho: f64, sigma: f64) -> Vec<f64> {
        let mut x = sigma * n.normal();
        (0..len)
            .map(|_| {
                x = rho * x + (1.0 - rho * rho).sqrt() * sigma * n.normal();
                x
            })
            .collect()
    }

    /// Correlated noise (ρ = 0.98, σ = 5 % on a 1000 Pa plateau, 600
    /// samples) wanders on scales far longer than w = 11, so the estimates
    /// from the series itself let false peaks through in nearly every
    /// seed. With `relative_noise` measured on an independent steady
    /// stretch of the same noise, a false peak needs a rise and a drop of
    /// 6·√2·5 % ≈ 42 %, i.e. 6 standard deviations of a difference, each:
    /// allow at most 2 of 200 seeds. The steady stretch is 3000 samples (60
    /// correlation lengths 1/(1 − ρ)) so that the measured noise itself is
    /// good to ~10 % (with a factor 4 and 600 samples, ±20 %, 3 of these 200
    /// seeds gave false peaks).
    /// The true peak of the rise-and-fall curve (a 59 % drop; threshold
    /// 6·√2·3 % ≈ 25 % at 3 % noise) is still found.
    #[test]
    fn correlated_noise_needs_the_relative_noise_of_a_steady_stage() {
        let t = times(600, 1.0);
        let (mut blind, mut informed) = (0, 0);
        for seed in 0..200 {
            let mut n = Noise::new(9000 + seed);
            let v: Vec<f64> = ar1(&mut n, 600, 0.98, 50.0).iter().map(|x| 1000.0 + x).collect();
            let steady: Vec<f64> = ar1(&mut n, 3000, 0.98, 50.0).iter().map(|x| 1000.0 + x).collect();
            let c = PeakCriterion {
                relative_noise: smoothed_relative_noise(&steady, 11),
                ..Default::default()
            };
            blind += yield_peak("x", &t, &v, &PeakCriterion::default()).is_ok() as usize;
            informed += yield_peak("x", &t, &v, &c).is_ok() as usize;
        }
        assert!(blind > 100, "the blind criterion should be fooled here: {blind}");
        assert!(informed <= 2, "false peaks with relative_noise: {informed}/200");

        let tt = times(600, 0.3);
        let curve = curve(&tt, 0.1, 1000.0);
        for seed in 0..20 {
            let mut n = Noise::new(seed);
            let v: Vec<f64> = curve
                .iter()
                .zip(ar1(&mut n, 600, 0.98, 30.0))
                .map(|(c, x)| c + x)
                .collect();
            let steady: Vec<f64> = ar1(&mut n, 600, 0.98, 30.0).iter().map(|x| 1000.0 + x).collect();
            let c = PeakCriterion {
                relative_noise: smoothed_relative_noise(&steady, 11),
                ..Default::default()
            };
            let p = yield_peak("tau", &tt, &v, &c).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            // Correlated 3 % noise barely averages out: allow 4 σ = 12 %.
            assert!((p.value - 1000.0).abs() < 120.0, "seed {seed}: {p:?}");
        }
    }

    /// Measurement, not a check: false-peak counts on flat white noise for
    /// noise factors 4, 5, 6 (the figures behind the default). Run with
    /// `cargo test --lib false_peak_rates -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn false_peak_rates() {
        let t = times(600, 1.0);
        for k in [4.0, 5.0, 6.0] {
            for sigma in [20.0, 50.0, 100.0] {
                let c = PeakCriterion {
                    noise_factor: k,
                    ..Default::default()
                };
                let hits = (0..400u64)
                    .filter(|seed| {
                        let v = Noise::new(7000 + seed).add(&vec![1000.0; 600], sigma);
                        yield_peak("x", &t, &v, &c).is_ok()
                    })
                    .count();
                println!(
                    "noise factor {k}, CV {:.0} %: false peaks in {hits}/400 seeds",
                    sigma / 10.0
                );
            }
        }
    }
}
