//! Engines: run the stages of a plan and hand back typed stage outcomes.
//!
//! An engine knows nothing of the FT4 tests: it runs a [`Stage`] in its
//! own folder and reports a [`StageOutcome`] — how it ended
//! ([`StageStatus`], and a [`Failure`] of a [`FailureKind`] with the
//! engine's message and the deck line), its series table, wall time and
//! atom-steps. The FT4 tests ([`crate::ft4`]) turn outcomes into
//! responses; [`crate::pipeline::run_scene`] ties the two together.
//!
//! [`schedule::run_stages`] runs a plan's stages in dependency order on
//! any [`Engine`], side by side within a core budget, critical path first,
//! each on the ranks the plan gave it ([`critical_path`]), and reuses a
//! stage that finished earlier with the same inputs ([`reuse`]).
//!
//! Adding an engine: one file implementing [`Engine`] and one line in
//! [`Runner::engine`].

pub mod figures;
pub mod identity;
pub mod liggghts;
pub mod native;
pub mod output;
pub mod process;
pub mod critical_path;
pub mod reuse;
pub mod schedule;
pub mod stage_files;

pub use figures::StageFigures;
pub use output::{
    Details, Failure, FailureKind, Provenance, RunOutput, RunRecord, RunStatus, SetPointSummary, StageReport, StageStatus,
};

use crate::config::scene::{Ranks, Scene, TestKind};
use crate::deck::{Plan, Stage};
use crate::parse::Table;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Which engine simulates a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Runner {
    /// Debian's LIGGGHTS (with the ft4cal plugin driver for plugin models).
    Liggghts,
    /// The native Rust DEM (cohesion models none and sjkr2).
    Native,
}

impl Runner {
    /// The engine that runs `plan` (a scene's decks), each stage on its
    /// own MPI ranks.
    pub fn engine(self, scene: &Scene, plan: &Plan) -> Result<Box<dyn Engine>, EngineError> {
        match self {
            Runner::Liggghts => Ok(Box::new(liggghts::Liggghts::new(scene, plan.manifest.needs_plugin, plan.manifest.ranks)?)),
            Runner::Native => Ok(Box::new(native::Native::new(scene, plan)?)),
        }
    }

    /// `liggghts` or `native`.
    pub fn as_str(self) -> &'static str {
        match self {
            Runner::Liggghts => "liggghts",
            Runner::Native => "native",
        }
    }
}

/// Runs the stages of a plan.
pub trait Engine: Sync {
    /// `liggghts` or `native` (provenance).
    fn name(&self) -> &'static str;
    /// The program that runs the stages (provenance; part of the reuse key).
    fn program(&self) -> &Path;
    /// The most MPI ranks a stage runs on (each [`Stage`] has its own).
    fn ranks(&self) -> usize;
    /// Write what the engine reads for the plan (decks, meshes, manifest).
    fn prepare(&self, plan: &Plan, out_dir: &Path) -> Result<(), EngineError>;
    /// Start `stage` in its folder `dir`; it is killed after `timeout`.
    fn start(&self, stage: &Stage, dir: &Path, timeout: Duration) -> Result<Box<dyn RunningStage>, EngineError>;
    /// Read the outputs a stage left in `dir` after an earlier run that
    /// took `wall_s`, as if it had just ended normally (for reuse).
    fn read_finished(&self, stage: &Stage, dir: &Path, wall_s: f64) -> StageOutcome;
}

/// A stage that is running.
pub trait RunningStage: Send {
    /// Non-blocking: the outcome once the stage has ended (or was killed
    /// for its time-out).
    fn poll(&mut self) -> Result<Option<StageOutcome>, EngineError>;
}

/// What a stage left behind, checked.
#[derive(Debug, Clone)]
pub struct StageOutcome {
    pub report: StageReport,
    /// Why it failed; `None` for a stage that ran and passed its checks.
    pub failure: Option<Failure>,
    /// Its series table (`docs/ft4-procedures.md#stage-outputs`), when it could be read.
    pub series: Option<Table>,
    /// Non-fatal findings, e.g. a loop that hit its window cap.
    pub warnings: Vec<String>,
    /// Labels of the deck's hold loops that reached their window cap
    /// before their criterion (`FT4CAL capped <label>`).
    pub capped_loops: Vec<String>,
    /// The engine's version banner, when it printed one.
    pub version: Option<String>,
    /// Wall time of the simulation loops [s] (throughput is atom-steps over it).
    pub loop_wall_s: f64,
}

impl StageOutcome {
    /// Did the stage run and pass its checks?
    pub fn is_ok(&self) -> bool {
        self.failure.is_none() && self.report.status == StageStatus::Ok
    }

