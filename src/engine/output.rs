//! `responses.json` (`docs/cli-and-files.md#responsesjson`): responses keyed
//! by canonical key, details, provenance, and the report of every stage.

use crate::deck::{ScaledGeometry, TimeStep};
use crate::responses::{Bed, CompressTest, ResponseKey, ShearTest, WallFrictionTest};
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

/// The content of `responses.json`. A run writes it with typed
/// [`Details`]; readers that need only responses, status, provenance and
/// stages read it as a [`RunRecord`], whose details stay untyped JSON (a
/// detail that was not a number, e.g. an undefined ratio, is `null` there).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunOutput<D = Details> {
    pub status: RunStatus,
    /// Canonical key → value in the key's fixed unit (kPa, -, %, °).
    pub responses: BTreeMap<ResponseKey, f64>,
    pub details: D,
    pub provenance: Provenance,
    /// One entry per stage, in plan order.
    pub stages: Vec<StageReport>,
    /// Stage failures (never turned into numbers).
    pub failures: Vec<Failure>,
    /// Non-fatal findings: set point missed, loop capped before steady, I > 1e-3, …
    pub warnings: Vec<String>,
}

/// `responses.json` as read back: details untyped.
pub type RunRecord = RunOutput<serde_json::Value>;

impl<D> RunOutput<D> {
    /// Did every requested stage succeed?
    pub fn is_complete(&self) -> bool {
        self.status == RunStatus::Ok
    }

    /// Did a stage stop because something outside stopped it (a signal)?
    /// Such a failure says nothing of the parameters: a sweep's resume runs
    /// the point again.
    pub fn was_interrupted(&self) -> bool {
        !self.is_complete() && self.failures.iter().any(|f| f.kind == FailureKind::Interrupted)
    }

    /// The MPI ranks `stage` ran on (a run written before stages had their
    /// own ran them all on `provenance.ranks`).
    pub fn stage_ranks(&self, stage: &StageReport) -> usize {
        if stage.ranks == 0 { self.provenance.ranks.max(1) } else { stage.ranks }
    }

    /// Σ wall time × ranks over the stages this run ran itself (reused
    /// ones not counted) [core-s].
    pub fn busy_core_s(&self) -> f64 {
        self.stages.iter().filter(|s| !s.reused).map(|s| s.wall_time_s * self.stage_ranks(s) as f64).sum()
    }

    /// The deepest overlap of any stage relative to d_min, and its stage
    /// (`None`: no stage wrote figures).
    pub fn worst_overlap_d(&self) -> Option<(f64, &str)> {
        self.stages
            .iter()
            .filter_map(|s| Some((s.figures.as_ref()?.max_overlap_d, s.name.as_str())))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    }
}

impl RunOutput<Details> {
    /// The same run as it reads back from `responses.json`.
    pub fn to_record(&self) -> RunRecord {
        RunOutput {
            status: self.status,
            responses: self.responses.clone(),
            details: serde_json::to_value(&self.details).unwrap_or(serde_json::Value::Null),
            provenance: self.provenance.clone(),
            stages: self.stages.clone(),
            failures: self.failures.clone(),
            warnings: self.warnings.clone(),
        }
    }
}

/// Achieved normal stress of a controlled stage versus its set point,
/// over the samples its response uses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetPointSummary {
    /// Stage and hold, e.g. `compress:15000Pa`.
    pub stage: String,
    pub target_kpa: f64,
    pub mean_kpa: f64,
    pub std_kpa: f64,
    /// (mean − target)/target [-].
    pub relative_deviation: f64,
    /// |relative_deviation| above the tolerance.
    pub warning: bool,
}

impl SetPointSummary {
    /// The summary of a set-point check, in kPa.
    pub fn of(stage: &str, c: &crate::responses::SetPointCheck) -> SetPointSummary {
        SetPointSummary {
            stage: stage.to_string(),
            target_kpa: c.target_pa / 1e3,
            mean_kpa: c.mean_pa / 1e3,
            std_kpa: c.std_pa / 1e3,
            relative_deviation: c.relative_deviation,
            warning: c.warning,
        }
    }
}

/// Everything behind the responses: the typed result of each test that
/// ran (steady windows, yield points, locus fit, Mohr analysis,
/// compressibility curve, wall fit), set points, inertial numbers,
/// geometry and time step.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Details {
    /// The prepared bed: particles, mass, conditioned bulk density.
    pub bed: Option<Bed>,
    pub shear: Option<ShearTest>,
    pub compress: Option<CompressTest>,
    pub wallfric: Option<WallFrictionTest>,
    /// How well every controlled stage held its normal stress.
    pub set_points: Vec<SetPointSummary>,
    /// Inertial number per rotating stage (quasi-static below 1e-3,
    /// `docs/ft4-procedures.md#inertial-number`).
    pub inertial_numbers: BTreeMap<String, f64>,
    /// Geometry scale factor and scaled dimensions [m].
    pub geometry: Option<ScaledGeometry>,
    /// Time step [s], Rayleigh time [s] and their ratio.
    pub timestep: Option<TimeStep>,
    /// SVG figures written beside `responses.json` (relative paths).
    pub figures: Vec<String>,
}

