//! The LIGGGHTS engine: decks → processes → checked stage outcomes.
//!
//! Each stage runs in its own folder (`in.deck`, `screen.txt`,
//! `log.lammps`, `series.txt`, its restart file). A finished stage is
//! checked for: exit status, ERROR lines (with the deck line), lost atoms,
//! NaN, time-out, an outside SIGINT/SIGTERM and missing outputs
//! (`docs/liggghts-pitfalls.md#running`).

use super::output::{Failure, FailureKind, StageReport, StageStatus};
use super::process::{self, Launch, Outcome, Running, find_program};
use super::{Engine, EngineError, RunningStage, StageOutcome};
use crate::config::scene::Scene;
use super::figures::StageFigures;
use crate::deck::{FIGURES_FILE, Plan, SERIES_FILE, Stage};
use crate::parse::{LiggghtsLog, locate_command, parse_log, parse_log_file, parse_print_file};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The plugin driver next to the ft4cal sources (`liggghts/build-plugins.sh` builds it).
const DRIVER_IN_SOURCE_TREE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/liggghts/build/liggghts-ft4");

/// Where the plugin driver is looked for when nothing names it:
/// `$FT4CAL_DRIVER`, the source tree's `liggghts/build/liggghts-ft4`,
/// `liggghts-ft4` on PATH.
fn driver_candidates() -> Vec<PathBuf> {
    let mut c: Vec<PathBuf> = std::env::var_os("FT4CAL_DRIVER").map(PathBuf::from).into_iter().collect();
    c.push(PathBuf::from(DRIVER_IN_SOURCE_TREE));
    c.push(PathBuf::from("liggghts-ft4"));
    c
}

/// The first plugin driver found among [`driver_candidates`].
pub fn find_driver() -> Option<PathBuf> {
    driver_candidates().iter().find_map(|c| find_program(c))
}

/// The executable that runs the decks: stock `liggghts`, or the plugin
/// driver when the cohesion model is a plugin model. Search order for the
/// driver: `[engine] driver` of the scene (if given, nothing else is
/// tried), else `$FT4CAL_DRIVER`, the source tree's
/// `liggghts/build/liggghts-ft4`, `liggghts-ft4` on PATH. An SJKR2 scene
/// takes the driver when one is found ([`runs_on_driver_when_found`]), else
/// stock `liggghts`.
pub fn executable(scene: &Scene, needs_plugin: bool) -> Result<PathBuf, EngineError> {
    // An explicit driver in the scene is the only candidate: no silent fallback.
    let candidates: Vec<PathBuf> = match &scene.engine.driver {
        Some(d) => vec![scene.resolve(d)],
        None => driver_candidates(),
    };
    if !needs_plugin {
        if runs_on_driver_when_found(scene)
            && let Some(driver) = candidates.iter().find_map(|c| find_program(c))
        {
            return Ok(driver);
        }
        let p = scene.resolve(&scene.engine.liggghts);
        return find_program(&p).ok_or_else(|| EngineError::MissingProgram {
            what: "LIGGGHTS".into(),
            path: p,
            hint: "install it with liggghts/install.sh or set [engine] liggghts in the scene".into(),
        });
    }
    candidates.iter().find_map(|c| find_program(c)).ok_or_else(|| EngineError::MissingProgram {
        what: format!("plugin driver for cohesion model `{}`", scene.cohesion.model.as_str()),
        path: candidates[0].clone(),
        hint: format!(
            "tried {}; build it with liggghts/build-plugins.sh or set [engine] driver in the scene",
            candidates.iter().map(|c| c.display().to_string()).collect::<Vec<_>>().join(", ")
        ),
    })
}

/// Does a stock-model scene run on the plugin driver when one is found?
/// SJKR2 does (its fused kernel: the same forces as stock, bit for bit),
/// unless `[engine] stock_models_on_driver = false` or `[engine] liggghts`
/// names another LIGGGHTS. Model `none` stays on stock `liggghts`, whose
/// own compiled variant is as fast.
pub fn runs_on_driver_when_found(scene: &Scene) -> bool {
    scene.engine.stock_models_on_driver
        && scene.cohesion.model == crate::config::scene::CohesionModel::Sjkr2
        && scene.engine.liggghts == crate::config::scene::EnginePaths::default().liggghts
}

