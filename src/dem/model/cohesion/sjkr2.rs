//! SJKR2, the LIGGGHTS built-in `cohesion sjkr2` (`cohesion_model_sjkr2.h`).

use super::{Cohesion, CohesionInput, Property};
use crate::dem::{DemError, non_negative};

/// Simplified JKR cohesion: F = cohE · A [N], attractive, with the contact
/// area A [m²] of [`CohesionInput::area`] and the cohesion energy density
/// cohE [J/m³]. No history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sjkr2 {
    /// cohE [J/m³] (LIGGGHTS `cohesionEnergyDensity`).
    pub cohesion_energy_density_j_m3: f64,
    /// LIGGGHTS `tangential_reduce`.
    pub tangential_reduce: bool,
}

impl Sjkr2 {
    pub fn new(cohesion_energy_density_j_m3: f64) -> Result<Sjkr2, DemError> {
        non_negative(
            "cohesion energy density [J/m³]",
            cohesion_energy_density_j_m3,
        )?;
        Ok(Sjkr2 {
            cohesion_energy_density_j_m3,
            tangential_reduce: false,
        })
    }
}

impl Cohesion for Sjkr2 {
    type History = ();
    const NAME: &'static str = "sjkr2";
    const LIGGGHTS_KEYWORD: Option<&'static str> = Some("sjkr2");

    fn normal_force(&self, input: &CohesionInput, _history: &mut (), _update: bool) -> f64 {
        -self.cohesion_energy_density_j_m3 * input.area()
    }

    fn tangential_reduce(&self) -> bool {
        self.tangential_reduce
    }

    fn liggghts_properties(&self) -> Vec<Property> {
        vec![Property::pair("cohesionEnergyDensity", self.cohesion_energy_density_j_m3)]
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::wall;
    use super::*;

    #[test]
    fn force_is_energy_density_times_area() {
        // 1e5 J/m³ · 2π · 1e-4 m · 1e-7 m = 6.2831853e-6 N, attractive.
        let f = Sjkr2::new(1e5)
            .unwrap()
            .normal_force(&wall(1e-7, 0.0), &mut (), true);
        assert!((f + 6.2831853e-6).abs() < 1e-13, "{f}");
    }
}
