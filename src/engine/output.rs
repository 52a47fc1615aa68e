//! `responses.json` (spec §9): responses keyed by canonical key, details,
//! provenance, and the report of every stage.

use crate::responses::ResponseKey;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Overall outcome of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// Every requested stage ran and every requested response was extracted.
    Ok,
    /// At least one stage failed; see `failures`.
    Failed,
}

/// The content of `responses.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunOutput {
    pub status: RunStatus,
    /// Canonical key → value in the key's fixed unit (kPa, -, %, °).
    pub responses: BTreeMap<ResponseKey, f64>,
    pub details: Details,
    pub provenance: Provenance,
    /// One entry per stage, in the order they were started.
    pub stages: Vec<StageReport>,
    /// Stage failures (never turned into numbers).
    pub failures: Vec<Failure>,
    /// Non-fatal findings: set point missed by > 5 %, loop capped before steady, I > 1e-3, …
    pub warnings: Vec<String>,
}

impl RunOutput {
    /// Did every requested stage succeed?
    pub fn is_complete(&self) -> bool {
        self.status == RunStatus::Ok
    }
}

/// Achieved normal stress of a controlled stage versus its set point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetPoint {
    /// Set point [kPa].
    pub target_kpa: f64,
    /// Mean achieved over the evaluation window [kPa].
    pub mean_kpa: f64,
    /// Standard deviation over the window [kPa].
    pub std_kpa: f64,
    /// (mean − target)/target [-].
    pub relative_error: f64,
}

/// One (σ, τ) point: a yield point or a wall-friction point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StressPoint {
    /// Normal stress achieved [kPa] (with its set point).
    pub sigma: SetPoint,
    /// Shear stress [kPa] (peak for yield points, steady mean for wall friction).
    pub tau_kpa: f64,
}

/// Shear-cell details.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShearDetails {
    /// Pre-shear normal stress held.
    pub pre_shear_sigma: SetPoint,
    /// Steady pre-shear τ [kPa].
    pub pre_shear_tau_kpa: f64,
    /// Whether the steadiness criterion was met (else the last window).
    pub pre_shear_steady: bool,
    pub yield_points: Vec<StressPoint>,
    /// Yield locus τ = slope·σ + intercept.
    pub yield_slope: Option<f64>,
    pub yield_intercept_kpa: Option<f64>,
    /// Mohr analysis (major principal stress, unconfined yield strength,
    /// ffc, angle of internal friction), when the locus allows it.
    pub mohr: Option<serde_json::Value>,
    /// Inertial number of the pre-shear (spec §5).
    pub inertial_number: f64,
}

/// One compressibility step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompressPoint {
    pub sigma: SetPoint,
    /// Piston travel / initial bed height [%].
    pub compressibility_pct: f64,
}

/// Compressibility details.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompressDetails {
    /// Initial bed height [m] (vessel rim after the trim).
    pub initial_height_m: f64,
    pub curve: Vec<CompressPoint>,
}

/// Wall-friction details.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallfricDetails {
    pub points: Vec<StressPoint>,
    /// Slope of the τ–σ fit [-].
    pub slope: f64,
    pub intercept_kpa: f64,
    /// atan(slope) [°].
    pub angle_deg: f64,
}

/// Everything behind the responses.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Details {
    pub shear: Option<ShearDetails>,
    pub compress: Option<CompressDetails>,
    pub wallfric: Option<WallfricDetails>,
    /// Geometry scale factor s and the scaled dimensions [m].
    pub geometry: Option<serde_json::Value>,
    /// Time step [s] and its fraction of the Rayleigh time.
    pub timestep_s: f64,
    pub rayleigh_time_s: f64,
}

/// Where the numbers come from (spec §9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// `liggghts` or `native`.
    pub engine: String,
    /// Engine version string, e.g. `LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, …)`.
    pub version: String,
    /// Program that ran the decks (`liggghts` or the plugin driver).
    pub executable: String,
    /// SHA-256 over all decks and meshes, in manifest order.
    pub deck_hash: String,
    pub seed: u64,
    /// Wall time of the whole run [s].
    pub wall_time_s: f64,
    /// Particles in the vessel after the fill.
    pub particle_count: u64,
    /// Σ atoms × steps over all stages / Σ stage wall time [1/s].
    pub atom_steps_per_s: f64,
    pub ranks: usize,
    pub scene: String,
    pub ft4cal_version: String,
}

/// What one stage did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageReport {
    pub name: String,
    /// `ok`, `failed` or `skipped` (a stage it depends on failed).
    pub status: String,
    pub wall_time_s: f64,
    pub steps: u64,
    pub atoms: u64,
    /// Atom-steps per second of this stage (from LIGGGHTS loop times).
    pub atom_steps_per_s: f64,
    /// Working directory (relative to the output directory).
    pub dir: String,
}

/// A failed stage: what LIGGGHTS said and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    pub stage: String,
    /// `error`, `lost_atoms`, `nan`, `timeout`, `crash`, `no_output`, `extraction`.
    pub kind: String,
    pub message: String,
    /// The deck line LIGGGHTS was executing, when known.
    pub deck_line: Option<String>,
    /// The log file to read.
    pub log: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn responses_serialize_under_canonical_keys() {
        let mut r = BTreeMap::new();
        r.insert(ResponseKey::PreShearStress, 1.6);
        let j = serde_json::to_value(&r).unwrap();
        assert_eq!(j["pre_shear_stress"], 1.6);
    }
}
