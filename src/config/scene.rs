//! Scene files: one parameter set of one simulated FT4 measurement.
//!
//! A scene fixes the particle material and size distribution, the wall
//! material, the cohesion model and its parameters, the tests to run with
//! their set-points, and the numerics. `examples/scenes/smoke.toml` is the
//! commented reference of the format; every key below has a default except
//! where noted, and unknown keys are refused.
//!
//! ```toml
//! name = "smoke"
//! seed = 4242
//! tests = ["shear", "compress", "wallfric"]
//! [material]     # particles: density_kg_m3, young_pa, poisson, restitution, friction,
//!                # diameter_m, size_ratios, mass_fractions
//! [wall]         # vessel, piston, wall-friction disc: young_pa, poisson, restitution, friction
//! [cohesion]     # model = none|sjkr2|sjkr3|sjkr_hys|hvdw|hsf and the model's parameters
//! [numerics]     # preset|particles, dt_fraction, max_dt_fraction, timeouts, steadiness
//! [shear]        # pre_shear_pa, yield_pa, tip_speed_m_s, …
//! [compress]     # steps_pa, …
//! [wallfric]     # consolidation_pa, steps_pa, …
//! [engine]       # liggghts / driver paths (relative to the scene file)
//! ```
//!
//! Studies vary a scene through [`Scene::set_parameter`]; the accepted
//! factor names are [`PARAMETERS`].

use crate::config::{ConfigError, load_toml};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Standard gravity [m/s²] (spec §2).
pub const GRAVITY_M_S2: f64 = 9.81;

/// The FT4 tests a scene can request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TestKind {
    /// Shear cell: pre-shear and yield locus.
    Shear,
    /// Compressibility with a vented piston.
    Compress,
    /// Wall friction with a rotating disc.
    Wallfric,
}

impl TestKind {
    /// Every test, in the order they are reported.
    pub const ALL: [TestKind; 3] = [TestKind::Shear, TestKind::Compress, TestKind::Wallfric];

    /// The name used in scene files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            TestKind::Shear => "shear",
            TestKind::Compress => "compress",
            TestKind::Wallfric => "wallfric",
        }
    }

    /// Parse a test name; `None` for anything else.
    pub fn parse(s: &str) -> Option<TestKind> {
        TestKind::ALL.into_iter().find(|t| t.as_str() == s.trim())
    }

    /// Every name parsed, or the message for the first unknown one.
    pub fn parse_list<S: AsRef<str>>(names: &[S]) -> Result<Vec<TestKind>, String> {
        names
            .iter()
            .map(|t| {
                let t = t.as_ref();
                TestKind::parse(t).ok_or_else(|| {
                    format!("unknown test `{t}`; accepted: {}", TestKind::ALL.map(|k| k.as_str()).join(", "))
                })
            })
            .collect()
    }
}

/// Particle material and size distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Particle density [kg/m³]; lactose 1540 (spec §2).
    pub density_kg_m3: f64,
    /// Young's modulus [Pa].
    pub young_pa: f64,
    /// Poisson's ratio [-]; lactose 0.3 (spec §2).
    pub poisson: f64,
    /// Coefficient of restitution [-], in (0, 1].
    pub restitution: f64,
    /// Particle–particle sliding friction coefficient [-].
    pub friction: f64,
    /// Nominal (median) particle diameter [m].
    pub diameter_m: f64,
    /// Diameters of the size classes relative to `diameter_m` (spec §5).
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

/// Wall material (vessel, piston, wall-friction disc). Unset values take
/// the particle's (spec §4: wall coefficients default to particle values).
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
}

/// Cohesion models (spec §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CohesionModel {
    /// No cohesion.
    #[default]
    None,
    /// LIGGGHTS built-in `sjkr2`: F = cohE·A.
    Sjkr2,
    /// Plugin `sjkr3`: F = cohE·A + Bo·W.
    Sjkr3,
    /// Plugin `sjkr_hys`: area hysteresis.
    SjkrHys,
    /// Plugin `hvdw`: history van der Waals.
    Hvdw,
    /// Plugin `hsf`: history saturating force.
    Hsf,
}

/// How a cohesion parameter is handed to LIGGGHTS (`fix property/global`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PropertyKind {
    /// One value per pair of atom types (`peratomtypepair`).
    Peratomtypepair,
    /// One value (`scalar`).
    Scalar,
}

/// One parameter of a cohesion model: the scene/factor name, the
/// LIGGGHTS property name, and its kind. This table is the single place
/// that maps models to decks (templates only iterate over it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesionParameter {
    /// Scene key and factor name, e.g. `cohesion_energy_density`.
    pub name: &'static str,
    /// LIGGGHTS `fix property/global` name, e.g. `cohesionEnergyDensity`.
    pub property: &'static str,
    pub kind: PropertyKind,
    /// Unit, for documentation and reports.
    pub unit: &'static str,
    /// Default when the scene omits it; `None` = required.
    pub default: Option<f64>,
}

const P_COHE: CohesionParameter = CohesionParameter {
    name: "cohesion_energy_density",
    property: "cohesionEnergyDensity",
    kind: PropertyKind::Peratomtypepair,
    unit: "J/m3",
    default: None,
};
const P_BO: CohesionParameter = CohesionParameter {
    name: "bond_number",
    property: "initialBondNumber",
    kind: PropertyKind::Peratomtypepair,
    unit: "-",
    default: None,
};
const P_KHYS: CohesionParameter = CohesionParameter {
    name: "hysteresis_factor",
    property: "hysteresisFactor",
    kind: PropertyKind::Peratomtypepair,
    unit: "-",
    default: None,
};
const P_DFC: CohesionParameter = CohesionParameter {
    name: "distance_coefficient",
    property: "distanceCoefficient",
    kind: PropertyKind::Peratomtypepair,
    unit: "1/N",
    default: None,
};
const P_DMAX: CohesionParameter = CohesionParameter {
    name: "maximum_distance_m",
    property: "maximumDistance",
    kind: PropertyKind::Scalar,
    unit: "m",
    default: Some(10e-9),
};
const P_DMIN: CohesionParameter = CohesionParameter {
    name: "minimum_distance_m",
    property: "minimumDistance",
    kind: PropertyKind::Scalar,
    unit: "m",
    default: Some(4e-9),
};
const P_BOMAX: CohesionParameter = CohesionParameter {
    name: "max_bond_number",
    property: "maximumBondNumber",
    kind: PropertyKind::Peratomtypepair,
    unit: "-",
    default: None,
};

