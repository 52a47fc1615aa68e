//! The FT4 tests a scene can request and their set points (`[shear]`,
//! `[compress]`, `[wallfric]`); the procedures they drive:
//! `docs/ft4-procedures.md`.

use serde::{Deserialize, Serialize};
use super::numerics::is_true;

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

    /// Every test name, comma-separated, for messages.
    pub fn names() -> String {
        TestKind::ALL.map(|k| k.as_str()).join(", ")
    }

    /// Parse a test name, or say what is accepted.
    pub fn parse_named(s: &str) -> Result<TestKind, String> {
        TestKind::parse(s).ok_or_else(|| format!("unknown test `{}`; accepted: {}", s.trim(), TestKind::names()))
    }

    /// Every name parsed, or the message for the first unknown one.
    pub fn parse_list<S: AsRef<str>>(names: &[S]) -> Result<Vec<TestKind>, String> {
        names.iter().map(|t| TestKind::parse_named(t.as_ref())).collect()
    }
}

impl std::str::FromStr for TestKind {
    type Err = String;

    fn from_str(s: &str) -> Result<TestKind, String> {
        TestKind::parse_named(s)
    }
}

/// Shear-cell test settings (`docs/ft4-procedures.md#shear-cell`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShearTest {
    /// Pre-shear normal stress σ_pre [Pa].
    pub pre_shear_pa: f64,
    /// Yield normal stresses σ_k [Pa], each below σ_pre.
    pub yield_pa: Vec<f64>,
    /// Blade-tip speed during pre-shear [m/s] (sets I, `docs/ft4-procedures.md#inertial-number`).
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
    /// A yield point is `softened` (a peak of incipient failure, even when
    /// the deck stopped on a plateau) when its last two window means lie
    /// this many window-noise SDs, and the plateau band, below the maximum
    /// **\[decision\]** (3: 1.7 % of noisy flat plateaus pass for softened,
    /// 95 % of 6 % drops are found; `responses::yield_rule`).
    pub softening_sds: f64,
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
    /// Travel of the blades at mid-blade radius during pre-shear, in
    /// nominal particle diameters, before τ and the head height may be
    /// judged steady **\[decision\]**. A poured bed contracts under shear
    /// for about 1–1.5 d of blade-tip travel (0.6–0.9 d at mid-blade
    /// radius, 0.575 of the tip's with the default blade start) and pauses
    /// on the way; on 1 200-particle beds the drift test alone accepted such
    /// pauses (two of three seeds stopped at 0.9–1.0 d of tip travel with τ
    /// 22–29 % below the seed that went on). Past it τ wanders by
    /// ±0.1 kPa over about 0.3–0.5 d of travel (thesis centre point, 4 595
    /// particles, `validation/thesis-none/bed-size/`), so the default 3 d
    /// leaves room for the reading below after τ has stopped rising (≈ 1 d).
    /// 0 disables it.
    pub pre_shear_min_travel_d: f64,
    /// τ_pre and σ_pre are read as means over the last this-many nominal
    /// diameters of travel at mid-blade radius, with a batch-means standard
    /// error **\[decision\]**; at most `pre_shear_min_travel_d`. 0 reads them
    /// over the deck's steady windows (`numerics.steady_windows`, about
    /// 0.2 d) as before. Measured on ten seeds of the thesis centre point
    /// at 4 600 particles (`validation/thesis-none/pre-shear-reading/`):
    /// the reading scatters 0.051 kPa from seed to seed, the same runs'
    /// steady windows 0.143 kPa; a run's batch-means error (about
    /// 0.025 kPa) is a lower bound, up to 2.5× below the seed scatter. At
    /// 1 340 particles the reading does not help (0.105 against 0.040).
    #[serde(skip_serializing_if = "is_zero")]
    pub pre_shear_read_travel_d: f64,
    /// Scale every yield point's τ by τ_pre (the reading) over the τ of
    /// the steady windows the yield stages start from, as Jenike-type
    /// testers scale each shear to failure by its own pre-shear
    /// **\[decision\]**, default on. All yield stages here start from one
    /// pre-shear restart, so its momentary τ (the wander's phase at the
    /// end) shifts every yield point alike. Measured on the thesis-none
    /// study at 4 600 particles (`validation/thesis-none/pre-shear-reading/`):
    /// the slope's seed SD over five centre points 0.052 → 0.027 (0.042 →
    /// 0.030 on five more), the residual SD of a fit to the 16 factorial
    /// runs 0.034 → 0.017 (of the 21-run fit 0.042 → 0.028), the friction
    /// effect on the slope +0.024 ± 0.013 → +0.028 ± 0.007; the intercept
    /// unchanged (0.029 → 0.027); at 1 340 particles no change (0.051 →
    /// 0.052). Without a reading (`pre_shear_read_travel_d` = 0) τ_pre is
    /// the steady windows' τ and the yields are not scaled (`yield_scale`
    /// null). Left out of the serialized scene while `true`.
    #[serde(skip_serializing_if = "is_true")]
    pub normalise_yields: bool,
    /// Pre-shear reaches critical state only when the head height is steady
    /// too: the least-squares drift of its window means over the steady
    /// windows below this fraction of the vessel height **\[decision\]**.
    pub height_tolerance: f64,
    /// How the head torque T becomes the shear stress τ on its shear plane.
    pub torque_convention: TorqueConvention,
}

