//! HVDW (ft4cal plugin `hvdw`): van der Waals attraction at a separation
//! that shrinks with the largest load the contact has carried.

use super::{
    Cohesion, CohesionInput, DEFAULT_BOND_GRAVITY_M_S2, Property, running_max,
};
use crate::dem::{DemError, non_negative, positive};

/// Default D_max = 10 nm (docs/contact-law.md#cohesion-models decision).
pub const DEFAULT_MAX_DISTANCE_M: f64 = 10e-9;
/// Default D_min = 4 nm (docs/contact-law.md#cohesion-models).
pub const DEFAULT_MIN_DISTANCE_M: f64 = 4e-9;

/// F = A_H/(6 D²) · R* [N], attractive, with the separation
/// D = (D_max - D_min) exp(-k F_h,max) + D_min [m], F_h,max [N] the largest
/// elastic Hertz force k_n δn since the contact began (this step included),
/// k [1/N] the distance coefficient. The Hamaker constant A_H is chosen per
/// contact so that F(D_max) = Bo · W, hence F = Bo · W · (D_max/D)² for pairs
/// and walls alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hvdw {
    /// Bo at D = D_max [-] (`initialBondNumber`).
    pub bond_number: f64,
    /// k [1/N] (`distanceCoefficient`).
    pub distance_coefficient_per_n: f64,
    /// D_max [m] (`maximumDistance`).
    pub max_distance_m: f64,
    /// D_min [m] (`minimumDistance`).
    pub min_distance_m: f64,
    /// g of W [m/s²] (`bondGravity`).
    pub bond_gravity_m_s2: f64,
    pub tangential_reduce: bool,
}

/// Per-contact history of the load-dependent models (HVDW, HSF).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadHistory {
    /// F_h,max [N].
    pub max_elastic_force_n: f64,
}

impl Hvdw {
    /// HVDW with the default D_max = 10 nm, D_min = 4 nm.
    pub fn new(bond_number: f64, distance_coefficient_per_n: f64) -> Result<Hvdw, DemError> {
        Hvdw::with_distances(
            bond_number,
            distance_coefficient_per_n,
            DEFAULT_MAX_DISTANCE_M,
            DEFAULT_MIN_DISTANCE_M,
        )
    }

    /// HVDW with explicit D_max > D_min > 0 [m].
    pub fn with_distances(
        bond_number: f64,
        k: f64,
        max_distance_m: f64,
        min_distance_m: f64,
    ) -> Result<Hvdw, DemError> {
        non_negative("initial Bond number [-]", bond_number)?;
        non_negative("distance coefficient [1/N]", k)?;
        positive("minimum distance [m]", min_distance_m)?;
        positive("maximum distance [m]", max_distance_m)?;
        if max_distance_m <= min_distance_m {
            return Err(DemError::InvalidParameter {
                what: "maximum distance [m]",
                value: max_distance_m,
                accepted: "a distance larger than the minimum distance",
            });
        }
        Ok(Hvdw {
            bond_number,
            distance_coefficient_per_n: k,
            max_distance_m,
            min_distance_m,
            bond_gravity_m_s2: DEFAULT_BOND_GRAVITY_M_S2,
            tangential_reduce: false,
        })
    }

    /// The separation D [m] after a largest load F_h,max [N].
    pub fn separation(&self, max_elastic_force_n: f64) -> f64 {
        (self.max_distance_m - self.min_distance_m)
            * (-self.distance_coefficient_per_n * max_elastic_force_n).exp()
            + self.min_distance_m
    }
}

impl Cohesion for Hvdw {
    type History = LoadHistory;
    const NAME: &'static str = "hvdw";
    const LIGGGHTS_KEYWORD: Option<&'static str> = Some("hvdw");

    fn normal_force(&self, input: &CohesionInput, history: &mut LoadHistory, update: bool) -> f64 {
        let fmax = running_max(&mut history.max_elastic_force_n, input.elastic_n, update);
        let d = self.separation(fmax);
        let ratio = self.max_distance_m / d;
        -(self.bond_number * input.reference_weight(self.bond_gravity_m_s2) * ratio * ratio)
    }

    fn tangential_reduce(&self) -> bool {
        self.tangential_reduce
    }

    fn liggghts_properties(&self) -> Vec<Property> {
        vec![
            Property::pair("initialBondNumber", self.bond_number),
            Property::pair("distanceCoefficient", self.distance_coefficient_per_n),
            Property::scalar("maximumDistance", self.max_distance_m),
            Property::scalar("minimumDistance", self.min_distance_m),
            Property::scalar("bondGravity", self.bond_gravity_m_s2),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::wall;
    use super::*;

    #[test]
    fn unloaded_contact_has_the_bond_force_and_load_raises_it() {
        let m = Hvdw::new(1000.0, 2e4).unwrap();
        let w = 6.328172913978994e-8;
        let mut h = LoadHistory::default();
        // F_h = 0: D = D_max, F = Bo W.
        let f0 = m.normal_force(&wall(1e-9, 0.0), &mut h, true);
        assert!((f0 + 1000.0 * w).abs() < 1e-15, "{f0}");
        // F_h = 5e-5 N: k F = 1, D = 6 nm · e^-1 + 4 nm = 6.2072766 nm, (D_max/D)² = 2.5953611.
        m.normal_force(&wall(1e-7, 5e-5), &mut h, true);
        let f = m.normal_force(&wall(1e-8, 1e-6), &mut h, true);
        assert!((f + 1000.0 * w * 2.5953611).abs() < 1e-10, "{f}");
        assert_eq!(h.max_elastic_force_n, 5e-5);
    }

    #[test]
    fn distances_must_be_ordered() {
        assert!(Hvdw::with_distances(1.0, 1.0, 4e-9, 10e-9).is_err());
    }
}
