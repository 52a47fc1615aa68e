//! Time-step limits measured by `ft4cal stability`
//! (`docs/numerics.md#time-step-limits`), and how they carry over to other
//! stiffnesses, stresses and speeds.
//!
//! A stage blows up when its stiffest contacts oscillate faster than
//! velocity Verlet can follow, ω·dt ≳ 2, with ω = √(k_n/m*) and the Hertz
//! tangent stiffness k_n = 2E*√(R*δ) at the contact's overlap δ. Two kinds
//! of contact set the deepest overlap, and so the largest ω:
//! - **static**: a contact of a bed carrying the normal stress σ, with the
//!   mean-field force F = πσd²/(φZ) ([`static_hertz_overlap_m`]), so
//!   ω_s ∝ E^{1/3} σ^{1/6} ρ^{-1/2} / d;
//! - **impact**: a particle striking another at the speed v, whose kinetic
//!   energy ½m*v² = (8/15)E*√R* δ^{5/2} sets δ ([`impact_hertz_overlap_m`]),
//!   so ω_i ∝ E^{2/5} ρ^{-2/5} v^{1/5} / d.
//!
//! The Rayleigh time is t_R ∝ d √(ρ/E), so ω·t_R is free of the size: the
//! static term scales as (σ/E)^{1/6}, the impact term as (v/√(E/ρ))^{1/5}.
//! [`stiffest_rate`] is the larger of the two, ω·t_R. A limit f_m measured
//! where the stiffest rate was r_m becomes f = f_m · r_m / r at a stage
//! whose stiffest rate is r: where static contacts govern both, this is
//! f_m · ((E/σ)/(E_m/σ_m))^{1/6}.
//!
//! The impact speed of a stage is not known before it runs. It is the
//! larger of two measured speeds ([`MeasuredLimit::impact_speed_m_s`]):
//! - the fastest particle the measurement's reference runs showed, a floor
//!   that slow tools do not lower (0.28 m/s in the smoke pre-shear, whose
//!   head approaches at 0.014 m/s and whose blade tip turns at 0.01 m/s:
//!   particles snapping out of loaded force chains, ωδ of a static
//!   contact at 3 kPa being about 0.5 m/s by hand);
//! - the stage's imposed speed (tool tip or approach speed, the fill's
//!   terminal velocity) times the ratio of the fastest particle to it where
//!   the tool sets it (3.7 under a pre-shear blade at 0.2 m/s, 3.1 under
//!   the conditioning blade at 0.06 m/s, 1.0 in the fill).
//!
//! Measured against this (`validation/stability/README.md`): 20× the shear
//! tip speed ran at 0.75 t_R and lost atoms at 0.9, inside the carried range
//! (stable 0.66, blow-up 0.99); 4× E ran the pre-shear at 1.25 and lost
//! atoms at 1.5 (carried 0.92, 1.38), the compression at 1.0 and 1.25
//! (carried 1.01, 1.51).

use super::StageKind;
use crate::config::scene::{GRAVITY_M_S2, Scene};
use crate::dem::material::{Elastic, rayleigh_time, sphere_mass};
use serde::Serialize;

/// What the stiffest contact of a stage sees: the material, the stage's
/// largest normal stress and its impact speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactLoad {
    /// Young's modulus [Pa].
    pub young_pa: f64,
    /// Poisson's ratio [-].
    pub poisson: f64,
    /// Particle density [kg/m³].
    pub density_kg_m3: f64,
    /// The stage's largest normal stress on the bed [Pa] ([`stage_stress_pa`]).
    pub stress_pa: f64,
    /// The speed at which particles strike each other [m/s].
    pub impact_speed_m_s: f64,
}

/// Which contact sets a stage's stiffest rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Governing {
    Static,
    Impact,
}

impl Governing {
    pub fn as_str(self) -> &'static str {
        match self {
            Governing::Static => "static contacts under the stress",
            Governing::Impact => "impacts at the speed",
        }
    }
}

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
    /// The material, stress and impact speed of the measurement.
    pub load: ContactLoad,
    /// The stage's imposed speed in the measurement [m/s] (tip or approach
    /// speed, terminal velocity). `load.impact_speed_m_s` is the fastest
    /// particle the reference runs showed.
    pub imposed_speed_m_s: f64,
    /// Fastest particle over imposed speed where the tool sets the fastest
    /// particle [-].
    pub tool_ratio: f64,
}

