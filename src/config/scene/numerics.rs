//! Numerical settings (`[numerics]`), the unscaled FT4 geometry
//! (`[geometry]`) and where the engines are (`[engine]`).
//!
//! Windows, steadiness and the normal-stress controller:
//! `docs/ft4-procedures.md#windows-and-hold-loops`.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// MPI ranks per stage (`numerics.ranks`, `--ranks`).
///
/// `Fixed(n)`: every stage on n ranks. `Auto`: each stage's ranks are
/// planned from the run's stage graph and cost bounds within the core
/// budget (`--jobs`): a stage gets more than one rank only where cores would
/// otherwise idle and the plan's makespan gets shorter
/// ([`crate::engine::critical_path`]). Either way the ranks come from the
/// plan alone, never from timing, so the same command gives the same decks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(try_from = "RanksRepr", into = "RanksRepr")]
pub enum Ranks {
    Fixed(usize),
    #[default]
    Auto,
}

/// How [`Ranks`] reads and writes: a count or `"auto"`.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum RanksRepr {
    Count(usize),
    Name(String),
}

impl TryFrom<RanksRepr> for Ranks {
    type Error = String;
    fn try_from(r: RanksRepr) -> Result<Ranks, String> {
        match r {
            RanksRepr::Count(n) => Ok(Ranks::Fixed(n)),
            RanksRepr::Name(s) => s.parse().map_err(|e| format!("numerics.ranks: {e}")),
        }
    }
}

impl From<Ranks> for RanksRepr {
    fn from(r: Ranks) -> RanksRepr {
        match r {
            Ranks::Fixed(n) => RanksRepr::Count(n),
            Ranks::Auto => RanksRepr::Name("auto".into()),
        }
    }
}

impl std::str::FromStr for Ranks {
    type Err = String;
    /// `auto` or a count from 1 to [`Ranks::MAX`].
    fn from_str(s: &str) -> Result<Ranks, String> {
        match s.trim() {
            "auto" => Ok(Ranks::Auto),
            t => t.parse::<usize>().ok().map(Ranks::Fixed).filter(|r| r.check().is_ok()).ok_or_else(|| format!("`{s}`: {}", Ranks::ACCEPTED)),
        }
    }
}

impl std::fmt::Display for Ranks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Ranks::Fixed(n) => write!(f, "{n}"),
            Ranks::Auto => f.write_str("auto"),
        }
    }
}

impl Ranks {
    /// The most ranks a stage may be given a fixed count of.
    pub const MAX: usize = 1024;
    /// What a rank setting may be.
    pub const ACCEPTED: &'static str = "accepted are a rank count from 1 to 1024, or `auto`";

    /// A fixed count must be in 1..=[`Ranks::MAX`].
    pub fn check(self) -> Result<(), String> {
        match self {
            Ranks::Fixed(n) if !(1..=Ranks::MAX).contains(&n) => Err(format!("{n}: {}", Ranks::ACCEPTED)),
            _ => Ok(()),
        }
    }

