//! The native engine: runs a plan's stages with the Rust DEM ([`crate::dem`])
//! instead of LIGGGHTS, each by the parameters its deck was rendered from
//! ([`crate::deck::Plan::parameters`]), so set points, windows, hold rules
//! and the split are the deck's. A stage writes the same `series.txt` and
//! `figures.txt` as its deck, a log with the deck's `FT4CAL` markers
//! (`log.native`), and hands its state on in its restart file (a native
//! state, not a LIGGGHTS restart). The outcome is read back from those
//! files as for LIGGGHTS, so responses, figures and reuse work unchanged.
//!
//! Every stage kind runs: fill, conditioning, pre-shear, yield points,
//! compression, wall friction. What the native DEM lacks (cohesion models
//! other than none and sjkr2, rolling resistance) is refused with a
//! message before anything runs ([`Native::check`]).
//!
//! With `numerics.dumps = true` a stage also writes VTK files of the
//! particles and meshes every window, for ParaView ([`vtk`]).
//!
//! A stage runs in a thread of its own on a rayon pool of
//! `RAYON_NUM_THREADS` threads, else as many as the stage has ranks; its
//! results do not depend on the thread count (the DEM sums forces in a
//! fixed order).

mod compress;
mod condition;
mod fill;
pub mod params;
mod shear;
mod stage;
mod tool;
mod vtk;
mod wallfric;

use super::figures::StageFigures;
use super::output::{Failure, FailureKind, StageReport, StageStatus};
use super::{Engine, EngineError, RunningStage, StageOutcome};
use crate::config::scene::Scene;
use crate::deck::{FIGURES_FILE, Plan, SERIES_FILE, Stage, StageKind};
use crate::dem::crosscheck::CohesionChoice;
use crate::dem::model::cohesion::{Cohesion, NoCohesion};
use crate::dem::scene::ScenePhysics;
use crate::dem::contact::ContactLaw;
use crate::dem::System;
use crate::parse::{markers, parse_print_file};
use stage::{SavedState, StageRun, Stop};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The log a native stage writes in its folder.
pub const LOG: &str = "log.native";

/// The native engine for one plan.
pub struct Native {
    program: PathBuf,
    inner: Arc<Inner>,
}

/// What the stages read: the scene and the plan.
struct Inner {
    scene: Scene,
    plan: Plan,
}

impl Native {
    /// The engine for `plan` of `scene`; refuses a plan with a stage it cannot run yet.
    pub fn new(scene: &Scene, plan: &Plan) -> Result<Native, EngineError> {
        Native::check(scene, plan)?;
        let program = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("ft4cal"));
        Ok(Native { program, inner: Arc::new(Inner { scene: scene.clone(), plan: plan.clone() }) })
    }

    /// Refuse what the native engine cannot run yet, naming it.
    pub fn check(scene: &Scene, plan: &Plan) -> Result<(), EngineError> {
        for stage in &plan.manifest.stages {
            ScenePhysics::of(scene, stage.kind.as_str()).map_err(|e| EngineError::NotYet(format!("--runner native: {e}")))?;
        }
        Ok(())
    }
}

impl Engine for Native {
    fn name(&self) -> &'static str {
        "native"
    }

    fn program(&self) -> &Path {
        &self.program
    }

    fn ranks(&self) -> usize {
        self.inner.plan.manifest.ranks
    }

    fn prepare(&self, plan: &Plan, out_dir: &Path) -> Result<(), EngineError> {
        // The decks are written too: they are the record of what each stage follows.
        Ok(crate::deck::write_plan(plan, out_dir)?)
    }

    fn start(&self, stage: &Stage, dir: &Path, timeout: Duration) -> Result<Box<dyn RunningStage>, EngineError> {
        let name = stage.name.clone();
        let (inner, stage, dir) = (self.inner.clone(), stage.clone(), dir.to_path_buf());
        let deadline = Instant::now() + timeout;
        let threads = threads_for(&stage);
        let handle = std::thread::Builder::new()
            .name(format!("native {}", stage.name))
            .spawn(move || {
                let started = Instant::now();
                let stop = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                    Ok(pool) => pool.install(|| run_stage(&inner, &stage, &dir, deadline)),
                    Err(e) => Err(Stop::Error(format!("no thread pool of {threads} thread(s): {e}"))),
                };
                check_stage(&stage, &dir, started.elapsed().as_secs_f64(), stop.err())
            })
            .map_err(|e| EngineError::io(&self.program, e))?;
        Ok(Box::new(NativeStage { handle: Some(handle), name }))
    }

    fn read_finished(&self, stage: &Stage, dir: &Path, wall_s: f64) -> StageOutcome {
        check_stage(stage, dir, wall_s, None)
    }
}