impl MeasuredLimit {
    /// The impact speed of a stage of this kind whose imposed speed is
    /// `imposed_m_s` [m/s]: the measured fastest particle, or the tool
    /// ratio times the imposed speed, whichever is larger.
    pub fn impact_speed_m_s(&self, imposed_m_s: f64) -> f64 {
        self.load.impact_speed_m_s.max(self.tool_ratio * imposed_m_s)
    }

    /// The measurement's own load, its impact speed by the same rule.
    pub fn own_load(&self) -> ContactLoad {
        ContactLoad { impact_speed_m_s: self.impact_speed_m_s(self.imposed_speed_m_s), ..self.load }
    }
}

/// Where [`MEASURED`] comes from.
pub const SOURCE: &str = "validation/stability/smoke and condition (ft4cal stability on examples/scenes/smoke.toml)";

/// The smoke scene's material at `stress_pa` with its reference runs'
/// fastest particle `fastest_m_s`.
const fn smoke(stress_pa: f64, fastest_m_s: f64) -> ContactLoad {
    ContactLoad { young_pa: 25e6, poisson: 0.3, density_kg_m3: 1540.0, stress_pa, impact_speed_m_s: fastest_m_s }
}

/// The pre-shear blade's tool ratio, taken for the piston and the
/// wall-friction disc, whose ratio was not measured at a fast approach.
const BLADE_RATIO: f64 = 3.68;

/// The measured limits, per stage kind (a kind not listed has none):
/// `ft4cal stability` on the smoke scene (1 234 particles, SJKR2 60 kJ/m³),
/// 3 reference seeds at 0.2 t_R, fractions 0.3, 0.5, 0.8, 1.2
/// (`validation/stability/smoke/`; the fill also 1.8, 2.6 on one seed,
/// `validation/stability/smoke-fill/`; the conditioning 0.3–1.8,
/// `validation/stability/condition/`). The stress of the fill and the
/// conditioning is their bed's weight over the bottom (smoke vessel
/// H = 1.99 mm: 15.0 Pa).
///
/// The fastest particles, against the stage's imposed speed, are the means
/// of LIGGGHTS smoke runs at E = 25 MPa (`validation/stability/README.md`,
/// "fastest particles", `fastest-particles.tsv`): the fill, conditioning and compression of the
/// three reference seeds of `condition/`; the pre-shear and yields of seed
/// 4242 at 1 and 2 ranks; the wall friction of seed 4242. The tool ratios of
/// the shear are those of the smoke scene with a 0.2 m/s blade, three seeds
/// (`fastest-particles-fast-shear.tsv`); the fill's and the conditioning's
/// their own. With them impacts set the stiffest contact of the fill, the
/// conditioning and the shear, static contacts that of the compression and
/// the wall friction.
pub const MEASURED: &[MeasuredLimit] = &[
    // Bulk density and compressibility within the seed band up to 1.2;
    // 2.6 flung the bed out of the vessel. Fastest 0.1006, 0.1017, 0.1031 m/s
    // at the 0.1 m/s terminal velocity.
    MeasuredLimit { kind: "fill", stable_fraction: 1.8, blew_up_at: Some(2.6), accurate_fraction: Some(1.2), load: smoke(15.05, 0.1018), imposed_speed_m_s: 0.1, tool_ratio: 1.02 },
    // Compressibility 9.99 %, 8.67 %, 9.35 %, 9.11 % at 0.3, 0.5, 0.8, 1.2
    // (reference 9.76 ± 0.51 %, band ± 10.6 %): only 0.5 left the band, by
    // 2.1 SD, so the accurate limit is the rule's 0.3 but not resolved by
    // 3 seeds; bulk density within 0.84 % throughout. Lost atoms at 1.8.
    // Fastest 0.171, 0.231, 0.158 m/s at the 0.06 m/s blade tip.
    MeasuredLimit { kind: "condition", stable_fraction: 1.2, blew_up_at: Some(1.8), accurate_fraction: Some(0.3), load: smoke(15.05, 0.1867), imposed_speed_m_s: 0.06, tool_ratio: 3.11 },
    // τ_pre 1.38, 1.49 kPa at 0.3, 0.5 (reference 1.51 ± 0.18); 0.58 kPa at 0.8; particles lost at 1.2.
    // Fastest 0.263, 0.295 m/s at 0.0139 m/s (the consolidation's approach).
    MeasuredLimit { kind: "shear_pre", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.5), load: smoke(3000.0, 0.2788), imposed_speed_m_s: 0.0139, tool_ratio: 3.68 },
    // Swept with the pre-shear. The largest yield set point is 2 kPa; the fastest
    // of the three yields 0.104, 0.250 m/s, against the first's 0.0114 m/s.
    MeasuredLimit { kind: "shear_yield", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.5), load: smoke(2000.0, 0.1770), imposed_speed_m_s: 0.0114, tool_ratio: 2.38 },
    // Compressibility 9.79 % at 0.3 (reference 9.76 ± 0.51), 15.2 % at 0.5, 16.1 % at 0.8; particles lost at 1.2.
    // Fastest 0.312, 0.320, 0.214 m/s at the 0.0311 m/s approach.
    MeasuredLimit { kind: "compress", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.3), load: smoke(15000.0, 0.2817), imposed_speed_m_s: 0.0311, tool_ratio: BLADE_RATIO },
    // φw 10.51° at 0.3 (reference 10.66 ± 0.62°), 6.99° at 0.5; particles lost at 1.2.
    // Fastest 0.186 m/s at 0.0241 m/s.
    MeasuredLimit { kind: "wallfric", stable_fraction: 0.8, blew_up_at: Some(1.2), accurate_fraction: Some(0.3), load: smoke(9000.0, 0.186), imposed_speed_m_s: 0.0241, tool_ratio: BLADE_RATIO },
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
    let (e_star, r_star) = (equal_young_eff(young_pa, poisson), diameter_m / 4.0);
    (3.0 * force / (4.0 * e_star * r_star.sqrt())).powf(2.0 / 3.0)
}

