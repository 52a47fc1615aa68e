//! The values a stage's deck was rendered from ([`crate::deck::Plan::parameters`]),
//! typed: the native engine runs a stage by the same set points, windows
//! and rules as its deck. Only the keys the native stages read are named.

use serde::Deserialize;

/// Keys every deck shares (the planner's base context).
#[derive(Debug, Clone, Deserialize)]
pub struct Common {
    /// Time step [s].
    pub dt: f64,
    /// Steps per window.
    pub window: u64,
    /// Window means sample every this many steps.
    pub sample_every: u64,
    /// Series rows every this many steps.
    pub print_every: u64,
    /// Numerical figures every this many steps.
    pub figures_every: u64,
    /// Cap of the windows of one hold.
    pub max_windows: u64,
    /// A set point is reached when the window mean is within this fraction.
    pub setpoint_tolerance: f64,
    /// Windows a steadiness test spans.
    pub steady_windows: usize,
    pub vessel_radius: f64,
    pub vessel_height: f64,
    /// Normal-stress controller: gain [m/s], stress scale [Pa], integral time [s].
    pub gain: f64,
    pub stress_scale: f64,
    pub integral_time: f64,
    /// Write VTK files of particles and meshes every window (`numerics.dumps`).
    pub dumps: bool,
}

/// One size class of the fill.
#[derive(Debug, Clone, Deserialize)]
pub struct SizeClass {
    /// Radius [m].
    pub radius: f64,
    /// Mass fraction.
    pub fraction: f64,
}

/// The cylinder the fill inserts into.
#[derive(Debug, Clone, Deserialize)]
pub struct InsertRegion {
    pub radius: f64,
    pub bottom: f64,
    pub top: f64,
    /// Particles to insert.
    pub count: usize,
}

/// LIGGGHTS seeds of the fill.
#[derive(Debug, Clone, Deserialize)]
pub struct FillSeeds {
    pub insert: u64,
}

/// Settling until the window-mean kinetic energy is below `settle_ke` [J]
/// (at most `max_settle_windows` windows), then the split.
#[derive(Debug, Clone, Deserialize)]
pub struct Settle {
    pub settle_ke: f64,
    pub max_settle_windows: u64,
    /// How the excess is split off at the rim (`common/split.tera`).
    pub split: crate::config::scene::SplitRule,
}

/// The fill (`templates/fill.tera`).
#[derive(Debug, Clone, Deserialize)]
pub struct Fill {
    #[serde(flatten)]
    pub common: Common,
    #[serde(flatten)]
    pub settle: Settle,
    pub classes: Vec<SizeClass>,
    pub density: f64,
    pub insert: InsertRegion,
    pub seeds: FillSeeds,
    /// Settling drag terminal velocity [m/s].
    pub terminal_velocity: f64,
    pub gravity: f64,
    /// Split at the end of the fill (no conditioning).
    pub split_here: bool,
}

/// The conditioning blade's place.
#[derive(Debug, Clone, Deserialize)]
pub struct Blade {
    pub height: f64,
    pub z_low: f64,
    /// Start this far above the bed [m].
    pub gap: f64,
}

/// The conditioning (`templates/condition.tera`).
#[derive(Debug, Clone, Deserialize)]
pub struct Condition {
    #[serde(flatten)]
    pub common: Common,
    #[serde(flatten)]
    pub settle: Settle,
    pub cycles: usize,
    pub blade: Blade,
    /// Axial speed [m/s] and spin [rad/s] of the blade.
    pub axial_speed: f64,
    pub omega: f64,
}

/// A tool driven by the normal-stress controller (`common/tool.tera`).
#[derive(Debug, Clone, Deserialize)]
pub struct Tool {
    /// Atom type: 2 wall material, 3 the shear head (particle material).
    #[serde(rename = "type")]
    pub atom_type: u32,
    /// Whether the series has the tool's height (`z`).
    pub track_z: bool,
    /// Radius [m]: σ = F_z/(πR²).
    pub radius: f64,
    /// Start this far above the highest particle centre [m].
    pub gap: f64,
    /// τ = k|T_z|/R³.
    pub torque_factor: f64,
}

/// One set point of a loading sequence.
#[derive(Debug, Clone, Deserialize)]
pub struct SetPoint {
    /// Normal stress [Pa].
    pub pa: f64,
    /// The fastest the tool may move towards it [m/s].
    pub vmax: f64,
    /// The hold's window cap ([`crate::deck::Planner::loading_max_windows`]).
    pub max_windows: u64,
}

/// A quantity whose least-squares drift a hold tests (`macros.tera`, `hold`).
#[derive(Debug, Clone, Deserialize)]
pub struct Steadiness {
    /// Which window mean.
    pub q: WindowQuantity,
    /// Relative tolerance and the scale it is relative to.
    pub tol: f64,
    pub scale: Scale,
}

/// A tool's window mean, by its deck variable.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub enum WindowQuantity {
    /// The tool height (`zw`).
    #[serde(rename = "zw")]
    Height,
    /// τ (`tauw`).
    #[serde(rename = "tauw")]
    Tau,
}

