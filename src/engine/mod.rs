//! Engines: run the stages of a scene and hand back responses.
//!
//! [`liggghts::run_scene`] renders the decks of a scene ([`crate::deck`]),
//! runs every stage in its own working directory, parses the stage outputs
//! ([`crate::parse`]) and extracts the responses ([`crate::responses`]). The
//! result is a [`RunOutput`], the serde type of `responses.json` (spec §9).
//!
//! Failure semantics: a stage that fails (LIGGGHTS `ERROR` line, lost atoms,
//! NaN, time-out, missing output) is recorded in [`RunOutput::failures`]
//! with the LIGGGHTS message and the deck line; the responses that depend on
//! it are absent, never filled in. [`RunOutput::status`] is then
//! [`RunStatus::Failed`]. `run_scene` returns `Err` only when nothing could
//! be run (bad scene for decks, missing executable, I/O).
//!
//! Use from a sweep (one design point):
//!
//! ```no_run
//! use ft4cal::config::scene::Scene;
//! use ft4cal::engine::{RunOptions, run_scene};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let mut scene = Scene::load("examples/scenes/smoke.toml".as_ref())?;
//! scene.set_parameter("young_pa", 30e6)?;      // names: config::scene::PARAMETERS
//! scene.set_parameter("friction", 0.15)?;
//! let out = run_scene(&scene, &RunOptions { jobs: 2, ..RunOptions::default() }, "out/run_001".as_ref())?;
//! if out.is_complete() {
//!     for (key, value) in &out.responses { println!("{key} = {value} {}", key.unit()); }
//! } else {
//!     for f in &out.failures { eprintln!("{}: {} {}", f.stage, f.kind, f.message); }
//! }
//! # Ok(()) }
//! ```
//!
//! `out_dir/responses.json` is the serialized [`RunOutput`] (written
//! atomically); its presence with `"status": "ok"` marks a finished point.
//!
//! Each stage that finishes and passes its checks leaves `stage.json`
//! (written atomically: deck and mesh hashes, program, ranks, wall time,
//! hashes of its series and restart). A later run into the same directory
//! reuses such a stage, instead of running it again, when its deck, meshes,
//! program and ranks are unchanged, its outputs still hash the same, and the
//! stage it starts from was reused too ([`RunOptions::reuse_stages`]); an
//! interrupted run therefore resumes at the first unfinished stage.

pub mod extract;
pub mod liggghts;
pub mod output;
pub mod process;

pub use liggghts::run_scene;
pub use output::{Details, Failure, Provenance, RunOutput, RunStatus, SetPointSummary, StageReport};

use std::path::PathBuf;

/// Options of one run that are not part of the scene.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Tests to run; `None` = the scene's `tests`.
    pub tests: Option<Vec<crate::config::scene::TestKind>>,
    /// MPI ranks per stage; `None` = the scene's `numerics.ranks`.
    pub ranks: Option<usize>,
    /// CPU cores for stages run side by side (each stage uses `ranks`).
    /// Default: 1 (stages run one after the other).
    pub jobs: usize,
    /// Wall-clock limit per stage [s]; `None` = the scene's `numerics.stage_timeout_s`.
    pub stage_timeout_s: Option<f64>,
    /// Reuse a stage that finished and passed its checks in an earlier run
    /// into the same directory with the same deck, program and ranks (and
    /// whose input stage was reused too); `false` runs every stage again.
    pub reuse_stages: bool,
    /// Print a line on stderr as each stage starts and ends.
    pub progress: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions { tests: None, ranks: None, jobs: 1, stage_timeout_s: None, reuse_stages: true, progress: false }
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