/// The MPI launcher of `scene`. $FT4CAL_MPIRUN (the Slurm executor's
/// `--mpi-launcher srun`) wins over the scene's: how ranks start is the
/// machine's business, not the scene's, and stays out of its provenance key.
fn mpi_launcher(scene: &Scene) -> PathBuf {
    match std::env::var_os("FT4CAL_MPIRUN").filter(|v| !v.is_empty()) {
        Some(v) => PathBuf::from(v),
        None => scene.resolve(&scene.engine.mpirun),
    }
}

/// Can stages of `scene` run on more than one rank here (is its MPI
/// launcher found)? `ranks = "auto"` plans one rank per stage otherwise.
pub fn can_run_ranks(scene: &Scene) -> bool {
    find_program(&mpi_launcher(scene)).is_some()
}

/// Debian's LIGGGHTS (or the ft4cal plugin driver) as an [`Engine`].
pub struct Liggghts {
    program: PathBuf,
    mpirun: PathBuf,
    ranks: usize,
}

impl Liggghts {
    /// The engine for `scene`: finds the program (plugin driver when
    /// `needs_plugin`) and, when a stage runs on more than one rank
    /// (`ranks` is the most any stage uses), the MPI launcher.
    pub fn new(scene: &Scene, needs_plugin: bool, ranks: usize) -> Result<Liggghts, EngineError> {
        let program = executable(scene, needs_plugin)?;
        let mpirun = mpi_launcher(scene);
        if ranks > 1 && find_program(&mpirun).is_none() {
            return Err(EngineError::MissingProgram { what: "MPI launcher".into(), path: mpirun, hint: "install OpenMPI or use 1 rank".into() });
        }
        Ok(Liggghts { program, mpirun, ranks: ranks.max(1) })
    }
}

impl Engine for Liggghts {
    fn name(&self) -> &'static str {
        "liggghts"
    }

    fn program(&self) -> &Path {
        &self.program
    }

    fn ranks(&self) -> usize {
        self.ranks
    }

    fn prepare(&self, plan: &Plan, out_dir: &Path) -> Result<(), EngineError> {
        Ok(crate::deck::write_plan(plan, out_dir)?)
    }

    fn start(&self, stage: &Stage, dir: &Path, timeout: Duration) -> Result<Box<dyn RunningStage>, EngineError> {
        let launch = Launch::deck(self.program.clone(), self.mpirun.clone(), stage.ranks, dir.to_path_buf(), &stage.deck, timeout);
        let running = process::spawn(&launch).map_err(|e| EngineError::io(dir, e))?;
        Ok(Box::new(LiggghtsStage { running, stage: stage.clone(), dir: dir.to_path_buf() }))
    }

    fn read_finished(&self, stage: &Stage, dir: &Path, wall_s: f64) -> StageOutcome {
        use std::os::unix::process::ExitStatusExt;
        let outcome = Outcome {
            status: Some(std::process::ExitStatus::from_raw(0)),
            timed_out: false,
            wall_s,
            screen: dir.join(process::SCREEN),
            log: dir.join(process::LOG),
        };
        check_stage(stage, dir, &outcome)
    }
}

/// A LIGGGHTS process running one stage.
struct LiggghtsStage {
    running: Running,
    stage: Stage,
    dir: PathBuf,
}

impl RunningStage for LiggghtsStage {
    fn poll(&mut self) -> Result<Option<StageOutcome>, EngineError> {
        let ended = self.running.poll().map_err(|e| EngineError::io(&self.dir, e))?;
        if ended.is_some() {
            refuse_full_disk(&self.stage.name, &self.dir)?;
        }
        Ok(ended.map(|o| check_stage(&self.stage, &self.dir, &o)))
    }
}

/// Free bytes below which a disk counts as full after a stage: LIGGGHTS
/// does not check its writes, so on a full disk its log, series and restart
/// are cut short without an error.
const FULL_DISK_BYTES: u64 = 1 << 20;

/// A stage that ended on a full disk is not a result of its parameters:
/// an error (the run stops, nothing is recorded for it, and the same
/// command run again with room resumes), never a failed stage.
fn refuse_full_disk(stage: &str, dir: &Path) -> Result<(), EngineError> {
    match crate::util::free_bytes(dir) {
        Some(free) if free < FULL_DISK_BYTES => Err(EngineError::io(
            dir,
            std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                format!("No space left on device: {free} bytes free when stage {stage} ended, so LIGGGHTS' outputs may be cut short and the stage is not recorded; free space and run the same command again"),
            ),
        )),
        _ => Ok(()),
    }
}