/// How a torque T on a head of radius R becomes τ
/// (`docs/ft4-procedures.md#conversions`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TorqueConvention {
    /// τ uniform over the head: τ = 3|T|/(2πR³) **\[decision\]**, the
    /// stress a yielding (rigid-plastic) bed carries at every radius and
    /// the convention of ring shear testers.
    Uniform,
    /// τ linear in the radius, read at the rim: τ = 2|T|/(πR³) = 4/3 of
    /// the uniform value (elastic torsion).
    Linear,
}

impl TorqueConvention {
    /// k of τ = k·|T|/R³.
    pub fn factor(self) -> f64 {
        match self {
            TorqueConvention::Uniform => crate::responses::UNIFORM_TORQUE_FACTOR,
            TorqueConvention::Linear => crate::responses::LINEAR_TORQUE_FACTOR,
        }
    }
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
    /// steady test may pass: ⌈travel·d / (v_mid·window·dt)⌉ for the minimum
    /// travel `pre_shear_min_travel_d`·d at mid-blade radius, where the
    /// blades (from `inner_fraction`·R to R) move at v_mid = v·(1 + inner_fraction)/2
    /// for the tip speed v.
    pub fn pre_shear_min_windows(&self, diameter_m: f64, window_steps: usize, dt_s: f64, inner_fraction: f64) -> usize {
        travel_windows(self.pre_shear_min_travel_d * diameter_m, self.mid_blade_speed_m_s(inner_fraction), window_steps, dt_s)
    }

    /// Pre-shear speed at mid-blade radius, v·(1 + inner_fraction)/2, for
    /// blades from `inner_fraction`·R to R at tip speed v [m/s].
    pub fn mid_blade_speed_m_s(&self, inner_fraction: f64) -> f64 {
        self.tip_speed_m_s * 0.5 * (1.0 + inner_fraction)
    }

    /// Duration of the pre-shear reading, `pre_shear_read_travel_d`·d at
    /// mid-blade radius [s]; `None` when it is 0 (read over the steady windows).
    pub fn pre_shear_read_s(&self, diameter_m: f64, inner_fraction: f64) -> Option<f64> {
        (self.pre_shear_read_travel_d > 0.0).then(|| self.pre_shear_read_travel_d * diameter_m / self.mid_blade_speed_m_s(inner_fraction))
    }

    /// The pre-shear loop's window cap: twice `max_windows`, or the minimum
    /// travel's windows and `max_windows` more for τ and the height to
    /// settle, whichever is larger.
    pub fn pre_shear_max_windows(min_windows: usize, max_windows: usize) -> usize {
        (2 * max_windows).max(min_windows + max_windows)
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
            softening_sds: 3.0,
            relax_windows: 1,
            scale_tip_speed: false,
            min_yield_points: None,
            pre_shear_min_travel_d: 3.0,
            pre_shear_read_travel_d: 1.5,
            normalise_yields: true,
            height_tolerance: 2e-3,
            torque_convention: TorqueConvention::Uniform,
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

/// Compressibility test settings (`docs/ft4-procedures.md#compressibility`).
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
    /// Where the bed's initial height (zero travel) is taken.
    pub initial_height: InitialHeight,
    /// With `initial_height = "contact"`: the piston has met the split
    /// surface when σ first reaches this fraction of the first step
    /// **\[decision\]**. 0.1: on cohesionless beds 0.5 is quieter (the
    /// thesis-none sweep's residual SD 0.068 against 0.121,
    /// `validation/thesis-none/compress-zero/`), but on cohesive beds the
    /// travel between 0.1 and 0.5 of the first step is the bed's collapse
    /// (the SJKR2 standard preset 9.54 % → 7.08 %), which the FT4 counts.
    pub contact_fraction: f64,
}

/// Where compressibility counts travel from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialHeight {
    /// The piston height where it meets the split surface (σ first reaches
    /// `contact_fraction` of the first step) **\[decision\]**: the gaps a
    /// surface a few grains deep leaves below the rim do not count as
    /// compression.
    Contact,
    /// The vessel rim (the split height).
    Rim,
}

