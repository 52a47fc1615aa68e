//! Command-line definitions (clap): the contract of
//! `docs/cli-and-files.md`. Only definitions live here; flag values are
//! parsed into the library's typed values (factors, weights, knobs, tests,
//! response keys) by clap, so a bad value is refused with its flag before
//! any work starts. Each command's work is in `commands/<name>.rs`.

use clap::{Args, Parser, Subcommand, ValueEnum};
use ft4cal::config::scene::{Ranks, TestKind};
use ft4cal::doe::Factor;
use ft4cal::doe::inversion::Weight;
use ft4cal::plan::CvTarget;
use ft4cal::responses::ResponseKey;
use ft4cal::sweep::fidelity::Knob;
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
    /// Run time against error: a scene at lowered fidelity, one knob at a time.
    Fidelity(FidelityArgs),
    /// Time-step limits by sweep: per stage type, the fraction where it blows up and where responses drift.
    Stability(StabilityArgs),
    /// Seed scatter at two bed sizes, and the particles × seeds that reach a precision.
    Plan(PlanArgs),
    /// A calibrated material as a LIGGGHTS include file (or JSON) for your own decks.
    Export(ExportArgs),
    /// (Re)write a calibration directory's report.html from its files.
    Report(ReportArgs),
}

/// What `export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ExportFormat {
    /// A LIGGGHTS include file: comment header and `fix property/global` lines.
    #[default]
    Liggghts,
    /// The same content as one JSON document (also printed on stdout).
    Json,
}

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("base").required(true).args(["scene", "study"])))]
pub struct ExportArgs {
    /// The scene the calibration varied (everything not calibrated comes from it).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Or the study: its scene with the study's fixed values.
    #[arg(long)]
    pub study: Option<PathBuf>,
    /// The inversion (`invert --format json`, or a calibration's inversion.json).
    #[arg(long)]
    pub invert: PathBuf,
    /// The model file, for the fitted factor ranges (default: model.json beside the inversion, if there).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The validation run's responses.json (default: validation/responses.json beside the inversion, if there).
    #[arg(long)]
    pub validation: Option<PathBuf>,
    /// The file to write.
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, value_enum, default_value_t = ExportFormat::Liggghts)]
    pub format: ExportFormat,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A calibration directory (`calibrate --out DIR`).
    #[arg(long)]
    pub dir: PathBuf,
}

/// Output of commands that print a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum TableFormat {
    /// Human-readable text.
    #[default]
    Text,
    /// Comma-separated values on stdout.
    Csv,
    /// One JSON document on stdout.
    Json,
}

/// Output of commands whose result is not one table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ReportFormat {
    /// Human-readable text.
    #[default]
    Text,
    /// One JSON document on stdout.
    Json,
}

/// Which engine simulates the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RunnerArg {
    /// Debian's LIGGGHTS (with the ft4cal plugin driver when a plugin model is used).
    Liggghts,
    /// The native Rust DEM: runs every stage itself, without LIGGGHTS (cohesion none or sjkr2, no rolling resistance; others refused).
    Native,
}

impl From<RunnerArg> for ft4cal::engine::Runner {
    fn from(r: RunnerArg) -> Self {
        match r {
            RunnerArg::Liggghts => ft4cal::engine::Runner::Liggghts,
            RunnerArg::Native => ft4cal::engine::Runner::Native,
        }
    }
}

/// Term selection of `fit` without `--terms`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SelectionArg {
    /// Lenth's test when the full model leaves < 3 residual degrees of freedom, else every estimable term.
    Auto,
    /// Always Lenth's test on the factorial effects.
    Lenth,
    /// Every estimable main effect and two-factor interaction.
    All,
}

impl From<SelectionArg> for ft4cal::doe::fit::Selection {
    fn from(s: SelectionArg) -> Self {
        match s {
            SelectionArg::Auto => ft4cal::doe::fit::Selection::Auto,
            SelectionArg::Lenth => ft4cal::doe::fit::Selection::Lenth,
            SelectionArg::All => ft4cal::doe::fit::Selection::All,
        }
    }
}