/// E* = E / (2 (1 − ν²)) of two spheres of one material [Pa]
/// ([`crate::dem::material::PairCoefficients`]'s E* for a = b).
fn equal_young_eff(young_pa: f64, poisson: f64) -> f64 {
    young_pa / (2.0 * (1.0 - poisson * poisson))
}

/// m* = m/2 of two equal spheres of diameter d [kg].
fn equal_mass_eff(density_kg_m3: f64, diameter_m: f64) -> f64 {
    0.5 * sphere_mass(diameter_m / 2.0, density_kg_m3)
}

/// The deepest overlap of a head-on Hertz impact of two equal spheres of
/// diameter `diameter_m` at the relative speed `speed_m_s` [m]
/// ([`crate::dem::model::hertz::impact_overlap`] with m* = m/2, R* = d/4
/// and E* = E / (2 (1 − ν²))).
pub fn impact_hertz_overlap_m(speed_m_s: f64, young_pa: f64, poisson: f64, density_kg_m3: f64, diameter_m: f64) -> f64 {
    crate::dem::model::hertz::impact_overlap(equal_young_eff(young_pa, poisson), diameter_m / 4.0, equal_mass_eff(density_kg_m3, diameter_m), speed_m_s)
}

/// ω·t_R of a Hertz contact between two equal spheres of diameter d at the
/// overlap `overlap_m` [-]: ω = √(k_n/m*) with k_n = 2E*√(R*δ), t_R the
/// Rayleigh time of the sphere.
fn rate_at_overlap(overlap_m: f64, load: &ContactLoad, diameter_m: f64) -> f64 {
    let k = 2.0 * equal_young_eff(load.young_pa, load.poisson) * (diameter_m / 4.0 * overlap_m).sqrt();
    let t_r = rayleigh_time(diameter_m / 2.0, load.density_kg_m3, Elastic { young_pa: load.young_pa, poisson: load.poisson });
    (k / equal_mass_eff(load.density_kg_m3, diameter_m)).sqrt() * t_r
}

