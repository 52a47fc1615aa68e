//! Yield point of a yield stage: under slowly started rotation τ rises, then
//! either peaks and drops or levels off at the stress the bed flows at.
//!
//! The rule works on **window means** of τ: consecutive blocks of
//! `samples_per_window` samples from the start of rotation. The yield deck
//! stops on exactly this rule, evaluated on the same samples (its window
//! means average the rows `series.txt` prints, over the same blocks), so a
//! stage the deck ends is a stage the extraction accepts, and one that hits
//! the deck's window cap is reported as still rising, never as a number.
//!
//! With m_n the mean of window n (n = 1, 2, …), M_n = max_{i≤n} m_i, and a
//! reference r that starts below any τ (window 1 is always a step up):
//!
//! * if m_n > (1 + `rise`)·r then r = m_n and window n is the last step up u;
//!   the flat count is c = n − u;
//! * no stop is judged in windows n ≤ `ramp_windows` (the speed ramp);
//!   their means still count for M and r;
//! * **peak** at n: m_n < (1 − `peak_drop`)·M_n;
//! * **plateau** at n (when allowed): c ≥ `windows`, i.e. for `windows`
//!   windows τ has not risen by more than `rise` above its last step up.
//!
//! Either way the yield shear stress is M_n, the largest window mean, and
//! the normal stress is the mean σ of that window. On a plateau that is the
//! level the bed yields and flows at; a slow creep above it (seen in
//! LIGGGHTS as the head beds in) is left out by construction. The largest of
//! K noisy window means is biased upwards by about one window-mean standard
//! deviation for K ≈ 5; `window_noise_pa` reports that standard deviation.
//!
//! **Softening.** A drop smaller than `peak_drop` still marks incipient
//! failure when it is real: with s the window noise, the detection is
//! `softened` when both of the last two windows at confirmation lie after
//! the maximum and below M − max(`softening_sds`·s, rise·M) (rise: the
//! plateau band, 0 for peaks only). s rests on a few second differences,
//! so it scatters, and the false-alarm rate is well above the Gaussian
//! ≈ 5e-4 of exact s. Measured over 5 000 seeds at 3 SDs
//! (`softening_rates_on_noisy_plateaus_and_drops`): 1.7 % of noisy flat
//! plateaus (window-mean CV 1.6 %) are called softened, and 95 % of 6 %
//! drops at a window-mean CV of 0.6 % are found (4 SDs: 0.56 % and 76 %). The deck's stop (`kind`) and the yield value M are unchanged by
//! it; only the report's reading of them.
use super::ResponseError;
use super::stats::{check_series, mean};
use serde::{Deserialize, Serialize};

/// How a yield point is recognised (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct YieldRule {
    /// Samples per window (the deck's window length over its print interval).
    pub samples_per_window: usize,
    /// Windows of the speed ramp, not judged.
    pub ramp_windows: usize,
    /// A window mean this fraction below the running maximum is a peak.
    pub peak_drop: f64,
    /// Accept a plateau as the yield point; `None` = peaks only.
    pub plateau: Option<PlateauRule>,
    /// Window-noise SDs a drop after the maximum must exceed for the
    /// detection to count as softened (see the module doc).
    pub softening_sds: f64,
}

impl Default for YieldRule {
    /// 10 samples per window, 3 ramp windows, a 25 % drop for a peak, and a
    /// plateau after 5 windows within 2 % **\[decision\]** (the scene's
    /// `[shear]` table sets them; the deck uses the same values).
    fn default() -> Self {
        YieldRule {
            samples_per_window: 10,
            ramp_windows: 3,
            peak_drop: 0.25,
            plateau: Some(PlateauRule { rise: 0.02, windows: 5 }),
            softening_sds: 3.0,
        }
    }
}

/// A plateau: `windows` windows without a rise of more than `rise`
/// (relative) above the last step up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlateauRule {
    pub rise: f64,
    pub windows: usize,
}

/// How the yield point was confirmed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum YieldKind {
    Peak,
    Plateau,
}