#[derive(Debug, Args)]
pub struct DesignArgs {
    /// A factor and its range, NAME=LOW:HIGH (physical units). Repeat per factor.
    #[arg(long = "factor", value_name = "NAME=LOW:HIGH")]
    pub factors: Vec<Factor>,
    /// A generator NAME=WORD, e.g. `E=ABCD` or `mu=Young*dia*cohE*e`. Repeat.
    #[arg(long = "generator", value_name = "NAME=WORD")]
    pub generators: Vec<String>,
    /// Number of factorial runs (8, 16, 32, …); picks minimum-aberration generators.
    #[arg(long)]
    pub runs: Option<usize>,
    /// Number of centre points appended after the factorial runs.
    #[arg(long)]
    pub center: Option<usize>,
    /// Repeats of each factorial run, each with its own seed (default 1).
    #[arg(long)]
    pub replicates: Option<usize>,
    /// Base seed: replicate r (centre point c) runs on SEED + r − 1 (SEED + c − 1); default 1, a scene's default seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Append fold-over runs: `all` (every sign switched, de-aliases a resolution-III design's main effects) or a factor name (that factor's signs).
    #[arg(long, value_name = "all|NAME")]
    pub foldover: Option<String>,
    /// Seeds: per_replicate (default; the runs of one replicate share a seed) or per_run (every run its own).
    #[arg(long, value_name = "per_replicate|per_run")]
    pub seeds: Option<String>,
    /// Append the axial runs of a central composite design: each factor at coded ±ALPHA, the others at the centre (1: on the faces; (factorial runs)^(1/4): rotatable). `fit` then offers pure quadratic terms (NAME^2).
    #[arg(long, value_name = "ALPHA")]
    pub axial: Option<f64>,
    /// Read factors and design from a study file instead.
    #[arg(long, conflicts_with_all = ["factors", "generators", "runs", "center", "replicates", "seed", "foldover", "seeds", "axial"])]
    pub study: Option<PathBuf>,
    /// Output: text, csv (one row per run) or json (the design document).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    pub format: TableFormat,
}

#[derive(Debug, Args)]
pub struct GenDeckArgs {
    /// Scene file (TOML).
    #[arg(long)]
    pub scene: PathBuf,
    /// Output directory for decks, meshes and manifest.json.
    #[arg(long)]
    pub out: PathBuf,
    /// MPI ranks the decks' processor grids are fitted to: a count for
    /// every stage, or `auto`, planned per stage within --jobs (default:
    /// the scene's `numerics.ranks`).
    #[arg(long, value_name = "N|auto")]
    pub ranks: Option<Ranks>,
    /// The core budget the `auto` ranks are planned for (default 1).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
}

/// MPI ranks and the core budget, shared by every command that runs scenes.
#[derive(Debug, Args)]
pub struct CoreArgs {
    /// MPI ranks per LIGGGHTS stage: a count, or `auto`: planned per stage
    /// on the run's critical path, more than one only where cores would
    /// idle (default: the scene's `numerics.ranks`, `auto` unless set).
    #[arg(long, value_name = "N|auto")]
    pub ranks: Option<Ranks>,
    /// CPU cores ft4cal may keep busy: stages (or sweep points) run side by
    /// side, jobs/ranks at a time (default: the ranks of one stage, i.e. one
    /// at a time).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub jobs: Option<u32>,
}

