//! Materials and the effective coefficients of a contact pair (docs/contact-law.md).

use super::{DemError, non_negative, positive};

/// sqrt(5/6), the constant of the LIGGGHTS damping law.
const SQRT_FIVE_OVER_SIX: f64 = 0.912_870_929_175_276_9;

/// The elastic constants of one material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// Young's modulus E [Pa].
    pub young_pa: f64,
    /// Poisson's ratio ν [-], in (-1, 0.5].
    pub poisson: f64,
}

impl Elastic {
    /// Validated elastic constants.
    pub fn new(young_pa: f64, poisson: f64) -> Result<Elastic, DemError> {
        positive("Young's modulus [Pa]", young_pa)?;
        if !(poisson > -1.0 && poisson <= 0.5) {
            return Err(DemError::InvalidParameter {
                what: "Poisson's ratio [-]",
                value: poisson,
                accepted: "a number in (-1, 0.5]",
            });
        }
        Ok(Elastic { young_pa, poisson })
    }
}

/// Effective coefficients of one pair of materials, as LIGGGHTS derives them
/// from `youngsModulus`, `poissonsRatio`, `coefficientRestitution` and
/// `coefficientFriction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairCoefficients {
    /// Effective Young's modulus E* [Pa]: 1/E* = (1-ν_i²)/E_i + (1-ν_j²)/E_j.
    pub young_eff_pa: f64,
    /// Effective shear modulus G* [Pa]: 1/G* = 2(2-ν_i)(1+ν_i)/E_i + 2(2-ν_j)(1+ν_j)/E_j.
    pub shear_eff_pa: f64,
    /// Damping ratio β = ln(e)/sqrt(ln²(e) + π²) [-], from the restitution e ∈ (0, 1].
    pub beta: f64,
    /// Coulomb friction coefficient μ [-].
    pub friction: f64,
    /// The damping laws' constants, c_n = −2 sqrt(5/6) β sqrt(2 E*) and
    /// c_t = −2 sqrt(5/6) β sqrt(8 G*) [Pa^½], so that
    /// γ_n = c_n sqrt(sqrt(R* δn) m*) equals −2 sqrt(5/6) β sqrt(S_n m*)
    /// with S_n = 2 E* sqrt(R* δn), and γ_t likewise with S_t = 8 G* sqrt(R* δn)
    /// ([`crate::dem::model::hertz::HertzNormal`]): one root per contact
    /// instead of two.
    pub damping_n: f64,
    pub damping_t: f64,
}

impl PairCoefficients {
    /// Coefficients of the pair (a, b) with restitution `e` ∈ (0, 1] and friction μ ≥ 0.
    pub fn new(
        a: Elastic,
        b: Elastic,
        restitution: f64,
        friction: f64,
    ) -> Result<PairCoefficients, DemError> {
        if !(restitution > 0.0 && restitution <= 1.0) {
            return Err(DemError::InvalidParameter {
                what: "coefficient of restitution [-]",
                value: restitution,
                accepted: "a number in (0, 1]",
            });
        }
        non_negative("coefficient of friction [-]", friction)?;
        let young_eff_pa =
            1.0 / ((1.0 - a.poisson.powi(2)) / a.young_pa + (1.0 - b.poisson.powi(2)) / b.young_pa);
        let shear_eff_pa = 1.0
            / (2.0 * (2.0 - a.poisson) * (1.0 + a.poisson) / a.young_pa
                + 2.0 * (2.0 - b.poisson) * (1.0 + b.poisson) / b.young_pa);
        let beta = beta_from_restitution(restitution);
        let damping = -2.0 * SQRT_FIVE_OVER_SIX * beta;
        Ok(PairCoefficients {
            young_eff_pa,
            shear_eff_pa,
            beta,
            friction,
            damping_n: damping * (2.0 * young_eff_pa).sqrt(),
            damping_t: damping * (8.0 * shear_eff_pa).sqrt(),
        })
    }
}

/// β = ln(e) / sqrt(ln²(e) + π²) [-]; β = 0 for e = 1, β → -1 for e → 0.
pub fn beta_from_restitution(e: f64) -> f64 {
    let l = e.ln();
    l / (l.powi(2) + std::f64::consts::PI.powi(2)).sqrt()
}

/// Mass of a sphere, m = 4/3 π r³ ρ [kg], in LIGGGHTS' order of operations
/// (`set … density`).
pub fn sphere_mass(radius_m: f64, density_kg_m3: f64) -> f64 {
    4.0 * std::f64::consts::PI / 3.0 * radius_m * radius_m * radius_m * density_kg_m3
}

/// Rayleigh time t_R = π r sqrt(ρ/G) / (0.1631 ν + 0.8766) [s] with the
/// shear modulus G = E / (2(1+ν)) (docs/contact-law.md).
pub fn rayleigh_time(radius_m: f64, density_kg_m3: f64, e: Elastic) -> f64 {
    let g = e.young_pa / (2.0 * (1.0 + e.poisson));
    std::f64::consts::PI * radius_m * (density_kg_m3 / g).sqrt() / (0.1631 * e.poisson + 0.8766)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effective_moduli_by_hand() {
        // E = 25 MPa, ν = 0.3 on both sides:
        // E* = E / (2 (1 - 0.09)) = 25e6 / 1.82 = 13.736264 MPa,
        // G* = E / (4 · 1.7 · 1.3) = 25e6 / 8.84 = 2.8280543 MPa.
        let m = Elastic::new(25e6, 0.3).unwrap();
        let p = PairCoefficients::new(m, m, 0.5, 0.3).unwrap();
        assert!((p.young_eff_pa - 25e6 / 1.82).abs() < 1e-6);
        assert!((p.shear_eff_pa - 25e6 / 8.84).abs() < 1e-6);
    }

    #[test]
    fn beta_limits() {
        assert_eq!(beta_from_restitution(1.0), 0.0);
        // e = exp(-π) gives ln e = -π, β = -1/√2.
        let b = beta_from_restitution((-std::f64::consts::PI).exp());
        assert!((b + 1.0 / 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn bad_restitution_is_rejected_with_the_accepted_range() {
        let m = Elastic::new(25e6, 0.3).unwrap();
        let err = PairCoefficients::new(m, m, 0.0, 0.3).unwrap_err();
        assert!(err.to_string().contains("(0, 1]"), "{err}");
        assert!(Elastic::new(-1.0, 0.3).is_err());
        assert!(Elastic::new(1e6, 0.7).is_err());
    }

    #[test]
    fn rayleigh_time_by_hand() {
        // r = 1e-4 m, ρ = 1540, E = 25 MPa, ν = 0.3: G = 9.615385 MPa,
        // π r sqrt(ρ/G) / 0.92553 = 4.295724e-6 s (python).
        let t = rayleigh_time(1e-4, 1540.0, Elastic::new(25e6, 0.3).unwrap());
        assert!((t - 4.295724e-6).abs() < 1e-12, "{t}");
    }
}