impl CohesionModel {
    /// Every model.
    pub const ALL: [CohesionModel; 6] = [
        CohesionModel::None,
        CohesionModel::Sjkr2,
        CohesionModel::Sjkr3,
        CohesionModel::SjkrHys,
        CohesionModel::Hvdw,
        CohesionModel::Hsf,
    ];

    /// Name in scene files (= the LIGGGHTS `cohesion` keyword, `none` = off).
    pub fn as_str(self) -> &'static str {
        match self {
            CohesionModel::None => "none",
            CohesionModel::Sjkr2 => "sjkr2",
            CohesionModel::Sjkr3 => "sjkr3",
            CohesionModel::SjkrHys => "sjkr_hys",
            CohesionModel::Hvdw => "hvdw",
            CohesionModel::Hsf => "hsf",
        }
    }

    /// The LIGGGHTS `cohesion` keyword, `None` for no cohesion.
    pub fn keyword(self) -> Option<&'static str> {
        match self {
            CohesionModel::None => None,
            m => Some(m.as_str()),
        }
    }

    /// Does the model live in the ft4cal plugin (needs `liggghts-ft4`)?
    pub fn is_plugin(self) -> bool {
        !matches!(self, CohesionModel::None | CohesionModel::Sjkr2)
    }

    /// The model's parameters (spec §4 plugin table).
    pub fn parameters(self) -> &'static [CohesionParameter] {
        match self {
            CohesionModel::None => &[],
            CohesionModel::Sjkr2 => &[P_COHE],
            CohesionModel::Sjkr3 => &[P_COHE, P_BO],
            CohesionModel::SjkrHys => &[P_COHE, P_BO, P_KHYS],
            CohesionModel::Hvdw => &[P_BO, P_DFC, P_DMAX, P_DMIN],
            CohesionModel::Hsf => &[P_BO, P_BOMAX],
        }
    }
}

/// Cohesion model and its parameters. Only the parameters of the chosen
/// model may be given (see [`CohesionModel::parameters`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cohesion {
    pub model: CohesionModel,
    /// Cohesion energy density cohE [J/m³] (sjkr2, sjkr3, sjkr_hys).
    pub cohesion_energy_density: Option<f64>,
    /// Granular Bond number Bo (sjkr3, sjkr_hys; hvdw at D_max; hsf Bo_i) [-].
    pub bond_number: Option<f64>,
    /// k_hys of sjkr_hys [-], in [0, 1].
    pub hysteresis_factor: Option<f64>,
    /// k of hvdw [1/N].
    pub distance_coefficient: Option<f64>,
    /// D_max of hvdw [m] (default 10 nm).
    pub maximum_distance_m: Option<f64>,
    /// D_min of hvdw [m] (default 4 nm).
    pub minimum_distance_m: Option<f64>,
    /// Bo_max of hsf [-].
    pub max_bond_number: Option<f64>,
}

impl Cohesion {
    fn slot(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "cohesion_energy_density" => &mut self.cohesion_energy_density,
            "bond_number" => &mut self.bond_number,
            "hysteresis_factor" => &mut self.hysteresis_factor,
            "distance_coefficient" => &mut self.distance_coefficient,
            "maximum_distance_m" => &mut self.maximum_distance_m,
            "minimum_distance_m" => &mut self.minimum_distance_m,
            "max_bond_number" => &mut self.max_bond_number,
            _ => return None,
        })
    }

    fn get(&self, name: &str) -> Option<f64> {
        let mut c = self.clone();
        c.slot(name).and_then(|s| *s)
    }

    /// The value of each of the model's parameters (defaults applied), in
    /// the order of [`CohesionModel::parameters`]. Fails if a required one
    /// is missing.
    pub fn values(&self) -> Result<Vec<(CohesionParameter, f64)>, String> {
        self.model
            .parameters()
            .iter()
            .map(|p| match self.get(p.name).or(p.default) {
                Some(v) => Ok((*p, v)),
                None => Err(format!(
                    "cohesion model `{}` needs `{}` [{}]",
                    self.model.as_str(),
                    p.name,
                    p.unit
                )),
            })
            .collect()
    }
}

/// Named particle-count presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// ~1 200 particles: CI and smoke runs (noisy: window means of τ scatter
    /// by ~1.5 %, 12–16 Pa at ~1 kPa, in the smoke run's yield stages).
    Smoke,
    /// 12 000 particles: a real run (window means of τ scatter by 1–4 Pa at
    /// 0.6–1 kPa in the standard run's yield stages).
    Standard,
}

impl Preset {
    /// Target particle count in the vessel.
    pub fn particles(self) -> usize {
        match self {
            Preset::Smoke => 1200,
            Preset::Standard => 12000,
        }
    }
}

