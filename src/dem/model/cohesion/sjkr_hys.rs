//! SJKR-HYS (ft4cal plugin `sjkr_hys`): SJKR3 with hysteresis on the contact area.

use super::{
    Cohesion, CohesionInput, DEFAULT_BOND_GRAVITY_M_S2, Property, running_max,
};
use crate::dem::{DemError, non_negative};

/// F = cohE · (k_hys A + (1 - k_hys) A_max) + F_i [N], attractive, with
/// F_i = Bo · W, the area A [m²] of [`CohesionInput::area`] and A_max [m²]
/// the largest A since the contact began (this step included).
/// k_hys ∈ [0, 1] [-]; k_hys = 1 is SJKR3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SjkrHys {
    /// cohE [J/m³] (`cohesionEnergyDensity`).
    pub cohesion_energy_density_j_m3: f64,
    /// Bo [-] (`initialBondNumber`).
    pub bond_number: f64,
    /// k_hys [-] (`hysteresisFactor`).
    pub hysteresis_factor: f64,
    /// g of W [m/s²] (`bondGravity`).
    pub bond_gravity_m_s2: f64,
    pub tangential_reduce: bool,
}

/// Per-contact history of SJKR-HYS.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AreaHistory {
    /// A_max [m²].
    pub max_area_m2: f64,
}

impl SjkrHys {
    pub fn new(
        cohesion_energy_density_j_m3: f64,
        bond_number: f64,
        hysteresis_factor: f64,
    ) -> Result<SjkrHys, DemError> {
        non_negative(
            "cohesion energy density [J/m³]",
            cohesion_energy_density_j_m3,
        )?;
        non_negative("initial Bond number [-]", bond_number)?;
        if !(0.0..=1.0).contains(&hysteresis_factor) {
            return Err(DemError::InvalidParameter {
                what: "hysteresis factor [-]",
                value: hysteresis_factor,
                accepted: "a number in [0, 1]",
            });
        }
        Ok(SjkrHys {
            cohesion_energy_density_j_m3,
            bond_number,
            hysteresis_factor,
            bond_gravity_m_s2: DEFAULT_BOND_GRAVITY_M_S2,
            tangential_reduce: false,
        })
    }
}

impl Cohesion for SjkrHys {
    type History = AreaHistory;
    const NAME: &'static str = "sjkr_hys";
    const LIGGGHTS_KEYWORD: Option<&'static str> = Some("sjkr_hys");

    fn normal_force(&self, input: &CohesionInput, history: &mut AreaHistory, update: bool) -> f64 {
        let area = input.area();
        let max_area = running_max(&mut history.max_area_m2, area, update);
        let k = self.hysteresis_factor;
        let initial = self.bond_number * input.reference_weight(self.bond_gravity_m_s2);
        -(self.cohesion_energy_density_j_m3 * (k * area + (1.0 - k) * max_area) + initial)
    }

    fn tangential_reduce(&self) -> bool {
        self.tangential_reduce
    }

    fn liggghts_properties(&self) -> Vec<Property> {
        vec![
            Property::pair("cohesionEnergyDensity", self.cohesion_energy_density_j_m3),
            Property::pair("initialBondNumber", self.bond_number),
            Property::pair("hysteresisFactor", self.hysteresis_factor),
            Property::scalar("bondGravity", self.bond_gravity_m_s2),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::wall;
    use super::*;

    #[test]
    fn unloading_keeps_the_largest_area() {
        // Load to δ = 2e-7 (A = 1.2566371e-10 m²), unload to 1e-7 (A = 6.2831853e-11):
        // F = 1e4 · (0.6·6.2831853e-11 + 0.4·1.2566371e-10) = 8.7964594e-7 N (Bo = 0).
        let m = SjkrHys::new(1e4, 0.0, 0.6).unwrap();
        let mut h = AreaHistory::default();
        m.normal_force(&wall(2e-7, 0.0), &mut h, true);
        let f = m.normal_force(&wall(1e-7, 0.0), &mut h, true);
        assert!((f + 8.7964594e-7).abs() < 1e-14, "{f}");
        // Without history update the current step still counts in the maximum.
        let mut fresh = AreaHistory::default();
        let f0 = m.normal_force(&wall(1e-7, 0.0), &mut fresh, false);
        assert!((f0 + 1e4 * 6.2831853e-11).abs() < 1e-15);
        assert_eq!(fresh.max_area_m2, 0.0);
    }

    #[test]
    fn hysteresis_factor_outside_0_1_is_rejected() {
        assert!(SjkrHys::new(1e4, 0.0, 1.5).is_err());
    }
}