/// A detected yield point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct YieldDetection {
    pub kind: YieldKind,
    /// 1-based window holding the largest mean, and the window that
    /// confirmed it.
    pub window: usize,
    pub confirmed_window: usize,
    /// End time of the largest-mean window [s].
    pub time_s: f64,
    /// The largest window mean of τ: the yield shear stress [Pa].
    pub shear_stress_pa: f64,
    /// Mean σ over that window [Pa].
    pub normal_stress_pa: f64,
    /// Window-to-window noise of the means after the ramp, robust to a
    /// linear trend and to the peak (see `window_noise`) [Pa].
    pub window_noise_pa: f64,
    /// Set when a drop of `peak_drop`·M is within 4 window-noise standard
    /// deviations, so noise alone could have made or hidden the peak.
    pub warning: Option<String>,
    /// All window means of τ up to the confirming one [Pa].
    pub window_means_pa: Vec<f64>,
    /// (M − max(m_{n−1}, m_n))/M: how far the last two window means at
    /// confirmation lie below the yield value (0 when either of them is the
    /// maximum or precedes it) [-].
    pub post_peak_drop: f64,
    /// τ fell significantly after its maximum (see the module doc): a peak
    /// of incipient failure, whichever way the deck stopped.
    pub softened: bool,
}

/// The post-peak drop of means `m` confirmed at index `n` with the maximum
/// at `best` (see [`YieldDetection::post_peak_drop`]), and whether it is
/// more than `sds` window noises `noise` and the plateau band `rise` below
/// the maximum.
fn post_peak_drop(m: &[f64], best: usize, n: usize, noise: f64, rise: f64, sds: f64) -> (f64, bool) {
    if n < best + 2 || m[best] <= 0.0 {
        return (0.0, false);
    }
    let drop = m[best] - m[n - 1].max(m[n]);
    let significant = drop > (sds * noise).max(rise * m[best]);
    (drop / m[best], significant)
}

/// The stop rule, one window mean at a time (see the module doc): what
/// [`detect_yield`] applies to a series and the native engine's yield
/// stage applies as it runs, as the yield deck does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YieldWatch {
    /// Windows seen, the 0-based window of the largest mean and that mean,
    /// the reference r and the 0-based window of the last step up.
    windows: usize,
    best: usize,
    max: f64,
    reference: f64,
    step_up: usize,
}

impl Default for YieldWatch {
    fn default() -> Self {
        YieldWatch { windows: 0, best: 0, max: f64::NEG_INFINITY, reference: f64::NEG_INFINITY, step_up: 0 }
    }
}

impl YieldWatch {
    /// Take the mean `m` of the next window; the kind of yield point it
    /// confirms under `rule`, if any.
    pub fn push(&mut self, m: f64, rule: &YieldRule) -> Option<YieldKind> {
        let n = self.windows;
        self.windows += 1;
        if m > self.max {
            (self.best, self.max) = (n, m);
        }
        let rise = rule.plateau.map_or(0.0, |p| p.rise);
        if m > (1.0 + rise) * self.reference {
            (self.reference, self.step_up) = (m, n);
        }
        if n < rule.ramp_windows {
            None
        } else if m < (1.0 - rule.peak_drop) * self.max {
            Some(YieldKind::Peak)
        } else if rule.plateau.is_some_and(|p| n - self.step_up >= p.windows) {
            Some(YieldKind::Plateau)
        } else {
            None
        }
    }

    /// The 0-based window of the largest mean so far, and that mean.
    pub fn best(&self) -> (usize, f64) {
        (self.best, self.max)
    }

    /// The 0-based window of the last step up.
    pub fn step_up(&self) -> usize {
        self.step_up
    }
}

/// Means of consecutive blocks of `n` values; a trailing partial block is
/// dropped.
pub fn window_means(values: &[f64], n: usize) -> Vec<f64> {
    values.chunks_exact(n.max(1)).map(mean).collect()
}

/// 1.4826·median|Δ²m|/√6: the standard deviation of independent window
/// means from their second differences Δ²m_n = m_{n+1} − 2m_n + m_{n−1}
/// (SD √6·σ for white noise; a linear trend cancels, a curved one such as
/// the end of the rise inflates the estimate, so it errs high). 0 for
/// fewer than 3 means.
fn window_noise(m: &[f64]) -> f64 {
    let mut d: Vec<f64> = m.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    let k = d.len();
    let median = if k % 2 == 1 { d[k / 2] } else { 0.5 * (d[k / 2 - 1] + d[k / 2]) };
    1.4826 * median / 6f64.sqrt()
}

