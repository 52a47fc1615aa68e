//! Seed scatter against bed size, and the bed sizes and seed counts that
//! reach a requested precision (docs/doe.md#precision-planner).
//!
//! At each size N_i (the scene's `particles`), k_i seeds give a response's
//! mean ȳ_i and sample SD s_i on df_i = k_i − 1. Averaging over independent
//! seeds, the SD of a mean of k runs of N particles is modelled as
//!
//!   SD(N, k) = a·N^(−1/2)/√k,
//!
//! the central-limit law of a bed of N independent contacts. Its one
//! coefficient is pooled over the sizes, a² = Σ df_i s_i² N_i / Σ df_i (the
//! maximum-likelihood estimate for normal scatter). The law is checked on
//! the scaled variances v_i = s_i² N_i, which it says are equal:
//! - two sizes: F = v_1/v_2 ~ F(df_1, df_2), two-sided p;
//! - three or more: Bartlett's statistic on the v_i, χ²(m − 1).
//!
//! The free exponent β of s ∝ N^(−β) (df-weighted least squares of ln s on
//! ln N) is reported beside it. A coefficient of variation c of the mean
//! is reached with k seeds at N = a²/(k c² ȳ²), ȳ the mean at the largest
//! size.

use serde::Serialize;
use statrs::distribution::{ChiSquared, ContinuousCDF, FisherSnedecor};

/// Significance below which the N^(−1/2) law is rejected.
pub const LAW_ALPHA: f64 = 0.05;

/// One response at one bed size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SizeScatter {
    /// The scene's `particles` (before the split).
    pub particles: usize,
    /// Runs that measured the response.
    pub runs: usize,
    pub mean: f64,
    /// Sample SD (n − 1) of one run.
    pub sd: f64,
    /// sd/|mean| (`None` when the mean is 0).
    pub cv: Option<f64>,
}

impl SizeScatter {
    /// The scatter of `values` (at least two) at `particles`.
    pub fn of(particles: usize, values: &[f64]) -> Option<SizeScatter> {
        let n = values.len();
        if n < 2 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        Some(SizeScatter { particles, runs: n, mean, sd, cv: (mean != 0.0).then(|| sd / mean.abs()) })
    }

    fn df(&self) -> f64 {
        (self.runs - 1) as f64
    }

    /// s²·N: equal at every size under the law.
    fn scaled_variance(&self) -> f64 {
        self.sd * self.sd * self.particles as f64
    }
}

/// The test of the N^(−1/2) law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LawTest {
    /// Two sizes: the variance ratio.
    F,
    /// Three or more sizes: Bartlett's homogeneity test.
    Bartlett,
}

/// SD(N) = a·N^(−1/2), fitted and checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScatterLaw {
    /// a, in the response's unit × particles^(1/2).
    pub coefficient: f64,
    /// β of s ∝ N^(−β) fitted freely (`None` when a size has zero scatter).
    pub fitted_exponent: Option<f64>,
    pub test: LawTest,
    pub statistic: Option<f64>,
    /// `None` when a scatter is zero (the test is undefined).
    pub p: Option<f64>,
    /// p ≥ [`LAW_ALPHA`] (`false` when the test is undefined).
    pub holds: bool,
}

/// Fit and check the law on two or more sizes (ascending or not).
pub fn fit_law(sizes: &[SizeScatter]) -> Option<ScatterLaw> {
    if sizes.len() < 2 {
        return None;
    }
    let df_total: f64 = sizes.iter().map(SizeScatter::df).sum();
    let pooled = sizes.iter().map(|s| s.df() * s.scaled_variance()).sum::<f64>() / df_total;
    let positive = sizes.iter().all(|s| s.sd > 0.0);
    let (test, statistic, p) = if !positive {
        (if sizes.len() == 2 { LawTest::F } else { LawTest::Bartlett }, None, None)
    } else if sizes.len() == 2 {
        let f = sizes[0].scaled_variance() / sizes[1].scaled_variance();
        let p = FisherSnedecor::new(sizes[0].df(), sizes[1].df()).ok().map(|d| (2.0 * d.cdf(f).min(d.sf(f))).min(1.0));
        (LawTest::F, Some(f), p)
    } else {
        let m = sizes.len() as f64;
        let t = df_total * pooled.ln() - sizes.iter().map(|s| s.df() * s.scaled_variance().ln()).sum::<f64>();
        let c = 1.0 + (sizes.iter().map(|s| 1.0 / s.df()).sum::<f64>() - 1.0 / df_total) / (3.0 * (m - 1.0));
        let t = t / c;
        (LawTest::Bartlett, Some(t), ChiSquared::new(m - 1.0).ok().map(|d| d.sf(t)))
    };
    Some(ScatterLaw {
        coefficient: pooled.sqrt(),
        fitted_exponent: positive.then(|| free_exponent(sizes)),
        test,
        statistic,
        p,
        holds: p.is_some_and(|p| p >= LAW_ALPHA),
    })
}

