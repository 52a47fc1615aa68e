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

impl RunStatus {
    /// `ok` or `failed`, as in `responses.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Failed => "failed",
        }
    }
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

/// Achieved normal stress of a controlled stage versus its set point,
/// over the samples its response uses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetPointSummary {
    /// Stage and hold, e.g. `compress@15000`.
    pub stage: String,
    pub target_kpa: f64,
    pub mean_kpa: f64,
    pub std_kpa: f64,
    /// (mean − target)/target [-].
    pub relative_deviation: f64,
    /// |relative_deviation| above the tolerance (5 %).
    pub warning: bool,
}

/// Everything behind the responses. The per-test values are the
/// serialized results of [`crate::responses`] (steady windows, yield
/// peaks, locus fit, Mohr analysis, compressibility curve, wall fit).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Details {
    pub shear: Option<serde_json::Value>,
    pub compress: Option<serde_json::Value>,
    pub wallfric: Option<serde_json::Value>,
    /// How well every controlled stage held its normal stress.
    pub set_points: Vec<SetPointSummary>,
    /// Inertial number per rotating stage (spec §5; quasi-static below 1e-3).
    pub inertial_numbers: BTreeMap<String, f64>,
    /// Geometry scale factor and scaled dimensions [m].
    pub geometry: Option<serde_json::Value>,
    /// Time step [s], Rayleigh time [s] and their ratio.
    pub timestep: Option<serde_json::Value>,
    /// SVG figures written beside `responses.json` (relative paths).
    #[serde(default)]
    pub figures: Vec<String>,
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
    /// Wall time of this run [s]; stages reused from an earlier run add
    /// nothing to it (their own wall times stay in `stages`).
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
    /// Taken from an earlier run's finished stage (its `stage.json` matched);
    /// the wall time and throughput are that run's.
    #[serde(default)]
    pub reused: bool,
}

/// A failed stage: what LIGGGHTS said and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    pub stage: String,
    /// `error`, `lost_atoms`, `nan`, `timeout`, `interrupted`, `crash`, `no_output`, `extraction`.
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