    /// The ranks of the smallest stage: n for `Fixed(n)`, 1 for `Auto`
    /// (what `--jobs` defaults to).
    pub fn least(self) -> usize {
        match self {
            Ranks::Fixed(n) => n.max(1),
            Ranks::Auto => 1,
        }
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
    /// Refuse a time step above this fraction of the Rayleigh time
    /// (default: the smallest accurate limit measured,
    /// [`crate::deck::limits::default_max_fraction`], 0.3).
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
    /// A hold that loads the bed from where the tool stands (the compression
    /// steps, the consolidations of the shear cell and the wall-friction
    /// test) may also run the windows its tool needs to travel this fraction
    /// of the vessel height at its quasi-static speed bound, beyond
    /// `max_windows` **\[decision\]**: a loose, cohesive bed that collapses
    /// under the tool is still being loaded, not creeping (0: the cap is
    /// `max_windows`).
    pub loading_travel_fraction: f64,
    /// Largest number of windows of the fill's settling loop.
    pub max_settle_windows: usize,
    /// Terminal velocity of the settling drag F = -m (g/v_t) v [m/s] (`docs/ft4-procedures.md#fill`: 0.1).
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
    /// MPI ranks per stage: a count, or `"auto"` (the default): planned per
    /// stage from the run's cost bounds within `--jobs`
    /// ([`crate::engine::critical_path`]). The command line may override.
    pub ranks: Ranks,
    /// Write dump files of every stage (off by default).
    pub dumps: bool,
    /// Warn when a stage's deepest overlap exceeds this fraction of the
    /// smallest particle diameter **\[decision\]** (1 %: Hertz contacts
    /// stay in their small-strain range, and a time step that lets a
    /// contact close this far in a step is near its limit).
    pub overlap_warning_d: f64,
    /// Time step per stage kind, as a fraction of the Rayleigh time,
    /// instead of `dt_fraction` (keys: the [`STAGE_KINDS`]; e.g.
    /// `{ compress = 0.3 }`). `ft4cal stability` sweeps it; every value is
    /// held to `max_dt_fraction` like `dt_fraction`.
    pub stage_dt_fraction: std::collections::BTreeMap<String, f64>,
    /// Refuse a stage whose time step is above the stable limit measured
    /// for its kind (`crate::deck::limits`), scaled to the scene's
    /// stiffness and stress. `ft4cal stability` turns it off to go beyond.
    pub check_dt_limits: bool,
}

/// The stage kinds a time step can be set for (`numerics.stage_dt_fraction`).
pub const STAGE_KINDS: [&str; 6] = ["fill", "condition", "shear_pre", "shear_yield", "compress", "wallfric"];

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            preset: Preset::Smoke,
            particles: None,
            dt_fraction: 0.2,
            max_dt_fraction: crate::deck::limits::default_max_fraction(),
            overfill: 1.2,
            packing_fraction: 0.5,
            skin_fraction: 0.5,
            settle_ke_fraction: 1e-3,
            window_steps: 2000,
            steady_tolerance: 0.03,
            steady_windows: 5,
            setpoint_tolerance: 0.02,
            max_windows: 30,
            loading_travel_fraction: 0.5,
            max_settle_windows: 80,
            terminal_velocity_m_s: 0.1,
            controller_gain_m_s: 0.05,
            controller_stress_scale_pa: 3000.0,
            controller_integral_windows: 0.5,
            approach_speed_m_s: 0.05,
            stage_timeout_s: 1800.0,
            ranks: Ranks::Auto,
            dumps: false,
            overlap_warning_d: 0.01,
            stage_dt_fraction: Default::default(),
            check_dt_limits: true,
        }
    }
}

impl Numerics {
    /// Target particle count (explicit or from the preset).
    pub fn target_particles(&self) -> usize {
        self.particles.unwrap_or_else(|| self.preset.particles())
    }

    /// The time-step fraction of stage kind `kind` (`stage_dt_fraction`, else `dt_fraction`).
    pub fn dt_fraction_of(&self, kind: &str) -> f64 {
        self.stage_dt_fraction.get(kind).copied().unwrap_or(self.dt_fraction)
    }
}

/// Geometry of the FT4 25 mm / 10 mL set-up before scaling (`docs/ft4-procedures.md#geometry-and-scaling`).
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
    /// `true` (default): a scene with SJKR2, the stock model that Debian's
    /// LIGGGHTS runs only on its generic path, runs on the plugin driver
    /// when one is found and `liggghts` is left at its default. The
    /// driver's fused kernel gives the same forces bit for bit (tested in
    /// tests/integration/plugins.rs) for 0.73 of stock's CPU time on the
    /// bulk deck **\[decision\]**. `false`: stock `liggghts` always. Left out
    /// of the scene's serialized form while `true`, so scenes keep their
    /// provenance keys.
    #[serde(skip_serializing_if = "is_true")]
    pub stock_models_on_driver: bool,
}

pub(super) fn is_true(b: &bool) -> bool {
    *b
}

impl Default for EnginePaths {
    fn default() -> Self {
        EnginePaths { liggghts: "liggghts".into(), driver: None, mpirun: "mpirun".into(), stock_models_on_driver: true }
    }
}