/// Numerical settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Named size; ignored when `particles` is given.
    pub preset: Preset,
    /// Target particle count in the filled vessel; the geometry is scaled to it.
    pub particles: Option<usize>,
    /// Time step as a fraction of the Rayleigh time of the smallest particle.
    pub dt_fraction: f64,
    /// Refuse a time step above this fraction of the Rayleigh time.
    pub max_dt_fraction: f64,
    /// Insert this many times the particles the vessel holds (trim removes the rest).
    pub overfill: f64,
    /// Packing fraction assumed when scaling the vessel to `particles`
    /// (0.5: a 1 200-particle smoke vessel held 1 044 particles at 0.58, wall effects).
    pub packing_fraction: f64,
    /// Neighbour skin as a fraction of the largest particle diameter.
    pub skin_fraction: f64,
    /// Fill is settled when the kinetic energy per particle falls below this
    /// fraction of m̄ g d (potential energy of lifting a mean particle by one diameter).
    pub settle_ke_fraction: f64,
    /// Steps between two steadiness checks (window length).
    pub window_steps: usize,
    /// Steady when the least-squares drift of the last `steady_windows`
    /// window means of τ, across their span, is below this fraction of τ.
    pub steady_tolerance: f64,
    /// Windows the steady test of pre-shear and wall-friction τ spans: their
    /// least-squares drift must stay within `steady_tolerance` of the mean
    /// **\[decision\]**. With 3 windows and two differences (session 1) a
    /// noisy smoke pre-shear passed while τ still rose ~5 % per window.
    pub steady_windows: usize,
    /// Set point reached when the window mean is within this fraction.
    pub setpoint_tolerance: f64,
    /// Largest number of windows in any one loop of a stage (cap; a capped
    /// loop is reported as a warning).
    pub max_windows: usize,
    /// Largest number of windows of the fill's settling loop.
    pub max_settle_windows: usize,
    /// Terminal velocity of the settling drag F = -m (g/v_t) v [m/s] (spec §5: 0.1).
    pub terminal_velocity_m_s: f64,
    /// Normal-stress controller gain: tool speed per unit relative stress error [m/s].
    pub controller_gain_m_s: f64,
    /// Stress scale σ_s of the controller [Pa]: the gain acts on (σ_t-σ)/max(σ_t, σ_s),
    /// which bounds the per-step loop gain at low set points.
    pub controller_stress_scale_pa: f64,
    /// Integral time of the controller, in windows (removes the offset a creeping bed leaves).
    pub controller_integral_windows: f64,
    /// Largest tool speed (approach and control) [m/s].
    pub approach_speed_m_s: f64,
    /// Wall-clock limit of one LIGGGHTS stage [s].
    pub stage_timeout_s: f64,
    /// MPI ranks per stage (the command line may override).
    pub ranks: usize,
    /// Write dump files of every stage (off by default).
    pub dumps: bool,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            preset: Preset::Smoke,
            particles: None,
            dt_fraction: 0.2,
            max_dt_fraction: 0.35,
            overfill: 1.2,
            packing_fraction: 0.5,
            skin_fraction: 0.5,
            settle_ke_fraction: 1e-3,
            window_steps: 2000,
            steady_tolerance: 0.03,
            steady_windows: 5,
            setpoint_tolerance: 0.02,
            max_windows: 30,
            max_settle_windows: 80,
            terminal_velocity_m_s: 0.1,
            controller_gain_m_s: 0.05,
            controller_stress_scale_pa: 3000.0,
            controller_integral_windows: 0.5,
            approach_speed_m_s: 0.05,
            stage_timeout_s: 1800.0,
            ranks: 1,
            dumps: false,
        }
    }
}

impl Numerics {
    /// Target particle count (explicit or from the preset).
    pub fn target_particles(&self) -> usize {
        self.particles.unwrap_or_else(|| self.preset.particles())
    }
}

/// Geometry of the FT4 25 mm / 10 mL set-up before scaling (spec §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Geometry {
    /// Vessel inner diameter [m] (FT4: 25 mm).
    pub vessel_diameter_m: f64,
    /// Vessel height [m] (FT4 10 mL split vessel: 20.4 mm).
    pub vessel_height_m: f64,
    /// Shear-head diameter [m] (FT4: 24 mm).
    pub head_diameter_m: f64,
    /// Number of radial blades (FT4: 18).
    pub blades: usize,
    /// Blade height [m] (decision: 2 mm).
    pub blade_height_m: f64,
    /// Blades start at this fraction of the head radius, so they do not
    /// meet at the axis (a mesh node with > 5 neighbours is a LIGGGHTS error).
    pub blade_inner_radius_fraction: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            vessel_diameter_m: 25e-3,
            vessel_height_m: 20.4e-3,
            head_diameter_m: 24e-3,
            blades: 18,
            blade_height_m: 2e-3,
            blade_inner_radius_fraction: 0.15,
        }
    }
}

/// Shear-cell test settings (spec §5.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShearTest {
    /// Pre-shear normal stress σ_pre [Pa].
    pub pre_shear_pa: f64,
    /// Yield normal stresses σ_k [Pa], each below σ_pre.
    pub yield_pa: Vec<f64>,
    /// Blade-tip speed during pre-shear [m/s] (sets I, spec §5).
    pub tip_speed_m_s: f64,
    /// Yield: the tip speed ramps from 0 to `tip_speed_m_s` over this many
    /// windows (of `numerics.window_steps`/2 steps, the yield deck's window).
    pub yield_ramp_windows: usize,
    /// Yield rule (`responses::yield_rule`, shared by the yield deck's stop
    /// and the extraction): a window-mean τ this fraction below the largest
    /// one confirms a peak. Large enough that window-to-window scatter
    /// (1–3 % in LIGGGHTS runs) never fakes one.
    pub peak_drop: f64,
    /// `"peak_or_plateau"` (default) also accepts a plateau as the yield
    /// point; `"peak"` insists on a drop **\[decision\]**. Weakly cohesive
    /// beds sheared at σ_k < σ_pre often level off without a peak (every
    /// yield stage of the first standard-preset run did), and waiting for
    /// a drop then only hits the window cap.
    pub yield_rule: YieldRuleKind,
    /// Plateau: no window mean more than this fraction above the last step up …
    pub plateau_rise: f64,
    /// … for this many windows.
    pub plateau_windows: usize,
    /// Relaxation after pre-shear, in windows at constant σ_pre without rotation.
    pub relax_windows: usize,
    /// `true`: each yield stage rotates at `tip_speed_m_s`·√(σ_k/σ_pre),
    /// which keeps its inertial number I ∝ v/√σ at the pre-shear value;
    /// `false` (default, as the FT4 does): one tip speed, so I grows to
    /// √(σ_pre/σ_k)·I_pre at the lowest σ_k **\[decision\]**.
    pub scale_tip_speed: bool,
    /// Fewest yield points the locus is fitted from; unset (default) means
    /// all of `yield_pa`, so a stage that fails or finds no yield point
    /// leaves the shear responses out and every run of a sweep has its locus
    /// through the same σ_k **\[decision\]**. With fewer, the locus comes
    /// from the points found and the missing ones are warned and listed.
    pub min_yield_points: Option<usize>,
    /// Blade-tip travel during pre-shear, in nominal particle diameters,
    /// before τ may be judged steady **\[decision\]**. A poured bed
    /// contracts under shear for about 1–1.5 d of travel and pauses on the
    /// way; on 1 200-particle beds the drift test alone accepted such pauses
    /// (two of three seeds stopped at 0.9–1.0 d with τ 22–29 % below the
    /// seed that went on). 0 disables it.
    pub pre_shear_min_travel_d: f64,
}