    /// A stage that did not run because the one it starts from failed.
    pub fn skipped(name: &str) -> StageOutcome {
        StageOutcome {
            report: StageReport::skipped(name),
            failure: None,
            series: None,
            warnings: Vec::new(),
            capped_loops: Vec::new(),
            version: None,
            loop_wall_s: 0.0,
        }
    }
}

/// Options of one run that are not part of the scene.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Tests to run; `None` = the scene's `tests`.
    pub tests: Option<Vec<TestKind>>,
    /// MPI ranks per stage; `None` = the scene's `numerics.ranks`.
    pub ranks: Option<Ranks>,
    /// CPU cores the run may keep busy: stages whose inputs are ready run
    /// side by side, as many as their ranks fit in, on the plan's critical
    /// path first ([`critical_path`]). Default: 1.
    pub jobs: usize,
    /// Wall-clock limit per stage [s]; `None` = the scene's `numerics.stage_timeout_s`.
    pub stage_timeout_s: Option<f64>,
    /// Reuse a stage that finished and passed its checks in an earlier run
    /// into the same directory with the same deck, program and ranks (and
    /// whose input stage was reused too); `false` runs every stage again.
    pub reuse_stages: bool,
    /// Show the stages' progress on stderr (a bar on a terminal, lines
    /// without one); `Quiet` inside a sweep, which shows its points.
    pub progress: crate::progress::ProgressMode,
    /// Cores shared with other runs side by side (a sweep's points); `None`:
    /// the run has `jobs` cores of its own. The plan's ranks come from
    /// `jobs` either way, never from this.
    pub cores: Option<std::sync::Arc<schedule::CoreBudget>>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions { tests: None, ranks: None, jobs: 1, stage_timeout_s: None, reuse_stages: true, progress: crate::progress::ProgressMode::Quiet, cores: None }
    }
}

impl RunOptions {
    /// How `scene`'s stages choose their ranks: the options', else the scene's.
    pub fn ranks_for(&self, scene: &Scene) -> Ranks {
        self.ranks.unwrap_or(scene.numerics.ranks)
    }

    /// The plan of `scene` under these options for LIGGGHTS ([`RunOptions::plan_for`]).
    pub fn plan(&self, scene: &Scene) -> Result<Plan, crate::deck::DeckError> {
        self.plan_for(scene, Runner::Liggghts)
    }

    /// The plan of `scene` under these options for `runner`: its tests,
    /// each stage on the ranks planned within `jobs`. Under `auto`, a
    /// LIGGGHTS stage gets one rank when no MPI launcher is found (the plan
    /// may widen only what can start); a native stage's ranks are threads
    /// and need no launcher.
    pub fn plan_for(&self, scene: &Scene, runner: Runner) -> Result<Plan, crate::deck::DeckError> {
        let ranks = match self.ranks_for(scene) {
            Ranks::Auto if self.jobs > 1 && runner == Runner::Liggghts && !liggghts::can_run_ranks(scene) => Ranks::Fixed(1),
            r => r,
        };
        crate::ft4::plan(scene, self.tests.as_deref(), ranks, self.jobs)
    }
}

/// Why a run could not be carried out at all.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// Deck generation refused the scene (e.g. time step too large).
    #[error(transparent)]
    Deck(#[from] crate::deck::DeckError),
    /// An executable is missing.
    #[error("{what} not found: {path} ({hint})")]
    MissingProgram { what: String, path: PathBuf, hint: String },
    /// The engine cannot do this yet.
    #[error("{0}")]
    NotYet(String),
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl EngineError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> EngineError {
        EngineError::Io { path: path.into(), source }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `auto` widens a stage only where its ranks can start: with no MPI
    /// launcher every stage stays on one rank (a fixed count is the
    /// user's to ask for, and fails at the launch with its reason).
    #[test]
    fn auto_ranks_stay_at_one_without_an_mpi_launcher() {
        let scene = |launcher: &str| Scene::parse(Path::new("s.toml"), &format!("[engine]\nmpirun = \"{launcher}\"\n")).unwrap();
        let opts = RunOptions { jobs: 2, ..RunOptions::default() };
        let without = opts.plan(&scene("/nonexistent/mpirun")).unwrap();
        assert!(without.manifest.stages.iter().all(|s| s.ranks == 1));
        let fixed = RunOptions { ranks: Some(Ranks::Fixed(2)), ..opts.clone() }.plan(&scene("/nonexistent/mpirun")).unwrap();
        assert!(fixed.manifest.stages.iter().all(|s| s.ranks == 2));
        // The native engine's ranks are threads: `auto` widens them without a launcher.
        let native = opts.plan_for(&scene("/nonexistent/mpirun"), Runner::Native).unwrap();
        assert!(native.manifest.stages.iter().any(|s| s.ranks == 2));
    }
}