/// The first problem a finished stage shows, in order of precedence:
/// time-out, ERROR line, outside signal, lost atoms, NaN in the log, an
/// abnormal exit, NaN in the series, missing outputs.
fn first_problem(stage: &Stage, dir: &Path, outcome: &Outcome, screen_text: &str, logs: [Option<&LiggghtsLog>; 2]) -> Option<(FailureKind, String, Option<String>)> {
    let [screen, log] = logs;
    let best = screen.or(log);
    if outcome.timed_out {
        return Some((FailureKind::Timeout, format!("killed after {:.0} s (stage time-out)", outcome.wall_s), None));
    }
    if let Some(l) = [screen, log].into_iter().flatten().find(|l| !l.errors.is_empty()) {
        let e = &l.errors[0];
        let deck_text = std::fs::read_to_string(dir.join(&stage.deck)).unwrap_or_default();
        let deck_line = log.and_then(|x| deck_line_of(stage, &deck_text, x)).or_else(|| deck_line_of(stage, &deck_text, l));
        let lost = l.lost_atoms.iter().any(|x| x.fatal) || e.message.contains("Lost atoms");
        let kind = if lost { FailureKind::LostAtoms } else { FailureKind::Error };
        return Some((kind, format!("LIGGGHTS: {}", e.message), deck_line));
    }
    if best.is_some_and(|l| l.interrupted) {
        return Some((FailureKind::Interrupted, "LIGGGHTS caught SIGINT/SIGTERM from outside ft4cal and stopped".into(), None));
    }
    if let Some(l) = best.filter(|l| !l.lost_atoms.is_empty() || l.runs.iter().any(|r| !r.atom_drops().is_empty())) {
        return Some((FailureKind::LostAtoms, l.problems().join("; "), None));
    }
    if let Some(l) = best.filter(|l| !l.non_finite().is_empty()) {
        return Some((FailureKind::Nan, l.problems().join("; "), None));
    }
    if !outcome.status.is_some_and(|s| s.success()) {
        let tail: Vec<&str> = screen_text.lines().filter(|l| !l.trim().is_empty()).collect();
        let tail = tail[tail.len().saturating_sub(3)..].join(" | ");
        use std::os::unix::process::ExitStatusExt;
        return Some(match outcome.status.and_then(|s| s.signal()) {
            // Killed from outside (kill, the kernel's out-of-memory killer):
            // not a result of the parameters, so a resume runs it again.
            Some(sig @ (libc::SIGKILL | libc::SIGTERM | libc::SIGINT | libc::SIGHUP)) => {
                (FailureKind::Interrupted, format!("LIGGGHTS was killed by signal {sig} ({}) from outside ft4cal (by a user, a scheduler or the kernel when memory ran out)", signal_name(sig)), None)
            }
            Some(sig) => (FailureKind::Crash, format!("LIGGGHTS died of signal {sig} ({}) with no ERROR line; screen ends: {tail}", signal_name(sig)), None),
            None => {
                let code = outcome.status.and_then(|s| s.code()).map_or("no exit status".to_string(), |c| format!("code {c}"));
                (FailureKind::Crash, format!("LIGGGHTS exited with {code} and no ERROR line; screen ends: {tail}"), None)
            }
        });
    }
    None
}

/// The usual name of signal `sig` (`SIGKILL`, …), for messages.
fn signal_name(sig: libc::c_int) -> &'static str {
    match sig {
        libc::SIGKILL => "SIGKILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGINT => "SIGINT",
        libc::SIGHUP => "SIGHUP",
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGABRT => "SIGABRT",
        libc::SIGBUS => "SIGBUS",
        libc::SIGFPE => "SIGFPE",
        _ => "another signal",
    }
}

/// `in.deck:N: command` for the command LIGGGHTS was executing at its first ERROR.
fn deck_line_of(stage: &Stage, deck_text: &str, l: &LiggghtsLog) -> Option<String> {
    let cmd = l.errors.first()?.preceding_line.as_deref()?;
    Some(match locate_command(deck_text, cmd) {
        Some(n) => format!("{}:{n}: {cmd}", stage.deck),
        None => cmd.to_string(),
    })
}

