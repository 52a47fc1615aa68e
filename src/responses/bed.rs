//! The prepared bed: particles and mass in the vessel after the split, and
//! the conditioned bulk density, the FT4's CBD (`bulk_density` response,
//! `docs/ft4-procedures.md#conditioning-and-split`).

use super::ResponseError;
use serde::Serialize;

/// The bed the tests start from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bed {
    /// The stage that prepared it (`condition`, or `fill` without conditioning).
    pub stage: String,
    pub particles: u64,
    /// Mass of the particles in the vessel [kg].
    pub mass_kg: f64,
    /// Vessel volume below the rim, π R² H [m³].
    pub volume_m3: f64,
    /// ρ_b = mass / volume [kg/m³].
    pub bulk_density_kg_m3: f64,
}

/// The bed of `particles` particles of total mass `mass_kg` [kg] filling a
/// vessel of radius `radius_m` up to its rim at `height_m` [m]:
/// ρ_b = m / (π R² H).
pub fn bed(stage: &str, particles: u64, mass_kg: f64, radius_m: f64, height_m: f64) -> Result<Bed, ResponseError> {
    if !(radius_m > 0.0 && height_m > 0.0 && mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(ResponseError::InvalidParameter {
            what: format!("bulk density of stage `{stage}`"),
            message: format!("mass {mass_kg} kg, vessel radius {radius_m} m and height {height_m} m must be positive"),
        });
    }
    let volume_m3 = std::f64::consts::PI * radius_m * radius_m * height_m;
    Ok(Bed { stage: stage.to_string(), particles, mass_kg, volume_m3, bulk_density_kg_m3: mass_kg / volume_m3 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: 1 g in a vessel of radius 5 mm, height 10 mm (V = π·25e-6·1e-2
    /// = 7.854e-7 m³) → 1e-3/7.854e-7 = 1273.24 kg/m³.
    #[test]
    fn bulk_density_by_hand() {
        let b = bed("condition", 100, 1e-3, 5e-3, 10e-3).unwrap();
        assert!((b.volume_m3 - 7.853_981_633_974_483e-7).abs() < 1e-20);
        assert!((b.bulk_density_kg_m3 - 1273.239544735163).abs() < 1e-9);
        assert!(bed("fill", 0, 0.0, 5e-3, 10e-3).is_err());
    }
}