/// How the stages of one scene run (`run`, `fidelity`).
#[derive(Debug, Args)]
pub struct StageArgs {
    /// Tests to run, comma-separated: shear, compress, wallfric (default: the scene's).
    #[arg(long, value_delimiter = ',')]
    pub tests: Option<Vec<TestKind>>,
    #[command(flatten)]
    pub cores: CoreArgs,
    /// Show no progress (by default a bar on a terminal, plain lines on stderr otherwise).
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML).
    #[arg(long, required_unless_present = "study", conflicts_with = "study")]
    pub scene: Option<PathBuf>,
    /// Instead of --scene: one design point of a study, exactly as a sweep
    /// runs it (with --point; the Slurm executor's array tasks run this).
    #[arg(long, requires = "point")]
    pub study: Option<PathBuf>,
    /// The design point's run number (1-based, as in `ft4cal design`).
    #[arg(long, requires = "study")]
    pub point: Option<usize>,
    /// Engine that runs the scene.
    #[arg(long, value_enum)]
    pub runner: RunnerArg,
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
    /// Seed of this run instead of the scene's `seed` (or the design
    /// point's): a replicate without editing the scene.
    #[arg(long)]
    pub seed: Option<u64>,
}

#[derive(Debug, Args)]
pub struct FidelityArgs {
    /// The reference scene (TOML): the highest fidelity, every variant is compared with it.
    #[arg(long)]
    pub scene: PathBuf,
    /// Engine that runs the scenes.
    #[arg(long, value_enum)]
    pub runner: RunnerArg,
    /// A knob and its lowered values, NAME=V1,V2,… (a scene parameter such as
    /// particles, dt_fraction, tip_speed_m_s, settle_ke_fraction, young_pa; or
    /// `seed` for the scatter of an equally good run). Repeat per knob.
    #[arg(long = "knob", value_name = "NAME=V1,V2", required = true)]
    pub knobs: Vec<Knob>,
    /// Output directory: one run folder per variant and fidelity.{csv,json,svg}.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub stages: StageArgs,
    /// Output: text, csv (the rows of fidelity.csv) or json (the rows).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    pub format: TableFormat,
}

#[derive(Debug, Args)]
pub struct StabilityArgs {
    /// The scene (TOML); its own time step is the reference.
    #[arg(long)]
    pub scene: PathBuf,
    /// Engine that runs the scenes.
    #[arg(long, value_enum)]
    pub runner: RunnerArg,
    /// Stage types to sweep, comma-separated: fill, condition, shear_pre, compress, wallfric.
    #[arg(long, value_delimiter = ',', default_value = "fill,shear_pre,compress,wallfric")]
    pub stages: Vec<ft4cal::sweep::stability::SweptStage>,
    /// Time steps to try, as fractions of the Rayleigh time, comma-separated, raised in this order.
    #[arg(long, value_delimiter = ',', default_value = "0.3,0.4,0.5,0.6,0.8")]
    pub fractions: Vec<f64>,
    /// Seeds of the reference run: its seed scatter sets the noise band (1: the tolerance alone).
    #[arg(long, default_value_t = 3)]
    pub reference_seeds: usize,
    /// Smallest half-width of the noise band, relative to the reference mean.
    #[arg(long, default_value_t = 0.02)]
    pub tolerance: f64,
    /// Output directory: one run folder per run, stability.json and stability-<stage>.svg.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub cores: CoreArgs,
    /// Show no progress.
    #[arg(long)]
    pub quiet: bool,
    /// Output: text or json (stability.json).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    pub format: TableFormat,
}

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The scene (TOML) whose precision is planned.
    #[arg(long)]
    pub scene: PathBuf,
    /// Engine that runs the scenes.
    #[arg(long, value_enum)]
    pub runner: RunnerArg,
    /// A response and the coefficient of variation its seed mean should
    /// reach, KEY=FRACTION (pre_shear_stress=0.03 for 3 %). Repeat per response.
    #[arg(long = "cv", value_name = "KEY=FRACTION", required = true)]
    pub cv: Vec<CvTarget>,
    /// Bed sizes measured (the scene's `particles`), comma-separated, two or
    /// more (default: the scene's and twice it).
    #[arg(long, value_delimiter = ',')]
    pub sizes: Option<Vec<usize>>,
    /// Seeds per size: the scene's seed and the next ones.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(2..=1000))]
    pub seeds: u32,
    /// The options table lists 1 ..= this many seeds.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub max_seeds: u32,
    /// Output directory: runs/n<particles>-s<seed>/, plan.json and plan.svg.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub stages: StageArgs,
    /// Output: text or json (plan.json).
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