/// Check a finished stage and read its outputs.
fn check_stage(stage: &Stage, dir: &Path, outcome: &Outcome) -> StageOutcome {
    // Lossy: LIGGGHTS 3.8 prints an ERROR message a second time from freed
    // memory, so the screen may hold bytes that are not UTF-8.
    let screen_text = crate::parse::read_text(&outcome.screen).unwrap_or_default();
    let screen = parse_log(&screen_text).ok();
    let log = parse_log_file(&outcome.log).ok();
    let series = parse_print_file(&dir.join(SERIES_FILE)).ok();
    let (capped_loops, mut warnings) = super::stage_files::capped_loops(stage, &screen_text);
    let problem = first_problem(stage, dir, outcome, &screen_text, [screen.as_ref(), log.as_ref()])
        .or_else(|| super::stage_files::output_problem(stage, dir, series.as_ref()).map(|(kind, message)| (kind, message, None)));
    let failure = problem.map(|(kind, message, deck_line)| Failure {
        stage: stage.name.clone(),
        kind,
        message,
        deck_line,
        log: format!("{}/{}", stage.name, process::SCREEN),
    });
    let best = screen.as_ref().or(log.as_ref());
    let figures = read_figures(stage, dir, best, &mut warnings);
    let thr = best.and_then(|l| l.throughput());
    let report = StageReport {
        name: stage.name.clone(),
        status: if failure.is_some() { StageStatus::Failed } else { StageStatus::Ok },
        wall_time_s: outcome.wall_s,
        steps: best.map(|l| l.runs.iter().filter_map(|r| r.steps_run()).sum()).unwrap_or(0),
        atoms: best.and_then(|l| l.atom_count()).unwrap_or(0),
        atom_steps_per_s: thr.map(|t| t.atom_steps_per_s()).unwrap_or(0.0),
        dir: stage.name.clone(),
        reused: false,
        ranks: stage.ranks,
        started_at_s: None,
        figures,
    };
    StageOutcome {
        report,
        failure,
        series: series.map(|p| p.table),
        warnings,
        capped_loops,
        version: best.and_then(|l| l.version.as_ref()).map(|v| v.banner.clone()),
        loop_wall_s: thr.map(|t| t.wall_s).unwrap_or(0.0),
    }
}

/// Particles the log says were lost: original − current of its lost-atoms
/// lines, and at least 1 when one was logged (LIGGGHTS 3.8 prints
/// "Lost atoms: original 2 current 2" while its thermo holds 1 234 atoms:
/// the counts it prints are wrong, the loss is not).
fn lost_particles(l: &LiggghtsLog) -> u64 {
    l.lost_atoms.iter().map(|x| x.original.zip(x.current).map_or(0, |(o, c)| o.saturating_sub(c)).max(1)).max().unwrap_or(0)
}

