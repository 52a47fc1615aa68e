//! Hertz normal force with velocity damping (LIGGGHTS `model hertz`,
//! `normal_model_hertz.h`).

use crate::dem::material::PairCoefficients;

/// Hertz normal contact with damping.
///
/// For an overlap δn > 0 [m], effective radius R* [m] and mass m* [kg]:
/// - S_n = 2 E* sqrt(R* δn), S_t = 8 G* sqrt(R* δn)                [N/m]
/// - k_n = 4/3 E* sqrt(R* δn), k_t = S_t                            [N/m]
/// - γ_n = -2 sqrt(5/6) β sqrt(S_n m*), γ_t = -2 sqrt(5/6) β sqrt(S_t m*)  [kg/s],
///   evaluated as c_n sqrt(sqrt(R* δn) m*) and c_t sqrt(sqrt(R* δn) m*) with
///   the pair's constants c_n, c_t ([`PairCoefficients::damping_n`]): equal
///   in exact arithmetic, one square root fewer
/// - F_n = k_n δn - γ_n v_n                                         [N]
///
/// v_n = (v_i - v_j)·e_n [m/s] with e_n pointing from j to i, so v_n < 0 on
/// approach and the damping force opposes it. F_n > 0 is repulsive.
/// `limit_force` clamps a negative (tensile) F_n to 0 (LIGGGHTS `limitForce`);
/// `tangential_damping = false` sets γ_t = 0 (LIGGGHTS `tangential_damping off`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzNormal {
    pub limit_force: bool,
    pub tangential_damping: bool,
}

impl Default for HertzNormal {
    /// LIGGGHTS defaults: `limitForce off`, `tangential_damping on`.
    fn default() -> Self {
        HertzNormal {
            limit_force: false,
            tangential_damping: true,
        }
    }
}

/// What the normal model hands to the later models of the same contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalForce {
    /// F_n [N] (after the optional clamp), repulsive > 0.
    pub force_n: f64,
    /// The elastic part k_n δn [N] (the Hertz force F_h of docs/contact-law.md#cohesion-models).
    pub elastic_n: f64,
    /// k_n [N/m].
    pub kn: f64,
    /// k_t [N/m].
    pub kt: f64,
    /// γ_n [kg/s] (≥ 0 for e ≤ 1, LIGGGHTS sign).
    pub gamma_n: f64,
    /// γ_t [kg/s].
    pub gamma_t: f64,
}

impl HertzNormal {
    /// The normal force of one contact.
    #[inline(always)]
    pub fn force(
        &self,
        p: &PairCoefficients,
        reff: f64,
        meff: f64,
        deltan: f64,
        vn: f64,
    ) -> NormalForce {
        let sqrtval = (reff * deltan).sqrt();
        let kn = 4.0 / 3.0 * p.young_eff_pa * sqrtval;
        let kt = 8.0 * p.shear_eff_pa * sqrtval;
        let root = (sqrtval * meff).sqrt();
        let gamma_n = p.damping_n * root;
        let gamma_t = if self.tangential_damping { p.damping_t * root } else { 0.0 };
        let damping = -gamma_n * vn;
        let elastic_n = kn * deltan;
        let mut force_n = damping + elastic_n;
        if self.limit_force && force_n < 0.0 {
            force_n = 0.0;
        }
        NormalForce {
            force_n,
            elastic_n,
            kn,
            kt,
            gamma_n,
            gamma_t,
        }
    }
}

/// Elastic energy stored in a Hertz contact, U = 8/15 E* sqrt(R*) δn^{5/2} [J];
/// its derivative dU/dδn is the elastic force k_n δn.
pub fn elastic_energy(young_eff_pa: f64, reff: f64, deltan: f64) -> f64 {
    8.0 / 15.0 * young_eff_pa * reff.sqrt() * deltan.powf(2.5)
}

/// Deepest overlap of an elastic head-on Hertz impact at the relative
/// normal speed `speed_m_s` [m]: the kinetic energy ½ m* v² all stored as
/// [`elastic_energy`], δ_max = (15 m* v² / (16 E* √R*))^{2/5}.
pub fn impact_overlap(young_eff_pa: f64, reff: f64, meff: f64, speed_m_s: f64) -> f64 {
    (15.0 * meff * speed_m_s * speed_m_s / (16.0 * young_eff_pa * reff.sqrt())).powf(0.4)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::material::{Elastic, PairCoefficients};

    fn coeffs(e: f64) -> PairCoefficients {
        let m = Elastic::new(25e6, 0.3).unwrap();
        PairCoefficients::new(m, m, e, 0.3).unwrap()
    }

    #[test]
    fn elastic_force_is_the_derivative_of_the_energy() {
        // Central difference with h = 1e-4 δ has truncation error ~h²/δ² ≈ 1e-8;
        // the tolerance 1e-7 leaves room for that and for rounding.
        let p = coeffs(1.0);
        for &d in &[1e-9, 1e-7, 3e-6] {
            let f = HertzNormal::default()
                .force(&p, 5e-5, 1e-9, d, 0.0)
                .elastic_n;
            let h = 1e-4 * d;
            let fd = (elastic_energy(p.young_eff_pa, 5e-5, d + h)
                - elastic_energy(p.young_eff_pa, 5e-5, d - h))
                / (2.0 * h);
            assert!(((f - fd) / f).abs() < 1e-7, "δ={d}: {f} vs {fd}");
        }
    }

    #[test]
    fn hand_value_of_force_and_damping() {
        // E* = 25e6/1.82, R* = 5e-5, δ = 1e-6: sqrt(R* δ) = 7.0710678e-6,
        // k_n = 4/3 · 13.736264e6 · 7.0710678e-6 = 129.506736 N/m, F = 1.29506736e-4 N.
        let p = coeffs(0.5);
        let n = HertzNormal::default().force(&p, 5e-5, 3e-9, 1e-6, -0.1);
        assert!((n.kn - 129.506736).abs() < 1e-5, "{}", n.kn);
        assert!((n.elastic_n - 1.29506736e-4).abs() < 1e-12);
        // γ_n = -2 sqrt(5/6) β sqrt(2 E* sqrt(R*δ) · m*), β(0.5) = -0.2154537:
        // S_n = 194.260105, sqrt(S_n m*) = 7.634005e-4, γ_n = 3.002935e-4 kg/s.
        assert!((n.gamma_n - 3.002935e-4).abs() < 1e-10, "{}", n.gamma_n);
        // approach (v_n < 0) adds repulsion.
        assert!((n.force_n - (n.elastic_n + n.gamma_n * 0.1)).abs() < 1e-18);
    }

    #[test]
    fn limit_force_clamps_tension_only() {
        let p = coeffs(0.1);
        let free = HertzNormal::default().force(&p, 5e-5, 3e-9, 1e-9, 5.0);
        assert!(free.force_n < 0.0);
        let clamped = HertzNormal {
            limit_force: true,
            ..Default::default()
        }
        .force(&p, 5e-5, 3e-9, 1e-9, 5.0);
        assert_eq!(clamped.force_n, 0.0);
    }
}