/// The threads a stage runs on: `RAYON_NUM_THREADS` when set to a count,
/// else as many as the stage's ranks (the plan's share of the cores).
fn threads_for(stage: &Stage) -> usize {
    std::env::var("RAYON_NUM_THREADS").ok().and_then(|v| v.trim().parse::<usize>().ok()).filter(|&n| n > 0).unwrap_or(stage.ranks).max(1)
}

/// A stage running in its thread.
struct NativeStage {
    handle: Option<JoinHandle<StageOutcome>>,
    name: String,
}

impl RunningStage for NativeStage {
    fn poll(&mut self) -> Result<Option<StageOutcome>, EngineError> {
        if !self.handle.as_ref().is_some_and(|h| h.is_finished()) {
            return Ok(None);
        }
        let handle = self.handle.take().expect("a finished stage has its handle");
        let outcome = handle.join().map_err(|_| EngineError::NotYet(format!("native stage {} panicked (a bug in ft4cal: please report it)", self.name)))?;
        Ok(Some(outcome))
    }
}

/// Run one stage in `dir`; its outputs are written whether it ends or stops.
fn run_stage(inner: &Inner, stage: &Stage, dir: &Path, deadline: Instant) -> Result<(), Stop> {
    let scene = &inner.scene;
    let kind = stage.kind.as_str();
    let physics = ScenePhysics::of(scene, kind).map_err(Stop::Error)?;
    // The fill runs without cohesion when the scene says so, as its deck does.
    let cohesion = if matches!(stage.kind, StageKind::Fill) && !scene.cohesion.during_fill { CohesionChoice::None } else { physics.cohesion };
    let job = Job { inner, stage, dir, deadline, physics };
    match cohesion {
        CohesionChoice::None => job.run(NoCohesion),
        CohesionChoice::Sjkr2(m) => job.run(m),
        CohesionChoice::Sjkr3(m) => job.run(m),
        CohesionChoice::SjkrHys(m) => job.run(m),
        CohesionChoice::Hvdw(m) => job.run(m),
        CohesionChoice::Hsf(m) => job.run(m),
    }
}

/// One stage to run, before its cohesion model is chosen.
struct Job<'a> {
    inner: &'a Inner,
    stage: &'a Stage,
    dir: &'a Path,
    deadline: Instant,
    physics: ScenePhysics,
}

