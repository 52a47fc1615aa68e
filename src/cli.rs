//! Command-line definitions (clap) — the contract of spec §9. Only
//! definitions live here; each command's work is in `commands/<name>.rs`.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(name = "ft4cal", version, about = "Calibrate DEM cohesion models against the FT4 powder rheometer")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print a two-level factorial design (full or fractional) with its aliasing.
    Design(DesignArgs),
    /// Render the LIGGGHTS decks, meshes and a manifest for a scene.
    GenDeck(GenDeckArgs),
    /// Run the FT4 tests of one scene and write DIR/responses.json.
    Run(RunArgs),
    /// Run every design point of a study (resumable) into DIR/results.csv.
    Sweep(SweepArgs),
    /// Fit response equations to a sweep's results and write a model file.
    Fit(FitArgs),
    /// Find the parameters whose predicted responses best match a target powder.
    Invert(InvertArgs),
    /// design → sweep → fit → invert → validation run → report.
    Calibrate(CalibrateArgs),
    /// Compare native and LIGGGHTS contact forces step by step.
    Crosscheck(CrosscheckArgs),
    /// Run time against error: a scene at lowered fidelity, one knob at a time (spec §8).
    Fidelity(FidelityArgs),
}

/// Output format of commands that print a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Human-readable table.
    #[default]
    Text,
    /// Comma-separated values.
    Csv,
    /// One JSON document on stdout.
    Json,
}

/// Which engine simulates the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Runner {
    /// Debian's LIGGGHTS (with the ft4cal plugin driver when a plugin model is used).
    Liggghts,
    /// The native Rust DEM.
    Native,
}

#[derive(Debug, Args)]
pub struct DesignArgs {
    /// A factor and its range, NAME=LOW:HIGH (physical units). Repeat per factor.
    #[arg(long = "factor", value_name = "NAME=LOW:HIGH")]
    pub factors: Vec<String>,
    /// A generator NAME=WORD, e.g. `E=ABCD` or `mu=Young*dia*cohE*e`. Repeat.
    #[arg(long = "generator", value_name = "NAME=WORD")]
    pub generators: Vec<String>,
    /// Number of factorial runs (8, 16, 32, …); picks minimum-aberration generators.
    #[arg(long)]
    pub runs: Option<usize>,
    /// Number of centre points appended after the factorial runs.
    #[arg(long)]
    pub center: Option<usize>,
    /// Read factors and design from a study file instead.
    #[arg(long, conflicts_with_all = ["factors", "generators", "runs", "center"])]
    pub study: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

#[derive(Debug, Args)]
pub struct GenDeckArgs {
    /// Scene file (TOML).
    #[arg(long)]
    pub scene: PathBuf,
    /// Output directory for decks, meshes and manifest.json.
    #[arg(long)]
    pub out: PathBuf,
    /// MPI ranks the decks' processor grid is fitted to (default: the
    /// scene's `numerics.ranks`).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub ranks: Option<u32>,
}

/// How the stages of one scene run (`run`, `fidelity`).
#[derive(Debug, Args)]
pub struct StageArgs {
    /// Tests to run, comma-separated: shear, compress, wallfric (default: the scene's).
    #[arg(long, value_delimiter = ',')]
    pub tests: Option<Vec<String>>,
    /// MPI ranks per LIGGGHTS stage (default: the scene's `numerics.ranks`).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub ranks: Option<u32>,
    /// CPU cores available to independent stages run side by side
    /// (default: the ranks of one stage).
    #[arg(long)]
    pub jobs: Option<usize>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML).
    #[arg(long)]
    pub scene: PathBuf,
    #[arg(long, value_enum)]
    pub runner: Runner,
    /// Output directory; DIR/responses.json is written there.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub stages: StageArgs,
    /// Run every stage again. Without it, a stage that finished in an
    /// earlier run into DIR with the same deck (and the stage it starts
    /// from) is reused, so an interrupted run resumes where it stopped.
    #[arg(long)]
    pub fresh: bool,
}