/// The stage's numerical figures from its `figures.txt`, with the lost
/// particles from its log; their warnings (and a figures file that cannot
/// be read) go into `warnings`. `None` when the stage wrote none.
fn read_figures(stage: &Stage, dir: &Path, log: Option<&LiggghtsLog>, warnings: &mut Vec<String>) -> Option<StageFigures> {
    let path = dir.join(FIGURES_FILE);
    if !path.is_file() {
        return None;
    }
    let lost = log.map_or(0, lost_particles);
    let read = parse_print_file(&path).map_err(|e| e.to_string()).and_then(|p| match StageFigures::from_table(&p.table, &stage.figures, lost) {
        // A stage that stopped before its first sample has no figures to report.
        Err(super::figures::FiguresError::Empty) => Ok(None),
        other => other.map(Some).map_err(|e| e.to_string()),
    });
    match read {
        Ok(f) => {
            if let Some(f) = &f {
                warnings.extend(f.warnings(&stage.name, &stage.figures));
            }
            f
        }
        Err(e) => {
            warnings.push(format!("{}: {FIGURES_FILE} unreadable ({e}): no numerical figures", stage.name));
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::StageKind;

    /// SJKR2 takes the driver unless switched off or another LIGGGHTS is
    /// named; `none` and plugin models are not affected; the default stays
    /// out of the scene's serialized form (its provenance key).
    #[test]
    fn sjkr2_runs_on_the_driver_unless_told_otherwise() {
        let scene = |toml: &str| Scene::parse(Path::new("s.toml"), toml).unwrap();
        let sjkr2 = "[cohesion]\nmodel = \"sjkr2\"\ncohesion_energy_density = 1000.0\n";
        assert!(runs_on_driver_when_found(&scene(sjkr2)));
        assert!(!runs_on_driver_when_found(&scene("[cohesion]\nmodel = \"none\"\n")));
        assert!(!runs_on_driver_when_found(&scene(&format!("{sjkr2}[engine]\nstock_models_on_driver = false\n"))));
        assert!(!runs_on_driver_when_found(&scene(&format!("{sjkr2}[engine]\nliggghts = \"/opt/liggghts/lmp\"\n"))));
        let json = |toml: &str| serde_json::to_string(&scene(toml).engine).unwrap();
        assert!(!json(sjkr2).contains("stock_models_on_driver"), "{}", json(sjkr2));
        assert!(json(&format!("{sjkr2}[engine]\nstock_models_on_driver = false\n")).contains("\"stock_models_on_driver\":false"));
    }

    /// The counts a lost-atoms line gives, or at least 1 when they cannot
    /// be right (LIGGGHTS 3.8's "original 2 current 2" after a blow-up).
    #[test]
    fn lost_particles_count_at_least_one_when_a_loss_is_logged() {
        let log = |text: &str| parse_log(text).unwrap();
        assert_eq!(lost_particles(&log("WARNING: Lost atoms: original 100 current 97 (./src/thermo.cpp:445)\n")), 3);
        assert_eq!(lost_particles(&log("ERROR: Lost atoms: original 2 current 2 (./src/thermo.cpp:445)\n")), 1);
        assert_eq!(lost_particles(&log("Step Atoms\n")), 0);
    }

    fn capture(name: &str) -> Vec<u8> {
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/liggghts").join(name)).unwrap()
    }

    /// LIGGGHTS 3.8 sometimes prints an ERROR a second time from freed
    /// memory, so the screen capture holds bytes that are not UTF-8. The
    /// stage must still fail as `error` with the message and deck line, as
    /// it does on a clean capture (a CI run once reported it as `crash`).
    #[test]
    fn an_error_on_a_garbled_screen_is_still_an_error_with_its_deck_line() {
        let status = std::process::Command::new("false").status().unwrap();
        let stage = Stage {
            name: "fill".into(),
            kind: StageKind::Fill,
            depends_on: None,
            restart: Some("fill.restart".into()),
            deck: "in.deck".into(),
            sha256: String::new(),
            max_steps: 0,
            cost_steps: 0,
            figures: crate::deck::FigureScales { d_min_m: 1e-4, reference_speed_m_s: 0.1, overlap_warning_d: 0.01, stress_pa: 3e3, static_overlap_d: 0.0043 },
            dt_fraction: 0.2,
            meshes: Vec::new(),
            ranks: 1,
            priority: 0.0,
        };
        for garble in [&b""[..], &b" r\xfe,W (./src/modify.cpp:850)\n"[..]] {
            let dir = tempfile::tempdir().unwrap();
            let mut screen = capture("error.screen");
            screen.extend_from_slice(garble);
            std::fs::write(dir.path().join(process::SCREEN), &screen).unwrap();
            std::fs::write(dir.path().join(process::LOG), capture("error.log")).unwrap();
            std::fs::write(dir.path().join("in.deck"), capture("error.in")).unwrap();
            let outcome = Outcome {
                status: Some(status),
                timed_out: false,
                wall_s: 1.0,
                screen: dir.path().join(process::SCREEN),
                log: dir.path().join(process::LOG),
            };
            let done = check_stage(&stage, dir.path(), &outcome);
            let f = done.failure.expect("a failed stage");
            assert_eq!(f.kind, FailureKind::Error, "{f:?}");
            assert_eq!(done.report.status, StageStatus::Failed);
            assert_eq!(f.message, "LIGGGHTS: Invalid fix style: \"wall/granx\"");
            let n = String::from_utf8(capture("error.in")).unwrap().lines().position(|l| l.starts_with("fix bad")).unwrap() + 1;
            assert_eq!(f.deck_line.as_deref(), Some(format!("in.deck:{n}: fix bad all wall/granx model hertz").as_str()));
        }
    }
}