/// v·√(σ/σ_ref) when `scale`, else v: the speed that keeps the inertial
/// number I = γ̇d/√(σ/ρ) ∝ v/√σ at its value at σ_ref [m/s].
pub fn scaled_tip_speed_m_s(v_m_s: f64, sigma_pa: f64, reference_pa: f64, scale: bool) -> f64 {
    if scale { v_m_s * (sigma_pa / reference_pa).sqrt() } else { v_m_s }
}

impl ShearTest {
    /// Tip speed of the yield stage at σ_k [m/s].
    pub fn yield_tip_speed_m_s(&self, sigma_pa: f64) -> f64 {
        scaled_tip_speed_m_s(self.tip_speed_m_s, sigma_pa, self.pre_shear_pa, self.scale_tip_speed)
    }

    /// Yield points the locus needs (`min_yield_points`, default all).
    pub fn required_yield_points(&self) -> usize {
        self.min_yield_points.unwrap_or(self.yield_pa.len())
    }

    /// Pre-shear windows of `window_steps` steps of `dt_s` before the
    /// steady test may pass: ⌈travel·d / (v·window·dt)⌉ for the minimum tip
    /// travel `pre_shear_min_travel_d`·d at tip speed v.
    pub fn pre_shear_min_windows(&self, diameter_m: f64, window_steps: usize, dt_s: f64) -> usize {
        let per_window_m = self.tip_speed_m_s * window_steps as f64 * dt_s;
        (self.pre_shear_min_travel_d * diameter_m / per_window_m).ceil() as usize
    }
}

impl Default for ShearTest {
    fn default() -> Self {
        ShearTest {
            pre_shear_pa: 3000.0,
            yield_pa: vec![2000.0, 1750.0, 1500.0, 1250.0, 1000.0],
            tip_speed_m_s: 0.01,
            yield_ramp_windows: 3,
            peak_drop: 0.25,
            yield_rule: YieldRuleKind::PeakOrPlateau,
            plateau_rise: 0.02,
            plateau_windows: 5,
            relax_windows: 1,
            scale_tip_speed: false,
            min_yield_points: None,
            pre_shear_min_travel_d: 1.5,
        }
    }
}

/// Which yield points the yield rule accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum YieldRuleKind {
    Peak,
    PeakOrPlateau,
}

/// Compressibility test settings (spec §5.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CompressTest {
    /// Normal stress steps [Pa], increasing; the response is the last one.
    pub steps_pa: Vec<f64>,
    /// A step is held until the least-squares drift of the piston height
    /// over the last `creep_windows` window means, across their span, is
    /// below this fraction of the vessel height (and σ is within tolerance in
    /// each of those windows).
    pub creep_tolerance: f64,
    /// Windows the creep test spans; they are also the steady window the
    /// piston height and σ of a step are read from.
    pub creep_windows: usize,
}

impl Default for CompressTest {
    fn default() -> Self {
        CompressTest {
            steps_pa: vec![500.0, 1000.0, 2000.0, 4000.0, 6000.0, 8000.0, 10000.0, 12000.0, 15000.0],
            creep_tolerance: 1e-3,
            creep_windows: 3,
        }
    }
}

/// Wall-friction test settings (spec §5.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallfricTest {
    /// Consolidation normal stress [Pa].
    pub consolidation_pa: f64,
    /// Normal stresses of the measurement, decreasing [Pa].
    pub steps_pa: Vec<f64>,
    /// Disc rim speed while rotating [m/s] (at the first step when scaled).
    pub tip_speed_m_s: f64,
    /// `true`: each step rotates at `tip_speed_m_s`·√(σ/σ_first), keeping
    /// the inertial number of the first step (see `ShearTest::scale_tip_speed`).
    pub scale_tip_speed: bool,
}

impl WallfricTest {
    /// Rim speed of the step at σ [m/s].
    pub fn step_tip_speed_m_s(&self, sigma_pa: f64) -> f64 {
        let first = self.steps_pa.first().copied().unwrap_or(sigma_pa);
        scaled_tip_speed_m_s(self.tip_speed_m_s, sigma_pa, first, self.scale_tip_speed)
    }
}

impl Default for WallfricTest {
    fn default() -> Self {
        WallfricTest {
            consolidation_pa: 9000.0,
            steps_pa: vec![7000.0, 6000.0, 5000.0, 4000.0, 3000.0, 2000.0, 1000.0],
            tip_speed_m_s: 0.01,
            scale_tip_speed: false,
        }
    }
}

/// Where the engines are (paths relative to the scene file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnginePaths {
    /// The stock LIGGGHTS executable (name on PATH or path).
    pub liggghts: PathBuf,
    /// The ft4cal plugin driver; default: `liggghts/build/liggghts-ft4` of
    /// the ft4cal checkout, or `liggghts-ft4` on PATH.
    pub driver: Option<PathBuf>,
    /// MPI launcher used when ranks > 1.
    pub mpirun: PathBuf,
}

impl Default for EnginePaths {
    fn default() -> Self {
        EnginePaths { liggghts: "liggghts".into(), driver: None, mpirun: "mpirun".into() }
    }
}

/// A validated scene. Load with [`Scene::load`]; change a factor with
/// [`Scene::set_parameter`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Free name, used in reports.
    #[serde(default = "default_name")]
    pub name: String,
    /// Random seed of the insertion (LIGGGHTS needs a prime > 10 000; any
    /// value is mapped to one, see `deck`).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Tests to run.
    #[serde(default = "default_tests")]
    pub tests: Vec<TestKind>,
    #[serde(default)]
    pub material: Material,
    #[serde(default)]
    pub wall: Wall,
    #[serde(default)]
    pub cohesion: Cohesion,
    #[serde(default)]
    pub geometry: Geometry,
    #[serde(default)]
    pub numerics: Numerics,
    #[serde(default)]
    pub shear: ShearTest,
    #[serde(default)]
    pub compress: CompressTest,
    #[serde(default)]
    pub wallfric: WallfricTest,
    #[serde(default)]
    pub engine: EnginePaths,
    /// The scene file (for error messages and relative paths); not in the file.
    #[serde(skip)]
    pub source: PathBuf,
}