/// Where the numbers come from.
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
    /// Particles in the tested bed: after the split (the conditioning's,
    /// or the fill's when the bed is not conditioned).
    pub particle_count: u64,
    /// Σ atoms × steps over all stages / Σ stage loop time [1/s].
    pub atom_steps_per_s: f64,
    /// The most MPI ranks a stage ran on (each stage's are in `stages`).
    pub ranks: usize,
    /// The core budget the run had (`--jobs`, at least the widest stage);
    /// absent for a sweep's point, which shares the sweep's cores
    /// (`DIR/sweep.json` has their use).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cores: Option<usize>,
    /// Busy core-seconds of the stages it ran / (wall time × cores)
    /// (reused stages not counted); absent with `cores`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub utilisation: Option<f64>,
    pub scene: String,
    pub ft4cal_version: String,
    /// What the run was computed from (absent in runs written before
    /// provenance keys, which therefore match nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<super::identity::RunInputs>,
    /// SHA-256 of `inputs`: the run's provenance key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
}

/// The share of `cores` × `wall_s` that `busy_core_s` filled; `None`
/// without wall time.
pub fn utilisation(busy_core_s: f64, wall_s: f64, cores: usize) -> Option<f64> {
    (wall_s > 0.0).then(|| busy_core_s / (wall_s * cores.max(1) as f64))
}

/// How a stage ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StageStatus {
    Ok,
    Failed,
    /// Not run: a stage it depends on failed.
    Skipped,
}

impl StageStatus {
    /// `ok`, `failed` or `skipped`, as in `responses.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            StageStatus::Ok => "ok",
            StageStatus::Failed => "failed",
            StageStatus::Skipped => "skipped",
        }
    }
}

/// What one stage did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageReport {
    pub name: String,
    pub status: StageStatus,
    pub wall_time_s: f64,
    pub steps: u64,
    pub atoms: u64,
    /// Atom-steps per second of this stage (from the engine's loop times).
    pub atom_steps_per_s: f64,
    /// Working directory (relative to the output directory).
    pub dir: String,
    /// Taken from an earlier run's finished stage (its `stage.json` matched);
    /// the wall time and throughput are that run's.
    #[serde(default)]
    pub reused: bool,
    /// MPI ranks it ran on, as the plan gave them; 0 when read from a run
    /// written before stages had their own (all its stages ran on
    /// `provenance.ranks`: [`RunOutput::stage_ranks`]).
    #[serde(default)]
    pub ranks: usize,
    /// When it started, in seconds from the start of the run (absent for
    /// a stage reused or skipped, and in older runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub started_at_s: Option<f64>,
    /// Overlaps, speeds, kinetic energy and lost particles
    /// (`docs/ft4-procedures.md#numerical-figures`); absent when the stage
    /// did not run or wrote no figures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub figures: Option<super::figures::StageFigures>,
}

impl StageReport {
    /// The report of a stage that did not run because `dir`'s input failed.
    pub fn skipped(name: &str) -> StageReport {
        StageReport {
            name: name.to_string(),
            status: StageStatus::Skipped,
            wall_time_s: 0.0,
            steps: 0,
            atoms: 0,
            atom_steps_per_s: 0.0,
            dir: name.to_string(),
            reused: false,
            ranks: 1,
            started_at_s: None,
            figures: None,
        }
    }
}

/// Why a stage failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The engine stopped with an error message.
    Error,
    /// Particles left the domain.
    LostAtoms,
    /// A value became NaN or infinite.
    Nan,
    /// Killed after the stage time-out.
    Timeout,
    /// Stopped by a signal from outside ft4cal.
    Interrupted,
    /// Exited abnormally without an error message.
    Crash,
    /// An output the stage must write is missing.
    NoOutput,
    /// The outputs exist but a response could not be derived from them.
    Extraction,
}

impl FailureKind {
    /// The name in `responses.json` (`lost_atoms`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            FailureKind::Error => "error",
            FailureKind::LostAtoms => "lost_atoms",
            FailureKind::Nan => "nan",
            FailureKind::Timeout => "timeout",
            FailureKind::Interrupted => "interrupted",
            FailureKind::Crash => "crash",
            FailureKind::NoOutput => "no_output",
            FailureKind::Extraction => "extraction",
        }
    }
}

impl std::fmt::Display for FailureKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A failed stage: what the engine said and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    pub stage: String,
    pub kind: FailureKind,
    pub message: String,
    /// The deck line LIGGGHTS was executing, when known.
    pub deck_line: Option<String>,
    /// The log file to read.
    pub log: String,
}

impl Failure {
    /// A response that could not be derived from `stage`'s series.
    pub fn extraction(stage: &str, message: String) -> Failure {
        Failure { stage: stage.to_string(), kind: FailureKind::Extraction, message, deck_line: None, log: format!("{stage}/series.txt") }
    }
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

    /// Kinds and statuses keep the names `responses.json` has always had.
    #[test]
    fn kinds_and_statuses_serialize_as_their_names() {
        for k in [FailureKind::Error, FailureKind::LostAtoms, FailureKind::NoOutput, FailureKind::Extraction] {
            assert_eq!(serde_json::to_value(k).unwrap(), k.as_str());
        }
        for s in [StageStatus::Ok, StageStatus::Failed, StageStatus::Skipped] {
            assert_eq!(serde_json::to_value(s).unwrap(), s.as_str());
        }
    }
}
