//! One scene, end to end: plan the stages ([`crate::ft4::plan`]), run them
//! on an engine ([`crate::engine::schedule`]), evaluate every test
//! ([`crate::ft4::evaluate`]) and write `responses.json` atomically.
//!
//! Failure semantics: a stage that fails (an engine error, lost atoms,
//! NaN, time-out, missing output) is recorded in [`RunOutput::failures`]
//! with the engine's message and the deck line; the responses that depend
//! on it are absent, never filled in, and [`RunOutput::status`] is
//! [`RunStatus::Failed`]. `run_scene` returns `Err` only when nothing could
//! be run (a scene refused by the decks, a missing program, I/O).
//!
//! ```no_run
//! use ft4cal::config::scene::Scene;
//! use ft4cal::engine::{RunOptions, Runner};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let mut scene = Scene::load("examples/scenes/smoke.toml".as_ref())?;
//! scene.set_parameter("young_pa", 30e6)?;      // names: config::scene::PARAMETERS
//! scene.set_parameter("friction", 0.15)?;
//! let opts = RunOptions { jobs: 2, ..RunOptions::default() };
//! let out = ft4cal::pipeline::run_scene(&scene, Runner::Liggghts, &opts, "out/run_001".as_ref())?;
//! if out.is_complete() {
//!     for (key, value) in &out.responses { println!("{key} = {value} {}", key.unit()); }
//! } else {
//!     for f in &out.failures { eprintln!("{}: {} {}", f.stage, f.kind, f.message); }
//! }
//! # Ok(()) }
//! ```
//!
//! Each stage that finishes and passes its checks leaves `stage.json`; a
//! later run into the same directory reuses it ([`crate::engine::reuse`]),
//! so an interrupted run resumes at its first unfinished stage.

use crate::config::scene::Scene;
use crate::deck::Manifest;
use crate::engine::identity::{self, RunInputs};
use crate::engine::output::utilisation;
use crate::engine::{Engine, EngineError, Provenance, RunOptions, RunOutput, RunStatus, Runner, StageOutcome, StageReport, schedule};
use crate::ft4::{self, FinishedRun};
use crate::responses::Bed;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant};

/// The file a finished run leaves in its directory.
pub const RESPONSES_FILE: &str = "responses.json";

/// Run every requested stage of `scene` with `runner` in `out_dir` and
/// write `out_dir/responses.json`.
pub fn run_scene(scene: &Scene, runner: Runner, opts: &RunOptions, out_dir: &Path) -> Result<RunOutput, EngineError> {
    let started = Instant::now();
    let plan = opts.plan_for(scene, runner)?;
    let engine = runner.engine(scene, &plan)?;
    let inputs = inputs_of(scene, &plan.manifest, opts, engine.as_ref())?;
    engine.prepare(&plan, out_dir)?;
    let timeout = Duration::from_secs_f64(opts.stage_timeout_s.unwrap_or(scene.numerics.stage_timeout_s));
    let outcomes = schedule::run_stages(engine.as_ref(), &plan.manifest, opts, timeout, out_dir)?;
    let run = FinishedRun { scene, manifest: &plan.manifest, outcomes: &outcomes, out_dir, options: ft4::series::options(&plan.manifest, scene) };
    let eval = ft4::evaluate(&run);
    let stages: Vec<_> = plan.manifest.stages.iter().filter_map(|s| outcomes.get(&s.name)).collect();
    let mut failures: Vec<_> = stages.iter().filter_map(|o| o.failure.clone()).collect();
    failures.extend(eval.failures);
    let mut warnings: Vec<String> = stages.iter().flat_map(|o| o.warnings.iter().cloned()).collect();
    warnings.extend(eval.warnings);
    let complete = failures.is_empty() && stages.iter().all(|o| o.is_ok());
    let mut provenance = provenance(scene, &plan.manifest, engine.as_ref(), &outcomes, eval.details.bed.as_ref(), started.elapsed().as_secs_f64());
    provenance.key = Some(inputs.key());
    provenance.inputs = Some(inputs);
    let mut output = RunOutput {
        status: if complete { RunStatus::Ok } else { RunStatus::Failed },
        responses: eval.responses,
        details: eval.details,
        provenance,
        stages: stages.iter().map(|o| o.report.clone()).collect(),
        failures,
        warnings,
    };
    // A run with cores of its own; a sweep's point shares them, and the
    // sweep reports their use (`sweep.json`).
    if opts.cores.is_none() {
        let cores = opts.jobs.max(plan.manifest.ranks);
        output.provenance.cores = Some(cores);
        output.provenance.utilisation = utilisation(output.busy_core_s(), output.provenance.wall_time_s, cores);
    }
    match schedule_figure(out_dir, &output.stages, output.provenance.cores, output.provenance.utilisation) {
        Some(Ok(file)) => output.details.figures.push(file),
        Some(Err(e)) => output.warnings.push(format!("figure not drawn: {e}")),
        None => {}
    }
    let json = serde_json::to_string_pretty(&output).expect("responses serialize");
    let p = out_dir.join(RESPONSES_FILE);
    crate::util::write_atomic(&p, json.as_bytes()).map_err(|e| EngineError::io(&p, e))?;
    Ok(output)
}