/// The stiffest contact of a stage, ω·t_R [-] (size-free; evaluated at a
/// diameter of 100 µm), and which kind of contact sets it: the larger of the
/// static contact under `load.stress_pa` and the impact at
/// `load.impact_speed_m_s`.
pub fn stiffest_rate(load: &ContactLoad) -> (f64, Governing) {
    const D: f64 = 100e-6;
    let s = rate_at_overlap(static_hertz_overlap_m(load.stress_pa, load.young_pa, load.poisson, D), load, D);
    let i = rate_at_overlap(impact_hertz_overlap_m(load.impact_speed_m_s, load.young_pa, load.poisson, load.density_kg_m3, D), load, D);
    if i > s { (i, Governing::Impact) } else { (s, Governing::Static) }
}

/// Carry measured limit `m` to a stage of load `load`: every fraction times
/// r_m / r, with r the stiffest rate ([`stiffest_rate`]) of the stage and
/// r_m that of the measurement's own load ([`MeasuredLimit::own_load`]).
pub fn carried(m: &MeasuredLimit, load: ContactLoad) -> StageLimit {
    let ((r_m, g_m), (r, g)) = (stiffest_rate(&m.own_load()), stiffest_rate(&load));
    let factor = r_m / r;
    StageLimit { measured: *m, stable_fraction: m.stable_fraction * factor, accurate_fraction: m.accurate_fraction.map(|a| a * factor), load, governing: (g_m, g) }
}

/// The limits that apply to a stage, scaled to its scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageLimit {
    pub measured: MeasuredLimit,
    /// The stable limit at this stage's load [-].
    pub stable_fraction: f64,
    /// The accurate limit at this stage's load [-].
    pub accurate_fraction: Option<f64>,
    /// The stage's load: its stress and its impact speed
    /// ([`MeasuredLimit::impact_speed_m_s`]).
    pub load: ContactLoad,
    /// Which contact governs the measurement and the stage.
    pub governing: (Governing, Governing),
}

