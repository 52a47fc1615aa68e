//! Time step from the Rayleigh time of the smallest particle (spec §3).

use serde::Serialize;

/// Rayleigh time of a sphere [s]:
/// t_R = π r √(ρ/G) / (0.1631 ν + 0.8766), with G = E / (2(1+ν)).
/// r [m], ρ [kg/m³], E [Pa], ν [-].
pub fn rayleigh_time_s(radius_m: f64, density_kg_m3: f64, young_pa: f64, poisson: f64) -> f64 {
    let shear_modulus = young_pa / (2.0 * (1.0 + poisson));
    std::f64::consts::PI * radius_m * (density_kg_m3 / shear_modulus).sqrt() / (0.1631 * poisson + 0.8766)
}

/// The chosen time step and where it comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimeStep {
    /// Time step [s].
    pub dt_s: f64,
    /// Rayleigh time of the smallest particle [s].
    pub rayleigh_s: f64,
    /// dt / t_R.
    pub fraction: f64,
}

impl TimeStep {
    /// dt = fraction · t_R(smallest particle); refused above `max_fraction`.
    pub fn new(
        min_radius_m: f64,
        density_kg_m3: f64,
        young_pa: f64,
        poisson: f64,
        fraction: f64,
        max_fraction: f64,
    ) -> Result<TimeStep, super::DeckError> {
        let rayleigh_s = rayleigh_time_s(min_radius_m, density_kg_m3, young_pa, poisson);
        let dt_s = fraction * rayleigh_s;
        if fraction > max_fraction {
            return Err(super::DeckError::TimeStepTooLarge { dt_s, rayleigh_s, fraction, max_fraction });
        }
        Ok(TimeStep { dt_s, rayleigh_s, fraction })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand calculation: r = 80 µm, ρ = 1540, E = 25 MPa, ν = 0.3:
    /// G = 25e6/2.6 = 9.6154e6 Pa, √(ρ/G) = 0.0126554 s/m,
    /// t_R = π·80e-6·0.0126554/0.92553 = 3.4366e-6 s (to 1e-4 relative,
    /// the precision of the hand values).
    #[test]
    fn rayleigh_time_matches_hand_value() {
        let t = rayleigh_time_s(80e-6, 1540.0, 25e6, 0.3);
        assert!((t / 3.4366e-6 - 1.0).abs() < 1e-4, "{t}");
    }

    #[test]
    fn fraction_above_limit_is_refused() {
        let e = TimeStep::new(80e-6, 1540.0, 25e6, 0.3, 0.4, 0.35).unwrap_err();
        assert!(e.to_string().contains("max_dt_fraction"), "{e}");
        let ok = TimeStep::new(80e-6, 1540.0, 25e6, 0.3, 0.2, 0.35).unwrap();
        assert!((ok.dt_s / ok.rayleigh_s - 0.2).abs() < 1e-12);
    }
}
