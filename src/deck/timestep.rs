//! Time step from the Rayleigh time of the smallest particle (docs/contact-law.md).

use crate::dem::material::{Elastic, rayleigh_time};
use serde::Serialize;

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
    /// The time step of `scene`: its `dt_fraction` of the Rayleigh time of
    /// its smallest particle, refused above `max_dt_fraction`.
    pub fn of_scene(scene: &crate::config::scene::Scene) -> Result<TimeStep, super::DeckError> {
        let (m, n) = (&scene.material, &scene.numerics);
        let g = super::ScaledGeometry::new(scene);
        TimeStep::new(g.d_min_m / 2.0, m.density_kg_m3, m.young_pa, m.poisson, n.dt_fraction, n.max_dt_fraction)
    }

    /// dt = fraction · t_R(smallest particle); refused above `max_fraction`.
    pub fn new(
        min_radius_m: f64,
        density_kg_m3: f64,
        young_pa: f64,
        poisson: f64,
        fraction: f64,
        max_fraction: f64,
    ) -> Result<TimeStep, super::DeckError> {
        let rayleigh_s = rayleigh_time(min_radius_m, density_kg_m3, Elastic { young_pa, poisson });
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

    #[test]
    fn fraction_above_limit_is_refused() {
        let e = TimeStep::new(80e-6, 1540.0, 25e6, 0.3, 0.4, 0.35).unwrap_err();
        assert!(e.to_string().contains("max_dt_fraction"), "{e}");
        let ok = TimeStep::new(80e-6, 1540.0, 25e6, 0.3, 0.2, 0.35).unwrap();
        assert!((ok.dt_s / ok.rayleigh_s - 0.2).abs() < 1e-12);
    }
}