/// Yield point of τ(t) (`tau`) with σ (`sigma`), sampled from the start of
/// rotation; `what` names the series in errors.
pub fn detect_yield(
    what: &str,
    time_s: &[f64],
    tau: &[f64],
    sigma: &[f64],
    rule: &YieldRule,
) -> Result<YieldDetection, ResponseError> {
    let bad = |message: String| ResponseError::InvalidParameter { what: what.to_string(), message };
    if rule.samples_per_window == 0 {
        return Err(bad("samples_per_window must be ≥ 1".into()));
    }
    if !(rule.softening_sds > 0.0 && rule.softening_sds.is_finite()) {
        return Err(bad(format!("softening_sds must be > 0, got {}", rule.softening_sds)));
    }
    if !(rule.peak_drop > 0.0 && rule.peak_drop < 1.0) {
        return Err(bad(format!("peak_drop must be in (0, 1), got {}", rule.peak_drop)));
    }
    if let Some(p) = rule.plateau
        && !(p.rise >= 0.0 && p.rise.is_finite() && p.windows >= 1)
    {
        return Err(bad(format!("plateau rise must be ≥ 0 and windows ≥ 1, got {p:?}")));
    }
    let spw = rule.samples_per_window;
    check_series(what, time_s, tau, (rule.ramp_windows + 1) * spw)?;
    if sigma.len() != tau.len() {
        return Err(bad(format!("σ has {} samples, τ {}", sigma.len(), tau.len())));
    }
    let m = window_means(tau, spw);
    let rise = rule.plateau.map_or(0.0, |p| p.rise);
    let mut watch = YieldWatch::default();
    for n in 0..m.len() {
        if let Some(kind) = watch.push(m[n], rule) {
            let best = watch.best().0;
            let block = best * spw..(best + 1) * spw;
            let noise = window_noise(&m[rule.ramp_windows.min(n)..=n]);
            let (drop, softened) = post_peak_drop(&m, best, n, noise, rise, rule.softening_sds);
            let warning = (rule.peak_drop * m[best] < 4.0 * noise).then(|| {
                format!(
                    "window means scatter by {noise:.3e} ({:.1} % of the yield value): a {} drop is within 4 noise SDs; use longer windows or more particles",
                    100.0 * noise / m[best],
                    rule.peak_drop
                )
            });
            return Ok(YieldDetection {
                kind,
                window: best + 1,
                confirmed_window: n + 1,
                time_s: time_s[block.end - 1],
                shear_stress_pa: m[best],
                normal_stress_pa: mean(&sigma[block]),
                window_noise_pa: noise,
                warning,
                window_means_pa: m[..=n].to_vec(),
                post_peak_drop: drop,
                softened,
            });
        }
    }
    let last = m.len().saturating_sub(1);
    let best = watch.best().0;
    let trend = if rule.plateau.is_some() {
        format!("it last rose by more than {rise} at window {}", watch.step_up() + 1)
    } else {
        "plateaus are not accepted (yield_rule = \"peak\")".to_string()
    };
    Err(ResponseError::NoPeak {
        what: what.to_string(),
        reason: format!(
            "{} windows of {spw} samples: the largest window mean {:.4e} (window {}) was never followed by a drop of {} and {trend}; the last window mean is {:.4e}. Shear longer (numerics.max_windows) or check the rate",
            m.len(),
            m[best],
            best + 1,
            rule.peak_drop,
            m[last]
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::responses::testutil::{Noise, times};

    const RULE: YieldRule = YieldRule {
        samples_per_window: 10,
        ramp_windows: 3,
        peak_drop: 0.25,
        plateau: Some(PlateauRule { rise: 0.02, windows: 5 }),
        softening_sds: 3.0,
    };

    #[test]
    fn the_default_is_the_documented_rule() {
        assert_eq!(YieldRule::default(), RULE);
    }

    fn run(tau: &[f64], rule: &YieldRule) -> Result<YieldDetection, ResponseError> {
        let t = times(tau.len(), tau.len() as f64 * 1e-3);
        detect_yield("tau", &t, tau, &vec![1000.0; tau.len()], rule)
    }

    /// Window means given directly: each value repeated over its window.
    fn blocks(means: &[f64]) -> Vec<f64> {
        means.iter().flat_map(|m| std::iter::repeat_n(*m, 10)).collect()
    }

    /// Hand-worked: rise 0.2, 0.6, 0.9, 1.0 (last step up, window 4), then
    /// windows 5–9 all ≤ 1.02·1.0 → the flat count reaches 5 at window 9;
    /// the yield value is the largest mean, 1.015 in window 8.
    #[test]
    fn a_plateau_is_confirmed_after_its_flat_windows() {
        let d = run(&blocks(&[0.2, 0.6, 0.9, 1.0, 1.0, 1.01, 0.99, 1.015, 1.0, 3.0]), &RULE).unwrap();
        assert_eq!((d.kind, d.window, d.confirmed_window), (YieldKind::Plateau, 8, 9));
        assert!((d.shear_stress_pa - 1.015).abs() < 1e-12); // mean of ten equal values
        assert_eq!(d.window_means_pa.len(), 9);
        assert_eq!(d.normal_stress_pa, 1000.0);
    }

    /// Rise then a drop of more than 25 % → peak at the maximum, confirmed
    /// at the first window below 0.75·max, before any plateau.
    #[test]
    fn a_drop_confirms_a_peak() {
        let d = run(&blocks(&[0.3, 0.7, 1.0, 1.2, 1.1, 0.85, 0.5]), &RULE).unwrap();
        assert_eq!((d.kind, d.window, d.confirmed_window), (YieldKind::Peak, 4, 6));
        assert!((d.shear_stress_pa - 1.2).abs() < 1e-12);
        // A maximum inside the ramp counts; the drop is judged from the
        // first window after the ramp (window 4).
        let e = run(&blocks(&[1.0, 0.5, 0.4, 0.45, 0.46]), &RULE).unwrap();
        assert_eq!((e.kind, e.window, e.confirmed_window), (YieldKind::Peak, 1, 4));
    }

    /// A steady rise of 3 % per window never plateaus (2 % tolerance) and is
    /// refused; the peaks-only rule refuses a plateau.
    #[test]
    fn a_creeping_rise_and_a_plateau_under_peaks_only_are_refused() {
        let rising: Vec<f64> = (0..30).map(|i| 1.03f64.powi(i)).collect();
        let e = run(&blocks(&rising), &RULE).unwrap_err().to_string();
        assert!(e.contains("last rose") && e.contains("window 30"), "{e}");
        let peaks_only = YieldRule { plateau: None, ..RULE };
        let e = run(&blocks(&[0.5, 0.9, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]), &peaks_only).unwrap_err();
        assert!(e.to_string().contains("plateaus are not accepted"), "{e}");
    }

    /// The partial trailing window is dropped, and bad rules are refused.
    #[test]
    fn window_means_and_rule_checks() {
        assert_eq!(window_means(&[1.0, 3.0, 5.0, 7.0, 100.0], 2), vec![2.0, 6.0]);
        for (bad, says) in [
            (YieldRule { samples_per_window: 0, ..RULE }, "samples_per_window"),
            (YieldRule { peak_drop: 1.0, ..RULE }, "peak_drop"),
            (YieldRule { softening_sds: 0.0, ..RULE }, "softening_sds"),
            (YieldRule { plateau: Some(PlateauRule { rise: -0.1, windows: 5 }), ..RULE }, "plateau rise"),
        ] {
            let e = run(&blocks(&[1.0; 10]), &bad).unwrap_err();
            assert!(matches!(e, ResponseError::InvalidParameter { .. }) && e.to_string().contains(says), "{e}");
        }
    }

    /// Noisy plateau: τ = 1000·(1 − e^(−t/τ_r)) Pa with 5 % white noise on
    /// 10-sample windows (window-mean CV 1.6 %). Over 200 seeds the yield
    /// value lies within [0.97, 1.06]·1000: the level, biased up by the
    /// maximum of a few window means (≤ 3.5 window SDs = 5.5 %), and never
    /// low by more than the approach still missing when confirmed.
    #[test]
    fn noisy_plateaus_give_the_level_within_the_max_bias() {
        let mut noise = Noise::new(7);
        let mut noise_estimates = Vec::new();
        for _ in 0..200 {
            let clean: Vec<f64> = (0..400).map(|i| 1000.0 * (1.0 - (-(i as f64) / 25.0).exp())).collect();
            let tau = noise.add(&clean, 50.0);
            let d = run(&tau, &RULE).unwrap();
            assert!(d.shear_stress_pa > 970.0 && d.shear_stress_pa < 1060.0, "{d:?}");
            assert_eq!(d.kind, YieldKind::Plateau);
            assert!(d.warning.is_none());
            noise_estimates.push(d.window_noise_pa);
        }
        // Window-mean SD 50/√10 = 15.8 Pa. Each estimate rests on a few
        // second differences and the end of the rise inflates it.
        // Measured: 17.8 Pa (+12 %); the bounds are set around that figure.
        let avg = crate::responses::mean(&noise_estimates);
        assert!(avg > 0.9 * 15.81 && avg < 1.3 * 15.81, "{avg}");
    }

    /// Hand-worked softening: 0.3, 0.7, 1.0 (last step up, window 3), then
    /// 1.0, 0.95, 0.9, 0.9, 0.9 → plateau at window 8; the last two means
    /// are 10 % below the maximum, beyond the 2 % band (the means' second
    /// differences 0, 0.05, 0 give noise 0) → softened. A 1 % dip is not.
    #[test]
    fn a_drop_after_the_maximum_is_softening_and_a_dip_is_not() {
        let d = run(&blocks(&[0.3, 0.7, 1.0, 1.0, 0.95, 0.9, 0.9, 0.9, 0.9]), &RULE).unwrap();
        assert_eq!((d.kind, d.window, d.confirmed_window), (YieldKind::Plateau, 3, 8));
        assert!((d.post_peak_drop - 0.1).abs() < 1e-12 && d.softened, "{d:?}");
        let dip = run(&blocks(&[0.3, 0.7, 1.0, 1.0, 0.99, 1.0, 0.99, 0.99, 0.99]), &RULE).unwrap();
        assert!((dip.post_peak_drop - 0.01).abs() < 1e-12 && !dip.softened, "{dip:?}");
        // The maximum among the last two windows: no drop to speak of.
        let late = run(&blocks(&[0.3, 0.7, 1.0, 1.0, 1.0, 1.0, 1.0, 1.01, 1.0]), &RULE).unwrap();
        assert_eq!((late.post_peak_drop, late.softened), (0.0, false));
    }

    /// False alarms and power of the softening test, over 5 000 seeds: the
    /// flat plateau of `noisy_plateaus_give_the_level_within_the_max_bias`
    /// (5 % white noise per sample, window-mean CV 1.6 %), and τ =
    /// 1000·(1 − e^(−i/8)) Pa less a 60 Pa (6 %) decline between samples 60
    /// and 80 with 2 % noise (window-mean CV 0.6 %, as in LIGGGHTS yield
    /// stages at 1 200 particles). These are the module doc's figures
    /// (`cargo test --lib softening_rates -- --nocapture` prints them); the
    /// bounds are 3 binomial SDs around them.
    #[test]
    fn softening_rates_on_noisy_plateaus_and_drops() {
        let flat: Vec<f64> = (0..400).map(|i| 1000.0 * (1.0 - (-(i as f64) / 25.0).exp())).collect();
        let peaked: Vec<f64> = (0..400)
            .map(|i| {
                let i = i as f64;
                1000.0 * (1.0 - (-i / 8.0).exp()) - 60.0 * ((i - 60.0) / 20.0).clamp(0.0, 1.0)
            })
            .collect();
        const SEEDS: usize = 5000;
        for (sds, false_alarm, found) in [(3.0, 0.0172, 0.950), (4.0, 0.0056, 0.764)] {
            let rule = YieldRule { softening_sds: sds, ..RULE };
            let mut noise = Noise::new(99);
            let (mut alarms, mut hits) = (0usize, 0usize);
            for _ in 0..SEEDS {
                alarms += usize::from(run(&noise.add(&flat, 50.0), &rule).unwrap().softened);
                hits += usize::from(run(&noise.add(&peaked, 20.0), &rule).unwrap().softened);
            }
            let (fa, pw) = (alarms as f64 / SEEDS as f64, hits as f64 / SEEDS as f64);
            eprintln!("{sds} SDs: {:.2} % of flat plateaus softened, {:.1} % of 6 % drops found", 100.0 * fa, 100.0 * pw);
            let within = |rate: f64, p: f64| (rate - p).abs() <= 3.0 * (p * (1.0 - p) / SEEDS as f64).sqrt();
            assert!(within(fa, false_alarm), "{sds} SDs: false alarms {fa} against {false_alarm}");
            assert!(within(pw, found), "{sds} SDs: found {pw} against {found}");
        }
    }

    /// Window noise comparable to the drop is flagged: after the ramp the
    /// means 1.1, 0.9, 1.15, 0.95, 1.2, 0.85 have |Δ²| = 0.45, 0.45, 0.45,
    /// 0.6 → noise 1.4826·0.45/√6 = 0.272, and 4·0.272 > 0.25·1.2.
    #[test]
    fn a_drop_within_the_noise_is_flagged() {
        let d = run(&blocks(&[0.5, 0.9, 1.0, 1.1, 0.9, 1.15, 0.95, 1.2, 0.85]), &RULE).unwrap();
        assert!(d.warning.as_deref().is_some_and(|w| w.contains("within 4 noise SDs")), "{d:?}");
        assert!((d.window_noise_pa - 1.4826 * 0.45 / 6f64.sqrt()).abs() < 1e-9, "{d:?}");
    }
}
