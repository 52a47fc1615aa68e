//! The engines a sweep can use for its points.

use crate::config::scene::Scene;
use crate::engine::{EngineError, RunOptions, RunOutput};
use std::path::Path;

/// Runs one design point into its own directory and returns what it wrote
/// to `responses.json` there.
pub trait PointRunner: Sync {
    fn name(&self) -> &str;
    fn run_point(&self, scene: &Scene, dir: &Path) -> Result<RunOutput, EngineError>;
}

/// Debian's LIGGGHTS through [`crate::engine::liggghts::run_scene`].
pub struct LiggghtsRunner {
    pub options: RunOptions,
}

impl PointRunner for LiggghtsRunner {
    fn name(&self) -> &str {
        "liggghts"
    }

    fn run_point(&self, scene: &Scene, dir: &Path) -> Result<RunOutput, EngineError> {
        crate::engine::liggghts::run_scene(scene, &self.options, dir)
    }
}
