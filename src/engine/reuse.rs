//! Reusing finished stages: every stage that finishes and passes its
//! checks leaves `stage.json` (written atomically): its [`StageKey`] (deck
//! and mesh hashes, the program and its engine libraries by content, ranks),
//! its wall time and the SHA-256 of the
//! outputs later work reads ([`Stage::outputs`]). A later run into the
//! same folder reuses the stage when the key is the same, the outputs still
//! hash the same and still pass the engine's checks.

use super::{Engine, EngineError, StageOutcome};
use crate::deck::Stage;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// File name of a stage's [`StageStamp`].
pub const STAGE_STAMP: &str = "stage.json";

/// What a stage is run with: a finished stage is reused only when all of
/// it is unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageKey {
    pub deck_sha256: String,
    /// SHA-256 of every mesh the stage's deck reads ([`Stage::meshes`]; a
    /// deck names its mesh files only).
    pub meshes_sha256: Vec<String>,
    pub program: PathBuf,
    /// The program and its engine libraries by content: a rebuilt plugin
    /// driver or library reruns the stage (a stamp written before this was
    /// recorded does not parse, so its stage reruns too).
    #[serde(flatten)]
    pub identity: super::identity::ProgramIdentity,
    pub ranks: usize,
}

/// `stage.json`: the key of a finished stage that passed its checks, its
/// wall time and the [`output_hashes`] a reuse checks again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct StageStamp {
    #[serde(flatten)]
    key: StageKey,
    wall_s: f64,
    outputs: BTreeMap<String, String>,
}

/// SHA-256 of the outputs of a finished stage; `None` when one cannot be read.
fn output_hashes(stage: &Stage, dir: &Path) -> Option<BTreeMap<String, String>> {
    stage
        .outputs()
        .map(|f| Some((f.to_string(), crate::util::sha256_hex(&std::fs::read(dir.join(f)).ok()?))))
        .collect()
}

/// The earlier run of `stage` in `dir`, if its stamp has `key` and its
/// outputs still hash and check as they did; a stamp over damaged outputs
/// is not trusted: the stage runs again.
pub fn reuse(engine: &dyn Engine, stage: &Stage, dir: &Path, key: &StageKey) -> Option<StageOutcome> {
    let text = std::fs::read_to_string(dir.join(STAGE_STAMP)).ok()?;
    let old: StageStamp = serde_json::from_str(&text).ok()?;
    if &old.key != key || output_hashes(stage, dir).as_ref() != Some(&old.outputs) {
        return None;
    }
    let mut o = engine.read_finished(stage, dir, old.wall_s);
    o.report.reused = true;
    o.is_ok().then_some(o)
}

/// Remove a stamp before its stage runs again: a stale stamp must not
/// vouch for outputs the new run overwrites.
pub fn forget(dir: &Path) -> Result<(), EngineError> {
    match std::fs::remove_file(dir.join(STAGE_STAMP)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(EngineError::io(dir, e)),
        _ => Ok(()),
    }
}

/// Stamp a stage that finished and passed its checks in `wall_s`.
pub fn stamp(stage: &Stage, dir: &Path, key: &StageKey, wall_s: f64) -> Result<(), EngineError> {
    let outputs = output_hashes(stage, dir).unwrap_or_default();
    let stamp = StageStamp { key: key.clone(), wall_s, outputs };
    let p = dir.join(STAGE_STAMP);
    let json = serde_json::to_string_pretty(&stamp).expect("stamp serializes");
    crate::util::write_atomic(&p, json.as_bytes()).map_err(|e| EngineError::io(&p, e))
}