/// What a run of `scene` with `runner` and `opts` would be computed from,
/// without running it: the provenance key a finished run must carry to be
/// reused (docs/cli-and-files.md#provenance-keys).
pub fn run_inputs(scene: &Scene, runner: Runner, opts: &RunOptions) -> Result<RunInputs, EngineError> {
    let plan = opts.plan_for(scene, runner)?;
    let engine = runner.engine(scene, &plan)?;
    inputs_of(scene, &plan.manifest, opts, engine.as_ref())
}

/// The cost bound of a run of `scene` [atom-steps]: every stage's step cap
/// times the scene's target particle count (a run stops most stages
/// earlier, when they are steady).
pub fn cost_bound(scene: &Scene, opts: &RunOptions) -> Result<f64, EngineError> {
    let plan = opts.plan(scene)?;
    Ok(plan.manifest.stages.iter().map(|s| s.max_steps as f64).sum::<f64>() * scene.numerics.target_particles() as f64)
}

/// `figures/schedule.svg`: when each stage that ran here started and
/// ended, on how many ranks; `None` when every stage was reused or skipped.
fn schedule_figure(out_dir: &Path, stages: &[StageReport], cores: Option<usize>, utilisation: Option<f64>) -> Option<Result<String, crate::report::figures::FigureError>> {
    use crate::report::run_figures::{ScheduledStage, schedule};
    let ran: Vec<ScheduledStage> = stages
        .iter()
        .filter_map(|r| Some(ScheduledStage { name: r.name.clone(), started_at_s: r.started_at_s?, wall_time_s: r.wall_time_s, ranks: r.ranks }))
        .collect();
    const FILE: &str = "figures/schedule.svg";
    (!ran.is_empty()).then(|| schedule(&out_dir.join(FILE), &ran, cores, utilisation).map(|()| FILE.to_string()))
}

/// The scene as its provenance key hashes it: with `numerics.ranks` set to
/// 1, because the ranks each stage runs on are in its deck (the processor
/// grid) and in [`RunInputs::ranks`], whatever the scene or the command
/// line asked for.
fn scene_as_hashed(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.numerics.ranks = crate::config::scene::Ranks::Fixed(1);
    s
}

fn inputs_of(scene: &Scene, manifest: &Manifest, opts: &RunOptions, engine: &dyn Engine) -> Result<RunInputs, EngineError> {
    let scene_json = serde_json::to_string(&scene_as_hashed(scene)).expect("scene serializes");
    let (version, sha) = identity::ft4cal_identity();
    let tests = match &opts.tests {
        Some(t) => t.iter().map(|t| t.as_str().to_string()).collect(),
        None => scene.tests.iter().map(|t| t.as_str().to_string()).collect(),
    };
    Ok(RunInputs {
        scene_sha256: crate::util::sha256_hex(scene_json.as_bytes()),
        decks_sha256: manifest.deck_hash.clone(),
        tests,
        ranks: engine.ranks(),
        ft4cal_version: version.into(),
        ft4cal_sha256: sha,
        program: identity::ProgramIdentity::of(engine.program()).map_err(|e| EngineError::io(engine.program(), e))?,
    })
}

/// Where the numbers come from: engine, version (from the fill's banner),
/// particles in the tested bed (`bed`, as the evaluation read it after the
/// split; without one, the fill's last `atoms`), throughput.
fn provenance(
    scene: &Scene,
    manifest: &Manifest,
    engine: &dyn Engine,
    outcomes: &BTreeMap<String, StageOutcome>,
    bed: Option<&Bed>,
    wall_s: f64,
) -> Provenance {
    let fill = outcomes.get(ft4::fill::FILL);
    let fill_atoms = || {
        let atoms = fill.and_then(|o| o.series.as_ref()).and_then(|t| t.column("atoms").ok().and_then(|a| a.last().copied()));
        atoms.unwrap_or(0.0) as u64
    };
    let particle_count = bed.map_or_else(fill_atoms, |b| b.particles);
    let version = fill.and_then(|o| o.version.clone()).unwrap_or_else(|| "unknown".into());
    let (atom_steps, loop_wall) = outcomes
        .values()
        .filter(|o| o.report.atom_steps_per_s > 0.0)
        .fold((0.0, 0.0), |(a, w), o| (a + o.report.atom_steps_per_s * o.loop_wall_s, w + o.loop_wall_s));
    Provenance {
        engine: engine.name().into(),
        version,
        executable: engine.program().display().to_string(),
        deck_hash: manifest.deck_hash.clone(),
        seed: scene.seed,
        wall_time_s: wall_s,
        particle_count,
        atom_steps_per_s: if loop_wall > 0.0 { atom_steps / loop_wall } else { 0.0 },
        ranks: engine.ranks(),
        cores: None,
        utilisation: None,
        scene: scene.source.display().to_string(),
        ft4cal_version: env!("CARGO_PKG_VERSION").into(),
        inputs: None,
        key: None,
    }
}