#[derive(Debug, Args)]
pub struct FidelityArgs {
    /// The reference scene (TOML): the highest fidelity, every variant is compared with it.
    #[arg(long)]
    pub scene: PathBuf,
    #[arg(long, value_enum)]
    pub runner: Runner,
    /// A knob and its lowered values, NAME=V1,V2,… (a scene parameter such as
    /// particles, dt_fraction, tip_speed_m_s, settle_ke_fraction, young_pa; or
    /// `seed` for the scatter of an equally good run). Repeat per knob.
    #[arg(long = "knob", value_name = "NAME=V1,V2", required = true)]
    pub knobs: Vec<String>,
    /// Output directory: one run folder per variant and fidelity.{csv,json,svg}.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub stages: StageArgs,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Study file (TOML).
    #[arg(long)]
    pub study: PathBuf,
    #[arg(long, value_enum)]
    pub runner: Runner,
    /// Output directory: design.json, results.csv and one folder per run.
    #[arg(long)]
    pub out: PathBuf,
    /// Design points run at once.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// MPI ranks per LIGGGHTS stage (default: the scene's `numerics.ranks`).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub ranks: Option<u32>,
    /// Run again the points whose previous attempt failed.
    #[arg(long)]
    pub retry_failed: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct FitArgs {
    /// A sweep directory (design.json + results.csv).
    #[arg(long)]
    pub results: PathBuf,
    /// Fix the model terms: factor names and A*B interactions, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub terms: Option<Vec<String>>,
    /// Significance level of Lenth's test and of the curvature test.
    #[arg(long, default_value_t = 0.05)]
    pub alpha: f64,
    /// Term selection without --terms: auto (Lenth when the full model leaves
    /// < 3 residual degrees of freedom), lenth, or all.
    #[arg(long, value_enum, default_value_t = ft4cal::doe::fit::Selection::Auto)]
    pub select: ft4cal::doe::fit::Selection,
    /// Model file to write (JSON). Figures go beside it.
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

#[derive(Debug, Args)]
pub struct InvertArgs {
    /// Model file (JSON), as written by `fit` or by hand.
    #[arg(long)]
    pub model: PathBuf,
    /// Targets file (TOML) with [[material]] entries.
    #[arg(long)]
    pub targets: PathBuf,
    /// Name of the material in the targets file.
    #[arg(long)]
    pub material: String,
    /// Responses in the objective, comma-separated (default: all in both model and target).
    #[arg(long, value_delimiter = ',')]
    pub responses: Option<Vec<String>>,
    /// Weight of a response in the objective, KEY=W. Repeat.
    #[arg(long = "weight", value_name = "KEY=W")]
    pub weights: Vec<String>,
    /// Search bound of a factor in physical units, NAME=LOW:HIGH. Repeat.
    #[arg(long = "bound", value_name = "NAME=LOW:HIGH")]
    pub bounds: Vec<String>,
    /// Seed of the multi-start points.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    #[arg(long)]
    pub study: PathBuf,
    #[arg(long)]
    pub targets: PathBuf,
    #[arg(long)]
    pub material: String,
    #[arg(long, value_enum)]
    pub runner: Runner,
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// MPI ranks per LIGGGHTS stage (default: the scene's `numerics.ranks`).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub ranks: Option<u32>,
}

#[derive(Debug, Args)]
pub struct CrosscheckArgs {
    /// Only scenarios whose name contains this string.
    #[arg(long)]
    pub filter: Option<String>,
    /// Working directory for the LIGGGHTS runs (default: a temporary one).
    #[arg(long)]
    pub work: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Debian's LIGGGHTS executable, for the none/sjkr2 scenarios.
    #[arg(long, default_value = "liggghts")]
    pub liggghts: PathBuf,
    /// The ft4cal plugin driver for the sjkr3/sjkr_hys/hvdw/hsf scenarios
    /// (default: liggghts/build/liggghts-ft4 if it exists). Without it those
    /// scenarios are checked against the spec §4 formulas.
    #[arg(long)]
    pub plugin_driver: Option<PathBuf>,
}
