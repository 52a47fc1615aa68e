//! The LIGGGHTS runner.

use super::{EngineError, RunOptions, RunOutput};
use crate::config::scene::Scene;
use std::path::Path;

/// Run every requested stage of `scene` with LIGGGHTS in `out_dir` (one
/// working directory per stage) and write `out_dir/responses.json`
/// atomically. See the module docs of [`crate::engine`] for failure semantics.
pub fn run_scene(scene: &Scene, opts: &RunOptions, out_dir: &Path) -> Result<RunOutput, EngineError> {
    let _ = (scene, opts, out_dir);
    Err(EngineError::Unsupported("run_scene is being implemented".into()))
}