impl Job<'_> {
    fn run<C: Cohesion>(&self, cohesion: C) -> Result<(), Stop> {
        let plan = &self.inner.plan;
        let index = plan.manifest.stages.iter().position(|s| s.name == self.stage.name).ok_or_else(|| Stop::Error(format!("stage {} is not in the plan", self.stage.name)))?;
        let values = &plan.parameters[index];
        let mut sys = self.physics.vessel_system(cohesion, &[]).map_err(|e| Stop::Error(e.to_string()))?;
        let law = ContactLaw::new(self.physics.wall, cohesion);
        // Atom type 3, the shear head, is of the particles' material.
        let tool_law = |t: &params::Tool| if t.atom_type == 3 { ContactLaw::new(self.physics.pair, cohesion) } else { law };
        let (mut time_s, mut head, mut head_contacts) = (0.0, None, Vec::new());
        if !matches!(self.stage.kind, StageKind::Fill) {
            let (start, order) = self.load_start(&mut sys)?;
            (time_s, head, head_contacts) = (start.time_s, start.tool, start.tool_histories(&order));
        }
        let name = &self.stage.name;
        let common = params::of::<params::Common>(name, values).map_err(Stop::Error)?;
        let vtk_dir = common.dumps.then(|| self.dir.to_path_buf());
        let stage = |columns: &str| {
            let mut run = StageRun::new(sys, common, time_s, columns, self.deadline);
            run.vtk_dir = vtk_dir;
            run
        };
        let (run, ended) = match &self.stage.kind {
            StageKind::Fill => {
                let mut run = stage(fill::COLUMNS);
                let ended = params::of(name, values).map_err(Stop::Error).and_then(|p| fill::run(&mut run, &p));
                (run, ended)
            }
            StageKind::Condition { .. } => {
                let mut run = stage(condition::COLUMNS);
                let ended = params::of(name, values).map_err(Stop::Error).and_then(|p| condition::run(&mut run, &p, self.mesh()?, law));
                (run, ended)
            }
            StageKind::Compress { .. } => {
                let p: params::Compress = params::of(name, values).map_err(Stop::Error)?;
                let mut run = stage(tool::columns(p.tool.track_z));
                let ended = compress::run(&mut run, &p, self.mesh()?, tool_law(&p.tool));
                (run, ended)
            }
            StageKind::Wallfric { .. } => {
                let p: params::Wallfric = params::of(name, values).map_err(Stop::Error)?;
                let mut run = stage(tool::columns(p.tool.track_z));
                let ended = wallfric::run(&mut run, &p, self.mesh()?, tool_law(&p.tool));
                (run, ended)
            }
            StageKind::ShearPre { .. } => {
                let p: params::ShearPre = params::of(name, values).map_err(Stop::Error)?;
                let mut run = stage(tool::columns(p.tool.track_z));
                let ended = shear::pre(&mut run, &p, self.mesh()?, tool_law(&p.tool)).map(|place| head = Some(place));
                (run, ended)
            }
            StageKind::ShearYield { .. } => {
                let p: params::ShearYield = params::of(name, values).map_err(Stop::Error)?;
                let place = head.ok_or_else(|| Stop::Error(format!("stage {name}: the pre-shear's state has no shear head")))?;
                let mut run = stage(tool::columns(p.tool.track_z));
                let ended = shear::yield_point(&mut run, &p, self.mesh()?, place, tool_law(&p.tool), head_contacts);
                (run, ended)
            }
        };
        run.write_outputs(self.dir).map_err(|e| Stop::Error(format!("{}: {e}", self.dir.display())))?;
        write_counts(self.dir, &run)?;
        if let (Ok(()), Some(restart)) = (&ended, &self.stage.restart) {
            let stays = head.zip(run.tool);
            SavedState::of(&run.sys, run.time_s, stays).write(&self.dir.join(restart)).map_err(Stop::Error)?;
        }
        ended
    }

    /// Put the state of the stage this one starts from into `sys`; returns
    /// that state and the order the particles were sorted into (particle
    /// `k` of `sys` is the state's particle `order[k]`).
    fn load_start<C: Cohesion>(&self, sys: &mut System<C>) -> Result<(SavedState, Vec<usize>), Stop> {
        let manifest = &self.inner.plan.manifest;
        let from = self.stage.depends_on.as_deref().and_then(|d| manifest.stage(d)).ok_or_else(|| Stop::Error(format!("stage {} has no stage to start from", self.stage.name)))?;
        let restart = from.restart.as_deref().ok_or_else(|| Stop::Error(format!("stage {} writes no restart", from.name)))?;
        let path = self.dir.parent().unwrap_or(Path::new(".")).join(&from.name).join(restart);
        let state = SavedState::read(&path).map_err(Stop::Error)?;
        state.load_into(sys).map_err(Stop::Error)?;
        // Neighbours next to each other in memory, as LIGGGHTS' `atom_modify
        // sort` keeps them: the pair loop reads them faster and cuts them
        // into short blocks (for the threads).
        let order = sys.sort_spatially();
        Ok((state, order))
    }

    /// The STL text of the one mesh this stage's deck reads (its tool).
    fn mesh(&self) -> Result<&str, Stop> {
        let plan = &self.inner.plan;
        let [file] = &self.stage.meshes[..] else {
            return Err(Stop::Error(format!("stage {} reads {} meshes; a native tool stage reads one", self.stage.name, self.stage.meshes.len())));
        };
        plan.manifest.meshes.iter().position(|m| &m.file == file).map(|k| plan.meshes[k].as_str()).ok_or_else(|| Stop::Error(format!("the plan has no mesh {file}")))
    }
}

/// The stage's counts for its report: steps, atoms at the end, atom-steps
/// (the particles of every step summed), loop time, and for a look at the
/// engine, neighbour builds and the pairs at the end (`counts.json`).
const COUNTS: &str = "counts.json";