/// The measured limits of stage `kind`, scaled to `scene` (`None`: no
/// measurement); `imposed_speed_m_s` is the stage's imposed speed
/// ([`super::StageSpec::reference_speed_m_s`]).
pub fn for_stage(kind: &StageKind, imposed_speed_m_s: f64, scene: &Scene, vessel_height_m: f64, table: &[MeasuredLimit]) -> Option<StageLimit> {
    let m = *table.iter().find(|m| m.kind == kind.as_str())?;
    let mat = &scene.material;
    let load = ContactLoad {
        young_pa: mat.young_pa,
        poisson: mat.poisson,
        density_kg_m3: mat.density_kg_m3,
        stress_pa: stage_stress_pa(kind, scene, vessel_height_m),
        impact_speed_m_s: m.impact_speed_m_s(imposed_speed_m_s),
    };
    Some(carried(&m, load))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMOKE_COMPRESS: ContactLoad = smoke(15e3, 0.14);
    const M: MeasuredLimit = MeasuredLimit { kind: "compress", stable_fraction: 0.6, blew_up_at: Some(0.8), accurate_fraction: Some(0.4), load: smoke(15e3, 0.0), imposed_speed_m_s: 0.01, tool_ratio: 0.0 };

    fn with(load: ContactLoad, young_pa: f64, stress_pa: f64, speed: f64) -> ContactLoad {
        ContactLoad { young_pa, stress_pa, impact_speed_m_s: speed, ..load }
    }

    /// Hand values (an independent script of the same formulas, d = 100 µm
    /// and 300 µm alike): the smoke material at 15 kPa has a static
    /// ω·t_R of 1.33063, and an impact at 0.14 m/s one of 1.00342, so static
    /// contacts govern; at 3 kPa and 0.31 m/s (the pre-shear) the impact
    /// (1.17633) governs the static 1.01756.
    #[test]
    fn the_stiffest_rate_by_hand() {
        let (r, g) = stiffest_rate(&SMOKE_COMPRESS);
        approx::assert_relative_eq!(r, 1.330_626_76, max_relative = 1e-8);
        assert_eq!(g, Governing::Static);
        approx::assert_relative_eq!(stiffest_rate(&with(SMOKE_COMPRESS, 25e6, 0.0, 0.14)).0, 1.003_422_53, max_relative = 1e-8);
        let (r, g) = stiffest_rate(&with(SMOKE_COMPRESS, 25e6, 3e3, 0.31));
        approx::assert_relative_eq!(r, 1.176_333_82, max_relative = 1e-8);
        assert_eq!(g, Governing::Impact);
    }

    /// Static contacts governing: 64× the stiffness at the same stress allows
    /// 64^{1/6} = 2× the fraction; 64× the stress at the same stiffness half of it.
    #[test]
    fn static_limits_scale_as_the_sixth_root_of_stiffness_over_stress() {
        approx::assert_relative_eq!(carried(&M, with(M.load, 64.0 * 25e6, 15e3, 0.0)).stable_fraction, 1.2, max_relative = 1e-12);
        approx::assert_relative_eq!(carried(&M, with(M.load, 25e6, 64.0 * 15e3, 0.0)).stable_fraction, 0.3, max_relative = 1e-12);
        approx::assert_relative_eq!(carried(&M, M.load).stable_fraction, 0.6, max_relative = 1e-12);
    }

    /// Impacts governing: 32× the speed allows 32^{-1/5} = half the
    /// fraction; 1 024× the stiffness at the same speed 1 024^{1/10} = 2×.
    #[test]
    fn impact_limits_scale_as_the_fifth_root_of_wave_speed_over_impact_speed() {
        let m = MeasuredLimit { load: with(M.load, 25e6, 0.0, 0.1), ..M };
        approx::assert_relative_eq!(carried(&m, with(m.load, 25e6, 0.0, 3.2)).stable_fraction, 0.3, max_relative = 1e-12);
        approx::assert_relative_eq!(carried(&m, with(m.load, 1024.0 * 25e6, 0.0, 0.1)).stable_fraction, 1.2, max_relative = 1e-12);
    }

    #[test]
    fn a_stage_takes_the_limit_of_its_kind_at_its_largest_stress_and_its_impact_speed() {
        let scene = Scene::parse(std::path::Path::new("s.toml"), "[material]\nyoung_pa = 25e6\n").unwrap();
        let kind = StageKind::Compress { steps_pa: vec![1e3, 15e3] };
        // Measured with particles at 0.14 m/s under a 0.01 m/s piston, and 10×
        // the piston's speed where it sets the fastest particle: a 0.01 m/s
        // piston strikes at the floor, 0.14 m/s; a 0.02 m/s one at 0.2 m/s.
        let m = MeasuredLimit { load: SMOKE_COMPRESS, tool_ratio: 10.0, ..M };
        let l = for_stage(&kind, 0.01, &scene, 0.01, &[m]).unwrap();
        assert_eq!((l.load.stress_pa, l.load.impact_speed_m_s, l.stable_fraction), (15e3, 0.14, 0.6));
        approx::assert_relative_eq!(l.accurate_fraction.unwrap(), 0.4, max_relative = 1e-12);
        assert_eq!(l.governing, (Governing::Static, Governing::Static));
        let fast = for_stage(&kind, 0.02, &scene, 0.01, &[m]).unwrap();
        approx::assert_relative_eq!(fast.load.impact_speed_m_s, 0.2, max_relative = 1e-12);
        // 0.2 m/s still strikes softer than 15 kPa presses (1.003·(0.2/0.14)^{1/5} = 1.077 < 1.331).
        assert_eq!(fast.stable_fraction, 0.6);
        // At 1 m/s the impact governs: 0.6 · 1.33063 / (1.00342 · (1/0.14)^{1/5}).
        let faster = for_stage(&kind, 0.1, &scene, 0.01, &[m]).unwrap();
        assert_eq!(faster.governing, (Governing::Static, Governing::Impact));
        approx::assert_relative_eq!(faster.stable_fraction, 0.6 * 1.330_626_76 / (1.003_422_53 * (1.0f64 / 0.14).powf(0.2)), max_relative = 1e-8);
        assert_eq!(for_stage(&StageKind::Fill, 0.1, &scene, 0.01, &[m]), None);
        // The fill's stress is the bed's weight: 1540·0.5·9.81·0.01 = 75.5 Pa.
        approx::assert_relative_eq!(stage_stress_pa(&StageKind::Fill, &scene, 0.01), 75.537, max_relative = 1e-12);
    }

    /// [`MEASURED`] is what the committed sweeps found: each kind's stable,
    /// blow-up and accurate fractions from its `stability.json`, and its
    /// impact and imposed speeds from `fastest-particles.tsv` and its tool
    /// ratio from that or `fastest-particles-fast-shear.tsv` (the `mean`
    /// rows, printed to four and two digits).
    #[test]
    fn the_measured_table_is_the_committed_sweeps() {
        let sweeps: [(&str, &str); 3] = [
            ("smoke", include_str!("../../validation/stability/smoke/stability.json")),
            ("smoke-fill", include_str!("../../validation/stability/smoke-fill/stability.json")),
            ("condition", include_str!("../../validation/stability/condition/stability.json")),
        ];
        let stage = |dir: &str, name: &str| -> serde_json::Value {
            let text = sweeps.iter().find(|(d, _)| *d == dir).unwrap().1;
            let v: serde_json::Value = serde_json::from_str(text).unwrap();
            v["stages"].as_array().unwrap().iter().find(|s| s["stage"] == name).unwrap().clone()
        };
        let blew = |s: &serde_json::Value| -> Option<f64> {
            let (f, st) = (s["dt_fractions"].as_array().unwrap(), s["status"].as_array().unwrap());
            f.iter().zip(st).find(|(_, st)| *st == "unstable").map(|(f, _)| f.as_f64().unwrap())
        };
        let means = |text: &'static str| -> Vec<Vec<&'static str>> { text.lines().map(|l| l.split('\t').collect()).filter(|r: &Vec<&str>| r[0] == "mean").collect() };
        let speeds = means(include_str!("../../validation/stability/fastest-particles.tsv"));
        let fast = means(include_str!("../../validation/stability/fastest-particles-fast-shear.tsv"));
        for m in MEASURED {
            let (stable_from, accurate_from) = match m.kind {
                "fill" => (stage("smoke-fill", "fill"), stage("smoke", "fill")),
                "shear_pre" | "shear_yield" => (stage("smoke", "shear_pre"), stage("smoke", "shear_pre")),
                "condition" => (stage("condition", "condition"), stage("condition", "condition")),
                k => (stage("smoke", k), stage("smoke", k)),
            };
            assert_eq!(Some(m.stable_fraction), stable_from["stable_limit"].as_f64(), "{}", m.kind);
            assert_eq!(m.blew_up_at, blew(&stable_from), "{}", m.kind);
            assert_eq!(m.accurate_fraction, accurate_from["accurate_limit"].as_f64(), "{}", m.kind);
            let row = speeds.iter().find(|r| r[1] == m.kind).unwrap_or_else(|| panic!("{}: no fastest-particle row", m.kind));
            approx::assert_abs_diff_eq!(m.load.impact_speed_m_s, row[2].parse::<f64>().unwrap(), epsilon = 1e-4);
            approx::assert_abs_diff_eq!(m.imposed_speed_m_s, row[3].parse::<f64>().unwrap(), epsilon = 1e-4);
            // Tool ratios: the shear's from the fast blade, the fill's and the
            // conditioning's their own, the piston's and the disc's the blade's.
            let ratio = match m.kind {
                "shear_pre" | "shear_yield" => fast.iter().find(|r| r[1] == m.kind).unwrap()[4].parse::<f64>().unwrap(),
                "compress" | "wallfric" => fast.iter().find(|r| r[1] == "shear_pre").unwrap()[4].parse::<f64>().unwrap(),
                _ => row[4].parse::<f64>().unwrap(),
            };
            assert_eq!(m.tool_ratio, ratio, "{}", m.kind);
        }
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
