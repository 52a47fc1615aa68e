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

/// The smallest solid fraction ρ_b/ρ_p a prepared bed may have
/// **\[decision\]**: loose cohesive powder beds pack at 0.3 and more; below
/// 0.2 the vessel is not full (a cohesive fill that did not settle below
/// the rim, whose split then removed most of it: an HVDW stress case left
/// one particle and reported 39.5 % compressibility from it).
pub const MIN_SOLID_FRACTION: f64 = 0.2;

/// The bed of `particles` particles of total mass `mass_kg` [kg] filling a
/// vessel of radius `radius_m` up to its rim at `height_m` [m]:
/// ρ_b = m / (π R² H); refused when ρ_b/ρ_p (`particle_density_kg_m3`)
/// is below [`MIN_SOLID_FRACTION`].
pub fn bed(stage: &str, particles: u64, mass_kg: f64, radius_m: f64, height_m: f64, particle_density_kg_m3: f64) -> Result<Bed, ResponseError> {
    if !(radius_m > 0.0 && height_m > 0.0 && mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(ResponseError::InvalidParameter {
            what: format!("bulk density of stage `{stage}`"),
            message: format!("mass {mass_kg} kg, vessel radius {radius_m} m and height {height_m} m must be positive"),
        });
    }
    let volume_m3 = std::f64::consts::PI * radius_m * radius_m * height_m;
    let solid = mass_kg / volume_m3 / particle_density_kg_m3;
    if solid < MIN_SOLID_FRACTION {
        return Err(ResponseError::InvalidParameter {
            what: format!("the bed stage `{stage}` prepared"),
            message: format!(
                "{particles} particles fill the vessel to a solid fraction of {solid:.3}, below {MIN_SOLID_FRACTION}: the vessel is not full (a cohesive fill that stood above the rim, and the split took the rest; cohesion.during_fill = false fills sjkr2 and sjkr3 beds without cohesion); no test is run on it"
            ),
        });
    }
    Ok(Bed { stage: stage.to_string(), particles, mass_kg, volume_m3, bulk_density_kg_m3: mass_kg / volume_m3 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: 1 g in a vessel of radius 5 mm, height 10 mm (V = π·25e-6·1e-2
    /// = 7.854e-7 m³) → 1e-3/7.854e-7 = 1273.24 kg/m³.
    #[test]
    fn bulk_density_by_hand() {
        let b = bed("condition", 100, 1e-3, 5e-3, 10e-3, 1540.0).unwrap();
        assert!((b.volume_m3 - 7.853_981_633_974_483e-7).abs() < 1e-20);
        assert!((b.bulk_density_kg_m3 - 1273.239544735163).abs() < 1e-9);
        assert!(bed("fill", 0, 0.0, 5e-3, 10e-3, 1540.0).is_err());
        // 1273/1540 = 0.83 passes; the same mass as a third of the density's
        // worth of a 10 000 kg/m³ material (solid fraction 0.127) does not.
        let e = bed("condition", 1, 1e-3, 5e-3, 10e-3, 10_000.0).unwrap_err().to_string();
        assert!(e.contains("solid fraction of 0.127") && e.contains("not full"), "{e}");
    }
}
