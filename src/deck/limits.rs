//! Time-step limits measured by `ft4cal stability`
//! (`docs/numerics.md#time-step-limits`), and how they carry over to other
//! stiffnesses and stresses.
//!
//! A stage blows up when its stiffest contacts oscillate faster than
//! velocity Verlet can follow, ω·dt ≳ 2, with ω = √(k_n/m*). A Hertz contact
//! carrying the force F ∝ σ d² of a bed under the normal stress σ has
//! k_n = 2E*√(R*δ) with δ = (3F/(4E*√R*))^{2/3}, so ω ∝ E^{1/3} σ^{1/6} / d,
//! while the Rayleigh time is t_R ∝ d √ρ / √E. The stable fraction
//! dt/t_R ∝ 1/(ω t_R) therefore scales as (E/σ)^{1/6} (size and density
//! drop out), and a limit measured at (E_m, σ_m) becomes
//! f(E, σ) = f_m · ((E/σ)/(E_m/σ_m))^{1/6}.

use super::StageKind;
use crate::config::scene::{GRAVITY_M_S2, Scene};
use serde::Serialize;

/// A stage kind's limits as measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeasuredLimit {
    /// `numerics.stage_dt_fraction` key.
    pub kind: &'static str,
    /// Largest dt/t_R that ran; the next fraction of the sweep blew up [-].
    pub stable_fraction: f64,
    /// The fraction that blew up (`None`: nothing did up to the largest tried).
    pub blew_up_at: Option<f64>,
    /// Largest dt/t_R up to which every response stayed in the seed band [-].
    pub accurate_fraction: Option<f64>,
    /// Young's modulus of the measurement [Pa].
    pub young_pa: f64,
    /// The stage's largest normal stress in the measurement [Pa].
    pub stress_pa: f64,
}

/// Where [`MEASURED`] comes from.
pub const SOURCE: &str = "validation/stability/smoke (ft4cal stability on examples/scenes/smoke.toml)";

/// E of the smoke scene the limits were measured on [Pa].
const SMOKE_YOUNG_PA: f64 = 25e6;

/// The measured limits, per stage kind (a kind not listed has none):
/// `ft4cal stability` on the smoke scene (1 234 particles, SJKR2 60 kJ/m³),
/// 3 reference seeds at 0.2 t_R, fractions 0.3, 0.5, 0.8, 1.2
/// (`validation/stability/smoke/`; the fill also 1.8, 2.6 on one seed,
/// `validation/stability/smoke-fill/`). The stress of the fill is its bed's weight
/// over the bottom (smoke vessel H = 1.99 mm: 15.0 Pa).
pub const MEASURED: &[MeasuredLimit] = &[
    // Bulk density and compressibility within the seed band up to 1.2;
    // 2.6 flung the bed out of the vessel.
    MeasuredLimit { kind: "fill", stable_fraction: 1.8, blew_up_at: Some(2.6), accurate_fraction: Some(1.2), young_pa: SMOKE_YOUNG_PA, stress_pa: 15.05 },
    // τ_pre 1.38, 1.49 kPa at 0.3, 0.5 (reference 1.51 ± 0.18); 0.58 kPa at 0.8; particles lost at 1.2.
    MeasuredLimit { kind: "shear_pre", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.5), young_pa: SMOKE_YOUNG_PA, stress_pa: 3000.0 },
    MeasuredLimit { kind: "shear_yield", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.5), young_pa: SMOKE_YOUNG_PA, stress_pa: 3000.0 },
    // Compressibility 9.79 % at 0.3 (reference 9.76 ± 0.51), 15.2 % at 0.5, 16.1 % at 0.8; particles lost at 1.2.
    MeasuredLimit { kind: "compress", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.3), young_pa: SMOKE_YOUNG_PA, stress_pa: 15000.0 },
    // φw 10.51° at 0.3 (reference 10.66 ± 0.62°), 6.99° at 0.5; particles lost at 1.2.
    MeasuredLimit { kind: "wallfric", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.3), young_pa: SMOKE_YOUNG_PA, stress_pa: 9000.0 },
];

/// The default `numerics.max_dt_fraction`: the smallest accurate limit
/// measured (compress, 0.3): above it some stage's responses leave the
/// seed band on the smoke scene.
pub fn default_max_fraction() -> f64 {
    MEASURED.iter().filter_map(|m| m.accurate_fraction).fold(f64::INFINITY, f64::min)
}

/// The largest normal stress a stage of `kind` puts on the bed [Pa]: its
/// set points, or for the preparation the weight of the bed over the
/// bottom (ρ_p·φ·g·H at the packing fraction φ).
pub fn stage_stress_pa(kind: &StageKind, scene: &Scene, vessel_height_m: f64) -> f64 {
    let hydrostatic = scene.material.density_kg_m3 * scene.numerics.packing_fraction * GRAVITY_M_S2 * vessel_height_m;
    match kind {
        StageKind::Fill | StageKind::Condition { .. } => hydrostatic,
        StageKind::ShearPre { sigma_pa } | StageKind::ShearYield { sigma_pa } => *sigma_pa,
        StageKind::Compress { steps_pa } => steps_pa.iter().copied().fold(hydrostatic, f64::max),
        StageKind::Wallfric { consolidation_pa, steps_pa } => steps_pa.iter().copied().fold(*consolidation_pa, f64::max),
    }
}