/// The scale of a steadiness tolerance: a number, or the deck expression
/// `abs(v_tauw)`, the current window mean of |τ|. Any other expression is
/// refused when the parameters are read, before the stage runs.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "ScaleText")]
pub enum Scale {
    Value(f64),
    CurrentTau,
}

/// A scale as the deck context writes it.
#[derive(Deserialize)]
#[serde(untagged)]
enum ScaleText {
    Value(f64),
    Expression(String),
}

impl TryFrom<ScaleText> for Scale {
    type Error = String;

    fn try_from(s: ScaleText) -> Result<Scale, String> {
        match s {
            ScaleText::Value(v) => Ok(Scale::Value(v)),
            ScaleText::Expression(e) if e == "abs(v_tauw)" => Ok(Scale::CurrentTau),
            ScaleText::Expression(e) => Err(format!("steadiness scale `{e}` is not one the native engine reads (a number, abs(v_tauw))")),
        }
    }
}

/// The compression (`templates/compress.tera`).
#[derive(Debug, Clone, Deserialize)]
pub struct Compress {
    #[serde(flatten)]
    pub common: Common,
    pub tool: Tool,
    pub steps: Vec<SetPoint>,
    /// The piston height's drift test, over `creep_windows` windows.
    pub creep: Vec<Steadiness>,
    pub creep_windows: usize,
}

/// The pre-shear (`templates/shear_pre.tera`).
#[derive(Debug, Clone, Deserialize)]
pub struct ShearPre {
    #[serde(flatten)]
    pub common: Common,
    pub tool: Tool,
    pub pre_shear_pa: f64,
    /// The approach speed bound [m/s] and the head's spin [rad/s].
    pub vmax: f64,
    pub omega: f64,
    /// The consolidation's window cap ([`crate::deck::Planner::loading_max_windows`]).
    pub consolidate_max_windows: u64,
    pub relax_windows: usize,
    pub preshear_min_windows: u64,
    pub preshear_max_windows: u64,
    pub preshear_steady: Vec<Steadiness>,
}

/// One yield point (`templates/shear_yield.tera`).
#[derive(Debug, Clone, Deserialize)]
pub struct ShearYield {
    #[serde(flatten)]
    pub common: Common,
    pub tool: Tool,
    pub yield_pa: f64,
    pub vmax: f64,
    pub omega: f64,
    /// Steps of one yield window, of the spin-up ramp, and the window cap.
    pub peak_window: u64,
    pub ramp_steps: u64,
    pub max_peak_windows: u64,
    /// The rule the yield deck stops on and the extraction applies.
    pub rule: crate::responses::YieldRule,
}

/// One wall-friction step: normal stress, the disc's spin, the speed bound.
#[derive(Debug, Clone, Deserialize)]
pub struct SpinStep {
    pub pa: f64,
    pub omega: f64,
    pub vmax: f64,
    /// No window before this one ends the step's hold.
    #[serde(default)]
    pub min_windows: u64,
}

/// The wall friction (`templates/wallfric.tera`).
#[derive(Debug, Clone, Deserialize)]
pub struct Wallfric {
    #[serde(flatten)]
    pub common: Common,
    pub tool: Tool,
    pub consolidation_pa: f64,
    pub vmax: f64,
    /// The consolidation's window cap ([`crate::deck::Planner::loading_max_windows`]).
    pub consolidate_max_windows: u64,
    pub steps: Vec<SpinStep>,
    pub steady_tau: Vec<Steadiness>,
}

/// Read the parameters of stage `stage` as `T`.
pub fn of<T: serde::de::DeserializeOwned>(stage: &str, values: &serde_json::Value) -> Result<T, String> {
    T::deserialize(values).map_err(|e| format!("stage `{stage}`: its deck parameters lack what the native engine reads: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A steadiness test reads as typed values, and a scale the native
    /// engine does not know is refused when the parameters are read.
    #[test]
    fn steadiness_reads_typed_and_refuses_unknown_scales() {
        let s: Steadiness = serde_json::from_str(r#"{"q": "tauw", "scale": "abs(v_tauw)", "tol": 0.03}"#).unwrap();
        assert_eq!((s.q, s.scale), (WindowQuantity::Tau, Scale::CurrentTau));
        let s: Steadiness = serde_json::from_str(r#"{"q": "zw", "scale": 0.02, "tol": 1e-3}"#).unwrap();
        assert_eq!((s.q, s.scale), (WindowQuantity::Height, Scale::Value(0.02)));
        let e = serde_json::from_str::<Steadiness>(r#"{"q": "zw", "scale": "v_sigw", "tol": 1e-3}"#).unwrap_err().to_string();
        assert!(e.contains("v_sigw") && e.contains("abs(v_tauw)"), "{e}");
        assert!(serde_json::from_str::<Steadiness>(r#"{"q": "fz", "scale": 1.0, "tol": 1e-3}"#).is_err());
    }
}