/// β of s ∝ N^(−β): df-weighted least squares of ln s on ln N.
fn free_exponent(sizes: &[SizeScatter]) -> f64 {
    let w: f64 = sizes.iter().map(SizeScatter::df).sum();
    let mean = |f: &dyn Fn(&SizeScatter) -> f64| sizes.iter().map(|s| s.df() * f(s)).sum::<f64>() / w;
    let x = |s: &SizeScatter| (s.particles as f64).ln();
    let y = |s: &SizeScatter| s.sd.ln();
    let (mx, my) = (mean(&x), mean(&y));
    let sxy: f64 = sizes.iter().map(|s| s.df() * (x(s) - mx) * (y(s) - my)).sum();
    let sxx: f64 = sizes.iter().map(|s| s.df() * (x(s) - mx).powi(2)).sum();
    -sxy / sxx
}

/// Particles that bring the CV of a k-seed mean to `cv`: a²/(k c² ȳ²).
/// `None` when the mean is zero.
pub fn particles_for(law: &ScatterLaw, mean: f64, cv: f64, seeds: usize) -> Option<f64> {
    (mean != 0.0 && cv > 0.0).then(|| law.coefficient.powi(2) / (seeds as f64 * (cv * mean).powi(2)))
}

/// Seeds that bring the CV of the mean to `cv` at a measured size, whatever
/// the law: ⌈(s/(c ȳ))²⌉ (at least 1).
pub fn seeds_for(at: &SizeScatter, cv: f64) -> Option<usize> {
    (at.mean != 0.0 && cv > 0.0).then(|| (ceil_tolerant((at.sd / (cv * at.mean.abs())).powi(2)) as usize).max(1))
}

/// ⌈x⌉, forgiving the last bits of rounding (1.0000000000002 → 1).
pub fn ceil_tolerant(x: f64) -> f64 {
    (x * (1.0 - 1e-12)).ceil()
}

/// y = c·x^p through positive points (least squares in log-log).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLaw {
    pub coefficient: f64,
    pub exponent: f64,
}

impl PowerLaw {
    /// `None` with fewer than two distinct positive x.
    pub fn fit(points: &[(f64, f64)]) -> Option<PowerLaw> {
        let pts: Vec<(f64, f64)> = points.iter().filter(|(x, y)| *x > 0.0 && *y > 0.0).map(|(x, y)| (x.ln(), y.ln())).collect();
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        if pts.len() < 2 || sxx <= 0.0 {
            return None;
        }
        let exponent = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
        Some(PowerLaw { coefficient: (my - exponent * mx).exp(), exponent })
    }