fn default_name() -> String {
    "scene".into()
}
fn default_seed() -> u64 {
    1
}
fn default_tests() -> Vec<TestKind> {
    TestKind::ALL.to_vec()
}

/// Factor names a study may vary through [`Scene::set_parameter`], with
/// their unit and meaning. Aliases in parentheses are the study's short names.
pub const PARAMETERS: &[(&str, &str, &str)] = &[
    ("young_pa", "Pa", "particle Young's modulus (alias Young)"),
    ("diameter_m", "m", "nominal particle diameter (alias dia)"),
    ("friction", "-", "particle-particle friction (alias mu)"),
    ("restitution", "-", "particle-particle restitution (alias e)"),
    ("poisson", "-", "particle Poisson's ratio"),
    ("density_kg_m3", "kg/m3", "particle density"),
    ("wall_friction", "-", "particle-wall friction"),
    ("wall_restitution", "-", "particle-wall restitution"),
    ("wall_young_pa", "Pa", "wall Young's modulus"),
    ("cohesion_energy_density", "J/m3", "cohE of sjkr2/sjkr3/sjkr_hys (alias cohE)"),
    ("bond_number", "-", "Bo of sjkr3/sjkr_hys/hvdw, Bo_i of hsf (alias Bo)"),
    ("hysteresis_factor", "-", "k_hys of sjkr_hys (alias k_hys)"),
    ("distance_coefficient", "1/N", "k of hvdw (alias dfc)"),
    ("maximum_distance_m", "m", "D_max of hvdw"),
    ("minimum_distance_m", "m", "D_min of hvdw"),
    ("max_bond_number", "-", "Bo_max of hsf (alias Bo_max)"),
    ("pre_shear_pa", "Pa", "pre-shear normal stress"),
    ("tip_speed_m_s", "m/s", "blade-tip speed of shear and wall-friction tests"),
    ("dt_fraction", "-", "time step / Rayleigh time"),
    ("particles", "-", "target particle count (rounded)"),
    ("settle_ke_fraction", "-", "fill settled below this kinetic energy per particle / (m̄ g d)"),
];

/// Unit of a scene parameter or one of its aliases (`mu` → `-`, `Young` → `Pa`).
pub fn parameter_unit(name: &str) -> Option<&'static str> {
    let name = canonical_parameter(name);
    PARAMETERS.iter().find(|p| p.0 == name).map(|p| p.1)
}

fn canonical_parameter(name: &str) -> &str {
    match name {
        "Young" | "young" | "E" => "young_pa",
        "dia" | "diameter" | "d" => "diameter_m",
        "mu" => "friction",
        "e" => "restitution",
        "mu_w" | "wall_mu" => "wall_friction",
        "cohE" => "cohesion_energy_density",
        "Bo" | "Bo_i" => "bond_number",
        "k_hys" => "hysteresis_factor",
        "dfc" | "k" => "distance_coefficient",
        "Bo_max" => "max_bond_number",
        other => other,
    }
}

impl Scene {
    /// Read, deserialize and validate a scene file.
    pub fn load(path: &Path) -> Result<Scene, ConfigError> {
        let mut scene: Scene = load_toml(path)?;
        scene.source = path.to_path_buf();
        scene.validate()?;
        Ok(scene)
    }

    /// Parse and validate scene text that came from `path`.
    pub fn parse(path: &Path, text: &str) -> Result<Scene, ConfigError> {
        let mut scene: Scene = crate::config::parse_toml(path, text)?;
        scene.source = path.to_path_buf();
        scene.validate()?;
        Ok(scene)
    }

