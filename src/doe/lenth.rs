//! Lenth's method for picking active effects in an unreplicated two-level
//! factorial (Lenth, Technometrics 31, 1989).
//!
//! With m effect estimates c_i: s0 = 1.5·median|c_i|; the pseudo standard
//! error PSE = 1.5·median{|c_i| : |c_i| < 2.5·s0}; the margin of error
//! ME = t(1 − α/2; d)·PSE with d = m/3 degrees of freedom. Effects with
//! |c_i| > ME are called active at level α. The simultaneous margin of
//! error SME = t(γ; d)·PSE with γ = (1 + (1 − α)^(1/m))/2 bounds all m
//! effects at once (experiment-wise level α); it is reported beside ME.

use statrs::distribution::{ContinuousCDF, StudentsT};

/// Result of Lenth's test on a set of effects.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Lenth {
    pub pse: f64,
    pub margin_of_error: f64,
    /// SME: the margin that all m inactive effects stay under together with
    /// probability 1 − α.
    pub simultaneous_margin_of_error: f64,
    pub alpha: f64,
    pub degrees_of_freedom: f64,
    /// Per effect: is |effect| > ME?
    pub active: Vec<bool>,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// Lenth's test at level `alpha` (0 < alpha < 1). `None` with fewer than
/// three effects (the t quantile needs d = m/3 ≥ 1).
pub fn lenth(effects: &[f64], alpha: f64) -> Option<Lenth> {
    let m = effects.len();
    if m < 3 || !(alpha > 0.0 && alpha < 1.0) {
        return None;
    }
    // Effects at round-off level of the largest are exactly zero in truth.
    let largest = effects.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let abs: Vec<f64> = effects.iter().map(|e| if e.abs() <= 1e-12 * largest { 0.0 } else { e.abs() }).collect();
    let s0 = 1.5 * median(&mut abs.clone());
    let mut trimmed: Vec<f64> = abs.iter().copied().filter(|&a| a < 2.5 * s0).collect();
    let pse = 1.5 * median(&mut trimmed);
    let d = m as f64 / 3.0;
    let student = StudentsT::new(0.0, 1.0, d).ok()?;
    let me = student.inverse_cdf(1.0 - alpha / 2.0) * pse;
    let gamma = (1.0 + (1.0 - alpha).powf(1.0 / m as f64)) / 2.0;
    let sme = student.inverse_cdf(gamma) * pse;
    Some(Lenth { pse, margin_of_error: me, simultaneous_margin_of_error: sme, alpha, degrees_of_freedom: d, active: abs.iter().map(|&a| a > me && a > 0.0).collect() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_worked_pse_and_margin() {
        // |c| = 1..7 and 100: median of 8 values = 4.5, s0 = 6.75, cut 16.875
        // keeps 1..7 (median 4) → PSE = 6; d = 8/3.
        let e = [1.0, -2.0, 3.0, -4.0, 5.0, 6.0, -7.0, 100.0];
        let l = lenth(&e, 0.05).unwrap();
        assert!((l.pse - 6.0).abs() < 1e-12);
        // t(0.975; 8/3) = 3.4198 (Simpson integration of the t density,
        // checked on t(0.975; 3) = 3.1824); between the tables' 3.18 at 3 df
        // and 4.30 at 2 df.
        let t = l.margin_of_error / l.pse;
        assert!((t - 3.4198).abs() < 1e-3, "t = {t}");
        assert_eq!(l.active, vec![false, false, false, false, false, false, false, true]);
        // γ = (1 + 0.95^(1/8))/2 = 0.9968044; t(γ; 8/3) = 7.89099 (scipy
        // 1.17.1, stats.t.ppf).
        let t_sim = l.simultaneous_margin_of_error / l.pse;
        assert!((t_sim - 7.89099).abs() < 1e-3, "t = {t_sim}");
        // m = 15 (a 16-run design): 5.21865 by scipy, Lenth's Table 1 5.22.
        let l = lenth(&[1.0; 15], 0.05).unwrap();
        assert!((l.simultaneous_margin_of_error / l.pse - 5.21865).abs() < 1e-3);
    }

    #[test]
    fn too_few_effects() {
        assert!(lenth(&[1.0, 2.0], 0.05).is_none());
    }
}