/// What a sweep does with finished points computed from other inputs.
#[derive(Debug, Args, Clone, Copy)]
pub struct ChangedArgs {
    /// Run again the finished points whose inputs changed (scene, decks,
    /// tests, ranks, ft4cal or LIGGGHTS binary); their stages are reused
    /// where the stage's own inputs did not change.
    #[arg(long, conflicts_with = "keep_changed")]
    pub rerun_changed: bool,
    /// Keep the results of finished points whose inputs changed, on purpose.
    #[arg(long)]
    pub keep_changed: bool,
}

/// Where a sweep's points run, and how Slurm is asked.
#[derive(Debug, Args, Clone)]
pub struct ExecutorArgs {
    /// Where the points run: on this machine, or as one Slurm job array.
    #[arg(long, value_enum, default_value_t = ExecutorArg::Local)]
    pub executor: ExecutorArg,
    /// Slurm partition (#SBATCH --partition; default: the study's [slurm] partition, else the cluster's default).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each array task (#SBATCH --time, Slurm's format, e.g. 2:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// Array tasks running at once (the %K of --array).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub array_limit: Option<u32>,
    /// An extra #SBATCH argument, e.g. --sbatch=--account=dem (repeatable;
    /// after the study's [slurm] sbatch lines).
    #[arg(long, allow_hyphen_values = true)]
    pub sbatch: Vec<String>,
    /// Write the batch script (DIR/slurm/sweep.sbatch) and the manifest,
    /// submit nothing; the same command without it collects the results later.
    #[arg(long)]
    pub emit_only: bool,
    /// How array tasks start a stage's MPI ranks (default: mpirun).
    #[arg(long, value_enum)]
    pub mpi_launcher: Option<LauncherArg>,
    /// Seconds between two looks at the queue (default: 10).
    #[arg(long)]
    pub poll_interval: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExecutorArg {
    /// This machine (the default).
    Local,
    /// One Slurm job array: sbatch, then squeue/sacct until every task ended.
    Slurm,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LauncherArg {
    /// mpirun -np N (OpenMPI uses the Slurm allocation).
    Mpirun,
    /// srun --ntasks=N (the cluster's MPI must support srun's PMI).
    Srun,
}

impl From<ChangedArgs> for ft4cal::sweep::ChangedPoints {
    fn from(a: ChangedArgs) -> Self {
        match (a.rerun_changed, a.keep_changed) {
            (true, _) => ft4cal::sweep::ChangedPoints::Rerun,
            (_, true) => ft4cal::sweep::ChangedPoints::Keep,
            _ => ft4cal::sweep::ChangedPoints::Refuse,
        }
    }
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Study file (TOML).
    #[arg(long)]
    pub study: PathBuf,
    /// Engine that runs the points.
    #[arg(long, value_enum)]
    pub runner: RunnerArg,
    /// Output directory: design.json, results.csv and one folder per run.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub cores: CoreArgs,
    /// Run again the points whose previous attempt failed (a point stopped
    /// by a signal from outside runs again without it).
    #[arg(long)]
    pub retry_failed: bool,
    #[command(flatten)]
    pub changed: ChangedArgs,
    #[command(flatten)]
    pub exec: ExecutorArgs,
    /// Show no progress (by default a bar on a terminal, plain lines on stderr otherwise).
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct FitArgs {
    /// A sweep directory (design.json + results.csv).
    #[arg(long)]
    pub results: PathBuf,
    /// Fix the model terms: factor names and A*B interactions, comma-separated
    /// (the intercept `1` is always in).
    #[arg(long, value_delimiter = ',')]
    pub terms: Option<Vec<String>>,
    /// Significance level of Lenth's test and of the curvature test, in (0, 1).
    #[arg(long, default_value_t = 0.05)]
    pub alpha: f64,
    /// Term selection without --terms.
    #[arg(long, value_enum, default_value_t = SelectionArg::Auto)]
    pub select: SelectionArg,
    /// Model file to write (JSON). Figures go beside it.
    #[arg(long)]
    pub out: PathBuf,
    /// Output: text, csv (response, term, coefficient) or json (the fits).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    pub format: TableFormat,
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
    pub responses: Option<Vec<ResponseKey>>,
    /// Weight of a response in the objective, KEY=W (default 1). Repeat.
    #[arg(long = "weight", value_name = "KEY=W")]
    pub weights: Vec<Weight>,
    /// Search bound of a factor in physical units, NAME=LOW:HIGH (default:
    /// the fitted range; at most its width beyond it on each side). Repeat.
    #[arg(long = "bound", value_name = "NAME=LOW:HIGH")]
    pub bounds: Vec<Factor>,
    /// Seed of the multi-start points and of the uncertainty draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// SD of one simulated response, KEY=SD in the response's unit, for the
    /// uncertainty draws (replaces the model file's noise). Repeat.
    #[arg(long = "noise", value_name = "KEY=SD")]
    pub noise: Vec<ft4cal::doe::inversion::NoiseSd>,
    /// Uncertainty draws, each re-inverted (0: no uncertainty).
    #[arg(long, default_value_t = 400)]
    pub draws: usize,
    /// Central probability of the reported parameter intervals.
    #[arg(long, default_value_t = 0.90)]
    pub level: f64,
    /// Output: text or json (the inversion document).
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Study file (TOML): the scene, the factors and the design.
    #[arg(long)]
    pub study: PathBuf,
    /// Targets file (TOML) with [[material]] entries.
    #[arg(long)]
    pub targets: PathBuf,
    /// Name of the material in the targets file to calibrate against.
    #[arg(long)]
    pub material: String,
    /// Engine that runs the sweep and the validation run.
    #[arg(long, value_enum)]
    pub runner: RunnerArg,
    /// Output directory: sweep/, model.json, inversion.json, validation/, report.md.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub cores: CoreArgs,
    #[command(flatten)]
    pub changed: ChangedArgs,
    #[command(flatten)]
    pub exec: ExecutorArgs,
    /// Show no progress (by default a bar on a terminal, plain lines on stderr otherwise).
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct CrosscheckArgs {
    /// Only scenarios whose name contains this string.
    #[arg(long)]
    pub filter: Option<String>,
    /// Working directory for the LIGGGHTS runs (default: a temporary one, removed afterwards).
    #[arg(long)]
    pub work: Option<PathBuf>,
    /// Output: text, csv (one row per scenario) or json.
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    pub format: TableFormat,
    /// Debian's LIGGGHTS executable, for the none/sjkr2 scenarios.
    #[arg(long, default_value = "liggghts")]
    pub liggghts: PathBuf,
    /// The ft4cal plugin driver for the sjkr3/sjkr_hys/hvdw/hsf scenarios
    /// (default: as `run` finds it: $FT4CAL_DRIVER, liggghts/build/liggghts-ft4,
    /// liggghts-ft4 on PATH). Without it those scenarios are refused, unless
    /// --spec-formulas is given.
    #[arg(long)]
    pub plugin_driver: Option<PathBuf>,
    /// Check the sjkr3/sjkr_hys/hvdw/hsf scenarios against the formulas of
    /// docs/contact-law.md alone, not in LIGGGHTS with the plugin driver.
    #[arg(long, conflicts_with = "plugin_driver")]
    pub spec_formulas: bool,
}