impl Default for CompressTest {
    fn default() -> Self {
        CompressTest {
            steps_pa: vec![500.0, 1000.0, 2000.0, 4000.0, 6000.0, 8000.0, 10000.0, 12000.0, 15000.0],
            creep_tolerance: 1e-3,
            creep_windows: 3,
            initial_height: InitialHeight::Contact,
            contact_fraction: 0.1,
        }
    }
}

/// Wall-friction test settings (`docs/ft4-procedures.md#wall-friction`).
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
    /// Rim travel the first step turns, in particle diameters, before its
    /// steady test may pass. The first step shears the consolidated bed
    /// from rest and τ climbs for most of a diameter of rim travel: on the
    /// smoke bed it was still rising by up to 40 % when five windows (0.34
    /// d) first read steady, so the value depended on when the test
    /// happened to pass (`docs/ft4-procedures.md#wall-friction`). 0: off,
    /// as before (the thesis-none study keeps it off, so its points stay
    /// comparable).
    #[serde(skip_serializing_if = "is_zero")]
    pub min_travel_d: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// Whole windows of `window_steps` steps of `dt_s` [s] a tool at
/// `speed_m_s` needs to travel `travel_m`: ⌈travel / (v·window·dt)⌉.
fn travel_windows(travel_m: f64, speed_m_s: f64, window_steps: usize, dt_s: f64) -> usize {
    (travel_m / (speed_m_s * window_steps as f64 * dt_s)).ceil() as usize
}

impl WallfricTest {
    /// Windows of `window_steps` steps of `dt_s` the first step turns
    /// before its steady test may pass: ⌈travel·d / (v_rim·window·dt)⌉ for
    /// the travel `min_travel_d`·d at the first step's rim speed, which is
    /// `tip_speed_m_s` whether or not the steps are scaled.
    pub fn first_step_min_windows(&self, diameter_m: f64, window_steps: usize, dt_s: f64) -> usize {
        travel_windows(self.min_travel_d * diameter_m, self.tip_speed_m_s, window_steps, dt_s)
    }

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
            min_travel_d: 1.0,
        }
    }
}


/// How the bed is cut level with the rim after conditioning (the FT4's
/// split of its split vessel).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SplitRule {
    /// Remove every particle that reaches above the rim (centre + radius >
    /// rim): the surface is level with or just below the rim, as a blade
    /// drawn along the rim leaves it **\[decision\]**.
    Top,
    /// Remove the particles whose centre is above the rim: particles up to
    /// a radius proud of the rim remain (the trim of earlier versions).
    Centre,
}

/// The FT4 conditioning cycle before every test
/// (`docs/ft4-procedures.md#conditioning-and-split`): a two-bladed twisted
/// blade traverses the bed down and up along a helix, then the excess
/// above the rim is split off. Geometry as fractions of the vessel, so it
/// scales with it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Conditioning {
    /// Conditioning cycles (one down and one up traverse each); 0: none,
    /// the settled fill is split at once.
    pub cycles: usize,
    /// Blade tip speed [m/s].
    pub tip_speed_m_s: f64,
    /// Helix angle of the blade tip's path [°]: axial speed = tip speed · tan(angle).
    pub helix_angle_deg: f64,
    /// Blade diameter / vessel diameter (FT4: 23.5 mm blade in the 25 mm vessel).
    pub blade_diameter_fraction: f64,
    /// Axial height of each blade / blade diameter **\[decision\]**.
    pub blade_height_fraction: f64,
    /// Angle of the blade surface to the horizontal at the tip [°]; the
    /// blades are constant-pitch helicoids, steeper towards the hub **\[decision\]**.
    pub blade_tip_angle_deg: f64,
    /// Radius where the blades start / blade radius (the shaft).
    pub hub_fraction: f64,
    /// Lowest blade bottom above the vessel floor / vessel height **\[decision\]**.
    pub bottom_clearance_fraction: f64,
    /// How the excess is split off at the rim.
    pub split: SplitRule,
}

impl Default for Conditioning {
    fn default() -> Self {
        Conditioning {
            cycles: 1,
            tip_speed_m_s: 0.06,
            helix_angle_deg: 5.0,
            blade_diameter_fraction: 23.5 / 25.0,
            blade_height_fraction: 0.2,
            blade_tip_angle_deg: 45.0,
            hub_fraction: 0.1,
            bottom_clearance_fraction: 0.1,
            split: SplitRule::Top,
        }
    }
}

impl Conditioning {
    /// Axial speed of the blade [m/s] = tip speed · tan(helix angle).
    pub fn axial_speed_m_s(&self) -> f64 {
        self.tip_speed_m_s * self.helix_angle_deg.to_radians().tan()
    }
}
