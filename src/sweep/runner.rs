//! How a sweep runs its points: one engine, one set of run options.

use crate::config::scene::Scene;
use crate::engine::{EngineError, RunOptions, RunOutput, Runner};
use std::path::Path;

/// Runs one design point into its own directory with
/// [`crate::pipeline::run_scene`].
#[derive(Debug, Clone)]
pub struct PointRunner {
    pub runner: Runner,
    /// Options of every point's run (`jobs`: cores one point may use).
    pub options: RunOptions,
}

impl PointRunner {
    /// `liggghts` or `native`.
    pub fn name(&self) -> &'static str {
        self.runner.as_str()
    }

    /// What `scene` would be computed from (its provenance key's inputs).
    pub fn inputs(&self, scene: &Scene) -> Result<crate::engine::identity::RunInputs, EngineError> {
        crate::pipeline::run_inputs(scene, self.runner, &self.options)
    }

    /// The cost bound of a run of `scene` [atom-steps] (1 when it cannot be planned).
    pub fn cost_bound(&self, scene: &Scene) -> f64 {
        crate::pipeline::cost_bound(scene, &self.options).unwrap_or(1.0)
    }

    /// Run `scene` into `dir` (writes `dir/responses.json`).
    pub fn run_point(&self, scene: &Scene, dir: &Path) -> Result<RunOutput, EngineError> {
        crate::pipeline::run_scene(scene, self.runner, &self.options, dir)
    }
}
