//! SJKR3 (ft4cal plugin `sjkr3`): SJKR2 plus a constant initial force.

use super::{Cohesion, CohesionInput, DEFAULT_BOND_GRAVITY_M_S2, Property};
use crate::dem::{DemError, non_negative};

/// F = cohE · A + F_i [N], attractive; F_i = Bo · W with the reference
/// weight W = ρ g π d³/6 [N] ([`CohesionInput::reference_weight`]), the
/// granular Bond number Bo [-] and the area A [m²] of [`CohesionInput::area`].
/// No history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sjkr3 {
    /// cohE [J/m³] (`cohesionEnergyDensity`).
    pub cohesion_energy_density_j_m3: f64,
    /// Bo [-] (`initialBondNumber`).
    pub bond_number: f64,
    /// g of W [m/s²] (`bondGravity`).
    pub bond_gravity_m_s2: f64,
    pub tangential_reduce: bool,
}

impl Sjkr3 {
    pub fn new(cohesion_energy_density_j_m3: f64, bond_number: f64) -> Result<Sjkr3, DemError> {
        non_negative(
            "cohesion energy density [J/m³]",
            cohesion_energy_density_j_m3,
        )?;
        non_negative("initial Bond number [-]", bond_number)?;
        Ok(Sjkr3 {
            cohesion_energy_density_j_m3,
            bond_number,
            bond_gravity_m_s2: DEFAULT_BOND_GRAVITY_M_S2,
            tangential_reduce: false,
        })
    }
}

impl Cohesion for Sjkr3 {
    type History = ();
    const NAME: &'static str = "sjkr3";
    const LIGGGHTS_KEYWORD: Option<&'static str> = Some("sjkr3");

    fn normal_force(&self, input: &CohesionInput, _history: &mut (), _update: bool) -> f64 {
        let initial = self.bond_number * input.reference_weight(self.bond_gravity_m_s2);
        -(self.cohesion_energy_density_j_m3 * input.area() + initial)
    }

    fn tangential_reduce(&self) -> bool {
        self.tangential_reduce
    }

    fn liggghts_properties(&self) -> Vec<Property> {
        vec![
            Property::pair("cohesionEnergyDensity", self.cohesion_energy_density_j_m3),
            Property::pair("initialBondNumber", self.bond_number),
            Property::scalar("bondGravity", self.bond_gravity_m_s2),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::wall;
    use super::*;

    #[test]
    fn force_is_sjkr2_plus_bond_weight() {
        // 1e4 · 2π·1e-4·1e-7 = 6.2831853e-7 N plus 1000 · 6.328173e-8 N = 6.328173e-5 N.
        let f = Sjkr3::new(1e4, 1000.0)
            .unwrap()
            .normal_force(&wall(1e-7, 0.0), &mut (), true);
        assert!((f + (6.2831853e-7 + 6.328173e-5)).abs() < 1e-12, "{f}");
    }
}