    /// The folder relative paths of the scene are resolved against.
    pub fn base_dir(&self) -> PathBuf {
        match self.source.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    /// Resolve a path of the scene file: absolute paths and bare program
    /// names (no `/`) are kept, anything else is relative to the scene file.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() || p.components().count() == 1 {
            p.to_path_buf()
        } else {
            self.base_dir().join(p)
        }
    }

    /// Particle–wall friction (wall value or the particle's).
    pub fn wall_friction(&self) -> f64 {
        self.wall.friction.unwrap_or(self.material.friction)
    }
    /// Particle–wall restitution.
    pub fn wall_restitution(&self) -> f64 {
        self.wall.restitution.unwrap_or(self.material.restitution)
    }
    /// Wall Young's modulus.
    pub fn wall_young_pa(&self) -> f64 {
        self.wall.young_pa.unwrap_or(self.material.young_pa)
    }
    /// Wall Poisson's ratio.
    pub fn wall_poisson(&self) -> f64 {
        self.wall.poisson.unwrap_or(self.material.poisson)
    }

    /// Set one factor (names in [`PARAMETERS`], or their aliases) and
    /// re-validate. A cohesion parameter the scene's model does not use is
    /// refused, so a study cannot silently vary nothing.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ConfigError> {
        let key = canonical_parameter(name);
        let err = |m: String| ConfigError::invalid(&self.source, name, m);
        if !value.is_finite() {
            return Err(err(format!("value {value} is not a finite number")));
        }
        match key {
            "young_pa" => self.material.young_pa = value,
            "diameter_m" => self.material.diameter_m = value,
            "friction" => self.material.friction = value,
            "restitution" => self.material.restitution = value,
            "poisson" => self.material.poisson = value,
            "density_kg_m3" => self.material.density_kg_m3 = value,
            "wall_friction" => self.wall.friction = Some(value),
            "wall_restitution" => self.wall.restitution = Some(value),
            "wall_young_pa" => self.wall.young_pa = Some(value),
            "pre_shear_pa" => self.shear.pre_shear_pa = value,
            "tip_speed_m_s" => {
                self.shear.tip_speed_m_s = value;
                self.wallfric.tip_speed_m_s = value;
            }
            "dt_fraction" => self.numerics.dt_fraction = value,
            "settle_ke_fraction" => self.numerics.settle_ke_fraction = value,
            "particles" => {
                if value < 1.0 {
                    return Err(err(format!("particle count {value} must be at least 1")));
                }
                self.numerics.particles = Some(value.round() as usize)
            }
            k => {
                let model = self.cohesion.model;
                let Some(slot) = self.cohesion.slot(k) else {
                    let names: Vec<&str> = PARAMETERS.iter().map(|p| p.0).collect();
                    return Err(err(format!("unknown parameter; accepted: {}", names.join(", "))));
                };
                if !model.parameters().iter().any(|p| p.name == k) {
                    let used: Vec<&str> = model.parameters().iter().map(|p| p.name).collect();
                    return Err(err(format!(
                        "cohesion model `{}` does not use `{k}`; its parameters: [{}]",
                        model.as_str(),
                        used.join(", ")
                    )));
                }
                *slot = Some(value);
            }
        }
        self.validate()
    }

    /// Check every value; errors name the key and what is accepted.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |key: &str, m: String| Err(ConfigError::invalid(&self.source, key, m));
        let m = &self.material;
        let positive = [
            ("material.density_kg_m3", m.density_kg_m3),
            ("material.young_pa", m.young_pa),
            ("material.diameter_m", m.diameter_m),
            ("geometry.vessel_diameter_m", self.geometry.vessel_diameter_m),
            ("geometry.vessel_height_m", self.geometry.vessel_height_m),
            ("geometry.head_diameter_m", self.geometry.head_diameter_m),
            ("geometry.blade_height_m", self.geometry.blade_height_m),
            ("numerics.dt_fraction", self.numerics.dt_fraction),
            ("numerics.max_dt_fraction", self.numerics.max_dt_fraction),
            ("numerics.skin_fraction", self.numerics.skin_fraction),
            ("numerics.settle_ke_fraction", self.numerics.settle_ke_fraction),
            ("numerics.steady_tolerance", self.numerics.steady_tolerance),
            ("numerics.setpoint_tolerance", self.numerics.setpoint_tolerance),
            ("numerics.stage_timeout_s", self.numerics.stage_timeout_s),
            ("shear.pre_shear_pa", self.shear.pre_shear_pa),
            ("shear.tip_speed_m_s", self.shear.tip_speed_m_s),
            ("shear.peak_drop", self.shear.peak_drop),
            ("wallfric.consolidation_pa", self.wallfric.consolidation_pa),
            ("wallfric.tip_speed_m_s", self.wallfric.tip_speed_m_s),
            ("wall.young_pa", self.wall_young_pa()),
            ("numerics.terminal_velocity_m_s", self.numerics.terminal_velocity_m_s),
            ("numerics.controller_gain_m_s", self.numerics.controller_gain_m_s),
            ("numerics.approach_speed_m_s", self.numerics.approach_speed_m_s),
            ("numerics.controller_stress_scale_pa", self.numerics.controller_stress_scale_pa),
            ("numerics.controller_integral_windows", self.numerics.controller_integral_windows),
            ("compress.creep_tolerance", self.compress.creep_tolerance),
        ];
        for (k, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return bad(k, format!("{v} must be a positive number"));
            }
        }
        let unit_interval = [
            ("material.restitution", m.restitution),
            ("wall.restitution", self.wall_restitution()),
        ];
        for (k, v) in unit_interval {
            if !(v > 0.0 && v <= 1.0) {
                return bad(k, format!("{v} must be in (0, 1]"));
            }
        }
        for (k, v) in [("material.poisson", m.poisson), ("wall.poisson", self.wall_poisson())] {
            if !(v > -1.0 && v < 0.5) {
                return bad(k, format!("{v} must be in (-1, 0.5)"));
            }
        }
        for (k, v) in [("material.friction", m.friction), ("wall.friction", self.wall_friction())] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(k, format!("{v} must be a non-negative number"));
            }
        }
        if m.size_ratios.is_empty() || m.size_ratios.len() != m.mass_fractions.len() {
            return bad(
                "material.size_ratios",
                format!(
                    "needs one mass fraction per size class ({} ratios, {} fractions)",
                    m.size_ratios.len(),
                    m.mass_fractions.len()
                ),
            );
        }
        if m.size_ratios.iter().any(|r| !(r.is_finite() && *r > 0.0)) {
            return bad("material.size_ratios", "every ratio must be positive".into());
        }
        if m.mass_fractions.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
            return bad("material.mass_fractions", "every fraction must be positive".into());
        }
        let sum: f64 = m.mass_fractions.iter().sum();
        if (sum - 1.0).abs() > 1e-6 {
            return bad("material.mass_fractions", format!("must sum to 1 (sum is {sum})"));
        }
        if self.geometry.head_diameter_m > self.geometry.vessel_diameter_m {
            return bad("geometry.head_diameter_m", "must not exceed the vessel diameter".into());
        }
        if self.geometry.blades < 2 {
            return bad("geometry.blades", "at least 2 blades".into());
        }
        let f = self.geometry.blade_inner_radius_fraction;
        if !(f > 0.0 && f < 0.9) {
            return bad("geometry.blade_inner_radius_fraction", format!("{f} must be in (0, 0.9): blades must not meet at the axis"));
        }
        let n = &self.numerics;
        if n.target_particles() < 100 {
            return bad("numerics.particles", format!("{} is too few; at least 100", n.target_particles()));
        }
        if n.dt_fraction > n.max_dt_fraction {
            return bad(
                "numerics.dt_fraction",
                format!("{} exceeds numerics.max_dt_fraction = {}", n.dt_fraction, n.max_dt_fraction),
            );
        }
        if !(n.overfill > 1.0 && n.overfill < 3.0) {
            return bad("numerics.overfill", format!("{} must be in (1, 3)", n.overfill));
        }
        if !(n.packing_fraction > 0.3 && n.packing_fraction < 0.74) {
            return bad("numerics.packing_fraction", format!("{} must be in (0.3, 0.74)", n.packing_fraction));
        }
        if n.window_steps < 200 || n.window_steps % 200 != 0 {
            return bad("numerics.window_steps", format!("{} must be a multiple of 200 (≥ 200)", n.window_steps));
        }
        if n.max_windows < 3 || n.max_settle_windows < 1 {
            return bad("numerics.max_windows", "max_windows ≥ 3 and max_settle_windows ≥ 1".into());
        }
        if n.steady_windows < 3 || n.steady_windows > n.max_windows {
            return bad(
                "numerics.steady_windows",
                format!("{} must be in [3, max_windows = {}]", n.steady_windows, n.max_windows),
            );
        }
        let c = &self.compress;
        if c.creep_windows < 2 || c.creep_windows > n.max_windows {
            return bad(
                "compress.creep_windows",
                format!("{} must be in [2, max_windows = {}]", c.creep_windows, n.max_windows),
            );
        }
        if n.ranks == 0 {
            return bad("numerics.ranks", "at least 1".into());
        }
        if self.tests.is_empty() {
            return bad("tests", format!("at least one of: {}", TestKind::ALL.map(|t| t.as_str()).join(", ")));
        }
        let s = &self.shear;
        if self.tests.contains(&TestKind::Shear) {
            if s.yield_pa.len() < 2 {
                return bad("shear.yield_pa", "at least two yield normal stresses (a locus needs two points)".into());
            }
            if s.yield_pa.iter().any(|v| !(*v > 0.0 && *v < s.pre_shear_pa)) {
                return bad("shear.yield_pa", format!("every σ_k must be in (0, pre_shear_pa = {})", s.pre_shear_pa));
            }
            if !(s.pre_shear_min_travel_d >= 0.0 && s.pre_shear_min_travel_d.is_finite()) {
                return bad("shear.pre_shear_min_travel_d", format!("{} must be ≥ 0 (particle diameters)", s.pre_shear_min_travel_d));
            }
            if let Some(m) = s.min_yield_points.filter(|m| !(2..=s.yield_pa.len()).contains(m)) {
                return bad("shear.min_yield_points", format!("{m} must be in [2, {}] (the number of yield_pa)", s.yield_pa.len()));
            }
        }
        if !(s.peak_drop > 0.0 && s.peak_drop < 0.5) {
            return bad("shear.peak_drop", format!("{} must be in (0, 0.5)", s.peak_drop));
        }
        if !(s.plateau_rise >= 0.0 && s.plateau_rise < 0.5) {
            return bad("shear.plateau_rise", format!("{} must be in [0, 0.5)", s.plateau_rise));
        }
        if s.plateau_windows < 2 || s.plateau_windows + s.yield_ramp_windows >= 2 * n.max_windows {
            return bad(
                "shear.plateau_windows",
                format!(
                    "{} must be ≥ 2 and leave room in the yield deck's {} windows after the {} ramp windows",
                    s.plateau_windows,
                    2 * n.max_windows,
                    s.yield_ramp_windows
                ),
            );
        }
        if self.tests.contains(&TestKind::Compress) {
            let c = &self.compress.steps_pa;
            if c.is_empty() || c.iter().any(|v| !(*v > 0.0)) || c.windows(2).any(|w| w[1] <= w[0]) {
                return bad("compress.steps_pa", "positive stresses in increasing order".into());
            }
        }
        if self.tests.contains(&TestKind::Wallfric) {
            let w = &self.wallfric;
            if w.steps_pa.len() < 2
                || w.steps_pa.iter().any(|v| !(*v > 0.0 && *v <= w.consolidation_pa))
                || w.steps_pa.windows(2).any(|p| p[1] >= p[0])
            {
                return bad(
                    "wallfric.steps_pa",
                    "at least two positive stresses, decreasing, not above consolidation_pa".into(),
                );
            }
        }
        // Cohesion: only the model's parameters, all required ones present, sane values.
        let c = &self.cohesion;
        for p in CohesionModel::ALL.iter().flat_map(|m| m.parameters()) {
            if c.get(p.name).is_some() && !c.model.parameters().iter().any(|q| q.name == p.name) {
                return bad(
                    &format!("cohesion.{}", p.name),
                    format!(
                        "not a parameter of model `{}`; its parameters: [{}]",
                        c.model.as_str(),
                        c.model.parameters().iter().map(|q| q.name).collect::<Vec<_>>().join(", ")
                    ),
                );
            }
        }
        let values = c.values().map_err(|m| ConfigError::invalid(&self.source, "cohesion", m))?;
        for &(p, v) in &values {
            if !(v.is_finite() && v >= 0.0) {
                return bad(&format!("cohesion.{}", p.name), format!("{v} must be a non-negative number"));
            }
            if p.name == "hysteresis_factor" && v > 1.0 {
                return bad("cohesion.hysteresis_factor", format!("{v} must be in [0, 1]"));
            }
        }
        if c.model == CohesionModel::Hvdw {
            let value = |name: &str| values.iter().find(|(p, _)| p.name == name).map(|(_, v)| *v);
            let (dmax, dmin) = (value("maximum_distance_m"), value("minimum_distance_m"));
            if let (Some(dmax), Some(dmin)) = (dmax, dmin)
                && dmin >= dmax
            {
                return bad("cohesion.minimum_distance_m", format!("D_min = {dmin} must be below D_max = {dmax}"));
            }
        }
        if c.model == CohesionModel::Hsf {
            let (bi, bm) = (c.bond_number.unwrap_or(0.0), c.max_bond_number.unwrap_or(0.0));
            if bm < bi {
                return bad("cohesion.max_bond_number", format!("Bo_max = {bm} must not be below Bo_i = {bi}"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(text: &str) -> Result<Scene, ConfigError> {
        Scene::parse(Path::new("test.toml"), text)
    }

    #[test]
    fn empty_scene_takes_documented_defaults() {
        let s = scene("").unwrap();
        assert_eq!(s.tests, TestKind::ALL.to_vec());
        assert_eq!(s.cohesion.model, CohesionModel::None);
        assert_eq!(s.numerics.target_particles(), 1200);
        assert_eq!(s.wall_friction(), s.material.friction);
    }

    #[test]
    fn unknown_key_is_refused_with_location() {
        let e = scene("[material]\nyoung = 3e7\n").unwrap_err().to_string();
        assert!(e.contains("test.toml:2:1"), "{e}");
        assert!(e.contains("young"), "{e}");
    }

    #[test]
    fn cohesion_parameter_of_another_model_is_refused() {
        let e = scene("[cohesion]\nmodel = \"sjkr2\"\ncohesion_energy_density = 7e4\nbond_number = 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cohesion.bond_number") && e.contains("sjkr2"), "{e}");
    }

    #[test]
    fn missing_required_cohesion_parameter_is_named() {
        let e = scene("[cohesion]\nmodel = \"hsf\"\nbond_number = 3\n").unwrap_err().to_string();
        assert!(e.contains("max_bond_number"), "{e}");
    }

    #[test]
    fn every_model_has_its_table_and_defaults() {
        let s = scene("[cohesion]\nmodel = \"hvdw\"\nbond_number = 5000\ndistance_coefficient = 3e4\n").unwrap();
        let v = s.cohesion.values().unwrap();
        let props: Vec<_> = v.iter().map(|(p, x)| (p.property, *x)).collect();
        assert_eq!(
            props,
            vec![
                ("initialBondNumber", 5000.0),
                ("distanceCoefficient", 3e4),
                ("maximumDistance", 10e-9),
                ("minimumDistance", 4e-9)
            ]
        );
        for m in CohesionModel::ALL {
            assert_eq!(m.keyword().is_none(), m == CohesionModel::None);
        }
    }

    #[test]
    fn set_parameter_accepts_names_and_aliases_and_revalidates() {
        let mut s = scene("[cohesion]\nmodel = \"sjkr2\"\ncohesion_energy_density = 6e4\n").unwrap();
        s.set_parameter("young_pa", 3e7).unwrap();
        s.set_parameter("mu", 0.15).unwrap();
        s.set_parameter("cohE", 9e4).unwrap();
        s.set_parameter("wall_friction", 0.3).unwrap();
        assert_eq!(s.material.young_pa, 3e7);
        assert_eq!(s.material.friction, 0.15);
        assert_eq!(s.cohesion.cohesion_energy_density, Some(9e4));
        assert_eq!(s.wall_friction(), 0.3);
        assert!(s.set_parameter("bond_number", 10.0).unwrap_err().to_string().contains("does not use"));
        assert!(s.set_parameter("restitution", 1.5).is_err());
        assert!(s.set_parameter("colour", 1.0).unwrap_err().to_string().contains("accepted"));
        // every documented name is accepted by some model
        for (name, _, _) in PARAMETERS {
            // Known to a model = not refused as unknown or unused (the value
            // itself may be out of range for some names).
            let accepted = CohesionModel::ALL.iter().any(|m| {
                let required: String = m
                    .parameters()
                    .iter()
                    .filter(|p| p.default.is_none())
                    .map(|p| format!("{} = 1.0\n", p.name))
                    .collect();
                let mut s = scene(&format!("[cohesion]\nmodel = \"{}\"\n{required}", m.as_str())).unwrap();
                match s.set_parameter(name, 0.5) {
                    Ok(()) => true,
                    Err(e) => !(e.to_string().contains("unknown parameter") || e.to_string().contains("does not use")),
                }
            });
            assert!(accepted, "{name} is accepted by no model");
        }
        assert_eq!(parameter_unit("Young"), Some("Pa"));
        assert_eq!(parameter_unit("young_pa"), Some("Pa"));
    }

    #[test]
    fn dt_fraction_above_limit_is_refused_with_reason() {
        let e = scene("[numerics]\ndt_fraction = 0.5\n").unwrap_err().to_string();
        assert!(e.contains("max_dt_fraction"), "{e}");
    }

    #[test]
    fn min_yield_points_must_leave_a_line_and_not_exceed_the_yield_stresses() {
        for bad in ["1", "4"] {
            let e = scene(&format!("[shear]\nyield_pa = [2000.0, 1500.0, 1000.0]\nmin_yield_points = {bad}\n")).unwrap_err().to_string();
            assert!(e.contains("shear.min_yield_points") && e.contains("[2, 3]"), "{e}");
        }
        assert_eq!(scene("").unwrap().shear.required_yield_points(), 5);
        assert_eq!(scene("[shear]\nmin_yield_points = 3\n").unwrap().shear.required_yield_points(), 3);
    }

    /// Hand value: 1.5·200 µm / (0.01 m/s · 2000 · 6.873e-7 s = 13.746 µm)
    /// = 21.8 → 22 windows; 0 d → 0.
    #[test]
    fn pre_shear_min_windows_by_hand() {
        let s = scene("[shear]\ntip_speed_m_s = 0.01\npre_shear_min_travel_d = 1.5\n").unwrap().shear;
        assert_eq!(s.pre_shear_min_windows(200e-6, 2000, 6.873e-7), 22);
        let off = scene("[shear]\npre_shear_min_travel_d = 0\n").unwrap().shear;
        assert_eq!(off.pre_shear_min_windows(200e-6, 2000, 6.873e-7), 0);
        let e = scene("[shear]\npre_shear_min_travel_d = -1\n").unwrap_err().to_string();
        assert!(e.contains("shear.pre_shear_min_travel_d") && e.contains("≥ 0"), "{e}");
    }

    #[test]
    fn creep_windows_outside_two_to_max_windows_is_refused() {
        for bad in ["1", "61"] {
            let e = scene(&format!("[numerics]\nmax_windows = 60\n[compress]\ncreep_windows = {bad}\n")).unwrap_err().to_string();
            assert!(e.contains("compress.creep_windows") && e.contains("[2, max_windows = 60]"), "{e}");
        }
        assert_eq!(scene("[compress]\ncreep_windows = 2\n").unwrap().compress.creep_windows, 2);
    }

    /// Mean volume of a mass-based distribution, by hand: two classes d=1 and
    /// d=2 with equal mass: number fractions ∝ 1 and 1/8 → V̄ = (π/6)(1·1 + 1/8·8)/(9/8) = (π/6)·16/9.
    #[test]
    fn mean_volume_of_mass_based_distribution() {
        let m = Material { diameter_m: 1.0, size_ratios: vec![1.0, 2.0], mass_fractions: vec![0.5, 0.5], ..Material::default() };
        let expected = std::f64::consts::PI / 6.0 * 16.0 / 9.0;
        assert!((m.mean_particle_volume_m3() - expected).abs() < 1e-12);
    }

    #[test]
    fn relative_paths_resolve_against_the_scene_file() {
        let mut s = scene("").unwrap();
        s.source = PathBuf::from("/a/b/scene.toml");
        assert_eq!(s.resolve(Path::new("../bin/x")), PathBuf::from("/a/b/../bin/x"));
        assert_eq!(s.resolve(Path::new("liggghts")), PathBuf::from("liggghts"));
        assert_eq!(s.resolve(Path::new("/usr/bin/x")), PathBuf::from("/usr/bin/x"));
    }
}