    pub fn at(&self, x: f64) -> f64 {
        self.coefficient * x.powf(self.exponent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn scatter_of_a_size_is_the_sample_sd() {
        let s = SizeScatter::of(1200, &[1.0, 2.0, 3.0, 4.0]).unwrap();
        // mean 2.5; Σ(y − ȳ)² = 5; s² = 5/3.
        assert_relative_eq!(s.mean, 2.5);
        assert_relative_eq!(s.sd, (5.0f64 / 3.0).sqrt(), max_relative = 1e-15);
        assert_relative_eq!(s.cv.unwrap(), (5.0f64 / 3.0).sqrt() / 2.5, max_relative = 1e-15);
        assert!(SizeScatter::of(1200, &[1.0]).is_none());
        assert_eq!(SizeScatter::of(10, &[0.0, 0.0]).unwrap().cv, None);
    }

    /// Scatter that halves when N quadruples is the law exactly: F = 1,
    /// p = 1, β = 1/2, and a = s·√N.
    #[test]
    fn exact_law_is_accepted_with_its_coefficient() {
        let small = SizeScatter { particles: 1000, runs: 4, mean: 2.0, sd: 0.2, cv: Some(0.1) };
        let large = SizeScatter { particles: 4000, runs: 4, mean: 2.0, sd: 0.1, cv: Some(0.05) };
        let law = fit_law(&[small.clone(), large.clone()]).unwrap();
        assert_relative_eq!(law.coefficient, 0.2 * 1000f64.sqrt(), max_relative = 1e-12);
        assert_relative_eq!(law.statistic.unwrap(), 1.0, max_relative = 1e-12);
        assert_relative_eq!(law.p.unwrap(), 1.0, max_relative = 1e-9);
        assert_relative_eq!(law.fitted_exponent.unwrap(), 0.5, max_relative = 1e-12);
        assert!(law.holds);
        // CV 5 % of a 4-seed mean: a²/(4·(0.05·2)²) = 40/0.04 = 1000.
        assert_relative_eq!(particles_for(&law, 2.0, 0.05, 4).unwrap(), 1000.0, max_relative = 1e-12);
        // At the large size one run already has CV 5 %; 2.5 % needs 4 seeds.
        assert_eq!(seeds_for(&large, 0.05), Some(1));
        assert_eq!(seeds_for(&large, 0.025), Some(4));
        assert_eq!(particles_for(&law, 0.0, 0.05, 1), None);
    }

    /// Scatter that does not fall with N: v_2/v_1 = 16 (F = 1/16 on 3 and 3
    /// df). Two-sided p = 2·P(F(3,3) ≤ 1/16) = 0.04758 (scipy 1.17.1:
    /// stats.f.cdf(1/16, 3, 3) = 0.0237881): rejected at 5 %.
    #[test]
    fn scatter_that_does_not_fall_rejects_the_law() {
        let a = SizeScatter { particles: 1000, runs: 4, mean: 2.0, sd: 0.1, cv: Some(0.05) };
        let b = SizeScatter { particles: 16000, runs: 4, mean: 2.0, sd: 0.1, cv: Some(0.05) };
        let law = fit_law(&[a, b]).unwrap();
        assert_relative_eq!(law.statistic.unwrap(), 1.0 / 16.0, max_relative = 1e-12);
        assert_relative_eq!(law.p.unwrap(), 2.0 * 0.023788065799531445, max_relative = 1e-9);
        assert!(!law.holds);
        assert_relative_eq!(law.fitted_exponent.unwrap(), 0.0, epsilon = 1e-12);
    }

    /// Bartlett on three scaled variances 1, 2, 4 (s² N), 3 df each: pooled
    /// 7/3, T = (9 ln 7/3 − 3 ln 8)/(1 + (1 − 1/9)/6) = 1.208342, χ²(2) p =
    /// exp(−T/2) = 0.546527. scipy 1.17.1's stats.bartlett on four-point
    /// samples with those variances gives T = 1.2083424257427018, p =
    /// 0.5465271936936295.
    #[test]
    fn three_sizes_use_bartlett() {
        let s = |n: usize, v: f64| SizeScatter { particles: n, runs: 4, mean: 1.0, sd: (v / n as f64).sqrt(), cv: None };
        let law = fit_law(&[s(1000, 1.0), s(2000, 2.0), s(4000, 4.0)]).unwrap();
        let t = (9.0 * (7.0f64 / 3.0).ln() - 3.0 * 8f64.ln()) / (1.0 + (1.0 - 1.0 / 9.0) / 6.0);
        assert_eq!(law.test, LawTest::Bartlett);
        assert_relative_eq!(law.statistic.unwrap(), t, max_relative = 1e-12);
        assert_relative_eq!(law.statistic.unwrap(), 1.2083424257427018, max_relative = 1e-12);
        assert_relative_eq!(law.p.unwrap(), 0.5465271936936295, max_relative = 1e-9);
        assert_relative_eq!(law.coefficient, (7.0f64 / 3.0).sqrt(), max_relative = 1e-12);
    }

    #[test]
    fn zero_scatter_leaves_the_test_undefined() {
        let a = SizeScatter { particles: 1000, runs: 3, mean: 2.0, sd: 0.0, cv: Some(0.0) };
        let b = SizeScatter { particles: 2000, runs: 3, mean: 2.0, sd: 0.1, cv: Some(0.05) };
        let law = fit_law(&[a, b]).unwrap();
        assert_eq!((law.p, law.holds, law.fitted_exponent), (None, false, None));
    }

    #[test]
    fn power_law_through_two_points() {
        let p = PowerLaw::fit(&[(1000.0, 10.0), (4000.0, 80.0)]).unwrap();
        assert_relative_eq!(p.exponent, 1.5, max_relative = 1e-12);
        assert_relative_eq!(p.at(2000.0), 10.0 * 2f64.powf(1.5), max_relative = 1e-12);
        assert!(PowerLaw::fit(&[(1000.0, 10.0), (1000.0, 12.0)]).is_none());
    }
}
