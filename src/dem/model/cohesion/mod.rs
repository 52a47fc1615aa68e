//! Cohesion models (docs/contact-law.md#cohesion-models), one file per model. A model is a type
//! parameter of the contact law, so the model `none` costs nothing.
//!
//! Sign convention as LIGGGHTS: [`Cohesion::normal_force`] returns the
//! signed force along e_n (e_n points from the partner to particle i), so an
//! attractive force is negative. All models act only while δn > 0; the
//! contact code never calls them otherwise, and resets the history when the
//! contact opens.

mod hsf;
mod hvdw;
mod none;
mod sjkr2;
mod sjkr3;
mod sjkr_hys;

pub use hsf::Hsf;
pub use hvdw::Hvdw;
pub use none::NoCohesion;
pub use sjkr_hys::SjkrHys;
pub use sjkr2::Sjkr2;
pub use sjkr3::Sjkr3;

use std::fmt::Debug;

/// Default gravity of the reference weight W, g = 9.81 m/s² (docs/contact-law.md#cohesion-models, `bondGravity`).
pub const DEFAULT_BOND_GRAVITY_M_S2: f64 = 9.81;

/// What a cohesion model sees of one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesionInput {
    /// Overlap δn > 0 [m].
    pub deltan: f64,
    /// Centre distance |x_i - x_j| (wall: centre to contact point) [m].
    pub r: f64,
    /// Radius of particle i [m].
    pub radius_i: f64,
    /// Radius of particle j [m]; `None` for a wall.
    pub radius_j: Option<f64>,
    /// Densities [kg/m³]; for a wall `density_j` is ignored.
    pub density_i: f64,
    pub density_j: f64,
    /// Elastic Hertz force F_h = k_n δn of this step [N].
    pub elastic_n: f64,
}

impl CohesionInput {
    /// Contact area of LIGGGHTS `sjkr2` [m²]: A = 2π (2R*) δn for a pair
    /// (δn = r_i + r_j - r), A = 2π r_i δn for a wall (δn = r_i - r).
    pub fn area(&self) -> f64 {
        let ri = self.radius_i;
        match self.radius_j {
            Some(rj) => {
                std::f64::consts::PI * 2.0 * (2.0 * ri * rj / (ri + rj)) * (ri + rj - self.r)
            }
            None => std::f64::consts::PI * 2.0 * ri * (ri - self.r),
        }
    }

    /// Reference weight W = ρ g π d³/6 [N] with d the harmonic-mean diameter
    /// 2·(2 r_i r_j/(r_i + r_j)) of a pair (2 r_i on a wall) and ρ the mean
    /// density (a wall: the particle's), docs/contact-law.md#cohesion-models.
    pub fn reference_weight(&self, gravity_m_s2: f64) -> f64 {
        let ri = self.radius_i;
        let (d, rho) = match self.radius_j {
            Some(rj) => (
                2.0 * (2.0 * ri * rj / (ri + rj)),
                0.5 * (self.density_i + self.density_j),
            ),
            None => (2.0 * ri, self.density_i),
        };
        rho * gravity_m_s2 * std::f64::consts::PI * d * d * d / 6.0
    }
}

/// A `fix property/global` value of a LIGGGHTS deck.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PropertyKind {
    /// `peratomtypepair`: one value per pair of atom types.
    PerTypePair,
    /// `scalar`: one value for the whole simulation.
    Scalar,
}

/// One `fix property/global` a deck needs for a cohesion model (docs/contact-law.md#cohesion-models names).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Property {
    pub name: &'static str,
    pub kind: PropertyKind,
    pub value: f64,
}

impl Property {
    /// A `peratomtypepair` property (same value for every type pair).
    pub fn pair(name: &'static str, value: f64) -> Property {
        Property { name, kind: PropertyKind::PerTypePair, value }
    }

    /// A `scalar` property.
    pub fn scalar(name: &'static str, value: f64) -> Property {
        Property { name, kind: PropertyKind::Scalar, value }
    }
}

/// A cohesion model: its parameters, its per-contact history and its force.
pub trait Cohesion: Copy + Debug + Send + Sync + 'static {
    /// Per-contact history; `Default` is the state of a new contact.
    /// It is serializable: a stage hands its contacts on to the next one.
    type History: Copy + Default + Debug + PartialEq + Send + Sync + serde::Serialize + serde::de::DeserializeOwned;
    /// The model's name in ft4cal (`none`, `sjkr2`, …).
    const NAME: &'static str;
    /// The LIGGGHTS `cohesion` keyword (`None`: no cohesion keyword).
    const LIGGGHTS_KEYWORD: Option<&'static str>;

    /// Signed normal cohesion force along e_n [N] (attractive < 0). The
    /// history is updated only when `update` is true; maxima include the
    /// current step either way.
    fn normal_force(&self, input: &CohesionInput, history: &mut Self::History, update: bool)
    -> f64;

    /// LIGGGHTS `tangential_reduce`: add the cohesion force to the F_n that
    /// enters the Coulomb limit.
    fn tangential_reduce(&self) -> bool {
        false
    }

    /// The `fix property/global` values a LIGGGHTS deck needs (docs/contact-law.md#cohesion-models).
    fn liggghts_properties(&self) -> Vec<Property>;
}

/// Running maximum that includes the current value: used by the history
/// models (A_max, F_h,max). The stored value changes only when `update`.
pub(crate) fn running_max(stored: &mut f64, current: f64, update: bool) -> f64 {
    let m = stored.max(current);
    if update {
        *stored = m;
    }
    m
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::CohesionInput;

    /// A wall contact of a 100 µm particle (ρ = 1540) with overlap δ and Hertz force F_h.
    pub fn wall(deltan: f64, elastic_n: f64) -> CohesionInput {
        CohesionInput {
            deltan,
            r: 1e-4 - deltan,
            radius_i: 1e-4,
            radius_j: None,
            density_i: 1540.0,
            density_j: 1540.0,
            elastic_n,
        }
    }

    /// A pair contact of radii 100 µm and 50 µm (ρ 1540 and 2000) with overlap δ.
    pub fn pair(deltan: f64, elastic_n: f64) -> CohesionInput {
        CohesionInput {
            deltan,
            r: 1.5e-4 - deltan,
            radius_i: 1e-4,
            radius_j: Some(5e-5),
            density_i: 1540.0,
            density_j: 2000.0,
            elastic_n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::*;

    #[test]
    fn reference_weight_by_hand() {
        // Wall, d = 200 µm: W = 1540 · 9.81 · π (2e-4)³ / 6 = 6.328173e-8 N.
        let w = wall(1e-7, 0.0).reference_weight(9.81);
        assert!((w - 6.328173e-8).abs() < 1e-13, "{w}");
        // Pair 100/50 µm: R* = 33.333 µm, d = 133.333 µm, ρ = 1770:
        // W = 1770 · 9.81 · π (1.33333e-4)³ / 6 = 2.155049e-8 N.
        let w = pair(1e-7, 0.0).reference_weight(9.81);
        assert!((w - 2.155049e-8).abs() < 1e-13, "{w}");
    }

    #[test]
    fn area_by_hand() {
        // Wall: 2π · 1e-4 · 1e-7 = 6.2831853e-11 m²; pair: 2π · 6.6667e-5 · 1e-7 = 4.1887902e-11 m².
        assert!((wall(1e-7, 0.0).area() - 6.2831853e-11).abs() < 1e-17);
        assert!((pair(1e-7, 0.0).area() - 4.1887902e-11).abs() < 1e-17);
    }
}
