//! HSF (ft4cal plugin `hsf`): a cohesion force that saturates with the
//! largest load the contact has carried.

use super::hvdw::LoadHistory;
use super::{
    Cohesion, CohesionInput, DEFAULT_BOND_GRAVITY_M_S2, Property, running_max,
};
use crate::dem::{DemError, non_negative};

/// F = (F_max - F_i) (1 - exp(-F_h,max / F_g)) + F_i [N], attractive, with
/// F_max = Bo_max · W, F_i = Bo_i · W, F_g = W [N] (reference weight W of
/// [`CohesionInput::reference_weight`]) and F_h,max [N] the largest elastic
/// Hertz force since the contact began (this step included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hsf {
    /// Bo_i [-] (`initialBondNumber`).
    pub initial_bond_number: f64,
    /// Bo_max [-] (`maximumBondNumber`).
    pub max_bond_number: f64,
    /// g of W [m/s²] (`bondGravity`).
    pub bond_gravity_m_s2: f64,
    pub tangential_reduce: bool,
}

impl Hsf {
    pub fn new(initial_bond_number: f64, max_bond_number: f64) -> Result<Hsf, DemError> {
        non_negative("initial Bond number [-]", initial_bond_number)?;
        non_negative("maximum Bond number [-]", max_bond_number)?;
        Ok(Hsf {
            initial_bond_number,
            max_bond_number,
            bond_gravity_m_s2: DEFAULT_BOND_GRAVITY_M_S2,
            tangential_reduce: false,
        })
    }
}

impl Cohesion for Hsf {
    type History = LoadHistory;
    const NAME: &'static str = "hsf";
    const LIGGGHTS_KEYWORD: Option<&'static str> = Some("hsf");

    fn normal_force(&self, input: &CohesionInput, history: &mut LoadHistory, update: bool) -> f64 {
        let fmax_load = running_max(&mut history.max_elastic_force_n, input.elastic_n, update);
        let w = input.reference_weight(self.bond_gravity_m_s2);
        let f_i = self.initial_bond_number * w;
        let f_max = self.max_bond_number * w;
        -((f_max - f_i) * (1.0 - (-fmax_load / w).exp()) + f_i)
    }

    fn tangential_reduce(&self) -> bool {
        self.tangential_reduce
    }

    fn liggghts_properties(&self) -> Vec<Property> {
        vec![
            Property::pair("initialBondNumber", self.initial_bond_number),
            Property::pair("maximumBondNumber", self.max_bond_number),
            Property::scalar("bondGravity", self.bond_gravity_m_s2),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::wall;
    use super::*;

    #[test]
    fn force_goes_from_initial_to_maximum_with_load() {
        let w = 6.328172913978994e-8;
        let m = Hsf::new(100.0, 1000.0).unwrap();
        let mut h = LoadHistory::default();
        let f0 = m.normal_force(&wall(1e-9, 0.0), &mut h, true);
        assert!((f0 + 100.0 * w).abs() < 1e-16);
        // F_h,max = W ln 2: F = 900 W · 1/2 + 100 W = 550 W, kept on unloading.
        m.normal_force(&wall(1e-7, w * 2f64.ln()), &mut h, true);
        let f = m.normal_force(&wall(1e-9, 0.0), &mut h, true);
        assert!((f + 550.0 * w).abs() < 1e-14, "{f}");
        // A huge load saturates at Bo_max W.
        let f_sat = m.normal_force(&wall(1e-7, 1e3 * w), &mut h, true);
        assert!((f_sat + 1000.0 * w).abs() < 1e-14);
    }
}