/// The overlap of a mean contact in a bed at rest under normal stress
/// `stress_pa` [m], by Hertz, for a hand comparison with the measured ones.
///
/// A bed of spheres of diameter d at solid fraction φ with Z contacts each
/// carries σ = φ Z F / (π d²) (the mean-field stress of a contact network),
/// so a contact carries F = π σ d² / (φ Z); Hertz between two equal spheres,
/// F = (4/3) E* √R* δ^{3/2} with E* = E / (2 (1 − ν²)) and R* = d/4, gives
/// δ = (3 F / (4 E* √R*))^{2/3}. Taken at φ Z = 0.6 · 6 (a random packing):
/// force chains and tools carry several times the mean, so the deepest
/// overlaps are a few times δ.
pub fn static_hertz_overlap_m(stress_pa: f64, young_pa: f64, poisson: f64, diameter_m: f64) -> f64 {
    const PHI_Z: f64 = 0.6 * 6.0;
    let force = std::f64::consts::PI * stress_pa * diameter_m * diameter_m / PHI_Z;
    let e_star = young_pa / (2.0 * (1.0 - poisson * poisson));
    let r_star = diameter_m / 4.0;
    (3.0 * force / (4.0 * e_star * r_star.sqrt())).powf(2.0 / 3.0)
}

/// Scale a measured fraction to Young's modulus `young_pa` and stress
/// `stress_pa`: f · ((E/σ)/(E_m/σ_m))^{1/6}.
pub fn scaled(fraction: f64, m: &MeasuredLimit, young_pa: f64, stress_pa: f64) -> f64 {
    fraction * ((young_pa / stress_pa) / (m.young_pa / m.stress_pa)).powf(1.0 / 6.0)
}

/// The limits that apply to a stage, scaled to its scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageLimit {
    pub measured: MeasuredLimit,
    /// The stable limit at this stage's E and σ [-].
    pub stable_fraction: f64,
    /// The accurate limit at this stage's E and σ [-].
    pub accurate_fraction: Option<f64>,
    pub stress_pa: f64,
}

/// The measured limits of stage `kind`, scaled to `scene` (`None`: no measurement).
pub fn for_stage(kind: &StageKind, scene: &Scene, vessel_height_m: f64, table: &[MeasuredLimit]) -> Option<StageLimit> {
    let m = *table.iter().find(|m| m.kind == kind.as_str())?;
    let stress = stage_stress_pa(kind, scene, vessel_height_m);
    let e = scene.material.young_pa;
    Some(StageLimit { measured: m, stable_fraction: scaled(m.stable_fraction, &m, e, stress), accurate_fraction: m.accurate_fraction.map(|a| scaled(a, &m, e, stress)), stress_pa: stress })
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: MeasuredLimit = MeasuredLimit { kind: "compress", stable_fraction: 0.6, blew_up_at: Some(0.8), accurate_fraction: Some(0.4), young_pa: 25e6, stress_pa: 15e3 };

    /// Hand values: 64× the stiffness at the same stress allows 64^{1/6} = 2×
    /// the fraction; 64× the stress at the same stiffness half of it.
    #[test]
    fn limits_scale_as_the_sixth_root_of_stiffness_over_stress() {
        approx::assert_relative_eq!(scaled(0.6, &M, 64.0 * 25e6, 15e3), 1.2, max_relative = 1e-12);
        approx::assert_relative_eq!(scaled(0.6, &M, 25e6, 64.0 * 15e3), 0.3, max_relative = 1e-12);
        approx::assert_relative_eq!(scaled(0.6, &M, 25e6, 15e3), 0.6, max_relative = 1e-12);
    }

    #[test]
    fn a_stage_takes_the_limit_of_its_kind_at_its_largest_stress() {
        let scene = Scene::parse(std::path::Path::new("s.toml"), "[material]\nyoung_pa = 25e6\n").unwrap();
        let kind = StageKind::Compress { steps_pa: vec![1e3, 15e3] };
        let l = for_stage(&kind, &scene, 0.01, &[M]).unwrap();
        assert_eq!((l.stress_pa, l.stable_fraction, l.accurate_fraction), (15e3, 0.6, Some(0.4)));
        assert_eq!(for_stage(&StageKind::Fill, &scene, 0.01, &[M]), None);
        // The fill's stress is the bed's weight: 1540·0.5·9.81·0.01 = 75.5 Pa.
        approx::assert_relative_eq!(stage_stress_pa(&StageKind::Fill, &scene, 0.01), 75.537, max_relative = 1e-12);
    }

    #[test]
    fn static_hertz_overlap_by_hand() {
        // σ = 15 kPa, E = 25 MPa, ν = 0.3, d = 200 µm, by hand:
        // F = π·15e3·(2e-4)²/3.6 = 5.23599e-4 N; E* = 25e6/1.82 = 1.373626e7 Pa;
        // √R* = √5e-5 = 7.071068e-3; δ^{3/2} = 3F/(4E*√R*) = 4.0430e-9;
        // δ = 2.5379e-6 m (1.27 % of d).
        let d = static_hertz_overlap_m(15e3, 25e6, 0.3, 200e-6);
        approx::assert_relative_eq!(d, 2.5379e-6, max_relative = 1e-4);
        // δ ∝ σ^{2/3} E^{-2/3}: 8× the stress gives 4× the overlap, 8× the modulus a quarter.
        approx::assert_relative_eq!(static_hertz_overlap_m(8.0 * 15e3, 25e6, 0.3, 200e-6) / d, 4.0, max_relative = 1e-12);
        approx::assert_relative_eq!(static_hertz_overlap_m(15e3, 8.0 * 25e6, 0.3, 200e-6) / d, 0.25, max_relative = 1e-12);
    }
}
