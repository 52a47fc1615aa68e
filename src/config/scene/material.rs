//! Particle and wall materials (`[material]`, `[wall]`).
//!
//! Fixed lactose constants and gravity: `docs/units.md#fixed-material-constants`.

use serde::{Deserialize, Serialize};

/// Standard gravity [m/s²] (`docs/units.md#gravity`).
pub const GRAVITY_M_S2: f64 = 9.81;

/// Particle material and size distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Particle density [kg/m³]; lactose 1540.
    pub density_kg_m3: f64,
    /// Young's modulus [Pa].
    pub young_pa: f64,
    /// Poisson's ratio [-]; lactose 0.3.
    pub poisson: f64,
    /// Coefficient of restitution [-], in (0, 1].
    pub restitution: f64,
    /// Particle–particle sliding friction coefficient [-].
    pub friction: f64,
    /// Particle–particle rolling friction coefficient μ_r [-]; 0 (the
    /// default, the spec's contact law) turns rolling resistance off
    /// (`docs/contact-law.md#rolling-resistance`).
    pub rolling_friction: f64,
    /// The LIGGGHTS rolling model when `rolling_friction` > 0 **[decision]**.
    pub rolling_model: RollingModel,
    /// Nominal (median) particle diameter [m].
    pub diameter_m: f64,
    /// Diameters of the size classes relative to `diameter_m`
    /// (`docs/ft4-procedures.md#size-distribution`).
    pub size_ratios: Vec<f64>,
    /// Mass fraction of each size class; must sum to 1.
    pub mass_fractions: Vec<f64>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            density_kg_m3: 1540.0,
            young_pa: 25e6,
            poisson: 0.3,
            restitution: 0.6,
            friction: 0.125,
            rolling_friction: 0.0,
            rolling_model: RollingModel::Epsd2,
            diameter_m: 200e-6,
            size_ratios: vec![0.8, 0.9, 1.0, 1.1, 1.2],
            mass_fractions: vec![0.1, 0.2, 0.4, 0.2, 0.1],
        }
    }
}

impl Material {
    /// Smallest particle diameter [m] (sets the time step).
    pub fn min_diameter_m(&self) -> f64 {
        self.diameter_m * self.size_ratios.iter().cloned().fold(f64::INFINITY, f64::min)
    }

    /// Mean particle volume [m³] of the mass-based distribution:
    /// with mass fractions w_k at diameters d_k, the number fraction is
    /// n_k ∝ w_k/d_k³, so V̄ = Σ n_k (π d_k³/6) = (π/6) / Σ (w_k/d_k³).
    pub fn mean_particle_volume_m3(&self) -> f64 {
        let s: f64 = self
            .size_ratios
            .iter()
            .zip(&self.mass_fractions)
            .map(|(r, w)| w / (r * self.diameter_m).powi(3))
            .sum();
        std::f64::consts::PI / 6.0 / s
    }

    /// Mean particle mass [kg] = ρ V̄.
    pub fn mean_particle_mass_kg(&self) -> f64 {
        self.density_kg_m3 * self.mean_particle_volume_m3()
    }
}

/// Rolling-resistance models of LIGGGHTS 3.8 (`rolling_friction <name>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RollingModel {
    /// Elastic–plastic spring–dashpot without damping (Iwashita–Oda type):
    /// the torque builds up with k_r = 2.25·k_n·μ_r²·R*² and is capped at
    /// μ_r·R*·F_n; keeps a resting packing still.
    #[default]
    Epsd2,
    /// Constant directional torque μ_r·R*·F_n against the relative rolling
    /// velocity; can oscillate in a resting packing.
    Cdt,
}

impl RollingModel {
    /// The LIGGGHTS keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            RollingModel::Epsd2 => "epsd2",
            RollingModel::Cdt => "cdt",
        }
    }
}

/// Wall material (vessel, piston, wall-friction disc). Unset values take
/// the particle's (`docs/contact-law.md#walls`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Wall {
    /// Young's modulus of the wall [Pa].
    pub young_pa: Option<f64>,
    /// Poisson's ratio of the wall [-].
    pub poisson: Option<f64>,
    /// Particle–wall restitution [-].
    pub restitution: Option<f64>,
    /// Particle–wall friction coefficient [-]; governs the wall friction angle.
    pub friction: Option<f64>,
    /// Particle–wall rolling friction coefficient [-].
    pub rolling_friction: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mean volume of a mass-based distribution, by hand: two classes d=1 and
    /// d=2 with equal mass: number fractions ∝ 1 and 1/8 → V̄ = (π/6)(1·1 + 1/8·8)/(9/8) = (π/6)·16/9.
    #[test]
    fn mean_volume_of_mass_based_distribution() {
        let m = Material { diameter_m: 1.0, size_ratios: vec![1.0, 2.0], mass_fractions: vec![0.5, 0.5], ..Material::default() };
        let expected = std::f64::consts::PI / 6.0 * 16.0 / 9.0;
        assert!((m.mean_particle_volume_m3() - expected).abs() < 1e-12);
    }
}