fn write_counts<C: Cohesion>(dir: &Path, run: &StageRun<C>) -> Result<(), Stop> {
    let (listed, touching) = run.sys.pair_counts();
    let counts = serde_json::json!({
        "steps": run.steps_run,
        "atoms": run.sys.particles.len(),
        "atom_steps": run.atom_steps,
        "loop_wall_s": run.loop_wall_s,
        "neighbor_builds": run.sys.neighbor_builds(),
        "pairs_listed": listed,
        "pairs_touching": touching,
        "pair_blocks": run.sys.pair_blocks(),
    });
    crate::util::write_atomic(&dir.join(COUNTS), counts.to_string().as_bytes()).map_err(|e| Stop::Error(format!("{}: {e}", dir.display())))
}

/// The outcome of a stage from the files it left in `dir` (and how it stopped, when it did).
fn check_stage(stage: &Stage, dir: &Path, wall_s: f64, stop: Option<Stop>) -> StageOutcome {
    let log = std::fs::read_to_string(dir.join(LOG)).unwrap_or_default();
    let series = parse_print_file(&dir.join(SERIES_FILE)).ok();
    let (capped_loops, mut warnings) = super::stage_files::capped_loops(stage, &log);
    warnings.extend(markers(&log, "FT4CAL").iter().filter(|m| m.words.first().is_some_and(|w| w == "warning")).map(|m| format!("{}: {}", stage.name, m.words[1..].join(" "))));
    let lost = match &stop {
        Some(Stop::Lost(n, _)) => *n,
        _ => 0,
    };
    let mut problem = stop.map(|s| match s {
        Stop::Timeout => (FailureKind::Timeout, format!("stopped after {wall_s:.0} s (stage time-out)")),
        Stop::NonFinite(m) => (FailureKind::Nan, format!("native engine: {m}")),
        Stop::Lost(_, m) => (FailureKind::LostAtoms, format!("native engine: {m}")),
        Stop::Error(m) => (FailureKind::Error, format!("native engine: {m}")),
    });
    if problem.is_none() {
        problem = super::stage_files::output_problem(stage, dir, series.as_ref());
    }
    let failure = problem.map(|(kind, message)| Failure { stage: stage.name.clone(), kind, message, deck_line: None, log: format!("{}/{LOG}", stage.name) });
    let counts: serde_json::Value = std::fs::read(dir.join(COUNTS)).ok().and_then(|t| serde_json::from_slice(&t).ok()).unwrap_or_default();
    let field = |k: &str| counts.get(k).and_then(|v| v.as_f64());
    let count = |k: &str| field(k).unwrap_or(0.0);
    let (steps, atoms, loop_wall_s) = (count("steps") as u64, count("atoms") as u64, count("loop_wall_s"));
    // Counts written before the atom-steps were summed: steps × final atoms.
    let atom_steps = field("atom_steps").unwrap_or(steps as f64 * atoms as f64);
    let figures = parse_print_file(&dir.join(FIGURES_FILE)).ok().and_then(|p| StageFigures::from_table(&p.table, &stage.figures, lost).ok());
    if let Some(f) = &figures {
        warnings.extend(f.warnings(&stage.name, &stage.figures));
    }
    let report = StageReport {
        name: stage.name.clone(),
        status: if failure.is_some() { StageStatus::Failed } else { StageStatus::Ok },
        wall_time_s: wall_s,
        steps,
        atoms,
        atom_steps_per_s: if loop_wall_s > 0.0 { atom_steps / loop_wall_s } else { 0.0 },
        dir: stage.name.clone(),
        reused: false,
        ranks: stage.ranks,
        started_at_s: None,
        figures,
    };
    StageOutcome { report, failure, series: series.map(|p| p.table), warnings, capped_loops, version: Some(format!("ft4cal native {}", env!("CARGO_PKG_VERSION"))), loop_wall_s }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scene::{Ranks, TestKind};

    fn plan_of(text: &str, tests: &[TestKind]) -> (Scene, Plan) {
        let scene = Scene::parse(Path::new("s.toml"), text).unwrap();
        let plan = crate::ft4::plan(&scene, Some(tests), Ranks::Fixed(1), 1).unwrap();
        (scene, plan)
    }

    fn values<'a>(plan: &'a Plan, stage: &str) -> &'a serde_json::Value {
        &plan.parameters[plan.manifest.stages.iter().position(|s| s.name == stage).unwrap()]
    }

    /// Every stage the native engine runs reads its deck's parameters.
    #[test]
    fn the_decks_parameters_are_read_for_every_native_stage() {
        let (_, plan) = plan_of("", &[TestKind::Compress]);
        let fill: params::Fill = params::of("fill", values(&plan, "fill")).unwrap();
        assert!(!fill.split_here, "conditioning follows, so the fill is not split");
        let cond: params::Condition = params::of("condition", values(&plan, "condition")).unwrap();
        assert!(cond.cycles >= 1 && cond.omega < 0.0);
        let comp: params::Compress = params::of("compress", values(&plan, "compress")).unwrap();
        assert_eq!(comp.steps.iter().map(|s| s.pa).collect::<Vec<_>>(), Scene::parse(Path::new("s.toml"), "").unwrap().compress.steps_pa);
        assert!(comp.steps.iter().all(|s| s.vmax > 0.0) && matches!(comp.creep[0].scale, params::Scale::Value(h) if h == plan.manifest.geometry.vessel_height_m));
        let err = params::of::<params::Compress>("fill", values(&plan, "fill")).unwrap_err();
        assert!(err.contains("stage `fill`") && err.contains("tool"), "{err}");
    }

    /// The fill's particles: as many as asked, split among the classes by
    /// number as the mass fractions give, wholly inside the insertion
    /// cylinder, no two overlapping.
    #[test]
    fn the_fill_inserts_every_particle_inside_and_apart() {
        let (scene, plan) = plan_of("[numerics]\nparticles = 1500\n", &[TestKind::Compress]);
        let p: params::Fill = params::of("fill", values(&plan, "fill")).unwrap();
        let got = fill::insert(&p).unwrap();
        assert_eq!(got.len(), p.insert.count);
        for q in &got {
            let (x, r) = (q.x, q.radius_m);
            assert!(x.x.hypot(x.y) + r <= p.insert.radius + 1e-15 && x.z - r >= p.insert.bottom && x.z + r <= p.insert.top);
        }
        for (a, qa) in got.iter().enumerate() {
            for qb in &got[a + 1..] {
                assert!((qa.x - qb.x).norm() >= qa.radius_m + qb.radius_m, "two particles overlap");
            }
        }
        // Mass fractions by class, against the scene's (rounding to whole particles).
        let m = &scene.material;
        let mass = |r: f64| got.iter().filter(|q| q.radius_m == r).map(|q| q.radius_m.powi(3)).sum::<f64>();
        let total: f64 = got.iter().map(|q| q.radius_m.powi(3)).sum();
        for (ratio, f) in m.size_ratios.iter().zip(&m.mass_fractions) {
            let share = mass(ratio * m.diameter_m / 2.0) / total;
            assert!((share - f).abs() < 0.01, "class {ratio}: mass share {share}, asked {f}");
        }
    }

    /// What the native DEM lacks is refused before anything runs, saying
    /// what to do; every test's stages are accepted.
    #[test]
    fn what_the_native_engine_lacks_is_refused_with_what_to_do() {
        let (scene, plan) = plan_of("[cohesion]\nmodel = \"hvdw\"\nbond_number = 100\ndistance_coefficient = 1e3\n", &[TestKind::Compress]);
        let e = Native::new(&scene, &plan).err().expect("refused").to_string();
        assert!(e.contains("hvdw") && e.contains("--runner liggghts"), "{e}");
        let (scene, plan) = plan_of("", &[TestKind::Shear, TestKind::Compress, TestKind::Wallfric]);
        assert!(Native::new(&scene, &plan).is_ok());
        for stage in ["shear_pre", "shear_yield_1", "wallfric"] {
            let v = values(&plan, stage);
            let ok = match stage {
                "shear_pre" => params::of::<params::ShearPre>(stage, v).map(|_| ()),
                "wallfric" => params::of::<params::Wallfric>(stage, v).map(|_| ()),
                _ => params::of::<params::ShearYield>(stage, v).map(|_| ()),
            };
            assert!(ok.is_ok(), "{stage}: {ok:?}");
        }
    }
}
